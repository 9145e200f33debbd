"""How each transformer is drawn and where it puts the groups it leads to.

A gear's mate meshes beside it, a drum's cable leaves the rim tangentially
and hangs, a movable pulley hangs in its rope (or sits between two ropes
already drawn), a cable runs straight on or turns round a fixed pulley (and
onto an incline), a lever is a bar on a pivot with its arms dimensioned.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.present.draw.schematic import layout
>>> s = eg.load("systems/4.16_lever.toml")
>>> [g.kind for g in layout(s).canvas.glyphs if g.name == "lever"][:1]
['lever']
"""

from __future__ import annotations

import math

from eomgen.model import GROUND
from eomgen.model.transformers import Cable, Drum, Gear, Lever, Pivot, Pulley
from eomgen.present.draw import glyphs as G
from eomgen.present.draw.parts import element_label, lengths, symbol_label
from eomgen.present.draw.scene import Circle, Line
from eomgen.present.draw.schematic import DOWN, LEFT, RIGHT, UP, Body, _add, _neg, _perp

__all__ = ["attach"]

Point = tuple[float, float]
ROPE = 80.0


def _label(b, name: str, at: Point, prefer=("right", "left", "below", "above"), runs=None) -> None:
    if runs is None:
        runs = element_label(b.s.element(name))
    b.lay.pending.append(((runs[0], runs[1], at, prefer), name))


def _rope(b, name: str, pts: list[Point]) -> None:
    b.lay.canvas.glyph("rope", name, [Line(pts, width=1.3)], [])


def _pulley_glyph(b, name: str, c: Point, r: float, *, fixed: bool) -> None:
    prims, sh = G.disk(c[0], c[1], r, fill="white")
    b.lay.canvas.glyph("pulley", name, prims, sh)


def _free(b, shapes) -> bool:
    return b.lay.shapes_free(list(shapes))


def attach(b, tr: object, gi: int) -> list[int]:
    """Draw transformer ``tr`` and place the groups it reaches from group ``gi``."""
    bodies: dict[str, Body] = b.lay.bodies
    before = set(b.placed_groups)
    match tr:
        case Gear():
            _gear(b, tr, bodies)
        case Drum():
            _drum(b, tr, bodies)
        case Pulley():
            _pulley(b, tr, bodies)
        case Cable():
            _cable(b, tr, bodies)
        case Lever():
            _lever(b, tr, bodies)
    return [g for g in b.placed_groups if g not in before]


def _both_placed_link(b, tr, p: Body, q: Body) -> None:
    _rope(b, tr.name, [p.center, q.center])
    b.lay.canvas.glyphs[-1] = type(b.lay.canvas.glyphs[-1])(
        "link", tr.name, (Line([p.center, q.center], width=1.0, dash=True),), ()
    )
    mid = ((p.x + q.x) / 2, (p.y + q.y) / 2)
    _label(b, tr.name, mid)


def _gear(b, tr: Gear, bodies) -> None:
    a, c = tr.between
    if a in bodies and c in bodies:
        _both_placed_link(b, tr, bodies[a], bodies[c])
        return
    parent, mate = (a, c) if a in bodies else (c, a)
    P = bodies[parent]
    r_mate = b.rotor_radius(mate)
    for d in (RIGHT, DOWN, LEFT, UP):
        key = f"{round(d[0])},{round(d[1])}"
        if key in P.used:
            continue
        center = _add(P.center, d, P.hu + r_mate)
        if _free(b, [G.circle_shape(center[0], center[1], r_mate - 1)]):
            break
    P.used.add(key)
    b.place_group(b.group_of[mate], mate, center, d, ground_end=True)
    M = bodies[mate]
    M.used.add(f"{round(-d[0])},{round(-d[1])}")
    contact = _add(P.center, d, P.hu)
    b.lay.sides[(tr.name, parent)] = d
    b.lay.sides[(tr.name, mate)] = _neg(d)
    _label(b, tr.name, contact, ("above", "below") if abs(d[0]) > 0.5 else ("right", "left"))


