"""Frequency responses of long chains against an independent direct solve, and honest refusals.

The reference is written here from first principles: the chain's M, C, K are
stamped by hand (tridiagonal) and (K - w^2 M + j w C) x = b is solved per
frequency with numpy, sharing no code with eomgen (which goes through the
derived EOM, a state space, modal sums and banded solves).
"""

from __future__ import annotations

import numpy as np
import pytest

import eomgen as eg
from eomgen.numeric import bind, frequency_response


def chain(n: int) -> eg.System:
    els, prev = [], eg.GROUND
    for i in range(1, n + 1):
        els += [
            eg.Mass(f"m{i}", at=f"x{i}"),
            eg.Spring(f"k{i}", between=(prev, f"x{i}")),
            eg.Damper(f"c{i}", between=(prev, f"x{i}")),
        ]
        prev = f"x{i}"
    els.append(eg.Force("F", at=f"x{n}"))
    return eg.System(f"chain of {n}", tuple(els))


def values(n: int) -> tuple[dict[str, float], np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(n)
    m, k, c = 1 + rng.random(n), 1e3 * (1 + rng.random(n)), 0.5 + rng.random(n)
    vals = {f"{p}{i + 1}": float(v[i]) for p, v in (("m", m), ("k", k), ("c", c)) for i in range(n)}
    return vals, m, k, c


def stamped(kc: np.ndarray) -> np.ndarray:
    """The tridiagonal matrix of springs (or dampers) k_i between x_(i-1) and x_i, x_0 = ground."""
    n = len(kc)
    K = np.zeros((n, n))
    for i in range(n):
        K[i, i] += kc[i]
        if i:  # k_i also acts on x_(i-1)
            K[i - 1, i - 1] += kc[i]
            K[i - 1, i] -= kc[i]
            K[i, i - 1] -= kc[i]
    return K


@pytest.mark.parametrize("n", [8, 40])
def test_chain_frequency_response_matches_a_direct_solve(n):
    vals, m, k, c = values(n)
    w = np.geomspace(0.01, 300.0, 400)
    lin = eg.linearize(eg.derive(chain(n)).eom)
    fr = frequency_response(bind(lin, vals).state_space(outputs=[f"x{n}", "x1"]), w)
    M, K, C = np.diag(m), stamped(k), stamped(c)
    b = np.zeros(n)
    b[-1] = 1.0  # F on the last mass
    ref = np.array([np.linalg.solve(K - wi**2 * M + 1j * wi * C, b)[[n - 1, 0]] for wi in w]).T
    assert np.abs(ref[1]).min() < 10.0 ** (-1.5 * n)  # the far output spans many decades
    err = np.abs(fr.H - ref) / np.abs(ref)
    assert err.max() < 1e-8


def test_a_response_below_the_floating_point_range_is_refused_not_nan():
    # 3 masses, F on m3: far above the corners k/c the dampers carry the links, x3 = -F/(m3 w^2),
    # x2 = j w c3 x3/(-m2 w^2), x1 = j w c2 x2/(-m1 w^2): |X1/F| = c2 c3/(m1 m2 m3 w^4), which at
    # w = 1e100 is about 1e-400, below the double range
    n = 3
    vals, *_ = values(n)
    lin = eg.linearize(eg.derive(chain(n)).eom)
    ss = bind(lin, vals).state_space(outputs=["x1"])
    with pytest.raises(eg.NumericalError, match=r"\|x1/F\| cannot be computed accurately") as err:
        frequency_response(ss, [1.0, 1e10, 1e100])
    assert "1 of the 3 frequencies, from omega = 1e+100 rad/s" in str(err.value)
    assert "up to omega = 1e+10 rad/s" in str(err.value)
    assert err.value.where == 1e100
    H = frequency_response(ss, [1.0, 1e10, 1e60]).H[0]  # representable: returned, no NaN
    assert np.isfinite(H).all()
    m1, m2, m3, c2, c3 = (vals[p] for p in ("m1", "m2", "m3", "c2", "c3"))
    assert abs(H[1]) == pytest.approx(c2 * c3 / (m1 * m2 * m3 * 1e40), rel=1e-6)
    assert abs(H[2]) == pytest.approx(c2 * c3 / (m1 * m2 * m3 * 1e240), rel=1e-12)
    tf = bind(eg.transfer(lin, "F", "x1"), vals)
    assert abs(frequency_response(tf, [1e60]).H[0, 0]) == pytest.approx(abs(H[2]), rel=1e-12)
    with pytest.raises(eg.NumericalError, match="floating-point range"):
        frequency_response(tf, [1.0, 1e100])
