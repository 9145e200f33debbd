"""Frequency responses against hand formulas, a direct solve and python-control.

For m x'' + b x' + k x = F sin(w t): M(w) = 1/sqrt((k - m w^2)^2 + (b w)^2) and
phi(w) = -atan2(b w, k - m w^2) (4.14 with b = 0, 4.17 with b = 1). For 4.18,
X1/F = (k2 + b2 s + m2 s^2)/det and X2/F = (k2 + b2 s)/det with
det = (m1 s^2 + (b1 + b2) s + k1 + k2)(m2 s^2 + b2 s + k2) - (b2 s + k2)^2.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.errors import ModelError
from eomgen.linear import linearize, transfer
from eomgen.notation import omega
from eomgen.numeric import (
    BoundTransferFunction,
    amplitude_ratio,
    asymptotes,
    bind,
    frequency_response,
    low_frequency_limit,
    magnitude_phase,
    peaks,
    steady_state_sinusoid,
)

G = eg.GROUND
P418 = {"m1": 25.0, "m2": 1.0, "k1": 100.0, "k2": 1e4, "b1": 1.0, "b2": 1.0}


def oscillator(damped: bool) -> eg.System:
    els = [eg.Mass("m", at="x"), eg.Spring("k", between=(G, "x")), eg.Force("F", at="x")]
    if damped:
        els.append(eg.Damper("b", between=(G, "x")))
    return eg.System("4.17" if damped else "4.14", tuple(els))


def h418(w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    m1, m2, k1, k2, b1, b2 = (P418[n] for n in ("m1", "m2", "k1", "k2", "b1", "b2"))
    s = 1j * w
    det = (m1 * s**2 + (b1 + b2) * s + k1 + k2) * (m2 * s**2 + b2 * s + k2) - (b2 * s + k2) ** 2
    return (m2 * s**2 + b2 * s + k2) / det, (b2 * s + k2) / det


def ss418():
    lin = linearize(eg.derive(eg.load("systems/4.18_two_mass.toml")).eom)
    return bind(lin, P418).state_space(outputs=["x1", "x2"])


@pytest.mark.parametrize("damped", [False, True])
def test_magnitude_and_phase_formulas_4_14_and_4_17(damped):
    H = transfer(linearize(eg.derive(oscillator(damped)).eom), "F", "x")
    M, phi = magnitude_phase(H)
    m, k = sp.symbols("m k", positive=True)
    b = sp.Symbol("b", positive=True) if damped else 0
    M_hand = 1 / sp.sqrt((k - m * omega**2) ** 2 + (b * omega) ** 2)
    phi_hand = -sp.atan2(b * omega, k - m * omega**2)
    assert sp.simplify(M - M_hand) == 0
    values = {m: 1, k: 100, **({b: 1} if damped else {})}
    for w in (3, 9.5, 31):  # below, near and above sqrt(k/m) = 10 rad/s
        at = {**values, omega: w}
        kk, bw = 100 - w**2, (w if damped else 0)
        assert float(M.subs(at)) == pytest.approx(1 / np.hypot(kk, bw), rel=1e-14)
        assert float(phi.subs(at)) == pytest.approx(float(phi_hand.subs(at)), rel=1e-14, abs=1e-15)
        assert float(phi.subs(at)) == pytest.approx(-np.arctan2(bw, kk), rel=1e-14, abs=1e-15)
    num = frequency_response(bind(H, m=1, k=100, **({"b": 1} if damped else {})), [3.0, 9.5, 31.0])
    np.testing.assert_allclose(
        np.abs(num.H[0]), [float(M.subs({**values, omega: w})) for w in (3, 9.5, 31)], rtol=1e-13
    )


def test_bode_data_agree_with_python_control():
    control = pytest.importorskip("control")
    ss = ss418()
    w = np.geomspace(0.1, 1e3, 2000)
    ours = frequency_response(ss, w)
    theirs = control.frequency_response(control.ss(ss.A, ss.B, ss.C, ss.D), w).complex[:, 0, :]
    np.testing.assert_allclose(ours.H, theirs, rtol=1e-8)
    hand = np.array(h418(w))
    np.testing.assert_allclose(ours.H, hand, rtol=1e-10)
    np.testing.assert_allclose(frequency_response(ss, hz=w / (2 * np.pi)).H, ours.H, rtol=1e-12)
    assert ours.outputs == ("x1", "x2")
    assert ours.units == ("m", "m")
    assert ours.input == "F"


def test_transfer_function_and_state_space_paths_agree():
    lin = linearize(eg.derive(eg.load("systems/4.18_two_mass.toml")).eom)
    H1 = bind(transfer(lin, "F", "x1"), P418)
    w = np.geomspace(0.1, 1e3, 500)
    np.testing.assert_allclose(frequency_response(H1, w).H[0], h418(w)[0], rtol=1e-12)


def test_defective_matrix_uses_the_schur_solve():
    # critically damped: a double eigenvalue, eigenvectors parallel
    H = BoundTransferFunction.from_coefficients([1], [500, 1e4, 5e4])
    ss = H.state_space()
    w = np.geomspace(0.01, 1e3, 3000)
    np.testing.assert_allclose(
        frequency_response(ss, w).H[0], 1 / (5e4 - 500 * w**2 + 1e4j * w), rtol=1e-12
    )


def test_ten_mass_chain_against_a_direct_solve():
    n = 10
    els, prev = [], G
    for i in range(1, n + 1):
        els += [
            eg.Mass(f"m{i}", at=f"x{i}"),
            eg.Spring(f"k{i}", between=(prev, f"x{i}")),
            eg.Damper(f"c{i}", between=(prev, f"x{i}")),
        ]
        prev = f"x{i}"
    els.append(eg.Force("F", at=f"x{n}"))
    rng = np.random.default_rng(7)
    vals = {
        f"{p}{i}": v
        for i in range(1, n + 1)
        for p, v in (
            ("m", 1 + rng.random()),
            ("k", 1e3 * (1 + rng.random())),
            ("c", 0.2 + rng.random()),
        )
    }
    lin = bind(linearize(eg.derive(eg.System("chain", tuple(els))).eom), vals)
    w = np.geomspace(0.1, 1e3, 400)
    Z = lin.K[None] - (w**2)[:, None, None] * lin.M[None] + 1j * w[:, None, None] * lin.C[None]
    ref = np.linalg.solve(Z, np.broadcast_to(lin.B0[:, 0].astype(complex), (w.size, n))[..., None])[
        :, :, 0
    ]
    fr = frequency_response(lin.state_space(outputs=["x1", f"x{n}"]), w)
    np.testing.assert_allclose(fr.H, ref[:, [0, n - 1]].T, rtol=1e-9)


def test_both_omega_and_hz_is_an_error():
    with pytest.raises(ModelError, match="not both"):
        frequency_response(ss418(), [1.0], hz=[1.0])


def rotor(I: float = 0.2, b: float = 0.5):
    """4.8: I w' + 2 b w = T (two bearings, each b)."""
    s = eg.System(
        "rotor",
        (
            eg.Inertia("I", at="theta"),
            eg.Torque("T", at="theta"),
            eg.RotationalDamper("b1", between=("theta", G)),
            eg.RotationalDamper("b2", between=("theta", G)),
        ),
        coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),),
    )
    return transfer(linearize(eg.derive(s).eom), "T", "omega"), {"I": I, "b1": b, "b2": b}


