"""Step figures of one mode in closed form against the textbook step response and the sampled route.

The reference is the exact analytic unit step of wn^2/(s^2 + 2 zeta wn s + wn^2), written
here for each damping regime; its last exit from the band is found by a dense grid
and scipy's ``brentq`` (no code shared with eomgen).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import optimize

import eomgen as eg
from eomgen.study.stepfigures import step_figures

K, M = 5e4, 500.0  # 4.9 as declared: wn = 10 rad/s
WN = np.sqrt(K / M)
ZETAS = [
    0.02,
    0.1,
    0.3,
    0.5,
    0.7,
    0.9,
    0.99,
    0.999,
    0.9999,
    1.0001,
    1.001,
    1.01,
    1.1,
    1.5,
    3.0,
    10.0,
]


def unit_step(t: np.ndarray, z: float, wn: float = WN) -> np.ndarray:
    """y(t)/y_ss of wn^2/(s^2 + 2 z wn s + wn^2) from rest."""
    if z < 1:
        wd = wn * np.sqrt(1 - z**2)
        return 1 - np.exp(-z * wn * t) * (np.cos(wd * t) + z / np.sqrt(1 - z**2) * np.sin(wd * t))
    r = wn * np.sqrt(z**2 - 1)
    p1, p2 = -z * wn + r, -z * wn - r
    return 1 - (p2 * np.exp(p1 * t) - p1 * np.exp(p2 * t)) / (p2 - p1)


def last_exit(z: float, band: float) -> float:
    """The last time |y/y_ss - 1| = band: a dense grid, then brentq on the exact response."""
    horizon = 60 / (z * WN) if z < 1 else 60 / (WN * (z - np.sqrt(z**2 - 1)))
    t = np.linspace(0, horizon, 400_001)
    dev = np.abs(unit_step(t, z) - 1) - band
    j = np.flatnonzero(dev > 0)[-1]
    return optimize.brentq(lambda s: abs(unit_step(s, z) - 1) - band, t[j], t[j + 1], xtol=1e-14)


@pytest.mark.parametrize("zeta", ZETAS)
def test_textbook_settling_and_overshoot_of_a_grid_of_zeta(zeta):
    P = eg.problem("4.9")  # x/F = 1/(m s^2 + c s + k): y_ss = 1/k
    c = 2 * zeta * np.sqrt(K * M)
    r = eg.sweep(P, {"c": [c]}, ["settling_time_2pct", "settling_time_5pct", "overshoot", "zeta"])
    assert r["zeta"][0, 0] == pytest.approx(zeta, rel=1e-12)
    for key, band in (("settling_time_2pct", 0.02), ("settling_time_5pct", 0.05)):
        assert r[key][0] == pytest.approx(last_exit(zeta, band), rel=1e-9), key
    over = 100 * np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)) if zeta < 1 else 0.0
    assert r["overshoot"][0] == pytest.approx(over, rel=1e-9, abs=1e-9)


def test_closed_form_equals_the_sampled_route():
    """Two routes: a third pole with zero residue sends the same response to the sampler."""
    rng = np.random.default_rng(7)
    n = 400
    z = np.exp(rng.uniform(np.log(0.01), np.log(5), n))
    wn = np.exp(rng.uniform(0, 3, n))
    root = np.sqrt((z**2 - 1).astype(complex))
    p = np.stack([-z * wn + wn * root, -z * wn - wn * root], axis=1)
    # residues of (b1 s + b0)/((s - p1)(s - p2)): a zero in the numerator too
    b1, b0 = rng.normal(size=n), wn**2 * rng.uniform(0.2, 2, n)
    res = np.stack(
        [(b1 * p[:, 0] + b0) / (p[:, 0] - p[:, 1]), (b1 * p[:, 1] + b0) / (p[:, 1] - p[:, 0])],
        axis=1,
    )
    closed = step_figures(p, res, np.zeros(n))
    p3 = np.concatenate([p, np.full((n, 1), -1.0 + 0j)], axis=1)
    r3 = np.concatenate([res, np.zeros((n, 1), complex)], axis=1)
    sampled = step_figures(p3, r3, np.zeros(n))
    for key in ("settling_time_2pct", "settling_time_5pct"):
        np.testing.assert_allclose(closed[key], sampled[key], rtol=1e-9, err_msg=key)
    # the sampler's window ends within 0.5 % of the final value: a smaller overshoot may be
    # missed there (documented); the closed form finds it, never less than the sampler
    big = sampled["overshoot"] > 0.5
    np.testing.assert_allclose(closed["overshoot"][big], sampled["overshoot"][big], rtol=1e-9)
    assert (closed["overshoot"] >= sampled["overshoot"] - 1e-9).all()
