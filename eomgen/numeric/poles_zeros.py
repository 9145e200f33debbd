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

from typing import Any

from eomgen.linear import TransferFunction
from eomgen.numeric.bound import BoundTransferFunction
from eomgen.numeric.lti import transmission_zeros
from eomgen.numeric.response import as_state_space

__all__ = ["dc_gain", "poles", "zeros"]


def dc_gain(model: Any) -> Any:
    """Return the DC gain: a matrix for a state space, a number for a transfer function.

    For a singular :math:`A` the limit :math:`s \\to 0` is taken (Richardson
    extrapolation of two nearby evaluations): finite where the pole at the
    origin cancels (python-control #640), ``inf`` where it does not.
    """
    if isinstance(model, TransferFunction | BoundTransferFunction):
        return model.dc_gain()
    return as_state_space(model).dc_gain()


def poles(model: Any) -> Any:
    """Return the poles (rad/s): a numpy array for a bound model, sympy roots for a symbolic one."""
    if isinstance(model, TransferFunction):
        return model.poles()
    if isinstance(model, BoundTransferFunction):
        return model.poles
    return as_state_space(model).poles()


def zeros(model: Any, *, input: str | None = None, output: str | None = None) -> Any:
    """Return the zeros of one input-output pair (transmission zeros of a state space)."""
    if isinstance(model, TransferFunction):
        return model.zeros()
    if isinstance(model, BoundTransferFunction):
        return model.zeros
    ss = as_state_space(model)
    i, k = ss.output_index(output), ss.input_index(input)
    return transmission_zeros(ss.A, ss.B[:, k], ss.C[i], float(ss.D[i, k]))
