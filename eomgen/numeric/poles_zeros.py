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
from eomgen.numeric.lti import transmission_zeros
from eomgen.numeric.response import as_state_space

__all__ = ["dc_gain", "poles", "zeros"]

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
    ss = as_state_space(model)
    i, k = ss.output_index(output), ss.input_index(input)
    return transmission_zeros(ss.A, ss.B[:, k], ss.C[i], float(ss.D[i, k]))
