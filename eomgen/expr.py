"""A safe parser for the expressions written in system files.

System files hold small formulas such as ``"R/r"``, ``"-sin(beta)"`` or
``"(r1 + r2)/2"``. They are read with :func:`parse_expression`, which parses
the text with Python's :mod:`ast` module and builds the sympy expression by
walking the tree node by node. Only a whitelist of syntax is accepted:

* numbers (``2``, ``0.5``, ``1e-3``), converted *exactly* to sympy numbers
  (``0.5`` becomes ``1/2``, never a float);
* names, resolved by the caller (a mapping or a function), and the constant
  ``pi``;
* unary ``+`` and ``-``; binary ``+``, ``-``, ``*``, ``/`` and ``**``, where
  the exponent of ``**`` must be a number of absolute value at most 12;
* calls of the functions in :data:`FUNCTIONS` by their plain name.

Everything else (attribute access, subscripts, lambdas, comprehensions,
strings, comparisons, keyword arguments, ...) raises
:class:`~eomgen.errors.ExpressionError`. Nothing is ever handed to ``eval``,
``exec`` or sympy's own string parsers, so an expression cannot run code.
The size of the input is bounded too: at most 500 characters, 200 expression
nodes and a nesting depth of 30 (a chain such as ``a + b - c`` counts as one
level), and numeric powers may not build numbers of more than 1000 digits.
Every part of an expression that is a plain number (``exp(exp(100))``) is
evaluated in floating point as it is built (:func:`approximate`); one whose
value overflows a float is refused as too large, so that no later sign test
or comparison runs sympy at unbounded precision.

Examples
--------
>>> from eomgen.notation import parameter
>>> R, r = parameter("R"), parameter("r")
>>> parse_expression("R/r", {"R": R, "r": r}) == R / r
True
"""

from __future__ import annotations

import ast
import cmath
import math
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any, cast

import sympy as sp

from eomgen.errors import ExpressionError

__all__ = [
    "FUNCTIONS",
    "MAX_DEPTH",
    "MAX_EXPONENT",
    "MAX_LENGTH",
    "MAX_NODES",
    "approximate",
    "parse_expression",
]

#: The functions an expression may call, by the name written in the file.
FUNCTIONS: Mapping[str, Callable[..., sp.Expr]] = MappingProxyType(
    {
        "sin": sp.sin,
        "cos": sp.cos,
        "tan": sp.tan,
        "asin": sp.asin,
        "acos": sp.acos,
        "atan": sp.atan,
        "atan2": sp.atan2,
        "sinh": sp.sinh,
        "cosh": sp.cosh,
        "tanh": sp.tanh,
        "sqrt": sp.sqrt,
        "exp": sp.exp,
        "log": sp.log,
        "Abs": sp.Abs,
        "abs": sp.Abs,
        "sign": sp.sign,
        "Min": sp.Min,
        "Max": sp.Max,
        "Heaviside": sp.Heaviside,
    }
)

# How many positional arguments each function takes: (fewest, most).
_ARITY: Mapping[str, tuple[int, int]] = MappingProxyType(
    {
        "atan2": (2, 2),
        "log": (1, 2),  # log(x) or log(x, base)
        "Min": (1, 20),
        "Max": (1, 20),
    }
)

_CONSTANTS: Mapping[str, sp.Expr] = MappingProxyType({"pi": sp.pi})

#: Longest accepted expression text, in characters.
MAX_LENGTH = 500
#: Most expression nodes (names, numbers, operations, calls) in one expression.
MAX_NODES = 200
#: Deepest accepted nesting of operations and calls.
MAX_DEPTH = 30
#: Largest accepted absolute value of a power exponent.
MAX_EXPONENT = 12
# Largest number of digits a numeric power may produce (blocks ((9**12)**12)**12...).
_MAX_POWER_DIGITS = 1000
# Longest piece of offending text quoted in an error message.
_SNIPPET = 60

