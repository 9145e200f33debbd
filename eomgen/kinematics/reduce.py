r"""Reduce a System to independent generalized coordinates.

Every transformer states a linear relation between node displacements (a
*row*); the ground is fixed and prescribed motions are known functions of
time. Redundancy and consistency are decided by rank, so the verdict does not
depend on the order of declaration: the rows are eliminated exactly and
fraction-free over the parameters (:mod:`eomgen.kinematics.elimination`).

* A row that does not lie in the span of the rows taken before (over the
  unknown nodes) makes one of its nodes *dependent*: the least preferred one
  left in the reduced row (preference: the system's ``independent`` list, then
  nodes carrying a mass or inertia, then declaration order). The dependent set
  is the same whatever the order of the rows.
* A row in that span is *redundant* when its remainder vanishes identically;
  otherwise it contradicts the others on the ground or the inputs and the
  mechanism would lock.
* Transformers that touch neither the ground nor a driven node may carry
  their nodes along but never hold one at rest by themselves; if they do (three
  external gears in a ring, two gear pairs of different ratios between the same
  shafts), the ratios around a loop disagree and the mechanism would lock.

Either lock is a :class:`~eomgen.errors.KinematicsError` naming the
transformer that closes the loop.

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

from collections.abc import Mapping
from dataclasses import dataclass, field

import sympy as sp
from sympy.polys.rings import PolyElement

from eomgen.errors import KinematicsError
from eomgen.kinematics.elimination import Echelon, as_exprs, polynomial_rows
from eomgen.model import GROUND, Motion, MotionKind, System
from eomgen.model.transformers import Sense
from eomgen.notation import Substitution, coordinate, dot, t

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
    velocity input: :math:`\dot w = v(t)`. ``swinging`` lists the points of
    large-angle bars, whose positions (and Jacobian rows) are nonlinear in ``q``.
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
    swinging: tuple[str, ...] = ()
    _where: dict[str, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        where: dict[str, int] = {}
        for i, name in enumerate(self.nodes):
            where.setdefault(name, i)  # the first, as tuple.index
        object.__setattr__(self, "_where", where)

    def driven_of(self, node: str) -> sp.Expr:
        """Return the part of a node's displacement set by the inputs alone (0 for most)."""
        if node == GROUND:
            return sp.Integer(0)
        return self.driven[self.index(node)]

    def index(self, node: str) -> int:
        """Return the position of ``node`` in :attr:`nodes`."""
        i = self._where.get(node)
        if i is None:
            msg = f"'{node}' is not a node of system '{self.system.name}'"
            raise KinematicsError(msg)
        return i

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
        reps: Substitution = {}
        for w, v in self.rates:
            reps[dot(w, 2)] = dot(v)
            reps[dot(w)] = v
        return expr.subs(reps)

    @property
    def dof(self) -> int:
        """The number of independent coordinates."""
        return len(self.q)


def _preference(system: System) -> dict[str, int]:
    massive = {e.at for e in system.inertials}
    for b in system.bodies:  # a rigid body's angle (and its pivot, if it has mass) carry inertia
        if b.J != 0 or (b.m != 0 and b.cm != 0):
            massive.add(b.angle)
        if b.m != 0:
            massive.add(b.pivot)
    order = list(dict.fromkeys(system.independent))
    taken = set(order)
    order += [n for n in system.node_names if n in massive and n not in taken]
    taken.update(order)
    order += [n for n in system.node_names if n not in taken]
    return {n: i for i, n in enumerate(order)}


def _check_floating(floating: Echelon[str], row: dict[str, PolyElement], name: str) -> None:
    """Add a transformer touching neither the ground nor a driven node; refuse a jam.

    Such transformers can carry their nodes with them but never hold one at
    rest by themselves: if they do, the ratios around a loop disagree.
    """
    rest = floating.reduce(row)
    if not rest:
        return
    touched = floating.add(rest, floating.pivot_of(rest, set(rest)))
    lone = floating.lone_pivots(touched)
    if lone:
        held = ", ".join(f"'{n}'" for n in sorted(lone, key=str))
        msg = (
            f"transformer '{name}' closes a loop whose ratios disagree: with it, transformers "
            f"attached to neither the ground nor a driven node hold {held} at rest, "
            "which would lock the mechanism"
        )
        raise KinematicsError(msg)


@dataclass(frozen=True, slots=True)
class _Row:
    """One linear constraint row and where it comes from (a transformer, a bar's point)."""

    name: str
    force_name: str
    symbol: str
    nodes: tuple[str, ...]
    terms: tuple[tuple[str, sp.Expr], ...]