def _drum(b, tr: Drum, bodies) -> None:
    shaft, line = tr.between
    r = b.radius[f"{tr.name}:r"]
    if shaft in bodies and line not in bodies:
        S = bodies[shaft]
        side = RIGHT if "rope-right" not in S.used else LEFT
        S.used.add("rope-right" if side == RIGHT else "rope-left")
        rim = _add(S.center, side, r)
        end = _add(rim, DOWN, S.hu + ROPE)
        b._child(line, end, DOWN)
        L = bodies[line]
        _rope(b, tr.name, [rim, L.face(UP)])
        b.lay.sides[(tr.name, line)] = UP
        b.lay.sides[(tr.name, shaft)] = side
        _label(
            b,
            tr.name,
            _add(rim, DOWN, S.hu + 14),
            ("right", "left") if side == RIGHT else ("left", "right"),
        )
        return
    if line in bodies and shaft not in bodies:
        L = bodies[line]
        R = b.rotor_radius(shaft)
        center = _add(_add(L.center, UP, ROPE + R + L.hv), LEFT, r)
        b.place_group(b.group_of[shaft], shaft, center, LEFT, ground_end=True)
        S = bodies[shaft]
        rim = _add(S.center, RIGHT, r)
        S.used.add("rope-right")
        _rope(b, tr.name, [rim, L.face(UP)])
        b.lay.sides[(tr.name, line)] = UP
        b.lay.sides[(tr.name, shaft)] = RIGHT
        _label(b, tr.name, _add(rim, DOWN, R + 10))
        return
    _both_placed_link(b, tr, bodies[shaft], bodies[line])


def _pulley(b, tr: Pulley, bodies) -> None:
    c = tr.center
    ea, eb = tr.ends
    placed_ends = [e for e in (ea, eb) if e in bodies]
    if c not in bodies and len(placed_ends) == 2:
        A, B = bodies[ea], bodies[eb]
        left, right = (A, B) if A.x <= B.x else (B, A)
        R = max(abs(right.x - left.x) / 2, 16.0)
        cy = max(A.y + A.hv, B.y + B.hv) + 40 + R
        cx = (left.x + right.x) / 2
        _pulley_glyph(b, tr.name, (cx, cy), R, fixed=False)
        _rope(b, tr.name, [left.face(DOWN), (left.x, cy)])
        _rope(b, tr.name, [right.face(DOWN), (right.x, cy)])
        for e in (ea, eb):
            b.lay.sides[(tr.name, e)] = DOWN
        _center(b, tr, (cx, cy), R, DOWN)
        _label(b, tr.name, (cx + R * 0.7, cy + R * 0.7), ("below-right", "right", "below"))
        return
    if c in bodies:
        C = bodies[c]
        d = C.pos
        R = 22.0
        axle = _add(C.center, d, C.hu + R + 14)
        b.lay.canvas.glyph("bracket", tr.name, [Line([C.face(d), axle], width=2.0)], [])
        _pulley_glyph(b, tr.name, axle, R, fixed=False)
        b.lay.sides[(tr.name, c)] = d
        w = _perp(d)
        for e, sgn in ((ea, 1), (eb, -1)):
            tan = _add(axle, w, sgn * R)
            end = _add(tan, d, ROPE + 40)
            if e == GROUND:
                prims, sh = b._ground(_add(end, w, -12), _add(end, w, 12), d)
                b.lay.canvas.glyph("ground", GROUND, prims, sh)
                _rope(b, tr.name, [tan, end])
                continue
            if e not in bodies:
                b._child(e, end, d)
            E = bodies[e]
            _rope(b, tr.name, [tan, E.face(_neg(d)) if not E.rotational else E.center])
            b.lay.sides[(tr.name, e)] = _neg(d)
        _label(b, tr.name, _add(axle, _neg(w), R), ("right", "left", "below"))
        return
    # one end placed: the pulley hangs in its rope, the other end at the same height
    e0 = placed_ends[0] if placed_ends else None
    if e0 is None:
        return
    A = bodies[e0]
    d = A.pos if A.pos not in (UP,) else DOWN
    d = _neg(A.pos) if abs(A.pos[1]) > 0.5 else DOWN
    R = 24.0
    w = RIGHT if f"{round(RIGHT[0])},0" not in A.used else LEFT
    tan_a = _add(A.face(d), d, ROPE)
    axle = _add(tan_a, w, R)
    _pulley_glyph(b, tr.name, axle, R, fixed=False)
    _rope(b, tr.name, [A.face(d), tan_a])
    b.lay.sides[(tr.name, e0)] = d
    other = eb if e0 == ea else ea
    tan_b = _add(axle, w, R)
    top = _add(tan_b, _neg(d), ROPE + A.hu)
    if other == GROUND:
        prims, sh = b._ground(_add(top, RIGHT, -14), _add(top, RIGHT, 14), _neg(d))
        b.lay.canvas.glyph("ground", GROUND, prims, sh)
        _rope(b, tr.name, [tan_b, top])
    else:
        if other not in bodies:
            b._child(other, top, _neg(d))
        O = bodies[other]
        _rope(b, tr.name, [tan_b, O.face(d)])
        b.lay.sides[(tr.name, other)] = d
    _center(b, tr, axle, R, d)
    _label(b, tr.name, _add(axle, _neg(w), R), ("left", "right", "below"))


