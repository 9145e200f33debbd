r"""Exact, fraction-free elimination of sparse linear rows over the parameters.

A transformer's relation :math:`\sum_i a_i x_i = 0` is a *row*: a mapping from
column names (nodes) to coefficients that are expressions in the parameters
(radii, lever arms, numbers). :class:`Echelon` keeps a reduced row echelon
basis of the rows taken so far, one row per *pivot* column, every basis row
zero on every other pivot column (Gauss–Jordan form). Rows are combined
without division — :math:`r \leftarrow b_p\,r - r_p\,b` — and each result is
divided by the greatest common divisor of its coefficients, so the
coefficients stay polynomials of modest size and no rational function is
formed until the caller asks for one.

Whether a coefficient is **identically zero** is decided by :func:`is_zero`:
the numerator of the coefficient, expanded, is the zero polynomial. That is
exact when the coefficient is a rational function of independent symbols (the
usual case: radii, arms and numbers). When it also holds functions of the
parameters (``sqrt(l)``, ``sin(beta)``), whose values may be related, a
nonzero expanded numerator is confirmed by evaluating it to 30 digits at three
random rational points of the parameters; a numerator that vanishes (to 25
digits, relative to its terms) at all three is taken as zero, since a nonzero
analytic function of the parameters vanishes at a random point with
probability zero (``sin(b)**2 + cos(b)**2 - 1`` is zero, ``sqrt(l)**2 - l`` is
zero before any probe because sympy cancels it).

The arithmetic runs in one sparse polynomial ring (sympy's ``PolyRing``) over
the integers whose generators are the parameters (and any function of them that
a coefficient holds); :func:`polynomial_rows` clears each row's denominators
and builds that ring.

Examples
--------
>>> import sympy as sp
>>> r1, r2 = sp.symbols("r1 r2", positive=True)
>>> ring, (g1, g2, g3) = polynomial_rows(
...     [{"a": r1, "b": r2}, {"a": r2, "b": r1}, {"a": 2 * r1, "b": 2 * r2}])
>>> e = Echelon(ring)
>>> e.add(e.reduce(g1), "b")
{'b'}
>>> as_exprs(e.reduce(g2))  # another ratio: (r1**2 - r2**2) a = 0, so a = 0
{'a': -1}
>>> e.reduce(g3)  # the same ratio again: in the span
{}
"""

from __future__ import annotations

import random
from collections.abc import Callable, Hashable, Mapping, Sequence
from functools import reduce as fold
from typing import Any, Generic, TypeAlias, TypeVar

import sympy as sp
from sympy.polys.rings import PolyElement, PolyRing, sring

from eomgen.notation import Substitution

__all__ = ["Echelon", "as_exprs", "is_zero", "polynomial_rows"]

C = TypeVar("C", bound=Hashable)  # a column: a coordinate's name, a (node, kind) pair...
Row: TypeAlias = dict[C, PolyElement]

_PROBES = 3
_DIGITS = 30


def is_zero(expr: sp.Expr) -> bool:
    """Decide whether a coefficient (an expression in the parameters) is identically zero.

    Parameters
    ----------
    expr : sympy.Expr
        A coefficient: a rational function of the parameters, possibly holding
        functions of them.

    Returns
    -------
    bool

    Examples
    --------
    >>> import sympy as sp
    >>> a, b = sp.symbols("a b", positive=True)
    >>> is_zero((a + b) ** 2 - a**2 - 2 * a * b - b**2), is_zero(a - b)
    (True, False)
    >>> is_zero(sp.sin(a) ** 2 + sp.cos(a) ** 2 - 1)
    True
    """
    expr = _number(expr)
    if expr.is_zero:
        return True
    if expr.is_number:
        return bool(expr.equals(0))
    num = sp.expand(sp.numer(sp.together(expr)))
    if num == 0:
        return True
    if _polynomial_in_symbols(num):
        return False  # a nonzero polynomial in independent indeterminates
    return _vanishes_at_probes(num)


