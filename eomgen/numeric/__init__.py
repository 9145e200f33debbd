"""The numeric layer: bind parameter values, then responses, frequency responses and figures.

The modules form a one-way chain (an import-linter ``layers`` contract in
``pyproject.toml``; ``docs/engine.md`` draws it): array kernels (``lti``,
``hold``, ``polynomials``, ``roundoff``, ``substitute``, ``units``) -> the bound
models (``bound``) -> the results (``results``) -> binding (``bind``) -> the
algorithms (``response``, then ``poles_zeros`` and ``asymptotic``, then
``frequency``, ``figures``, ``simulate``, ``observe``, then ``hybrid`` — the modes of
friction, stops and backlash over ``simulate`` — then identification) ->
the adapters to python-control and scipy (``interop``). No module imports one
above it, not even inside a function.

Most names load on first use (PEP 562). The functions named like their
module (``bind``, ``simulate``, ``observe``) are imported here, so that
importing the submodule cannot shadow the function.

Examples
--------
>>> import eomgen as eg
>>> import eomgen.numeric as num
>>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
...                         eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
>>> H = num.bind(eg.transfer(eg.linearize(eg.derive(car).eom), "F", "z"), m=500, k=5e4, c=2e3)
>>> num.natural_frequency(H), num.damping_ratio(H)
(10.0, 0.2)
>>> info = num.step_info(H)
>>> round(info.overshoot, 2), info.steady_state_from
(52.66, 'dc gain')
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from eomgen.numeric.bind import bind as bind
from eomgen.numeric.hybrid import simulate as simulate
from eomgen.numeric.observe import observe as observe

# public name -> module that defines it (one registry)
_EXPORTS: dict[str, str] = {
    **dict.fromkeys(["bind", "parameter_values"], "eomgen.numeric.bind"),
    **dict.fromkeys(
        ["BoundTransferFunction", "BoundLinearModel", "BoundStateSpace", "BoundEOM"],
        "eomgen.numeric.bound",
    ),
    **dict.fromkeys(["UNITS", "unit_of_quantity"], "eomgen.numeric.units"),
    **dict.fromkeys(
        [
            "TimeResponse",
            "FrequencyResponse",
            "Event",
            "Simulation",
            "StepInfo",
            "Sinusoid",
            "Modes",
            "MagnitudePhase",
        ],
        "eomgen.numeric.results",
    ),
    **dict.fromkeys(
        ["step_response", "impulse_response", "initial_response", "forced_response", "Piecewise"],
        "eomgen.numeric.response",
    ),
    **dict.fromkeys(
        [
            "frequency_response",
            "magnitude_phase",
            "steady_state_sinusoid",
            "peaks",
            "Peaks",
            "Extremum",
            "low_frequency_limit",
            "amplitude_ratio",
        ],
        "eomgen.numeric.frequency",
    ),
    **dict.fromkeys(
        [
            "natural_frequency",
            "damping_ratio",
            "damped_frequency",
            "decay_rate",
            "time_constant",
            "critical_damping",
            "modes",
            "step_info",
        ],
        "eomgen.numeric.figures",
    ),
    **dict.fromkeys(["poles", "zeros", "dc_gain"], "eomgen.numeric.poles_zeros"),
    **dict.fromkeys(
        ["asymptotes", "Asymptotes", "BreakFrequency", "Segment"], "eomgen.numeric.asymptotic"
    ),
    **dict.fromkeys(["to_control", "to_scipy"], "eomgen.numeric.interop"),
    # the other numeric modules' entry points (simulation, observations, identification)
    **dict.fromkeys(["simulate"], "eomgen.numeric.hybrid"),  # friction, stops: their modes
    **dict.fromkeys(["engaged_at_end"], "eomgen.numeric.simulate"),
    **dict.fromkeys(["observe", "Behaviour"], "eomgen.numeric.observe"),
    **dict.fromkeys(["ElementValues", "behaviour_of", "element_values"], "eomgen.numeric.elements"),
    **dict.fromkeys(["Fit", "fit_frequency_response", "fit_response"], "eomgen.numeric.identify"),
    # large models: sparse binding, their lowest modes, the budget of dense steps
    **dict.fromkeys(["SparseLinearModel", "bind_sparse"], "eomgen.numeric.sparse_bind"),
    **dict.fromkeys(["LowestModes", "lowest_modes"], "eomgen.numeric.sparse_modes"),
    **dict.fromkeys(["DenseBudgetError"], "eomgen.numeric.dense_cost"),
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        msg = f"module 'eomgen.numeric' has no attribute {name!r}"
        raise AttributeError(msg)
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])


if TYPE_CHECKING:  # pragma: no cover - for type checkers and IDEs only
    # the lazy names, as type checkers see them (`name as name`: an explicit re-export)
    from eomgen.numeric.asymptotic import Asymptotes as Asymptotes
    from eomgen.numeric.asymptotic import BreakFrequency as BreakFrequency
    from eomgen.numeric.asymptotic import Segment as Segment
    from eomgen.numeric.asymptotic import asymptotes as asymptotes
    from eomgen.numeric.bind import parameter_values as parameter_values
    from eomgen.numeric.bound import BoundEOM as BoundEOM
    from eomgen.numeric.bound import BoundLinearModel as BoundLinearModel
    from eomgen.numeric.bound import BoundStateSpace as BoundStateSpace
    from eomgen.numeric.bound import BoundTransferFunction as BoundTransferFunction
    from eomgen.numeric.dense_cost import DenseBudgetError as DenseBudgetError
    from eomgen.numeric.elements import ElementValues as ElementValues
    from eomgen.numeric.elements import behaviour_of as behaviour_of
    from eomgen.numeric.elements import element_values as element_values
    from eomgen.numeric.figures import critical_damping as critical_damping
    from eomgen.numeric.figures import damped_frequency as damped_frequency
    from eomgen.numeric.figures import damping_ratio as damping_ratio
    from eomgen.numeric.figures import decay_rate as decay_rate
    from eomgen.numeric.figures import modes as modes
    from eomgen.numeric.figures import natural_frequency as natural_frequency
    from eomgen.numeric.figures import step_info as step_info
    from eomgen.numeric.figures import time_constant as time_constant
    from eomgen.numeric.frequency import Extremum as Extremum
    from eomgen.numeric.frequency import Peaks as Peaks
    from eomgen.numeric.frequency import amplitude_ratio as amplitude_ratio
    from eomgen.numeric.frequency import frequency_response as frequency_response
    from eomgen.numeric.frequency import low_frequency_limit as low_frequency_limit
    from eomgen.numeric.frequency import magnitude_phase as magnitude_phase
    from eomgen.numeric.frequency import peaks as peaks
    from eomgen.numeric.frequency import steady_state_sinusoid as steady_state_sinusoid
    from eomgen.numeric.identify import Fit as Fit
    from eomgen.numeric.identify import fit_frequency_response as fit_frequency_response
    from eomgen.numeric.identify import fit_response as fit_response
    from eomgen.numeric.interop import to_control as to_control
    from eomgen.numeric.interop import to_scipy as to_scipy
    from eomgen.numeric.observe import Behaviour as Behaviour
    from eomgen.numeric.poles_zeros import dc_gain as dc_gain
    from eomgen.numeric.poles_zeros import poles as poles
    from eomgen.numeric.poles_zeros import zeros as zeros
    from eomgen.numeric.response import Piecewise as Piecewise
    from eomgen.numeric.response import forced_response as forced_response
    from eomgen.numeric.response import impulse_response as impulse_response
    from eomgen.numeric.response import initial_response as initial_response
    from eomgen.numeric.response import step_response as step_response
    from eomgen.numeric.results import Event as Event
    from eomgen.numeric.results import FrequencyResponse as FrequencyResponse
    from eomgen.numeric.results import MagnitudePhase as MagnitudePhase
    from eomgen.numeric.results import Modes as Modes
    from eomgen.numeric.results import Simulation as Simulation
    from eomgen.numeric.results import Sinusoid as Sinusoid
    from eomgen.numeric.results import StepInfo as StepInfo
    from eomgen.numeric.results import TimeResponse as TimeResponse
    from eomgen.numeric.simulate import engaged_at_end as engaged_at_end
    from eomgen.numeric.sparse_bind import SparseLinearModel as SparseLinearModel
    from eomgen.numeric.sparse_bind import bind_sparse as bind_sparse
    from eomgen.numeric.sparse_modes import LowestModes as LowestModes
    from eomgen.numeric.sparse_modes import lowest_modes as lowest_modes
    from eomgen.numeric.units import UNITS as UNITS
    from eomgen.numeric.units import unit_of_quantity as unit_of_quantity
