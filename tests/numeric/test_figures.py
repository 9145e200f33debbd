"""Figures of merit: 4.9 worked by hand, modes of 4.18, and python-control's step_info pitfalls.

4.9: m = 500 kg, k = 5e4 N/m, c = 2e3 N*s/m, so omega_n = sqrt(k/m) = 10 rad/s,
zeta = c/(2 sqrt(k m)) = 0.2, omega_d = omega_n sqrt(1 - zeta^2) = sqrt(96) rad/s,
sigma = zeta omega_n = 2 1/s and c_crit = 2 sqrt(k m) = 1e4 N*s/m.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from scipy import optimize, signal

import eomgen as eg
from eomgen.errors import ModelError
from eomgen.linear import linearize, transfer
from eomgen.numeric import (
    BoundStateSpace,
    BoundTransferFunction,
    bind,
    critical_damping,
    damped_frequency,
    damping_ratio,
    dc_gain,
    decay_rate,
    modes,
    natural_frequency,
    poles,
    step_info,
    step_response,
    time_constant,
    zeros,
)

M, K, C = 500.0, 5e4, 2e3
WN, ZETA, SIG, WD = 10.0, 0.2, 2.0, np.sqrt(96.0)


@pytest.fixture(scope="module")
def car() -> eg.System:
    return eg.load("systems/4.9_car_suspension.toml")


@pytest.fixture(scope="module")
def lin(car):
    return linearize(eg.derive(car).eom)


def test_second_order_figures_4_9(car, lin):
    H = transfer(lin, "F", "z")
    m, k, c = sp.symbols("m k c", positive=True)
    assert sp.simplify(natural_frequency(H) - sp.sqrt(k / m)) == 0
    assert sp.simplify(damping_ratio(H) - c / (2 * sp.sqrt(k * m))) == 0
    assert sp.simplify(critical_damping(H, damper="c") - 2 * sp.sqrt(k * m)) == 0
    for model in (bind(H, car), bind(lin), bind(lin).state_space(outputs=["z"])):
        assert natural_frequency(model) == pytest.approx(WN, rel=1e-14)
        assert damping_ratio(model) == pytest.approx(ZETA, rel=1e-14)
        assert damped_frequency(model) == pytest.approx(WD, rel=1e-14)
        assert decay_rate(model) == pytest.approx(SIG, rel=1e-12)
        assert time_constant(model) == pytest.approx(1 / SIG, rel=1e-12)
        assert critical_damping(model, damper="c") == pytest.approx(2 * np.sqrt(K * M), rel=1e-14)
    assert critical_damping(car, damper="c") == pytest.approx(1e4, rel=1e-14)


def _last_crossing(f, band: float, t_end: float) -> float:
    """The last time |f| = band, from a dense grid and Brent's method on the hand formula."""
    t = np.linspace(0, t_end, 400_001)
    j = np.flatnonzero(np.abs(f(t)) > band)[-1]
    sign = np.sign(f(t[j]))
    return optimize.brentq(lambda x: f(x) - sign * band, t[j], t[j + 1], xtol=1e-15)


def test_settling_times_4_9_both_cases(lin):
    # underdamped: y k = 1 - e^{-sigma t} (cos wd t + sigma/wd sin wd t)
    def dev(t):
        return np.exp(-SIG * t) * (np.cos(WD * t) + SIG / WD * np.sin(WD * t))

    under = step_info(bind(lin).state_space(outputs=["z"]))
    for pct, got in ((0.05, under.settling_time_5pct), (0.02, under.settling_time_2pct)):
        exact = _last_crossing(dev, pct, 5.0)
        assert got == pytest.approx(exact, abs=1e-9)
        envelope = np.log(np.sqrt(1 + (SIG / WD) ** 2) / pct) / SIG  # the envelope crosses later
        assert exact <= envelope
    assert under.settling_time_5pct == pytest.approx(
        3 / (ZETA * WN), rel=0.1
    )  # the 3/(zeta wn) rule: 1.5 s
    assert under.overshoot == pytest.approx(
        100 * np.exp(-np.pi * ZETA / np.sqrt(1 - ZETA**2)), rel=1e-9
    )
    assert under.peak_time == pytest.approx(np.pi / WD, rel=1e-9)
    assert under.steady_state == pytest.approx(1 / K, rel=1e-14)
    assert under.steady_state_from == "dc gain"
    # critically damped (c = 1e4): y k = 1 - (1 + wn t) e^{-wn t}, no overshoot
    crit = step_info(bind(lin, c=1e4).state_space(outputs=["z"]))
    for pct, got in ((0.05, crit.settling_time_5pct), (0.02, crit.settling_time_2pct)):
        exact = optimize.brentq(
            lambda t, p=pct: (1 + WN * t) * np.exp(-WN * t) - p, 0.1, 5, xtol=1e-15
        )
        assert got == pytest.approx(exact, abs=1e-9)
    assert crit.settling_time_5pct == pytest.approx(4.7439 / WN, rel=1e-4)
    assert crit.overshoot == 0.0
    assert crit.settling_time_5pct < under.settling_time_5pct


