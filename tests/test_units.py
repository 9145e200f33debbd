"""Tests of unit conversion at the edge, :mod:`eomgen.model.units`.

Expected values are worked by hand from the exact definitions:
1 lb = 0.45359237 kg, g0 = 9.80665 m/s^2, so 1 lbf = 0.45359237*9.80665 N
= 4.4482216152605 N; 1 ozf = lbf/16; 1 in = 0.0254 m; 1 ft = 0.3048 m;
1 mile = 1609.344 m; 1 revolution = 2*pi rad.
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import pytest

from eomgen.errors import ModelError, UnitError
from eomgen.model.units import G0, ROLES, US_UNITS, SIValue, from_si, to_si

LB = 0.45359237  # kg, exact by definition
LBF = LB * 9.80665  # N = 4.4482216152605
OZF = LBF / 16  # N
INCH = 0.0254  # m
FOOT = 0.3048  # m
MILE = 1609.344  # m


def test_importing_the_module_does_not_import_pint() -> None:
    root = Path(__file__).resolve().parents[1]
    code = "import sys, eomgen.model.units; assert 'pint' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], cwd=root, check=True)


def test_standard_gravity() -> None:
    assert G0 == 9.80665
    assert pytest.approx(4.4482216152605, rel=1e-15) == LBF


def test_roles_include_the_required_ones() -> None:
    required = {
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
        "frequency": "rad/s",
        "linear_density": "kg/m",
        "force_per_length": "N/m",
        "dimensionless": "",
    }
    for role, unit in required.items():
        assert ROLES[role] == unit
    assert "any" in ROLES


@pytest.mark.parametrize(
    ("text", "role", "expected", "unit"),
    [
        # A weight for a mass: 2500 lbf / g0 = 2500*0.45359237 kg = 1133.980925 kg.
        ("2500 lbf", "mass", 2500 * LB, "kg"),
        # A string weighing 0.5 ozf/ft: 0.5*(0.45359237/16)/0.3048 kg/m.
        ("0.5 ozf/ft", "linear_density", 0.5 * (LB / 16) / FOOT, "kg/m"),
        # The same string as a stiffness: no g0, 0.5*0.27801385.../0.3048 N/m.
        ("0.5 ozf/ft", "stiffness", 0.5 * OZF / FOOT, "N/m"),
        ("0.5 ozf/ft", "force_per_length", 0.5 * OZF / FOOT, "N/m"),
        # 10 mph = 10*1609.344/3600 m/s = 4.4704 m/s.
        ("10 mph", "velocity", 4.4704, "m/s"),
        ("2 in", "length", 0.0508, "m"),
        # 18000 lbf/in = 18000*4.4482216152605/0.0254 N/m = 3152283.03... N/m.
        ("18000 lbf/in", "stiffness", 18000 * LBF / INCH, "N/m"),
        # 2 lbf*s/in = 2*4.4482216152605/0.0254 N*s/m = 350.25... N*s/m.
        ("2 lbf*s/in", "damping", 2 * LBF / INCH, "N*s/m"),
        ("5 kg*m^2", "inertia", 5.0, "kg*m^2"),
        ("5 kg*m**2", "inertia", 5.0, "kg*m^2"),
        ("30 deg", "angle", math.pi / 6, "rad"),
        ("400 mm", "length", 0.4, "m"),
        # 1500 rpm = 1500*2*pi/60 rad/s = 50*pi rad/s.
        ("1500 rpm", "angular_velocity", 50 * math.pi, "rad/s"),
        ("60 rpm", "angular_velocity", 2 * math.pi, "rad/s"),
        ("60 rpm", "frequency", 2 * math.pi, "rad/s"),
        # Hertz counts cycles: 1 Hz = 2*pi rad/s, 2 kHz = 4000*pi rad/s.
        ("1 Hz", "frequency", 2 * math.pi, "rad/s"),
        ("2 kHz", "angular_velocity", 4000 * math.pi, "rad/s"),
        ("3 1/s", "frequency", 3.0, "rad/s"),
        ("9.8 m/s^2", "acceleration", 9.8, "m/s^2"),
        ("3 lb", "mass", 3 * LB, "kg"),
        # 1 slug = 1 lbf*s^2/ft = 4.4482216152605/0.3048 kg.
        ("1 slug", "mass", LBF / FOOT, "kg"),
        ("2 kN", "force", 2000.0, "N"),
        ("-3 N", "force", -3.0, "N"),
        # 10 lbf*in = 10*4.4482216152605*0.0254 N*m.
        ("10 lbf*in", "torque", 10 * LBF * INCH, "N*m"),
        # 1 N*m/deg = 180/pi N*m/rad.
        ("1 N*m/deg", "rotational_stiffness", 180 / math.pi, "N*m/rad"),
        ("1 N*m", "rotational_stiffness", 1.0, "N*m/rad"),
        ("4 N*m*s/rad", "rotational_damping", 4.0, "N*m*s/rad"),
        ("250 ms", "time", 0.25, "s"),
        ("50 percent", "dimensionless", 0.5, ""),
        ("2 lbf/in", "linear_density", 2 * LB / INCH, "kg/m"),
        ("5 µm", "length", 5e-6, "m"),
        ("10 °", "angle", math.pi / 18, "rad"),
    ],
)
def test_conversions(text: str, role: str, expected: float, unit: str) -> None:
    result = to_si(text, role)
    assert result.value == pytest.approx(expected, rel=1e-12)
    assert result.unit == unit
    assert type(result.value) is float


def test_plain_numbers_are_already_si() -> None:
    assert to_si(5, "stiffness") == SIValue(5.0, "N/m")
    assert type(to_si(5, "stiffness").value) is float
    assert to_si(2.5, "mass") == SIValue(2.5, "kg")
    assert to_si("5e4", "stiffness") == SIValue(50000.0, "N/m")
    assert to_si(" -1.5E-3 ", "length") == SIValue(-0.0015, "m")
    assert to_si("0.3", "dimensionless") == SIValue(0.3, "")
    assert to_si(0.5, "angle") == SIValue(0.5, "rad")
    assert to_si("1/4", "length") == SIValue(0.25, "m")  # arithmetic, no unit


def test_any_role_converts_to_si_base_units() -> None:
    # 2500 lbf = 2500*4.4482216152605 N = 11120.554... kg*m/s^2.
    result = to_si("2500 lbf", "any")
    assert result.value == pytest.approx(2500 * LBF, rel=1e-12)
    assert result.unit == "kg*m/s^2"
    assert to_si("1500 rpm").value == pytest.approx(50 * math.pi, rel=1e-12)
    assert to_si("1500 rpm").unit == "rad/s"
    # 1 psi = 1 lbf/in^2 = 4.4482216152605/0.0254^2 Pa.
    psi = to_si("1 psi")
    assert psi.value == pytest.approx(LBF / INCH**2, rel=1e-12)
    assert psi.unit == "kg/(m*s^2)"
    assert to_si(3) == SIValue(3.0, "")


def test_si_value_is_frozen_with_slots() -> None:
    value = SIValue(1.0, "kg")
    with pytest.raises(dataclasses.FrozenInstanceError):
        value.value = 2.0  # type: ignore[misc]
    assert not hasattr(value, "__dict__")


# -- refusals ---------------------------------------------------------------


def test_mismatch_message_names_parameter_given_and_expected_units() -> None:
    with pytest.raises(UnitError) as info:
        to_si("2 in", "stiffness", name="k", context="systems/a.toml")
    assert str(info.value) == (
        "systems/a.toml: parameter 'k': unit 'in' (a length) does not fit a stiffness; expected N/m"
    )


@pytest.mark.parametrize(
    ("text", "role", "fragments"),
    [
        ("3 kg", "force", ["'kg'", "a mass", "a force", "expected N"]),
        ("1500 rpm", "velocity", ["'rpm'", "a frequency", "expected m/s"]),
        ("2 m/m", "stiffness", ["dimensionless", "expected N/m"]),
        ("30 deg", "dimensionless", ["'deg'", "an angle", "expected a plain number"]),
        ("7 rad", "dimensionless", ["an angle"]),
        ("5 m^3", "stiffness", ["a volume"]),
        ("1 lbf*in^2", "inertia", ["'lbf*in^2'", "expected kg*m^2"]),
        # A weight is a mass only for "mass" and "linear_density".
        ("2500 lbf", "inertia", ["a force"]),
        ("2 N/m", "mass", ["expected kg"]),
    ],
)
def test_dimension_mismatches(text: str, role: str, fragments: list[str]) -> None:
    with pytest.raises(UnitError, match=r"^f\.toml: parameter 'p': unit ") as info:
        to_si(text, role, name="p", context="f.toml")
    for fragment in fragments:
        assert fragment in str(info.value)


@pytest.mark.parametrize(
    ("value", "fragment"),
    [
        ("5 bananas", "unknown unit 'bananas'"),
        ("", "empty"),
        ("   ", "empty"),
        ("abc def", "unknown unit"),
        ("3 " + "m*" * 100 + "m", "too long"),
        ("9" * 201, "too long"),
        ("__import__('os').system('touch /tmp/x')", "not allowed"),
        ("2 kg__", "'__'"),
        ("exp(2) kg", "function call"),
        ("kg(2)", "function call"),
        ("2 kg; 3", "not allowed"),
        ("2 kg\n3", "not allowed"),
        ("5 (", "invalid syntax"),
        ("1 m^99", "too large"),
        ("9^9^9", "chained"),
        ("9**9**9", "chained"),
        ("((((9^12)^12)^12)^12)", "too large"),
        ("2 m^x", "plain number"),
        ("20 degC", "offset"),
        ("nan m", "not a finite number"),
        ("1e999 N", "not a finite number"),
        (float("inf"), "not a finite number"),
        (float("nan"), "not a finite number"),
        (True, "got bool"),
        ([1, 2], "got list"),
        (None, "got NoneType"),
    ],
)
def test_unreadable_values(value: object, fragment: str) -> None:
    with pytest.raises(UnitError, match=r"^f\.toml: parameter 'm': ") as info:
        to_si(value, "mass", name="m", context="f.toml")  # type: ignore[arg-type]
    assert fragment in str(info.value)


def test_unknown_role() -> None:
    with pytest.raises(UnitError, match="unknown role 'speed'"):
        to_si("3 m/s", "speed")


def test_unit_errors_are_value_errors() -> None:
    with pytest.raises(ModelError):
        to_si("2 in", "mass")
    with pytest.raises(ValueError, match="does not fit a mass"):
        to_si("2 in", "mass")


# -- display ----------------------------------------------------------------


def test_from_si_in_si_is_the_identity() -> None:
    assert from_si(2.0, "stiffness") == (2.0, "N/m")
    assert from_si(3, "mass", "SI") == (3.0, "kg")
    assert type(from_si(3, "mass")[0]) is float


@pytest.mark.parametrize(
    ("role", "si_value", "unit"),
    [
        ("force", LBF, "lbf"),
        ("mass", LB, "lb"),
        ("length", INCH, "in"),
        ("stiffness", LBF / INCH, "lbf/in"),
        ("force_per_length", LBF / INCH, "lbf/in"),
        ("damping", LBF / INCH, "lbf*s/in"),
        ("torque", LBF * INCH, "lbf*in"),
        ("rotational_stiffness", LBF * INCH, "lbf*in/rad"),
        ("rotational_damping", LBF * INCH, "lbf*in*s/rad"),
        ("inertia", LB * INCH**2, "lb*in^2"),
        ("velocity", INCH, "in/s"),
        ("acceleration", INCH, "in/s^2"),
        ("linear_density", LB / INCH, "lb/in"),
        ("angle", 1.0, "rad"),
        ("angular_velocity", 1.0, "rad/s"),
        ("frequency", 1.0, "rad/s"),
        ("time", 1.0, "s"),
        ("dimensionless", 1.0, ""),
    ],
)
def test_from_si_in_us_units(role: str, si_value: float, unit: str) -> None:
    # Each SI value is exactly one of the US display unit.
    value, shown = from_si(si_value, role, "US")
    assert shown == unit == US_UNITS[role]
    assert value == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("role", sorted(US_UNITS))
def test_us_display_round_trips(role: str) -> None:
    unit = US_UNITS[role]
    si = to_si(f"2.5 {unit}", role)
    value, shown = from_si(si.value, role, "US")
    assert (value, shown) == (pytest.approx(2.5, rel=1e-12), unit)


def test_from_si_refusals() -> None:
    with pytest.raises(UnitError, match="unknown unit system 'imperial'"):
        from_si(1.0, "force", "imperial")
    with pytest.raises(UnitError, match="role 'any'"):
        from_si(1.0, "any", "US")
    with pytest.raises(UnitError, match="role 'speed'"):
        from_si(1.0, "speed")


@pytest.mark.parametrize("role", [r for r, u in ROLES.items() if u])
def test_value_in_the_si_unit_skips_pint_with_the_same_result(role):
    from eomgen.model import units

    unit = ROLES[role]
    for number in ("25", "1e4", "0.1", "-3.5", "1.", ".5", "2E-3"):
        text = f"{number} {unit}"
        assert units._number_in_si_unit(text, role) is not None
        assert to_si(text, role) == units._convert(text, role, "")  # pint's answer
    for text in (f"5 k{unit}", f"5{unit}", f"{unit}", f"2 {unit}^2", f"x {unit}"):
        assert units._number_in_si_unit(text, role) is None
