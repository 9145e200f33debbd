"""Property tests over random networks (hypothesis).

Random chains and trees of up to six bodies (translational and rotational
nodes, some massless but then damped), with springs (some with a free
length), dampers, gears between rotational nodes, levers between
translational ones, drums between the two kinds, forces and torques on
random nodes, gravity on some translational nodes and a base excitation.

Each network is described as plain data; the test builds the eomgen System
from it and, independently, a reference from the same description:

* a brute-force Lagrangian: the constraints written here from each
  transformer's geometry and solved with ``sympy.solve``, then T, V, D and
  the virtual work of the inputs differentiated with sympy;
* for chains without transformers, a nodal stamp of M, C, K and the inputs
  written here element by element.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import eomgen as eg

t = eg.t
G = eg.GROUND
g = sp.Symbol("g", positive=True)
w = sp.Function("w")(t)

SETTINGS = settings(
    max_examples=25,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
QUICK = settings(SETTINGS, max_examples=8)


def pos(name: str) -> sp.Symbol:
    return sp.Symbol(name, positive=True)


def fn(name: str) -> sp.Expr:
    return sp.Function(name)(t)


# ---------------------------------------------------------------------------
# Network descriptions
# ---------------------------------------------------------------------------


@dataclass
class Branch:
    kind: str  # "spring" | "damper"
    name: str
    a: str
    b: str
    value: sp.Expr
    free_length: sp.Expr = sp.Integer(0)


@dataclass
class Transformer:
    kind: str  # "gear" | "lever" | "drum"
    name: str
    a: str
    b: str
    p1: sp.Expr  # r_a, l1 or r
    p2: sp.Expr = sp.Integer(1)  # r_b or l2
    option: str = ""  # mesh or pivot
    sign: int = 1  # drum sign


@dataclass
class Net:
    nodes: list[str]
    kinds: dict[str, str]  # "T" or "R"
    senses: dict[str, str]
    gravity: dict[str, int]
    masses: dict[str, sp.Expr] = field(default_factory=dict)
    branches: list[Branch] = field(default_factory=list)
    transformers: list[Transformer] = field(default_factory=list)
    forces: list[tuple[str, str, int]] = field(default_factory=list)  # (name, node, sign)
    base: bool = False  # Motion "w" at node "base", driving node 0
    independent: tuple[str, ...] = ()

    def system(self) -> eg.System:
        elements: list = []
        for n, m in self.masses.items():
            cls = eg.Mass if self.kinds[n] == "T" else eg.Inertia
            elements.append(cls(f"I_{n}", n, m))
        for b in self.branches:
            rot = "R" in (self.kinds.get(b.a), self.kinds.get(b.b))
            if b.kind == "spring":
                cls = eg.TorsionalSpring if rot else eg.Spring
                elements.append(
                    cls(b.name, between=(b.a, b.b), k=b.value, free_length=b.free_length)
                )
            else:
                cls = eg.RotationalDamper if rot else eg.Damper
                elements.append(cls(b.name, between=(b.a, b.b), c=b.value))
        for tr in self.transformers:
            if tr.kind == "gear":
                elements.append(eg.Gear(tr.name, (tr.a, tr.b), tr.p1, tr.p2, mesh=tr.option))
            elif tr.kind == "lever":
                elements.append(eg.Lever(tr.name, (tr.a, tr.b), tr.p1, tr.p2, pivot=tr.option))
            else:
                elements.append(eg.Drum(tr.name, (tr.a, tr.b), r=tr.p1, sign=tr.sign))
        for name, node, sign in self.forces:
            cls = eg.Force if self.kinds[node] == "T" else eg.Torque
            elements.append(cls(name, at=node, sign=sign))
        coords = [
            eg.Coordinate(
                n,
                kind="translational" if self.kinds[n] == "T" else "rotational",
                positive=self.senses.get(n, ""),
                gravity=self.gravity.get(n, 0),
            )
            for n in self.nodes
        ]
        if self.base:
            elements.append(eg.Motion("w", at="base"))
            coords.append(eg.Coordinate("base"))
        return eg.System(
            "random network",
            tuple(elements),
            coordinates=tuple(coords),
            gravity=g if any(self.gravity.values()) else None,
            independent=self.independent,
        )


def _ratio(draw, name: str) -> sp.Expr:
    value = draw(st.one_of(st.integers(1, 4), st.none()))
    return pos(name) if value is None else sp.Integer(value)


@st.composite
def networks(draw, *, tree: bool = True, transformers: bool = True, max_bodies: int = 6) -> Net:
    n = draw(st.integers(1, max_bodies))
    nodes = [f"n{i}" for i in range(n)]
    if transformers:
        kinds = {v: draw(st.sampled_from("TR")) for v in nodes}
    else:
        kind = draw(st.sampled_from("TR"))
        kinds = dict.fromkeys(nodes, kind)
    senses = {v: draw(st.sampled_from(["cw", "ccw"])) for v in nodes if kinds[v] == "R"}
    gravity = {v: draw(st.sampled_from([0, 0, 1, -1])) for v in nodes if kinds[v] == "T"}
    net = Net(nodes, kinds, senses, gravity)
    damped: set[str] = set()  # nodes with a damper to the ground

    def add_branch(a: str, b: str, tag: str) -> None:
        what = draw(st.sampled_from(["spring", "damper", "both"]))
        if what in ("spring", "both"):
            L = pos(f"L{tag}") if draw(st.integers(0, 4)) == 0 else sp.Integer(0)
            net.branches.append(Branch("spring", f"k{tag}", a, b, pos(f"k{tag}"), L))
        if what in ("damper", "both"):
            net.branches.append(Branch("damper", f"c{tag}", a, b, pos(f"c{tag}")))
            if G in (a, b):
                damped.update({a, b} - {G})

    for i in range(1, n):
        parent = nodes[draw(st.integers(0, i - 1))] if tree else nodes[i - 1]
        child = nodes[i]
        tag = f"{parent[1:]}_{child[1:]}"
        ka, kb = kinds[parent], kinds[child]
        if ka != kb:
            shaft, line = (parent, child) if ka == "R" else (child, parent)
            sign = draw(st.sampled_from([1, -1]))
            net.transformers.append(
                Transformer("drum", f"d{tag}", shaft, line, _ratio(draw, f"r{tag}"), sign=sign)
            )
        elif transformers and draw(st.booleans()):
            a, b = (parent, child) if draw(st.booleans()) else (child, parent)
            p1, p2 = _ratio(draw, f"a{tag}"), _ratio(draw, f"b{tag}")
            if ka == "R":
                mesh = draw(st.sampled_from(["external", "internal"]))
                net.transformers.append(Transformer("gear", f"g{tag}", a, b, p1, p2, mesh))
            else:
                pivot = draw(st.sampled_from(["between", "end"]))
                net.transformers.append(Transformer("lever", f"l{tag}", a, b, p1, p2, pivot))
        else:
            a, b = (parent, child) if draw(st.booleans()) else (child, parent)
            add_branch(a, b, tag)
    for v in nodes:
        i = v[1:]
        if draw(st.booleans()):
            net.masses[v] = pos(f"m{i}")
        if draw(st.booleans()):
            a, b = (v, G) if draw(st.booleans()) else (G, v)
            add_branch(a, b, f"{i}g")
        if v not in net.masses and v not in damped:
            net.branches.append(Branch("damper", f"cd{i}", v, G, pos(f"cd{i}")))
            damped.add(v)
        if draw(st.integers(0, 2)) == 0:
            net.forces.append((f"F{i}", v, draw(st.sampled_from([1, -1]))))
    if kinds[nodes[0]] == "T" and draw(st.integers(0, 3)) == 0:
        net.base = True
        add_branch("base", nodes[0], "w")
    order = draw(st.permutations(nodes))
    net.independent = tuple(order[: draw(st.integers(0, n))])
    return net


# ---------------------------------------------------------------------------
# Independent references
# ---------------------------------------------------------------------------


def _value(net: Net, node: str) -> sp.Expr:
    if node == G:
        return sp.Integer(0)
    if node == "base":
        return w
    return fn(node)


def _constraint(net: Net, tr: Transformer) -> sp.Expr:
    """The transformer's geometry, written here from scratch (= 0)."""
    xa, xb = _value(net, tr.a), _value(net, tr.b)
    if tr.kind == "gear":
        # angles in a common (ccw) sense; pitch points move together:
        # external r_a th_a = -r_b th_b, internal r_a th_a = r_b th_b
        sa = -1 if net.senses.get(tr.a) == "cw" else 1
        sb = -1 if net.senses.get(tr.b) == "cw" else 1
        reverse = 1 if tr.option == "external" else -1
        return tr.p1 * sa * xa + reverse * tr.p2 * sb * xb
    if tr.kind == "lever":
        # small rotation alpha: xa = l1 alpha; xb = -l2 alpha (pivot between) or +l2 alpha
        return tr.p2 * xa + (1 if tr.option == "between" else -1) * tr.p1 * xb
    # drum: the line moves sign * r * theta
    return xb - tr.sign * tr.p1 * xa


