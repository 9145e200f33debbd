"""Poles, zeros and DC gain of any model: symbolic, bound, or a system to bind.

A symbolic transfer function answers with sympy roots; a bound model with numpy
arrays (:mod:`eomgen.numeric.lti` does the arithmetic); anything else is bound
first (with the values its system declares).

Examples
--------
>>> from eomgen.numeric.bound import BoundTransferFunction
>>> H = BoundTransferFunction.from_coefficients([1, 3], [1, 3, 2])  # (s + 3)/((s + 1)(s + 2))
>>> poles(H).real.tolist(), zeros(H).real.tolist(), dc_gain(H)
([-1.0, -2.0], [-3.0], 1.5)
"""

from __future__ import annotations

from typing import overload

import numpy as np
import sympy as sp

from eomgen.linear import LinearModel, StateSpace, TransferFunction
from eomgen.numeric.bound import (
    BoundLinearModel,
    BoundStateSpace,
    BoundTransferFunction,
    Model,
)
from eomgen.numeric.dense_cost import DenseCost, analysis_cost, check
from eomgen.numeric.kernels_large import path_order, path_poles
from eomgen.numeric.lti import transmission_zeros
from eomgen.numeric.response import as_state_space

__all__ = [
    "EXACT_ORDER",
    "INSTEAD",
    "check_dense",
    "dc_gain",
    "path_model_poles",
    "path_order_of",
    "poles",
    "zeros",
]

#: The models answered with numpy arrays (a symbolic one is bound first).
_Arrays = BoundStateSpace | BoundLinearModel | StateSpace | LinearModel


@overload
def dc_gain(model: TransferFunction) -> sp.Expr: ...
@overload
def dc_gain(model: BoundTransferFunction) -> float: ...
@overload
def dc_gain(model: _Arrays) -> np.ndarray: ...


def dc_gain(model: Model) -> sp.Expr | float | np.ndarray:
    """Return the DC gain: a matrix for a state space, a number for a transfer function.

    For a singular :math:`A` the limit :math:`s \\to 0` is taken (Richardson
    extrapolation of two nearby evaluations): finite where the pole at the
    origin cancels (python-control #640), ``inf`` where it does not.
    """
    if isinstance(model, TransferFunction | BoundTransferFunction):
        return model.dc_gain()
    return as_state_space(model).dc_gain()


#: Up to this many states the exact route is used (it is then fast and exact).
EXACT_ORDER = 16

#: What works on a model whose dense poles or zeros are beyond the budget.
INSTEAD = (
    "eomgen.numeric.lowest_modes on eomgen.numeric.bind_sparse (its lowest modes, sparse), "
    "or eomgen analyze --modes 20"
)


def check_dense(command: str, model: _Arrays, pairs: int) -> None:
    """Refuse dense poles (``pairs=0``) or zeros of a large model beyond the dense budget.

    The cost is :func:`~eomgen.numeric.dense_cost.analysis_cost` of a linear
    model's coordinates (its state space, then eig(A) and ``pairs`` Rosenbrock
    pencils), or, for a state space, 10 n^3 flops per eigenvalue problem of its
    n states. Up to :data:`EXACT_ORDER` states nothing is checked.

    Raises
    ------
    DenseBudgetError
        Beyond the budget (``EOMGEN_DENSE_MEMORY``, ``EOMGEN_DENSE_FLOPS``).

    Examples
    --------
    >>> from eomgen.numeric.bound import BoundTransferFunction
    >>> ss = BoundTransferFunction.from_coefficients([1], [1, 2, 5]).state_space()
    >>> check_dense("poles", ss, 0)
    """
    if isinstance(model, BoundLinearModel | LinearModel):
        n = len(model.names)
        title = model.system_name if isinstance(model, LinearModel) else model.title
        if 2 * n <= EXACT_ORDER:
            return
        cost = analysis_cost(n, pairs)
    else:
        n = int(model.A.shape[0])
        title = model.title if isinstance(model, BoundStateSpace) else ""
        if n <= EXACT_ORDER:
            return
        p = n + 2
        cost = DenseCost(
            "dense poles and zeros (eigenvalues of A and of the Rosenbrock pencil)",
            n,
            8.0 * (n * n + 3 * p * p * min(pairs, 1)),
            10.0 * n**3 + pairs * 30.0 * p**3,
        )
    check(command, title or "the model", cost, INSTEAD)


def path_order_of(bound: BoundLinearModel, lin: LinearModel) -> np.ndarray | None:
    """Return the coordinates of a bound model in path (chain) order, or None if it is no path."""
    if lin.rates or np.asarray(bound.B1).any() or np.asarray(bound.B2).any():
        return None
    return path_order(np.asarray(bound.M), np.asarray(bound.C), np.asarray(bound.K))


def path_model_poles(bound: BoundLinearModel, lin: LinearModel) -> np.ndarray | None:
    """Return the poles of a path model (None when it is not one, or is small).

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.numeric.bind import bind
    >>> s1 = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> lin = eg.linearize(eg.derive(s1).eom)
    >>> path_model_poles(bind(lin, m=1, k=4), lin).tolist()
    [2j, -2j]
    """
    order = path_order_of(bound, lin)
    if order is None:
        return None
    return path_poles(np.asarray(bound.M), np.asarray(bound.C), np.asarray(bound.K), order)


@overload
def poles(model: TransferFunction) -> list[sp.Expr]: ...
@overload
def poles(model: BoundTransferFunction | _Arrays) -> np.ndarray: ...


def poles(model: Model) -> list[sp.Expr] | np.ndarray:
    """Return the poles (rad/s): a numpy array for a bound model, sympy roots for a symbolic one."""
    if isinstance(model, TransferFunction):
        return model.poles()
    if isinstance(model, BoundTransferFunction):
        return model.poles
    if isinstance(model, BoundLinearModel) and isinstance(model.source, LinearModel):
        fast = path_model_poles(model, model.source) if model.source.order > EXACT_ORDER else None
        if fast is not None:  # a large chain: no dense 2N x 2N eigenproblem
            return fast
    check_dense("poles", model, 0)
    return as_state_space(model).poles()


@overload
def zeros(
    model: TransferFunction, *, input: str | None = ..., output: str | None = ...
) -> list[sp.Expr]: ...
@overload
def zeros(
    model: BoundTransferFunction | _Arrays, *, input: str | None = ..., output: str | None = ...
) -> np.ndarray: ...


def zeros(
    model: Model, *, input: str | None = None, output: str | None = None
) -> list[sp.Expr] | np.ndarray:
    """Return the zeros of one input-output pair (transmission zeros of a state space)."""
    if isinstance(model, TransferFunction):
        return model.zeros()
    if isinstance(model, BoundTransferFunction):
        return model.zeros
    check_dense("zeros", model, 1)
    ss = as_state_space(model)
    i, k = ss.output_index(output), ss.input_index(input)
    return transmission_zeros(ss.A, ss.B[:, k], ss.C[i], float(ss.D[i, k]))
