"""Units at the edge: convert parameter values from system files to SI.

The engine computes in SI only. A parameter value in a system file is either a
plain number, taken as already SI, or a string with a unit, such as
``"2500 lbf"``, ``"18000 lbf/in"``, ``"10 mph"`` or ``"30 deg"``. Each value
is read for a *role* (``"mass"``, ``"stiffness"``, ...; see :data:`ROLES`),
which fixes the SI unit it is converted to and which units fit it.
:func:`to_si` does the conversion and :func:`from_si` converts an SI result
back for display, in SI or US customary units.

The parsing and the conversion factors come from pint, which is imported
lazily inside the functions, so that importing this module stays cheap.
pint's own string parser does not evaluate code; still, a string is checked
first (at most 200 characters, only digits, letters, spaces and
``_ . + - * / ^ ( )``, the micro sign and the degree sign, no ``__``, nothing
that looks like a function call, and small literal power exponents).

Conventions
-----------
* A weight stands for a mass: a force given for the role ``"mass"`` (e.g.
  ``"2500 lbf"``) is divided by standard gravity ``g0 = 9.80665 m/s^2``, and
  so is a force per length given for ``"linear_density"`` (a string that
  "weighs 0.5 ozf/ft"). No other role uses ``g0``: for ``"stiffness"``,
  ``"0.5 ozf/ft"`` is simply a stiffness in N/m.
* Angles are in radians: ``"30 deg"`` is ``pi/6`` rad and ``"1500 rpm"`` is
  ``1500*2*pi/60`` rad/s (pint defines a revolution as ``2*pi`` rad). A
  frequency in hertz given for ``"angular_velocity"`` or ``"frequency"`` is
  read as cycles per second, ``"1 Hz"`` = ``2*pi`` rad/s. (pint alone would
  give 1 rad/s, since it treats both the hertz and the radian as ``1/s`` and
  dimensionless respectively.) ``"1/s"`` is read as rad/s.
* The radian is dimensionless, so an angle fits the roles whose unit has
  ``rad`` in it, and ``"N*m"`` fits ``"rotational_stiffness"``; but an angle
  is refused for the role ``"dimensionless"``, where a bare ratio is expected.
* Negative values are allowed here; the model decides which must be positive.

Examples
--------
>>> to_si("10 mph", "velocity")
SIValue(value=4.4704, unit='m/s')
>>> to_si(3, "stiffness")
SIValue(value=3.0, unit='N/m')
"""

from __future__ import annotations

import functools
import math
import numbers
import re
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from eomgen.errors import UnitError

__all__ = [
    "G0",
    "ROLES",
    "US_UNITS",
    "SIValue",
    "from_si",
    "parameter_si",
    "role_of",
    "to_si",
    "unit_text",
]

#: Standard gravity in m/s^2, used to read a weight as a mass.
G0 = 9.80665

#: The SI unit of each role (``"any"``: no check, converted to SI base units).
ROLES: Mapping[str, str] = MappingProxyType(
    {
        "mass": "kg",
        "inertia": "kg*m^2",
        "stiffness": "N/m",
        "rotational_stiffness": "N*m/rad",
        "damping": "N*s/m",
        "rotational_damping": "N*m*s/rad",
        "force": "N",
        "torque": "N*m",
        "length": "m",
        "angle": "rad",
        "time": "s",
        "velocity": "m/s",
        "angular_velocity": "rad/s",
        "acceleration": "m/s^2",
        "angular_acceleration": "rad/s^2",
        "frequency": "rad/s",
        "linear_density": "kg/m",
        "force_per_length": "N/m",
        "dimensionless": "",
        "any": "",
    }
)

