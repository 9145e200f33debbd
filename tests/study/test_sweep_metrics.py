"""Every sweep metric against an independent computation on a sample of parameter sets.

The references share no code with eomgen: the matrices M, C, K of each system
are written out here from the problem statement, then python-control
(``control.damp``), scipy (``scipy.linalg.eigvals``, ``scipy.signal.step``,
``scipy.optimize.minimize_scalar``) and direct complex solves of
``(K - w^2 M + j w C) x = b`` give the numbers.
"""

from __future__ import annotations

import control
import numpy as np
import pytest
import scipy.linalg as sl
import sympy as sp
from scipy import optimize, signal

import eomgen as eg

RNG = np.random.default_rng(15)
N = 12  # parameter sets checked per system


def two_mass(m1, m2, k1, k2, b1, b2):
    """4.18: M, C, K, b (force on m1)."""
    M = np.diag([m1, m2])
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    C = np.array([[b1 + b2, -b2], [-b2, b2]])
    return M, C, K, np.array([1.0, 0.0])


def chain3(k1, k2, k3, c1, c2, c3, m1=1.0, m2=2.0, m3=1.5):
    """Three masses in a chain from the ground, the force on the last."""
    M = np.diag([m1, m2, m3])
    K = np.array([[k1 + k2, -k2, 0], [-k2, k2 + k3, -k3], [0, -k3, k3]])
    C = np.array([[c1 + c2, -c2, 0], [-c2, c2 + c3, -c3], [0, -c3, c3]])
    return M, C, K, np.array([0.0, 0.0, 1.0])


def chain3_system() -> eg.System:
    els, prev = [], eg.GROUND
    for i in (1, 2, 3):
        els += [
            eg.Mass(f"m{i}", at=f"x{i}"),
            eg.Spring(f"k{i}", between=(prev, f"x{i}")),
            eg.Damper(f"c{i}", between=(prev, f"x{i}")),
        ]
        prev = f"x{i}"
    els.append(eg.Force("F", at="x3"))
    params = tuple(eg.Parameter(f"m{i}", value=v) for i, v in ((1, 1.0), (2, 2.0), (3, 1.5)))
    return eg.System("chain3", tuple(els), outputs=("x3",), parameters=params)


def state_space(M, C, K, b, out):
    n = len(M)
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ C]])
    B = np.concatenate([np.zeros(n), Mi @ b])[:, None]
    Cy = np.zeros((1, 2 * n))
    Cy[0, out] = 1.0
    return A, B, Cy


def direct(M, C, K, b, out, w):
    w = np.atleast_1d(np.asarray(w, dtype=float))[:, None, None]
    Z = K[None] - w * w * M[None] + 1j * w * C[None]
    return np.linalg.solve(Z, np.broadcast_to(b.astype(complex), (len(Z), len(b)))[..., None])[
        :, out, 0
    ]


def reference_peak(M, C, K, b, out):
    w = np.concatenate([[0.0], np.geomspace(1e-3, 1e4, 20001)])
    mag = np.abs(direct(M, C, K, b, out, w))
    j = int(np.argmax(mag))
    lo, hi = w[max(j - 1, 0)], w[min(j + 1, w.size - 1)]
    res = optimize.minimize_scalar(
        lambda x: -abs(direct(M, C, K, b, out, x)[0]),
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-12 * hi},
    )
    return max(-res.fun, mag[j]), res.x


def reference_step(A, B, Cy, dc):
    """Settling (2 %) and overshoot of a dense sampled step response (scipy)."""
    sigma = -np.max(np.linalg.eigvals(A).real)
    t = np.linspace(0, 10 / sigma, 100_001)
    _, y = signal.step((A, B, Cy, np.zeros((1, 1))), T=t)
    out = np.flatnonzero(np.abs(y - dc) > 0.02 * abs(dc))
    settle = t[out[-1] + 1] if out.size else 0.0
    return settle, 100 * max(0.0, y.max() / dc - 1), t[1]


CASES = {
    "4.18": (
        eg.problem("4.18"),
        ("m1", "m2", "k1", "k2", "b1", "b2"),
        lambda: (
            RNG.uniform(5, 50),
            RNG.uniform(0.5, 5),
            RNG.uniform(50, 500),
            RNG.uniform(2e3, 2e4),
            RNG.uniform(0.5, 200),
            RNG.uniform(0.5, 50),
        ),
        two_mass,
    ),
    "chain3": (
        chain3_system(),
        ("k1", "k2", "k3", "c1", "c2", "c3"),
        lambda: (*RNG.uniform(50, 500, 3), *RNG.uniform(0.5, 20, 3)),
        chain3,
    ),
}


