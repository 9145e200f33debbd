"""Presentation: LaTeX, Markdown, text and JSON for every engine object.

Each engine object is first turned into a rendering-neutral document
(:func:`eomgen.present.document.document`), which each format renders; so the
formats show the same content. :func:`report` assembles the whole "derive"
document (system, kinematics, each method's steps, EOM, linear model, state
space, transfer functions) and :func:`transfer_report` the ``tf`` summary.
Nothing here computes physics: it calls the engine's public functions.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.present import report, to_markdown
>>> s = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
>>> "The Newton and Lagrange derivations agree." in to_markdown(report(s))
True
"""

from __future__ import annotations

from eomgen.present import checked as _checked  # noqa: F401 - registers the check renderers
from eomgen.present.document import document
from eomgen.present.json import to_json
from eomgen.present.latex import escape_text, to_latex
from eomgen.present.markdown import to_markdown
from eomgen.present.report import Report, TransferEntry, report
from eomgen.present.summary import Transfer, TransferReport, transfer_report
from eomgen.present.text import to_text

__all__ = [
    "Report",
    "Transfer",
    "TransferEntry",
    "TransferReport",
    "document",
    "escape_text",
    "report",
    "to_json",
    "to_latex",
    "to_markdown",
    "to_text",
    "transfer_report",
]
