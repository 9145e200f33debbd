"""The system-file schema: the registry of element kinds, and the TOML writer.

Each ``[[elements]]`` table of a system file names its ``kind``; :data:`KINDS`
maps that string to an :class:`ElementSpec`, which lists the keys the table
may hold, which are required, what each one is (a node, an expression, a
sign, a choice) and which unit *role* a parameter takes when it is written
alone as that key's expression (``m = "M"`` makes ``M`` a mass). The reader
in :mod:`eomgen.model.declare` and the writer here (:func:`write`, behind
:func:`eomgen.model.declare.dump`) both walk this table, so a kind added here
is read and written alike. The standard library reads TOML but does not write
it, hence the small TOML emitter (:func:`toml_value`, :func:`toml_line`).

Examples
--------
>>> KINDS["spring"].keys
('name', 'between', 'k', 'law', 'free_length')
>>> kind_of(Mass("m", at="x"))
'mass'
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import sympy as sp
from sympy.printing.str import StrPrinter

from eomgen.model.bodies import Bar, rolling_disk
from eomgen.model.elements import (
    DELTA,
    GROUND,
    OMEGA,
    RATE,
    Contact,
    Cord,
    Damper,
    Inertia,
    Mass,
    RotationalDamper,
    Spring,
    TorsionalSpring,
)
from eomgen.model.friction import Backlash, Friction, RotationalFriction, RotationalStop, Stop
from eomgen.model.sources import Force, Motion, Torque
from eomgen.model.system import Element, Parameter, System
from eomgen.model.transformers import Cable, Drum, Gear, Lever, Pulley
from eomgen.model.units import ROLES
from eomgen.notation import parameter

__all__ = [
    "ALIASES",
    "BARE_NUMBER",
    "COORDINATE_KEYS",
    "KINDS",
    "NAME_DEFAULT",
    "PARAMETER_KEYS",
    "POSITIVE_ROLES",
    "SYSTEM_KEYS",
    "TOP_LEVEL_KEYS",
    "ElementSpec",
    "FieldSpec",
    "expression_text",
    "kind_of",
    "lone_parameters",
    "toml_key",
    "toml_line",
    "toml_value",
    "write",
]

#: The tables a system file may have at its top level.
TOP_LEVEL_KEYS = ("system", "parameters", "coordinates", "elements")
#: The keys of the ``[system]`` table.
SYSTEM_KEYS = ("name", "source", "description", "gravity", "independent", "outputs")
#: The keys of one ``[parameters]`` entry.
PARAMETER_KEYS = ("value", "unit", "role", "description")
#: The keys of one ``[coordinates]`` entry.
COORDINATE_KEYS = ("kind", "positive", "gravity", "velocity", "description")
#: Roles whose values must be strictly positive (other values must not be negative).
POSITIVE_ROLES = frozenset(
    {
        "mass",
        "inertia",
        "stiffness",
        "rotational_stiffness",
        "damping",
        "rotational_damping",
        "length",
        "acceleration",
    }
)

#: A bare number, as a string (``"5e4"``); such a value is already in SI.
BARE_NUMBER = re.compile(r"\s*[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?\s*")
_INTEGER = re.compile(r"[+-]?\d+")

#: Marks a field whose default is the parameter named after the element.
NAME_DEFAULT = "<element name>"


@dataclass(frozen=True, slots=True)
class FieldSpec:
    """One key of an element table.

    ``what`` is ``"node"`` (a node name), ``"nodes"`` (two node names),
    ``"expr"`` (an expression or number), ``"law"`` (an expression in the
    kind's law variable), ``"sign"`` (+1 or -1), ``"choice"`` (one of
    ``choices``), ``"points"`` (a table of node names to expressions) or
    ``"flag"`` (true or false). ``roles`` are the unit roles a parameter written alone as
    this key takes, the first being the default. ``attr`` is the model
    attribute when it differs from the key. ``default`` is the model's value
    when the key is omitted (``None``: no default; the writer then always
    writes the key unless the attribute is ``None``).
    """

    key: str
    what: str
    roles: tuple[str, ...] = ()
    required: bool = False
    attr: str = ""
    default: object = None
    choices: tuple[str, ...] = ()

    @property
    def attribute(self) -> str:
        """The name of the model attribute this key fills."""
        return self.attr or self.key


@dataclass(frozen=True, slots=True)
class ElementSpec:
    """What a kind of element table holds and which model class it builds."""

    kind: str
    cls: type
    fields: tuple[FieldSpec, ...]
    law_variable: sp.Symbol | None = None
    #: A function that builds the ``cls`` element from the keys (a kind that is a
    #: special case of another: a rolling disk is a bar); written back as ``cls``'s kind.
    build: Callable[..., object] | None = None

    @property
    def make(self) -> Callable[..., object]:
        """What builds the element from the keys: ``build`` or the class."""
        return self.build or self.cls

    @property
    def keys(self) -> tuple[str, ...]:
        """Every key the table may hold (besides ``kind``)."""
        return tuple(f.key for f in self.fields)


_NAME = FieldSpec("name", "name", required=True)
_AT = FieldSpec("at", "node", required=True)
_BETWEEN = FieldSpec("between", "nodes", required=True)
_SIGN = FieldSpec("sign", "sign", default=1)
_ZERO = sp.Integer(0)
_RADIUS = ("length", "dimensionless")  # a radius, or a tooth count


def _expr(key: str, *roles: str, default: object = None) -> FieldSpec:
    return FieldSpec(key, "expr", roles, required=default is None, default=default)


def _choice(key: str, *choices: str, attr: str = "") -> FieldSpec:
    return FieldSpec(key, "choice", attr=attr, default=choices[0], choices=choices)


def _at(coefficient: str, role: str) -> tuple[FieldSpec, ...]:
    return (_NAME, _AT, _expr(coefficient, role, default=NAME_DEFAULT))


def _branch(coefficient: str, role: str, length: str = "") -> tuple[FieldSpec, ...]:
    fields: tuple[FieldSpec, ...] = (_NAME, _BETWEEN)
    fields += (_expr(coefficient, role, default=NAME_DEFAULT), FieldSpec("law", "law"))
    return fields + ((_expr("free_length", length, default=_ZERO),) if length else ())


def _one_sided(length: str) -> tuple[FieldSpec, ...]:
    return (
        *(_NAME, _BETWEEN, _expr("k", "stiffness", default=NAME_DEFAULT)),
        *(_expr("c", "damping", default=_ZERO), _expr(length, "length", default=_ZERO)),
    )


#: Element kinds by the name written in ``kind = "..."``, in documentation order.
KINDS: Mapping[str, ElementSpec] = MappingProxyType(
    {
        spec.kind: spec
        for spec in (
            ElementSpec("mass", Mass, _at("m", "mass")),
            ElementSpec("inertia", Inertia, _at("J", "inertia")),
            ElementSpec("spring", Spring, _branch("k", "stiffness", "length"), DELTA),
            ElementSpec(
                "torsional_spring",
                TorsionalSpring,
                _branch("k", "rotational_stiffness", "angle"),
                DELTA,
            ),
            ElementSpec("damper", Damper, _branch("c", "damping"), RATE),
            ElementSpec(
                "rotational_damper",
                RotationalDamper,
                _branch("c", "rotational_damping"),
                OMEGA,
            ),
            ElementSpec("cord", Cord, _one_sided("slack_length")),
            ElementSpec("contact", Contact, _one_sided("gap")),
            ElementSpec(
                "gear",
                Gear,
                (
                    *(_NAME, _BETWEEN, _expr("r_a", *_RADIUS), _expr("r_b", *_RADIUS)),
                    _choice("mesh", "external", "internal"),
                ),
            ),
            ElementSpec("drum", Drum, (_NAME, _BETWEEN, _expr("r", "length"), _SIGN)),
            ElementSpec(
                "lever",
                Lever,
                (
                    *(_NAME, _BETWEEN, _expr("l1", "length"), _expr("l2", "length")),
                    _choice("pivot", "between", "end"),
                ),
            ),
            ElementSpec(
                "pulley",
                Pulley,
                (
                    _NAME,
                    FieldSpec("center", "node", required=True),
                    FieldSpec("ends", "nodes", required=True),
                ),
            ),
            ElementSpec("cable", Cable, (_NAME, _BETWEEN, _SIGN)),
            ElementSpec("force", Force, (_NAME, _AT, _SIGN)),
            ElementSpec("torque", Torque, (_NAME, _AT, _SIGN)),
            ElementSpec(
                "motion",
                Motion,
                (
                    _NAME,
                    _AT,
                    _choice("prescribes", "position", "velocity", attr="kind"),
                ),
            ),
        )
    }
)
#: Non-smooth elements (issue 14): Coulomb friction, rigid stops, gear backlash.
_NONSMOOTH_KINDS = (
    ElementSpec(
        "friction",
        Friction,
        (
            *(_NAME, _BETWEEN, _expr("mu_k", "dimensionless")),
            FieldSpec("mu_s", "expr", ("dimensionless",)),
            FieldSpec("normal", "expr", ("force",)),
        ),
    ),
    ElementSpec(  # a brake (to the ground) or a slipping clutch (between two shafts)
        "rotational_friction",
        RotationalFriction,
        (
            _NAME,
            _BETWEEN,
            FieldSpec("mu_k", "expr", ("dimensionless",)),
            FieldSpec("mu_s", "expr", ("dimensionless",)),
            FieldSpec("normal", "expr", ("force",)),
            FieldSpec("radius", "expr", ("length",)),
            FieldSpec("torque_k", "expr", ("torque",)),
            FieldSpec("torque_s", "expr", ("torque",)),
        ),
    ),
    ElementSpec(
        "stop",
        Stop,
        (
            *(_NAME, _BETWEEN, _expr("gap", "length", default=_ZERO)),
            _expr("restitution", "dimensionless", default=_ZERO),
        ),
    ),
    ElementSpec(
        "rotational_stop",
        RotationalStop,
        (
            *(_NAME, _BETWEEN, _expr("gap", "angle", default=_ZERO)),
            _expr("restitution", "dimensionless", default=_ZERO),
        ),
    ),
    ElementSpec(
        "backlash",
        Backlash,
        (
            *(_NAME, _BETWEEN, _expr("band", "angle")),
            FieldSpec("k", "expr", ("rotational_stiffness",)),
            _expr("restitution", "dimensionless", default=_ZERO),
        ),
    ),
)
KINDS = MappingProxyType({**KINDS, **{spec.kind: spec for spec in _NONSMOOTH_KINDS}})

#: Rigid bodies (issue 14): a bar (lever, pendulum, pulley wheel, pinion) and a rolling disk.
#: ``points`` is a table of node names to positions along the bar; ``large_angle`` a flag.
_BODY_KINDS = (
    ElementSpec(
        "bar",
        Bar,
        (
            _NAME,
            FieldSpec("angle", "node", required=True),
            FieldSpec("pivot", "node", default=GROUND),
            _expr("m", "mass", default=NAME_DEFAULT),
            FieldSpec("J", "expr", ("inertia",)),
            FieldSpec("J_pivot", "expr", ("inertia",)),
            _expr("cm", "length", default=_ZERO),
            FieldSpec("points", "points", ("length",), default=()),
            _choice("axis", "horizontal", "down", "up"),
            _expr("gravity", "dimensionless", default=_ZERO),
            FieldSpec("large_angle", "flag", default=False),
        ),
    ),
    ElementSpec(
        "disk",
        Bar,
        build=rolling_disk,
        fields=(
            _NAME,
            FieldSpec("center", "node", required=True),
            FieldSpec("angle", "node", required=True),
            _expr("r", "length"),
            _expr("m", "mass", default=NAME_DEFAULT),
            FieldSpec("J", "expr", ("inertia",), required=True),
            FieldSpec("on", "node", default=GROUND),
        ),
    ),
)
KINDS = MappingProxyType({**KINDS, **{spec.kind: spec for spec in _BODY_KINDS}})

#: Other names accepted for a kind.
ALIASES: Mapping[str, str] = MappingProxyType({"rack_pinion": "drum"})

_KIND_OF_CLASS = {spec.cls: kind for kind, spec in KINDS.items() if spec.build is None}


def kind_of(element: object) -> str:
    """Return the kind name of a model element (its exact class, not a base class).

    Examples
    --------
    >>> kind_of(Torque("tau", at="theta"))
    'torque'
    """
    return _KIND_OF_CLASS[type(element)]


_TRIG = (sp.sin, sp.cos, sp.tan)


def lone_parameters(
    expr: sp.Expr, roles: tuple[str, ...], names: Mapping[str, object]
) -> list[tuple[str, tuple[str, ...]]]:
    """Return the parameters whose role ``expr`` reveals, with the roles they may take.

    A parameter that *is* the expression takes ``roles``; a parameter that is
    the whole argument of ``sin``, ``cos`` or ``tan`` is an angle. Only names
    in ``names`` count as parameters.

    Examples
    --------
    >>> k, beta = sp.symbols("k beta", positive=True)
    >>> lone_parameters(k, ("stiffness",), {"k": k})
    [('k', ('stiffness',))]
    >>> lone_parameters(-sp.sin(beta), ("dimensionless",), {"beta": beta})
    [('beta', ('angle',))]
    """
    found: list[tuple[str, tuple[str, ...]]] = []
    if isinstance(expr, sp.Symbol) and expr.name in names and roles:
        found.append((expr.name, roles))
    for sub in sp.preorder_traversal(expr):
        if isinstance(sub, _TRIG):
            arg = sub.args[0]
            if isinstance(arg, sp.Symbol) and arg.name in names:
                found.append((arg.name, ("angle",)))
    return found


class _ExpressionPrinter(StrPrinter):
    """sympy's str printer, restricted to what the safe parser reads back."""

    def _print_Exp1(self, expr: sp.Expr) -> str:
        return "exp(1)"