@pytest.fixture(scope="module", params=list(CASES))
def case(request):
    system, names, draw, matrices = CASES[request.param]
    sets = np.array([draw() for _ in range(N)])
    params = dict(zip(names, sets.T, strict=True))
    metrics = [
        "omega_n",
        "zeta",
        "poles",
        "dc_gain",
        "magnitude@3.5",
        "peak_gain",
        "resonance",
        "settling_time_2pct",
        "overshoot",
    ]
    r = eg.sweep(system, params, metrics)
    out = len(system.outputs) and {"4.18": 0, "chain3": 2}[request.param]
    return r, [matrices(*row) for row in sets], out


def test_modes_and_poles_match_control_damp(case):
    r, mats, out = case
    for i, (M, C, K, b) in enumerate(mats):
        A, B, Cy = state_space(M, C, K, b, out)
        wn, zeta, poles = control.damp(control.ss(A, B, Cy, 0), doprint=False)
        # control.damp lists a conjugate pair twice (one mode); the real poles (zeta = 1
        # each) are paired by magnitude into one overdamped mode s^2 + 2 zeta wn s + wn^2
        pairs = sorted({(w, z) for w, z, p in zip(wn, zeta, poles, strict=True) if p.imag > 0})
        real = sorted((p.real for p in poles if p.imag == 0), key=abs)
        for p1, p2 in zip(real[0::2], real[1::2], strict=True):
            w = np.sqrt(p1 * p2)
            pairs.append((w, -(p1 + p2) / (2 * w)))
        pairs.sort()
        got = sorted(zip(r["omega_n"][i], r["zeta"][i], strict=True))
        assert len(got) == len(pairs)
        for (w, z), (gw, gz) in zip(pairs, got, strict=True):
            assert gw == pytest.approx(w, rel=1e-8)
            assert gz == pytest.approx(z, rel=1e-6, abs=1e-12)
        ref = np.sort_complex(sl.eigvals(A))
        np.testing.assert_allclose(np.sort_complex(r["poles"][i]), ref, rtol=1e-9)


def test_gains_match_direct_solves(case):
    r, mats, out = case
    for i, (M, C, K, b) in enumerate(mats):
        dc = np.linalg.solve(K, b)[out]
        assert r["dc_gain"][i] == pytest.approx(dc, rel=1e-10)
        ref = abs(direct(M, C, K, b, out, 3.5)[0])
        assert r["magnitude@3.5"][i] == pytest.approx(ref, rel=1e-9)


def test_peak_and_resonance_match_a_refined_dense_grid(case):
    r, mats, out = case
    for i, (M, C, K, b) in enumerate(mats):
        peak, w = reference_peak(M, C, K, b, out)
        # the peak is attained at the resonance, and no better one is found independently
        attained = abs(direct(M, C, K, b, out, r["resonance"][i])[0])
        assert r["peak_gain"][i] == pytest.approx(attained, rel=1e-12)
        assert r["peak_gain"][i] >= peak * (1 - 1e-10)
        assert r["peak_gain"][i] == pytest.approx(peak, rel=1e-7)
        if w > 1e-2:  # a sharp resonance: the same frequency
            assert r["resonance"][i] == pytest.approx(w, rel=1e-4)
        # the peak is an upper bound of |H| on any grid
        grid = np.geomspace(1e-2, 1e3, 3000)
        assert r["peak_gain"][i] >= np.abs(direct(M, C, K, b, out, grid)).max() * (1 - 1e-12)


def test_step_figures_match_a_dense_scipy_step(case):
    r, mats, out = case
    for i, (M, C, K, b) in enumerate(mats[:3]):
        A, B, Cy = state_space(M, C, K, b, out)
        dc = np.linalg.solve(K, b)[out]
        settle, over, dt = reference_step(A, B, Cy, dc)
        assert r["settling_time_2pct"][i] == pytest.approx(settle, abs=2 * dt)
        assert r["overshoot"][i] == pytest.approx(over, abs=1e-4 * max(over, 1.0))


