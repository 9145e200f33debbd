"""Read and write system files: TOML text <-> :class:`~eomgen.model.system.System`.

A system file has a ``[system]`` table (name, source, description, gravity,
independent coordinates, outputs), ``[parameters]`` (values with units,
descriptions), ``[coordinates]`` (kind, positive direction, gravity component)
and an array of ``[[elements]]`` tables whose ``kind`` is one of
:data:`eomgen.model.schema.KINDS`. ``docs/system-files.md`` documents the
format with an example of every kind.

Expressions are read by the whitelist parser :func:`eomgen.expr.parse_expression`,
never by ``eval`` or sympy's string parsers, and every name in them must be
declared in ``[parameters]``. Parameters stay *symbols* in the System; their
values, converted to SI by :func:`eomgen.model.units.to_si`, are kept in
``System.parameters`` for the numeric layer. A parameter's unit role comes from
where it is used alone (``m = "M"`` makes ``M`` a mass), else from its ``role``
key; otherwise any unit is accepted and converted to SI base units.

Every problem raises :class:`~eomgen.errors.DeclarationError` with a one-line
message that starts with the file's path and names the element (``elements[i]``
when it has no name), the parameter or the coordinate at fault.

Examples
--------
>>> car = loads('''
... [system]
... name = "Quarter car"
... [parameters]
... m = { value = "500 kg" }
... k = "5e4 N/m"
... [[elements]]
... kind = "mass"
... name = "m"
... at = "z"
... [[elements]]
... kind = "spring"
... name = "k"
... between = ["z", "ground"]
... ''')
>>> car.parameter("m").value, car.parameter("k").unit
(500.0, 'N/m')
"""

from __future__ import annotations

import keyword
import os
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, NoReturn

import sympy as sp

from eomgen.errors import DeclarationError, ExpressionError, ModelError, UnitError
from eomgen.expr import FUNCTIONS, parse_expression
from eomgen.model.elements import DELTA, GROUND, OMEGA, RATE
from eomgen.model.ranges import expression_problem, value_problem
from eomgen.model.schema import (
    ALIASES,
    BARE_NUMBER,
    COORDINATE_KEYS,
    KINDS,
    NAME_DEFAULT,
    PARAMETER_KEYS,
    SYSTEM_KEYS,
    TOP_LEVEL_KEYS,
    FieldSpec,
    lone_parameters,
    write,
)
from eomgen.model.sources import Force, Motion
from eomgen.model.system import Coordinate, Parameter, System
from eomgen.model.textfile import read_text
from eomgen.model.units import ROLES, SIValue, to_si
from eomgen.notation import parameter

__all__ = ["dump", "load", "loads"]

# Names a parameter may not take: time, the Laplace variable, pi, the ground,
# the variables of element laws and the parser's functions.
_RESERVED = frozenset({"t", "s", "pi", GROUND, DELTA.name, RATE.name, OMEGA.name})
_RESERVED |= frozenset(FUNCTIONS)
_NO_LAW: Mapping[str, sp.Symbol] = MappingProxyType({})
_HAS_NUMBER = re.compile(r"\s*[+-]?\s*\.?\d")
_NOT_FINITE = re.compile(r"\s*[+-]?\s*(nan|inf|infinity)\b", re.IGNORECASE)
_TYPES = {str: "a string", int: "an integer", float: "a float", bool: "a boolean"}
_TYPES |= {list: "an array", dict: "a table"}


def _shorten(text: str) -> str:
    text = " ".join(text.split())
    return text if len(text) <= 60 else text[:57] + "..."


def _show(value: object) -> str:
    kind = _TYPES.get(type(value), "a date/time")
    text = " ".join(repr(value).split())
    return f"{kind} {text if len(text) <= 60 else text[:57] + '...'}"


def _noun(role: str) -> str:
    return "a " + role.replace("_", " ")


@dataclass(slots=True)
class _Declared:
    """A ``[parameters]`` entry as written, before its role is known."""

    value: object
    unit: str | None
    role: str | None
    description: str


