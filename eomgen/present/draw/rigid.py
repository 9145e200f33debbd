r"""Rigid bodies in the schematic: a bar as a rod on its pivot, a rolling disk, a pulley wheel.

A :class:`~eomgen.model.Bar` is drawn in its reference position, as a
textbook figure shows it:

* its **direction** on screen ``w`` (from the pivot :math:`O` toward positive
  :math:`s`) follows its ``axis``: hanging (``down``), standing (``up``), or
  across its pivot's motion (a horizontal bar on a vertical coordinate, the
  half car); a rolling disk has its contact point below its centre;
* its **transverse direction** ``n`` (where the points at positive
  :math:`s` move when :math:`\theta` grows) is the pivot coordinate's
  direction, or, on a fixed pivot, the angle's sense turned from ``w``; a
  point whose own coordinate is positive the other way is drawn at
  :math:`-s` (so that :math:`x_P = s\theta` reads right);
* a **fixed pivot** is the lever's triangle on hatched ground, on the far
  side from the bar; a **moving pivot** is its node (a dot, or the cart the
  bar stands on); the **centre of mass** is the quartered circle (a bob for
  a point mass, ``J = 0``); the **named points** are dots on the rod from
  which their chains (springs, dampers, masses) go on, dimensioned from
  :math:`O`; the **angle** is an arc arrow at the pivot with its name;
* a bar with a point on the ground is a **disk rolling** on hatched ground
  (its centre is the pivot node, drawn as a wheel; the contact point marked);
  a massless wheel on a fixed pivot whose points are all at one radius is a
  **pulley** with its rope, the points hanging from its rim.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.present.draw.schematic import layout
>>> lay = layout(eg.load("systems/pendulum_simple.toml"))
>>> sorted(g.kind for g in lay.canvas.glyphs if g.name == "pendulum")
['bar', 'pin', 'pivot']
"""

from __future__ import annotations

import itertools
import math

import sympy as sp

from eomgen.model import GROUND
from eomgen.model.bodies import Axis, Bar
from eomgen.model.transformers import Sense
from eomgen.present.draw import glyphs as G
from eomgen.present.draw.parts import direction_word, element_label, lengths
from eomgen.present.draw.scene import Circle, Line, rect
from eomgen.present.draw.schematic import DOWN, LEFT, RIGHT, UP, Body, _add, _neg, _perp
from eomgen.present.draw.wheels import draw_disk, draw_pulley, is_disk, is_pulley

__all__ = ["angle_groups", "place"]

Point = tuple[float, float]
ROPE = 70.0
GAP = 12.0  # the rod's outline stops this far short of a point drawn on it


def _ccw(u: Point) -> Point:
    """``u`` turned a quarter counter-clockwise on screen (y down)."""
    return (u[1], -u[0])


def _cw(u: Point) -> Point:
    return (-u[1], u[0])


def _dot(p: Point, q: Point) -> float:
    return p[0] * q[0] + p[1] * q[1]


def _screen(b, n: str) -> Point | None:
    word = direction_word(b.s.coordinate(n).positive)
    return {"up": UP, "down": DOWN, "left": LEFT, "right": RIGHT}.get(word)


def _sign(b, ex: sp.Expr) -> int:
    try:
        v = float(sp.sympify(ex).xreplace(b.s.values()))
        return -1 if v < 0 else 1
    except (TypeError, ValueError):
        return -1 if ex.could_extract_minus_sign() else 1


def angle_groups(builder) -> set[int]:
    """Return the groups that are only a bar's angle (drawn as its arc arrow, not as a rotor).

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.present.draw.schematic import Builder
    >>> b = Builder(eg.load("systems/pendulum_simple.toml"))
    >>> [b.groups[i] for i in angle_groups(b)]
    [['theta']]
    """
    angles = {bar.angle for bar in builder.s.bodies}
    return {i for i, g in enumerate(builder.groups) if set(g) <= angles}


def _trivial(builder, n: str) -> bool:
    """A node on its own: no element but the bar's (and gravity) acts on it."""
    g = builder.groups[builder.group_of[n]]
    return (
        len(g) == 1
        and not builder.masses.get(n)
        and not any(n in e.between for e in builder.s.branches)
        and not any(src.at == n for src in builder.s.sources)
    )


def _free_spot(builder) -> Point:
    shapes = [s for g in builder.lay.canvas.glyphs for s in g.shapes]
    if not shapes:
        return (0.0, 0.0)
    from eomgen.present.draw.scene import bounds

    box = bounds(shapes)
    return (box[2] + 160.0, 0.0)


