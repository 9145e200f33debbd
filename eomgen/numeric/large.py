"""Poles, zeros and DC gain of a large bound model without its transfer-function polynomials.

For a model beyond :data:`EXACT_ORDER` states the exact route (eliminate over
the rationals, then find the roots of the reduced polynomials at 40 digits) costs
minutes: its polynomials have degree 2N and coefficients of thousands of digits.
When the model is a path (a chain, see :func:`eomgen.numeric.kernels_large.path_order`)
and the pair is a force on one coordinate and that coordinate's position,
velocity or acceleration, :func:`path_analysis` gets the same answers from
:mod:`eomgen.numeric.kernels_large` in O(N^2) flops and O(N) steps; else it
returns ``None`` and the caller keeps the exact route.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.numeric.bind import bind
>>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
...                         eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
>>> lin = eg.linearize(eg.derive(car).eom)
>>> a = path_analysis(bind(lin, m=500, k=5e4, c=2e3), lin, "F", "z")
>>> np.round(a.poles, 12).tolist(), a.dc_gain, a.unit
([(-2+9.797958971133j), (-2-9.797958971133j)], 2e-05, 'm')
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from eomgen.linear import LinearModel, output
from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace
from eomgen.numeric.kernels_large import (
    cancel_common,
    conjugate_pairs,
    path_transfer,
)
from eomgen.numeric.poles_zeros import dc_gain, path_order_of, zeros
from eomgen.numeric.units import unit_of_quantity

__all__ = ["LargeTransfer", "dense_analysis", "path_analysis"]


@dataclass(frozen=True, slots=True)
class LargeTransfer:
    r"""The transfer function y/u of a large model: :math:`k\prod(s - z_i)/\prod(s - p_i)`."""

    zeros: np.ndarray
    poles: np.ndarray
    gain: float
    dc_gain: float
    input: str
    output: str
    unit: str

    @property
    def order(self) -> int:
        """The number of poles (after cancellation)."""
        return int(self.poles.size)


def _single(values: np.ndarray) -> tuple[int, float] | None:
    nz = np.flatnonzero(values)
    return (int(nz[0]), float(values[nz[0]])) if nz.size == 1 else None


def path_analysis(
    bound: BoundLinearModel,
    lin: LinearModel,
    input: str,
    spec: str,
    poles: np.ndarray | None = None,
) -> LargeTransfer | None:
    """Return y/u of a path model for a force on one coordinate and one coordinate output.

    Parameters
    ----------
    bound : BoundLinearModel
        The bound linear model.
    lin : LinearModel
        Its symbolic source (for the output language).
    input : str
        The input's name.
    spec : str
        The output (``"x3"``, ``"velocity(x3)"``, ``"acceleration(x3)"``, a scaled one).
    poles : ndarray, optional
        The model's poles when already known (:func:`path_model_poles`).

    Returns
    -------
    LargeTransfer or None
        None when the model is not a path, the pair is not of that form, K is
        singular (a free chain), or an iteration did not converge.
    """
    order = path_order_of(bound, lin)
    if order is None:
        return None
    col = _single(np.asarray(bound.B0)[:, lin.input_index(input)])
    y = output(lin, spec)
    by_name = dict(bound.values)
    groups = (y.cq, y.cv, y.ca, y.d0, y.d1, y.dd)
    free = {
        x
        for terms in groups
        for e in terms
        for x in sp.sympify(e).free_symbols
        if isinstance(x, sp.Symbol)
    }
    exact = {x: sp.Rational(by_name[x.name]) for x in free if x.name in by_name}
    parts = []
    for terms in groups:
        try:
            parts.append(np.array([float(sp.sympify(e).xreplace(exact)) for e in terms]))
        except TypeError:  # a parameter without a value
            return None
    cq, cv, ca, d0, d1, dd = parts
    if col is None or d0.any() or d1.any() or dd.any():
        return None
    rows = [(k, c) for k, c in enumerate((cq, cv, ca)) if c.any()]
    one = _single(rows[0][1]) if len(rows) == 1 else None
    if one is None:  # not the position, velocity or acceleration of one coordinate
        return None
    derivative, (j, scale) = rows[0][0], one
    i, b = col
    M, C, K = (np.asarray(X) for X in (bound.M, bound.C, bound.K))
    found = path_transfer(M, C, K, order, i, j, derivative, poles)
    if found is None:
        return None
    return LargeTransfer(
        found.zeros,
        found.poles,
        found.gain * b * scale,
        found.dc_gain * b * scale,
        input,
        y.label,
        unit_of_quantity(y.quantity),
    )


def dense_analysis(ss: BoundStateSpace) -> LargeTransfer:
    """Return y/u of a one-input, one-output bound state space by dense eigenvalues.

    The poles are the eigenvalues of A, the zeros the finite eigenvalues of the
    Rosenbrock pencil; a zero within :data:`~eomgen.numeric.kernels_large.CANCEL`
    of a pole cancels it (an uncontrollable or unobservable mode); the DC gain
    is a solve. O(n^3) time and O(n^2) memory, with no polynomial: the route for
    a large model that is not a chain.

    Examples
    --------
    >>> import numpy as np
    >>> ss = BoundStateSpace(np.array([[0.0, 1], [-4, -1]]), np.array([[0.0], [1]]),
    ...                      np.array([[1.0, 0]]), np.zeros((1, 1)), ("x", "v"), ("F",), ("x",))
    >>> a = dense_analysis(ss)
    >>> a.zeros.tolist(), round(a.dc_gain, 12), round(a.gain, 12)
    ([], 0.25, 1.0)
    """
    from eomgen.numeric.roundoff import eigenvalues

    z, p = (_exact_pairs(x) for x in (zeros(ss), eigenvalues(ss.A)))
    gain = _markov(ss, ss.n_states - z.size)  # before cancelling: the leading coefficient
    z, p = cancel_common(z, p)
    return LargeTransfer(
        z[np.lexsort((-z.imag, -z.real))],
        p[np.lexsort((-p.imag, -p.real))],
        gain,
        float(np.real(dc_gain(ss)[0, 0])),
        ss.inputs[0],
        ss.outputs[0],
        ss.units[0] if ss.units else "",
    )


def _exact_pairs(z: np.ndarray) -> np.ndarray:
    paired = conjugate_pairs(z)
    return z if paired is None else paired


def _markov(ss: BoundStateSpace, relative_degree: int) -> float:
    """The leading coefficient: D, or C A^(r-1) B (a scaled power iteration: no overflow)."""
    if relative_degree <= 0:
        return float(ss.D[0, 0])
    v, log_scale = ss.B[:, 0].astype(float), 0.0
    for _ in range(relative_degree - 1):
        v = ss.A @ v
        size = float(np.abs(v).max(initial=0.0))
        if size == 0:
            return 0.0
        v, log_scale = v / size, log_scale + np.log(size)
    with np.errstate(over="ignore"):
        return float(ss.C[0] @ v * np.exp(log_scale))
