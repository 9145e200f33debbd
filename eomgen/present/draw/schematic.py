"""The schematic: the system laid out like a textbook figure.

Nodes joined by springs, dampers, cords and contacts form *groups*, each
drawn as a chain along one axis (vertical when its coordinates say up/down,
carry gravity or hang from a drum, a pulley or a lever; along the slope on
an incline; horizontal otherwise), with parallel elements side by side on
*lanes* and the ground hatched at the end it is attached to. Transformers
join groups: gears mesh (the second disk at the sum of the radii), a cable
leaves a drum tangentially, a movable pulley hangs in its rope, a cable turns
round a fixed pulley, a lever is a bar on a pivot with its arms dimensioned.
The groups are placed from one root along the transformers (a tree); a
group that would overlap what is placed moves further out along its axis.

Examples
--------
>>> import eomgen as eg
>>> s = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
>>> lay = layout(s)
>>> sorted(g.name for g in lay.canvas.glyphs if g.kind in ("mass", "spring"))
['k', 'x']
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import sympy as sp

from eomgen.model import GROUND, System
from eomgen.model.elements import Contact, Cord, Damper, Domain, Spring
from eomgen.model.friction import Backlash, Friction, RotationalFriction, Stop
from eomgen.model.sources import Motion
from eomgen.model.transformers import Drum, Gear, Sense
from eomgen.present.draw import glyphs as G
from eomgen.present.draw import stops
from eomgen.present.draw.chains import (
    chain_order,
    groups,
    incline_nodes,
    node_look,
    root_group,
    transformer_nodes,
    vertical_nodes,
)
from eomgen.present.draw.chains import lanes as assign_lanes
from eomgen.present.draw.parts import direction_word, element_label, lengths
from eomgen.present.draw.scene import Canvas, Line, Shape, bounds, penetration

__all__ = ["Body", "Layout", "layout"]

Point = tuple[float, float]
PITCH = 150.0  # distance between the centres of neighbouring bodies of a chain
LANE = 30.0  # distance between parallel elements
DOWN, UP, RIGHT, LEFT = (0.0, 1.0), (0.0, -1.0), (1.0, 0.0), (-1.0, 0.0)


def _add(p: Point, q: Point, s: float = 1.0) -> Point:
    return (p[0] + q[0] * s, p[1] + q[1] * s)


def _perp(u: Point) -> Point:
    return (-u[1], u[0])


def _neg(u: Point) -> Point:
    return (-u[0], -u[1])


@dataclass
class Body:
    """A placed node: its centre, axis ``u`` (for a chain), positive direction, size."""

    name: str
    rotational: bool
    x: float
    y: float
    u: Point = RIGHT
    pos: Point = RIGHT
    hu: float = 22.0
    hv: float = 30.0
    massive: bool = False
    sense: int = 1  # rotations: +1 ccw, -1 cw on screen
    used: set[str] = field(default_factory=set)
    look: str = "mass"  # mass | plate | dot | disk | carriage | wheel
    shift: float = 0.0  # how far the centre sits off the chain's axis (across it)

    @property
    def center(self) -> Point:
        """The centre."""
        return (self.x, self.y)

    def face(self, d: Point, offset: float = 0.0) -> Point:
        """Return the point of the body's outline in direction ``d`` (a unit axis vector).

        ``offset`` moves the point across ``d``, along the perpendicular of the
        body's own axis (so both ends of a lane agree).
        """
        v = _perp(self.u)
        if abs(v[0] * d[0] + v[1] * d[1]) > 0.5:
            v = self.u
        if self.rotational or self.look == "wheel":
            r = self.hu
            w = max(-r + 1, min(r - 1, offset))
            along = math.sqrt(max(r * r - w * w, 0.0))
            return (self.x + d[0] * along + v[0] * w, self.y + d[1] * along + v[1] * w)
        half = self.hu if abs(d[0] * self.u[0] + d[1] * self.u[1]) > 0.5 else self.hv
        return (self.x + d[0] * half + v[0] * offset, self.y + d[1] * half + v[1] * offset)


@dataclass
class Layout:
    """A schematic under construction and what the free-body diagrams reuse from it."""

    system: System
    canvas: Canvas = field(default_factory=Canvas)
    bodies: dict[str, Body] = field(default_factory=dict)
    #: (element, node) -> screen direction from the node to where the element attaches
    sides: dict[tuple[str, str], Point] = field(default_factory=dict)
    incline: dict[str, float] = field(default_factory=dict)
    pending: list[tuple[tuple, str]] = field(default_factory=list)  # labels placed last
    #: coordinates whose positive direction is drawn already (a point on a bar)
    arrows: set[str] = field(default_factory=set)

    def shapes_free(self, shapes: list[Shape]) -> bool:
        placed = [s for g in self.canvas.glyphs for s in g.shapes]
        for a in shapes:
            ba = bounds([a])
            for b in placed:
                bb = bounds([b])
                if ba[2] <= bb[0] or bb[2] <= ba[0] or ba[3] <= bb[1] or bb[3] <= ba[1]:
                    continue
                if penetration(a, b) > 0.5:
                    return False
        return True


class Builder:
    """Places groups and transformers; draws bodies, elements and labels onto a canvas."""

    def __init__(self, system: System) -> None:
        self.s = system
        self.lay = Layout(system)
        self.masses: dict[str, list] = {}
        for m in system.inertials:
            self.masses.setdefault(m.at, []).append(m)
        self.prescribed = {src.at for src in system.sources if isinstance(src, Motion)}
        self.vertical = vertical_nodes(system)
        self.inclines = incline_nodes(system)
        self.radius = self._radii()
        self.group_of: dict[str, int] = {}
        self.groups = groups(system)
        for i, g in enumerate(self.groups):
            for n in g:
                self.group_of[n] = i
        self.placed_groups: set[int] = set()
        self.drawn: set[str] = set()
        from eomgen.present.draw import wheels

        self.wheel = wheels.wheel_radii(self)  # rolling disks' centres, drawn as wheels

    # -- sizes ---------------------------------------------------------------

    def _radii(self) -> dict[str, float]:
        """Drawing radius of each rotational node and of each drum/gear on it."""
        exprs: dict[str, sp.Expr] = {}
        for tr in self.s.transformers:
            if isinstance(tr, Gear):
                exprs[f"{tr.name}:a"] = tr.r_a
                exprs[f"{tr.name}:b"] = tr.r_b
            elif isinstance(tr, Drum):
                exprs[f"{tr.name}:r"] = tr.r
        default = {}
        for tr in self.s.transformers:
            if isinstance(tr, Gear):
                same = tr.r_a == tr.r_b
                default[f"{tr.name}:a"] = 30.0
                default[f"{tr.name}:b"] = 30.0 if same else 46.0
            elif isinstance(tr, Drum):
                default[f"{tr.name}:r"] = 24.0
        return lengths(self.s, exprs, 14.0, 64.0, default) if exprs else {}

    def rotor_radius(self, n: str) -> float:
        r = 26.0
        found = []
        for tr in self.s.transformers:
            if isinstance(tr, Gear):
                if tr.between[0] == n:
                    found.append(self.radius[f"{tr.name}:a"])
                if tr.between[1] == n:
                    found.append(self.radius[f"{tr.name}:b"])
            if isinstance(tr, Drum) and tr.between[0] == n:
                found.append(self.radius[f"{tr.name}:r"] + (6 if self._gear_on(n) else 0))
        return max(found) if found else r

    def _gear_on(self, n: str) -> bool:
        return any(isinstance(tr, Gear) and n in tr.between for tr in self.s.transformers)

    # -- placing a group --------------------------------------------------------

    def place_group(
        self,
        gi: int,
        start: str | None,
        at: Point,
        u: Point,
        *,
        ground_end: bool,
        pos_hint: Point | None = None,
    ) -> None:
        s = self.s
        group = self.groups[gi]
        order = chain_order(s, group, start)
        rotational = s.coordinate(order[0]).kind == Domain.ROTATIONAL
        slot = {n: i for i, n in enumerate(order)}
        nslots = len(order)
        ground_slot = nslots if ground_end else -1
        branches = [b for b in s.branches if set(b.between) & set(group)]
        local: list = []  # rotors past the first: their ground elements go down to a frame
        if rotational and nslots > 1:
            first = order[-1] if ground_end else order[0]
            local = [b for b in branches if GROUND in b.between and first not in b.between]
            branches = [b for b in branches if b not in local]
        # a one-sided element says on which side the ground is
        if start is None and nslots == 1:
            for b in branches:
                if (
                    isinstance(b, Contact | Cord)
                    and b.between[1] == GROUND
                    and isinstance(b, Contact)
                ):
                    ground_slot = nslots
        spans = []
        for b in branches:
            i, j = (slot.get(n, ground_slot) for n in b.between)
            spans.append((min(i, j), max(i, j)))
        lane_w = 18.0 if rotational else LANE
        looks = {n: node_look(s, n, self.masses, self.prescribed) for n in order}
        pads = {}
        for n in order:
            look = looks[n]
            if rotational:
                pads[slot[n]] = self.rotor_radius(n)
            elif n in self.wheel:
                pads[slot[n]] = self.wheel[n]
            elif look in ("mass", "carriage"):
                pads[slot[n]] = 20.0 if n in self.lay.incline else 30.0
            else:
                pads[slot[n]] = 3.5 if look == "dot" else 10.0
        lanes, ranges = assign_lanes(spans, pads, lane_w, symmetric=rotational)
        v = _perp(u)
        radius = (
            {
                k: max(self.rotor_radius(n), ranges[slot[n]][1] * lane_w + 12)
                for n, k in slot.items()
            }
            if rotational
            else {}
        )
        along = {}
        acc = 0.0
        for k in range(nslots):
            if rotational and k:
                acc += max(PITCH, radius[k - 1] + radius[k] + 90)
            elif k:
                acc += PITCH
            along[k] = acc
        along[-1] = -PITCH
        along[nslots] = acc + PITCH
        lanes_px = [abs(x) * lane_w for x in lanes] or [0.0]
        for attempt in range(14):
            origin = _add(at, u, 40.0 * attempt)
            bodies = {}
            for n in order:
                k = slot[n]
                lo, hi = ranges[k]
                look = looks[n]
                if rotational:
                    c = _add(origin, u, along[k])
                    r = radius[k]
                    body = Body(
                        n, True, c[0], c[1], u, u, r, r, bool(self.masses.get(n)), look=look
                    )
                    sense = s.coordinate(n).sense
                    body.sense = -1 if sense == Sense.CW else 1
                else:
                    shift = (lo + hi) / 2 * lane_w
                    c = _add(_add(origin, u, along[k]), v, shift)
                    hv = (hi - lo) / 2 * lane_w + pads[k]
                    hu = {"mass": 24.0, "carriage": 14.0, "plate": 2.5, "dot": 3.5}[look]
                    body = Body(n, False, c[0], c[1], u, u, hu, hv, look == "mass", look=look)
                    body.shift = shift
                    if n in self.wheel:  # as large as its elements' lanes
                        self.wheel[n] = max(self.wheel[n], (hi - lo) / 2 * lane_w + 12)
                        body.hu = body.hv = self.wheel[n]
                        body.look = "wheel"
                bodies[n] = body
            shapes = [self._body_shapes(b) for b in bodies.values()]
            first = _add(
                origin, u, along[min(0, ground_slot)] + (PITCH / 2 - 24 if ground_slot < 0 else 0)
            )
            last = _add(
                origin,
                u,
                along[max(nslots - 1, ground_slot)]
                - (PITCH / 2 - 24 if ground_slot >= nslots else 0),
            )
            if spans and first != last:  # the elements between the bodies, and the ground
                shapes.append([G.oriented_box(first, last, max(lanes_px) + 12)])
            if self.lay.shapes_free([x for sh in shapes for x in sh]):
                break
        for n, body in bodies.items():
            body.pos = self._positive(
                n, body, start, ground_slot >= nslots and start is None, ground_slot, slot
            )
            self.lay.bodies[n] = body
            self._draw_body(body)
        self.placed_groups.add(gi)
        # ground wall(s) and elements
        wall = _add(
            origin, u, along[ground_slot] - (PITCH / 2 - 24) * (1 if ground_slot >= nslots else -1)
        )
        ground_lanes = [
            lane for (i, j), lane in zip(spans, lanes, strict=True) if ground_slot in (i, j)
        ]
        if ground_lanes:
            lo, hi = min(ground_lanes) * lane_w - 16, max(ground_lanes) * lane_w + 16
            if rotational:
                lo, hi = min(lo, -24), max(hi, 24)
            p0, p1 = _add(wall, v, lo), _add(wall, v, hi)
            outside = 1 if ground_slot >= nslots else -1
            prims, sh = G.ground(
                p0, p1, outside=-outside if (u[0] * v[1] - u[1] * v[0]) > 0 else outside
            )
            prims, sh = self._ground(p0, p1, _add((0, 0), u, outside))
            self.lay.canvas.glyph("ground", GROUND, prims, sh)
        for b, (i, j), lane in zip(branches, spans, lanes, strict=True):
            self._draw_branch(b, i, j, lane * lane_w, order, ground_slot, wall, u, v)
        self._frame_branches(local)

    def _frame_branches(self, local: list) -> None:
        """Rotor-to-ground elements drawn down from the rotor to a frame under it."""
        count: dict[str, int] = {}
        for b in local:
            n = b.between[0] if b.between[1] == GROUND else b.between[1]
            B = self.lay.bodies[n]
            k = count.get(n, 0)
            count[n] = k + 1
            dx = (0.0, -26.0, 26.0, -52.0, 52.0)[k % 5]
            top = B.face(DOWN, dx)
            p0, p1 = top, (top[0], B.y + B.hu + 110)
            if isinstance(b, Spring):
                prims, sh = G.spring(p0, p1)
            else:
                prims, sh = G.damper(p0, p1)
            self.lay.canvas.glyph(type(b).__name__.lower(), b.name, prims, sh)
            gp, gs = self._ground((p1[0] - 9, p1[1]), (p1[0] + 9, p1[1]), DOWN)
            self.lay.canvas.glyph("ground", GROUND, gp, gs)
            self.lay.sides[(b.name, n)] = DOWN
            runs, tex = element_label(b)
            mid = ((p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2)
            self.lay.pending.append(((runs, tex, mid, ("right", "left")), b.name))

    def _ground(self, p0: Point, p1: Point, out: Point) -> tuple[list, list]:
        """A ground line whose hatches point away along ``out``."""
        dx, dy = p1[0] - p0[0], p1[1] - p0[1]
        n = math.hypot(dx, dy) or 1
        v = (-dy / n, dx / n)
        side = 1 if v[0] * out[0] + v[1] * out[1] > 0 else -1
        return G.ground(p0, p1, outside=side)

    def _body_shapes(self, b: Body) -> list[Shape]:
        if b.rotational or b.look == "wheel":
            return [G.circle_shape(b.x, b.y, b.hu)]
        u, v = b.u, _perp(b.u)
        pts = [_add(_add(b.center, u, su * b.hu), v, sv * b.hv) for su in (-1, 1) for sv in (-1, 1)]
        return [G.hull(pts)]

    def _positive(
        self,
        n: str,
        b: Body,
        start: str | None,
        ground_at_end: bool,
        ground_slot: int,
        slot: dict[str, int],
    ) -> Point:
        if b.rotational:
            return b.u
        word = direction_word(self.s.coordinate(n).positive)
        u = b.u
        if n in self.lay.incline:
            return u if word != "down" else _neg(u)
        screen = {"up": UP, "down": DOWN, "left": LEFT, "right": RIGHT}.get(word)
        if screen is not None and abs(screen[0] * u[0] + screen[1] * u[1]) > 0.5:
            return screen
        if word == "toward":
            if start is not None:
                return _neg(u)
            return u if ground_slot > slot[n] else _neg(u)
        return u

    # -- bodies and elements ------------------------------------------------------

    def _draw_body(self, b: Body) -> None:
        c = self.lay.canvas
        if b.rotational:
            teeth = self._gear_on(b.name)
            fill = "#eeeeee" if b.massive else "white"
            prims, sh = G.disk(b.x, b.y, b.hu, fill=fill, teeth=teeth)
            for tr in self.s.transformers:
                if isinstance(tr, Drum) and tr.between[0] == b.name:
                    r = self.radius[f"{tr.name}:r"]
                    if abs(r - b.hu) > 2:
                        prims.insert(1, G.Circle(b.x, b.y, r, width=1.2))
            c.glyph("rotor", b.name, prims, sh)
            return
        if b.look == "wheel":
            prims, sh = G.disk(b.x, b.y, b.hu)
            c.glyph("wheel", b.name, prims, sh)
            return
        if b.look == "dot":
            prims, sh = G.dot(b.x, b.y)
        elif b.look == "plate":
            prims, sh = G.plate(b.x, b.y, b.hv, vertical_axis=abs(b.u[1]) > 0.5)
        else:
            angle = math.atan2(b.u[1], b.u[0])
            prims, sh = G.mass(b.x, b.y, 2 * b.hu, 2 * b.hv, angle=angle)
            if b.look == "carriage":
                prims[0] = Line(prims[0].points, closed=True, fill="#cccccc", width=1.6)
        c.glyph(
            "mass" if b.look == "mass" else ("carriage" if b.look == "carriage" else "node"),
            b.name,
            prims,
            sh,
        )

    def _draw_branch(
        self,
        b: object,
        i: int,
        j: int,
        offset: float,
        order: list[str],
        ground_slot: int,
        wall: Point,
        u: Point,
        v: Point,
    ) -> None:
        def end(k: int, toward: Point) -> Point:
            if k == ground_slot:
                return _add(wall, v, offset)
            body = self.lay.bodies[order[k]]
            return body.face(toward, offset - body.shift)

        p0 = end(i, u)
        p1 = end(j, _neg(u))
        name = b.name  # type: ignore[attr-defined]
        for n in b.between:  # type: ignore[attr-defined]
            if n != GROUND:
                k = order.index(n)
                other = j if k == i else i
                self.lay.sides[(name, n)] = u if other > k else _neg(u)
        if isinstance(b, Contact):
            prims, sh = self._contact(p0, p1, b, i == ground_slot, u, v)
        elif isinstance(b, RotationalFriction):  # a disc brake (one end on the frame) or clutch
            grounded = 1 if i == ground_slot else 2 if j == ground_slot else 0
            prims, sh = stops.clutch_plates(p0, p1, grounded=grounded)
        elif isinstance(b, Friction):
            prims, sh = stops.friction_pad(p0, p1)
        elif isinstance(b, Stop):
            prims, sh = stops.stop(p0, p1, body_first=j == ground_slot)
        elif isinstance(b, Backlash):
            prims, sh = stops.backlash(p0, p1)
        elif isinstance(b, Cord):
            prims, sh = G.spring(p0, p1, amplitude=5.0, coils=8)
            prims = [Line(p.points, width=1.2, dash=False) for p in prims]
        elif isinstance(b, Spring):
            prims, sh = G.spring(p0, p1)
        elif isinstance(b, Damper):
            prims, sh = G.damper(p0, p1)
        else:
            prims, sh = [Line([p0, p1])], []
        kind = type(b).__name__.lower()
        self.lay.canvas.glyph(kind, name, prims, sh)
        mid = ((p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2)
        runs, tex = element_label(b)
        extra = ""
        if isinstance(b, Cord) and b.slack_length != 0:
            extra = "slack"
        if isinstance(b, Contact | Stop) and b.gap != 0:
            extra = "gap"
        self.lay.pending.append(
            (
                (
                    runs,
                    tex,
                    mid,
                    ("above", "below", "right", "left")
                    if abs(u[0]) > 0.5
                    else ("right", "left", "above", "below"),
                ),
                name,
            )
        )
        if extra:
            value = b.slack_length if extra == "slack" else b.gap  # type: ignore[attr-defined]
            from eomgen.notation import latex
            from eomgen.present.draw.text import Run, runs_of

            r2 = (Run(f"{extra} "), *runs_of(value))
            t2 = rf"\text{{{extra} }}${latex(value)}$".replace(
                r"\text{" + extra + " }$", rf"{extra} $"
            )
            self.lay.pending.append(
                ((r2, t2, _add(mid, v, 20), ("below", "above", "right", "left")), name)
            )

    def _contact(
        self, p0: Point, p1: Point, b: Contact, ground_first: bool, u: Point, v: Point
    ) -> tuple[list, list]:
        """A spring (and damper) on a pad that stops short of the ground by the gap."""
        gap = 12.0
        a, z = (p1, p0) if ground_first else (p0, p1)  # a: body side, z: ground side
        dx, dy = z[0] - a[0], z[1] - a[1]
        n = math.hypot(dx, dy) or 1
        d = (dx / n, dy / n)
        pad = _add(z, d, -gap)
        w = _perp(d)
        prims: list = []
        shapes: list = []
        has_c = b.c != 0
        offs = (-9.0, 9.0) if has_c else (0.0,)
        for k, o in enumerate(offs):
            q0, q1 = _add(a, w, o), _add(pad, w, o)
            if k == 0:
                pr, sh = G.spring(q0, q1, amplitude=5.0, coils=5)
            else:
                pr, sh = G.damper(q0, q1, half=6.0)
            prims += pr
            shapes += sh
        if has_c:
            prims.append(Line([_add(a, w, -9), _add(a, w, 9)], width=1.6))
        prims.append(Line([_add(pad, w, -16), _add(pad, w, 16)], width=3.0))
        return prims, shapes

    # -- transformers -----------------------------------------------------------

    def run(self) -> Layout:
        from eomgen.present.draw import rigid

        s = self.s
        self.placed_groups |= rigid.angle_groups(self)
        carried = rigid.place(self)  # the bars, their pivots and the chains on their points
        unplaced = [i for i in range(len(self.groups)) if i not in self.placed_groups]
        queue = deque(carried)
        if not carried and unplaced:
            root = root_group(s, self.groups)
            if root in self.placed_groups:
                root = unplaced[0]
            for n in self.groups[root]:
                if n in self.inclines:
                    self.lay.incline[n] = math.radians(30)
            u = self._root_axis(root)
            self.place_group(root, None, (0.0, 0.0), u, ground_end=False)
            queue = deque([root])
        done: set[str] = set()
        while queue:
            gi = queue.popleft()
            for tr in s.transformers:
                if tr.name in done:
                    continue
                nodes = [n for n in transformer_nodes(tr) if n != GROUND]
                if not any(self.group_of[n] == gi for n in nodes):
                    continue
                done.add(tr.name)
                new = self.attach(tr, gi)
                for g in new:
                    if g not in self.placed_groups:
                        continue
                    queue.append(g)
            if not queue:
                rest = [i for i in range(len(self.groups)) if i not in self.placed_groups]
                if rest:
                    box = bounds(
                        [s_ for g in self.lay.canvas.glyphs for s_ in g.shapes] or [((0, 0),)]
                    )
                    self.place_group(
                        rest[0],
                        None,
                        (box[2] + PITCH, 0.0),
                        self._root_axis(rest[0]),
                        ground_end=False,
                    )
                    queue.append(rest[0])
        for tr in s.transformers:
            if tr.name not in done:
                self.attach(tr, -1)
        self.decorate()
        return self.lay

    def _root_axis(self, gi: int) -> Point:
        g = self.groups[gi]
        if any(n in self.vertical for n in g):
            # hanging (gravity along +x, positive down) from the ground above, else standing on it
            for n in g:
                c = self.s.coordinate(n)
                if c.gravity == 1 or direction_word(c.positive) == "down":
                    return DOWN
            return (
                UP
                if any(GROUND in b.between and set(b.between) & set(g) for b in self.s.branches)
                else DOWN
            )
        return RIGHT

    def _free_dir(self, b: Body, prefs: list[Point]) -> Point:
        for d in prefs:
            key = _side_key(b, d)
            if key not in b.used:
                return d
        return prefs[0]

    def _mark(self, b: Body, d: Point) -> None:
        b.used.add(_side_key(b, d))

    def _child(self, n: str, at: Point, u: Point) -> None:
        gi = self.group_of[n]
        if gi in self.placed_groups:
            return
        if n in self.inclines:
            self.lay.incline[n] = math.radians(30)
        self.place_group(gi, n, at, u, ground_end=True)

    def attach(self, tr: object, gi: int) -> list[int]:
        """Draw ``tr`` from its placed node(s) and place the groups it leads to; return them."""
        from eomgen.present.draw import transform

        return transform.attach(self, tr, gi)

    def decorate(self) -> None:
        from eomgen.present.draw import decorate

        decorate.finish(self)


def _side_key(b: Body, d: Point) -> str:
    return f"{round(d[0])},{round(d[1])}"


def layout(system: System) -> Layout:
    """Lay out the schematic of ``system``; return the layout (its canvas holds the glyphs).

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Damper("c", between=("x", eg.GROUND))))
    >>> layout(s).bodies["x"].look
    'mass'
    """
    return Builder(system).run()
