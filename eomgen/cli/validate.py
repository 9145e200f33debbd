"""Validation at the edge of the command line: one-line usage errors, times and input tables.

:class:`Parser` is the ``eomgen`` argument parser: a usage error is one
line ``eomgen: COMMAND: problem (see 'eomgen COMMAND --help')`` and exit
code 2, not argparse's usage block. :func:`time_value` is the ``type`` of
every option that is a duration (``--t-final``): a finite number of seconds
above zero, with a unit if wanted (``"500 ms"``). :func:`piecewise` reads a
piecewise input ``"0:0.5, 3:0"`` (time:value pairs), refusing times that
are not finite, negative or out of order. Nothing heavy is imported here.

Examples
--------
>>> time_value("2.5")
2.5
>>> time_value("-1")
Traceback (most recent call last):
  ...
argparse.ArgumentTypeError: must be a finite time above 0 s, got '-1'
"""

from __future__ import annotations

import argparse
import ast
import math
import sys
from collections.abc import Callable
from typing import NoReturn

from eomgen.cli.common import UsageError

__all__ = [
    "LONGEST_TIME",
    "Parser",
    "check_arguments",
    "check_output_spec",
    "one_line",
    "piecewise",
    "time_value",
]

#: The longest simulated or plotted time accepted, in seconds (about 32 years).
LONGEST_TIME = 1e9


def one_line(text: str) -> str:
    """Return ``text`` with every run of white space (newlines too) made one space.

    Examples
    --------
    >>> one_line("a\\n  b")
    'a b'
    """
    return " ".join(str(text).split())


class Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr and exit code 2.

    Examples
    --------
    >>> p = Parser(prog="eomgen step")
    >>> _ = p.add_argument("--t-final", type=time_value)
    >>> try:
    ...     p.parse_args(["--t-final", "nan"])
    ... except SystemExit as stop:
    ...     print(stop.code)
    2
    """

    def error(self, message: str) -> NoReturn:
        command = self.prog.removeprefix("eomgen").strip()
        where = f"{command}: " if command else ""
        hint = f"see '{self.prog} --help'"
        self.exit(2, f"eomgen: {where}{one_line(message)} ({hint})\n")

    def exit(self, status: int = 0, message: str | None = None) -> NoReturn:
        if message:
            sys.stderr.write(message)
        raise SystemExit(status)


def _seconds(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        pass
    from eomgen.errors import UnitError
    from eomgen.model.units import to_si

    try:
        return to_si(text, "time").value
    except UnitError:
        return math.nan


def time_value(text: str) -> float:
    """Read a duration: a finite number of seconds above 0, or a time with a unit.

    Parameters
    ----------
    text : str
        ``"3"``, ``"0.5"`` or ``"500 ms"``.

    Returns
    -------
    float
        The time in seconds.

    Raises
    ------
    argparse.ArgumentTypeError
        If the text is not a time, not finite, not above zero, or above
        :data:`LONGEST_TIME`.

    Examples
    --------
    >>> time_value("500 ms")
    0.5
    >>> time_value("inf")
    Traceback (most recent call last):
      ...
    argparse.ArgumentTypeError: must be a finite time above 0 s, got 'inf'
    """
    value = _seconds(text.strip())
    if not math.isfinite(value) or value <= 0:
        msg = f"must be a finite time above 0 s, got {text!r}"
        raise argparse.ArgumentTypeError(msg)
    if value > LONGEST_TIME:
        msg = f"must be at most {LONGEST_TIME:g} s, got {text!r}"
        raise argparse.ArgumentTypeError(msg)
    return value


def piecewise(text: str, option: str, value: Callable[[str], float]) -> list[tuple[float, float]]:
    """Read ``"t0:v0, t1:v1, ..."``: times in s (finite, from 0, increasing) and values.

    Parameters
    ----------
    text : str
        The pairs, separated by commas.
    option : str
        The option and input, for messages (``"--input tau"``).
    value : callable
        Converts one value (with its unit) to SI.

    Raises
    ------
    UsageError
        Naming the option and the pair at fault.

    Examples
    --------
    >>> piecewise("0:1, 2:0", "--input F", float)
    [(0.0, 1.0), (2.0, 0.0)]
    >>> piecewise("0:1, 2:0, 1:5", "--input F", float)
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: --input F: times must increase, but '1:5' comes after time 2
    """
    out: list[tuple[float, float]] = []
    for piece in text.split(","):
        when, sep, what = piece.partition(":")
        if not sep or not when.strip() or not what.strip():
            msg = f"{option}: expected TIME:VALUE pairs separated by commas, got {piece.strip()!r}"
            raise UsageError(msg)
        try:
            t = float(when)
        except ValueError:
            t = math.nan
        if not math.isfinite(t) or t < 0:
            msg = f"{option}: the time {when.strip()!r} in {piece.strip()!r} must be a finite number of seconds >= 0"
            raise UsageError(msg)
        if out and t <= out[-1][0]:
            msg = f"{option}: times must increase, but {piece.strip()!r} comes after time {out[-1][0]:g}"
            raise UsageError(msg)
        out.append((t, value(what.strip())))
    return out


def check_output_spec(spec: str, option: str = "--output") -> None:
    """Refuse an output whose numeric factors are not finite or out of range (``1e400*x``).

    Anything else about the output (its names, its form) is left to the
    engine, which knows the system.

    Raises
    ------
    UsageError
        Naming the option, the output and the factor.

    Examples
    --------
    >>> check_output_spec("2*x - 0.5*y")
    >>> check_output_spec("1e400*x")
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: --output '1e400*x': the factor '1e400' is not a finite number
    """
    from eomgen.model.ranges import LARGEST, SMALLEST

    if not isinstance(spec, str) or len(spec) > 1000:
        return  # the engine names it
    try:
        tree = ast.parse(spec.strip(), mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, int | float):
            shown = ast.get_source_segment(spec.strip(), node) or repr(node.value)
            try:
                value = abs(float(node.value))
            except OverflowError:
                value = math.inf
            if not math.isfinite(value):
                msg = f"{option} {spec!r}: the factor {shown!r} is not a finite number"
                raise UsageError(msg)
            if value and not SMALLEST <= value <= LARGEST:
                msg = (
                    f"{option} {spec!r}: the factor {shown!r} is outside the range eomgen "
                    f"computes with ({SMALLEST:g} to {LARGEST:g})"
                )
                raise UsageError(msg)


def check_arguments(args: argparse.Namespace) -> None:
    """Check the arguments every command shares the meaning of, before it runs.

    Today: each ``--output`` (a string or a list of them) with
    :func:`check_output_spec`.

    Examples
    --------
    >>> check_arguments(argparse.Namespace(output=["x", "2*x"]))
    """
    given = getattr(args, "output", None)
    for spec in [given] if isinstance(given, str) else given or []:
        check_output_spec(spec)
