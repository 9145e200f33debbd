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

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, overload

import sympy as sp

from eomgen.errors import ModelError
from eomgen.linear.language import ElementForce, Motion, OutputSpec, Reaction, Term, parse_output
from eomgen.model import GROUND, Contact, Cord, Damper, Spring
from eomgen.notation import t

if TYPE_CHECKING:
    from eomgen.kinematics import Reduction
    from eomgen.linear.mck import LinearModel

__all__ = ["Coefficients", "Output", "output"]


_ZERO = sp.Integer(0)


class Coefficients(Sequence[sp.Expr]):
    """An immutable vector of coefficients that stores only its nonzeros and reads as a tuple.

    An output of a 10⁵-spring network has one nonzero among tens of thousands
    of coordinates; a tuple of zeros per output would make the outputs of every
    coordinate quadratic in the size. It compares equal to the tuple of its
    entries and prints like it.

    Examples
    --------
    >>> k = sp.Symbol("k")
    >>> c = Coefficients(3, {1: k})
    >>> c, c[1], len(c), c == (0, k, 0), c.nonzero()
    ((0, k, 0), k, 3, True, {1: k})
    """

    __slots__ = ("_n", "_nz")

    def __init__(self, n: int, nonzero: Mapping[int, sp.Expr] | None = None) -> None:
        self._n = n
        self._nz: dict[int, sp.Expr] = {j: v for j, v in sorted((nonzero or {}).items()) if v != 0}

    @classmethod
    def of(cls, values: Sequence[sp.Expr]) -> Coefficients:
        """The coefficients of a sequence (a tuple, or Coefficients themselves)."""
        if isinstance(values, Coefficients):
            return values
        return cls(len(values), dict(enumerate(values)))

    def nonzero(self) -> dict[int, sp.Expr]:
        """``{index: value}`` of the nonzero coefficients, in index order (a copy)."""
        return dict(self._nz)

    def map(self, f: Callable[[sp.Expr], sp.Expr]) -> Coefficients:
        """``f`` applied to the nonzeros (``f(0)`` must be 0)."""
        return Coefficients(self._n, {j: f(v) for j, v in self._nz.items()})

    def plus(self, other: Coefficients) -> Coefficients:
        """The sum, entry by entry."""
        out = dict(self._nz)
        for j, v in other._nz.items():
            out[j] = out[j] + v if j in out else v
        return Coefficients(max(self._n, other._n), out)

    def __len__(self) -> int:
        return self._n

    @overload
    def __getitem__(self, k: int) -> sp.Expr: ...
    @overload
    def __getitem__(self, k: slice) -> tuple[sp.Expr, ...]: ...
    def __getitem__(self, k: int | slice) -> sp.Expr | tuple[sp.Expr, ...]:
        if isinstance(k, slice):
            return tuple(self)[k]
        j = k + self._n if k < 0 else k
        if not 0 <= j < self._n:
            msg = "coefficient index out of range"
            raise IndexError(msg)
        return self._nz.get(j, _ZERO)

    def __iter__(self) -> Iterator[sp.Expr]:
        nz = self._nz
        return (nz.get(j, _ZERO) for j in range(self._n))

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Coefficients):
            return self._n == other._n and self._nz == other._nz
        if isinstance(other, tuple):
            return len(other) == self._n and all(a == b for a, b in zip(self, other, strict=True))
        return NotImplemented

    def __hash__(self) -> int:
        return hash(tuple(self))

    def __repr__(self) -> str:
        return repr(tuple(self))


@dataclass(frozen=True, slots=True)
class Output:
    """A linear output; ``quantity`` is what it measures (``"length"``, ``"force"``, ...).

    The coefficients are :class:`Coefficients` (a tuple given is converted): they read
    as tuples but store their nonzeros only. ``d2`` holds the coefficients of the
    inputs' second derivatives (the acceleration of a node moved by a position
    source); empty means zero.
    """

    label: str
    cq: Coefficients
    cv: Coefficients
    ca: Coefficients
    d0: Coefficients
    d1: Coefficients
    quantity: str = ""
    d2: Coefficients | tuple[()] = ()

    def __post_init__(self) -> None:
        for name in ("cq", "cv", "ca", "d0", "d1"):
            object.__setattr__(self, name, Coefficients.of(getattr(self, name)))
        if self.d2:
            object.__setattr__(self, "d2", Coefficients.of(self.d2))

    @property
    def dd(self) -> Coefficients:
        """The coefficients of the inputs' second derivatives, zeros included."""
        return self.d2 if isinstance(self.d2, Coefficients) else Coefficients(len(self.d0))

    def __add__(self, other: Output) -> Output:
        return Output(
            f"{self.label} + {other.label}",
            self.cq.plus(other.cq),
            self.cv.plus(other.cv),
            self.ca.plus(other.ca),
            self.d0.plus(other.d0),
            self.d1.plus(other.d1),
            quantity=self.quantity if self.quantity == other.quantity else "",
            d2=self.dd.plus(other.dd),
        )

    def scaled(self, k: sp.Expr | int, label: str) -> Output:
        """Return ``k`` times this output."""

        def times(x: Coefficients) -> Coefficients:
            return x.map(lambda a: k * a)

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
        terms = [a * q[j] for j, a in self.cq.nonzero().items()]
        terms += [a * q[j].diff(t) for j, a in self.cv.nonzero().items()]
        terms += [a * q[j].diff(t, 2) for j, a in self.ca.nonzero().items()]
        terms += [a * inputs[j] for j, a in self.d0.nonzero().items()]
        terms += [a * inputs[j].diff(t) for j, a in self.d1.nonzero().items()]
        terms += [a * inputs[j].diff(t, 2) for j, a in self.dd.nonzero().items()]
        return sp.Add(*terms)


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
    rows: list[dict[int, sp.Expr]] = [{}, {}, {}]
    d: list[dict[int, sp.Expr]] = [{}, {}, {}]
    if node != GROUND:
        for j, a in red.jacobian_of(node):
            if node in red.swinging:  # a large-angle bar's point: its Jacobian at the point
                a = _at_operating_point(lin, a)
            rows[order][j] = rows[order].get(j, _ZERO) + a
        driven = red.driven_of(node)
        if driven != 0:
            expr = red.rate_subs(sp.diff(driven, t, order)) if order else driven
            for k, u in enumerate(lin.inputs):
                marks = [sp.Dummy(f"d{i}") for i in range(3)]
                e = expr.xreplace({u.diff(t, 2): marks[2]}).xreplace({u.diff(t): marks[1]})
                e = e.xreplace({u: marks[0]})
                for i in range(3):
                    d[i][k] = d[i].get(k, _ZERO) + sp.diff(e, marks[i])
    d2 = Coefficients(m, d[2])
    return Output(
        label,
        Coefficients(n, rows[0]),
        Coefficients(n, rows[1]),
        Coefficients(n, rows[2]),
        Coefficients(m, d[0]),
        Coefficients(m, d[1]),
        quantity,
        d2 if d2.nonzero() else (),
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
