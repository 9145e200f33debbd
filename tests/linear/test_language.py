"""The output language read once (:func:`parse_output`), given meaning by two routes.

Every spec runs through the symbolic route (:func:`eomgen.output`: a linear map of
q, q', q'', u) and through :func:`eomgen.simulate`, and both are compared with the
value worked by hand from the element laws, at the simulation's own states.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.errors import ModelError
from eomgen.linear.language import ElementForce, Engaged, Motion, Reaction, parse_output
from eomgen.model import Domain
from eomgen.numeric.units import unit_of_quantity

# two masses: k1 from x1 to the ground, k from x1 to x2, c from the ground to x2, F on x1
V2 = {"m1": 1.0, "m2": 2.0, "k1": 4.0, "k": 6.0, "c": 0.8}
F = 1.5


def two_mass() -> eg.System:
    return eg.System(
        "two",
        (
            eg.Mass("m1", at="x1"),
            eg.Mass("m2", at="x2"),
            eg.Spring("k1", between=("x1", eg.GROUND)),
            eg.Spring("k", between=("x1", "x2")),
            eg.Damper("c", between=(eg.GROUND, "x2")),
            eg.Force("F", at="x1"),
        ),
    )


def _accelerations(x1, x2, v1, v2):
    # Newton by hand: m1 x1'' = F - k1 x1 + k (x2 - x1); m2 x2'' = -k (x2 - x1) - c x2'
    a1 = (F - V2["k1"] * x1 + V2["k"] * (x2 - x1)) / V2["m1"]
    a2 = (-V2["k"] * (x2 - x1) - V2["c"] * v2) / V2["m2"]
    return a1, a2


# spec -> (hand formula of (x1, x2, v1, v2, a1, a2), SI unit)
TWO_MASS_SPECS = {
    "x1": (lambda x1, x2, v1, v2, a1, a2: x1, "m"),
    "(x2)": (lambda x1, x2, v1, v2, a1, a2: x2, "m"),
    "position(x2)": (lambda x1, x2, v1, v2, a1, a2: x2, "m"),
    "velocity(x1)": (lambda x1, x2, v1, v2, a1, a2: v1, "m/s"),
    "acceleration(x2)": (lambda x1, x2, v1, v2, a1, a2: a2, "m/s^2"),
    "x2 - x1": (lambda x1, x2, v1, v2, a1, a2: x2 - x1, "m"),
    "-x2": (lambda x1, x2, v1, v2, a1, a2: -x2, "m"),
    "-2 * x1": (lambda x1, x2, v1, v2, a1, a2: -2 * x1, "m"),
    "2 * (x2 - x1)": (lambda x1, x2, v1, v2, a1, a2: 2 * (x2 - x1), "m"),
    "-(2 * x1 + x2)": (lambda x1, x2, v1, v2, a1, a2: -(2 * x1 + x2), "m"),
    # tension: positive when the element is stretched (second end beyond the first)
    "force(k)": (lambda x1, x2, v1, v2, a1, a2: V2["k"] * (x2 - x1), "N"),
    "force(k1)": (lambda x1, x2, v1, v2, a1, a2: -V2["k1"] * x1, "N"),
    "force(c)": (lambda x1, x2, v1, v2, a1, a2: V2["c"] * v2, "N"),
    "force(k) + force(c)": (lambda x1, x2, v1, v2, a1, a2: V2["k"] * (x2 - x1) + V2["c"] * v2, "N"),
    "0.25 * force(k1) - force(c)": (
        lambda x1, x2, v1, v2, a1, a2: -0.25 * V2["k1"] * x1 - V2["c"] * v2,
        "N",
    ),
    # what the grounded elements exert on the ground, + along x: k1 x1 + c x2'
    "reaction()": (lambda x1, x2, v1, v2, a1, a2: V2["k1"] * x1 + V2["c"] * v2, "N"),
    # quantities differ: no unit
    "x1 + velocity(x1)": (lambda x1, x2, v1, v2, a1, a2: x1 + v1, ""),
    "2 * x1 - 0.5 * velocity(x2)": (lambda x1, x2, v1, v2, a1, a2: 2 * x1 - 0.5 * v2, ""),
}


def _linear_route(lin, spec, q, v, a, u):
    """The symbolic output evaluated with numbers: c_q q + c_v q' + c_a q'' + d0 u (inputs constant)."""
    y = eg.output(lin, spec)
    vals = {x: V2[x.name] for x in lin.M.free_symbols | lin.K.free_symbols | lin.C.free_symbols}

    def num(coefficients):
        return np.array([float(sp.sympify(c).xreplace(vals)) for c in coefficients])

    value = num(y.cq) @ q + num(y.cv) @ v + num(y.ca) @ a + num(y.d0) @ u
    return value, unit_of_quantity(y.quantity)


