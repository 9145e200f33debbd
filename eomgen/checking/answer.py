r"""The answer grammar: equations and transfer functions as students write them.

An answer is text such as ``m*x'' + c*x' + k*x = F``. It is read by the same
whitelist parser as system files (:func:`eomgen.expr.parse_expression`),
after a rewriting pass that turns the notations of derivatives into plain
names the parser accepts:

* primes: ``x'``, ``x''`` (and the dotted letters ``ẋ``, ``ẍ``);
* ``dot(x)``, ``ddot(x)``, ``diff(x, t)``, ``diff(x, t, 2)``,
  ``Derivative(x, t, 2)``, and ``x(t)`` for ``x``;
* the suffixes ``xdot``, ``x_dot``, ``xddot``, ``x_ddot`` of a coordinate;
* ``^`` for ``**``, ``·`` and ``×`` for ``*``, the minus sign ``−``.

A derivative becomes a name ending in the modifier letter prime ``ʹ``
(``xʹʹ``), which a Python expression may contain and which the resolver turns
into :math:`\ddot x`. The rewriting walks the :mod:`ast` tree and only
renames; the parser then applies its own whitelist and size limits, so an
answer can never run code. One equals sign separates the sides (none means
``= 0``). A transfer function is written ``X(s)/F(s) = ...`` (or
``G(s) = ...`` or just the right-hand side). Implicit multiplication
(``2x``, ``m x''``) is not accepted: write ``2*x``.

Examples
--------
>>> import eomgen as eg
>>> sdof = eg.load("systems/sdof.toml")
>>> vocab = vocabulary(eg.reduce(sdof))
>>> eq = parse_equation("m*x'' + c*dot(x) + k*x(t) = F", vocab)
>>> eq.residual == eg.derive(sdof).eom.residual()[0]
True
"""

from __future__ import annotations

import ast
import re
import unicodedata
from collections.abc import Mapping
from dataclasses import dataclass

import sympy as sp

from eomgen.errors import ExpressionError
from eomgen.expr import FUNCTIONS, MAX_LENGTH, parse_expression
from eomgen.kinematics import Reduction
from eomgen.model import GROUND
from eomgen.notation import parameter, s, t

__all__ = ["ParsedEquation", "ParsedTransfer", "Vocabulary", "parse_equation", "parse_transfer"]

#: The letter a derivative's name ends with, once per order (a Unicode modifier letter).
PRIME = "\u02b9"
_MAX_ORDER = 4
_DERIVATIVES = {"dot": 1, "ddot": 2}
_DIFF = ("diff", "Derivative")
_SUFFIXES = (("_ddot", 2), ("ddot", 2), ("_dot", 1), ("dot", 1))
_TRANSLATE = str.maketrans({"^": "**", "·": "*", "×": "*", "−": "-", "–": "-", "\u2032": "'"})
_PRIMES = re.compile(r"(?<![\w'\"])([^\W\d]\w*)\s*('+)")
_EQUALS = re.compile(r"(?<![<>!=])==?(?!=)")
_TF_LHS = re.compile(r"^\s*([^\W\d]\w*)\s*\(\s*s\s*\)\s*(?:/\s*([^\W\d]\w*)\s*\(\s*s\s*\)\s*)?$")


@dataclass(frozen=True, slots=True)
class Vocabulary:
    """The names an answer may use, and what they stand for.

    ``functions`` maps coordinate, node and input names to their functions of
    time, a node that is not a generalized coordinate to its expression in
    the coordinates (``theta`` of a hoist becomes a multiple of ``X``);
    ``symbols`` maps parameter names to symbols. ``coordinates`` are the
    generalized coordinates' names, ``nodes`` the other (dependent) nodes.
    """

    functions: Mapping[str, sp.Expr]
    symbols: Mapping[str, sp.Expr]
    coordinates: tuple[str, ...]
    nodes: tuple[str, ...] = ()


def vocabulary(red: Reduction) -> Vocabulary:
    """Return the names of ``red``'s system an answer may use.

    Examples
    --------
    >>> import eomgen as eg
    >>> v = vocabulary(eg.reduce(eg.load("systems/4.4_hoist.toml")))
    >>> v.coordinates, sorted(v.functions)[:3]
    (('X',), ['X', 'a', 'b'])
    """
    functions: dict[str, sp.Expr] = {}
    for node, x in zip(red.nodes, red.position, strict=True):
        if node != GROUND:
            functions[node] = x
    for u in red.inputs:
        functions.setdefault(str(u.func), u)
    for w, v in red.rates:
        functions.setdefault(str(v.func), v)
        functions.setdefault(str(w.func), w)
    symbols = {str(x): x for x in red.system.symbols}
    nodes = tuple(n for n in red.nodes if n not in red.names and n not in red.prescribed)
    return Vocabulary(functions, symbols, red.names, nodes)


