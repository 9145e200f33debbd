r"""Linear time responses of bound models: step, impulse, initial condition and forced.

Every response is computed by exact discretization, not by an ODE solver
(:mod:`eomgen.numeric.hold`): a constant input exactly, on a uniform grid by
powers of one matrix exponential. Piecewise-constant inputs (:class:`Piecewise`)
switch exactly at their times; sampled and callable inputs are linear between
samples (first-order hold), as in :func:`scipy.signal.lsim`.

Examples
--------
>>> from eomgen.numeric.bound import BoundTransferFunction
>>> car = BoundTransferFunction.from_coefficients([1], [500, 2000, 5e4], input="F", output="z")
>>> r = step_response(car, t_final=5.0, n=501)
>>> round(float(r.y[0, -1]) * 5e4, 4)  # settles at F/k
1.0
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeAlias

import numpy as np
import numpy.typing as npt

from eomgen.errors import ModelError
from eomgen.numeric.bind import bind
from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction, Model
from eomgen.numeric.hold import augmented, constant_input, expm, first_order_hold_states
from eomgen.numeric.lti import default_window, excited
from eomgen.numeric.results import ResponseKind, TimeResponse

__all__ = [
    "InitialState",
    "Input",
    "Piecewise",
    "Times",
    "as_state_space",
    "forced_response",
    "impulse_response",
    "initial_response",
    "step_response",
]


@dataclass(frozen=True, slots=True)
class Piecewise:
    """A piecewise-constant input: ``steps`` are ``(t_start, value)`` pairs, in time order.

    The input is 0 before the first start and takes each value from its start
    (inclusive) until the next. A value is a number (for the chosen input) or
    one number per input. This type is how :func:`forced_response` tells a
    piecewise input from samples: a list of pairs is samples (two inputs), never
    guessed to be switching times.

    Examples
    --------
    >>> Piecewise([(0.0, 0.5), (3.0, 0.0)]).value(1.0)  # 4.10: torque on, off at t1 = 3 s
    0.5
    """

    steps: Sequence[tuple[float, npt.ArrayLike]]

    def __post_init__(self) -> None:
        try:
            steps = tuple((float(a), v) for a, v in self.steps)
        except (TypeError, ValueError):
            msg = f"piecewise input: give (t_start, value) pairs in time order, got {self.steps!r}"
            raise ModelError(msg) from None
        object.__setattr__(self, "steps", steps)
        starts = [a for a, _ in steps]
        if not starts or any(b < a for a, b in itertools.pairwise(starts)):
            msg = f"piecewise input: give (t_start, value) pairs in time order, got {self.steps!r}"
            raise ModelError(msg)

    def value(self, time: float) -> npt.ArrayLike:
        """Return the input's value at ``time`` (right-continuous)."""
        return next((v for start, v in reversed(self.steps) if time >= start), 0.0)


#: Sample times (s): an array or a list of floats; ``None`` for the default grid.
Times: TypeAlias = npt.ArrayLike | None
#: An initial state: one value per state, or a map from state labels (``"x"``, ``"x'"``,
#: ``"velocity(x)"``) or state symbols to values; ``None`` for rest.
InitialState: TypeAlias = npt.ArrayLike | Mapping[Any, float] | None
#: An input of :func:`forced_response`: samples at ``t``, a function of time (called with
#: the array of times, or with one time at a time), a :class:`Piecewise` input or a constant.
Input: TypeAlias = Piecewise | Callable[[Any], npt.ArrayLike] | npt.ArrayLike


def as_state_space(model: Model) -> BoundStateSpace:
    """Return the bound state space behind ``model`` (binding a symbolic model without parameters)."""
    if isinstance(model, BoundStateSpace):
        return model
    if isinstance(model, BoundTransferFunction | BoundLinearModel):
        return model.state_space()
    if isinstance(model, TimeResponse):
        msg = "expected a model, got a TimeResponse"
        raise TypeError(msg)
    return as_state_space(bind(model))


def _grid(t: Times, t_final: float | None, n: int, poles: Callable[[], np.ndarray]) -> np.ndarray:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or not 2 <= n <= 10**7:
        msg = f"n: give a number of samples from 2 to 10^7, got {n!r}"
        raise ModelError(msg)
    if t is None:
        if t_final is not None and (
            isinstance(t_final, bool | complex | str) or not 0 < float(t_final) < 1e9
        ):
            msg = f"t_final must be a finite time above 0 s (at most 1e9 s), got {t_final!r}"
            raise ModelError(msg)
        end = float(t_final) if t_final is not None else default_window(poles(), n)
        return np.linspace(0.0, end, int(n))
    times = np.asarray(t, dtype=float).ravel()
    if (
        times.size == 0
        or not np.isfinite(times).all()
        or times[0] < 0
        or (np.diff(times) < 0).any()
    ):
        msg = "t: give finite, non-decreasing times from t >= 0"
        raise ModelError(msg)
    return times


