"""Sparse symbolic matrices as rows of nonzeros, for the linear layer's eliminations.

A :class:`Rows` holds only its nonzero entries, row by row (``data[i][j]``),
so that stamping, extracting, multiplying and tidying cost the number of
nonzeros, never rows × columns: the state matrix of a 2000-mass chain has
16 million places and about 10 thousand nonzeros. Linear solves split the
matrix into its connected blocks (rows and columns linked by nonzeros) and
solve each block on its own (a diagonal mass matrix is as many divisions).
The results leave the layer as :class:`sympy.ImmutableSparseMatrix`
(:meth:`Rows.to_sparse`).

Examples
--------
>>> import sympy as sp
>>> a, b = sp.symbols("a b")
>>> X = Rows.from_matrix(sp.Matrix([[a, 0], [0, b]]))
>>> (X @ X).to_sparse() == sp.Matrix([[a**2, 0], [0, b**2]]), X.nnz
(True, 2)
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from typing import cast

import sympy as sp
from sympy.polys.matrices import DomainMatrix
from sympy.polys.matrices.exceptions import DMError

from eomgen.derivation.sparse import sparse_matrix

__all__ = ["Rows", "solve"]

Data = dict[int, dict[int, sp.Expr]]
_SHAPES = 4096  # shapes kept by a by_shape cache


class Rows:
    """A sparse ``rows × cols`` matrix of sympy expressions, stored as its nonzero rows.

    Parameters
    ----------
    rows, cols : int
        The shape.
    data : dict, optional
        ``{i: {j: value}}`` of nonzero values (zeros are dropped).

    Examples
    --------
    >>> import sympy as sp
    >>> k = sp.Symbol("k")
    >>> X = Rows(2, 3, {0: {2: k}})
    >>> X.shape, X.get(0, 2), X.get(1, 1), X.T.shape
    ((2, 3), k, 0, (3, 2))
    """

    __slots__ = ("cols", "data", "rows")

    def __init__(self, rows: int, cols: int, data: Data | None = None) -> None:
        self.rows = rows
        self.cols = cols
        self.data: Data = {}
        for i, row in (data or {}).items():
            kept = {j: v for j, v in row.items() if v != 0}
            if kept:
                self.data[i] = kept

    # ---- construction and conversion

    @classmethod
    def from_matrix(cls, X: sp.MatrixBase) -> Rows:
        """The nonzeros of a sympy matrix (walked by ``todok``: O(nonzeros) for a sparse one)."""
        data: Data = {}
        for (i, j), v in X.todok().items():
            data.setdefault(int(i), {})[int(j)] = v
        return cls(X.rows, X.cols, data)

    @classmethod
    def from_items(
        cls, rows: int, cols: int, items: Iterable[tuple[tuple[int, int], sp.Expr]]
    ) -> Rows:
        """Sum ``value`` into ``(i, j)`` for each item (repeated places add up)."""
        acc: dict[int, dict[int, list[sp.Expr]]] = {}
        for (i, j), v in items:
            if v != 0:
                acc.setdefault(i, {}).setdefault(j, []).append(v)
        return cls(rows, cols, {i: {j: sp.Add(*vs) for j, vs in r.items()} for i, r in acc.items()})

    @classmethod
    def eye(cls, n: int) -> Rows:
        """The identity."""
        return cls(n, n, {i: {i: sp.Integer(1)} for i in range(n)})

    def to_sparse(self) -> sp.ImmutableSparseMatrix:
        """The matrix as a :class:`sympy.ImmutableSparseMatrix` (in O(nonzeros · log))."""
        return sparse_matrix(self.rows, self.cols, dict(self.items()))

    def to_matrix(self) -> sp.Matrix:
        """The matrix as a dense :class:`sympy.Matrix` (for small blocks only)."""
        X = sp.zeros(self.rows, self.cols)
        for (i, j), v in self.items():
            X[i, j] = v
        return X

    # ---- reading

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return self.rows, self.cols

    @property
    def nnz(self) -> int:
        """The number of nonzeros."""
        return sum(len(r) for r in self.data.values())

    def items(self) -> Iterator[tuple[tuple[int, int], sp.Expr]]:
        """``((i, j), value)`` for every nonzero."""
        for i, row in self.data.items():
            for j, v in row.items():
                yield (i, j), v

    def get(self, i: int, j: int) -> sp.Expr:
        """The entry ``(i, j)``."""
        return self.data.get(i, {}).get(j, sp.Integer(0))

    def row(self, i: int) -> dict[int, sp.Expr]:
        """The nonzeros of row ``i`` (do not modify)."""
        return self.data.get(i, {})

    @property
    def is_zero(self) -> bool:
        """Whether every entry is 0."""
        return not self.data

    @property
    def free_symbols(self) -> set[sp.Symbol]:
        """The free symbols of the entries."""
        out: set[sp.Symbol] = set()
        for _, v in self.items():
            out |= cast("set[sp.Symbol]", v.free_symbols)
        return out

    def is_identity(self) -> bool:
        """Whether the matrix is the identity."""
        return (
            self.rows == self.cols
            and len(self.data) == self.rows
            and all(r == {i: 1} for i, r in self.data.items())
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Rows):
            return NotImplemented
        return self.shape == other.shape and self.data == other.data

    __hash__ = None  # type: ignore[assignment]  # mutable

    def __repr__(self) -> str:
        return f"Rows({self.rows}, {self.cols}, {self.data!r})"

    # ---- shaping

    @property
    def T(self) -> Rows:
        """The transpose."""
        data: Data = {}
        for (i, j), v in self.items():
            data.setdefault(j, {})[i] = v
        return Rows(self.cols, self.rows, data)

    def extract(self, rows: Sequence[int] | None, cols: Sequence[int] | None) -> Rows:
        """The submatrix on ``rows`` and ``cols`` (``None``: all), in their order."""
        if rows is None:
            rmap = {i: i for i in self.data}
            nr = self.rows
        else:
            rmap = {i: r for r, i in enumerate(rows)}
            nr = len(rows)
        cmap = None if cols is None else {j: c for c, j in enumerate(cols)}
        nc = self.cols if cols is None else len(cols)
        data: Data = {}
        for i, row in self.data.items():
            r = rmap.get(i)
            if r is None:
                continue
            if cmap is None:
                data[r] = dict(row)
            else:
                new = {cmap[j]: v for j, v in row.items() if j in cmap}
                if new:
                    data[r] = new
        return Rows(nr, nc, data)

    def columns(self, start: int, stop: int) -> Rows:
        """The columns ``start:stop``."""
        data: Data = {}
        for i, row in self.data.items():
            new = {j - start: v for j, v in row.items() if start <= j < stop}
            if new:
                data[i] = new
        return Rows(self.rows, stop - start, data)

    @staticmethod
    def hstack(rows: int, *blocks: Rows) -> Rows:
        """The blocks side by side (each with ``rows`` rows)."""
        data: Data = {}
        off = 0
        for X in blocks:
            for i, row in X.data.items():
                data.setdefault(i, {}).update({off + j: v for j, v in row.items()})
            off += X.cols
        return Rows(rows, off, data)

    @staticmethod
    def vstack(cols: int, *blocks: Rows) -> Rows:
        """The blocks one under the other (each with ``cols`` columns)."""
        data: Data = {}
        off = 0
        for X in blocks:
            for i, row in X.data.items():
                data[off + i] = dict(row)
            off += X.rows
        return Rows(off, cols, data)

    # ---- arithmetic

    def map(self, f: Callable[[sp.Expr], sp.Expr]) -> Rows:
        """``f`` applied to every nonzero (entries that become 0 are dropped)."""
        return Rows(
            self.rows, self.cols, {i: {j: f(v) for j, v in r.items()} for i, r in self.data.items()}
        )

    def _combine(self, other: Rows, sign: int) -> Rows:
        if self.shape != other.shape:
            msg = f"shapes {self.shape} and {other.shape} differ"
            raise ValueError(msg)
        data: Data = {i: dict(r) for i, r in self.data.items()}
        for i, row in other.data.items():
            target = data.setdefault(i, {})
            for j, v in row.items():
                w = v if sign > 0 else -v
                target[j] = target[j] + w if j in target else w
        return Rows(self.rows, self.cols, data)

    def __add__(self, other: Rows) -> Rows:
        return self._combine(other, 1)

    def __sub__(self, other: Rows) -> Rows:
        return self._combine(other, -1)

    def __neg__(self) -> Rows:
        return self.map(lambda v: -v)

    def __matmul__(self, other: Rows) -> Rows:
        if self.cols != other.rows:
            msg = f"cannot multiply {self.shape} by {other.shape}"
            raise ValueError(msg)
        data: Data = {}
        for i, row in self.data.items():
            acc: dict[int, list[sp.Expr]] = {}
            for k, a in row.items():
                for j, b in other.data.get(k, {}).items():
                    acc.setdefault(j, []).append(a * b)
            if acc:
                data[i] = {j: sp.Add(*terms) for j, terms in acc.items()}
        return Rows(self.rows, other.cols, data)


def _blocks(X: Rows) -> list[tuple[list[int], list[int]]]:
    """The connected blocks of ``X``: rows and columns linked through nonzeros."""
    col_rows: dict[int, list[int]] = {}
    for i, row in X.data.items():
        for j in row:
            col_rows.setdefault(j, []).append(i)
    seen_r: set[int] = set()
    seen_c: set[int] = set()
    out = []
    for start in range(X.rows):
        if start in seen_r:
            continue
        rs, cs = [start], []
        seen_r.add(start)
        stack = [start]
        while stack:
            i = stack.pop()
            for j in X.data.get(i, {}):
                if j in seen_c:
                    continue
                seen_c.add(j)
                cs.append(j)
                for r in col_rows[j]:
                    if r not in seen_r:
                        seen_r.add(r)
                        rs.append(r)
                        stack.append(r)
        out.append((sorted(rs), sorted(cs)))
    return out


def _dense_solve(Mat: sp.Matrix, rhs: sp.Matrix) -> sp.Matrix:
    """``Mat^-1 rhs`` for a small nonsingular symbolic block.

    Solved over the field of the entries (rational functions of the
    parameters): sympy's ``LUsolve`` on expressions nests fractions that the
    cancel afterwards took minutes to undo for three coordinates coupled by
    bars (found by the oracle).
    """
    if Mat.is_diagonal():
        return sp.Matrix(rhs.rows, rhs.cols, lambda i, j: rhs[i, j] / Mat[i, i])
    try:
        dA, dB = DomainMatrix.from_Matrix(Mat).unify(DomainMatrix.from_Matrix(rhs))
        return dA.to_field().lu_solve(dB.to_field()).to_Matrix()
    except (DMError, ValueError, ZeroDivisionError):  # pragma: no cover - a domain it cannot place
        return Mat.LUsolve(rhs)


def solve(Mat: Rows, rhs: Rows) -> Rows:
    """``Mat^-1 rhs`` for a square, generically nonsingular ``Mat``, block by block.

    Each connected block of ``Mat`` is solved on its own, on the columns of
    ``rhs`` that are nonzero in its rows; a 1 × 1 block is a division.

    Examples
    --------
    >>> import sympy as sp
    >>> m1, m2, f = sp.symbols("m1 m2 f")
    >>> X = solve(Rows(2, 2, {0: {0: m1}, 1: {1: m2}}), Rows(2, 1, {1: {0: f}}))
    >>> X.to_matrix()
    Matrix([
    [   0],
    [f/m2]])
    """
    out: Data = {}
    for rs, cs in _blocks(Mat):
        if not cs:
            continue
        if len(rs) != len(cs):
            msg = "the matrix to solve with is singular"
            raise ValueError(msg)
        used = sorted({j for i in rs for j in rhs.data.get(i, {})})
        if not used:
            continue
        if len(rs) == 1:
            piv = Mat.data[rs[0]][cs[0]]
            out[cs[0]] = {j: v / piv for j, v in rhs.data.get(rs[0], {}).items()}
            continue
        block = Mat.extract(rs, cs).to_matrix()
        sol = _dense_solve(block, rhs.extract(rs, used).to_matrix())
        for r, j in enumerate(cs):
            row = {used[c]: sol[r, c] for c in range(len(used)) if sol[r, c] != 0}
            if row:
                out[j] = row
    return Rows(Mat.cols, rhs.cols, out)


def as_rows(values: Mapping[int, sp.Expr], n: int) -> Rows:
    """A row vector ``1 × n`` from ``{j: value}``."""
    return Rows(1, n, {0: dict(values)})


def _rational_in_symbols(e: sp.Expr) -> bool:
    """Whether ``e`` is built of symbols and rationals by +, × and integer powers only."""
    stack: list[sp.Basic] = [e]
    while stack:
        x = stack.pop()
        if x.is_Symbol or x.is_Rational:
            continue
        if x.is_Add or x.is_Mul:
            stack.extend(x.args)
        elif isinstance(x, sp.Pow) and x.exp.is_Integer:
            stack.append(x.base)
        else:
            return False
    return True


def _is_monomial(e: sp.Expr) -> bool:
    """Whether ``e`` is a symbol, or a rational times integer powers of distinct symbols."""
    if e.is_Symbol:
        return True
    if not e.is_Mul:
        return False
    return all(
        a.is_Rational
        or a.is_Symbol
        or (isinstance(a, sp.Pow) and a.base.is_Symbol and a.exp.is_Integer)
        for a in e.args
    )


def _signature(e: sp.Expr, names: Mapping[sp.Basic, sp.Symbol]) -> tuple[object, ...]:
    """The tree of ``e`` in preorder, symbols renamed: equal signatures, equal renamed trees."""
    out: list[object] = []
    stack: list[sp.Basic] = [e]
    while stack:
        x = stack.pop()
        if x.is_Symbol:
            out.append(names[x])
        elif isinstance(x, sp.Rational):
            out.append(("q", int(x.p), int(x.q)))
        else:
            out.append((type(x), len(x.args)))
            stack.extend(reversed(x.args))
    return tuple(out)


def by_shape(f: Callable[[sp.Expr], sp.Expr]) -> Callable[[sp.Expr], sp.Expr]:
    """``f`` (a cancel, a factor) computed once per shape of expression, symbols renamed.

    A rational expression in symbols is renamed to ``x0, x1, ...`` in the order
    sympy's polynomials sort its symbols (so that signs and leading terms are
    chosen alike), ``f`` is computed on the renamed form once (cached), and the
    result renamed back. The entries of a chain's state matrix,
    :math:`-(k_i + k_{i+1})/m_i`, are one shape: ``cancel`` runs once, not once
    per mass. ``f`` must leave rationals and monomials (a rational times integer
    powers of symbols) as they are, as ``cancel`` and ``factor`` do: those are
    returned at once. A result that sympy changes when it is renamed back (an
    unevaluated product such as ``2*(a + b)`` comes back distributed), and any
    expression with other atoms (functions, floats), are computed directly.

    Examples
    --------
    >>> import sympy as sp
    >>> k1, k2, m1 = sp.symbols("k1 k2 m1", positive=True)
    >>> tidy = by_shape(lambda e: sp.factor(sp.cancel(e)))
    >>> tidy((-k1 - k2) / m1) == sp.factor(sp.cancel((-k1 - k2) / m1))
    True
    """
    from sympy.polys.polyutils import _sort_gens

    cache: dict[tuple[object, ...], tuple[sp.Expr, bool]] = {}

    def shaped(e: sp.Expr) -> sp.Expr:
        if e.is_Rational or _is_monomial(e):
            return e
        if e.is_number or not _rational_in_symbols(e):
            return f(e)
        syms = _sort_gens(list(e.free_symbols))
        names = {s: sp.Symbol(f"x{i}", **s.assumptions0) for i, s in enumerate(syms)}
        if len(set(names.values())) != len(names):  # pragma: no cover - assumptions collide
            return f(e)
        back = {v: k for k, v in names.items()}
        key = _signature(e, names)
        if (hit := cache.get(key)) is None:
            if len(cache) >= _SHAPES:
                cache.clear()
            r = f(e.xreplace(names))
            out = r.xreplace(back)
            # renamed back, sympy rebuilds each node: an unevaluated product such as
            # 2*(a + b) comes back distributed (then renaming again misses r); such a
            # shape is computed directly each time
            hit = cache[key] = (r, out.xreplace(names) == r)
            return out if hit[1] else f(e)
        r, stable = hit
        return r.xreplace(back) if stable else f(e)

    return shaped
