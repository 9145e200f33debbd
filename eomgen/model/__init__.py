"""The model layer: elements, transformers, sources and the System that holds them."""

from __future__ import annotations

from eomgen.model.bodies import Axis, Bar, rolling_disk
from eomgen.model.elements import (
    DELTA,
    GROUND,
    OMEGA,
    RATE,
    Contact,
    Cord,
    Damper,
    Domain,
    Inertia,
    Mass,
    RotationalDamper,
    Spring,
    TorsionalSpring,
)
from eomgen.model.fields import ExprLike
from eomgen.model.friction import Backlash, Friction, RotationalFriction, RotationalStop, Stop
from eomgen.model.sources import Force, Motion, MotionKind, Torque
from eomgen.model.system import Coordinate, Parameter, System
from eomgen.model.transformers import Cable, Drum, Gear, Lever, Mesh, Pivot, Pulley, Sense

__all__ = [
    "DELTA",
    "GROUND",
    "OMEGA",
    "RATE",
    "Axis",
    "Backlash",
    "Bar",
    "Cable",
    "Contact",
    "Coordinate",
    "Cord",
    "Damper",
    "Domain",
    "Drum",
    "ExprLike",
    "Force",
    "Friction",
    "Gear",
    "Inertia",
    "Lever",
    "Mass",
    "Mesh",
    "Motion",
    "MotionKind",
    "Parameter",
    "Pivot",
    "Pulley",
    "RotationalDamper",
    "RotationalFriction",
    "RotationalStop",
    "Sense",
    "Spring",
    "Stop",
    "System",
    "Torque",
    "TorsionalSpring",
    "rolling_disk",
]
