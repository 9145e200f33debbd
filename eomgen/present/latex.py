r"""LaTeX output: :func:`to_latex` for every presentable object.

Expressions are printed by :func:`eomgen.notation.latex` only (dot notation,
matrices as ``bmatrix``); long equations are broken between the terms of a
sum, which are printed one by one, so no printed LaTeX is ever edited. Plain
text (titles, descriptions, element names) goes through :func:`escape_text`.

With ``standalone=True`` the result is a complete ``article`` document
(``fontenc`` T1, ``lmodern``, ``amsmath``, ``amssymb``, ``geometry``) that
compiles with ``pdflatex -halt-on-error``; otherwise it is a fragment of
``\section``\ s, ``align*`` blocks, lists and tables for an existing document.

Examples
--------
>>> import eomgen as eg
>>> s = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
...                        eg.Force("F", at="x")))
>>> print(to_latex(eg.derive(s).eom))
\begin{align*}
m \ddot{x} + k x &= F
\end{align*}
"""

from __future__ import annotations

import functools
import itertools
import re
import unicodedata
from collections.abc import Callable, Iterable, Sequence

import sympy as sp

from eomgen.notation import latex as _print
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
    width,
)
from eomgen.present.document import document

__all__ = [
    "DISPLAY_LINES",
    "align_displays",
    "align_lines",
    "escape_text",
    "number_latex",
    "to_latex",
    "unit_latex",
]

#: Estimated width (in characters) of one displayed line.
LINE_WIDTH = 64

_SPECIAL = {
    "\\": r"\textbackslash{}",
    "{": r"\{",
    "}": r"\}",
    "$": r"\$",
    "&": r"\&",
    "#": r"\#",
    "^": r"\^{}",
    "_": r"\_",
    "%": r"\%",
    "~": r"\textasciitilde{}",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
    "|": r"\textbar{}",
    "\n": " ",
    "\t": " ",
}
_GREEK = {
    chr(0x3B1 + i): n
    for i, n in enumerate(
        [
            "alpha",
            "beta",
            "gamma",
            "delta",
            "epsilon",
            "zeta",
            "eta",
            "theta",
            "iota",
            "kappa",
            "lambda",
            "mu",
            "nu",
            "xi",
            "o",
            "pi",
            "rho",
            "varsigma",
            "sigma",
            "tau",
            "upsilon",
            "phi",
            "chi",
            "psi",
            "omega",
        ]
    )
}
_GREEK.update(
    {
        "Γ": "Gamma",
        "Δ": "Delta",
        "Θ": "Theta",
        "Λ": "Lambda",
        "Ξ": "Xi",
        "Π": "Pi",
        "Σ": "Sigma",
        "Φ": "Phi",
        "Ψ": "Psi",
        "Ω": "Omega",
        "µ": "mu",
    }
)
_MATH_CHARS = {
    "·": r"\cdot",
    "×": r"\times",
    "±": r"\pm",
    "≈": r"\approx",
    "≤": r"\leq",
    "≥": r"\geq",
    "→": r"\to",
    "°": r"^\circ",
    "²": "^2",
    "³": "^3",
    "√": r"\surd",
    "∞": r"\infty",
    "≠": r"\neq",
}
_TEXT_CHARS = {
    "—": "---",
    "–": "--",
    "−": "-",
    "‘": "`",
    "’": "'",
    "“": "``",
    "”": "''",
    "…": r"\dots{}",
    "\u00a0": "~",
}


def _char(ch: str) -> str:
    if ch in _SPECIAL:
        return _SPECIAL[ch]
    if ord(ch) < 128:
        return ch
    if ch in _TEXT_CHARS:
        return _TEXT_CHARS[ch]
    if ch in _GREEK:
        name = _GREEK[ch]
        return rf"\ensuremath{{\{name}}}" if name != "o" else "o"
    if ch in _MATH_CHARS:
        return rf"\ensuremath{{{_MATH_CHARS[ch]}}}"
    if unicodedata.category(ch).startswith("L") and ord(ch) <= 0x17F:
        return ch  # Latin-1 and Latin Extended-A letters: T1 + utf8 input handle them
    plain = unicodedata.normalize("NFKD", ch).encode("ascii", "ignore").decode()
    return "".join(_SPECIAL.get(c, c) for c in plain) or "?"


