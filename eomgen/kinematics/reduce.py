r"""Reduce a System to independent generalized coordinates.

Every transformer states a linear relation between node displacements; the
ground is fixed and prescribed motions are known functions of time. The
relations are taken one at a time, in declaration order. A relation that
joins nodes not yet related makes one of its nodes *dependent*: the least
preferred one (preference: the system's ``independent`` list, then nodes
carrying a mass or inertia, then declaration order). A relation among nodes
that are already related closes a loop: it must then hold identically (it is
*redundant*), otherwise the loop's ratios disagree and the mechanism would
lock, which is a :class:`~eomgen.errors.KinematicsError`.

Examples
--------
>>> import sympy as sp
>>> from eomgen.model import Gear, Inertia, RotationalDamper, System, Torque, GROUND
>>> r, R = sp.symbols("r R", positive=True)
>>> red = reduce(System("train", (
...     Torque("tau", at="a"), Gear("g", between=("a", "b"), r_a=r, r_b=R),
...     Inertia("J", at="b"), RotationalDamper("c", between=("b", GROUND)))))
>>> red.names
('b',)
>>> red.position_of("a") == -R / r * red.q[0]
True
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from eomgen.errors import KinematicsError
from eomgen.model import GROUND, Motion, MotionKind, System
from eomgen.notation import coordinate, t

__all__ = ["Constraint", "Reduction", "reduce"]

SparseRow = tuple[tuple[int, sp.Expr], ...]


@dataclass(frozen=True, slots=True)
class Constraint:
    r"""One transformer's relation :math:`\sum_i a_i x_i = 0` and its constraint force.

    ``multiplier`` is the symbol of the constraint force :math:`\lambda`
    (named after the transformer); it acts on node :math:`i` as :math:`a_i\lambda`.
    """

    element: str
    force_name: str
    terms: tuple[tuple[str, sp.Expr], ...]
    multiplier: sp.Symbol
    redundant: bool = False


@dataclass(frozen=True, slots=True)
class Reduction:
    r"""A system with its independent coordinates chosen.

    ``position[i]`` expresses node ``nodes[i]`` in the generalized
    coordinates ``q`` and the inputs; ``jacobian[i]`` holds the nonzero
    :math:`\partial x_i/\partial q_j` as ``((j, coefficient), ...)``.
    ``rates`` pairs the position function of a velocity-driven node with its
    velocity input: :math:`\dot w = v(t)`.
    """

    system: System
    names: tuple[str, ...]
    q: tuple[sp.Expr, ...]
    nodes: tuple[str, ...]
    position: tuple[sp.Expr, ...]
    jacobian: tuple[SparseRow, ...]
    constraints: tuple[Constraint, ...]
    prescribed: tuple[str, ...]
    inputs: tuple[sp.Expr, ...]
    rates: tuple[tuple[sp.Expr, sp.Expr], ...] = ()
    driven: tuple[sp.Expr, ...] = ()

    def driven_of(self, node: str) -> sp.Expr:
        """Return the part of a node's displacement set by the inputs alone (0 for most)."""
        if node == GROUND:
            return sp.Integer(0)
        return self.driven[self.index(node)]

    def index(self, node: str) -> int:
        """Return the position of ``node`` in :attr:`nodes`."""
        try:
            return self.nodes.index(node)
        except ValueError:
            msg = f"'{node}' is not a node of system '{self.system.name}'"
            raise KinematicsError(msg) from None

    def position_of(self, node: str) -> sp.Expr:
        """Return the displacement of ``node`` in terms of ``q`` and the inputs (0 for ground)."""
        if node == GROUND:
            return sp.Integer(0)
        return self.position[self.index(node)]

    def jacobian_of(self, node: str) -> SparseRow:
        r"""Return the nonzero :math:`\partial x_{node}/\partial q_j` as ``((j, a), ...)``."""
        if node == GROUND:
            return ()
        return self.jacobian[self.index(node)]

    def velocity_of(self, node: str) -> sp.Expr:
        """Return the velocity of ``node`` (velocity inputs substituted)."""
        return self.rate_subs(sp.diff(self.position_of(node), t))

    def rate_subs(self, expr: sp.Expr) -> sp.Expr:
        """Replace the derivatives of velocity-driven positions by their velocity inputs."""
        if not self.rates:
            return expr
        reps = {}
        for w, v in self.rates:
            reps[w.diff(t, 2)] = v.diff(t)
            reps[w.diff(t)] = v
        return expr.subs(reps)

    @property
    def dof(self) -> int:
        """The number of independent coordinates."""
        return len(self.q)


def _preference(system: System) -> dict[str, int]:
    massive = {e.at for e in system.inertials}
    order = list(system.independent)
    order += [n for n in system.node_names if n in massive and n not in order]
    order += [n for n in system.node_names if n not in order]
    return {n: i for i, n in enumerate(order)}


class _Components:
    """Union-find over node names; all known nodes share the component ``GROUND``."""

    def __init__(self) -> None:
        self.parent: dict[str, str] = {}

    def find(self, n: str) -> str:
        self.parent.setdefault(n, n)
        while self.parent[n] != n:
            self.parent[n] = self.parent[self.parent[n]]
            n = self.parent[n]
        return n

    def union(self, nodes: list[str]) -> None:
        roots = [self.find(n) for n in nodes]
        for r in roots[1:]:
            self.parent[r] = roots[0]


def _clean(expr: sp.Expr) -> sp.Expr:
    """Tidy a small linear coefficient (rational in the parameters)."""
    return sp.factor(sp.cancel(expr)) if expr.free_symbols else expr


