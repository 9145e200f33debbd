r"""HTML output: :func:`to_html` for every presentable object, mathematics as MathML.

The document model (:mod:`eomgen.present.document`) is rendered block by
block, as for LaTeX and Markdown; the mathematics is the LaTeX that
:mod:`eomgen.present.latex` prints, converted to MathML by ``latex2mathml``
(a maintained converter; browsers render MathML natively, so the page needs
no script and no network). Displayed equations become an HTML table of
``<math>`` elements at display size, aligned at the equals signs (MathML Core
has no column alignment), with the long sums broken exactly where the LaTeX
output breaks them. Units are upright text.

Drawings (a :class:`~eomgen.present.blocks.Figure`: the schematic, a
free-body diagram) are inline SVG from :mod:`eomgen.present.draw`.
Sections are ``<section>`` elements; a derivation step (a heading marked
``fold``) is a ``<details>`` element, closed, so a student sees the step titles
first and opens the working one step at a time.

Examples
--------
>>> import eomgen as eg
>>> s = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
>>> html = to_html(eg.derive(s).eom)
>>> html.count("<math"), "<mi>m</mi>" in html  # the two sides of m x'' + k x = 0
(2, True)
"""

from __future__ import annotations

import html as _html
import re
from collections.abc import Iterable

from eomgen.model.units import unit_text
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
    Table,
    Text,
    Unit,
    join_terms,
)
from eomgen.present.document import document
from eomgen.present.latex import align_lines, latex_math, number_latex

__all__ = ["STYLE", "mathml", "render_blocks", "to_html", "unit_html"]

#: The style sheet of eomgen's HTML (inlined in the report page; scoped to ``.eomgen``).
STYLE = """
.eomgen { font-family: "Latin Modern Roman", "STIX Two Text", Cambria, Georgia, serif;
  font-size: 17px; line-height: 1.5; color: #1d1d1f; max-width: 58rem; }
.eomgen math { font-family: "Latin Modern Math", "STIX Two Math", "Cambria Math", math;
  font-size: 1.04em; }
.eomgen h1 { font-size: 1.9em; margin: 0.2em 0 0.1em; }
.eomgen h2 { font-size: 1.35em; border-bottom: 1px solid #d0d4da; padding-bottom: 0.15em;
  margin: 1.4em 0 0.5em; }
.eomgen h3 { font-size: 1.08em; margin: 1em 0 0.4em; }
.eomgen .subtitle { color: #555; margin: 0 0 1em; }
.eomgen details { border: 1px solid #dfe3e8; border-radius: 6px; padding: 0.3em 0.9em;
  margin: 0.5em 0; background: #fbfcfd; }
.eomgen details > summary { cursor: pointer; font-weight: 600; padding: 0.2em 0; }
.eomgen details[open] > summary { margin-bottom: 0.4em; }
.eomgen math[display="block"] { margin: 0.6em 0; overflow-x: auto; overflow-y: hidden;
  padding: 0.2em 0; }
.eomgen .eqs-wrap { overflow-x: auto; }
.eomgen table.eqs { margin: 0.7em auto; border-collapse: collapse; }
.eomgen table.eqs td { padding: 0.3em 0; vertical-align: middle; }
.eomgen table.eqs td.lhs { text-align: right; padding-right: 0.28em; }
.eomgen table.eqs td.rhs { text-align: left; }
.eomgen mtable { math-style: normal; }
.eomgen mtable > mtr > mtd { padding: 0.3em 0.45em; }
.eomgen table.data { border-collapse: collapse; margin: 0.6em 0; font-size: 0.95em; }
.eomgen table.data th, .eomgen table.data td { border-bottom: 1px solid #e2e5e9;
  padding: 0.25em 0.8em 0.25em 0; text-align: left; vertical-align: top; }
.eomgen table.data th { border-bottom: 2px solid #c4c9d0; }
.eomgen td.num { text-align: right; font-variant-numeric: tabular-nums; }
.eomgen .unit { white-space: nowrap; }
.eomgen figure { margin: 1em 0; }
.eomgen figure svg { max-width: 100%; height: auto; }
.eomgen figcaption { color: #555; font-size: 0.92em; }
.eomgen .note { color: #555; font-size: 0.95em; }
"""


