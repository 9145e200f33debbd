"""Glyphs and labels of the non-smooth elements: a friction pad, a rigid stop, a backlash.

Each glyph function returns ``(primitives, shapes)`` from ``p0`` to ``p1`` like the
springs and dampers of :mod:`eomgen.present.draw.glyphs`.

Examples
--------
>>> prims, shapes = friction_pad((0, 0), (100, 0))
>>> len(shapes), len(prims) > 5
(1, True)
"""

from __future__ import annotations

from typing import cast

import sympy as sp

from eomgen.model import Backlash, Friction, RotationalFriction, Stop
from eomgen.present.draw.glyphs import _at, _unit, oriented_box
from eomgen.present.draw.scene import Line, Primitive
from eomgen.present.draw.text import Run, Runs, name_runs, runs_of

__all__ = ["backlash", "clutch_plates", "friction_pad", "nonsmooth_label", "stop"]

Point = tuple[float, float]
Parts = tuple[list[Primitive], list]  # type: ignore[type-arg]


def friction_pad(p0: Point, p1: Point, *, half: float = 9.0) -> Parts:
    """Return a pad pressed on a hatched sliding surface, from ``p0`` (pad) to ``p1`` (surface).

    Examples
    --------
    >>> len(friction_pad((0, 0), (0, 80))[0]) > 5
    True
    """
    ux, uy, vx, vy, n = _unit(p0, p1)
    u, v = (ux, uy), (vx, vy)
    a, s = n * 0.32, n * 0.52  # the pad from a to s, the surface at s
    prims: list[Primitive] = [
        Line([p0, _at(p0, u, v, a, 0)]),
        Line(
            [
                _at(p0, u, v, s, half - 2),
                _at(p0, u, v, a, half - 2),
                _at(p0, u, v, a, -(half - 2)),
                _at(p0, u, v, s, -(half - 2)),
            ],
            width=1.4,
        ),
        Line([_at(p0, u, v, s, half + 4), _at(p0, u, v, s, -(half + 4))], width=2.0),
    ]
    for k in range(6):  # hatches behind the surface
        w = -(half + 4) + (2 * half + 8) * (k + 0.5) / 6
        prims.append(Line([_at(p0, u, v, s, w), _at(p0, u, v, s + 6, w - 5)], width=0.9))
    prims.append(Line([_at(p0, u, v, s + 6, 0), p1]))
    return prims, [oriented_box(_at(p0, u, v, a, 0), _at(p0, u, v, s + 6, 0), half + 5)]


def clutch_plates(p0: Point, p1: Point, *, grounded: int = 0, half: float = 12.0) -> Parts:
    """Return a disc clutch or brake: two plates pressed together across a friction lining.

    ``grounded``: 0 for a clutch between two shafts; 1 (``p0``) or 2 (``p1``) for the end on
    the frame, whose plate is then hatched as fixed (a brake).

    Examples
    --------
    >>> len(clutch_plates((0, 0), (100, 0))[0]), len(clutch_plates((0, 0), (100, 0), grounded=2)[0])
    (11, 16)
    """
    ux, uy, vx, vy, n = _unit(p0, p1)
    u, v = (ux, uy), (vx, vy)
    a, b = n * 0.5 - 5.0, n * 0.5 + 5.0  # the two plates, the lining between them
    prims: list[Primitive] = [
        Line([p0, _at(p0, u, v, a - 1.5, 0)]),
        Line([_at(p0, u, v, a, half), _at(p0, u, v, a, -half)], width=3.0),
        Line([_at(p0, u, v, b, half), _at(p0, u, v, b, -half)], width=3.0),
        Line([_at(p0, u, v, b + 1.5, 0), p1]),
    ]
    for k in range(7):  # the lining: short strokes across the gap
        w = -half + 2 * half * (k + 0.5) / 7
        prims.append(
            Line([_at(p0, u, v, a + 2, w - 1.5), _at(p0, u, v, b - 2, w + 1.5)], width=0.8)
        )
    if grounded:
        at, sign = (a, -1.0) if grounded == 1 else (b, 1.0)
        for k in range(5):  # the frame behind the fixed plate
            w = -half + 2 * half * (k + 0.5) / 5
            prims.append(
                Line([_at(p0, u, v, at, w), _at(p0, u, v, at + 6 * sign, w - 5)], width=0.9)
            )
    return prims, [oriented_box(_at(p0, u, v, a - 2, 0), _at(p0, u, v, b + 2, 0), half + 1)]


