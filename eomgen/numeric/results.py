"""Frozen result types of the numeric layer: arrays with their labels and units.

They hold numbers only; plotting is :func:`eomgen.plot` in the presentation
layer, which reads these fields.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

import numpy as np
import sympy as sp

from eomgen import display
from eomgen.errors import ModelError
from eomgen.model.units import ROLES

__all__ = [
    "UNITS",
    "BoundStateSpace",
    "Event",
    "FrequencyResponse",
    "MagnitudePhase",
    "Modes",
    "Simulation",
    "Sinusoid",
    "StepInfo",
    "TimeResponse",
    "frozen_array",
    "unit_of_label",
    "unit_of_quantity",
]

#: The SI unit of each output quantity (:attr:`eomgen.linear.Output.quantity`): a view
#: of :data:`eomgen.model.units.ROLES`, the one table of units.
UNITS = MappingProxyType(
    {
        q: ROLES[q]
        for q in (
            "length",
            "angle",
            "velocity",
            "angular_velocity",
            "acceleration",
            "angular_acceleration",
            "force",
            "torque",
        )
    }
)


def unit_of_quantity(quantity: str) -> str:
    """Return the SI unit string of an output quantity (``""`` when unknown).

    Examples
    --------
    >>> unit_of_quantity("angular_velocity"), unit_of_quantity("torque")
    ('rad/s', 'N*m')
    """
    return ROLES.get(quantity, "")


def unit_of_label(label: str, system: Any = None) -> str:
    """Return the SI unit of an output from its label (``"velocity of x"``, ``"force in k"``).

    Coordinates and velocity names need the ``system`` to tell a length from an angle.

    Examples
    --------
    >>> unit_of_label("force in k"), unit_of_label("torque in b"), unit_of_label("x")
    ('N', 'N*m', '')
    """
    if re.match(r"(compression )?force (in|on)\b", label):
        return "N"
    if label.startswith("torque in"):
        return "N*m"
    if system is None:
        return ""
    kinds = {c.name: c.kind.value for c in system.coordinates}
    velocities = {c.velocity: c.kind.value for c in system.coordinates if c.velocity}
    match = re.fullmatch(r"(position|velocity|acceleration) of (\w+)", label)
    what, names = (
        (match.group(1), [match.group(2)])
        if match
        else ("position", re.findall(r"[A-Za-z_]\w*", label))
    )
    if label in velocities:
        what, found = "velocity", {velocities[label]}
    else:
        found = {kinds.get(n) for n in names}
    if len(found) != 1 or None in found:
        return ""
    rot = found.pop() == "rotational"
    quantity = {
        "position": "angle" if rot else "length",
        "velocity": "angular_velocity" if rot else "velocity",
        "acceleration": "angular_acceleration" if rot else "acceleration",
    }[what]
    return UNITS[quantity]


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
    #: The bound model that produced the response (for exact refinement), if any.
    model: Any = field(default=None, repr=False, compare=False)
    #: The step or impulse amplitude (``kind`` ``"step"`` or ``"impulse"``).
    amplitude: float = 1.0

    def output(self, label: str) -> np.ndarray:
        """Return the samples of the output called ``label``."""
        try:
            return self.y[self.labels.index(label)]
        except ValueError:
            msg = f"no output '{label}' (outputs: {', '.join(self.labels)})"
            raise KeyError(msg) from None

    def info(self, output: str | None = None) -> Any:
        """Return the :class:`~eomgen.numeric.figures.StepInfo` of one output of a step response."""
        from eomgen.numeric.figures import step_info

        return step_info(self, output=output)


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
    #: The bound model that produced the response (for refinement of peaks), if any.
    model: Any = field(default=None, repr=False, compare=False)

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


def frozen_array(a: Any, ndim: int = 2) -> np.ndarray:
    """Return ``a`` as a read-only float array of at least ``ndim`` dimensions."""
    out = np.array(a, dtype=float, ndmin=ndim)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, slots=True, eq=False)
class BoundStateSpace(display.Shown):
    r"""A numeric state-space model :math:`\dot x = Ax + Bu,\ y = Cx + Du` with labels and units.

    Examples
    --------
    >>> ss = BoundStateSpace([[0, 1], [-100, -4]], [[0], [0.002]], [[1, 0]], [[0]])
    >>> ss.poles().round(6).tolist(), ss.dc_gain().tolist()
    ([(-2+9.797959j), (-2-9.797959j)], [[2e-05]])
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...] = ()
    inputs: tuple[str, ...] = ()
    outputs: tuple[str, ...] = ()
    units: tuple[str, ...] = ()
    values: tuple[tuple[str, float], ...] = ()
    title: str = ""
    source: Any = field(default=None, repr=False)

    def __post_init__(self) -> None:
        A, B, C, D = (frozen_array(X) for X in (self.A, self.B, self.C, self.D))
        n, m, p = A.shape[0], B.shape[1], C.shape[0]
        if A.shape != (n, n) or B.shape != (n, m) or C.shape != (p, n) or D.shape != (p, m):
            msg = (
                f"state-space shapes do not fit: A {A.shape}, B {B.shape}, C {C.shape}, D {D.shape}"
            )
            raise ModelError(msg)
        for name, X in zip("ABCD", (A, B, C, D), strict=True):
            object.__setattr__(self, name, X)
        defaults = {"states": (n, "x"), "inputs": (m, "u"), "outputs": (p, "y")}
        for attr, (k, stem) in defaults.items():
            if not getattr(self, attr):
                object.__setattr__(self, attr, tuple(f"{stem}{i}" for i in range(k)))
        if not self.units:
            object.__setattr__(self, "units", ("",) * p)

    @property
    def n_states(self) -> int:
        """The number of states."""
        return self.A.shape[0]

    def input_index(self, name: str | None) -> int:
        """Return the column of input ``name`` (``None``: the only input)."""
        return _index(self.inputs, name, "input", self.title)

    def output_index(self, name: str | None) -> int:
        """Return the row of output ``name`` (``None``: the only output)."""
        return _index(self.outputs, name, "output", self.title)

    def poles(self) -> np.ndarray:
        """Return the eigenvalues of A (rad/s), slowest first; round-off is not a pole.

        Each part within round-off of zero (see :mod:`eomgen.numeric.roundoff`) is
        exactly 0: a free rigid-body mode is the pole 0, not a pole of 1e-13.
        """
        from eomgen.numeric.roundoff import eigenvalues

        lam = eigenvalues(self.A)
        size = max(1.0, np.abs(lam).max(initial=0))
        return lam[np.lexsort((-lam.imag, -np.round(lam.real / size, 12)))]

    def dc_gain(self) -> np.ndarray:
        """Return the DC gain matrix (``inf`` where a pole at s = 0 does not cancel)."""
        from eomgen.numeric.interop import dc_gain

        return dc_gain(self)

    def select(
        self, outputs: list[str] | None = None, inputs: list[str] | None = None
    ) -> BoundStateSpace:
        """Return the model restricted to some outputs and inputs (by label)."""
        rows = (
            [self.output_index(o) for o in outputs]
            if outputs is not None
            else list(range(len(self.outputs)))
        )
        cols = (
            [self.input_index(i) for i in inputs]
            if inputs is not None
            else list(range(len(self.inputs)))
        )
        return replace(
            self,
            B=self.B[:, cols],
            C=self.C[rows],
            D=self.D[np.ix_(rows, cols)],
            inputs=tuple(self.inputs[i] for i in cols),
            outputs=tuple(self.outputs[i] for i in rows),
            units=tuple(self.units[i] for i in rows),
        )


def _index(labels: tuple[str, ...], name: str | None, what: str, title: str) -> int:
    if name is None and len(labels) == 1:
        return 0
    if name in labels:
        return labels.index(name)
    where = f" of '{title}'" if title else ""
    msg = (
        f"choose an {what}{where}: one of {', '.join(labels)}"
        if name is None
        else f"no {what} '{name}'{where} ({what}s: {', '.join(labels) or 'none'})"
    )
    raise ModelError(msg)


@dataclass(frozen=True, slots=True)
class Sinusoid:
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


@dataclass(frozen=True, slots=True)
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
    steady_state_from: str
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


@dataclass(frozen=True, slots=True, eq=False)
class Modes:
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


class MagnitudePhase(tuple):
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
