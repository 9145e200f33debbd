"""The schematic's annotations: sources, positive directions, gravity, names.

After the bodies, elements and transformers are placed, this adds the input
arrows (a force or torque arrow; a driven carriage's motion arrow), every
coordinate's positive direction as an arrow with its name, the gravity arrow
``g``, and then every label, each where it overlaps nothing.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.present.draw.schematic import layout
>>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Force("F", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
>>> sorted(g.kind for g in layout(s).canvas.glyphs if g.kind in ("force", "coordinate"))
['coordinate', 'force']
"""

from __future__ import annotations

from eomgen.model import GROUND
from eomgen.model.sources import Motion, Torque
from eomgen.present.draw import glyphs as G
from eomgen.present.draw.parts import element_label, symbol_label
from eomgen.present.draw.scene import bounds, rect
from eomgen.present.draw.schematic import Body, _add, _neg, _perp
from eomgen.present.draw.text import Run, text_width

__all__ = ["arrow_beside", "finish", "turn_arrow"]

Point = tuple[float, float]


def arrow_beside(
    canvas,
    body: Body,
    d: Point,
    kind: str,
    name: str,
    *,
    length: float = 40.0,
    dash: bool = False,
    offsets=(16.0, 30.0, 44.0, 58.0, 72.0, 86.0),
) -> tuple[Point, Point] | None:
    """Put an arrow along ``d`` beside ``body`` (on either side), where it overlaps nothing; return its ends.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.present.draw.schematic import layout
    >>> lay = layout(eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)))))
    >>> arrow_beside(lay.canvas, lay.bodies["x"], (0.0, 1.0), "coordinate", "x") is not None
    True
    """
    v = _perp(d)
    half = (
        body.hu
        if body.rotational
        else (body.hv if abs(d[0] * body.u[0] + d[1] * body.u[1]) > 0.5 else body.hu)
    )
    for off in offsets:
        for sgn in (-1, 1):
            side = _add(body.center, v, sgn * (half + off))
            p0, p1 = _add(side, d, -length / 2), _add(side, d, length / 2)
            prims, sh = G.arrow(p0, p1, dash=dash)
            if all(canvas.free(s, 2.0) for s in sh):
                canvas.glyph(kind, name, prims, sh)
                return p0, p1
    side = _add(body.center, v, half + 100)
    p0, p1 = _add(side, d, -length / 2), _add(side, d, length / 2)
    prims, sh = G.arrow(p0, p1, dash=dash)
    canvas.glyph(kind, name, prims, sh)
    return p0, p1


def turn_arrow(
    canvas,
    body: Body,
    sense: int,
    kind: str,
    name: str,
    *,
    gaps=(10.0, 22.0, 34.0, 46.0, 58.0),
    dash: bool = False,
) -> Point:
    """Put a curved arrow round ``body`` (``sense`` +1 ccw) where it overlaps nothing; return its head.

    Examples
    --------
    >>> from eomgen.present.draw.scene import Canvas
    >>> from eomgen.present.draw.schematic import Body
    >>> c = Canvas()
    >>> head = turn_arrow(c, Body("t", True, 0.0, 0.0, hu=20.0, hv=20.0), 1, "coordinate", "t")
    >>> c.glyphs[0].kind
    'coordinate'
    """
    windows = [
        (55, 125),
        (235, 305),
        (145, 215),
        (-35, 35),
        (100, 170),
        (280, 350),
        (10, 80),
        (190, 260),
    ]
    for gap in gaps:
        r = body.hu + gap
        for a0, a1 in windows:
            s0, s1 = (a0, a1) if sense > 0 else (a1, a0)
            prims, sh = G.arc_arrow(body.x, body.y, r, s0, s1, dash=dash)
            if all(canvas.free(s, 1.5) for s in sh):
                canvas.glyph(kind, name, prims, sh)
                return G.arc_points(body.x, body.y, r, s0, s1, 1)[-1]
    r = body.hu + gaps[-1] + 12
    prims, sh = G.arc_arrow(
        body.x, body.y, r, 55 if sense > 0 else 125, 125 if sense > 0 else 55, dash=dash
    )
    canvas.glyph(kind, name, prims, sh)
    return G.arc_points(body.x, body.y, r, 55, 125, 1)[-1]


