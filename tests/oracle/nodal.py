r"""An independent nodal-impedance solver for lumped mechanical networks (numpy only).

This module shares no code with eomgen and does not import it: it is the
oracle the engine is checked against. A network is plain data (:class:`Network`,
:class:`Node`, :class:`Part`, :class:`Term`); its conventions are written here
from ``docs/engine.md`` and the element docstrings, not from the engine's code:

* every node is a displacement (``"T"``) or a rotation (``"R"``) with its own
  positive direction; the ground is ``"ground"`` and does not move;
* a two-terminal part ``between = (a, b)`` has the extension
  :math:`e = x_b - x_a` and the tension :math:`T = k e` (spring) or
  :math:`T = c \dot e` (damper); it pushes ``a`` with :math:`+T`, ``b`` with
  :math:`-T`;
* transformers are linear constraints :math:`\sum_i g_i x_i = 0`:
  gear ``r_a \phi_a + r_b \phi_b = 0`` (external mesh, :math:`\phi` measured
  ccw; internal: ``r_a \phi_a - r_b \phi_b = 0``; a ``cw`` coordinate is
  :math:`-\phi`), drum :math:`x = \pm r\theta`, lever
  :math:`x_b = -(l_2/l_1) x_a` (pivot between the ends) or
  :math:`+(l_2/l_1)x_a` (pivot at an end), pulley :math:`x_c = (x_a+x_b)/2`,
  cable :math:`x_b = \pm x_a`;
* a force or torque adds :math:`\pm F` to its node's balance; a position source
  prescribes :math:`X = U`, a velocity source :math:`sX = U`;
* gravity loads a mass on node ``x`` with :math:`m g \gamma_x` along ``+x``;
* a rigid body (``bar``, ``disk``: a bar, a pendulum, a massive pulley, a
  rolling disk) is referred to a point :math:`O` on it (its pivot: the ground
  or a node) and its angle :math:`\theta`; a point at the signed position
  :math:`s` along it moves across it by :math:`x_P = x_O + s\theta` (one more
  constraint row, :math:`x_P - x_O - s\theta = 0`; a point on the ground is a
  contact that does not slip); its kinetic energy
  :math:`\tfrac12 m(\dot x_O + d\dot\theta)^2 + \tfrac12 J\dot\theta^2`
  (centre of mass at :math:`s = d`, :math:`J` about it) stamps
  :math:`s^2 m\,[1, d; d, d^2] + s^2 J` on :math:`(x_O, \theta)`; a weight
  :math:`W` at the position :math:`s` of a bar hanging (:math:`a = 1`) or
  standing (:math:`a = -1`) from :math:`O` is at the height
  :math:`a s\cos\theta` below :math:`O`, so its potential energy
  :math:`-W a s\cos\theta \approx \text{const} + \tfrac12 W a s\,\theta^2`
  stamps the gravity stiffness :math:`W a s` on :math:`\theta`, and on the
  angle of every bar above it when :math:`O` is itself a point of a hanging
  bar (a double pendulum); gravity across the body (:math:`\gamma`: the
  pivot node's, or the body's own with a ground pivot) loads
  :math:`x_O` with :math:`m g \gamma` and :math:`\theta` with :math:`m g \gamma d`.

At a complex frequency :math:`s` the unknowns are every node's transform
:math:`X`, one multiplier :math:`\lambda` per independent constraint row and one
source force :math:`\mu` per prescribed node; the equations are the node
balances :math:`Z X + A^T [\lambda; \mu] = F` (with :math:`Z` stamped:
:math:`m s^2` or :math:`J s^2` on the diagonal, :math:`k` and :math:`c s`
between the terminals) bordered by the kinematic rows :math:`A X = [0; U]`,
:math:`A = [G; E_P]`. Redundant constraint rows are removed by a rank-revealing
SVD, so the answer never depends on the order in which parts are declared.

Examples
--------
A mass on a spring and a damper to the ground, driven by a force:

>>> net = Network(
...     nodes=(Node("x"),),
...     parts=(Part("mass", "m", ("x",), (("m", 2.0),)),
...            Part("spring", "k", ("x", GROUND), (("k", 8.0),)),
...            Part("damper", "c", ("x", GROUND), (("c", 1.0),)),
...            Part("force", "F", ("x",))),
...     outputs=(Output.of("x"),))
>>> H = solve(net, [1j])
>>> bool(abs(H.response["F", "x"][0] - 1 / (2 * (1j) ** 2 + 1 * 1j + 8)) < 1e-14)
True
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "BODIES",
    "BRANCHES",
    "GROUND",
    "SOURCES",
    "TRANSFORMERS",
    "Body",
    "Network",
    "Node",
    "Output",
    "Part",
    "Solution",
    "Term",
    "analyse",
    "body",
    "solve",
    "static",
]

GROUND = "ground"

INERTIALS = ("mass", "inertia")
BRANCHES = ("spring", "damper", "tspring", "rdamper", "cord", "contact")
ONE_SIDED = ("cord", "contact")
TRANSFORMERS = ("gear", "drum", "lever", "pulley", "cable")
SOURCES = ("force", "torque", "position", "velocity")
BODIES = ("bar", "disk")
_ALONG = {"horizontal": 0, "down": 1, "up": -1}

# rank decisions: singular values below this fraction of the largest are zero
RANK_TOL = 1e-9


@dataclass(frozen=True)
class Node:
    """A coordinate: ``kind`` "T" (translational) or "R" (rotational).

    ``sense`` is "cw" or "ccw" (rotations); ``gravity`` the component of the
    gravitational acceleration along the positive direction, a multiple of g;
    ``velocity`` an optional name for the node's velocity as an output.
    """

    name: str
    kind: str = "T"
    sense: str = "ccw"
    gravity: float = 0.0
    velocity: str = ""


@dataclass(frozen=True)
class Part:
    """One element: ``kind`` names it, ``nodes`` are its terminals, ``params`` its values.

    * inertials ``mass``/``inertia``: ``nodes=(at,)``, one parameter;
    * branches ``spring``/``damper``/``tspring``/``rdamper``: ``nodes=(a, b)``, one parameter
      (a spring may carry a second one, its free length ``L``: ``T = k (e - L)``);
    * ``cord``/``contact`` (engaged: a spring and a damper in parallel): ``(a, b)``,
      parameters ``(k, c, length)``; a cord's length is its slack length ``L``
      (``T = k (e - L) + c e'``), a contact's its gap ``g`` (``T = k (e + g) + c e'``,
      its ``force`` output is the compression ``-T``);
    * ``gear``: ``(a, b)``, parameters ``(r_a, r_b)``, ``option`` "external"/"internal";
    * ``drum``: ``(shaft, line)``, parameter ``r``, ``option`` +1/-1;
    * ``lever``: ``(a, b)``, parameters ``(l1, l2)``, ``option`` "between"/"end";
    * ``pulley``: ``(center, end_a, end_b)``, no parameter;
    * ``cable``: ``(a, b)``, no parameter, ``option`` +1/-1;
    * ``bar``: ``(pivot, angle, *points)``, parameters ``(m, J, d, gamma, s_1, ...)``
      (mass, inertia about the centre of mass, centre of mass at ``d`` along the bar,
      the gravity across it as a multiple of g when the pivot is the ground, and each
      point's position), ``option`` its axis "horizontal", "down" (hanging) or "up"
      (standing);
    * ``disk``: ``(center, angle, on)``, parameters ``(m, J, r)``: a disk rolling
      without slip on ``on`` (the ground or a moving surface), its contact point at
      ``-r`` from its centre;
    * sources ``force``/``torque`` (``option`` the sign +1/-1), ``position``,
      ``velocity``: ``nodes=(at,)``; the part's name is the input's name.
    """

    kind: str
    name: str
    nodes: tuple[str, ...]
    params: tuple[tuple[str, float], ...] = ()
    option: str | int = ""

    def value(self, i: int = 0) -> float:
        """The ``i``-th parameter's value."""
        return self.params[i][1]


@dataclass(frozen=True)
class Term:
    """One term of an output: ``coef`` times a quantity.

    ``what`` is "position", "velocity", "acceleration" (of node ``arg``),
    "force" (the tension of branch ``arg``) or "reaction" (the force the
    grounded branches exert on the ground).
    """

    coef: float
    what: str
    arg: str = ""


@dataclass(frozen=True)
class Output:
    """A linear output: a sum of terms, and how to ask eomgen for it (``spec``)."""

    spec: str
    terms: tuple[Term, ...]

    @staticmethod
    def of(node: str) -> Output:
        """The position of ``node``.

        Examples
        --------
        >>> Output.of("x").terms
        (Term(coef=1.0, what='position', arg='x'),)
        """
        return Output(node, (Term(1.0, "position", node),))


@dataclass(frozen=True)
class Network:
    """A network: nodes, parts in declaration order, gravity, outputs and a label."""

    nodes: tuple[Node, ...]
    parts: tuple[Part, ...]
    outputs: tuple[Output, ...] = ()
    g: float | None = None
    method: str = "lagrange"
    label: str = ""
    independent: tuple[str, ...] = ()  # eomgen's coordinate preference; the oracle ignores it

    def node(self, name: str) -> Node:
        """Return the node called ``name``."""
        for n in self.nodes:
            if n.name == name:
                return n
        raise KeyError(name)

    def part(self, name: str) -> Part:
        """Return the part called ``name``."""
        for p in self.parts:
            if p.name == name:
                return p
        raise KeyError(name)

    def of_kind(self, *kinds: str) -> tuple[Part, ...]:
        """The parts of these kinds, in declaration order."""
        return tuple(p for p in self.parts if p.kind in kinds)

    @property
    def inputs(self) -> tuple[str, ...]:
        """The input names, in declaration order."""
        return tuple(p.name for p in self.of_kind(*SOURCES))

    @property
    def prescribed(self) -> dict[str, Part]:
        """Node -> the motion source prescribing it."""
        return {p.nodes[0]: p for p in self.of_kind("position", "velocity")}


# ---------------------------------------------------------------------------
# Constraint rows, written from each transformer's geometry
# ---------------------------------------------------------------------------


def _constraint(net: Network, p: Part) -> dict[str, float]:
    """The row ``{node: g}`` of ``sum g x = 0`` for transformer ``p`` (ground dropped)."""
    if p.kind == "gear":
        a, b = p.nodes
        ra, rb = p.value(0), p.value(1)
        # angles measured ccw: phi = +theta (ccw node) or -theta (cw node)
        sa = -1.0 if a != GROUND and net.node(a).sense == "cw" else 1.0
        sb = -1.0 if b != GROUND and net.node(b).sense == "cw" else 1.0
        # pitch points roll together: external r_a phi_a = -r_b phi_b, internal r_a phi_a = r_b phi_b
        mesh = 1.0 if p.option == "external" else -1.0
        row = {a: ra * sa, b: mesh * rb * sb}
    elif p.kind == "drum":
        shaft, line = p.nodes
        row = {line: 1.0, shaft: -float(p.option) * p.value(0)}  # x - (+-) r theta = 0
    elif p.kind == "lever":
        a, b = p.nodes
        l1, l2 = p.value(0), p.value(1)
        # between: x_b = -(l2/l1) x_a -> l1 x_b + l2 x_a = 0; end: l1 x_b - l2 x_a = 0
        row = {b: l1, a: l2 if p.option == "between" else -l2}
    elif p.kind == "pulley":
        c, a, b = p.nodes
        row = {c: 2.0}
        for e in (a, b):
            row[e] = row.get(e, 0.0) - 1.0
    elif p.kind == "cable":
        a, b = p.nodes
        row = {b: 1.0, a: -float(p.option)}
    else:  # pragma: no cover - the generator makes only the kinds above
        raise ValueError(p.kind)
    row.pop(GROUND, None)
    return row


@dataclass(frozen=True)
class Body:
    """A rigid body in plane motion, from a ``bar`` or ``disk`` part (see :class:`Part`).

    ``along`` is 1 for a bar hanging from its pivot, -1 standing on it, 0 lying
    across gravity; ``gamma`` the gravity across it when the pivot is the ground.
    """

    pivot: str
    angle: str
    m: float
    J: float
    d: float
    gamma: float
    along: int
    points: tuple[tuple[str, float], ...]

    def row(self, point: str, s: float) -> dict[str, float]:
        """The constraint ``x_P - x_O - s theta = 0`` of one point (ground dropped)."""
        row: dict[str, float] = {}
        for node, a in ((point, 1.0), (self.pivot, -1.0), (self.angle, -s)):
            row[node] = row.get(node, 0.0) + a
        row.pop(GROUND, None)
        return row


def body(p: Part) -> Body:
    """The rigid body of a ``bar`` or ``disk`` part.

    Examples
    --------
    >>> b = body(Part("disk", "w", ("x", "phi", GROUND), (("m", 2.0), ("J", 0.5), ("r", 0.4))))
    >>> b.points, b.row(*b.points[0])
    ((('ground', -0.4),), {'x': -1.0, 'phi': 0.4})
    """
    if p.kind == "disk":
        center, angle, on = p.nodes
        return Body(center, angle, p.value(0), p.value(1), 0.0, 0.0, 0, ((on, -p.value(2)),))
    pivot, angle, *points = p.nodes
    s = [v for _, v in p.params[4:]]
    return Body(
        pivot,
        angle,
        p.value(0),
        p.value(1),
        p.value(2),
        p.value(3),
        _ALONG[str(p.option)],
        tuple(zip(points, s, strict=True)),
    )


def point_of(net: Network, node: str) -> tuple[Body, float] | None:
    """The first body (in declaration order) that has ``node`` as a point, and its position."""
    if node == GROUND:
        return None
    for p in net.of_kind(*BODIES):
        b = body(p)
        for n, s in b.points:
            if n == node:
                return b, s
    return None


def _sag(net: Network) -> dict[str, float]:
    """The gravity stiffness of every hanging or standing body's angle (see the module text).

    Each weight (a body's own at its centre of mass, a mass on a node) is at
    the height ``a s cos(theta)`` below the pivot of the body it is on, and so
    on up the chain of bodies hanging from each other's points.
    """
    out: dict[str, float] = {}
    if net.g is None:
        return out

    def climb(W: float, node: str) -> None:
        seen = set()
        found = point_of(net, node)
        while found is not None and node not in seen:
            seen.add(node)
            b, s = found
            out[b.angle] = out.get(b.angle, 0.0) + W * b.along * s
            node = b.pivot
            found = point_of(net, node)

    for p in net.of_kind(*BODIES):
        b = body(p)
        if b.m:
            W = b.m * net.g
            out[b.angle] = out.get(b.angle, 0.0) + W * b.along * b.d
            climb(W, b.pivot)
    for p in net.of_kind("mass"):
        climb(p.value() * net.g, p.nodes[0])
    return out


def _row_basis(G: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the row space of ``G`` (rank by SVD)."""
    if G.shape[0] == 0:
        return G
    _, sv, vt = np.linalg.svd(G)
    r = int(np.sum(sv > RANK_TOL * max(sv[0], 1.0)))
    return vt[:r]


def _pinned(G: np.ndarray, names: list[str]) -> list[str]:
    """Nodes i whose e_i lies in the row space of the orthonormal rows ``G``."""
    out = []
    for i, n in enumerate(names):
        if G.shape[0] and np.linalg.norm(G[:, i]) > 1 - 1e-7:  # |projection of e_i| = 1
            out.append(n)
    return out


@dataclass
class Analysis:
    """What the kinematics alone say: the constraint basis and the ill-posed cases.

    ``locked`` lists nodes that the floating transformers (touching neither the
    ground nor a driven node) hold at rest by themselves: a loop whose ratios
    disagree. ``pinned`` lists every node the constraints hold at rest (also
    through the ground: such a node is simply fixed). ``conflict`` is true when
    prescribed motions cannot all hold at once; ``redundant`` counts constraint
    rows implied by the others.
    """

    names: list[str]
    index: dict[str, int]
    G: np.ndarray
    A: np.ndarray
    prescribed: list[str]
    locked: list[str]
    pinned: list[str]
    conflict: bool
    redundant: int
    dof: int


def analyse(net: Network) -> Analysis:
    """Build the kinematic rows and decide, by rank, what the constraints allow.

    Examples
    --------
    Three external gears in a ring lock; two cables in parallel are redundant:

    >>> R = lambda n: Node(n, "R")
    >>> ring = Network((R("a"), R("b"), R("c")), tuple(
    ...     Part("gear", f"g{i}", pair, (("ra", 1.0), ("rb", 1.0)), "external")
    ...     for i, pair in enumerate([("a", "b"), ("b", "c"), ("c", "a")])))
    >>> analyse(ring).locked
    ['a', 'b', 'c']
    >>> two = Network((Node("a"), Node("b")), (Part("cable", "r1", ("a", "b"), (), 1),
    ...                                        Part("cable", "r2", ("b", "a"), (), 1)))
    >>> an = analyse(two); an.redundant, an.locked, an.dof
    (1, [], 1)
    """
    names = [n.name for n in net.nodes]
    index = {n: i for i, n in enumerate(names)}
    prescribed = list(net.prescribed)
    rows, floating = [], []
    for p in net.of_kind(*TRANSFORMERS):
        row = np.zeros(len(names))
        for node, g in _constraint(net, p).items():
            row[index[node]] += g
        rows.append(row)
        if GROUND not in p.nodes and not any(n in prescribed for n in p.nodes):
            floating.append(row)
    for p in net.of_kind(*BODIES):  # one row per point of every body
        b = body(p)
        for point, s in b.points:
            row = np.zeros(len(names))
            for node, a in b.row(point, s).items():
                row[index[node]] += a
            rows.append(row)
            if not any(n == GROUND or n in prescribed for n in (point, b.pivot, b.angle)):
                floating.append(row)
    G0 = np.array(rows).reshape(len(rows), len(names))
    G = _row_basis(G0)
    # docs/engine.md: transformers touching neither the ground nor a driven node may
    # carry their nodes along but never hold one at rest by themselves (a lock); a node
    # held at rest through a transformer on the ground is simply fixed.
    locked = _pinned(_row_basis(np.array(floating).reshape(len(floating), len(names))), names)
    pinned = _pinned(G, names)
    E = np.zeros((len(prescribed), len(names)))
    for k, n in enumerate(prescribed):
        E[k, index[n]] = 1.0
    A = np.vstack([G, E])
    rank_a = _row_basis(A).shape[0] if A.shape[0] else 0
    conflict = rank_a < A.shape[0]
    return Analysis(
        names,
        index,
        G,
        A,
        prescribed,
        locked,
        pinned,
        conflict,
        G0.shape[0] - G.shape[0],
        len(names) - rank_a,
    )


# ---------------------------------------------------------------------------
# The bordered nodal matrix
# ---------------------------------------------------------------------------


def _stamp(net: Network, an: Analysis, s: complex, *, statics: bool = False) -> np.ndarray:
    """The bordered matrix ``[[Z(s), A^T], [A, 0]]``; at s = 0 (statics) only springs."""
    n = len(an.names)
    Z = np.zeros((n, n), dtype=complex)
    for p in net.parts:
        if p.kind in INERTIALS and not statics:
            i = an.index[p.nodes[0]]
            Z[i, i] += p.value() * s * s
        elif p.kind in BRANCHES:
            if p.kind in ("damper", "rdamper"):
                if statics:
                    continue
                y = p.value() * s
            elif p.kind in ONE_SIDED:
                y = p.value(0) + (0 if statics else p.value(1) * s)
            else:
                y = p.value()
            ends = [an.index[x] for x in p.nodes if x != GROUND]
            for i in ends:
                Z[i, i] += y
            if len(ends) == 2:
                i, j = ends
                Z[i, j] -= y
                Z[j, i] -= y
    for p in net.of_kind(*BODIES):
        b = body(p)
        if statics:
            continue
        # T = m/2 (x_O' + d theta')^2 + J/2 theta'^2
        ends = [(an.index[b.pivot], 1.0)] if b.pivot != GROUND else []
        ends.append((an.index[b.angle], b.d))
        for i, u in ends:
            for j, v in ends:
                Z[i, j] += b.m * u * v * s * s
        Z[an.index[b.angle], an.index[b.angle]] += b.J * s * s
    for angle, k in _sag(net).items():
        Z[an.index[angle], an.index[angle]] += k
    r = an.A.shape[0]
    big = np.zeros((n + r, n + r), dtype=complex)
    big[:n, :n] = Z
    big[:n, n:] = an.A.T
    big[n:, :n] = an.A
    return big


def _loads(net: Network, an: Analysis, s: complex) -> np.ndarray:
    """Right-hand sides, one column per input (unit input), in ``net.inputs`` order."""
    n = len(an.names)
    rg = an.G.shape[0]
    inputs = net.inputs
    rhs = np.zeros((n + an.A.shape[0], len(inputs)), dtype=complex)
    for k, name in enumerate(inputs):
        p = net.part(name)
        node = p.nodes[0]
        if p.kind in ("force", "torque"):
            rhs[an.index[node], k] += float(p.option or 1)
        else:
            row = n + rg + an.prescribed.index(node)
            rhs[row, k] = 1.0 if p.kind == "position" else 1.0 / s
    return rhs


def _gravity(net: Network, an: Analysis) -> np.ndarray:
    """The constant loads: weights and spring preloads (prescribed nodes held where they are).

    A branch with free length ``L`` has the tension ``k e - k L``: its constant
    part ``-k L`` pushes terminal ``a`` with ``-k L`` and terminal ``b`` with ``+k L``.
    """
    f = np.zeros(len(an.names) + an.A.shape[0], dtype=complex)
    for p in net.of_kind(*BRANCHES):
        L = _free_length(p)
        if L:
            a, b = p.nodes
            for node, sign in ((a, -1.0), (b, 1.0)):
                if node != GROUND:
                    f[an.index[node]] += sign * p.value(0) * L
    if net.g is None:
        return f
    for p in net.of_kind("mass"):
        node = p.nodes[0]
        f[an.index[node]] += p.value() * net.g * net.node(node).gravity
    for p in net.of_kind(*BODIES):  # a body's weight across it, at its centre of mass
        b = body(p)
        gamma = b.gamma if b.pivot == GROUND else net.node(b.pivot).gravity
        W = b.m * net.g * gamma
        if b.pivot != GROUND:
            f[an.index[b.pivot]] += W
        f[an.index[b.angle]] += W * b.d
    return f


def _singular(big: np.ndarray) -> bool:
    sv = np.linalg.svd(big, compute_uv=False)
    return bool(sv[-1] <= 1e-11 * sv[0])


def _measure(
    net: Network, an: Analysis, X: np.ndarray, s: complex, *, statics: bool = False
) -> np.ndarray:
    """Every output's value for node transforms ``X`` (rows: nodes, columns: cases).

    With ``statics`` the forces are total forces (free lengths included), not increments.
    """

    def x(node: str) -> np.ndarray:
        return np.zeros(X.shape[1], dtype=complex) if node == GROUND else X[an.index[node]]

    velocity_names = {n.velocity: n.name for n in net.nodes if n.velocity}
    out = np.zeros((len(net.outputs), X.shape[1]), dtype=complex)
    for r, y in enumerate(net.outputs):
        for term in y.terms:
            if term.what in ("position", "velocity", "acceleration"):
                node = velocity_names.get(term.arg, term.arg)
                power = ("position", "velocity", "acceleration").index(term.what)
                out[r] += term.coef * s**power * x(node)
            elif term.what == "force":
                p = net.part(term.arg)
                sign = -1 if p.kind == "contact" else 1  # a contact reports its compression
                out[r] += term.coef * sign * _tension(p, x, s, statics)
            elif term.what == "reaction":
                for p in net.of_kind(*BRANCHES):
                    a, b = p.nodes
                    if GROUND not in (a, b):
                        continue
                    # the branch pushes its 'a' terminal with +T and its 'b' terminal with -T
                    out[r] += term.coef * (1 if a == GROUND else -1) * _tension(p, x, s, statics)
            else:  # pragma: no cover
                raise ValueError(term.what)
    return out


def _tension(p: Part, x, s: complex, statics: bool = False) -> np.ndarray:
    a, b = p.nodes
    e = x(b) - x(a)
    if p.kind in ("damper", "rdamper"):
        return p.value() * s * e
    if p.kind in ONE_SIDED:
        return p.value(0) * (e - (_free_length(p) if statics else 0)) + p.value(1) * s * e
    return p.value() * (e - (_free_length(p) if statics else 0))


def _free_length(p: Part) -> float:
    """The extension at which a branch carries no spring force."""
    if p.kind == "cord":
        return p.value(2)
    if p.kind == "contact":
        return -p.value(2)
    return p.value(1) if p.kind in ("spring", "tspring") and len(p.params) > 1 else 0.0


@dataclass
class Solution:
    """Oracle answers at the frequencies ``s``.

    ``response[(input, output_spec)]`` holds H at each s; ``det`` the bordered
    determinant at each s (proportional to :math:`\\det(Ms^2+Cs+K)` of any
    choice of independent coordinates); ``singular`` is true when the network
    has no unique response (a part held by nothing).
    """

    s: np.ndarray
    analysis: Analysis
    response: dict[tuple[str, str], np.ndarray] = field(default_factory=dict)
    det: np.ndarray | None = None
    singular: bool = False


def solve(net: Network, s_values, *, check: bool = True) -> Solution:
    """Solve the network at each complex frequency in ``s_values``, every input at once.

    ``check=False`` skips the singularity test (for the ill-conditioned large-s probes).
    """
    an = analyse(net)
    sol = Solution(np.asarray(s_values, dtype=complex), an)
    if an.conflict:  # no motion of the nodes satisfies every prescription
        sol.singular = True
        return sol
    dets = []
    cols: dict[tuple[str, str], list[complex]] = {}
    for s in sol.s:
        big = _stamp(net, an, s)
        if check and _singular(big):
            sol.singular = True
            return sol
        dets.append(np.linalg.det(big))
        X = np.linalg.solve(big, _loads(net, an, s))[: len(an.names)]
        Y = _measure(net, an, X, s)
        for r, y in enumerate(net.outputs):
            for k, u in enumerate(net.inputs):
                cols.setdefault((u, y.spec), []).append(Y[r, k])
    sol.response = {key: np.array(v) for key, v in cols.items()}
    sol.det = np.array(dets)
    return sol


def order(net: Network, radius: float = 1.0) -> int:
    r"""The degree in s of the bordered determinant (the system order).

    The determinant is a polynomial of degree at most twice the number of
    nodes; its coefficients come from its values on a circle (a discrete
    Fourier transform), and the order is the highest one that is not round-off.

    Examples
    --------
    >>> net = Network((Node("x"), Node("y")),
    ...     (Part("mass", "m", ("x",), (("m", 1.0),)), Part("spring", "k", ("x", "y"), (("k", 2.0),)),
    ...      Part("damper", "c", ("y", GROUND), (("c", 3.0),))))
    >>> order(net)
    3
    """
    an = analyse(net)
    npts = 2 * len(an.names) + 3
    zs = radius * np.exp(2j * np.pi * np.arange(npts) / npts)
    vals = np.array([np.linalg.det(_stamp(net, an, z)) for z in zs])
    coeffs = np.fft.fft(vals) / npts  # vals[j] = sum c_k z_j^k -> fft gives c_k * npts (conj order)
    # fft computes sum_j v_j e^{-2 pi i jk/N}; with z_j = r e^{2 pi i j/N} this picks c_k r^k
    mags = np.abs(coeffs) / radius ** np.arange(npts)
    top = mags.max()
    if top == 0:
        return 0
    return int(max(k for k in range(npts) if mags[k] > 1e-9 * top))


def relative_growth(net: Network, big_s: float = 1e2) -> dict[tuple[str, str], int]:
    """For each (input, output): the exponent p of H ~ s^p as s grows (p <= 0: proper).

    Estimated from two large frequencies on a ray off the axes; a response
    that is identically zero gets ``-99``.
    """
    phase = np.exp(0.7j)
    lo = solve(net, [big_s * phase, 10 * big_s * phase], check=False)
    out = {}
    for key, v in lo.response.items():
        a, b = abs(v[0]), abs(v[1])
        if a < 1e-300 or b < 1e-300:
            out[key] = -99
        else:
            out[key] = round(float(np.log10(b / a)))
    return out


def static(net: Network) -> np.ndarray | None:
    """The outputs' static values under gravity and preloads (inputs zero), or None if not grounded.

    At s = 0 masses and dampers carry nothing; the springs and the
    constraints must hold every node, otherwise there is no unique static
    position and None is returned.

    Examples
    --------
    >>> net = Network((Node("x", gravity=1.0),),
    ...     (Part("mass", "m", ("x",), (("m", 2.0),)), Part("spring", "k", ("x", GROUND), (("k", 4.0),))),
    ...     outputs=(Output.of("x"), Output("force(k)", (Term(1.0, "force", "k"),))), g=9.0)
    >>> static(net).real.round(12).tolist()
    [4.5, -18.0]
    """
    an = analyse(net)
    if an.conflict:
        return None
    big = _stamp(net, an, 0.0, statics=True)
    if _singular(big):
        return None
    X = np.linalg.solve(big, _gravity(net, an)[:, None])[: len(an.names)]
    return _measure(net, an, X, 0.0, statics=True)[:, 0]
