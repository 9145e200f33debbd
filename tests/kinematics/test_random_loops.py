"""Random mechanisms of transformers, in random declaration orders.

Every mechanism mixes movable pulleys, levers (pivot between the ends and at
an end), cables (both signs), gears (external and internal meshes) and drums,
with some nodes on the ground or driven. The test writes each transformer's
relation itself, from its geometry (not from ``terms``):

* gear a-b, external mesh:  r_a th_a + r_b th_b = 0   (internal: r_a th_a - r_b th_b = 0)
* drum (shaft th, line x):  x - sign r th = 0
* lever a-b, pivot between: l2 x_a + l1 x_b = 0       (pivot at an end: -l2 x_a + l1 x_b = 0)
* movable pulley c on a, b: 2 x_c - x_a - x_b = 0
* cable a-b:                x_b - sign x_a = 0

and decides, numerically at random parameter values (numpy ranks, sharing no
code with the engine), whether the mechanism is acceptable:

1. consistent with the ground and the inputs: rank [A | B] = rank A, where A
   holds the unknown nodes' columns and B the driven nodes';
2. the transformers attached to neither the ground nor a driven node hold no
   node at rest by themselves (no unit vector e_n in their row space) — else a
   loop's ratios disagree and the mechanism would lock;
3. at least one coordinate is left: rank A < number of unknown nodes.

An accepted mechanism must reduce, in every order tried, to rank-A fewer
coordinates, chosen as the greedy matroid basis of the preference (the
``independent`` list, then massive nodes, then declaration order); and every node's position in those
coordinates must satisfy every row identically (checked at random values of
the coordinates, the inputs and the parameters). A refused one must raise
KinematicsError in every order.
"""

from __future__ import annotations

import random

import numpy as np
import pytest
import sympy as sp

import eomgen as eg

G = eg.GROUND
R1, R2, R3 = sp.symbols("r1 r2 r3", positive=True)
RATIOS = (1, 2, 3, R1, R2, R3, R1 + R2)
CASES = 160
ORDERS = 3


def _pick_two(rng: random.Random, nodes: list[str], ground: bool) -> tuple[str, str]:
    pool = [*nodes, G] if ground else list(nodes)
    a, b = rng.sample(pool, 2)
    return a, b


def mechanism(rng: random.Random):
    """Return (elements, relations): the relations as [(node, coefficient), ...] per transformer."""
    xs = [f"x{i}" for i in range(rng.randint(2, 5))]
    ths = [f"th{i}" for i in range(rng.choice([0, 0, 1, 2, 3]))]
    transformers, relations = [], []
    for i in range(rng.randint(1, len(xs) + len(ths) + 1)):
        kinds = ["pulley", "lever", "cable"] + (["gear", "drum"] if ths else [])
        if len(ths) < 2:
            kinds = [k for k in kinds if k != "gear"] + (["gear_ground"] if ths else [])
        kind = rng.choice(kinds)
        name = f"{kind[0]}{i}"
        r_a, r_b = rng.choice(RATIOS), rng.choice(RATIOS)
        if kind == "pulley":
            c = rng.choice(xs)
            a, b = rng.sample([n for n in xs if n != c] + [G], 2)
            transformers.append(eg.Pulley(name, center=c, ends=(a, b)))
            relations.append([(c, 2), (a, -1), (b, -1)])
        elif kind == "lever":
            a, b = _pick_two(rng, xs, ground=rng.random() < 0.2)
            pivot = rng.choice(["between", "end"])
            transformers.append(eg.Lever(name, between=(a, b), l1=r_a, l2=r_b, pivot=pivot))
            relations.append([(a, r_b if pivot == "between" else -r_b), (b, r_a)])
        elif kind == "cable":
            a, b = _pick_two(rng, xs, ground=rng.random() < 0.2)
            sign = rng.choice([1, -1])
            transformers.append(eg.Cable(name, between=(a, b), sign=sign))
            relations.append([(b, 1), (a, -sign)])
        elif kind in ("gear", "gear_ground"):
            a, b = _pick_two(rng, ths, ground=True) if kind == "gear" else (ths[0], G)
            mesh = rng.choice(["external", "internal"])
            transformers.append(eg.Gear(name, between=(a, b), r_a=r_a, r_b=r_b, mesh=mesh))
            relations.append([(a, r_a), (b, r_b if mesh == "external" else -r_b)])
        else:
            th, x = rng.choice(ths), rng.choice(xs)
            sign = rng.choice([1, -1])
            transformers.append(eg.Drum(name, between=(th, x), r=r_a, sign=sign))
            relations.append([(x, 1), (th, -sign * r_a)])
    if rng.random() < 0.4:  # the same relation again, written another way: a redundant loop
        i = rng.randrange(len(transformers))
        transformers.append(_restated(transformers[i], f"again{i}"))
        relations.append([(n, 2 * a) for n, a in relations[i]])
    used = list(dict.fromkeys(n for rel in relations for n, _ in rel if n != G))
    driven = [n for n in used if n.startswith("x") and rng.random() < 0.12]
    others = []
    for n in used:
        if n in driven:
            others.append(eg.Motion(f"w_{n}", at=n, kind=rng.choice(["position", "velocity"])))
            continue
        rot = n.startswith("th")
        if rng.random() < 0.5 or not others:
            others.append(eg.Inertia(f"J_{n}", at=n) if rot else eg.Mass(f"m_{n}", at=n))
        spring = eg.TorsionalSpring if rot else eg.Spring
        others.append(spring(f"k_{n}", between=(n, G)))
    return transformers, relations, others, driven


