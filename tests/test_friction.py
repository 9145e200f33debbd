"""Coulomb friction with stick-slip, rigid stops with restitution and gear backlash (issue 14).

Every expected value is worked here by hand (closed forms, a root of a hand-written
kinematic equation), never taken from eomgen's output.
"""

from __future__ import annotations

import itertools
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

import eomgen as eg
from eomgen.derivation.modes import stick_force
from eomgen.errors import DeclarationError, ModelError, SimulationError
from eomgen.notation import t

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ROOT / "systems"

BELT = {"m": 1.0, "k": 100.0, "mu_s": 0.5, "mu_k": 0.3, "g": 9.81}
V_B = 0.2


def _row(sim: eg.numeric.results.Simulation, label: str) -> np.ndarray:  # type: ignore[name-defined]
    return np.asarray(sim.x[sim.state_labels.index(label)])


@pytest.fixture(scope="module")
def belt() -> tuple[eg.System, object]:
    system = eg.load(SYSTEMS / "belt_stick_slip.toml")
    sim = eg.simulate(system, 4.0, inputs={"v_b": V_B}, points=801)
    return system, sim


def test_stick_slip_period_is_the_hand_worked_one(belt: tuple) -> None:  # type: ignore[type-arg]
    """Stick while the spring force grows from its lowest value to mu_s N, slip half round."""
    _, sim = belt
    m, k, g = BELT["m"], BELT["k"], BELT["g"]
    w = math.sqrt(k / m)
    x_s, x_k = BELT["mu_s"] * m * g / k, BELT["mu_k"] * m * g / k
    a = x_s - x_k  # slip starts at x_s with the belt's speed, about the kinetic equilibrium
    # x - x_k = a cos(w s) + (v_b/w) sin(w s); the speed returns to v_b at w s = 2 pi - 2 psi
    psi = math.atan2(a * w, V_B)
    slip = (2 * math.pi - 2 * psi) / w
    stick = 2 * a / V_B  # from the mirror point 2 x_k - x_s back up to x_s at the belt's speed
    sticks = [e.time for e in sim.events if e.kind == "stick"]
    slips = [e.time for e in sim.events if e.kind == "slip"]
    assert len(sticks) >= 4
    periods = np.diff(sticks[1:])  # the first cycle starts from rest at x = 0
    assert periods == pytest.approx(stick + slip, rel=1e-8)
    for t_slip, t_stick in zip(slips[1:], sticks[2:], strict=False):
        assert t_stick - t_slip == pytest.approx(slip, rel=1e-7)
    x = sim.output("x")
    peaks = [
        float(x[np.flatnonzero(sim.t == e.time)[0]]) for e in sim.events if "maximum" in e.detail
    ]
    assert peaks[1:] == pytest.approx([x_k + math.hypot(a, V_B / w)] * (len(peaks) - 1), rel=1e-9)


def test_stick_phases_stay_within_static_friction(belt: tuple) -> None:  # type: ignore[type-arg]
    system, sim = belt
    N = BELT["m"] * BELT["g"]
    mode, force = _row(sim, "mode(belt_friction)"), _row(sim, "force(belt_friction)")
    x = _row(sim, "x")
    stuck = mode == 0
    assert stuck.sum() > 50
    assert (~stuck).sum() > 50
    assert np.all(np.abs(force[stuck]) <= BELT["mu_s"] * N * (1 + 1e-9))
    # while stuck, the block moves with the belt (constant speed): F = k x, by hand
    assert force[stuck] == pytest.approx(BELT["k"] * x[stuck], rel=1e-9, abs=1e-9)
    assert np.all(np.abs(np.abs(force[~stuck]) - BELT["mu_k"] * N) < 1e-12)
    # the symbolic stick force of the derivation, evaluated, is the numeric one
    formula = stick_force(eg.derive(system).eom, system.element("belt_friction"))
    xs, k = sp.Function("x")(t), sp.Symbol("k", positive=True)
    m, v_b = sp.Symbol("m", positive=True), sp.Function("v_b")(t)
    assert sp.simplify(formula - (k * xs + m * v_b.diff(t))) == 0


