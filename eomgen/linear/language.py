r"""The output language: what ``"x2 - x1"``, ``"velocity(x)"`` or ``"force(k)"`` means.

An output spec names a sum of terms with numeric factors:

========================== =====================================================
``x``                      the coordinate ``x`` (a length or an angle)
``omega``                  a declared velocity name: the velocity of its coordinate
``position(x)``            the same as ``x``
``velocity(x)``            :math:`\dot x`
``acceleration(x)``        :math:`\ddot x`
``force(k)``               the force (torque) in a spring, damper, cord or contact:
                           its tension, for a contact its compression
``engaged(cord)``          1 while a cord or contact is engaged, else 0 (simulation)
``reaction()``             the force the elements tied to the ground exert on it
``x2 - x1``, ``2 * x``     sums and differences of these, with numeric factors
========================== =====================================================

:func:`parse_output` reads a spec for a system, checks every name against it and
returns an :class:`OutputSpec`: the terms with their factors, a label and the
quantity measured. It is the one parser of the language; the linear outputs
(:func:`eomgen.linear.output`) and the simulation (:func:`eomgen.simulate`) each give
the terms their meaning. The text is parsed with :mod:`ast` under a whitelist, never
evaluated; anything else is a one-line :class:`~eomgen.errors.ModelError`.

Examples
--------
>>> import eomgen as eg
>>> s2 = eg.System("two", (eg.Mass("m1", at="x1"), eg.Mass("m2", at="x2"),
...     eg.Spring("k", between=("x1", "x2")), eg.Spring("k0", between=("x1", eg.GROUND))))
>>> spec = parse_output(s2, "x2 - x1")
>>> spec.terms, spec.label, spec.quantity
(((1, Motion(node='x2', order=0)), (-1, Motion(node='x1', order=0))), 'x2 - x1', 'length')
>>> parse_output(s2, "force(k)").label
'force in k'
"""

from __future__ import annotations

import ast
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import NoReturn, cast

import sympy as sp

from eomgen.errors import ModelError
from eomgen.model import GROUND, Contact, Cord, System

__all__ = [
    "ElementForce",
    "Engaged",
    "Motion",
    "OutputSpec",
    "Reaction",
    "Term",
    "parse_output",
]

_MOTIONS = ("position", "velocity", "acceleration")
_QUANTITIES = {
    "translational": ("length", "velocity", "acceleration", "force"),
    "rotational": ("angle", "angular_velocity", "angular_acceleration", "torque"),
}
_EXAMPLES = "x, omega, velocity(x), acceleration(x), x2 - x1, force(k), engaged(cord), reaction()"
_MAX_LENGTH = 200


@dataclass(frozen=True, slots=True)
class Motion:
    """The position (``order`` 0), velocity (1) or acceleration (2) of coordinate ``node``."""

    node: str
    order: int


@dataclass(frozen=True, slots=True)
class ElementForce:
    """The force (torque) in a spring, damper, cord or contact: tension; a contact's compression."""

    element: str


@dataclass(frozen=True, slots=True)
class Engaged:
    """1 while the cord or contact ``element`` is engaged, else 0 (a simulation's switch)."""

    element: str


@dataclass(frozen=True, slots=True)
class Reaction:
    """The force (torque) the elements tied to the ground exert on it."""


Term = Motion | ElementForce | Engaged | Reaction


@dataclass(frozen=True, slots=True)
class OutputSpec:
    """A parsed output: ``sum(factor * term)``, with the label and quantity it is shown with.

    ``text`` is the spec as written (stripped); ``label`` names it in words for a single
    term (``"velocity of x"``, ``"force in k"``) and is the normalized text otherwise;
    ``quantity`` is a key of :data:`eomgen.model.units.ROLES` (or ``"angular_acceleration"``),
    ``""`` when the terms measure different things.
    """

    text: str
    terms: tuple[tuple[sp.Rational, Term], ...]
    label: str
    quantity: str


def parse_output(system: System, spec: str) -> OutputSpec:
    """Parse the output ``spec`` for ``system``: the one reader of the output language.

    Parameters
    ----------
    system : System
        The system whose coordinates, velocity names and elements the spec names.
    spec : str
        ``"x"``, ``"omega"``, ``"velocity(x)"``, ``"acceleration(x)"``, ``"x2 - x1"``,
        ``"force(k1)"``, ``"engaged(cord)"``, ``"reaction()"``, or a sum or difference of
        these with numeric factors (``"2 * x"``, ``"-0.5 * force(k)"``).

    Returns
    -------
    OutputSpec

    Raises
    ------
    ModelError
        For an unknown coordinate or element, an element of the wrong kind, or anything
        outside the language; the message quotes the spec.

    Examples
    --------
    >>> import eomgen as eg
    >>> s1 = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> parse_output(s1, "-0.5 * velocity(x)").terms
    ((-1/2, Motion(node='x', order=1)),)
    >>> parse_output(s1, "force(m)")
    Traceback (most recent call last):
      ...
    eomgen.errors.ModelError: output 'force(m)': 'm' is not a spring, damper, cord or contact (those of 's': k)
    """
    if not isinstance(spec, str) or len(spec) > _MAX_LENGTH:
        msg = f"output {spec!r}: expected a short string such as 'x' or 'force(k1)'"
        raise ModelError(msg)
    text = spec.strip()
    try:
        tree = ast.parse(text, mode="eval").body
    except SyntaxError:
        msg = f"output {spec!r}: not understood (examples: {_EXAMPLES})"
        raise ModelError(msg) from None
    reader = _Reader(system, spec)
    terms = tuple(reader.walk(tree, sp.Integer(1)))
    quantities = {reader.quantity(term) for _, term in terms}
    quantity = quantities.pop() if len(quantities) == 1 else ""
    single = isinstance(tree, ast.Name | ast.Call)
    label = reader.label(terms[0][1], tree) if single else ast.unparse(tree)
    return OutputSpec(text, terms, label, quantity)


