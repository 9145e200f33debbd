"""Rotational Coulomb friction: a brake (to the frame) and a slipping clutch (issue 14).

Every expected value is worked here by hand from the textbook formulas of a brake and a
clutch with a constant slipping torque (stop time, lock-up time, the energy dissipated,
the locked torque share), never taken from eomgen's output.
"""

from __future__ import annotations

import random
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.derivation.modes import stick_force
from eomgen.errors import DeclarationError, ModelError

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ROOT / "systems"

# flywheel_brake.toml: J = 2, N = 500, r = 0.15, mu_k = 0.3, mu_s = 0.4
J, T_K, T_S = 2.0, 0.3 * 500 * 0.15, 0.4 * 500 * 0.15  # 22.5 and 30 N*m
OMEGA0 = 30.0
# clutch_engagement.toml: J1 = 0.5, J2 = 1.5, T_k = 20, T_s = 25
J1, J2, CK, CS = 0.5, 1.5, 20.0, 25.0
OMEGA1 = 100.0


def _row(sim: object, label: str) -> np.ndarray:
    return np.asarray(sim.x[sim.state_labels.index(label)])  # type: ignore[attr-defined]


def _slip_integral(sim: object, rate: np.ndarray, mode: np.ndarray) -> float:
    """The trapezoid integral of |rate| over the slip samples (exact for piecewise-linear rates)."""
    t = np.asarray(sim.t)  # type: ignore[attr-defined]
    total = 0.0
    for k in range(len(t) - 1):
        if mode[k] != 0 or mode[k + 1] != 0:
            total += 0.5 * (abs(rate[k]) + abs(rate[k + 1])) * (t[k + 1] - t[k])
    return total


@pytest.fixture(scope="module")
def brake() -> eg.System:
    return eg.load(SYSTEMS / "flywheel_brake.toml")


@pytest.fixture(scope="module")
def clutch() -> eg.System:
    return eg.load(SYSTEMS / "clutch_engagement.toml")


def test_spin_down_stops_after_J_omega0_over_Tk(brake: eg.System) -> None:
    sim = eg.simulate(brake, 4.0, x0={"velocity(theta)": OMEGA0}, points=401)
    sticks = [e.time for e in sim.events if e.kind == "stick"]
    assert sticks == pytest.approx([J * OMEGA0 / T_K], rel=1e-9)  # 2.6667 s
    theta = _row(sim, "theta")
    assert theta[-1] == pytest.approx(J * OMEGA0**2 / (2 * T_K), rel=1e-8)  # 40 rad
    omega, mode = _row(sim, "velocity(theta)"), _row(sim, "mode(brake)")
    dissipated = _row(sim, "dissipated(brake)")
    assert dissipated[-1] == pytest.approx(0.5 * J * OMEGA0**2, rel=1e-9)  # all of it: 900 J
    # energy balance of the slip phase: T_k * integral |omega_rel| dt, at every sample
    assert dissipated[-1] == pytest.approx(T_K * _slip_integral(sim, omega, mode), rel=1e-6)
    kinetic = 0.5 * J * omega**2
    assert np.max(np.abs(kinetic + dissipated - 0.5 * J * OMEGA0**2)) < 1e-6 * 0.5 * J * OMEGA0**2


def test_brake_holds_below_Ts_and_breaks_away_at_Ts(brake: eg.System) -> None:
    held = eg.simulate(brake, 2.0, inputs={"T": 25.0}, points=101)  # 25 < T_s = 30
    assert not [e for e in held.events if e.kind == "slip"]
    assert np.max(np.abs(_row(held, "theta"))) < 1e-9
    force = _row(held, "force(brake)")
    assert np.all(np.abs(force) <= T_S)
    assert np.abs(force) == pytest.approx(25.0, rel=1e-9)  # the brake carries the whole torque
    ramp = eg.simulate(brake, 4.0, inputs={"T": lambda tt: 10.0 * tt}, points=401)
    slips = [e.time for e in ramp.events if e.kind == "slip"]
    assert slips == pytest.approx([T_S / 10.0], rel=1e-7)  # |10 t| reaches T_s at 3 s
    mode, force = _row(ramp, "mode(brake)"), _row(ramp, "force(brake)")
    assert np.all(np.abs(force[mode == 0]) <= T_S * (1 + 1e-9))
    # slipping: J theta'' = 10 t - T_k from t_b = 3 s, so omega = (5 (t^2 - t_b^2) - T_k (t - t_b)) / J
    tb, tt = T_S / 10.0, 4.0
    omega_end = (5.0 * (tt**2 - tb**2) - T_K * (tt - tb)) / J
    assert _row(ramp, "velocity(theta)")[-1] == pytest.approx(omega_end, rel=1e-7)


