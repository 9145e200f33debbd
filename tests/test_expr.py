"""Tests of the safe expression parser :mod:`eomgen.expr`."""

from __future__ import annotations

import ast
import builtins
import os
import subprocess
import time
from pathlib import Path

import pytest
import sympy as sp

import eomgen.expr
from eomgen.errors import ExpressionError, ModelError
from eomgen.expr import FUNCTIONS, parse_expression

# Real (not positive) symbols, so that Abs, sign, ... stay visible.
R, r, beta, a, omega, x, y, z = sp.symbols("R r beta a omega x y z", real=True)
r1, r2, N_g, N_p = sp.symbols("r1 r2 N_g N_p", real=True)
NAMES = {
    "R": R,
    "r": r,
    "beta": beta,
    "a": a,
    "omega": omega,
    "x": x,
    "y": y,
    "z": z,
    "r1": r1,
    "r2": r2,
    "N_g": N_g,
    "N_p": N_p,
}


def parse(text: object, **kwargs: str) -> sp.Expr:
    return parse_expression(text, NAMES, **kwargs)  # type: ignore[arg-type]


# -- accepted expressions ---------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("R/r", R / r),
        ("-sin(beta)", -sp.sin(beta)),
        ("a*omega**3", a * omega**3),
        ("(r1 + r2)/2", (r1 + r2) / 2),
        ("2*x - 1e-3", 2 * x - sp.Rational(1, 1000)),
        ("N_g/N_p", N_g / N_p),
        ("abs(x)", sp.Abs(x)),
        ("Abs(x)", sp.Abs(x)),
        ("pi/6", sp.pi / 6),
        ("+x", x),
        ("x**-2", x**-2),
        ("x**(1/2)", sp.sqrt(x)),
        ("x**12", x**12),
        ("atan2(y, x)", sp.atan2(y, x)),
        ("log(x, 2)", sp.log(x, 2)),
        ("Min(x, y, z)", sp.Min(x, y, z)),
        ("Max(x, 1)", sp.Max(x, 1)),
        ("Heaviside(x - 1)", sp.Heaviside(x - 1)),
        ("sqrt(x**2 + y**2)", sp.sqrt(x**2 + y**2)),
        ("exp(-a*x)*cos(omega*x)", sp.exp(-a * x) * sp.cos(omega * x)),
        ("sign(x)*tanh(y)", sp.sign(x) * sp.tanh(y)),
        ("  R / r  ", R / r),
        ("(\n  R\n  / r\n)", R / r),
    ],
)
def test_accepted_expressions(text: str, expected: sp.Expr) -> None:
    assert parse(text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("0.5", sp.Rational(1, 2)),
        ("1e-3", sp.Rational(1, 1000)),
        ("0.1", sp.Rational(1, 10)),
        ("2.5e3", sp.Integer(2500)),
        ("7", sp.Integer(7)),
        ("-0.25", sp.Rational(-1, 4)),
    ],
)
def test_numbers_are_exact(text: str, expected: sp.Expr) -> None:
    value = parse(text)
    assert value == expected
    assert isinstance(value, sp.Rational)  # never a Float


def test_plain_python_numbers_are_accepted() -> None:
    assert parse(0.5) == sp.Rational(1, 2)
    assert parse(3) == 3
    assert isinstance(parse(3), sp.Integer)
    assert parse(-1e-3) == sp.Rational(-1, 1000)


@pytest.mark.parametrize("value", [True, float("nan"), float("inf"), None, [1], b"1"])
def test_bad_plain_values_are_refused(value: object) -> None:
    with pytest.raises(ExpressionError):
        parse(value)


def test_functions_and_pi_do_not_reach_the_symbol_resolver() -> None:
    asked: list[str] = []

    def resolve(name: str) -> sp.Symbol:
        asked.append(name)
        return sp.Symbol(name)

    result = parse_expression("sin(pi*x) + abs(y)", resolve)
    assert result == sp.sin(sp.pi * sp.Symbol("x")) + sp.Abs(sp.Symbol("y"))
    assert sorted(asked) == ["x", "y"]


