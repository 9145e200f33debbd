"""Sparse binding and the lowest modes of large models, against dense scipy and textbook formulas.

Every expected value is computed here independently of eomgen: the matrices of
the test networks are stamped in the test, their dense spectra come from
scipy.linalg, the chain's frequencies from the closed form.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl
import scipy.sparse as sps

import eomgen as eg
from eomgen.numeric import bind
from eomgen.numeric.dense_cost import (
    DenseBudgetError,
    analysis_cost,
    budget,
    check,
    response_cost,
    state_space_cost,
)
from eomgen.numeric.sparse_bind import bind_sparse, output_vectors
from eomgen.numeric.sparse_modes import (
    components,
    damped_poles,
    lowest_modes,
    transfer_at,
    undamped_modes,
)


def stamped(n: int, seed: int, chords: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A connected random network: a ring plus chords, random masses, springs and dampers."""
    rng = np.random.default_rng(seed)
    M = np.diag(rng.uniform(0.5, 2.0, n))
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    edges = [(i, (i + 1) % n) for i in range(n)]
    edges += [(int(a), int(b)) for a, b in rng.integers(0, n, (chords * n // 4, 2)) if a != b]
    for a, b in edges:
        k, c = rng.uniform(50, 150), rng.uniform(0.0, 0.3)
        for X, v in ((K, k), (C, c)):
            X[a, a] += v
            X[b, b] += v
            X[a, b] -= v
            X[b, a] -= v
    for i in rng.choice(n, n // 5, replace=False):
        K[i, i] += rng.uniform(10, 100)  # some springs to the ground
    return M, C, K


def dense_poles(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> np.ndarray:
    n = len(M)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    return sl.eig(A, right=False)


def nearest_relative(found: np.ndarray, exact: np.ndarray) -> float:
    """The largest relative distance from each found value to the exact set."""
    return max(float(np.min(np.abs(exact - p)) / abs(p)) for p in found)


def test_fixed_free_chain_matches_the_closed_form():
    n, k, m = 500, 3.0e4, 2.0
    K = sps.diags(
        [-k * np.ones(n - 1), np.r_[2 * k * np.ones(n - 1), k], -k * np.ones(n - 1)], [-1, 0, 1]
    )
    w = undamped_modes(m * sps.eye(n), K, 6)
    j = np.arange(1, 7)
    exact = 2 * np.sqrt(k / m) * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1)))
    np.testing.assert_allclose(w, exact, rtol=1e-10)


@pytest.mark.parametrize("seed", [1, 2])
def test_damped_poles_match_dense_eig(seed):
    M, C, K = stamped(240, seed)
    count = 8
    found = lowest_modes(sps.csr_matrix(M), sps.csr_matrix(C), sps.csr_matrix(K), count)
    exact = dense_poles(M, C, K)
    assert found.poles.size == 2 * count
    assert nearest_relative(found.poles, exact) < 1e-8
    # they are the slowest: no exact pole is nearer the origin than the farthest found
    slowest = np.sort(np.abs(exact))[: 2 * count]
    np.testing.assert_allclose(np.sort(np.abs(found.poles)), slowest, rtol=1e-8)
    w = np.sqrt(sl.eigh(K, M, eigvals_only=True)[:count])
    np.testing.assert_allclose(found.omega, w, rtol=1e-10)


def test_rings_with_repeated_modes_match_dense():
    """Many identical rings: each mode repeats; every copy is found (solved part by part)."""
    parts, size = 12, 70
    M = np.eye(parts * size)
    K = np.zeros((parts * size, parts * size))
    for r in range(parts):
        for i in range(size):
            a, b = r * size + i, r * size + (i + 1) % size
            K[a, a] += 101.0
            K[b, b] += 100.0
            K[a, b] -= 100.0
            K[b, a] -= 100.0
    C = np.diag([0.4 if i % 3 == 0 else 0.0 for i in range(parts * size)])
    Ms, Cs, Ks = (sps.csr_matrix(X) for X in (M, C, K))
    assert len(components(Ms, Cs, Ks)) == parts
    found = lowest_modes(Ms, Cs, Ks, 30)
    exact = dense_poles(M, C, K)
    np.testing.assert_allclose(np.sort(np.abs(found.poles)), np.sort(np.abs(exact))[:60], rtol=1e-8)
    w = np.sqrt(sl.eigh(K, eigvals_only=True)[:30])
    np.testing.assert_allclose(found.omega, w, rtol=1e-10)


def test_undamped_model_has_poles_on_the_axis():
    M, _, K = stamped(100, 3)
    found = lowest_modes(M, np.zeros_like(M), K, 4)
    np.testing.assert_array_equal(found.poles.real, 0.0)
    np.testing.assert_allclose(np.abs(found.poles[::2]), found.omega, rtol=1e-12)


def test_free_mode_is_found_at_zero():
    M, C, K = stamped(120, 4)
    K -= np.diag(np.diag(K) - (-K + np.diag(np.diag(K))).sum(axis=1))  # no spring to ground
    assert abs(np.linalg.eigvalsh(K)[0]) < 1e-9
    w = undamped_modes(M, K, 3)
    assert w[0] < 1e-5
    np.testing.assert_allclose(w[1:], np.sqrt(sl.eigh(K, M, eigvals_only=True)[1:3]), rtol=1e-9)
    p = damped_poles(M, C, K, 3)
    exact = dense_poles(M, C, K)
    assert np.min(np.abs(p)) < 1e-6
    big = p[np.abs(p) > 1e-6]
    assert nearest_relative(big, exact) < 1e-8


def test_transfer_at_matches_a_dense_solve():
    M, C, K = stamped(90, 5)
    b = np.zeros(90)
    b[3] = 1.0
    c = np.zeros(90)
    c[40] = 1.0
    w = np.array([0.0, 1.0, 7.5, 30.0])
    z = np.zeros(90)
    H = transfer_at(M, C, K, (b, z, z), (c, z, z), (0.0, 0.0, 0.0), w)
    exact = [c @ np.linalg.solve(K + 1j * x * C - x * x * M, b) for x in w]
    np.testing.assert_allclose(H, exact, rtol=1e-10)


def chain_system(n: int) -> eg.System:
    elements = [eg.Force("F", at=f"x{n}")]
    for i in range(1, n + 1):
        other = eg.GROUND if i == 1 else f"x{i - 1}"
        elements += [
            eg.Mass(f"m{i}", at=f"x{i}"),
            eg.Spring(f"k{i}", between=(f"x{i}", other)),
            eg.Damper(f"c{i}", between=(f"x{i}", other)),
        ]
    return eg.System("chain", tuple(elements))


def test_sparse_binding_equals_the_dense_binding():
    system = chain_system(6)
    lin = eg.linearize(eg.derive(system).eom)
    values = {f"m{i}": 1.0 + i for i in range(1, 7)}
    values |= {f"k{i}": 100.0 * i for i in range(1, 7)} | {f"c{i}": 0.1 * i for i in range(1, 7)}
    dense = bind(lin, values)
    sparse = bind_sparse(lin, values)
    for a, b in (
        (dense.M, sparse.M),
        (dense.C, sparse.C),
        (dense.K, sparse.K),
        (dense.B0, sparse.B0),
    ):
        np.testing.assert_array_equal(np.asarray(a), b.toarray())
    assert sparse.nnz == 6 + 16 + 16
    # DC gain x6/F by a sparse solve and by the bound transfer function (two routes)
    H = bind(eg.transfer(lin, "F", "x6"), values)
    y = output_vectors(sparse, "x6", "F")
    b0 = sparse.B0[:, [0]].toarray().ravel()
    z = np.zeros(6)
    at = transfer_at(sparse.M, sparse.C, sparse.K, (b0, z, z), (y.cq, y.cv, y.ca), y.d, [0.0, 2.0])
    np.testing.assert_allclose(at, H.evaluate(np.array([0.0, 2.0j])), rtol=1e-10)
    assert at[0].real == pytest.approx(sum(1 / (100.0 * i) for i in range(1, 7)), rel=1e-12)


def test_sparse_binding_names_a_missing_value():
    lin = eg.linearize(eg.derive(chain_system(2)).eom)
    with pytest.raises(eg.UnboundParameterError, match="no value for"):
        bind_sparse(lin, {"m1": 1.0})


def test_costs_and_budget(monkeypatch):
    assert state_space_cost(1000).states == 2000
    assert analysis_cost(3333).flops > 1e13  # 6666 states: eig of A and a QZ
    assert response_cost(10).bytes > state_space_cost(10).bytes
    check("step", "car", state_space_cost(2), "nothing")  # small: no error
    with pytest.raises(DenseBudgetError, match=r"analyze: 'network' has 66,666 states.*--modes"):
        check("analyze", "network", analysis_cost(33_333), "eomgen analyze --modes 20")
    monkeypatch.setenv("EOMGEN_DENSE_MEMORY", "500M")
    monkeypatch.setenv("EOMGEN_DENSE_FLOPS", "1e6")
    assert budget() == (5e8, 1e6)
    with pytest.raises(DenseBudgetError, match="1e\\+06 flops"):
        check("step", "car", state_space_cost(100), "x")
    monkeypatch.setenv("EOMGEN_DENSE_FLOPS", "lots")
    with pytest.raises(DenseBudgetError, match="EOMGEN_DENSE_FLOPS='lots'"):
        budget()


def test_dense_binding_and_state_space_check_the_budget(monkeypatch):
    lin = eg.linearize(eg.derive(chain_system(30)).eom)
    values = {f"{p}{i}": 1.0 for p in "mkc" for i in range(1, 31)}
    monkeypatch.setenv("EOMGEN_DENSE_MEMORY", "10k")
    with pytest.raises(DenseBudgetError, match=r"bind: 'chain' has 60 states.*bind_sparse"):
        bind(lin, values)
    monkeypatch.setenv("EOMGEN_DENSE_MEMORY", "1M")
    b = bind(lin, values)
    monkeypatch.setenv("EOMGEN_DENSE_FLOPS", "100")
    with pytest.raises(DenseBudgetError, match="state_space: 'chain' has 60 states"):
        b.state_space(["x30"], ["F"])
    assert bind_sparse(lin, values).K.nnz == 30 + 2 * 29  # the sparse route has no such limit