def expression_text(expr: sp.Expr) -> str:
    """Return ``expr`` as text that :func:`eomgen.expr.parse_expression` reads back.

    Examples
    --------
    >>> beta = sp.Symbol("beta", positive=True)
    >>> expression_text(-sp.sin(beta))
    '-sin(beta)'
    >>> expression_text(sp.E)
    'exp(1)'
    """
    return str(_ExpressionPrinter().doprint(expr))  # type: ignore[no-untyped-call]  # sympy's printers are unannotated


_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
_ESCAPES = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\t": "\\t", "\r": "\\r"}


def toml_key(key: str) -> str:
    """Return ``key`` as a TOML key (bare when it can be, else quoted).

    Examples
    --------
    >>> toml_key("r_a"), toml_key("a b")
    ('r_a', '"a b"')
    """
    return key if _BARE_KEY.fullmatch(key) else _string(key)


def _string(text: str) -> str:
    out = []
    for ch in text:
        if ch in _ESCAPES:
            out.append(_ESCAPES[ch])
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def toml_value(value: object) -> str:
    """Return ``value`` (str, int, float, bool, list or dict) as a TOML value.

    Dicts become inline tables and lists arrays.

    Examples
    --------
    >>> toml_value({"kind": "rotational", "positive": "cw"})
    '{ kind = "rotational", positive = "cw" }'
    >>> toml_value(["x1", "x2"]), toml_value(5e4), toml_value(-1)
    ('["x1", "x2"]', '50000.0', '-1')
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            msg = f"cannot write the non-finite number {value!r} to TOML"
            raise ValueError(msg)
        return repr(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        if not value:
            return "{}"
        items = ", ".join(f"{toml_key(k)} = {toml_value(v)}" for k, v in value.items())
        return "{ " + items + " }"
    msg = f"cannot write a {type(value).__name__} to TOML"
    raise TypeError(msg)


_WRAP = 80
_BREAK = re.compile(r"(?<= )(?=\S)")  # after a space that a word follows


def toml_line(key: str, value: object) -> str:
    r'''Return the line ``key = value``; a long string is folded over several lines.

    A folded string is a multi-line basic string whose lines end in a
    backslash, which TOML removes together with the line break and the
    next line's leading whitespace (every break is after a space).

    Examples
    --------
    >>> print(toml_line("description", "word " * 20))
    description = """word word word word word word word word word word word word \
    word word word word word word word word """
    >>> toml_line("name", "hoist")
    'name = "hoist"'
    '''
    head = f"{toml_key(key)} = "
    if not isinstance(value, str) or len(head) + len(value) <= _WRAP:
        return head + toml_value(value)
    pieces = _BREAK.split(_string(value)[1:-1])
    lines, line = [], head + '"""'
    for piece in pieces:
        if len(line) + len(piece) > _WRAP and line.endswith(" "):
            lines.append(line + "\\")
            line = ""
        line += piece
    return "\n".join([*lines, line + '"""'])


