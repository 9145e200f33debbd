"""The direct builders of sympy objects give exactly what sympy's evaluation gives.

``eomgen.notation.dot``, ``square``, ``product`` and
``eomgen.derivation.sparse.sparse_matrix`` skip sympy's evaluation on the
main derivation path for speed; each is compared here with the plain sympy
construction (``diff``, ``**``, ``Mul``, ``ImmutableSparseMatrix``) on many
random inputs: same ``args`` (so the same ``==``, hash and printing).
"""

from __future__ import annotations

import random

import pytest
import sympy as sp

from eomgen.derivation.sparse import sparse_matrix
from eomgen.notation import coordinate, dot, product, square, t

x, y, z = coordinate("x"), coordinate("y"), coordinate("z")
a, b = sp.symbols("a b")
k, c, r = sp.symbols("k c r", positive=True)
E = sp.Symbol("E", extended_real=True)
LEAVES = [x, y, z, x.diff(t), y.diff(t), x.diff(t, 2), a, b, k, c, r, E, t]
NUMBERS = [sp.Integer(2), sp.Integer(-1), sp.Rational(1, 2), sp.Rational(-3, 4), sp.S.One]
EXOTIC = [sp.Float(1.5), sp.S.Zero, sp.I, sp.pi, sp.sqrt(2), sp.oo, sp.zoo]


def same(u: sp.Basic, v: sp.Basic) -> bool:
    return type(u) is type(v) and u == v and u.args == v.args and hash(u) == hash(v)


def random_expr(rng: random.Random, depth: int = 0) -> sp.Expr:
    if depth > 2 or rng.random() < 0.35:
        return rng.choice(LEAVES + NUMBERS + EXOTIC)
    u, v = random_expr(rng, depth + 1), random_expr(rng, depth + 1)
    ops = [
        lambda: u + v,
        lambda: u * v,
        lambda: u - v,
        lambda: u / (v + 1),
        lambda: u ** rng.choice([-1, 2, 3, sp.Rational(1, 2)]),
        lambda: sp.sin(u),
        lambda: sp.exp(u),
    ]
    try:
        return rng.choice(ops)()
    except (TypeError, ValueError, ZeroDivisionError):
        return u


def typical_factor(rng: random.Random) -> sp.Expr:
    """The factors of energies and EOM terms: parameters, coordinates, rates, squared sums."""
    u, w, v = (rng.choice(LEAVES) for _ in range(3))
    return rng.choice(
        [u, u**2, 1 / u, (u - w) ** 2, (u + w + v) ** 2, u + w, k * u, rng.choice(NUMBERS)]
    )


def test_dot_is_diff():
    for f in (x, y.diff(t), x.diff(t, 2), 3 * x, x * y, sp.sin(x), k, sp.Function("w")(t, a)):
        for n in (0, 1, 2, 3):
            assert same(dot(f, n), sp.diff(f, t, n) if n else f)


@pytest.mark.parametrize("seed", range(2))
def test_square_is_pow(seed):
    rng = random.Random(seed)
    for _ in range(400):
        u = random_expr(rng)
        try:
            expected = u**2
        except (TypeError, ValueError):
            continue
        assert same(square(u), expected), u
    for u in (x - y, x.diff(t) - y.diff(t), r * x - y, x + sp.oo, E + x, 2 * x - 2 * y):
        assert same(square(u), u**2)
    inf = sp.Function("h", infinite=True)(t)
    assert same(square(inf + x), (inf + x) ** 2)
    assert square(3) == 9


@pytest.mark.parametrize("seed", range(2))
def test_product_is_mul(seed):
    rng = random.Random(seed)
    for _ in range(1000):
        if rng.random() < 0.5:
            factors = [typical_factor(rng) for _ in range(rng.randint(1, 4))]
        else:
            factors = [random_expr(rng) for _ in range(rng.randint(1, 4))]
        try:
            expected = sp.Mul(*factors)
        except (TypeError, ValueError):
            continue
        assert same(product(*factors), expected), factors
    assert same(product(2, x + y), 2 * x + 2 * y)  # sympy distributes a number over a sum
    assert same(product(sp.Rational(1, 2), k, (x - y) ** 2), k * (x - y) ** 2 / 2)


@pytest.mark.parametrize("seed", range(2))
def test_sparse_matrix_is_immutable_sparse_matrix(seed):
    rng = random.Random(seed)
    for _ in range(100):
        n, m = rng.randint(1, 7), rng.randint(1, 7)
        entries = {
            (rng.randrange(n), rng.randrange(m)): random_expr(rng)
            for _ in range(rng.randint(0, 25))
        }
        entries = {key: v for key, v in entries.items() if v is not sp.nan}
        expected = sp.ImmutableSparseMatrix(n, m, entries)
        got = sparse_matrix(n, m, entries)
        assert same(got, expected), entries
        assert got.todok() == expected.todok()
        assert got.shape == expected.shape
    assert same(
        sparse_matrix(2, 2, {(0, 1): 3, (1, 1): 0}), sp.ImmutableSparseMatrix(2, 2, {(0, 1): 3})
    )
