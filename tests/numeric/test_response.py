"""Linear time responses against textbook closed forms, scipy and python-control.

The second-order closed forms (m x'' + c x' + k x = F) are the classic ones,
written out below for the under-, critically and over-damped cases; 4.10's
spin-up/spin-down is the first-order solution with the motor switched off.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

import eomgen as eg
from eomgen.errors import ModelError
from eomgen.linear import linearize
from eomgen.numeric import (
    BoundTransferFunction,
    Piecewise,
    bind,
    forced_response,
    impulse_response,
    initial_response,
    step_response,
)

G = eg.GROUND
M, K = 500.0, 5e4
WN = np.sqrt(K / M)  # 10 rad/s


def sdof(c: float):
    car = eg.System(
        "sdof",
        (
            eg.Mass("m", at="z"),
            eg.Spring("k", between=("z", G)),
            eg.Damper("c", between=("z", G)),
            eg.Force("F", at="z"),
        ),
    )
    return bind(linearize(eg.derive(car).eom), m=M, k=K, c=c).state_space(
        outputs=["z", "velocity(z)"]
    )


def closed_forms(zeta: float, t: np.ndarray, y0: float, v0: float) -> dict[str, np.ndarray]:
    """Unit step, unit impulse, free response from (y0, v0) and its velocity, of m x'' + c x' + k x = F."""
    if zeta < 1:
        sig, wd = zeta * WN, WN * np.sqrt(1 - zeta**2)
        e, cs, sn = np.exp(-sig * t), np.cos(wd * t), np.sin(wd * t)
        step = (1 - e * (cs + sig / wd * sn)) / K
        impulse = e * sn / (M * wd)
        free = e * (y0 * cs + (v0 + sig * y0) / wd * sn)
        speed = e * (v0 * cs - (sig * (v0 + sig * y0) / wd + y0 * wd) * sn)
    elif zeta == 1:
        e = np.exp(-WN * t)
        step = (1 - (1 + WN * t) * e) / K
        impulse = t * e / M
        free = e * (y0 + (v0 + WN * y0) * t)
        speed = e * (v0 - WN * (v0 + WN * y0) * t)
    else:
        s1, s2 = -WN * (zeta - np.sqrt(zeta**2 - 1)), -WN * (zeta + np.sqrt(zeta**2 - 1))
        e1, e2 = np.exp(s1 * t), np.exp(s2 * t)
        step = (1 + (s2 * e1 - s1 * e2) / (s1 - s2)) / K
        impulse = (e1 - e2) / (M * (s1 - s2))
        free = ((v0 - s2 * y0) * e1 - (v0 - s1 * y0) * e2) / (s1 - s2)
        speed = ((v0 - s2 * y0) * s1 * e1 - (v0 - s1 * y0) * s2 * e2) / (s1 - s2)
    return {"step": step, "impulse": impulse, "free": free, "speed": speed}


def close(y: np.ndarray, exact: np.ndarray, rtol: float = 1e-6) -> None:
    np.testing.assert_allclose(y, exact, rtol=rtol, atol=rtol * np.abs(exact).max())


@pytest.mark.parametrize("zeta", [0.2, 1.0, 2.0])
def test_second_order_against_the_closed_forms(zeta):
    ss = sdof(2 * zeta * np.sqrt(K * M))
    t = np.linspace(0, 3, 3001)
    exact = closed_forms(zeta, t, y0=0.01, v0=-0.5)
    close(step_response(ss, t).output("z"), exact["step"])
    close(step_response(ss, t, amplitude=1000.0).output("z"), 1000 * exact["step"])
    close(impulse_response(ss, t).output("z"), exact["impulse"])
    free = initial_response(ss, {"z": 0.01, "velocity(z)": -0.5}, t)
    close(free.output("z"), exact["free"])
    close(free.output("velocity of z"), exact["speed"])
    np.testing.assert_allclose(free.x[:, 0], [0.01, -0.5])


@pytest.mark.parametrize("zeta", [0.2, 1.0, 2.0])
def test_a_bound_transfer_function_gives_the_same_step(zeta):
    H = BoundTransferFunction.from_coefficients([1], [M, 2 * zeta * np.sqrt(K * M), K])
    t = np.geomspace(1e-4, 3, 700)  # a non-uniform grid takes the interval-by-interval path
    close(step_response(H, t).y[0], closed_forms(zeta, t, 0, 0)["step"], rtol=1e-9)


