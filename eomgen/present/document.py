r"""Turn engine objects into rendering-neutral :class:`~eomgen.present.blocks.Document`\ s.

:func:`document` is a :func:`functools.singledispatch` function with one
implementation per engine type (System, Derivation, EOM here; LinearModel,
StateSpace and TransferFunction in :mod:`eomgen.present.forms`; the report types
in :mod:`eomgen.present.report` and :mod:`eomgen.present.summary`). It only reads the objects' fields and calls
their public properties; it computes no physics.

Examples
--------
>>> import eomgen as eg
>>> s = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
>>> doc = document(eg.derive(s, method=eg.newton))
>>> doc.title
'sdof'
"""

from __future__ import annotations

import dataclasses
import functools
import re
from collections.abc import Iterable, Mapping, Sequence

import sympy as sp
from sympy.core.function import AppliedUndef

from eomgen.derivation import EOM, Derivation, Step
from eomgen.derivation import Force as FBDForce
from eomgen.model import GROUND, System
from eomgen.model.units import from_si, role_of
from eomgen.notation import Partial, TimeDerivative, coordinate, input_function, t
from eomgen.present.blocks import (
    Block,
    Document,
    Equations,
    Heading,
    Items,
    Line,
    Number,
    Paragraph,
    Row,
    Table,
    Text,
    Unit,
    line,
    ordered_terms,
    prose,
)

__all__ = [
    "by_motion",
    "coordinate_order",
    "derivation_names",
    "document",
    "equation_rows",
    "listed",
    "method_title",
    "names_in",
    "step_blocks",
    "system_names",
]

_METHOD_TITLES = {
    "Newton": "Newton's second law (free-body diagrams)",
    "Lagrange": "Lagrange's equations",
}


@functools.singledispatch
def document(obj: object, *, units: str = "SI") -> Document:
    """Return the rendering-neutral document of ``obj``.

    Parameters
    ----------
    obj : System, Derivation, EOM, LinearModel, StateSpace, TransferFunction, ...
        What to present.
    units : {"SI", "US"}
        How parameter values are shown.

    Returns
    -------
    Document

    Examples
    --------
    >>> document(3)
    Traceback (most recent call last):
      ...
    TypeError: eomgen cannot present an object of type int
    """
    msg = f"eomgen cannot present an object of type {type(obj).__name__}"
    raise TypeError(msg)


@document.register
def _(doc: Document, *, units: str = "SI") -> Document:
    return doc


# -- names ---------------------------------------------------------------------
def names_in(exprs: Iterable[sp.Basic]) -> dict[str, sp.Basic]:
    """Return the symbols and functions of time in ``exprs``, keyed by name.

    Examples
    --------
    >>> sorted(names_in([sp.Symbol("k") * sp.Function("x")(t)]))
    ['k', 'x']
    """
    out: dict[str, sp.Basic] = {}
    for e in exprs:
        if not isinstance(e, sp.Basic):
            continue
        for a in e.atoms(sp.Symbol, AppliedUndef):
            if isinstance(a, sp.Symbol) and a != t:
                out.setdefault(a.name, a)
            elif isinstance(a, AppliedUndef) and a.args == (t,):
                out.setdefault(type(a).__name__, a)
    return out


def system_names(system: System) -> dict[str, sp.Basic]:
    """Return the names a system's prose may use: coordinates, inputs, parameters.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> sorted(system_names(s))
    ['k', 'm', 'x']
    """
    out: dict[str, sp.Basic] = {x.name: x for x in system.symbols}
    for p in system.parameters:
        out.setdefault(p.name, p.symbol)
    for c in system.coordinates:
        out[c.name] = coordinate(c.name)
        if c.velocity:
            out[c.velocity] = coordinate(c.velocity)
    for e in system.sources:
        out[e.name] = input_function(e.name)
    return out


# -- System --------------------------------------------------------------------
def _value_cells(p: object, units: str) -> tuple[Line, Line]:
    given = _given(p.given) if p.given else line("—")  # type: ignore[attr-defined]
    if p.value is None:  # type: ignore[attr-defined]
        return given, line("—")
    value, unit, role = p.value, p.unit, role_of(p.unit)  # type: ignore[attr-defined]
    if role is not None:  # in SI too: a stiffness kept in kg/s^2 is shown in N/m
        value, unit = from_si(value, role, units)
    return given, (Number(value), Text(" "), Unit(unit)) if unit else (Number(value),)