def test_slip_dissipates_mu_k_n_times_the_sliding_distance_and_energy_balances(
    belt: tuple,  # type: ignore[type-arg]
) -> None:
    _, sim = belt
    m, k, N = BELT["m"], BELT["k"], BELT["m"] * BELT["g"]
    tt, x, v = sim.t, _row(sim, "x"), _row(sim, "velocity(x)")
    e = _row(sim, "b") - x  # extension x_b - x_a of the friction element
    mode, force = _row(sim, "mode(belt_friction)"), _row(sim, "force(belt_friction)")
    dissipated = _row(sim, "dissipated(belt_friction)")
    # within a slip phase e is monotonic: mu_k N ∫|e'| dt is mu_k N times the distance slid
    sliding = (mode[:-1] != 0) & (mode[1:] == mode[:-1])
    by_hand = BELT["mu_k"] * N * np.cumsum(np.r_[0.0, np.where(sliding, np.abs(np.diff(e)), 0.0)])
    assert dissipated[-1] == pytest.approx(by_hand[-1], rel=1e-6)
    assert dissipated == pytest.approx(by_hand, rel=1e-6, abs=1e-9)
    # the belt's work: it pushes the block with F (piecewise linear in t: trapezoids are exact)
    work = V_B * np.r_[0.0, np.cumsum(np.diff(tt) * (force[1:] + force[:-1]) / 2)]
    energy = m * v**2 / 2 + k * x**2 / 2 + by_hand
    assert np.abs(energy - work).max() <= 1e-6 * np.abs(work).max()


def test_friction_newton_equals_lagrange_including_the_mode_equations() -> None:
    for name in ("belt_stick_slip", "bouncing_ball", "backlash_drive"):
        system = eg.load(SYSTEMS / f"{name}.toml")
        dl, dn = eg.derive(system), eg.derive(system, method="newton")
        assert dl.eom.equivalent(dn.eom)
        modes_l = [s for s in dl.steps if s.kind == "mode"]
        modes_n = [s for s in dn.steps if s.kind == "mode"]
        assert [s.title for s in modes_l] == [s.title for s in modes_n] != []
        for a, b in zip(modes_l, modes_n, strict=True):
            assert all(
                sp.simplify(p.rhs - q.rhs) == 0
                for p, q in zip(a.equations, b.equations, strict=True)
            )


def test_stick_force_of_a_block_on_a_block_and_its_breakaway_time() -> None:
    """m2 on m1, P on m1, frictionless floor: stuck, both accelerate at P/(m1+m2)."""
    m1, m2, mu_s, mu_k, g, beta = 2.0, 1.0, 0.4, 0.3, 9.81, 5.0
    system = eg.System(
        "two blocks",
        (
            eg.Mass("m1", at="x1"),
            eg.Mass("m2", at="x2"),
            eg.Force("P", at="x1"),
            eg.Friction("top", between=("x1", "x2"), mu_k="mu_k", mu_s="mu_s", normal="N"),
        ),
    )
    P = sp.Function("P")(t)
    s_m1, s_m2 = sp.symbols("m1 m2", positive=True)
    for method in ("lagrange", "newton"):
        F = stick_force(eg.derive(system, method=method).eom, system.element("top"))
        # the top block needs m2 a; it is pushed by -T (node b of the element)
        assert sp.simplify(F + s_m2 * P / (s_m1 + s_m2)) == 0
    values = {"m1": m1, "m2": m2, "mu_s": mu_s, "mu_k": mu_k, "N": m2 * g}
    sim = eg.simulate(system, 3.0, values=values, inputs={"P": beta * t})
    slips = [e.time for e in sim.events if e.kind == "slip"]
    assert slips[0] == pytest.approx(mu_s * g * (m1 + m2) / beta, rel=1e-8)
    # after breakaway the top block accelerates at mu_k g
    after = sim.t > slips[0] + 0.05
    v2 = _row(sim, "velocity(x2)")
    a2 = np.diff(v2[after]) / np.diff(sim.t[after])
    assert a2[np.isfinite(a2)] == pytest.approx(mu_k * g, rel=1e-6)


