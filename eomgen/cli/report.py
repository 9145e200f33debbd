"""The ``report`` command: one self-contained HTML page of a system, to hand out.

``eomgen report FILE -o report.html`` writes the page of
:func:`eomgen.present.page.report_page`: the description and parameters, both
derivations with collapsible steps, the EOM, order, state space, transfer
functions, poles, ωn, ζ, and the step and Bode plots (inline SVG, MathML, no
network). Without ``-o`` the page goes to standard output.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="eomgen")
>>> register(parser.add_subparsers(dest="command"))
>>> parser.parse_args(["report", "4.9", "-o", "r.html"]).output_file
'r.html'
"""

from __future__ import annotations

import argparse
from typing import Any

from eomgen.cli.common import FILE_HELP, emit, load_system
from eomgen.cli.symbolic import METHODS

__all__ = ["register", "report_command"]


def report_command(args: argparse.Namespace) -> int:
    """Run ``eomgen report`` (see ``eomgen report --help``); return the exit code.

    Examples
    --------
    >>> report_command(argparse.Namespace(file="no/such.toml", set=[]))
    Traceback (most recent call last):
      ...
    eomgen.errors.DeclarationError: no/such.toml: cannot read the file: No such file or directory
    """
    import eomgen.derivation as derivation
    from eomgen.present.page import report_page

    system = load_system(args)
    methods = [getattr(derivation, name) for name in METHODS[args.method]]
    emit(report_page(system, methods, units=args.units), args)
    return 0


def register(subparsers: Any) -> None:  # argparse's _SubParsersAction is private
    """Add ``report`` to the ``eomgen`` command line.

    Examples
    --------
    >>> parser = argparse.ArgumentParser(prog="eomgen")
    >>> register(parser.add_subparsers(dest="command"))
    >>> parser.parse_args(["report", "a.toml"]).method
    'both'
    """
    p = subparsers.add_parser(
        "report",
        help="write a self-contained HTML page of a system (derivations, plots)",
        description="Write one self-contained HTML page (inline style, MathML, SVG plots; "
        "no network needed to view it) with the system's description and parameters, the "
        "derivation by each method (steps collapsible), the EOM, order, state space, "
        "transfer functions, poles, natural frequencies, damping ratios, and the step and "
        "Bode plot of each transfer function.",
    )
    p.add_argument("file", metavar="FILE", help=FILE_HELP)
    p.add_argument(
        "--method", choices=tuple(METHODS), default="both", help="derivation method (default both)"
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE[unit]",
        help="give parameter NAME a value, e.g. --set 'k=18000 lbf/in'; repeatable",
    )
    p.add_argument("--units", choices=("SI", "US"), default="SI", help="units of the values shown")
    p.add_argument("-o", "--output-file", metavar="OUT", help="write the page to OUT (atomically)")
    p.set_defaults(func=report_command)
