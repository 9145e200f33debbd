"""Problems 4.4, 4.7, 4.8, 4.10, 4.12 and 4.13, answered with eomgen from the files in systems/.

Every expected number is worked here from the textbook formula (shown in a comment),
independently of the engine: the engine derives the equations from the system file and
answers; the test checks the answer against the hand formula to 0.5 % or better (most to
1e-9). The assumed values (4.8's I, b1, b2; 4.12's I, a; 4.7's pulley arrangement) are
those stated in the system files and the notebooks.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
import eomgen.numeric as num
from eomgen.linear.laplace import first_order_response
from eomgen.notation import s, t
from eomgen.numeric.identify import element_values
from eomgen.numeric.observe import observe

ROOT = Path(__file__).resolve().parents[2]
REL = 1e-9  # the formulas are exact; 0.5 % would be the brief's floor

# US customary units, from their definitions
LB = 0.45359237  # kg
G0 = 9.80665  # m/s^2, standard gravity
LBF = LB * G0  # N
INCH = 0.0254  # m


def load(name: str) -> eg.System:
    return eg.load(ROOT / "systems" / name)


# -- 4.4 Hoisting ----------------------------------------------------------------

# the data of 4.4(c), SI
R, r, r1, r2, M, g, J, beta = 0.4, 0.05, 0.2, 0.3, 50.0, 9.8, 5.0, math.radians(30)
A = 0.1 * g  # the required acceleration up the incline


def torque_for_acceleration(name: str, accel_in_g: float) -> float:
    """Solve the file's EOM (derived by Newton) for the input torque that gives X'' = accel_in_g * g."""
    system = load(name)
    eom = eg.derive(system, method=eg.newton).eom
    (X,), (tau,) = eom.q, eom.inputs
    gs = next(x for x in system.symbols if x.name == "g")
    (sol,) = sp.solve(eom.equations[0].subs(X.diff(t, 2), accel_in_g * gs), tau)
    return float(sol.xreplace(num.parameter_values(system)))


def test_44a_kinematics_of_the_reduction() -> None:
    # X = (r1 + r2) r theta / (2 R): the mesh r theta = R phi, the drums wind in r1 phi and
    # r2 phi, the movable pulley moves with the mean of its two rope ends
    import dataclasses

    system = load("4.4_hoist.toml")
    red = eg.reduce(dataclasses.replace(system, independent=("theta",)))
    Rs, rs, r1s, r2s = (
        next(x for x in system.symbols if x.name == n) for n in ("R", "r", "r1", "r2")
    )
    theta = red.q[0]
    assert sp.simplify(red.position_of("X") - (r1s + r2s) * rs * theta / (2 * Rs)) == 0


@pytest.mark.parametrize("name", ["4.4_hoist.toml", "4.4_hoist_direct.toml"])
def test_44b_newton_and_lagrange_agree(name: str) -> None:
    system = load(name)
    assert eg.derive(system, method=eg.newton).eom.equivalent(
        eg.derive(system, method=eg.lagrange).eom
    )


def test_44c_torque_with_the_gear() -> None:
    # tau = r (r1 + r2) / (2 R) * [(M + 4 J/(r1 + r2)^2) a + M g sin(beta)] = 11.6375 N m
    expected = r * (r1 + r2) / (2 * R) * ((M + 4 * J / (r1 + r2) ** 2) * A + M * g * math.sin(beta))
    assert expected == pytest.approx(11.6375, rel=1e-12)
    assert torque_for_acceleration("4.4_hoist.toml", 0.1) == pytest.approx(expected, rel=REL)


def test_44d_torque_without_the_gear() -> None:
    # tau = (r1 + r2)/2 * [(M + 4 J/(r1 + r2)^2) a + M g sin(beta)] = 93.1 N m
    expected = (r1 + r2) / 2 * ((M + 4 * J / (r1 + r2) ** 2) * A + M * g * math.sin(beta))
    assert torque_for_acceleration("4.4_hoist_direct.toml", 0.1) == pytest.approx(expected, rel=REL)


