r"""Outputs: linear maps :math:`y = c_q q + c_v \dot q + c_a \ddot q + d_0 u + d_1 \dot u + d_2 \ddot u`.

An output is a coordinate, its velocity or acceleration, a relative motion,
an element's force, or the force the elements transmit to the ground.
:func:`output` gives the linear map of a spec of the output language
(``"x"``, ``"omega"``, ``"velocity(x)"``, ``"x2 - x1"``, ``"force(k1)"``,
``"force(k) + force(b)"``, ``"reaction()"``), read by
:func:`eomgen.linear.language.parse_output`.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.linear import linearize
>>> s2 = eg.System("two", (eg.Mass("m1", at="x1"), eg.Mass("m2", at="x2"),
...     eg.Spring("k", between=("x1", "x2")), eg.Spring("k0", between=("x1", eg.GROUND))))
>>> y = output(linearize(eg.derive(s2).eom), "x2 - x1")
>>> y.cq
(-1, 1)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import sympy as sp

from eomgen.errors import ModelError
from eomgen.linear.language import ElementForce, Motion, OutputSpec, Reaction, Term, parse_output
from eomgen.model import GROUND, Contact, Cord, Damper, Spring
from eomgen.notation import t

if TYPE_CHECKING:
    from eomgen.kinematics import Reduction
    from eomgen.linear.mck import LinearModel

__all__ = ["Output", "output"]


@dataclass(frozen=True, slots=True)
class Output:
    """A linear output; ``quantity`` is what it measures (``"length"``, ``"force"``, ...).

    ``d2`` holds the coefficients of the inputs' second derivatives (the
    acceleration of a node moved by a position source); empty means zero.
    """

    label: str
    cq: tuple[sp.Expr, ...]
    cv: tuple[sp.Expr, ...]
    ca: tuple[sp.Expr, ...]
    d0: tuple[sp.Expr, ...]
    d1: tuple[sp.Expr, ...]
    quantity: str = ""
    d2: tuple[sp.Expr, ...] = ()

    @property
    def dd(self) -> tuple[sp.Expr, ...]:
        """The coefficients of the inputs' second derivatives, zeros included."""
        return self.d2 or tuple(sp.Integer(0) for _ in self.d0)

    def __add__(self, other: Output) -> Output:
        def add(x: tuple[sp.Expr, ...], y: tuple[sp.Expr, ...]) -> tuple[sp.Expr, ...]:
            return tuple(a + b for a, b in zip(x, y, strict=True))

        return Output(
            f"{self.label} + {other.label}",
            add(self.cq, other.cq),
            add(self.cv, other.cv),
            add(self.ca, other.ca),
            add(self.d0, other.d0),
            add(self.d1, other.d1),
            quantity=self.quantity if self.quantity == other.quantity else "",
            d2=add(self.dd, other.dd),
        )

    def scaled(self, k: sp.Expr | int, label: str) -> Output:
        """Return ``k`` times this output."""

        def times(x: tuple[sp.Expr, ...]) -> tuple[sp.Expr, ...]:
            return tuple(k * a for a in x)

        return Output(
            label,
            times(self.cq),
            times(self.cv),
            times(self.ca),
            times(self.d0),
            times(self.d1),
            quantity=self.quantity,
            d2=times(self.dd),
        )

    def relabel(self, label: str, quantity: str | None = None) -> Output:
        """Return the same output under another label (and quantity)."""
        q = self.quantity if quantity is None else quantity
        return Output(label, self.cq, self.cv, self.ca, self.d0, self.d1, q, self.d2)

    def time_expression(self, q: tuple[sp.Expr, ...], inputs: tuple[sp.Expr, ...]) -> sp.Expr:
        """Return the output as an expression in q, its rates and the inputs."""
        terms = [a * qi for a, qi in zip(self.cq, q, strict=True)]
        terms += [a * qi.diff(t) for a, qi in zip(self.cv, q, strict=True)]
        terms += [a * qi.diff(t, 2) for a, qi in zip(self.ca, q, strict=True)]
        terms += [a * u for a, u in zip(self.d0, inputs, strict=True)]
        terms += [a * u.diff(t) for a, u in zip(self.d1, inputs, strict=True)]
        terms += [a * u.diff(t, 2) for a, u in zip(self.dd, inputs, strict=True)]
        return sp.Add(*terms)


def _zeros(n: int) -> list[sp.Expr]:
    return [sp.Integer(0)] * n


def _at_operating_point(lin: LinearModel, expr: sp.Expr) -> sp.Expr:
    """Evaluate a Jacobian entry at the linear model's operating point (coordinates 0 if absent)."""
    point = {q: sp.Integer(0) for q in lin.q}
    op = lin.operating_point
    if op is not None:
        point |= {k: v for k, v in op.as_dict().items() if k in point}
    return expr.xreplace(point)


def _reduction(lin: LinearModel) -> Reduction:
    """The reduction ``lin`` came from (``output`` refuses a model without one)."""
    if lin.reduction is None:
        msg = "outputs need a model that came from a derivation (it carries its system)"
        raise ModelError(msg)
    return lin.reduction