def reference_lagrangian(net: Net, names: tuple[str, ...]) -> tuple[sp.Matrix, sp.Matrix]:
    """M and f of the network by brute-force Lagrange, with eomgen's choice of q."""
    q = [fn(n) for n in names]
    dependent = [fn(n) for n in net.nodes if n not in names]
    cons = [_constraint(net, tr) for tr in net.transformers]
    assert len(cons) == len(dependent)
    sol = sp.solve(cons, dependent, dict=True)[0] if dependent else {}

    def x(node: str) -> sp.Expr:
        return _value(net, node).subs(sol)

    T = sum(m * x(n).diff(t) ** 2 / 2 for n, m in net.masses.items())
    V = -sum(m * g * net.gravity.get(n, 0) * x(n) for n, m in net.masses.items())
    D = sp.Integer(0)
    for b in net.branches:
        e = x(b.b) - x(b.a)
        if b.kind == "spring":
            V += b.value * (e - b.free_length) ** 2 / 2
        else:
            D += b.value * e.diff(t) ** 2 / 2
    W = sum(sign * fn(name) * x(node) for name, node, sign in net.forces)
    # partial derivatives with respect to plain symbols standing for q and q'
    # (differentiating by a Derivative object is slow in sympy); rates first,
    # since replacing q(t) inside Derivative(q(t), t) would break it
    Q = sp.symbols(f"Q0:{len(q)}")
    U = sp.symbols(f"U0:{len(q)}")
    to_symbols = [dict(zip([qj.diff(t) for qj in q], U, strict=True)), dict(zip(q, Q, strict=True))]
    back = {**dict(zip(Q, q, strict=True)), **dict(zip(U, [qj.diff(t) for qj in q], strict=True))}

    def symbolic(expr: sp.Expr) -> sp.Expr:
        for reps in to_symbols:
            expr = sp.sympify(expr).xreplace(reps)
        return expr

    Ts, Vs, Ds, Ws = (symbolic(e) for e in (T, V, D, W))
    rows = []
    for Qj, Uj in zip(Q, U, strict=True):
        lhs = (
            sp.diff(Ts, Uj).xreplace(back).diff(t)
            - sp.diff(Ts, Qj).xreplace(back)
            + sp.diff(Vs, Qj).xreplace(back)
            + sp.diff(Ds, Uj).xreplace(back)
        )
        rows.append(sp.expand(lhs - sp.diff(Ws, Qj).xreplace(back)))
    r = sp.Matrix(rows)
    qdd = [qj.diff(t, 2) for qj in q]
    M = r.jacobian(qdd)
    f = -(r - M * sp.Matrix(qdd))
    return M, sp.expand(f)