_BINARY_OPERATORS: Mapping[type[ast.operator], str] = MappingProxyType(
    {
        ast.Add: "+",
        ast.Sub: "-",
        ast.Mult: "*",
        ast.Div: "/",
        ast.Pow: "**",
        ast.FloorDiv: "//",
        ast.Mod: "%",
        ast.MatMult: "@",
        ast.BitXor: "^",
        ast.BitAnd: "&",
        ast.BitOr: "|",
        ast.LShift: "<<",
        ast.RShift: ">>",
    }
)

# Node types refused with a specific explanation (the rest get a generic one).
_FORBIDDEN: Mapping[type[ast.AST], str] = MappingProxyType(
    {
        ast.Attribute: "attribute access",
        ast.Subscript: "subscripts",
        ast.Lambda: "lambda functions",
        ast.ListComp: "comprehensions",
        ast.SetComp: "comprehensions",
        ast.DictComp: "comprehensions",
        ast.GeneratorExp: "comprehensions",
        ast.JoinedStr: "f-strings",
        ast.FormattedValue: "f-strings",
        ast.Starred: "starred arguments",
        ast.Compare: "comparisons",
        ast.BoolOp: "boolean operators (and, or)",
        ast.IfExp: "conditional expressions",
        ast.NamedExpr: "assignment expressions (:=)",
        ast.Await: "await",
        ast.Yield: "yield",
        ast.YieldFrom: "yield",
        ast.List: "lists",
        ast.Tuple: "tuples",
        ast.Set: "sets",
        ast.Dict: "dictionaries",
        ast.Slice: "slices",
    }
)


_FLOAT_FUNCTIONS: Mapping[type, Callable[..., complex]] = MappingProxyType(
    {
        sp.sin: cmath.sin,
        sp.cos: cmath.cos,
        sp.tan: cmath.tan,
        sp.asin: cmath.asin,
        sp.acos: cmath.acos,
        sp.atan: cmath.atan,
        sp.sinh: cmath.sinh,
        sp.cosh: cmath.cosh,
        sp.tanh: cmath.tanh,
        sp.exp: cmath.exp,
        sp.log: cmath.log,
        sp.Abs: lambda z: complex(abs(z)),
    }
)


def _finite(z: complex) -> complex:
    if not (math.isfinite(z.real) and math.isfinite(z.imag)):
        msg = "the value overflows a float"
        raise OverflowError(msg)
    return z


def approximate(expr: sp.Basic) -> complex | None:
    """Return the value of a constant expression in floating point, in bounded time.

    The expression is evaluated bottom-up with Python floats (no sympy
    arbitrary precision), so ``exp(exp(exp(100)))`` fails at once rather
    than running for ever.

    Parameters
    ----------
    expr : sympy.Basic
        An expression.

    Returns
    -------
    complex or None
        The value; None when ``expr`` has free symbols or a part this
        evaluator does not know.

    Raises
    ------
    OverflowError
        If a part of the value is beyond the range of a float.
    ZeroDivisionError
        If a part divides by zero.

    Examples
    --------
    >>> approximate(sp.sqrt(2) * sp.pi)
    (4.442882938158366+0j)
    >>> approximate(sp.exp(sp.exp(100)))
    Traceback (most recent call last):
      ...
    OverflowError: math range error
    >>> approximate(sp.Symbol("k")) is None
    True
    """
    if isinstance(expr, sp.Rational):
        return _finite(complex(int(expr.p) / int(expr.q)))
    if isinstance(expr, sp.Float) or expr in (sp.pi, sp.E):
        return _finite(complex(float(cast(sp.Expr, expr))))
    if expr is sp.I:
        return 1j
    if expr.is_Symbol or not expr.args:
        return None
    args = [approximate(a) for a in expr.args]
    if any(a is None for a in args):
        return None
    values: list[complex] = [a for a in args if a is not None]
    if expr.is_Add:
        return _finite(sum(values, 0j))
    if expr.is_Mul:
        return _finite(math.prod(values, start=1 + 0j))
    if expr.is_Pow:
        base, power = values
        if base.imag == 0 and power.imag == 0 and (base.real > 0 or power.real.is_integer()):
            return _finite(complex(math.pow(base.real, power.real)))
        return _finite(complex(base**power))
    func = _FLOAT_FUNCTIONS.get(type(expr))
    return None if func is None else _finite(complex(func(*values)))