def test_whitelist_is_exposed_and_read_only() -> None:
    expected = {
        "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh",
        "tanh", "sqrt", "exp", "log", "Abs", "abs", "sign", "Min", "Max",
        "Heaviside",
    }  # fmt: skip
    assert set(FUNCTIONS) == expected
    assert FUNCTIONS["abs"] is sp.Abs
    with pytest.raises(TypeError):
        FUNCTIONS["eval"] = eval  # type: ignore[index]


def test_errors_are_model_and_value_errors() -> None:
    with pytest.raises(ModelError):
        parse("x.y")
    with pytest.raises(ValueError, match="attribute"):
        parse("x.y")


# -- refused expressions ----------------------------------------------------

HOSTILE = [
    "__import__('os').system('touch {sentinel}')",
    "__import__('os')",
    "().__class__",
    "().__class__.__bases__[0].__subclasses__()",
    "lambda: 1",
    "(lambda: __import__('os').system('touch {sentinel}'))()",
    "[x for x in y]",
    "{{x for x in y}}",
    "(x for x in y)",
    'f"{{x}}"',
    "9**9**9**9",
    "((((9**12)**12)**12)**12)**12",
    "x" * 10_000,
    "x + " * 2_500 + "x",
    "x if y else z",
    "a < b",
    "a == b",
    "a and b",
    "not a",
    "~x",
    "x // 2",
    "x % 2",
    "x ^ 2",
    "x @ y",
    "x << 2",
    "open('{sentinel}', 'w')",
    "eval('1')",
    "exec('import os')",
    "getattr(x, 'y')",
    "globals()",
    "x.y",
    "x[0]",
    "x[0:1]",
    "'str'",
    '"str"',
    "b'bytes'",
    "1j",
    "True",
    "None",
    "...",
    "[1, 2]",
    "(1, 2)",
    "{{1: 2}}",
    "sin(x, y=1)",
    "sin(*x)",
    "sin(**x)",
    "*x",
    "(y := 1)",
    "sin",
    "sin()",
    "sin(x, y)",
    "atan2(x)",
    "x.__class__(1)",
    "sin(x)(y)",
    "q",
    "x**y",
    "x**13",
    "x**-13",
    "x**99",
    "1/0",
    "x/0",
    "__builtins__",
    "",
    "   ",
    "x +",
    "x\x00",
    "import os",
    "x = 1",
]


@pytest.fixture
def no_side_effects(monkeypatch: pytest.MonkeyPatch) -> list[tuple[str, tuple]]:
    """Record every call of functions that could run code or touch the system."""
    calls: list[tuple[str, tuple]] = []

    def recorder(name: str, original):  # type: ignore[no-untyped-def]
        def record(*args, **kwargs):  # type: ignore[no-untyped-def]
            calls.append((name, args))
            return original(*args, **kwargs)

        return record

    monkeypatch.setattr(os, "system", recorder("os.system", os.system))
    monkeypatch.setattr(os, "popen", recorder("os.popen", os.popen))
    monkeypatch.setattr(subprocess, "Popen", recorder("Popen", subprocess.Popen))
    monkeypatch.setattr(builtins, "eval", recorder("eval", builtins.eval))
    monkeypatch.setattr(builtins, "exec", recorder("exec", builtins.exec))
    monkeypatch.setattr(sp, "sympify", recorder("sympify", sp.sympify))
    monkeypatch.setattr(sp, "parse_expr", recorder("parse_expr", sp.parse_expr))
    return calls


@pytest.mark.parametrize("template", HOSTILE)
def test_hostile_input_is_refused_and_runs_nothing(
    template: str, tmp_path: Path, no_side_effects: list[tuple[str, tuple]]
) -> None:
    sentinel = tmp_path / "pwned"
    text = template.format(sentinel=sentinel) if "{" in template else template
    start = time.perf_counter()
    with pytest.raises(ExpressionError):
        parse(text)
    assert time.perf_counter() - start < 2.0  # nothing huge was computed
    assert no_side_effects == []
    assert not sentinel.exists()


def test_the_parser_never_references_eval_or_sympify() -> None:
    tree = ast.parse(Path(eomgen.expr.__file__).read_text(encoding="utf-8"))
    forbidden = {
        "eval", "exec", "compile", "sympify", "parse_expr", "__import__",
        "getattr",
    }  # fmt: skip
    used = {node.id for node in ast.walk(tree) if isinstance(node, ast.Name)}
    used |= {node.attr for node in ast.walk(tree) if isinstance(node, ast.Attribute)}
    assert used & forbidden == set()


