"""The symbolic commands: ``derive``, ``tf`` and ``list``.

``derive FILE`` prints the whole derivation (the system, its kinematics, the
Newton and/or Lagrange steps, the EOM, the linear model, the state space and
the transfer functions); ``tf FILE`` prints transfer functions with their
poles, zeros and DC gain, with numbers when every parameter has a value;
``list [DIR]`` lists the system files of a directory. The engine is imported
when a command runs, not when the parser is built.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="eomgen")
>>> register(parser.add_subparsers(dest="command"))
>>> parser.parse_args(["derive", "a.toml", "--method", "newton"]).method
'newton'
"""

from __future__ import annotations

import argparse
import os
from typing import Any

from eomgen.cli.common import (
    FILE_HELP,
    UsageError,
    add_common,
    emit,
    fail,
    load_system,
    render,
)
from eomgen.errors import EomgenError

__all__ = ["register"]

#: ``--method`` choices and the derivation functions they stand for (resolved lazily).
METHODS = {"newton": ("newton",), "lagrange": ("lagrange",), "both": ("newton", "lagrange")}


def derive_command(args: argparse.Namespace) -> int:
    """Run ``eomgen derive`` (see ``eomgen derive --help``); return the exit code.

    Examples
    --------
    >>> args = argparse.Namespace(file="x.toml", standalone=True, format="text")
    >>> derive_command(args)
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: --standalone needs --format latex
    """
    if args.standalone and args.format != "latex":
        msg = "--standalone needs --format latex"
        raise UsageError(msg)
    import eomgen.derivation as derivation
    from eomgen.cli.progress import stage
    from eomgen.present import report

    system = load_system(args)
    methods = [getattr(derivation, name) for name in METHODS[args.method]]
    stage("deriving the equations")
    derived = report(system, methods)
    stage("writing the document")
    emit(render(derived, args, standalone=args.standalone), args)
    return 0


def tf_command(args: argparse.Namespace) -> int:
    """Run ``eomgen tf`` (see ``eomgen tf --help``); return the exit code.

    Examples
    --------
    >>> tf_command(argparse.Namespace(file="no/such.toml", set=[]))
    Traceback (most recent call last):
      ...
    eomgen.errors.DeclarationError: no/such.toml: cannot read the file: No such file or directory
    """
    from eomgen.present import transfer_report

    system = load_system(args)
    rep = transfer_report(system, args.input or None, args.output or None, values=system.values())
    emit(render(rep, args), args)
    return 0


def _list_text(title: str, entries: list[Any], *, by_key: bool) -> str:
    """The ``list`` text: one system per entry, fitted to an 80-column terminal."""
    import textwrap

    width = 80
    labels = [e.key if by_key else e.file for e in entries]
    pad = min(max((len(x) for x in labels), default=0) + 2, 34)
    lines = [title, ""]
    for label, e in zip(labels, entries, strict=True):
        name = e.name + (f" (problem {e.source})" if e.source and by_key else "")
        head = label.ljust(pad) if len(label) < pad else label + "\n" + " " * pad
        body = textwrap.wrap(name, width - pad) + textwrap.wrap(e.description, width - pad)
        first, *rest = body or [""]
        lines.append(head + first)
        lines += [" " * pad + x for x in rest]
    return "\n".join(lines)