def _center(b, tr: Pulley, axle: Point, R: float, d: Point) -> None:
    c = tr.center
    bodies = b.lay.bodies
    if c in bodies:
        return
    gi = b.group_of[c]
    b.place_group(gi, c, axle, d, ground_end=True)
    C = bodies[c]
    if C.look == "dot":  # the pulley's axle is the body
        b.lay.canvas.glyphs = [
            g for g in b.lay.canvas.glyphs if not (g.name == c and g.kind == "node")
        ]
        C.look = "axle"
        C.hu = C.hv = R
    b.lay.sides[(tr.name, c)] = _neg(d)


def _cable(b, tr: Cable, bodies) -> None:
    a, c = tr.between
    if a in bodies and c in bodies:
        _both_placed_link(b, tr, bodies[a], bodies[c])
        return
    parent, child = (a, c) if a in bodies else (c, a)
    P = bodies[parent]
    axis = P.pos if not P.rotational else DOWN
    d = axis
    for cand in (axis, _neg(axis)):
        if f"{round(cand[0])},{round(cand[1])}" not in P.used and not _side_has_element(b, P, cand):
            d = cand
            break
    P.used.add(f"{round(d[0])},{round(d[1])}")
    b.lay.sides[(tr.name, parent)] = d
    start = P.face(d) if not P.rotational else P.center
    if P.look == "axle":
        start = _add(P.center, d, 0)
    child_vertical = child in b.vertical
    child_incline = child in b.inclines
    want = _screen_word(b, child)
    turn = False
    if want is not None and abs(want[0] * d[0] + want[1] * d[1]) > 0.5 and not child_incline:
        along = (tr.sign * P.pos[0], tr.sign * P.pos[1])
        turn = abs(want[0] - along[0]) + abs(want[1] - along[1]) > 0.5
    elif want is None and tr.sign == -1 and not child_incline:
        turn = True
    if turn:
        _u_turn(b, tr, P, child, start, d)
        return
    if child_incline:
        beta = math.radians(30)
        R = 10.0  # the rope over the guide pulley runs 2R = the block's half height above the slope
        corner = _add(start, d, ROPE)
        slope_down = (-math.cos(beta), math.sin(beta))  # from the top of the incline, down-left
        normal = (-math.sin(beta), -math.cos(beta))  # out of the slope, up-left
        axle = _add(corner, RIGHT, R) if abs(d[1]) > 0.5 else corner
        _pulley_glyph(b, tr.name + "_guide", axle, R, fixed=True)
        tan = _add(axle, normal, R)  # the rope leaves the guide pulley parallel to the slope
        mass_c = _add(tan, slope_down, ROPE + 40 + 24)
        b.lay.incline[child] = beta
        b._child(child, mass_c, slope_down)
        C = bodies[child]
        C.pos = _neg(slope_down)
        _rope(b, tr.name, [start, corner])
        _rope(b, tr.name, [tan, _add(C.center, _neg(slope_down), C.hu)])
        _incline(b, C, slope_down, normal, beta, axle, R)
        b.lay.sides[(tr.name, child)] = _neg(slope_down)
        _label(b, tr.name, _add(start, d, ROPE / 2), ("right", "left"))
        return
    if child_vertical and abs(d[0]) > 0.5:
        R = 16.0
        corner = _add(start, d, ROPE)
        axle = _add(corner, DOWN, R)
        _pulley_glyph(b, tr.name + "_guide", axle, R, fixed=True)
        prims, sh = b._ground(
            _add(axle, (d[0] * (R + 22), -14), 0), _add(axle, (d[0] * (R + 22), 14), 0), d
        )
        b.lay.canvas.glyph("ground", GROUND, prims, sh)
        b.lay.canvas.glyph("bracket", tr.name, [Line([axle, _add(axle, d, R + 22)], width=1.2)], [])
        tan = _add(axle, d, R)
        end = _add(tan, DOWN, ROPE + 10)
        b._child(child, end, DOWN)
        C = bodies[child]
        _rope(b, tr.name, [start, corner])
        _rope(b, tr.name, [tan, C.face(UP)])
        b.lay.sides[(tr.name, child)] = UP
        _label(b, tr.name, _add(start, d, ROPE / 2), ("above", "below"))
        return
    end = _add(start, d, ROPE + 30)
    b._child(child, end, d)
    C = bodies[child]
    _rope(b, tr.name, [start, C.face(_neg(d))])
    b.lay.sides[(tr.name, child)] = _neg(d)
    _label(b, tr.name, _add(start, d, ROPE / 2), ("right", "left", "above", "below"))