def _element_line(e: object, names: Mapping[str, sp.Basic]) -> Line:
    from eomgen.model.schema import kind_of  # the kind names of system files

    try:
        kind = kind_of(e).replace("_", " ")
    except KeyError:
        kind = type(e).__name__
    name = e.name  # type: ignore[attr-defined]
    parts: list[object] = [kind[:1].upper() + kind[1:] + " ", names.get(name, name)]
    details: list[list[object]] = []
    for f in dataclasses.fields(e):  # type: ignore[arg-type]
        v = getattr(e, f.name)
        if (
            f.name == "name"
            or v is None
            or (f.default is not dataclasses.MISSING and v == f.default)
        ):
            continue
        if f.name in ("at", "center"):
            details.append([f"{'at' if f.name == 'at' else 'centre'} ", _node(v)])
        elif f.name in ("angle", "pivot"):  # a rigid bar's nodes
            details.append([f"{f.name} ", _node(v)])
        elif f.name == "points":  # a rigid bar's points: node at position s
            for node, pos in v:
                details.append(["point ", _node(node), " at ", sp.Eq(sp.Symbol("s"), pos)])
        elif f.name in ("between", "ends"):
            details.append([f"{f.name} ", _node(v[0]), " and ", _node(v[1])])
        elif isinstance(v, sp.Expr):
            if isinstance(v, sp.Symbol) and v.name == name:
                continue  # the parameter named after the element
            details.append([sp.Eq(sp.Symbol(f.name), v, evaluate=False)])
        else:
            details.append([f"{f.name} {getattr(v, 'value', v)}"])
    for i, d in enumerate(details):
        parts.append(" " if i == 0 else ", ")
        parts.extend(d)
    return line(*parts)  # type: ignore[arg-type]


_GIVEN = re.compile(
    r"\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*([A-Za-z][A-Za-z0-9*/^() ]*)?\s*"
)


def _given(text: str) -> Line:
    """The value as the user wrote it; ``"400 mm"`` becomes a number and a unit."""
    m = _GIVEN.fullmatch(text)
    if m is None:
        return line(text)
    number, unit = m.groups()
    return (Text(number), Text(" "), Unit(unit.strip())) if unit else (Text(number),)


def _node(name: str) -> str | sp.Basic:
    return "ground" if name == GROUND else coordinate(name)


@document.register
def _(system: System, *, units: str = "SI") -> Document:
    blocks: list[Block] = [Heading(1, line("The system"))]
    for para in (system.description or "").split("\n\n"):
        if para.strip():
            blocks.append(Paragraph(line(" ".join(para.split()))))
    names = system_names(system)
    declared = {p.name for p in system.parameters}
    rows = []
    for p in system.parameters:
        given, si = _value_cells(p, units)
        rows.append((line(names.get(p.name, p.symbol)), line(p.description), given, si))
    for x in sorted(system.symbols - {names[n] for n in declared if n in names}, key=str):
        rows.append((line(x), line(""), line("—"), line("—")))
    if rows:
        blocks.append(Heading(2, line("Parameters")))
        blocks.append(
            Table(("Symbol", "Description", "Given", f"{units} value"), tuple(rows), wrap=(1,))
        )
    g = system.gravity if system.gravity is not None else sp.Symbol("g", positive=True)
    crow = []
    for c in system.coordinates:
        grav = line(c.gravity * g) if c.gravity != 0 else line("0")
        crow.append(
            (
                line(coordinate(c.name)),
                line(c.kind.value),
                prose(c.positive or "—", names),
                grav,
                line(c.description),
            )
        )
    blocks.append(Heading(2, line("Coordinates")))
    blocks.append(
        Table(
            ("Coordinate", "Kind", "Positive direction", "Gravity", "Description"),
            tuple(crow),
            wrap=(2, 4),
        )
    )
    blocks.append(Heading(2, line("Elements")))
    blocks.append(Items(tuple(_element_line(e, names) for e in system.elements)))
    ins = [input_function(e.name) for e in system.sources]
    outs = system.outputs
    if ins or outs:
        parts: list[object] = []
        if ins:
            parts += ["Inputs: ", *listed(ins), ". "]
        if outs:
            parts += ["Outputs: ", *listed([names.get(o, o) for o in outs]), "."]
        blocks.append(Paragraph(line(*parts)))  # type: ignore[arg-type]
    sub = (
        f"Problem {system.source}"
        if system.source and system.source[0].isdigit()
        else system.source
    )
    return Document(system.name, tuple(blocks), sub)


def listed(items: Iterable[object]) -> list[object]:
    """Return ``items`` with ``", "`` between them, for :func:`~eomgen.present.blocks.line`.

    Examples
    --------
    >>> listed(["a", "b"])
    ['a', ', ', 'b']
    """
    out: list[object] = []
    for i, x in enumerate(items):
        if i:
            out.append(", ")
        out.append(x)
    return out


