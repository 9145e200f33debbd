"""Starting values read from the record: fits with no initial guess.

Every record is made in the test from a closed form (or, for the quarter car, from
state equations written out by hand and integrated by scipy), with seeded noise.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.signal import lsim

import eomgen as eg
from eomgen.cli import main
from eomgen.numeric.identify import fit_response
from eomgen.numeric.observe import Behaviour
from eomgen.numeric.record import record_behaviour, starting_values

G = eg.GROUND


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


def underdamped_step(m, c, k, F, t):
    """x(t) of m x'' + c x' + k x = F from rest: the textbook closed form."""
    wn = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - zeta**2)
    e = np.exp(-zeta * wn * t)
    return F / k * (1 - e * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t)))


def assert_within_3_stderr(fit, true):
    for name, value in true.items():
        assert abs(fit.value(name) - value) < 3 * fit.error(name), (name, fit.value(name))


M, C, K, F = 2.5, 1.5, 90.0, 9.0  # omega_n = 6 rad/s, zeta = 0.05, x_ss = 0.1 m


def noisy_sdof_record(sigma=1e-3, seed=11):
    t = np.linspace(0, 8, 801)
    x = underdamped_step(M, C, K, F, t) + np.random.default_rng(seed).normal(0, sigma, t.size)
    return t, x


def test_readings_of_a_noisy_step_match_the_textbook_behaviour():
    t, x = noisy_sdof_record()
    b = record_behaviour(t, x, u=F)
    wn, zeta = math.sqrt(K / M), C / (2 * math.sqrt(K * M))
    assert b.omega_d == pytest.approx(wn * math.sqrt(1 - zeta**2), rel=0.02)
    assert b.zeta == pytest.approx(zeta, rel=0.15)
    assert b.gain == pytest.approx(1 / K, rel=0.02)
    assert b.tau is None


def test_sdof_step_fitted_with_no_guess():
    t, x = noisy_sdof_record()
    f = fit_response(sdof(), t, x, fit="m,c,k", input="F", output="x", u=F)
    assert f.success
    assert_within_3_stderr(f, {"m": M, "c": C, "k": K})
    start = dict(f.initial)
    for name, true in {"m": M, "k": K}.items():  # read off the record, before any fitting
        assert start[name] == pytest.approx(true, rel=0.05)
    assert start["c"] == pytest.approx(C, rel=0.2)
    assert any(s.title == "Starting values" and "characteristic" in s.text for s in f.steps)


def test_both_routes_to_starting_values_agree():
    """element_values (symbolic) and the numeric pole match give the same m, c, k."""
    wn, zeta = 6.0, 0.05
    b = Behaviour(zeta=zeta, omega_n=wn, gain=1 / K)
    from eomgen.numeric._fitting import prepare

    *_, matrices, _p0, _pf, names, fixed, _ = prepare(
        sdof(), "F", ["x"], ["m", "c", "k"], None, None, from_data=True
    )
    symbolic, how1 = starting_values(sdof(), matrices, b, names, fixed, {}, ("F", "x"))
    numeric, how2 = starting_values(None, matrices, b, names, fixed, {}, ("F", "x"))
    assert (how1, how2) == ("element values", "slowest pole")
    # textbook: k = 1/K_dc, m = k/wn^2, c = 2 zeta wn m
    expected = {"k": K, "m": K / wn**2, "c": 2 * zeta * wn * K / wn**2}
    for n, v in expected.items():
        assert symbolic[n] == pytest.approx(v, rel=1e-9)
        assert numeric[n] == pytest.approx(v, rel=1e-3)  # the weak pull to the reference


def test_first_order_spin_up_fitted_with_no_guess():
    """A torque step on a disk with a bearing damper: omega = T/b (1 - exp(-t b/J))."""
    J, b, T = 2e-3, 4e-3, 1.0
    disk = eg.System(
        "disk",
        (
            eg.Inertia("J", at="theta"),
            eg.RotationalDamper("b", between=("theta", G)),
            eg.Torque("T", at="theta"),
        ),
        coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),),
    )
    t = np.linspace(0, 3, 301)
    w = T / b * (1 - np.exp(-t * b / J)) + np.random.default_rng(3).normal(0, 0.5, t.size)
    behaviour = record_behaviour(t, w, u=T)
    assert behaviour.tau == pytest.approx(J / b, rel=0.1)
    assert behaviour.zeta is None
    f = fit_response(disk, t, w, fit="J,b", input="T", output="omega", u=T)
    assert_within_3_stderr(f, {"J": J, "b": b})


