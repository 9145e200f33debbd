"""Frozen result types of the numeric layer: arrays with their labels and units.

They hold numbers only; plotting is :func:`eomgen.plot` in the presentation
layer, which reads these fields.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Event", "FrequencyResponse", "Simulation", "TimeResponse"]


@dataclass(frozen=True, slots=True)
class TimeResponse:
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
    kind: str = ""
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


@dataclass(frozen=True, slots=True)
class FrequencyResponse:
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


@dataclass(frozen=True, slots=True)
class Event:
    """Something that happened during a simulation: a cord went slack, a contact opened."""

    time: float
    kind: str
    element: str = ""
    detail: str = ""


@dataclass(frozen=True, slots=True)
class Simulation:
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