def _restated(tr, name: str):
    """The same transformer under another name, its ratios doubled where it has any."""
    if isinstance(tr, eg.Gear):
        return eg.Gear(name, between=tr.between, r_a=2 * tr.r_a, r_b=2 * tr.r_b, mesh=tr.mesh)
    if isinstance(tr, eg.Lever):
        return eg.Lever(name, between=tr.between, l1=2 * tr.l1, l2=2 * tr.l2, pivot=tr.pivot)
    if isinstance(tr, eg.Drum):
        return eg.Drum(name, between=tr.between, r=tr.r, sign=tr.sign)
    if isinstance(tr, eg.Cable):
        return eg.Cable(name, between=tr.between, sign=tr.sign)
    return eg.Pulley(name, center=tr.center, ends=tuple(reversed(tr.ends)))


def _numeric(expr, values):
    return complex(sp.Integer(expr) if isinstance(expr, int) else expr.xreplace(values))


def _rank(rows: list[list[float]]) -> int:
    return int(np.linalg.matrix_rank(np.array(rows, dtype=float))) if rows else 0


def oracle(relations, transformers, driven, unknown, values):
    """Return (accepted, rank of A) from numeric ranks at random parameter values."""
    known = list(driven)
    rows_a, rows_ab, floating = [], [], []
    for rel, tr in zip(relations, transformers, strict=True):
        ra = [0.0] * len(unknown)
        rb = [0.0] * len(known)
        for n, a in rel:
            if n == G:
                continue
            v = _numeric(a, values).real
            if n in known:
                rb[known.index(n)] += v
            else:
                ra[unknown.index(n)] += v
        rows_a.append(ra)
        rows_ab.append(ra + rb)
        if not any(n == G or n in known for n in tr.nodes):
            floating.append(ra)
    rank_a = _rank(rows_a)
    consistent = _rank(rows_ab) == rank_a
    rank_f = _rank(floating)
    held = any(
        _rank([*floating, [1.0 if j == i else 0.0 for j in range(len(unknown))]]) == rank_f
        for i in range(len(unknown))
    )
    accepted = consistent and not held and rank_a < len(unknown)
    return accepted, rank_a, rows_a


def greedy_coordinates(rows_a, unknown, preference):
    """The coordinates the preference asks for: drop the least preferred nodes while rank grows."""
    dependent: list[int] = []
    for n in sorted(unknown, key=preference.index, reverse=True):
        cols = [*dependent, unknown.index(n)]
        if rows_a and _rank([[r[j] for j in cols] for r in rows_a]) > len(dependent):
            dependent.append(unknown.index(n))
    return [n for i, n in enumerate(unknown) if i not in dependent]


