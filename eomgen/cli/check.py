"""The ``check`` command: say what is wrong in an answer, element by element.

``eomgen check FILE --eom "m*x'' + c*x' + k*x = F"`` (repeat ``--eom`` per
equation), ``--tf "X(s)/F(s) = ..." [--input F --output x]`` or
``--mck M=... C=... K=...``; or ``--batch answers.csv`` for a class: a CSV
with a column ``answer`` (equations separated by ``;``), optional columns
``id``, ``kind`` (``eom``, ``tf`` or ``mck``), ``input`` and ``output``, gives
one diagnosis per row as CSV (``--format text``) or JSON. The exit code is 0
when the command ran (whatever the verdict), 2 for a bad file or answer text,
which is reported on one line and never evaluated.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="eomgen")
>>> register(parser.add_subparsers(dest="command"))
>>> parser.parse_args(["check", "a.toml", "--eom", "m*x'' = F"]).eom
["m*x'' = F"]
"""

from __future__ import annotations

import argparse
from typing import Any

from eomgen.cli.common import UsageError, add_common, emit, load_system, render

__all__ = ["register"]

#: Most rows a batch file may hold.
MAX_BATCH = 5000


def _mck(items: list[str]) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or name not in ("M", "C", "K"):
            msg = f"--mck: expected M=..., C=... or K=..., got {item!r}"
            raise UsageError(msg)
        out[name] = value
    return out


def _answer(args: argparse.Namespace) -> Any:
    given = [x for x in (args.eom, args.tf, args.mck) if x]
    if len(given) != 1:
        msg = "give exactly one of --eom, --tf, --mck or --batch"
        raise UsageError(msg)
    if args.mck:
        return _mck(args.mck)
    if args.tf:
        return args.tf
    return list(args.eom)


def check_command(args: argparse.Namespace) -> int:
    """Run ``eomgen check`` (see ``eomgen check --help``); return the exit code.

    Examples
    --------
    >>> check_command(argparse.Namespace(file="x.toml", eom=None, tf=None, mck=None, batch=None))
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: give exactly one of --eom, --tf, --mck or --batch
    """
    if args.batch:
        if args.eom or args.tf or args.mck:
            msg = "--batch cannot be combined with --eom, --tf or --mck"
            raise UsageError(msg)
        return _batch(args)
    answer = _answer(args)
    from eomgen.checking import check

    system = load_system(args)
    result = check(answer, system, input=args.input, output=args.output_name)
    emit(render(result, args), args)
    return 0


def _batch(args: argparse.Namespace) -> int:
    import csv
    import io
    import json

    from eomgen.checking import check
    from eomgen.errors import EomgenError
    from eomgen.present.checked import result_json

    system = load_system(args)
    with open(args.batch, encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    if len(rows) > MAX_BATCH:
        msg = f"{args.batch}: more than {MAX_BATCH} answers"
        raise UsageError(msg)
    if rows and "answer" not in rows[0]:
        msg = f"{args.batch}: no 'answer' column"
        raise UsageError(msg)
    out: list[dict[str, Any]] = []
    for i, row in enumerate(rows, 1):
        ident = row.get("id") or str(i)
        kind = (row.get("kind") or "eom").strip().lower()
        text = row.get("answer") or ""
        try:
            if kind == "mck":
                answer: Any = _mck(text.split(";"))
            elif kind == "tf":
                answer = text
            elif kind == "eom":
                answer = [p for p in text.split(";") if p.strip()]
            else:
                msg = f"unknown kind {kind!r} (eom, tf or mck)"
                raise UsageError(msg)
            res = check(
                answer, system, input=row.get("input") or None, output=row.get("output") or None
            )
            entry = {"id": ident, **result_json(res)}
        except EomgenError as err:
            entry = {
                "id": ident,
                "answer": [text],
                "verdict": "unreadable",
                "correct": False,
                "error": " ".join(str(err).split()),
                "findings": [],
            }
        out.append(entry)
    if args.format == "json":
        emit(json.dumps(out, indent=2, ensure_ascii=False), args)
        return 0
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["id", "verdict", "elements", "findings"])
    for e in out:
        names = sorted({n for f in e["findings"] for n in f["elements"]})
        messages = [f["message"] for f in e["findings"]] or ([e["error"]] if "error" in e else [])
        writer.writerow([e["id"], e["verdict"], " ".join(names), " | ".join(messages)])
    emit(buffer.getvalue(), args)
    return 0


def register(subparsers: Any) -> None:  # argparse's _SubParsersAction is private
    """Add ``check`` to the ``eomgen`` command line.

    Examples
    --------
    >>> parser = argparse.ArgumentParser(prog="eomgen")
    >>> register(parser.add_subparsers(dest="command"))
    >>> parser.parse_args(["check", "a.toml", "--mck", "M=m", "K=k"]).mck
    ['M=m', 'K=k']
    """
    p = subparsers.add_parser(
        "check",
        help="check an answer and say which element's term is wrong",
        description="Check equations of motion, a transfer function or M, C, K matrices "
        "written by a student against a system file, and say what is wrong, element by "
        "element. Answers are parsed by a whitelist parser (never evaluated).",
    )
    p.add_argument("file", metavar="FILE", help="a system file (TOML)")
    p.add_argument(
        "--eom",
        action="append",
        metavar="EQ",
        help="one equation of motion, e.g. \"m*x'' + c*x' + k*x = F\"; repeat per equation",
    )
    p.add_argument(
        "--tf", metavar="TF", help='a transfer function, e.g. "X(s)/F(s) = 1/(m*s^2 + k)"'
    )
    p.add_argument("--input", metavar="NAME", help="the transfer function's input")
    p.add_argument(
        "--output", dest="output_name", metavar="NAME", help="the transfer function's output"
    )
    p.add_argument(
        "--mck",
        nargs="+",
        metavar="X=MATRIX",
        help='matrices, e.g. M="[[m1,0],[0,m2]]" K="k1+k2,-k2;-k2,k2"',
    )
    p.add_argument(
        "--batch", metavar="CSV", help="check every answer of a CSV file (column 'answer')"
    )
    add_common(p)
    p.set_defaults(func=check_command)