def test_bouncing_ball_apexes_are_e_to_the_2n_times_h0() -> None:
    system = eg.load(SYSTEMS / "bouncing_ball.toml")
    e, g, h0 = 0.8, 9.81, 1.0
    sim = eg.simulate(system, 5.0, x0={"y": h0})
    y = sim.output("y")
    apexes = [  # the turning points are among the samples
        float(y[np.flatnonzero(sim.t == ev.time)[0]])
        for ev in sim.events
        if ev.kind == "turning point" and "maximum" in ev.detail
    ]
    assert apexes[:8] == pytest.approx([e ** (2 * n) * h0 for n in range(1, 9)], rel=1e-8)
    impacts = [ev.time for ev in sim.events if ev.kind == "impact"]
    t0 = math.sqrt(2 * h0 / g)
    hand = [t0 + 2 * t0 * sum(e**j for j in range(1, n + 1)) for n in range(6)]
    assert impacts[:6] == pytest.approx(hand, rel=1e-9)
    rest = next(ev.time for ev in sim.events if ev.kind == "rest")
    assert rest == pytest.approx(t0 * (1 + e) / (1 - e), rel=1e-5)  # the Zeno limit
    assert eg.numeric.engaged_at_end(sim, "floor")
    assert y.min() >= -1e-9
    assert abs(y[-1]) < 1e-9


def test_backlash_dead_time_after_a_reversal() -> None:
    system = eg.load(SYSTEMS / "backlash_drive.toml")
    J, c, b, omega, t_r = 0.02, 0.1, math.radians(2.0), 10.0, 1.0
    sim = eg.simulate(system, 1.5, inputs={"omega_m": [(0.0, omega), (t_r, -omega)]})
    kinds = [(ev.kind, ev.time) for ev in sim.events if ev.kind != "turning point"]
    assert kinds[0] == ("initial", 0.0)  # the log opens with the mode at t = 0: in the band
    assert kinds[1] == ("impact", pytest.approx(b / 2 / omega, rel=1e-9))  # from mid-band
    leave = next(tt for kind, tt in kinds if kind == "leave")
    closing = next(tt for kind, tt in kinds if kind == "impact" and tt > leave)
    assert leave == pytest.approx(t_r)
    # in the band the load coasts: w_p = omega exp(-s/tau), tau = J/c (the ratio cancels),
    # while the motor runs back at omega; the twist crosses b: omega s + omega tau (1 - e^-s/tau) = b
    tau = J / c
    dead = brentq(lambda s: omega * s + omega * tau * (1 - math.exp(-s / tau)) - b, 0, 1)
    assert closing - leave == pytest.approx(dead, rel=1e-7)
    assert dead == pytest.approx(b / (2 * omega), rel=1e-2)  # about b / relative speed
    late = sim.t > closing + 1e-3
    assert sim.output("theta_p")[late][-1] < sim.output("theta_p")[late][0]  # driven back


@pytest.mark.parametrize(
    ("element", "text"),
    [
        (lambda: eg.Friction("f", between=("x", eg.GROUND), mu_k=0.5, mu_s=0.3, normal=1), "'f'"),
        (lambda: eg.Stop("s", between=("x", eg.GROUND), gap=-0.1), "'s'"),
        (lambda: eg.Stop("s", between=("x", eg.GROUND), restitution=1.5), "restitution"),
        (lambda: eg.Backlash("bl", between=("a", "b"), band=0.1, restitution=-1), "'bl'"),
        (
            lambda: eg.System(
                "no g", (eg.Mass("m", at="x"), eg.Friction("f", between=("x", eg.GROUND), mu_k=0.2))
            ),
            "friction 'f': missing normal force",
        ),
    ],
)
def test_bad_values_are_refused_naming_the_element(element: object, text: str) -> None:
    with pytest.raises(ModelError, match=text):
        element()  # type: ignore[operator]


