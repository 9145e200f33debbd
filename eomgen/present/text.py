"""Plain-text output for terminals: :func:`to_text`.

Decision: expressions are printed one-line by :func:`eomgen.notation.text`
(``m*x'' + c*x' + k*x = F``), not by sympy's two-dimensional ``pretty``
printer. One-line text keeps a predictable width, wraps and greps well, can be
pasted back into Python or a system file, and does not depend on the terminal's
Unicode fonts; the typeset form is what ``--format latex`` and ``markdown`` are
for. Matrices are the exception: they are laid out as a grid of entries.

Examples
--------
>>> import eomgen as eg
>>> s = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
...                        eg.Force("F", at="x")))
>>> print(to_text(eg.derive(s).eom).strip())
m*x'' + k*x = F
"""

from __future__ import annotations

import functools
import textwrap
from collections.abc import Iterable

import sympy as sp

from eomgen.model.units import unit_text
from eomgen.notation import text as _print
from eomgen.notation import textbook_order
from eomgen.present.blocks import (
    Block,
    Equations,
    Figure,
    Heading,
    Inline,
    Items,
    Math,
    Number,
    Paragraph,
    Ratio,
    Row,
    Side,
    Table,
    Text,
    Unit,
    join_terms,
    ordered_terms,
)
from eomgen.present.document import document

__all__ = ["text_math", "to_text"]

WIDTH = 88


def text_math(expr: object) -> str:
    """Print one expression on one line (a matrix as nested brackets).

    Examples
    --------
    >>> text_math(sp.Eq(sp.Symbol("r_a"), sp.Symbol("r")))
    'r_a = r'
    """
    if isinstance(expr, tuple):
        return join_terms(expr, text_math, minus="-")
    if isinstance(expr, Ratio):
        num, den = text_math(expr.num), text_math(expr.den)
        num = f"({num})" if len(expr.num) > 1 else num
        atom = len(expr.den) == 1 and (expr.den[0].is_Atom or isinstance(expr.den[0], sp.Function))
        return f"{num}/{den}" if atom else f"{num}/({den})"
    if isinstance(expr, sp.Eq):
        return f"{text_math(expr.lhs)} = {text_math(expr.rhs)}"
    if isinstance(expr, sp.Transpose) and isinstance(expr.arg, sp.MatrixBase):
        return "[" + ", ".join(text_math(x) for x in expr.arg) + "]^T"
    if isinstance(expr, sp.MatrixBase):
        rows = ("[" + ", ".join(text_math(x) for x in expr.row(i)) + "]" for i in range(expr.rows))
        return "[" + ", ".join(rows) + "]"
    if isinstance(expr, sp.Basic):
        return _printed(expr)
    return _print(expr)


@functools.lru_cache(maxsize=1 << 18)
def _printed(expr: sp.Basic) -> str:
    return _print(expr)


def _inline(parts: Iterable[Inline]) -> str:
    out = []
    for p in parts:
        match p:
            case Text(text=text):
                out.append(text)
            case Math(expr=expr):
                out.append(text_math(expr))
            case Number(value=value):
                out.append(f"{value:.6g}")
            case Unit(unit=unit):
                out.append(unit_text(unit))
    return "".join(out)


def _side(side: Side) -> list[str]:
    """The printed terms of one side."""
    if isinstance(side, tuple):
        terms = list(side)
    elif isinstance(side, sp.Add):
        terms = textbook_order(ordered_terms(side))
    else:
        return [text_math(side)]
    first, *rest = terms
    return [join_terms([first], text_math, minus="-")] + [
        join_terms([x], text_math, leading=False) for x in rest
    ]


def _grid(X: sp.MatrixBase) -> list[str]:
    cells = [[text_math(X[i, j]) for j in range(X.cols)] for i in range(X.rows)]
    widths = [max(len(cells[i][j]) for i in range(X.rows)) for j in range(X.cols)]
    return [
        "[ " + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) + " ]" for r in cells
    ]


def _rows(rows: Iterable[Row]) -> list[str]:
    rows = list(rows)
    lhs = ["" if r.lhs is None else " ".join(_side(r.lhs)) for r in rows]
    pad = max((len(x) for x in lhs), default=0)
    if pad > 24:  # long left sides: do not push every right side far to the right
        pad = 0
    out = []
    for left, row in zip(lhs, rows, strict=True):
        lead = left.rjust(pad) + " = "
        if isinstance(row.rhs, sp.MatrixBase) and row.rhs.shape != (1, 1):
            grid = _grid(row.rhs)
            out.append(lead + grid[0])
            out += [" " * len(lead) + g for g in grid[1:]]
            continue
        terms = _side(row.rhs)
        current = lead + terms[0]
        for term in terms[1:]:
            if len(current) + len(term) + 1 > WIDTH:
                out.append(current)
                current = " " * len(lead) + term
            else:
                current += " " + term
        out.append(current)
    return out


def _block(block: Block, numbers: list[int]) -> str:
    match block:
        case Heading(level=level, content=content):
            level = min(level, 2)
            del numbers[level:]
            while len(numbers) < level:
                numbers.append(0)
            numbers[level - 1] += 1
            title = ".".join(str(n) for n in numbers) + ". " + _inline(content)
            return title + "\n" + ("=" if level == 1 else "-") * len(title)
        case Paragraph(content=content):
            return textwrap.fill(_inline(content), WIDTH)
        case Equations(rows=rows):
            return "\n".join("    " + x for x in _rows(rows))
        case Items(items=items):
            return "\n".join(
                textwrap.fill(_inline(i), WIDTH, initial_indent="  - ", subsequent_indent="    ")
                for i in items
            )
        case Table(header=header, rows=rows):
            cells = [list(header)] + [[_inline(c) for c in row] for row in rows]
            widths = [max(len(r[j]) for r in cells) for j in range(len(header))]
            lines = [
                "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
                for r in cells
            ]
            lines.insert(1, "  ".join("-" * w for w in widths))
            return "\n".join(lines)
    msg = f"unknown block {block!r}"
    raise TypeError(msg)


def to_text(obj: object, *, units: str = "SI") -> str:
    """Return ``obj`` as plain text for a terminal.

    Parameters
    ----------
    obj : object
        A System, Derivation, EOM, LinearModel, StateSpace, TransferFunction or Report.
    units : {"SI", "US"}
        How parameter values are shown.

    Returns
    -------
    str

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Damper("c", between=("x", eg.GROUND))))
    >>> print(to_text(eg.derive(s, method=eg.newton)).splitlines()[0])
    s
    """
    doc = document(obj, units=units)
    numbers: list[int] = []
    parts = [_block(b, numbers) for b in doc.blocks if not isinstance(b, Figure)]
    if doc.blocks and isinstance(doc.blocks[0], Heading):
        title = doc.title + (f" ({doc.subtitle})" if doc.subtitle else "")
        parts.insert(0, title + "\n" + "#" * len(title))
    return "\n\n".join(parts) + "\n"
