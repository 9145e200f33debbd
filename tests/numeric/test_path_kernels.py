"""The path kernels at scale: poles and zeros of long chains against scipy's dense eigensolvers.

Clustered roots: a periodic chain has clusters of near-multiple poles (copies of one
mode localized in each period, 10^-16 apart). Each pole is matched one to one with
a dense eigenvalue (the assignment that minimizes the total distance) and must agree
to 1e-8 relative; for every cluster of dense eigenvalues closer than 1e-6 relative to
one another, the means must agree to 1e-9 (the mean of a cluster is well-conditioned
even where its members are not).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl
from scipy.optimize import linear_sum_assignment

from eomgen.numeric.kernels_aberth import Tree, cut
from eomgen.numeric.kernels_large import path_order, path_poles, path_transfer
from eomgen.numeric.kernels_pivots import Blocks, log_derivative
from eomgen.numeric.kernels_repulsion import repulsion


def _matrices(m: np.ndarray, k: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, ...]:
    """M, C, K of ground -(k1, c1)- m1 -(k2, c2)- m2 ... (built here, not by eomgen)."""
    n = m.size
    M, K, C = np.diag(m), np.zeros((n, n)), np.zeros((n, n))
    for X, v in ((K, k), (C, c)):
        for i in range(n):
            X[i, i] += v[i]
            if i:
                X[i - 1, i - 1] += v[i]
                X[i - 1, i] -= v[i]
                X[i, i - 1] -= v[i]
    return M, C, K


def _periodic(n: int) -> tuple[np.ndarray, ...]:
    i = np.arange(1, n + 1)
    return _matrices(1 + 0.1 * (i % 7), 1000.0 + 37 * (i % 11), 2 + 0.3 * (i % 5))


def _random(n: int, seed: int, damping: float = 1.0) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    return _matrices(
        rng.uniform(0.5, 2, n), rng.uniform(500, 2000, n), rng.uniform(0.5, 5, n) * damping
    )


def _dense_poles(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> np.ndarray:
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    return sl.eigvals(A)


def _agree(found: np.ndarray, ref: np.ndarray, rtol: float = 1e-8) -> None:
    """One-to-one agreement to rtol; cluster means to 1e-9 (see the module docstring)."""
    assert found.size == ref.size
    dist = np.abs(found[:, None] - ref[None, :])
    rows, cols = linear_sum_assignment(dist)
    rel = dist[rows, cols] / np.abs(ref[cols])
    assert rel.max() <= rtol, f"worst pole off by {rel.max():.2e}"
    near = np.abs(ref[:, None] - ref[None, :]) <= 1e-6 * np.abs(ref)[:, None]
    for group in {tuple(np.flatnonzero(row)) for row in near if row.sum() > 1}:
        members = [r for r, cc in zip(rows, cols, strict=True) if cc in group]
        mean_found = found[members].mean()
        mean_ref = ref[list(group)].mean()
        assert abs(mean_found - mean_ref) <= 1e-9 * abs(mean_ref)


def _cells(cell: int, copies: int, seed: int) -> tuple[np.ndarray, ...]:
    """A chain of ``copies`` of one random cell: modes localized in a cell come in clusters."""
    rng = np.random.default_rng(seed)
    m, k, c = (
        np.tile(rng.uniform(lo, hi, cell), copies) for lo, hi in ((0.5, 2), (500, 2000), (0.5, 5))
    )
    return _matrices(m, k, c)


@pytest.mark.parametrize(
    ("copies", "seed"), [(4, 0), pytest.param(8, 2, marks=pytest.mark.slow)]
)  # 8 copies: clusters of 7 roots 1e-7 wide, where two points once settled on one root
def test_poles_of_a_periodic_chain_with_clustered_modes(copies: int, seed: int) -> None:
    M, C, K = _cells(60, copies, seed)
    p = path_poles(M, C, K, path_order(M, C, K))
    assert p is not None
    ref = _dense_poles(M, C, K)
    gaps = np.abs(ref[:, None] - ref[None, :]) + np.diag(np.full(ref.size, np.inf))
    assert (gaps.min(axis=1) <= 1e-12 * np.abs(ref)).sum() >= 100  # it has clusters
    _agree(p, ref)
    assert np.array_equal(np.sort_complex(p[p.imag > 0]), np.sort_complex(np.conj(p[p.imag < 0])))


@pytest.mark.parametrize(("n", "seed", "damping"), [(150, 1, 1.0), (200, 2, 30.0), (60, 3, 300.0)])
def test_poles_of_random_chains(n: int, seed: int, damping: float) -> None:
    # damping 300: most modes overdamped, real poles; 30: complex and real mixed
    M, C, K = _random(n, seed, damping)
    perm = np.random.default_rng(seed).permutation(n)  # any coordinate order
    M, C, K = (X[np.ix_(perm, perm)] for X in (M, C, K))
    p = path_poles(M, C, K, path_order(M, C, K))
    assert p is not None
    _agree(p, _dense_poles(M, C, K))


def test_poles_of_a_path_with_non_reciprocal_damping() -> None:
    # C not symmetric (a follower-type coupling): upper and lower bands differ
    M, C, K = _random(120, 4)
    C[np.arange(119), np.arange(1, 120)] *= 0.7
    p = path_poles(M, C, K, path_order(M, C, K))
    assert p is not None
    _agree(p, _dense_poles(M, C, K))


@pytest.mark.slow
@pytest.mark.parametrize("n", [500, 1000])
def test_poles_of_long_periodic_chains(n: int) -> None:
    M, C, K = _periodic(n)
    p = path_poles(M, C, K, path_order(M, C, K))
    assert p is not None
    _agree(p, _dense_poles(M, C, K))


def test_zeros_of_the_drive_point_are_the_roots_of_the_shorter_chain() -> None:
    n = 200
    M, C, K = _periodic(n)
    H = path_transfer(M, C, K, path_order(M, C, K), n - 1, n - 1)
    assert H is not None
    head = _dense_poles(M[:-1, :-1], C[:-1, :-1], K[:-1, :-1])  # x_n/F = det Z_head / det Z
    cancelled = 2 * n - H.poles.size
    assert H.zeros.size + cancelled == head.size
    gap = np.abs(H.zeros[:, None] - head[None, :]).min(axis=1) / np.abs(H.zeros)
    assert gap.max() <= 1e-8


def test_zeros_of_a_transfer_across_the_chain_match_the_rosenbrock_pencil() -> None:
    # three links apart: the pencil's infinite eigenvalues (relative degree) stay few,
    # its finite ones accurate
    n, f, y = 120, 63, 60
    M, C, K = _random(n, 5)
    H = path_transfer(M, C, K, path_order(M, C, K), f, y)
    assert H is not None
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    B = np.zeros((2 * n, 1))
    B[n + f, 0] = 1.0 / M[f, f]
    Cy = np.eye(1, 2 * n, y)
    pencil = np.block([[A, B], [Cy, np.zeros((1, 1))]])
    z = sl.eigvals(pencil, np.diag([1.0] * (2 * n) + [0.0]))
    z = z[np.isfinite(z) & (np.abs(z) < 1e8)]
    gap = np.abs(H.zeros[:, None] - z[None, :]).min(axis=1) / np.abs(H.zeros)
    assert gap.max() <= 1e-8
    s0 = 1.3 + 20.7j  # the factored form against a solve
    direct = np.linalg.solve(M * s0**2 + C * s0 + K, np.eye(n)[f])[y]
    factored = H.gain * np.prod(s0 - H.zeros) / np.prod(s0 - H.poles)
    assert abs(factored / direct - 1) < 1e-8


def test_two_models_in_turn_do_not_share_roots() -> None:
    # the kernel keeps the last path's block roots for the zeros: never another path's
    first, second = _random(80, 6), _random(80, 7)
    for M, C, K in (first, second, first):
        order = path_order(M, C, K)
        p = path_poles(M, C, K, order)
        H = path_transfer(M, C, K, order, 79, 79, poles=p)
        assert p is not None
        assert H is not None
        _agree(p, _dense_poles(M, C, K))
        head = _dense_poles(M[:-1, :-1], C[:-1, :-1], K[:-1, :-1])
        gap = np.abs(H.zeros[:, None] - head[None, :]).min(axis=1) / np.abs(H.zeros)
        assert gap.max() <= 1e-8


def test_log_derivative_at_a_root_of_the_leading_block() -> None:
    # the start of a merge is a root of its left half: there the pivot of that row
    # vanishes; the continuants must still give f'/f of the whole block
    n = 40
    diag = np.tile([1.0, 0.0, 1.0], (n, 1))
    band = np.tile([0.0, 0.0, 0.5], (n - 1, 1))
    K = np.diag(diag[:, 2]) + np.diag(band[:, 2], 1) + np.diag(band[:, 2], -1)
    lead = np.linalg.eigvalsh(K[:32, :32])
    s = 1j * np.sqrt(lead[lead > 0][:5])  # s^2 + lambda = 0: roots of the leading block
    roots = np.concatenate(
        [1j * np.sqrt(np.linalg.eigvalsh(K)), -1j * np.sqrt(np.linalg.eigvalsh(K))]
    )
    expected = (1.0 / (s[:, None] - roots[None, :])).sum(axis=1)
    got = log_derivative(Blocks.of(diag, band, band, [(0, n)]), s[None, :])[0]
    np.testing.assert_allclose(got, expected, rtol=1e-9)


def test_log_derivative_of_several_blocks_at_once() -> None:
    rng = np.random.default_rng(8)
    n = 30
    diag = np.column_stack([rng.uniform(1, 2, n), rng.uniform(0, 1, n), rng.uniform(5, 9, n)])
    up = np.column_stack([np.zeros(n - 1), rng.uniform(-1, 0, n - 1), rng.uniform(-3, -1, n - 1)])
    low = up * rng.uniform(0.5, 1.5, up.shape)
    spans = [(0, 30), (3, 11), (20, 21)]
    z = rng.normal(size=(3, 4)) + 1j * rng.normal(size=(3, 4))
    got = log_derivative(Blocks.of(diag, up, low, spans), z)

    def Z(s: complex, a: int, b: int) -> np.ndarray:
        q = lambda c: (c[:, 0] * s + c[:, 1]) * s + c[:, 2]  # noqa: E731
        return np.diag(q(diag[a:b])) + np.diag(q(up[a : b - 1]), 1) + np.diag(q(low[a : b - 1]), -1)

    for i, (a, b) in enumerate(spans):
        for j, s in enumerate(z[i]):
            h = 1e-6  # f'/f by central differences of numpy's determinant
            ratio = (np.linalg.det(Z(s + h, a, b)) - np.linalg.det(Z(s - h, a, b))) / (
                2 * h * np.linalg.det(Z(s, a, b))
            )
            assert abs(got[i, j] - ratio) <= 1e-6 * abs(ratio)


def test_repulsion_sums_far_boxes_by_expansions_and_near_ones_exactly() -> None:
    rng = np.random.default_rng(9)
    n = 1500  # above kernels_repulsion.FAR_FIELD: the expanded route
    z = (-rng.uniform(1, 5, n) + 1j * np.linspace(0.5, 65, n))[None, :]
    mirrored = np.ones((1, n), dtype=bool)
    z[0, :40], mirrored[0, :40] = -rng.uniform(0, 100, 40), False  # real points
    used = np.ones((1, n), dtype=bool)
    cols = np.arange(0, n, 7)
    got = repulsion(z, mirrored, used, np.zeros(cols.size, dtype=int), cols)
    sources = np.concatenate([z[0], np.conj(z[0, mirrored[0]])])
    for g, c in zip(got, cols.tolist(), strict=True):
        x = z[0, c]
        others = np.delete(sources, c)  # itself out; its own image, if any, stays
        exact = (1.0 / (x - others)).sum()
        assert abs(g - exact) <= 1e-5 * np.abs(1.0 / (x - others)).sum()


def test_blocks_are_cut_on_powers_of_two() -> None:
    assert [cut(0, 2000), cut(0, 1999), cut(1001, 2000), cut(1024, 2000)] == [
        1024,
        1024,
        1024,
        1536,
    ]
    for a, b in [(0, 33), (5, 200), (1000, 1003)]:
        m = cut(a, b)
        assert a < m < b


def test_a_tree_gives_the_roots_of_any_block() -> None:
    M, C, K = _random(100, 10)  # already in path order
    i = np.arange(100)
    diag = np.column_stack([X[i, i] for X in (M, C, K)])
    up = np.column_stack([X[i[:-1], i[1:]] for X in (M, C, K)])
    tree = Tree(diag, up, up)
    for a, b in [(0, 100), (0, 37), (37, 100), (50, 51)]:
        z = tree.roots(a, b)
        assert z is not None
        _agree(z, _dense_poles(M[a:b, a:b], C[a:b, a:b], K[a:b, a:b]))