# -- Derivation ----------------------------------------------------------------
def _ordered(lhs: sp.Basic) -> sp.Basic | tuple[sp.Basic, ...]:
    """Order Lagrange's equation as d/dt(dT/dq') - dT/dq + dV/dq + dD/dq'."""
    if not isinstance(lhs, sp.Add) or not lhs.has(TimeDerivative, Partial):
        return lhs
    rank = {"T": 1, "V": 2, "D": 3}

    def key(term: sp.Basic) -> int:
        if term.has(TimeDerivative):
            return 0
        for p in term.atoms(Partial):
            return rank.get(str(p.args[0]), 4)
        return 5

    return tuple(sorted(lhs.args, key=key))


_RANK: list[object] = [None, {}]  # the last coordinates' ranks: one list, many equations


def _rank(coordinates: Sequence[str]) -> dict[str, int]:
    """The position of each coordinate, built once for the list every equation shares
    (building it per equation would cost N per equation, N^2 in all)."""
    if _RANK[0] is not coordinates:
        _RANK[:] = [coordinates, {name: i for i, name in enumerate(coordinates)}]
    return _RANK[1]  # type: ignore[return-value]


def by_motion(side: sp.Basic, coordinates: Sequence[str]) -> sp.Basic | tuple[sp.Basic, ...]:
    r"""Order a sum as a student writes an EOM: :math:`\ddot q` terms, then :math:`\dot q`, then q.

    Within one derivative order the terms follow ``coordinates``; terms
    without a coordinate come last, in sympy's order.

    Examples
    --------
    >>> x1, x2 = sp.Function("x1")(t), sp.Function("x2")(t)
    >>> k, m = sp.symbols("k m")
    >>> by_motion(k * x2 - k * x1 + m * x1.diff(t, 2), ["x1", "x2"])
    (m*Derivative(x1(t), (t, 2)), -k*x1(t), k*x2(t))
    """
    if not isinstance(side, sp.Add) or not coordinates:
        return side
    rank = _rank(coordinates)

    def key(term: sp.Basic) -> tuple[int, int, int]:
        best: tuple[int, int, int] = (1, 0, 0)
        for f in term.atoms(AppliedUndef):
            name = type(f).__name__
            if name in rank and f.args == (t,):
                order = max(
                    (d.derivative_count for d in term.atoms(sp.Derivative) if d.expr == f),
                    default=0,
                )
                best = min(best, (0, -order, rank[name]))
        return best

    return tuple(sorted(ordered_terms(side), key=key))


def _plain(expr: sp.Basic) -> bool:
    """A polynomial in parameters only (no coordinate, derivative or special form)."""
    return (
        isinstance(expr, sp.Expr)
        and not expr.atoms(sp.Function, sp.Derivative, AppliedUndef)
        and all(isinstance(a, sp.Symbol | sp.Number) for a in expr.atoms())
        and expr.is_polynomial()
    )


#: Denominators longer than this (operations) are not factored for display.
_TIDY_OPS = 60


def tidy(expr: sp.Basic) -> sp.Basic:
    r"""The same value written shorter for display: denominators and coefficients factored.

    A displayed step keeps what the engine computed; only how it is written
    changes (``r_1^2 + 2 r_1 r_2 + r_2^2`` becomes :math:`(r_1 + r_2)^2`), and only
    where that is shorter.

    Examples
    --------
    >>> r, r1, r2, R, tau = sp.symbols("r r1 r2 R tau")
    >>> tidy(R * tau / (r * r1 / 2 + r * r2 / 2))
    2*R*tau/(r*(r1 + r2))
    >>> tidy(2 * r1 / (r1**2 + 2 * r1 * r2 + r2**2))
    2*r1/(r1 + r2)**2
    """
    if isinstance(expr, sp.Add):
        return _rebuilt(expr, sp.Add)
    if isinstance(expr, sp.Pow) and not expr.exp.is_negative:
        base = tidy(expr.base)
        return expr if base is expr.base else sp.Pow(base, expr.exp)
    if not isinstance(expr, sp.Mul):
        return expr
    if _no_denominator(expr):  # what sympy.fraction would find, without building num and den
        return _rebuilt(expr, sp.Mul)
    num, den = sp.fraction(expr)
    if den == 1:
        return _rebuilt(expr, sp.Mul)
    if not _plain(den) or sp.count_ops(den) > _TIDY_OPS:
        return expr  # a long polynomial is left as it is (factoring it costs, rarely helps)
    if _plain(num) and sp.count_ops(num) <= _TIDY_OPS:
        num_f = sp.factor(num)
    else:
        num_f = _rebuilt(num, sp.Mul) if isinstance(num, sp.Mul) else tidy(num)
        if num_f is num and den.is_Number:
            return expr  # nothing to factor: c*x'^2/2 stays (a shortcut, the same result)
    den_f = sp.factor(den)
    out = num_f / den_f
    return out if sp.count_ops(out) < sp.count_ops(expr) else expr