def test_clutch_lock_up_time_and_dissipated_energy(clutch: eg.System) -> None:
    sim = eg.simulate(clutch, 3.0, x0={"velocity(theta_1)": OMEGA1}, points=601)
    sticks = [e.time for e in sim.events if e.kind == "stick"]
    t_lock = J1 * J2 * OMEGA1 / (CK * (J1 + J2))  # 1.875 s
    assert sticks == pytest.approx([t_lock], rel=1e-9)
    w1, w2 = _row(sim, "velocity(theta_1)"), _row(sim, "velocity(theta_2)")
    common = J1 * OMEGA1 / (J1 + J2)  # momentum kept: 25 rad/s
    assert (w1[-1], w2[-1]) == pytest.approx((common, common), rel=1e-9)
    dissipated = _row(sim, "dissipated(clutch)")
    lost = 0.5 * J1 * J2 / (J1 + J2) * OMEGA1**2  # 1875 J
    assert dissipated[-1] == pytest.approx(lost, rel=1e-9)
    mode = _row(sim, "mode(clutch)")
    assert dissipated[-1] == pytest.approx(CK * _slip_integral(sim, w2 - w1, mode), rel=1e-6)
    kinetic = 0.5 * J1 * w1**2 + 0.5 * J2 * w2**2
    assert np.max(np.abs(kinetic + dissipated - 0.5 * J1 * OMEGA1**2)) < 1e-6 * lost


def test_locked_clutch_carries_its_share_and_slips_beyond_Ts(clutch: eg.System) -> None:
    # a motor torque ramp 10 t from rest: locked, the clutch carries J2/(J1+J2) of it
    sim = eg.simulate(clutch, 4.0, inputs={"T_m": lambda tt: 10.0 * tt}, points=401)
    slips = [e.time for e in sim.events if e.kind == "slip"]
    t_b = CS * (J1 + J2) / (J2 * 10.0)  # 0.75 * 10 t = T_s at 3.333 s
    assert slips == pytest.approx([t_b], rel=1e-7)
    t, mode, force = np.asarray(sim.t), _row(sim, "mode(clutch)"), _row(sim, "force(clutch)")
    stuck = mode == 0
    assert np.all(np.abs(force[stuck]) <= CS * (1 + 1e-9))
    assert np.abs(force[stuck]) == pytest.approx(J2 / (J1 + J2) * 10.0 * t[stuck], abs=1e-9)
    # slipping from t_b: J2 w2' = T_k, J1 w1' = 10 t - T_k; both at 5 t_b^2 / (J1 + J2) then
    w0, tt = 5.0 * t_b**2 / (J1 + J2), 4.0
    w1 = w0 + (5.0 * (tt**2 - t_b**2) - CK * (tt - t_b)) / J1
    w2 = w0 + CK * (tt - t_b) / J2
    end = (_row(sim, "velocity(theta_1)")[-1], _row(sim, "velocity(theta_2)")[-1])
    assert end == pytest.approx((w1, w2), rel=1e-7)


def test_mode_equations_by_hand_and_newton_equals_lagrange(clutch: eg.System) -> None:
    newton, lagrange = (eg.derive(clutch, method=m) for m in ("newton", "lagrange"))
    assert sp.simplify(newton.eom.mass_matrix - lagrange.eom.mass_matrix) == sp.zeros(2, 2)
    assert sp.simplify(newton.eom.forcing - lagrange.eom.forcing) == sp.zeros(2, 1)
    el = clutch.element("clutch")
    by_newton, by_lagrange = (stick_force(d.eom, el) for d in (newton, lagrange))
    # by hand: J1 a = T_m + T, J2 a = -T (the tension pulls the two shafts together)
    j1, j2 = sp.symbols("J1 J2", positive=True)
    tm = sp.Function("T_m")(eg.t)
    assert sp.simplify(by_newton - (-j2 * tm / (j1 + j2))) == 0
    assert sp.simplify(by_newton - by_lagrange) == 0
    steps = {
        m: [s for s in d.steps if s.kind == "mode"] for m, d in (("n", newton), ("l", lagrange))
    }
    assert [s.title for s in steps["n"]] == [
        "Friction clutch: slip mode",
        "Friction clutch: stick mode",
        "Friction clutch: breakaway",
    ]
    assert [s.equations for s in steps["n"]] == [s.equations for s in steps["l"]]