def test_two_frictions_on_the_same_relative_motion_are_refused() -> None:
    system = eg.System(
        "twice",
        (
            eg.Mass("m", at="x"),
            eg.Friction("a", between=("x", eg.GROUND), mu_k=0.2, normal=1),
            eg.Friction("b", between=(eg.GROUND, "x"), mu_k=0.3, normal=1),
        ),
    )
    with pytest.raises(ModelError, match="'a' and 'b' act on the same relative motion"):
        eg.derive(system)


def test_symbolic_coefficients_are_checked_when_bound() -> None:
    system = eg.System(
        "s",
        (
            eg.Mass("m", at="x"),
            eg.Friction("pad", between=("x", eg.GROUND), mu_k="mu_k", mu_s="mu_s", normal="N"),
        ),
    )
    with pytest.raises(ModelError, match="friction 'pad': need 0 < mu_k <= mu_s"):
        eg.simulate(system, 1.0, values={"m": 1, "mu_k": 0.5, "mu_s": 0.2, "N": 1})


_BAD = {
    "mu": (
        'kind = "friction"\nname = "pad"\nbetween = ["x", "ground"]\nmu_k = 0.5\nmu_s = 0.2\nnormal = 3',
        "pad",
    ),
    "gap": ('kind = "stop"\nname = "wall"\nbetween = ["x", "ground"]\ngap = -0.1', "wall"),
    "e": ('kind = "stop"\nname = "wall"\nbetween = ["x", "ground"]\nrestitution = 2', "wall"),
    "normal": ('kind = "friction"\nname = "pad"\nbetween = ["x", "ground"]\nmu_k = 0.5', "pad"),
}


@pytest.mark.parametrize("case", sorted(_BAD))
def test_cli_refuses_bad_files_in_one_line(case: str, tmp_path: Path) -> None:
    element, name = _BAD[case]
    path = tmp_path / f"{case}.toml"
    path.write_text(
        '[system]\nname = "bad"\n\n[[elements]]\nkind = "mass"\nname = "m"\nat = "x"\nm = 1\n\n'
        f"[[elements]]\n{element}\n"
    )
    with pytest.raises((ModelError, DeclarationError), match=name):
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
    assert name in run.stderr


def test_switch_limit_stops_with_the_reason(tmp_path: Path) -> None:
    system = eg.load(SYSTEMS / "belt_stick_slip.toml")
    with pytest.raises(SimulationError, match="chattering or a Zeno sequence") as err:
        eg.simulate(system, 3.0, inputs={"v_b": V_B}, max_switches=5)
    assert err.value.simulation is not None
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "eomgen",
            "simulate",
            "systems/belt_stick_slip.toml",
            "--input",
            "v_b=0.2",
            "--t-final",
            "3",
            "--max-switches",
            "5",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
        check=False,
    )
    assert run.returncode == 2
    assert len(run.stderr.strip().splitlines()) == 1
    assert "more than 5 mode switches" in run.stderr


