"""Velocity sources: how a velocity-driven node's position is carried (issue 9, defects 1 and 2).

The position ``w`` of a node driven at the velocity ``v`` is the integral of
``v`` from rest: ``w = v/s`` in a transfer function, an integrator state
``w' = v`` in the state space, a state of the simulation. Every expected value
below is worked by hand from Newton's law in the comment above it; the state
space is checked against it through ``C (sI - A)^-1 B + D``.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.linear import linearize, state_space, transfer
from eomgen.notation import s

G = eg.GROUND
m, k, c, J, l1, l2 = sp.symbols("m k c J l1 l2", positive=True)


def lin_of(*elements: object) -> eg.LinearModel:
    return linearize(eg.derive(eg.System("v", elements=elements)).eom)


def ss_tf(ss: eg.StateSpace) -> sp.Matrix:
    """C (sI - A)^-1 B + D, worked independently of the realization code."""
    n = ss.A.shape[0]
    if n == 0:
        return sp.Matrix(ss.D)
    return (sp.Matrix(ss.C) * (s * sp.eye(n) - sp.Matrix(ss.A)).LUsolve(sp.Matrix(ss.B))) + ss.D


def same(a: sp.Expr, b: sp.Expr) -> bool:
    return sp.cancel(sp.together(a - b)) == 0


# Spring k from the velocity-driven node b to a mass m at x (defect 1's minimal case):
# m x'' = k (b - x)  =>  x = k/(m s^2 + k) b,  b = V/s.
# x - b = (k - m s^2 - k)/(m s^2 + k) V/s = -m s/(m s^2 + k) V.
# The tension of k (positive pulling its ends together) is k (x - b) = -k m s/(m s^2 + k) V.
SPRING_TO_SOURCE = {
    "force(k)": -k * m * s / (m * s**2 + k),
    "x - b": -m * s / (m * s**2 + k),
    "b": 1 / s,
    "velocity(b)": sp.Integer(1),
    "x": k / (s * (m * s**2 + k)),
    "velocity(x)": k / (m * s**2 + k),
}


def test_spring_on_a_velocity_source_transfer_and_state_space_agree_with_hand_answers():
    lin = lin_of(
        eg.Motion("V", at="b", kind="velocity"),
        eg.Spring("k", between=("b", "x")),
        eg.Mass("m", at="x"),
    )
    ss = state_space(lin, outputs=list(SPRING_TO_SOURCE))
    H = ss_tf(ss)
    for r, (spec, expected) in enumerate(SPRING_TO_SOURCE.items()):
        assert same(transfer(lin, "V", spec).expr, expected), spec
        assert same(H[r, 0], expected), spec
    assert ss.inputs == ("V",)


@pytest.mark.parametrize("tie", ["cable", "lever_between", "lever_end", "pulley"])
def test_nodes_tied_to_the_source_by_a_transformer(tie):
    # The spring now hangs from y, tied to the driven node b: y = r b with
    # r = 1 (cable), -l2/l1 (lever, pivot between the ends), +l2/l1 (pivot at an end),
    # 1/2 (y the centre of a pulley whose rope runs from b to the ground: y = (b + 0)/2).
    # m x'' = k (y - x) => x = k/(m s^2 + k) y; y = r V/s.
    # force(k) = k (x - y) = -k m s/(m s^2 + k) r V;  x - b = (k r/(m s^2 + k) - 1) V/s.
    tr, r = {
        "cable": (eg.Cable("rope", between=("b", "y")), sp.Integer(1)),
        "lever_between": (eg.Lever("bar", between=("b", "y"), l1=l1, l2=l2), -l2 / l1),
        "lever_end": (eg.Lever("bar", between=("b", "y"), l1=l1, l2=l2, pivot="end"), l2 / l1),
        "pulley": (eg.Pulley("P", center="y", ends=("b", G)), sp.Rational(1, 2)),
    }[tie]
    lin = lin_of(
        eg.Motion("V", at="b", kind="velocity"),
        tr,
        eg.Spring("k", between=("y", "x")),
        eg.Mass("m", at="x"),
    )
    expected = {
        "force(k)": -k * m * s * r / (m * s**2 + k),
        "x - b": (k * r / (m * s**2 + k) - 1) / s,
        "y": r / s,
        "x - y": -m * s * r / (m * s**2 + k),
    }
    H = ss_tf(state_space(lin, outputs=list(expected)))
    for row, (spec, value) in enumerate(expected.items()):
        assert same(transfer(lin, "V", spec).expr, value), spec
        assert same(H[row, 0], value), spec


# Defect 2: b is touched by a damper only. m x'' = c (b' - x') - k x, b' = v:
# x = c/(m s^2 + c s + k) v;  b = v/s;
# x - b = (c s - m s^2 - c s - k)/(s (m s^2 + c s + k)) v = -(m s^2 + k)/(s (m s^2 + c s + k)) v.
DAMPER_TO_SOURCE = {
    "b": 1 / s,
    "x - b": -(m * s**2 + k) / (s * (m * s**2 + c * s + k)),
    "x": c / (m * s**2 + c * s + k),
    "force(c)": c * (c * s / (m * s**2 + c * s + k) - 1),  # c (x' - b') = c (s x - v)
}


def test_a_node_driven_at_a_velocity_through_dampers_keeps_its_position():
    lin = lin_of(
        eg.Motion("v", at="b", kind="velocity"),
        eg.Damper("c", between=("b", "x")),
        eg.Mass("m", at="x"),
        eg.Spring("k", between=("x", G)),
    )
    ss = state_space(lin, outputs=list(DAMPER_TO_SOURCE))
    H = ss_tf(ss)
    for r, (spec, expected) in enumerate(DAMPER_TO_SOURCE.items()):
        assert same(transfer(lin, "v", spec).expr, expected), spec
        assert same(H[r, 0], expected), spec
    # b is carried as a state only because an output asks for it
    assert "b" in ss.state_labels
    assert "b" not in state_space(lin, outputs=["x"]).state_labels


def _p419():
    system = eg.load("systems/4.19_propeller_shaft.toml")
    values = {p.name: float(p.value) for p in system.parameters if p.value is not None}
    return system, linearize(eg.derive(system).eom), values


def test_419_shaft_torque_symbolic():
    # J theta'' = -k (theta - phi) - c (theta' - Omega), phi' = Omega:
    # phi = Omega/s, theta = (c s + k)/(J s^2 + c s + k) phi,
    # theta - phi = -J s^2/(J s^2 + c s + k) * Omega/s = -J s/(J s^2 + c s + k) Omega.
    _, lin, _ = _p419()
    Js, ks, cs = sp.symbols("J k c", positive=True)
    expected = -Js * ks * s / (Js * s**2 + cs * s + ks)
    assert same(transfer(lin, "Omega", "force(k)").expr, expected)
    assert same(ss_tf(state_space(lin, outputs=["force(k)"]))[0, 0], expected)


def test_419_step_and_frequency_response_of_the_shaft_torque():
    from eomgen.numeric import bind, frequency_response, step_info, step_response

    _, lin, v = _p419()
    Jv, kv, cv = v["J"], v["k"], v["c"]
    ss = bind(lin, v).state_space(outputs=["force(k)"], inputs=["Omega"])
    # Step of 1 rad/s: T(s) = -J k/(J s^2 + c s + k) (the 1/s of the step cancels the s),
    # T(t) = -(k/w_d) e^{-sigma t} sin(w_d t), sigma = c/(2J), w_d = sqrt(k/J - sigma^2).
    sig = cv / (2 * Jv)
    wd = np.sqrt(kv / Jv - sig**2)
    t = np.linspace(0.0, 6.0, 60001)
    r = step_response(ss, t)
    hand = -(kv / wd) * np.exp(-sig * t) * np.sin(wd * t)
    assert np.max(np.abs(r.y[0] - hand)) < 1e-6 * kv / wd
    t_peak = np.arctan2(wd, sig) / wd  # where d/dt (e^{-sigma t} sin w_d t) = 0
    peak = -(kv / wd) * np.exp(-sig * t_peak) * np.sin(wd * t_peak)
    assert peak == pytest.approx(-107.84, abs=0.01)
    assert r.y[0].min() == pytest.approx(hand.min(), rel=1e-6)
    assert hand.min() == pytest.approx(peak, rel=1e-3)  # the grid samples near the peak
    # it dies out: the final value is 0 (T(0) = 0 in both routes)
    assert abs(step_info(ss).steady_state) < 1e-9 * kv / wd
    # |T/Omega(j 100)| = J k 100 / |k - 100^2 J + 100 c j| = 1.2e6/|14000 + 220 j| = 85.70
    w = np.array([100.0])
    fr = frequency_response(ss, w)
    mag = Jv * kv * 100 / abs(kv - 1e4 * Jv + 100j * cv)
    assert mag == pytest.approx(85.70, abs=0.01)
    assert abs(fr.H[0][0]) == pytest.approx(mag, rel=1e-9)
    tf = bind(transfer(lin, "Omega", "force(k)"), v)
    assert abs(tf.evaluate(100j)) == pytest.approx(mag, rel=1e-9)


def test_419_simulation_agrees_with_the_state_space_and_carries_phi():
    # simulate integrates the EOM with phi as a state (phi' = Omega); the linear step
    # response comes from the realization: the two must agree for force(k), omega and phi.
    from eomgen.numeric import bind, simulate, step_response

    system, lin, v = _p419()
    t = np.linspace(0.0, 0.2, 401)
    outs = ["force(k)", "omega", "phi", "theta - phi"]
    sim = simulate(system, 0.2, inputs={"Omega": 1.0}, outputs=outs, points=401)
    r = step_response(bind(lin, v).state_space(outputs=outs, inputs=["Omega"]), sim.t)
    for i, o in enumerate(outs):
        scale = max(1.0, float(np.max(np.abs(r.y[i]))))
        assert np.max(np.abs(sim.output(o) - r.y[i])) < 1e-6 * scale, o
    assert np.allclose(sim.output("phi"), sim.t, atol=1e-9)  # phi = integral of a unit step
    assert t[-1] == sim.t[-1]


def test_damper_driven_node_simulation_and_state_space_agree():
    # defect 2's system: b is the integral of v; the simulated b and x - b equal the step response
    from eomgen.numeric import bind, simulate, step_response

    system = eg.System(
        "v",
        elements=(
            eg.Motion("v", at="b", kind="velocity"),
            eg.Damper("c", between=("b", "x")),
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", G)),
        ),
    )
    vals = {"m": 2.0, "c": 3.0, "k": 50.0}
    lin = linearize(eg.derive(system).eom)
    outs = ["b", "x - b", "x"]
    sim = simulate(system, 2.0, values=vals, inputs={"v": 1.0}, outputs=outs, points=201)
    r = step_response(bind(lin, vals).state_space(outputs=outs), sim.t)
    for i, o in enumerate(outs):
        assert np.max(np.abs(sim.output(o) - r.y[i])) < 1e-7, o
    assert np.allclose(r.y[0], sim.t)  # b = t for a unit step of v


def test_419_step_figures_of_an_output_that_returns_to_zero():
    # The shaft torque comes back to 0 (T(0) = 0): the final value is 0 exactly, no rise
    # time or overshoot is defined, and the settling band is 2 % (5 %) of the excursion,
    # i.e. of |peak|. Settling by hand: the last time |T(t)| exceeds 2 % of |peak| on the
    # closed form T(t) = -(k/w_d) e^{-sigma t} sin(w_d t), found on a fine grid.
    from eomgen.numeric import bind, step_info

    _, lin, v = _p419()
    Jv, kv, cv = v["J"], v["k"], v["c"]
    sig = cv / (2 * Jv)
    wd = np.sqrt(kv / Jv - sig**2)
    t = np.linspace(0.0, 3.0, 3_000_001)
    hand = -(kv / wd) * np.exp(-sig * t) * np.sin(wd * t)
    info = step_info(bind(lin, v).state_space(outputs=["force(k)"], inputs=["Omega"]))
    assert info.steady_state == 0.0
    assert info.rise_time is None
    assert info.overshoot is None
    assert info.peak == pytest.approx(hand.min(), rel=1e-6)
    for pct, settled in ((0.02, info.settling_time_2pct), (0.05, info.settling_time_5pct)):
        outside = np.flatnonzero(np.abs(hand) > pct * abs(hand.min()))
        assert settled == pytest.approx(t[outside[-1]], abs=1e-4)
