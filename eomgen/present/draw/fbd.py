r"""Free-body diagrams, read from the Newton derivation's steps.

For a body of the Newton derivation (massive or massless) the diagram shows
the body isolated, as the schematic draws it and along the same axis; each
entry of that step's force list as an arrow with the term as its label;
the coordinate's positive direction with its name; and, for a body with
inertia, the dashed arrow of :math:`m\ddot x` (the step's left-hand side).
Nothing is computed: an entry whose value is :math:`-k x` is drawn as an
arrow *against* the positive direction labelled :math:`k x`, so the arrow's
sense times its label is the term of the equation. Each arrow sits at the
side of the body where its element is attached in the schematic (a spring
on the left pushes or pulls on the left face), internal forces included, so
the two bodies a constraint force acts between show it in opposite senses.

Examples
--------
>>> import eomgen as eg
>>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
>>> scene = free_body(eg.derive(s, method=eg.newton), "x")
>>> [(g.term, g.sense) for g in scene.glyphs if g.kind == "force"]
[('k*x(t)', -1)]
"""

from __future__ import annotations

import math
import re

import sympy as sp

from eomgen.derivation import Derivation, Step
from eomgen.errors import ModelError
from eomgen.notation import latex
from eomgen.present.draw import glyphs as G
from eomgen.present.draw.decorate import arrow_beside, turn_arrow
from eomgen.present.draw.parts import symbol_label
from eomgen.present.draw.scene import Canvas, Label, Scene
from eomgen.present.draw.schematic import Body, Layout, _add, _neg, _perp, layout
from eomgen.present.draw.text import Run, name_runs, runs_of

__all__ = ["fbd_steps", "free_body"]

Point = tuple[float, float]


def fbd_steps(d: Derivation) -> tuple[Step, ...]:
    """Return the free-body-diagram steps of a derivation (empty for Lagrange).

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Damper("c", between=("x", eg.GROUND))))
    >>> [st.body for st in fbd_steps(eg.derive(s, method=eg.newton))]
    ['x']
    >>> fbd_steps(eg.derive(s, method=eg.lagrange))
    ()
    """
    return tuple(st for st in d.steps if st.kind == "fbd")


def _step(d: Derivation, body: str) -> Step:
    steps = fbd_steps(d)
    for st in steps:
        if st.body == body:
            return st
    if not steps:
        msg = f"the {d.method} derivation of '{d.system_name}' has no free-body diagrams; derive with method=eomgen.newton"
        raise ModelError(msg)
    names = ", ".join(st.body for st in steps)
    msg = f"'{d.system_name}' has no free-body diagram of '{body}' (bodies: {names})"
    raise ModelError(msg)


def _element(label: str) -> str:
    m = re.search(r"\((\w+)\)\s*$", label)
    return m.group(1) if m else label.split()[-1]


def _lone(b: Body, n_forces: int) -> Body:
    """The body as drawn alone: the schematic's look, large enough for its arrows."""
    if b.rotational:
        return Body(
            b.name,
            True,
            0.0,
            0.0,
            b.u,
            b.pos,
            max(b.hu, 30.0),
            max(b.hu, 30.0),
            b.massive,
            b.sense,
            look="bar" if b.look == "bar" else "disk",
        )
    look = "mass" if b.look == "mass" or b.massive else "plate"  # a bar's massive pivot too
    hv = max(30.0, 9.0 * n_forces + 10)
    hu = 24.0 if look == "mass" else 4.0
    return Body(b.name, False, 0.0, 0.0, b.u, b.pos, hu, hv, b.massive, look=look)


