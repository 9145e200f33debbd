"""Chains: which nodes form a chain, in what order, and on which lanes its elements run.

Pure functions over the :class:`~eomgen.model.System` used by the schematic's
layout: the groups of nodes joined by springs, dampers, cords and contacts;
which coordinates are drawn vertically or on an incline; the root group; the
order of a group's nodes along its axis; and the assignment of parallel
elements to lanes so that none overlaps another or crosses a body.

Examples
--------
>>> import eomgen as eg
>>> s = eg.load("systems/4.18_two_mass.toml")
>>> groups(s)
[['x1', 'x2']]
>>> chain_order(s, ["x1", "x2"], None)
['x1', 'x2']
"""

from __future__ import annotations

import random
from collections import deque

import sympy as sp

from eomgen.model import GROUND, System
from eomgen.model.elements import Domain
from eomgen.model.sources import Motion
from eomgen.model.transformers import Drum, Lever, Pulley
from eomgen.present.draw.parts import direction_word

__all__ = [
    "chain_order",
    "groups",
    "incline_nodes",
    "lanes",
    "node_look",
    "root_group",
    "transformer_nodes",
    "vertical_nodes",
]


# ----------------------------------------------------------------------------
# groups and their order
# ----------------------------------------------------------------------------


def groups(system: System) -> list[list[str]]:
    """Return the groups of nodes joined by two-terminal elements (the ground excluded)."""
    parent = {n: n for n in system.node_names}

    def find(n: str) -> str:
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n

    for b in system.branches:
        a, c = b.between
        if GROUND not in (a, c):
            parent[find(a)] = find(c)
    groups: dict[str, list[str]] = {}
    for n in system.node_names:
        groups.setdefault(find(n), []).append(n)
    return list(groups.values())


def transformer_nodes(tr: object) -> tuple[str, ...]:
    """Return the nodes a transformer relates (a pulley's centre first)."""
    if isinstance(tr, Pulley):
        return (tr.center, *tr.ends)
    return tuple(tr.between)  # type: ignore[attr-defined]


def vertical_nodes(system: System) -> set[str]:
    """Return the translational nodes drawn on a vertical axis (up/down, gravity, hanging)."""
    out = set()
    for c in system.coordinates:
        if c.kind == Domain.TRANSLATIONAL and (
            direction_word(c.positive) in ("up", "down") or c.gravity in (1, -1)
        ):
            out.add(c.name)
    for tr in system.transformers:
        if isinstance(tr, Lever | Pulley):
            out.update(n for n in transformer_nodes(tr) if n != GROUND)
        if isinstance(tr, Drum):
            out.add(tr.between[1])
    return out


def incline_nodes(system: System) -> dict[str, sp.Expr]:
    """Return the nodes on an incline (a gravity component with a sine or cosine)."""
    out = {}
    for c in system.coordinates:
        g = c.gravity
        if c.kind == Domain.TRANSLATIONAL and g != 0 and g.has(sp.sin, sp.cos):
            out[c.name] = g
    return out


def root_group(system: System, groups: list[list[str]]) -> int:
    """Return the group drawn first: the driven rotor's, else a loaded one, else a grounded one."""
    srcs = [s.at for s in system.sources if not isinstance(s, Motion)]
    for i, g in enumerate(groups):
        if any(system.coordinate(n).kind == Domain.ROTATIONAL and n in srcs for n in g):
            return i
    for i, g in enumerate(groups):
        if any(n in srcs for n in g):
            return i
    for i, g in enumerate(groups):
        if any(GROUND in b.between and (set(b.between) & set(g)) for b in system.branches):
            return i
    return 0


# ----------------------------------------------------------------------------
# chains
# ----------------------------------------------------------------------------


def chain_order(system: System, group: list[str], start: str | None) -> list[str]:
    """Return a group's nodes in their order along the chain (breadth first from ``start`` or the ground)."""
    adj: dict[str, list[str]] = {n: [] for n in group}
    grounded = []
    for b in system.branches:
        a, c = b.between
        if GROUND in (a, c):
            grounded.append(c if a == GROUND else a)
        elif a in adj:
            adj[a].append(c)
            adj[c].append(a)
    seeds = [start] if start else [n for n in group if n in grounded][:1] or [group[0]]
    seen, order, queue = set(seeds), [], deque(seeds)
    while queue:
        n = queue.popleft()
        order.append(n)
        for m in adj[n]:
            if m not in seen:
                seen.add(m)
                queue.append(m)
    order += [n for n in group if n not in seen]
    return order


