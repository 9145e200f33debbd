r"""Metric kernels: one metric of a symbolic model, vectorised over arrays of parameter values.

``metric_kernel(model, metric, names, *, input=None, output=None, values=None) -> Kernel``

A :class:`Kernel` is a callable over NumPy arrays of the parameters ``names``
(broadcast together; the other parameters take ``values`` or their declared
values) returning an array of shape ``broadcast + kernel.shape``. Where the
metric has a closed form in the parameters, ``kernel.expr`` is that sympy
expression (in *every* parameter's symbol, ``kernel.symbols``) and the kernel
evaluates it, compiled by ``lambdify`` with common-subexpression elimination;
otherwise ``kernel.expr`` is ``None`` and the kernel runs batched numerics
(:mod:`eomgen.study.batched`): stacked state or companion matrices for all the
sets at once, NumPy's stacked ``eigvals``/``eig``.

Metrics (:data:`METRICS`):

=========================  =====================================================  ==========
name                       value                                                  shape
=========================  =====================================================  ==========
``omega_n``, ``zeta``      natural frequency [rad/s], damping ratio of each mode  ``(mode,)``
``omega_n_1``, ``zeta_2``  the same, one mode (1 = lowest ωn)                     scalar
``poles``                  the system's poles [1/s], by magnitude                 ``(pole,)``
``dc_gain``                :math:`H(0)` of the input–output pair                  scalar
``magnitude@W``            :math:`|H(jW)|`, W in rad/s (``magnitude@62.8``)       scalar
``peak_gain``              :math:`\max_{\omega\ge 0}|H(j\omega)|`                 scalar
``resonance``              the ω of the peak [rad/s] (0: no resonance)            scalar
``settling_time_2pct``     2 % settling time of the unit step [s]                 scalar
``settling_time_5pct``     5 % settling time [s]                                  scalar
``overshoot``              overshoot of the unit step [%]                         scalar
``NAME[OUTPUT]``           an input–output metric for another output:             scalar
                           ``peak_gain[x2 - x1]``, ``dc_gain[force(k1)]``
an expression              in the parameters and scalar metrics, parsed by        scalar
                           :mod:`eomgen.expr`: ``"k/m"``, ``"zeta_1*omega_n_1"``
=========================  =====================================================  ==========

Closed forms: ``dc_gain`` and ``magnitude@W`` for transfer functions of order
≤ 4 (two masses), ``omega_n`` and ``zeta`` when the characteristic polynomial
is quadratic (one mode), and expressions built only from these and parameters.
Quartic roots are never solved symbolically: the batched eigenvalues are better
conditioned.

Examples
--------
>>> import numpy as np
>>> import eomgen as eg
>>> kz = metric_kernel(eg.problem("4.9"), "zeta", ["c"])
>>> kz.expr
Matrix([[c/(2*sqrt(k)*sqrt(m))]])
>>> kz(np.array([2e3, 4e3])).round(4).tolist()
[[0.2], [0.4]]
>>> metric_kernel(eg.problem("4.18"), "omega_n", ["k2"])([1e4]).round(3).tolist()
[[1.961, 101.981]]
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sp

from eomgen.errors import ExpressionError, ModelError
from eomgen.expr import parse_expression
from eomgen.study import batched
from eomgen.study.batch import Batch, Context
from eomgen.study.compiled import Compiled
from eomgen.study.model import Pair, StudyModel, prepare

__all__ = ["METRICS", "Batch", "Context", "Kernel", "metric_kernel"]  # Batch, Context: re-exported

#: The named metrics and what they are (see the module docstring for shapes).
METRICS: Mapping[str, str] = {
    "omega_n": "natural frequency of each mode [rad/s]",
    "zeta": "damping ratio of each mode",
    "poles": "poles of the system [1/s]",
    "dc_gain": "static gain H(0) of the input-output pair",
    "magnitude@W": "|H(jW)| at W rad/s",
    "peak_gain": "largest |H(jω)| over ω >= 0",
    "resonance": "frequency of the peak gain [rad/s]",
    "settling_time_2pct": "2 % settling time of the unit step response [s]",
    "settling_time_5pct": "5 % settling time of the unit step response [s]",
    "overshoot": "overshoot of the unit step response [%]",
}
_PAIR = (
    "dc_gain",
    "peak_gain",
    "resonance",
    "settling_time_2pct",
    "settling_time_5pct",
    "overshoot",
)
_MODE = re.compile(r"^(omega_n|zeta)_([0-9]+)$")
_MAGNITUDE = re.compile(r"^magnitude@(.+)$")
_WITH_OUTPUT = re.compile(r"^([A-Za-z_0-9@.+eE-]+)\[(.+)\]$")


# what each kernel computes (picklable: sent to Dask workers) ------------------------------
@dataclass(frozen=True)
class _Closed:
    compiled: Compiled
    width: int  # 0: scalar

    def __call__(self, batch: Batch) -> np.ndarray:
        vals = self.compiled.values(batch.size, *batch.args)
        return np.stack(vals, axis=1) if self.width else np.array(vals[0])


@dataclass(frozen=True)
class _Poles:
    def __call__(self, batch: Batch) -> np.ndarray:
        return batch.poles()


@dataclass(frozen=True)
class _Modes:
    which: int  # 0 omega_n, 1 zeta
    mode: int | None

    def __call__(self, batch: Batch) -> np.ndarray:
        v = batch.modes()[self.which]
        return v if self.mode is None else v[:, self.mode]


@dataclass(frozen=True)
class _PairMetric:
    metric: str
    pair: Pair
    omega: float = 0.0

    def __call__(self, batch: Batch) -> np.ndarray:
        m, p = self.metric, self.pair
        if m == "peak_gain":
            return batch.peak(p)[0]
        if m == "resonance":
            return batch.peak(p)[1]
        if m == "magnitude":
            poles, res, d = batch.modal(p)
            w = np.full((batch.size, 1), self.omega)
            return np.sqrt(batched.modal_magnitude(poles, res, d)(w)[:, 0])
        if m == "dc_gain":
            poles, res, d = batch.modal(p)
            with np.errstate(divide="ignore", invalid="ignore"):
                terms = np.where(res == 0, 0.0, res / np.where(poles == 0, np.nan, poles))
                out = d - terms.sum(axis=1).real
            free = ((poles == 0) & (res != 0)).any(axis=1)
            return np.where(free, np.inf, out)
        return batch.step(p)[m]


@dataclass(frozen=True)
class _Expression:
    compiled: Compiled
    parts: tuple[tuple[sp.Symbol, Any], ...]  # placeholder -> compute of a scalar metric

    def __call__(self, batch: Batch) -> np.ndarray:
        extra = [f(batch) for _, f in self.parts]
        return np.array(self.compiled.values(batch.size, *batch.args, *extra)[0])


@dataclass(frozen=True, eq=False)
class Kernel:
    """One metric over arrays of parameter values (see :func:`metric_kernel`).

    Attributes
    ----------
    metric : str
        The metric as asked (``"zeta"``, ``"peak_gain[x2]"``, ``"k/m"``).
    names : tuple of str
        The parameters the kernel takes, in order.
    shape, dim : tuple of int, str or None
        The shape of the metric for one parameter set and the name of its
        axis: ``(n_modes,)`` and ``"mode"``, ``(n_poles,)`` and ``"pole"``, or
        ``()`` and ``None``.
    unit : str
        SI unit (``"rad/s"``, ``"1"`` dimensionless, ``"m/N"``; ``""`` unknown).
    expr : sympy.Expr, sympy.ImmutableMatrix or None
        The closed form in every parameter's symbol (a column for a per-mode
        metric), or ``None`` when the kernel runs numerics.
    symbols : Mapping[str, sympy.Symbol]
        Every parameter of the model by name.
    fixed : Mapping[str, float]
        The values used for the parameters not in ``names``.
    """

    metric: str
    names: tuple[str, ...]
    shape: tuple[int, ...]
    dim: str | None
    unit: str
    expr: sp.Expr | sp.ImmutableMatrix | None
    symbols: Mapping[str, sp.Symbol]
    fixed: Mapping[str, float]
    context: Context = field(repr=False)
    compute: Any = field(repr=False)

    @property
    def dtype(self) -> np.dtype[Any]:
        """``complex128`` for poles, else ``float64``."""
        return np.dtype(complex if self.dim == "pole" else float)

    def __call__(self, *arrays: Any, **named: Any) -> np.ndarray:
        """Evaluate over arrays of the parameters ``names`` (positional in order, or by name)."""
        if len(arrays) > len(self.names):
            msg = f"{self.metric}: {len(arrays)} arrays for {len(self.names)} parameters"
            raise ModelError(msg)
        given = dict(zip(self.names, arrays, strict=False)) | named
        unknown = [k for k in given if k not in self.names]
        missing = [k for k in self.names if k not in given]
        if unknown or missing:
            msg = f"{self.metric}: the kernel takes {', '.join(self.names) or 'no parameters'}"
            raise ModelError(msg)
        parts = np.broadcast_arrays(*(np.asarray(given[k], dtype=float) for k in self.names))
        shape = parts[0].shape if parts else ()
        flat = {k: p.reshape(-1) for k, p in zip(self.names, parts, strict=True)}
        batch = Batch(self.context, flat, self.fixed)
        out = self.evaluate(batch)
        return out.reshape(shape + self.shape)

    def evaluate(self, batch: Batch) -> np.ndarray:
        """Evaluate on a :class:`Batch`: ``(batch.size, *shape)``."""
        out = np.asarray(self.compute(batch), dtype=self.dtype)
        return np.broadcast_to(out, (batch.size, *self.shape)) if out.ndim == 0 else out


def metric_kernel(
    model: Any,
    metric: str,
    names: Sequence[str] = (),
    *,
    input: str | None = None,
    output: str | None = None,
    values: Mapping[str, Any] | None = None,
) -> Kernel:
    """Return the kernel of ``metric`` over the parameters ``names``.

    Parameters
    ----------
    model : System, LinearModel, TransferFunction or StudyModel
        The symbolic model (see :func:`eomgen.study.model.prepare`).
    metric : str
        A name of :data:`METRICS`, ``omega_n_K``/``zeta_K``, ``NAME[OUTPUT]``,
        ``magnitude@W``, or an expression in the parameters and scalar metrics.
    names : sequence of str
        The parameters the kernel takes as arrays.
    input, output : str, optional
        The input–output pair of ``dc_gain``, ``peak_gain``, ... (defaults as
        ``eomgen analyze`` chooses them).
    values : Mapping, optional
        Values of other parameters (numbers in SI, or strings with units);
        the rest take the declared values.

    Returns
    -------
    Kernel

    Raises
    ------
    ModelError
        An unknown metric or parameter (named), or a metric the model cannot
        give (an input–output metric of a system without inputs).
    UnboundParameterError
        A parameter neither in ``names`` nor with a value.

    Examples
    --------
    >>> import eomgen as eg
    >>> k = metric_kernel(eg.problem("4.9"), "dc_gain", ["k"])
    >>> k.expr, k.unit, float(k([5e4])[0])
    (1/k, 'm/N', 2e-05)
    >>> metric_kernel(eg.problem("4.9"), "damping")
    Traceback (most recent call last):
      ...
    eomgen.errors.ModelError: unknown metric 'damping' (metrics: omega_n, zeta, poles, dc_gain, magnitude@W, peak_gain, resonance, settling_time_2pct, settling_time_5pct, overshoot; or an expression in the parameters c, k, m)
    """
    m = prepare(model, input=input, output=output)
    names = tuple(names)
    if len(set(names)) != len(names):
        msg = f"{m.title}: a parameter is given twice in {list(names)}"
        raise ModelError(msg)
    fixed = m.fixed(names, values)
    shape, dim, unit, expr, compute = _build(m, metric.strip())
    return Kernel(metric, names, shape, dim, unit, expr, m.symbols, fixed, Context.of(m), compute)


_Built = tuple[tuple[int, ...], str | None, str, Any, Any]


def _build(m: StudyModel, metric: str) -> _Built:
    if metric in ("omega_n", "zeta"):
        which = 0 if metric == "omega_n" else 1
        closed = _quadratic(m)
        n_modes = (m.system_matrix()[1] + 1) // 2
        if closed is not None:
            e = sp.ImmutableMatrix([closed[which]])
            return (1,), "mode", _MODE_UNITS[which], e, _Closed(Compiled([e[0]], m.args), 1)
        return (n_modes,), "mode", _MODE_UNITS[which], None, _Modes(which, None)
    if (hit := _MODE.match(metric)) is not None:
        which = 0 if hit[1] == "omega_n" else 1
        k = int(hit[2])
        n_modes = (m.system_matrix()[1] + 1) // 2
        if not 1 <= k <= n_modes:
            msg = f"metric {metric!r}: {m.title} has {n_modes} mode(s) (1..{n_modes})"
            raise ModelError(msg)
        closed = _quadratic(m)
        if closed is not None:
            one = closed[which]
            return (), None, _MODE_UNITS[which], one, _Closed(Compiled([one], m.args), 0)
        return (), None, _MODE_UNITS[which], None, _Modes(which, k - 1)
    if metric == "poles":
        return (m.system_matrix()[1],), "pole", "1/s", None, _Poles()
    name, out = metric, None
    if (hit := _WITH_OUTPUT.match(metric)) is not None:
        name, out = hit[1], hit[2].strip()
        if name not in _PAIR and not _MAGNITUDE.match(name):
            msg = f"metric {metric!r}: {name!r} is not an input-output metric ({', '.join(_PAIR)}, magnitude@W)"
            raise ModelError(msg)
    if name in _PAIR:
        return _pair_metric(m, name, m.pair(out))
    if (hit := _MAGNITUDE.match(name)) is not None:
        try:
            omega = float(hit[1])
        except ValueError:
            omega = -1.0
        if not np.isfinite(omega) or omega < 0:
            msg = f"metric {metric!r}: the frequency must be a number >= 0 in rad/s"
            raise ModelError(msg)
        return _magnitude(m, m.pair(out), omega)
    return _expression(m, metric)


_MODE_UNITS = ("rad/s", "1")
_UNITS = {
    "resonance": "rad/s",
    "settling_time_2pct": "s",
    "settling_time_5pct": "s",
    "overshoot": "%",
}


def _quadratic(m: StudyModel) -> tuple[sp.Expr, sp.Expr] | None:
    """ωn and ζ in closed form when the characteristic polynomial is quadratic."""
    c = m.characteristic()
    if len(c) != 3:
        return None
    a2, a1, a0 = c
    wn = sp.sqrt(a0 / a2)
    return wn, sp.powsimp(a1 / (2 * sp.sqrt(a0) * sp.sqrt(a2)), force=False)


def _pair_metric(m: StudyModel, name: str, pair: Pair) -> _Built:
    unit = _UNITS.get(name, pair.unit)
    if name in ("peak_gain", "resonance") and pair.route == "tf":
        m.system_matrix()  # its modes place the peak search
    tf = m.transfer(pair)
    if name == "dc_gain" and tf is not None:
        e = tf.dc_gain()
        if e.has(sp.zoo):
            return (), None, unit, None, _PairMetric(name, pair)
        return (), None, unit, e, _Closed(Compiled([e], m.args), 0)
    return (), None, unit, None, _PairMetric(name, pair)


def _magnitude(m: StudyModel, pair: Pair, omega: float) -> _Built:
    if pair.route != "tf":
        return (), None, pair.unit, None, _PairMetric("magnitude", pair, omega)
    w = sp.Float(omega) if omega != int(omega) else sp.Integer(int(omega))
    parts = []
    for coeffs in (pair.num.exprs, pair.den.exprs):  # type: ignore[union-attr]
        k = len(coeffs) - 1
        re_ = sp.Add(
            *(
                c * w**n * (-1) ** (n // 2)
                for c, n in zip(coeffs, range(k, -1, -1), strict=True)
                if n % 2 == 0
            )
        )
        im_ = sp.Add(
            *(
                c * w**n * (-1) ** (n // 2)
                for c, n in zip(coeffs, range(k, -1, -1), strict=True)
                if n % 2 == 1
            )
        )
        parts.append(re_**2 + im_**2)
    e = sp.sqrt(parts[0] / parts[1])
    return (), None, pair.unit, e, _Closed(Compiled([e], m.args), 0)


def _expression(m: StudyModel, text: str) -> _Built:
    if re.fullmatch(r"[A-Za-z_][A-Za-z_0-9]*", text) and text not in m.symbols:
        msg = (
            f"unknown metric {text!r} (metrics: {', '.join(METRICS)}; or an expression in "
            f"the parameters {', '.join(m.symbols)})"
        )
        raise ModelError(msg)
    placeholders: dict[str, sp.Symbol] = {}

    def resolve(name: str) -> sp.Expr:
        if name in m.symbols:
            return m.symbols[name]
        if name in _PAIR or _MODE.match(name) or name in ("omega_n", "zeta"):
            if name not in placeholders:
                placeholders[name] = sp.Dummy(name)
            return placeholders[name]
        msg = f"unknown name {name!r}"
        raise ExpressionError(msg)

    expr = parse_expression(text, resolve, context=f"metric {text!r}")
    parts: list[tuple[sp.Symbol, Any]] = []
    closed: dict[sp.Symbol, sp.Expr] = {}
    for name, sym in placeholders.items():
        shape, _, _, sub_expr, compute = _build(m, name)
        if shape not in ((), (1,)):
            msg = (
                f"metric {text!r}: {name} has {shape[0]} modes; write {name}_1 … {name}_{shape[0]}"
            )
            raise ModelError(msg)
        if sub_expr is not None:
            closed[sym] = sub_expr[0] if shape == (1,) else sub_expr
        parts.append((sym, _Scalar(compute)))
    if len(closed) == len(parts):
        e = expr.xreplace(closed)
        return (), None, "", e, _Closed(Compiled([e], m.args), 0)
    args = m.args + tuple(sym for sym, _ in parts)
    return (), None, "", None, _Expression(Compiled([expr], args), tuple(parts))


@dataclass(frozen=True)
class _Scalar:
    compute: Any

    def __call__(self, batch: Batch) -> np.ndarray:
        v = np.asarray(self.compute(batch), dtype=float)
        return v.reshape(batch.size, -1)[:, 0] if v.ndim else np.broadcast_to(v, (batch.size,))
