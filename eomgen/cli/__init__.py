"""The ``eomgen`` command line: ``eomgen derive | tf | list ...`` (and numeric commands).

Each command module exposes ``register(subparsers)``, which adds its
subcommands with ``set_defaults(func=...)``; ``func(args) -> int`` is the
exit code. :func:`main` builds the parser from :mod:`eomgen.cli.symbolic`
and, when they are installed, ``eomgen.cli.numeric`` and
``eomgen.cli.identify``. Building the parser imports no engine code, so
``eomgen --help`` is fast. Exit codes: 0 success, 2 bad input or usage (one
line on stderr, no traceback), 1 when the output pipe was closed, 3 an
internal error, 130 interrupted. ``docs/cli.md`` lists what the command line
promises about errors and files.

Examples
--------
>>> main(["--version"])  # doctest: +ELLIPSIS
eomgen ...
0
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from eomgen.cli import check, symbolic
from eomgen.cli.common import guarded
from eomgen.cli.validate import Parser, one_line

__all__ = ["build_parser", "main"]

#: Optional command modules, registered when importable.
OPTIONAL = (
    "eomgen.cli.numeric",
    "eomgen.cli.identify",
    "eomgen.cli.draw",
    "eomgen.cli.report",
    "eomgen.cli.study",
)


def build_parser() -> argparse.ArgumentParser:
    """Return the ``eomgen`` argument parser with every available command.

    Examples
    --------
    >>> build_parser().parse_args(["tf", "a.toml", "--input", "F"]).input
    ['F']
    """
    from eomgen import __version__

    parser = Parser(
        prog="eomgen",
        description="Derive equations of motion of lumped mechanical systems step by step, "
        "and answer questions about them.",
        epilog="Run 'eomgen COMMAND --help' for a command's options.",
    )
    parser.add_argument("--version", action="version", version=f"eomgen {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    symbolic.register(sub)
    check.register(sub)
    for name in OPTIONAL:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as err:
            if err.name != name:  # the module exists but is broken: show it
                raise
            continue
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        0 on success, 2 on bad input or usage, 1 if the output pipe closed.

    Examples
    --------
    >>> main(["derive", "no/such.toml"])
    2
    """
    parser = build_parser()
    try:
        args, extra = parser.parse_known_args(argv)
    except SystemExit as stop:  # --help, --version, usage errors (one line, see Parser)
        return stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 2)
    if extra:
        command = getattr(args, "command", None)
        where = f"{command}: " if command else ""
        shown = one_line(" ".join(extra))
        hint = f"eomgen {command} --help" if command else "eomgen --help"
        print(f"eomgen: {where}unrecognized arguments: {shown} (see '{hint}')", file=sys.stderr)
        return 2
    try:
        return guarded(args.func)(args)
    except KeyboardInterrupt:
        print("eomgen: interrupted", file=sys.stderr)
        return 130
