"""eomgen: equations of motion of lumped mechanical systems, derived step by step.

Declare a system (in Python or a TOML file), derive its equations of motion by
Newton (free-body diagrams) or Lagrange, then get its linear forms, state
space and transfer functions, and numbers.

``import eomgen`` is cheap: the public names below are loaded on first use
(PEP 562), so ``eomgen --help`` does not pay for sympy.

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

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

# public name -> module that defines it (one registry, checked by a test)
_EXPORTS: dict[str, str] = {
    **dict.fromkeys(
        [
            "EomgenError",
            "ModelError",
            "DeclarationError",
            "ExpressionError",
            "UnitError",
            "KinematicsError",
            "NonlinearError",
            "UnboundParameterError",
            "IdentificationError",
        ],
        "eomgen.errors",
    ),
    **dict.fromkeys(
        [
            "GROUND",
            "DELTA",
            "RATE",
            "OMEGA",
            "Mass",
            "Inertia",
            "Spring",
            "TorsionalSpring",
            "Damper",
            "RotationalDamper",
            "Cord",
            "Contact",
            "Gear",
            "Drum",
            "Lever",
            "Pulley",
            "Cable",
            "Force",
            "Torque",
            "Motion",
            "Coordinate",
            "Parameter",
            "System",
        ],
        "eomgen.model",
    ),
    **dict.fromkeys(["load", "loads", "dump"], "eomgen.model.declare"),
    **dict.fromkeys(["Reduction", "reduce"], "eomgen.kinematics"),
    **dict.fromkeys(["EOM", "Derivation", "Step", "derive", "newton", "lagrange"], "eomgen.derivation"),
    **dict.fromkeys(
        [
            "LinearModel",
            "OperatingPoint",
            "Output",
            "StateSpace",
            "TransferFunction",
            "characteristic_polynomial",
            "equilibrium",
            "linearize",
            "output",
            "state_space",
            "transfer",
        ],
        "eomgen.linear",
    ),
    **dict.fromkeys(["t", "s"], "eomgen.notation"),
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        msg = f"module 'eomgen' has no attribute {name!r}"
        raise AttributeError(msg)
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])


if TYPE_CHECKING:  # pragma: no cover - for type checkers and IDEs only
    from eomgen.derivation import EOM, Derivation, Step, derive, lagrange, newton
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
    from eomgen.linear import (
        LinearModel,
        OperatingPoint,
        Output,
        StateSpace,
        TransferFunction,
        characteristic_polynomial,
        equilibrium,
        linearize,
        output,
        state_space,
        transfer,
    )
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
    from eomgen.model.declare import dump, load, loads
    from eomgen.notation import s, t
