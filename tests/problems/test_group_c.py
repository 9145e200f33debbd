"""Problems 4.9, 4.11, 4.14 to 4.19: eomgen's answers against the textbook formulas.

Every expected value is worked here, from the formula in the comment beside it
and the data of the problem (in the units the problem states), with plain
math/numpy/scipy; the value under test comes from the system files in
``systems/`` through eomgen's functions. Tolerance: 0.5 % or better (most agree
to far less).
"""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

import eomgen as eg
import eomgen.numeric as num
from eomgen.cli import main
from eomgen.linear import laplace
from eomgen.notation import coordinate, input_function, omega, s, t

ROOT = Path(__file__).resolve().parents[2]
SYSTEMS = ROOT / "systems"

# units, worked by hand (exact definitions)
G0 = 9.80665  # m/s^2, standard gravity
LB = 0.45359237  # kg
INCH = 0.0254  # m
MPH = 1609.344 / 3600  # m/s

REL = 5e-3  # 0.5 %
TIGHT = 1e-6


def close(value: float, expected: float, rel: float = REL) -> bool:
    return value == pytest.approx(expected, rel=rel)


@functools.cache
def load(name: str) -> eg.System:
    return eg.load(SYSTEMS / name)


@functools.cache
def linear(name: str) -> eg.LinearModel:
    return eg.linearize(eg.derive(load(name), method=eg.newton).eom)


def symbol(name: str, parameter: str) -> sp.Symbol:
    return next(x for x in load(name).symbols if x.name == parameter)


def zero(expr: sp.Expr | sp.MatrixBase) -> bool:
    if isinstance(expr, sp.MatrixBase):
        return all(sp.simplify(e) == 0 for e in expr)
    return sp.simplify(expr) == 0


# -- 4.9 Car suspension --------------------------------------------------------------

CAR = "4.9_car_suspension.toml"
M9, K9, C9 = 500.0, 5e4, 2e3  # kg, N/m, N s/m
WN9 = math.sqrt(K9 / M9)  # omega_n = sqrt(k/m) = 10 rad/s
ZETA9 = C9 / (2 * math.sqrt(K9 * M9))  # zeta = c / (2 sqrt(k m)) = 0.2
WD9 = WN9 * math.sqrt(1 - ZETA9**2)  # omega_d = omega_n sqrt(1 - zeta^2) = sqrt(96)
SIGMA9 = ZETA9 * WN9  # sigma = zeta omega_n = 2 1/s
CCR9 = 2 * math.sqrt(K9 * M9)  # critical damping 2 sqrt(k m) = 1e4 N s/m


@functools.cache
def car_tf(c: float = C9) -> num.BoundTransferFunction:
    return num.bind(eg.transfer(linear(CAR), "F", "z"), load(CAR), c=c)


def last_exit(f, band: float, t_end: float) -> float:
    """The last time |f(t) - 1| > band on [0, t_end]: a dense grid, then Brent between samples."""
    tt = np.linspace(0.0, t_end, 200_001)
    out = np.flatnonzero(np.abs(f(tt) - 1) > band)
    j = out[-1]
    side = np.sign(f(tt[j]) - 1)
    return brentq(lambda x: f(x) - 1 - side * band, tt[j], tt[j + 1], xtol=1e-14)


def test_49_figures():
    H = car_tf()
    assert close(num.natural_frequency(H), WN9, TIGHT)
    assert close(num.damping_ratio(H), ZETA9, TIGHT)
    assert close(num.damped_frequency(H), WD9, TIGHT)
    assert close(num.damped_frequency(H), math.sqrt(96), TIGHT)
    assert close(num.decay_rate(H), SIGMA9, TIGHT)


def test_49_critical_damping():
    assert close(num.critical_damping(load(CAR), "c"), CCR9, TIGHT)
    m, k = (symbol(CAR, n) for n in "mk")
    assert zero(num.critical_damping(eg.transfer(linear(CAR), "F", "z"), "c") - 2 * sp.sqrt(k * m))
    assert close(num.damping_ratio(car_tf(CCR9)), 1.0, TIGHT)