#: The US customary display unit of each role, for :func:`from_si`.
#: Mass is shown in pound-mass ``lb`` (numerically equal to the weight in lbf),
#: lengths in inches; angles and frequencies stay in radians.
US_UNITS: Mapping[str, str] = MappingProxyType(
    {
        "mass": "lb",
        "inertia": "lb*in^2",
        "stiffness": "lbf/in",
        "rotational_stiffness": "lbf*in/rad",
        "damping": "lbf*s/in",
        "rotational_damping": "lbf*in*s/rad",
        "force": "lbf",
        "torque": "lbf*in",
        "length": "in",
        "angle": "rad",
        "time": "s",
        "velocity": "in/s",
        "angular_velocity": "rad/s",
        "acceleration": "in/s^2",
        "angular_acceleration": "rad/s^2",
        "frequency": "rad/s",
        "linear_density": "lb/in",
        "force_per_length": "lbf/in",
        "dimensionless": "",
    }
)

# What each role is, for messages ("does not fit a stiffness").
_ROLE_NOUNS: Mapping[str, str] = MappingProxyType(
    {
        "mass": "a mass",
        "inertia": "an inertia",
        "stiffness": "a stiffness",
        "rotational_stiffness": "a rotational stiffness",
        "damping": "a damping coefficient",
        "rotational_damping": "a rotational damping coefficient",
        "force": "a force",
        "torque": "a torque",
        "length": "a length",
        "angle": "an angle",
        "time": "a time",
        "velocity": "a velocity",
        "angular_velocity": "an angular velocity",
        "acceleration": "an acceleration",
        "angular_acceleration": "an angular acceleration",
        "frequency": "a frequency",
        "linear_density": "a linear density",
        "force_per_length": "a force per length",
        "dimensionless": "a dimensionless number",
        "any": "a quantity",
    }
)

# What a given unit is, by its dimension, for messages ("unit 'in' (a length)").
_DIMENSION_NOUNS: tuple[tuple[str, str], ...] = (
    ("kg", "a mass"),
    ("m", "a length"),
    ("s", "a time"),
    ("N", "a force"),
    ("N*m", "a torque or energy"),
    ("N/m", "a stiffness or force per length"),
    ("N*s/m", "a damping coefficient"),
    ("N*m*s", "a rotational damping coefficient or angular momentum"),
    ("kg*m^2", "an inertia"),
    ("m/s", "a velocity"),
    ("m/s^2", "an acceleration"),
    ("1/s", "a frequency"),
    ("kg/m", "a linear density"),
    ("m^2", "an area"),
    ("m^3", "a volume"),
    ("Pa", "a pressure"),
    ("W", "a power"),
    ("kg/m^3", "a density"),
    ("", "dimensionless"),
)

_MAX_LENGTH = 200
_MAX_EXPONENT = 12
# Bound on the product of all power exponents (stops ((9^12)^12)^12 ...).
_MAX_EXPONENT_PRODUCT = 144
_ALLOWED = re.compile(r"[0-9A-Za-z_ .+\-*/^()\u00b5\u03bc\u00b0]*")
_NUMBER = r"(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_BARE_NUMBER = re.compile(rf"[+-]?{_NUMBER}")
_LEADING_NUMBER = re.compile(rf"\s*[+-]?\s*{_NUMBER}\s*")
_NUMBER_TOKEN = re.compile(_NUMBER)
_CALL = re.compile(r"[A-Za-z_\u00b5\u03bc\u00b0]\w*\s*\(")
_POWER = re.compile(r"\*\*|\^")
_EXPONENT = re.compile(rf"\s*(?:\(\s*(?P<paren>[+-]?\s*{_NUMBER})\s*\)|(?P<bare>[+-]?{_NUMBER}))")
_CHAINED = re.compile(r"\s*(?:\*\*|\^)")
_HZ_ROLES = frozenset({"angular_velocity", "frequency"})


@dataclass(frozen=True, slots=True)
class SIValue:
    """A value converted to SI.

    Attributes
    ----------
    value : float
        The magnitude in SI units.
    unit : str
        The SI unit as a short string (``"N/m"``, ``"kg"``), ``""`` for a
        dimensionless value.

    Examples
    --------
    >>> SIValue(2.0, "kg").value
    2.0
    """

    value: float
    unit: str