def _constraint_sources(system: System, senses: Mapping[str, Sense]) -> list[_Row]:
    """Every constraint row: one per transformer, one per point of every rigid bar."""
    out = [
        _Row(tr.name, tr.force_name, f"{tr.force_symbol}_{tr.name}", tr.nodes, tr.terms(senses))
        for tr in system.transformers
    ]
    for b in system.bodies:
        for point, terms in b.rows(senses):
            out.append(
                _Row(
                    f"{b.name} (point {point})",
                    b.force_name,
                    f"{b.force_symbol}_{b.name}_{point}",
                    (point, b.pivot, b.angle),
                    terms,
                )
            )
    return out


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
        if m.at in motions:
            msg = f"node '{m.at}' is driven by both '{motions[m.at].name}' and '{m.name}'"
            raise KinematicsError(msg)
        motions[m.at] = m
    known: dict[str, sp.Expr] = {GROUND: sp.Integer(0)}
    rates: list[tuple[sp.Expr, sp.Expr]] = []
    for node, m in motions.items():
        if m.kind == MotionKind.POSITION:
            known[node] = m.signal
        else:
            w = coordinate(node)
            known[node] = w
            rates.append((w, m.signal))
    # the points of large-angle bars follow x_O + s sin(theta): solved after the linear rows
    swinging = {
        n: (b, pos) for b in system.bodies if b.large_angle for n, pos in b.points if n != GROUND
    }
    funcs = {n: coordinate(n) for n in system.node_names if n not in known and n not in swinging}
    rank = _preference(system)
    transformers = _constraint_sources(system, senses)
    terms_of = [tr.terms for tr in transformers]
    raw: list[dict[str, sp.Expr]] = []
    for terms in terms_of:
        coeffs: dict[str, sp.Expr] = {}
        for n, a in terms:
            coeffs[n] = coeffs.get(n, sp.Integer(0)) + a
        raw.append(coeffs)
    ring, rows = polynomial_rows(raw)
    main: Echelon[str] = Echelon(ring, key=rank.__getitem__)
    floating: Echelon[str] = Echelon(ring, key=rank.__getitem__)
    constraints: list[Constraint] = []
    for tr, terms, row in zip(transformers, terms_of, rows, strict=True):
        lam = sp.Symbol(tr.symbol, real=True)
        if not any(n == GROUND or n in known for n in tr.nodes):
            _check_floating(floating, row, tr.name)
        rest = main.reduce(row)
        if not any(c in funcs for c in rest):
            if rest:
                residual = _clean(sp.Add(*(a.as_expr() * known[c] for c, a in rest.items())))
                msg = (
                    f"transformer '{tr.name}' closes a loop whose ratios disagree: it "
                    f"requires {residual} = 0, which would lock the mechanism"
                )
                raise KinematicsError(msg)
            constraints.append(Constraint(tr.name, tr.force_name, terms, lam, redundant=True))
            continue
        main.add(rest, main.pivot_of(rest, set(funcs)))
        constraints.append(Constraint(tr.name, tr.force_name, terms, lam))

    names = tuple(n for n in system.node_names if n in funcs and n not in main.rows)
    if not names:
        msg = f"system '{system.name}' has no independent coordinate left: every node is fixed or driven"
        raise KinematicsError(msg)
    q = tuple(funcs[n] for n in names)
    qindex = {n: j for j, n in enumerate(names)}
    nodes = system.node_names
    position: list[sp.Expr] = []
    jacobian: list[tuple[tuple[int, sp.Expr], ...]] = []
    driven: list[sp.Expr] = []
    for n in nodes:
        jrow: tuple[tuple[int, sp.Expr], ...]
        if n in swinging:
            x, jrow, d = sp.Integer(0), (), sp.Integer(0)  # filled in below
        elif n in qindex:
            x, jrow, d = funcs[n], ((qindex[n], sp.Integer(1)),), sp.Integer(0)
        elif n in known:
            x, jrow, d = known[n], (), known[n]
        else:
            x, jrow, d = _solve(as_exprs(main.rows[n]), n, qindex, q, known)
        position.append(x)
        jacobian.append(jrow)
        driven.append(d)
    # parents first: a large-angle bar may hang from another one's point
    depth = {}
    for n in swinging:
        d, up = 0, swinging[n][0].pivot
        while up in swinging and d <= len(swinging):
            d, up = d + 1, swinging[up][0].pivot
        depth[n] = d
    for n, (bar, pos) in sorted(swinging.items(), key=lambda item: depth[item[0]]):
        i = nodes.index(n)
        x_o = position[nodes.index(bar.pivot)] if bar.pivot != GROUND else sp.Integer(0)
        theta = position[nodes.index(bar.angle)]
        position[i] = bar.point_position(pos, x_o, theta)
        driven[i] = driven[nodes.index(bar.pivot)] if bar.pivot != GROUND else sp.Integer(0)
        jac: dict[int, sp.Expr] = {}
        for j, qj in enumerate(q):
            a = sp.diff(position[i], qj)
            if a != 0:
                jac[j] = a
        jacobian[i] = tuple(sorted(jac.items()))
    # The position w of every velocity-driven node is carried as an input tied to
    # its velocity input by ``rates`` (w' = v), whether or not an element feels it:
    # an output may ask for it (docs/engine.md, "Velocity sources").
    inputs = tuple(dict.fromkeys([s.signal for s in system.sources] + [w for w, _ in rates]))
    return Reduction(
        system=system,
        names=names,
        q=q,
        nodes=nodes,
        position=tuple(position),
        jacobian=tuple(jacobian),
        constraints=tuple(constraints),
        prescribed=tuple(motions),
        inputs=inputs,
        rates=tuple(rates),
        driven=tuple(driven),
        swinging=tuple(swinging),
    )


def _solve(
    row: dict[str, sp.Expr],
    node: str,
    qindex: dict[str, int],
    q: tuple[sp.Expr, ...],
    known: dict[str, sp.Expr],
) -> tuple[sp.Expr, SparseRow, sp.Expr]:
    """Solve a reduced row for its pivot ``node``: position, Jacobian row, driven part."""
    pivot = row[node]
    jac = sorted((qindex[c], _clean(-a / pivot)) for c, a in row.items() if c in qindex)
    driven = _clean(
        sp.expand(sp.Add(*(-a / pivot * known[c] for c, a in row.items() if c in known)))
    )
    return sp.Add(*(a * q[j] for j, a in jac), driven), tuple(jac), driven
