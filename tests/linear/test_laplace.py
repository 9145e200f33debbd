"""Closed-form responses (4.9, 4.10) against hand solutions, the ODE itself and scipy."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.linear import TransferFunction, linearize, transfer
from eomgen.linear.laplace import (
    first_order_response,
    laplace_solution,
    modal_terms,
    step_closed_form,
)
from eomgen.notation import s, t

m, c, k, J, b, tau = sp.symbols("m c k J b tau", positive=True)
CAR = {m: 500, k: 50000, c: 2000}  # 4.9 in SI


@pytest.fixture(scope="module")
def car_tf():
    car = eg.System(
        "car",
        (
            eg.Mass("m", at="z"),
            eg.Spring("k", between=("z", eg.GROUND)),
            eg.Damper("c", between=("z", eg.GROUND)),
            eg.Force("F", at="z"),
        ),
    )
    return transfer(linearize(eg.derive(car).eom), "F", "z")


def bound(tf, vals):
    """The transfer function with numbers substituted (by hand, independent of TransferFunction.subs)."""
    return TransferFunction(tf.num.xreplace(vals), tf.den.xreplace(vals), tf.input, tf.output)


def values_at(expr, times, subs=None):
    f = sp.lambdify(t, expr.subs(subs or {}), "numpy")
    return np.broadcast_to(np.asarray(f(times), dtype=float), times.shape)


def test_49a_underdamped_unit_step(car_tf):
    form = step_closed_form(bound(car_tf, CAR))
    assert [cs.label for cs in form.cases] == ["underdamped"]
    # by hand: sigma = c/2m = 2, wn = sqrt(k/m) = 10, wd = sqrt(wn^2 - sigma^2) = sqrt(96)
    # z = (1/k) [1 - e^{-sigma t} (cos wd t + sigma/wd sin wd t)]
    tt = np.linspace(0, 3, 301)
    wd = math.sqrt(96)
    hand = (1 - np.exp(-2 * tt) * (np.cos(wd * tt) + 2 / wd * np.sin(wd * tt))) / 5e4
    assert values_at(form.y, tt) == pytest.approx(hand, rel=1e-12, abs=1e-18)
    defs = {str(d.lhs): d.rhs for d in form.cases[0].definitions}
    assert (defs["omega_n"], defs["zeta"], defs["sigma"], defs["omega_d"]) == (
        10,
        sp.Rational(1, 5),
        2,
        4 * sp.sqrt(6),
    )


def test_49c_critical_damping(car_tf):
    c_crit = 2 * math.sqrt(500 * 50000)  # c^2 = 4 m k
    assert c_crit == 10000
    form = step_closed_form(bound(car_tf, {m: 500, k: 50000, c: 10000}))
    assert form.cases[0].label == "critically damped"
    tt = np.linspace(0, 2, 201)
    hand = (1 - np.exp(-10 * tt) * (1 + 10 * tt)) / 5e4  # wn = 10
    assert values_at(form.y, tt) == pytest.approx(hand, rel=1e-12, abs=1e-18)


def test_overdamped_numbers(car_tf):
    form = step_closed_form(bound(car_tf, {m: 500, k: 50000, c: 20000}))
    assert form.cases[0].label == "overdamped"
    r1, r2 = -20 + 10 * math.sqrt(3), -20 - 10 * math.sqrt(3)  # roots of s^2 + 40 s + 100
    tt = np.linspace(0, 2, 201)
    hand = (1 + (r2 * np.exp(r1 * tt) - r1 * np.exp(r2 * tt)) / (r1 - r2)) / 5e4
    assert values_at(form.y, tt) == pytest.approx(hand, rel=1e-12, abs=1e-18)


@pytest.mark.parametrize(
    ("label", "cval"), [("underdamped", 2000), ("critically damped", 10000), ("overdamped", 30000)]
)
def test_symbolic_cases_solve_the_ode(car_tf, label, cval):
    form = step_closed_form(car_tf, amplitude=sp.Symbol("A", positive=True))
    assert [cs.label for cs in form.cases] == ["underdamped", "critically damped", "overdamped"]
    case = form.case(label)
    vals = {m: 500, k: 50000, c: cval, sp.Symbol("A", positive=True): 3}
    assert bool(case.condition.subs(vals))
    y = case.y.subs(vals)
    residual = 500 * y.diff(t, 2) + cval * y.diff(t) + 50000 * y - 3  # m z'' + c z' + k z = A
    assert all(abs(float(residual.subs(t, x))) < 1e-9 for x in (0.05, 0.3, 1.1))
    assert abs(float(y.subs(t, 0))) < 1e-15
    assert abs(float(y.diff(t).subs(t, 0))) < 1e-12
    # the compact form agrees once its definitions are substituted
    compact = case.compact.subs({d.lhs: d.rhs for d in case.definitions}).subs(vals)
    assert abs(float((compact - y).subs(t, 0.37))) < 1e-15
    with pytest.raises(eg.ModelError, match="several forms"):
        _ = form.y


def test_49e_laplace_gives_the_same_response(car_tf):
    numeric = bound(car_tf, CAR)
    sol = laplace_solution(numeric)
    assert next(st.title for st in sol.steps) == "Input transform"
    assert sp.simplify(sol.y - step_closed_form(numeric).y) == 0
    # symbolic: sympy's oscillatory form equals the underdamped case
    sym = laplace_solution(car_tf)
    under = step_closed_form(car_tf).case("underdamped").y
    for x in (0.1, 0.7, 2.3):
        assert float((sym.y - under).subs(CAR).subs(t, x)) == pytest.approx(0, abs=1e-15)
    assert sym.steps[2].equations[0].rhs == sp.apart(1 / (s * (m * s**2 + c * s + k)), s)


def test_impulse_response(car_tf):
    sol = laplace_solution(bound(car_tf, CAR), input="impulse", amplitude=10)
    wd = math.sqrt(96)
    tt = np.linspace(0.01, 2, 50)
    hand = 10 * np.exp(-2 * tt) * np.sin(wd * tt) / (500 * wd)  # impulse of 1/(m s^2 + c s + k)
    assert values_at(sol.y, tt) == pytest.approx(hand, rel=1e-12)


def test_410_spin_up_and_down():
    Jv, bv, tv, t1 = 1e-3, 2e-3, 0.5, 2.5  # b = J / (0.5 s)
    form = first_order_response(1 / (J * s + b), tau, t1=sp.Symbol("t_1", positive=True))
    up, down = form.case("input applied"), form.case("input removed")
    assert sp.simplify(up.y - tau / b * (1 - sp.exp(-t * b / J))) == 0
    vals = {J: Jv, b: bv, tau: tv, sp.Symbol("t_1", positive=True): t1}
    w1 = tv / bv * (1 - math.exp(-t1 * bv / Jv))
    for x in (2.6, 3.0, 5.0):
        assert float(down.y.subs(vals).subs(t, x)) == pytest.approx(
            w1 * math.exp(-(x - t1) * bv / Jv), rel=1e-12
        )
    assert {str(d.lhs): d.rhs for d in up.definitions}["T"] == J / b
    assert bool(down.condition.subs(vals).subs(t, 3.0))
    assert not bool(up.condition.subs(vals).subs(t, 3.0))
    with pytest.raises(eg.ModelError, match="first_order_response"):
        first_order_response(1 / (m * s**2 + k))


def test_first_order_step_and_laplace_agree():
    form = step_closed_form(1 / (J * s + b), tau)
    assert form.cases[0].label == "first order"
    assert sp.simplify(laplace_solution(1 / (J * s + b), amplitude=tau).y - form.y) == 0


def test_modal_terms_match_scipy_for_two_masses():
    from scipy import signal

    from eomgen.numeric.bind import bind

    two = eg.System(
        "two",
        (
            eg.Mass("m1", at="x1"),
            eg.Mass("m2", at="x2"),
            eg.Spring("k1", between=(eg.GROUND, "x1")),
            eg.Damper("b1", between=(eg.GROUND, "x1")),
            eg.Spring("k2", between=("x1", "x2")),
            eg.Damper("b2", between=("x1", "x2")),
            eg.Force("F", at="x1"),
        ),
    )
    H = transfer(linearize(eg.derive(two).eom), "F", "x2")
    Hn = bind(H, m1=1.0, m2=2.0, k1=100.0, k2=50.0, b1=1.0, b2=0.5)
    r = modal_terms(Hn, "step", amplitude=2.0)
    # by hand: H = (b2 s + k2) / [(m1 s^2 + (b1 + b2) s + k1 + k2)(m2 s^2 + b2 s + k2) - (b2 s + k2)^2]
    num = [0.5, 50.0]
    den = np.polysub(
        np.polymul([1.0, 1.5, 150.0], [2.0, 0.5, 50.0]), np.polymul([0.5, 50.0], [0.5, 50.0])
    )
    tt = np.linspace(0, 10, 400)
    _, ys = signal.step((num, den), T=tt)
    assert r.evaluate(tt) == pytest.approx(2 * ys, abs=1e-9 * np.abs(ys).max())
    assert values_at(r.expr, tt) == pytest.approx(r.evaluate(tt), abs=1e-12)
    assert (
        sum(1 if term.pole.imag == 0 else 2 for term in r.terms) == 5
    )  # four poles and the step's pole at 0


def test_modal_terms_repeated_pole_and_impulse():
    H = SimpleNamespace(zeros=np.array([]), poles=np.array([-1.0, -1.0]), gain=1.0)
    tt = np.linspace(0, 5, 51)
    assert modal_terms(H).evaluate(tt) == pytest.approx(
        1 - np.exp(-tt) * (1 + tt), abs=1e-9
    )  # 1/(s (s+1)^2)
    G = SimpleNamespace(
        zeros=np.array([-3.0]), poles=np.array([-1.0]), gain=2.0
    )  # 2 (s + 3)/(s + 1) = 2 + 4/(s + 1)
    imp = modal_terms(G, "impulse")
    assert imp.direct == 2.0
    assert imp.evaluate(tt) == pytest.approx(4 * np.exp(-tt), rel=1e-12)


def test_refusals():
    with pytest.raises(eg.ModelError, match="first- and second-order"):
        step_closed_form(1 / (s**3 + 2 * s**2 + 2 * s + 1))
    with pytest.raises(eg.ModelError, match="pole at s = 0"):
        step_closed_form(1 / (s * (s + 1)))
    with pytest.raises(eg.ModelError, match="input must be"):
        laplace_solution(1 / (s + 1), input="ramp")
    # a pole at s = 0 is fine for the Laplace route: 1/(s (s + 1)) step -> t - 1 + e^{-t}
    assert sp.simplify(laplace_solution(1 / (s * (s + 1))).y - (t - 1 + sp.exp(-t))) == 0
