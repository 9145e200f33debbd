r"""Ring algorithms for the transfer functions: sparse fraction-free elimination.

:func:`bareiss` eliminates a sparse matrix of ring elements in a fill-reducing
order (:func:`min_degree_order`). Every entry is kept as a polynomial ``R``
times a Laurent monomial in the pivots met so far, ``R * prod(f_j**e_j)``, so
that the row scalings of Bareiss' algorithm (``a*p_k/p_{k-1}``) cost nothing
and products are only expanded when two terms must be added. Bareiss' exact
division by a previous pivot is done only when the Laurent monomial of a new
entry has a negative exponent, and only after a cheap modular test has shown
that it divides. On a tridiagonal matrix in chain order no division happens
and each step is the continuant recurrence
:math:`D_k = z_{kk} D_{k-1} - z_{k,k-1} z_{k-1,k} D_{k-2}`.

The elimination runs in *lanes* in lockstep: the exact polynomials
(:class:`PolyLane`), their images in :math:`GF(p)[T]` on a random line
through parameter space (:class:`ShadowLane`), used to certify that a
numerator and a denominator are coprime without a multivariate gcd, and
sympy expressions in pivot symbols (:class:`ExprLane`), for a nested form
that is never expanded.
"""

from __future__ import annotations

import heapq
import operator
import random
from collections.abc import Callable
from functools import cmp_to_key
from typing import Any, Protocol, TypeAlias

import sympy as sp
from sympy.polys.constructor import construct_domain
from sympy.polys.domains import EX, QQ, ZZ
from sympy.polys.galoistools import gf_add, gf_div, gf_gcd, gf_mul, gf_neg, gf_pow, gf_sub
from sympy.polys.rings import PolyElement, PolyRing

from eomgen.notation import s

__all__ = [
    "ExprLane",
    "PolyLane",
    "ShadowLane",
    "Singular",
    "bareiss",
    "collect_s",
    "exquo",
    "min_degree_order",
    "product",
    "ring_of",
    "sdeg",
    "to_expr",
]

PRIME = 2**61 - 1

#: The value of an entry in one lane: a ring element (PolyLane), the coefficient list of its
#: image in GF(p)[T] (ShadowLane) or an expression (ExprLane). A tuple holds one per lane.
LaneValue: TypeAlias = Any
#: A Laurent monomial in the pivots: pivot index -> exponent.
Laurent: TypeAlias = dict[int, int]
#: An entry of the lazy elimination: its Laurent part and its lane values.
Term: TypeAlias = tuple[Laurent, tuple[LaneValue, ...]]


class Lane(Protocol):
    """The arithmetic of one lane (see the module notes)."""

    one: LaneValue

    def mul(self, a: LaneValue, b: LaneValue, /) -> LaneValue: ...
    def sub(self, a: LaneValue, b: LaneValue, /) -> LaneValue: ...
    def neg(self, a: LaneValue, /) -> LaneValue: ...
    def is_zero(self, a: LaneValue, /) -> bool: ...
    def exquo(self, a: LaneValue, b: LaneValue, /) -> LaneValue | None: ...


class Singular(ArithmeticError):
    """The matrix is singular (no nonzero pivot is left)."""