def _number(a: sp.Expr | int | float) -> sp.Expr:
    """A coefficient as a sympy object (plain Python numbers only are converted)."""
    if isinstance(a, int):
        return sp.Integer(a)
    if isinstance(a, float):
        return sp.Float(a)
    return a


def _polynomial_in_symbols(expr: sp.Expr) -> bool:
    return all(
        isinstance(term, sp.Symbol)
        or term.is_number
        or (isinstance(term, sp.Pow) and term.exp.is_Integer and isinstance(term.base, sp.Symbol))
        for arg in sp.Add.make_args(expr)
        for term in sp.Mul.make_args(arg)
    )


def _vanishes_at_probes(expr: sp.Expr) -> bool:
    symbols = sorted(expr.free_symbols, key=str)
    rng = random.Random(20261217)
    for _ in range(_PROBES):
        point: Substitution = {
            s: sp.Rational(rng.randint(101, 997), rng.randint(101, 997)) for s in symbols
        }
        value = sp.N(expr.subs(point), _DIGITS)
        scale = max(1, *(abs(sp.N(a.subs(point), _DIGITS)) for a in sp.Add.make_args(expr)))
        if not value.is_number or abs(value) > scale * sp.Float(10) ** (5 - _DIGITS):
            return False
    return True


def polynomial_rows(
    rows: Sequence[Mapping[C, sp.Expr]],
) -> tuple[PolyRing, list[Row[C]]]:
    """Clear each row's denominators and write every coefficient in one polynomial ring.

    Parameters
    ----------
    rows : sequence of mappings
        Each maps a column to a coefficient (an expression in the parameters).

    A floating-point number in a coefficient is read as the decimal it prints
    as (``0.1`` as 1/10), so that ``0.1*3`` and ``0.3`` agree exactly.

    Returns
    -------
    ring : PolyRing
        Polynomials over the integers in the parameters.
    rows : list of dict
        The same relations (each multiplied by its denominators' lcm), zeros dropped.

    Examples
    --------
    >>> import sympy as sp
    >>> R, r = sp.symbols("R r", positive=True)
    >>> ring, [row] = polynomial_rows([{"a": R / r, "b": 1}])
    >>> as_exprs(row)
    {'a': R, 'b': r}
    """
    cleared: list[dict[C, sp.Expr]] = []
    for row in rows:
        fractions = {c: sp.fraction(sp.together(_exact(a))) for c, a in row.items()}
        dens = [d for _, d in fractions.values() if d != 1]
        lcm = fold(sp.lcm, dens) if dens else sp.Integer(1)
        cleared.append(
            {
                c: n if d == 1 and lcm == 1 else sp.cancel(n * lcm / d)
                for c, (n, d) in fractions.items()
            }
        )
    flat = [a for row in cleared for a in row.values()] or [sp.Integer(0)]
    ring, elements = sring(flat, domain=sp.ZZ) if _integral(flat) else sring(flat)
    out: list[Row[C]] = []
    it = iter(elements)
    for row in cleared:
        out.append({c: next(it) for c in row})
    echelon: Echelon[C] = Echelon(ring)
    return ring, [echelon.primitive(r) for r in out]


def _exact(a: sp.Expr) -> sp.Expr:
    """A coefficient with its floating-point numbers read as the decimals they print as."""
    a = _number(a)
    return sp.nsimplify(a, rational=True) if a.has(sp.Float) else a


def _integral(exprs: list[sp.Expr]) -> bool:
    return all(
        not a.has(sp.Float) and all(r.is_Integer for r in a.atoms(sp.Rational)) for a in exprs
    )


def as_exprs(row: Mapping[C, PolyElement]) -> dict[C, sp.Expr]:
    """Return a ring row as sympy expressions.

    Examples
    --------
    >>> import sympy as sp
    >>> ring, [row] = polynomial_rows([{"x": sp.Integer(2)}])
    >>> as_exprs(row)
    {'x': 1}
    """
    return {c: a.as_expr() for c, a in row.items()}


def _itself(c: C) -> C:
    """The columns' own order (the default key)."""
    return c


