"""What an input is (a force, a torque, a prescribed position or speed), and a gain's unit.

:func:`input_role` names the quantity of a system's input, a key of
:data:`eomgen.model.units.ROLES`; :func:`gain_unit` writes the unit of a
transfer function's gain, output per input (``m/N``; ``(m/s)/N`` for a
velocity output). The CLI and the report page print every DC gain with it.

Examples
--------
>>> import eomgen as eg
>>> car = eg.problem("4.9")
>>> input_role(car, "F"), gain_unit("m", input_role(car, "F"))
('force', 'm/N')
"""

from __future__ import annotations

from eomgen.model.sources import Force, Motion, Torque
from eomgen.model.system import System
from eomgen.model.units import ROLES

__all__ = ["gain_unit", "input_role"]


def input_role(system: System, name: str) -> str:
    """Return the role of input ``name``: ``force``, ``torque``, ``length``, ``angle``, ``velocity``…

    ``"any"`` when ``name`` is not an input of ``system``.

    Examples
    --------
    >>> import eomgen as eg
    >>> input_role(eg.problem("4.19"), "Omega"), input_role(eg.problem("4.9"), "nothing")
    ('angular_velocity', 'any')
    >>> input_role(eg.problem("sdof"), "k")  # a spring: not an input
    'any'
    """
    element = next((e for e in system.elements if e.name == name), None)
    if not isinstance(element, Force | Torque | Motion):  # not an element, or not a source
        return "any"
    rot = (
        element.at in system.node_names and system.coordinate(element.at).kind.value == "rotational"
    )
    if isinstance(element, Torque):
        return "torque"
    if isinstance(element, Force):
        return "force"
    if isinstance(element, Motion):
        if element.kind.value == "velocity":
            return "angular_velocity" if rot else "velocity"
        return "angle" if rot else "length"
    return "any"


def gain_unit(output_unit: str, role: str) -> str:
    """Return the unit of output per input: ``m/N``, ``(m/s)/N``, ``rad/(N*m)``.

    Examples
    --------
    >>> gain_unit("m", "force"), gain_unit("m/s", "force"), gain_unit("rad", "torque")
    ('m/N', '(m/s)/N', 'rad/(N*m)')
    >>> gain_unit("m", "length"), gain_unit("m", "any")
    ('m/m', 'm')
    """
    den = ROLES.get(role, "")
    if not den:
        return output_unit
    num = output_unit or "1"
    num = f"({num})" if "/" in num else num
    den = f"({den})" if ("*" in den or "/" in den) else den
    return f"{num}/{den}"
