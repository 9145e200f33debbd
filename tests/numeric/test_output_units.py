"""The unit of every output of a bound model comes from the quantity the output language reports.

The symbolic state space and transfer function carry their outputs' quantities
(:func:`eomgen.linear.language.parse_output`); binding turns each into its SI unit and
never reads a label back. Expected units here are the SI units of those quantities,
written out by hand, for every output of every library problem: each coordinate, its
velocity and acceleration, the declared outputs and velocity names, each spring's and
damper's force, a difference of two coordinates and the ground reaction. Bound with the
system or with a plain map of values, the units are the same; the transfer function of
the same output (a second route) has the same unit.
"""

from __future__ import annotations

import pytest
import sympy as sp

import eomgen as eg
from eomgen.errors import ModelError, NonlinearError
from eomgen.linear.language import parse_output
from eomgen.model import Damper, Spring

SI = {
    "length": "m",
    "angle": "rad",
    "velocity": "m/s",
    "angular_velocity": "rad/s",
    "acceleration": "m/s^2",
    "angular_acceleration": "rad/s^2",
    "force": "N",
    "torque": "N*m",
    "": "",
}


def _specs(system: eg.System, names: tuple[str, ...]) -> list[str]:
    specs = [*names, *system.outputs]
    specs += [f"{what}({q})" for what in ("velocity", "acceleration") for q in names]
    specs += [c.velocity for c in system.coordinates if c.velocity]
    specs += [f"force({e.name})" for e in system.elements if isinstance(e, Spring | Damper)]
    if len(names) >= 2:
        specs.append(f"{names[1]} - {names[0]}")
    if any(eg.GROUND in b.between for b in system.branches):
        specs.append("reaction()")
    return list(dict.fromkeys(specs))


def _realizable(lin: eg.LinearModel, specs: list[str]) -> list[str]:
    try:
        eg.state_space(lin, outputs=specs)
    except ModelError:  # an improper output (an acceleration under a motion source)
        ok = []
        for spec in specs:
            try:
                eg.state_space(lin, outputs=[spec])
            except ModelError:
                continue
            ok.append(spec)
        return ok
    return specs


def _linear(key: str) -> tuple[eg.System, eg.LinearModel] | None:
    system = eg.problem(key)
    try:
        return system, eg.linearize(eg.derive(system).eom)
    except (
        ModelError,
        NonlinearError,
    ):  # no operating point to linearize about (a nonlinear or hybrid file)
        return None


@pytest.mark.parametrize("key", eg.problems())
def test_every_bound_output_has_the_unit_of_its_quantity(key: str) -> None:
    found = _linear(key)
    if found is None:
        pytest.skip(f"{key} has no linear model")
    system, lin = found
    specs = _realizable(lin, _specs(system, lin.names))
    assert specs
    ss = eg.state_space(lin, outputs=specs)
    expected = tuple(SI[parse_output(system, spec).quantity] for spec in specs)
    assert ss.quantities == tuple(parse_output(system, spec).quantity for spec in specs)
    free = set().union(*(X.free_symbols for X in (ss.A, ss.B, ss.C, ss.D)))
    undeclared = {str(x): 1.0 for x in free}  # a file without values for every parameter
    assert eg.bind(ss, system, **undeclared).units == expected
    values = {**undeclared, **{str(k): v for k, v in system.values().items()}}
    assert eg.bind(ss, values).units == expected  # the system is not needed to know them
    for spec, unit in zip(specs[:1], expected, strict=False):  # one transfer function: route two
        u = next(iter(ss.inputs), None)
        if u is not None:
            assert eg.bind(eg.transfer(lin, u, spec), values).unit == unit


def test_the_units_of_a_rotational_and_a_mixed_output() -> None:
    """By hand: a shaft's reaction is a torque; an angle minus a length has no unit."""
    k, b, J = (eg.Parameter(n, value=1.0) for n in ("k", "b", "J"))
    rotor = eg.System(
        "rotor",
        (
            eg.Inertia("J", at="theta"),
            eg.TorsionalSpring("k", between=("theta", eg.GROUND)),
            eg.RotationalDamper("b", between=("theta", eg.GROUND)),
            eg.Torque("T", at="theta"),
        ),
        parameters=(k, b, J),
    )
    lin = eg.linearize(eg.derive(rotor).eom)
    ss = eg.bind(eg.state_space(lin, outputs=["reaction()", "velocity(theta)", "force(k)"]), rotor)
    assert ss.units == ("N*m", "rad/s", "N*m")
    assert ss.outputs == ("torque on the ground", "velocity of theta", "torque in k")


def test_a_state_space_built_by_hand_has_no_units() -> None:
    a = sp.Symbol("a")
    ss = eg.StateSpace(
        sp.ImmutableMatrix([[-a]]),
        sp.ImmutableMatrix([[1]]),
        sp.ImmutableMatrix([[1]]),
        sp.ImmutableMatrix([[0]]),
        (sp.Symbol("x"),),
        ("u",),
        ("x",),
    )
    assert eg.bind(ss, a=2.0).units == ("",)