def place(builder) -> list[int]:
    """Draw every bar of the system and the groups on its points; return the groups placed.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.present.draw.schematic import Builder
    >>> b = Builder(eg.load("systems/half_car.toml"))
    >>> len(place(b)) > 0
    True
    """
    before = set(builder.placed_groups)
    for bar in builder.s.bodies:
        _bar(builder, bar)
    return [g for g in builder.placed_groups if g not in before]


def _directions(builder, bar: Bar) -> tuple[Point, Point]:
    """The bar's screen direction ``w`` and transverse direction ``n``."""
    pivot_dir = _screen(builder, bar.pivot) if bar.pivot != GROUND else None
    sense = builder.s.coordinate(bar.angle).sense
    if bar.axis == Axis.DOWN:
        w = DOWN
    elif bar.axis == Axis.UP:
        w = UP
    elif is_disk(bar):
        r = next(s for n, s in bar.points if n == GROUND)
        w = UP if _sign(builder, r) < 0 else DOWN
    else:
        w = RIGHT
        if pivot_dir is not None and abs(_dot(pivot_dir, w)) > 0.5:
            w = DOWN
    if pivot_dir is not None and abs(_dot(pivot_dir, w)) < 0.5:
        n = pivot_dir
    else:
        n = _cw(w) if sense == Sense.CW else _ccw(w)
    return w, n


def _positions(builder, bar: Bar, n: Point, radius: float | None) -> dict[str, float]:
    """Screen positions along ``w`` of the centre of mass and the points (by key)."""
    exprs = {}
    if bar.cm != 0:
        exprs["cm"] = bar.cm
    for node, s in bar.points:
        if node != GROUND:
            exprs[node] = s
    if not exprs:
        return {}
    distinct = sorted({sp.srepr(abs(e)) for e in exprs.values()})
    default = {k: 70.0 + 40.0 * distinct.index(sp.srepr(abs(e))) for k, e in exprs.items()}
    size = lengths(builder.s, {k: abs(e) for k, e in exprs.items()}, 50.0, 130.0, default)
    out = {}
    for k, e in exprs.items():
        p = _sign(builder, e) * (radius if radius is not None else size[k])
        if k != "cm":
            d = _screen(builder, k)
            if d is not None and _dot(d, n) < -0.5:
                p = -p
        out[k] = p
    return out


def _pivot_body(builder, bar: Bar, at: Point, w: Point, n: Point) -> Point:
    """Place the bar's pivot: return :math:`O` on screen."""
    b = builder
    if bar.pivot == GROUND:
        return at
    B = b.lay.bodies.get(bar.pivot)
    gi = b.group_of[bar.pivot]
    if B is None and not _trivial(b, bar.pivot):  # its chain runs along its motion, n
        b.place_group(
            gi, None, at, n if abs(_dot(n, w)) < 0.5 else b._root_axis(gi), ground_end=False
        )
        B = b.lay.bodies[bar.pivot]
    if B is None and is_disk(bar):  # a free wheel: the centre node is the disk
        R = b.wheel[bar.pivot]
        B = Body(bar.pivot, False, at[0], at[1], n, n, R, R, bar.m != 0, look="wheel")
        b.lay.bodies[bar.pivot] = B
        b.placed_groups.add(gi)
        b.lay.canvas.glyph("wheel", bar.pivot, *G.disk(at[0], at[1], R))
        return at
    if B is None:  # the pivot is a point of the bar itself (a free body's reference point)
        r = 7.0 if bar.cm == 0 and bar.m != 0 else 3.5
        B = Body(bar.pivot, False, at[0], at[1], n, n, r, r, bar.m != 0, look="dot")
        b.lay.bodies[bar.pivot] = B
        b.placed_groups.add(gi)
        if bar.cm == 0 and bar.m != 0:
            prims, sh = _cm_mark(at, r)
        else:
            prims, sh = G.dot(at[0], at[1])
        b.lay.canvas.glyph("node", bar.pivot, prims, sh)
        # a bar across its pivot's motion has its dimensions on the n side: the arrow points up at it
        _point_arrow(b, B, n, under=abs(_dot(w, n)) < 0.5 and abs(n[1]) > 0.5)
        return at
    B.massive = B.massive or bar.m != 0  # the bar's mass moves with its pivot
    if B.look == "wheel":
        return B.center
    if not (abs(w[1]) > 0.5 and abs(B.u[1]) < 0.5) and bar.pivot not in b.lay.arrows:
        _point_arrow(b, B, n)  # off the rod that passes through it
    if not B.rotational and abs(w[1]) > 0.5 and abs(B.u[1]) < 0.5:  # a cart: hinged on its face
        B.used.add(f"{round(w[0])},{round(w[1])}")
        _cart_wheels(b, B, w)
        return B.face(w)
    return B.center


