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
import tempfile
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING

from eomgen.errors import EomgenError

if TYPE_CHECKING:  # pragma: no cover
    import sympy as sp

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
    "values",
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


def _role(unit: str) -> str:
    from eomgen.model.units import ROLES

    for role, si in ROLES.items():
        if unit and si == unit and role != "any":
            return role
    return "any"


def apply_settings(system: System, settings: list[str], *, context: str = "--set") -> System:
    """Return ``system`` with the ``NAME=VALUE[unit]`` settings applied to its parameters.

    The value is converted to SI with :func:`eomgen.model.units.to_si` for the
    role the parameter's unit shows (any unit when it is not known).

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))),
    ...               parameters=(eg.Parameter("k", unit="N/m"),))
    >>> apply_settings(s, ["k=2 N/mm"]).parameter("k").value
    2000.0
    """
    from eomgen.model import Parameter
    from eomgen.model.units import to_si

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
        si = to_si(given, _role(old.unit), name=name, context=context)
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
    if os.path.exists(name) or os.sep in name or (os.altsep and os.altsep in name):
        return name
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
    from eomgen.model.declare import load

    system = load(resolve_file(args.file))
    return apply_settings(
        system, list(getattr(args, "set", []) or []), context=f"{args.file}: --set"
    )


def values(system: System) -> dict[sp.Symbol, float]:
    """Return the known parameter values (SI), keyed by the symbols the system uses.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))),
    ...               parameters=(eg.Parameter("m", value=2.0),))
    >>> values(s)
    {m: 2.0}
    """
    by_name = {x.name: x for x in system.symbols}
    return {
        by_name.get(p.name, p.symbol): p.value for p in system.parameters if p.value is not None
    }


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


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.realpath(a) == os.path.realpath(b)


def emit(text: str, args: argparse.Namespace) -> None:
    """Write ``text`` to ``args.output_file`` atomically, or to standard output.

    The file is written to a temporary file in the same directory, then moved
    over the target with :func:`os.replace`, so a reader never sees half a
    file. Writing over the input file (``args.file``) is refused.

    Examples
    --------
    >>> emit("hello", argparse.Namespace(output_file=None))
    hello
    """
    if not text.endswith("\n"):
        text += "\n"
    out = getattr(args, "output_file", None)
    if not out:
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    source = getattr(args, "file", None)
    if source and _same_file(out, source):
        msg = f"{out}: refusing to overwrite the input file"
        raise UsageError(msg)
    directory = os.path.dirname(os.path.abspath(out))
    mode = os.stat(out).st_mode & 0o777 if os.path.exists(out) else 0o666 & ~_umask()
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{os.path.basename(out)}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(tmp, mode)
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def fail(message: str) -> int:
    """Print ``eomgen: <message>`` (one line) on stderr and return exit code 2.

    Examples
    --------
    >>> fail("a.toml: element 'k': bad")
    2
    """
    print("eomgen: " + " ".join(str(message).split()), file=sys.stderr)
    return 2


def guarded(func: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    """Wrap a command so expected failures become one stderr line and exit code 2.

    Examples
    --------
    >>> def command(args):
    ...     raise UsageError("no good")
    >>> guarded(command)(argparse.Namespace(file="a.toml"))
    2
    """
    import tomllib

    @functools.wraps(func)
    def run(args: argparse.Namespace) -> int:
        try:
            return int(func(args) or 0)
        except EomgenError as err:
            where = getattr(args, "file", None)
            message = " ".join(str(err).split())
            if where and not message.startswith(f"{where}:"):
                message = f"{where}: {message}"  # every message names the file
            return fail(message)
        except tomllib.TOMLDecodeError as err:
            return fail(f"{getattr(args, 'file', '')}: malformed TOML: {err}")
        except BrokenPipeError:
            _quiet_stdout()
            return 1
        except OSError as err:
            where = err.filename or getattr(args, "file", "")
            return fail(f"{where}: {err.strerror or err}")
        except UnicodeDecodeError as err:
            return fail(f"{getattr(args, 'file', '')}: not UTF-8 text ({err.reason})")

    return run


def _quiet_stdout() -> None:
    """After a closed pipe (``eomgen ... | head``), stop Python's flush at exit from failing."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass
