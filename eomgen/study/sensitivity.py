"""Exact sensitivities of a metric to the parameters: ∂metric/∂p and ∂ln metric/∂ln p.

:func:`sensitivity` differentiates, never differences:

* where the metric has a **closed form** in the parameters (the kernel's
  ``expr`` of :func:`eomgen.study.kernels.metric_kernel`: ζ = c/(2√(km)),
  the DC gain, |H(jω)|, ...), by sympy's ``diff`` of that expression,
  lambdified (NumPy, common subexpressions eliminated) and evaluated on
  the arrays of ``at``;
* where it has none (the poles of three or more masses, and ωn and ζ taken
  from them), by the **eigenvalue derivative**: for a simple eigenvalue λ of
  the state matrix A with right eigenvector v and left eigenvector w,
  :math:`\\partial\\lambda/\\partial p = w^H (\\partial A/\\partial p) v / (w^H v)`,
  with :math:`\\partial A/\\partial p` symbolic. The rows of :math:`V^{-1}` are
  the left eigenvectors normalised so that :math:`w_i^H v_i = 1`; a batch of
  points is one stacked ``eig`` and ``inv``. Then for a pole λ = σ + jω_d,
  :math:`\\omega_n = |\\lambda|` and :math:`\\zeta = -\\sigma/|\\lambda|` give
  :math:`\\partial\\omega_n = \\mathrm{Re}(\\bar\\lambda\\,\\partial\\lambda)/|\\lambda|`
  and :math:`\\partial\\zeta = -\\partial\\sigma/|\\lambda| - \\zeta\\,\\partial\\omega_n/|\\lambda|`
  (:mod:`eomgen.study.eigen_derivatives`);
* for gains without a closed form (``dc_gain`` and ``magnitude@W`` above order
  4, ``peak_gain``), by the derivative of :math:`H(j\\omega)` from the state
  space or the coefficients, the peak by the envelope theorem
  (:mod:`eomgen.study.gain_derivatives`).

The normalised sensitivity :math:`S = (p/m)\\,\\partial m/\\partial p` is the
per-cent change of the metric for one per cent of the parameter: its sign
says the direction, and multiplied by a tolerance in per cent it is the
first-order change of the metric. Where the metric is 0 it is not defined
(NaN).

Examples
--------
>>> import eomgen as eg
>>> s = eg.sensitivity(eg.problem("4.9"), "zeta_1")
>>> {p: round(float(v), 3) for p, v in s.normalised.items()}
{'c': 1.0, 'k': -0.5, 'm': -0.5}
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from eomgen.errors import StudyError
from eomgen.study.eigen_derivatives import (
    EIGEN_METRICS,
    MODE,
    broadcast,
    eigen_route,
    numeric_lambdify,
)
from eomgen.study.gain_derivatives import GAIN, gain_route

if TYPE_CHECKING:  # pragma: no cover
    import sympy as sp
    from numpy.typing import NDArray

__all__ = ["Sensitivity", "loaded", "sensitivity"]


@dataclass(frozen=True)
class Sensitivity:
    """The sensitivities of one metric at one point or over a sweep.

    Attributes
    ----------
    metric : str
        The metric.
    at : dict of str to ndarray
        The parameter values, broadcast to the points' shape.
    value : ndarray
        The metric at the points (a trailing axis for a metric with one value per pole or mode).
    partial : dict of str to ndarray
        ∂metric/∂p, in the metric's unit per the parameter's SI unit.
    normalised : dict of str to ndarray
        ∂ln metric/∂ln p (dimensionless).
    method : str
        ``"closed form"`` or ``"eigenvalue derivative"``.
    expr : sympy.Expr or None
        The closed form differentiated, when there is one.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.sensitivity(eg.problem("4.9"), "omega_n_1")
    >>> s.method, [p for p, _ in s.ranking]
    ('closed form', ['k', 'm', 'c'])
    """

    metric: str
    at: dict[str, NDArray[np.float64]]
    value: NDArray[Any]
    partial: dict[str, NDArray[Any]]
    normalised: dict[str, NDArray[Any]]
    method: str
    expr: sp.Expr | None = field(default=None, repr=False)

    @property
    def ranking(self) -> tuple[tuple[str, float], ...]:
        """The parameters by decreasing largest |∂ln metric/∂ln p| over the points.

        Examples
        --------
        >>> import eomgen as eg
        >>> eg.sensitivity(eg.problem("4.9"), "zeta_1").ranking[0]
        ('c', 1.0)
        """
        scores = {}
        for name, s in self.normalised.items():
            a = np.abs(np.asarray(s))
            scores[name] = float(np.nanmax(a)) if np.isfinite(a).any() else float("nan")
        order = sorted(scores, key=lambda p: (-np.nan_to_num(scores[p], nan=-1.0), p))
        return tuple((p, round(scores[p], 12)) for p in order)

    def table(self) -> Any:
        """A pandas DataFrame: one row per parameter, ∂m/∂p and ∂ln m/∂ln p (for a single point).

        Examples
        --------
        >>> import eomgen as eg
        >>> float(eg.sensitivity(eg.problem("4.9"), "zeta").table().loc["c", "normalised"])
        1.0
        """
        import pandas as pd

        rows = {
            p: {
                "partial": _scalar(self.partial[p]),
                "normalised": _scalar(self.normalised[p]),
            }
            for p, _ in self.ranking
        }
        return pd.DataFrame.from_dict(rows, orient="index")


def _scalar(x: Any) -> Any:
    a = np.asarray(x)
    if a.size != 1:
        msg = "Sensitivity.table: the result holds several points; read .partial and .normalised"
        raise StudyError(msg)
    value = a.reshape(()).item()
    return round(value, 12) if isinstance(value, float) else value


def loaded(model: Any) -> Any:
    """``model``, or the system a file name or a problem name of the library stands for.

    Examples
    --------
    >>> loaded("4.9").name
    'Car suspension'
    """
    if isinstance(model, str):
        import os

        from eomgen.library import problem
        from eomgen.model.declare import load

        return load(model) if os.path.exists(model) else problem(model)
    return model


def _prepared(model: Any, input: str | None, output: str | None) -> Any:
    """The study model of ``model`` (a system file or a problem of the library by name too)."""
    from eomgen.study.model import prepare

    return prepare(loaded(model), input=input, output=output)


def _points(
    m: Any, at: Mapping[str, Any] | None, values: Mapping[str, Any] | None
) -> dict[str, NDArray[np.float64]]:
    """Every parameter's values at the points: ``at``, else ``values``, else declared; broadcast."""
    given = dict(at or {})
    raw: dict[str, Any] = {**m.fixed(tuple(given), values), **given}
    arrays = {n: np.asarray(raw[n], dtype=float) for n in m.symbols}
    try:
        shape = np.broadcast_shapes(*(a.shape for a in arrays.values()))
    except ValueError:
        shown = ", ".join(f"{n} {a.shape}" for n, a in arrays.items() if a.ndim)
        msg = f"sensitivity: the arrays of at= do not broadcast together ({shown})"
        raise StudyError(msg) from None
    return {n: np.broadcast_to(a, shape) for n, a in arrays.items()}