def test_compliant_backlash_crosses_the_band_and_meshes_for_half_a_period() -> None:
    """A free pinion J in the play of a mesh of stiffness k, the motor held still."""
    J, k, b, w0 = 0.01, 400.0, 0.04, 2.0
    system = eg.System(
        "play",
        (
            eg.Motion("omega_m", at="theta_m", kind="velocity"),
            eg.Backlash("mesh", between=("theta_m", "theta_p"), band="b", k="k"),
            eg.Inertia("J", at="theta_p"),
        ),
    )
    sim = eg.simulate(system, 0.2, values={"J": J, "k": k, "b": b}, x0={"velocity(theta_p)": w0})
    switches = [(e.kind, e.time) for e in sim.events if e.kind in ("open", "close")]
    contact = math.pi * math.sqrt(J / k)  # half a period of J on the mesh spring
    t1 = b / 2 / w0
    hand = [("close", t1), ("open", t1 + contact), ("close", t1 + contact + b / w0)]
    assert [kind for kind, _ in switches[:3]] == [kind for kind, _ in hand]
    assert [tt for _, tt in switches[:3]] == pytest.approx([tt for _, tt in hand], rel=1e-8)
    v = _row(sim, "velocity(theta_p)")
    assert v[(sim.t > t1 + contact + 1e-4) & (sim.t < t1 + contact + b / w0 - 1e-4)] == (
        pytest.approx(-w0, rel=1e-8)
    )


@pytest.mark.parametrize("seed", range(6))
def test_random_networks_with_friction_newton_equals_lagrange(seed: int) -> None:
    import random

    rng = random.Random(seed)
    nodes = [f"x{i}" for i in range(rng.randint(1, 3))]
    elements: list[object] = [eg.Mass(f"m{i}", at=n) for i, n in enumerate(nodes)]
    elements.append(eg.Motion("v_b", at="belt", kind="velocity"))
    ends = [*nodes, eg.GROUND, "belt"]
    pairs = {frozenset(rng.sample(ends, 2)) for _ in range(rng.randint(1, 3))}
    for j, (a, b) in enumerate(sorted(tuple(sorted(p)) for p in pairs)):
        elements.append(
            eg.Friction(f"f{j}", between=(a, b), mu_k=f"mu_k{j}", mu_s=f"mu_s{j}", normal=f"N{j}")
        )
    for j, n in enumerate(nodes):
        other = rng.choice([eg.GROUND, *(x for x in ends if x != n)])
        elements.append(eg.Spring(f"k{j}", between=(n, other)))
        elements.append(eg.Damper(f"c{j}", between=(n, rng.choice([eg.GROUND, "belt"]))))
    elements.append(eg.Force("P", at=nodes[0]))
    elements.append(eg.Damper("c_belt", between=(nodes[-1], "belt")))
    system = eg.System(f"random {seed}", tuple(elements))  # type: ignore[arg-type]
    dl, dn = eg.derive(system), eg.derive(system, method="newton")
    assert dl.eom.equivalent(dn.eom)
    for f in system.of_type(eg.Friction):
        if not any(n in nodes for n in f.between):  # type: ignore[attr-defined]
            continue  # between the belt and the ground: nothing moves
        a = stick_force(dl.eom, f)  # type: ignore[arg-type]
        assert sp.simplify(a - stick_force(dn.eom, f)) == 0  # type: ignore[arg-type]


def test_rotational_stop_impact_time_and_rebound_amplitude() -> None:
    """A door on a torsional spring released at phi0 strikes a stop at -g (restitution r)."""
    J, k, g, r, phi0 = 4.0, 20.0, 0.3, 0.5, 0.5
    system = eg.System(
        "door",
        (
            eg.Inertia("J", at="phi"),
            eg.TorsionalSpring("k", between=("phi", eg.GROUND)),
            eg.RotationalStop("end_stop", between=(eg.GROUND, "phi"), gap=g, restitution=r),
        ),
    )
    sim = eg.simulate(system, 3.0, values={"J": J, "k": k}, x0={"phi": phi0})
    w = math.sqrt(k / J)
    t_hit = math.acos(-g / phi0) / w  # phi0 cos(w t) = -g
    speed = phi0 * w * math.sin(w * t_hit)
    impact = next(e for e in sim.events if e.kind == "impact")
    assert impact.time == pytest.approx(t_hit, rel=1e-9)
    phi = sim.output("phi")
    top = next(e.time for e in sim.events if "maximum" in e.detail)
    amplitude = math.hypot(g, r * speed / w)  # from -g with r*speed, about phi = 0
    assert phi[np.flatnonzero(sim.t == top)[0]] == pytest.approx(amplitude, rel=1e-8)