@dataclass(frozen=True, slots=True)
class ParsedEquation:
    """One equation of an answer: its text, sides and residual ``lhs - rhs``.

    ``foreign`` lists the names that are not in the system (they were read as
    new symbols or coordinates, so an answer for another system still parses);
    ``timed`` those of them used as functions of time (another system's
    coordinates); ``nodes`` the node names used that are not generalized
    coordinates.
    """

    text: str
    lhs: sp.Expr
    rhs: sp.Expr
    foreign: tuple[str, ...] = ()
    nodes: tuple[str, ...] = ()
    timed: tuple[str, ...] = ()

    @property
    def residual(self) -> sp.Expr:
        """``lhs - rhs``."""
        return self.lhs - self.rhs


@dataclass(frozen=True, slots=True)
class ParsedTransfer:
    """A transfer-function answer: its expression in ``s`` and the names on its left side."""

    text: str
    expr: sp.Expr
    output: str | None = None
    input: str | None = None
    foreign: tuple[str, ...] = ()


def _normalize(text: object, what: str) -> str:
    if not isinstance(text, str):
        msg = f"{what}: expected text, got {type(text).__name__}"
        raise ExpressionError(msg)
    if len(text) > 2 * MAX_LENGTH:
        msg = f"{what} is too long ({len(text)} characters, at most {2 * MAX_LENGTH})"
        raise ExpressionError(msg)
    text = unicodedata.normalize("NFD", text)
    text = text.replace("\u0308", PRIME * 2).replace("\u0307", PRIME)
    text = unicodedata.normalize("NFC", text).translate(_TRANSLATE)
    return _PRIMES.sub(lambda m: m.group(1) + PRIME * len(m.group(2)), text)