def escape_text(text: str) -> str:
    r"""Escape plain text for LaTeX (not for math): specials, dashes, Greek, other Unicode.

    Examples
    --------
    >>> print(escape_text("T_drum1 & 50% of {x} -- β"))
    T\_drum1 \& 50\% of \{x\} -{}- \ensuremath{\beta}
    """
    out = "".join(_char(ch) for ch in text)
    return out.replace("--", "-{}-")


def number_latex(value: float) -> str:
    r"""Return a float with six significant digits, powers of ten as ``\times 10^{n}``.

    Examples
    --------
    >>> number_latex(5e4), number_latex(0.05), number_latex(2.5e-07)
    ('50000', '0.05', '2.5 \\times 10^{-7}')
    """
    if value != value or value in (float("inf"), float("-inf")):
        return r"\infty" if value > 0 else (r"-\infty" if value < 0 else r"\mathrm{NaN}")
    text = f"{value:.6g}"
    if "e" not in text:
        return text
    mantissa, exp = text.split("e")
    power = f"10^{{{int(exp)}}}"
    return power if mantissa == "1" else f"{mantissa} \\times {power}"


_UNIT_TOKEN = re.compile(r"\s*([*/])\s*|\s+")


def unit_latex(unit: str) -> str:
    r"""Return a unit such as ``"N*s/m"`` or ``"kg*m^2"`` as upright math, products dotted.

    The centred dot is the product in every medium a reader sees (N·s/m in text, plots
    and HTML: :func:`eomgen.model.units.unit_text`; docs/cli.md, "How units are written").

    Examples
    --------
    >>> unit_latex("N*m*s/rad"), unit_latex("kg*m^2")
    ('\\mathrm{N}{\\cdot}\\mathrm{m}{\\cdot}\\mathrm{s}/\\mathrm{rad}', '\\mathrm{kg}{\\cdot}\\mathrm{m}^{2}')
    """
    out = []
    pos = 0
    for m in _UNIT_TOKEN.finditer(unit):
        out.append(unit[pos : m.start()])
        out.append(m.group(1) or "*")
        pos = m.end()
    out.append(unit[pos:])
    parts = []
    for tok in out:
        if tok in ("*", "/"):
            parts.append(r"{\cdot}" if tok == "*" else "/")
        elif tok:
            base, _, exp = tok.partition("^")
            base = "".join(_char(c) for c in base)
            parts.append(rf"\mathrm{{{base}}}" + (f"^{{{exp.strip('()')}}}" if exp else ""))
    return "".join(parts)


def latex_math(expr: object) -> str:
    r"""Print one expression (matrices as ``bmatrix``) with the eomgen printer.

    Examples
    --------
    >>> latex_math(sp.Matrix([[1, 0]]))
    '\\begin{bmatrix}1 & 0\\end{bmatrix}'
    """
    if isinstance(expr, Ratio):
        return rf"\frac{{{join_terms(expr.num, latex_math)}}}{{{join_terms(expr.den, latex_math)}}}"
    if isinstance(expr, sp.Basic) and not isinstance(expr, sp.MatrixBase):
        return _printed(expr)  # a term is often printed more than once (action and reaction)
    out = _print(expr, mat_str="bmatrix", mat_delim="")
    if isinstance(expr, sp.MatrixBase) and r"\frac" in out:
        # fractions in a matrix at display size, with room between the rows
        out = out.replace(r"\frac", r"\dfrac").replace("\\\\", "\\\\[0.6ex]")
    return out


@functools.lru_cache(maxsize=1 << 18)
def _printed(expr: sp.Basic) -> str:
    return _print(expr, mat_str="bmatrix", mat_delim="")


def inline_latex(parts: Iterable[Inline], escape: Callable[[str], str] | None = None) -> str:
    r"""Render a line of prose and inline math as LaTeX.

    ``escape`` escapes the prose (LaTeX text escaping by default; Markdown passes its own).

    Examples
    --------
    >>> inline_latex([Text("spring k_1: "), Math(sp.Symbol("k_1"))])
    'spring k\\_1: $k_{1}$'
    """
    out = []
    for p in parts:
        match p:
            case Text(text=text):
                out.append((escape or escape_text)(text))
            case Math(expr=tuple() as terms):
                out.append(f"${join_terms(terms, latex_math)}$")
            case Math(expr=expr):
                out.append(f"${latex_math(expr)}$")
            case Number(value=value):
                out.append(f"${number_latex(value)}$")
            case Unit(unit=unit):
                out.append(f"${unit_latex(unit)}$")
    return "".join(out)