def test_sdof_closed_forms_are_the_textbook_ones():
    m, k, c = sp.symbols("m k c", positive=True)
    P = eg.problem("4.9")
    zeta = eg.metric_kernel(P, "zeta", ["c"])
    assert sp.simplify(zeta.expr[0] - c / (2 * sp.sqrt(k * m))) == 0
    assert sp.simplify(eg.metric_kernel(P, "omega_n").expr[0] - sp.sqrt(k / m)) == 0
    assert sp.simplify(eg.metric_kernel(P, "dc_gain").expr - 1 / k) == 0
    w = 7
    mag = eg.metric_kernel(P, "magnitude@7").expr
    assert sp.simplify(mag - 1 / sp.sqrt((k - m * w**2) ** 2 + (c * w) ** 2)) == 0
    # overdamped: the two real poles make one mode with zeta > 1 (the same formula)
    r = eg.sweep(P, {"c": [2e3, 5e4]}, ["zeta", "omega_n"])
    np.testing.assert_allclose(r["zeta"][:, 0], [2e3 / (2 * np.sqrt(5e4 * 500)), 5e4 / (2 * 5e3)])
    np.testing.assert_allclose(r["omega_n"][:, 0], [10.0, 10.0])


def test_sdof_step_figures_match_the_textbook():
    # 1/(m s^2 + c s + k) underdamped: overshoot exp(-pi zeta / sqrt(1 - zeta^2))
    P = eg.problem("4.9")
    c = np.array([500.0, 2e3, 4e3, 8e3])
    r = eg.sweep(P, {"c": c}, ["overshoot", "zeta", "peak_gain", "resonance"])
    z = c / (2 * np.sqrt(5e4 * 500))
    np.testing.assert_allclose(
        r["overshoot"], 100 * np.exp(-np.pi * z / np.sqrt(1 - z**2)), rtol=1e-9
    )
    # |H| peak 1/(2 zeta sqrt(1 - zeta^2) k) at wn sqrt(1 - 2 zeta^2)
    # (for zeta >= 1/sqrt(2) no resonance: the peak is the static gain 1/k at w = 0)
    sharp = z < 1 / np.sqrt(2)
    peak = np.where(sharp, 1 / (2 * z * np.sqrt(np.abs(1 - z**2)) * 5e4), 1 / 5e4)
    np.testing.assert_allclose(r["peak_gain"], peak, rtol=1e-12)
    res = np.where(sharp, 10 * np.sqrt(np.abs(1 - 2 * z**2)), 0.0)
    np.testing.assert_allclose(r["resonance"], res, rtol=1e-7)


def test_expressions_and_other_outputs():
    P = eg.problem("4.18")
    k2 = np.array([5e3, 1e4, 2e4])
    r = eg.sweep(P, {"k2": k2}, ["zeta_1*omega_n_1", "k2/m2", "dc_gain[x2 - x1]", "poles"])
    slow = r["poles"][:, 0]  # poles sorted by magnitude: the slow pair first
    np.testing.assert_allclose(r["zeta_1*omega_n_1"], -slow.real, rtol=1e-9)
    np.testing.assert_allclose(r["k2/m2"], k2 / 1.0)
    # statically the force passes through k1 only: x2 - x1 = 0
    np.testing.assert_allclose(r["dc_gain[x2 - x1]"], 0.0, atol=1e-18)


def test_two_routes_agree_with_the_bound_model():
    # the sweep's batched route against eomgen's single-model route (bind + numeric)
    P = eg.problem("4.18")
    lin = eg.linearize(eg.derive(P).eom)
    ks = np.array([3e3, 1.2e4])
    b1 = np.array([30.0, 60.0])  # damped enough for step_info's window to settle
    r = eg.sweep(P, {"k2": ks, "b1": b1}, ["poles", "settling_time_2pct", "overshoot"])
    for i, k in enumerate(ks):
        vals = {
            **P.values(),
            sp.Symbol("k2", positive=True): k,
            sp.Symbol("b1", positive=True): b1[i],
        }
        bound = eg.bind(lin, vals)
        np.testing.assert_allclose(
            np.sort_complex(r["poles"][i]), np.sort_complex(eg.poles(bound)), rtol=1e-10
        )
        info = eg.step_info(eg.bind(eg.transfer(lin, "F", "x1"), vals))
        assert r["overshoot"][i] == pytest.approx(info.overshoot, rel=1e-6)
        assert r["settling_time_2pct"][i] == pytest.approx(info.settling_time_2pct, rel=1e-6)