def test_every_spec_means_the_same_in_both_routes_and_by_hand():
    system = two_mass()
    specs = list(TWO_MASS_SPECS)
    sim = eg.simulate(
        system,
        3.0,
        values=V2,
        inputs={"F": F},
        x0={"x1": 0.2, "velocity(x2)": -0.3},
        outputs=specs,
        points=61,
    )
    lin = eg.linearize(eg.derive(system).eom)
    assert [str(u.func.__name__) for u in lin.inputs] == ["F"]
    rows = {label: i for i, label in enumerate(sim.state_labels)}
    x1, x2 = sim.x[rows["x1"]], sim.x[rows["x2"]]
    v1, v2 = sim.x[rows["velocity(x1)"]], sim.x[rows["velocity(x2)"]]
    a1, a2 = _accelerations(x1, x2, v1, v2)
    q, v, a = np.array([x1, x2]), np.array([v1, v2]), np.array([a1, a2])
    u = np.full((1, sim.t.size), F)
    assert [str(lin_q.func.__name__) for lin_q in lin.q] == ["x1", "x2"]
    for i, spec in enumerate(specs):
        hand, unit = TWO_MASS_SPECS[spec]
        expected = hand(x1, x2, v1, v2, a1, a2)
        symbolic, symbolic_unit = _linear_route(lin, spec, q, v, a, u)
        assert sim.labels[i] == spec.strip()
        assert sim.units[i] == symbolic_unit == unit, spec
        np.testing.assert_allclose(sim.y[i], expected, rtol=1e-7, atol=1e-9, err_msg=spec)
        np.testing.assert_allclose(symbolic, expected, rtol=1e-9, atol=1e-12, err_msg=spec)


def test_reaction_carries_the_load_to_the_ground_at_rest():
    # a constant force F held at equilibrium: the ground takes F, k1 x1 = F, x2 = x1
    lin = eg.linearize(eg.derive(two_mass()).eom)
    H = {spec: eg.transfer(lin, "F", spec) for spec in ("reaction()", "x1", "x2 - x1")}
    s = eg.s
    assert sp.simplify(H["reaction()"].expr.subs(s, 0)) == 1
    assert sp.simplify(H["x1"].expr.subs(s, 0) - 1 / sp.Symbol("k1", positive=True)) == 0
    assert sp.simplify(H["x2 - x1"].expr.subs(s, 0)) == 0


def rotor() -> eg.System:
    return eg.System(
        "rotor",
        (
            eg.Inertia("J", at="theta"),
            eg.TorsionalSpring("kt", between=("theta", eg.GROUND)),
            eg.RotationalDamper("b", between=(eg.GROUND, "theta")),
            eg.Torque("T", at="theta"),
        ),
        coordinates=(eg.Coordinate("theta", kind=Domain.ROTATIONAL, velocity="omega"),),
    )


def test_rotational_specs_agree_with_units_of_angles_and_torques():
    vals, torque = {"J": 0.5, "kt": 8.0, "b": 0.4}, 2.0
    specs = {
        "theta": ("rad", lambda th, w: th),
        "omega": ("rad/s", lambda th, w: w),
        "velocity(theta)": ("rad/s", lambda th, w: w),
        "acceleration(theta)": ("rad/s^2", lambda th, w: (torque - 8.0 * th - 0.4 * w) / 0.5),
        "force(kt)": ("N*m", lambda th, w: -8.0 * th),
        "force(b)": ("N*m", lambda th, w: 0.4 * w),
        "reaction()": ("N*m", lambda th, w: 8.0 * th + 0.4 * w),
        "2 * omega - theta": ("", lambda th, w: 2 * w - th),
    }
    system = rotor()
    sim = eg.simulate(
        system, 2.0, values=vals, inputs={"T": torque}, outputs=list(specs), points=41
    )
    lin = eg.linearize(eg.derive(system).eom)
    th, w = sim.x[0], sim.x[1]
    for i, (spec, (unit, hand)) in enumerate(specs.items()):
        y = eg.output(lin, spec)
        assert sim.units[i] == unit_of_quantity(y.quantity) == unit, spec
        np.testing.assert_allclose(sim.y[i], hand(th, w), rtol=1e-7, atol=1e-9, err_msg=spec)
    assert eg.output(lin, "reaction()").label == "torque on the ground"
    assert eg.output(lin, "force(b)").label == "torque in b"


