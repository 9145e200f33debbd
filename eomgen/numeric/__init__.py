"""The numeric layer: bind parameter values, then responses, frequency responses and figures.

The modules form a one-way chain (an import-linter ``layers`` contract in
``pyproject.toml``; ``docs/engine.md`` draws it): array kernels (``lti``,
``hold``, ``polynomials``, ``roundoff``, ``substitute``, ``units``) -> the bound
models (``bound``) -> the results (``results``) -> binding (``bind``) -> the
algorithms (``response``, then ``poles_zeros`` and ``asymptotic``, then
``frequency``, ``figures``, ``simulate``, ``observe``, then identification) ->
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
from typing import Any

from eomgen.numeric.bind import bind as bind
from eomgen.numeric.observe import observe as observe
from eomgen.numeric.simulate import simulate as simulate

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
    **dict.fromkeys(["simulate", "engaged_at_end"], "eomgen.numeric.simulate"),
    **dict.fromkeys(["observe", "Behaviour"], "eomgen.numeric.observe"),
    **dict.fromkeys(["ElementValues", "behaviour_of", "element_values"], "eomgen.numeric.elements"),
    **dict.fromkeys(["Fit", "fit_frequency_response", "fit_response"], "eomgen.numeric.identify"),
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