def _no_denominator(expr: sp.Mul) -> bool:
    """No factor that :func:`sympy.fraction` puts in the denominator (the check is safe:
    an exponent of unknown sign counts as a denominator here)."""
    for a in expr.args:
        if a.is_commutative and (a.is_Pow or isinstance(a, sp.exp)):
            if not a.as_base_exp()[1].is_positive:
                return False
        elif a.is_Rational and not a.is_Integer:
            return False
    return True


def _rebuilt(expr: sp.Basic, op: type[sp.Add] | type[sp.Mul]) -> sp.Basic:
    """``op`` of the tidied arguments; ``expr`` itself when none changed (no re-sorting)."""
    args = [tidy(a) for a in expr.args]
    if all(new is old for new, old in zip(args, expr.args, strict=True)):
        return expr
    return op(*args)


def equation_rows(eqs: Iterable[sp.Eq], coordinates: Sequence[str] = ()) -> tuple[Row, ...]:
    """Return rows for ``eqs``; a repeated left side becomes a chain ``= ...``.

    Sums are ordered by :func:`by_motion` (Lagrange's equation as
    d/dt(dT/dq') - dT/dq + dV/dq + dD/dq').

    Examples
    --------
    >>> T, a, b = sp.symbols("T a b")
    >>> [r.lhs for r in equation_rows([sp.Eq(T, a), sp.Eq(T, b), sp.Eq(T, b)])]
    [T, None]
    """
    rows: list[Row] = []
    prev: sp.Eq | None = None
    for e in eqs:
        e = sp.Eq(tidy(e.lhs), tidy(e.rhs), evaluate=False)
        rhs = by_motion(e.rhs, coordinates)
        if prev is not None and e.lhs == prev.lhs:
            if e.rhs != prev.rhs:
                rows.append(Row(None, rhs))
        else:
            lhs = _ordered(e.lhs)
            rows.append(Row(by_motion(lhs, coordinates) if lhs is e.lhs else lhs, rhs))
        prev = e
    return tuple(rows)


def _force_line(f: FBDForce, names: Mapping[str, sp.Basic]) -> Line:
    return (*prose(f.label, names), Text(": "), *line(f.value))


def step_blocks(
    step: Step, names: Mapping[str, sp.Basic], coordinates: Sequence[str] = ()
) -> list[Block]:
    """Return the blocks of one derivation step (its title is a level-2 heading).

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> d = eg.derive(s, method=eg.newton)
    >>> [type(b).__name__ for b in step_blocks(d.steps[-2], derivation_names(d))]
    ['Heading', 'Paragraph', 'Items', 'Equations']
    """
    blocks: list[Block] = [Heading(2, prose(step.title, names), fold=True)]
    if step.text:
        blocks.append(Paragraph(prose(step.text, names)))
    if step.forces:
        blocks.append(Items(tuple(_force_line(f, names) for f in step.forces)))
    if step.equations:
        blocks.append(Equations(equation_rows(step.equations, coordinates)))
    return blocks


def derivation_names(d: Derivation) -> dict[str, sp.Basic]:
    """Return every name a derivation's prose may use (its symbols and the system's).

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> sorted(derivation_names(eg.derive(s)))
    ['D', 'Q_x', 'T', 'V', 'k', 'm', 'x']
    """
    exprs: list[sp.Basic] = []
    for st in d.steps:
        exprs += [x for e in st.equations for x in (e.lhs, e.rhs)]
        exprs += [f.value for f in st.forces]
    names = names_in(exprs)
    red = d.eom.reduction
    if red is not None:
        names.update(system_names(red.system))
    return names


def coordinate_order(d: Derivation) -> tuple[str, ...]:
    """Return every coordinate name of a derivation, generalized ones first.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> coordinate_order(eg.derive(s))
    ('x',)
    """
    red = d.eom.reduction
    nodes = red.system.node_names if red is not None else ()
    named = set(d.eom.names)
    return tuple(d.eom.names) + tuple(n for n in nodes if n not in named)


def method_title(d: Derivation) -> str:
    """Return the section title of a derivation.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> method_title(eg.derive(s))
    "Lagrange's equations"
    """
    return _METHOD_TITLES.get(d.method, f"{d.method} derivation")


@document.register
def _(d: Derivation, *, units: str = "SI") -> Document:
    names = derivation_names(d)
    blocks: list[Block] = [Heading(1, line(f"Derivation by {method_title(d)}"))]
    order = coordinate_order(d)
    for st in d.steps:
        blocks += step_blocks(st, names, order)
    return Document(d.system_name, tuple(blocks))


@document.register
def _(eom: EOM, *, units: str = "SI") -> Document:
    rows = tuple(
        Row(by_motion(tidy(e.lhs), eom.names), by_motion(tidy(e.rhs), eom.names))
        for e in eom.equations
    )
    return Document(eom.system_name, (Equations(rows),))