def test_a_transfer_function_model():
    P = eg.problem("4.9")
    H = eg.transfer(eg.linearize(eg.derive(P).eom), "F", "z")
    r = eg.sweep(H, eg.grid(c=[2e3], k=[5e4], m=[500.0]), ["zeta", "dc_gain", "peak_gain"])
    assert r["zeta"].ravel().tolist() == pytest.approx([0.2])
    assert r["dc_gain"].ravel().tolist() == pytest.approx([2e-5])


@pytest.mark.slow
def test_lightly_damped_two_mass_step_agrees_with_step_info():
    # 4.18 as declared: zeta 0.01 and 0.005, modes 2 and 102 rad/s (piecewise sampling)
    P = eg.problem("4.18")
    r = eg.sweep(P, {"k2": [1e4]}, ["settling_time_2pct", "overshoot"])
    lin = eg.linearize(eg.derive(P).eom)
    info = eg.step_info(eg.bind(eg.transfer(lin, "F", "x1"), P.values()), t_final=600, n=100_000)
    assert r["settling_time_2pct"][0] == pytest.approx(info.settling_time_2pct, rel=1e-9)
    assert r["overshoot"][0] == pytest.approx(info.overshoot, rel=1e-9)


def test_critical_damping_exactly_has_its_settling_time():
    # c = 2 sqrt(k m) exactly: a double pole; y/y_ss = 1 - (1 + wn t) e^(-wn t)
    P = eg.problem("4.9")
    c = np.array([1e4, 1e4 * (1 + 1e-9)])  # k = 5e4, m = 500: critical at c = 1e4
    r = eg.sweep(P, {"c": c}, ["settling_time_2pct", "settling_time_5pct", "overshoot"])
    for key, band in (("settling_time_2pct", 0.02), ("settling_time_5pct", 0.05)):
        ref = optimize.brentq(lambda t, b=band: (1 + 10 * t) * np.exp(-10 * t) - b, 0.01, 5)
        np.testing.assert_allclose(r[key], ref, rtol=1e-8)
    np.testing.assert_array_equal(r["overshoot"], 0.0)


def test_a_drifting_mass_has_a_zero_mode_and_never_settles():
    # M on a spring K in series with a damper C to the ground: poles 0 and the roots of
    # s^2 + (K/C) s + K/M (worked by hand from M x'' = K (y - x) + F, K (x - y) = C y')
    s2 = eg.System(
        "series",
        (
            eg.Mass("M", at="x"),
            eg.Force("F", at="x"),
            eg.Spring("K", between=("x", "y")),
            eg.Damper("C", between=("y", eg.GROUND)),
        ),
        parameters=(eg.Parameter("M", value=2.0), eg.Parameter("K", value=100.0)),
    )
    c = np.array([1.0, 5.0, 50.0])
    r = eg.sweep(s2, {"C": c}, ["omega_n", "zeta", "settling_time_2pct", "dc_gain"])
    np.testing.assert_array_equal(r["omega_n"][:, 0], 0.0)
    assert np.isnan(r["zeta"][:, 0]).all()
    np.testing.assert_allclose(r["omega_n"][:, 1], np.sqrt(100 / 2.0))
    np.testing.assert_allclose(r["zeta"][:, 1], (100 / c) / (2 * np.sqrt(100 / 2.0)))
    np.testing.assert_array_equal(r["settling_time_2pct"], np.inf)
    np.testing.assert_array_equal(r["dc_gain"], np.inf)


def test_a_pair_metric_of_an_element_force_on_a_closed_form_model():
    # 4.9's spring carries the whole static load: at DC, k z = F, so the force in k is
    # F in magnitude (sign: the engine's force(k) on the ground route), for every k
    car = eg.problem("4.9")
    k = np.array([1.0e4, 2.0e4, 5.0e4])
    r = eg.sweep(car, {"k": k}, ["dc_gain[force(k)]", "dc_gain"])
    np.testing.assert_allclose(np.abs(r["dc_gain[force(k)]"]), 1.0, rtol=1e-12)
    np.testing.assert_allclose(r["dc_gain"], 1.0 / k, rtol=1e-12)
    # the sign by the single-model route
    H = eg.bind(eg.transfer(eg.linearize(eg.derive(car).eom), "F", "force(k)"), car, k=1.0e4)
    assert np.sign(r["dc_gain[force(k)]"][0]) == np.sign(float(np.real(eg.dc_gain(H))))
