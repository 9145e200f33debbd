"""Frozen result types of the numeric layer: arrays with their labels and units.

They hold data only: no method computes anything beyond reading its own
fields (the step figures of a response are :func:`eomgen.numeric.step_info`;
plotting is :func:`eomgen.plot` in the presentation layer, which reads these
fields). A response keeps the bound model that produced it (``model``), so
that the algorithms can refine what they read from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any, Literal, TypeAlias, get_args

import numpy as np
import sympy as sp

from eomgen.errors import ModelError
from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction

__all__ = [
    "EqualByValue",
    "Event",
    "EventKind",
    "FrequencyResponse",
    "MagnitudePhase",
    "Modes",
    "ResponseKind",
    "Simulation",
    "Sinusoid",
    "SteadyStateSource",
    "StepInfo",
    "TimeResponse",
]

#: What a :class:`TimeResponse` answers: a step, an impulse, an initial state, an
#: arbitrary input; ``""`` for one not made by eomgen (recorded, built by hand).
ResponseKind: TypeAlias = Literal["step", "impulse", "initial", "forced", ""]
_RESPONSE_KINDS = frozenset(get_args(ResponseKind))

#: What happened at an :class:`Event` of a simulation: a cord went slack or taut, a
#: contact opened or closed, a coordinate turned (a velocity crossed zero), the run
#: stopped (a switch limit); ``"initial"``: the mode a friction element, a stop or a
#: backlash is in at t = 0 (one entry each, first in the log; not a switch).
EventKind: TypeAlias = Literal[
    "slack", "taut", "open", "close", "turning point", "stopped",
    "stick", "slip", "impact", "rest", "leave", "initial",  # friction, stops, backlash (hybrid.py)
]  # fmt: skip

#: Where :attr:`StepInfo.steady_state` came from (``""`` when there is none).
SteadyStateSource: TypeAlias = Literal["dc gain", "last sample", ""]


def _same(a: object, b: object) -> bool:
    """Whether two field values are equal: arrays by shape and values (NaN equal to NaN)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        x, y = np.asarray(a), np.asarray(b)
        if x.shape != y.shape:
            return False
        try:
            return bool(np.array_equal(x, y, equal_nan=True))
        except TypeError:  # a dtype without NaN (objects, strings)
            return bool(np.array_equal(x, y))
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


class EqualByValue:
    """Equality of a frozen dataclass field by field, numpy arrays compared by value.

    The generated ``__eq__`` of a dataclass compares tuples of fields, which
    raises for numpy arrays ("truth value of an array is ambiguous"). Two
    results are equal when they hold the same numbers, labels and units
    (fields marked ``compare=False``, such as the model that produced a
    response, are left out). Such a result is not hashable, as an array is not.

    Examples
    --------
    >>> t = np.linspace(0, 1, 3)
    >>> TimeResponse(t=t, y=t[None], labels=("x",), units=("m",)) == TimeResponse(
    ...     t=t.copy(), y=t[None].copy(), labels=("x",), units=("m",))
    True
    """

    __slots__ = ()

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not self.__class__:
            return NotImplemented
        return self is other or all(
            _same(getattr(self, f.name), getattr(other, f.name))
            for f in fields(self)  # type: ignore[arg-type]
            if f.compare
        )

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class TimeResponse(EqualByValue):
    """A time history of one or more outputs.

    ``y`` has shape ``(len(labels), len(t))``; ``units`` are SI unit strings
    (``"m"``, ``"N"``, ``"rad/s"``); ``kind`` is ``"step"``, ``"impulse"``,
    ``"initial"`` or ``"forced"``; ``values`` are the bound parameter values
    used (name, SI value) pairs.
    """

    t: np.ndarray
    y: np.ndarray
    labels: tuple[str, ...]
    units: tuple[str, ...]
    input: str = ""
    kind: ResponseKind = ""
    title: str = ""
    values: tuple[tuple[str, float], ...] = ()
    x: np.ndarray | None = field(default=None, repr=False)
    state_labels: tuple[str, ...] = ()
    #: The bound model that produced the response (for exact refinement), if any.
    model: BoundStateSpace | None = field(default=None, repr=False, compare=False)
    #: The step or impulse amplitude (``kind`` ``"step"`` or ``"impulse"``).
    amplitude: float = 1.0

    def __post_init__(self) -> None:
        if self.kind not in _RESPONSE_KINDS:
            msg = f"TimeResponse kind must be one of {sorted(_RESPONSE_KINDS)}, got {self.kind!r}"
            raise ModelError(msg)

    def output(self, label: str) -> np.ndarray:
        """Return the samples of the output called ``label``."""
        try:
            return self.y[self.labels.index(label)]
        except ValueError:
            msg = f"no output '{label}' (outputs: {', '.join(self.labels)})"
            raise KeyError(msg) from None


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class FrequencyResponse(EqualByValue):
    """A frequency response: complex ``H`` of shape ``(len(outputs), len(omega))``.

    ``omega`` is in rad/s (use :attr:`hz` for cycles per second).
    """

    omega: np.ndarray
    H: np.ndarray
    input: str
    outputs: tuple[str, ...]
    units: tuple[str, ...] = ()
    title: str = ""
    values: tuple[tuple[str, float], ...] = ()
    #: The bound model that produced the response (for refinement of peaks), if any.
    model: BoundStateSpace | BoundTransferFunction | BoundLinearModel | None = field(
        default=None, repr=False, compare=False
    )

    def response(self, label: str) -> np.ndarray:
        """Return the complex ``H`` of the output called ``label``."""
        try:
            return self.H[self.outputs.index(label)]
        except ValueError:
            msg = f"no output '{label}' (outputs: {', '.join(self.outputs)})"
            raise KeyError(msg) from None

    @property
    def magnitude_db(self) -> np.ndarray:
        """``20 log10 |H|``."""
        return 20 * np.log10(np.abs(self.H))

    @property
    def hz(self) -> np.ndarray:
        """The frequencies in Hz."""
        return self.omega / (2 * np.pi)

    @property
    def magnitude(self) -> np.ndarray:
        """``|H|``."""
        return np.abs(self.H)

    @property
    def phase_deg(self) -> np.ndarray:
        """The phase in degrees, unwrapped along frequency."""
        return np.degrees(np.unwrap(np.angle(self.H), axis=-1))


