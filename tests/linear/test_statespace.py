"""State space: every proper transfer function has a realization, and it agrees (issue 9, defect 4).

The hand answers are worked in the comments (Newton's law on each node, or
Lagrange's equation); the cross-route tests compare C (sI - A)^-1 B + D with
:func:`eomgen.transfer` (a separate fraction-free route on M s^2 + C s + K) at
random complex s and random parameter values, for every file in ``systems/``,
every input and outputs of every kind.
"""

from __future__ import annotations

import functools
import itertools
import random
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.errors import ModelError
from eomgen.linear import linearize, state_space, transfer
from eomgen.notation import s

G = eg.GROUND
ROOT = Path(__file__).resolve().parents[2]
k1, k2, c, k, mb, mc, m = sp.symbols("k1 k2 c k m_b m_c m", positive=True)


def lin_of(*elements: object) -> eg.LinearModel:
    return linearize(eg.derive(eg.System("net", elements=elements)).eom)


def ss_tf(ss: eg.StateSpace) -> sp.Matrix:
    n = ss.A.shape[0]
    if n == 0:
        return sp.Matrix(ss.D)
    return sp.Matrix(ss.C) * (s * sp.eye(n) - sp.Matrix(ss.A)).LUsolve(sp.Matrix(ss.B)) + ss.D


def same(a: sp.Expr, b: sp.Expr) -> bool:
    return sp.cancel(sp.together(a - b)) == 0


def test_damper_between_two_massless_nodes_is_first_order():
    # Both nodes massless. y1: F - k1 y1 - c (y1' - y2') = 0;  y2: c (y1' - y2') - k2 y2 = 0.
    # Adding: F = k1 y1 + k2 y2.  From y2: c s (y1 - y2) = k2 y2  =>  y2 = c s y1/(c s + k2).
    # F = y1 (k1 + k2 c s/(c s + k2))  =>  y1/F = (c s + k2)/(c (k1 + k2) s + k1 k2).
    # One state: the pole is -k1 k2/(c (k1 + k2)); y1 jumps by F/(k1 + k2) (the springs in parallel).
    # force(c) = c (y2' - y1') = -k2 y2 (from y2's equation); reaction() = k1 y1 + k2 y2 = F.
    lin = lin_of(
        eg.Force("F", at="y1"),
        eg.Spring("k1", between=("y1", G)),
        eg.Spring("k2", between=("y2", G)),
        eg.Damper("c", between=("y1", "y2")),
    )
    den = c * (k1 + k2) * s + k1 * k2
    expected = {
        "y1": (c * s + k2) / den,
        "y2": c * s / den,
        "force(c)": -k2 * c * s / den,
        "reaction()": sp.Integer(1),
        "y1 - y2": k2 / den,
    }
    ss = state_space(lin, outputs=list(expected))
    assert ss.n_states == 1 == lin.order
    assert same(ss.A[0, 0], -k1 * k2 / (c * (k1 + k2)))
    assert same(ss.D[0, 0], 1 / (k1 + k2))
    H = ss_tf(ss)
    for r, (spec, value) in enumerate(expected.items()):
        assert same(transfer(lin, "F", spec).expr, value), spec
        assert same(H[r, 0], value), spec
    # the velocity of y1 is s (c s + k2)/den: improper, refused with the reason
    with pytest.raises(
        ModelError, match=r"velocity of y1 depends on the rate of input F.*improper"
    ):
        state_space(lin, outputs=["velocity(y1)"])