def reduce(system: System) -> Reduction:
    """Choose independent coordinates and express every node in them.

    Parameters
    ----------
    system : System
        The declared system.

    Returns
    -------
    Reduction
        The generalized coordinates, node positions, constraints and inputs.

    Raises
    ------
    KinematicsError
        When a loop of transformers is inconsistent, or no coordinate is left free.

    Examples
    --------
    >>> from eomgen.model import Mass, Spring, System, GROUND
    >>> reduce(System("sdof", (Mass("m", at="x"), Spring("k", between=("x", GROUND))))).names
    ('x',)
    """
    senses = {c.name: c.sense for c in system.coordinates if c.sense is not None}
    motions: dict[str, Motion] = {}
    for m in system.of_type(Motion):
        if m.at in motions:  # type: ignore[union-attr]
            msg = f"node '{m.at}' is driven by both '{motions[m.at].name}' and '{m.name}'"  # type: ignore[union-attr]
            raise KinematicsError(msg)
        motions[m.at] = m  # type: ignore[union-attr,assignment]
    known: dict[str, sp.Expr] = {GROUND: sp.Integer(0)}
    rates: list[tuple[sp.Expr, sp.Expr]] = []
    for node, m in motions.items():
        if m.kind == MotionKind.POSITION:
            known[node] = m.signal
        else:
            w = coordinate(node)
            known[node] = w
            rates.append((w, m.signal))
    funcs = {n: coordinate(n) for n in system.node_names if n not in known}
    rank = _preference(system)
    dependent: dict[str, sp.Expr] = {}
    comps = _Components()
    constraints: list[Constraint] = []

    def value(node: str) -> sp.Expr:
        if node in known:
            return known[node]
        return dependent.get(node, funcs[node])

    for tr in system.transformers:
        terms = tr.terms(senses)
        lam = sp.Symbol(f"{tr.force_symbol}_{tr.name}", real=True)
        nodes = [n for n, _ in terms]
        groups = {comps.find(GROUND if n in known else n) for n in nodes}
        fresh = [n for n in nodes if n not in known and n not in comps.parent]
        expr = sp.Add(*(a * value(n) for n, a in terms))
        free = [n for n in funcs if n not in dependent and expr.has(funcs[n])]
        coeffs = {n: _clean(sp.diff(expr, funcs[n])) for n in free}
        coeffs = {n: a for n, a in coeffs.items() if a != 0}
        closes_loop = (len(groups) == 1 and not fresh and len(nodes) > 1) or not coeffs
        if closes_loop:
            residual = _clean(sp.expand(expr))
            if residual != 0:
                msg = (
                    f"transformer '{tr.name}' closes a loop whose ratios disagree: it "
                    f"requires {residual} = 0, which would lock the mechanism"
                )
                raise KinematicsError(msg)
            constraints.append(Constraint(tr.name, tr.force_name, terms, lam, redundant=True))
            continue
        dep = max(coeffs, key=lambda n: rank[n])
        solution = _clean(-(expr - coeffs[dep] * funcs[dep]) / coeffs[dep])
        solution = sp.expand(solution) if solution.is_Add or solution.is_Mul else solution
        solution = _collect_linear(solution, list(funcs.values()) + list(known.values()))
        dependent = {
            n: _collect_linear(e.subs(funcs[dep], solution), list(funcs.values()))
            for n, e in dependent.items()
        }
        dependent[dep] = solution
        comps.union([GROUND if n in known else n for n in nodes])
        constraints.append(Constraint(tr.name, tr.force_name, terms, lam))

    names = tuple(n for n in system.node_names if n in funcs and n not in dependent)
    if not names:
        msg = f"system '{system.name}' has no independent coordinate left: every node is fixed or driven"
        raise KinematicsError(msg)
    q = tuple(funcs[n] for n in names)
    nodes = system.node_names
    position = tuple(value(n) for n in nodes)
    qindex = {qi: j for j, qi in enumerate(q)}
    jacobian = tuple(_sparse_row(x, q, qindex) for x in position)
    driven = tuple(
        sp.Integer(0) if x in qindex else _clean(sp.expand(x - sp.Add(*(a * q[j] for j, a in row))))
        for x, row in zip(position, jacobian, strict=True)
    )
    # The position w of every velocity-driven node is carried as an input tied to
    # its velocity input by ``rates`` (w' = v), whether or not an element feels it:
    # an output may ask for it (docs/engine.md, "Velocity sources").
    inputs = tuple(
        dict.fromkeys(
            [s.signal for s in system.sources]  # type: ignore[union-attr]
            + [w for w, _ in rates]
        )
    )
    return Reduction(
        system=system,
        names=names,
        q=q,
        nodes=nodes,
        position=position,
        jacobian=jacobian,
        constraints=tuple(constraints),
        prescribed=tuple(motions),
        inputs=inputs,
        rates=tuple(rates),
        driven=driven,
    )


def _collect_linear(expr: sp.Expr, funcs: list[sp.Expr]) -> sp.Expr:
    """Write a linear expression as sum(coefficient * function) with tidy coefficients."""
    present = [f for f in funcs if not f.is_number and expr.has(f)]  # the ground is 0
    if not present:
        return expr
    rest = expr
    out = []
    for f in present:
        a = sp.diff(expr, f)
        out.append(_clean(a) * f)
        rest = rest - a * f
    rest = _clean(sp.expand(rest))
    return sp.Add(*out, rest)


def _sparse_row(
    x: sp.Expr, q: tuple[sp.Expr, ...], qindex: dict[sp.Expr, int]
) -> tuple[tuple[int, sp.Expr], ...]:
    if x in qindex:  # fast path: an independent node
        return ((qindex[x], sp.Integer(1)),)
    if not x.has(*q):
        return ()
    return tuple((j, _clean(a)) for j, qj in enumerate(q) if (a := sp.diff(x, qj)) != 0)
