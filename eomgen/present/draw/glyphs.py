"""Glyph geometry: springs, dampers, masses, disks, ground, arrows, pulleys, levers, inclines.

Each function returns ``(primitives, shapes)`` for one glyph in drawing units
(y down). Shapes are convex polygons around the visible part that must not
overlap anything else; leads (the short lines that connect a glyph to its
bodies) are left out of them so that connected glyphs may touch.

Examples
--------
>>> prims, shapes = spring((0, 0), (100, 0))
>>> len(shapes)
1
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from eomgen.present.draw.scene import Circle, Line, Primitive, Shape, rect

__all__ = [
    "arc_arrow",
    "arrow",
    "damper",
    "dimension",
    "disk",
    "ground",
    "hull",
    "mass",
    "oriented_box",
    "spring",
]

Point = tuple[float, float]
Parts = tuple[list[Primitive], list[Shape]]


def _unit(p0: Point, p1: Point) -> tuple[float, float, float, float, float]:
    dx, dy = p1[0] - p0[0], p1[1] - p0[1]
    n = math.hypot(dx, dy) or 1.0
    ux, uy = dx / n, dy / n
    return ux, uy, -uy, ux, n


def _at(p0: Point, u: tuple[float, float], v: tuple[float, float], s: float, w: float) -> Point:
    return (p0[0] + u[0] * s + v[0] * w, p0[1] + u[1] * s + v[1] * w)


def oriented_box(p0: Point, p1: Point, half: float) -> Shape:
    """Return the rectangle of half-width ``half`` around the segment ``p0``–``p1``.

    Examples
    --------
    >>> oriented_box((0, 0), (10, 0), 2)
    ((0.0, 2.0), (10.0, 2.0), (10.0, -2.0), (0.0, -2.0))
    """
    _, _, vx, vy, _ = _unit(p0, p1)
    return (
        (p0[0] + vx * half, p0[1] + vy * half),
        (p1[0] + vx * half, p1[1] + vy * half),
        (p1[0] - vx * half, p1[1] - vy * half),
        (p0[0] - vx * half, p0[1] - vy * half),
    )


def hull(points: Sequence[Point]) -> Shape:
    """Return the convex hull of ``points`` (monotone chain), counter-clockwise.

    Examples
    --------
    >>> hull([(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5)])
    ((0, 0), (1, 0), (1, 1), (0, 1))
    """
    pts = sorted(set(points))
    if len(pts) <= 2:
        return tuple(pts)

    def cross(o: Point, a: Point, b: Point) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[Point] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return tuple(lower[:-1] + upper[:-1])


def spring(
    p0: Point, p1: Point, *, amplitude: float = 7.0, coils: int = 6, lead: float = 0.22
) -> Parts:
    """Return a zigzag spring from ``p0`` to ``p1`` (leads at both ends).

    Examples
    --------
    >>> prims, shapes = spring((0, 0), (0, 100))
    >>> len(prims[0].points) > 10
    True
    """
    ux, uy, vx, vy, n = _unit(p0, p1)
    a, b = n * lead, n * (1 - lead)
    pts = [p0, _at(p0, (ux, uy), (vx, vy), a, 0)]
    steps = 2 * coils
    for i in range(steps):
        s = a + (b - a) * (i + 0.5) / steps
        pts.append(_at(p0, (ux, uy), (vx, vy), s, amplitude if i % 2 == 0 else -amplitude))
    pts += [_at(p0, (ux, uy), (vx, vy), b, 0), p1]
    shape = oriented_box(
        _at(p0, (ux, uy), (vx, vy), a, 0), _at(p0, (ux, uy), (vx, vy), b, 0), amplitude + 1
    )
    return [Line(pts)], [shape]


def damper(p0: Point, p1: Point, *, half: float = 8.0) -> Parts:
    """Return a dashpot (cylinder and piston) from ``p0`` to ``p1``.

    Examples
    --------
    >>> len(damper((0, 0), (100, 0))[0])
    4
    """
    ux, uy, vx, vy, n = _unit(p0, p1)
    u, v = (ux, uy), (vx, vy)
    c0, c1 = n * 0.3, n * 0.7  # cylinder from c0 to c1, open towards p1
    piston = n * 0.55
    prims: list[Primitive] = [
        Line([p0, _at(p0, u, v, c0, 0)]),
        Line(
            [
                _at(p0, u, v, c1, half),
                _at(p0, u, v, c0, half),
                _at(p0, u, v, c0, -half),
                _at(p0, u, v, c1, -half),
            ]
        ),
        Line([_at(p0, u, v, piston, half - 3), _at(p0, u, v, piston, -(half - 3))], width=2.2),
        Line([_at(p0, u, v, piston, 0), p1]),
    ]
    shape = oriented_box(_at(p0, u, v, c0, 0), _at(p0, u, v, c1, 0), half + 1)
    return prims, [shape]


def mass(cx: float, cy: float, w: float, h: float, *, angle: float = 0.0) -> Parts:
    """Return a block of size ``w`` × ``h`` centred at ``(cx, cy)``, turned by ``angle`` (rad).

    Examples
    --------
    >>> mass(0, 0, 40, 20)[1][0][0]
    (-20.0, -10.0)
    """
    c, s = math.cos(angle), math.sin(angle)
    pts = [
        (cx + c * x - s * y, cy + s * x + c * y)
        for x, y in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2))
    ]
    return [Line(pts, closed=True, fill="#eeeeee", width=1.6)], [tuple(pts)]


def plate(cx: float, cy: float, half: float, *, vertical_axis: bool) -> Parts:
    """Return a massless node: a short thick bar across the chain's axis.

    Examples
    --------
    >>> plate(0, 0, 10, vertical_axis=True)[0][0].points
    ((-10.0, 0.0), (10.0, 0.0))
    """
    if vertical_axis:
        p0, p1 = (cx - half, cy), (cx + half, cy)
        shape = rect(cx - half, cy - 2.5, cx + half, cy + 2.5)
    else:
        p0, p1 = (cx, cy - half), (cx, cy + half)
        shape = rect(cx - 2.5, cy - half, cx + 2.5, cy + half)
    return [Line([p0, p1], width=3.0)], [shape]


def dot(cx: float, cy: float, r: float = 3.5) -> Parts:
    """Return a small filled dot (a massless point on a cable).

    Examples
    --------
    >>> dot(0, 0)[0][0].fill
    'black'
    """
    return [Circle(cx, cy, r, fill="black")], [rect(cx - r, cy - r, cx + r, cy + r)]


def circle_shape(cx: float, cy: float, r: float) -> Shape:
    """Return the regular 16-gon inscribed in the circle (touching circles do not overlap).

    Examples
    --------
    >>> len(circle_shape(0, 0, 10))
    16
    """
    R = r
    return tuple(
        (cx + R * math.cos(2 * math.pi * i / 16), cy + R * math.sin(2 * math.pi * i / 16))
        for i in range(16)
    )


def disk(cx: float, cy: float, r: float, *, fill: str = "#eeeeee", teeth: bool = False) -> Parts:
    """Return a rotor seen face-on: a disk with its axle (teeth marks for a gear).

    Examples
    --------
    >>> len(disk(0, 0, 20, teeth=True)[0])
    3
    """
    prims: list[Primitive] = [Circle(cx, cy, r, fill=fill, width=1.6)]
    if teeth:
        prims.append(Circle(cx, cy, r - 4, dash=True, width=0.8))
    prims.append(Circle(cx, cy, 3.0, fill="black"))
    return prims, [circle_shape(cx, cy, r)]


def ground(p0: Point, p1: Point, *, outside: int = 1, depth: float = 9.0) -> Parts:
    """Return a hatched ground line from ``p0`` to ``p1``; hatches on the ``outside`` (+1/-1) side.

    Examples
    --------
    >>> prims, shapes = ground((0, 0), (40, 0))
    >>> len(prims) > 4
    True
    """
    ux, uy, vx, vy, n = _unit(p0, p1)
    v = (vx * outside, vy * outside)
    prims: list[Primitive] = [Line([p0, p1], width=2.0)]
    k = max(2, int(n // 8))
    for i in range(k + 1):
        s = n * i / k
        a = _at(p0, (ux, uy), v, s, 0)
        b = _at(p0, (ux, uy), v, s - depth * 0.7, depth)
        prims.append(Line([a, b], width=0.9))
    pts = [p0, p1, _at(p0, (ux, uy), v, n, depth), _at(p0, (ux, uy), v, -depth * 0.7, depth)]
    return prims, [hull(pts)]


def arrow(
    p0: Point,
    p1: Point,
    *,
    width: float = 1.6,
    head: float = 9.0,
    dash: bool = False,
    color: str = "black",
) -> Parts:
    """Return a straight arrow from ``p0`` to its head at ``p1``.

    Examples
    --------
    >>> arrow((0, 0), (50, 0))[0][1].points[0]
    (50.0, 0.0)
    """
    ux, uy, vx, vy, _ = _unit(p0, p1)
    base = _at(p1, (ux, uy), (vx, vy), -head, 0)
    tip = [
        p1,
        _at(base, (ux, uy), (vx, vy), 0, head * 0.38),
        _at(base, (ux, uy), (vx, vy), 0, -head * 0.38),
    ]
    prims: list[Primitive] = [
        Line([p0, base], width=width, dash=dash, color=color),
        Line(tip, closed=True, fill=color, width=0.8, color=color),
    ]
    return prims, [oriented_box(p0, p1, head * 0.38 + 0.5)]


def arc_points(cx: float, cy: float, r: float, a0: float, a1: float, n: int = 24) -> list[Point]:
    """Return points on the arc from angle ``a0`` to ``a1`` (degrees, counter-clockwise on screen).

    Examples
    --------
    >>> [tuple(round(c) for c in p) for p in arc_points(0, 0, 10, 0, 90, 1)]
    [(10, 0), (0, -10)]
    """
    out = []
    for i in range(n + 1):
        a = math.radians(a0 + (a1 - a0) * i / n)
        out.append((cx + r * math.cos(a), cy - r * math.sin(a)))
    return out


def arc_arrow(
    cx: float,
    cy: float,
    r: float,
    a0: float,
    a1: float,
    *,
    width: float = 1.6,
    dash: bool = False,
    color: str = "black",
) -> Parts:
    """Return a curved arrow on the circle of radius ``r`` from ``a0`` to the head at ``a1`` (degrees).

    Examples
    --------
    >>> prims, shapes = arc_arrow(0, 0, 30, 45, 135)
    >>> len(shapes)
    6
    """
    pts = arc_points(cx, cy, r, a0, a1)
    head = 9.0
    tip = pts[-1]
    sgn = 1 if a1 > a0 else -1
    a = math.radians(a1)
    tx, ty = -math.sin(a) * sgn, -math.cos(a) * sgn  # screen tangent along the motion
    base = (tip[0] - tx * head, tip[1] - ty * head)
    nx, ny = -ty, tx
    prims: list[Primitive] = [
        Line([*pts[:-2], base], width=width, dash=dash, color=color),
        Line(
            [
                tip,
                (base[0] + nx * head * 0.38, base[1] + ny * head * 0.38),
                (base[0] - nx * head * 0.38, base[1] - ny * head * 0.38),
            ],
            closed=True,
            fill=color,
            width=0.8,
            color=color,
        ),
    ]
    shapes = []
    chunk = 4  # chords of 1/6 of the arc: within a pixel of it for the radii drawn
    for i in range(0, len(pts) - 1, chunk):
        seg = pts[i : i + chunk + 1]
        shapes.append(oriented_box(seg[0], seg[-1], 4.0))
    return prims, shapes


def dimension(p0: Point, p1: Point, *, offset: float) -> Parts:
    """Return a dimension line between ``p0`` and ``p1``, drawn ``offset`` away, with extension lines.

    Examples
    --------
    >>> prims, shapes = dimension((0, 0), (100, 0), offset=-9)
    >>> len(shapes)
    1
    """
    _, _, vx, vy, _ = _unit(p0, p1)
    a = (p0[0] + vx * offset, p0[1] + vy * offset)
    b = (p1[0] + vx * offset, p1[1] + vy * offset)
    prims: list[Primitive] = [
        Line(
            [
                p0,
                (
                    a[0] + vx * 4 * math.copysign(1, offset),
                    a[1] + vy * 4 * math.copysign(1, offset),
                ),
            ],
            width=0.7,
        ),
        Line(
            [
                p1,
                (
                    b[0] + vx * 4 * math.copysign(1, offset),
                    b[1] + vy * 4 * math.copysign(1, offset),
                ),
            ],
            width=0.7,
        ),
    ]
    for end in (b, a):
        mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
        p, _ = arrow(mid, end, width=0.8, head=7.0)
        prims += p
    return prims, [oriented_box(a, b, 3.0)]
