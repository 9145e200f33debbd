"""What a parameter or an input is (a stiffness, a force, a prescribed speed), and a gain's unit.

:func:`parameter_roles` names the role of each parameter (from its use, else its
declared unit) and :func:`input_role` the quantity of a system's input, keys of
:data:`eomgen.model.units.ROLES` (the role of a unit is
:func:`eomgen.model.units.role_of`); :func:`gain_unit` writes the unit of a
transfer function's gain, output per input (``m/N``; ``(m/s)/N`` for a velocity
output). The CLI and the report page print every DC gain with it.

Examples
--------
>>> import eomgen as eg
>>> car = eg.problem("4.9")
>>> input_role(car, "F"), gain_unit("m", input_role(car, "F"))
('force', 'm/N')
"""

from __future__ import annotations

from eomgen.model.schema import used_roles
from eomgen.model.sources import Force, Motion, Torque
from eomgen.model.system import System
from eomgen.model.units import ROLES, role_of

__all__ = ["gain_unit", "input_role", "parameter_roles"]


def parameter_roles(system: System) -> dict[str, str]:
    """Return the role of each parameter: where it is used alone, else from its declared unit.

    Parameters without either (a factor inside a product, no unit) are left out:
    their role is ``"any"``.

    Examples
    --------
    >>> import eomgen as eg
    >>> import sympy as sp
    >>> a = sp.Symbol("a", positive=True)
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND), k=a**2)),
    ...               parameters=(eg.Parameter("a", unit="m"),))
    >>> parameter_roles(s)
    {'m': 'mass', 'a': 'length'}
    """
    out = used_roles(system)
    for p in system.parameters:
        if p.name not in out and (role := role_of(p.unit)) is not None:
            out[p.name] = role
    return out


def input_role(system: System, name: str) -> str:
    """Return the role of input ``name``: ``force``, ``torque``, ``length``, ``angle``, ``velocity``…

    ``"any"`` when ``name`` is not an input of ``system``.

    Examples
    --------
    >>> import eomgen as eg
    >>> input_role(eg.problem("4.19"), "Omega"), input_role(eg.problem("4.9"), "nothing")
    ('angular_velocity', 'any')
    >>> input_role(eg.problem("4.9"), "F"), input_role(eg.problem("4.9"), "k")  # k: a spring
    ('force', 'any')
    """
    element = next((e for e in system.sources if e.name == name), None)
    match element:
        case Torque():
            return "torque"
        case Force():
            return "force"
        case Motion(at=at, kind=kind):
            rot = at in system.node_names and system.coordinate(at).kind.value == "rotational"
            if kind.value == "velocity":
                return "angular_velocity" if rot else "velocity"
            return "angle" if rot else "length"
    return "any"  # not an input (an element that is not a source, or no such name)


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