def _screen_word(b, n: str) -> Point | None:
    from eomgen.present.draw.parts import direction_word

    word = direction_word(b.s.coordinate(n).positive)
    return {"up": UP, "down": DOWN, "left": LEFT, "right": RIGHT}.get(word)


def _u_turn(b, tr: Cable, P: Body, child: str, start: Point, d: Point) -> None:
    """The cable runs on along ``d``, turns round a fixed pulley and comes back to ``child``."""
    bodies = b.lay.bodies
    R = 20.0
    w = _perp(d)
    if w[0] < 0 or w[1] < 0:
        w = _neg(w)
    tan = _add(start, d, ROPE)
    axle = _add(tan, w, R)
    for _ in range(6):
        if _free(b, [G.circle_shape(axle[0], axle[1], R)]):
            break
        tan = _add(tan, d, 30)
        axle = _add(tan, w, R)
    _pulley_glyph(b, tr.name + "_pulley", axle, R, fixed=True)
    hang = _add(axle, d, R + 26)
    prims, sh = b._ground(_add(hang, w, -14), _add(hang, w, 14), d)
    b.lay.canvas.glyph("ground", GROUND, prims, sh)
    b.lay.canvas.glyph("bracket", tr.name, [Line([axle, hang], width=1.2)], [])
    _rope(b, tr.name, [start, tan])
    other = _add(axle, w, R)
    end = _add(other, _neg(d), ROPE + 30)
    b._child(child, end, _neg(d))
    C = bodies[child]
    _rope(b, tr.name, [other, C.face(d)])
    b.lay.sides[(tr.name, child)] = d
    _label(b, tr.name, _add(axle, w, R + 2), ("right", "left", "above", "below"))


def _side_has_element(b, P: Body, d: Point) -> bool:
    return any(
        node == P.name and abs(v[0] - d[0]) + abs(v[1] - d[1]) < 0.1
        for (_, node), v in b.lay.sides.items()
    )


def _incline(b, C: Body, down: Point, normal: Point, beta: float, axle: Point, R: float) -> None:
    """Draw the incline under the block ``C`` (sliding along ``down``) with the angle β marked."""
    top = _add(axle, normal, -R)  # the guide pulley sits on the top corner
    under = _add(C.center, normal, -C.hv)  # the slope under the block
    along = (under[0] - top[0]) * down[0] + (under[1] - top[1]) * down[1]
    bottom = _add(top, down, along + C.hu + 70)
    corner = (top[0], bottom[1])
    pts = [top, bottom, corner]
    b.lay.canvas.glyph(
        "incline", "incline", [Line(pts, closed=True, fill="#f4f4f4", width=1.4)], [tuple(pts)]
    )
    prims, sh = b._ground(_add(bottom, LEFT, 20), _add(corner, RIGHT, 20), DOWN)
    b.lay.canvas.glyph("ground", GROUND, prims, sh)
    r = 46.0
    arc = G.arc_points(bottom[0], bottom[1], r, 0.0, math.degrees(beta), 10)
    b.lay.canvas.glyph("angle", "beta", [Line(arc, width=0.9)], [])
    beta_name = _incline_symbol(b, C.name)
    runs = symbol_label(beta_name)
    mid = G.arc_points(bottom[0], bottom[1], r + 10, 0.0, math.degrees(beta) / 2, 1)[-1]
    b.lay.pending.append(
        ((runs[0], runs[1], mid, ("right", "below-right", "above-right")), beta_name)
    )


def _incline_symbol(b, node: str) -> str:
    g = b.s.coordinate(node).gravity
    syms = sorted(str(x) for x in g.free_symbols)
    return syms[0] if syms else "beta"


