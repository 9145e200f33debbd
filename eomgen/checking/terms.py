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

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from eomgen.derivation import lagrange
from eomgen.derivation.contributions import Contribution, contributions
from eomgen.kinematics import Reduction
from eomgen.notation import t

__all__ = ["Expected", "expected", "is_zero", "split"]

Terms = dict[sp.Expr, sp.Expr]


def is_zero(expr: sp.Expr) -> bool:
    """Whether a time-free coefficient is identically zero (rational simplification).

    Examples
    --------
    >>> a, b = sp.symbols("a b", positive=True)
    >>> is_zero(1/(a + b) - 1/(a*(1 + b/a)))
    True
    """
    if expr == 0:
        return True
    value = sp.cancel(sp.together(expr))
    if value == 0:
        return True
    return sp.expand(value) == 0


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
