"""The report page: one self-contained HTML file to hand to a student (``eomgen report``).

:func:`report_page` assembles, for one system: its description and
parameters, the drawings when given, the derivation by each method (every
step a closed ``<details>``), the equations of motion, the order, the state
space, the transfer functions, and, when every parameter has a value, the
poles with their natural frequencies and damping ratios, the DC gains, and
the step response and Bode plot of each transfer function as inline SVG.

The page needs no network: the style sheet is inline, the mathematics is
MathML (rendered natively by browsers), the plots are SVG drawn by
matplotlib. The symbolic content is the "derive" :class:`~eomgen.present.Report`;
the numbers come from the numeric layer (:func:`~eomgen.numeric.bind`, :func:`~eomgen.numeric.poles`,
:func:`~eomgen.numeric.step_response`, :func:`~eomgen.numeric.frequency_response`);
this module only arranges them.

Drawings: the schematic (under "The system") and each free-body diagram
(inside its step) are figures of the report itself, drawn by
:mod:`eomgen.present.draw` as inline SVG; ``drawings`` adds more
``(caption, svg_text)`` pairs in a "Drawings" section after the title.

Examples
--------
>>> import eomgen as eg
>>> page = report_page(eg.problem("sdof"))
>>> page.startswith("<!DOCTYPE html>"), "<details>" in page, "http" in page.split("<body")[0]
(True, True, False)
"""

from __future__ import annotations

import html as _html
import io
import re
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from eomgen.errors import EomgenError
from eomgen.model import System
from eomgen.model.roles import gain_unit, input_role
from eomgen.model.units import ROLES, convert
from eomgen.present.blocks import (
    Block,
    Document,
    Heading,
    Number,
    Paragraph,
    Table,
    Text,
    Unit,
    line,
)
from eomgen.present.document import document
from eomgen.present.forms import signal
from eomgen.present.html import STYLE, render_blocks
from eomgen.present.report import Report, report

__all__ = ["PAGE_STYLE", "report_page", "svg_figure"]

#: The page's own style on top of :data:`eomgen.present.html.STYLE`.
PAGE_STYLE = """
html { background: #f4f5f7; }
body { margin: 0; padding: 2rem 1rem 4rem; }
main.eomgen { margin: 0 auto; background: #fff; padding: 1.5rem 2.5rem 2.5rem;
  border-radius: 10px; box-shadow: 0 1px 4px rgba(0,0,0,.08); }
.eomgen .description { font-size: 1.02em; }
.eomgen .drawings figure { display: inline-block; vertical-align: top; margin-right: 1.5em; }
footer { text-align: center; color: #777; font-size: 0.85em; margin-top: 1.5rem;
  font-family: system-ui, sans-serif; }
@media print { html { background: #fff; } main.eomgen { box-shadow: none; padding: 0; }
  details { break-inside: avoid; } }
"""

_XML_HEAD = re.compile(r"^.*?(?=<svg)", re.S)


def svg_figure(draw: Callable[[], Any]) -> str:
    """Draw a matplotlib figure with ``draw()`` (returning ``(fig, axes)``) and return it as inline SVG.

    Examples
    --------
    >>> def draw():
    ...     import matplotlib.pyplot as plt
    ...     fig, ax = plt.subplots()
    ...     ax.plot([0, 1], [0, 1])
    ...     return fig, ax
    >>> svg_figure(draw).startswith("<svg")
    True
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = draw()[0]
    try:
        buf = io.StringIO()
        with matplotlib.rc_context({"svg.fonttype": "path", "svg.hashsalt": "eomgen"}):
            fig.savefig(buf, format="svg", bbox_inches="tight")
    finally:
        plt.close(fig)
    svg = _XML_HEAD.sub("", buf.getvalue(), count=1)
    return svg.replace("<svg ", '<svg role="img" ', 1)


def _figure(svg: str, caption: str) -> str:
    return f"<figure>{svg}<figcaption>{_html.escape(caption)}</figcaption></figure>"


def _complex(z: complex) -> str:
    if abs(z.imag) <= 1e-12 * (1 + abs(z)):
        return f"{z.real:.6g}"
    sign = "+" if z.imag > 0 else "−"
    return f"{z.real:.6g} {sign} {abs(z.imag):.6g}j"


def _pole_table(poles: Sequence[complex]) -> Table:
    """Poles with, for each complex pair, ωn = |p| and ζ = −Re p / |p| (their definitions)."""
    rows = []
    shown = sorted(
        (p for p in poles if p.imag >= -1e-12 * (1 + abs(p))), key=lambda p: (-p.real, p.imag)
    )
    for p in shown:
        pair = abs(p.imag) > 1e-12 * (1 + abs(p))
        wn = abs(p)
        label = _complex(p).replace(" + ", " ± ") if pair else _complex(p)
        cells = [line(label, Unit(" 1/s"))]
        if pair and wn > 0:
            cells += [(Number(wn), Unit(" rad/s")), (Number(-p.real / wn),)]
        else:
            cells += [line("—"), line("—")]
        tau = line("∞") if p.real == 0 else (Number(-1 / p.real), Unit(" s"))
        cells.append(tau if p.real <= 0 else line("unstable"))
        rows.append(tuple(cells))
    return Table(("pole", "ωₙ", "ζ (dimensionless)", "time constant"), tuple(rows))


def _beyond_budget(states: int) -> str:
    """The page's one sentence for a model whose dense poles are beyond the budget."""
    return (
        f"The poles of these {states:,} states are not computed here: a dense eigenvalue "
        "problem of this size is beyond the budget (EOMGEN_DENSE_MEMORY, EOMGEN_DENSE_FLOPS); "
        "eomgen analyze --modes 20 gives its 20 lowest modes by sparse methods."
    )