def _body_glyph(c: Canvas, B: Body, name: str, inertia: sp.Expr) -> None:
    if B.rotational and B.look == "bar":  # a bar's angle: the rod from its pin, moments about it
        end = (B.u[0] * (B.hu + 46), B.u[1] * (B.hu + 46))
        v = (-B.u[1] * 3.5, B.u[0] * 3.5)
        rod = [(v[0], v[1]), (end[0] + v[0], end[1] + v[1])]
        rod += [(end[0] - v[0], end[1] - v[1]), (-v[0], -v[1])]
        prims = [
            G.Line(rod, closed=True, fill="#bbbbbb" if B.massive else "white", width=1.2),
            G.Circle(0.0, 0.0, 3.5, fill="white", width=1.4),
        ]
        c.glyph("bar", name, prims, [G.oriented_box((0.0, 0.0), end, 5.0)])
        return
    if B.rotational:
        prims, sh = G.disk(0.0, 0.0, B.hu, fill="#eeeeee" if B.massive else "white")
        c.glyph("rotor", name, prims, sh)
    else:
        angle = math.atan2(B.u[1], B.u[0])
        prims, sh = G.mass(0.0, 0.0, 2 * B.hu, 2 * B.hv, angle=angle)
        if B.look != "mass":
            prims[0] = G.Line(prims[0].points, closed=True, fill="white", width=1.6)
        c.glyph("mass" if B.massive else "node", name, prims, sh)
    if B.massive and inertia != 0:
        runs = runs_of(inertia)
        from eomgen.present.draw.text import text_width

        if text_width(runs, 14.0) < (2 * B.hv if abs(B.u[1]) > 0.5 else 2 * B.hu) - 6:
            dy = -0.4 * B.hu if B.rotational else 0.0  # above the axle of a rotor
            c.labels.append(
                Label(
                    runs, f"${latex(inertia)}$", 0.0, dy + 14.0 * 0.3, 14.0, "middle", name, "body"
                )
            )


