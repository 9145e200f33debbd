"""The one lookup of a unit's role (``role_of``) and of a parameter's (``parameter_roles``)."""

from __future__ import annotations

import pytest
import sympy as sp

import eomgen as eg
from eomgen.cli.common import apply_settings
from eomgen.model.roles import parameter_roles
from eomgen.model.units import ROLES, role_of, to_si
from eomgen.numeric import bind, parameter_values
from eomgen.numeric.units import UNITS, unit_of_quantity

# written out here, not read from ROLES: the role a unit names, first of ROLES where shared
BY_SPELLING = {
    "kg": "mass",
    "kg*m^2": "inertia",
    "N/m": "stiffness",  # also force_per_length
    "N*m/rad": "rotational_stiffness",
    "N*s/m": "damping",
    "N*m*s/rad": "rotational_damping",
    "N": "force",
    "N*m": "torque",
    "m": "length",
    "rad": "angle",
    "s": "time",
    "m/s": "velocity",
    "rad/s": "angular_velocity",  # also frequency
    "m/s^2": "acceleration",
    "rad/s^2": "angular_acceleration",
    "kg/m": "linear_density",
}
# units in SI base units, as a role-less declaration stores them
BY_DIMENSION = {
    "kg/s^2": "stiffness",
    "kg/s": "damping",
    "kg*m/s^2": "force",
    "kg*m^2/s^2": "torque",
    "kg*m^2/(rad*s^2)": "rotational_stiffness",
    "1/s": None,  # no role: a rate without an angle
    "m^3": None,
    "": None,
    "furlong/fortnight": "velocity",  # pint knows it
    "no such unit": None,
}


@pytest.mark.parametrize(("unit", "role"), [*BY_SPELLING.items(), *BY_DIMENSION.items()])
def test_role_of_a_unit(unit, role):
    assert role_of(unit) == role


def test_every_role_unit_has_its_role_and_back():
    assert {u for u in ROLES.values() if u} == set(BY_SPELLING)
    for unit in ROLES.values():
        if unit:
            assert ROLES[role_of(unit)] == unit  # the role found has this very unit


def test_output_units_are_the_roles_units():
    expected = {
        "length": "m",
        "angle": "rad",
        "velocity": "m/s",
        "angular_velocity": "rad/s",
        "acceleration": "m/s^2",
        "angular_acceleration": "rad/s^2",
        "force": "N",
        "torque": "N*m",
    }
    assert dict(UNITS) == expected
    assert all(unit_of_quantity(q) == ROLES[q] == u for q, u in expected.items())
    assert unit_of_quantity("angular_acceleration") == "rad/s^2"
    assert unit_of_quantity("") == unit_of_quantity("no such quantity") == ""


def test_parameter_roles_from_use_then_from_unit():
    a, g = sp.Symbol("a", positive=True), sp.Symbol("g", positive=True)
    system = eg.System(
        "s",
        (
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", eg.GROUND), k=a**2),  # a: no role from this use
            eg.Damper("c", between=("x", eg.GROUND)),
        ),
        coordinates=(eg.Coordinate("x", gravity=sp.Integer(1)),),
        gravity=g,
        parameters=(eg.Parameter("a", unit="kg/s^2"), eg.Parameter("c", unit="N/m")),
    )
    # the use wins over a declared unit (c is a damping however declared)
    assert parameter_roles(system) == {
        "g": "acceleration",
        "m": "mass",
        "c": "damping",
        "a": "stiffness",  # from its unit, by dimension
    }


def test_every_route_reads_a_role_less_unit_by_its_dimension():
    # a parameter stored in SI base units: --set, System.values and bind all read
    # "3 lbf/in" as a stiffness (3 * 4.4482216152605 / 0.0254 N/m) and refuse a mass
    K = sp.Symbol("K", positive=True)
    system = eg.System(
        "s",
        (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND), k=2 * K)),
        parameters=(eg.Parameter("K", unit="kg/s^2", value=1.0), eg.Parameter("m", value=1.0)),
    )
    expected = 3 * 4.4482216152605 / 0.0254
    assert apply_settings(system, ["K=3 lbf/in"]).values()[K] == pytest.approx(expected, 1e-12)
    assert system.values({"K": "3 lbf/in"})[K] == pytest.approx(expected, 1e-12)
    assert parameter_values(system, {K: "3 lbf/in"})[K] == pytest.approx(expected, 1e-12)
    assert to_si("3 lbf/in", "stiffness").value == pytest.approx(expected, 1e-12)
    lin = eg.linearize(eg.derive(system).eom)
    bound = bind(lin, system, K="3 lbf/in")
    assert bound.K[0, 0] == pytest.approx(2 * expected, 1e-12)
    with pytest.raises(eg.EomgenError, match="does not fit a stiffness"):
        apply_settings(system, ["K=3 kg"])
    with pytest.raises(eg.UnitError, match="does not fit a stiffness"):
        bind(lin, system, K="3 kg")
