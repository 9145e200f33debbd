"""Problems 4.1, 4.2, 4.3, 4.5 and 4.6: eomgen's answers against the textbook formulas.

Every expected value is worked here, by hand, from the formula in the comment
beside it and the data of the problem (in the units the problem states); the
value under test comes from the system files in ``systems/`` through eomgen's
functions. Tolerance: 0.5 % or better (most agree to far less).
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import pytest
import sympy as sp

import eomgen as eg
import eomgen.numeric as num
from eomgen.notation import omega

ROOT = Path(__file__).resolve().parents[2]
SYSTEMS = ROOT / "systems"

# units, worked by hand (exact definitions)
G0 = 9.80665  # m/s^2, standard gravity
LBF = 0.45359237 * G0  # N
OZF = LBF / 16  # N
INCH = 0.0254  # m
FT = 12 * INCH  # m

REL = 5e-3  # 0.5 %


def close(value: float, expected: float, rel: float = REL) -> bool:
    return value == pytest.approx(expected, rel=rel)


@functools.cache
def load(name: str) -> eg.System:
    return eg.load(SYSTEMS / name)


@functools.cache
def derived(name: str) -> eg.Derivation:
    return eg.derive(load(name), method=eg.newton)


def values(name: str) -> dict[str, float]:
    return {str(p): v for p, v in load(name).values().items()}


def symbol(name: str, parameter: str) -> sp.Symbol:
    return next(x for x in load(name).symbols if x.name == parameter)


# -- 4.1 The hovering balloon ------------------------------------------------------

BALLOON = "4.1_balloon.toml"


def balloon_textbook() -> dict[str, float]:
    delta = math.log(1 / 0.2)  # logarithmic decrement per half cycle, ln(a / 0.2a)
    zeta = delta / math.sqrt(math.pi**2 + delta**2)  # zeta = delta / sqrt(pi^2 + delta^2)
    omega_d = math.pi / 1.5  # a half cycle lasts pi/omega_d = 1.5 s
    omega_n = omega_d / math.sqrt(1 - zeta**2)  # omega_d = omega_n sqrt(1 - zeta^2)
    k = 0.5 * OZF / FT  # the string's weight per length, 0.5 ozf/ft
    m = k / omega_n**2  # omega_n^2 = k/m
    b = 2 * zeta * omega_n * m  # 2 zeta omega_n = b/m
    return {"zeta": zeta, "omega_n": omega_n, "k": k, "m": m, "b": b}


@functools.cache
def balloon_identified() -> tuple[num.Behaviour, object]:
    v = values(BALLOON)
    behaviour = num.observe(half_cycle_ratio=-v["r_half"], half_period=v["T_half"])
    return behaviour, num.element_values(load(BALLOON), behaviour)


def test_4_1_behaviour_from_the_observation() -> None:
    behaviour, _ = balloon_identified()
    book = balloon_textbook()
    assert close(behaviour.zeta, book["zeta"], 1e-9)  # (e) 0.4559
    assert close(behaviour.omega_n, book["omega_n"], 1e-9)  # (f) 2.353 rad/s
    assert close(behaviour.zeta, 0.4559, 1e-3)


def test_4_1_element_values() -> None:
    _, ev = balloon_identified()
    book = balloon_textbook()
    assert close(values(BALLOON)["k"], book["k"], 1e-9)  # (i) 0.456 N/m
    assert close(ev.value("m"), book["m"], 1e-9)  # (g) 0.0824 kg
    assert close(ev.value("b"), book["b"], 1e-9)  # (h) 0.177 N*s/m
    assert dict(ev.known)["k"] == pytest.approx(book["k"])
    assert ev.unit("b") == "N*s/m"


def test_4_1_steady_state_and_restoring_force() -> None:
    eom = derived(BALLOON).eom
    k = symbol(BALLOON, "k")
    lift = sp.Symbol("L", positive=True)
    x = sp.Function("x")(eg.t)
    assert sp.simplify(eg.equilibrium(eom, {"L": lift})[x] - lift / k) == 0  # (a) x0 = L/k
    lift_value = 1.5 * OZF  # the lift that holds 3 ft of a 0.5 ozf/ft string: 1.5 ozf
    x0 = float((lift / k).subs({lift: lift_value, k: values(BALLOON)["k"]}))
    assert close(x0, 3.0 * FT)
    assert close(x0, values(BALLOON)["x0"])
    lin = eg.linearize(eom)
    assert lin.K[0, 0] == k  # (b) the restoring force -k delta: stiffness k = w


def test_4_1_identified_model_reproduces_the_observation() -> None:
    _, ev = balloon_identified()
    lin = num.bind(eg.linearize(derived(BALLOON).eom), m=ev.value("m"), b=ev.value("b"))
    r = num.initial_response(lin.state_space(outputs=["x"]), {"x": 1.0}, t_final=1.5, n=3001)
    # the free response from rest at x0 + a, one half period later: -0.2 a
    assert close(float(r.y[0, -1] / r.y[0, 0]), -0.2, 1e-4)


# -- 4.2 The bungee jumper -----------------------------------------------------------

JUMP1, JUMP2 = "4.2_bungee_jump1.toml", "4.2_bungee_jump2.toml"

W_JUMPER = 150.0  # lbf
SLACK = 100.0  # ft
REST = 120.0  # ft
K_CORD = W_JUMPER / (REST - SLACK)  # lbf/ft: k (B - L) = W


def stretch(k: float, slack: float) -> float:
    """The stretch d at the low point: W (L + d) = k d^2 / 2, the positive root (ft)."""
    return (W_JUMPER + math.sqrt(W_JUMPER**2 + 2 * k * W_JUMPER * slack)) / k


@functools.cache
def jump(name: str) -> num.Simulation:
    return num.simulate(load(name), 8.0, values={"c": 0.0}, outputs=["y", "acceleration(y)"])


def low_point(sim: num.Simulation) -> tuple[float, float]:
    e = next(e for e in sim.events if e.kind == "turning point")
    y = sim.output("y")
    return e.time, float(max(y[sim.t <= e.time + 1e-9]))


def test_4_2_stiffness_from_the_rest_point() -> None:
    assert close(values(JUMP1)["k"], K_CORD * LBF / FT, 1e-9)  # 7.5 lbf/ft
    y = sp.Function("y")(eg.t)
    # the rest points B and B' = 2L + W/k'
    for name, rest in ((JUMP1, REST), (JUMP2, 2 * SLACK + W_JUMPER / (K_CORD / 2))):
        eq = eg.equilibrium(derived(name).eom)[y]
        v = values(name)
        at = float(eq.subs({symbol(name, p): v[p] for p in ("m", "g", "k", "L")}))
        assert close(at / FT, rest, 1e-9)
    assert close(2 * SLACK + W_JUMPER / (K_CORD / 2), 240.0, 1e-12)  # (f) B' = 240 ft


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "k", "slack"),
    [(JUMP1, K_CORD, SLACK), (JUMP2, K_CORD / 2, 2 * SLACK)],
    ids=["A", "A'"],
)
def test_4_2_low_points(name: str, k: float, slack: float) -> None:
    _, lowest = low_point(jump(name))
    # (a) A = L + d_A = 186.3 ft; (e) A' = 2L + d_A' = 372.7 ft
    expected = slack + stretch(k, slack)
    assert close(lowest / FT, expected, 1e-6)
    assert close(expected, 186.33 if name == JUMP1 else 372.66, 1e-4)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "k", "slack"),
    [(JUMP1, K_CORD, SLACK), (JUMP2, K_CORD / 2, 2 * SLACK)],
    ids=["jump1", "jump2"],
)
def test_4_2_largest_accelerations(name: str, k: float, slack: float) -> None:
    sim = jump(name)
    t_a, _ = low_point(sim)
    a = sim.output("acceleration(y)")[sim.t <= t_a + 1e-9]  # positive down
    g_ft = G0 / FT  # ft/s^2
    assert close(float(a.max()) / FT, g_ft, 1e-9)  # (b), (g): g, in free fall
    up = (k * stretch(k, slack) / W_JUMPER - 1) * g_ft  # (c), (h): k d_A/m - g at the low point
    assert close(float(-a.min()) / FT, up, 1e-5)
    assert close(up / g_ft, 3.3166, 1e-4)


# -- 4.3 The elevator --------------------------------------------------------------------

ELEVATOR = "4.3_elevator.toml"


def test_4_3_dynamic_to_static_load() -> None:
    eom = derived(ELEVATOR).eom
    T, x = sp.Function("T")(eg.t), sp.Function("x")(eg.t)
    tension = sp.solve(eom.equations[0], T)[0]  # inverse dynamics: T = m (g + x'')
    v = values(ELEVATOR)
    m, g = symbol(ELEVATOR, "m"), symbol(ELEVATOR, "g")
    accel = v["v_max"] / v["t_a"]
    a_book = 3 * FT / 1.0  # 3 ft/s reached in 1 s: 0.9144 m/s^2
    for sign in (1, -1):
        ratio = float((tension / (m * g)).subs(x.diff(eg.t, 2), sign * accel).subs(g, v["g"]))
        assert close(ratio, (G0 + sign * a_book) / G0, 1e-9)  # (g + a)/g = 1.093, (g - a)/g = 0.907
    assert close((G0 + a_book) / G0, 1.0932, 1e-4)


# -- 4.5 Blocked springs -----------------------------------------------------------------

BEFORE, AFTER = "4.5_suspension_before.toml", "4.5_suspension_after.toml"

W_CAR = 2500 * LBF  # N
M_CAR = W_CAR / G0  # kg
RISE = 2.5 * INCH  # m
K_BEFORE = W_CAR / (2 * RISE)  # W/K - W/(2K) = h  ->  K = W/(2h) = 500 lbf/in
K_AFTER = 2 * K_BEFORE  # half the coils blocked: twice the rate
C_SHOCKS = 2 * math.sqrt(K_BEFORE * M_CAR)  # critical before: c = 2 sqrt(K m)


@functools.cache
def suspension_identified() -> object:
    return num.element_values(
        load(BEFORE), num.observe(zeta=1), relations=["m*g/K - m*g/(2*K) = h"], solve_for=["K", "c"]
    )


def sag(name: str) -> float:
    """The static deflection under the car's weight, from eomgen's equilibrium (m)."""
    y = sp.Function("y")(eg.t)
    v = values(name)
    at = eg.equilibrium(derived(name).eom)[y]
    return float(at.subs({symbol(name, p): v[p] for p in ("m", "g", "K")}))


def test_4_5_stiffness_and_damping_identified() -> None:
    ev = suspension_identified()
    assert close(ev.value("K"), K_BEFORE, 1e-9)  # (a) 87 563 N/m
    assert close(ev.value("K") / (LBF / INCH), 500.0, 1e-9)
    assert close(ev.value("c"), C_SHOCKS, 1e-9)  # (c) 19 929 N*s/m
    assert close(ev.value("omega_n"), math.sqrt(K_BEFORE / M_CAR), 1e-9)  # (b) before


def test_4_5_files_hold_the_identified_values() -> None:
    for name in (BEFORE, AFTER):
        v = values(name)
        assert close(v["K"], K_BEFORE, 1e-6)
        assert close(v["c"], C_SHOCKS, 1e-6)


@pytest.mark.parametrize(
    ("name", "stiffness", "zeta"),
    [(BEFORE, K_BEFORE, 1.0), (AFTER, K_AFTER, 1 / math.sqrt(2))],
    ids=["before", "after"],
)
def test_4_5_natural_frequency_and_damping_ratio(name: str, stiffness: float, zeta: float) -> None:
    b = num.behaviour_of(load(name))
    assert close(b.omega_n, math.sqrt(stiffness / M_CAR), 1e-6)  # (b) sqrt(K/m), sqrt(2K/m)
    # (d) zeta = c/(2 sqrt(K' m))
    assert close(b.zeta, C_SHOCKS / (2 * math.sqrt(stiffness * M_CAR)), 1e-6)
    assert close(b.zeta, zeta, 1e-6)
    H = num.bind(eg.transfer(eg.linearize(derived(name).eom), "F", "y"), load(name))
    assert close(num.natural_frequency(H), math.sqrt(stiffness / M_CAR), 1e-9)
    assert close(num.damping_ratio(H), zeta, 1e-6)


@pytest.mark.parametrize(
    ("name", "stiffness"), [(BEFORE, K_BEFORE), (AFTER, K_AFTER)], ids=["before", "after"]
)
def test_4_5_static_deflections(name: str, stiffness: float) -> None:
    H = num.bind(eg.transfer(eg.linearize(derived(name).eom), "F", "y"), load(name))
    load_1000 = values(name)["P"]
    assert close(load_1000, 1000 * LBF, 1e-12)
    # the static deflection F/K: 2 in before, 1 in after
    assert close(load_1000 * num.dc_gain(H), 1000 * LBF / stiffness, 1e-9)
    r = num.step_response(H, amplitude=load_1000, t_final=3.0)
    assert close(float(r.y[0, -1]), 1000 * LBF / stiffness, 1e-4)
    # the static sag under the car's weight: W/K (5 in) and W/(2K) (2.5 in)
    assert close(sag(name), W_CAR / stiffness, 1e-6)


def test_4_5_ride_height_rises_by_the_given_amount() -> None:
    assert close(sag(BEFORE) - sag(AFTER), RISE, 1e-6)  # W/K - W/(2K) = 2.5 in


# -- 4.6 Engine vibration -------------------------------------------------------------------

PISTON, MOUNT = "4.6_piston.toml", "4.6_engine_mount.toml"

M_PISTON = 1 * LBF / G0  # kg: 1 lbf piston
X_PISTON = 2 * INCH / 2  # m: the amplitude is half the 2 in stroke
M_BLOCK = 300 * LBF / G0  # kg: ASSUMED 300 lbf block (the text omits it)
K_MOUNT = 18000 * LBF / INCH  # N/m
C_MOUNT = 2 * LBF / INCH  # N*s/m
SPEEDS = (1000, 2000, 3000)  # rpm: a representative set (the text's list is cut off)


def rad_per_s(rpm: float) -> float:
    return rpm * 2 * math.pi / 60


@pytest.mark.parametrize("rpm", SPEEDS)
def test_4_6_piston_force_amplitude(rpm: int) -> None:
    H = eg.transfer(eg.linearize(derived(PISTON).eom), "F", "x_p")
    magnitude, _ = num.magnitude_phase(H)
    v = values(PISTON)
    X = v["stroke"] / 2
    M_at = float(magnitude.subs({symbol(PISTON, "m_p"): v["m_p"], omega: rad_per_s(rpm)}))
    force = X / M_at  # the force amplitude that moves the piston X at Omega
    expected = M_PISTON * rad_per_s(rpm) ** 2 * X_PISTON  # F_a = m Omega^2 X
    assert close(force, expected, 1e-9)
    assert close(expected / LBF, {1000: 28.40, 2000: 113.6, 3000: 255.6}[rpm], 2e-3)


def test_4_6_block_values() -> None:
    v = values(MOUNT)
    assert close(v["M"], M_BLOCK, 1e-12)
    assert close(v["k"], K_MOUNT, 1e-12)
    assert close(v["c"], C_MOUNT, 1e-12)


@pytest.mark.parametrize("rpm", SPEEDS)
def test_4_6_steady_state_amplitude_and_phase(rpm: int) -> None:
    H = num.bind(eg.transfer(eg.linearize(derived(MOUNT).eom), "f", "x"), load(MOUNT))
    W = rad_per_s(rpm)
    fa = M_PISTON * W**2 * X_PISTON
    y = num.steady_state_sinusoid(H, fa, W)
    # X = fa / sqrt((k - M W^2)^2 + (c W)^2), phi = -atan2(c W, k - M W^2)
    amplitude = fa / math.sqrt((K_MOUNT - M_BLOCK * W**2) ** 2 + (C_MOUNT * W) ** 2)
    phase = -math.atan2(C_MOUNT * W, K_MOUNT - M_BLOCK * W**2)
    assert close(y.amplitude, amplitude, 1e-9)
    assert close(y.phase, phase, 1e-9)
    assert y.decays


def test_4_6_symbolic_amplitude_and_phase() -> None:
    H = eg.transfer(eg.linearize(derived(MOUNT).eom), "f", "x")
    M, k, c = (symbol(MOUNT, n) for n in ("M", "k", "c"))
    magnitude, phase = num.magnitude_phase(H)
    assert sp.simplify(magnitude - 1 / sp.sqrt((k - M * omega**2) ** 2 + (c * omega) ** 2)) == 0
    assert sp.simplify(phase + sp.atan2(c * omega, k - M * omega**2)) == 0


def test_4_6_time_to_steady_state() -> None:
    H = num.bind(eg.transfer(eg.linearize(derived(MOUNT).eom), "f", "x"), load(MOUNT))
    zeta = C_MOUNT / (2 * math.sqrt(K_MOUNT * M_BLOCK))
    omega_n = math.sqrt(K_MOUNT / M_BLOCK)
    assert close(num.natural_frequency(H), omega_n, 1e-9)  # 152.2 rad/s, 1453 rpm
    assert close(num.damping_ratio(H), zeta, 1e-9)
    # 2 % settling of the transient: 4/(zeta omega_n) = 8M/c
    assert close(4 / num.decay_rate(H), 4 / (zeta * omega_n), 1e-9)
    assert close(4 / (zeta * omega_n), 8 * M_BLOCK / C_MOUNT, 1e-12)
    assert close(8 * M_BLOCK / C_MOUNT, 3.108, 1e-3)
