"""Helpers shared by every eomgen command: options, loading, output, errors.

Every command's parser gets the same options from :func:`add_common`; a
command loads its system with :func:`load_system` (which applies ``--set``),
renders with :func:`render` and writes with :func:`emit`. :func:`guarded`
turns every expected failure (an :class:`~eomgen.errors.EomgenError`, an
unreadable file, malformed TOML) into one line ``eomgen: <message>`` on
stderr and exit code 2, never a traceback. Nothing heavy is imported at
module level, so ``eomgen --help`` stays fast.

Examples
--------
>>> import argparse
>>> p = argparse.ArgumentParser()
>>> add_common(p)
>>> a = p.parse_args(["--set", "k=5 N/mm", "--json"])
>>> a.set, a.format
(['k=5 N/mm'], 'json')
"""

from __future__ import annotations

import argparse
import functools
import os
import sys
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING

from eomgen.errors import EomgenError

if TYPE_CHECKING:  # pragma: no cover
    from eomgen.model import System

__all__ = [
    "FILE_HELP",
    "FORMATS",
    "UsageError",
    "add_common",
    "apply_settings",
    "emit",
    "fail",
    "guarded",
    "load_system",
    "render",
    "resolve_file",
]

#: The help of every command's FILE argument.
FILE_HELP = "a system file (TOML), or a problem of the library: 4.4, 4.9_car_suspension"

#: The output formats (``--format``).
FORMATS = ("latex", "markdown", "text", "json")


class UsageError(EomgenError, ValueError):
    """A command-line argument that cannot be used (a bad ``--set``, a clobbered input)."""


def add_common(
    parser: argparse.ArgumentParser, *, default_format: str = "text", parameters: bool = True
) -> None:
    """Add the options every command shares.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    default_format : str
        The command's default ``--format``.
    parameters : bool
        Whether the command reads a system whose parameters ``--set`` may change.

    Examples
    --------
    >>> p = argparse.ArgumentParser()
    >>> add_common(p, default_format="latex")
    >>> p.parse_args(["-o", "out.tex"]).format, p.parse_args([]).units
    ('latex', 'SI')
    """
    if parameters:
        parser.add_argument(
            "--set",
            action="append",
            default=[],
            metavar="NAME=VALUE[unit]",
            help="give parameter NAME a value, e.g. --set 'k=18000 lbf/in' (converted to SI "
            "for the parameter's role); repeatable",
        )
        parser.add_argument(
            "--units",
            choices=("SI", "US"),
            default="SI",
            help="units in which parameter values are shown (default SI)",
        )
    parser.add_argument(
        "--format",
        choices=FORMATS,
        default=default_format,
        help=f"output format (default {default_format})",
    )
    parser.add_argument(
        "--json", action="store_const", const="json", dest="format", help="same as --format json"
    )
    parser.add_argument(
        "-o",
        "--output-file",
        metavar="OUT",
        help="write to OUT (atomically) instead of standard output",
    )


def apply_settings(system: System, settings: list[str], *, context: str = "--set") -> System:
    """Return ``system`` with the ``NAME=VALUE[unit]`` settings applied to its parameters.

    The value is converted to SI with :func:`eomgen.model.units.to_si` for the
    role the parameter's unit shows (any unit when it is not known), and
    checked as a value in a system file is (:func:`eomgen.model.ranges.value_problem`),
    except that zero is accepted for a damping or a stiffness: ``--set c=0``
    neglects the damper. A mass or inertia of zero is refused (the node would
    become massless and the order change).

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))),
    ...               parameters=(eg.Parameter("k", unit="N/m"),))
    >>> apply_settings(s, ["k=2 N/mm"]).parameter("k").value
    2000.0
    """
    from eomgen.model import Parameter
    from eomgen.model.ranges import value_problem
    from eomgen.model.units import role_of, to_si

    params = list(system.parameters)
    known = {x.name for x in system.symbols} | {p.name for p in params}
    for item in settings:
        name, sep, given = item.partition("=")
        name, given = name.strip(), given.strip()
        if not sep or not name.isidentifier() or not given:
            msg = f"{context}: expected NAME=VALUE[unit], got {item!r}"
            raise UsageError(msg)
        if name not in known:
            names = ", ".join(sorted(known)) or "none"
            msg = (
                f"{context}: system '{system.name}' has no parameter '{name}' (parameters: {names})"
            )
            raise UsageError(msg)
        index = next((i for i, p in enumerate(params) if p.name == name), None)
        old = params[index] if index is not None else Parameter(name)
        role = role_of(old.unit) or "any"
        si = to_si(given, role, name=name, context=context)
        problem = value_problem(role, si.value, given, neglect=True)
        if problem:
            msg = f"{context}: parameter '{name}': {problem}"
            raise UsageError(msg)
        new = replace(old, value=si.value, given=given, unit=old.unit or si.unit)
        if index is None:
            params.append(new)
        else:
            params[index] = new
    return replace(system, parameters=tuple(params)) if settings else system


