"""Presentation of a checked answer: the verdict, the notes and the findings, in every format.

A :class:`~eomgen.checking.CheckResult` becomes a document (a heading, the
verdict, the normalizations applied, the findings as a list with their
expected terms typeset, the expected equations), which LaTeX, Markdown and
text render; :func:`result_json` gives the flat dict autograders read.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.present import to_text
>>> r = eg.check("m*x'' + k*x = F", eg.load("systems/sdof.toml"))
>>> "Verdict: incorrect." in to_text(r)
True
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from eomgen.checking.result import CheckResult, Finding, message_text
from eomgen.notation import latex, text
from eomgen.present.blocks import Block, Document, Equations, Heading, Items, Paragraph, Row, line
from eomgen.present.document import document
from eomgen.present.json import to_json

__all__ = ["result_json"]


def _parts(parts: tuple) -> tuple:  # type: ignore[type-arg]
    return line(*parts)


@document.register
def _(r: CheckResult, *, units: str = "SI") -> Document:
    blocks: list[Block] = [Heading(1, line(f"Checking an answer for {r.system}"))]
    blocks.append(Paragraph(line(f"Verdict: {r.verdict}.")))
    if r.notes:
        blocks.append(Paragraph(line("Normalized:")))
        blocks.append(Items(tuple(_parts(n) for n in r.notes)))
    if r.findings:
        blocks.append(Paragraph(line("Findings:")))
        blocks.append(Items(tuple(_parts(f.parts) for f in r.findings)))
    if r.alternatives:
        blocks.append(Paragraph(line("The same answer also reads as:")))
        blocks.append(Items(tuple(_parts(f.parts) for f in r.alternatives)))
    if r.expected and r.verdict != "correct":
        rows = tuple(Row(e.lhs, e.rhs) for e in r.expected if isinstance(e, sp.Eq))
        if rows:
            blocks.append(Paragraph(line("Expected:")))
            blocks.append(Equations(rows))
    return Document(f"Check: {r.system}", tuple(blocks))


def _expr(x: sp.Basic | None) -> dict[str, str] | None:
    return None if x is None else {"text": text(x), "latex": latex(x)}


def _finding(f: Finding) -> dict[str, Any]:
    return {
        "kind": f.kind,
        "message": f.text,
        "equation": f.equation,
        "element": f.element,
        "elements": list(f.names),
        "expected": _expr(f.expected),
        "found": _expr(f.found),
    }


def result_json(r: CheckResult) -> dict[str, Any]:
    """Return a check result as a JSON-compatible dict (for autograders).

    Examples
    --------
    >>> import eomgen as eg
    >>> d = result_json(eg.check("m*x'' + c*x' + k*x = F", eg.load("systems/sdof.toml")))
    >>> d["verdict"], d["correct"], d["findings"]
    ('correct', True, [])
    """
    return {
        "system": r.system,
        "kind": r.kind,
        "answer": list(r.answer),
        "verdict": str(r.verdict),
        "correct": r.correct,
        "notes": [message_text(n) for n in r.notes],
        "findings": [_finding(f) for f in r.findings],
        "alternatives": [_finding(f) for f in r.alternatives],
        "expected": [_expr(e) for e in r.expected],
    }


to_json.register(CheckResult)(result_json)