def test_position_source_driving_masses_through_a_pulley():
    # Pulley centre c, ends a (driven: a = w) and b: c = (a + b)/2, so b = 2c - w.
    # T = mc c'^2/2 + mb (2c' - w')^2/2,  V = k (2c - w)^2/2 (spring b-ground).
    # Lagrange in c: mc c'' + 2 mb (2c'' - w'') + 2k (2c - w) = 0
    #   => c/w = 2 (mb s^2 + k)/((mc + 4 mb) s^2 + 4 k)   (biproper: the input's second
    #      derivative enters, yet the transfer function is proper).
    # b = 2c - w = -mc s^2/((mc + 4 mb) s^2 + 4k) w;  force(k) (e = 0 - b) = -k b.
    lin = lin_of(
        eg.Motion("w", at="a"),
        eg.Pulley("P", center="c", ends=("a", "b")),
        eg.Mass("m_c", at="c"),
        eg.Mass("m_b", at="b"),
        eg.Spring("k", between=("b", G)),
    )
    assert not lin.B2.is_zero_matrix  # the case the old code refused
    den = (mc + 4 * mb) * s**2 + 4 * k
    expected = {
        "c": 2 * (mb * s**2 + k) / den,
        "b": -mc * s**2 / den,
        "force(k)": k * mc * s**2 / den,
        "a": sp.Integer(1),
        "c - a": (2 * (mb * s**2 + k) - den) / den,
    }
    ss = state_space(lin, outputs=list(expected))
    assert ss.n_states == 2
    assert same(ss.D[0, 0], 2 * mb / (mc + 4 * mb))
    H = ss_tf(ss)
    for r, (spec, value) in enumerate(expected.items()):
        assert same(transfer(lin, "w", spec).expr, value), spec
        assert same(H[r, 0], value), spec
    with pytest.raises(ModelError, match="improper"):
        state_space(lin, outputs=["velocity(b)"])  # s times a biproper function


def test_acceleration_of_a_velocity_driven_node_is_refused():
    # a(b)/V = s: improper
    lin = lin_of(
        eg.Motion("V", at="b", kind="velocity"),
        eg.Spring("k", between=("b", "x")),
        eg.Mass("m", at="x"),
    )
    with pytest.raises(ModelError, match="acceleration of b depends on the rate of input V"):
        state_space(lin, outputs=["acceleration(b)"])
    with pytest.raises(ModelError, match="integral of that input"):
        state_space(lin, inputs=["b"])


def test_massless_chain_condensed_and_first_order_parts():
    # F at x1; k1: x1-x2; c: x2-ground; x3 hangs from x2 by k2 and is held by k3 to ground
    # (x3 massless, undamped: condensed). x2: k1 (x1 - x2) - c x2' + k2 (x3 - x2) = 0 ... with
    # x1 massless: F = k1 (x1 - x2);  x3: k2 (x2 - x3) = k3 x3 => x3 = k2 x2/(k2 + k3).
    # x2: F - c s x2 - k2 k3/(k2 + k3) x2 = 0 => x2/F = 1/(c s + kp), kp = k2 k3/(k2 + k3).
    # x1 = x2 + F/k1.
    lin = lin_of(
        eg.Force("F", at="x1"),
        eg.Spring("k1", between=("x1", "x2")),
        eg.Damper("c", between=("x2", G)),
        eg.Spring("k2", between=("x2", "x3")),
        eg.Spring("k3", between=("x3", G)),
    )
    k3 = sp.Symbol("k3", positive=True)
    kp = k2 * k3 / (k2 + k3)
    expected = {
        "x2": 1 / (c * s + kp),
        "x1": 1 / (c * s + kp) + 1 / k1,
        "x3": k2 / (k2 + k3) / (c * s + kp),
    }
    ss = state_space(lin, outputs=list(expected))
    assert ss.state_labels == ("x2",)
    H = ss_tf(ss)
    for r, (spec, value) in enumerate(expected.items()):
        assert same(H[r, 0], value), spec
        assert same(transfer(lin, "F", spec).expr, value), spec


