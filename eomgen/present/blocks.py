r"""Rendering-neutral documents: headings, prose, equations, lists and tables.

The presentation layer first turns an engine object into a :class:`Document`
(see :mod:`eomgen.present.document`), a short tuple of blocks that hold plain
text and sympy expressions; each output format (LaTeX, Markdown, text) then
renders those blocks. So every format shows the same content, and no renderer
needs to know what a free-body diagram or a transfer function is.

Prose from the engine ("Free-body diagram of theta") names coordinates,
parameters and forces by their identifiers; :func:`prose` turns such words
into math so that they print as :math:`\theta`, :math:`T_{cable}`.

Examples
--------
>>> import sympy as sp
>>> theta = sp.Function("theta")(sp.Symbol("t"))
>>> prose("Free-body diagram of theta", {"theta": theta})
(Text(text='Free-body diagram of '), Math(expr=theta(t)))
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TypeAlias

import sympy as sp
from sympy.core.alphabets import greeks

from eomgen.notation import ordered_terms

__all__ = [
    "Block",
    "Document",
    "Equations",
    "Figure",
    "Heading",
    "Inline",
    "Items",
    "Line",
    "Math",
    "Number",
    "Paragraph",
    "Ratio",
    "Row",
    "Table",
    "Text",
    "Unit",
    "join_terms",
    "line",
    "matrix_width",
    "ordered_terms",
    "prose",
    "width",
]


@dataclass(frozen=True, slots=True)
class Text:
    """Plain text (escaped by each renderer)."""

    text: str


@dataclass(frozen=True, slots=True)
class Math:
    """An inline sympy expression, or a tuple of terms printed as a sum in that order."""

    expr: sp.Basic | tuple[sp.Basic, ...]


@dataclass(frozen=True, slots=True)
class Number:
    """A float, printed with six significant digits."""

    value: float


@dataclass(frozen=True, slots=True)
class Unit:
    """A unit string in the engine's notation (``"N*s/m"``, ``"kg*m^2"``)."""

    unit: str


Inline: TypeAlias = Text | Math | Number | Unit
Line: TypeAlias = tuple[Inline, ...]


@dataclass(frozen=True, slots=True)
class Heading:
    """A section (``level`` 1) or subsection (``level`` 2) title.

    ``fold`` marks a subsection a reader opens on demand (a derivation step):
    HTML shows it as a closed ``<details>``; the other formats ignore it.
    """

    level: int
    content: Line
    fold: bool = False


@dataclass(frozen=True, slots=True)
class Paragraph:
    """A paragraph of prose and inline math."""

    content: Line


@dataclass(frozen=True, slots=True)
class Ratio:
    """A fraction whose numerator and denominator are sums printed in the given order."""

    num: tuple[sp.Basic, ...]
    den: tuple[sp.Basic, ...]


#: One side of an equation: an expression, an explicitly ordered sum of terms
#: (a tuple, printed in that order), a :class:`Ratio`, or ``None`` for "the same
#: as the row above".
Side: TypeAlias = sp.Basic | tuple[sp.Basic, ...] | Ratio | None


@dataclass(frozen=True, slots=True)
class Row:
    """One displayed equation ``lhs = rhs`` (long ones are broken by the renderer)."""

    lhs: Side
    rhs: Side


@dataclass(frozen=True, slots=True)
class Equations:
    """A block of displayed equations, aligned at their equals signs."""

    rows: tuple[Row, ...]


@dataclass(frozen=True, slots=True)
class Items:
    """A bulleted list."""

    items: tuple[Line, ...]


@dataclass(frozen=True, slots=True)
class Table:
    """A table with a header; the columns in ``wrap`` hold long text."""

    header: tuple[str, ...]
    rows: tuple[tuple[Line, ...], ...]
    wrap: tuple[int, ...] = ()


@dataclass(frozen=True, slots=True)
class Figure:
    """A drawing: the schematic of ``source`` (a System), or the free-body diagram of
    ``body`` from ``source`` (a Newton Derivation). Drawn by the renderer that shows it
    (TikZ in standalone LaTeX, SVG in Markdown); plain text leaves it out."""

    source: object
    body: str = ""


Block: TypeAlias = Heading | Paragraph | Equations | Items | Table | Figure


@dataclass(frozen=True, slots=True)
class Document:
    """A titled sequence of blocks; ``title`` is used by standalone output only."""

    title: str
    blocks: tuple[Block, ...]
    subtitle: str = ""


def line(*parts: str | sp.Basic | Inline) -> Line:
    """Return a :data:`Line` from strings (text), inline items and sympy objects (math).

    Examples
    --------
    >>> line("mass ", sp.Symbol("m"))
    (Text(text='mass '), Math(expr=m))
    """
    out: list[Inline] = []
    for p in parts:
        if isinstance(p, str):
            out.append(Text(p))
        elif isinstance(p, Text | Math | Number | Unit):  # already inline
            out.append(p)
        else:
            out.append(Math(p))
    return tuple(out)


