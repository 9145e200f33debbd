"""SI units of output quantities and of output labels (``"force in k"``, ``"velocity of x"``).

The bound models and the results label their outputs with these strings; the
presentation layer prints them.
"""

from __future__ import annotations

import re
from types import MappingProxyType
from typing import TYPE_CHECKING

from eomgen.model.units import ROLES

if TYPE_CHECKING:
    from eomgen.model import System

__all__ = ["UNITS", "unit_of_label", "unit_of_quantity"]

#: The SI unit of each output quantity (:attr:`eomgen.linear.Output.quantity`): a view
#: of :data:`eomgen.model.units.ROLES`, the one table of units.
UNITS = MappingProxyType(
    {
        q: ROLES[q]
        for q in (
            "length",
            "angle",
            "velocity",
            "angular_velocity",
            "acceleration",
            "angular_acceleration",
            "force",
            "torque",
        )
    }
)


def unit_of_quantity(quantity: str) -> str:
    """Return the SI unit string of an output quantity (``""`` when unknown).

    Examples
    --------
    >>> unit_of_quantity("angular_velocity"), unit_of_quantity("torque")
    ('rad/s', 'N*m')
    """
    return ROLES.get(quantity, "")


def unit_of_label(label: str, system: System | None = None) -> str:
    """Return the SI unit of an output from its label (``"velocity of x"``, ``"force in k"``).

    Coordinates and velocity names need the ``system`` to tell a length from an angle.

    Examples
    --------
    >>> unit_of_label("force in k"), unit_of_label("torque in b"), unit_of_label("x")
    ('N', 'N*m', '')
    """
    if re.match(r"(compression )?force (in|on)\b", label):
        return "N"
    if label.startswith("torque in"):
        return "N*m"
    if system is None:
        return ""
    kinds = {c.name: c.kind.value for c in system.coordinates}
    velocities = {c.velocity: c.kind.value for c in system.coordinates if c.velocity}
    match = re.fullmatch(r"(position|velocity|acceleration) of (\w+)", label)
    what, names = (
        (match.group(1), [match.group(2)])
        if match
        else ("position", re.findall(r"[A-Za-z_]\w*", label))
    )
    found: set[str | None]
    if label in velocities:
        what, found = "velocity", {velocities[label]}
    else:
        found = {kinds.get(n) for n in names}
    if len(found) != 1 or None in found:
        return ""
    rot = found.pop() == "rotational"
    quantity = {
        "position": "angle" if rot else "length",
        "velocity": "angular_velocity" if rot else "velocity",
        "acceleration": "angular_acceleration" if rot else "acceleration",
    }[what]
    return UNITS[quantity]
