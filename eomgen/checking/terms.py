r"""Rows as sums of terms: ``{time factor: coefficient}``, and the expected rows by element.

An equation row is compared term by term. :func:`split` writes an expression
as a sum :math:`\sum_k c_k\,\phi_k(t)` where each :math:`\phi_k` is a product
of the functions of time in a term (:math:`\ddot x_1`, :math:`x_2`,
:math:`F(t)`, :math:`\sin\theta`, or 1 for a constant) and :math:`c_k` is
free of time. :func:`expected` does this for the residual of a reduction and
for each element's contribution to it, so that every coefficient of the EOM
knows which elements made it.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.notation import t
>>> x = sp.Function("x")(t)
>>> k, m = sp.symbols("k m", positive=True)
>>> split(m * x.diff(t, 2) + k * (x - 1)) == {x.diff(t, 2): m, x: k, 1: -k}
True
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from eomgen.derivation import lagrange
from eomgen.derivation.contributions import Contribution, contributions
from eomgen.kinematics import Reduction
from eomgen.notation import t

__all__ = [
    "Expected",
    "constant_ratio",
    "expected",
    "is_zero",
    "rates",
    "sample",
    "signature",
    "split",
]

Terms = dict[sp.Expr, sp.Expr]


@lru_cache(maxsize=1024)
def rates(q: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Return ``(q, q', q'')`` (cached: sympy's derivatives are slow to build).

    Examples
    --------
    >>> rates(sp.Function("x")(t))[2]
    Derivative(x(t), (t, 2))
    """
    return q, q.diff(t), q.diff(t, 2)


def _value(symbol: sp.Symbol, point: int) -> sp.Rational:
    """A fixed random positive rational for ``symbol`` at sample point 0 or 1."""
    h = zlib.crc32(f"{symbol.name}:{point}".encode())
    return sp.Rational(101 + h % 8887, 97 + (h >> 16) % 6011)


def sample(expr: sp.Expr, point: int) -> sp.Expr | None:
    """Return ``expr`` with every symbol replaced by its value at sample ``point`` (or None).

    The values are exact rationals, so a rational function evaluates exactly; ``None``
    means the expression is undefined there (a division by zero).

    Examples
    --------
    >>> k = sp.Symbol("k", positive=True)
    >>> sample(k - k, 0), sample(k, 0).is_Rational
    (0, True)
    """
    if expr.is_Number:
        return expr
    value = expr.xreplace({x: _value(x, point) for x in expr.free_symbols})
    if value.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
        return None
    return value


def _numeric(value: sp.Expr) -> complex | None:
    try:
        return complex(value.evalf(40))
    except (TypeError, ValueError):
        return None


def is_zero(expr: sp.Expr) -> bool:
    """Whether a time-free coefficient is identically zero.

    Decided at two sample points of exact rational parameter values (a
    rational function that vanishes at both is zero with overwhelming
    probability; the values are fixed, so the answer is deterministic), with
    a symbolic ``cancel`` where a sample is undefined or not a number.

    Examples
    --------
    >>> a, b = sp.symbols("a b", positive=True)
    >>> is_zero(1/(a + b) - 1/(a*(1 + b/a))), is_zero(a - b)
    (True, False)
    """
    if expr == 0:
        return True
    for point in (0, 1):
        value = sample(expr, point)
        if value is None:
            return _symbolic_zero(expr)
        if value == 0:
            continue
        if value.is_Rational:
            return False
        number = _numeric(value)
        if number is None:
            return _symbolic_zero(expr)
        if abs(number) > 1e-25:
            return False
    return True


def _symbolic_zero(expr: sp.Expr) -> bool:
    value = sp.cancel(sp.together(expr))
    return value == 0 or sp.expand(value) == 0