def test_49_step_closed_form_and_laplace():
    # z(t) = (1/k) [1 - e^{-sigma t} (cos wd t + (sigma/wd) sin wd t)], sigma = 2, wd = 4 sqrt(6)
    wd = 4 * sp.sqrt(6)
    expected = (1 - sp.exp(-2 * t) * (sp.cos(wd * t) + 2 / wd * sp.sin(wd * t))) / 50000
    form = laplace.step_closed_form(car_tf())
    assert [c.label for c in form.cases] == ["underdamped"]
    assert zero(form.y - expected)
    assert zero(laplace.laplace_solution(car_tf()).y - expected)
    # critical damping: z(t) = (1/k) [1 - (1 + wn t) e^{-wn t}], wn = 10
    critical = laplace.step_closed_form(car_tf(CCR9))
    assert [c.label for c in critical.cases] == ["critically damped"]
    assert zero(critical.y - (1 - (1 + 10 * t) * sp.exp(-10 * t)) / 50000)


def test_49_overshoot():
    # percent overshoot 100 exp(-zeta pi / sqrt(1 - zeta^2))
    expected = 100 * math.exp(-ZETA9 * math.pi / math.sqrt(1 - ZETA9**2))
    assert close(num.step_info(car_tf()).overshoot, expected)


def test_49_settling_times_5pct():
    # underdamped: z/z_ss = 1 - e^{-sigma t}(cos wd t + sigma/wd sin wd t); last exit from the 5 % band
    def under(x):
        return 1 - np.exp(-SIGMA9 * x) * (np.cos(WD9 * x) + SIGMA9 / WD9 * np.sin(WD9 * x))

    def critical(x):  # z/z_ss = 1 - (1 + wn t) e^{-wn t}
        return 1 - (1 + WN9 * x) * np.exp(-WN9 * x)

    t_under, t_crit = last_exit(under, 0.05, 5.0), last_exit(critical, 0.05, 5.0)
    assert t_under == pytest.approx(1.3744, abs=1e-3)  # sanity of the worked value
    assert close(num.step_info(car_tf()).settling_time_5pct, t_under)
    assert close(num.step_info(car_tf(CCR9)).settling_time_5pct, t_crit)
    assert close(t_crit, 4.7439 / WN9)  # (1 + x) e^{-x} = 0.05 at x = 4.7439


def test_49_peak_acceleration_is_f_over_m_in_both_cases():
    # a(0+) = F/m = 1/500 m/s^2 per newton, whatever c; critical case reverses to -(F/m) e^{-2} at t = 2/wn
    Ha = eg.transfer(linear(CAR), "F", "acceleration(z)")
    for c in (C9, CCR9):
        info = num.step_info(num.bind(Ha, load(CAR), c=c))
        assert close(info.maximum, 1 / M9, TIGHT)
        assert info.maximum_time == pytest.approx(0.0, abs=1e-9)
    crit = num.step_info(num.bind(Ha, load(CAR), c=CCR9))
    assert close(crit.minimum, -math.exp(-2) / M9)
    assert close(crit.minimum_time, 2 / WN9)