class _Reader:
    """Turn the data of one parsed file into a System; every error cites the file."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.declared: dict[str, _Declared] = {}
        self.symbols: dict[str, sp.Symbol] = {}
        # parameter -> [(roles its uses allow, where it is used alone)]
        self.uses: dict[str, list[tuple[tuple[str, ...], str]]] = {}
        # (value, law variables, roles) -> (expression, lone parameters), for repeats
        self.parsed: dict[
            tuple[object, ...], tuple[sp.Expr, list[tuple[str, tuple[str, ...]]]]
        ] = {}

    # -- errors and plain values ---------------------------------------------
    def fail(self, where: str, problem: str) -> NoReturn:
        """Raise a one-line DeclarationError: path, what is at fault, the problem."""
        msg = " ".join(f"{self.path}: {where}: {problem}".split())
        raise DeclarationError(msg)

    def wrap(self, err: Exception) -> DeclarationError:
        """Return ``err`` (a model, unit or expression error) as a DeclarationError."""
        message = " ".join(str(err).split())
        if not message.startswith(f"{self.path}:"):
            message = f"{self.path}: {message}"
        return DeclarationError(message)

    def table(self, value: object, where: str, allowed: tuple[str, ...] = ()) -> dict[str, Any]:
        """``value`` as a TOML table (its values are checked where they are read)."""
        if not isinstance(value, dict):
            self.fail(where, f"must be a table, got {_show(value)}")
        for key in value if allowed else ():
            if key not in allowed:
                self.fail(where, f"unknown key {key!r} (allowed: {', '.join(allowed)})")
        return value

    def text(self, value: object, where: str, key: str) -> str:
        if not isinstance(value, str):
            self.fail(where, f"{key!r} must be a string, got {_show(value)}")
        return value

    def names(self, value: object, where: str, key: str, count: int = 0) -> tuple[str, ...]:
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            self.fail(where, f"{key!r} must be an array of names, got {_show(value)}")
        if count and len(value) != count:
            self.fail(where, f"{key!r} must name {count} nodes, got {_show(value)}")
        return tuple(value)

    def expression(
        self,
        value: object,
        where: str,
        key: str,
        roles: tuple[str, ...] = (),
        law: Mapping[str, sp.Symbol] = _NO_LAW,
    ) -> sp.Expr:
        """Parse an expression; note the parameters whose role it reveals.

        ``law`` adds the law variable of the element (``{"delta": DELTA}``).
        """
        if isinstance(value, bool) or not isinstance(value, str | int | float):
            problem = f"{key!r} must be an expression or a number, got {_show(value)}"
            self.fail(where, problem)
        # A large network repeats the same few expressions ("k") thousands of times.
        memo = (type(value), value, tuple(law), roles)
        if memo in self.parsed:
            expr, lone = self.parsed[memo]
            for name, allowed in lone:
                self.uses.setdefault(name, []).append((allowed, f"{where}, key {key!r}"))
            return expr
        symbols = {**self.symbols, **law} if law else self.symbols
        context = f"{self.path}: {where}, key {key!r}"
        try:
            expr = parse_expression(value, symbols, context=context)
        except ExpressionError as err:
            message = " ".join(str(err).split())
            if "unknown name" in message:
                message += " (declare every name in [parameters])"
            raise DeclarationError(message) from None
        wrong = expression_problem(expr)
        if wrong:
            self.fail(f"{where}, key {key!r}", f"{wrong}: {_shorten(str(value))!r}")
        lone = lone_parameters(expr, roles, self.symbols)
        for name, allowed in lone:
            self.uses.setdefault(name, []).append((allowed, f"{where}, key {key!r}"))
        self.parsed[memo] = (expr, lone)
        return expr

    # -- the tables ----------------------------------------------------------
    def system(self, data: dict[str, Any]) -> System:
        for key in data:
            if key not in TOP_LEVEL_KEYS:
                hint = " (it belongs in the [system] table)" if key in SYSTEM_KEYS else ""
                tables = "[system], [parameters], [coordinates], [[elements]]"
                self.fail(f"top-level key {key!r}", f"unknown{hint}; allowed: {tables}")
        if "system" not in data:
            self.fail("[system]", "the table is missing (it needs at least a name)")
        head = self.table(data["system"], "[system]", SYSTEM_KEYS)
        if "name" not in head:
            self.fail("[system]", "missing required key 'name'")
        info = {k: self.text(v, "[system]", k) for k, v in head.items() if k in SYSTEM_KEYS[:3]}
        self.read_parameters(self.table(data.get("parameters", {}), "[parameters]"))
        coordinates = self.read_coordinates(
            self.table(data.get("coordinates", {}), "[coordinates]")
        )
        gravity = None
        if "gravity" in head:
            gravity = self.expression(head["gravity"], "[system]", "gravity", ("acceleration",))
        raw = data.get("elements")
        if raw is None:
            self.fail("[[elements]]", "the system has no elements")
        if not isinstance(raw, list) or not raw:
            self.fail("[[elements]]", f"expected an array of element tables, got {_show(raw)}")
        elements = tuple(self.element(i, entry) for i, entry in enumerate(raw))
        lists = {k: self.names(head.get(k, []), "[system]", k) for k in ("independent", "outputs")}
        parameters = tuple(self.parameter(n, d) for n, d in self.declared.items())
        try:
            system = System(
                info["name"],
                elements,
                coordinates=coordinates,
                gravity=gravity,
                parameters=parameters,
                source=info.get("source", ""),
                description=info.get("description", ""),
                independent=lists["independent"],
                outputs=lists["outputs"],
            )
        except ModelError as err:
            raise self.wrap(err) from None
        self.check_names(system)
        return system

    def read_parameters(self, table: dict[str, Any]) -> None:
        for name, entry in table.items():
            where = f"parameter {name!r}"
            if not name.isidentifier() or keyword.iskeyword(name) or "__" in name:
                self.fail(where, "a parameter name must be an identifier (letters, digits, _)")
            if name in _RESERVED:
                self.fail(where, f"the name is reserved ({', '.join(sorted(_RESERVED))})")
            if name == "gravity":
                self.fail(
                    where,
                    "'gravity' belongs in the [system] table (gravity = \"9.81 m/s^2\"); "
                    "name a parameter for it otherwise, e.g. g",
                )
            entry = self.table(
                entry if isinstance(entry, dict) else {"value": entry},
                where,
                PARAMETER_KEYS,
            )
            unit, role, description = (
                self.text(entry[k], where, k) if k in entry else None
                for k in ("unit", "role", "description")
            )
            if role is not None and role not in ROLES:
                self.fail(where, f"unknown role {role!r} (roles: {', '.join(ROLES)})")
            self.declared[name] = _Declared(entry.get("value"), unit, role, description or "")
            self.symbols[name] = parameter(name)

    def read_coordinates(self, table: dict[str, Any]) -> tuple[Coordinate, ...]:
        out = []
        for name, entry in table.items():
            where = f"coordinate {name!r}"
            entry = self.table(entry, where, COORDINATE_KEYS)
            kwargs: dict[str, Any] = {
                k: self.text(v, where, k) for k, v in entry.items() if k != "gravity"
            }
            if "gravity" in entry:
                kwargs["gravity"] = self.expression(
                    entry["gravity"], where, "gravity", ("dimensionless",)
                )
            try:
                out.append(Coordinate(name, **kwargs))
            except ModelError as err:
                raise self.wrap(err) from None
        return tuple(out)

    def element(self, index: int, entry: object) -> Any:
        where = f"elements[{index}]"
        name = entry.get("name") if isinstance(entry, dict) else None
        where = f"element {name!r}" if isinstance(name, str) and name else where
        entry = self.table(entry, where)
        kinds = ", ".join([*KINDS, *ALIASES])
        if "kind" not in entry:
            self.fail(where, f"missing required key 'kind' (kinds: {kinds})")
        kind = self.text(entry["kind"], where, "kind")
        spec = KINDS.get(ALIASES.get(kind, kind))
        if spec is None:
            self.fail(where, f"unknown kind {kind!r} (kinds: {kinds})")
        self.table(entry, where + f" ({spec.kind})", ("kind", *spec.keys))
        if "law" in entry:
            both = [f.key for f in spec.fields if f.default is NAME_DEFAULT and f.key in entry]
            if both:
                self.fail(
                    where,
                    f"give either 'law' or {both[0]!r}, not both (a law replaces the "
                    f"coefficient {both[0]!r})",
                )
        kwargs: dict[str, Any] = {}
        for field in spec.fields:
            if field.key in entry:
                law = {spec.law_variable.name: spec.law_variable} if spec.law_variable else {}
                kwargs[field.attribute] = self.field(field, entry[field.key], where, law)
            elif field.required:
                self.fail(where, f"missing required key {field.key!r} for a {spec.kind}")
            elif field.default is NAME_DEFAULT and "law" not in entry:
                self.implicit_parameter(entry["name"], field, where)
        try:
            return spec.make(**kwargs)
        except ModelError as err:
            raise self.wrap(err) from None

    def implicit_parameter(self, name: str, field: FieldSpec, where: str) -> None:
        """Note the use of the parameter named after the element (``key`` omitted)."""
        if name not in self.symbols:
            problem = (
                f"{field.key!r} is omitted, so it is the parameter {name!r} named "
                "after the element, which is not declared in [parameters]"
            )
            self.fail(where, problem)
        self.uses.setdefault(name, []).append((field.roles, f"{where}, key {field.key!r}"))

    def field(
        self, field: FieldSpec, value: object, where: str, law: Mapping[str, sp.Symbol]
    ) -> object:
        key = field.key
        match field.what:
            case "name" | "node":
                return self.text(value, where, key)
            case "nodes":
                return self.names(value, where, key, count=2)
            case "expr":
                return self.expression(value, where, key, field.roles)
            case "law":
                return self.expression(value, where, key, law=law)
            case "points":
                if not isinstance(value, dict):
                    self.fail(
                        where, f"{key!r} must be a table of node = position, got {_show(value)}"
                    )
                return {
                    node: self.expression(pos, where, f"{key}.{node}", field.roles)
                    for node, pos in value.items()
                }
            case "flag":
                if not isinstance(value, bool):
                    self.fail(where, f"{key!r} must be true or false, got {_show(value)}")
                return value
            case "sign":
                if isinstance(value, bool) or value not in (1, -1):
                    self.fail(where, f"{key!r} must be 1 or -1, got {_show(value)}")
                return value
        choice = self.text(value, where, key)
        if choice not in field.choices:
            self.fail(
                where,
                f"{key!r} must be one of {', '.join(field.choices)}, got {choice!r}",
            )
        return choice

    # -- parameters ----------------------------------------------------------
    def role(self, name: str, p: _Declared) -> str:
        """Return the parameter's role: from its lone uses, checked against ``role``."""
        where = f"parameter {name!r}"
        allowed: tuple[str, ...] = ()
        first = ""
        for roles, used in self.uses.get(name, []):
            common = tuple(r for r in allowed if r in roles) if first else roles
            if not common:
                was, now = _noun(allowed[0]), _noun(roles[0])
                problem = f"is used as {was} ({first}) and as {now} ({used})"
                self.fail(where, problem)
            allowed, first = common, first or used
        if p.role is None:
            return allowed[0] if allowed else "any"
        if allowed and p.role not in allowed:
            self.fail(
                where,
                f"role {p.role!r} does not fit its use as {_noun(allowed[0])} ({first})",
            )
        return p.role

    def parameter(self, name: str, p: _Declared) -> Parameter:
        role = self.role(name, p)
        where = f"parameter {name!r}"
        if p.value is None:
            unit = ROLES[role] if p.unit is None else self.to_si(f"1 {p.unit}", role, name).unit
            return Parameter(name, p.description, unit)
        if isinstance(p.value, bool) or not isinstance(p.value, str | int | float):
            self.fail(
                where,
                f"'value' must be a number or a string such as '5e4 N/m', got {_show(p.value)}",
            )
        text = p.value if isinstance(p.value, str) else repr(p.value)
        if _NOT_FINITE.match(text):
            self.fail(where, f"the value {text!r} is not a finite number")
        if not _HAS_NUMBER.match(text):
            self.fail(
                where,
                f"the value {text!r} has no number (a value is a number with a unit such as "
                "'500 kg'; formulas belong in the elements)",
            )
        if p.unit is not None:
            if not BARE_NUMBER.fullmatch(text):
                self.fail(where, "give the unit in 'value' or in 'unit', not in both")
            text = f"{text.strip()} {p.unit}"
        si = self.to_si(text, role, name)
        problem = value_problem(role, si.value, text)
        if problem:
            self.fail(where, problem)
        return Parameter(name, p.description, si.unit, si.value, text)

    def to_si(self, text: str, role: str, name: str) -> SIValue:
        try:
            return to_si(text, role, name=name, context=self.path)
        except UnitError as err:
            raise self.wrap(err) from None

    def check_names(self, system: System) -> None:
        """Refuse parameters named like a coordinate or input, and unknown outputs."""
        taken = {c.name: "a coordinate" for c in system.coordinates}
        taken |= {c.velocity: "a coordinate's velocity" for c in system.coordinates if c.velocity}
        inputs = {s.name for s in system.sources}
        for name in self.declared:
            if name in taken or name in inputs:
                self.fail(
                    f"parameter {name!r}",
                    f"the name is also {taken.get(name, 'an input')}",
                )
        known = [
            *taken,
            *(e.name for e in system.elements if not isinstance(e, Force | Motion)),
        ]
        for name in system.outputs:
            if name not in known:
                problem = (
                    f"output {name!r} is not a coordinate, a coordinate's velocity or "
                    f"an element (known: {', '.join(known)})"
                )
                self.fail("[system]", problem)