def test_the_parse_names_terms_factors_labels_and_quantities():
    system = two_mass()
    spec = parse_output(system, " 0.1 * force(k) - 3 * reaction() + velocity(x2) ")
    assert spec.text == "0.1 * force(k) - 3 * reaction() + velocity(x2)"
    assert spec.terms == (
        (sp.Rational(1, 10), ElementForce("k")),  # the factor as written, exactly
        (-3, Reaction()),
        (1, Motion("x2", 1)),
    )
    assert spec.quantity == ""
    assert parse_output(system, "velocity(x1)").label == "velocity of x1"
    assert parse_output(system, "force(k1)").label == "force in k1"
    assert parse_output(system, "reaction()").label == "force on the ground"
    assert parse_output(system, "x2 - x1").label == "x2 - x1"
    cord = eg.System("c", (eg.Mass("m", at="y"), eg.Cord("rope", between=(eg.GROUND, "y"))))
    assert parse_output(cord, "engaged(rope)").terms == ((1, Engaged("rope")),)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("z", "'z' is not a coordinate or a velocity name (coordinates: x1, x2)"),
        ("velocity(k)", "'k' is not a coordinate (coordinates: x1, x2)"),
        ("force(m1)", "'m1' is not a spring, damper, cord or contact (those of 'two': k1, k, c)"),
        ("force(nothing)", "'nothing' is not a spring, damper"),
        ("engaged(k)", "'k' is not a cord or contact (those of 'two': none)"),
        ("x1.__class__", "not understood"),
        ("__import__('os')", "not understood"),
        ("x1 * 2", "not understood"),
        ("x1 / 2", "not understood"),
        ("True * x1", "not understood"),
        ("1e999 * x1", "not understood"),
        ("velocity(x1, x2)", "not understood"),
        ("x1 +", "not understood"),
        ("", "not understood"),
        ("x" * 201, "expected a short string"),
    ],
)
def test_bad_specs_are_one_line_errors_in_both_routes(spec, message):
    system = two_mass()
    lin = eg.linearize(eg.derive(system).eom)
    for route in (
        lambda: parse_output(system, spec),
        lambda: eg.output(lin, spec),
        lambda: eg.simulate(system, 0.1, values=V2, outputs=[spec], points=3),
    ):
        with pytest.raises(ModelError) as err:
            route()
        text = str(err.value)
        assert "\n" not in text
        assert text.startswith("output ")
        assert message in text


def test_engaged_is_a_simulation_output_only():
    drop = eg.System(
        "drop",
        (eg.Mass("m", at="x"), eg.Contact("pad", between=("x", eg.GROUND), gap=sp.Integer(1))),
        coordinates=(eg.Coordinate("x", positive="down", gravity=sp.Integer(1)),),
        gravity=sp.Integer(10),
    )
    sim = eg.simulate(drop, 1.0, values={"m": 1, "pad": 1000}, outputs=["engaged(pad)"])
    # free fall from rest with g = 10: the gap of 1 m closes at t = sqrt(2/10)
    closed = sim.t[sim.output("engaged(pad)") > 0.5]
    assert closed[0] == pytest.approx(np.sqrt(0.2), abs=1e-6)
    assert sim.units == ("",)
    lin = eg.linearize(eg.derive(drop).eom, eg.equilibrium(eg.derive(drop).eom))
    with pytest.raises(ModelError, match=r"engaged\(\) is the state of a one-sided element"):
        eg.output(lin, "engaged(pad)")


def test_reaction_needs_an_element_on_the_ground():
    free = eg.System("free", (eg.Mass("m", at="x"), eg.Force("F", at="x")))
    lin = eg.linearize(eg.derive(free).eom)
    for route in (
        lambda: eg.output(lin, "reaction()"),
        lambda: eg.simulate(free, 0.1, values={"m": 1}, outputs=["reaction()"], points=3),
    ):
        with pytest.raises(ModelError, match="no spring or damper is attached to the ground"):
            route()
