"""Simulations with events against hand solutions (4.2 bungee, 4.11 fender, 4.12 rotor, 4.10 disk).

Every expected number below is worked by hand in the comments (energy balance,
closed-form solutions of the linear phases), never taken from eomgen's output.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.numeric.simulate import engaged_at_end, simulate

G0 = 9.80665
FT = 0.3048
LBF = 4.4482216152605
g = sp.Symbol("g", positive=True)

# 4.2: W = 150 lbf, slack length L = 100 ft, rest point B at 120 ft => static stretch 20 ft, k = W/20 ft.
W = 150 * LBF
M_JUMPER = W / G0
L_CORD = 100 * FT
K_CORD = W / (20 * FT)


def bungee(c: bool = False) -> eg.System:
    cord = eg.Cord("bungee", between=(eg.GROUND, "y"), slack_length="L", c="c" if c else 0)
    return eg.System(
        "bungee",
        (eg.Mass("m", at="y"), cord),
        coordinates=(eg.Coordinate("y", positive="down from the tower", gravity=1),),
        gravity=g,
    )


def hand_jump(L: float) -> tuple[float, float, float, float]:
    """Low point, max upward acceleration, time taut and time at the low point (undamped)."""
    # energy: W (L + d) = k d^2 / 2  =>  d = (W + sqrt(W^2 + 2 k W L)) / k
    d = (W + math.sqrt(W * W + 2 * K_CORD * W * L)) / K_CORD
    up = K_CORD * d / M_JUMPER - G0  # at A the cord pulls k d up, gravity g down
    t1 = math.sqrt(2 * L / G0)  # free fall through the slack length
    v1 = math.sqrt(2 * G0 * L)
    w = math.sqrt(K_CORD / M_JUMPER)
    delta = W / K_CORD
    # taut phase about the rest point: y - (L + delta) = -delta cos(w s) + v1/w sin(w s); rate zero at
    # tan(w s) = -v1/(w delta), the first root is pi - atan(v1/(w delta))
    tA = t1 + (math.pi - math.atan(v1 / (w * delta))) / w
    return L + d, up, t1, tA


@pytest.mark.parametrize("L", [L_CORD, 2 * L_CORD], ids=["A", "A_prime"])
def test_bungee_low_point_and_accelerations(L):
    sim = simulate(
        bungee(),
        8.0,
        values={"m": M_JUMPER, "bungee": K_CORD, "L": L, "g": G0},
        outputs=["y", "acceleration(y)", "force(bungee)"],
    )
    low, up, t1, tA = hand_jump(L)
    assert (sim.events[0].kind, sim.events[0].element) == ("taut", "bungee")
    assert sim.events[0].time == pytest.approx(t1, rel=1e-9)
    turning = [e for e in sim.events if e.kind == "turning point"]
    assert turning[0].time == pytest.approx(tA, rel=1e-9)
    assert "maximum of y" in turning[0].detail
    y = sim.output("y")
    assert y.max() == pytest.approx(low, rel=1e-9)
    acc = sim.output("acceleration(y)")
    assert acc.max() == pytest.approx(G0, rel=1e-12)  # free fall: the maximum downward acceleration
    assert -acc.min() == pytest.approx(up, rel=1e-9)  # at A
    assert [e.kind for e in sim.events if e.kind != "turning point"][:2] == ["taut", "slack"]
    force = sim.output("force(bungee)")
    assert np.all(force >= -1e-6)  # a cord never pushes
    assert force[sim.t < t1 * 0.999] == pytest.approx(0.0)
    assert sim.units == ("m", "m/s^2", "N")


def test_bungee_numbers_in_feet():
    low_a, up_a, _, _ = hand_jump(L_CORD)
    low_b, up_b, _, _ = hand_jump(2 * L_CORD)
    assert low_a / FT == pytest.approx(100 + 20 + math.sqrt(4400), rel=1e-12)  # 186.3 ft
    assert low_b / FT == pytest.approx(200 + 20 + math.sqrt(8400), rel=1e-12)  # 311.7 ft
    assert up_a / G0 == pytest.approx((20 + math.sqrt(4400)) / 20 - 1, rel=1e-12)  # 3.32 g
    assert up_b / G0 > up_a / G0  # the longer cord gives the harder pull at the bottom


@pytest.mark.parametrize(
    ("L", "rest"), [(L_CORD, 120 * FT), (2 * L_CORD, 220 * FT)], ids=["B", "B_prime"]
)
def test_bungee_comes_to_rest_at_B(L, rest):
    c = 0.3 * 2 * math.sqrt(K_CORD * M_JUMPER)  # some damping in the cord
    sim = simulate(
        bungee(c=True),
        60.0,
        values={"m": M_JUMPER, "bungee": K_CORD, "L": L, "g": G0, "c": c},
        outputs=["y"],
    )
    assert sim.output("y")[-1] == pytest.approx(rest, rel=1e-6)  # B = L + W/k
    assert engaged_at_end(sim, "bungee")


# 4.11: W = 2000 lbf at 10 mph; an undamped fender would deflect 6 in: m v^2 / 2 = k d^2 / 2.
M_CAR = 2000 * LBF / G0
V0 = 10 * 0.44704
D_MAX = 6 * 0.0254
K_FENDER = M_CAR * V0**2 / D_MAX**2
WN = math.sqrt(K_FENDER / M_CAR)


def fender() -> eg.System:
    return eg.System(
        "fender",
        (eg.Mass("m", at="x"), eg.Contact("fender", between=("x", eg.GROUND), c="c")),
        coordinates=(eg.Coordinate("x", positive="toward the barrier"),),
    )


def hand_exit(zeta: float) -> tuple[float, float]:
    """Time the contact opens (k x + c x' = 0) and the exit velocity, from x(0) = 0, x'(0) = v."""
    if zeta == 1:  # x = v t e^{-wt}; P = m v w e^{-wt} (2 - w t)
        return 2 / WN, -V0 * math.exp(-2)
    wd, sig = WN * math.sqrt(1 - zeta**2), zeta * WN
    # x = v/wd e^{-sig t} sin(wd t); P = 0 <=> (1 - 2 zeta^2) sin + 2 zeta sqrt(1 - zeta^2) cos = 0
    t_open = (math.pi - math.atan2(2 * zeta * math.sqrt(1 - zeta**2), 1 - 2 * zeta**2)) / wd
    v_exit = (
        V0
        / wd
        * math.exp(-sig * t_open)
        * (wd * math.cos(wd * t_open) - sig * math.sin(wd * t_open))
    )
    return t_open, v_exit


def test_fender_undamped_stiffness_and_peak_deceleration():
    sim = simulate(
        fender(),
        0.2,
        values={"m": M_CAR, "fender": K_FENDER, "c": 0.0},
        x0={"velocity(x)": V0},
        outputs=["x", "acceleration(x)"],
    )
    # in US units: (2000/32.174 slug) (14.667 ft/s)^2 / (0.5 ft)^2 = 53 490 lbf/ft = 4457 lbf/in
    k_us = K_FENDER / (LBF / 0.0254)
    assert k_us == pytest.approx(2000 / 32.174 * (44 / 3) ** 2 / 0.5**2 / 12, rel=1e-4)
    assert sim.output("x").max() == pytest.approx(D_MAX, rel=1e-9)
    assert -sim.output("acceleration(x)").min() == pytest.approx(V0 * WN, rel=1e-9)  # v sqrt(k/m)
    opened = [e for e in sim.events if e.kind == "open"]
    assert opened[0].time == pytest.approx(math.pi / WN, rel=1e-9)  # half a period


@pytest.mark.parametrize("zeta", [0.25, 0.5, 0.75, 1.0])
def test_fender_with_dampers_opens_when_the_force_reaches_zero(zeta):
    c = 2 * zeta * math.sqrt(K_FENDER * M_CAR)
    sim = simulate(
        fender(),
        0.3,
        values={"m": M_CAR, "fender": K_FENDER, "c": c},
        x0={"velocity(x)": V0},
        outputs=["x", "velocity(x)", "acceleration(x)", "force(fender)", "reaction()"],
    )
    t_open, v_exit = hand_exit(zeta)
    opened = [e for e in sim.events if e.kind == "open"]
    assert len(opened) == 1
    assert opened[0].time == pytest.approx(t_open, rel=1e-9)
    assert sim.output("velocity(x)")[-1] == pytest.approx(v_exit, rel=1e-9)
    assert not engaged_at_end(
        sim, "fender"
    )  # 4.11(g): the vehicle leaves the barrier in every case
    assert not any(e.kind == "close" for e in sim.events)
    # the force on the barrier is the fender's compression, never tensile, zero after the opening
    force = sim.output("force(fender)")
    floor = -1e-6 * force.max()
    assert np.all(force >= floor)
    assert sim.output("reaction()") == pytest.approx(force)
    assert force[sim.t > t_open * 1.0001] == pytest.approx(0.0)
    # peak deceleration: c v / m at first touch when zeta > 1/2 (4.11(h)); the fender is still compressed at the opening
    peak = -sim.output("acceleration(x)").min()
    assert peak >= 2 * zeta * WN * V0 * (1 - 1e-12)
    x_open = np.interp(t_open, sim.t, sim.output("x"))
    assert x_open > 0


def test_fender_bounces_back_into_a_gap_and_closes_again():
    # a mass dropped a height h onto an undamped pad (gap h): it closes at sqrt(2h/g) and leaves at its mirror time
    h, m, k = 1.0, 1.0, 1000.0
    drop = eg.System(
        "drop",
        (eg.Mass("m", at="x"), eg.Contact("pad", between=("x", eg.GROUND), gap="h")),
        coordinates=(eg.Coordinate("x", positive="down", gravity=1),),
        gravity=g,
    )
    sim = simulate(drop, 1.5, values={"m": m, "pad": k, "h": h, "g": G0}, outputs=["x"])
    kinds = [(e.kind, round(e.time, 9)) for e in sim.events if e.kind != "turning point"]
    t1 = math.sqrt(2 * h / G0)
    w = math.sqrt(k / m)
    v1 = math.sqrt(2 * G0 * h)
    delta = m * G0 / k
    # in contact: x - h - delta = -delta cos(w s) + v1/w sin(w s); leaves when x = h again
    s_out = 2 * (math.pi - math.atan(v1 / (w * delta))) / w
    assert kinds[0] == ("close", round(t1, 9))
    assert kinds[1][0] == "open"
    assert kinds[1][1] == pytest.approx(t1 + s_out, rel=1e-9)
    assert kinds[2] == ("close", pytest.approx(t1 + s_out + 2 * t1, rel=1e-9))


@pytest.mark.parametrize(("tau", "speed"), [(1.0, 1.0), (8.0, 2.0), (64.0, 4.0)])
def test_rotor_412_reaches_its_equilibrium_speed(tau, speed):
    a = sp.Symbol("a", positive=True)
    rotor = eg.System(
        "rotor",
        (
            eg.Inertia("I", at="theta"),
            eg.Torque("tau", at="theta"),
            eg.RotationalDamper("C", between=("theta", eg.GROUND), law=a * eg.OMEGA**3),
        ),
        coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),),
    )
    sim = simulate(rotor, 10.0, values={"I": 1.0, "a": 1.0}, inputs={"tau": tau}, outputs=["omega"])
    assert sim.output("omega")[-1] == pytest.approx((tau / 1.0) ** (1 / 3), rel=1e-9)
    assert sim.units == ("rad/s",)
    assert not [e for e in sim.events if e.kind != "turning point"]


def test_disk_spin_up_and_down_410_piecewise_torque():
    J, b, tau, t1 = 1e-3, 2e-3, 0.5, 3.0  # b = J / (0.5 s)
    disk = eg.System(
        "disk",
        (
            eg.Inertia("J", at="theta"),
            eg.Torque("tau", at="theta"),
            eg.RotationalDamper("b", between=("theta", eg.GROUND)),
        ),
        coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),),
    )
    sim = simulate(
        disk,
        6.0,
        values={"J": J, "b": b},
        inputs={"tau": [(0.0, tau), (t1, 0.0)]},
        outputs=["omega"],
        points=601,
    )
    w = sim.output("omega")
    up = tau / b * (1 - np.exp(-sim.t * b / J))
    w1 = tau / b * (1 - math.exp(-t1 * b / J))
    down = w1 * np.exp(-(sim.t - t1) * b / J)
    expected = np.where(sim.t <= t1, up, down)
    before = sim.t < t1
    assert w[before] == pytest.approx(expected[before], rel=1e-8, abs=1e-8)
    assert w[sim.t > t1] == pytest.approx(expected[sim.t > t1], rel=1e-8, abs=1e-8)


def test_massless_node_and_velocity_input():
    # a force on a massless node held by a spring and a damper: y = F/k (1 - e^{-k t / c})
    s1 = eg.System(
        "kelvin",
        (
            eg.Spring("k", between=("y", eg.GROUND)),
            eg.Damper("c", between=("y", eg.GROUND)),
            eg.Force("F", at="y"),
        ),
    )
    sim = simulate(
        s1, 2.0, values={"k": 4.0, "c": 2.0}, inputs={"F": 8.0}, outputs=["y", "velocity(y)"]
    )
    assert sim.output("y") == pytest.approx(2 * (1 - np.exp(-2 * sim.t)), abs=1e-9)
    assert sim.output("velocity(y)") == pytest.approx(4 * np.exp(-2 * sim.t), abs=1e-7)
    # an angular-velocity source drives J through C1; C2 to ground: w = C1 W/(C1+C2) (1 - e^{-(C1+C2) t/J})
    s2 = eg.System(
        "drive",
        (
            eg.Motion("Omega", at="shaft", kind="velocity"),
            eg.Inertia("J", at="theta"),
            eg.RotationalDamper("C1", between=("shaft", "theta")),
            eg.RotationalDamper("C2", between=("theta", eg.GROUND)),
        ),
    )
    sim = simulate(
        s2,
        1.0,
        values={"J": 0.5, "C1": 1.0, "C2": 1.0},
        inputs={"Omega": 10.0},
        outputs=["velocity(theta)", "shaft"],
    )
    assert sim.output("velocity(theta)") == pytest.approx(5 * (1 - np.exp(-4 * sim.t)), abs=1e-8)
    assert sim.output("shaft") == pytest.approx(10 * sim.t, abs=1e-8)
    assert "shaft" in sim.state_labels


def test_inputs_as_expression_and_callable_agree():
    sdof = eg.System(
        "sdof",
        (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)), eg.Force("F", at="x")),
    )
    vals = {"m": 1.0, "k": 4.0}
    a = simulate(sdof, 3.0, values=vals, inputs={"F": sp.sin(eg.t)}, outputs=["x"])
    b = simulate(sdof, 3.0, values=vals, inputs={"F": math.sin}, outputs=["x"])
    # x'' + 4 x = sin t from rest: x = (sin t - sin(2t)/2) / 3
    assert a.output("x") == pytest.approx((np.sin(a.t) - np.sin(2 * a.t) / 2) / 3, abs=1e-9)
    assert b.output("x") == pytest.approx(a.output("x"), abs=1e-9)


def test_errors_name_what_is_wrong():
    with pytest.raises(eg.UnboundParameterError, match="bungee"):
        simulate(bungee(), 1.0, values={"m": 1.0, "L": 1.0, "g": G0})
    vals = {"m": 1.0, "bungee": 1.0, "L": 1.0, "g": G0}
    with pytest.raises(eg.ModelError, match="no input 'F'"):
        simulate(bungee(), 1.0, values=vals, inputs={"F": 1.0})
    with pytest.raises(eg.ModelError, match="initial condition 'z'"):
        simulate(bungee(), 1.0, values=vals, x0={"z": 1.0})
    with pytest.raises(eg.ModelError, match="not understood"):
        simulate(bungee(), 1.0, values=vals, outputs=["y.__class__"])
    with pytest.raises(eg.ModelError, match="not a cord or contact"):
        engaged_at_end(simulate(bungee(), 0.1, values=vals, outputs=["y"]), "m")