# -- writing a System ---------------------------------------------------------
def _expression(expr: sp.Expr) -> int | str:
    return int(expr) if isinstance(expr, sp.Integer) else expression_text(expr)


def used_roles(system: System) -> dict[str, str]:
    """Return the role each parameter takes where it is used alone (as when read).

    The first use counts: the gravity (an acceleration), a coordinate's gravity
    factor (dimensionless), an element's field (``k = "k1"``: a stiffness), a
    point's position (a length), the argument of ``sin``/``cos``/``tan`` (an angle).
    :func:`eomgen.model.roles.parameter_roles` adds the role of a declared unit.

    Examples
    --------
    >>> from eomgen.model import GROUND, Mass, Spring, System
    >>> k1 = sp.Symbol("k1", positive=True)
    >>> used_roles(System("s", (Mass("m", at="x"), Spring("k", between=("x", GROUND), k=2 * k1))))
    {'m': 'mass'}
    """
    names = {sym.name: sym for sym in _symbols(system)}
    uses: list[tuple[str, tuple[str, ...]]] = []
    if system.gravity is not None:
        uses += lone_parameters(system.gravity, ("acceleration",), names)
    for c in system.coordinates:
        uses += lone_parameters(c.gravity, ("dimensionless",), names)
    for e in system.elements:
        for field in KINDS[kind_of(e)].fields:
            value = getattr(e, field.attribute)
            if field.what == "expr" and isinstance(value, sp.Expr):
                uses += lone_parameters(value, field.roles, names)
            elif field.what == "points":
                for _, pos in value:
                    uses += lone_parameters(pos, field.roles, names)
    return {name: roles[0] for name, roles in reversed(uses)}


