"""Cross-route agreement over the problem library.

For every file in ``systems/``, every input and every output (the declared
ones, every node's position and velocity, driven nodes included, every
coordinate's acceleration, every element force, the extension of every element
between two nodes, the reaction on the ground), the numbers
eomgen computes by independent routes must agree:

* the transfer function (fraction-free elimination of the bordered nodal
  matrix) against the state space, :math:`C(sI-A)^{-1}B + D` evaluated here
  with numpy at random complex s;
* the frequency response of the bound transfer function (its zeros, poles and
  gain) against that of the bound state space;
* the step response of the bound transfer function (its own companion
  realization) against that of the bound state space, and against
  ``simulate`` integrating the equations of motion (scipy's DOP853) with the
  step as the input. Gravity and preloads are removed by superposition: the
  simulation with the input minus the simulation without it. An input that
  enters through its rate (a damper on a prescribed motion) cannot be stepped
  by an integrator, so there all three routes take the same smooth rise
  u(t) = 1 - (1 + t/tau) exp(-t/tau) instead of the step.

Files whose equations are nonlinear (4.12) are linearized about the equilibrium
for a steady input u0 and simulated from that equilibrium with u0 + eps;
(sim(u0 + eps) - sim(u0)) / eps is compared with the linear step. Files
without an input (4.7, 4.2, 4.11) have nothing to compare here.

Each file is checked with its declared parameter values and with a random
set (parameters without a declared value always take random ones).
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
import eomgen.numeric as num

SYSTEMS_DIR = Path(__file__).resolve().parents[1] / "systems"
SYSTEMS = sorted(SYSTEMS_DIR.glob("*.toml"))
POINTS = 241
#: steady input about which a nonlinear file is linearized, and the small step on it
U0, EPS = 1.0, 1e-4


def _values(system: eg.System, rng: np.random.Generator, randomize: bool) -> dict[str, float]:
    declared = {x.name: float(v) for x, v in num.parameter_values(system).items()}
    out = {}
    for x in sorted(system.symbols, key=str):
        v = declared.get(x.name)
        out[x.name] = float(rng.uniform(0.5, 2.0)) if v is None else v
        if randomize and v is not None and x.name != "g":
            out[x.name] = v * float(rng.uniform(0.6, 1.6))
    return out


def _outputs(system: eg.System, lin) -> list[str]:
    branches = {b.name for b in system.branches}
    outs = [f"force({o})" if o in branches else o for o in system.outputs]
    outs += list(system.node_names)  # the driven nodes too
    outs += [f"velocity({n})" for n in system.node_names]
    outs += [f"acceleration({n})" for n in lin.names]
    outs += [f"force({b})" for b in sorted(branches)]
    outs += [
        f"{b} - {a}" for e in system.branches for a, b in [e.between] if eg.GROUND not in e.between
    ]
    if any(eg.GROUND in e.between for e in system.branches):
        outs.append("reaction()")
    return list(dict.fromkeys(outs))


@functools.cache
def _symbolic(name: str):
    """Derive, linearize; the transfer functions; the state space of the proper outputs."""
    system = eg.load(SYSTEMS_DIR / f"{name}.toml")
    eom = eg.derive(system).eom
    driven = {w for w, _ in eom.rates}
    inputs = [u.func.__name__ for u in eom.inputs if u not in driven]
    if not inputs:
        return None
    point = {} if eom.is_linear else eg.equilibrium(eom, dict.fromkeys(inputs, U0))
    lin = eg.linearize(eom, point or None)
    tfs = {(u, o): eg.transfer(lin, u, o) for u in inputs for o in _outputs(system, lin)}
    # an output whose transfer function is improper (a damper force driven by a
    # prescribed position) has no state-space form: it must be refused, not wrong
    improper = sorted({o for (_, o), H in tfs.items() if H.relative_degree < 0})
    outs = [o for o in _outputs(system, lin) if o not in improper]
    return system, eom, inputs, lin, point, outs, improper, tfs, eg.state_space(lin, outputs=outs)


def _has_inputs(path: Path) -> bool:
    text = path.read_text()
    return any(f'kind = "{k}"' in text for k in ("force", "torque", "motion"))


def _non_smooth(path: Path) -> bool:
    """Friction, rigid stops, backlash: no linear route (tests/test_friction.py checks them)."""
    text = path.read_text()
    return any(
        f'kind = "{k}"' in text
        for k in ("friction", "rotational_friction", "stop", "rotational_stop", "backlash")
    )


WITH_INPUTS = [p.stem for p in SYSTEMS if _has_inputs(p) and not _non_smooth(p)]


def test_the_library_is_covered():
    # the files without a force, torque or motion have no input: free or gravity-driven only
    assert len(WITH_INPUTS) >= 18
    for p in SYSTEMS:
        if p.stem not in WITH_INPUTS and not _non_smooth(p):
            assert not eg.derive(eg.load(p)).eom.inputs, p.stem


@pytest.mark.parametrize("name", WITH_INPUTS)
def test_improper_outputs_are_refused_by_the_state_space(name):
    _, _, _, lin, _, _, improper, _, _ = _symbolic(name)
    for o in improper:
        with pytest.raises(eg.ModelError, match=r"improper|no proper state-space form"):
            eg.state_space(lin, outputs=[o])


@functools.cache
def _bound(name: str, randomize: bool):
    system, eom, inputs, lin, point, outs, _, tfs, ss = _symbolic(name)
    rng = np.random.default_rng(sum(map(ord, name)) + randomize)
    values = _values(system, rng, randomize)
    bss = num.bind(ss, values)
    btfs = {(u, o): num.bind(H, values) for (u, o), H in tfs.items() if o in outs}
    return system, eom, inputs, lin, point, values, outs, bss, btfs


def _scale(H) -> float:
    roots = np.r_[H.poles, H.zeros]
    roots = roots[np.abs(roots) > 0]
    return float(np.abs(roots).max()) if roots.size else 1.0


@pytest.mark.parametrize("randomize", [False, True], ids=["declared", "random"])
@pytest.mark.parametrize("name", WITH_INPUTS)
def test_transfer_function_equals_state_space(name, randomize):
    _, _, _, _, _, _, outs, ss, tfs = _bound(name, randomize)
    rng = np.random.default_rng(7)
    bad = []
    for (u, o), H in tfs.items():
        s = (rng.normal(size=5) + 1j * rng.normal(size=5)) * _scale(H)
        k, j = ss.input_index(u), outs.index(o)  # rows in the order asked
        eye = np.eye(ss.n_states)
        route = np.array([(ss.C @ np.linalg.solve(z * eye - ss.A, ss.B) + ss.D)[j, k] for z in s])
        direct = H.evaluate(s)
        err = np.abs(route - direct).max() / max(np.abs(direct).max(), 1e-300)
        if not err < 1e-7:
            bad.append(f"{u} -> {o}: relative difference {err:.2e}")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("randomize", [False, True], ids=["declared", "random"])
@pytest.mark.parametrize("name", WITH_INPUTS)
def test_frequency_response_both_routes(name, randomize):
    _, _, inputs, _, _, _, outs, ss, tfs = _bound(name, randomize)
    bad = []
    for u in inputs:
        scale = max(_scale(tfs[(u, o)]) for o in outs)
        w = np.geomspace(1e-2, 1e2, 60) * scale * 1.0137  # off any undamped pole
        by_ss = num.frequency_response(ss, w, input=u)
        for o in outs:
            H_tf = num.frequency_response(tfs[(u, o)], w).H[0]
            H_ss = by_ss.H[outs.index(o)]
            floor = max(1e-9 * np.abs(H_tf).max(), 1e-300)  # an output the input cannot move: 0
            err = np.abs(H_ss - H_tf) / np.maximum(np.abs(H_tf), floor)
            if not err.max() < 1e-7:
                bad.append(f"{u} -> {o}: relative difference {err.max():.2e}")
    assert not bad, "\n".join(bad)


def test_simulate_acceleration_of_a_massless_node():
    # F on mass M (spring K1 to ground); K2 from the mass to a massless node y,
    # held by a damper C to the ground. The node obeys C y' = K2 (X - y), so
    # y'' = K2 (X' - y') / C: with M = 1, K1 = 2, K2 = 3, C = 0.5 and a unit
    # step of F, X' > 0 soon after the step while y' starts at 0, so y'' > 0.
    system = eg.System(
        "massless",
        (
            eg.Mass("M", at="X"),
            eg.Force("F", at="X"),
            eg.Spring("K1", between=("X", eg.GROUND)),
            eg.Spring("K2", between=("X", "y")),
            eg.Damper("C", between=("y", eg.GROUND)),
        ),
    )
    values = {"M": 1.0, "K1": 2.0, "K2": 3.0, "C": 0.5}
    outs = ["velocity(X)", "velocity(y)", "acceleration(y)"]
    sim = eg.simulate(system, 0.5, values=values, inputs={"F": 1.0}, outputs=outs, points=11)
    vx, vy, ay = sim.y
    assert np.allclose(ay, 3.0 * (vx - vy) / 0.5, atol=1e-6)


def _smooth(tau: float):
    t = eg.t
    expr = 1 - (1 + t / tau) * sp.exp(-t / tau)
    return expr, lambda x: 1 - (1 + np.asarray(x) / tau) * np.exp(-np.asarray(x) / tau)


@pytest.mark.parametrize(
    "randomize", [False, pytest.param(True, marks=pytest.mark.slow)], ids=["declared", "random"]
)
@pytest.mark.parametrize("name", WITH_INPUTS)
def test_step_response_three_routes(name, randomize):
    _, eom, inputs, lin, point, values, outs, ss, tfs = _bound(name, randomize)
    blin = num.bind(lin, values)
    bad = []
    for u in inputs:
        t_final = num.step_response(ss, input=u, n=POINTS).t[-1]
        t = np.linspace(0.0, t_final, POINTS)
        k = blin.inputs.index(u)
        rated = bool(np.any(blin.B1[:, k]) or np.any(blin.B2[:, k]))
        if rated:  # the input, sampled, is held first-order between samples: sample finely
            expr, f = _smooth(t_final / 10)
            fine = np.linspace(0.0, t_final, 4 * (POINTS - 1) + 1)
            by_ss = num.forced_response(ss, f, fine, input=u)
        else:
            expr, f = 1.0, None
            by_ss = num.step_response(ss, t, input=u)
        sim = _simulated(eom, point, values, u, inputs, expr, t_final, outs)
        for o in outs:
            H = tfs[(u, o)]
            y_tf = (num.forced_response(H, f, fine) if rated else num.step_response(H, t)).y[0]
            y_ss = by_ss.y[outs.index(o)]
            if rated:
                y_tf, y_ss = y_tf[::4], y_ss[::4]
            y_sim = sim[o]
            size = max(np.abs(y_tf).max(), 1e-300)
            e1 = np.abs(y_ss - y_tf).max() / size
            e2 = np.abs(y_sim - y_tf)[1:].max() / size  # t = 0+: the sample just after a jump
            tol = 1e-3 if point else 1e-4 if rated else 1e-6
            if not (e1 < 1e-6 and e2 < tol):
                bad.append(f"{u} -> {o}: tf/ss {e1:.2e}, tf/simulate {e2:.2e}")
    assert not bad, "\n".join(bad)


def _simulated(eom, point, values, u, inputs, expr, t_final, outs) -> dict[str, np.ndarray]:
    """The step (or smooth rise) of input u by simulation, gravity and the operating point removed."""
    base = dict.fromkeys(inputs, U0 if point else 0.0)
    x0 = None
    if point:  # start from the equilibrium of the steady input
        x0 = {}
        for qi, name in zip(eom.q, eom.names, strict=True):
            x0[name] = float(sp.Add(point.as_dict().get(qi, 0)).subs(_symbols(values, eom)))
            rate = point.as_dict().get(qi.diff(eg.t), 0)
            x0[f"velocity({name})"] = float(sp.Add(rate).subs(_symbols(values, eom)))
    amp = EPS if point else 1.0
    stepped = dict(base)
    stepped[u] = base[u] + amp * expr
    kw = {"values": values, "outputs": outs, "points": POINTS, "x0": x0}
    on = eg.simulate(eom, t_final, inputs=stepped, **kw)
    off = eg.simulate(eom, t_final, inputs=base, **kw)
    grid = np.linspace(0.0, t_final, POINTS)
    out = {}
    for j, o in enumerate(outs):  # rows in the order asked
        y = np.interp(grid, on.t, on.y[j]) - np.interp(grid, off.t, off.y[j])
        out[o] = y / amp
    return out


def _symbols(values, eom):
    return {x: values[x.name] for x in eom.parameters if x.name in values}