def test_44e_the_gear_divides_the_motor_torque_by_R_over_r() -> None:
    ratio = torque_for_acceleration("4.4_hoist_direct.toml", 0.1) / torque_for_acceleration(
        "4.4_hoist.toml", 0.1
    )
    assert ratio == pytest.approx(R / r, rel=REL)  # = 8


# -- 4.7 Garage door ---------------------------------------------------------------

DIRECT_47 = """
[system]
name = "Garage door, spring tied directly to the cable"
source = "4.7"
description = "The alternative assumption: the cable pulls the spring end directly (1:1)."
gravity = "g"
independent = ["x"]

[parameters]
m = { value = "100 lbf" }
k = { value = "5 lbf/in" }
g = { value = "9.80665 m/s^2" }

[coordinates]
x = { kind = "translational", positive = "down", gravity = 1 }
e = { kind = "translational", positive = "away from the spring anchor" }

[[elements]]
kind = "mass"
name = "m"
at = "x"

[[elements]]
kind = "cable"
name = "cable"
between = ["x", "e"]

[[elements]]
kind = "spring"
name = "k"
between = ["e", "ground"]
"""


def door_frequency_hz(system: eg.System) -> float:
    lin = eg.linearize(eg.derive(system).eom)
    (w,) = num.modes(num.bind(lin)).natural_frequencies
    return float(w) / (2 * math.pi)


@pytest.mark.parametrize(("which", "stiffness_factor"), [("2:1 sheave", 0.25), ("1:1 direct", 1.0)])
def test_47b_frequency_in_hz(which: str, stiffness_factor: float) -> None:
    system = load("4.7_garage_door.toml") if which == "2:1 sheave" else eg.loads(DIRECT_47)
    # f = sqrt(k_eff g / W) / (2 pi), in inches: k = 5 lbf/in, W = 100 lbf, g = 386.09 in/s^2
    k_eff, W, g_in = 5.0 * stiffness_factor, 100.0, G0 / INCH
    expected = math.sqrt(k_eff * g_in / W) / (2 * math.pi)  # 0.3496 Hz (2:1), 0.6993 Hz (1:1)
    assert door_frequency_hz(system) == pytest.approx(expected, rel=REL)


def test_47a_static_balance_of_the_2_to_1_rigging() -> None:
    system = load("4.7_garage_door.toml")
    eom = eg.derive(system).eom
    x_s = eg.equilibrium(eom)[eom.q[0]]
    # the door hangs where (k/4) x = W: x = 4 W / k = 4 * 100 lbf / (5 lbf/in) = 80 in
    assert float(x_s.xreplace(num.parameter_values(system))) == pytest.approx(80 * INCH, rel=REL)


# -- 4.8 Rotating damped -----------------------------------------------------------

I8, B1, B2, TA = 0.1, 0.25, 0.25, 10.0  # assumed (systems/4.8_rotor.toml), and the torque amplitude


def rotor_tf() -> tuple[eg.TransferFunction, object]:
    system = load("4.8_rotor.toml")
    H = eg.transfer(eg.linearize(eg.derive(system).eom), "T", "omega")
    return H, num.bind(H, system)


def test_48a_transfer_function() -> None:
    H, _ = rotor_tf()
    I, b1, b2 = sp.symbols("I b1 b2", positive=True)
    assert sp.simplify(H.expr - 1 / (I * s + b1 + b2)) == 0


def test_48b_steady_speed_under_10_Nm() -> None:
    system = load("4.8_rotor.toml")
    eom = eg.derive(system).eom
    op = eg.equilibrium(eom, {"T": 10})
    w = op[eom.q[0].diff(t)]
    # omega_ss = T / (b1 + b2) = 10 / 0.5 = 20 rad/s
    assert float(w.xreplace(num.parameter_values(system))) == pytest.approx(10 / (B1 + B2), rel=REL)