@dataclass(frozen=True, slots=True, kw_only=True)
class Event:
    """Something that happened during a simulation: a cord went slack, a contact opened."""

    time: float
    kind: EventKind
    element: str = ""
    detail: str = ""


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Simulation(EqualByValue):
    """A nonlinear or piecewise simulation: outputs, states and the events located."""

    t: np.ndarray
    y: np.ndarray
    labels: tuple[str, ...]
    units: tuple[str, ...]
    events: tuple[Event, ...] = ()
    title: str = ""
    values: tuple[tuple[str, float], ...] = ()
    x: np.ndarray | None = field(default=None, repr=False)
    state_labels: tuple[str, ...] = ()

    def output(self, label: str) -> np.ndarray:
        """Return the samples of the output called ``label``."""
        try:
            return self.y[self.labels.index(label)]
        except ValueError:
            msg = f"no output '{label}' (outputs: {', '.join(self.labels)})"
            raise KeyError(msg) from None


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Sinusoid(EqualByValue):
    r"""A steady-state sinusoid :math:`y(t) = A \sin(\Omega t + \phi)` per unit ``sin`` input.

    ``amplitude`` and ``phase`` (rad) are floats or arrays for a bound model and
    sympy expressions for a symbolic transfer function; ``omega`` is in rad/s.
    ``decays`` says whether every transient dies out (``None`` when symbolic).
    """

    amplitude: Any
    phase: Any
    omega: Any
    output: str = ""
    input: str = ""
    unit: str = ""
    decays: bool | None = None

    @property
    def hz(self) -> Any:
        """The frequency in Hz."""
        return self.omega / (2 * sp.pi if isinstance(self.omega, sp.Basic) else 2 * np.pi)

    def at(self, time: Any) -> Any:
        """Return :math:`A\\sin(\\Omega t + \\phi)` at ``time``."""
        if isinstance(self.amplitude, sp.Basic):
            return self.amplitude * sp.sin(self.omega * time + self.phase)
        return self.amplitude * np.sin(self.omega * np.asarray(time) + self.phase)


@dataclass(frozen=True, slots=True, kw_only=True)
class StepInfo:
    """Figures of merit of one output's step response (see :func:`eomgen.numeric.step_info`).

    Times are in s, values in ``unit``, ``overshoot`` and ``undershoot`` in
    percent of the change ``steady_state - initial_value``. A field is
    ``None`` when the response does not define it: no steady state (an
    integrator, an unstable or undamped system), or not settled within the
    window (``settled_2pct``/``settled_5pct`` False; ``note`` says why).
    ``steady_state_from`` is ``"dc gain"`` (the model's, exact) or
    ``"last sample"``. ``peak`` is the sample of largest magnitude (signed).
    """

    output: str
    unit: str
    initial_value: float
    steady_state: float | None
    steady_state_from: SteadyStateSource
    rise_time: float | None
    peak: float
    peak_time: float
    overshoot: float | None
    undershoot: float | None
    settling_time_2pct: float | None
    settling_time_5pct: float | None
    settled_2pct: bool
    settled_5pct: bool
    minimum: float
    minimum_time: float
    maximum: float
    maximum_time: float
    t_final: float
    note: str = ""


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Modes(EqualByValue):
    r"""Undamped natural frequencies (rad/s) and mode shapes of :math:`K v = \omega^2 M v`.

    ``shapes[:, i]`` is mode ``i`` over ``coordinates``, scaled so that its
    largest component is +1.
    """

    natural_frequencies: np.ndarray
    shapes: np.ndarray
    coordinates: tuple[str, ...]

    @property
    def hz(self) -> np.ndarray:
        """The natural frequencies in Hz."""
        return self.natural_frequencies / (2 * np.pi)


class MagnitudePhase(tuple[sp.Expr, sp.Expr]):
    r"""The pair :math:`(M(\omega), \phi(\omega))` of sympy expressions in :data:`eomgen.notation.omega`."""

    __slots__ = ()

    def __new__(cls, magnitude: sp.Expr, phase: sp.Expr) -> MagnitudePhase:
        return super().__new__(cls, (magnitude, phase))

    @property
    def magnitude(self) -> sp.Expr:
        """:math:`M(\\omega) = |H(j\\omega)|`."""
        return self[0]

    @property
    def phase(self) -> sp.Expr:
        """:math:`\\phi(\\omega) = \\arg H(j\\omega)` in radians."""
        return self[1]