def test_49_cli_analyze(capsys):
    assert main(["analyze", str(SYSTEMS / CAR), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    pole = data["poles"][0]
    assert close(pole["omega_n"], WN9, TIGHT)
    assert close(pole["zeta"], ZETA9, TIGHT)
    assert close(pole["omega_d"], WD9, TIGHT)


# -- 4.11 Crashworthiness ------------------------------------------------------------

FENDER = "4.11_fender.toml"
M11 = 2000 * LB  # 1 ton = 2000 lbf of weight -> 907.185 kg
V11 = 10 * MPH  # 10 mph = 4.4704 m/s
D11 = 6 * INCH  # 6 in = 0.1524 m
K11 = M11 * V11**2 / D11**2  # (1/2) m v0^2 = (1/2) k d^2
WN11 = math.sqrt(K11 / M11)  # = v0/d
A0_11 = V11 * WN11  # undamped peak deceleration v0 sqrt(k/m) = v0^2/d
ZETAS = (0.25, 0.5, 0.75, 1.0)


def deceleration(zeta: float, x: np.ndarray) -> np.ndarray:
    """(k x + b x')/m while in contact, from x(0) = 0, x'(0) = v0 (textbook free response)."""
    if zeta == 1.0:  # x = v0 t e^{-wn t}
        return V11 * WN11 * np.exp(-WN11 * x) * (2 - WN11 * x)
    beta = math.sqrt(1 - zeta**2)  # x = (v0/wd) e^{-zeta wn t} sin wd t
    tau = WN11 * x
    return (
        V11
        * WN11
        * np.exp(-zeta * tau)
        * (2 * zeta * np.cos(beta * tau) + (1 - 2 * zeta**2) / beta * np.sin(beta * tau))
    )


def release_time(zeta: float) -> float:
    """First t > 0 where the contact force k x + b x' returns to zero."""
    if zeta == 1.0:
        return 2 / WN11
    beta = math.sqrt(1 - zeta**2)  # tan(wd t) = -2 zeta beta / (1 - 2 zeta^2), first positive root
    return math.atan2(2 * zeta * beta, -(1 - 2 * zeta**2)) / (beta * WN11)


@functools.cache
def crash(zeta: float) -> num.Simulation:
    return num.simulate(
        load(FENDER),
        0.15,
        values={"zeta": zeta},
        x0={"velocity(x)": V11},
        outputs=["x", "-acceleration(x)", "force(fender)"],
    )


def test_411_given_data_in_si():
    vals = {str(k): v for k, v in load(FENDER).values().items()}
    assert close(vals["m"], M11, TIGHT)
    assert close(vals["v0"], V11, TIGHT)
    assert close(vals["d"], D11, TIGHT)


def test_411_stiffness():
    k_expr = load(FENDER).element("fender").stiffness
    assert close(float(k_expr.xreplace(load(FENDER).values())), K11, TIGHT)
    assert close(K11, 7.8058e5, 1e-4)  # sanity of the worked value (N/m)


def test_411_undamped_peak_deceleration():
    sim = crash(0.0)
    assert close(sim.output("-acceleration(x)").max(), A0_11)
    assert close(A0_11, V11**2 / D11, TIGHT)
    assert close(sim.output("x").max(), D11)  # the 6 in deflection comes back out


@pytest.mark.parametrize("zeta", ZETAS)
def test_411_damped_peak_deceleration(zeta):
    tt = np.linspace(0.0, release_time(zeta), 400_001)
    expected = deceleration(zeta, tt).max()
    if zeta >= 0.5:  # the slope v0 wn^2 (1 - 4 zeta^2) at 0+ is <= 0: the peak is the jump b v0/m
        assert close(expected, 2 * zeta * V11 * WN11, 1e-9)
    assert close(crash(zeta).output("-acceleration(x)").max(), expected)
    # the force on the barrier is m times the deceleration
    assert close(crash(zeta).output("force(fender)").max(), M11 * expected)


@pytest.mark.parametrize("zeta", ZETAS)
def test_411_contact_opens_in_every_case(zeta):
    sim = crash(zeta)
    opened = [e.time for e in sim.events if e.kind == "open" and e.element == "fender"]
    assert len(opened) == 1
    assert close(opened[0], release_time(zeta), 1e-4)
    assert num.engaged_at_end(sim, "fender") is False


def test_411_greatest_peak_is_critical_damping():
    peaks = {z: crash(z).output("-acceleration(x)").max() for z in ZETAS}
    assert max(peaks, key=peaks.get) == 1.0
    assert peaks[0.25] < A0_11 < peaks[0.75]  # damping can raise the peak deceleration (h)


def test_411_state_space_outputs():
    # while in contact: x1' = x2, x2' = -(k/m) x1 - (b/m) x2; y = [x1, (k x1 + b x2)/m, k x1 + b x2]
    m, v0, d, zeta = (symbol(FENDER, n) for n in ("m", "v0", "d", "zeta"))
    k, b = m * v0**2 / d**2, 2 * zeta * sp.sqrt(m * v0**2 / d**2 * m)
    ss = eg.state_space(linear(FENDER), outputs=["x", "-acceleration(x)", "force(fender)"])
    assert zero(sp.Matrix(ss.A) - sp.Matrix([[0, 1], [-k / m, -b / m]]))
    assert zero(sp.Matrix(ss.C) - sp.Matrix([[1, 0], [k / m, b / m], [k, b]]))


# -- 4.14 and 4.17 Frequency responses -------------------------------------------------

SPRING, MSD = "4.14_mass_spring.toml", "4.17_mass_spring_damper.toml"
M14, K14, B17 = 1.0, 100.0, 1.0  # kg, N/m, N s/m


@pytest.mark.parametrize("w", [2.0, 9.0, 30.0])
def test_414_magnitude_and_phase(w):
    # M = 1/|k - m w^2|, phi = 0 below wn = 10 rad/s and -180 deg above
    H = num.bind(eg.transfer(linear(SPRING), "F", "x"), load(SPRING))
    y = num.steady_state_sinusoid(H, 1.0, w)
    assert close(y.amplitude, 1 / abs(K14 - M14 * w**2), 1e-9)
    assert y.phase == pytest.approx(0.0 if w < 10 else -math.pi, abs=1e-9)
    Ms, phis = num.magnitude_phase(eg.transfer(linear(SPRING), "F", "x"))
    vals = {**load(SPRING).values(), omega: w}
    assert close(float(Ms.xreplace(vals)), 1 / abs(K14 - M14 * w**2), 1e-12)
    assert float(phis.xreplace(vals)) == pytest.approx(0.0 if w < 10 else -math.pi, abs=1e-12)


def test_414_symbolic_forms():
    m, k = symbol(SPRING, "m"), symbol(SPRING, "k")
    Ms, phis = num.magnitude_phase(eg.transfer(linear(SPRING), "F", "x"))
    assert zero(Ms - 1 / sp.Abs(k - m * omega**2))
    assert zero(phis + sp.atan2(0, k - m * omega**2))


@pytest.mark.parametrize("w", [3.0, 10.0, 25.0])
def test_417_magnitude_and_phase(w):
    # M = 1/sqrt((k - m w^2)^2 + (b w)^2), phi = -atan2(b w, k - m w^2)
    H = num.bind(eg.transfer(linear(MSD), "F", "x"), load(MSD))
    y = num.steady_state_sinusoid(H, 1.0, w)
    assert close(y.amplitude, 1 / math.hypot(K14 - M14 * w**2, B17 * w), 1e-9)
    assert y.phase == pytest.approx(-math.atan2(B17 * w, K14 - M14 * w**2), rel=1e-9)
    Ms, phis = num.magnitude_phase(eg.transfer(linear(MSD), "F", "x"))
    m, k, b = (symbol(MSD, n) for n in "mkb")
    assert zero(Ms - 1 / sp.sqrt((k - m * omega**2) ** 2 + (b * omega) ** 2))
    assert zero(phis + sp.atan2(b * omega, k - m * omega**2))


def test_417_resonance():
    # wr = wn sqrt(1 - 2 zeta^2), |H|max = 1/(2 zeta sqrt(1 - zeta^2) k)
    zeta = B17 / (2 * math.sqrt(K14 * M14))
    wn = math.sqrt(K14 / M14)
    peak = num.peaks(num.bind(eg.transfer(linear(MSD), "F", "x"), load(MSD))).resonances[0]
    assert close(peak.omega, wn * math.sqrt(1 - 2 * zeta**2), 1e-6)
    assert close(peak.magnitude, 1 / (2 * zeta * math.sqrt(1 - zeta**2) * K14), 1e-6)


# -- 4.15 Modeling practice ------------------------------------------------------------

PRACTICE = "4.15_modeling_practice.toml"


@pytest.mark.parametrize("method", [eg.newton, eg.lagrange], ids=["newton", "lagrange"])
def test_415_equation_of_motion(method):
    # M x'' + (c1 + c2) x' + (k1 + k2) x = M g + k1 w + c1 w' - F
    Mm, k1, k2, c1, c2, g = (symbol(PRACTICE, n) for n in ("M", "k1", "k2", "c1", "c2", "g"))
    x, w, F = coordinate("x"), input_function("w"), input_function("F")
    expected = (
        Mm * x.diff(t, 2)
        + (c1 + c2) * x.diff(t)
        + (k1 + k2) * x
        - (Mm * g + k1 * w + c1 * w.diff(t) - F)
    )
    (eq,) = eg.derive(load(PRACTICE), method=method).eom.equations
    assert zero(eq.lhs - eq.rhs - expected)


def test_415_static_deflection():
    # x_static = M g / (k1 + k2)
    Mm, k1, k2, g = (symbol(PRACTICE, n) for n in ("M", "k1", "k2", "g"))
    op = eg.equilibrium(eg.derive(load(PRACTICE)).eom, {"w": 0, "F": 0})
    assert zero(op[coordinate("x")] - Mm * g / (k1 + k2))


# -- 4.16 Lever -------------------------------------------------------------------------

LEVER = "4.16_lever.toml"


@pytest.mark.parametrize("method", [eg.newton, eg.lagrange], ids=["newton", "lagrange"])
def test_416_transfer_function(method):
    # X/F = 1/(m s^2 + (l2/l1)^2 (b s + k))
    m, k, b, l1, l2 = (symbol(LEVER, n) for n in ("m", "k", "b", "l1", "l2"))
    H = eg.transfer(eg.linearize(eg.derive(load(LEVER), method=method).eom), "F", "x")
    assert zero(H.expr - 1 / (m * s**2 + (l2 / l1) ** 2 * (b * s + k)))
    assert zero(num.natural_frequency(H) - (l2 / l1) * sp.sqrt(k / m))


# -- 4.18 Two masses --------------------------------------------------------------------

TWO = "4.18_two_mass.toml"
M1, M2, K1, K2, B1, B2 = 25.0, 1.0, 100.0, 1e4, 1.0, 1.0


def textbook_418(w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """H1 = (m2 s^2 + b2 s + k2)/D, H2 = (b2 s + k2)/D, D = (m1 s^2 + (b1+b2) s + k1+k2)(m2 s^2 + b2 s + k2) - (b2 s + k2)^2."""
    sj = 1j * w
    z2 = M2 * sj**2 + B2 * sj + K2
    c = B2 * sj + K2
    det = (M1 * sj**2 + (B1 + B2) * sj + K1 + K2) * z2 - c**2
    return z2 / det, c / det


def grid_extremum(lo: float, hi: float, largest: bool) -> float:
    """The frequency of the extremum of |H1| in [lo, hi]: dense grids, zoomed four times."""
    for _ in range(4):
        w = np.linspace(lo, hi, 20_001)
        mag = np.abs(textbook_418(w)[0])
        j = int(np.argmax(mag) if largest else np.argmin(mag))
        j = min(max(j, 1), w.size - 2)
        lo, hi = w[j - 1], w[j + 1]
    return float(w[j])


@functools.cache
def peaks_418() -> num.Peaks:
    ss = num.bind(linear(TWO)).state_space(outputs=["x1", "x2"])
    return num.peaks(ss, "x1")


def test_418_transfer_functions():
    m1, m2, k1, k2, b1, b2 = (symbol(TWO, n) for n in ("m1", "m2", "k1", "k2", "b1", "b2"))
    det = (m1 * s**2 + (b1 + b2) * s + k1 + k2) * (m2 * s**2 + b2 * s + k2) - (b2 * s + k2) ** 2
    assert zero(eg.transfer(linear(TWO), "F", "x1").expr - (m2 * s**2 + b2 * s + k2) / det)
    assert zero(eg.transfer(linear(TWO), "F", "x2").expr - (b2 * s + k2) / det)


def test_418_relative_maximum_of_m1():
    w_max = grid_extremum(1.0, 3.0, largest=True)
    h1, h2 = textbook_418(np.array([w_max]))
    first = peaks_418().resonances[0]
    assert close(first.omega, w_max, 1e-6)
    assert close(first.magnitude_of("x1"), abs(h1[0]), 1e-6)
    assert close(first.magnitude_of("x2"), abs(h2[0]), 1e-6)
    assert len(peaks_418().resonances) == 2  # the second mode's peak near 102 rad/s
    assert close(peaks_418().resonances[1].omega, grid_extremum(101.0, 103.0, largest=True), 1e-6)


def test_418_relative_minimum_of_m1():
    w_min = grid_extremum(95.0, 101.5, largest=False)
    h1, h2 = textbook_418(np.array([w_min]))
    (notch,) = peaks_418().antiresonances
    assert close(notch.omega, w_min, 1e-6)
    assert close(notch.magnitude_of("x1"), abs(h1[0]), 1e-4)
    assert close(notch.magnitude_of("x2"), abs(h2[0]), 1e-6)


def test_418_zeros_and_damping_ratios():
    # zeros of H1: m2 s^2 + b2 s + k2, wz = sqrt(k2/m2) = 100 rad/s, zeta_z = b2/(2 sqrt(k2 m2)) = 0.005
    z = next(
        r for r in num.bind(eg.transfer(linear(TWO), "F", "x1"), load(TWO)).zeros if r.imag > 0
    )
    assert close(abs(z), math.sqrt(K2 / M2), 1e-9)
    assert close(-z.real / abs(z), B2 / (2 * math.sqrt(K2 * M2)), 1e-9)
    # poles: the roots of the textbook determinant
    poly = np.polysub(
        np.polymul([M1, B1 + B2, K1 + K2], [M2, B2, K2]), np.polymul([B2, K2], [B2, K2])
    )
    expected = np.sort_complex(np.roots(poly))
    got = np.sort_complex(num.bind(eg.transfer(linear(TWO), "F", "x1"), load(TWO)).poles)
    assert np.allclose(got, expected, rtol=1e-9)


# -- 4.19 Propeller shaft ------------------------------------------------------------------

PROP = "4.19_propeller_shaft.toml"


def test_419_transfer_function_and_natural_frequency():
    # omega/Omega = (c s + k)/(J s^2 + c s + k), wn = sqrt(k/J), zeta = c/(2 sqrt(k J))
    J, k, c = (symbol(PROP, n) for n in ("J", "k", "c"))
    H = eg.transfer(linear(PROP), "Omega", "omega")
    assert zero(H.expr - (c * s + k) / (J * s**2 + c * s + k))
    assert zero(num.natural_frequency(H) - sp.sqrt(k / J))
    assert zero(num.damping_ratio(H) - c / (2 * sp.sqrt(k * J)))
    assert H.dc_gain() == 1


def test_419_numbers_with_the_assumed_values():
    J, k, c = 0.6, 2e4, 2.2  # assumed in the file: kg m^2, N m/rad, N m s/rad
    H = num.bind(eg.transfer(linear(PROP), "Omega", "omega"), load(PROP))
    assert close(num.natural_frequency(H), math.sqrt(k / J), TIGHT)
    assert close(num.damping_ratio(H), c / (2 * math.sqrt(k * J)), TIGHT)
    # amplitude ratio |H(j w)| = sqrt(k^2 + (c w)^2) / sqrt((k - J w^2)^2 + (c w)^2) at the cruise firing frequency
    w = 2 * math.pi * 2 * 2400 / 60  # n_f = 2 firings per revolution at 2400 rev/min
    expected = math.hypot(k, c * w) / math.hypot(k - J * w**2, c * w)
    assert close(num.amplitude_ratio(H, w), expected, 1e-9)