def lanes(
    spans: list[tuple[int, int]], pads: dict[int, float], width: float, *, symmetric: bool = False
) -> tuple[list[int], dict[int, tuple[int, int]]]:
    """Assign each span (slot i < slot j) a lane so that none overlaps another or crosses a body.

    A body at slot ``s`` spans the lanes of the elements attached to it,
    ``[lo, hi]`` (always containing the axis, lane 0), plus ``pads[s]`` on each
    side; ``symmetric`` bodies (disks) span ``[-m, m]``. An element that passes
    over a body takes a lane outside it, and a body may not grow over an
    element already passing it. Returns the lanes and each body's lane range.
    """
    base = sorted(range(len(spans)), key=lambda k: (spans[k][1] - spans[k][0], k))
    orders = [
        base,
        sorted(
            base,
            key=lambda k: (spans[k][0] < 0 or spans[k][1] >= len(pads), spans[k][1] - spans[k][0]),
        ),
    ]
    shuffle = random.Random(12)
    for _ in range(30):
        o = list(base)
        shuffle.shuffle(o)
        orders.append(sorted(o, key=lambda k: spans[k][1] - spans[k][0]))
    best = None
    for order in orders:
        result = _assign(spans, pads, width, symmetric, order)
        if best is None or result[2] < best[2]:
            best = result
        if result[2] == 0:
            break
    assert best is not None
    return best[0], best[1]


def _assign(
    spans: list[tuple[int, int]],
    pads: dict[int, float],
    width: float,
    symmetric: bool,
    order: list[int],
) -> tuple[list[int], dict[int, tuple[int, int]], int]:
    lanes = [0] * len(spans)
    done: list[int] = []
    misses = 0
    rng: dict[int, tuple[int, int]] = dict.fromkeys(pads, (0, 0))
    half = 10.0  # half the thickness of an element on a lane
    candidates = [0, -1, 1, -2, 2, -3, 3, -4, 4, -5, 5, -6, 6, -7, 7, -8, 8, -9, 9, -10, 10]

    def extent(s_: int, r: tuple[int, int]) -> tuple[float, float]:
        lo, hi = r
        if symmetric:
            m = max(-lo, hi)
            lo, hi = -m, m
        return lo * width - pads[s_], hi * width + pads[s_]

    def outside(px: float, s_: int, r: tuple[int, int]) -> bool:
        lo, hi = extent(s_, r)
        return px - half >= hi or px + half <= lo

    def ok(k: int, lane: int, strict: bool = True) -> bool:
        i, j = spans[k]
        for m in done:
            a, b = spans[m]
            if lanes[m] == lane and not (j <= a or b <= i):
                return False
        if not all(outside(lane * width, s_, rng[s_]) for s_ in range(i + 1, j) if s_ in rng):
            return False
        if not strict:
            return True
        for e in (i, j):
            if e not in rng:
                continue
            grown = (min(rng[e][0], lane), max(rng[e][1], lane))
            for m in done:
                a, b = spans[m]
                if a < e < b and not outside(lanes[m] * width, e, grown):
                    return False
        return True

    for k in order:
        i, j = spans[k]
        lane = next((c for c in candidates if ok(k, c)), None)
        if lane is None:  # no lane avoids every body: keep the elements apart at least
            misses += 1
            lane = next((c for c in candidates if ok(k, c, strict=False)), candidates[-1])
        lanes[k] = lane
        done.append(k)
        for e in (i, j):
            if e in rng:
                rng[e] = (min(rng[e][0], lane), max(rng[e][1], lane))
    if symmetric:
        rng = {s_: (-max(-lo, hi), max(-lo, hi)) for s_, (lo, hi) in rng.items()}
    return lanes, rng, misses


def node_look(system: System, n: str, masses: dict[str, list], prescribed: set[str]) -> str:
    """Return how a node is drawn: carriage, disk, mass, plate or dot."""
    if n in prescribed:
        return "carriage"
    if system.coordinate(n).kind == Domain.ROTATIONAL:
        return "disk"
    if masses.get(n):
        return "mass"
    if any(n in b.between for b in system.branches):
        return "plate"
    return "dot"