@functools.lru_cache(maxsize=1)
def _registry() -> Any:
    """Return the shared pint unit registry (created on first use)."""
    import pint

    return pint.UnitRegistry()


@functools.lru_cache(maxsize=64)
def _unit(text: str) -> Any:
    """Return the pint unit ``text`` (a unit string of this module)."""
    return _registry().parse_units(text)


def _describe(quantity: Any) -> str:
    """Say what kind of quantity ``quantity`` is, e.g. ``"a length"``."""
    dimensionality = quantity.dimensionality
    angle = _angle_exponent(quantity)
    if not dimensionality and angle:
        return {1.0: "an angle", 2.0: "a solid angle"}.get(angle, f"an angle^{angle:g}")
    for unit, noun in _DIMENSION_NOUNS:
        if _unit(unit).dimensionality == dimensionality:
            return noun
    return f"of dimension {dimensionality}"


def _angle_exponent(quantity: Any) -> float:
    """Return the power of radians (a steradian counts 2) in ``quantity``."""
    return float(dict(quantity.to_base_units().unit_items()).get("radian", 0))


def _si_symbols(quantity: Any) -> str:
    """Write the SI base units of ``quantity`` compactly, e.g. ``"kg*m/s^2"``."""
    registry = _registry()
    up: list[str] = []
    down: list[str] = []
    for name, power in sorted(quantity.unit_items()):
        symbol = registry.get_symbol(name)
        size = abs(power)
        text = symbol if size == 1 else f"{symbol}^{size:g}"
        (up if power > 0 else down).append(text)
    numerator = "*".join(up) if up else ("1" if down else "")
    if not down:
        return numerator
    denominator = down[0] if len(down) == 1 else "(" + "*".join(down) + ")"
    return f"{numerator}/{denominator}"


def _shorten(text: str) -> str:
    return text if len(text) <= 60 else text[:57] + "..."


def _prefix(name: str, context: str) -> str:
    parts = [context] if context else []
    if name:
        parts.append(f"parameter {name!r}")
    return "".join(f"{part}: " for part in parts)


def _expected(role: str) -> str:
    unit = ROLES[role]
    if role == "any":
        return "a number with a unit such as '2.5 N/m'"
    if not unit:
        return "a plain number"
    return unit


def _check_text(text: str) -> str | None:
    """Return why ``text`` may not be given to pint, or None if it may."""
    if len(text) > _MAX_LENGTH:
        return f"it is too long ({len(text)} characters, at most {_MAX_LENGTH})"
    if not text:
        return "it is empty"
    if not _ALLOWED.fullmatch(text):
        bad = sorted({c for c in text if not _ALLOWED.fullmatch(c)})
        shown = " ".join(repr(c) for c in bad[:5])
        return f"it contains characters not allowed in a quantity: {shown}"
    if "__" in text:
        return "it contains '__'"
    if _CALL.search(text):
        return "it looks like a function call"
    product = 1.0
    for power in _POWER.finditer(text):
        match = _EXPONENT.match(text, power.end())
        if match is None:
            return "a power exponent must be a plain number, as in 'm^2' or 's^-1'"
        exponent = abs(float((match["paren"] or match["bare"]).replace(" ", "")))
        if exponent > _MAX_EXPONENT:
            return f"the power exponent {exponent:g} is too large (|n| <= 12)"
        if _CHAINED.match(text, match.end()):
            return "chained powers such as 'm^2^3' are not allowed"
        product *= max(exponent, 1.0)
    if product > _MAX_EXPONENT_PRODUCT:
        return "its powers are too large"
    return None


def _unit_text(text: str) -> str:
    """Return the unit part of ``text`` ("in" for "2 in")."""
    match = _LEADING_NUMBER.match(text)
    rest = text[match.end() :].strip() if match else text
    return rest or text