def test_random_loops_accept_exactly_the_consistent_mechanisms():
    rng = random.Random(20261217)
    counts = {"accepted": 0, "refused": 0}
    for case in range(CASES):
        transformers, relations, others, driven = mechanism(rng)
        values = {R1: sp.Float(rng.uniform(0.5, 2.5)), R2: sp.Float(rng.uniform(0.5, 2.5))}
        values[R3] = sp.Float(rng.uniform(0.5, 2.5))
        elements = [*transformers, *others]
        nodes = sorted({n for rel in relations for n, _ in rel} - {G, *driven})
        independent = tuple(rng.sample(nodes, k=min(len(nodes), rng.choice([0, 0, 1, 2]))))
        verdicts = set()
        for _ in range(ORDERS):
            rng.shuffle(elements)
            try:
                system = eg.System(f"case{case}", tuple(elements), independent=independent)
            except eg.ModelError:  # e.g. a drum on a node also used as rotational
                break
            unknown = [n for n in system.node_names if n not in driven]
            accepted, rank_a, rows_a = oracle(relations, transformers, driven, unknown, values)
            try:
                red = eg.reduce(system)
            except eg.KinematicsError:
                assert not accepted, f"case {case}: refused a consistent mechanism"
                verdicts.add(False)
                continue
            assert accepted, f"case {case}: accepted an inconsistent mechanism"
            verdicts.add(True)
            assert red.dof == len(unknown) - rank_a
            massive = {e.at for e in system.inertials}
            preference = list(independent)
            preference += [n for n in system.node_names if n in massive and n not in preference]
            preference += [n for n in system.node_names if n not in preference]
            assert list(red.names) == greedy_coordinates(rows_a, unknown, preference)
            _check_rows(red, relations, values, rng)
        if verdicts:
            assert len(verdicts) == 1, f"case {case}: the verdict depends on the order"
            counts["accepted" if verdicts.pop() else "refused"] += 1
    # the generator exercises both outcomes substantially
    assert counts["accepted"] > CASES // 5, counts
    assert counts["refused"] > CASES // 10, counts


def _check_rows(red, relations, values, rng):
    point = dict(values)
    for x in red.position:
        for f in x.atoms(sp.core.function.AppliedUndef):
            point.setdefault(f, sp.Float(rng.uniform(-2, 2)))
    for rel in relations:
        total = sum(_numeric(a, point) * _numeric(red.position_of(n), point) for n, a in rel)
        scale = sum(abs(_numeric(a, point) * _numeric(red.position_of(n), point)) for n, a in rel)
        assert abs(total) <= 1e-9 * (1 + scale), (rel, red.position)


@pytest.mark.parametrize("seed", range(12))
def test_random_accepted_mechanisms_newton_equals_lagrange(seed):
    rng = random.Random(1000 + seed)
    for _ in range(50):  # the first accepted mechanism of this seed
        transformers, relations, others, driven = mechanism(rng)
        forces = [
            (eg.Torque if n.startswith("th") else eg.Force)(f"F_{n}", at=n)
            for n in dict.fromkeys(n for rel in relations for n, _ in rel)
            if n != G and n not in driven
        ][:2]
        elements = [*transformers, *others, *forces]
        rng.shuffle(elements)
        try:
            system = eg.System("s", tuple(elements))
            eg.reduce(system)
        except (eg.ModelError, eg.KinematicsError):
            continue
        a = eg.derive(system, method=eg.newton).eom
        b = eg.derive(system, method=eg.lagrange).eom
        assert a.q == b.q
        assert sp.simplify(a.mass_matrix - b.mass_matrix) == sp.zeros(*a.mass_matrix.shape)
        assert sp.simplify(a.forcing - b.forcing) == sp.zeros(*a.forcing.shape)
        return
    pytest.fail("no accepted mechanism drawn")
