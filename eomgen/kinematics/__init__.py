"""The kinematics layer: transformers become linear constraints; coordinates are chosen."""

from __future__ import annotations

from eomgen.kinematics.reduce import Constraint, Reduction, reduce

__all__ = ["Constraint", "Reduction", "reduce"]