@pytest.mark.parametrize("seed", range(4))
def test_random_shaft_chains_newton_equals_lagrange(seed: int) -> None:
    """Shafts in a chain of springs, dampers, brakes and clutches: both methods, all stick forces."""
    rng = random.Random(seed)
    n = rng.randint(2, 4)
    nodes = [f"th{i}" for i in range(n)]
    elements: list[object] = [eg.Inertia(f"J{i}", at=q) for i, q in enumerate(nodes)]
    elements.append(eg.Torque("T", at=nodes[0]))
    elements.append(eg.RotationalFriction("brake", between=(nodes[-1], eg.GROUND), torque_k="T_b"))
    for i in range(n - 1):
        pair = (nodes[i], nodes[i + 1])
        kind = rng.choice(("spring", "damper", "clutch"))
        if kind == "spring" or i == 0:
            elements.append(eg.TorsionalSpring(f"k{i}", between=pair))
        if kind == "damper":
            elements.append(eg.RotationalDamper(f"c{i}", between=pair))
        if kind == "clutch":
            elements.append(
                eg.RotationalFriction(
                    f"cl{i}", between=pair, mu_k="mu_k", mu_s="mu_s", normal=f"N{i}", radius="r"
                )
            )
    system = eg.System(f"chain{seed}", tuple(elements))  # type: ignore[arg-type]
    newton, lagrange = (eg.derive(system, method=m) for m in ("newton", "lagrange"))
    assert sp.simplify(newton.eom.mass_matrix - lagrange.eom.mass_matrix) == sp.zeros(n, n)
    assert sp.simplify(newton.eom.forcing - lagrange.eom.forcing) == sp.zeros(n, 1)
    for b in system.branches:
        if isinstance(b, eg.RotationalFriction):
            assert sp.simplify(stick_force(newton.eom, b) - stick_force(lagrange.eom, b)) == 0


def test_brake_stick_torque_is_the_applied_torque_by_hand(brake: eg.System) -> None:
    d = eg.derive(brake)
    T = sp.Function("T")(eg.t)
    # the tension F acts on theta (the first node) with +F: J theta'' = T + F, stuck F = -T
    assert sp.simplify(stick_force(d.eom, brake.element("brake")) + T) == 0
    el = brake.element("brake")
    values = {"mu_k": 0.3, "mu_s": 0.4, "N": 500, "r": 0.15}
    subs = {x: values[x.name] for x in el.slip_force.free_symbols | el.breakaway_force.free_symbols}
    assert float(el.slip_force.subs(subs)) == pytest.approx(T_K)  # mu_k N r_eff
    assert float(el.breakaway_force.subs(subs)) == pytest.approx(T_S)  # mu_s N r_eff


_BAD = {
    "mu_s below mu_k": "mu_k = 0.5\nmu_s = 0.3\nnormal = 10\nradius = 0.1",
    "negative radius": "mu_k = 0.3\nnormal = 10\nradius = -0.1",
    "missing normal force": "mu_k = 0.3\nradius = 0.1",
    "torque_s below torque_k": "torque_k = 5\ntorque_s = 4",
    "both forms": "torque_k = 5\nmu_k = 0.3\nnormal = 10\nradius = 0.1",
}


@pytest.mark.parametrize("case", sorted(_BAD))
def test_bad_brakes_are_refused_naming_the_element(case: str, tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(
        '[system]\nname = "bad"\n\n[[elements]]\nkind = "inertia"\nname = "J"\nat = "th"\nJ = 1\n\n'
        '[[elements]]\nkind = "rotational_friction"\nname = "shoe"\nbetween = ["th", "ground"]\n'
        f"{_BAD[case]}\n"
    )
    with pytest.raises((ModelError, DeclarationError), match="shoe"):
        eg.load(path)
    run = subprocess.run(
        [sys.executable, "-m", "eomgen", "derive", str(path)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
        check=False,
    )
    assert run.returncode == 2
    assert len(run.stderr.strip().splitlines()) == 1
    assert "shoe" in run.stderr


def test_bad_values_at_simulation_name_the_element(brake: eg.System) -> None:
    with pytest.raises(ModelError, match="friction 'brake': need 0 < mu_k <= mu_s"):
        eg.simulate(brake, 1.0, values={"mu_k": 0.5, "mu_s": 0.3})
    with pytest.raises(ModelError, match="friction 'brake': the effective radius must be positive"):
        eg.simulate(brake, 1.0, values={"r": -0.1})