def test_passenger_acceleration_4_9c(lin):
    # a(t) = (1/m) d^2/dt^2 of the step response; a(0+) = F/m in both cases
    for c in (C, 1e4):
        info = step_info(bind(lin, c=c).state_space(outputs=["acceleration(z)"]))
        assert info.peak == pytest.approx(1 / M, rel=1e-12)
        assert info.peak_time == 0.0
        assert info.steady_state == 0.0
    crit = step_info(bind(lin, c=1e4).state_space(outputs=["acceleration(z)"]))
    # a m = (1 - wn t) e^{-wn t}: its minimum is -e^{-2} at t = 2/wn
    assert crit.minimum == pytest.approx(-np.exp(-2) / M, rel=1e-9)
    assert crit.minimum_time == pytest.approx(2 / WN, rel=1e-6)
    # underdamped: a m = e^{-sigma t}(cos wd t - sigma/wd sin wd t); a' = 0 where
    # -2 sigma cos wd t + (sigma^2/wd - wd) sin wd t = 0
    t_min = optimize.brentq(
        lambda t: -2 * SIG * np.cos(WD * t) + (SIG**2 / WD - WD) * np.sin(WD * t), 0.1, 0.5
    )
    a_min = np.exp(-SIG * t_min) * (np.cos(WD * t_min) - SIG / WD * np.sin(WD * t_min)) / M
    under = step_info(bind(lin).state_space(outputs=["acceleration(z)"]))
    assert under.minimum == pytest.approx(a_min, rel=1e-9)
    assert under.minimum_time == pytest.approx(t_min, rel=1e-6)


def _dense_step(num, den, t_end: float, n: int = 100_001):
    t = np.linspace(0, t_end, n)
    return t, signal.step((num, den), T=t)[1]


def test_non_strictly_proper_response_python_control_554():
    num, den = [0.6287, 37.74, 774.4, 5797, 7515], [1.629, 45.74, 788.4, 5809, 7515]
    info = step_info(BoundTransferFunction.from_coefficients(num, den))
    t, y = _dense_step(num, den, 2.0)
    assert info.steady_state == pytest.approx(7515 / 7515)
    assert info.initial_value == 0.0
    assert info.overshoot == pytest.approx(
        100 * (y.max() - 1), abs=1e-6
    )  # about 18.27 %, not 29.7 %
    assert info.peak_time == pytest.approx(t[y.argmax()], abs=2 * (t[1] - t[0]))
    assert y[0] == pytest.approx(0.6287 / 1.629)  # the jump D u already passes 10 %
    t90 = t[np.flatnonzero(y >= 0.9)[0]]
    assert info.rise_time == pytest.approx(t90, abs=2 * (t[1] - t[0]))


def test_negative_going_response_python_control_337():
    num, den = [3.32, 0, -162.8], [1, 24.56, 186.5, 457.8, 116.2]
    info = step_info(BoundTransferFunction.from_coefficients(num, den))
    yss = -162.8 / 116.2
    t, y = _dense_step(num, den, 40.0)
    dt = t[1] - t[0]
    assert info.steady_state == pytest.approx(yss, rel=1e-12)
    r = y / yss
    rise = t[np.flatnonzero(r >= 0.9)[0]] - t[np.flatnonzero(r >= 0.1)[0]]
    assert info.rise_time == pytest.approx(rise, abs=2 * dt)
    settle = t[np.flatnonzero(np.abs(y - yss) > 0.02 * abs(yss))[-1]]
    assert info.settling_time_2pct == pytest.approx(settle, abs=2 * dt)
    assert info.undershoot == pytest.approx(100 * max(0.0, r.min() * -1), abs=1e-6)
    assert info.peak < 0
    assert info.settled_2pct


def test_a_response_that_does_not_settle_python_control_564(lin):
    info = step_info(BoundTransferFunction.from_coefficients([1], [1, 1, 0]))  # an integrator
    assert info.steady_state is None
    assert info.steady_state_from == ""
    assert info.settling_time_2pct is None
    assert info.settling_time_5pct is None
    assert not info.settled_2pct
    assert info.rise_time is None
    assert info.overshoot is None
    assert "no steady state" in info.note
    short = step_info(
        step_response(bind(lin).state_space(outputs=["z"]), t_final=0.5)
    )  # stable, window short
    assert short.steady_state == pytest.approx(1 / K)
    assert short.settling_time_2pct is None
    assert not short.settled_2pct
    assert "window" in short.note