# -- displayed equations ---------------------------------------------------------
def _terms(side: Side) -> list[sp.Basic]:
    if isinstance(side, tuple):
        return list(side) or [sp.Integer(0)]
    if isinstance(side, sp.Add):
        return textbook_order(ordered_terms(side))
    return [side]  # type: ignore[list-item]


def _chunks(terms: list[sp.Basic], first: float, rest: float) -> list[list[sp.Basic]]:
    """Pack terms greedily into lines of estimated widths ``first``, then ``rest``."""
    lines: list[list[sp.Basic]] = [[]]
    room = first
    for term in terms:
        w = width(term) + 2.5
        if lines[-1] and w > room:
            lines.append([])
            room = rest
        lines[-1].append(term)
        room -= w
    return lines


def _join(terms: Sequence[sp.Basic], leading: bool, printer: Callable[[sp.Basic], str]) -> str:
    return join_terms(terms, printer, leading=leading)


def align_lines(
    rows: Iterable[Row],
    line_width: float = LINE_WIDTH,
    printer: Callable[[sp.Basic], str] = latex_math,
) -> list[str]:
    r"""Return the ``&=``-aligned lines of ``rows`` (without ``\\``), long sums broken.

    Examples
    --------
    >>> a, b = sp.symbols("a b")
    >>> align_lines([Row(a, b), Row(None, 2 * b)])
    ['a &= b', '&= 2 b']
    """
    out: list[str] = []
    for row in rows:
        lhs = None if row.lhs is None else _terms(row.lhs)
        rhs = _terms(row.rhs)
        wl = 0.0 if lhs is None else sum(width(x) + 2.5 for x in lhs)
        wr = sum(width(x) + 2.5 for x in rhs)
        if lhs is not None and wl > line_width / 2 and wl + wr > line_width:
            chunks = _chunks(lhs, line_width, line_width - 4)
            out.append("&" + _join(chunks[0], True, printer))
            out += [r"&\quad " + _join(c, False, printer) for c in chunks[1:]]
            lead = "&= "
            first = line_width - 4
        else:
            lead = ("" if lhs is None else _join(lhs, True, printer) + " ") + "&= "
            first = line_width - wl - 3
        chunks = _chunks(rhs, max(first, line_width / 3), line_width - 6)
        out.append(lead + _join(chunks[0], True, printer))
        out += [r"&\quad " + _join(c, False, printer) for c in chunks[1:]]
    return out


#: At most this many lines go in one display (``align*``): TeX holds a whole display in
#: memory, and the nonzero entries of a large model's matrices run to thousands of rows.
DISPLAY_LINES = 200


def align_displays(
    rows: Iterable[Row],
    line_width: float = LINE_WIDTH,
    printer: Callable[[sp.Basic], str] = latex_math,
    limit: int = DISPLAY_LINES,
) -> list[list[str]]:
    r"""Return the aligned lines of ``rows`` (:func:`align_lines`) split into displays.

    A display holds at most ``limit`` lines; a new one begins at a row with a left
    side (a chain ``= ...`` stays with its row) unless one row alone is longer.

    Examples
    --------
    >>> a, b = sp.symbols("a b")
    >>> align_displays([Row(a, b), Row(None, 2 * b), Row(b, a)], limit=2)
    [['a &= b', '&= 2 b'], ['b &= a']]
    """
    out: list[list[str]] = [[]]
    for row in rows:
        lines = align_lines([row], line_width, printer)
        if out[-1] and row.lhs is not None and len(out[-1]) + len(lines) > limit:
            out.append([])
        for text in lines:
            if len(out[-1]) >= limit:
                out.append([])  # one very long row goes on in the next display
            out[-1].append(text)
    return out


def _tall(text: str) -> bool:
    return any(k in text for k in (r"\frac", "matrix", r"\partial"))


def _stack(lines: list[str]) -> str:
    """Join aligned lines with ``\\``, leaving a little room around tall ones."""
    out = lines[:1]
    for prev, cur in itertools.pairwise(lines):
        gap = "[0.8ex]" if _tall(prev) or _tall(cur) else ""
        out.append(f" \\\\{gap}\n{cur}")
    return "".join(out)


