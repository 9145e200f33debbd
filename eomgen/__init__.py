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

# public name -> module it is loaded from: the one registry. The `if TYPE_CHECKING:` imports
# at the end (what type checkers and IDEs see) name the same objects, and __all__ is built
# from it; tests/test_package.py checks that the three agree.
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
            "NumericalError",
            "SimulationError",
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
            "Friction",
            "Stop",
            "RotationalFriction",
            "RotationalStop",
            "Backlash",
            "Gear",
            "Drum",
            "Lever",
            "Pulley",
            "Cable",
            "Bar",
            "rolling_disk",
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
    **dict.fromkeys(["problem", "problems"], "eomgen.library"),
    **dict.fromkeys(["Reduction", "reduce"], "eomgen.kinematics"),
    **dict.fromkeys(
        ["EOM", "Derivation", "Step", "derive", "newton", "lagrange"], "eomgen.derivation"
    ),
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
    **dict.fromkeys(
        ["step_closed_form", "laplace_solution", "first_order_response"], "eomgen.linear.laplace"
    ),
    **dict.fromkeys(
        [
            "bind",
            "parameter_values",
            "step_response",
            "impulse_response",
            "initial_response",
            "forced_response",
            "frequency_response",
            "magnitude_phase",
            "steady_state_sinusoid",
            "peaks",
            "natural_frequency",
            "damping_ratio",
            "damped_frequency",
            "decay_rate",
            "time_constant",
            "critical_damping",
            "modes",
            "step_info",
            "to_control",
            "to_scipy",
            "asymptotes",
            "poles",
            "zeros",
            "dc_gain",
            "simulate",
            "observe",
            "element_values",
            "fit_response",
            "fit_frequency_response",
        ],
        "eomgen.numeric",
    ),
    **dict.fromkeys(["sweep", "grid", "span", "metric_kernel", "SweepResult"], "eomgen.study"),
    **dict.fromkeys(["to_latex", "to_markdown", "to_text", "to_json", "report"], "eomgen.present"),
    **dict.fromkeys(
        ["plot", "plot_cases", "phase_portrait", "bode", "pole_zero_map"], "eomgen.present.plot"
    ),
    **dict.fromkeys(["draw", "Drawing"], "eomgen.present.draw"),
    **dict.fromkeys(["design_map"], "eomgen.present.maps"),
    **dict.fromkeys(["t", "s"], "eomgen.notation"),
    **dict.fromkeys(["check", "CheckResult"], "eomgen.checking"),
    **dict.fromkeys(["sensitivity", "Sensitivity"], "eomgen.study.sensitivity"),
    **dict.fromkeys(["monte_carlo", "MonteCarloResult"], "eomgen.study.montecarlo"),
    **dict.fromkeys(
        ["Distribution", "normal", "uniform", "lognormal", "triangular", "tol"],
        "eomgen.study.distributions",
    ),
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
    # the public names only (not the helpers of this module: importlib, TYPE_CHECKING, ...)
    return sorted([*__all__, "__version__"])


if TYPE_CHECKING:  # pragma: no cover - for type checkers and IDEs only
    # A function named like its package's submodule (lagrange, reduce, transfer, bind, ...) is
    # imported from the submodule: mypy reads `from eomgen.kinematics import reduce` as a
    # redefinition.
    from eomgen.checking import CheckResult, check
    from eomgen.derivation import EOM, Derivation, Step, derive
    from eomgen.derivation.lagrange import lagrange
    from eomgen.derivation.newton import newton
    from eomgen.errors import (
        DeclarationError,
        EomgenError,
        ExpressionError,
        IdentificationError,
        KinematicsError,
        ModelError,
        NonlinearError,
        NumericalError,
        SimulationError,
        UnboundParameterError,
        UnitError,
    )
    from eomgen.kinematics import Reduction
    from eomgen.kinematics.reduce import reduce
    from eomgen.library import problem, problems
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
    )
    from eomgen.linear.laplace import first_order_response, laplace_solution, step_closed_form
    from eomgen.linear.transfer import transfer
    from eomgen.model import (
        DELTA,
        GROUND,
        OMEGA,
        RATE,
        Backlash,
        Bar,
        Cable,
        Contact,
        Coordinate,
        Cord,
        Damper,
        Drum,
        Force,
        Friction,
        Gear,
        Inertia,
        Lever,
        Mass,
        Motion,
        Parameter,
        Pulley,
        RotationalDamper,
        RotationalFriction,
        RotationalStop,
        Spring,
        Stop,
        System,
        Torque,
        TorsionalSpring,
        rolling_disk,
    )
    from eomgen.model.declare import dump, load, loads
    from eomgen.notation import s, t
    from eomgen.numeric import (
        asymptotes,
        critical_damping,
        damped_frequency,
        damping_ratio,
        dc_gain,
        decay_rate,
        element_values,
        fit_frequency_response,
        fit_response,
        forced_response,
        frequency_response,
        impulse_response,
        initial_response,
        magnitude_phase,
        modes,
        natural_frequency,
        parameter_values,
        peaks,
        poles,
        steady_state_sinusoid,
        step_info,
        step_response,
        time_constant,
        to_control,
        to_scipy,
        zeros,
    )
    from eomgen.numeric.bind import bind
    from eomgen.numeric.hybrid import simulate
    from eomgen.numeric.observe import observe
    from eomgen.present import to_json, to_latex, to_markdown, to_text
    from eomgen.present.draw import Drawing, draw
    from eomgen.present.maps import design_map
    from eomgen.present.plot import bode, phase_portrait, plot, plot_cases, pole_zero_map
    from eomgen.present.report import report
    from eomgen.study.distributions import (
        Distribution,
        lognormal,
        normal,
        tol,
        triangular,
        uniform,
    )
    from eomgen.study.kernels import metric_kernel
    from eomgen.study.montecarlo import MonteCarloResult, monte_carlo
    from eomgen.study.results import SweepResult
    from eomgen.study.sensitivity import Sensitivity, sensitivity
    from eomgen.study.sweep import grid, span, sweep