def _point_arrow(b, B: Body, n: Point, *, under: bool = False) -> None:
    """A point's coordinate: an arrow along ``n`` standing on it (``under``: pointing at it from the other side)."""
    from eomgen.present.draw.parts import symbol_label

    c = b.lay.canvas
    v = _perp(n)
    for off, d in [
        (o, d)
        for o in (0.0, 16.0, -16.0, 32.0, -32.0)
        for d in ((_neg(n), n) if under else (n, _neg(n)))
    ]:
        base = _add(B.center, v, off)
        p0, p1 = _add(base, d, B.hu + 4), _add(base, d, B.hu + 40)
        prims, sh = G.arrow(p0, p1) if d == n else G.arrow(p1, p0)
        if all(c.free(s, 1.5) for s in sh):
            c.glyph("coordinate", B.name, prims, sh)
            head = p1 if d == n else p0
            runs, tex = symbol_label(B.name)
            b.lay.pending.append(((runs, tex, head, ("right", "left", "above", "below")), B.name))
            b.lay.arrows.add(B.name)
            return


def _cart_wheels(b, B: Body, w: Point) -> None:
    """Two wheels under a cart (opposite the bar) on hatched ground."""
    down = _neg(w)
    base = B.face(down)
    u = B.u
    prims = []
    for s in (-0.55, 0.55):
        c = _add(_add(base, u, s * B.hu * 1.6), down, 6.0)
        prims.append(Circle(c[0], c[1], 6.0, fill="white", width=1.4))
    shape = G.oriented_box(
        _add(_add(base, u, -B.hu), down, 6), _add(_add(base, u, B.hu), down, 6), 6.0
    )
    b.lay.canvas.glyph("wheels", B.name, prims, [shape])
    floor = _add(base, down, 12.5)
    gp, gs = b._ground(_add(floor, u, -B.hu - 30), _add(floor, u, B.hu + 30), down)
    b.lay.canvas.glyph("ground", GROUND, gp, gs)
    B.used.add(f"{round(down[0])},{round(down[1])}")


def _cm_mark(c: Point, r: float = 7.0) -> tuple[list, list]:
    """The centre-of-mass symbol: a circle with two opposite quarters filled."""
    x, y = c
    prims = [Circle(x, y, r, fill="white", width=1.2)]
    for a0 in (0, 180):
        pts = [c, *G.arc_points(x, y, r, a0, a0 + 90, 6)]
        prims.append(Line(pts, closed=True, fill="black", width=0.6))
    return prims, [rect(x - r, y - r, x + r, y + r)]


def _bar(builder, bar: Bar) -> None:
    b = builder
    w, n = _directions(b, bar)
    disk, pulley = is_disk(bar), is_pulley(bar)
    radius = None
    if pulley:
        r = abs(bar.points[0][1])
        radius = lengths(b.s, {"r": r}, 40.0, 44.0, {"r": 42.0})["r"]
    O = _pivot_body(b, bar, _free_spot(b), w, n)
    if disk and bar.pivot in b.wheel:
        radius = b.wheel[bar.pivot]
    pos = _positions(b, bar, n, radius if pulley else None)
    sense = 1 if _dot(_ccw(w), n) > 0.5 else -1
    if disk:
        draw_disk(b, bar, O, radius or 30.0, w, n, sense)
    elif pulley:
        draw_pulley(b, bar, O, radius, sense)
    else:
        _rod(b, bar, O, w, n, pos, sense)
    _points(b, bar, O, w, n, pos, pulley=pulley)
    # the angle as a body at the pivot (its arrow is drawn; torques and free-body diagrams use it)
    r = (radius or 30.0) if (disk or pulley) else 16.0
    look = "disk" if (disk or pulley) else "bar"  # a free-body diagram draws the rod
    A = Body(bar.angle, True, O[0], O[1], w, w, r, r, bar.inertia != 0, sense, look=look)
    b.lay.bodies.setdefault(bar.angle, A)
    b.lay.arrows.add(bar.angle)


def _fixed_pivot(b, bar: Bar, O: Point, d: Point) -> None:
    """The lever's fixed pivot: a triangle from ``O`` along ``d`` on hatched ground."""
    w = _perp(d)
    tri = [O, _add(_add(O, d, 18), w, -10), _add(_add(O, d, 18), w, 10)]
    b.lay.canvas.glyph(
        "pivot",
        bar.name,
        [Line(tri, closed=True, fill="white"), Circle(O[0], O[1], 2.5, fill="black")],
        [tuple(tri)],
    )
    base = _add(O, d, 18)
    prims, sh = b._ground(_add(base, w, -16), _add(base, w, 16), d)
    b.lay.canvas.glyph("ground", GROUND, prims, sh)


