"""Seeded random networks for the oracle, as plain data (no eomgen import).

:func:`random_network` draws 2 to 5 nodes (translational and rotational), ties
them into one connected network with springs, dampers, levers (both pivot
kinds), cables (both signs), pulleys (an end may be the ground), gears (both
meshes, cw and ccw coordinates) and drums, adds extra parts that may close
loops, masses and inertias on some nodes only (the others are massless),
forces and torques, position and velocity sources on any node, gravity on some
systems, and shuffles the declaration order. The outputs cover every kind:
every node's position (source nodes included), a velocity, a declared velocity
name, an acceleration, a difference, every branch's force, ``reaction()`` and
a weighted sum.

The same seed always gives the same network.

Examples
--------
>>> net = random_network(7)
>>> net == random_network(7), 2 <= len(net.nodes) <= 5
(True, True)
"""

from __future__ import annotations

import random
from fractions import Fraction

from nodal import (
    BODIES,
    BRANCHES,
    GROUND,
    SOURCES,
    TRANSFORMERS,
    Network,
    Node,
    Output,
    Part,
    Term,
    analyse,
    body,
    point_of,
)

__all__ = ["features", "issue_networks", "random_network"]

_GRAVITY = (1.0, -1.0, 0.5, -0.6, 0.8, 0.0)


class _Builder:
    def __init__(self, rng: random.Random, nodes: list[Node]) -> None:
        self.rng = rng
        self.nodes = {n.name: n for n in nodes}
        self.parts: list[Part] = []
        self.count: dict[str, int] = {}

    def name(self, prefix: str) -> str:
        self.count[prefix] = self.count.get(prefix, 0) + 1
        return f"{prefix}{self.count[prefix]}"

    def value(self) -> float:
        return round(self.rng.uniform(0.5, 2.0), 3)

    def kind(self, node: str) -> str:
        return "T" if node == GROUND else self.nodes[node].kind

    def branch(self, a: str, b: str, what: str) -> None:
        rot = "R" in (self.kind(a), self.kind(b))
        kind = {"spring": "tspring" if rot else "spring", "damper": "rdamper" if rot else "damper"}[
            what
        ]
        name = self.name({"spring": "k", "tspring": "kt", "damper": "c", "rdamper": "ct"}[kind])
        ends = (a, b) if self.rng.random() < 0.5 else (b, a)
        params = ((name, self.value()),)
        if kind in ("spring", "tspring") and self.rng.random() < 0.25:
            params += ((f"L_{name}", round(self.rng.uniform(-1.0, 1.0), 3)),)
        self.parts.append(Part(kind, name, ends, params))

    def one_sided(self, a: str, b: str) -> None:
        kind = self.rng.choice(("cord", "contact"))
        name = self.name("cd" if kind == "cord" else "ct_")
        ends = (a, b) if self.rng.random() < 0.5 else (b, a)
        params = ((f"k_{name}", self.value()), (f"c_{name}", self.value()))
        params += ((f"L_{name}", round(self.rng.uniform(0.0, 1.0), 3)),)
        self.parts.append(Part(kind, name, ends, params))

    def link(self, a: str, b: str) -> None:
        """Join ``a`` (a node) to ``b`` (a node or the ground) with a random part."""
        rng = self.rng
        ka = self.kind(a)
        kb = ka if b == GROUND else self.kind(b)
        if ka != kb:  # a drum between a shaft and a line
            shaft, line = (a, b) if ka == "R" else (b, a)
            name = self.name("dr")
            self.parts.append(
                Part(
                    "drum", name, (shaft, line), ((f"r_{name}", self.value()),), rng.choice((1, -1))
                )
            )
            return
        choices = ["spring"] * 3 + ["damper"] * 2 + ["both"]
        if b != GROUND:
            choices += ["gear"] * 2 if ka == "R" else ["lever", "lever", "cable", "cable"]
        if ka == "T":
            choices += ["pulley", "one-sided"]
        what = rng.choice(choices)
        if what == "one-sided":
            self.one_sided(a, b)
        elif what == "both":
            self.branch(a, b, "spring")
            self.branch(a, b, "damper")
        elif what in ("spring", "damper"):
            self.branch(a, b, what)
        elif what == "gear":
            name = self.name("gr")
            params = ((f"ra_{name}", self.value()), (f"rb_{name}", self.value()))
            option = rng.choice(("external", "external", "internal"))
            self.parts.append(Part("gear", name, (a, b), params, option))
        elif what == "lever":
            name = self.name("lev")
            params = ((f"la_{name}", self.value()), (f"lb_{name}", self.value()))
            self.parts.append(Part("lever", name, (a, b), params, rng.choice(("between", "end"))))
        elif what == "cable":
            name = self.name("ca")
            self.parts.append(Part("cable", name, (a, b), (), rng.choice((1, -1))))
        else:  # a movable pulley with its centre on a, one rope end on b, the other anywhere
            others = [n for n, x in self.nodes.items() if x.kind == "T" and n not in (a, b)]
            third = rng.choice([*others, GROUND]) if b != GROUND else rng.choice(others or [None])
            if third is None:
                self.branch(a, b, "spring")
                return
            ends = (b, third) if rng.random() < 0.5 else (third, b)
            self.parts.append(Part("pulley", self.name("pu"), (a, *ends)))