def _family(op: ast.operator) -> int:
    """Group ``+ -`` and ``* /`` (each a chain of one level); ``**`` apart."""
    if isinstance(op, ast.Add | ast.Sub):
        return 1
    if isinstance(op, ast.Mult | ast.Div):
        return 2
    return 3


Symbols = Callable[[str], Any] | Mapping[str, Any]


def _shorten(text: str) -> str:
    """Return ``text`` cut to about :data:`_SNIPPET` characters."""
    text = " ".join(text.split())
    if len(text) <= _SNIPPET:
        return text
    return text[: _SNIPPET - 3] + "..."


def _prefix(context: str) -> str:
    return f"{context}: " if context else ""


def _exact_number(value: int | float, what: str) -> sp.Expr:
    """Convert a Python int or float to an exact sympy number."""
    if isinstance(value, bool):
        msg = f"{what} is a boolean, not a number"
        raise ExpressionError(msg)
    if isinstance(value, int):
        return sp.Integer(value)
    if not math.isfinite(value):
        msg = f"{what} is not a finite number"
        raise ExpressionError(msg)
    return sp.Rational(repr(value))


class _Builder:
    """Walk one parsed expression and build its sympy form."""

    def __init__(self, text: str, symbols: Symbols, context: str) -> None:
        self.text = text
        self.symbols = symbols
        self.context = context

    # -- errors -------------------------------------------------------------

    def error(self, problem: str) -> ExpressionError:
        return ExpressionError(
            f"{_prefix(self.context)}{problem} in expression {_shorten(self.text)!r}"
        )

    def source(self, node: ast.AST) -> str:
        segment = ast.get_source_segment(self.text, node)
        return _shorten(segment if segment is not None else type(node).__name__)

    # -- walking ------------------------------------------------------------

    def build(self, node: ast.AST, depth: int) -> sp.Expr:
        result = self.build_node(node, depth)
        if not isinstance(node, ast.Name) and not result.free_symbols:
            self.bounded(result, node)
        return result

    def bounded(self, value: sp.Expr, node: ast.AST) -> complex | None:
        """Evaluate the constant ``value`` (built from ``node``) in floats, or refuse it."""
        try:
            return approximate(value)
        except (OverflowError, ValueError):
            msg = f"the number {self.source(node)!r} is too large to evaluate (beyond 1.8e308)"
            raise self.error(msg) from None
        except ZeroDivisionError:
            msg = f"{self.source(node)!r} divides by zero"
            raise self.error(msg) from None

    def build_node(self, node: ast.AST, depth: int) -> sp.Expr:
        if depth > MAX_DEPTH:
            msg = f"nesting is too deep (more than {MAX_DEPTH} levels)"
            raise self.error(msg)
        if isinstance(node, ast.Constant):
            return self.constant(node)
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.UnaryOp):
            return self.unary(node, depth)
        if isinstance(node, ast.BinOp):
            return self.binary(node, depth)
        if isinstance(node, ast.Call):
            return self.call(node, depth)
        what = _FORBIDDEN.get(type(node), type(node).__name__)
        msg = f"forbidden syntax ({what}): {self.source(node)!r}"
        raise self.error(msg)

    def constant(self, node: ast.Constant) -> sp.Expr:
        value = node.value
        if isinstance(value, bool) or not isinstance(value, int | float):
            kind = {str: "a string", bytes: "bytes", complex: "a complex number"}.get(
                type(value), f"the constant {value!r}"
            )
            msg = f"forbidden syntax ({kind}): {self.source(node)!r}"
            raise self.error(msg)
        try:
            return _exact_number(value, f"the number {self.source(node)!r}")
        except ExpressionError as err:
            raise self.error(str(err)) from None

    def name(self, node: ast.Name) -> sp.Expr:
        name = node.id
        if name in _CONSTANTS:
            return _CONSTANTS[name]
        if name in FUNCTIONS:
            msg = f"{name!r} is a function; call it as {name}(...)"
            raise self.error(msg)
        if "__" in name:
            msg = f"the name {name!r} is not allowed"
            raise self.error(msg)
        return self.resolve(name)

    def resolve(self, name: str) -> sp.Expr:
        try:
            value = self.symbols[name] if isinstance(self.symbols, Mapping) else self.symbols(name)
        except KeyError:
            known = ""
            if isinstance(self.symbols, Mapping):
                names = sorted(map(str, self.symbols))
                shown = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
                known = f" (known: {shown})" if names else " (no names are defined)"
            msg = f"unknown name {name!r}{known}"
            raise self.error(msg) from None
        except ExpressionError as err:
            message = str(err)
            if self.context and not message.startswith(self.context):
                message = f"{self.context}: {message}"
            raise ExpressionError(message) from err
        if isinstance(value, int | float):
            try:
                return _exact_number(value, f"the value of {name!r}")
            except ExpressionError as err:
                raise self.error(str(err)) from None
        if not isinstance(value, sp.Expr):
            kind = type(value).__name__
            msg = f"name {name!r} resolved to a {kind}, not a sympy expression"
            raise TypeError(msg)
        return value

    def unary(self, node: ast.UnaryOp, depth: int) -> sp.Expr:
        if isinstance(node.op, ast.UAdd):
            return self.build(node.operand, depth + 1)
        if isinstance(node.op, ast.USub):
            return -self.build(node.operand, depth + 1)
        symbol = {ast.Not: "not", ast.Invert: "~"}.get(type(node.op), "?")
        msg = f"the operator {symbol!r} is not allowed: {self.source(node)!r}"
        raise self.error(msg)

    def binary(self, node: ast.BinOp, depth: int) -> sp.Expr:
        op = type(node.op)
        if op not in (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow):
            symbol = _BINARY_OPERATORS.get(op, op.__name__)
            hint = "; write powers as x**2" if op is ast.BitXor else ""
            msg = f"the operator {symbol!r} is not allowed{hint}: {self.source(node)!r}"
            raise self.error(msg)
        # A chain such as a + b - c or a*b/c is one level of nesting, not many.
        inner = node.left
        chained = isinstance(inner, ast.BinOp) and _family(inner.op) == _family(node.op)
        left = self.build(node.left, depth if chained else depth + 1)
        right = self.build(node.right, depth + 1)
        if op is ast.Add:
            return left + right
        if op is ast.Sub:
            return left - right
        if op is ast.Mult:
            return left * right
        if op is ast.Div:
            return left / right
        return self.power(left, right, node.right)

    def power(self, base: sp.Expr, exponent: sp.Expr, node: ast.AST) -> sp.Expr:
        shown = _shorten(str(exponent))
        if exponent.free_symbols or not exponent.is_number:
            msg = f"power exponent {shown} is not a number"
            raise self.error(msg)
        value = self.bounded(exponent, node)  # never a sympy comparison: it may not end
        small = value is not None and value.imag == 0 and abs(value.real) <= MAX_EXPONENT
        if not small:
            msg = f"power exponent {shown} is too large (|n| <= {MAX_EXPONENT})"
            raise self.error(msg)
        if isinstance(base, sp.Rational) and base not in (0, 1, -1):
            digits = len(str(abs(base.p))) + len(str(base.q))
            if digits * float(sp.Abs(exponent)) > _MAX_POWER_DIGITS:
                msg = (
                    f"the power {_shorten(str(base))}**{shown} is too large "
                    f"(more than {_MAX_POWER_DIGITS} digits)"
                )
                raise self.error(msg)
        return base**exponent

    def call(self, node: ast.Call, depth: int) -> sp.Expr:
        if not isinstance(node.func, ast.Name):
            msg = f"only plain function names may be called: {self.source(node.func)!r}"
            raise self.error(msg)
        name = node.func.id
        if name not in FUNCTIONS:
            allowed = ", ".join(sorted(FUNCTIONS, key=str.lower))
            msg = f"unknown function {name!r} (allowed: {allowed})"
            raise self.error(msg)
        if node.keywords:
            msg = f"keyword arguments are not allowed: {self.source(node)!r}"
            raise self.error(msg)
        fewest, most = _ARITY.get(name, (1, 1))
        count = len(node.args)
        if not fewest <= count <= most:
            wanted = str(fewest) if fewest == most else f"{fewest} to {most}"
            msg = (
                f"{name}() takes {wanted} argument{'s' * (most != 1)}, "
                f"got {count}: {self.source(node)!r}"
            )
            raise self.error(msg)
        args = [self.build(arg, depth + 1) for arg in node.args]
        return FUNCTIONS[name](*args)