def list_command(args: argparse.Namespace) -> int:
    """Run ``eomgen list``: the library's problems, or the ``*.toml`` files of ``DIR``.

    The text and JSON output import no sympy, so the command is fast.

    Examples
    --------
    >>> list_command(argparse.Namespace(directory="no/such/dir"))
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: no/such/dir: not a directory
    """
    import tomllib

    from eomgen.library import entries as files
    from eomgen.library import read_entry

    folder = args.directory
    if folder is not None and not os.path.isdir(folder):
        msg = f"{folder}: not a directory"
        raise UsageError(msg)
    found, status = [], 0
    for path in files(folder):
        try:
            found.append(read_entry(path))
        except tomllib.TOMLDecodeError as err:
            status = fail(f"{path}: malformed TOML: {err}")
        except EomgenError as err:  # not a regular file, too large, not UTF-8
            status = fail(str(err))
        except (OSError, UnicodeDecodeError) as err:
            status = fail(f"{path}: cannot read the file: {err}")
        except (RecursionError, ValueError):
            status = fail(f"{path}: malformed TOML: nested too deeply or a number too long")
    title = (
        'Problems in the eomgen library (eomgen derive 4.4, eg.problem("4.4"))'
        if folder is None
        else f"Systems in {folder}"
    )
    if args.format == "json":
        import json

        data = [
            {
                "key": e.key,
                "file": e.file,
                "name": e.name,
                "source": e.source,
                "description": e.description,
            }
            for e in found
        ]
        emit(json.dumps(data, indent=2, ensure_ascii=False), args)
        return status
    if args.format == "text":
        emit(_list_text(title, found, by_key=folder is None), args)
        return status
    from eomgen.present.blocks import Document, Table, line

    rows = tuple(
        (
            line(e.key if folder is None else e.file),
            line(e.name),
            line(e.source),
            line(e.description),
        )
        for e in found
    )
    table = Table(("File", "Name", "Source", "Description"), rows, wrap=(3,))
    emit(render(Document(title, (table,)), args), args)
    return status


def register(subparsers: Any) -> None:  # argparse's _SubParsersAction is private
    """Add ``derive``, ``tf`` and ``list`` to the ``eomgen`` command line.

    Examples
    --------
    >>> parser = argparse.ArgumentParser(prog="eomgen")
    >>> register(parser.add_subparsers(dest="command"))
    >>> parser.parse_args(["list"]).directory is None
    True
    """
    p = subparsers.add_parser(
        "derive",
        help="derive the equations of motion step by step",
        description="Derive the equations of motion of a system file and print the whole "
        "derivation: the system, kinematics, free-body diagrams and/or Lagrange's "
        "equations, the EOM, linear model, state space and transfer functions.",
    )
    p.add_argument("file", metavar="FILE", help=FILE_HELP)
    p.add_argument(
        "--method",
        choices=tuple(METHODS),
        default="both",
        help="derivation method (default both, which also checks that they agree)",
    )
    p.add_argument(
        "--standalone",
        action="store_true",
        help="print a complete LaTeX document that compiles with pdflatex",
    )
    add_common(p, default_format="latex")
    p.set_defaults(func=derive_command)

    p = subparsers.add_parser(
        "tf",
        help="transfer functions, poles, zeros and DC gain",
        description="Print the transfer function from an input to an output, symbolic and, "
        "when every parameter has a value, numeric, with its poles, zeros and DC gain.",
    )
    p.add_argument("file", metavar="FILE", help=FILE_HELP)
    p.add_argument(
        "--input",
        action="append",
        metavar="NAME",
        help="input (force, torque or motion) name; repeatable (default: every input)",
    )
    p.add_argument(
        "--output",
        action="append",
        metavar="SPEC",
        help="output: a coordinate, 'velocity(x)', 'acceleration(x)', 'x2 - x1', "
        "'force(k1)', 'reaction()'; repeatable (default: the system's outputs)",
    )
    add_common(p)
    p.set_defaults(func=tf_command)

    p = subparsers.add_parser(
        "list",
        help="list the problems of the library (or the system files of a directory)",
        description="List the problems that ship with eomgen (their keys are what "
        "'eomgen derive 4.4' and eg.problem('4.4') accept), or, given DIR, every DIR/*.toml, "
        "with its name, source and the first sentence of its description.",
    )
    p.add_argument(
        "directory",
        metavar="DIR",
        nargs="?",
        default=None,
        help="a directory of system files (default: the library)",
    )
    add_common(p, parameters=False)
    p.set_defaults(func=list_command)
