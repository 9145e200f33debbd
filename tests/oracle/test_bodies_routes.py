"""Two engine routes on random networks with rigid bodies (``random_network(seed, bodies=True)``).

* **Newton = Lagrange.** Both derivations of every network (bars with a
  pivot or free, pendulums hanging, standing and double, massive pulleys fixed
  and movable, rolling disks, with the usual springs, dampers, transformers and
  sources) state the same equations, or both refuse the network with the same
  error class. Exact rational parameters; a few networks keep every parameter
  symbolic.
* **Transfer function = state space = simulation.** On the networks driven by
  forces and torques only (no one-sided element, which the simulation would
  release), the step response of the bound transfer function, that of the
  bound state space and ``simulate`` integrating the equations of motion
  (scipy's DOP853, the response without the input subtracted: gravity and
  preloads removed by superposition) agree at every sample.

The impedance oracle (``test_oracle.py``) checks the same networks' numbers
against first principles; these tests check the engine's routes against each
other.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
from bridge import build_system
from networks import random_network

import eomgen as eg
import eomgen.numeric as num

#: a fast share in every run, the rest marked slow (about 1.5 s per network on a loaded machine)
NEWTON_LAGRANGE_SEEDS = [
    pytest.param(s, marks=pytest.mark.slow) if s >= 210 else s for s in range(200, 240)
]
SYMBOLIC_SEEDS = (7, 113)
CROSS_NETWORKS = 5


def _derive(system: eg.System, method) -> eg.EOM | type:
    try:
        return method(system).eom
    except eg.EomgenError as exc:
        return type(exc)


@pytest.mark.parametrize("seed", NEWTON_LAGRANGE_SEEDS)
def test_newton_equals_lagrange_with_bodies(seed: int) -> None:
    net = random_network(seed, bodies=True)
    try:
        system = build_system(net, numbers=True)
    except eg.EomgenError:
        return  # refused before any derivation (a lock): nothing to compare
    newton, lagrange = _derive(system, eg.newton), _derive(system, eg.lagrange)
    if isinstance(newton, type) or isinstance(lagrange, type):
        assert newton == lagrange, f"only one derivation refuses: {newton} / {lagrange}"
        return
    assert newton.names == lagrange.names
    assert newton.equivalent(lagrange)


@pytest.mark.parametrize("seed", SYMBOLIC_SEEDS)
def test_newton_equals_lagrange_with_bodies_symbolic(seed: int) -> None:
    system = build_system(random_network(seed, bodies=True), numbers=False)
    assert eg.newton(system).eom.equivalent(eg.lagrange(system).eom)


def _simulable(seed: int) -> bool:
    net = random_network(seed, bodies=True)
    kinds = {p.kind for p in net.parts}
    if kinds & {"position", "velocity", "cord", "contact"} or not net.inputs:
        return False
    try:
        eom = eg.derive(build_system(net, numbers=True)).eom
        eg.linearize(eom)
        eg.simulate(eom, 1e-3, points=2)  # a massless coordinate without a damper cannot be
    except eg.EomgenError:  # integrated (simulate says so): such networks are left out here
        return False
    return True


@functools.cache
def _cross_seeds() -> tuple[int, ...]:
    """The first networks with bodies driven by forces and torques only (seeds from 300)."""
    out: list[int] = []
    seed = 300
    while len(out) < CROSS_NETWORKS:
        if _simulable(seed):
            out.append(seed)
        seed += 1
    return tuple(out)


@pytest.mark.parametrize("k", range(CROSS_NETWORKS))
def test_transfer_state_space_simulate_with_bodies(k: int) -> None:
    seed = _cross_seeds()[k]
    net = random_network(seed, bodies=True)
    system = build_system(net, numbers=True)
    eom = eg.derive(system).eom
    lin = eg.linearize(eom)
    outs = [n.name for n in net.nodes] + [f"velocity({lin.names[0]})"]
    ss = num.bind(eg.state_space(lin, outputs=outs))
    bad = []
    for u in net.inputs:
        tfs = [num.bind(eg.transfer(lin, u, o)) for o in outs]
        poles = np.concatenate([H.poles for H in tfs])
        rate = max(float(np.abs(poles).max()) if poles.size else 1.0, 1e-3)
        t = np.linspace(0.0, min(20.0, 8.0 / rate), 161)
        by_ss = num.step_response(ss, t, input=u)
        kw = {"outputs": outs, "points": len(t), "rtol": 1e-11, "atol": 1e-13}
        on = eg.simulate(eom, t[-1], inputs={u: 1.0}, **kw)
        off = eg.simulate(eom, t[-1], **kw)
        for j, (o, H) in enumerate(zip(outs, tfs, strict=True)):
            y_tf = num.step_response(H, t).y[0]
            y_sim = np.interp(t, on.t, on.y[j]) - np.interp(t, off.t, off.y[j])
            size = max(float(np.abs(y_tf).max()), 1e-9)
            e_ss = float(np.abs(by_ss.y[j] - y_tf).max()) / size
            e_sim = float(np.abs(y_sim - y_tf).max()) / size
            if not (e_ss < 1e-6 and e_sim < 1e-5):
                bad.append(f"{u} -> {o}: tf/ss {e_ss:.2e}, tf/simulate {e_sim:.2e}")
    assert not bad, f"bodies {seed}:\n" + "\n".join(bad)
