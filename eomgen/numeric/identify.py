r"""Identification: recorded data -> parameters (and, re-exported, behaviour -> element values).

:func:`fit_response` and :func:`fit_frequency_response` fit chosen parameters
of the symbolic model to recorded samples with
:func:`scipy.optimize.least_squares` on the parameters' logarithms (which keeps
them positive). Standard errors come from the Jacobian at the solution; a
rank-deficient Jacobian raises :class:`~eomgen.errors.IdentificationError`
naming the parameters that the data cannot tell apart. Without starting
values, they are read from the record (:mod:`eomgen.numeric.record`).

:func:`element_values` and :func:`behaviour_of` (the symbolic route from
observed behaviour to element values and back) live in
:mod:`eomgen.numeric.elements`, below the fits, and are importable from here too.

Examples
--------
Problem 4.10: a disk of inertia :math:`J = 10^{-3}` kg m² spins down with
:math:`\tau = 0.5` s.

>>> import eomgen as eg
>>> from eomgen.numeric.observe import observe
>>> disk = eg.System("disk", (eg.Inertia("J", at="theta"),
...     eg.RotationalDamper("b", between=("theta", eg.GROUND))))
>>> ev = element_values(disk, observe(time_constant="0.5 s"), known={"J": "1e-3 kg*m^2"})
>>> ev.formulas, round(ev.value("b"), 6), ev.unit("b")
(((b, J/tau),), 0.002, 'N*m*s/rad')
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from eomgen.derivation import Step
from eomgen.errors import ModelError
from eomgen.linear import LinearModel, StateSpace
from eomgen.model import System
from eomgen.numeric import _behaviour as sym
from eomgen.numeric import _fitting as core
from eomgen.numeric.bound import BoundStateSpace
from eomgen.numeric.elements import ElementValues, behaviour_of, element_values
from eomgen.numeric.frequency import frequency_response
from eomgen.numeric.record import record_behaviour, starting_values
from eomgen.numeric.response import forced_response, initial_response
from eomgen.numeric.results import EqualByValue, FrequencyResponse, TimeResponse

__all__ = [
    "ElementValues",
    "Fit",
    "behaviour_of",
    "element_values",
    "fit_frequency_response",
    "fit_response",
]


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Fit(EqualByValue):
    r"""Parameters fitted to recorded data, with standard errors and the fitted model.

    ``values`` and ``stderr`` pair each fitted parameter with its estimate and
    standard error (SI); ``fixed`` lists the values held fixed; ``residuals``
    are model minus data, shaped like the data; ``cost`` is half the sum of
    squares minimized; ``model`` is the fitted
    :class:`~eomgen.numeric.bound.BoundStateSpace` from the input to the
    recorded outputs and ``response`` its response, sampled like the data;
    ``covariance`` is that of the estimates; ``initial`` holds the starting
    values of the fitted parameters (given, or read from the record).

    Examples
    --------
    4.10's disk (J = 1e-3 kg m²) spinning down from 100 rad/s with
    :math:`\tau = J/b = 0.5` s:

    >>> import eomgen as eg
    >>> disk = eg.System("disk", (eg.Inertia("J", at="theta"),
    ...     eg.RotationalDamper("b", between=("theta", eg.GROUND))),
    ...     coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),))
    >>> t = np.linspace(0, 2, 201)
    >>> f = fit_response(disk, t, 100 * np.exp(-t / 0.5), fit="b", output="omega",
    ...                  x0={"theta'": 100.0}, values={"J": 1e-3}, initial={"b": 0.01})
    >>> round(f.value("b"), 9), f.response.units, f.model.states
    (0.002, ('rad/s',), ('theta', "theta'"))
    """

    values: tuple[tuple[str, float], ...]
    stderr: tuple[tuple[str, float], ...]
    residuals: np.ndarray = field(repr=False)
    model: BoundStateSpace = field(repr=False, compare=False)
    cost: float
    success: bool
    message: str
    response: TimeResponse | FrequencyResponse | None = field(default=None, repr=False)
    fixed: tuple[tuple[str, float], ...] = ()
    covariance: np.ndarray | None = field(default=None, repr=False)
    steps: tuple[Step, ...] = ()
    initial: tuple[tuple[str, float], ...] = ()

    def value(self, name: str) -> float:
        """Return the estimate of ``name``."""
        return dict(self.values)[name]

    def error(self, name: str) -> float:
        """Return the standard error of ``name``."""
        return dict(self.stderr)[name]

    def all_values(self) -> dict[str, float]:
        """Return the fitted and the fixed values together, by name."""
        return dict(self.fixed) | dict(self.values)


def fit_response(
    model: System | LinearModel | StateSpace,
    t: Sequence[float] | np.ndarray,
    y: Sequence[float] | np.ndarray,
    *,
    fit: Sequence[str] | str,
    input: str | None = None,
    output: str | Sequence[str] | None = None,
    u: float | Sequence[float] | np.ndarray | None = None,
    x0: Mapping[str, float] | Sequence[float] | None = None,
    values: Mapping[str, float | str] | None = None,
    initial: Mapping[str, float | str] | None = None,
) -> Fit:
    r"""Fit parameters of the model to a recorded time series: a step, a free decay or any input.

    Parameters
    ----------
    model : System, LinearModel or StateSpace
        The symbolic model.
    t : array_like
        Sample times, increasing (s).
    y : array_like
        The recorded outputs, shape ``(N,)`` or ``(len(output), N)``, SI.
    fit : sequence of str or str
        The parameters to estimate (``["m", "c", "k"]`` or ``"m,c,k"``).
    input : str, optional
        The input the samples ``u`` drive; None for a free response.
    output : str or sequence of str, optional
        The outputs recorded in ``y`` (default: the system's outputs).
    u : float or array_like, optional
        The input: a constant (a step from rest at ``t[0]``) or samples at ``t``.
    x0 : Mapping or sequence, optional
        The initial state, by state label (``{"x": 0.1, "x'": 0}``) or in order.
    values : Mapping, optional
        Values of the other parameters (default: those declared in the system).
    initial : Mapping, optional
        Initial guesses for the fitted parameters. A fitted parameter given
        none starts from the record itself (:mod:`eomgen.numeric.record`: the
        steady state, period and decay, or the time constant, turned into
        element values), not from a declared value.

    Returns
    -------
    Fit

    Raises
    ------
    IdentificationError
        When the Jacobian is rank deficient: the data cannot tell the named
        parameters apart.

    Examples
    --------
    >>> import eomgen as eg
    >>> sdof = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
    ...     eg.Damper("c", between=("x", eg.GROUND)), eg.Force("F", at="x")))
    >>> t = np.linspace(0, 5, 501)
    >>> wd = np.sqrt(3.75)  # m=1, c=1, k=4: zeta=1/4, omega_n=2
    >>> x = (1 - np.exp(-t / 2) * (np.cos(wd * t) + np.sin(wd * t) / (2 * wd))) / 4
    >>> f = fit_response(sdof, t, x, fit="m,c,k", input="F", output="x", u=1.0,
    ...                  initial={"m": 2, "c": 2, "k": 2})
    >>> [round(v, 6) for _, v in f.values]
    [1.0, 1.0, 4.0]
    """
    ss, outs, units, matrices, p0, pf, names, fixed, reference = core.prepare(
        model, input, output, fit, values, initial, from_data=True
    )
    t = np.asarray(t, dtype=float)
    y = np.atleast_2d(np.asarray(y, dtype=float))
    if t.ndim != 1 or y.shape != (len(outs), len(t)) or not np.all(np.diff(t) > 0):
        msg = f"need increasing times and outputs of shape ({len(outs)}, {len(t)}), got {y.shape}"
        raise ModelError(msg)
    if (u is None) != (input is None):
        msg = "give both input= and its samples u=, or neither (a free response)"
        raise ModelError(msg)
    uu = (
        np.zeros((len(t), 1))
        if u is None
        else np.broadcast_to(np.asarray(u, dtype=float), t.shape)[:, None]
    )
    x_init = core.initial_state(ss, x0)
    start: tuple[Step, ...] = ()
    if np.isnan(p0).any():
        p0, start = _start_from_record(
            model, matrices, t, y[0], u, names, p0, fixed, reference, input, outs[0]
        )

    def predict(p: np.ndarray) -> np.ndarray:
        A, B, C, D = matrices(np.concatenate([p, pf]))
        return core.simulate(A, B, C, D, t, uu, x_init)

    p, J, res = core.least_squares_log(lambda th: (predict(np.exp(th)) - y).ravel(), p0)
    kw = core.finish(
        ss,
        units,
        names,
        fixed,
        p,
        J,
        (predict(p) - y).ravel(),
        res,
        f"{len(t)} samples of {', '.join(outs)}",
    )
    if u is None:
        resp = initial_response(kw["model"], np.zeros(ss.n_states) if x_init is None else x_init, t)
    else:
        resp = forced_response(kw["model"], uu[:, 0], t, x0=x_init)
    step = u is not None and np.ndim(u) == 0
    resp = replace(
        resp,
        kind="step" if step else resp.kind,
        amplitude=float(u) if step else 1.0,  # type: ignore[arg-type]
        title="fitted response",
    )
    kw["steps"] = (*start, *kw["steps"])
    initial_values = tuple(zip(names, map(float, p0), strict=True))
    return Fit(residuals=resp.y - y, response=resp, initial=initial_values, **kw)


def _start_from_record(
    model: System | LinearModel | StateSpace,
    matrices: Callable[[np.ndarray], core.Matrices],
    t: np.ndarray,
    y: np.ndarray,
    u: float | Sequence[float] | np.ndarray | None,
    names: list[str],
    p0: np.ndarray,
    fixed: dict[str, float],
    reference: dict[str, float],
    input: str | None,
    output: str,
) -> tuple[np.ndarray, tuple[Step, ...]]:
    """Starting values of the fitted parameters given no guess, read from the record."""
    behaviour = record_behaviour(t, y, u)
    free = [n for n, v in zip(names, p0, strict=True) if np.isnan(v)]
    held = fixed | {n: float(v) for n, v in zip(names, p0, strict=True) if not np.isnan(v)}
    order = [*names, *fixed]

    def reordered(q: np.ndarray) -> core.Matrices:  # of [*free, *held] -> of [*names, *fixed]
        by = dict(zip([*free, *held], q, strict=True))
        return matrices(np.array([by[n] for n in order]))

    if isinstance(model, System):  # no declared value: the scale of known values of its kind
        kind = sym.roles(model)
        for n in free:
            alike = [v for m, v in held.items() if v > 0 and kind.get(m, "") == kind.get(n, "?")]
            if n not in reference and alike:
                reference = reference | {n: float(np.exp(np.mean(np.log(alike))))}
    values, how = starting_values(
        None if isinstance(model, StateSpace) else model,
        reordered,
        behaviour,
        free,
        held,
        reference,
        (input, output) if input else None,
    )
    p = np.array([values.get(n, v) for n, v in zip(names, p0, strict=True)])
    text = ", ".join(f"{n} = {values[n]:.4g}" for n in free)
    way = (
        "the behaviour matched to the characteristic polynomial (and the dc gain)"
        if how == "element values"
        else "the model's slowest pole (and dc gain) matched to the readings"
    )
    step = Step(
        "Starting values",
        f"No initial guess was given for {', '.join(free)}: from {way}, {text}.",
        kind="identification",
    )
    return p, (*behaviour.steps, step)


def fit_frequency_response(
    model: System | LinearModel | StateSpace,
    omega: Sequence[float] | np.ndarray,
    H: Sequence[complex] | np.ndarray,
    *,
    fit: Sequence[str] | str,
    input: str,
    output: str | Sequence[str],
    values: Mapping[str, float | str] | None = None,
    initial: Mapping[str, float | str] | None = None,
    magnitude_only: bool = False,
) -> Fit:
    r"""Fit parameters of the model to a measured frequency response :math:`H(j\omega)`.

    The residuals are relative, :math:`(H_{model} - H)/|H|` (real and
    imaginary parts), or :math:`\ln|H_{model}| - \ln|H|` with
    ``magnitude_only`` (when no phase was measured).

    Parameters
    ----------
    model : System, LinearModel or StateSpace
        The symbolic model.
    omega : array_like
        Frequencies (rad/s).
    H : array_like
        The measured response, complex (or magnitudes with ``magnitude_only``),
        shape ``(N,)`` or ``(len(output), N)``.
    fit, input, output, values, initial
        As for :func:`fit_response`.
    magnitude_only : bool, optional
        Fit magnitudes only.

    Returns
    -------
    Fit

    Examples
    --------
    >>> import eomgen as eg
    >>> sdof = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
    ...     eg.Damper("c", between=("x", eg.GROUND)), eg.Force("F", at="x")))
    >>> w = np.logspace(-1, 1, 50)
    >>> H = 1 / (2 * (1j * w) ** 2 + 0.5j * w + 8)
    >>> f = fit_frequency_response(sdof, w, H, fit="m,c,k", input="F", output="x",
    ...                            initial={"m": 1, "c": 1, "k": 1})
    >>> [round(v, 6) for _, v in f.values]
    [2.0, 0.5, 8.0]
    """
    ss, outs, units, matrices, p0, pf, names, fixed, _ = core.prepare(
        model, input, output, fit, values, initial
    )
    w = np.asarray(omega, dtype=float)
    Hd = np.atleast_2d(np.asarray(H))
    if Hd.shape != (len(outs), len(w)) or not np.all(np.isfinite(Hd)) or np.any(Hd == 0):
        msg = f"need finite, nonzero responses of shape ({len(outs)}, {len(w)}), got {Hd.shape}"
        raise ModelError(msg)

    def predict(p: np.ndarray) -> np.ndarray:
        A, B, C, D = matrices(np.concatenate([p, pf]))
        return core.frequency(A, B, C, D, w)

    def resid(theta: np.ndarray) -> np.ndarray:
        Hm = predict(np.exp(theta))
        if magnitude_only:
            return (np.log(np.abs(Hm)) - np.log(np.abs(Hd))).ravel()
        e = ((Hm - Hd) / np.abs(Hd)).ravel()
        return np.concatenate([e.real, e.imag])

    p, J, res = core.least_squares_log(resid, p0)
    kw = core.finish(
        ss,
        units,
        names,
        fixed,
        p,
        J,
        resid(np.log(p)),
        res,
        f"a frequency response at {len(w)} frequencies",
    )
    resp = replace(frequency_response(kw["model"], w), title="fitted frequency response")
    return Fit(residuals=resp.H - Hd, response=resp, **kw)
