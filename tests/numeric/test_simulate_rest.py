"""One-sided elements at rest, and true chattering, against hand solutions.

A contact at zero stretch is decided as event-driven simulators do: by the sign of
the stretch rate, and at zero rate by the stretch acceleration of the free motion
(the force the element would carry). At rest with nothing pressing, it keeps its
state and no event is reported; a run that keeps switching is stopped at the switch
limit with a :class:`eomgen.SimulationError`, never returned as a result.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.numeric.simulate import engaged_at_end, simulate

ROOT = Path(__file__).resolve().parents[2]
G0 = 9.80665
g = sp.Symbol("g", positive=True)
SWITCHES = {"open", "close", "slack", "taut"}


def pad(gap: str | int = 0, c: str | int = 0, force: bool = False) -> eg.System:
    """A mass above a pad (x down, gravity along +x), closing when x reaches the gap."""
    elements = [eg.Mass("m", at="x"), eg.Contact("pad", between=("x", eg.GROUND), gap=gap, c=c)]
    if force:
        elements.append(eg.Force("F", at="x"))
    return eg.System(
        "pad",
        tuple(elements),
        coordinates=(eg.Coordinate("x", positive="down", gravity=1),),
        gravity=g,
    )


def test_fender_411_without_initial_velocity_stays_at_rest():
    # x = 0, x' = 0 at first contact and no force along x: nothing moves, nothing switches
    sim = simulate(
        eg.load(ROOT / "systems" / "4.11_fender.toml"), 2.0, outputs=["x", "force(fender)"]
    )
    assert sim.events == ()
    assert np.all(sim.output("x") == 0.0)
    assert np.all(sim.output("force(fender)") == 0.0)
    assert sim.t[-1] == 2.0
    assert not engaged_at_end(sim, "fender")


def test_pad_pressed_by_gravity_engages_at_once_without_an_event():
    # m x'' = m g - k x - c x' from rest at x = 0 with c = 2 sqrt(k m) (critical):
    # x = d (1 - (1 + w t) e^{-w t}), d = m g / k, w = sqrt(k / m); x' > 0 for t > 0, so it stays closed
    m, k = 2.0, 800.0
    w, d = math.sqrt(k / m), m * G0 / k
    sim = simulate(
        pad(c="c"),
        1.0,
        values={"m": m, "pad": k, "c": 2 * math.sqrt(k * m), "g": G0},
        outputs=["x"],
    )
    assert not [e for e in sim.events if e.kind in SWITCHES]
    t = sim.t
    assert sim.output("x") == pytest.approx(d * (1 - (1 + w * t) * np.exp(-w * t)), abs=1e-10)
    assert engaged_at_end(sim, "pad")


def test_pad_at_rest_pulled_away_stays_open():
    # gravity g down and an upward force 3 m g: x'' = -2 g, x = -g t^2, the pad never carries a force
    m = 1.5
    sim = simulate(
        pad(force=True),
        0.5,
        values={"m": m, "pad": 1e4, "g": G0},
        inputs={"F": -3 * m * G0},
        outputs=["x", "force(pad)"],
    )
    assert not [e for e in sim.events if e.kind in SWITCHES]
    assert sim.output("x") == pytest.approx(-G0 * sim.t**2, rel=1e-9, abs=1e-12)
    assert np.all(sim.output("force(pad)") == 0.0)
    assert not engaged_at_end(sim, "pad")


def test_elastic_bouncing_chatters_until_the_switch_limit():
    # a mass dropped h = 1 um onto an undamped pad bounces for ever (no loss): each cycle is a
    # flight 2 sqrt(2h/g) and a contact of 2 (pi - atan(v1 / (w delta))) / w, with v1 = sqrt(2 g h)
    h, m, k = 1e-6, 1.0, 1e6
    with pytest.raises(eg.SimulationError) as caught:
        simulate(pad(gap="h"), 10.0, values={"m": m, "pad": k, "h": h, "g": G0}, max_switches=21)
    err = caught.value
    message = str(err)
    assert "\n" not in message
    assert "stopped at t =" in message
    assert "pad" in message
    assert "chattering" in message
    sim = err.simulation
    assert sim.events[-1].kind == "stopped"
    closes = [e.time for e in sim.events if e.kind == "close"]
    opens = [e.time for e in sim.events if e.kind == "open"]
    t1, w, v1, delta = math.sqrt(2 * h / G0), math.sqrt(k / m), math.sqrt(2 * G0 * h), m * G0 / k
    inside = 2 * (math.pi - math.atan(v1 / (w * delta))) / w
    cycle = 2 * t1 + inside
    assert closes[0] == pytest.approx(t1, rel=1e-8)
    assert np.diff(closes) == pytest.approx(cycle, rel=1e-6)
    assert np.array(opens) - np.array(closes[: len(opens)]) == pytest.approx(inside, rel=1e-6)
    assert len(closes) + len(opens) == 21  # each of the 21 segments ends at a switch
    assert sim.t[-1] == pytest.approx(closes[-1])  # stopped there, short of t_final