def test_rotor_steady_state_sinusoid_and_amplitude_ratio_4_8():
    H, vals = rotor()
    Hn = bind(H, vals)
    Ta, I, b2 = 10.0, vals["I"], 2 * vals["b1"]
    for W in (50.0, 5.0, 0.5):
        y = steady_state_sinusoid(Hn, Ta, W)
        assert y.amplitude == pytest.approx(Ta / np.hypot(b2, I * W), rel=1e-13)
        assert y.phase == pytest.approx(-np.arctan(I * W / b2), rel=1e-13)
        assert y.unit == "rad/s"
        assert y.decays is True
        assert amplitude_ratio(Hn, W) == pytest.approx(
            1 / np.sqrt(1 + (I * W / b2) ** 2), rel=1e-13
        )
    assert low_frequency_limit(Hn) * Ta == pytest.approx(Ta / b2)  # A0 = 10 rad/s
    ys = steady_state_sinusoid(bind(rotor()[0], vals).state_space(), Ta, np.array([50.0, 5.0]))
    np.testing.assert_allclose(
        ys.amplitude, Ta / np.hypot(b2, I * np.array([50.0, 5.0])), rtol=1e-13
    )


def test_symbolic_steady_state_4_6():
    block = eg.System(
        "engine",
        (
            eg.Mass("M", at="x"),
            eg.Spring("k", between=(G, "x")),
            eg.Damper("c", between=(G, "x")),
            eg.Force("f", at="x"),
        ),
    )
    H = transfer(linearize(eg.derive(block).eom), "f", "x")
    fa, W = sp.symbols("f_a Omega", positive=True)
    Me, k, c = sp.symbols("M k c", positive=True)
    y = steady_state_sinusoid(H, fa, W)
    assert sp.simplify(y.amplitude - fa / sp.sqrt((k - Me * W**2) ** 2 + (c * W) ** 2)) == 0
    assert sp.simplify(y.phase + sp.atan2(c * W, k - Me * W**2)) == 0


