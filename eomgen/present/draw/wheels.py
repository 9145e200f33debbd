r"""Wheels in the schematic: a disk rolling on the ground, a pulley wheel on a fixed pivot.

A bar with a point on the ground is a disk rolling without slip: its centre
node is drawn as the wheel (as large as the lanes of its elements), on
hatched ground that stops short of any wall already drawn, the contact point
marked, its angle a curved arrow round it. A massless wheel on a fixed pivot
whose points are all at one radius is a pulley on a bracket from the
ceiling; its points hang from the rim (:mod:`~eomgen.present.draw.rigid`
places them).

Examples
--------
>>> import eomgen as eg
>>> from eomgen.present.draw.schematic import layout
>>> lay = layout(eg.load("systems/rolling_cylinder.toml"))
>>> [g.kind for g in lay.canvas.glyphs if g.name == "x"][:1]
['wheel']
"""

from __future__ import annotations

import sympy as sp

from eomgen.model import GROUND
from eomgen.model.bodies import Axis, Bar
from eomgen.present.draw import glyphs as G
from eomgen.present.draw.parts import element_label, lengths
from eomgen.present.draw.scene import Circle, Line
from eomgen.present.draw.schematic import UP, Body, _add, _neg, _perp

__all__ = ["draw_disk", "draw_pulley", "is_disk", "is_pulley", "turn", "wheel_radii"]

Point = tuple[float, float]


def is_disk(bar: Bar) -> bool:
    """Return whether ``bar`` rolls: one of its points is the ground.

    Examples
    --------
    >>> from eomgen.model import rolling_disk
    >>> is_disk(rolling_disk("d", "x", "phi", r="r", m="m", J="J"))
    True
    """
    return any(n == GROUND for n, _ in bar.points)


def is_pulley(bar: Bar) -> bool:
    """Return whether ``bar`` is drawn as a pulley wheel: massless, on a fixed pivot, points at one radius.

    Examples
    --------
    >>> r = sp.Symbol("r", positive=True)
    >>> is_pulley(Bar("p", angle="phi", m=0, J="J", points={"y1": -r, "y2": r}))
    True
    """
    if bar.pivot != GROUND or bar.cm != 0 or bar.axis != Axis.HORIZONTAL or not bar.points:
        return False
    radii = {sp.simplify(abs(s)) for _, s in bar.points}
    return len(radii) == 1 and bar.m == 0


def wheel_radii(builder) -> dict[str, float]:
    """Return the drawing radius of each translational node that is a rolling disk's centre.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.present.draw.schematic import Builder
    >>> list(wheel_radii(Builder(eg.load("systems/rolling_cylinder.toml"))))
    ['x']
    """
    out = {}
    for bar in builder.s.bodies:
        if is_disk(bar) and bar.pivot != GROUND:
            r = next(abs(s) for n, s in bar.points if n == GROUND)
            out[bar.pivot] = lengths(builder.s, {"r": r}, 28.0, 34.0, {"r": 30.0})["r"]
    return out


def turn(b, bar: Bar, C: Point, r: float, sense: int) -> None:
    """Draw the bar's angle as a curved arrow round the circle of radius ``r`` at ``C``, with its name.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.present.draw.schematic import Builder
    >>> b = Builder(eg.load("systems/rolling_cylinder.toml"))
    >>> turn(b, b.s.bodies[0], (0.0, 0.0), 30.0, -1)
    >>> b.lay.canvas.glyphs[-1].name
    'phi'
    """
    from eomgen.present.draw.decorate import turn_arrow
    from eomgen.present.draw.parts import symbol_label

    B = Body(bar.angle, True, C[0], C[1], hu=r, hv=r)
    head = turn_arrow(b.lay.canvas, B, sense, "coordinate", bar.angle)
    runs, tex = symbol_label(bar.angle)
    b.lay.pending.append(((runs, tex, head, ("right", "above", "left", "below")), bar.angle))


def draw_disk(b, bar: Bar, O: Point, R: float, w: Point, n: Point, sense: int) -> None:
    """Draw a disk rolling on hatched ground at its contact point (``w`` points away from it).

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.present.draw.schematic import Builder
    >>> b = Builder(eg.load("systems/rolling_cylinder.toml"))
    >>> draw_disk(b, b.s.bodies[0], (0.0, 0.0), 30.0, (0.0, -1.0), (1.0, 0.0), -1)
    >>> sorted({g.kind for g in b.lay.canvas.glyphs})
    ['coordinate', 'ground', 'wheel']
    """
    c = b.lay.canvas
    B = b.lay.bodies.get(bar.pivot)
    if B is None or B.look != "wheel":  # the centre is drawn as the disk's own dot
        prims, sh = G.disk(O[0], O[1], R)
        c.glyph("wheel", bar.name, prims, sh)
    contact = _add(O, w, -R)
    along = _perp(w)
    best = None
    for left in (R + 40, R + 20, 12.0):  # as long as it runs free of walls drawn
        for right in (R + 60, R + 30, 12.0):
            p0, p1 = _add(contact, along, -left), _add(contact, along, right)
            gp, gs = b._ground(p0, p1, _neg(w))
            if best is None or all(c.free(s_, 0.0) for s_ in gs):
                best = (gp, gs)
                if all(c.free(s_, 0.0) for s_ in gs):
                    break
        else:
            continue
        break
    gp, gs = best
    gp.append(Circle(contact[0], contact[1], 2.5, fill="black"))
    c.glyph("ground", GROUND, gp, gs)
    turn(b, bar, O, R, sense)
    runs, tex = element_label(bar)
    b.lay.pending.append(((runs, tex, _add(O, w, R), ("above", "right", "left")), bar.name))
    del along, n


def draw_pulley(b, bar: Bar, O: Point, R: float, sense: int) -> None:
    """Draw a pulley wheel on a bracket from the ceiling, with its angle.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.present.draw.schematic import Builder
    >>> b = Builder(eg.load("systems/atwood_massive_pulley.toml"))
    >>> draw_pulley(b, b.s.bodies[0], (0.0, 0.0), 40.0, 1)
    >>> [g.kind for g in b.lay.canvas.glyphs]
    ['pulley', 'bracket', 'ground', 'coordinate']
    """
    c = b.lay.canvas
    prims, sh = G.disk(O[0], O[1], R, fill="#eeeeee")
    c.glyph("pulley", bar.name, prims, sh)
    top = (O[0], O[1] - R - 34)
    c.glyph(
        "bracket", bar.name, [Line([O, top], width=2.0)], [G.oriented_box(_add(O, UP, R), top, 2.0)]
    )
    gp, gs = b._ground((top[0] - 24, top[1]), (top[0] + 24, top[1]), UP)
    c.glyph("ground", GROUND, gp, gs)
    turn(b, bar, O, R, sense)
    runs, tex = element_label(bar)
    b.lay.pending.append(((runs, tex, O, ("left", "right", "above")), bar.name))