def _touching(parts: list[Part], node: str) -> list[Part]:
    return [p for p in parts if node in p.nodes]


def _acceptable(net: Network) -> bool:
    """The structural rules a System enforces, and at least one degree of freedom left."""
    parts = list(net.parts)
    for n in net.nodes:
        els = _touching(parts, n.name)
        if not any(p.kind not in SOURCES for p in els):
            return False
        if len(els) == 1 and els[0].kind in BRANCHES and GROUND not in els[0].nodes:
            return False
    if not any(
        p.kind in ("mass", "inertia", "damper", "rdamper")
        or (p.kind in BODIES and (p.value(0) or p.value(1)))
        for p in parts
    ):
        return False
    for p in net.of_kind("pulley"):
        if p.nodes[1] == p.nodes[2]:
            return False
    return analyse(net).dof >= 1


def random_network(seed: int, bodies: bool = False) -> Network:
    """Return the random network of ``seed`` (a well-formed one: see :func:`_acceptable`).

    With ``bodies`` the network also has one to three rigid bodies (see
    :func:`_add_bodies`) and is labelled ``"bodies <seed>"``.
    """
    rng = random.Random(f"bodies {seed}" if bodies else seed)
    while True:
        net = _draw(rng, seed, bodies)
        if _acceptable(net):
            return net


def network_of(label: str) -> Network:
    """The random network of a label ``"seed N"`` or ``"bodies N"``.

    Examples
    --------
    >>> network_of("bodies 3") == random_network(3, bodies=True)
    True
    """
    kind, seed = label.split()
    return random_network(int(seed), bodies=kind == "bodies")