def exquo(a: PolyElement, b: PolyElement) -> PolyElement | None:
    """Return ``a / b`` if ``b`` divides ``a`` exactly, else ``None`` (heap division).

    The monomials are packed into integers, one byte per variable, and the
    quotient is built term by term from a heap of pending products, so the
    cost is about ``len(quotient) * len(b)`` term operations.

    >>> from sympy.polys.rings import ring
    >>> _, x, y = ring("x, y", ZZ)
    >>> exquo((x + y) * (x - 2 * y) ** 2, x - 2 * y)
    x**2 - x*y - 2*y**2
    >>> exquo(x**2 + 1, x + 1) is None
    True
    """
    ring = a.ring
    if not b:
        msg = "polynomial division"
        raise ZeroDivisionError(msg)
    if not a:
        return ring.zero
    if len(b) == 1 or ring.domain not in (ZZ, sp.QQ):
        return _slow(a, b)
    nv = ring.ngens
    top_a = [max(e) for e in zip(*a.itermonoms(), strict=True)]
    top_b = [max(e) for e in zip(*b.itermonoms(), strict=True)]
    if any(x > y for x, y in zip(top_b, top_a, strict=True)):
        return None
    if max(top_a) >= 128:
        return _slow(a, b)
    guard = int.from_bytes(b"\x80" * nv, "big")
    # every field of a quotient monomial is at most deg_a - deg_b in its variable
    qtop = int.from_bytes(bytes(x - y for x, y in zip(top_a, top_b, strict=True)), "big") | guard
    A = sorted(((int.from_bytes(bytes(m), "big"), c) for m, c in a.items()), reverse=True)
    B = sorted(((int.from_bytes(bytes(m), "big"), c) for m, c in b.items()), reverse=True)
    lm, lc = B[0]
    field = ring.domain.is_Field
    Q: list[tuple[int, Any]] = []  # (packed monomial, coefficient)
    heap: list[tuple[int, int, int]] = []
    ai, na, nb = 0, len(A), len(B)
    while ai < na or heap:
        m = A[ai][0] if ai < na else -1
        if heap and -heap[0][0] > m:
            m = -heap[0][0]
        c = 0
        if ai < na and A[ai][0] == m:
            c = A[ai][1]
            ai += 1
        while heap and -heap[0][0] == m:
            _, i, j = heapq.heappop(heap)
            c -= Q[i][1] * B[j][1]
            if j + 1 < nb:
                heapq.heappush(heap, (-(Q[i][0] + B[j + 1][0]), i, j + 1))
        if not c:
            continue
        d = (m | guard) - lm
        if d & guard != guard or (qtop - (d - guard)) & guard != guard:
            return None
        if field:
            qc = c / lc
        else:
            qc, r = divmod(c, lc)
            if r:
                return None
        Q.append((d - guard, qc))
        if nb > 1:
            heapq.heappush(heap, (-(d - guard + B[1][0]), len(Q) - 1, 1))
    return ring.from_dict({tuple(q.to_bytes(nv, "big")): c for q, c in Q})


def _slow(a: PolyElement, b: PolyElement) -> PolyElement | None:
    try:
        return a.exquo(b)
    except sp.polys.polyerrors.ExactQuotientFailed:
        return None


class PolyLane:
    """Exact lane: sparse polynomials of a sympy ``PolyRing``."""

    def __init__(self, ring: PolyRing) -> None:
        self.one = ring.one

    mul, sub, neg = (
        staticmethod(operator.mul),
        staticmethod(operator.sub),
        staticmethod(operator.neg),
    )
    is_zero = staticmethod(operator.not_)
    exquo = staticmethod(lambda a, b: exquo(a, b))


class ShadowLane:
    r"""Images in :math:`GF(p)[T]` under :math:`x_i \mapsto a_i + b_i T` (a random line).

    A common factor of two polynomials stays a common factor of their images
    and keeps its total degree (unless the random line is unlucky, with
    probability about degree/p), so a trivial gcd of the images certifies
    that the polynomials are coprime up to an integer.
    """

    def __init__(self, ngens: int, seed: int = 20240611) -> None:
        rng = random.Random(seed)
        self.p = PRIME
        self.line = [[rng.randrange(1, PRIME), rng.randrange(1, PRIME)] for _ in range(ngens)]
        self._pow: dict[tuple[int, int], list[int]] = {}
        self.one = [1]

    def image(self, f: PolyElement) -> list[int]:
        """Return the image of the ring element ``f``."""
        p, out = self.p, list[int]()
        for mon, c in f.items():
            term = [int(c) % p]
            for i, e in enumerate(mon):
                if e:
                    key = (i, e)
                    if key not in self._pow:
                        self._pow[key] = gf_pow(self.line[i], e, p, ZZ)
                    term = gf_mul(term, self._pow[key], p, ZZ)
            out = gf_add(out, term, p, ZZ)
        return out

    def mul(self, a: list[int], b: list[int]) -> list[int]:
        return gf_mul(a, b, self.p, ZZ)

    def sub(self, a: list[int], b: list[int]) -> list[int]:
        return gf_sub(a, b, self.p, ZZ)

    def neg(self, a: list[int]) -> list[int]:
        return gf_neg(a, self.p, ZZ)

    is_zero = staticmethod(operator.not_)

    def exquo(self, a: list[int], b: list[int]) -> list[int] | None:
        q, r = gf_div(a, b, self.p, ZZ) if b else (None, True)
        return None if r else q

    def divide(self, a: list[int], b: list[int]) -> list[int]:
        """``a / b`` where ``b`` is known to divide ``a``."""
        q = self.exquo(a, b)
        if q is None:
            msg = "internal error: an exact division in GF(p)[T] left a remainder"
            raise ArithmeticError(msg)
        return q

    def gcd_degree(self, a: list[int], b: list[int]) -> int:
        """Degree of gcd(a, b); 0 when coprime."""
        return len(gf_gcd(a, b, self.p, ZZ)) - 1


