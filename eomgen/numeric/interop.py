"""Adapters to python-control and scipy.signal: a bound model in their forms, signal names kept.

Both libraries are imported inside the functions (they are optional for the rest
of eomgen and slow to import).

Examples
--------
>>> from eomgen.numeric.bound import BoundTransferFunction
>>> H = BoundTransferFunction.from_coefficients([1], [500, 2000, 5e4], input="F", output="z")
>>> G = to_control(H)
>>> G.input_labels, G.output_labels, G.den[0][0].tolist()
(['F'], ['z'], [1.0, 4.0, 100.0])
"""

from __future__ import annotations

from typing import Any

import numpy as np

from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction

__all__ = ["to_control", "to_scipy"]

Bound = BoundTransferFunction | BoundStateSpace | BoundLinearModel


def _state_space(bound: object) -> BoundStateSpace:
    """The state space of a bound model that is not a transfer function."""
    if isinstance(bound, BoundStateSpace):
        return bound
    if isinstance(bound, BoundLinearModel):
        return bound.state_space()
    msg = f"expected a bound transfer function or state space (see eomgen.bind), not {type(bound).__name__}"
    raise TypeError(msg)


def to_control(bound: Bound) -> Any:
    """Return the python-control form of a bound model, with its signal names.

    Parameters
    ----------
    bound : BoundTransferFunction, BoundStateSpace or BoundLinearModel
        A bound linear model (a linear model goes through its state space with
        every coordinate as an output).

    Returns
    -------
    control.TransferFunction or control.StateSpace
    """
    import control

    if isinstance(bound, BoundTransferFunction):
        return control.tf(
            list(bound.num),
            list(bound.den),
            inputs=[bound.input],
            outputs=[bound.output],
            name=bound.title or None,
        )
    ss = _state_space(bound)
    return control.ss(
        ss.A,
        ss.B,
        ss.C,
        ss.D,
        inputs=list(ss.inputs),
        outputs=list(ss.outputs),
        states=list(ss.states),
        name=ss.title or None,
    )


def to_scipy(bound: Bound) -> Any:
    """Return the :class:`scipy.signal.lti` form of a bound model.

    Examples
    --------
    >>> from eomgen.numeric.bound import BoundTransferFunction
    >>> sys = to_scipy(BoundTransferFunction.from_coefficients([1], [1, 1]))
    >>> type(sys).__name__, sys.poles.tolist()
    ('TransferFunctionContinuous', [-1.0])
    """
    from scipy import signal

    if isinstance(bound, BoundTransferFunction):
        return signal.lti(np.asarray(bound.num), np.asarray(bound.den))
    ss = _state_space(bound)
    return signal.lti(ss.A, ss.B, ss.C, ss.D)
