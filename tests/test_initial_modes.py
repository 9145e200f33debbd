"""The event log opens with the mode of every friction element, stop and backlash at t = 0.

A user reading a clutch engagement's log must see that it starts slipping and when it
locks. Every expected value is worked here by hand (lock-up time, stick torque, the
weight on a floor, free-fall times), never taken from eomgen's output.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import eomgen as eg

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ROOT / "systems"

# clutch_engagement.toml: J1 = 0.5, J2 = 1.5 kg m^2, T_k = 20, T_s = 25 N m
J1, J2, CK, CS = 0.5, 1.5, 20.0, 25.0
# flywheel_brake.toml: J = 2, N = 500, r = 0.15, mu_k = 0.3, mu_s = 0.4
J, T_K, T_S = 2.0, 0.3 * 500 * 0.15, 0.4 * 500 * 0.15  # 22.5 and 30 N m
# bouncing_ball.toml: m = 0.1 kg, e = 0.8, g = 9.81
M_BALL, E_BALL, G = 0.1, 0.8, 9.81


def _switches(sim: eg.numeric.results.Simulation) -> list[tuple[str, float, str]]:  # type: ignore[name-defined]
    return [(e.kind, e.time, e.element) for e in sim.events if e.kind != "turning point"]


def _initial(sim: eg.numeric.results.Simulation) -> dict[str, str]:  # type: ignore[name-defined]
    return {e.element: e.detail for e in sim.events if e.kind == "initial"}


def test_a_clutch_slipping_at_t0_logs_its_slip_then_its_lock_up() -> None:
    # Two inertias through a slipping clutch: the clutch torque T_k decelerates J1 and
    # accelerates J2, so the speed difference closes at T_k (1/J1 + 1/J2) and vanishes at
    # t = J1 J2 dw / ((J1 + J2) T_k).
    dw = 100.0
    t_lock = J1 * J2 * dw / ((J1 + J2) * CK)
    assert t_lock == pytest.approx(1.875)
    clutch = eg.load(SYSTEMS / "clutch_engagement.toml")
    sim = eg.simulate(clutch, 3.0, x0={"velocity(theta_1)": dw})
    log = _switches(sim)
    assert [(k, el) for k, _, el in log] == [("initial", "clutch"), ("stick", "clutch")]
    assert log[0][1] == 0.0
    assert log[1][1] == pytest.approx(t_lock, rel=1e-9)
    # e' = theta_2' - theta_1' = -dw: slipping backwards, with the torque T_k
    assert _initial(sim)["clutch"] == (
        f"slipping, relative velocity {-dw:g} rad/s, slip torque T_k = {CK:g} N·m"
    )
    mode = sim.x[sim.state_labels.index("mode(clutch)")]
    assert mode[0] == -1
    assert sim.events[0].kind == "initial"  # first in the log, before anything else


def test_a_brake_holding_at_t0_logs_its_stick_torque() -> None:
    brake = eg.load(SYSTEMS / "flywheel_brake.toml")
    sim = eg.simulate(brake, 1.0, inputs={"T": 25.0})
    # at rest the brake carries the whole shaft torque, against it: tension -25 N m
    assert _initial(sim) == {"brake": f"sticking: stick torque -25 N·m within T_s = {T_S:g} N·m"}
    assert [k for k, _, _ in _switches(sim)] == ["initial"]


def test_a_brake_overloaded_at_t0_slips_from_rest_with_no_later_slip_event() -> None:
    brake = eg.load(SYSTEMS / "flywheel_brake.toml")
    sim = eg.simulate(brake, 1.0, inputs={"T": 40.0})  # above T_s = 30
    assert _initial(sim) == {
        "brake": f"slipping from rest: the stick torque -40 N·m exceeds T_s = {T_S:g} N·m"
    }
    assert [k for k, _, _ in _switches(sim)] == ["initial"]
    # slipping from rest: J w' = T - T_k, so w(1 s) = (40 - 22.5) / 2
    w = sim.x[sim.state_labels.index("velocity(theta)")]
    assert w[-1] == pytest.approx((40.0 - T_K) * 1.0 / J, rel=1e-9)


def test_a_ball_above_the_floor_at_rest_on_it_and_struck_at_t0() -> None:
    ball = eg.load(SYSTEMS / "bouncing_ball.toml")
    high = eg.simulate(ball, 0.5, x0={"y": 1.0})
    assert _initial(high) == {"floor": "open, 1 m from its seat"}
    assert _switches(high)[1][:1] == ("impact",)
    assert _switches(high)[1][1] == pytest.approx(math.sqrt(2 * 1.0 / G), rel=1e-9)
    resting = eg.simulate(ball, 0.5)
    assert _initial(resting) == {"floor": f"resting on it, pressed with {M_BALL * G:g} N"}
    assert [k for k, _, _ in _switches(resting)] == ["initial"]
    # on the floor moving down at 2 m/s: the state given, then the impact at t = 0 (the
    # rebound at e * 2 m/s), and the apex after e * 2 / g
    struck = eg.simulate(ball, 0.5, x0={"velocity(y)": -2.0})
    log = _switches(struck)
    assert log[:2] == [("initial", 0.0, "floor"), ("impact", 0.0, "floor")]
    assert _initial(struck) == {"floor": "touching, closing at 2 m/s: an impact at t = 0"}
    top = next(e.time for e in struck.events if e.kind == "turning point")
    assert top == pytest.approx(E_BALL * 2.0 / G, rel=1e-9)


def test_a_rigid_backlash_in_its_band_and_struck_at_its_edge() -> None:
    drive = eg.load(SYSTEMS / "backlash_drive.toml")
    b = math.radians(2.0)
    mid = eg.simulate(drive, 0.01, inputs={"omega_m": 10.0})
    assert _initial(mid) == {
        "play": f"in the band, no torque (twist 0 rad, edges at ±{b / 2:.6g} rad)"
    }
    assert _switches(mid)[1][:1] == ("impact",)
    assert _switches(mid)[1][1] == pytest.approx(b / 2 / 10.0, rel=1e-9)
    # a pinion at the lower edge (twist -b/2) as the motor turns on: struck at once, and
    # without restitution the teeth then drive (rest)
    pinion = eg.System(
        "pinion",
        (
            eg.Motion("omega_m", at="theta_m", kind="velocity"),
            eg.Backlash("play", between=("theta_m", "theta_p"), band=b),
            eg.Inertia("J", at="theta_p"),
        ),
    )
    edge = eg.simulate(
        pinion, 0.01, values={"J": 0.01}, inputs={"omega_m": 10.0}, x0={"theta_p": -b / 2}
    )
    assert _switches(edge)[:3] == [
        ("initial", 0.0, "play"),
        ("impact", 0.0, "play"),
        ("rest", 0.0, "play"),
    ]
    assert _initial(edge)["play"].startswith("closing at the − edge at 10 rad/s")


def test_a_compliant_backlash_logs_band_or_mesh() -> None:
    play = eg.System(
        "play",
        (
            eg.Motion("omega_m", at="theta_m", kind="velocity"),
            eg.Backlash("mesh", between=("theta_m", "theta_p"), band="b", k="k"),
            eg.Inertia("J", at="theta_p"),
        ),
    )
    values = {"J": 0.01, "k": 400.0, "b": 0.04}
    free = eg.simulate(play, 0.01, values=values, x0={"theta_p": 0.01})
    assert _initial(free) == {"mesh": "in the band, no torque (twist 0.01 rad, edges at ±0.02 rad)"}
    meshed = eg.simulate(play, 0.01, values=values, x0={"theta_p": 0.03})
    assert _initial(meshed) == {"mesh": "in mesh (twist 0.03 rad, edges at ±0.02 rad)"}


def test_every_mode_element_has_one_initial_entry_first() -> None:
    # a block sliding on a floor into a stop: one entry each, before any change
    system = eg.System(
        "slide",
        (
            eg.Mass("m", at="x"),
            eg.Friction("f", between=("x", eg.GROUND), mu_k=0.2, normal=1),
            eg.Stop("wall", between=("x", eg.GROUND), gap=0.5, restitution=0.5),
        ),
    )
    sim = eg.simulate(system, 1.0, values={"m": 1}, x0={"velocity(x)": 2.0})
    first = [e.kind for e in sim.events][:2]
    assert first == ["initial", "initial"]
    assert sorted(_initial(sim)) == ["f", "wall"]
    assert _initial(sim)["wall"] == "open, 0.5 m from its seat"
    # sliding at 2 m/s against mu_k N = 0.2 N: it reaches the wall 0.5 m away when
    # 2 t - 0.1 t^2 = 0.5
    hit = next(e.time for e in sim.events if e.kind == "impact")
    assert hit == pytest.approx((2.0 - math.sqrt(4.0 - 0.2)) / 0.2, rel=1e-9)
    assert np.all(np.diff([e.time for e in sim.events]) >= 0)


def test_the_cli_table_shows_the_initial_mode() -> None:
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "eomgen",
            "simulate",
            "clutch_engagement",
            "--initial",
            "velocity(theta_1)=100",
            "--t-final",
            "3",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    rows = [line.split() for line in run.stdout.splitlines() if "clutch " in line]
    assert [r[:3] for r in rows] == [["0", "initial", "clutch"], ["1.875", "stick", "clutch"]]
