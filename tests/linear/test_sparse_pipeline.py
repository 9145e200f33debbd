"""The symbolic pipeline is sparse: M, C, K, A, B, C, D against an independent numpy stamp (issue 10, class 5).

Each model is stamped here element by element into numpy arrays at random
parameter values (a spring k between nodes i and j adds k to K[i, i] and
K[j, j] and -k to K[i, j] and K[j, i]; a mass to M[i, i]), sharing no code
with eomgen; the state matrices of the stamp are the textbook
A = [[0, I], [-M^-1 K, -M^-1 C]], B = [[0], [M^-1 b]]. Where nodes are
massless the realization differs from the textbook one, so its transfer
function C (sI - A)^-1 B + D is compared with e^T (M s^2 + C s + K)^-1 b at
random complex s. The size tests check that no step densifies: a 300-mass
chain's matrices are sparse-typed and hold the nonzeros the stamp predicts.
"""

from __future__ import annotations

import random

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.linear import linearize, state_space
from eomgen.linear.descriptor import descriptor, reduce_descriptor
from eomgen.linear.generic import GenericPoint
from eomgen.linear.outputs import Coefficients
from eomgen.linear.rows import Rows, by_shape, solve

G = eg.GROUND


def chain(n: int, massless: frozenset[int] = frozenset()) -> eg.System:
    els: list[object] = []
    prev = G
    for i in range(1, n + 1):
        if i not in massless:
            els.append(eg.Mass(f"m{i}", at=f"x{i}"))
        els += [
            eg.Spring(f"k{i}", between=(prev, f"x{i}")),
            eg.Damper(f"c{i}", between=(prev, f"x{i}")),
        ]
        prev = f"x{i}"
    els.append(eg.Force("F", at=f"x{n}"))
    return eg.System(f"chain{n}", tuple(els))


def network(masses: int, links: int, seed: int, massless: int = 0) -> tuple[eg.System, list]:
    """A random spring-damper network (not a path); also returns its element list for the stamp."""
    rng = random.Random(seed)
    nodes = [f"x{i}" for i in range(masses)]
    stamp: list[tuple[str, str, str, str]] = []  # (kind, name, node a, node b)
    els: list[object] = []
    for i, x in enumerate(nodes):
        if i >= massless:
            els.append(eg.Mass(f"m{i}", at=x))
            stamp.append(("mass", f"m{i}", x, x))
        els.append(eg.Spring(f"g{i}", between=(x, G)))
        stamp.append(("spring", f"g{i}", x, G))
    for e in range(links):
        a, b = rng.sample(nodes, 2)
        kind = rng.choice(["spring", "damper"])
        name = f"{kind[0]}{e}"
        els.append((eg.Spring if kind == "spring" else eg.Damper)(name, between=(a, b)))
        stamp.append((kind, name, a, b))
    for i in range(massless):  # a damper to ground keeps each massless node first order
        els.append(eg.Damper(f"z{i}", between=(nodes[i], G)))
        stamp.append(("damper", f"z{i}", nodes[i], G))
    els.append(eg.Force("F", at=nodes[-1]))
    return eg.System(f"net{masses}", tuple(els)), stamp


def numpy_stamp(names: list[str], stamp: list, values: dict[str, float]):
    """M, C, K of the element list, stamped in numpy."""
    n = len(names)
    at = {x: i for i, x in enumerate(names)}
    M, C, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    for kind, name, a, b in stamp:
        v = values[name]
        if kind == "mass":
            M[at[a], at[a]] += v
            continue
        X = K if kind == "spring" else C
        for p, q, sign in ((a, a, 1), (b, b, 1), (a, b, -1), (b, a, -1)):
            if p != G and q != G:
                X[at[p], at[q]] += sign * v
    return M, C, K


def chain_stamp(n: int, massless: frozenset[int] = frozenset()) -> list:
    out = []
    prev = G
    for i in range(1, n + 1):
        if i not in massless:
            out.append(("mass", f"m{i}", f"x{i}", f"x{i}"))
        out += [("spring", f"k{i}", prev, f"x{i}"), ("damper", f"c{i}", prev, f"x{i}")]
        prev = f"x{i}"
    return out


def values_of(symbols, seed: int) -> dict[str, float]:
    rng = random.Random(seed)
    return {str(x): rng.uniform(0.5, 3.0) for x in sorted(symbols, key=str)}


def num(X: sp.MatrixBase, values: dict[str, float]) -> np.ndarray:
    out = np.zeros(X.shape)
    subs = {x: values[str(x)] for x in X.free_symbols}
    for (i, j), e in X.todok().items():
        out[i, j] = float(e.xreplace(subs))
    return out


def textbook(M: np.ndarray, C: np.ndarray, K: np.ndarray, b: np.ndarray):
    n = M.shape[0]
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ C]])
    B = np.concatenate([np.zeros(n), Mi @ b])[:, None]
    return A, B


