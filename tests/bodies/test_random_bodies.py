"""Random networks of bars, pendulums and rolling disks: eomgen against a hand computation.

Each network has free bars (a pivot node and an angle, points along them),
pendulums hanging from the ground (points, masses on points), rolling disks,
and springs and dampers between random nodes. The test builds M, C and K
itself from first principles, sharing no code with eomgen: every node's
displacement is a linear map of the chosen coordinates (x_P = z + s theta,
s theta, the disk's x = r phi), so

    M = sum of body inertias through those maps,
    K = sum_k k (de/dq)(de/dq)^T + the gravity stiffness (m g d + m_P g s_P) of a pendulum,
    C = sum_c c (de/dq)(de/dq)^T.

eomgen's linear model (Newton and Lagrange, which must agree) must equal them.
"""

from __future__ import annotations

import random

import pytest
import sympy as sp

import eomgen as eg

G = eg.GROUND


def R(rng: random.Random, lo: int = 1, hi: int = 9) -> sp.Rational:
    return sp.Rational(rng.randint(lo, hi), rng.randint(1, 4))


def network(seed: int):
    rng = random.Random(seed)
    g = sp.Rational(981, 100)
    elements: list = []
    coords: list[str] = []  # the test's generalized coordinates
    maps: dict[str, dict[str, sp.Expr]] = {}  # node -> {coordinate: coefficient}
    inertia: list[tuple[dict[str, sp.Expr], sp.Expr]] = []  # (map, coefficient)
    gravity_k: dict[str, sp.Expr] = {}
    for b in range(rng.randint(1, 3)):
        kind = rng.choice(["free", "pendulum", "disk"])
        if kind == "free":
            z, th = f"z{b}", f"th{b}"
            m, J = R(rng), R(rng)
            points = {f"p{b}_{i}": R(rng, -6, 6) or 1 for i in range(rng.randint(1, 3))}
            elements.append(eg.Bar(f"bar{b}", angle=th, pivot=z, m=m, J=J, points=points))
            coords += [z, th]
            maps[z], maps[th] = {z: 1}, {th: 1}
            inertia += [({z: 1}, m), ({th: 1}, J)]
            for p, s in points.items():
                maps[p] = {z: 1, th: s}
        elif kind == "pendulum":
            th = f"th{b}"
            m, J, d = R(rng), R(rng), R(rng)
            points = {f"p{b}_{i}": R(rng) for i in range(rng.randint(1, 2))}
            elements.append(
                eg.Bar(f"pend{b}", angle=th, m=m, J=J, cm=d, axis="down", points=points)
            )
            coords.append(th)
            maps[th] = {th: 1}
            inertia.append(({th: 1}, J + m * d**2))
            gravity_k[th] = m * g * d
            for p, s in points.items():
                maps[p] = {th: s}
                if rng.random() < 0.5:  # a mass on the point: its inertia and its sag
                    mp = R(rng)
                    elements.append(eg.Mass(f"m_{p}", at=p, m=mp))
                    inertia.append(({th: s}, mp))
                    gravity_k[th] += mp * g * s
        else:
            x, phi = f"x{b}", f"phi{b}"
            m, J, r = R(rng), R(rng), R(rng)
            elements.append(eg.rolling_disk(f"disk{b}", x, phi, r=r, m=m, J=J))
            coords.append(x)
            maps[x], maps[phi] = {x: 1}, {x: 1 / r}
            inertia.append(({x: 1}, m + J / r**2))
    translational = [n for n in maps if not n.startswith(("th", "phi"))]
    branches: list[tuple[dict[str, sp.Expr], sp.Expr, str]] = []
    for i in range(rng.randint(2, 5)):
        a = rng.choice(translational)
        b_ = rng.choice([G, *[n for n in translational if n != a]])
        value = R(rng)
        kind = "k" if i == 0 or rng.random() < 0.7 else "c"
        cls = eg.Spring if kind == "k" else eg.Damper
        name = f"{kind}{i}"
        elements.append(cls(name, between=(a, b_), **{kind: value}))
        e = dict.fromkeys(coords, sp.Integer(0))  # e = x_b - x_a
        for q, c in maps.get(b_, {}).items():
            e[q] += c
        for q, c in maps[a].items():
            e[q] -= c
        branches.append((e, value, kind))
    system = eg.System(
        f"random {seed}",
        tuple(elements),
        gravity=g if gravity_k else None,
        independent=tuple(coords),
    )
    n = len(coords)
    M, K, C = (sp.zeros(n, n) for _ in range(3))
    for mp, c in inertia:
        v = sp.Matrix([mp.get(q, 0) for q in coords])
        M += c * v * v.T
    for e, value, kind in branches:
        v = sp.Matrix([e[q] for q in coords])
        (K if kind == "k" else C)[:, :] += value * v * v.T
    for q, kq in gravity_k.items():
        K[coords.index(q), coords.index(q)] += kq
    return system, coords, M, C, K


@pytest.mark.parametrize("seed", range(30))
def test_random_bodies_against_first_principles(seed):
    system, coords, M, C, K = network(seed)
    newton, lagrange = eg.newton(system).eom, eg.lagrange(system).eom
    assert newton.equivalent(lagrange)
    lin = eg.linearize(lagrange)
    assert lin.names == tuple(coords)
    assert sp.simplify(sp.Matrix(lin.M) - M) == sp.zeros(*M.shape)
    assert sp.simplify(sp.Matrix(lin.K) - K) == sp.zeros(*M.shape)
    assert sp.simplify(sp.Matrix(lin.C) - C) == sp.zeros(*M.shape)


@pytest.mark.parametrize("seed", range(6))
def test_newton_internal_forces_of_bars_are_consistent(seed):
    # Newton solves the points' constraint forces from the massless points and substitutes
    # them into the bodies' equations: those must hold whenever the EOM holds
    system, *_ = network(seed)
    d = eg.newton(system)
    eom = d.eom
    t = eg.t
    acc = [q.diff(t, 2) for q in eom.q]
    rows = [
        sum(eom.mass_matrix[i, j] * acc[j] for j in range(len(acc))) - eom.forcing[i]
        for i in range(len(acc))
    ]
    solved = sp.solve(rows, acc, dict=True)[0]
    for step in d.steps:
        if step.title == "Eliminate the internal forces":
            for e in step.equations:
                assert sp.simplify((e.lhs - e.rhs).subs(solved)) == 0
