"""Binding parameter values: SI conversion, every missing name reported, numeric forms.

Expected numbers are worked by hand here (1/(m s^2 + c s + k), the 4.18
equations written out) or converted with the standard factors
(1 lbf = 4.4482216152605 N, g0 = 9.80665 m/s^2).
"""

from __future__ import annotations

import re

import numpy as np
import pint
import pytest
import sympy as sp

import eomgen as eg
from eomgen.errors import ModelError, UnboundParameterError, UnitError
from eomgen.linear import StateSpace, TransferFunction, linearize, state_space, transfer
from eomgen.notation import s
from eomgen.numeric import (
    BoundEOM,
    BoundLinearModel,
    BoundStateSpace,
    BoundTransferFunction,
    bind,
    parameter_values,
)

G = eg.GROUND
LBF = 4.4482216152605
G0 = 9.80665


@pytest.fixture
def car() -> eg.System:
    return eg.System(
        "car",
        (
            eg.Mass("m", at="z"),
            eg.Spring("k", between=("z", G)),
            eg.Damper("c", between=("z", G)),
            eg.Force("F", at="z"),
        ),
        parameters=(
            eg.Parameter("m", unit="kg", value=500.0),
            eg.Parameter("k", unit="N/m", value=5e4),
            eg.Parameter("c", unit="N*s/m", value=2e3),
        ),
    )


@pytest.fixture
def car_lin(car):
    return linearize(eg.derive(car).eom)


def test_parameter_values_declared_and_overridden(car):
    m, k = sp.Symbol("m", positive=True), sp.Symbol("k", positive=True)
    vals = parameter_values(car, {"k": "18000 lbf/in", m: pint.UnitRegistry().Quantity(2, "tonne")})
    assert vals[k] == pytest.approx(18000 * LBF / 0.0254, rel=1e-12)
    assert vals[m] == pytest.approx(2000.0, rel=1e-12)
    assert vals[sp.Symbol("c", positive=True)] == 2e3


def test_a_weight_given_for_a_mass_is_divided_by_g0(car):
    vals = parameter_values(car, {"m": "2500 lbf"})
    assert vals[sp.Symbol("m", positive=True)] == pytest.approx(2500 * LBF / G0, rel=1e-12)


def test_a_unit_that_does_not_fit_is_refused(car):
    with pytest.raises(UnitError, match="stiffness"):
        parameter_values(car, {"k": "3 kg"})


def test_bound_transfer_function_numbers(car_lin):
    H = bind(transfer(car_lin, "F", "z"), m="500 kg", k="5e4 N/m", c=2e3)
    assert isinstance(H, BoundTransferFunction)
    # 1/(m s^2 + c s + k) with a monic denominator: (1/m) / (s^2 + (c/m) s + k/m)
    np.testing.assert_allclose(H.den, [1.0, 4.0, 100.0], rtol=1e-15)
    np.testing.assert_allclose(H.num, [1 / 500], rtol=1e-15)
    w = np.array([0.5, 9.0, 10.0, 37.0])
    np.testing.assert_allclose(H.evaluate(1j * w), 1 / (5e4 - 500 * w**2 + 2e3j * w), rtol=1e-14)
    assert H.unit == "m"
    assert H.input == "F"
    assert H.output == "z"
    assert dict(H.values) == {"m": 500.0, "k": 5e4, "c": 2e3}


def test_keys_may_be_symbols_and_values_sympy_numbers(car_lin):
    m, k, _c = sp.symbols("m k c", positive=True)
    H = bind(
        transfer(car_lin, "F", "z"), {m: sp.Integer(500), k: sp.Float(5e4)}, c=sp.Rational(2000)
    )
    np.testing.assert_allclose(H.den, [1.0, 4.0, 100.0], rtol=1e-15)


def test_every_missing_name_is_listed():
    s2 = eg.System(
        "4.18",
        (
            eg.Mass("m1", at="x1"),
            eg.Mass("m2", at="x2"),
            eg.Spring("k1", between=(G, "x1")),
            eg.Damper("b1", between=(G, "x1")),
            eg.Spring("k2", between=("x1", "x2")),
            eg.Damper("b2", between=("x1", "x2")),
            eg.Force("F", at="x1"),
        ),
    )
    lin = linearize(eg.derive(s2).eom)
    H = transfer(lin, "F", "x2")
    with pytest.raises(UnboundParameterError) as err:
        bind(H, m1=25, typo=3)
    msg = str(err.value)
    listed = re.search(r"no value for ([\w, ]+?) \(", msg).group(1).split(", ")
    assert listed == ["b1", "b2", "k1", "k2", "m2"]
    assert "given but not used: typo" in msg
    for obj in (lin, state_space(lin, outputs=["x1"]), eg.derive(s2).eom):
        with pytest.raises(UnboundParameterError, match="b1, b2, k1, k2, m1, m2"):
            bind(obj)


def test_partial_binding_keeps_the_rest_symbolic(car_lin):
    H = transfer(car_lin, "F", "z")
    part = bind(H, m=500, k=5e4, partial=True)
    c = sp.Symbol("c", positive=True)
    assert isinstance(part, TransferFunction)
    assert sp.simplify(part.expr - 1 / (500 * s**2 + c * s + 50000)) == 0
    assert isinstance(bind(H, m=500, k=5e4, c=1, partial=True), BoundTransferFunction)


def test_linear_model_starts_from_the_declared_values(car_lin):
    b = bind(car_lin)
    assert isinstance(b, BoundLinearModel)
    assert (b.M.item(), b.C.item(), b.K.item()) == (500.0, 2e3, 5e4)
    assert bind(car_lin, c=1e4).C.item() == 1e4


