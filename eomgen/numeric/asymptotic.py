"""The asymptotic (straight-line) Bode magnitude of a bound transfer function.

Examples
--------
>>> from eomgen.numeric.bound import BoundTransferFunction
>>> a = asymptotes(BoundTransferFunction.from_coefficients([1], [1, 11, 10]))  # 1/((s + 1)(s + 10))
>>> a.break_frequencies.tolist(), [g.slope_db_per_decade for g in a.segments]
([1.0, 10.0], [0.0, -20.0, -40.0])
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
import numpy.typing as npt

from eomgen.numeric.bound import BoundTransferFunction
from eomgen.numeric.results import EqualByValue

__all__ = ["Asymptotes", "BreakFrequency", "Segment", "asymptotes"]


@dataclass(frozen=True, slots=True, kw_only=True)
class BreakFrequency:
    """A corner of the straight-line Bode magnitude: a real root or a complex pair (rad/s)."""

    omega: float
    kind: Literal["pole", "zero"]
    order: int  # 1 for a real root, 2 for a complex pair
    damping_ratio: (
        float  # -Re(root)/|root|: 1 for a stable real root, negative in the right half-plane
    )

    @property
    def hz(self) -> float:
        """The frequency in Hz."""
        return self.omega / (2 * np.pi)


@dataclass(frozen=True, slots=True, kw_only=True)
class Segment:
    """One straight piece of the asymptotic magnitude, from ``omega_from`` to ``omega_to`` (rad/s)."""

    omega_from: float
    omega_to: float
    slope_db_per_decade: float
    magnitude_from: float  # the asymptote's |H| at omega_from (0 or inf at omega = 0 with a slope)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Asymptotes(EqualByValue):
    r"""The straight-line (asymptotic) Bode magnitude :math:`|k|\prod\max(\omega,|z|)/\prod\max(\omega,|p|)`."""

    gain: float
    zeros: np.ndarray
    poles: np.ndarray
    breaks: tuple[BreakFrequency, ...]
    segments: tuple[Segment, ...]

    @property
    def break_frequencies(self) -> np.ndarray:
        """The distinct break frequencies (rad/s), ascending."""
        return np.unique([b.omega for b in self.breaks])

    def magnitude(self, omega: npt.ArrayLike) -> np.ndarray:
        """Return the asymptotic :math:`|H|` at ``omega`` (rad/s)."""
        w = np.asarray(omega, dtype=float)
        out = np.full(w.shape, abs(self.gain))
        with np.errstate(divide="ignore", invalid="ignore"):
            for z in self.zeros:
                out = out * np.maximum(w, abs(z))
            for p in self.poles:
                out = out / np.maximum(w, abs(p))
        return out


def asymptotes(tf: BoundTransferFunction) -> Asymptotes:
    """Return the break frequencies and straight-line segments of a bound transfer function's magnitude.

    Each nonzero real root breaks the slope by 20 dB/decade at its :math:`|r|`,
    each complex pair by 40 dB/decade at its natural frequency :math:`|r|`;
    roots at s = 0 set the slope at low frequency (4.8(e)).

    Examples
    --------
    >>> from eomgen.numeric.bound import BoundTransferFunction
    >>> a = asymptotes(BoundTransferFunction.from_coefficients([1], [0.2, 2.0]))  # 1/(I s + 2b)
    >>> a.break_frequencies.tolist(), [g.slope_db_per_decade for g in a.segments]
    ([10.0], [0.0, -20.0])
    """
    if not isinstance(tf, BoundTransferFunction):
        msg = f"asymptotes() needs a bound transfer function (eomgen.bind(H, ...)), not {type(tf).__name__}"
        raise TypeError(msg)
    roots: list[tuple[complex, Literal["pole", "zero"]]] = [(z, "zero") for z in tf.zeros] + [
        (p, "pole") for p in tf.poles
    ]
    size = max([1.0, *(abs(r) for r, _ in roots)])
    breaks = sorted(
        (
            BreakFrequency(
                omega=float(abs(r)),
                kind=kind,
                order=2 if abs(r.imag) > 1e-12 * abs(r) else 1,
                damping_ratio=float(-r.real / abs(r)),
            )
            for r, kind in roots
            if abs(r) > 1e-12 * size and r.imag >= -1e-12 * abs(r)
        ),
        key=lambda b: b.omega,
    )
    origin = sum((1 if kind == "zero" else -1) for r, kind in roots if abs(r) <= 1e-12 * size)
    result = Asymptotes(
        gain=tf.gain, zeros=tf.zeros, poles=tf.poles, breaks=tuple(breaks), segments=()
    )
    edges = [0.0, *np.unique([b.omega for b in breaks]).tolist(), np.inf]
    slope, segments = 20.0 * origin, []
    for lo, hi in itertools.pairwise(edges):
        slope += 20.0 * sum(
            b.order * (1 if b.kind == "zero" else -1) for b in breaks if b.omega == lo
        )
        segments.append(
            Segment(
                omega_from=lo,
                omega_to=hi,
                slope_db_per_decade=slope,
                magnitude_from=float(result.magnitude(lo)),
            )
        )
    return replace(result, segments=tuple(segments))