def _rod(b, bar: Bar, O: Point, w: Point, n: Point, pos: dict[str, float], sense: int) -> None:
    c = b.lay.canvas
    cm = pos.get("cm", 0.0)
    stops = sorted({0.0, *pos.values()})
    bob = bar.J == 0 and bar.m != 0
    if bob or bar.m == 0:
        lo, hi = min(stops), max(stops)
    else:  # a distributed body: as long on both sides of its centre of mass
        half = max(abs(p - cm) for p in stops) + (12.0 if bar.pivot == GROUND else 0.0)
        lo, hi = min(cm - half, min(stops)), max(cm + half, max(stops))
    if bar.pivot == GROUND:  # a rod ends just past its fixed pivot (the support is beyond)
        lo = max(lo, -12.0)
    gaps = dict.fromkeys(stops, GAP)
    if bar.pivot != GROUND:  # the rod stops at the pivot body's outline
        P = b.lay.bodies[bar.pivot]
        if P.look != "dot" and _dot(P.face(w), w) - _dot(P.center, w) > 1:
            gaps[0.0] = (
                max(GAP, _dot(P.face(w), w) - _dot(P.center, w) + 2) if P.center == O else GAP
            )
    thick = 2.5 if bob else 8.0
    a, z = _add(O, w, lo), _add(O, w, hi)
    v = _perp(w)
    outline = [
        _add(a, v, -thick / 2),
        _add(z, v, -thick / 2),
        _add(z, v, thick / 2),
        _add(a, v, thick / 2),
    ]
    prims: list = [Line(outline, closed=True, fill="#bbbbbb" if not bob else "black", width=1.2)]
    shapes = []
    marks = sorted(stops + ([lo] if lo not in stops else []) + ([hi] if hi not in stops else []))
    for s0, s1 in itertools.pairwise(marks):
        t0 = s0 + gaps.get(s0, 0.0)
        t1 = s1 - gaps.get(s1, 0.0)
        if t1 - t0 > 4:
            shapes.append(G.oriented_box(_add(O, w, t0), _add(O, w, t1), thick / 2 + 0.5))
    for node, p in pos.items():
        if node != "cm":
            q = _add(O, w, p)
            prims.append(Circle(q[0], q[1], 3.0, fill="black"))
    if bar.pivot == GROUND:
        _fixed_pivot(b, bar, O, _neg(w) if bar.axis != Axis.HORIZONTAL else DOWN)
    c.glyph("bar", bar.name, prims, shapes)
    if bar.pivot == GROUND:
        c.glyph("pin", bar.name, [Circle(O[0], O[1], 3.0, fill="white", width=1.4)], [])
    if bar.m != 0:
        q = _add(O, w, cm)
        if bob:
            c.glyph(
                "bob",
                bar.name + "_cm",
                [Circle(q[0], q[1], 10.0, fill="#555555")],
                [G.circle_shape(q[0], q[1], 10.0)],
            )
        elif not (bar.pivot != GROUND and cm == 0):  # else the pivot node marks it
            prims, sh = _cm_mark(q)
            c.glyph("cm", bar.name + "_cm", prims, sh)
    if bar.pivot != GROUND:
        B = b.lay.bodies[bar.pivot]
        if B.look != "dot":
            c.glyph("hinge", bar.name, [Circle(O[0], O[1], 3.5, fill="white", width=1.4)], [])
    _dimensions(b, bar, O, w, n, pos)
    _angle_arc(b, bar, O, w, sense, max(abs(lo), abs(hi)))
    # the name at the centre of mass (the bob), on the side away from the dimensions
    mid = _add(O, w, cm if bar.m != 0 and abs(cm) > 1 else (lo + hi) / 2)
    runs, tex = element_label(bar)
    if abs(w[0]) > 0.5:
        prefer = ("below", "above", "right", "left")
    else:
        prefer = ("right", "left", "below") if n == RIGHT else ("left", "right", "below")
    b.lay.pending.append(((runs, tex, mid, prefer), bar.name))


