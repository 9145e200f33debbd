"""Immutable sparse sympy matrices built in O(entries · log entries), identical to sympy's own.

``sympy.ImmutableSparseMatrix(n, m, entries)`` stores its entries as a
:class:`sympy.Dict` whose items sympy puts in canonical order with
:func:`sympy.ordered`: by node count, then by :func:`sympy.default_sort_key`
of the whole ``((i, j), value)`` item. Computing that sort key for every
entry's expression dominates the cost of an EOM's matrices (half a second
for a 200-mass chain). The key of an item compares its position ``(i, j)``
before its value, and positions are unique, so the canonical order is
exactly "node count, then row, then column": :func:`sparse_matrix` sorts by
that and builds the same object (same ``args``, ``==`` and hash) without
ever taking a sort key of an expression.
"""

from __future__ import annotations

from collections.abc import Mapping

import sympy as sp
from sympy.core.sorting import _node_count

__all__ = ["sparse_matrix"]


def sparse_matrix(
    rows: int, cols: int, entries: Mapping[tuple[int, int], sp.Expr]
) -> sp.ImmutableSparseMatrix:
    """Return ``sympy.ImmutableSparseMatrix(rows, cols, entries)``, built without sort keys.

    Zero entries are dropped, as sympy does. The values are sympy objects (or Python ints).

    Examples
    --------
    >>> a, b = sp.symbols("a b")
    >>> entries = {(0, 0): a + b, (1, 0): a, (0, 1): sp.Integer(0)}
    >>> M = sparse_matrix(2, 2, entries)
    >>> M == sp.ImmutableSparseMatrix(2, 2, entries), M.args == sp.ImmutableSparseMatrix(2, 2, entries).args
    (True, True)
    """
    cls = sp.ImmutableSparseMatrix
    smat = {
        (int(i), int(j)): sp.Integer(v) if isinstance(v, int) else v
        for (i, j), v in entries.items()
        if v != 0
    }
    rep = cls._smat_to_DomainMatrix(rows, cols, smat)
    dok = rep.to_sympy().to_dok()
    keyed = []
    for (i, j), v in dok.items():
        item = sp.Tuple(sp.Tuple(sp.Integer(i), sp.Integer(j)), v)
        keyed.append(((4 + _node_count(v), i, j), item))
    keyed.sort(key=lambda kv: kv[0])
    items = [item for _, item in keyed]
    d = sp.Basic.__new__(sp.Dict, *items)
    d.elements = frozenset(items)
    d._dict = dict(items)  # type: ignore[arg-type]  # sympy's Tuple of two is a pair
    obj = sp.Basic.__new__(cls, sp.Integer(rows), sp.Integer(cols), d)
    obj._rows = rows
    obj._cols = cols
    obj._rep = rep
    return obj