def _parse(text: str, role: str, prefix: str) -> Any:
    """Parse ``text`` (stripped) with pint, or raise UnitError."""
    problem = _check_text(text)
    if problem is None:
        try:
            return _registry().Quantity(text)
        except Exception as err:  # pint raises many kinds; all mean "unreadable"
            problem = _pint_problem(err)
    msg = (
        f"{prefix}cannot read {_shorten(text)!r} as a quantity: {problem}; "
        f"expected {_expected_example(role)}"
    )
    raise UnitError(msg)


def _pint_problem(err: Exception) -> str:
    import pint

    if isinstance(err, pint.UndefinedUnitError):
        names = ", ".join(repr(name) for name in sorted(err.unit_names))
        return f"unknown unit {names}"
    if isinstance(err, pint.OffsetUnitCalculusError):
        return "offset units such as degC are not supported"
    if isinstance(err, pint.DimensionalityError):
        return (
            f"it adds or compares quantities of different dimensions "
            f"({_shorten(str(err.units1))} and {_shorten(str(err.units2))})"
        )
    if isinstance(err, ZeroDivisionError):
        return "it divides by zero"
    return "invalid syntax"


def _expected_example(role: str) -> str:
    unit = ROLES[role]
    if role == "any":
        return "a number with a unit such as '2.5 N/m'"
    if not unit:
        return "a plain number"
    return f"a number with a unit of {_ROLE_NOUNS[role]}, such as '2.5 {unit}'"


def to_si(
    value: str | float | int,
    role: str = "any",
    *,
    name: str = "",
    context: str = "",
) -> SIValue:
    """Convert a parameter value from a system file to SI.

    Parameters
    ----------
    value : str or float or int
        A plain number (taken as already in the SI unit of ``role``), a
        string of a bare number (``"5e4"``, likewise SI) or a number with a
        unit (``"18000 lbf/in"``, ``"30 deg"``).
    role : str, optional
        What the value is, a key of :data:`ROLES`. The unit must fit it;
        ``"any"`` accepts every unit and converts to SI base units.
    name : str, optional
        The parameter's name, for messages.
    context : str, optional
        Where the value comes from (``"systems/a.toml"``); messages start with
        it.

    Returns
    -------
    SIValue
        The value as a Python float and its SI unit (``ROLES[role]``, or for
        ``"any"`` the SI base units, e.g. ``"kg*m/s^2"``).

    Raises
    ------
    UnitError
        If the string cannot be read, the unit does not fit the role, or the
        value is not a finite number. The message names the parameter, the
        unit given and the unit expected.

    Notes
    -----
    A weight given for ``"mass"`` and a weight per length given for
    ``"linear_density"`` are divided by standard gravity :data:`G0`. Hertz
    given for ``"angular_velocity"`` or ``"frequency"`` counts as cycles per
    second (``2*pi`` rad/s). See the module docstring.

    Examples
    --------
    >>> round(to_si("2500 lbf", "mass").value, 2)  # a weight, divided by g0
    1133.98
    >>> to_si("60 rpm", "angular_velocity").value == 2 * math.pi
    True
    >>> to_si("2 in", "stiffness", name="k", context="systems/a.toml")
    Traceback (most recent call last):
      ...
    eomgen.errors.UnitError: systems/a.toml: parameter 'k': unit 'in' (a length) does not fit a stiffness; expected N/m
    """
    prefix = _prefix(name, context)
    if role not in ROLES:
        msg = f"{prefix}unknown role {role!r}; known roles: {', '.join(ROLES)}"
        raise UnitError(msg)
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        msg = (
            f"{prefix}expected a number or a string such as '2.5 N/m', "
            f"got {type(value).__name__} {_shorten(repr(value))}"
        )
        raise UnitError(msg)
    if isinstance(value, str):
        text = value.strip()
        if len(text) <= _MAX_LENGTH and _BARE_NUMBER.fullmatch(text):
            return _finite(float(text), ROLES[role], value, prefix)
        number = _number_in_si_unit(text, role)
        if number is not None:
            return _finite(number, ROLES[role], text, prefix)
        return _convert(text, role, prefix)
    return _finite(value, ROLES[role], value, prefix)


