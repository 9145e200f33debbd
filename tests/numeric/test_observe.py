"""Classic observations -> behaviour (zeta, omega_n, omega_d, tau, gain).

Every expected number is worked by hand below from the textbook formulas
(free decay x(t) = A exp(-zeta wn t) cos(wd t + phi), wd = wn sqrt(1 - zeta^2),
so successive extremes, half a damped period apart, have the ratio
-exp(-zeta pi / sqrt(1 - zeta^2))), never taken from eomgen's output.
"""

from __future__ import annotations

import importlib
import math

import pytest
import sympy as sp

from eomgen.errors import ModelError, UnitError

# by its module path: the package exports the function observe(), which shadows the
# submodule's name as an attribute of eomgen.numeric
ob = importlib.import_module("eomgen.numeric.observe")


def test_balloon_41_zeta_omega_d_omega_n_by_hand():
    # 4.1: released at +a, one half cycle later (1.5 s) at -0.2a with zero velocity.
    # |x(1/2)/x(0)| = exp(-zeta pi/sqrt(1-zeta^2)) = 0.2  =>  delta = ln(1/0.2) = ln 5
    # zeta pi / sqrt(1 - zeta^2) = delta  =>  zeta = delta / sqrt(pi^2 + delta^2)
    delta = math.log(5.0)
    zeta = delta / math.sqrt(math.pi**2 + delta**2)  # 0.45595
    # a half cycle is pi/wd = 1.5 s
    wd = math.pi / 1.5  # 2.0944 rad/s
    wn = wd / math.sqrt(1 - zeta**2)  # 2.3532 rad/s
    assert zeta == pytest.approx(0.455950, abs=1e-6)
    assert wn == pytest.approx(2.35324, abs=1e-5)

    b = ob.observe(half_cycle_ratio=-0.2, half_period="1.5 s")
    assert b.zeta == pytest.approx(zeta, rel=1e-12)
    assert b.omega_d == pytest.approx(wd, rel=1e-12)
    assert b.omega_n == pytest.approx(wn, rel=1e-12)
    assert b.tau is None
    assert b.gain is None


def test_balloon_41_steps_read_like_the_hand_solution():
    b = ob.observe(half_cycle_ratio=-0.2, half_period=1.5)
    titles = [s.title for s in b.steps]
    assert titles == [
        "Logarithmic decrement",
        "Damping ratio",
        "Damped natural frequency",
        "Undamped natural frequency",
    ]
    zeta_step = b.steps[1]
    delta = sp.Symbol("delta", positive=True)
    assert zeta_step.equations[0].rhs == delta / sp.sqrt(sp.pi**2 + delta**2)
    assert "1.609" in b.steps[0].text  # ln 5
    assert float(b.steps[3].equations[-1].rhs) == pytest.approx(2.353, abs=1e-3)


def test_the_same_decay_read_over_other_numbers_of_half_cycles():
    # One full cycle: 0.2^2 = 0.04, textbook zeta = d/sqrt(4 pi^2 + d^2) with d = ln 25
    d = math.log(25.0)
    zeta = d / math.sqrt(4 * math.pi**2 + d**2)
    assert ob.damping_ratio(0.04) == pytest.approx(zeta, rel=1e-12)
    assert ob.observe(cycle_ratio=0.04).zeta == pytest.approx(zeta, rel=1e-12)
    assert ob.observe(log_decrement=d).zeta == pytest.approx(zeta, rel=1e-12)
    # three half cycles: (-0.2)^3
    assert ob.observe(ratio=-0.008, half_cycles=3).zeta == pytest.approx(zeta, rel=1e-12)
    # a positive ratio over an odd number of half cycles is a ratio of magnitudes
    assert ob.damping_ratio(0.2, half_cycles=1) == pytest.approx(zeta, rel=1e-12)
    assert ob.logarithmic_decrement(0.04) == pytest.approx(d, rel=1e-12)


def test_period_half_period_and_frequency_in_hz_agree():
    wd = 2 * math.pi / 3.0
    assert ob.observe(period="3 s").omega_d == pytest.approx(wd)
    assert ob.observe(half_period="1.5 s").omega_d == pytest.approx(wd)
    assert ob.observe(omega_d="0.333333333333333 Hz").omega_d == pytest.approx(wd)
    assert ob.damped_frequency(3.0) == pytest.approx(wd)


def test_zeta_from_omega_n_and_omega_d():
    # wd = wn sqrt(1 - zeta^2): wn = 5, wd = 4  =>  zeta = 3/5
    b = ob.observe(omega_n=5.0, omega_d=4.0)
    assert b.zeta == pytest.approx(0.6)
    assert ob.natural_frequency(4.0, 0.6) == pytest.approx(5.0)


def test_static_deflection_45_and_stiffness_from_a_load():
    # 4.5 before the blocks: the 2500 lbf car sits 5 in down on its springs; k d = m g
    # so wn^2 = k/m = g/d
    d = 5 * 0.0254
    wn = math.sqrt(9.80665 / d)  # 8.787 rad/s
    b = ob.observe(zeta=1, static_deflection="5 in")
    assert b.omega_n == pytest.approx(wn, rel=1e-12)
    assert b.zeta == 1.0
    assert b.omega_d is None
    assert b.steps[0].title == "Natural frequency from the static deflection"
    W = 2500 * 4.4482216152605
    assert ob.stiffness_from_deflection(W, d) == pytest.approx(W / d)


def test_time_constant_410_and_from_a_remaining_fraction():
    assert ob.observe(time_constant="0.5 s").tau == 0.5
    # exp(-t/tau) = 0.1 at t = tau ln 10
    assert ob.time_constant(0.5 * math.log(10), 0.1) == pytest.approx(0.5)
    assert ob.time_constant(0.7) == pytest.approx(0.7)  # e^-1 remains after one tau


def test_steady_state_gain():
    b = ob.observe(steady_state=50.0, step=10.0)
    assert b.gain == pytest.approx(5.0)
    assert b.steps[0].title == "Steady-state gain"


def test_known_maps_symbols_to_values():
    b = ob.observe(half_cycle_ratio=-0.2, half_period=1.5)
    known = b.known()
    assert set(known) == {ob.ZETA, ob.OMEGA_D, ob.OMEGA_N}


@pytest.mark.parametrize(
    ("kw", "words"),
    [
        ({"half_cycle_ratio": 1.2}, "between -1 and 1"),
        ({"cycle_ratio": -0.5}, "share a sign"),
        ({"ratio": 0.0}, "not 0"),
        ({"ratio": 0.5, "half_cycles": 1.5}, "whole number"),
        ({"period": 2.0, "half_period": 1.0}, "give only one"),
        ({"zeta": 0.3, "half_cycle_ratio": -0.2}, "give only one"),
        ({"wobble": 1.0}, "unknown observation 'wobble'"),
        ({"steady_state": 3.0}, "give 'step'"),
        ({"omega_n": 2.0, "omega_d": 3.0}, "below the natural one"),
        ({"half_period": -1.0}, "must be positive"),
        ({"half_cycles": 3, "cycle_ratio": 0.5}, "give the ratio too"),
    ],
)
def test_impossible_or_conflicting_observations(kw, words):
    with pytest.raises(ModelError, match=words):
        ob.observe(kw)


def test_a_unit_that_does_not_fit_the_observation():
    with pytest.raises(UnitError, match="half_period"):
        ob.observe(half_period="1.5 m")