_FENCE = re.compile(r"\\(left|right)(\\[{}|]|[()\[\]|.])")
_TALL = ("\\frac", "\\begin", "\\sum", "\\int", "\\dfrac")


def _unstretch(tex: str) -> str:
    r"""Turn ``\left( ... \right)`` around nothing tall into plain parentheses.

    Browsers draw a stretchy fence with extra room on both sides; around a
    fraction or a matrix it must stretch, around ``r_1 + r_2`` it must not.
    """
    edits: list[tuple[int, int, str]] = []  # (start, end, replacement), never overlapping
    stack: list[re.Match[str]] = []
    for m in _FENCE.finditer(tex):
        if m.group(1) == "left":
            stack.append(m)
        elif stack:
            left = stack.pop()
            if not any(t in tex[left.end() : m.start()] for t in _TALL):
                edits.append((left.start(), left.end(), left.group(2).replace(".", "")))
                edits.append((m.start(), m.end(), m.group(2).replace(".", "")))
    out = tex
    for a, b, text in sorted(edits, reverse=True):
        out = out[:a] + text + out[b:]
    return out


def _fix(tex: str) -> str:
    """Rewrite the few LaTeX forms latex2mathml misreads into equivalent ones it reads."""
    tex = _unstretch(tex)
    # a one-letter \mathrm{d} becomes an italic <mi>; \text{} stays upright
    tex = re.sub(r"\\mathrm\{([A-Za-z])\}", r"\\text{\1}", tex)
    # a superscript after a matrix must apply to the whole bracketed matrix
    tex = re.sub(
        r"(\\left\[)?\\begin\{(bmatrix|matrix)\}(.*?)\\end\{\2\}(\\right\])?\^",
        lambda m: "{" + m.group(0)[:-1] + "}^",
        tex,
        flags=re.S,
    )
    # row gaps (\\[0.8ex]) are spacing the style sheet gives
    return re.sub(r"\\\\\[[^\]]*\]", r"\\\\", tex)


def mathml(tex: str, *, display: bool = False) -> str:
    r"""Convert LaTeX mathematics to a ``<math>`` element.

    Examples
    --------
    >>> mathml(r"\dot{x}")
    '<math xmlns="http://www.w3.org/1998/Math/MathML" display="inline"><mrow><mover><mrow><mi>x</mi></mrow><mo>&#x002D9;</mo></mover></mrow></math>'
    """
    from latex2mathml.converter import convert

    out = convert(_fix(tex), display="block" if display else "inline")
    # f(s), not f ( s ): a function's parentheses take no operator spacing
    return out.replace('fence="true"', 'fence="true" lspace="0em" rspace="0em"')


def unit_html(unit: str) -> str:
    """Return a unit (``"N*s/m"``, ``"kg*m^2"``) as upright HTML text (``N·s/m``, ``kg·m²``).

    Examples
    --------
    >>> unit_html("N*m*s/rad"), unit_html("kg*m^2"), unit_html("1/s")
    ('N·m·s/rad', 'kg·m²', '1/s')
    """
    return _html.escape(unit_text(unit.strip()))


def _inline(parts: Iterable[Inline]) -> str:
    out = []
    for p in parts:
        match p:
            case Text(text=text):
                out.append(_html.escape(text))
            case Math(expr=tuple() as terms):
                out.append(mathml(join_terms(terms, latex_math)))
            case Math(expr=expr):
                out.append(mathml(latex_math(expr)))
            case Number(value=value):
                out.append(mathml(number_latex(value)))
            case Unit(unit=unit):
                space = "\u2009" if unit[:1].isspace() else ""
                out.append(f'{space}<span class="unit">{unit_html(unit)}</span>')
    return "".join(out)


def _equations(block: Equations) -> str:
    """Displayed equations as a table aligned at the equals signs, one ``<math>`` per side.

    (MathML Core has no column alignment, so the alignment is the HTML table's.)
    """
    rows = []
    for text in align_lines(block.rows):
        left, _, right = text.partition("&")
        lhs = _display(mathml(left)) if left.strip() else ""
        rows.append(
            f'<tr><td class="lhs">{lhs}</td><td class="rhs">{_display(mathml(right))}</td></tr>'
        )
    return '<table class="eqs"><tbody>' + "".join(rows) + "</tbody></table>"


