r"""Markdown output: numbered sections and steps, equations as ``$$\begin{aligned}...$$``.

The math is the same LaTeX as :mod:`eomgen.present.latex` prints (MathJax and
KaTeX render it in Jupyter, on GitHub and in most Markdown viewers).

Examples
--------
>>> import eomgen as eg
>>> s = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
>>> md = to_markdown(eg.derive(s, method=eg.newton))
>>> md.splitlines()[0], "## 1. Derivation by Newton's second law (free-body diagrams)" in md
('# sdof', True)
"""

from __future__ import annotations

import base64
import re
from collections.abc import Iterable

from eomgen.present.blocks import (
    Block,
    Equations,
    Figure,
    Heading,
    Inline,
    Items,
    Paragraph,
    Table,
)
from eomgen.present.document import document
from eomgen.present.latex import (
    LINE_WIDTH,
    align_displays,
    inline_latex,
)

__all__ = ["escape_markdown", "to_markdown"]

_MD_SPECIAL = re.compile(r"([\\`*_{}\[\]<>#|$])")


def escape_markdown(text: str) -> str:
    r"""Escape the characters Markdown (and its math extension) would interpret.

    Examples
    --------
    >>> escape_markdown("T_drum1 * 2 $")
    'T\\_drum1 \\* 2 \\$'
    """
    return _MD_SPECIAL.sub(r"\\\1", " ".join(text.split("\n")))


def _inline(parts: Iterable[Inline]) -> str:
    # prose is Markdown-escaped; the math is the same $...$ as in LaTeX
    return inline_latex(parts, escape_markdown)


def _block(block: Block, numbers: list[int]) -> str:
    match block:
        case Heading(level=level, content=content):
            level = min(level, 2)
            del numbers[level:]
            while len(numbers) < level:
                numbers.append(0)
            numbers[level - 1] += 1
            label = ".".join(str(n) for n in numbers) + ("." if level == 1 else "")
            return f"{'#' * (level + 1)} {label} {_inline(content)}"
        case Paragraph(content=content):
            return _inline(content)
        case Equations(rows=rows):
            return "\n\n".join(
                "$$\n\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}\n$$"
                for lines in align_displays(rows, LINE_WIDTH + 16)
            )
        case Items(items=items):
            return "\n".join(f"- {_inline(i)}" for i in items)
        case Figure():
            from eomgen.present.latex import figure_drawing

            data = base64.b64encode(figure_drawing(block).svg().encode("utf-8")).decode("ascii")
            what = f"free-body diagram of {block.body}" if block.body else "schematic"
            return f"![{what}](data:image/svg+xml;base64,{data})"
        case Table(header=header, rows=rows):
            head = "| " + " | ".join(escape_markdown(h) for h in header) + " |"
            rule = "|" + "|".join(" --- " for _ in header) + "|"
            body = ["| " + " | ".join(_inline(c) for c in row) + " |" for row in rows]
            return "\n".join([head, rule, *body])
    msg = f"unknown block {block!r}"
    raise TypeError(msg)


def to_markdown(obj: object, *, units: str = "SI") -> str:
    r"""Return ``obj`` as Markdown with ``$...$`` and ``$$...$$`` math.

    Parameters
    ----------
    obj : object
        A System, Derivation, EOM, LinearModel, StateSpace, TransferFunction or Report.
    units : {"SI", "US"}
        How parameter values are shown.

    Returns
    -------
    str
        Documents that start with a section get a ``#`` title; fragments (an
        EOM, a transfer function) do not.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> print(to_markdown(eg.derive(s).eom))
    $$
    \begin{aligned}
    m \ddot{x} + k x &= 0
    \end{aligned}
    $$
    """
    doc = document(obj, units=units)
    numbers: list[int] = []
    parts = [_block(b, numbers) for b in doc.blocks]
    if doc.blocks and isinstance(doc.blocks[0], Heading):
        title = f"# {escape_markdown(doc.title)}"
        if doc.subtitle:
            title += f"\n\n*{escape_markdown(doc.subtitle)}*"
        parts.insert(0, title)
    return "\n\n".join(parts) + "\n"