# Words that are also common English: they become math only when no word follows.
_STOP = frozenset(
    {
        "a",
        "A",
        "I",
        "an",
        "as",
        "at",
        "be",
        "by",
        "in",
        "is",
        "it",
        "of",
        "on",
        "or",
        "to",
        "up",
        "no",
        "top",
        "and",
        "the",
    }
)
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def prose(text: str, names: Mapping[str, sp.Basic]) -> Line:
    """Split engine prose into text and math: each word that names a symbol becomes math.

    A name that is also an English word (``a``, ``I``) becomes math only when
    the next character is not a letter: ``"node a (positive ...)"`` but not
    ``"a generalized coordinate"``.

    Examples
    --------
    >>> a, k = sp.symbols("a k")
    >>> prose("spring k on a mass at a.", {"a": a, "k": k})
    (Text(text='spring '), Math(expr=k), Text(text=' on a mass at '), Math(expr=a), Text(text='.'))
    """
    out: list[Inline] = []
    pos = 0
    for m in _WORD.finditer(text):
        word = m.group()
        if word not in names:
            continue
        if word in _STOP:
            after = text[m.end() :].lstrip()
            if after[:1].isalpha():
                continue
        if m.start() > pos:
            out.append(Text(text[pos : m.start()]))
        out.append(Math(names[word]))
        pos = m.end()
    if pos < len(text):
        out.append(Text(text[pos:]))
    return tuple(out)


_GREEK = frozenset(greeks)  # the letters' names, as sympy prints them


def _name_width(name: str) -> float:
    base, _, sub = name.partition("_")
    w = 1.0 if base.lower() in _GREEK else len(base)
    return w + 0.7 * len(sub)


def width(expr: object) -> float:
    """Estimate the printed width of ``expr`` in characters (fractions count once).

    Used to decide where to break long displayed equations; it only needs to
    be roughly proportional to the typeset width. The width of a sympy
    expression is computed once and remembered (a large document asks for the
    same term's width several times); a matrix's width walks only its nonzero
    entries (a zero is one character wide), so a sparse matrix costs its nonzeros.

    Examples
    --------
    >>> m, c, k, s = sp.symbols("m c k s")
    >>> width(1 / (m * s**2 + c * s + k)) < width(m * s**2 + c * s + k) + 2
    True
    >>> width(sp.SparseMatrix(3, 3, {(0, 0): m})) == width(sp.diag(m, 0, 0))
    True
    """
    if isinstance(expr, tuple):
        return sum(width(e) for e in expr) + 2.5 * max(len(expr) - 1, 0)
    if isinstance(expr, Ratio):
        return max(width(expr.num), width(expr.den)) + 1
    if isinstance(expr, sp.MatrixBase):
        return matrix_width(expr)
    if not isinstance(expr, sp.Basic):
        return len(str(expr))
    return _basic_width(expr)


def matrix_width(X: sp.MatrixBase) -> float:
    """Estimate the printed width of a matrix from its nonzero entries only.

    Examples
    --------
    >>> matrix_width(sp.Matrix([[1, 0], [0, 1]]))
    7.0
    """
    cols = [0.0] * X.cols
    count = [0] * X.cols  # nonzeros per column: a column with fewer shows a zero, width 1
    for (_, j), v in X.todok().items():  # dense or sparse: only the nonzeros
        cols[j] = max(cols[j], width(v))
        count[j] += 1
    cols = [max(w, 1.0) if n < X.rows else w for w, n in zip(cols, count, strict=True)]
    return float(sum(cols) + 2 * X.cols + 1)


@functools.lru_cache(maxsize=1 << 18)
def _basic_width(expr: sp.Basic) -> float:
    if isinstance(expr, sp.Symbol):
        return _name_width(expr.name)
    if isinstance(expr, sp.Number):
        return len(str(expr))
    if isinstance(expr, sp.Derivative):
        return width(expr.expr)
    if isinstance(expr, sp.core.function.AppliedUndef) and len(expr.args) == 1:
        return _name_width(type(expr).__name__) + (3 if expr.args[0].name != "t" else 0)
    if isinstance(expr, sp.Add):
        return sum(width(a) for a in expr.args) + 2.5 * (len(expr.args) - 1)
    if isinstance(expr, sp.Mul):
        num, den = sp.fraction(expr)
        if den != 1:
            return max(width(num), width(den)) + 1
        return sum(width(f) + (2 if isinstance(f, sp.Add) else 0) for f in expr.args) + 0.4 * (
            len(expr.args) - 1
        )
    if isinstance(expr, sp.Pow):
        if expr.exp.is_negative:
            return width(1 / expr) + 1
        paren = 2 if isinstance(expr.base, sp.Add | sp.Mul) else 0
        return width(expr.base) + paren + 0.7 * width(expr.exp)
    if isinstance(expr, sp.Function):
        return len(type(expr).__name__) + sum(width(a) for a in expr.args) + 2
    if expr.args:
        return sum(width(a) for a in expr.args) + 3
    return len(str(expr))


def _negative(term: sp.Basic) -> bool:
    if not isinstance(term, sp.Expr) or isinstance(term, sp.MatrixExpr):
        return False
    coeff, _ = term.as_coeff_Mul()
    return bool(coeff.is_extended_negative)


def join_terms(
    terms: Sequence[sp.Basic],
    printer: Callable[[sp.Basic], str],
    *,
    leading: bool = True,
    minus: str = "- ",
) -> str:
    """Print ``terms`` one by one with ``printer`` and join them as a sum, in this order.

    With ``leading=False`` the result starts with its sign (a continuation line);
    ``minus`` is how a leading negative sign is written.

    Examples
    --------
    >>> a, b = sp.symbols("a b")
    >>> join_terms((b, -2 * a), str), join_terms((-a,), str, leading=False)
    ('b - 2*a', '- a')
    """
    out = []
    for i, term in enumerate(terms):
        neg = _negative(term)
        body = printer(-term if neg else term)
        if i == 0 and leading:
            out.append(f"{minus}{body}" if neg else body)
        else:
            out.append(f" - {body}" if neg else f" + {body}")
    return "".join(out).strip()
