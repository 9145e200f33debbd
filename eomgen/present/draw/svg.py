"""SVG renderer of a :class:`~eomgen.present.draw.scene.Scene`, with drawsvg.

drawsvg (a maintained, dependency-free SVG writer) builds the elements and
serialises them; nothing here writes XML by hand. The SVG is self-contained:
no scripts, no external references, no web fonts; the font stack is DejaVu
Sans, Helvetica, Arial, sans-serif, which every system has one of. Sub- and
superscripts are ``<tspan>`` elements moved with ``dy`` (which every SVG
renderer supports, unlike ``baseline-shift``).

Each glyph is a ``<g class="glyph KIND" data-name=NAME>``; the force arrows of
a free-body diagram carry ``data-term`` (the term, as plain text) and
``data-sense`` (+1 along the body's positive direction, -1 against it); each
label is a ``<text class="label ROLE" data-ref=NAME>``. Tests read these.

Examples
--------
>>> from eomgen.present.draw.scene import Canvas, Line
>>> c = Canvas()
>>> c.glyph("spring", "k", [Line([(0, 0), (50, 0)])], [])
>>> "data-name=\\"k\\"" in to_svg(c.freeze("schematic", "demo"))
True
"""

from __future__ import annotations

import drawsvg as dw

from eomgen.present.draw.scene import Circle, Label, Line, Scene

__all__ = ["FONT", "to_svg"]

FONT = "DejaVu Sans, Helvetica, Arial, sans-serif"


def _line(p: Line) -> dw.DrawingElement:
    coords = [c for xy in p.points for c in (round(xy[0], 2), round(xy[1], 2))]
    kw = {"stroke": p.color, "stroke_width": p.width, "fill": p.fill, "stroke_linejoin": "round"}
    if p.dash:
        kw["stroke_dasharray"] = "5,3"
    return dw.Lines(*coords, close=p.closed, **kw)


def _circle(p: Circle) -> dw.DrawingElement:
    kw = {"stroke": p.color, "stroke_width": p.width, "fill": p.fill}
    if p.dash:
        kw["stroke_dasharray"] = "3,2"
    return dw.Circle(round(p.cx, 2), round(p.cy, 2), round(p.r, 2), **kw)


def _text(lab: Label) -> dw.DrawingElement:
    x0 = lab.box[0][0]  # the anchor is resolved here, from the same width estimate as the layout
    t = dw.Text(
        "",
        lab.size,
        round(x0, 2),
        round(lab.y, 2),
        font_family=FONT,
        class_=f"label {lab.role}",
        data_ref=lab.ref,
    )
    shift = 0.0
    for run in lab.runs:
        target = {"sub": 0.3, "sup": -0.42}.get(run.shift, 0.0) * lab.size
        kw: dict[str, object] = {}
        if target != shift:
            kw["dy"] = round(target - shift, 2)
            shift = target
        if run.shift:
            kw["font_size"] = round(lab.size * 0.72, 2)
        if run.italic:
            kw["font_style"] = "italic"
        t.append(dw.TSpan(run.text.replace(" ", "\u00a0"), **kw))
    return t


def to_svg(scene: Scene) -> str:
    """Return the SVG document of ``scene``.

    Parameters
    ----------
    scene : Scene
        A schematic or a free-body diagram.

    Returns
    -------
    str
        A complete, self-contained SVG document.

    Examples
    --------
    >>> from eomgen.present.draw.scene import Canvas
    >>> to_svg(Canvas().freeze("schematic", "empty")).startswith("<?xml")
    True
    """
    w, h = round(scene.width, 1), round(scene.height, 1)
    d = dw.Drawing(w, h, font_family=FONT, class_=f"eomgen {scene.kind}", data_body=scene.body)
    d.append(dw.Title(scene.title))
    d.append(dw.Rectangle(0, 0, w, h, fill="white"))
    for g in scene.glyphs:
        kw = {"class_": f"glyph {g.kind}", "data_name": g.name}
        if g.term:
            kw["data_term"] = g.term
            kw["data_sense"] = str(g.sense)
        group = dw.Group(**kw)
        for p in g.primitives:
            group.append(_circle(p) if isinstance(p, Circle) else _line(p))
        d.append(group)
    for lab in scene.labels:
        d.append(_text(lab))
    return d.as_svg()