def test_an_output_with_a_position_input_s_second_derivative():
    # y is tied to the driven node a by a cable (y = w); x hangs from y by k and carries m and F.
    # acceleration(y) = w'': 0 for F, s^2 for w (improper: refused for w only).
    # m x'' = F - k (x - w)  =>  x/F = 1/(m s^2 + k): acceleration(x)/F = s^2/(m s^2 + k),
    # i.e. D = 1/m and C = (-k/m, 0) on (x, x').
    lin = lin_of(
        eg.Motion("w", at="a"),
        eg.Force("F", at="x"),
        eg.Cable("r", between=("a", "y")),
        eg.Spring("k", between=("y", "x")),
        eg.Mass("m", at="x"),
        eg.Damper("c", between=("y", G)),
    )
    assert eg.output(lin, "acceleration(y)").dd == (1, 0)
    assert transfer(lin, "F", "acceleration(y)").expr == 0
    assert transfer(lin, "w", "acceleration(y)").expr == s**2
    ss = state_space(lin, outputs=["acceleration(y)", "acceleration(x)"], inputs=["F"])
    assert (ss.D - sp.Matrix([[0], [1 / m]])).is_zero_matrix
    assert (ss.C - sp.Matrix([[0, 0], [-k / m, 0]])).is_zero_matrix
    with pytest.raises(
        ModelError, match="acceleration of y depends on the derivative of order 2 of input w"
    ):
        state_space(lin, outputs=["acceleration(y)"])


def test_singular_mass_matrix_without_zero_rows():
    # A mass m on the centre of a pulley whose rope ends a and b are the coordinates:
    # c = (a + b)/2, T = m (a' + b')^2/8, so M = m/4 [[1, 1], [1, 1]] (singular, no zero row).
    # Springs k1 (a-ground), k2 (b-ground), a damper d between a and b, F on a:
    #   m/4 (a'' + b'') = F - k1 a + d (b' - a'),   m/4 (a'' + b'') = -k2 b - d (b' - a').
    # With sigma = a + b, delta = b - a (their sum and difference):
    #   (m s^2 + k1 + k2) sigma - (k1 - k2) delta = 2F,   (k2 - k1) sigma + (k1 + k2 + 4 d s) delta = -2F.
    # Order 3 (sigma second order, delta first order): three states.
    d = sp.Symbol("d", positive=True)
    system = eg.System(
        "pulley centre mass",
        elements=(
            eg.Pulley("P", center="c", ends=("a", "b")),
            eg.Mass("m", at="c"),
            eg.Spring("k1", between=("a", G)),
            eg.Spring("k2", between=("b", G)),
            eg.Damper("d", between=("a", "b")),
            eg.Force("F", at="a"),
        ),
        independent=("a", "b"),
    )
    lin = linearize(eg.derive(system).eom)
    assert lin.names == ("a", "b")
    assert lin.M.rank() == 1
    assert all(lin.M[i, i] != 0 for i in range(2))
    sig, dlt = sp.symbols("sigma delta")
    sol = sp.solve(
        [
            (m * s**2 + k1 + k2) * sig - (k1 - k2) * dlt - 2,
            (k2 - k1) * sig + (k1 + k2 + 4 * d * s) * dlt + 2,
        ],
        [sig, dlt],
    )
    expected = {"a": (sol[sig] - sol[dlt]) / 2, "b": (sol[sig] + sol[dlt]) / 2, "c": sol[sig] / 2}
    ss = state_space(lin, outputs=list(expected))
    assert ss.n_states == 3 == lin.order
    H = ss_tf(ss)
    for r, (spec, value) in enumerate(expected.items()):
        assert same(H[r, 0], value), spec
        assert same(transfer(lin, "F", spec).expr, value), spec


# ---- cross-route: C (sI - A)^-1 B + D against transfer(), over the library -------------


def _outputs(system: eg.System, lin: eg.LinearModel) -> list[str]:
    nodes = list(system.node_names)
    outs = [*nodes, *(f"velocity({n})" for n in nodes), *(f"acceleration({n})" for n in nodes)]
    outs += [f"{a} - {b}" for a, b in itertools.pairwise(nodes)]
    outs += [f"force({b.name})" for b in system.branches if getattr(b, "law", None) is None]
    if any(G in b.between for b in system.branches):
        outs.append("reaction()")
    branches = {b.name for b in system.branches}
    outs += [f"force({o})" if o in branches else o for o in system.outputs]
    return list(dict.fromkeys(outs))