def signature(expr: sp.Expr) -> tuple[str, str] | None:
    """Two numbers identifying ``expr`` up to equality (its values at the sample points)."""
    out = []
    for point in (0, 1):
        value = sample(expr, point)
        if value is not None and value.is_Rational:
            out.append(str(value))
            continue
        number = None if value is None else _numeric(value)
        if number is None:
            return None
        out.append(f"{number.real:.12g},{number.imag:.12g}")
    return out[0], out[1]


def constant_ratio(a: sp.Expr, b: sp.Expr) -> sp.Expr | None:
    """Return ``a/b`` if it is a constant (the same at both sample points), else ``None``.

    Examples
    --------
    >>> k, m = sp.symbols("k m", positive=True)
    >>> constant_ratio(-2 * k / m, k / m), constant_ratio(k, m)
    (-2, None)
    """
    values = []
    for point in (0, 1):
        va, vb = sample(a, point), sample(b, point)
        if va is None or vb is None or vb == 0:
            return None
        values.append(va / vb)
    if values[0].is_Rational and values[1].is_Rational:
        return values[0] if values[0] == values[1] else None
    n0, n1 = _numeric(values[0]), _numeric(values[1])
    if n0 is None or n1 is None or abs(n0 - n1) > 1e-20 * (1 + abs(n0)):
        return None
    return sp.factor(sp.cancel(sp.together(a / b)))


def split(expr: sp.Expr) -> Terms:
    """Return ``expr`` as ``{product of its functions of time: coefficient}`` (zeros dropped).

    Examples
    --------
    >>> from eomgen.notation import t
    >>> F = sp.Function("F")(t)
    >>> split(2 * F + 3) == {F: 2, 1: 3}
    True
    """
    out: dict[sp.Expr, list[sp.Expr]] = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        timed: list[sp.Expr] = []
        rest: list[sp.Expr] = []
        for f in sp.Mul.make_args(term):
            (timed if f.has(t) else rest).append(f)
        out.setdefault(sp.Mul(*timed), []).append(sp.Mul(*rest))
    terms: Terms = {}
    for key, parts in out.items():
        c = sp.Add(*parts)
        if not is_zero(c):
            terms[key] = c
    return terms


@dataclass(frozen=True, slots=True)
class Expected:
    """The expected rows of a reduction, term by term, and who contributed each term.

    ``rows[j]`` is the residual row of coordinate ``names[j]`` split into
    terms; ``parts[j]`` pairs each contribution touching that row with its
    terms there; ``residual`` holds the rows as expressions.
    """

    names: tuple[str, ...]
    q: tuple[sp.Expr, ...]
    rows: tuple[Terms, ...]
    parts: tuple[tuple[tuple[Contribution, Terms], ...], ...]
    residual: tuple[sp.Expr, ...]
    equations: tuple[sp.Eq, ...] = ()
    mass_matrix: sp.ImmutableSparseMatrix | None = None

    def owners(self, j: int, key: sp.Expr) -> list[tuple[Contribution, sp.Expr]]:
        """The contributions to the term ``key`` of row ``j``, with their coefficients."""
        return [(c, terms[key]) for c, terms in self.parts[j] if key in terms]


@lru_cache(maxsize=128)
def expected(red: Reduction) -> Expected:
    """Return the expected rows of ``red`` with each element's terms (cached per reduction).

    Examples
    --------
    >>> import eomgen as eg
    >>> e = expected(eg.reduce(eg.load("systems/sdof.toml")))
    >>> [c.label for c, _ in e.parts[0]]
    ['mass m', 'spring k', 'damper c', 'input F']
    """
    contribs = contributions(red)
    rows, parts, residual = [], [], []
    for j in range(red.dof):
        mine = []
        for c in contribs:
            terms = split(c.rows[j]) if c.rows[j] != 0 else {}
            if terms:
                mine.append((c, terms))
        total = sp.Add(*(c.rows[j] for c in contribs))
        residual.append(total)
        rows.append(split(total))
        parts.append(tuple(mine))
    eom = lagrange(red).eom
    return Expected(
        red.names, red.q, tuple(rows), tuple(parts), tuple(residual), eom.equations, eom.mass_matrix
    )