def _draw(rng: random.Random, seed: int, bodies: bool = False) -> Network:
    n = rng.randint(1, 3) if bodies else rng.randint(2, 5)
    nodes = []
    for i in range(1, n + 1):
        if rng.random() < 0.65:
            nodes.append(Node(f"x{i}", "T"))
        else:
            sense = rng.choice(("cw", "ccw"))
            velocity = f"om{i}" if rng.random() < 0.4 else ""
            nodes.append(Node(f"th{i}", "R", sense=sense, velocity=velocity))
    b = _Builder(rng, nodes)
    names = [x.name for x in nodes]
    order = names[:]
    rng.shuffle(order)
    if rng.random() < 0.8:
        b.link(order[0], GROUND)
    for i in range(1, n):
        b.link(order[i], rng.choice(order[:i]))
        if rng.random() < 0.3:
            b.link(order[i], GROUND)
    for _ in range(rng.choice((0, 0, 1, 1, 2))):
        a, c = rng.sample([*names, GROUND], 2)
        if a == GROUND:
            a, c = c, a
        b.link(a, c)
    fixed: dict[str, float] = {}
    g_on = False
    if bodies:
        g_on = rng.random() < 0.75
        fixed = _add_bodies(b, g_on)
        # a pendulum lies in gravity: eomgen asks for g (the oracle would give it no stiffness)
        g_on = g_on or any(str(p.option) in ("down", "up") for p in b.parts if p.kind == "bar")
        nodes = list(b.nodes.values())
        names = [x.name for x in nodes]
        n = len(names)
    for x in nodes:
        if rng.random() < (0.45 if bodies else 0.6):
            kind, prefix = ("mass", "m") if x.kind == "T" else ("inertia", "J")
            name = b.name(prefix)
            b.parts.append(Part(kind, name, (x.name,), ((name, b.value()),)))
    motions = rng.choice((0, 0, 1, 1, 1, 2))
    driven = rng.sample(names, min(motions, n - 1))
    for node in driven:
        kind = rng.choice(("position", "velocity"))
        b.parts.append(Part(kind, b.name("w" if kind == "position" else "v"), (node,)))
    forces = rng.choice((0, 1, 1, 2)) if driven else rng.choice((1, 1, 2))
    for _ in range(forces):
        free = [x for x in names if x not in driven]
        node = rng.choice(names if rng.random() < 0.1 or not free else free)
        rot = b.nodes[node].kind == "R"
        b.parts.append(
            Part(
                "torque" if rot else "force",
                b.name("tau" if rot else "F"),
                (node,),
                (),
                rng.choice((1, -1)),
            )
        )
    g = None
    if bodies:
        if g_on:
            g = round(rng.uniform(5.0, 12.0), 3)
            nodes = [
                Node(x.name, x.kind, x.sense, fixed.get(x.name, rng.choice(_GRAVITY)), x.velocity)
                if x.kind == "T"
                else x
                for x in nodes
            ]
    elif rng.random() < 0.4 and any(x.kind == "T" for x in nodes):
        g = round(rng.uniform(5.0, 12.0), 3)
        nodes = [
            Node(x.name, x.kind, x.sense, rng.choice(_GRAVITY), x.velocity) if x.kind == "T" else x
            for x in nodes
        ]
    parts = b.parts[:]
    rng.shuffle(parts)
    independent = tuple(rng.sample(names, rng.randint(1, n))) if rng.random() < 0.4 else ()
    net = Network(tuple(nodes), tuple(parts), g=g, method=rng.choice(("lagrange", "newton")))
    label = f"{'bodies' if bodies else 'seed'} {seed}"
    return Network(net.nodes, net.parts, _outputs(rng, net), g, net.method, label, independent)


_BODY_KINDS = (
    "bar (pivot)",
    "bar (free)",
    "pendulum",
    "pendulum",
    "pulley (fixed)",
    "pulley (movable)",
    "disk",
)


