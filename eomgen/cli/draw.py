"""The ``draw`` command: the schematic or free-body diagrams of a system file.

``eomgen draw FILE`` writes the schematic; ``--fbd NODE`` the free-body
diagram of one body of the Newton derivation, ``--all`` all of them side by
side. ``-o fig.svg|.png|.pdf`` chooses the format by its suffix (SVG to
standard output without ``-o``). SVG needs neither TeX nor matplotlib; PNG and
PDF are converted by cairosvg (``pip install 'eomgen[draw]'``).

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="eomgen")
>>> register(parser.add_subparsers(dest="command"))
>>> parser.parse_args(["draw", "a.toml", "--fbd", "x", "-o", "x.png"]).fbd
'x'
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from typing import Any

from eomgen.cli.common import UsageError, _same_file, load_system

__all__ = ["draw_command", "register"]

FORMATS = ("svg", "png", "pdf")


def _write(data: bytes, out: str, source: str) -> None:
    """Write ``data`` to ``out`` atomically (a temporary file moved over it)."""
    if os.path.exists(out) and _same_file(out, source):
        msg = f"{out}: refusing to overwrite the input file"
        raise UsageError(msg)
    directory = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(directory):
        msg = f"{out}: no such directory '{directory}'"
        raise UsageError(msg)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{os.path.basename(out)}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def draw_command(args: argparse.Namespace) -> int:
    """Run ``eomgen draw`` (see ``eomgen draw --help``); return the exit code.

    Examples
    --------
    >>> draw_command(argparse.Namespace(file="a.toml", output_file="fig.gif", fbd=None, all=False, set=[]))
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: fig.gif: a drawing is written as .svg, .png or .pdf
    """
    out = args.output_file
    fmt = "svg"
    if out:
        fmt = os.path.splitext(out)[1].lower().lstrip(".")
        if fmt not in FORMATS:
            msg = f"{out}: a drawing is written as .svg, .png or .pdf"
            raise UsageError(msg)
    from eomgen.present.draw import draw

    system = load_system(args)
    if args.fbd or args.all:
        from eomgen.derivation import derive, newton

        d = derive(system, method=newton)
        bodies = [st.body for st in d.steps if st.kind == "fbd"]
        if args.fbd and args.fbd not in bodies:
            msg = f"{args.file}: no body '{args.fbd}' to draw (bodies: {', '.join(bodies)})"
            raise UsageError(msg)
        picture = draw(d, body=args.fbd or None)
    else:
        picture = draw(system)
    data = picture.to_bytes(fmt)
    if not out:
        sys.stdout.write(data.decode("utf-8"))
        sys.stdout.flush()
        return 0
    _write(data, out, args.file)
    return 0


def register(subparsers: Any) -> None:  # argparse's _SubParsersAction is private
    """Add ``draw`` to the ``eomgen`` command line."""
    p = subparsers.add_parser(
        "draw",
        help="draw the schematic or the free-body diagrams (SVG, PNG, PDF)",
        description="Draw a system file's schematic, or the free-body diagrams of its Newton "
        "derivation (--fbd NODE for one body, --all for every body). The format follows the "
        "suffix of -o (.svg, .png, .pdf); without -o the SVG goes to standard output.",
    )
    p.add_argument("file", metavar="FILE", help="a system file (TOML)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--fbd", metavar="NODE", help="the free-body diagram of body NODE")
    which.add_argument("--all", action="store_true", help="every free-body diagram")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE[unit]",
        help="give parameter NAME a value (radii and arms are drawn to scale when known)",
    )
    p.add_argument("-o", "--output-file", metavar="OUT", help="write to OUT (.svg, .png or .pdf)")
    p.set_defaults(func=draw_command)
