"""eomgen: equations of motion of lumped mechanical systems, derived step by step.

Declare a system (in Python or a TOML file), derive its equations of motion by
Newton (free-body diagrams) or Lagrange, then get its linear forms, state
space and transfer functions, and numbers.

Examples
--------
>>> import eomgen as eg
>>> car = eg.System("Quarter car", elements=(
...     eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
...     eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
>>> eg.derive(car).eom.equivalent(eg.derive(car, method=eg.newton).eom)
True
"""

from __future__ import annotations

from eomgen.derive import EOM, Derivation, Step, derive, lagrange, newton
from eomgen.errors import (
    DeclarationError,
    EomgenError,
    ExpressionError,
    IdentificationError,
    KinematicsError,
    ModelError,
    NonlinearError,
    UnboundParameterError,
    UnitError,
)
from eomgen.kinematics import Reduction, reduce
from eomgen.model import (
    DELTA,
    GROUND,
    OMEGA,
    RATE,
    Cable,
    Contact,
    Coordinate,
    Cord,
    Damper,
    Drum,
    Force,
    Gear,
    Inertia,
    Lever,
    Mass,
    Motion,
    Parameter,
    Pulley,
    RotationalDamper,
    Spring,
    System,
    Torque,
    TorsionalSpring,
)
from eomgen.notation import s, t

__version__ = "0.1.0"

__all__ = [
    "DELTA",
    "EOM",
    "GROUND",
    "OMEGA",
    "RATE",
    "Cable",
    "Contact",
    "Coordinate",
    "Cord",
    "Damper",
    "DeclarationError",
    "Derivation",
    "Drum",
    "EomgenError",
    "ExpressionError",
    "Force",
    "Gear",
    "IdentificationError",
    "Inertia",
    "KinematicsError",
    "Lever",
    "Mass",
    "ModelError",
    "Motion",
    "NonlinearError",
    "Parameter",
    "Pulley",
    "Reduction",
    "RotationalDamper",
    "Spring",
    "Step",
    "System",
    "Torque",
    "TorsionalSpring",
    "UnboundParameterError",
    "UnitError",
    "derive",
    "lagrange",
    "newton",
    "reduce",
    "s",
    "t",
]