def _numbers(r: Report, units: str) -> tuple[list[Block], list[str]]:
    """The numeric section's blocks and its figures (SVG), or why there are none."""
    from eomgen.numeric import bind, frequency_response, poles, step_response
    from eomgen.numeric.dense_cost import DenseBudgetError
    from eomgen.present.plot import bode, downward, plot

    system = r.system
    missing = sorted(p.name for p in system.parameters if p.value is None)
    blocks: list[Block] = [Heading(1, line("Numbers"))]
    if missing:
        text = "Not every parameter has a value (" + ", ".join(missing) + "); "
        blocks.append(Paragraph(line(text + "give them in the system file or with --set.")))
        return blocks, []
    if r.linear is None:
        return [*blocks, Paragraph(line("There is no linear model to compute with."))], []
    if r.state_space is None:  # its section says why
        return [*blocks, Paragraph(line("There is no state space to compute with."))], []
    figures: list[str] = []
    try:  # the numeric layer's poles: a large chain by its path kernel, else dense in budget
        found = poles(bind(r.linear, system))
    except DenseBudgetError:
        return [*blocks, Paragraph(line(_beyond_budget(r.linear.order)))], []
    except (EomgenError, ValueError, TypeError) as err:
        blocks.append(Paragraph(line(f"The state space cannot be evaluated: {err}")))
        return blocks, []
    blocks.append(Paragraph(line("Poles of the system (eigenvalues of the state matrix):")))
    blocks.append(_pole_table([complex(p) for p in found]))
    for e in r.transfers:
        if e.tf is None:
            continue
        H = bind(e.tf, system)
        blocks.append(Heading(2, line("From ", signal(e.input), " to ", signal(e.output))))
        stable = all(complex(p).real < 0 for p in H.poles)
        value, unit = convert(
            float(np.real(H.dc_gain())), gain_unit(H.unit, input_role(system, e.input)), units
        )
        gain = line("DC gain: ", Number(value), Unit(" " + unit))
        blocks.append(
            Paragraph(
                gain
                if stable
                else line(
                    "The system is not asymptotically stable; its DC gain is not a steady state."
                )
            )
        )
        in_unit = ROLES.get(input_role(system, e.input), "")
        _, shown = convert(1.0, in_unit, units)
        size = f"{convert(1.0, in_unit, 'SI')[0]:g} {in_unit}".strip()
        caption = f"Response of {H.output} to a step of {size} in {e.input}" + (
            f" (plotted in {units} units)" if shown != in_unit else ""
        )
        down = downward(system, [H.output])
        step = step_response(H)
        figures.append(
            _figure(svg_figure(lambda r=step, d=down: plot(r, units=units, downward=d)), caption)
        )
        blocks.append(Paragraph((Text(f"\x00figure{len(figures) - 1}\x00"),)))
        fr = frequency_response(H)
        caption = f"Bode diagram of {H.output}/{e.input}"
        figures.append(_figure(svg_figure(lambda fr=fr: bode(fr)), caption))
        blocks.append(Paragraph((Text(f"\x00figure{len(figures) - 1}\x00"),)))
    return blocks, figures


def _drawings(drawings: Sequence[tuple[str, str]]) -> str:
    if not drawings:
        return ""
    figures = "".join(
        _figure(_XML_HEAD.sub("", svg, count=1), caption) for caption, svg in drawings
    )
    return f'<section class="drawings"><h2>Drawings</h2>{figures}</section>'


def report_page(
    system: System,
    methods: Sequence[Callable[..., Any]] | None = None,
    *,
    units: str = "SI",
    drawings: Sequence[tuple[str, str]] = (),
) -> str:
    """Return the report page of ``system``: a complete, self-contained HTML document.

    Parameters
    ----------
    system : System
        The system.
    methods : sequence of derivation functions, optional
        Default: Newton and Lagrange (both, and whether they agree).
    units : {"SI", "US"}
        How parameter values are shown.
    drawings : sequence of (str, str), optional
        More ``(caption, svg_text)`` drawings, shown after the title (the
        schematic and each free-body diagram are already in the report).

    Returns
    -------
    str
        The page (UTF-8 HTML5).

    Examples
    --------
    >>> import eomgen as eg
    >>> page = report_page(eg.problem("4.9"), drawings=[("A box", "<svg></svg>")])
    >>> page.count("<svg") >= 3, "Derivation by Newton" in page
    (True, True)
    """
    from eomgen.derivation import lagrange, newton

    rep = report(system, list(methods) if methods else [newton, lagrange])
    doc: Document = document(rep, units=units)
    extra, figures = _numbers(rep, units)
    body = render_blocks([*doc.blocks, *extra])
    for i, fig in enumerate(figures):
        body = body.replace(f"<p>\x00figure{i}\x00</p>", fig)
    subtitle = f'<p class="subtitle">{_html.escape(doc.subtitle)}</p>' if doc.subtitle else ""
    title = _html.escape(system.name)
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{title}</title><style>{STYLE}{PAGE_STYLE}</style></head>"
        f'<body><main class="eomgen"><h1>{title}</h1>{subtitle}'
        f"{_drawings(drawings)}{body}</main>"
        "<footer>Made with eomgen: equations of motion derived step by step.</footer>"
        "</body></html>\n"
    )
