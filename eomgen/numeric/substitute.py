"""Exact substitution: parameter values into symbolic matrices, out come read-only float arrays.

The values enter as exact rationals (``sympy.Rational`` of each float), so that
what is evaluated is exact until the last rounding to double.

Examples
--------
>>> import sympy as sp
>>> k, m = sp.symbols("k m")
>>> numeric_matrix(sp.Matrix([[k / m, 1], [0, m]]), {k: sp.Integer(3), m: sp.Integer(2)}).tolist()
[[1.5, 1.0], [0.0, 2.0]]
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, cast

import numpy as np
import sympy as sp

from eomgen.derivation import EOM
from eomgen.errors import UnboundParameterError
from eomgen.linear import LinearModel, StateSpace, TransferFunction
from eomgen.notation import s, t

__all__ = ["free_parameters", "frozen_array", "numeric_matrix", "numeric_values", "symbol_values"]

Exact = dict[sp.Symbol, sp.Expr]


def frozen_array(a: Any, ndim: int = 2) -> np.ndarray:
    """Return ``a`` as a read-only float array of at least ``ndim`` dimensions.

    Examples
    --------
    >>> a = frozen_array([1, 2], 2)
    >>> a.shape, a.flags.writeable
    ((1, 2), False)
    """
    out = np.array(a, dtype=float, ndmin=ndim)
    out.setflags(write=False)
    return out


def free_parameters(obj: object) -> set[sp.Symbol]:
    """Return the parameters (free symbols, not s or t) of a TransferFunction, StateSpace, LinearModel or EOM."""
    match obj:
        case TransferFunction():
            # every free symbol of a parsed model is a Symbol (sympy types them as Basic)
            return cast(set[sp.Symbol], (obj.num.free_symbols | obj.den.free_symbols) - {s})
        case StateSpace():
            return set().union(*(X.free_symbols for X in (obj.A, obj.B, obj.C, obj.D)))
        case LinearModel():
            return set().union(
                *(X.free_symbols for X in (obj.M, obj.C, obj.K, obj.B0, obj.B1, obj.B2, obj.f0))
            )
        case EOM():
            return (obj.mass_matrix.free_symbols | obj.forcing.free_symbols) - {t}
    msg = (
        f"bind() takes a TransferFunction, StateSpace, LinearModel or EOM, not {type(obj).__name__}"
    )
    raise TypeError(msg)


def symbol_values(obj: Any, by_name: dict[str, float]) -> dict[sp.Symbol, float]:
    """Return the values of ``obj``'s parameters found in ``by_name``, keyed by ``obj``'s own symbols."""
    return {x: by_name[x.name] for x in free_parameters(obj) if x.name in by_name}


def numeric_matrix(X: sp.MatrixBase, exact: Exact) -> np.ndarray:
    """Return the read-only float array of ``X`` with the ``exact`` values substituted."""
    out = np.zeros(X.shape)
    for (i, j), v in X.todok().items():
        out[i, j] = float(v.xreplace(exact))
    return frozen_array(out)


def numeric_values(exprs: Sequence[sp.Expr], exact: Exact, label: str) -> np.ndarray:
    """Return the floats of ``exprs`` with ``exact`` substituted (``label`` names them in an error)."""
    vals = [sp.sympify(e).xreplace(exact) for e in exprs]
    left = sorted({x.name for v in vals for x in v.free_symbols})
    if left:
        msg = f"output {label}: no value for {', '.join(left)}"
        raise UnboundParameterError(msg)
    return np.array([float(v) for v in vals], dtype=float)