def _sources(b) -> None:
    c = b.lay.canvas
    for src in b.s.sources:
        B = b.lay.bodies.get(src.at)
        if B is None:
            continue
        runs, tex = symbol_label(src.name)
        if isinstance(src, Motion):
            runs, tex = symbol_label(src.name, dots=0)
            label = (*runs, Run("(t)"))
            tex = tex[:-1] + "(t)$"
            if B.rotational:
                head = turn_arrow(c, B, B.sense, "source", src.name)
            else:
                _, head = arrow_beside(c, B, B.pos, "source", src.name, length=46)
            b.lay.pending.append(
                ((label, tex, head, ("right", "above", "left", "below")), src.name)
            )
            continue
        sign = getattr(src, "sign", 1)
        if B.rotational or isinstance(src, Torque):
            head = turn_arrow(c, B, B.sense * sign, "torque", src.name)
        else:
            d = B.pos if sign > 0 else _neg(B.pos)
            head = _force_arrow(c, B, d, src.name, b.lay.sides)
        b.lay.pending.append(((runs, tex, head, ("right", "above", "left", "below")), src.name))


def _force_arrow(c, B: Body, d: Point, name: str, sides=None) -> Point:
    """An input force: pushing on the face opposite to ``d`` if no element is there, else beside."""
    taken = {(round(v[0]), round(v[1])) for (_, n), v in (sides or {}).items() if n == B.name}
    for face, push in ((_neg(d), True), (d, False)):
        if (round(face[0]), round(face[1])) in taken:
            continue
        p_face = B.face(face)
        if push:
            p0, p1 = _add(p_face, face, 50), _add(p_face, face, 2)
        else:
            p0, p1 = _add(p_face, face, 2), _add(p_face, face, 50)
        prims, sh = G.arrow(p0, p1)
        if all(c.free(s, 1.0) for s in sh):
            c.glyph("force", name, prims, sh)
            return p1 if not push else p0
    ends = arrow_beside(c, B, d, "force", name, length=46)
    return ends[1] if ends else B.center


def _coordinates(b) -> None:
    c = b.lay.canvas
    for n, B in b.lay.bodies.items():
        if n == GROUND or n in b.lay.arrows:
            continue
        runs, tex = symbol_label(n)
        if B.rotational:
            head = turn_arrow(c, B, B.sense, "coordinate", n)
        else:
            _, head = arrow_beside(c, B, B.pos, "coordinate", n, length=34)
            # a short tick at the tail marks the reference
        b.lay.pending.append(((runs, tex, head, ("right", "above", "left", "below")), n))


def _gravity(b) -> None:
    if b.s.gravity is None:
        return
    c = b.lay.canvas
    shapes = c.occupied() or [rect(0, 0, 1, 1)]
    x0, y0, x1, _ = bounds(shapes)
    for dy in range(0, 400, 20):
        for x in (x1 + 30, x1 + 10, x0 - 30):
            p0, p1 = (x, y0 + dy), (x, y0 + dy + 40)
            prims, sh = G.arrow(p0, p1)
            if all(c.free(s, 4.0) for s in sh):
                c.glyph("gravity", "g", prims, sh)
                runs, tex = symbol_label(str(b.s.gravity))
                b.lay.pending.append(((runs, tex, (x, y0 + dy + 20), ("right", "left")), "g"))
                return


def _body_names(b) -> None:
    c = b.lay.canvas
    for m in b.s.inertials:
        B = b.lay.bodies.get(m.at)
        if B is None:
            continue
        runs, tex = element_label(m)
        w = text_width(runs, 15.0)
        room = 2 * (B.hv if abs(B.u[1]) > 0.5 else B.hu) if not B.rotational else 1.4 * B.hu
        if B.look == "mass" and not B.rotational and w < room - 6:
            c.labels.append(_inside(runs, tex, B, m.name))
            continue
        if B.rotational and w < room - 6 and B.hu > 18:
            c.labels.append(_inside(runs, tex, B, m.name, dy=-B.hu * 0.35))
            continue
        b.lay.pending.insert(
            0, ((runs, tex, B.center, ("above", "below", "left", "right")), m.name)
        )


def _inside(runs, tex: str, B: Body, ref: str, dy: float = 0.0):
    from eomgen.present.draw.scene import Label

    return Label(runs, tex, B.x, B.y + dy + 15.0 * 0.3, 15.0, "middle", ref, "body")


def finish(b) -> None:
    """Add sources, coordinate arrows, gravity and every label to the layout's canvas.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.present.draw.schematic import layout
    >>> lay = layout(eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)))))
    >>> sorted(lab.ref for lab in lay.canvas.labels)
    ['k', 'm', 'x']
    """
    _sources(b)
    _coordinates(b)
    _gravity(b)
    _body_names(b)
    c = b.lay.canvas
    for (runs, tex, at, prefer), ref in b.lay.pending:
        c.label(runs, tex, at, prefer=prefer, ref=ref, size=14.0)
    b.lay.pending.clear()