class ExprLane:
    """Sympy expressions, pivots replaced by symbols ``Delta_k`` (a nested form)."""

    one = sp.Integer(1)
    mul, sub, neg = (
        staticmethod(operator.mul),
        staticmethod(operator.sub),
        staticmethod(operator.neg),
    )
    is_zero = staticmethod(lambda a: a == 0)
    exquo = staticmethod(operator.truediv)


def min_degree_order(
    n: int, pattern: set[tuple[int, int]], keep: frozenset[int] = frozenset()
) -> list[int]:
    """Greedy minimum-degree elimination order of nodes ``0..n-1`` of a symmetric graph.

    ``pattern`` holds the nonzero positions (either triangle); nodes in
    ``keep`` (a border) take part in the fill but are never chosen. Ties go to
    the lowest index, so a chain is eliminated from one end.

    >>> min_degree_order(4, {(0, 1), (1, 2), (2, 3), (3, 4)}, frozenset({4}))
    [0, 1, 2, 3]
    """
    adj: dict[int, set[int]] = {i: set[int]() for i in range(n)} | {k: set[int]() for k in keep}
    for i, j in pattern:
        if i != j:
            adj.setdefault(i, set()).add(j)
            adj.setdefault(j, set()).add(i)
    order: list[int] = []
    left = set(range(n))
    while left:
        v = min(left, key=lambda i: (len(adj[i]), i))
        nbrs = adj.pop(v)
        for a in nbrs:
            adj[a].discard(v)
            adj[a] |= nbrs - {a}
        left.remove(v)
        order.append(v)
    return order


def _ladd(a: Laurent, b: Laurent, sign: int = 1) -> Laurent:
    out = dict(a)
    for k, e in b.items():
        v = out.get(k, 0) + sign * e
        if v:
            out[k] = v
        else:
            out.pop(k, None)
    return out


class _Elim:
    """State of one elimination (see :func:`bareiss`)."""

    def __init__(self, lanes: list[Lane]) -> None:
        self.lanes = lanes
        self.shadow = next((i for i, ln in enumerate(lanes) if isinstance(ln, ShadowLane)), None)
        self.factors: list[tuple[LaneValue, ...]] = []
        self.P: list[Laurent] = [{}]

    def expand(self, vals: tuple[LaneValue, ...], lau: Laurent) -> tuple[LaneValue, ...]:
        if not lau:
            return vals
        out = list(vals)
        for j, e in sorted(lau.items(), key=lambda je: len(self.factors[je[0]][0])):
            for _ in range(e):
                out = [
                    ln.mul(v, f) for ln, v, f in zip(self.lanes, out, self.factors[j], strict=True)
                ]
        return tuple(out)

    def reduce(
        self, vals: tuple[LaneValue, ...], lau: Laurent
    ) -> tuple[tuple[LaneValue, ...], Laurent]:
        """Divide out pivots with negative exponents where they divide exactly."""
        for j in [j for j, e in lau.items() if e < 0]:
            fj = self.factors[j]
            while lau.get(j, 0) < 0:
                sh = self.shadow
                if sh is not None and sh != 0 and self.lanes[sh].exquo(vals[sh], fj[sh]) is None:
                    break
                q0 = self.lanes[0].exquo(vals[0], fj[0])
                if q0 is None:
                    break
                vals = (
                    q0,
                    *(
                        ln.exquo(v, f)
                        for ln, v, f in zip(self.lanes[1:], vals[1:], fj[1:], strict=True)
                    ),
                )
                lau = _ladd(lau, {j: 1})
        return vals, lau

    def combine(self, t1: Term | None, t2: Term | None) -> Term | None:
        """Return ``t1 - t2`` for terms ``(lau, vals)``, with the common Laurent part kept lazy."""
        if t1 is None:
            if t2 is None:
                return None
            return t2[0], tuple(ln.neg(v) for ln, v in zip(self.lanes, t2[1], strict=True))
        if t2 is None:
            return t1
        (l1, v1), (l2, v2) = t1, t2
        common = {k: min(l1.get(k, 0), l2.get(k, 0)) for k in set(l1) | set(l2)}
        common = {k: e for k, e in common.items() if e}
        a = self.expand(v1, _ladd(l1, common, -1))
        b = self.expand(v2, _ladd(l2, common, -1))
        vals = tuple(ln.sub(x, y) for ln, x, y in zip(self.lanes, a, b, strict=True))
        if self.lanes[0].is_zero(vals[0]):
            return None
        return common, vals


