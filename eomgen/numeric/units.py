"""SI units of output quantities (``"length"``, ``"force"``, ``"angular_velocity"``).

What an output measures comes from the output language
(:func:`eomgen.linear.language.parse_output`): a symbolic transfer function or state
space carries its outputs' quantities, and the bound models label their outputs with
these units; the presentation layer prints them. A label is never read back.
"""

from __future__ import annotations

from types import MappingProxyType

from eomgen.model.units import ROLES

__all__ = ["UNITS", "unit_of_quantity"]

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
