"""eg.simulate has one signature: the smooth route's, which the hybrid route shares.

The hybrid route (friction, stops, backlash) takes the smooth route's parameters with
their defaults (declared once, in eomgen.numeric.simulate); these tests check it honours
each option it passes on.
"""

from __future__ import annotations

import inspect

import numpy as np
import pytest

import eomgen as eg
from eomgen.errors import ModelError, SimulationError
from eomgen.numeric import hybrid
from eomgen.numeric.simulate import simulate as smooth_simulate


def _block() -> eg.System:
    return eg.System(
        "block",
        (eg.Mass("m", at="x"), eg.Friction("f", between=("x", eg.GROUND), mu_k=0.5, normal=2)),
    )


def test_one_signature_for_both_routes() -> None:
    assert inspect.signature(eg.simulate) == inspect.signature(smooth_simulate)
    assert eg.simulate is hybrid.simulate


def test_the_hybrid_route_takes_the_options_and_their_defaults() -> None:
    # m v' = -mu_k N from v0 = 2: it stops at m v0 / (mu_k N) = 2 s, at x = v0^2 m / (2 mu_k N) = 2 m
    default = eg.simulate(_block(), 3.0, values={"m": 1}, x0={"velocity(x)": 2})
    grid = np.linspace(0, 3.0, 1001)  # points = 1001 by default
    assert set(grid) <= set(default.t)
    few = eg.simulate(_block(), 3.0, values={"m": 1}, x0={"velocity(x)": 2}, points=7)
    assert set(np.linspace(0, 3.0, 7)) <= set(few.t)
    assert len(few.t) < 20
    assert few.output("x")[-1] == pytest.approx(2.0, rel=1e-9)
    only = eg.simulate(
        _block(), 3.0, values={"m": 1}, x0={"velocity(x)": 2}, outputs=["velocity(x)"]
    )
    assert only.labels == ("velocity(x)",)
    with pytest.raises(SimulationError, match="more than 1 mode switches"):
        eg.simulate(_block(), 3.0, values={"m": 1}, x0={"velocity(x)": 2}, max_switches=1)
    with pytest.raises(ModelError, match="t_final must be a finite time"):
        eg.simulate(_block(), -1.0, values={"m": 1})
    with pytest.raises(TypeError, match=r"simulate\(\) got an unexpected keyword argument 'rtl'"):
        eg.simulate(_block(), 1.0, rtl=1e-6)