def test_pole_zero_cancellation_at_the_origin_python_control_640():
    num = [5.3998, 10.7161216, 27.6062153, 8.4159075, 0.0]
    den = [5.684, 22.079728, 55.8912172, 74.7874022, 44.4380303, 8.4159075, 0.0]
    reduced = step_info(BoundTransferFunction.from_coefficients(num, den))
    assert reduced.steady_state == pytest.approx(8.4159075 / 8.4159075, rel=1e-14)
    # the same system as a non-minimal realization: A is singular, the mode at 0 unobservable
    A, B, Cm, D = signal.tf2ss(num, den)
    assert abs(np.linalg.eigvals(A)).min() < 1e-12
    ss = BoundStateSpace(A, B, Cm, D)
    assert dc_gain(ss)[0, 0] == pytest.approx(1.0, rel=1e-9)
    info = step_info(ss)
    assert info.steady_state == pytest.approx(1.0, rel=1e-9)
    assert info.steady_state_from == "dc gain"
    t, y = _dense_step(num, den, 20.0)
    settle = t[np.flatnonzero(np.abs(y - 1) > 0.02)[-1]]
    assert info.settling_time_2pct == pytest.approx(settle, abs=2 * (t[1] - t[0]))
    assert info.settling_time_2pct == pytest.approx(reduced.settling_time_2pct, rel=1e-8)


def test_dc_gain_of_an_integrator_is_infinite():
    ss = BoundStateSpace([[0.0]], [[1.0]], [[1.0]], [[0.0]])
    assert dc_gain(ss)[0, 0] == np.inf


def test_modes_of_the_two_mass_system_4_18():
    p = {"m1": 25.0, "m2": 1.0, "k1": 100.0, "k2": 1e4}
    lin = bind(linearize(eg.derive(eg.load("systems/4.18_two_mass.toml")).eom), p)
    md = modes(lin)
    # m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0
    a, b, c = (
        p["m1"] * p["m2"],
        -(p["m1"] * p["k2"] + p["m2"] * (p["k1"] + p["k2"])),
        p["k1"] * p["k2"],
    )
    w2 = np.sort(
        [(-b - np.sqrt(b * b - 4 * a * c)) / (2 * a), (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)]
    )
    np.testing.assert_allclose(md.natural_frequencies, np.sqrt(w2), rtol=1e-12)
    np.testing.assert_allclose(md.hz, np.sqrt(w2) / (2 * np.pi), rtol=1e-12)
    for i, w2i in enumerate(w2):
        ratio = p["k2"] / (p["k2"] - p["m2"] * w2i)  # x2/x1 from the second row
        v = md.shapes[:, i]
        assert v[1] / v[0] == pytest.approx(ratio, rel=1e-10)
        assert np.abs(v).max() == 1.0


def test_poles_and_zeros_of_4_18():
    s418 = eg.load("systems/4.18_two_mass.toml")
    lin = linearize(eg.derive(s418).eom)
    H1 = bind(transfer(lin, "F", "x1"), s418)
    # H1 = (m2 s^2 + b2 s + k2)/det; det expanded by hand with m1 = 25, m2 = 1, k1 = 100, k2 = 1e4, b = 1
    det = [25.0, 25 + 1 + 1, 25e4 + 100 + 1e4 + 1, 100 + 1e4, 100 * 1e4]

    def key(z):
        return (z.real, z.imag)

    np.testing.assert_allclose(
        sorted(poles(H1), key=key), sorted(np.roots(det), key=key), rtol=1e-10
    )
    np.testing.assert_allclose(
        sorted(zeros(H1), key=key), sorted(np.roots([1, 1, 1e4]), key=key), rtol=1e-12
    )
    ss = bind(lin).state_space(outputs=["x1", "x2"])
    np.testing.assert_allclose(
        sorted(zeros(ss, output="x1"), key=key), sorted(np.roots([1, 1, 1e4]), key=key), rtol=1e-9
    )
    np.testing.assert_allclose(zeros(ss, output="x2"), [-1e4], rtol=1e-9)  # b2 s + k2


def test_disk_time_constant_4_10():
    disk = eg.System(
        "disk",
        (
            eg.Inertia("J", at="theta"),
            eg.Torque("T", at="theta"),
            eg.RotationalDamper("b", between=("theta", eg.GROUND)),
        ),
        coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),),
    )
    H = transfer(linearize(eg.derive(disk).eom), "T", "omega")
    J, b = sp.symbols("J b", positive=True)
    assert sp.simplify(time_constant(H) - J / b) == 0
    assert time_constant(bind(H, J=1e-3, b=2e-3)) == pytest.approx(0.5, rel=1e-14)


def test_figures_need_a_second_order_system():
    H = BoundTransferFunction.from_coefficients([1], [1, 2, 3, 4])
    with pytest.raises(ModelError, match="order 3"):
        natural_frequency(H)
    with pytest.raises(ModelError, match="choose an output"):
        step_info(step_response(BoundStateSpace([[-1.0]], [[1.0]], [[1.0], [2.0]], [[0.0], [0.0]])))