def test_energy_balance_with_a_damper_kinetic_potential_damper_friction_equals_source_work() -> (
    None
):
    """Block on a belt with a spring and a damper to the wall; each term worked from samples."""
    m, k, c, mu_s, mu_k, g, v_b = 1.0, 100.0, 0.8, 0.5, 0.3, 9.81, 0.2
    system = eg.System(
        "belt with damper",
        (
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", eg.GROUND)),
            eg.Damper("c", between=("x", eg.GROUND)),
            eg.Friction("pad", between=("x", "b"), mu_k="mu_k", mu_s="mu_s"),
            eg.Motion("v_b", at="b", kind="velocity"),
        ),
        gravity=sp.Symbol("g"),
    )
    values = {"m": m, "k": k, "c": c, "mu_s": mu_s, "mu_k": mu_k, "g": g}
    sim = eg.simulate(system, 2.0, values=values, inputs={"v_b": v_b}, points=8001)
    from scipy.integrate import simpson

    tt, x, v = sim.t, _row(sim, "x"), _row(sim, "velocity(x)")
    force, mode = _row(sim, "force(pad)"), _row(sim, "mode(pad)")
    assert (mode == 0).any()
    assert (mode != 0).any()
    cuts = [0, *(np.flatnonzero(np.diff(tt) == 0) + 1), len(tt)]  # switches are sampled twice
    pieces = [slice(a, b) for a, b in itertools.pairwise(cuts) if b - a > 2]

    def integral(f: np.ndarray) -> float:  # smooth within each piece between switches
        return sum(float(simpson(f[s], x=tt[s])) for s in pieces)

    damper = integral(c * v**2)
    friction = integral(np.where(mode != 0, mu_k * m * g * np.abs(v_b - v), 0.0))
    work = integral(force * v_b)  # the belt pushes the block with F
    kinetic, potential = m * v[-1] ** 2 / 2, k * x[-1] ** 2 / 2
    assert friction == pytest.approx(float(_row(sim, "dissipated(pad)")[-1]), rel=1e-6)
    assert kinetic + potential + damper + friction == pytest.approx(work, rel=1e-6)


def test_friction_with_a_contact_slide_into_a_fender_and_back() -> None:
    """A block slides on the floor (mu_k m g) into a fender spring k across a gap d."""
    m, v0, mu_k, g, k, d = 1.0, 3.0, 0.2, 9.81, 1000.0, 0.5
    system = eg.System(
        "slide",
        (
            eg.Mass("m", at="x"),
            eg.Friction("floor", between=(eg.GROUND, "x"), mu_k=mu_k, mu_s=0.3),
            eg.Contact("fender", between=("x", eg.GROUND), gap=d),
        ),
        gravity=sp.Float(g),
    )
    sim = eg.simulate(
        system, 1.0, values={"m": m, "fender": k, "c_fender": 0}, x0={"velocity(x)": v0}
    )
    F = mu_k * m * g
    a = F / m
    v1 = math.sqrt(v0**2 - 2 * a * d)  # at the fender
    delta = (-F + math.sqrt(F**2 + k * m * v1**2)) / k  # m v1^2/2 = k delta^2/2 + F delta
    v2 = math.sqrt((k * delta**2 - 2 * F * delta) / m)  # back at the gap
    close = next(e.time for e in sim.events if e.kind == "close")
    reverse = next(e.time for e in sim.events if e.kind == "slip")
    opened = next(e.time for e in sim.events if e.kind == "open")
    assert close == pytest.approx((v0 - v1) / a, rel=1e-9)
    x, v = sim.output("x"), _row(sim, "velocity(x)")
    assert x[np.flatnonzero(sim.t == reverse)[0]] == pytest.approx(d + delta, rel=1e-8)
    assert v[np.flatnonzero(sim.t == opened)[-1]] == pytest.approx(-v2, rel=1e-7)
    assert not eg.numeric.engaged_at_end(sim, "fender")