def reference_stamp(net: Net) -> tuple[sp.Matrix, sp.Matrix]:
    """M and f of a transformer-free chain by nodal stamping, element by element."""
    index = {n: i for i, n in enumerate(net.nodes)}
    n = len(net.nodes)
    M = sp.zeros(n, n)
    K = sp.zeros(n, n)
    C = sp.zeros(n, n)
    f0 = sp.zeros(n, 1)
    for node, m in net.masses.items():
        M[index[node], index[node]] += m
        f0[index[node]] += m * g * net.gravity.get(node, 0)
    for b in net.branches:
        A = K if b.kind == "spring" else C
        ends = [(index[v], s) for v, s in ((b.a, -1), (b.b, 1)) if v in index]
        for i, si in ends:
            for j, sj in ends:
                A[i, j] += si * sj * b.value
        # a spring with free length L pushes its ends apart by k L
        for i, si in ends:
            f0[i] += si * b.value * b.free_length if b.kind == "spring" else 0
        # the base excitation w(t): extension e = x - w on the driven node
        if "base" in (b.a, b.b):
            i = index[b.b if b.a == "base" else b.a]
            f0[i] += b.value * (w if b.kind == "spring" else w.diff(t))
    for name, node, sign in net.forces:
        f0[index[node]] += sign * fn(name)
    q = sp.Matrix([fn(v) for v in net.nodes])
    f = f0 - K * q - C * q.diff(t)
    return M, sp.expand(f)