def parameter_si(name: str, value: object, unit: str = "") -> float:
    """Return the SI value of parameter ``name`` declared in ``unit``, given as the user wrote it.

    ``value`` is a number (taken as SI), a numpy or sympy number, a pint quantity
    or a string with a unit (``"5e4 N/m"``, ``"2500 lbf"`` for a mass); it is read
    by :func:`to_si` for the role of ``unit`` (:func:`role_of`; any unit when it
    has none). This is how :meth:`eomgen.System.values` and :func:`eomgen.bind`
    read the values given over the declared ones.

    Raises
    ------
    UnitError
        A value that cannot be read or whose unit does not fit ``unit``.

    Examples
    --------
    >>> parameter_si("k", "3 lbf/in", "N/m") == to_si("3 lbf/in", "stiffness").value
    True
    >>> parameter_si("m", 2), parameter_si("x", "1 km")
    (2.0, 1000.0)
    >>> parameter_si("k", "3 kg", "N/m")
    Traceback (most recent call last):
      ...
    eomgen.errors.UnitError: parameter 'k': unit 'kg' (a mass) does not fit a stiffness; expected N/m
    """
    if hasattr(value, "magnitude") and hasattr(value, "units"):  # a pint quantity
        value = f"{float(value.magnitude)!r} {value.units}"
    elif getattr(value, "is_number", False) and getattr(value, "is_real", False):
        value = float(value)  # type: ignore[arg-type]  # a real sympy number
    elif isinstance(value, numbers.Real) and not isinstance(value, bool | int | float):
        value = float(value)  # a numpy scalar, a fraction
    return to_si(value, role_of(unit) or "any", name=name).value  # type: ignore[arg-type]


def _number_in_si_unit(text: str, role: str) -> float | None:
    """The number of ``"<number> <unit>"`` when the unit is the role's SI unit as spelled in ROLES.

    Such a value needs no conversion, so pint (and the cost of building its
    registry) is not needed: the library files give most values this way.
    Anything else returns ``None`` and goes through pint.
    """
    unit = ROLES[role]
    if not unit or len(text) > _MAX_LENGTH or not text.endswith(unit):
        return None
    number = text[: -len(unit)]
    if not number[-1:].isspace() or not _BARE_NUMBER.fullmatch(number.rstrip()):
        return None
    return float(number)


def _finite(number: Any, unit: str, given: object, prefix: str) -> SIValue:
    """Return ``SIValue(float(number), unit)``, refusing infinities and NaN."""
    try:
        value = float(number)
    except OverflowError:  # a huge integer magnitude
        value = math.inf
    if not math.isfinite(value):
        msg = f"{prefix}the value {_shorten(str(given))!r} is not a finite number"
        raise UnitError(msg)
    return SIValue(value, unit)