def free_body(d: Derivation, body: str, lay: Layout | None = None) -> Scene:
    """Return the free-body diagram of ``body`` from the Newton derivation ``d``.

    Parameters
    ----------
    d : Derivation
        A Newton derivation (its ``fbd`` steps are drawn).
    body : str
        The body's node name.
    lay : Layout, optional
        The schematic's layout (made from the derivation's system if omitted).

    Returns
    -------
    Scene

    Raises
    ------
    ModelError
        The derivation has no free-body diagram of ``body``.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Force("F", at="x")))
    >>> [g.term for g in free_body(eg.derive(s, method=eg.newton), "x").glyphs if g.kind == "force"]
    ['F(t)']
    """
    step = _step(d, body)
    red = d.eom.reduction
    if lay is None:
        if red is None:
            msg = "the derivation carries no system to draw"
            raise ModelError(msg)
        lay = layout(red.system)
    sb = lay.bodies[body]
    B = _lone(sb, len(step.forces))
    c = Canvas()
    lhs = step.equations[0].lhs if step.equations else sp.Integer(0)
    inertia = (
        lhs.as_coeff_mul()[0]
        * sp.Mul(*[f for f in sp.Mul.make_args(lhs) if not f.has(sp.Derivative)])
        if lhs != 0
        else sp.Integer(0)
    )
    _body_glyph(c, B, body, inertia)
    used: dict[tuple[int, int], int] = {}
    heads: list[tuple[Point, sp.Expr, str]] = []
    for f in step.forces:
        v = f.value
        sense = -1 if v.could_extract_minus_sign() else 1
        term = -v if sense < 0 else v
        element = _element(f.label)
        if B.rotational:
            head = turn_arrow(
                c, B, B.sense * sense, "torque", element, gaps=(10.0, 24.0, 38.0, 52.0, 66.0, 80.0)
            )
            c.glyphs[-1] = _with_term(c.glyphs[-1], term, sense)
            heads.append((head, term, element))
            continue
        dvec = B.pos if sense > 0 else _neg(B.pos)
        side = lay.sides.get((element, body))
        if side is None or abs(side[0] * B.u[0] + side[1] * B.u[1]) < 0.5:
            side = dvec
        key = (round(side[0]), round(side[1]))
        k = used.get(key, 0)
        used[key] = k + 1
        across = (0, 1, -1, 2, -2, 3, -3, 4, -4)[k % 9] * 17.0
        v_ = _perp(B.u)
        face = _add(B.face(side), v_, across)
        out = _add(face, side, 58)
        pull = abs(dvec[0] - side[0]) + abs(dvec[1] - side[1]) < 0.5
        p0, p1 = (_add(face, side, 2), out) if pull else (out, _add(face, side, 2))
        prims, sh = G.arrow(p0, p1)
        c.glyph("force", element, prims, sh, term=sp.sstr(term), sense=sense)
        heads.append((out, term, element))
    # positive direction and acceleration
    runs, tex = symbol_label(body)
    if B.rotational:
        g0 = 24.0 + 14.0 * len(step.forces)
        head = turn_arrow(c, B, B.sense, "coordinate", body, gaps=(g0, g0 + 14, g0 + 28, g0 + 42))
    else:
        _, head = arrow_beside(
            c, B, B.pos, "coordinate", body, length=34, offsets=(70.0, 84.0, 98.0, 112.0)
        )
    accel = None
    if inertia != 0 and lhs != 0:
        if B.rotational:
            g1 = 52.0 + 14.0 * len(step.forces)
            gaps = (g1, g1 + 14, g1 + 28)
            ahead = turn_arrow(c, B, B.sense, "acceleration", body, gaps=gaps, dash=True)
        else:
            _, ahead = arrow_beside(
                c,
                B,
                B.pos,
                "acceleration",
                body,
                length=44,
                dash=True,
                offsets=(126.0, 140.0, 154.0),
            )
        accel = (ahead, lhs)
    for at, term, element in heads:
        c.label(
            runs_of(term),
            f"${latex(term)}$",
            at,
            prefer=_prefer(B, at),
            size=13.0,
            ref=element,
            role="term",
        )
    c.label(runs, tex, head, ref=body, role="coordinate")
    if accel is not None:
        c.label(
            runs_of(accel[1]),
            f"${latex(accel[1])}$",
            accel[0],
            prefer=("right", "above", "left", "below"),
            ref=body,
            role="inertia",
        )
    if not B.massive:
        c.label(
            (Run("massless"),),
            r"massless",
            (0.0, 0.0),
            prefer=("below", "above"),
            size=12.0,
            ref=body,
            role="note",
            gap=B.hv + 6,
        )
    title = f"Free-body diagram of {body}"
    cap = (Run("Free-body diagram of "), *name_runs(body))
    scene = c.freeze("fbd", title, body)
    top = Label(
        cap,
        f"Free-body diagram of ${latex(sp.Symbol(body))}$",
        12.0,
        14.0,
        13.0,
        "start",
        body,
        "caption",
    )
    return Scene(
        scene.kind,
        scene.title,
        max(scene.width, 200.0),
        scene.height + 22,
        tuple(_shift(g, 22) for g in scene.glyphs),
        (top, *(_shift_label(lab, 22) for lab in scene.labels)),
        body,
    )


def _prefer(B: Body, at: Point) -> tuple[str, ...]:
    if B.rotational:
        x, y = at
        horiz = ("right", "left") if x >= 0 else ("left", "right")
        vert = ("below", "above") if y >= 0 else ("above", "below")
        return (*horiz, *vert)
    if abs(B.u[0]) > 0.5:
        return ("above", "below", "right", "left")
    return ("right", "left", "above", "below")


def _with_term(g, term: sp.Expr, sense: int):
    from eomgen.present.draw.scene import Glyph

    return Glyph(g.kind, g.name, g.primitives, g.shapes, sp.sstr(term), sense)


def _shift(g, dy: float):
    from eomgen.present.draw.scene import _move_glyph

    return _move_glyph(g, 0.0, dy)


def _shift_label(lab: Label, dy: float) -> Label:
    from eomgen.present.draw.scene import _move_label

    return _move_label(lab, 0.0, dy)