def _node_map(lin: LinearModel, node: str, order: int, label: str, quantity: str) -> Output:
    """The displacement (order 0), velocity (1) or acceleration (2) of ``node``."""
    red = _reduction(lin)
    n, m = lin.n, len(lin.inputs)
    rows = [_zeros(n), _zeros(n), _zeros(n)]
    d = [_zeros(m), _zeros(m), _zeros(m)]
    if node != GROUND:
        for j, a in red.jacobian_of(node):
            if node in red.swinging:  # a large-angle bar's point: its Jacobian at the point
                a = _at_operating_point(lin, a)
            rows[order][j] += a
        driven = red.driven_of(node)
        if driven != 0:
            expr = red.rate_subs(sp.diff(driven, t, order)) if order else driven
            for k, u in enumerate(lin.inputs):
                marks = [sp.Dummy(f"d{i}") for i in range(3)]
                e = expr.xreplace({u.diff(t, 2): marks[2]}).xreplace({u.diff(t): marks[1]})
                e = e.xreplace({u: marks[0]})
                for i in range(3):
                    d[i][k] += sp.diff(e, marks[i])
    return Output(
        label,
        tuple(rows[0]),
        tuple(rows[1]),
        tuple(rows[2]),
        tuple(d[0]),
        tuple(d[1]),
        quantity,
        tuple(d[2]) if any(x != 0 for x in d[2]) else (),
    )


def _element_force(lin: LinearModel, name: str) -> Output:
    system = _reduction(lin).system
    b = system.element(name)
    if not isinstance(b, Spring | Damper | Cord | Contact):  # parse_output checked it
        msg = f"force({name}): '{name}' is not a spring, damper, cord or contact"
        raise ModelError(msg)
    a, c = b.between
    rot = b.domain.value == "rotational"
    label = f"{'torque' if rot else 'force'} in {name}"
    e = _node_map(lin, c, 0, label, "") + _node_map(lin, a, 0, label, "").scaled(-1, label)
    ed = _node_map(lin, c, 1, label, "") + _node_map(lin, a, 1, label, "").scaled(-1, label)
    k = b.stiffness
    cc = b.damping
    if isinstance(b, Spring | Damper) and b.law is not None:  # cords and contacts have none
        k, cc = _law_slopes(lin, b)
    out = e.scaled(k or 0, label) + ed.scaled(cc or 0, label)
    if isinstance(b, Contact):  # a contact reports its compression, positive when pushing
        label = f"compression force in {name}"
        out = out.scaled(-1, label)
    return out.relabel(label, "torque" if rot else "force")


def _law_slopes(lin: LinearModel, b: Spring | Damper) -> tuple[sp.Expr, sp.Expr]:
    """Slopes of a nonlinear law at the operating point (linearized element force)."""
    from eomgen.model import DELTA

    op = lin.operating_point
    if op is None:
        msg = f"force({b.name}): the element is nonlinear; linearize about an operating point first"
        raise ModelError(msg)
    red = _reduction(lin)
    a, c = b.between
    point = op.as_dict()
    e = (red.position_of(c) - red.position_of(a)).xreplace(point)
    ed = red.rate_subs(sp.diff(red.position_of(c) - red.position_of(a), t)).xreplace(point)
    var = b.law_variable
    slope = sp.diff(b.law, var).xreplace({var: ed if var != DELTA else e})
    return (slope, sp.Integer(0)) if var == DELTA else (sp.Integer(0), slope)


def _reaction(lin: LinearModel) -> Output:
    red = _reduction(lin)
    total: Output | None = None
    for b in red.system.branches:
        a, c = b.between
        if GROUND not in (a, c):
            continue
        f = _element_force(lin, b.name)
        if isinstance(b, Contact):
            f = f.scaled(-1, f.label)  # back to the tension convention
        # an element pulls the ground toward its other end with its tension
        f = f.scaled(-1 if a != GROUND else 1, "reaction")
        total = f if total is None else total + f
    assert total is not None  # parse_output checked that an element is tied to the ground
    return total


def output(lin: LinearModel, spec: str) -> Output:
    """Return the output described by ``spec`` for the linear model ``lin``.

    Parameters
    ----------
    lin : LinearModel
        The model (it must come from a derivation, so that it knows its system).
    spec : str
        A spec of the output language (:mod:`eomgen.linear.language`): ``"x"``,
        ``"omega"``, ``"velocity(x)"``, ``"acceleration(x)"``, ``"x2 - x1"``,
        ``"force(k1)"``, ``"reaction()"``, or a sum or difference of these with numeric
        factors.

    Returns
    -------
    Output

    Raises
    ------
    ModelError
        For an unknown node or element, anything outside the output language, or
        ``engaged(...)`` (a simulation's switch, not a linear output).

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> s1 = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> output(linearize(eg.derive(s1).eom), "force(k)").cq
    (-k,)
    """
    red = getattr(lin, "reduction", None)
    if red is None:
        msg = "outputs need a model that came from a derivation (it carries its system)"
        raise ModelError(msg)
    parsed = parse_output(red.system, spec)
    total: Output | None = None
    for factor, term in parsed.terms:
        part = _term(lin, term, parsed)
        part = part if factor == 1 else part.scaled(factor, part.label)
        total = part if total is None else total + part
    assert total is not None  # a spec has at least one term
    return total.relabel(parsed.label, parsed.quantity)


def _term(lin: LinearModel, term: Term, parsed: OutputSpec) -> Output:
    """The linear map of one term of the output language."""
    match term:
        case Motion(node=node, order=order):
            return _node_map(lin, node, order, "", "")
        case ElementForce(element=name):
            return _element_force(lin, name)
        case Reaction():
            return _reaction(lin)
    msg = f"output {parsed.text!r}: engaged() is the state of a one-sided element in a simulation, not a linear output"
    raise ModelError(msg)