def resolve_file(name: str) -> str:
    """Return the path a command's FILE stands for: a file, or a problem of the library.

    An existing file wins; a bare name without a folder (``4.4``,
    ``4.9_car_suspension``, ``sdof.toml``) is looked up in the library
    (:mod:`eomgen.library`); anything else is returned as given, so loading it
    reports the unreadable file.

    Examples
    --------
    >>> import os
    >>> os.path.basename(resolve_file("4.9"))
    '4.9_car_suspension.toml'
    >>> resolve_file("no/such.toml")
    'no/such.toml'
    """
    if not name or os.path.exists(name) or os.sep in name or (os.altsep and os.altsep in name):
        return name  # an empty name is reported by the loader ("the file name is empty")
    from eomgen.library import problem_path

    return str(problem_path(name))


def load_system(args: argparse.Namespace) -> System:
    """Load ``args.file`` (a path or a library problem, see :func:`resolve_file`), apply ``args.set``.

    Examples
    --------
    >>> load_system(argparse.Namespace(file="no/such.toml", set=[]))
    Traceback (most recent call last):
      ...
    eomgen.errors.DeclarationError: no/such.toml: cannot read the file: No such file or directory
    >>> load_system(argparse.Namespace(file="4.4", set=[])).name
    'Hoisting mechanism'
    """
    from eomgen.cli.progress import stage
    from eomgen.model.declare import load

    stage("reading the system file")
    system = load(resolve_file(args.file))
    stage("working")
    return apply_settings(
        system, list(getattr(args, "set", []) or []), context=f"{args.file}: --set"
    )


def render(obj: object, args: argparse.Namespace, *, standalone: bool = False) -> str:
    """Render ``obj`` in ``args.format`` (the one format registry of the CLI).

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> print(render(eg.derive(s).eom, argparse.Namespace(format="text")).strip())
    m*x'' + k*x = 0
    """
    import json

    from eomgen import present

    units = getattr(args, "units", "SI")
    match args.format:
        case "json":
            return json.dumps(present.to_json(obj), indent=2, ensure_ascii=False) + "\n"
        case "latex":
            return present.to_latex(obj, standalone=standalone, units=units)
        case "markdown":
            return present.to_markdown(obj, units=units)
        case _:
            return present.to_text(obj, units=units)


def emit(text: str, args: argparse.Namespace) -> None:
    """Write the staged files of the command, then ``text`` to ``args.output_file`` or stdout.

    ``-o`` is written as every output file is (:mod:`eomgen.cli.files`): a
    temporary file beside it, renamed over it, so a reader never sees half a
    file; a device or pipe is written directly. Writing over the input file
    (``args.file``) is refused.

    Examples
    --------
    >>> emit("hello", argparse.Namespace(output_file=None))
    hello
    """
    from eomgen.cli import files

    if not text.endswith("\n"):
        text += "\n"
    if getattr(args, "output_file", None):
        files.stage(args, "output_file", text)
        files.commit(args)
        return
    files.commit(args)
    files.write_stdout(text)


def fail(message: str) -> int:
    """Print ``eomgen: <message>`` (one line) on stderr and return exit code 2.

    Examples
    --------
    >>> fail("a.toml: element 'k': bad")
    2
    """
    print("eomgen: " + " ".join(str(message).split()), file=sys.stderr)
    return 2