def _dimensions(b, bar: Bar, O: Point, w: Point, n: Point, pos: dict[str, float]) -> None:
    """Each point's and the centre of mass's position from the pivot, on the side away from ``n``'s children."""
    from eomgen.notation import latex
    from eomgen.present.draw.text import runs_of

    exprs = {"cm": bar.cm, **dict(bar.points)}
    side = UP if abs(n[1]) > 0.5 else _neg(n)  # away from the chains hanging from the points
    v = _perp(w)
    sgn = 1 if _dot(v, side) > 0 else -1
    for key, p in sorted(pos.items(), key=lambda kv: abs(kv[1])):
        if abs(p) < 1:
            continue
        lo, hi = sorted((math.copysign(3, p), p - math.copysign(3, p)))
        q0, q1 = _add(O, w, lo), _add(O, w, hi)  # along +w: the offset is along v
        for level in range(5):
            off = sgn * (18.0 + 16.0 * level)
            prims, sh = G.dimension(q0, q1, offset=off)
            if all(b.lay.canvas.free(s, 1.0) for s in sh):
                break
        else:
            continue  # no room on that side: the dimension is left out (it only informs)
        name = f"{bar.name}:{key}"
        b.lay.canvas.glyph("dimension", name, prims, sh)
        mid = _add(((q0[0] + q1[0]) / 2, (q0[1] + q1[1]) / 2), v, off + sgn * 10)
        ex = exprs[key]
        ex = -ex if ex.could_extract_minus_sign() else ex
        prefer = (
            ("above", "below")
            if abs(w[0]) > 0.5
            else (("right", "left") if sgn * v[0] > 0 else ("left", "right"))
        )
        b.lay.pending.append(((runs_of(ex), f"${latex(ex)}$", mid, prefer), name))


def _angle_arc(b, bar: Bar, O: Point, w: Point, sense: int, length: float) -> None:
    """The angle as an arc arrow about the pivot, across the bar near its far end."""
    from eomgen.present.draw.parts import symbol_label

    c = b.lay.canvas
    base = math.degrees(math.atan2(-w[1], w[0]))  # arc angles are ccw on screen
    done = None
    for frac in (0.55, 0.7, 0.4, 0.85, 1.0, 1.2):
        r = max(30.0, length * frac)
        for a0, a1 in ((-14, 30), (-30, 14), (10, 50), (-50, -10)):
            s0, s1 = (base + a0, base + a1) if sense > 0 else (base - a0, base - a1)
            prims, sh = G.arc_arrow(O[0], O[1], r, s0, s1)
            if all(c.free(s, 1.5) for s in sh):
                done = (r, s0, s1, prims, sh)
                break
        if done:
            break
    if done is None:
        r, s0, s1 = length + 30, base - 14 * sense, base + 30 * sense
        prims, sh = G.arc_arrow(O[0], O[1], r, s0, s1)
        done = (r, s0, s1, prims, sh)
    r, s0, s1, prims, sh = done
    c.glyph("coordinate", bar.angle, prims, sh)
    head = G.arc_points(O[0], O[1], r, s0, s1, 1)[-1]
    runs, tex = symbol_label(bar.angle)
    b.lay.pending.append(((runs, tex, head, ("right", "above", "left", "below")), bar.angle))


def _points(
    b, bar: Bar, O: Point, w: Point, n: Point, pos: dict[str, float], *, pulley: bool
) -> None:
    """Place the chains that start at the bar's points (springs, dampers, masses on them)."""
    d = DOWN if abs(n[1]) > 0.5 else n
    rope = 0
    for node, _ in bar.points:
        if node == GROUND:
            continue
        P = _add(O, w, pos[node])
        gi = b.group_of[node]
        if node in b.lay.bodies:
            B = b.lay.bodies[node]
            b.lay.canvas.glyph("link", bar.name, [Line([P, B.center], width=1.0, dash=True)], [])
            continue
        if _trivial(b, node):
            B = Body(node, False, P[0], P[1], n, n, 3.5, 3.5, look="dot")
            b.lay.bodies[node] = B
            b.placed_groups.add(gi)
            b.lay.canvas.glyph("node", node, *G.dot(P[0], P[1]))
            _point_arrow(b, B, n)
            continue
        massive = bool(b.masses.get(node))
        start = _add(P, d, (ROPE + 40 * rope) if massive else 14.0)
        rope += 1 if massive else 0
        b._child(node, start, d)
        B = b.lay.bodies[node]
        kind = "rope" if pulley or massive else "bracket"
        b.lay.canvas.glyph(
            kind, bar.name, [Line([P, B.face(_neg(d))], width=1.4 if pulley else 1.6)], []
        )
        b.lay.sides[(bar.name, node)] = _neg(d)
        B.used.add(f"{round(-d[0])},{round(-d[1])}")