def _convert(text: str, role: str, prefix: str) -> SIValue:
    """Convert the unit-bearing string ``text`` for ``role``."""
    quantity = _parse(text, role, prefix)
    _finite(quantity.magnitude, "", text, prefix)  # refuse "nan m", "1e999 N"
    stripped = _NUMBER_TOKEN.sub("", text)
    if quantity.unitless and not re.search(r"[A-Za-z\u00b5\u03bc\u00b0]", stripped):
        # Arithmetic on bare numbers ("1/3"): as a bare number, already SI.
        return _finite(quantity.magnitude, ROLES[role], text, prefix)
    if role == "any":
        base = quantity.to_base_units()
        return _finite(base.magnitude, _si_symbols(base), text, prefix)
    target = _unit(ROLES[role])
    registry = _registry()
    if role in ("mass", "linear_density"):
        weight = _unit("N") if role == "mass" else _unit("N/m")
        if quantity.dimensionality == weight.dimensionality:
            quantity = quantity / registry.Quantity(G0, "m/s^2")
    if role in _HZ_ROLES and not _angle_exponent(quantity):
        # pint's hertz is 1/s; a frequency in hertz counts cycles.
        for unit_name, power in quantity.unit_items():
            if unit_name.endswith("hertz"):
                quantity = quantity * (2 * math.pi) ** power
    fits = quantity.dimensionality == target.dimensionality
    if role == "dimensionless" and _angle_exponent(quantity):
        fits = False
    if not fits:
        msg = (
            f"{prefix}unit {_shorten(_unit_text(text))!r} ({_describe(quantity)}) "
            f"does not fit {_ROLE_NOUNS[role]}; expected {_expected(role)}"
        )
        raise UnitError(msg)
    return _finite(quantity.to(target).magnitude, ROLES[role], text, prefix)


#: The role of each unit spelled as in :data:`ROLES` (the first role, where two share one).
_ROLE_OF_UNIT: Mapping[str, str] = MappingProxyType(
    {unit: role for role, unit in reversed(list(ROLES.items())) if unit}
)

#: When several roles share a dimension, the one a bare unit stands for.
_ROLE_PREFERENCE = (
    "mass",
    "length",
    "time",
    "force",
    "stiffness",
    "damping",
    "velocity",
    "acceleration",
    "inertia",
    "torque",
    "rotational_stiffness",
    "rotational_damping",
    "angle",
    "angular_velocity",
    "angular_acceleration",
    "linear_density",
)


def role_of(unit: str) -> str | None:
    """Return the role of an SI unit: the one lookup from a unit to what it measures.

    A unit spelled as in :data:`ROLES` names its role directly (where two roles share
    a unit, the first of :data:`ROLES`: ``N/m`` is a stiffness, ``rad/s`` an angular
    velocity). Another unit names the role whose SI unit has its dimension: a
    parameter declared without a role (``K = "500 lbf/in"`` used in an expression)
    is stored in SI base units (``kg/s^2``), and this says it is a stiffness, shown
    as ``N/m``, or ``lbf/in`` in US units. ``None`` for no unit or an unknown one.

    Examples
    --------
    >>> role_of("N/m"), role_of("rad/s"), role_of("kg"), role_of("N*m")
    ('stiffness', 'angular_velocity', 'mass', 'torque')
    >>> role_of("kg/s^2"), role_of("kg*m/s^2"), role_of("N*s/m"), role_of("kg*m^2/s^2")
    ('stiffness', 'force', 'damping', 'torque')
    >>> role_of("kg*m^2/(rad*s^2)"), role_of("m^3") is None, role_of("") is None
    ('rotational_stiffness', True, True)
    """
    if not unit:
        return None
    if unit in _ROLE_OF_UNIT:
        return _ROLE_OF_UNIT[unit]
    try:
        quantity = 1.0 * _unit(unit)
    except Exception:  # pint raises many kinds; an unreadable unit has no role
        return None
    angle = _angle_exponent(quantity)
    for role in _ROLE_PREFERENCE:
        target = 1.0 * _unit(ROLES[role])
        if quantity.dimensionality == target.dimensionality and angle == _angle_exponent(target):
            return role
    return None


#: The US customary unit each SI unit token of a compound unit becomes (as :data:`US_UNITS`).
_US_TOKENS: Mapping[str, str] = MappingProxyType({"m": "in", "N": "lbf", "kg": "lb"})
_TOKEN = re.compile(r"[A-Za-z]+")