def _add_bodies(b: _Builder, g_on: bool) -> dict[str, float]:
    """Add one to three rigid bodies to the network being built; return the gravity they fix.

    The kinds: a bar on a ground pivot and a free bar (one to three points, some
    on existing nodes or the ground, the centre of mass anywhere along it),
    a pendulum hanging or standing (from the ground, a cart node or the point
    of another pendulum: a double pendulum; zero to two points), a massive
    pulley fixed (rope ends at -r and +r) or movable (its centre a node, one
    rope end maybe tied to the ground) and a disk rolling on the ground or on a
    moving surface. Each new node is linked to the rest with the usual parts.
    A hanging bar's pivot and points move across gravity (their gravity 0) and
    are nobody else's points; the nodes of a body across gravity share its
    component. Returns node -> gravity component for the nodes whose component
    the geometry fixes.
    """
    rng = b.rng
    fixed: dict[str, float] = {}
    hanging: list[str] = []  # points of pendulums (pivots for a double pendulum)
    taken: set[str] = set()  # nodes that are a body's point (or a pendulum's pivot)

    def grav() -> float:
        return rng.choice(_GRAVITY) if g_on else 0.0

    def pos(lo: float = 0.3, hi: float = 2.0, signed: bool = True) -> float:
        v = round(rng.uniform(lo, hi), 3)
        return -v if signed and rng.random() < 0.5 else v

    def new(name: str, kind: str = "T", gamma: float | None = None) -> str:
        if kind == "R":
            vel = f"om_{name}" if rng.random() < 0.3 else ""
            b.nodes[name] = Node(name, "R", sense=rng.choice(("cw", "ccw")), velocity=vel)
        else:
            b.nodes[name] = Node(name, "T")
            if gamma is not None:
                fixed[name] = gamma
        return name

    def existing(exclude: set[str]) -> str | None:
        free = [
            n
            for n, x in b.nodes.items()
            if x.kind == "T" and n not in taken and n not in exclude and n not in fixed
        ]
        return rng.choice(free) if free else None

    def points(name: str, count: int, gamma: float | None, exclude: set[str]) -> list[str]:
        out = []
        for j in range(count):
            u = rng.random()
            other = existing(exclude | set(out)) if u < 0.3 else None
            if other is not None:
                out.append(other)
            elif u > 0.92 and GROUND not in out and GROUND not in exclude:
                out.append(GROUND)
            else:
                out.append(new(f"{name}p{j + 1}", gamma=gamma))
        taken.update(x for x in out if x != GROUND)
        return out

    added: list[str] = []
    todo = [rng.choice(_BODY_KINDS) for _ in range(rng.choice((1, 1, 2, 2, 3)))]
    if rng.random() < 0.2:  # a double pendulum: the second hangs from the first one's point
        todo[:0] = ["pendulum (with a point)", "pendulum (from a point)"]
    for kind in todo:
        if len(b.nodes) >= 9:  # keep the networks small enough to derive in about a second
            break
        prefix = {"bar": "bar", "pen": "pend", "pul": "pul", "dis": "disk"}[kind[:3]]
        s: list[float]
        name = b.name(prefix)
        angle = new(f"th_{name}", "R")
        m, J = b.value(), b.value()
        if kind == "disk":
            u = rng.random()
            center = existing(set()) if u < 0.3 else None
            center = center or new(f"{name}c", gamma=grav())
            on = GROUND
            if rng.random() < 0.35:
                on = existing({center}) or new(f"{name}s", gamma=0.0)
                taken.add(on)
            r = pos(signed=False)
            params = ((f"m_{name}", m), (f"J_{name}", J), (f"r_{name}", r))
            b.parts.append(Part("disk", name, (center, angle, on), params))
            added += [center, angle, on]
            continue
        axis, gamma, d = "horizontal", 0.0, 0.0
        if kind.startswith("pendulum"):
            axis = "down" if rng.random() < 0.75 else "up"
            u = rng.random()
            if hanging and (u < 0.35 or kind == "pendulum (from a point)"):
                pivot = rng.choice(hanging)
            elif u < 0.7:
                pivot = GROUND
            else:
                pivot = new(f"{name}c", gamma=0.0)  # a cart
                taken.add(pivot)
            J = J if rng.random() < 0.7 else 0.0
            d = pos(signed=False)
            count = rng.choice((1, 2) if kind.endswith("a point)") else (0, 1, 1, 2))
            pts = [new(f"{name}p{j + 1}", gamma=0.0) for j in range(count)]
            taken.update(pts)
            hanging += pts
            s = [pos(0.3, 2.5, signed=False) for _ in pts]
        elif kind.startswith("pulley"):
            r = pos(signed=False)
            J = b.value()
            m = m if rng.random() < 0.7 else 0.0
            if kind == "pulley (fixed)":
                pivot = GROUND
                g_a, g_b = grav(), grav()
                pts = [new(f"{name}p1", gamma=g_a), new(f"{name}p2", gamma=g_b)]
                taken.update(pts)
            else:
                pivot = new(f"{name}c", gamma=grav())
                g_c = fixed[pivot]
                first = GROUND if rng.random() < 0.4 else new(f"{name}p1", gamma=g_c)
                pts = [first, new(f"{name}p2", gamma=g_c)]
                taken.update(x for x in pts if x != GROUND)
            s = [-r, r]
        else:
            m = m if rng.random() < 0.85 else 0.0
            J = J if rng.random() < 0.85 else 0.0
            d = pos() if rng.random() < 0.7 else 0.0
            if kind == "bar (pivot)":
                pivot = GROUND
                gamma = grav()
                g_pts: float | None = gamma
            else:
                pivot = existing(set()) if rng.random() < 0.3 else None
                pivot = pivot or new(f"{name}c", gamma=grav())
                g_pts = fixed.get(pivot)
            # a point on the ground is a contact that does not slip; the pivot is not a point
            pts = points(name, rng.randint(1, 3), g_pts, {pivot})
            s = []
            for _ in pts:
                v = pos()
                while any(abs(v - w) < 0.05 for w in s):
                    v = pos()
                s.append(v)
        params = ((f"m_{name}", m), (f"J_{name}", J), (f"d_{name}", d), (f"gamma_{name}", gamma))
        params += tuple((f"s_{name}_{p}", v) for p, v in zip(pts, s, strict=True))
        b.parts.append(Part("bar", name, (pivot, angle, *pts), params, axis))
        added += [pivot, angle, *pts]
    # tie the bodies' new nodes to the rest (springs, dampers, levers, cables, drums, gears...)
    everything = list(b.nodes)
    for node in dict.fromkeys(added):
        if node == GROUND or node not in b.nodes:
            continue
        kind = b.nodes[node].kind
        if rng.random() < (0.4 if kind == "R" else 0.65):
            # an angle mostly to another rotation or the ground, sometimes a drum to a line
            same = [x for x in everything if x != node and b.nodes[x].kind == kind]
            pool = same if rng.random() < 0.8 else [x for x in everything if x != node]
            b.link(node, rng.choice([GROUND, GROUND, *pool]))
    return fixed