class _Reader:
    """Walks a spec's syntax tree, checking each name against the system."""

    def __init__(self, system: System, spec: str) -> None:
        self.system, self.spec = system, spec
        self.velocities = system.velocity_names

    def refuse(self, problem: str) -> NoReturn:
        msg = f"output {self.spec!r}: {problem}"
        raise ModelError(msg)

    def walk(self, node: ast.AST, factor: sp.Rational) -> list[tuple[sp.Rational, Term]]:
        match node:
            case ast.BinOp(left=left, op=ast.Add() | ast.Sub() as op, right=right):
                sign = -1 if isinstance(op, ast.Sub) else 1
                return [*self.walk(left, factor), *self.walk(right, sign * factor)]
            case ast.BinOp(left=number, op=ast.Mult(), right=right) if _number(number) is not None:
                return self.walk(right, factor * cast(sp.Rational, _number(number)))
            case ast.UnaryOp(op=ast.USub(), operand=operand):
                return self.walk(operand, -factor)
        return [(factor, self.term(node))]

    def term(self, node: ast.AST) -> Term:
        system = self.system
        match node:
            case ast.Name(id=name) if system.has_node(name):
                return Motion(name, 0)
            case ast.Name(id=name) if name in self.velocities:
                return Motion(self.velocities[name], 1)
            case ast.Name(id=name):
                names = ", ".join(system.node_names)
                vel = f"; velocity names: {', '.join(self.velocities)}" if self.velocities else ""
                self.refuse(
                    f"'{name}' is not a coordinate or a velocity name (coordinates: {names}{vel})"
                )
            case ast.Call(func=ast.Name(id=fn), args=[ast.Name(id=arg)], keywords=[]) if (
                fn in _MOTIONS
            ):
                if not system.has_node(arg):
                    names = ", ".join(system.node_names)
                    self.refuse(f"'{arg}' is not a coordinate (coordinates: {names})")
                return Motion(arg, _MOTIONS.index(fn))
            case ast.Call(func=ast.Name(id="force"), args=[ast.Name(id=arg)], keywords=[]):
                if arg not in (branches := [b.name for b in system.branches]):
                    known = f" (those of '{system.name}': {', '.join(branches) or 'none'})"
                    self.refuse(f"'{arg}' is not a spring, damper, cord or contact{known}")
                return ElementForce(arg)
            case ast.Call(func=ast.Name(id="engaged"), args=[ast.Name(id=arg)], keywords=[]):
                if arg not in (sided := [b.name for b in system.of_type(Cord, Contact)]):
                    known = f" (those of '{system.name}': {', '.join(sided) or 'none'})"
                    self.refuse(f"'{arg}' is not a cord or contact{known}")
                return Engaged(arg)
            case ast.Call(func=ast.Name(id="reaction"), args=[], keywords=[]):
                if not any(GROUND in b.between for b in system.branches):
                    self.refuse("no spring or damper is attached to the ground")
                return Reaction()
        return self.refuse(f"not understood (examples: {_EXAMPLES})")

    def quantity(self, term: Term) -> str:
        match term:
            case Motion(node=node, order=order):
                return _QUANTITIES[self.system.coordinate(node).kind.value][order]
            case ElementForce(element=name):
                return _QUANTITIES[self.system.element(name).domain.value][3]  # type: ignore[union-attr]
            case Reaction():
                domains = {b.domain.value for b in self.system.branches if GROUND in b.between}
                return _QUANTITIES[domains.pop()][3] if len(domains) == 1 else "force"
        return ""  # engaged(): a pure number

    def label(self, term: Term, node: ast.AST) -> str:
        match term, node:
            case Motion(node=name, order=order), ast.Call():
                return f"{_MOTIONS[order]} of {name}"
            case ElementForce(element=name), _:
                b = self.system.element(name)
                if isinstance(b, Contact):
                    return f"compression force in {name}"
                return f"{'torque' if b.domain.value == 'rotational' else 'force'} in {name}"  # type: ignore[union-attr]
            case Reaction(), _:
                return f"{self.quantity(term)} on the ground"
        return ast.unparse(node)


def _number(node: ast.AST) -> sp.Rational | None:
    """The exact value of a numeric factor (``2``, ``0.5``, ``-3``) as written; ``None`` if not one."""
    sign = 1
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        sign, node = -1, node.operand
    if not isinstance(node, ast.Constant) or type(node.value) not in (int, float):
        return None  # bool, complex, str: not a factor
    value = cast(int | float, node.value)
    if not math.isfinite(value):
        return None
    exact = Fraction(repr(value))  # the decimal as written: 0.1 is 1/10
    return sign * sp.Rational(exact.numerator, exact.denominator)