def convert(value: float, unit: str, system: str = "SI") -> tuple[float, str]:
    """Convert a value in an SI unit, simple or compound (``"m/N"``), to the units of ``system``.

    For ``"US"`` each metre becomes an inch, each newton a pound-force and each
    kilogram a pound-mass, as in :data:`US_UNITS`; seconds and radians stay.
    A DC gain in m/N becomes in/lbf.

    Examples
    --------
    >>> value, unit = convert(2e-5, "m/N", "US")
    >>> round(value, 9), unit  # 2e-5 m/N * 4.44822 N/lbf / 0.0254 m/in
    (0.003502537, 'in/lbf')
    >>> convert(3.0, "rad/s", "US"), convert(1.0, "m", "SI")
    ((3.0, 'rad/s'), (1.0, 'm'))
    """
    if system == "SI" or not unit:
        return float(value), unit
    if system != "US":
        msg = f"unknown unit system {system!r}; expected 'SI' or 'US'"
        raise UnitError(msg)
    target = _TOKEN.sub(lambda m: _US_TOKENS.get(m.group(), m.group()), unit)
    if target == unit:
        return float(value), unit
    quantity = _registry().Quantity(float(value), _unit(unit))
    return float(quantity.to(_unit(target)).magnitude), target


def from_si(value: float, role: str, system: str = "SI") -> tuple[float, str]:
    """Convert an SI value of ``role`` to the display unit of ``system``.

    Parameters
    ----------
    value : float
        The value in the SI unit of ``role`` (``ROLES[role]``).
    role : str
        A key of :data:`ROLES` other than ``"any"``.
    system : {"SI", "US"}
        ``"SI"`` returns the value unchanged with its SI unit; ``"US"``
        converts to the US customary unit of :data:`US_UNITS`: ``lbf``,
        ``in``, ``lbf/in``, ``lbf*s/in``, ``lbf*in``, pound-mass ``lb`` for a
        mass and ``lb*in^2`` for an inertia; angles stay in radians.

    Returns
    -------
    tuple of (float, str)
        The value and its unit.

    Examples
    --------
    >>> value, unit = from_si(4.4482216152605, "force", "US")
    >>> round(value, 12), unit
    (1.0, 'lbf')
    >>> from_si(2.0, "stiffness")
    (2.0, 'N/m')
    """
    if role not in ROLES or role == "any":
        msg = f"cannot display a value of role {role!r}; roles: {', '.join(US_UNITS)}"
        raise UnitError(msg)
    if system == "SI":
        return float(value), ROLES[role]
    if system != "US":
        msg = f"unknown unit system {system!r}; expected 'SI' or 'US'"
        raise UnitError(msg)
    unit = US_UNITS[role]
    if unit == ROLES[role]:
        return float(value), unit
    quantity = _registry().Quantity(float(value), _unit(ROLES[role]))
    return float(quantity.to(_unit(unit)).magnitude), unit


_WRITTEN_POWERS = str.maketrans({"2": "²", "3": "³", "4": "⁴", "-": "⁻", "1": "¹"})


def unit_text(unit: str) -> str:
    """Return a unit as it is written for a reader: terminal text, plots, HTML (``N·s/m``, ``kg·m²``).

    The engine's and the data's spelling (``"N*s/m"``, ``"m/s^2"``: what a system file
    or ``--set`` takes, what JSON and CSV hold) becomes the printed one: a product dot
    for ``*``, superscript digits for a power. LaTeX writes units with
    :func:`eomgen.present.latex.unit_latex` instead (docs/cli.md, "How units are written").

    Examples
    --------
    >>> unit_text("N*m*s/rad"), unit_text("kg*m^2"), unit_text("m/s^2"), unit_text("1/s")
    ('N·m·s/rad', 'kg·m²', 'm/s²', '1/s')
    >>> unit_text("lb*in^(-1)")
    'lb·in⁻¹'
    """
    text = re.sub(r"\s*\*\s*", "·", unit)
    return re.sub(r"\^\(?(-?\d+)\)?", lambda m: m.group(1).translate(_WRITTEN_POWERS), text)