def _closed_form(kernel: Any) -> Any:
    """The kernel's closed form, or None where it runs numerics (a seam for the two-route tests)."""
    return kernel.expr


def sensitivity(
    model: Any,
    metric: str,
    at: Mapping[str, Any] | None = None,
    *,
    params: Sequence[str] | None = None,
    values: Mapping[str, Any] | None = None,
    input: str | None = None,
    output: str | None = None,
) -> Sensitivity:
    """Exact partial derivatives and normalised sensitivities of a metric, at a point or over a sweep.

    Parameters
    ----------
    model : System, LinearModel or str
        The model (a system file or a problem of the library by name).
    metric : str
        A metric of :func:`eomgen.sweep` (``"zeta"``, ``"omega_n"``,
        ``"dc_gain"``, ``"magnitude@10"``, a user expression, ...).
    at : mapping of str to float or array, optional
        Parameter values (SI) where to differentiate; arrays broadcast
        together to a sweep. Parameters not given keep their nominal values.
    params : sequence of str, optional
        The parameters to differentiate by (default: every parameter of the model).
    values : mapping of str to float, optional
        Nominal values replacing the system's.
    input, output : str, optional
        The input and output of transfer-function metrics.

    Returns
    -------
    Sensitivity
        The metric, ∂metric/∂p and ∂ln metric/∂ln p at every point.

    Raises
    ------
    StudyError
        For an unknown parameter or metric, or a metric that has neither a
        closed form nor an eigenvalue derivative (the settling time and
        overshoot from a simulation-free modal form jump where a ripple
        crosses the band: they are not differentiable).
    NumericalError
        At a repeated pole, where the eigenvalue derivative is infinite.

    Examples
    --------
    ζ = c / (2√(km)): ∂ζ/∂c = 1/(2√(km)) = 1e-4 m/(N·s) at the 4.9 values
    (m = 500 kg, k = 5e4 N/m), and over a sweep of c the normalised
    sensitivity to c stays 1.

    >>> import numpy as np
    >>> import eomgen as eg
    >>> s = eg.sensitivity(eg.problem("4.9"), "zeta_1", at={"c": np.array([1e3, 2e3])})
    >>> s.partial["c"].tolist(), s.normalised["c"].tolist()
    ([0.0001, 0.0001], [1.0, 1.0])
    """
    from eomgen.study.kernels import metric_kernel

    m = _prepared(model, input, output)
    wrt = list(params) if params is not None else list(m.symbols)
    for p in [*wrt, *(at or {})]:
        if p not in m.symbols:
            known = ", ".join(m.symbols) or "none"
            msg = f"sensitivity: the model has no parameter '{p}' (parameters: {known})"
            raise StudyError(msg)
    points = _points(m, at, values)
    shape = np.broadcast_shapes(*(a.shape for a in points.values()))
    kernel = metric_kernel(m, metric, tuple(m.symbols), values=values)
    expr = _closed_form(kernel)
    if expr is not None:
        import sympy as sp

        from eomgen.notation import entries

        method = "closed form"
        flat = list(entries(expr)) if isinstance(expr, sp.MatrixBase) else [expr]
        order = [kernel.symbols[n] for n in kernel.symbols]
        args = [points[n] for n in kernel.symbols]
        exprs = flat + [sp.diff(e, kernel.symbols[p]) for p in wrt for e in flat]
        got = broadcast(numeric_lambdify(order, exprs), args, shape, dtype=complex)
        k = len(flat)
        tail = tuple(kernel.shape)

        def block(i: int) -> NDArray[Any]:
            part = np.stack(got[i * k : (i + 1) * k], axis=-1) if k else np.zeros((*shape, 0))
            return _real(part.reshape(shape + tail))

        value = block(0)
        partial = {p: block(i + 1) for i, p in enumerate(wrt)}
    elif metric in EIGEN_METRICS or MODE.match(metric):
        method = "eigenvalue derivative"
        value, derivs = eigen_route(m, metric, points, wrt)
        partial = dict(zip(wrt, derivs, strict=True))
    elif GAIN.match(metric):
        value, derivs, method = gain_route(m, metric, points, wrt)
        partial = dict(zip(wrt, derivs, strict=True))
    else:
        msg = (
            f"sensitivity: the metric '{metric}' has no closed form here and no exact derivative "
            f"(without a closed form: {', '.join(EIGEN_METRICS)}, omega_n_K, zeta_K, dc_gain, "
            "magnitude@W, peak_gain; the settling times and the overshoot jump where a lobe of "
            "the step response crosses the band)"
        )
        raise StudyError(msg)
    normalised = {}
    for p, d in partial.items():
        scale = points[p].reshape(shape + (1,) * (np.ndim(d) - len(shape)))
        with np.errstate(all="ignore"):
            normalised[p] = np.where(value != 0, d * scale / np.where(value != 0, value, 1), np.nan)
    return Sensitivity(
        metric=metric,
        at=dict(points),
        value=np.asarray(value),
        partial=partial,
        normalised=normalised,
        method=method,
        expr=expr,
    )


def _real(x: NDArray[Any]) -> NDArray[Any]:
    """Real values as float, complex ones (a pole) kept."""
    a = np.asarray(x)
    if np.iscomplexobj(a) and np.all(a.imag == 0):
        return np.array(a.real)
    return np.array(a)