def test_a_block_held_against_a_wall_on_a_rough_floor() -> None:
    # The stop and the friction hold the same motion once the block rests on the wall
    # (statically indeterminate; the wall carries the push). It used to stop the run
    # with numpy's "Singular matrix".
    system = eg.System(
        "slide",
        (
            eg.Mass("m", at="x"),
            eg.Friction("f", between=("x", eg.GROUND), mu_k=0.2, normal=1),
            eg.Stop("wall", between=("x", eg.GROUND), gap=0.5),
            eg.Force("P", at="x"),
        ),
    )
    push = [(0.0, 0.0), (1.0, 0.5), (2.0, -0.5)]  # into the wall from 1 s, away from 2 s
    sim = eg.simulate(system, 3.0, values={"m": 1}, x0={"velocity(x)": 2.0}, inputs={"P": push})
    # sliding at 2 m/s against mu_k N = 0.2 N: x = 2 t - 0.1 t^2 reaches the wall at 0.5 m
    hit = next(e.time for e in sim.events if e.kind == "impact")
    assert hit == pytest.approx((2.0 - math.sqrt(4.0 - 0.2)) / 0.2, rel=1e-9)
    x = sim.output("x")
    held = (sim.t > hit + 1e-6) & (sim.t < 2.0)
    assert x[held] == pytest.approx(0.5, abs=1e-9)
    assert x.max() <= 0.5 + 1e-9
    # pulled away from 2 s: m x'' = -0.5 + mu_k N, so x(3) = 0.5 - 0.3 / 2
    assert x[-1] == pytest.approx(0.5 - 0.15, rel=1e-8)
    # the log: the impact stops the slip (a stick at the same instant); the breakaway at the
    # jump of P slips the way the new load pulls (away from the wall), once
    log = [(e.kind, e.element) for e in sim.events if e.kind != "turning point"]
    assert log[2:4] == [("impact", "wall"), ("stick", "f")]
    slips = [e for e in sim.events if e.kind == "slip"]
    assert [round(e.time, 9) for e in slips] == [1.0, 2.0]
    assert not any("reverses" in e.detail for e in slips)


def test_an_impact_that_reverses_a_slip_is_logged() -> None:
    # sliding at 2 m/s into a wall with restitution 0.5: it leaves at 0.5 times the
    # impact speed, sqrt(4 - 2 * 0.2 * 0.5) = sqrt(3.8), and the friction turns with it
    system = eg.System(
        "bounce",
        (
            eg.Mass("m", at="x"),
            eg.Friction("f", between=("x", eg.GROUND), mu_k=0.2, normal=1),
            eg.Stop("wall", between=("x", eg.GROUND), gap=0.5, restitution=0.5),
        ),
    )
    sim = eg.simulate(system, 2.0, values={"m": 1}, x0={"velocity(x)": 2.0})
    log = [(e.kind, e.element, e.detail) for e in sim.events if e.kind != "turning point"]
    assert [k for k, _, _ in log] == ["initial", "initial", "impact", "slip"]
    assert log[3][2] == "the impact at 'wall' reverses the slip"
    v = _row(sim, "velocity(x)")
    hit = sim.events[2].time
    after = sim.t > hit + 1e-9
    # back from the wall: v = -0.5 sqrt(3.8) + mu_k N t / m (friction now pushes +x)
    expected = -0.5 * math.sqrt(3.8) + 0.2 * (sim.t[after] - hit)
    assert v[after] == pytest.approx(expected, rel=1e-8)
