"""Studies over populations of parameter sets: sweeps, metric kernels, sensitivities and tolerances.

A layer of its own between :mod:`eomgen.present` and :mod:`eomgen.numeric`:
studies are over populations of parameter sets, have their own optional
dependencies (xarray, pandas, Dask), and keep the numeric layer about one
bound model. Names load on first use (PEP 562), except :func:`sweep`, imported
here so that the submodule of the same name cannot shadow the function.

Examples
--------
>>> import numpy as np
>>> import eomgen as eg
>>> r = eg.sweep(eg.problem("4.9"), eg.grid(c=[1e3, 2e3], k=[5e4]), ["zeta"])
>>> r["zeta"].shape, r.dims
((2, 1, 1), ('c', 'k'))
"""

from __future__ import annotations

import importlib
from typing import Any

from eomgen.study.sweep import sweep as sweep

# public name -> module that defines it (one registry)
_EXPORTS: dict[str, str] = {
    **dict.fromkeys(["sweep", "grid", "Grid", "span", "Span"], "eomgen.study.sweep"),
    **dict.fromkeys(["metric_kernel", "Kernel", "METRICS"], "eomgen.study.kernels"),
    **dict.fromkeys(["SweepResult"], "eomgen.study.results"),
    **dict.fromkeys(["prepare", "StudyModel"], "eomgen.study.model"),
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
        msg = f"module 'eomgen.study' has no attribute {name!r}"
        raise AttributeError(msg)
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
