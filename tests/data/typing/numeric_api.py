"""What a type checker sees of the public numeric API (checked by mypy in tests/test_typing.py).

Each ``assert_type`` is checked statically by mypy and, run as a script, at run time:
the types are the values' real classes.
"""

from __future__ import annotations

from typing import assert_type

import numpy as np
import sympy as sp

import eomgen as eg
import eomgen.numeric as num

car = eg.System(
    "car",
    (
        eg.Mass("m", at="z"),
        eg.Spring("k", between=("z", eg.GROUND)),
        eg.Damper("c", between=("z", eg.GROUND)),
        eg.Force("F", at="z"),
    ),
)
values = {"m": 500.0, "k": 5e4, "c": 2e3}
lin = eg.linearize(eg.derive(car).eom)
H = eg.transfer(lin, "F", "z")
ss = eg.state_space(lin, outputs=["z"])

Hn = assert_type(eg.bind(H, values), num.BoundTransferFunction)
ssn = assert_type(eg.bind(ss, values), num.BoundStateSpace)
linn = assert_type(eg.bind(lin, values), num.BoundLinearModel)
assert_type(eg.bind(eg.derive(car).eom, values), num.BoundEOM)
assert_type(eg.bind(Hn, k=6e4), num.BoundTransferFunction)  # bound again

assert_type(eg.poles(Hn), np.ndarray)
assert_type(eg.poles(H), list[sp.Expr])
assert_type(eg.dc_gain(Hn), float)
assert_type(eg.dc_gain(ssn), np.ndarray)
assert_type(eg.natural_frequency(Hn), float)
assert_type(eg.natural_frequency(H), sp.Expr)
assert_type(eg.damping_ratio(linn), float)
assert_type(eg.step_response(Hn), num.TimeResponse)
assert_type(eg.forced_response(ssn, num.Piecewise([(0.0, 1.0)])), num.TimeResponse)
assert_type(eg.frequency_response(Hn, np.geomspace(1, 100, 5)), num.FrequencyResponse)
assert_type(eg.step_info(Hn), num.StepInfo)
assert_type(eg.modes(linn), num.Modes)
assert_type(num.amplitude_ratio(Hn, 10.0), float)
assert_type(eg.simulate(car, 1.0, values=values), num.Simulation)

for value, kind in [
    (Hn, num.BoundTransferFunction),
    (ssn, num.BoundStateSpace),
    (linn, num.BoundLinearModel),
    (eg.poles(Hn), np.ndarray),
    (eg.dc_gain(Hn), float),
    (eg.natural_frequency(Hn), float),
    (eg.natural_frequency(H), sp.Expr),
    (num.amplitude_ratio(Hn, 10.0), float),
]:
    assert isinstance(value, kind), (value, kind)