# -- blocks --------------------------------------------------------------------
def _table(t: Table) -> str:
    share = 0.45 if len(t.wrap) <= 1 else 0.5 / len(t.wrap)
    spec = "".join(
        f"p{{{share:.2f}\\textwidth}}" if i in t.wrap else "l" for i in range(len(t.header))
    )
    lines = [
        r"\begin{center}",
        r"\small",
        rf"\begin{{tabular}}{{{spec}}}",
        r"\hline",
        " & ".join(escape_text(h) for h in t.header) + r" \\",
        r"\hline",
    ]
    lines += [" & ".join(inline_latex(c) for c in row) + r" \\" for row in t.rows]
    lines += [r"\hline", r"\end{tabular}", r"\end{center}"]
    return "\n".join(lines)


def figure_drawing(fig: Figure):
    """Return the :class:`~eomgen.present.draw.Drawing` a figure block shows."""
    from eomgen.present.draw import draw

    return draw(fig.source, body=fig.body or None)  # type: ignore[arg-type]


def render_block(block: Block) -> str:
    r"""Render one block as LaTeX.

    Examples
    --------
    >>> from eomgen.present.blocks import Heading, line
    >>> render_block(Heading(2, line("Free-body diagram of ", sp.Symbol("theta"))))
    '\\subsection{Free-body diagram of $\\theta$}'
    """
    match block:
        case Heading(level=level, content=content):
            cmd = {1: "section", 2: "subsection"}.get(level, "subsubsection")
            return rf"\{cmd}{{{inline_latex(content)}}}"
        case Paragraph(content=content):
            return inline_latex(content)
        case Equations(rows=rows):
            return "\n".join(
                "\\begin{align*}\n" + _stack(lines) + "\n\\end{align*}"
                for lines in align_displays(rows)
            )
        case Items(items=items):
            inner = "\n".join(rf"\item {inline_latex(i)}" for i in items)
            return "\\begin{itemize}\\setlength{\\itemsep}{0pt}\n" + inner + "\n\\end{itemize}"
        case Table():
            return _table(block)
        case Figure():
            return "\\begin{center}\n" + figure_drawing(block).tikz() + "\n\\end{center}"
    msg = f"unknown block {block!r}"
    raise TypeError(msg)


_PREAMBLE = r"""\documentclass[11pt]{article}
\usepackage[T1]{fontenc}
\IfFileExists{lmodern.sty}{\usepackage{lmodern}}{}
\usepackage{amsmath}
\usepackage{amssymb}
\usepackage{tikz}
\usepackage[margin=2.5cm]{geometry}
\allowdisplaybreaks
\setlength{\parindent}{0pt}
\setlength{\parskip}{0.6ex plus 0.3ex}
\begin{document}
"""


def to_latex(obj: object, *, standalone: bool = False, units: str = "SI") -> str:
    r"""Return ``obj`` (System, Derivation, EOM, LinearModel, StateSpace, TransferFunction, Report) as LaTeX.

    Parameters
    ----------
    obj : object
        What to print.
    standalone : bool
        Wrap the result in a complete document that compiles with pdflatex.
    units : {"SI", "US"}
        How parameter values are shown.

    Returns
    -------
    str

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("a_b", (eg.Mass("m", at="x"), eg.Damper("c", between=("x", eg.GROUND))))
    >>> tex = to_latex(eg.derive(s), standalone=True)
    >>> tex.startswith(r"\documentclass") and r"{\LARGE\bfseries a\_b}" in tex
    True
    """
    doc = document(obj, units=units)
    # drawings need TikZ, which the standalone preamble loads
    body = "\n\n".join(
        render_block(b) for b in doc.blocks if standalone or not isinstance(b, Figure)
    )
    if not standalone:
        return body
    title = [r"\begin{center}", rf"{{\LARGE\bfseries {escape_text(doc.title)}}}"]
    if doc.subtitle:
        title[-1] += r"\\[0.8ex]"
        title.append(rf"{{\large {escape_text(doc.subtitle)}}}")
    title.append(r"\end{center}")
    return _PREAMBLE + "\n".join(title) + "\n\n" + body + "\n\n\\end{document}\n"