class Echelon(Generic[C]):
    """A fully reduced, fraction-free row echelon basis of linear rows.

    Parameters
    ----------
    ring : PolyRing
        The ring of the coefficients (from :func:`polynomial_rows`).
    key : callable, optional
        Orders the columns; :meth:`pivot_of` picks the candidate with the largest key.

    Examples
    --------
    >>> import sympy as sp
    >>> ring, (pulley, cable) = polynomial_rows([{"c": 2, "a": -1, "b": -1}, {"a": 1, "c": 1}])
    >>> e = Echelon(ring)
    >>> e.add(pulley, "b")
    {'b'}
    >>> as_exprs(e.reduce(cable))  # not implied by the pulley
    {'a': 1, 'c': 1}
    """

    def __init__(self, ring: PolyRing, key: Callable[[C], Any] | None = None) -> None:
        self.ring = ring
        self.rows: dict[C, Row[C]] = {}
        self._occurs: dict[C, set[C]] = {}
        self._key: Callable[[C], Any] = key or _itself
        self._exact = all(isinstance(g, sp.Symbol) for g in ring.symbols)

    def zero(self, a: PolyElement) -> bool:
        """Decide whether a coefficient is identically zero (see the module notes)."""
        if not a:
            return True
        return not self._exact and is_zero(a.as_expr())

    def primitive(self, row: Mapping[C, PolyElement]) -> Row[C]:
        """Return ``row`` without zero entries and divided by the gcd of its coefficients."""
        r = {c: a for c, a in row.items() if not self.zero(a)}
        if not r:
            return {}
        values = list(r.values())
        g = fold(lambda x, y: x.gcd(y), values[1:], values[0])
        if g.LC < 0:
            g = -g
        if g != 1:
            r = {c: a.exquo(g) for c, a in r.items()}
        return r

    def reduce(self, row: Mapping[C, PolyElement]) -> Row[C]:
        """Eliminate the pivot columns from ``row`` (a combination of it and the basis).

        Returns
        -------
        dict
            The remainder, primitive; empty when ``row`` lies in the span.
        """
        r = self.primitive(row)
        for p in [c for c in r if c in self.rows]:
            if p in r:
                r = self._combine(self.rows[p], r, p)
        return r

    def add(self, row: Mapping[C, PolyElement], pivot: C) -> set[C]:
        """Add a reduced row (from :meth:`reduce`) with ``pivot`` among its columns.

        Returns
        -------
        set
            The pivots whose basis rows changed (``pivot`` included).
        """
        r = self.primitive(row)
        touched = set(self._occurs.get(pivot, ()))
        for q in touched:
            old = self.rows[q]
            new = self._combine(r, old, pivot)
            for c in old:
                if c not in new:
                    self._occurs[c].discard(q)
            self._set(q, new)
        self._set(pivot, r)
        return touched | {pivot}

    def pivot_of(self, row: Mapping[C, PolyElement], columns: set[C]) -> C:
        """Return the column of ``row`` among ``columns`` with the largest key."""
        return max((c for c in row if c in columns), key=self._key)

    def lone_pivots(self, pivots: set[C] | None = None) -> list[C]:
        """Return the pivots whose basis row has no other column: the rows force them to 0."""
        candidates = list(self.rows) if pivots is None else [p for p in self.rows if p in pivots]
        return [p for p in candidates if len(self.rows[p]) == 1]

    def _set(self, pivot: C, row: Row[C]) -> None:
        self.rows[pivot] = row
        for c in row:
            self._occurs.setdefault(c, set()).add(pivot)

    def _combine(self, basis: Row[C], row: Row[C], p: C) -> Row[C]:
        """Return ``basis[p]*row - row[p]*basis``, primitive (column ``p`` eliminated)."""
        bp, rp = basis[p], row[p]
        zero = self.ring.zero
        out: Row[C] = {}
        for c in dict.fromkeys([*row, *basis]):
            if c != p:
                out[c] = bp * row.get(c, zero) - rp * basis.get(c, zero)
        return self.primitive(out)