def _display(math: str) -> str:
    """A ``<math>`` element set at display size (full-size fractions) but placed inline."""
    return math.replace("<math ", '<math displaystyle="true" ', 1)


def _table(t: Table) -> str:
    head = "".join(f"<th>{_html.escape(h)}</th>" for h in t.header)
    body = []
    for row in t.rows:
        cells = []
        for cell in row:
            numeric = all(isinstance(x, Number | Unit) for x in cell) and cell
            klass = ' class="num"' if numeric and isinstance(cell[0], Number) else ""
            cells.append(f"<td{klass}>{_inline(cell)}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return (
        '<table class="data"><thead><tr>'
        + head
        + "</tr></thead><tbody>"
        + "".join(body)
        + "</tbody></table>"
    )


_XML_HEAD = re.compile(r"^.*?(?=<svg)", re.S)


def _drawing(fig: Figure) -> str:
    """A schematic or free-body diagram (:mod:`eomgen.present.draw`) as inline SVG."""
    from eomgen.present.latex import figure_drawing

    svg = _XML_HEAD.sub("", figure_drawing(fig).svg(), count=1)
    what = f"Free-body diagram of {fig.body}" if fig.body else "Schematic of the system"
    svg = svg.replace("<svg ", f'<svg role="img" aria-label="{_html.escape(what)}" ', 1)
    return f'<figure class="drawing">{svg}<figcaption>{_html.escape(what)}</figcaption></figure>'


def render_block(block: Block) -> str:
    """Render one block (a heading is rendered by :func:`render_blocks`, which nests sections).

    Examples
    --------
    >>> import sympy as sp
    >>> from eomgen.present.blocks import Paragraph, line
    >>> render_block(Paragraph(line("spring ", sp.Symbol("k")))).startswith("<p>spring <math")
    True
    """
    match block:
        case Heading(level=level, content=content):
            return f"<h{level + 1}>{_inline(content)}</h{level + 1}>"
        case Paragraph(content=content):
            return f"<p>{_inline(content)}</p>"
        case Equations():
            return _equations(block)
        case Items(items=items):
            return "<ul>" + "".join(f"<li>{_inline(i)}</li>" for i in items) + "</ul>"
        case Table():
            return _table(block)
        case Figure():
            return _drawing(block)
    msg = f"unknown block {block!r}"
    raise TypeError(msg)


def render_blocks(blocks: Iterable[Block]) -> str:
    """Render blocks, each level-1 heading opening a ``<section>``, each folded step a ``<details>``.

    Examples
    --------
    >>> from eomgen.present.blocks import Heading, Paragraph, line
    >>> render_blocks([Heading(1, line("A")), Heading(2, line("B"), fold=True), Paragraph(line("c"))])
    '<section><h2>A</h2><details><summary>B</summary><p>c</p></details></section>'
    """
    out: list[str] = []
    open_section = open_sub = ""
    for block in blocks:
        if isinstance(block, Heading):
            if open_sub:
                out.append(open_sub)
                open_sub = ""
            if block.level <= 1:
                if open_section:
                    out.append(open_section)
                out.append("<section>" + render_block(block))
                open_section = "</section>"
            elif block.fold:
                out.append(f"<details><summary>{_inline(block.content)}</summary>")
                open_sub = "</details>"
            else:
                out.append(render_block(block))
            continue
        out.append(render_block(block))
    out += [open_sub, open_section]
    return "".join(out)


def to_html(obj: object, *, units: str = "SI") -> str:
    """Return ``obj`` (System, Derivation, EOM, LinearModel, StateSpace, TransferFunction, Report, …) as an HTML fragment.

    The fragment is a ``<div class="eomgen">`` with its own small style
    sheet; Jupyter shows it for an object's ``_repr_html_``.

    Parameters
    ----------
    obj : object
        What to show.
    units : {"SI", "US"}
        How parameter values are shown.

    Returns
    -------
    str

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> to_html(eg.derive(s, method=eg.newton)).count("<details>") >= 2
    True
    """
    doc = document(obj, units=units)
    return f'<div class="eomgen"><style>{STYLE}</style>{render_blocks(doc.blocks)}</div>'