def test_numeric_state_space_agrees_with_the_symbolic_one():
    s2 = eg.System(
        "4.18",
        (
            eg.Mass("m1", at="x1"),
            eg.Mass("m2", at="x2"),
            eg.Spring("k1", between=(G, "x1")),
            eg.Damper("b1", between=(G, "x1")),
            eg.Spring("k2", between=("x1", "x2")),
            eg.Damper("b2", between=("x1", "x2")),
            eg.Force("F", at="x1"),
        ),
    )
    lin = linearize(eg.derive(s2).eom)
    vals = {"m1": 25, "m2": 1, "k1": 100, "k2": 1e4, "b1": 1, "b2": 1}
    outs = ["x1", "x2", "velocity(x1)", "acceleration(x2)", "force(k2)", "x2 - x1"]
    fast = bind(lin, vals).state_space(outputs=outs)
    slow = bind(state_space(lin, outputs=outs), s2, **vals)  # the system tells lengths from angles
    for X, Y in zip(
        (fast.A, fast.B, fast.C, fast.D), (slow.A, slow.B, slow.C, slow.D), strict=True
    ):
        np.testing.assert_allclose(X, Y, rtol=1e-13, atol=1e-13)
    assert fast.units == ("m", "m", "m/s", "m/s^2", "N", "m")
    # by hand: the acceleration of m2 is (k2 (x1 - x2) + b2 (v1 - v2)) / m2
    np.testing.assert_allclose(fast.C[3], [1e4, -1e4, 1, -1], rtol=1e-15)
    assert slow.units[:2] == ("m", "m")
    assert slow.units[4] == "N"


def test_massless_node_goes_through_the_symbolic_state_space():
    # M x'' = F - K (x - y),  K (x - y) = C y'  (a spring in series with a damper)
    series = eg.System(
        "series",
        (
            eg.Mass("M", at="x"),
            eg.Force("F", at="x"),
            eg.Spring("K", between=("x", "y")),
            eg.Damper("C", between=("y", G)),
        ),
    )
    ss = bind(linearize(eg.derive(series).eom), M=2.0, K=8.0, C=4.0).state_space(outputs=["x"])
    assert ss.n_states == 3
    # characteristic polynomial: M C s^3 + M K s^2 + C K s  ->  s (s^2 + 2 s + 4) after dividing by M C
    np.testing.assert_allclose(np.poly(ss.A), [1, 2, 4, 0], atol=1e-12)


def test_rotational_units():
    disk = eg.System(
        "disk",
        (
            eg.Inertia("J", at="theta"),
            eg.Torque("tau", at="theta"),
            eg.RotationalDamper("b", between=("theta", G)),
        ),
        coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),),
    )
    lin = linearize(eg.derive(disk).eom)
    ss = bind(lin, J=1e-3, b=2e-3).state_space(outputs=["theta", "omega", "force(b)"])
    assert ss.units == ("rad", "rad/s", "N*m")
    assert bind(state_space(lin, outputs=["omega"]), disk, J=1e-3, b=2e-3).units == ("rad/s",)
    assert bind(transfer(lin, "tau", "omega"), J=1e-3, b=2e-3).unit == "rad/s"


def test_rebinding_a_bound_model_updates_its_values(car_lin):
    H = bind(transfer(car_lin, "F", "z"), m=500, k=5e4, c=2e3)
    crit = bind(H, c=1e4)
    np.testing.assert_allclose(crit.den, [1.0, 20.0, 100.0], rtol=1e-15)
    # the double pole -omega_n = -10 is found to full precision (numpy.roots gives ~1e-7)
    np.testing.assert_allclose(crit.poles, [-10, -10], atol=1e-13)
    again = bind(bind(car_lin).state_space(outputs=["z"]).source, c=1e4)
    assert again.C.item() == 1e4


def test_bound_eom_has_no_parameters_left(car):
    b = bind(eg.derive(car).eom)
    assert isinstance(b, BoundEOM)
    assert not b.eom.forcing.free_symbols - {eg.t}


def test_from_coefficients_cancels_common_factors():
    H = BoundTransferFunction.from_coefficients([1, 1], [1, 3, 2])  # (s + 1)/((s + 1)(s + 2))
    np.testing.assert_allclose(H.den, [1, 2])
    np.testing.assert_allclose(H.num, [1])
    assert H.dc_gain() == 0.5
    assert BoundTransferFunction.from_coefficients([1], [1, 1, 0]).dc_gain() == np.inf


def test_bound_state_space_checks_shapes_and_names_defaults():
    ss = BoundStateSpace([[0, 1], [-1, -1]], [[0], [1]], [[1, 0]], [[0]])
    assert (ss.states, ss.inputs, ss.outputs, ss.units) == (("x0", "x1"), ("u0",), ("y0",), ("",))
    assert not ss.A.flags.writeable
    with pytest.raises(ModelError, match="shapes"):
        BoundStateSpace([[0, 1], [-1, -1]], [[0], [1]], [[1, 0, 0]], [[0]])
    with pytest.raises(ModelError, match="no output 'z'"):
        ss.output_index("z")


def test_bind_refuses_other_objects():
    with pytest.raises(TypeError, match="bind"):
        bind(3.0)


def test_symbolic_state_space_with_values_matches_hand_matrices(car):
    ss = bind(state_space(linearize(eg.derive(car).eom), outputs=["z"]), car)
    assert isinstance(ss, BoundStateSpace)
    assert isinstance(ss.source, StateSpace)
    np.testing.assert_allclose(ss.A, [[0, 1], [-100, -4]], rtol=1e-15)
    np.testing.assert_allclose(ss.B, [[0], [1 / 500]], rtol=1e-15)