def _symbols(system: System) -> set[sp.Symbol]:
    found = set(system.symbols)
    if system.gravity is not None:
        found |= {x for x in system.gravity.free_symbols if isinstance(x, sp.Symbol)}
    return found


def _parameter_entry(p: Parameter, used_role: str | None) -> dict[str, object]:
    entry: dict[str, object] = {}
    if p.value is not None:
        given = p.given.strip()
        if not given:
            entry["value"] = f"{p.value!r} {p.unit}" if p.unit else p.value
        elif _INTEGER.fullmatch(given):
            entry["value"] = int(given)
        else:
            entry["value"] = float(given) if BARE_NUMBER.fullmatch(given) else given
    elif p.unit and (used_role is None or ROLES[used_role] != p.unit):
        entry["unit"] = p.unit
    implied = ROLES[used_role] if used_role else None  # the unit its use implies
    known = p.unit or (implied and p.value is not None)  # "" with a value: a pure number
    if p.unit != implied and known:  # say the role the unit belongs to
        role = next((r for r, u in ROLES.items() if u == p.unit and r != "any"), None)
        if role is not None:
            entry["role"] = role
    if p.description:
        entry["description"] = p.description
    return entry


def _element_entry(e: Element) -> dict[str, object]:
    spec = KINDS[kind_of(e)]
    entry: dict[str, object] = {"kind": spec.kind}
    for field in spec.fields:
        value = getattr(e, field.attribute)
        if field.default is NAME_DEFAULT:  # omitted unless a law replaces it
            omit = value == parameter(e.name) and getattr(e, "law", None) is None
        else:
            omit = value == field.default
        if value is None or omit:
            continue
        if field.what in ("expr", "law"):
            entry[field.key] = _expression(value)
        elif field.what == "nodes":
            entry[field.key] = list(value)
        elif field.what == "points":
            entry[field.key] = {n: _expression(v) for n, v in value}
        elif field.what == "flag":
            entry[field.key] = bool(value)
        else:
            entry[field.key] = value if isinstance(value, int) else str(value)
    return entry