def _outputs(rng: random.Random, net: Network) -> tuple[Output, ...]:
    names = [x.name for x in net.nodes]
    outs = [Output.of(n) for n in names]
    v = rng.choice(names)
    outs.append(Output(f"velocity({v})", (Term(1.0, "velocity", v),)))
    for x in net.nodes:
        if x.velocity:
            outs.append(Output(x.velocity, (Term(1.0, "velocity", x.velocity),)))
    a = rng.choice(names)
    outs.append(Output(f"acceleration({a})", (Term(1.0, "acceleration", a),)))
    p, q = rng.sample(names, 2)
    outs.append(Output(f"{p} - {q}", (Term(1.0, "position", p), Term(-1.0, "position", q))))
    branches = net.of_kind(*BRANCHES)
    outs += [Output(f"force({x.name})", (Term(1.0, "force", x.name),)) for x in branches]
    if any(GROUND in x.nodes for x in branches):
        outs.append(Output("reaction()", (Term(1.0, "reaction"),)))
    if branches and rng.random() < 0.4:
        k = rng.choice(branches).name
        outs.append(
            Output(f"2*{p} - force({k})", (Term(2.0, "position", p), Term(-1.0, "force", k)))
        )
    return tuple(outs)


def features(net: Network) -> list[str]:
    """The classes a network belongs to (for agreement counts by class).

    Examples
    --------
    >>> "gravity" in features(random_network(3)) or random_network(3).g is None
    True
    """
    out = set()
    kinds = {p.kind for p in net.parts}
    for k in (
        "mass",
        "inertia",
        "force",
        "torque",
        "position",
        "velocity",
        "pulley",
        "drum",
        "cord",
        "contact",
    ):
        if k in kinds:
            out.add(k)
    for p in net.parts:
        if p.kind == "lever":
            out.add(f"lever ({p.option})")
        elif p.kind == "cable":
            out.add(f"cable ({'+' if p.option == 1 else '-'})")
        elif p.kind == "gear":
            out.add(f"gear ({p.option})")
    for p in net.of_kind(*BODIES):
        out.update(_body_features(net, p))
    massive = {p.nodes[0] for p in net.of_kind("mass", "inertia")}
    if any(x.name not in massive and x.name not in net.prescribed for x in net.nodes):
        out.add("massless node")
    if net.g is not None and any(x.gravity for x in net.nodes):
        out.add("gravity")
    if any(len(p.params) > 1 and p.kind in ("spring", "tspring") for p in net.parts):
        out.add("free length")
    if net.independent:
        out.add("independent preference")
    an = analyse(net)
    if an.redundant:
        out.add("redundant loop")
    if an.locked:
        out.add("locking loop")
    elif an.pinned:
        out.add("node pinned through the ground")
    if an.conflict:
        out.add("conflicting motions")
    if len(net.of_kind(*TRANSFORMERS)) >= 2:
        out.add("2+ transformers")
    for node, src in net.prescribed.items():
        if src.kind == "velocity" and all(
            p.kind in ("damper", "rdamper", "velocity", "force", "torque", "mass", "inertia")
            for p in _touching(list(net.parts), node)
        ):
            out.add("velocity node held by dampers only")
    return sorted(out)