def _parse_toml(text: str) -> dict[str, Any]:
    """Parse TOML with ``rtoml`` when it is installed (5x faster on large files), else tomllib.

    Any failure of rtoml is parsed again by tomllib, so that every message
    about a malformed file is tomllib's, whichever parser is installed.
    """
    try:
        import rtoml  # the optional extra eomgen[fast]
    except ImportError:
        return tomllib.loads(text)
    try:
        data = rtoml.loads(text)
    except Exception:  # rtoml's errors carry no position; tomllib says where
        return tomllib.loads(text)
    return data if isinstance(data, dict) else tomllib.loads(text)


def loads(text: str, *, path: str | os.PathLike[str] = "<string>") -> System:
    """Read a system from the text of a system file.

    Parameters
    ----------
    text : str
        The TOML text.
    path : str or path-like, optional
        Where the text comes from; every error message starts with it.

    Returns
    -------
    System
        The validated system. Parameters are symbols; their SI values are in
        ``System.parameters``.

    Raises
    ------
    DeclarationError
        For malformed TOML, an unknown table, key or kind, a missing key, an
        unknown node or name, a unit that does not fit, a non-positive mass or
        stiffness, an inconsistent transformer loop or a refused expression.

    Examples
    --------
    >>> s = loads('''
    ... [system]
    ... name = "rotor"
    ... [parameters]
    ... J = {}
    ... a = { value = "0.1 N*m*s^3" }
    ... [[elements]]
    ... kind = "inertia"
    ... name = "J"
    ... at = "theta"
    ... [[elements]]
    ... kind = "rotational_damper"
    ... name = "drag"
    ... between = ["theta", "ground"]
    ... law = "a*omega**3"
    ... ''')
    >>> s.element("drag").law
    a*omega**3
    >>> loads('[system]\\nname = "x"\\nmass = 2\\n', path="x.toml")
    Traceback (most recent call last):
      ...
    eomgen.errors.DeclarationError: x.toml: [system]: unknown key 'mass' (allowed:
    name, source, description, gravity, independent, outputs)
    """
    where = os.fspath(path) if isinstance(path, str | os.PathLike) else str(path)
    if not isinstance(text, str):
        hint = " (decode it first: data.decode('utf-8'))" if isinstance(text, bytes) else ""
        msg = (
            f"{where}: expected the text of a system file (a str), got {type(text).__name__}{hint}"
        )
        raise DeclarationError(msg)
    text = text.removeprefix("\ufeff")  # a byte-order mark, as spreadsheet exports write
    try:
        data = _parse_toml(text)
    except tomllib.TOMLDecodeError as err:
        msg = f"{where}: malformed TOML: {err}"
        raise DeclarationError(msg) from None
    except RecursionError:
        msg = f"{where}: malformed TOML: arrays or tables nested too deeply"
        raise DeclarationError(msg) from None
    except ValueError as err:  # an integer of more than 4300 digits
        msg = f"{where}: malformed TOML: {' '.join(str(err).split()[:12])}"
        raise DeclarationError(msg) from None
    return _Reader(where).system(data)