class _Rewrite(ast.NodeTransformer):
    """Rename derivative notations to primed names; leave everything else to the parser."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.timed: set[str] = set()

    def fail(self, node: ast.AST, problem: str) -> ExpressionError:
        segment = ast.get_source_segment(self.text, node) or ""
        return ExpressionError(f"{problem}: {segment!r}")

    def target(self, node: ast.AST, call: ast.Call) -> str:
        if isinstance(node, ast.Call):  # x(t)
            node = self.visit_Call(node)
        if not isinstance(node, ast.Name):
            what = call.func.id  # type: ignore[attr-defined]
            raise self.fail(call, f"{what}() takes the name of a coordinate")
        return node.id

    def visit_Call(self, node: ast.Call) -> ast.AST:
        func = node.func
        if not isinstance(func, ast.Name) or node.keywords:
            return self.generic_visit(node)
        name, args = func.id, node.args
        if name in _DERIVATIVES and len(args) == 1:
            return self.prime(self.target(args[0], node), _DERIVATIVES[name], node)
        if name in _DIFF and len(args) in (2, 3):
            base = self.target(args[0], node)
            if not (isinstance(args[1], ast.Name) and args[1].id == "t"):
                raise self.fail(node, f"{name}() differentiates with respect to t only")
            order = 1
            if len(args) == 3:
                n = args[2]
                if not (isinstance(n, ast.Constant) and type(n.value) is int):
                    raise self.fail(node, f"the order of {name}() must be a whole number")
                order = n.value
            return self.prime(base, order, node)
        if name not in FUNCTIONS and len(args) == 1:
            arg = args[0]
            if isinstance(arg, ast.Name) and arg.id == "t":
                self.timed.add(name)
                return ast.copy_location(ast.Name(name, ast.Load()), node)
        return self.generic_visit(node)

    def prime(self, base: str, order: int, node: ast.Call) -> ast.Name:
        total = order + len(base) - len(base.rstrip(PRIME))
        if not order >= 1 or total > _MAX_ORDER:
            raise self.fail(node, f"derivative order must be 1 to {_MAX_ORDER}")
        return ast.copy_location(ast.Name(base + PRIME * order, ast.Load()), node)


def _rewrite(side: str, timed: set[str]) -> str:
    """Return ``side`` with its derivative notations renamed (or unchanged if it won't parse).

    The names written as functions of time (``x(t)``) are added to ``timed``.
    """
    if len(side) > MAX_LENGTH:
        return side  # the parser reports the length
    try:
        tree = ast.parse(side.strip(), mode="eval")
    except (SyntaxError, ValueError, MemoryError, RecursionError):
        return side  # the parser reports the syntax error
    try:
        rewrite = _Rewrite(side.strip())
        out = ast.unparse(rewrite.visit(tree))
        timed |= rewrite.timed
        return out
    except RecursionError:
        msg = f"expression is too deeply nested: {side[:60]!r}"
        raise ExpressionError(msg) from None


class _Resolver:
    """Resolve the names of one answer; record those the system does not have."""

    def __init__(self, vocab: Vocabulary, *, laplace: bool = False) -> None:
        self.vocab = vocab
        self.laplace = laplace
        self.foreign: list[str] = []
        self.nodes: list[str] = []
        self.timed: set[str] = set()

    def note(self, name: str, *, timed: bool = False) -> None:
        if name not in self.foreign:
            self.foreign.append(name)
        if timed:
            self.timed.add(name)

    @property
    def coordinates(self) -> tuple[str, ...]:
        """The foreign names used as functions of time."""
        return tuple(n for n in self.foreign if n in self.timed)

    def __call__(self, name: str) -> sp.Expr:
        base = name.rstrip(PRIME)
        order = len(name) - len(base)
        functions = self.vocab.functions
        if order == 0 and base not in functions:
            for suffix, n in _SUFFIXES:
                if base.endswith(suffix) and base[: -len(suffix)] in functions:
                    base, order = base[: -len(suffix)], n
                    break
        if self.laplace:
            if base == "s" and order == 0:
                return s
            if base in functions or order:
                msg = f"{base!r} is a function of time; a transfer function is a ratio in s"
                raise ExpressionError(msg)
        elif base == "t" and order == 0:
            return t
        if base in functions:
            if base in self.vocab.nodes:
                self.nodes.append(base)
            f = functions[base]
            return f.diff(t, order) if order else f
        if order or base in self.timed:
            self.note(base, timed=True)
            return sp.Function(base)(t).diff(t, order)
        if base in self.vocab.symbols:
            return self.vocab.symbols[base]
        self.note(base)
        return parameter(base)


def _sides(text: str, what: str) -> tuple[str, str]:
    parts = _EQUALS.split(text)
    if len(parts) == 1:
        return parts[0], "0"
    if len(parts) == 2:
        return parts[0], parts[1]
    msg = f"{what}: an equation has one equals sign, found {len(parts) - 1}: {text[:60]!r}"
    raise ExpressionError(msg)


def parse_equation(text: str, vocab: Vocabulary, *, context: str = "answer") -> ParsedEquation:
    """Parse one equation of an answer (``lhs = rhs``) in the names of a system.

    Parameters
    ----------
    text : str
        The equation, e.g. ``"m*x'' + c*x' + k*x = F"``.
    vocab : Vocabulary
        The system's names (:func:`vocabulary`).
    context : str
        Where the text comes from, for error messages.

    Returns
    -------
    ParsedEquation

    Raises
    ------
    ExpressionError
        For anything the whitelist parser refuses (syntax, forbidden
        constructs, unknown functions, size limits), or more than one ``=``.

    Examples
    --------
    >>> import eomgen as eg
    >>> v = vocabulary(eg.reduce(eg.load("systems/sdof.toml")))
    >>> parse_equation("diff(x, t, 2) = -k/m*x", v).rhs
    -k*x(t)/m
    >>> parse_equation("__import__('os')", v)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
      ...
    eomgen.errors.ExpressionError: answer: unknown function '__import__' (allowed: ...
    """
    source = _normalize(text, context)
    left, right = _sides(source, context)
    resolve = _Resolver(vocab)
    left, right = _rewrite(left, resolve.timed), _rewrite(right, resolve.timed)
    lhs = parse_expression(left, resolve, context=context)
    rhs = parse_expression(right, resolve, context=context)
    nodes = tuple(dict.fromkeys(resolve.nodes))
    return ParsedEquation(text, lhs, rhs, tuple(resolve.foreign), nodes, resolve.coordinates)


def parse_transfer(text: str, vocab: Vocabulary, *, context: str = "answer") -> ParsedTransfer:
    """Parse a transfer-function answer ``X(s)/F(s) = ...`` (the left side is optional).

    Examples
    --------
    >>> import eomgen as eg
    >>> v = vocabulary(eg.reduce(eg.load("systems/sdof.toml")))
    >>> H = parse_transfer("X(s)/F(s) = 1/(m*s^2 + c*s + k)", v)
    >>> H.output, H.input, H.expr
    ('X', 'F', 1/(c*s + k + m*s**2))
    """
    source = _normalize(text, context)
    left, right = _sides(source, context)
    out = inp = None
    if right.strip() == "0" and not _EQUALS.search(source):
        left, right = "", left
    elif left.strip():
        match = _TF_LHS.match(left)
        if match is None:
            msg = f"{context}: write a transfer function as X(s)/F(s) = ..., got {left.strip()!r}"
            raise ExpressionError(msg)
        out, inp = match.group(1), match.group(2)
        if inp is None:
            out = None  # G(s) = ...
    resolve = _Resolver(vocab, laplace=True)
    expr = parse_expression(_rewrite(right, set()), resolve, context=context)
    return ParsedTransfer(text, expr, out, inp, tuple(resolve.foreign))
