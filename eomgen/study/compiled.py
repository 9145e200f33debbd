"""Sympy expressions compiled once into NumPy functions (``lambdify`` with common subexpressions).

A :class:`Compiled` keeps its expressions and arguments and builds the NumPy
function on first use; pickling sends the expressions, not the generated code,
so a compiled kernel travels to Dask worker processes and is rebuilt there.

Examples
--------
>>> import numpy as np
>>> import sympy as sp
>>> k, m = sp.symbols("k m", positive=True)
>>> f = Compiled((sp.sqrt(k / m), sp.Integer(2)), (k, m))
>>> [np.round(x, 3).tolist() for x in f.values(2, np.array([4.0, 16.0]), np.array([1.0, 4.0]))]
[[2.0, 2.0], [2.0, 2.0]]
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import sympy as sp

__all__ = ["Compiled"]


class Compiled:
    """Expressions in ``args`` evaluated over NumPy arrays (broadcast; constants filled in).

    Parameters
    ----------
    exprs : sequence of sympy.Expr
        The expressions (real-valued for real arguments).
    args : sequence of sympy.Symbol
        The arguments, in the order :meth:`values` takes them.
    """

    __slots__ = ("_fn", "args", "exprs")

    def __init__(self, exprs: Sequence[sp.Expr], args: Sequence[sp.Symbol]) -> None:
        self.exprs = tuple(sp.sympify(e) for e in exprs)
        self.args = tuple(args)
        self._fn: Callable[..., Any] | None = None

    def __getstate__(self) -> tuple[tuple[sp.Expr, ...], tuple[sp.Symbol, ...]]:
        return self.exprs, self.args

    def __setstate__(self, state: tuple[tuple[sp.Expr, ...], tuple[sp.Symbol, ...]]) -> None:
        self.exprs, self.args = state
        self._fn = None

    def _function(self) -> Callable[..., Any]:
        if self._fn is None:
            self._fn = sp.lambdify(self.args, list(self.exprs), modules="numpy", cse=True)
        return self._fn

    def values(self, size: int, *arrays: Any) -> list[np.ndarray]:
        """Return each expression as a float array of length ``size`` (arrays: 1-D or scalars)."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            out = self._function()(*arrays)
        return [np.broadcast_to(np.asarray(v, dtype=float), (size,)) for v in out]

    def matrix(self, size: int, shape: tuple[int, int], *arrays: Any) -> np.ndarray:
        """Return the expressions (row-major entries of a ``shape`` matrix) stacked: ``(size, *shape)``."""
        out = np.empty((size, *shape))
        flat = out.reshape(size, -1)
        for j, v in enumerate(self.values(size, *arrays)):
            flat[:, j] = v
        return out