def load(path: str | os.PathLike[str]) -> System:
    """Read a system file.

    Parameters
    ----------
    path : str or path-like
        The file (UTF-8 TOML).

    Returns
    -------
    System
        As :func:`loads`.

    Raises
    ------
    DeclarationError
        When the file cannot be read, or as :func:`loads`.

    Examples
    --------
    >>> load("no/such/file.toml")
    Traceback (most recent call last):
      ...
    eomgen.errors.DeclarationError: no/such/file.toml: cannot read the file: No such
    file or directory
    """
    return loads(read_text(path, what="system file"), path=path)


def dump(system: System) -> str:
    """Write a system as the text of a system file, which :func:`loads` reads back.

    Parameter values are written as they were given (``Parameter.given``, such
    as ``"2500 lbf"``), else in SI, and every parameter symbol the system uses
    is listed in ``[parameters]``, so that ``loads(dump(s))`` derives the same
    equations of motion as ``s``. Comments and the files' layout are not kept.

    Parameters
    ----------
    system : System
        The system to write.

    Returns
    -------
    str
        The TOML text.

    Examples
    --------
    >>> from eomgen.model import Damper, Force, Mass, GROUND
    >>> s = System("sdof", (Mass("m", at="x"), Damper("c", between=("x", GROUND)),
    ...                     Force("F", at="x")))
    >>> print(dump(s))
    [system]
    name = "sdof"
    <BLANKLINE>
    [parameters]
    c = {}
    m = {}
    <BLANKLINE>
    [coordinates]
    x = { kind = "translational" }
    <BLANKLINE>
    [[elements]]
    kind = "mass"
    name = "m"
    at = "x"
    <BLANKLINE>
    [[elements]]
    kind = "damper"
    name = "c"
    between = ["x", "ground"]
    <BLANKLINE>
    [[elements]]
    kind = "force"
    name = "F"
    at = "x"
    <BLANKLINE>
    >>> loads(dump(s)).elements == s.elements
    True
    """
    return write(system)