def bareiss(
    rows: dict[int, dict[int, tuple[LaneValue, ...]]],
    order: list[int],
    lanes: list[Lane],
    border: int | None = None,
    on_pivot: Callable[[int, tuple[LaneValue, ...]], tuple[LaneValue, ...]] | None = None,
) -> dict[str, Any]:
    r"""Fraction-free elimination of the columns in ``order`` (Bareiss, sparse and lazy).

    Parameters
    ----------
    rows : dict
        ``rows[i][j]`` is the tuple of lane values of entry (i, j); missing entries are 0.
        Rows and columns ``order`` are eliminated; ``border`` (row and column) is kept.
    order : list of int
        The pivot columns, in order; the pivot row is the same index when possible.
    lanes : list
        The lanes; the first decides zero tests and exactness.
    on_pivot : callable, optional
        ``on_pivot(k, vals) -> vals`` may replace the lane values of the ``k``-th
        pivot (the expression lane stores a symbol).

    Returns
    -------
    dict
        ``factors`` (the pivots' lane values), ``det`` (the Laurent monomial of
        the last pivot, the determinant of the eliminated block up to ``sign``),
        ``sign``, and ``border`` (``(lau, vals)`` of the border entry, the
        bordered determinant, or None when it is 0).

    Raises
    ------
    Singular
        When a column has no nonzero entry left.
    """
    E = _Elim(lanes)
    R: dict[int, dict[int, Term]] = {
        i: {j: ({}, v) for j, v in row.items() if not lanes[0].is_zero(v[0])}
        for i, row in rows.items()
    }
    last = dict.fromkeys(R, 0)
    colrows: dict[int, set[int]] = {}
    for i, row in R.items():
        for j in row:
            colrows.setdefault(j, set()).add(i)

    def bring(i: int, k: int) -> None:
        shift = _ladd(E.P[k], E.P[last[i]], -1)
        if shift:
            R[i] = {j: (_ladd(lau, shift), v) for j, (lau, v) in R[i].items()}
        last[i] = k

    prow: list[int] = []
    pcol: list[int] = []
    for k, col in enumerate(order, start=1):
        cand = [i for i in colrows.get(col, ()) if i != border]
        if not cand:
            raise Singular(col)
        r = col if col in cand else min(cand, key=lambda i: (len(R[i]), i))
        prow.append(r)
        pcol.append(col)
        bring(r, k - 1)
        pivot = R.pop(r)
        for j in pivot:
            colrows[j].discard(r)
        plau, pvals = pivot.pop(col)
        E.factors.append(on_pivot(k, pvals) if on_pivot else pvals)
        Pk = _ladd(plau, {k - 1: 1})
        Pprev = E.P[k - 1]
        E.P.append(Pk)
        for i in sorted(colrows.pop(col)):
            bring(i, k - 1)
            row = R[i]
            aic = row.pop(col)
            new: dict[int, Term] = {}
            for j in set(row) | set(pivot):
                t1 = row.get(j)
                if t1 is not None:
                    t1 = (_ladd(t1[0], Pk), t1[1])
                t2 = pivot.get(j)
                if t2 is not None:
                    t2 = (
                        _ladd(aic[0], t2[0]),
                        tuple(ln.mul(x, y) for ln, x, y in zip(lanes, aic[1], t2[1], strict=True)),
                    )
                t = E.combine(t1, t2)
                if t is None:
                    colrows[j].discard(i)
                    continue
                lau = _ladd(t[0], Pprev, -1)
                vals, lau = (t[1], lau) if t2 is None else E.reduce(t[1], lau)
                new[j] = (lau, vals)
                colrows.setdefault(j, set()).add(i)
            R[i] = new
            last[i] = k
    n = len(order)
    out: dict[str, Any] = {
        "factors": E.factors,
        "det": E.P[n],
        "sign": _parity(prow) * _parity(pcol),
        "border": None,
        "elim": E,
    }
    if border is not None and border in R:
        bring(border, n)
        out["border"] = R[border].get(border)
    return out


def _parity(seq: list[int]) -> int:
    """Sign of the permutation that sorts ``seq`` (by counting inversions)."""
    return -1 if sum(a > b for i, a in enumerate(seq) for b in seq[i + 1 :]) % 2 else 1