@pytest.mark.parametrize("Omega", [50.0, 5.0, 0.5])
def test_48c_steady_sinusoid(Omega: float) -> None:
    _, Hn = rotor_tf()
    y = num.steady_state_sinusoid(Hn, TA, Omega)
    # A = Ta / sqrt((b1 + b2)^2 + (I Omega)^2), phi = -atan(I Omega / (b1 + b2))
    assert y.amplitude == pytest.approx(TA / math.hypot(B1 + B2, I8 * Omega), rel=REL)
    assert y.phase == pytest.approx(-math.atan(I8 * Omega / (B1 + B2)), rel=REL)


def test_48c_steady_sinusoid_formula() -> None:
    H, _ = rotor_tf()
    Ta, W = sp.symbols("T_a Omega", positive=True)
    I, b1, b2 = sp.symbols("I b1 b2", positive=True)
    y = num.steady_state_sinusoid(H, Ta, W)
    assert sp.simplify(y.amplitude - Ta / sp.sqrt((b1 + b2) ** 2 + (I * W) ** 2)) == 0
    assert sp.simplify(y.phase + sp.atan(I * W / (b1 + b2))) == 0


@pytest.mark.parametrize("Omega", [50.0, 5.0, 0.5])
def test_48d_amplitude_ratio(Omega: float) -> None:
    _, Hn = rotor_tf()
    # A0 = Ta / (b1 + b2) = 20 rad/s; A/A0 = 1 / sqrt(1 + (I Omega / (b1 + b2))^2)
    assert TA * num.low_frequency_limit(Hn) == pytest.approx(TA / (B1 + B2), rel=REL)
    assert num.amplitude_ratio(Hn, Omega) == pytest.approx(
        1 / math.sqrt(1 + (I8 * Omega / (B1 + B2)) ** 2), rel=REL
    )


def test_48e_break_frequency() -> None:
    _, Hn = rotor_tf()
    (brk,) = num.asymptotes(Hn).breaks
    assert brk.omega == pytest.approx((B1 + B2) / I8, rel=REL)  # 5 rad/s


# -- 4.10 Disk drive ---------------------------------------------------------------

J10, TAU10, TM = 1e-3, 0.5, 0.5  # kg m^2, s, N m


def test_410c_damping_from_the_time_constant() -> None:
    ev = element_values(
        load("4.10_disk_drive.toml"), observe(time_constant=f"{TAU10} s"), solve_for=["b"]
    )
    assert ev.value("b") == pytest.approx(J10 / TAU10, rel=REL)  # b = J / tau = 2e-3 N m s/rad


def test_410bd_spin_up_and_down() -> None:
    system = load("4.10_disk_drive.toml")
    H = eg.transfer(eg.linearize(eg.derive(system).eom), "tau_m", "omega")
    Hn = num.bind(H, system)
    b = J10 / TAU10
    assert num.time_constant(Hn) == pytest.approx(TAU10, rel=REL)
    assert TM * Hn.dc_gain() == pytest.approx(TM / b, rel=REL)  # omega_ss = tau_m / b = 250 rad/s
    t1 = 5 * TAU10
    times = np.linspace(0, 2 * t1, 401)
    resp = num.forced_response(Hn, num.Piecewise([(0.0, TM), (t1, 0.0)]), times)
    # omega = (tau_m/b)(1 - exp(-t/tau)) for t < t1, omega(t1) exp(-(t - t1)/tau) after
    w1 = TM / b * (1 - math.exp(-t1 / TAU10))
    hand = np.where(
        times < t1, TM / b * (1 - np.exp(-times / TAU10)), w1 * np.exp(-(times - t1) / TAU10)
    )
    assert resp.y[0] == pytest.approx(hand, rel=1e-9, abs=1e-9)
    form = first_order_response(H, TM, t1=t1)
    Js, bs = sp.symbols("J b", positive=True)
    late = form.case("input removed").y.xreplace({Js: J10, bs: b})
    assert float(late.subs(t, 3.0)) == pytest.approx(w1 * math.exp(-(3.0 - t1) / TAU10), rel=REL)


# -- 4.12 Nonlinear rotational system ------------------------------------------------