def _body_features(net: Network, p: Part) -> set[str]:
    b = body(p)
    out = set()
    if p.kind == "disk":
        out.add("rolling disk" if b.points[0][0] == GROUND else "rolling on a moving surface")
    elif b.along:
        out.add("pendulum (hanging)" if b.along > 0 else "pendulum (inverted)")
        parent = point_of(net, b.pivot)
        if parent is not None and parent[0].along:
            out.add("double pendulum")
        elif b.pivot != GROUND:
            out.add("pendulum on a cart")
        if b.J == 0:
            out.add("point-mass pendulum")
    elif p.name.startswith("pul"):
        out.add("massive pulley (fixed)" if b.pivot == GROUND else "massive pulley (movable)")
    else:
        out.add("bar (pivot)" if b.pivot == GROUND else "bar (free)")
        if b.m == 0 and b.J == 0:
            out.add("massless bar")
        if b.d != 0:
            out.add("bar centre of mass offset")
        if len(b.points) >= 2:
            out.add("bar with 2+ points")
    points = {n for n, _ in b.points}
    if p.kind == "bar" and GROUND in points:
        out.add("body point on the ground")
    if any(q.nodes[0] in points for q in net.of_kind("mass")):
        out.add("mass on a body point")
    if any(q.nodes[0] in points for q in net.of_kind(*SOURCES)):
        out.add("source on a body point")
    if net.g is not None and (
        b.along or b.gamma or (b.pivot != GROUND and net.node(b.pivot).gravity)
    ):
        out.add("gravity on a body")
    return out


def as_fraction(x: float) -> Fraction:
    """A float given with a few decimals, as the exact fraction it stands for."""
    return Fraction(str(x))


def _p(
    kind: str,
    name: str,
    nodes: tuple[str, ...] | str,
    value: float | None = None,
    option: str | int = "",
) -> Part:
    nodes = (nodes,) if isinstance(nodes, str) else nodes
    params = () if value is None else ((name, value),)
    return Part(kind, name, nodes, params, option)


def _with_outputs(
    label: str, nodes: tuple[Node, ...], parts: tuple[Part, ...], extra: tuple[Output, ...] = ()
) -> Network:
    net = Network(nodes, parts, label=label)
    rng = random.Random(label)
    return Network(nodes, parts, _outputs(rng, net) + extra, None, "lagrange", label)