def stop(p0: Point, p1: Point, *, body_first: bool = True, half: float = 12.0) -> Parts:
    """Return a rigid stop: a rod and a bumper plate short of a hatched seat by a gap.

    ``body_first``: the bumper is on the ``p0`` side (the seat on ``p1``'s).

    Examples
    --------
    >>> len(stop((0, 0), (0, 80))[0]) > 5
    True
    """
    a, z = (p0, p1) if body_first else (p1, p0)
    ux, uy, vx, vy, n = _unit(a, z)
    u, v = (ux, uy), (vx, vy)
    plate, seat = n - 16.0, n - 6.0
    prims: list[Primitive] = [
        Line([a, _at(a, u, v, plate, 0)]),
        Line([_at(a, u, v, plate, half * 0.6), _at(a, u, v, plate, -half * 0.6)], width=3.0),
        Line([_at(a, u, v, seat, half), _at(a, u, v, seat, -half)], width=2.0),
    ]
    for k in range(5):
        w = -half + 2 * half * (k + 0.5) / 5
        prims.append(Line([_at(a, u, v, seat, w), _at(a, u, v, seat + 6, w - 5)], width=0.9))
    prims.append(Line([_at(a, u, v, seat + 6, 0), z]))
    return prims, [oriented_box(_at(a, u, v, plate, 0), _at(a, u, v, seat + 6, 0), half + 1)]


def backlash(p0: Point, p1: Point, *, half: float = 9.0) -> Parts:
    """Return a dead band: a bracket on ``p0``'s rod with a plate on ``p1``'s rod inside it.

    Examples
    --------
    >>> len(backlash((0, 0), (100, 0))[0])
    5
    """
    ux, uy, vx, vy, n = _unit(p0, p1)
    u, v = (ux, uy), (vx, vy)
    a, b = n * 0.36, n * 0.64  # the bracket from a to b; lips at b leave the rod through
    prims: list[Primitive] = [
        Line([p0, _at(p0, u, v, a, 0)]),
        Line(
            [
                _at(p0, u, v, b, 3),
                _at(p0, u, v, b, half),
                _at(p0, u, v, a, half),
                _at(p0, u, v, a, -half),
                _at(p0, u, v, b, -half),
                _at(p0, u, v, b, -3),
            ],
            width=1.4,
        ),
        Line([_at(p0, u, v, n * 0.5, half - 4), _at(p0, u, v, n * 0.5, -(half - 4))], width=2.6),
        Line([_at(p0, u, v, n * 0.5, 0), p1]),
        Line([_at(p0, u, v, b + 2, 0), _at(p0, u, v, b + 2, 0)]),
    ]
    return prims, [oriented_box(_at(p0, u, v, a, 0), _at(p0, u, v, b, 0), half + 1)]


def nonsmooth_label(e: object) -> tuple[Runs, str] | None:
    """Return the label of a friction element, stop or backlash (``None`` for others).

    Examples
    --------
    >>> nonsmooth_label(Friction("pad", between=("x", "b"), mu_k="mu_k", mu_s="mu_s", normal=1))[1]
    '$pad: \\\\mu_{k}, \\\\mu_{s}$'
    """
    from eomgen.notation import latex

    match e:
        case RotationalFriction() if not e.needs_normal:
            values = [e.torque_k] if e.torque_s == e.torque_k else [e.torque_k, e.torque_s]
            prefix = ""
        case Friction():
            values = [e.mu_k] if e.mu_s == e.mu_k else [e.mu_k, e.mu_s]
            prefix = ""
        case Backlash():
            values, prefix = [e.band], "b = "
        case Stop():
            values, prefix = [e.restitution], "e = "
        case _:
            return None
    if not all(getattr(x, "is_Number", False) for x in values):
        prefix = ""  # a parameter's name says what it is
    runs: list[Run] = [*name_runs(e.name), Run(": " + prefix)]
    tex = latex(sp.Symbol(e.name)) + ": " + (rf"\text{{{prefix}}}" if prefix else "")
    for k, value in enumerate(values):
        if k:
            runs.append(Run(", "))
            tex += ", "
        runs += runs_of(cast(sp.Basic, value))
        tex += latex(value)
    return tuple(runs), f"${tex}$"