# -- limits -----------------------------------------------------------------


def test_length_limit_is_checked_before_parsing() -> None:
    assert parse("1" * 300) == sp.Integer("1" * 300)
    with pytest.raises(ExpressionError, match=r"too long \(501 characters"):
        parse("1" * 501)


@pytest.mark.parametrize(
    "text",
    ["1" * 500, "1e308*10", "exp(exp(100))", "k*sin(exp(exp(100)))", "2**exp(exp(exp(100)))"],
)
def test_numbers_beyond_a_float_are_refused_at_once(text: str) -> None:
    # exp(exp(100)) = e**(2.7e43) overflows a float (1.8e308); sympy would compare it at
    # ever higher precision.
    with pytest.raises(ExpressionError, match="too large to evaluate"):
        parse_expression(text, {"k": x})


def test_node_limit() -> None:
    # 100 names and 99 additions: 199 nodes.
    assert parse("+".join(["x"] * 100)) == 100 * x
    # 101 names and 100 additions: 201 nodes.
    with pytest.raises(ExpressionError, match="too complex"):
        parse("+".join(["x"] * 101))


def test_depth_limit() -> None:
    assert parse("-" * 20 + "x") == x
    with pytest.raises(ExpressionError, match="nesting is too deep"):
        parse("-" * 40 + "x")
    with pytest.raises(ExpressionError, match="nesting is too deep"):
        parse("sin(" * 31 + "x" + ")" * 31)


def test_numeric_powers_may_not_explode() -> None:
    assert parse("(9**12)**12") == sp.Integer(9) ** 144
    with pytest.raises(ExpressionError, match="too large"):
        parse("(((9**12)**12)**12)**12")


# -- messages ---------------------------------------------------------------


def test_message_starts_with_the_context_and_names_the_problem() -> None:
    context = "systems/x.toml: element 'gear1', field 'ratio'"
    with pytest.raises(ExpressionError) as info:
        parse("x**99", context=context)
    assert str(info.value).startswith(
        "systems/x.toml: element 'gear1', field 'ratio': power exponent 99 is too large (|n| <= 12)"
    )
    assert "'x**99'" in str(info.value)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("x.y", "attribute access"),
        ("open('f')", "unknown function 'open'"),
        ("q + x", "unknown name 'q'"),
        ("x ^ 2", "write powers as x**2"),
        ("sin(x, y=1)", "keyword arguments"),
        ("x if y else z", "conditional"),
        ("a < b", "comparison"),
        ("x +", "invalid syntax"),
        ("x**y", "power exponent y is not a number"),
    ],
)
def test_messages_say_what_is_wrong(text: str, fragment: str) -> None:
    with pytest.raises(ExpressionError, match=r"^ctx: ") as info:
        parse(text, context="ctx")
    assert fragment in str(info.value)


def test_long_offending_text_is_truncated_in_messages() -> None:
    text = "x + " * 30 + "x.y"
    with pytest.raises(ExpressionError) as info:
        parse(text)
    message = str(info.value)
    assert "..." in message
    assert text not in message
    assert len(message) < 250


def test_unknown_names_from_a_callable_resolver() -> None:
    def strict(name: str) -> sp.Symbol:
        if name != "x":
            raise KeyError(name)
        return x

    def explaining(name: str) -> sp.Symbol:
        raise ExpressionError(f"no parameter {name!r} is declared")

    assert parse_expression("2*x", strict) == 2 * x
    with pytest.raises(ExpressionError, match=r"^f\.toml: unknown name 'q'"):
        parse_expression("x + q", strict, context="f.toml")
    with pytest.raises(ExpressionError, match=r"^f\.toml: no parameter 'q' is declared"):
        parse_expression("q", explaining, context="f.toml")


def test_numbers_in_the_mapping_are_made_exact() -> None:
    assert parse_expression("2*g", {"g": 0.5}) == 1
    assert parse_expression("g", {"g": 3}) == sp.Integer(3)
