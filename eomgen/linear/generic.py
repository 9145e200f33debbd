r"""Generic rank decisions for symbolic matrices, by evaluation at a random point.

A symbolic matrix (entries rational in the parameters) has a *generic* rank:
its rank for almost every value of the parameters. It is decided by
evaluating the entries at one random point: with every entry rational there,
exactly modulo the prime :math:`2^{61}-1`; otherwise (an entry such as
:math:`\sin\beta`) in floating point with a relative tolerance. A pivot that
is nonzero at the point is nonzero symbolically, so the only possible error is
to call a generically independent set dependent, with a probability of the
order of (degree / 10^12) per decision (Schwartz--Zippel).

Examples
--------
>>> import sympy as sp
>>> a, b = sp.symbols("a b", positive=True)
>>> GenericPoint([a, b]).independent(sp.Matrix([[a, b, a + b], [2 * a, 2 * b, 3 * a]]))
[0, 2]
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Sequence
from typing import cast

import sympy as sp

__all__ = ["GenericPoint"]

PRIME = 2**61 - 1
_TOL = 1e-9


class GenericPoint:
    """A random point in parameter space for generic rank decisions.

    Parameters
    ----------
    symbols : iterable of sympy.Symbol
        The parameters (any other free symbol met later gets a value too).
    seed : int, optional
        Seed of the point (the decisions are reproducible).

    Examples
    --------
    >>> import sympy as sp
    >>> k = sp.Symbol("k", positive=True)
    >>> GenericPoint([k]).independent(sp.Matrix([[k, -k], [-k, k]]))
    [0]
    """

    def __init__(self, symbols: Iterable[sp.Symbol] = (), seed: int = 20261217) -> None:
        self._rng = random.Random(seed)
        self._values: dict[sp.Symbol, sp.Rational] = {}
        for x in sorted(set(symbols), key=str):
            self._value(x)

    def _value(self, x: sp.Symbol) -> sp.Rational:
        if x not in self._values:
            self._values[x] = sp.Rational(
                self._rng.randint(10**5, 10**9), self._rng.randint(10**3, 10**6)
            )
        return self._values[x]

    def evaluate(self, M: sp.MatrixBase) -> tuple[list[list[int]] | list[list[complex]], bool]:
        """Return the entries of ``M`` at the point, mod p (exact) or as floats, and which."""
        for x in M.free_symbols:
            self._value(x)
        vals = [[sp.sympify(e).xreplace(self._values) for e in M.row(i)] for i in range(M.rows)]
        if all(v.is_Rational for row in vals for v in row):
            return [[_modp(v) for v in row] for row in vals], True
        return [[complex(sp.N(v, 30)) for v in row] for row in vals], False

    def independent(self, M: sp.MatrixBase, order: Sequence[int] | None = None) -> list[int]:
        """Return a maximal set of generically independent columns of ``M``, taken greedily in ``order``."""
        cols = list(range(M.cols)) if order is None else list(order)
        if M.rows == 0 or not cols:
            return []
        vals, exact = self.evaluate(M)
        vectors = [[vals[i][j] for i in range(M.rows)] for j in cols]
        if exact:  # (evaluate gave ints mod p)
            keep = _greedy_exact(cast("list[list[int]]", vectors))
        else:
            keep = _greedy_float(cast("list[list[complex]]", vectors))
        return [cols[j] for j in keep]

    def rank(self, M: sp.MatrixBase) -> int:
        """Return the generic rank of ``M``."""
        return len(self.independent(M))


def _modp(v: sp.Rational) -> int:
    return (int(v.p) % PRIME) * pow(int(v.q) % PRIME, -1, PRIME) % PRIME


def _greedy_exact(vectors: list[list[int]]) -> list[int]:
    """Indices of vectors independent of the earlier kept ones, over GF(p)."""
    basis: list[tuple[int, list[int]]] = []  # (pivot index, vector normalized to 1 there)
    keep = []
    for j, v in enumerate(vectors):
        v = list(v)
        for piv, b in basis:
            f = v[piv]
            if f:
                v = [(x - f * y) % PRIME for x, y in zip(v, b, strict=True)]
        first = next((i for i, x in enumerate(v) if x), None)
        if first is None:
            continue
        inv = pow(v[first], -1, PRIME)
        basis.append((first, [x * inv % PRIME for x in v]))
        keep.append(j)
    return keep


def _greedy_float(vectors: list[list[complex]]) -> list[int]:
    """The same in floating point: a vector is dependent when its residual is below a relative tolerance."""
    basis: list[list[complex]] = []  # orthonormal
    keep = []
    for j, v in enumerate(vectors):
        norm0 = sum(abs(x) ** 2 for x in v) ** 0.5
        r = list(v)
        for _ in range(2):  # Gram-Schmidt, twice for stability
            for b in basis:
                d = sum(y.conjugate() * x for x, y in zip(r, b, strict=True))
                r = [x - d * y for x, y in zip(r, b, strict=True)]
        norm = sum(abs(x) ** 2 for x in r) ** 0.5
        if norm0 == 0 or norm <= _TOL * norm0:
            continue
        basis.append([x / norm for x in r])
        keep.append(j)
    return keep