def test_step_and_impulse_agree_with_python_control_on_4_18():
    control = pytest.importorskip("control")
    s = eg.load("systems/4.18_two_mass.toml")
    ss = bind(linearize(eg.derive(s).eom)).state_space(outputs=["x1", "x2"])
    sys = control.ss(ss.A, ss.B, ss.C, ss.D)
    t = np.linspace(0, 20, 4001)
    ours = step_response(ss, t)
    theirs = control.step_response(sys, t).outputs[:, 0, :]
    np.testing.assert_allclose(ours.y, theirs, rtol=1e-8, atol=1e-8 * np.abs(theirs).max())
    theirs = control.impulse_response(sys, t).outputs[:, 0, :]
    np.testing.assert_allclose(
        impulse_response(ss, t).y, theirs, rtol=1e-8, atol=1e-8 * np.abs(theirs).max()
    )


def test_disk_drive_torque_on_then_off_4_10():
    # J w' + b w = tau_m; tau = J/b = 0.5 s; on with 0.5 N*m, off at t1 (not on the grid)
    J, tau, Tm, t1 = 1e-3, 0.5, 0.5, 2.0137
    b = J / tau
    disk = eg.System(
        "disk",
        (
            eg.Inertia("J", at="theta"),
            eg.Torque("T", at="theta"),
            eg.RotationalDamper("b", between=("theta", G)),
        ),
        coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),),
    )
    ss = bind(linearize(eg.derive(disk).eom), J=J, b=b).state_space(outputs=["omega"])
    t = np.linspace(0, 5, 1001)
    r = forced_response(ss, Piecewise([(0.0, Tm), (t1, 0.0)]), t)
    w1 = Tm / b * (1 - np.exp(-t1 / tau))
    exact = np.where(t < t1, Tm / b * (1 - np.exp(-t / tau)), w1 * np.exp(-(t - t1) / tau))
    close(r.y[0], exact, rtol=1e-10)
    assert r.units == ("rad/s",)
    assert r.kind == "forced"
    again = forced_response(ss, Piecewise(((0.0, Tm), (t1, 0.0))))  # default window past the switch
    assert again.t[-1] > t1 + 3 * tau


def test_sampled_and_callable_inputs_match_scipy_lsim():
    ss = sdof(2e3)
    t = np.linspace(0, 2, 2001)
    u = 100 * np.sin(7 * t) + 20 * t
    ref = signal.lsim((ss.A, ss.B, ss.C, ss.D), u, t)[1].T  # linear interpolation between samples
    np.testing.assert_allclose(
        forced_response(ss, u, t).y, ref, rtol=1e-8, atol=1e-8 * np.abs(ref).max()
    )
    r = forced_response(ss, lambda x: 100 * np.sin(7 * x) + 20 * x, t)
    np.testing.assert_allclose(r.y, ref, rtol=1e-8, atol=1e-8 * np.abs(ref).max())


def test_default_window_is_seven_time_constants_of_the_slowest_pole():
    r = step_response(sdof(2e3))  # sigma = c/(2m) = 2 1/s
    assert r.t[-1] == pytest.approx(7 / 2.0)
    assert r.t.size == 1000
    assert r.kind == "step"
    assert r.input == "F"
    assert r.units == ("m", "m/s")
    assert dict(r.values) == {"m": M, "k": K, "c": 2e3}


def test_bad_arguments_are_clear():
    ss = sdof(2e3)
    with pytest.raises(ModelError, match="states: z, z'"):
        initial_response(ss, {"q": 1.0})
    with pytest.raises(ModelError, match="non-decreasing"):
        step_response(ss, [0.0, 2.0, 1.0])
    two = eg.System(
        "two",
        (
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", G)),
            eg.Force("F", at="x"),
            eg.Force("P", at="x"),
        ),
    )
    ss2 = bind(linearize(eg.derive(two).eom), m=1, k=1).state_space()
    with pytest.raises(ModelError, match=r"choose an input.*F, P"):
        step_response(ss2)
    np.testing.assert_allclose(step_response(ss2, [0, np.pi], input="P").y[0], [0, 2], atol=1e-12)