def test_asymptotes_first_and_second_order():
    Hn = bind(rotor()[0], rotor()[1])  # 1/(I s + 2b): break at 2b/I = 5 rad/s
    a = asymptotes(Hn)
    assert a.break_frequencies.tolist() == pytest.approx([5.0])
    assert [g.slope_db_per_decade for g in a.segments] == [0.0, -20.0]
    assert a.segments[0].magnitude_from == pytest.approx(1.0)  # 1/(2b)
    assert float(a.magnitude(50.0)) == pytest.approx(1 / (0.2 * 50))
    b = asymptotes(BoundTransferFunction.from_coefficients([1], [1, 1, 100]))  # 4.17
    (brk,) = b.breaks
    assert (brk.omega, brk.order, brk.kind) == (pytest.approx(10.0), 2, "pole")
    assert brk.damping_ratio == pytest.approx(0.05)
    assert [g.slope_db_per_decade for g in b.segments] == [0.0, -40.0]


def _grid_extrema(f, lo: float, hi: float) -> tuple[list[float], list[float]]:
    """Local maxima and minima of |f| by a coarse then a fine grid search."""
    w = np.geomspace(lo, hi, 200_001)
    a = np.abs(f(w))
    out: tuple[list[float], list[float]] = ([], [])
    for j in range(1, w.size - 1):
        for k, better in enumerate((np.greater, np.less)):
            if better(a[j], a[j - 1]) and better(a[j], a[j + 1]):
                fine = np.linspace(w[j - 1], w[j + 1], 200_001)
                af = np.abs(f(fine))
                out[k].append(float(fine[af.argmax() if k == 0 else af.argmin()]))
    return out


def test_resonance_and_antiresonance_of_m1_and_m2_there_4_18():
    maxima, minima = _grid_extrema(lambda w: h418(w)[0], 0.5, 500.0)
    p = peaks(frequency_response(ss418()), "x1")
    assert len(p.resonances) == len(maxima) == 2
    assert len(p.antiresonances) == len(minima) == 1
    for found, ref in zip((*p.resonances, *p.antiresonances), (*maxima, *minima), strict=True):
        assert found.omega == pytest.approx(ref, rel=1e-7)
        H1, _H2 = h418(np.array([found.omega]))
        assert found.magnitude == pytest.approx(abs(H1[0]), rel=1e-12)
        assert found.magnitude_of("x2") == pytest.approx(abs(h418(np.array([ref]))[1][0]), rel=1e-6)
    # the antiresonance of m1 sits near sqrt(k2/m2): m2 vibrates as an absorber there
    assert p.antiresonances[0].omega == pytest.approx(100.0, rel=2e-3)
    assert p.antiresonances[0].magnitude_of("x2") > 50 * p.antiresonances[0].magnitude


def test_peaks_from_samples_only_are_interpolated():
    fr = frequency_response(ss418())
    bare = type(fr)(
        omega=fr.omega, H=fr.H, input=fr.input, outputs=fr.outputs
    )  # no model: parabolic refinement
    (low, _), (anti,) = peaks(bare, "x1").resonances, peaks(bare, "x1").antiresonances
    maxima, minima = _grid_extrema(lambda w: h418(w)[0], 0.5, 500.0)
    assert low.omega == pytest.approx(maxima[0], rel=1e-3)
    assert anti.omega == pytest.approx(minima[0], rel=1e-3)