def _result(
    ss: BoundStateSpace,
    t: np.ndarray,
    X: np.ndarray,
    U: np.ndarray,
    kind: ResponseKind,
    k: int | None,
    amplitude: float = 1.0,
) -> TimeResponse:
    Y = ss.C @ X.T + ss.D @ U
    return TimeResponse(
        t=t,
        y=Y,
        labels=ss.outputs,
        units=ss.units,
        input=ss.inputs[k] if k is not None else "",
        kind=kind,
        title=ss.title,
        values=ss.values,
        x=X.T.copy(),
        state_labels=ss.states,
        model=ss,
        amplitude=amplitude,
    )


def _setup(
    model: Model, input: str | None, t: Times, t_final: float | None, n: int
) -> tuple[BoundStateSpace, int, np.ndarray]:
    ss = as_state_space(model)
    k = ss.input_index(input)
    return ss, k, _grid(t, t_final, n, lambda: excited(ss.A, ss.C, ss.B[:, k]))


def step_response(
    model: Model,
    t: Times = None,
    *,
    amplitude: float = 1.0,
    input: str | None = None,
    t_final: float | None = None,
    n: int = 1000,
) -> TimeResponse:
    """Return the response from rest to a step of one input (applied at t = 0).

    Parameters
    ----------
    model : BoundStateSpace, BoundTransferFunction or BoundLinearModel
        The bound model (see :func:`eomgen.bind`).
    t : array_like, optional
        Sample times (s), non-decreasing from 0; by default ``n`` points up to ``t_final``.
    amplitude : float, optional
        The step's height in the input's SI unit.
    input : str, optional
        Which input steps (needed when there are several).
    t_final : float, optional
        The window (s); by default 7 time constants of the slowest excited
        pole, shortened so that the fastest oscillation gets 20 samples a period.
    n : int, optional
        The number of samples of the default grid.

    Returns
    -------
    TimeResponse
        ``y[:, 0]`` is the value just after the step (``D u``).
    """
    ss, k, times = _setup(model, input, t, t_final, n)
    u = np.zeros(len(ss.inputs))
    u[k] = amplitude
    X = constant_input(ss.A, ss.B @ u, np.zeros(ss.n_states), 0.0, times)
    return _result(ss, times, X, np.repeat(u[:, None], times.size, axis=1), "step", k, amplitude)


def impulse_response(
    model: Model,
    t: Times = None,
    *,
    amplitude: float = 1.0,
    input: str | None = None,
    t_final: float | None = None,
    n: int = 1000,
) -> TimeResponse:
    r"""Return the response to an impulse of area ``amplitude`` in one input, at t = 0.

    The state jumps to :math:`x(0^+) = B\,a`; a direct term :math:`D\,a\,\delta(t)`
    of the output is not included. Parameters are those of :func:`step_response`.
    """
    ss, k, times = _setup(model, input, t, t_final, n)
    X = constant_input(ss.A, np.zeros(ss.n_states), ss.B[:, k] * amplitude, 0.0, times)
    return _result(ss, times, X, np.zeros((len(ss.inputs), times.size)), "impulse", k, amplitude)


def _initial_state(ss: BoundStateSpace, x0: InitialState) -> np.ndarray:
    if x0 is None:
        return np.zeros(ss.n_states)
    if not isinstance(x0, Mapping):
        x = np.asarray(x0, dtype=float).ravel()
        if x.size != ss.n_states:
            msg = f"x0: expected {ss.n_states} values (states {', '.join(ss.states)}), got {x.size}"
            raise ModelError(msg)
        return x
    x = np.zeros(ss.n_states)
    index = {str(e): i for i, e in enumerate(getattr(ss.source, "states", ()))} | {
        label: i for i, label in enumerate(ss.states)
    }
    for key, value in x0.items():
        label = str(key)
        if label.startswith("velocity(") and label.endswith(")"):
            label = label[len("velocity(") : -1].strip() + "'"
        if label not in index:
            msg = f"x0: no state '{key}' (states: {', '.join(ss.states)}; a velocity is 'x'' or 'velocity(x)')"
            raise ModelError(msg)
        x[index[label]] = float(value)
    return x


def initial_response(
    model: Model,
    x0: InitialState,
    t: Times = None,
    *,
    t_final: float | None = None,
    n: int = 1000,
) -> TimeResponse:
    """Return the free response from an initial state, all inputs zero.

    Parameters
    ----------
    model : BoundStateSpace, BoundTransferFunction or BoundLinearModel
        The bound model.
    x0 : array_like or dict
        The initial state, or values by state label: a coordinate for its
        displacement, ``"x'"`` or ``"velocity(x)"`` for its velocity (the
        ``y0``, ``v0`` of problems 4.5 and 4.11); states not named start at 0.
    t, t_final, n
        As for :func:`step_response`.

    Returns
    -------
    TimeResponse
    """
    ss = as_state_space(model)
    x = _initial_state(ss, x0)
    times = _grid(t, t_final, n, lambda: excited(ss.A, ss.C, x))
    X = constant_input(ss.A, np.zeros(ss.n_states), x, 0.0, times)
    return _result(ss, times, X, np.zeros((len(ss.inputs), times.size)), "initial", None)