# ---------------------------------------------------------------------------
# Comparisons
# ---------------------------------------------------------------------------


def zero(expr) -> bool:
    return sp.cancel(sp.expand(expr)) == 0


def same(a, b) -> bool:
    a, b = sp.Matrix(a), sp.Matrix(b)
    return a.shape == b.shape and all(zero(x) for x in a - b)


def stiffness_and_damping(eom) -> tuple[sp.Matrix, sp.Matrix]:
    f = sp.Matrix(eom.forcing)
    return -f.jacobian(list(eom.q)), -f.jacobian([qi.diff(t) for qi in eom.q])


def numeric(matrix: sp.Matrix, seed: int) -> np.ndarray:
    rng = random.Random(seed)
    values = {s_: rng.uniform(0.2, 5.0) for s_ in matrix.free_symbols}
    return np.array(matrix.subs(values).evalf(), dtype=float)


def derive_both(net: Net):
    system = net.system()
    a = eg.derive(system, method=eg.newton).eom
    b = eg.derive(system, method=eg.lagrange).eom
    return system, a, b


def check_network(net: Net) -> None:
    _, newton, lagrange = derive_both(net)
    assert newton.q == lagrange.q
    assert len(newton.q) == len(net.nodes) - len(net.transformers)
    # Newton and Lagrange agree
    assert same(newton.mass_matrix, lagrange.mass_matrix)
    assert same(newton.forcing, lagrange.forcing)
    assert newton.equivalent(lagrange)
    # M, K and C symmetric; M positive semi-definite
    M = sp.Matrix(newton.mass_matrix)
    K, C = stiffness_and_damping(newton)
    assert same(M, M.T)
    assert same(K, K.T)
    assert same(C, C.T)
    for seed in (1, 2):
        eig = np.linalg.eigvalsh(numeric(M, seed))
        assert eig.min() >= -1e-9 * max(1.0, abs(eig).max())
        for A in (K, C):
            assert np.linalg.eigvalsh(numeric(A, seed)).min() >= -1e-9 * max(
                1.0, abs(numeric(A, seed)).max()
            )
    # both equal the brute-force Lagrangian with the same coordinates
    names = tuple(str(qi.func) for qi in newton.q)
    Mref, fref = reference_lagrangian(net, names)
    assert same(newton.mass_matrix, Mref)
    assert same(newton.forcing, fref)


@QUICK
@given(networks(max_bodies=3))
def test_small_networks(net):
    check_network(net)


@pytest.mark.slow
@SETTINGS
@given(networks(tree=False, transformers=False))
def test_chains_without_transformers(net):
    check_network(net)
    _, eom, _ = derive_both(net)
    assert eom.q == tuple(fn(v) for v in net.nodes)
    Mref, fref = reference_stamp(net)
    assert same(eom.mass_matrix, Mref)
    assert same(eom.forcing, fref)


@pytest.mark.slow
@SETTINGS
@given(networks(tree=False, transformers=True))
def test_chains_with_transformers(net):
    check_network(net)


@pytest.mark.slow
@SETTINGS
@given(networks(tree=True, transformers=True))
def test_trees(net):
    check_network(net)


@pytest.mark.slow
@SETTINGS
@given(networks(tree=True, transformers=False))
def test_trees_without_transformers(net):
    check_network(net)
    _, eom, _ = derive_both(net)
    Mref, fref = reference_stamp(net)
    assert same(eom.mass_matrix, Mref)
    assert same(eom.forcing, fref)
