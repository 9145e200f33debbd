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
            "ExprLike",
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
    # `name as name`: an explicit re-export (mypy --strict reads no other as public)
    # A function named like its package's submodule (lagrange, reduce, transfer, bind, ...) is
    # imported from the submodule: mypy reads `from eomgen.kinematics import reduce` as a
    # redefinition.
    from eomgen.checking import CheckResult as CheckResult
    from eomgen.checking import check as check
    from eomgen.derivation import EOM as EOM
    from eomgen.derivation import Derivation as Derivation
    from eomgen.derivation import Step as Step
    from eomgen.derivation import derive as derive
    from eomgen.derivation.lagrange import lagrange as lagrange
    from eomgen.derivation.newton import newton as newton
    from eomgen.errors import DeclarationError as DeclarationError
    from eomgen.errors import EomgenError as EomgenError
    from eomgen.errors import ExpressionError as ExpressionError
    from eomgen.errors import IdentificationError as IdentificationError
    from eomgen.errors import KinematicsError as KinematicsError
    from eomgen.errors import ModelError as ModelError
    from eomgen.errors import NonlinearError as NonlinearError
    from eomgen.errors import NumericalError as NumericalError
    from eomgen.errors import SimulationError as SimulationError
    from eomgen.errors import UnboundParameterError as UnboundParameterError
    from eomgen.errors import UnitError as UnitError
    from eomgen.kinematics import Reduction as Reduction
    from eomgen.kinematics.reduce import reduce as reduce
    from eomgen.library import problem as problem
    from eomgen.library import problems as problems
    from eomgen.linear import LinearModel as LinearModel
    from eomgen.linear import OperatingPoint as OperatingPoint
    from eomgen.linear import Output as Output
    from eomgen.linear import StateSpace as StateSpace
    from eomgen.linear import TransferFunction as TransferFunction
    from eomgen.linear import characteristic_polynomial as characteristic_polynomial
    from eomgen.linear import equilibrium as equilibrium
    from eomgen.linear import linearize as linearize
    from eomgen.linear import output as output
    from eomgen.linear import state_space as state_space
    from eomgen.linear.laplace import first_order_response as first_order_response
    from eomgen.linear.laplace import laplace_solution as laplace_solution
    from eomgen.linear.laplace import step_closed_form as step_closed_form
    from eomgen.linear.transfer import transfer as transfer
    from eomgen.model import DELTA as DELTA
    from eomgen.model import GROUND as GROUND
    from eomgen.model import OMEGA as OMEGA
    from eomgen.model import RATE as RATE
    from eomgen.model import Backlash as Backlash
    from eomgen.model import Bar as Bar
    from eomgen.model import Cable as Cable
    from eomgen.model import Contact as Contact
    from eomgen.model import Coordinate as Coordinate
    from eomgen.model import Cord as Cord
    from eomgen.model import Damper as Damper
    from eomgen.model import Drum as Drum
    from eomgen.model import ExprLike as ExprLike
    from eomgen.model import Force as Force
    from eomgen.model import Friction as Friction
    from eomgen.model import Gear as Gear
    from eomgen.model import Inertia as Inertia
    from eomgen.model import Lever as Lever
    from eomgen.model import Mass as Mass
    from eomgen.model import Motion as Motion
    from eomgen.model import Parameter as Parameter
    from eomgen.model import Pulley as Pulley
    from eomgen.model import RotationalDamper as RotationalDamper
    from eomgen.model import RotationalFriction as RotationalFriction
    from eomgen.model import RotationalStop as RotationalStop
    from eomgen.model import Spring as Spring
    from eomgen.model import Stop as Stop
    from eomgen.model import System as System
    from eomgen.model import Torque as Torque
    from eomgen.model import TorsionalSpring as TorsionalSpring
    from eomgen.model import rolling_disk as rolling_disk
    from eomgen.model.declare import dump as dump
    from eomgen.model.declare import load as load
    from eomgen.model.declare import loads as loads
    from eomgen.notation import s as s
    from eomgen.notation import t as t
    from eomgen.numeric import asymptotes as asymptotes
    from eomgen.numeric import critical_damping as critical_damping
    from eomgen.numeric import damped_frequency as damped_frequency
    from eomgen.numeric import damping_ratio as damping_ratio
    from eomgen.numeric import dc_gain as dc_gain
    from eomgen.numeric import decay_rate as decay_rate
    from eomgen.numeric import element_values as element_values
    from eomgen.numeric import fit_frequency_response as fit_frequency_response
    from eomgen.numeric import fit_response as fit_response
    from eomgen.numeric import forced_response as forced_response
    from eomgen.numeric import frequency_response as frequency_response
    from eomgen.numeric import impulse_response as impulse_response
    from eomgen.numeric import initial_response as initial_response
    from eomgen.numeric import magnitude_phase as magnitude_phase
    from eomgen.numeric import modes as modes
    from eomgen.numeric import natural_frequency as natural_frequency
    from eomgen.numeric import parameter_values as parameter_values
    from eomgen.numeric import peaks as peaks
    from eomgen.numeric import poles as poles
    from eomgen.numeric import steady_state_sinusoid as steady_state_sinusoid
    from eomgen.numeric import step_info as step_info
    from eomgen.numeric import step_response as step_response
    from eomgen.numeric import time_constant as time_constant
    from eomgen.numeric import to_control as to_control
    from eomgen.numeric import to_scipy as to_scipy
    from eomgen.numeric import zeros as zeros
    from eomgen.numeric.bind import bind as bind
    from eomgen.numeric.hybrid import simulate as simulate
    from eomgen.numeric.observe import observe as observe
    from eomgen.present import to_json as to_json
    from eomgen.present import to_latex as to_latex
    from eomgen.present import to_markdown as to_markdown
    from eomgen.present import to_text as to_text
    from eomgen.present.draw import Drawing as Drawing
    from eomgen.present.draw import draw as draw
    from eomgen.present.maps import design_map as design_map
    from eomgen.present.plot import bode as bode
    from eomgen.present.plot import phase_portrait as phase_portrait
    from eomgen.present.plot import plot as plot
    from eomgen.present.plot import plot_cases as plot_cases
    from eomgen.present.plot import pole_zero_map as pole_zero_map
    from eomgen.present.report import report as report
    from eomgen.study.distributions import Distribution as Distribution
    from eomgen.study.distributions import lognormal as lognormal
    from eomgen.study.distributions import normal as normal
    from eomgen.study.distributions import tol as tol
    from eomgen.study.distributions import triangular as triangular
    from eomgen.study.distributions import uniform as uniform
    from eomgen.study.kernels import metric_kernel as metric_kernel
    from eomgen.study.montecarlo import MonteCarloResult as MonteCarloResult
    from eomgen.study.montecarlo import monte_carlo as monte_carlo
    from eomgen.study.results import SweepResult as SweepResult
    from eomgen.study.sensitivity import Sensitivity as Sensitivity
    from eomgen.study.sensitivity import sensitivity as sensitivity
    from eomgen.study.sweep import grid as grid
    from eomgen.study.sweep import span as span
    from eomgen.study.sweep import sweep as sweep