def write(system: System) -> str:
    """Return ``system`` as system-file text (see :func:`eomgen.model.declare.dump`).

    Examples
    --------
    >>> from eomgen.model import GROUND, Mass, Spring
    >>> s = System("s", (Mass("m", at="x"), Spring("k", between=("x", GROUND))))
    >>> write(s).splitlines()[-1]
    'between = ["x", "ground"]'
    """
    head: dict[str, object] = {"name": system.name}
    head |= {k: getattr(system, k) for k in ("source", "description") if getattr(system, k)}
    if system.gravity is not None:
        head["gravity"] = _expression(system.gravity)
    head |= {k: list(getattr(system, k)) for k in ("independent", "outputs") if getattr(system, k)}
    lines = ["[system]", *(toml_line(k, v) for k, v in head.items())]

    declared = {p.name: p for p in system.parameters}
    for name in sorted(s.name for s in _symbols(system)):
        declared.setdefault(name, Parameter(name))
    roles = used_roles(system)
    if declared:
        lines += ["", "[parameters]"]
        for name, p in declared.items():
            lines.append(f"{toml_key(name)} = {toml_value(_parameter_entry(p, roles.get(name)))}")

    lines += ["", "[coordinates]"]
    for c in system.coordinates:
        entry: dict[str, object] = {"kind": c.kind.value}
        for key in COORDINATE_KEYS[1:]:
            value = getattr(c, key)
            if key == "gravity" and value != 0:
                entry[key] = _expression(value)
            elif key != "gravity" and value:
                entry[key] = value
        lines.append(f"{toml_key(c.name)} = {toml_value(entry)}")
    for e in system.elements:
        lines += ["", "[[elements]]"]
        lines += [toml_line(k, v) for k, v in _element_entry(e).items()]
    return "\n".join(lines) + "\n"