def test_overdamped_step_starts_and_is_fitted():
    """m = 1, c = 10, k = 9: roots -1 and -9, x = F/k (1 - 9/8 e^-t + 1/8 e^-9t)."""
    m, c, k, Fo = 1.0, 10.0, 9.0, 9.0
    t = np.linspace(0, 8, 801)
    x = Fo / k * (1 - 9 / 8 * np.exp(-t) + 1 / 8 * np.exp(-9 * t))
    x = x + np.random.default_rng(5).normal(0, 2e-3, t.size)
    assert record_behaviour(t, x, u=Fo).tau is not None  # no oscillation read
    f = fit_response(sdof(), t, x, fit="m,c,k", input="F", output="x", u=Fo)
    assert f.success
    assert_within_3_stderr(f, {"m": m, "c": c, "k": k})
    assert any(s.title == "Starting values" and "slowest pole" in s.text for s in f.steps)


def test_quarter_car_fitted_with_no_guess():
    """The notebook's quarter car: state equations by hand, scipy's lsim, 0.5 mm noise."""
    car = eg.System(
        "Quarter car",
        (
            eg.Mass("m_s", at="x_s"),
            eg.Mass("m_u", at="x_u"),
            eg.Spring("k_s", between=("x_u", "x_s")),
            eg.Damper("c_s", between=("x_u", "x_s")),
            eg.Spring("k_t", between=("x_r", "x_u")),
            eg.Motion("w", at="x_r"),
        ),
    )
    ms, ks, cs, mu, kt = 250.0, 15e3, 1.2e3, 40.0, 150e3
    A = np.array(
        [
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [-ks / ms, ks / ms, -cs / ms, cs / ms],
            [ks / mu, -(ks + kt) / mu, cs / mu, -cs / mu],
        ]
    )
    B = np.array([[0], [0], [0], [kt / mu]])
    t = np.linspace(0.0, 3.0, 1501)
    _, x, _ = lsim((A, B, np.array([[1, 0, 0, 0]]), [[0]]), np.full_like(t, 0.05), t)
    x = x + np.random.default_rng(2024).normal(0.0, 5e-4, t.size)
    f = fit_response(
        car,
        t,
        x,
        fit=["m_s", "k_s", "c_s"],
        input="w",
        output="x_s",
        u=0.05,
        values={"m_u": mu, "k_t": kt},
    )
    assert_within_3_stderr(f, {"m_s": ms, "k_s": ks, "c_s": cs})


def test_cli_fits_with_no_set_guess(capsys, tmp_path):
    t, x = noisy_sdof_record()
    csv = tmp_path / "step.csv"
    csv.write_text("t,x\n" + "\n".join(f"{a:.4f},{b:.6f}" for a, b in zip(t, x, strict=True)))
    toml = tmp_path / "sdof.toml"
    toml.write_text(eg.dump(sdof()), encoding="utf-8")
    argv = ["identify", str(toml), "--data", str(csv), "--input", "F", "--step", "9"]
    code = main([*argv, "--output", "x", "--fit", "m,c,k", "--json"])
    out, err = capsys.readouterr()
    assert (code, err) == (0, "")
    result = json.loads(out)
    for name, true in {"m": M, "c": C, "k": K}.items():
        p = result["parameters"][name]
        assert abs(p["value"] - true) < 3 * p["stderr"], name
    assert result["initial"]["k"] == pytest.approx(K, rel=0.05)
    code = main([*argv, "--output", "x", "--fit", "m,c,k"])
    out, _ = capsys.readouterr()
    assert code == 0
    assert "No initial guess was given for m, c, k" in out


def test_steady_state_of_an_oscillation_not_yet_settled():
    """m = 2, c = 0.8, k = 50 (zeta = 0.04): after 6 s the tail still swings by 30 %."""
    t = np.linspace(0, 6, 601)
    x = underdamped_step(2.0, 0.8, 50.0, 10.0, t) + np.random.default_rng(1).normal(0, 1e-3, 601)
    tail = x[-60:]
    assert abs(np.mean(tail) - 0.2) > 0.02  # the mean of the tail alone is off by 10 %
    b = record_behaviour(t, x, u=10.0)
    assert b.gain == pytest.approx(1 / 50.0, rel=0.02)
    assert b.zeta == pytest.approx(0.8 / (2 * math.sqrt(100.0)), rel=0.1)