#: Exceptions that a numeric step raises on values it cannot work with; the CLI reports
#: them as bad input, naming the command and the values given.
_NUMERIC_FAILURES = (ArithmeticError, ValueError, TypeError, IndexError, RecursionError)


def _where(args: argparse.Namespace) -> str:
    where = getattr(args, "file", None)
    return where if isinstance(where, str) and where else ""


def _inputs(args: argparse.Namespace) -> list[str]:
    """The input files of the command (FILE, ``--data``): a message naming one needs no prefix."""
    from eomgen.cli.files import INPUTS

    return [p for p in (getattr(args, a, None) for a in INPUTS) if isinstance(p, str) and p]


def _settings(args: argparse.Namespace) -> str:
    given = [f"--set {s}" for s in getattr(args, "set", None) or []]
    return f" (with {', '.join(given)})" if given else ""


def _report(err: BaseException, args: argparse.Namespace) -> int:
    """Turn an exception into one line on stderr; return the exit code."""
    import tomllib

    where = _where(args)
    command = getattr(args, "command", None) or "eomgen"
    if isinstance(err, UsageError):  # names the option at fault itself
        return fail(str(err))
    if isinstance(err, EomgenError):
        message = " ".join(str(err).split())
        named = [p for p in _inputs(args) if message.startswith(f"{p}:")]
        if where and not named:
            message = f"{where}: {message}"  # every message names the file
        return fail(message)
    if isinstance(err, tomllib.TOMLDecodeError):
        return fail(f"{where}: malformed TOML: {err}")
    if isinstance(err, UnicodeDecodeError):
        return fail(f"{where}: not UTF-8 text ({err.reason})")
    if isinstance(err, OSError):
        return fail(f"{err.filename or where}: {err.strerror or err}")
    if isinstance(err, MemoryError):
        return fail(f"{where}: {command}: out of memory{_settings(args)}")
    detail = " ".join(str(err).split()) or type(err).__name__
    if isinstance(err, _NUMERIC_FAILURES):
        return fail(
            f"{where}: {command} cannot compute with these values{_settings(args)}: "
            f"{type(err).__name__}: {detail}"
        )
    fail(
        f"{where}: {command}: internal error {type(err).__name__}: {detail} "
        f"(a bug in eomgen; set {DEBUG}=1 to see the traceback)"
    )
    return 3


#: Set this environment variable to let unexpected exceptions show their traceback.
DEBUG = "EOMGEN_DEBUG"


def guarded(func: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    """Wrap a command so failures become one stderr line and an exit code, never a traceback.

    Before the command runs, every output file it was given is checked
    (:func:`eomgen.cli.files.check_outputs`). Bad input (an
    :class:`~eomgen.errors.EomgenError`, an unreadable file, malformed TOML, a
    value a numeric step cannot work with) exits with 2; an unexpected
    exception (a bug) with 3, its traceback shown only when ``EOMGEN_DEBUG``
    is set; a closed output pipe with 1. Warnings raised while the command
    runs are printed as ``eomgen: warning: ...`` lines when it succeeds.

    Examples
    --------
    >>> def command(args):
    ...     raise UsageError("no good")
    >>> guarded(command)(argparse.Namespace(file="a.toml"))
    2
    """
    import warnings

    from eomgen.cli import files
    from eomgen.cli.progress import Heartbeat
    from eomgen.cli.validate import check_arguments

    @functools.wraps(func)
    def run(args: argparse.Namespace) -> int:
        what = " ".join(x for x in (getattr(args, "command", None), _where(args)) if x)
        with warnings.catch_warnings(record=True) as caught, Heartbeat(what or "eomgen"):
            warnings.simplefilter("always")
            try:
                check_arguments(args)
                files.check_outputs(args)
                code = int(func(args) or 0)
                files.commit(args)
            except BrokenPipeError:
                _quiet_stdout()
                return 1
            except Exception as err:
                if os.environ.get(DEBUG):
                    raise
                return _report(err, args)
        for message in dict.fromkeys(" ".join(str(w.message).split()) for w in caught):
            print(f"eomgen: warning: {message}", file=sys.stderr)
        return code

    return run


def _quiet_stdout() -> None:
    """After a closed pipe (``eomgen ... | head``), stop Python's flush at exit from failing."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass
