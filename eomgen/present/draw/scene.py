"""The drawing model: placed glyphs and labels, shared by the SVG and TikZ renderers.

A :class:`Scene` is plain data in drawing units (1 unit = 1 px at 100 %, y
pointing down, as in SVG). It holds :class:`Glyph` objects (a spring, a mass,
an arrow: a few primitives plus the convex *shapes* the glyph occupies) and
:class:`Label` objects (text runs with a LaTeX twin). The layouts build a
scene through a :class:`Canvas`, which places labels where they overlap
nothing; :func:`overlaps` is the check the tests run on every drawing.

Examples
--------
>>> c = Canvas()
>>> c.glyph("mass", "m", [Line(rect(0, 0, 40, 30), closed=True)], [rect(0, 0, 40, 30)])
>>> c.freeze("schematic", "demo").glyphs[0].name
'm'
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from eomgen.present.draw.text import Runs, text_width

__all__ = [
    "Canvas",
    "Circle",
    "Glyph",
    "Label",
    "Line",
    "Scene",
    "Shape",
    "overlaps",
    "rect",
]

Point = tuple[float, float]
Shape = tuple[Point, ...]  # a convex polygon


def rect(x0: float, y0: float, x1: float, y1: float) -> Shape:
    """Return the rectangle with corners ``(x0, y0)`` and ``(x1, y1)`` as a polygon.

    Examples
    --------
    >>> rect(0, 0, 2, 1)
    ((0, 0), (2, 0), (2, 1), (0, 1))
    """
    xa, xb = sorted((x0, x1))
    ya, yb = sorted((y0, y1))
    return ((xa, ya), (xb, ya), (xb, yb), (xa, yb))


@dataclass(frozen=True, slots=True)
class Line:
    """A polyline (``closed``: a polygon, optionally filled)."""

    points: tuple[Point, ...]
    width: float = 1.4
    dash: bool = False
    closed: bool = False
    fill: str = "none"
    color: str = "black"

    def __init__(
        self,
        points: Iterable[Point],
        width: float = 1.4,
        dash: bool = False,
        closed: bool = False,
        fill: str = "none",
        color: str = "black",
    ) -> None:
        object.__setattr__(self, "points", tuple((float(x), float(y)) for x, y in points))
        object.__setattr__(self, "width", width)
        object.__setattr__(self, "dash", dash)
        object.__setattr__(self, "closed", closed)
        object.__setattr__(self, "fill", fill)
        object.__setattr__(self, "color", color)


@dataclass(frozen=True, slots=True)
class Circle:
    """A circle (``fill`` a colour name or ``"none"``)."""

    cx: float
    cy: float
    r: float
    width: float = 1.4
    fill: str = "none"
    dash: bool = False
    color: str = "black"


Primitive = Line | Circle


@dataclass(frozen=True, slots=True)
class Glyph:
    """One drawn thing: ``kind`` (``"spring"``, ``"mass"``, ``"force"``...), the name it stands for.

    ``shapes`` are the convex regions it occupies (leads and cables are not
    included: they are meant to touch); ``term`` and ``sense`` are set on the
    force arrows of a free-body diagram (the plain text of the term and +1 or
    -1 for along or against the body's positive direction).
    """

    kind: str
    name: str
    primitives: tuple[Primitive, ...]
    shapes: tuple[Shape, ...]
    term: str = ""
    sense: int = 0


@dataclass(frozen=True, slots=True)
class Label:
    """Text at ``(x, y)`` (the baseline), anchored ``start``, ``middle`` or ``end``."""

    runs: Runs
    latex: str
    x: float
    y: float
    size: float
    anchor: str
    ref: str = ""
    role: str = "name"

    @property
    def box(self) -> Shape:
        """The label's bounding box."""
        w = text_width(self.runs, self.size)
        x0 = {"start": self.x, "middle": self.x - w / 2, "end": self.x - w}[self.anchor]
        return rect(x0, self.y - 0.78 * self.size, x0 + w, self.y + 0.3 * self.size)


@dataclass(frozen=True, slots=True)
class Scene:
    """A finished drawing: glyphs and labels inside ``(0, 0, width, height)``."""

    kind: str
    title: str
    width: float
    height: float
    glyphs: tuple[Glyph, ...]
    labels: tuple[Label, ...]
    body: str = ""


def _axes(poly: Shape) -> list[Point]:
    out = []
    for i, (x0, y0) in enumerate(poly):
        x1, y1 = poly[(i + 1) % len(poly)]
        dx, dy = x1 - x0, y1 - y0
        n = math.hypot(dx, dy)
        if n > 1e-9:
            out.append((-dy / n, dx / n))
    return out


def penetration(a: Shape, b: Shape) -> float:
    """Return how deep two convex polygons overlap (0 when they are apart or touch).

    Examples
    --------
    >>> penetration(rect(0, 0, 2, 2), rect(1, 1, 3, 3))
    1.0
    >>> penetration(rect(0, 0, 1, 1), rect(1, 0, 2, 1))
    0.0
    """
    depth = math.inf
    for ax, ay in _axes(a) + _axes(b):
        pa = [x * ax + y * ay for x, y in a]
        pb = [x * ax + y * ay for x, y in b]
        d = min(max(pa), max(pb)) - max(min(pa), min(pb))
        if d <= 0:
            return 0.0
        depth = min(depth, d)
    return depth


def bounds(shapes: Iterable[Shape]) -> tuple[float, float, float, float]:
    """Return ``(x0, y0, x1, y1)`` around the shapes.

    Examples
    --------
    >>> bounds([rect(0, 0, 2, 1), rect(1, 1, 3, 4)])
    (0, 0, 3, 4)
    """
    xs = [x for s in shapes for x, _ in s]
    ys = [y for s in shapes for _, y in s]
    return (min(xs), min(ys), max(xs), max(ys))


def overlaps(scene: Scene, tolerance: float = 0.5) -> list[tuple[str, str]]:
    """Return the pairs of glyphs or labels of ``scene`` that overlap by more than ``tolerance``.

    Examples
    --------
    >>> c = Canvas()
    >>> c.glyph("mass", "a", [], [rect(0, 0, 10, 10)])
    >>> c.glyph("mass", "b", [], [rect(5, 5, 15, 15)])
    >>> overlaps(c.freeze("schematic", "t"))
    [('mass a', 'mass b')]
    """
    items: list[tuple[str, tuple[Shape, ...]]] = [
        (f"{g.kind} {g.name}", g.shapes) for g in scene.glyphs
    ]
    inside = {len(items) + k for k, lab in enumerate(scene.labels) if lab.role == "body"}
    items += [
        (f"label {lab.ref or ''}:{''.join(r.text for r in lab.runs)}", (lab.box,))
        for lab in scene.labels
    ]
    boxes = [bounds(s) if s else None for _, s in items]
    out = []
    for i in range(len(items)):
        for j in range(i + 1, len(items)):
            bi, bj = boxes[i], boxes[j]
            if bi is None or bj is None:
                continue
            if bi[2] <= bj[0] or bj[2] <= bi[0] or bi[3] <= bj[1] or bj[3] <= bi[1]:
                continue
            if j in inside and i < len(scene.glyphs) and _contains(bi, bj):
                continue  # a body's name written inside it
            if any(penetration(a, b) > tolerance for a in items[i][1] for b in items[j][1]):
                out.append((items[i][0], items[j][0]))
    return out


def _contains(
    outer: tuple[float, float, float, float], inner: tuple[float, float, float, float]
) -> bool:
    return (
        outer[0] <= inner[0]
        and outer[1] <= inner[1]
        and inner[2] <= outer[2]
        and inner[3] <= outer[3]
    )


def translate(shape: Shape, dx: float, dy: float) -> Shape:
    """Return ``shape`` moved by ``(dx, dy)``.

    Examples
    --------
    >>> translate(((0, 0), (1, 0)), 2, 3)
    ((2, 3), (3, 3))
    """
    return tuple((x + dx, y + dy) for x, y in shape)


@dataclass
class Canvas:
    """A scene under construction; labels are placed where they overlap nothing.

    ``Canvas`` is the one mutable object of the drawing layer: layouts add
    glyphs, then labels, then :meth:`freeze` it into a :class:`Scene`.
    """

    glyphs: list[Glyph] = field(default_factory=list)
    labels: list[Label] = field(default_factory=list)
    margin: float = 12.0

    def glyph(
        self,
        kind: str,
        name: str,
        primitives: Sequence[Primitive],
        shapes: Sequence[Shape] = (),
        *,
        term: str = "",
        sense: int = 0,
    ) -> None:
        """Add a glyph."""
        self.glyphs.append(Glyph(kind, name, tuple(primitives), tuple(shapes), term, sense))

    def occupied(self) -> list[Shape]:
        """Return every shape placed so far (glyphs and labels)."""
        return [s for g in self.glyphs for s in g.shapes] + [lab.box for lab in self.labels]

    def free(self, shape: Shape, gap: float = 1.0) -> bool:
        """Return whether ``shape`` (grown by ``gap``) overlaps nothing placed."""
        x0, y0, x1, y1 = bounds([shape])
        probe = rect(x0 - gap, y0 - gap, x1 + gap, y1 + gap)
        for s in self.occupied():
            b = bounds([s])
            if b[2] <= x0 - gap or x1 + gap <= b[0] or b[3] <= y0 - gap or y1 + gap <= b[1]:
                continue
            if penetration(probe, s) > 0.01:
                return False
        return True

    def label(
        self,
        runs: Runs,
        latex: str,
        at: Point,
        *,
        prefer: Sequence[str] = ("right", "left", "above", "below"),
        size: float = 14.0,
        ref: str = "",
        role: str = "name",
        gap: float = 4.0,
    ) -> Label:
        """Place a label near ``at`` on the first preferred side where it overlaps nothing.

        When every side near ``at`` is taken, the label moves outwards in
        steps until it is free.
        """
        x, y = at
        for step in range(40):
            d = gap + 6.0 * step
            for side in prefer:
                lab = _at_side(runs, latex, x, y, side, d, size, ref, role)
                if self.free(lab.box):
                    self.labels.append(lab)
                    return lab
        lab = _at_side(runs, latex, x, y, prefer[0], gap + 240.0, size, ref, role)
        self.labels.append(lab)
        return lab

    def freeze(self, kind: str, title: str, body: str = "") -> Scene:
        """Return the scene, shifted so that everything lies inside its margins."""
        shapes = self.occupied()
        pts = [p for g in self.glyphs for prim in g.primitives for p in _prim_points(prim)]
        shapes.append(tuple(pts) if pts else ((0.0, 0.0),))
        x0, y0, x1, y1 = bounds(shapes)
        m = self.margin
        dx, dy = m - x0, m - y0
        glyphs = tuple(_move_glyph(g, dx, dy) for g in self.glyphs)
        labels = tuple(_move_label(lab, dx, dy) for lab in self.labels)
        return Scene(kind, title, x1 - x0 + 2 * m, y1 - y0 + 2 * m, glyphs, labels, body)


def _at_side(
    runs: Runs,
    latex: str,
    x: float,
    y: float,
    side: str,
    d: float,
    size: float,
    ref: str,
    role: str,
) -> Label:
    mid = 0.26 * size  # baseline offset that centres the text vertically on y
    match side:
        case "right":
            return Label(runs, latex, x + d, y + mid, size, "start", ref, role)
        case "left":
            return Label(runs, latex, x - d, y + mid, size, "end", ref, role)
        case "above":
            return Label(runs, latex, x, y - d - 0.3 * size, size, "middle", ref, role)
        case "below":
            return Label(runs, latex, x, y + d + 0.78 * size, size, "middle", ref, role)
        case "above-right":
            return Label(runs, latex, x + d * 0.7, y - d * 0.7, size, "start", ref, role)
        case "below-right":
            return Label(
                runs, latex, x + d * 0.7, y + d * 0.7 + 0.78 * size, size, "start", ref, role
            )
        case "above-left":
            return Label(runs, latex, x - d * 0.7, y - d * 0.7, size, "end", ref, role)
        case "below-left":
            return Label(
                runs, latex, x - d * 0.7, y + d * 0.7 + 0.78 * size, size, "end", ref, role
            )
    msg = f"unknown label side {side!r}"
    raise ValueError(msg)


def _prim_points(p: Primitive) -> list[Point]:
    if isinstance(p, Circle):
        return [(p.cx - p.r, p.cy - p.r), (p.cx + p.r, p.cy + p.r)]
    return list(p.points)


def _move_prim(p: Primitive, dx: float, dy: float) -> Primitive:
    if isinstance(p, Circle):
        return Circle(p.cx + dx, p.cy + dy, p.r, p.width, p.fill, p.dash, p.color)
    return Line(((x + dx, y + dy) for x, y in p.points), p.width, p.dash, p.closed, p.fill, p.color)


def _move_glyph(g: Glyph, dx: float, dy: float) -> Glyph:
    return Glyph(
        g.kind,
        g.name,
        tuple(_move_prim(p, dx, dy) for p in g.primitives),
        tuple(translate(s, dx, dy) for s in g.shapes),
        g.term,
        g.sense,
    )


def _move_label(lab: Label, dx: float, dy: float) -> Label:
    return Label(
        lab.runs, lab.latex, lab.x + dx, lab.y + dy, lab.size, lab.anchor, lab.ref, lab.role
    )
