"""Affine structure of an EOM's forcing: the coefficients of q, q', u, u', u''.

A term walk over the expanded forcing, O(number of terms): no Jacobian of
the whole EOM is formed. Used by :func:`eomgen.linear.linearize` and by
:attr:`EOM.is_linear`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import sympy as sp
from sympy.core.function import AppliedUndef

from eomgen.notation import dot, entries, product

if TYPE_CHECKING:
    from eomgen.derivation.eom import EOM

__all__ = ["AffineParts", "affine_parts", "variables"]


@dataclass(frozen=True, slots=True)
class AffineParts:
    """``f = -C q' - K q + B0 u + B1 u' + B2 u'' + f0`` as sparse dicts ``{(row, col): coeff}``."""

    C: dict[tuple[int, int], sp.Expr]
    K: dict[tuple[int, int], sp.Expr]
    B0: dict[tuple[int, int], sp.Expr]
    B1: dict[tuple[int, int], sp.Expr]
    B2: dict[tuple[int, int], sp.Expr]
    f0: dict[int, sp.Expr]


def variables(eom: EOM) -> dict[sp.Expr, tuple[str, int]]:
    """Map every state and input function (and rate) to (matrix, column)."""
    out: dict[sp.Expr, tuple[str, int]] = {}
    for j, qj in enumerate(eom.q):
        out[qj] = ("K", j)
        out[dot(qj)] = ("C", j)
    for k, u in enumerate(eom.inputs):
        out[u] = ("B0", k)
        out[dot(u)] = ("B1", k)
        out[dot(u, 2)] = ("B2", k)
    return out


def affine_parts(eom: EOM) -> AffineParts | None:
    """Return the affine coefficients of the forcing, or ``None`` if it is nonlinear."""
    table = variables(eom)
    funcs = set(eom.q) | set(eom.inputs)
    parts: dict[str, dict[tuple[int, int], sp.Expr]] = {
        "C": {},
        "K": {},
        "B0": {},
        "B1": {},
        "B2": {},
    }
    f0: dict[int, sp.Expr] = {}
    for i, row in enumerate(entries(eom.forcing)):
        for term in sp.Add.make_args(row):
            if term == 0:
                continue
            factors = sp.Mul.make_args(term)
            hits = [f for f in factors if f in table]
            rest = [f for f in factors if f not in table]
            if len(hits) > 1 or any(_has_function(f, funcs) for f in rest):
                if any(f.is_Add for f in rest) and len(hits) <= 1:
                    # a product not yet expanded: expand this term only and retry
                    sub = affine_terms(sp.expand(term), table, funcs)
                    if sub is None:
                        return None
                    _merge(parts, f0, i, sub)
                    continue
                return None  # a product of variables, a power, a function of a variable
            coeff = product(*rest)
            if not hits:
                f0[i] = f0.get(i, 0) + coeff
                continue
            name, col = table[hits[0]]
            sign = -1 if name in ("C", "K") else 1
            d = parts[name]
            d[(i, col)] = d.get((i, col), 0) + sign * coeff
    return AffineParts(parts["C"], parts["K"], parts["B0"], parts["B1"], parts["B2"], f0)


def affine_terms(
    expr: sp.Expr, table: Mapping[sp.Expr, tuple[str, int]], funcs: set[sp.Expr]
) -> list[tuple[str, int, sp.Expr]] | None:
    """Return ``(matrix, column, coefficient)`` for each term of an expanded expression."""
    out = []
    for term in sp.Add.make_args(expr):
        factors = sp.Mul.make_args(term)
        hits = [f for f in factors if f in table]
        rest = [f for f in factors if f not in table]
        if len(hits) > 1 or any(_has_function(f, funcs) for f in rest):
            return None
        out.append((*table[hits[0]], product(*rest)) if hits else ("f0", 0, product(*rest)))
    return out


def _has_function(f: sp.Expr, funcs: set[sp.Expr]) -> bool:
    """Whether ``f`` contains one of the functions of time ``funcs`` (atoms contain none)."""
    return not f.is_Atom and bool(f.atoms(AppliedUndef) & funcs)


def _merge(
    parts: dict[str, dict[tuple[int, int], sp.Expr]],
    f0: dict[int, sp.Expr],
    i: int,
    terms: list[tuple[str, int, sp.Expr]],
) -> None:
    for name, col, coeff in terms:
        if name == "f0":
            f0[i] = f0.get(i, 0) + coeff
            continue
        sign = -1 if name in ("C", "K") else 1
        parts[name][(i, col)] = parts[name].get((i, col), 0) + sign * coeff