def parse_expression(
    text: str | int | float,
    symbols: Symbols,
    *,
    context: str = "",
) -> sp.Expr:
    """Parse a formula from a system file into a sympy expression, safely.

    Parameters
    ----------
    text : str or int or float
        The formula, e.g. ``"R/r"`` or ``"2*x - 1e-3"``. A plain int or float
        (as TOML gives for a bare number) is returned as the exact sympy
        number (``0.5`` becomes ``1/2``).
    symbols : Mapping or callable
        Resolves a bare name to a sympy object: a mapping ``name -> object``,
        or a callable taking the name, which may raise
        :class:`~eomgen.errors.ExpressionError` or :class:`KeyError` for an
        unknown name. Function names and ``pi`` are resolved by the parser
        itself and never reach ``symbols``.
    context : str, optional
        Where the text comes from (``"systems/x.toml: element 'gear1', field
        'ratio'"``); every error message starts with it.

    Returns
    -------
    sympy.Expr
        The expression, with every number exact.

    Raises
    ------
    ExpressionError
        For a syntax error, forbidden syntax, an unknown name or function, a
        power exponent that is not a number of absolute value at most 12, or
        an input over the size limits (500 characters, 200 nodes, depth 30).
        The message names the problem and quotes the offending text.

    Examples
    --------
    >>> from eomgen.notation import parameter
    >>> a, omega = parameter("a"), parameter("omega")
    >>> parse_expression("a*omega**3", {"a": a, "omega": omega}) == a * omega**3
    True
    >>> parse_expression("0.5", {})
    1/2
    >>> parse_expression("pi/6", {})
    pi/6
    >>> parse_expression("x**99", parameter, context="systems/x.toml: field 'k'")
    Traceback (most recent call last):
      ...
    eomgen.errors.ExpressionError: systems/x.toml: field 'k': power exponent 99 is too large (|n| <= 12) in expression 'x**99'
    """
    prefix = _prefix(context)
    if isinstance(text, int | float) and not isinstance(text, bool):
        try:
            return _exact_number(text, f"the number {text!r}")
        except ExpressionError as err:
            msg = f"{prefix}{err}"
            raise ExpressionError(msg) from None
    if not isinstance(text, str):
        kind = type(text).__name__
        msg = f"{prefix}expected an expression (a string) or a number, got {kind}"
        raise ExpressionError(msg)
    if len(text) > MAX_LENGTH:
        msg = (
            f"{prefix}expression is too long ({len(text)} characters, at most "
            f"{MAX_LENGTH}): {_shorten(text)!r}"
        )
        raise ExpressionError(msg)
    stripped = text.strip()
    if not stripped:
        msg = f"{prefix}empty expression"
        raise ExpressionError(msg)
    try:
        tree = ast.parse(stripped, mode="eval")
    except (SyntaxError, ValueError, MemoryError, RecursionError) as err:
        detail = (err.msg if isinstance(err, SyntaxError) else str(err)) or "?"
        detail = "" if detail == "invalid syntax" else f" ({detail})"
        msg = f"{prefix}invalid syntax{detail} in expression {_shorten(stripped)!r}"
        raise ExpressionError(msg) from None
    builder = _Builder(stripped, symbols, context)
    nodes = sum(isinstance(node, ast.expr) for node in ast.walk(tree))
    if nodes > MAX_NODES:
        msg = f"expression is too complex ({nodes} nodes, at most {MAX_NODES})"
        raise builder.error(msg)
    result = builder.build(tree.body, 1)
    if result.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
        msg = "expression is infinite or undefined (a division by zero?)"
        raise builder.error(msg)
    return result