@pytest.mark.parametrize("tau_i", [1, 8, 64])
def test_412_equilibrium_linearization_and_pole(tau_i: int) -> None:
    system = load("4.12_nonlinear_rotor.toml")
    eom = eg.derive(system).eom
    values = num.parameter_values(system)
    I, a = (
        values[next(x for x in system.symbols if x.name == "I")],
        values[next(x for x in system.symbols if x.name == "a")],
    )
    op = eg.equilibrium(eom, {"tau": tau_i})
    w_e = (tau_i / a) ** (1 / 3)  # a w^3 = tau: 1, 2, 4 rad/s
    assert float(op[eom.q[0].diff(t)].xreplace(values)) == pytest.approx(w_e, rel=REL)
    lin = eg.linearize(eom, at=op)
    assert float(lin.C[0, 0].xreplace(values)) == pytest.approx(
        3 * a * w_e**2, rel=REL
    )  # I dw' + 3 a w^2 dw = dtau
    Hn = num.bind(eg.transfer(lin, "tau", "omega"), system)
    assert Hn.poles[0].real == pytest.approx(-3 * a * w_e**2 / I, rel=REL)  # -3, -12, -48 1/s


@pytest.mark.parametrize("tau_i", [1, 8, 64])
def test_412d_nonlinear_step_settles_at_the_new_equilibrium(tau_i: int) -> None:
    system = load("4.12_nonlinear_rotor.toml")
    w_e = tau_i ** (1 / 3)
    T = 1 / (3 * w_e**2)  # the linearized time constant I / (3 a w^2)
    sim = num.simulate(
        system, 12 * T, inputs={"tau": 1.01 * tau_i}, x0={"omega": w_e}, outputs=["omega"]
    )
    # a w^3 = 1.01 tau_i; the linear model predicts w_e (1 + 0.01/3)
    assert sim.output("omega")[-1] == pytest.approx((1.01 * tau_i) ** (1 / 3), rel=1e-7)
    assert sim.output("omega")[-1] == pytest.approx(w_e * (1 + 0.01 / 3), rel=5e-5)


# -- 4.13 Developing differential equations -----------------------------------------


def io_coefficients(H: eg.TransferFunction) -> tuple[list[sp.Expr], list[sp.Expr]]:
    """Coefficients of the input-output ODE den(d/dt) y = num(d/dt) u, highest derivative first."""
    return sp.Poly(H.den, s).all_coeffs(), sp.Poly(H.num, s).all_coeffs()


def test_413i_rotational_orders_and_equation() -> None:
    system = load("4.13_rotational.toml")
    lin = eg.linearize(eg.derive(system, method=eg.newton).eom)
    H = eg.transfer(lin, "Omega", "omega")
    Jr, C1, C2 = sp.symbols("J C1 C2", positive=True)
    # J omega' + (C1 + C2) omega = C1 Omega: first order in omega; det(J s^2 + (C1 + C2) s) has degree 2
    assert lin.order == 2
    assert H.order == 1
    den, numer = io_coefficients(H)
    scale = den[0] / Jr
    assert [sp.simplify(c / scale) for c in den] == [Jr, C1 + C2]
    assert [sp.simplify(c / scale) for c in numer] == [C1]


def test_413ii_translational_orders_and_equation() -> None:
    system = load("4.13_translational.toml")
    lin = eg.linearize(eg.derive(system, method=eg.newton).eom)
    H = eg.transfer(lin, "F", "X")
    Ms, K1, K2, C = sp.symbols("M K1 K2 C", positive=True)
    # M C X''' + M K2 X'' + C (K1 + K2) X' + K1 K2 X = C F' + K2 F: third order
    assert lin.order == 3
    assert H.order == 3
    den, numer = io_coefficients(H)
    scale = den[0] / (Ms * C)
    assert [sp.expand(c / scale) for c in den] == [Ms * C, Ms * K2, C * K1 + C * K2, K1 * K2]
    assert [sp.expand(c / scale) for c in numer] == [C, K2]