@functools.cache
def _library_model(name: str) -> tuple[eg.System, eg.LinearModel]:
    system = eg.load(ROOT / "systems" / name)
    eom = eg.derive(system).eom
    if eom.is_linear:
        return system, linearize(eom)
    point = {u.func.__name__: 3 for u in eom.inputs if u not in {w for w, _ in eom.rates}}
    return system, linearize(eom, eg.equilibrium(eom, point))


def _values(symbols: set[sp.Symbol], seed: int) -> dict[sp.Symbol, sp.Rational]:
    rng = random.Random(seed)
    return {
        x: sp.Rational(rng.randint(11, 97), rng.randint(3, 17)) for x in sorted(symbols, key=str)
    }


def _ss_at(ss: eg.StateSpace, vals: dict, points: list[complex]) -> np.ndarray:
    A, B, C, D = (
        np.array(sp.Matrix(X).xreplace(vals).evalf(), dtype=complex)
        for X in (ss.A, ss.B, ss.C, ss.D)
    )
    n = A.shape[0]
    return np.array(
        [(C @ np.linalg.solve(z * np.eye(n) - A, B) + D) if n else D for z in points]
    )  # (points, outputs, inputs)


#: friction, rigid stops and backlash have no linear route (tests/test_friction.py)
_MODES = ('kind = "friction"', 'kind = "rotational_friction"', 'kind = "stop"', 'kind = "backlash"')
LIBRARY = sorted(
    p.name for p in (ROOT / "systems").glob("*.toml") if not any(k in p.read_text() for k in _MODES)
)


@pytest.mark.parametrize("name", LIBRARY)
def test_state_space_equals_transfer_over_the_library(name):
    system, lin = _library_model(name)
    driven = {w for w, _ in lin.rates}
    inputs = [u.func.__name__ for u in lin.inputs if u not in driven]
    outs = _outputs(system, lin)
    syms = set().union(*(X.free_symbols for X in (lin.M, lin.C, lin.K, lin.B0, lin.B1, lin.B2)))
    rng = random.Random(name)
    points = [complex(rng.uniform(-3, 1), rng.uniform(0.2, 5)) for _ in range(3)]
    checked = 0
    for u in inputs:
        tfs = {o: transfer(lin, u, o) for o in outs}
        proper = [o for o, H in tfs.items() if not H.num_poly or H.relative_degree >= 0]
        for o in set(outs) - set(proper):  # improper: refused with the reason
            with pytest.raises(ModelError, match="improper"):
                state_space(lin, outputs=[o], inputs=[u])
        ss = state_space(lin, outputs=proper, inputs=[u])
        vals = _values(syms | set().union(*(X.free_symbols for X in (ss.A, ss.B, ss.C, ss.D))), 7)
        got = _ss_at(ss, vals, points)
        for r, o in enumerate(proper):
            H = sp.lambdify(s, tfs[o].expr.xreplace(vals), "numpy")
            want = np.array([complex(H(z)) for z in points])
            scale = np.maximum(np.abs(want), 1e-12)
            assert np.all(np.abs(got[:, r, 0] - want) <= 1e-8 * scale + 1e-12), (name, u, o)
            checked += 1
    assert checked >= len(outs) // 2 or not inputs


# ---- random networks: the two routes agree, and the realization has the system's order ----