def state_order(ss: eg.StateSpace, names: list[str]) -> list[int]:
    """The stamp's state order (positions, then velocities) in the realization's labels."""
    labels = list(ss.state_labels)
    return [labels.index(x) for x in names] + [labels.index(f"{x}'") for x in names]


@pytest.mark.parametrize("method", [eg.newton, eg.lagrange])
def test_chain_matrices_match_numpy_stamp(method):
    n = 25
    lin = linearize(eg.derive(chain(n), method=method).eom)
    names = [f"x{i}" for i in range(1, n + 1)]
    vals = values_of(lin.M.free_symbols | lin.C.free_symbols | lin.K.free_symbols, 1)
    M, C, K = numpy_stamp(names, chain_stamp(n), vals)
    for X, Y in ((lin.M, M), (lin.C, C), (lin.K, K)):
        assert isinstance(X, sp.ImmutableSparseMatrix)
        assert np.allclose(num(X, vals), Y)
    ss = state_space(lin, outputs=[f"x{n}"])
    b = np.zeros(n)
    b[-1] = 1.0
    A0, B0 = textbook(M, C, K, b)
    p = state_order(ss, names)
    assert np.allclose(num(ss.A, vals)[np.ix_(p, p)], A0)
    assert np.allclose(num(ss.B, vals)[p], B0)
    C0 = np.zeros((1, 2 * n))
    C0[0, n - 1] = 1.0
    assert np.allclose(num(ss.C, vals)[:, p], C0)
    assert np.allclose(num(ss.D, vals), 0)


def test_random_network_matrices_match_numpy_stamp():
    system, stamp = network(14, 30, seed=5)
    lin = linearize(eg.derive(system).eom)
    names = list(lin.names)
    syms = set().union(*(X.free_symbols for X in (lin.M, lin.C, lin.K)))
    vals = values_of(syms, 2)
    M, C, K = numpy_stamp(names, stamp, vals)
    assert np.allclose(num(lin.M, vals), M)
    assert np.allclose(num(lin.C, vals), C)
    assert np.allclose(num(lin.K, vals), K)
    ss = state_space(lin)  # every coordinate is an output
    b = np.zeros(len(names))
    b[names.index("x13")] = 1.0
    A0, B0 = textbook(M, C, K, b)
    p = state_order(ss, names)
    assert np.allclose(num(ss.A, vals)[np.ix_(p, p)], A0)
    assert np.allclose(num(ss.B, vals)[p], B0)
    assert np.allclose(
        num(ss.C, vals)[:, p], np.hstack([np.eye(len(names)), 0 * np.eye(len(names))])
    )
    assert ss.outputs == tuple(names)


def frequency_check(ss: eg.StateSpace, M, C, K, b, out: np.ndarray, vals, seed: int) -> None:
    """C (sI - A)^-1 B + D equals out^T (M s^2 + C s + K)^-1 b at random complex s."""
    A, B, Cm, D = (num(X, vals) for X in (ss.A, ss.B, ss.C, ss.D))
    rng = random.Random(seed)
    for _ in range(3):
        s = complex(rng.uniform(-2, 2), rng.uniform(0.3, 3))
        h_ss = (Cm @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D)[0, 0]
        h = out @ np.linalg.solve(M * s**2 + C * s + K, b)
        assert abs(h_ss - h) <= 1e-8 * max(1.0, abs(h))


def test_chain_with_massless_nodes_reduces_sparsely_and_agrees():
    n, massless = 12, frozenset({2, 5, 6, 9})
    lin = linearize(eg.derive(chain(n, massless)).eom)
    names = list(lin.names)
    syms = set().union(*(X.free_symbols for X in (lin.M, lin.C, lin.K)))
    vals = values_of(syms, 3)
    M, C, K = numpy_stamp(names, chain_stamp(n, massless), vals)
    ss = state_space(lin, outputs=[f"x{n}", "x5"])
    # each massless node keeps one state (its position, held by a damper)
    assert ss.n_states == 2 * (n - len(massless)) + len(massless)
    b = np.zeros(n)
    b[-1] = 1.0
    for row, y in enumerate((f"x{n}", "x5")):
        one = eg.StateSpace(ss.A, ss.B, ss.C[row, :], ss.D[row, :], ss.states, ss.inputs, (y,))
        out = np.zeros(n)
        out[names.index(y)] = 1.0
        frequency_check(one, M, C, K, b, out, vals, row)


def test_network_with_massless_nodes_agrees():
    system, stamp = network(10, 16, seed=8, massless=3)
    lin = linearize(eg.derive(system).eom)
    names = list(lin.names)
    syms = set().union(*(X.free_symbols for X in (lin.M, lin.C, lin.K)))
    vals = values_of(syms, 4)
    M, C, K = numpy_stamp(names, stamp, vals)
    ss = state_space(lin, outputs=["x9"])
    b = np.zeros(len(names))
    b[names.index("x9")] = 1.0
    frequency_check(ss, M, C, K, b, b, vals, 7)


