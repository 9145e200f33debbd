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

import heapq
import random
from collections.abc import Iterable, Sequence
from typing import cast

import sympy as sp

from eomgen.linear.rows import Rows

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
        cols, exact = self._columns(Rows.from_matrix(M), list(range(M.cols)))
        if exact:
            ints = [[0] * M.cols for _ in range(M.rows)]
            for j, col in enumerate(cast("list[dict[int, int]]", cols)):
                for i, v in col.items():
                    ints[i][j] = v
            return ints, True
        floats = [[0j] * M.cols for _ in range(M.rows)]
        for j, fcol in enumerate(cast("list[dict[int, complex]]", cols)):
            for i, w in fcol.items():
                floats[i][j] = w
        return floats, False

    def _columns(
        self, X: Rows, cols: Sequence[int]
    ) -> tuple[list[dict[int, int]] | list[dict[int, complex]], bool]:
        """The nonzeros of the columns ``cols`` of ``X`` at the point, mod p or as floats."""
        for x in X.free_symbols:
            self._value(x)
        by_col: dict[int, dict[int, sp.Expr]] = {}
        for (i, j), e in X.items():
            by_col.setdefault(j, {})[i] = sp.sympify(e).xreplace(self._values)
        picked = [by_col.get(j, {}) for j in cols]
        if all(v.is_Rational for col in picked for v in col.values()):
            exact = [
                {i: m for i, v in col.items() if (m := _modp(cast("sp.Rational", v)))}
                for col in picked
            ]
            return exact, True
        return [{i: complex(sp.N(v, 30)) for i, v in col.items()} for col in picked], False

    def independent(self, M: sp.MatrixBase | Rows, order: Sequence[int] | None = None) -> list[int]:
        """Return a maximal set of generically independent columns of ``M``, taken greedily in ``order``.

        ``M`` may be a sympy matrix or sparse :class:`~eomgen.linear.rows.Rows`; the
        elimination walks nonzeros only.
        """
        X = M if isinstance(M, Rows) else Rows.from_matrix(M)
        cols = list(range(X.cols)) if order is None else list(order)
        if X.rows == 0 or not cols:
            return []
        vectors, exact = self._columns(X, cols)
        if exact:  # (ints mod p)
            keep = _greedy_exact(cast("list[dict[int, int]]", vectors))
        else:
            dense = [[v.get(i, 0j) for i in range(X.rows)] for v in vectors]
            keep = _greedy_float(cast("list[list[complex]]", dense))
        return [cols[j] for j in keep]

    def rank(self, M: sp.MatrixBase | Rows) -> int:
        """Return the generic rank of ``M``."""
        return len(self.independent(M))


def _modp(v: sp.Rational) -> int:
    return (int(v.p) % PRIME) * pow(int(v.q) % PRIME, -1, PRIME) % PRIME


def _greedy_exact(vectors: list[dict[int, int]]) -> list[int]:
    """Indices of sparse vectors independent of the earlier kept ones, over GF(p).

    Each kept vector is reduced by the earlier ones and normalized to 1 at its
    pivot (its first nonzero place); a kept vector is 0 at the pivots of those
    before it, so a new vector is reduced by the basis in the order it was
    built, following the pivots it holds (a heap), in O(fill-in).
    """
    basis: dict[int, tuple[int, dict[int, int]]] = {}  # pivot -> (rank in the basis, vector)
    keep = []
    for j, v0 in enumerate(vectors):
        v = dict(v0)
        heap = [(basis[i][0], i) for i in v if i in basis]
        heapq.heapify(heap)
        while heap:
            _, piv = heapq.heappop(heap)
            f = v.get(piv, 0)
            if not f:
                continue
            for i, y in basis[piv][1].items():
                x = (v.get(i, 0) - f * y) % PRIME
                if x:
                    if i not in v and i in basis:
                        heapq.heappush(heap, (basis[i][0], i))
                    v[i] = x
                else:
                    v.pop(i, None)
        if not v:
            continue
        first = min(v)
        inv = pow(v[first], -1, PRIME)
        basis[first] = (len(basis), {i: x * inv % PRIME for i, x in v.items()})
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