def issue_networks() -> list[Network]:
    """The minimal networks of issue 9 (and of the defects the oracle found), as plain data.

    Examples
    --------
    >>> [n.label for n in issue_networks()][:2]
    ['issue 9 defect 1', 'issue 9 defect 1 (cable)']
    """
    T = Node
    return [
        _with_outputs(
            "issue 9 defect 1",
            (T("b"), T("x")),
            (
                _p("velocity", "V", "b"),
                _p("spring", "k", ("b", "x"), 1.3),
                _p("mass", "m", "x", 0.7),
            ),
        ),
        _with_outputs(
            "issue 9 defect 1 (cable)",
            (T("b"), T("y"), T("x")),
            (
                _p("velocity", "V", "b"),
                _p("cable", "rope", ("b", "y"), None, -1),
                _p("spring", "k", ("y", "x"), 1.3),
                _p("mass", "m", "x", 0.7),
                _p("damper", "c", ("x", GROUND), 0.4),
            ),
        ),
        _with_outputs(
            "issue 9 defect 2",
            (T("b"), T("x")),
            (
                _p("velocity", "v", "b"),
                _p("damper", "c", ("b", "x"), 0.9),
                _p("mass", "m", "x", 1.1),
                _p("spring", "k", ("x", GROUND), 1.7),
            ),
        ),
        _with_outputs(
            "issue 9 defect 3",
            (T("L"), T("a"), T("e")),
            (
                Part("pulley", "P", ("L", "a", "e")),
                _p("cable", "rope", ("a", "L"), None, -1),
                _p("mass", "m", "L", 1.2),
                _p("spring", "k", ("L", GROUND), 2.1),
                _p("force", "F", "e", None, 1),
            ),
        ),
        _with_outputs(
            "issue 9 defect 4",
            (T("y1"), T("y2")),
            (
                _p("force", "F", "y1", None, 1),
                _p("spring", "k1", ("y1", GROUND), 1.4),
                _p("spring", "k2", ("y2", GROUND), 0.8),
                _p("damper", "c", ("y1", "y2"), 0.6),
            ),
        ),
        _with_outputs(
            "issue 9 defect 4 (pulley)",
            (T("a"), T("L"), T("b")),
            (
                _p("position", "w", "a"),
                Part("pulley", "P", ("L", "a", "b")),
                _p("mass", "M", "L", 1.5),
                _p("spring", "k", ("L", GROUND), 1.1),
                _p("mass", "m2", "b", 0.6),
                _p("spring", "k2", ("b", GROUND), 0.9),
            ),
        ),
        _with_outputs(
            "oracle: node pinned through the ground",
            (T("c"), T("a"), T("b")),
            (
                Part("pulley", "P2", ("c", "a", GROUND)),
                Part("pulley", "P1", ("c", "a", "b")),
                _p("mass", "m1", "c", 1.0),
                _p("mass", "m2", "a", 1.3),
                _p("mass", "m3", "b", 0.8),
                _p("spring", "k1", ("c", GROUND), 1.0),
                _p("spring", "k2", ("a", GROUND), 1.2),
                _p("spring", "k3", ("b", GROUND), 0.7),
                _p("force", "F", "b", None, 1),
            ),
        ),
        _with_outputs(
            "oracle: output needs one input's second derivative",
            (T("a"), T("x"), T("y")),
            (
                _p("position", "w", "a"),
                _p("cable", "rope", ("a", "x"), None, 1),
                _p("mass", "m", "x", 1.0),
                _p("spring", "k", ("x", "y"), 1.5),
                _p("mass", "m2", "y", 0.5),
                _p("force", "F", "y", None, 1),
            ),
            (Output("acceleration(x)", (Term(1.0, "acceleration", "x"),)),),
        ),
        _with_outputs(
            "oracle: acceleration through a pulley from a position source",
            (T("a"), T("L"), T("b")),
            (
                _p("position", "w", "a"),
                Part("pulley", "P", ("L", "a", "b")),
                _p("mass", "M", "L", 1.4),
                _p("spring", "k", ("L", GROUND), 2.2),
                _p("mass", "m2", "b", 0.9),
                _p("force", "F", "b", None, 1),
            ),
            (
                Output("acceleration(L)", (Term(1.0, "acceleration", "L"),)),
                Output("acceleration(b)", (Term(1.0, "acceleration", "b"),)),
            ),
        ),
    ]
