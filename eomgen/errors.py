"""The eomgen exception hierarchy.

Every error a caller can provoke with bad input is an :class:`EomgenError`,
and each also subclasses the builtin a caller would naturally catch.
"""

from __future__ import annotations

__all__ = [
    "DeclarationError",
    "EomgenError",
    "ExpressionError",
    "IdentificationError",
    "KinematicsError",
    "ModelError",
    "NonlinearError",
    "NumericalError",
    "SimulationError",
    "StudyError",
    "UnboundParameterError",
    "UnitError",
]


class EomgenError(Exception):
    """Base class of every error raised by eomgen."""


class ModelError(EomgenError, ValueError):
    """A bad declaration: unknown node, duplicate name, wrong domain, ..."""


class DeclarationError(ModelError):
    """A problem in a system file; the message names the file and the element."""


class ExpressionError(ModelError):
    """An expression refused by the safe parser (unknown name, forbidden syntax)."""


class UnitError(ModelError):
    """A quantity whose unit does not fit the role of its parameter."""


class KinematicsError(EomgenError, ValueError):
    """Inconsistent or impossible kinematic constraints (e.g. a gear loop)."""


class NonlinearError(EomgenError, ValueError):
    """A linear form was asked of a nonlinear EOM without an operating point."""


class UnboundParameterError(EomgenError, ValueError):
    """A numeric step met free symbols; the message lists every one of them."""


class IdentificationError(EomgenError, RuntimeError):
    """Parameter identification failed or the parameters are not identifiable."""


class NumericalError(EomgenError, ArithmeticError):
    """A numeric result that cannot be computed accurately in floating point (never returned as NaN).

    ``where`` locates it when known (for a frequency response: the first frequency refused, rad/s).
    """

    def __init__(self, message: str, where: float | None = None) -> None:
        super().__init__(message)
        self.where = where


class SimulationError(EomgenError, RuntimeError):
    """A simulation that could not reach its end time (e.g. a one-sided element chattering).

    ``simulation`` holds the run up to where it stopped (or ``None``).
    """

    def __init__(self, message: str, simulation: object = None) -> None:
        super().__init__(message)
        self.simulation = simulation


class StudyError(EomgenError, ValueError):
    """A bad sweep, sensitivity or Monte Carlo request: a distribution, a spec, a metric."""
