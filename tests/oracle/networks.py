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
    if not any(p.kind in ("mass", "inertia", "damper", "rdamper") for p in parts):
        return False
    for p in net.of_kind("pulley"):
        if p.nodes[1] == p.nodes[2]:
            return False
    return analyse(net).dof >= 1


def random_network(seed: int) -> Network:
    """Return the random network of ``seed`` (a well-formed one: see :func:`_acceptable`)."""
    rng = random.Random(seed)
    while True:
        net = _draw(rng, seed)
        if _acceptable(net):
            return net


def _draw(rng: random.Random, seed: int) -> Network:
    n = rng.randint(2, 5)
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
    for x in nodes:
        if rng.random() < 0.6:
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
    if rng.random() < 0.4 and any(x.kind == "T" for x in nodes):
        g = round(rng.uniform(5.0, 12.0), 3)
        nodes = [
            Node(x.name, x.kind, x.sense, rng.choice(_GRAVITY), x.velocity) if x.kind == "T" else x
            for x in nodes
        ]
    parts = b.parts[:]
    rng.shuffle(parts)
    independent = tuple(rng.sample(names, rng.randint(1, n))) if rng.random() < 0.4 else ()
    net = Network(tuple(nodes), tuple(parts), g=g, method=rng.choice(("lagrange", "newton")))
    return Network(
        net.nodes, net.parts, _outputs(rng, net), g, net.method, f"seed {seed}", independent
    )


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
