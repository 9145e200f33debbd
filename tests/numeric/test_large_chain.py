"""Large chains: the path kernels against scipy's dense eigenvalues and the exact route."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl

import eomgen as eg
from eomgen.numeric import bind
from eomgen.numeric.kernels_large import path_order, path_poles, path_transfer
from eomgen.numeric.large import path_analysis
from eomgen.numeric.poles_zeros import path_model_poles


def _chain(rng: np.random.Generator, n: int, damping: float = 1.0) -> tuple[np.ndarray, ...]:
    m, k, c = rng.uniform(0.5, 2, n), rng.uniform(500, 2000, n), rng.uniform(0.5, 5, n) * damping
    M, K, C = np.diag(m), np.zeros((n, n)), np.zeros((n, n))
    for i in range(n):
        for X, v in ((K, k[i]), (C, c[i])):
            X[i, i] += v
            if i:
                X[i - 1, i - 1] += v
                X[i - 1, i] -= v
                X[i, i - 1] -= v
    perm = rng.permutation(n)  # any coordinate order
    return (*(X[np.ix_(perm, perm)] for X in (M, C, K)), perm)


def _state_matrix(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> np.ndarray:
    n = len(M)
    return np.block(
        [[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]]
    )


def _sorted(z: np.ndarray) -> np.ndarray:
    return z[np.lexsort((-z.imag, -z.real))]


@pytest.mark.parametrize(
    ("n", "damping", "seed"), [(1, 1, 0), (3, 1, 1), (12, 1, 2), (12, 300, 3), (60, 1, 4)]
)
def test_poles_match_scipy_eigenvalues(n: int, damping: float, seed: int) -> None:
    M, C, K, _ = _chain(np.random.default_rng(seed), n, damping)
    p = path_poles(M, C, K, path_order(M, C, K))
    ref = _sorted(sl.eigvals(_state_matrix(M, C, K)))
    assert p is not None
    np.testing.assert_allclose(p, ref, rtol=0, atol=1e-11 * np.abs(ref).max())


@pytest.mark.parametrize(
    ("n", "derivative", "seed"), [(2, 0, 5), (8, 0, 6), (8, 1, 7), (8, 2, 8), (30, 0, 9)]
)
def test_transfer_matches_the_rosenbrock_pencil_and_a_solve(
    n: int, derivative: int, seed: int
) -> None:
    rng = np.random.default_rng(seed)
    M, C, K, perm = _chain(rng, n)
    f, y = int(np.flatnonzero(perm == n - 1)[0]), int(np.flatnonzero(perm == n // 2)[0])
    H = path_transfer(M, C, K, path_order(M, C, K), f, y, derivative)
    A = _state_matrix(M, C, K)
    B = np.zeros((2 * n, 1))
    B[n:, 0] = np.linalg.solve(M, np.eye(n)[f])
    Cy = np.zeros((1, 2 * n))
    Cy[0, y] = 1.0
    Cy = Cy @ np.linalg.matrix_power(A, derivative)  # velocity, acceleration rows
    D = np.zeros((1, 1))
    if derivative == 2:  # the acceleration feeds the force through: y = C A x + C B u
        D = np.eye(1, 2 * n, y) @ A @ B
    # zeros: finite eigenvalues of the Rosenbrock pencil (scipy), as a sum test on few of them
    pencil = np.block([[A, B], [Cy, D]])
    z = sl.eigvals(pencil, np.diag([1.0] * (2 * n) + [0.0]))
    z = _sorted(z[np.isfinite(z) & (np.abs(z) < 1e8)])
    assert H is not None
    if (
        n <= 8
    ):  # longer chains have zero-pole pairs within round-off, cancelled (kernels_large.CANCEL)
        assert len(H.zeros) == len(z)
        gap = np.abs(H.zeros[:, None] - z[None, :]).min(axis=1)
        assert gap.max() <= 1e-8 * max(1.0, np.abs(z).max())
    s0 = 0.7 + 3.1j  # H at a point, by the factored form and by a solve
    direct = (Cy @ np.linalg.solve(s0 * np.eye(2 * n) - A, B) + D)[0, 0]
    factored = H.gain * np.prod(s0 - H.zeros) / np.prod(s0 - H.poles)
    assert abs(factored / direct - 1) < 1e-9
    dc = np.linalg.solve(K, np.eye(n)[f])[y] if derivative == 0 else 0.0
    assert H.dc_gain == pytest.approx(dc, rel=1e-12, abs=1e-300)


def test_a_free_chain_is_left_to_the_dense_route() -> None:
    M, K = np.eye(2), np.array([[1.0, -1.0], [-1.0, 1.0]])  # no ground spring: s = 0 twice
    assert path_poles(M, 0.1 * K, K, path_order(M, 0.1 * K, K)) is None


def _system(n: int) -> eg.System:
    els, prev = [], eg.GROUND
    for i in range(1, n + 1):
        els += [
            eg.Mass(f"m{i}", at=f"x{i}"),
            eg.Spring(f"k{i}", between=(prev, f"x{i}")),
            eg.Damper(f"c{i}", between=(prev, f"x{i}")),
        ]
        prev = f"x{i}"
    els.append(eg.Force("F", at=f"x{n}"))
    return eg.System(f"chain {n}", tuple(els))


@pytest.mark.parametrize(("n", "spec"), [(3, "x3"), (4, "x2"), (4, "velocity(x1)")])
def test_the_two_routes_agree_on_a_bound_chain(n: int, spec: str) -> None:
    rng = np.random.default_rng(n)
    lin = eg.linearize(eg.derive(_system(n)).eom)
    vals = {
        f"{p}{i}": float(rng.uniform(*r))
        for i in range(1, n + 1)
        for p, r in (("m", (1, 2)), ("k", (100, 900)), ("c", (0.5, 3)))
    }
    bound = bind(lin, vals)
    fast = path_analysis(bound, lin, "F", spec, path_model_poles(bound, lin))
    exact = bind(eg.transfer(lin, "F", spec), vals)  # exact elimination, roots at 40 digits
    assert fast is not None
    np.testing.assert_allclose(fast.poles, exact.poles, rtol=1e-11)
    np.testing.assert_allclose(fast.zeros, exact.zeros, rtol=1e-10, atol=1e-10)
    assert fast.dc_gain == pytest.approx(exact.dc_gain(), rel=1e-11, abs=1e-300)
    assert fast.gain == pytest.approx(exact.gain, rel=1e-11)


def test_the_dense_route_agrees_with_the_path_route_and_the_exact_one() -> None:
    from eomgen.numeric.large import dense_analysis

    n = 9  # order 18: above EXACT_ORDER
    rng = np.random.default_rng(11)
    lin = eg.linearize(eg.derive(_system(n)).eom)
    vals = {
        f"{p}{i}": float(rng.uniform(*r))
        for i in range(1, n + 1)
        for p, r in (("m", (1, 2)), ("k", (100, 900)), ("c", (0.5, 3)))
    }
    bound = bind(lin, vals)
    fast = path_analysis(bound, lin, "F", "x5")
    dense = dense_analysis(bound.state_space(["x5"], ["F"]))
    exact = bind(eg.transfer(lin, "F", "x5"), vals)
    assert fast is not None
    for route in (fast, dense):
        np.testing.assert_allclose(route.poles, exact.poles, rtol=1e-9)
        np.testing.assert_allclose(route.zeros, exact.zeros, rtol=1e-8)
        assert route.dc_gain == pytest.approx(exact.dc_gain(), rel=1e-10)
        assert route.gain == pytest.approx(exact.gain, rel=1e-8)


def test_eg_poles_of_a_bound_large_chain_takes_the_path_route() -> None:
    n = 10
    lin = eg.linearize(eg.derive(_system(n)).eom)
    vals = {
        f"{p}{i}": 1.0 + 0.1 * i if p == "m" else 500.0 + i if p == "k" else 1.0
        for i in range(1, n + 1)
        for p in "mkc"
    }
    bound = bind(lin, vals)
    ref = _sorted(sl.eigvals(_state_matrix(*(np.asarray(X) for X in (bound.M, bound.C, bound.K)))))
    np.testing.assert_allclose(eg.poles(bound), ref, atol=1e-11 * np.abs(ref).max())


def test_conjugate_pairs_of_a_near_double_root() -> None:
    from eomgen.numeric.kernels_large import conjugate_pairs

    a = -3.0 + 52.0j
    # two roots 1e-14 apart (a periodic chain has them) and their conjugates, computed
    # with round-off, in scrambled order: the pairing must stay one to one
    z = np.array([a, np.conj(a + 2e-14) + 1e-15, a + 1.5e-14, np.conj(a) - 1e-15j, -7.0 + 1e-15j])
    out = conjugate_pairs(z)
    assert out is not None
    assert out.size == z.size
    assert np.count_nonzero(out.imag == 0) == 1
    upper = np.sort_complex(out[out.imag > 0])
    np.testing.assert_array_equal(np.sort_complex(np.conj(out[out.imag < 0])), upper)
    np.testing.assert_allclose(upper, [a, a], atol=1e-13)
