"""Identification: behaviour -> element values (4.1, 4.5, 4.10) and data fits.

Element values are worked by hand in each test from the standard form
m s^2 + b s + k = m (s^2 + 2 zeta wn s + wn^2). Recorded data are synthesized
independently of eomgen: the state matrices are written out by hand and the
responses integrated with scipy.signal.lsim (or a closed form), then seeded
Gaussian noise is added.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from scipy.signal import lsim

import eomgen as eg
from eomgen.errors import IdentificationError, ModelError, UnboundParameterError
from eomgen.numeric.identify import (
    behaviour_of,
    element_values,
    fit_frequency_response,
    fit_response,
)
from eomgen.numeric.observe import OMEGA_N, ZETA, observe

DATA = Path(__file__).parent.parent / "data" / "identify"
G = eg.GROUND
OZF = 0.45359237 * 9.80665 / 16  # N (an ounce-force is a sixteenth of a pound-force)
FT, INCH, LBF = 0.3048, 0.0254, 0.45359237 * 9.80665


def sdof() -> eg.System:
    return eg.System(
        "sdof",
        (
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", G)),
            eg.Damper("c", between=("x", G)),
            eg.Force("F", at="x"),
        ),
    )


# -- behaviour -> element values ------------------------------------------------------------


def test_balloon_41_m_b_k_worked_by_hand():
    # (e) zeta from one half cycle +a -> -0.2a: delta = ln 5, zeta = delta/sqrt(pi^2 + delta^2)
    delta = math.log(1 / 0.2)
    zeta = delta / math.sqrt(math.pi**2 + delta**2)
    # (f) the half cycle takes pi/wd = 1.5 s; wn = wd/sqrt(1 - zeta^2)
    wd = math.pi / 1.5
    wn = wd / math.sqrt(1 - zeta**2)
    # (i) raising the balloon by dy lifts dy of string: k = 0.5 ozf/ft
    k = 0.5 * OZF / FT  # 0.45606 N/m
    # (g) wn^2 = k/m  ->  m = k/wn^2;  (h) 2 zeta wn = b/m  ->  b = 2 zeta wn m
    m = k / wn**2
    b = 2 * zeta * wn * m
    assert (k, m, b) == pytest.approx((0.456059, 0.0823551, 0.176727), rel=1e-5)

    balloon = eg.load(DATA / "balloon.toml")
    ev = element_values(
        balloon, observe(half_cycle_ratio=-0.2, half_period="1.5 s"), known={"k": "0.5 ozf/ft"}
    )
    assert ev.value("m") == pytest.approx(m, rel=1e-10)
    assert ev.value("b") == pytest.approx(b, rel=1e-10)
    assert dict(ev.known)["k"] == pytest.approx(k, rel=1e-12)
    assert (ev.unit("m"), ev.unit("b")) == ("kg", "N*s/m")
    # the symbolic solution, as a student writes it
    ks = sp.Symbol("k", positive=True)
    formulas = {x.name: e for x, e in ev.formulas}
    assert sp.simplify(formulas["m"] - ks / OMEGA_N**2) == 0
    assert sp.simplify(formulas["b"] - 2 * ZETA * ks / OMEGA_N) == 0
    titles = [s.title for s in ev.steps]
    assert titles[0] == "Characteristic polynomial"
    assert titles[-1] == "Element values"


def test_disk_410_b_from_the_time_constant():
    # J omega' + b omega = tau_m: the speed decays as exp(-b t/J), tau = J/b, so b = J/tau
    J, tau = 1e-3, 0.5
    b = J / tau  # 2e-3 N*m*s/rad
    disk = eg.load(DATA / "disk.toml")
    ev = element_values(disk, observe(time_constant="0.5 s"), known={"J": J})
    assert ev.value("b") == pytest.approx(b, rel=1e-12)
    assert ev.unit("b") == "N*m*s/rad"
    # the angle's free rotation (root s = 0) is set aside before matching tau s + 1
    assert "root s = 0" in ev.steps[0].text
    assert behaviour_of(disk, {"J": J, "b": b}).tau == pytest.approx(tau)
    # the file declares J = 1e-3 kg*m^2: it is known without being repeated
    assert element_values(disk, observe(time_constant=0.5)).value("b") == pytest.approx(
        b, rel=1e-12
    )
    with pytest.raises(ModelError, match="1 equation for 2 unknowns"):
        element_values(disk, observe(time_constant=0.5), solve_for=["J"])


def test_blocked_springs_45_before_and_after():
    # W = 2500 lbf on the four springs (stiffness k in total); blocking half the coils
    # doubles k, and the ride height rises by W/k - W/(2k) = W/(2k) = 2.5 in.
    W, rise = 2500 * LBF, 2.5 * INCH
    m = W / 9.80665
    k = W / (2 * rise)  # (a) before; 2k after
    wn = math.sqrt(k / m)  # (b) before; sqrt(2) wn after
    b = 2 * 1.0 * math.sqrt(k * m)  # (c) critically damped: b = 2 zeta sqrt(k m)
    zeta_after = b / (2 * math.sqrt(2 * k * m))  # (d) = 1/sqrt(2)
    car = eg.System(
        "car",
        (eg.Mass("m", at="z"), eg.Spring("k", between=("z", G)), eg.Damper("b", between=("z", G))),
    )
    ev = element_values(
        car,
        observe(zeta=1),
        known={"m": "2500 lbf", "g": 9.80665, "rise": "2.5 in"},
        relations=["m*g = k*d1", "m*g = 2*k*d2", "d1 - d2 = rise"],
    )
    assert ev.value("k") == pytest.approx(k, rel=1e-10)
    assert ev.value("b") == pytest.approx(b, rel=1e-10)
    assert ev.value("omega_n") == pytest.approx(wn, rel=1e-10)
    assert ev.value("d1") == pytest.approx(2 * rise, rel=1e-10)
    kk = sp.Symbol("k", positive=True)
    after = eg.System(
        "car after",
        (
            eg.Mass("m", at="z"),
            eg.Spring("springs", between=("z", G), k=2 * kk),
            eg.Damper("b", between=("z", G)),
        ),
    )
    beh = behaviour_of(after, {"m": m, "k": k, "b": b})
    assert beh.zeta == pytest.approx(zeta_after, rel=1e-12)
    assert beh.omega_n == pytest.approx(math.sqrt(2) * wn, rel=1e-12)


def test_a_steady_state_gain_gives_the_damping_of_a_rotor():
    # J omega' + b omega = T: omega_ss = T/b, so 10 N*m holding 50 rad/s means b = 0.2
    disk = eg.load(DATA / "disk.toml")
    ev = element_values(
        disk,
        observe(steady_state="50 rad/s", step=10),
        known={"J": 1e-3},
        transfer_pair=("tau_m", "omega"),
    )
    assert ev.value("tau") == pytest.approx(1e-3 / 0.2)
    assert ev.value("b") == pytest.approx(0.2)


@pytest.mark.parametrize(
    ("known", "words"),
    [
        ({}, "2 equations for 3 unknowns"),
        ({"k": 1.0, "m": 1.0}, "give fewer"),
        ({"q": 1.0}, "'q' is not a parameter"),
    ],
)
def test_equations_that_do_not_determine_the_elements(known, words):
    balloon = eg.load(DATA / "balloon.toml")
    with pytest.raises(ModelError, match=words):
        element_values(balloon, observe(half_cycle_ratio=-0.2, half_period=1.5), known=known)


def test_no_positive_solution():
    balloon = eg.load(DATA / "balloon.toml")
    with pytest.raises(IdentificationError, match="no positive solution"):
        element_values(
            balloon, observe(half_cycle_ratio=-0.2, half_period=1.5), relations=["b = 0*m"]
        )


# -- data fits ----------------------------------------------------------------------------------


def sdof_matrices(m, c, k):
    A = np.array([[0.0, 1.0], [-k / m, -c / m]])
    return A, np.array([[0.0], [1.0 / m]]), np.array([[1.0, 0.0]]), np.zeros((1, 1))


def assert_within_3_stderr(fit, true):
    for name, value in fit.values:
        assert abs(value - true[name]) < 3 * fit.error(name), (name, value, fit.error(name))


@pytest.mark.parametrize("kind", ["step", "forced"])
def test_sdof_fit_recovers_m_c_k_and_stderr_shrinks_with_noise(kind):
    true = {"m": 2.0, "c": 0.8, "k": 50.0}
    t = np.linspace(0.0, 10.0, 1001)
    u = np.full_like(t, 10.0) if kind == "step" else 10 * np.sin(2.0 * t) + 5 * np.sin(7.3 * t)
    _, y, _ = lsim(sdof_matrices(**true), u, t)
    rng = np.random.default_rng(2024)
    errors = []
    for sigma in (1e-3, 1e-4):
        data = y + rng.normal(0.0, sigma, t.size)
        f = fit_response(
            sdof(),
            t,
            data,
            fit="m,c,k",
            input="F",
            output="x",
            u=10.0 if kind == "step" else u,
            initial={"m": 1.0, "c": 1.0, "k": 30.0},
        )
        assert f.success
        assert_within_3_stderr(f, true)
        assert f.response.kind == kind
        assert f.response.y.shape == (1, t.size)
        assert np.std(f.residuals) == pytest.approx(sigma, rel=0.1)
        errors.append(np.array([f.error(n) for n in true]))
    assert np.all(errors[1] < errors[0] / 5)  # ten times less noise, about ten times smaller


def test_fitted_model_is_bound_with_every_value():
    t = np.linspace(0.0, 5.0, 501)
    _, y, _ = lsim(sdof_matrices(1.0, 1.0, 4.0), np.ones_like(t), t)
    f = fit_response(
        sdof(),
        t,
        y + np.random.default_rng(1).normal(0, 1e-4, t.size),
        fit=["k"],
        input="F",
        output="x",
        u=1.0,
        values={"m": 1.0, "c": 1.0},
        initial={"k": 1.0},
    )
    assert f.model.A.shape == (2, 2)
    assert f.model.A[1, 0] == pytest.approx(-f.value("k"))
    assert f.all_values()["m"] == 1.0
    assert dict(f.fixed) == {"c": 1.0, "m": 1.0}
    assert f.steps[-1].title == "Estimates"


def test_free_decay_with_the_mass_known():
    true = {"m": 2.0, "c": 0.8, "k": 50.0}
    t = np.linspace(0.0, 10.0, 1001)
    _, y, _ = lsim(sdof_matrices(**true), np.zeros_like(t), t, X0=[0.1, 0.0])
    data = y + np.random.default_rng(3).normal(0.0, 1e-3, t.size)
    f = fit_response(
        sdof(),
        t,
        data,
        fit="c,k",
        output="x",
        x0={"x": 0.1},
        values={"m": 2.0},
        initial={"c": 1.0, "k": 30.0},
    )
    assert f.response.kind == "initial"
    assert_within_3_stderr(f, true)


def test_free_decay_cannot_tell_m_c_k_apart():
    # x(t) = x0 g(t; c/m, k/m): scaling m, c and k together changes nothing
    t = np.linspace(0.0, 10.0, 1001)
    _, y, _ = lsim(sdof_matrices(2.0, 0.8, 50.0), np.zeros_like(t), t, X0=[0.1, 0.0])
    data = y + np.random.default_rng(4).normal(0.0, 1e-3, t.size)
    with pytest.raises(IdentificationError, match="not identifiable from this data") as err:
        fit_response(
            sdof(),
            t,
            data,
            fit="m,c,k",
            output="x",
            x0=[0.1, 0.0],
            initial={"m": 1.0, "c": 1.0, "k": 30.0},
        )
    assert "m, c, k cannot be told apart" in str(err.value)
    assert "\n" not in str(err.value)


def two_mass() -> eg.System:
    return eg.System(
        "two",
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


def test_two_mass_fit_recovers_all_six_parameters():
    true = {"m1": 2.0, "m2": 1.0, "k1": 100.0, "k2": 50.0, "b1": 1.0, "b2": 0.5}
    M = np.diag([true["m1"], true["m2"]])
    K = np.array([[true["k1"] + true["k2"], -true["k2"]], [-true["k2"], true["k2"]]])
    C = np.array([[true["b1"] + true["b2"], -true["b2"]], [-true["b2"], true["b2"]]])
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Mi @ K, -Mi @ C]])
    B = np.vstack([np.zeros((2, 1)), Mi @ [[1.0], [0.0]]])
    t = np.linspace(0.0, 10.0, 2001)
    u = np.sin(3 * t) + 0.5 * np.sin(11 * t) + 5.0 * (t > 1)
    _, y, _ = lsim((A, B, np.hstack([np.eye(2), np.zeros((2, 2))]), np.zeros((2, 1))), u, t)
    rng = np.random.default_rng(11)
    errors = []
    for sigma in (1e-3, 1e-4):
        f = fit_response(
            two_mass(),
            t,
            y.T + rng.normal(0.0, sigma, (2, t.size)),
            fit=list(true),
            input="F",
            output=["x1", "x2"],
            u=u,
            initial={n: 1.5 * v for n, v in true.items()},
        )
        assert_within_3_stderr(f, true)
        errors.append(np.array([f.error(n) for n in true]))
    assert np.all(errors[1] < errors[0] / 5)


def test_frequency_response_fit():
    true = {"m": 2.0, "c": 0.5, "k": 8.0}
    w = np.logspace(-1, 1, 80)
    H = 1 / (true["m"] * (1j * w) ** 2 + true["c"] * 1j * w + true["k"])
    rng = np.random.default_rng(5)
    noisy = H * (1 + rng.normal(0, 0.01, w.size) + 1j * rng.normal(0, 0.01, w.size))
    f = fit_frequency_response(
        sdof(), w, noisy, fit="m,c,k", input="F", output="x", initial={"m": 1.0, "c": 1.0, "k": 1.0}
    )
    assert_within_3_stderr(f, true)
    assert f.response.H.shape == (1, w.size)
    mag = fit_frequency_response(
        sdof(),
        w,
        np.abs(noisy),
        fit="m,c,k",
        input="F",
        output="x",
        initial={"m": 1.0, "c": 1.0, "k": 1.0},
        magnitude_only=True,
    )
    assert_within_3_stderr(mag, true)


def test_fit_argument_errors():
    t = np.linspace(0, 1, 11)
    y = np.zeros_like(t)
    with pytest.raises(ModelError, match="cannot fit 'q'"):
        fit_response(sdof(), t, y, fit="q", input="F", output="x", u=1.0)
    with pytest.raises(ModelError, match="no transient to read starting values from"):
        fit_response(sdof(), t, y, fit="k", input="F", output="x", u=1.0, values={"m": 1, "c": 1})
    with pytest.raises(ModelError, match="positive initial guess for 'k'"):
        fit_response(
            sdof(),
            t,
            y,
            fit="k",
            input="F",
            output="x",
            u=1.0,
            values={"m": 1, "c": 1},
            initial={"k": -1},
        )
    with pytest.raises(UnboundParameterError, match="no values for c"):
        fit_response(
            sdof(), t, y, fit="k", input="F", output="x", u=1.0, values={"m": 1}, initial={"k": 1}
        )
    with pytest.raises(ModelError, match="increasing"):
        fit_response(
            sdof(),
            t[::-1],
            y,
            fit="k",
            input="F",
            output="x",
            u=1.0,
            values={"m": 1, "c": 1},
            initial={"k": 1},
        )