def _lever(b, tr: Lever, bodies) -> None:
    a, c = tr.between
    if a in bodies and c in bodies:
        _both_placed_link(b, tr, bodies[a], bodies[c])
        return
    parent, child = (a, c) if a in bodies else (c, a)
    P = bodies[parent]
    d = P.u if abs(P.u[1]) > 0.5 else DOWN
    for cand in (d, _neg(d)):
        if f"{round(cand[0])},{round(cand[1])}" not in P.used and not _side_has_element(b, P, cand):
            d = cand
            break
    P.used.add(f"{round(d[0])},{round(d[1])}")
    w = _perp(d) if abs(d[1]) > 0.5 else DOWN
    if w[0] < 0:
        w = _neg(w)
    arms = lengths(
        b.s,
        {"l1": tr.l1, "l2": tr.l2},
        50.0,
        170.0,
        {"l1": 100.0, "l2": 100.0 if tr.l1 == tr.l2 else 150.0},
    )
    L1, L2 = max(arms["l1"], 60.0), max(arms["l2"], 60.0)
    bar_at = _add(P.face(d), d, 16.0)
    # positions along the bar (w) of end a, the pivot and end b
    if tr.pivot == Pivot.BETWEEN:
        ta, tp, tb = 0.0, L1, L1 + L2
    else:
        ta, tp, tb = 0.0, -L1, -L1 + L2
        if L2 == L1:
            tb = -L1 + L2 * 1.6
    if parent == c:  # the placed end is end b: measure from it
        ta, tp, tb = ta - tb, tp - tb, 0.0
    ends = {a: _add(bar_at, w, ta), c: _add(bar_at, w, tb)}
    pivot = _add(bar_at, w, tp)
    lo, hi = min(ta, tp, tb), max(ta, tp, tb)
    p0, p1 = _add(bar_at, w, lo), _add(bar_at, w, hi)
    shapes = []
    for s0, s1 in ((lo + 12, tp - 12), (tp + 12, hi - 12)):
        if s1 - s0 > 4:
            shapes.append(G.oriented_box(_add(bar_at, w, s0), _add(bar_at, w, s1), 3.0))
    b.lay.canvas.glyph("lever", tr.name, [Line([p0, p1], width=4.0)], shapes)
    # the pivot: a triangle on the far side from the parent, on hatched ground
    tri = [pivot, _add(_add(pivot, d, 18), w, -10), _add(_add(pivot, d, 18), w, 10)]
    b.lay.canvas.glyph(
        "pivot",
        tr.name + "_pivot",
        [Line(tri, closed=True, fill="white"), Circle(pivot[0], pivot[1], 2.5, fill="black")],
        [tuple(tri)],
    )
    base = _add(pivot, d, 18)
    prims, sh = b._ground(_add(base, w, -16), _add(base, w, 16), d)
    b.lay.canvas.glyph("ground", GROUND, prims, sh)
    b.lay.canvas.glyph("bracket", tr.name, [Line([P.face(d), bar_at], width=1.6)], [])
    b.lay.sides[(tr.name, parent)] = d
    b._child(child, _add(ends[child], d, 14.0), d)
    C = bodies[child]
    b.lay.canvas.glyph("bracket", tr.name, [Line([ends[child], C.face(_neg(d))], width=1.6)], [])
    b.lay.sides[(tr.name, child)] = _neg(d)
    C.used.add(f"{round(-d[0])},{round(-d[1])}")
    # arms dimensioned on the parent's side of the bar
    off = -9.0 if d in (DOWN, RIGHT) else 9.0
    for (t0, t1), arm in (((min(ta, tp), max(ta, tp)), tr.l1), ((min(tb, tp), max(tb, tp)), tr.l2)):
        q0, q1 = _add(bar_at, w, t0 + 3), _add(bar_at, w, t1 - 3)
        prims, sh = G.dimension(q0, q1, offset=off * (1 if w[0] > 0 else -1))
        arm_name = str(arm)
        b.lay.canvas.glyph("dimension", arm_name, prims, sh)
        from eomgen.notation import latex
        from eomgen.present.draw.text import runs_of

        mid = _add(((q0[0] + q1[0]) / 2, (q0[1] + q1[1]) / 2), _neg(d), 14)
        b.lay.pending.append(((runs_of(arm), f"${latex(arm)}$", mid, ("above", "below")), arm_name))
    _label(b, tr.name, _add(pivot, d, 30), ("right", "left", "below"))