def _random_network(seed: int) -> eg.System | None:
    """Masses or massless nodes, springs and dampers, one transformer, one source; shuffled."""
    rng = random.Random(seed)
    nodes = [f"n{i}" for i in range(rng.randint(2, 4))]
    el: list[object] = []
    for i, x in enumerate(nodes):
        if rng.random() < 0.5:
            el.append(eg.Mass(f"m{i}", at=x))
    ends = [*nodes, G]
    for j in range(rng.randint(len(nodes), len(nodes) + 3)):
        a, b = rng.sample(ends, 2)
        kind = rng.choice([eg.Spring, eg.Damper, eg.Spring])
        el.append(kind(f"{'k' if kind is eg.Spring else 'c'}{j}", between=(a, b)))
    if len(nodes) >= 3 and rng.random() < 0.6:
        a, b, cc = rng.sample(nodes, 3)
        el.append(
            rng.choice(
                [
                    eg.Cable("rope", between=(a, b), sign=rng.choice([1, -1])),
                    eg.Lever("bar", between=(a, b), l1=sp.Symbol("l1", positive=True), l2=2),
                    eg.Lever(
                        "bar", between=(a, b), l1=3, l2=sp.Symbol("l2", positive=True), pivot="end"
                    ),
                    eg.Pulley("P", center=cc, ends=(a, b)),
                ]
            )
        )
    at = rng.choice(nodes)
    el.append(
        rng.choice(
            [
                eg.Force("u", at=at),
                eg.Motion("u", at=at),
                eg.Motion("u", at=at, kind="velocity"),
            ]
        )
    )
    rng.shuffle(el)
    try:
        return eg.System(f"random{seed}", elements=tuple(el))
    except ModelError:
        return None


def _check_network(system: eg.System) -> int:
    """Compare the routes for every output; return how many outputs were compared (-1: singular)."""
    try:
        lin = linearize(eg.derive(system).eom)
    except eg.errors.KinematicsError:
        return -1
    outs = _outputs(system, lin)
    try:
        tfs = {o: transfer(lin, "u", o) for o in outs}
    except ModelError:  # det(M s^2 + C s + K) = 0: both routes refuse
        with pytest.raises(ModelError, match="singular"):
            transfer(lin, "u", outs[0])
        with pytest.raises(ModelError, match="singular"):
            state_space(lin, outputs=outs[:1])
        return -1
    proper = [o for o, H in tfs.items() if not H.num_poly or H.relative_degree >= 0]
    for o in set(outs) - set(proper):
        with pytest.raises(ModelError, match="improper"):
            state_space(lin, outputs=[o])
    ss = state_space(lin, outputs=proper)
    integrators = sum(1 for w, _ in lin.rates if w in ss.states)
    assert ss.n_states == lin.order + integrators, system
    syms = set().union(*(X.free_symbols for X in (ss.A, ss.B, ss.C, ss.D, lin.M, lin.C, lin.K)))
    vals = _values(syms, 3)
    rng = random.Random(system.name)
    points = [complex(rng.uniform(-2, 1), rng.uniform(0.3, 4)) for _ in range(2)]
    got = _ss_at(ss, vals, points)
    for r, o in enumerate(proper):
        H = sp.lambdify(s, tfs[o].expr.xreplace(vals), "numpy")
        want = np.array([complex(H(z)) for z in points])
        assert np.allclose(got[:, r, 0], want, rtol=1e-8, atol=1e-12), (system, o)
    return len(proper)


@pytest.mark.parametrize(
    "block", [0, *(pytest.param(b, marks=pytest.mark.slow) for b in range(1, 8))]
)
def test_random_networks_state_space_equals_transfer(block):
    seeds = range(block * 5, block * 5 + 5)
    compared = [_check_network(n) for seed in seeds if (n := _random_network(seed))]
    assert sum(1 for c in compared if c > 0) >= 2  # most networks are regular


def test_generic_rank_exact_and_floating_point():
    from eomgen.linear.generic import GenericPoint

    a, b, beta = sp.symbols("a b beta", positive=True)
    point = GenericPoint([a, b, beta])
    # exact path: rows (a, b) and (a^2, a b) are proportional; the column (1, 0) is not
    assert point.independent(sp.Matrix([[a, b, 1], [a**2, a * b, 0]])) == [0, 2]
    # floating-point path (sin(beta) is not rational at a rational point): rank 1 of 2
    M = sp.Matrix([[sp.sin(beta), 1], [sp.sin(beta) ** 2, sp.sin(beta)]])
    assert point.rank(M) == 1
    assert point.rank(sp.Matrix([[sp.sin(beta), 1], [1, sp.cos(beta)]])) == 2
    assert point.independent(sp.zeros(2, 2)) == []