def to_expr(f: PolyElement) -> sp.Expr:
    """Return the ring element ``f`` as a sympy expression (like ``f.as_expr()``, faster).

    Each term is built from cached powers in sympy's canonical order, so the
    result is the same expression ``as_expr`` gives.

    >>> from sympy.polys.rings import ring
    >>> _, x, y = ring("x, y", ZZ)
    >>> to_expr(3 * x**2 * y - y + 1) == (3 * x**2 * y - y + 1).as_expr()
    True
    """
    ring = f.ring
    syms = ring.symbols
    dom = ring.domain
    key = cmp_to_key(sp.Basic.compare)
    pw: dict[tuple[int, int], sp.Expr] = {}
    terms = []
    for mon, c in f.items():
        fs = []
        for i, e in enumerate(mon):
            if e:
                x = pw.get((i, e))
                if x is None:
                    x = pw[(i, e)] = syms[i] ** e
                fs.append(x)
        if len(fs) > 1:
            fs.sort(key=key)
        cc = dom.to_sympy(c)
        if not fs:
            terms.append(cc)
        elif cc == 1 and len(fs) == 1:
            terms.append(fs[0])
        elif cc.is_Rational and all(x.is_commutative for x in fs):
            terms.append(sp.Mul._from_args(fs if cc == 1 else [cc, *fs]))
        else:
            terms.append(sp.Mul(cc, *fs))
    return sp.Add(*terms)


def sdeg(f: PolyElement) -> int:
    """Degree in s (the first generator); -1 for 0."""
    return max((m[0] for m in f.itermonoms()), default=-1) if f else -1


def collect_s(f: PolyElement) -> sp.Expr:
    """Write a polynomial in s as sum of (factored coefficient) * s**k, highest power first."""
    by_k: dict[int, dict[tuple[int, ...], Any]] = {}
    for m, c in f.items():
        by_k.setdefault(m[0], {})[(0, *m[1:])] = c
    if set(by_k) <= {0}:
        return to_expr(f)
    terms = []
    for k, d in sorted(by_k.items(), reverse=True):
        coeff = to_expr(f.ring.from_dict(d))
        terms.append((sp.factor(coeff) if len(d) <= 6 else coeff) * s**k)
    return sp.Add(*terms)


def ring_of(exprs: list[sp.Expr]) -> tuple[PolyRing, list[tuple[PolyElement, PolyElement]]]:
    """Place expressions in a ring with s first: a (numerator, denominator) pair each.

    Over ZZ when the coefficients are rational numbers (denominators cleared
    into the pair); otherwise in a ring of s alone over sympy's EX domain.
    """
    K, elems = construct_domain(exprs)
    if K.is_PolynomialRing or K.is_FractionField:
        syms, base = tuple(K.symbols), K.domain
    else:
        syms, base = (), K
    if base not in (ZZ, QQ) or any(g != s and g.has(s) for g in syms):
        ring = PolyRing((s,), EX)
        pairs = []
        for e in exprs:
            n_e, d_e = sp.fraction(sp.cancel(sp.together(e)))
            pairs.append(
                tuple(
                    ring.from_dict({(k,): EX(c) for (k,), c in sp.Poly(x, s).as_dict().items()})
                    for x in (n_e, d_e)
                )
            )
        return ring, pairs
    ring = PolyRing((s, *sorted((g for g in syms if g != s), key=str)), ZZ)
    pairs = []
    for el in elems:
        if K.is_FractionField:
            n_el, d_el = el.numer, el.denom
        elif K.is_PolynomialRing:
            n_el, d_el = el, K.ring.one
        else:
            n_el, d_el = (el.numerator, el.denominator) if base == QQ else (el, 1)
            n_el, d_el = ring(n_el), ring(d_el)
        pair = []
        for f in (n_el, d_el):
            if f.ring.domain == QQ:
                c, f = f.clear_denoms()
                pair.append((f.set_ring(f.ring.clone(domain=ZZ)), c))
            else:
                pair.append((f, 1))
        (n_p, cn), (d_p, cd) = pair
        pairs.append((n_p.set_ring(ring) * int(cd), d_p.set_ring(ring) * int(cn)))
    return ring, pairs


def product(items: list[PolyElement], one: PolyElement) -> PolyElement:
    """Multiply, smallest first."""
    items = sorted((f for f in items if f != one), key=len)
    out = items[0] if items else one
    for f in items[1:]:
        out = out * f
    return out