def test_a_300_mass_chain_stays_sparse():
    n = 300
    lin = linearize(eg.derive(chain(n)).eom)
    ss = state_space(lin, outputs=[f"x{n}"])
    for X in (ss.A, ss.B, ss.C, ss.D):
        assert isinstance(X, sp.ImmutableSparseMatrix)
    # A: n ones (q' = v), and the tridiagonal -M^-1 K and -M^-1 C: 2 (3n - 2)
    assert len(ss.A.todok()) == n + 2 * (3 * n - 2)
    assert len(ss.B.todok()) == 1
    assert len(ss.C.todok()) == 1
    assert not ss.D.todok()
    ode = reduce_descriptor(descriptor(lin, ["F"], set()))
    assert ode.A.nnz == n + 2 * (3 * n - 2)
    assert ode.E.is_identity()


def test_outputs_store_their_nonzeros():
    n = 200
    lin = linearize(eg.derive(chain(n)).eom)
    y = eg.output(lin, "x7 - x3")
    assert isinstance(y.cq, Coefficients)
    assert y.cq.nonzero() == {6: 1, 2: -1}
    assert len(y.cq) == n
    assert (y.cq[6], y.cq[0], y.cq[-1]) == (1, 0, 0)
    assert tuple(y.cq) == tuple(1 if j == 6 else -1 if j == 2 else 0 for j in range(n))
    assert y.cq == tuple(y.cq)
    assert y.cv == (0,) * n


def test_by_shape_is_the_direct_computation():
    rng = random.Random(11)
    syms = sp.symbols("a b c k1 k2 k9 k10 m1 m2", positive=True) + sp.symbols("u v")
    tidy = by_shape(lambda e: sp.factor(sp.cancel(e)))

    def term():
        e = sp.Rational(rng.choice([-3, -2, -1, 1, 2, 5]), rng.choice([1, 1, 2, 3]))
        for x in rng.sample(syms, rng.randint(1, 3)):
            e *= x ** rng.choice([-1, 1, 1, 2])
        return e

    for _ in range(60):
        num_ = sp.Add(*[term() for _ in range(rng.randint(1, 3))])
        den = sp.Add(*[term() for _ in range(rng.randint(1, 2))])
        e = num_ / den if rng.random() < 0.7 else num_
        direct = sp.factor(sp.cancel(e))
        assert tidy(e) == direct
        assert sp.srepr(tidy(e)) == sp.srepr(direct)
    k = sp.symbols("k1:14", positive=True)
    m = sp.symbols("m1:14", positive=True)
    for i in range(12):  # one shape along a chain (k9, k10 sort unlike their names)
        for e in (
            (-k[i] - k[i + 1]) / m[i],
            (k[i + 1] - k[i]) / (m[i] * k[i] + m[i + 1]),
            2 * k[i] * m[i] + 2 * m[i + 1],  # factors as 2*(...), unevaluated
        ):
            assert sp.srepr(tidy(e)) == sp.srepr(sp.factor(sp.cancel(e)))
    x = sp.Symbol("x")
    assert tidy(sp.sin(x) / x + 1) == sp.factor(sp.cancel(sp.sin(x) / x + 1))  # not a shape


def test_rows_solve_and_generic_rank_match_sympy():
    rng = random.Random(4)
    a, b, c = sp.symbols("a b c", positive=True)
    pool = [0, 0, 0, 1, 2, a, b, a + c, -b]
    for _ in range(15):
        n = rng.randint(1, 4)
        X = sp.Matrix(n, n, lambda i, j: rng.choice(pool) + (a + i + 1 if i == j else 0))
        R = sp.Matrix(n, 2, lambda i, j: rng.choice(pool))
        got = solve(Rows.from_matrix(X), Rows.from_matrix(R)).to_matrix()
        at = {a: 1.3, b: 0.7, c: 2.1}  # X x = R, checked at a point
        lhs = np.array((X * got).xreplace(at).evalf(), dtype=float)
        assert np.allclose(lhs, np.array(R.xreplace(at), dtype=float))
        W = sp.Matrix(rng.randint(1, 4), rng.randint(1, 5), lambda i, j: rng.choice(pool))
        order = list(range(W.cols))
        rng.shuffle(order)
        keep: list[int] = []
        for j in order:  # the greedy choice, by sympy's rank
            if W.extract(list(range(W.rows)), [*keep, j]).rank() == len(keep) + 1:
                keep.append(j)
        assert GenericPoint([a, b, c]).independent(Rows.from_matrix(W), order) == keep