def _vector(ss: BoundStateSpace, value: npt.ArrayLike, k: int | None) -> np.ndarray:
    v = np.atleast_1d(np.asarray(value, dtype=float))
    if v.size == len(ss.inputs) and (v.size > 1 or k is None):
        return v
    if v.size != 1 or k is None:
        msg = f"input value {value!r}: give one number for the chosen input or one per input ({', '.join(ss.inputs)})"
        raise ModelError(msg)
    out = np.zeros(len(ss.inputs))
    out[k] = v[0]
    return out


def _piecewise(
    ss: BoundStateSpace, u: Piecewise, times: np.ndarray, x: np.ndarray, k: int | None
) -> tuple[np.ndarray, np.ndarray]:
    starts = [float(a) for a, _ in u.steps]
    edges = [0.0, *[a for a in starts if a > 0], np.inf]
    X, U = np.zeros((times.size, ss.n_states)), np.zeros((len(ss.inputs), times.size))
    clock = 0.0
    for lo, hi in itertools.pairwise(edges):
        uk = _vector(ss, u.value(lo), k)
        sel = (times >= lo) & (times < hi)
        X[sel] = constant_input(ss.A, ss.B @ uk, x, clock, times[sel])
        U[:, sel] = uk[:, None]
        if np.isfinite(hi):
            x, clock = (
                (expm(augmented(ss.A, ss.B @ uk) * (hi - clock)) @ np.append(x, 1.0))[:-1],
                hi,
            )
    return X, U


def forced_response(
    model: Model,
    u: Input,
    t: Times = None,
    *,
    x0: InitialState = None,
    input: str | None = None,
    t_final: float | None = None,
    n: int = 1000,
) -> TimeResponse:
    """Return the response to an arbitrary input.

    Parameters
    ----------
    model : BoundStateSpace, BoundTransferFunction or BoundLinearModel
        The bound model.
    u : array_like, callable, Piecewise or float
        Samples at ``t`` (shape ``(len(t),)`` for the chosen input or
        ``(n_inputs, len(t))``), a function of time, a :class:`Piecewise`
        input (exact switching: ``Piecewise([(0.0, 0.5), (3.0, 0.0)])``), or a
        constant. A list is always samples: switching times are given by the
        type, never guessed from the shape of a list.
    t : array_like, optional
        Sample times (s); required for sampled ``u``.
    x0 : array_like or dict, optional
        The initial state (as in :func:`initial_response`); zero by default.
    input : str, optional
        The input ``u`` drives when it is one signal and the model has several.
    t_final, n
        The default grid, as for :func:`step_response`.

    Returns
    -------
    TimeResponse
    """
    ss = as_state_space(model)
    k = ss.input_index(input) if input is not None or len(ss.inputs) == 1 else None
    x = _initial_state(ss, x0)
    if isinstance(u, int | float) and not isinstance(u, bool):
        u = Piecewise(((0.0, float(u)),))
    if isinstance(u, Piecewise):
        end = t_final
        if t is None and t_final is None:
            end = max(float(a) for a, _ in u.steps) + default_window(
                excited(ss.A, ss.C, ss.B.sum(axis=1) + x), n
            )
        X, U = _piecewise(ss, u, times := _grid(t, end, n, lambda: np.zeros(0)), x, k)
        return _result(ss, times, X, U, "forced", k)
    if t is None and not callable(u):
        msg = (
            "forced_response: give the sample times t of the input samples u "
            "(for a piecewise-constant input, pass Piecewise([(t_start, value), ...]))"
        )
        raise ModelError(msg)
    times = _grid(t, t_final, n, lambda: excited(ss.A, ss.C, ss.B.sum(axis=1) + x))
    samples = _samples(u, times) if callable(u) else np.asarray(u, dtype=float)
    if samples.ndim > 1:
        U = samples
    elif k is None:
        msg = f"forced_response: say which input u drives (inputs: {', '.join(ss.inputs)})"
        raise ModelError(msg)
    else:
        U = np.eye(len(ss.inputs))[:, [k]] * samples[None, :]
    if U.shape != (len(ss.inputs), times.size):
        msg = f"u: expected {times.size} samples per input, got shape {samples.shape}"
        raise ModelError(msg)
    return _result(ss, times, first_order_hold_states(ss.A, ss.B, U, times, x), U, "forced", k)


def _samples(f: Callable[[Any], npt.ArrayLike], times: np.ndarray) -> np.ndarray:
    try:
        if (out := np.asarray(f(times), dtype=float)).shape[-1:] == times.shape:
            return out
    except (TypeError, ValueError):
        pass
    return np.array([np.asarray(f(float(x)), dtype=float) for x in times]).T
