"""Rigid bodies in the schematic: what a textbook figure shows, checked on the drawn geometry.

Screen coordinates grow to the right and downward. The expected sides and
ratios are worked here from the system files' own words and values (a
hanging pendulum's bob below its pivot, the half car's axles at a and b from
its centre of mass, a rolling disk touching the ground under its centre, the
Atwood masses on the rim sides their coordinates' directions imply), not
read from the drawing code.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import sympy as sp

import eomgen as eg
from eomgen.present.draw import draw
from eomgen.present.draw.scene import Circle, Line, overlaps

ROOT = Path(__file__).resolve().parents[2]


def scene(name: str):
    return draw(eg.load(ROOT / "systems" / f"{name}.toml")).scene


def glyphs(sc, kind: str, name: str | None = None):
    return [g for g in sc.glyphs if g.kind == kind and (name is None or g.name == name)]


def circle(g) -> Circle:
    return next(p for p in g.primitives if isinstance(p, Circle))


def points(g) -> list[tuple[float, float]]:
    return [q for p in g.primitives if isinstance(p, Line) for q in p.points]


def test_hanging_pendulums_hang_below_their_fixed_pivot():
    for name, cm_kind in (("pendulum_simple", "bob"), ("pendulum_physical", "cm")):
        sc = scene(name)
        pin = circle(glyphs(sc, "pin")[0])
        cm = circle(glyphs(sc, cm_kind)[0])
        assert cm.cy > pin.cy + 40  # below the pivot (axis = "down")
        assert cm.cx == pytest.approx(pin.cx)
        # the support (triangle on hatched ground) is above the pivot
        tri = points(glyphs(sc, "pivot")[0])
        assert max(y for _, y in tri) <= pin.cy + 1e-9
        assert glyphs(sc, "coordinate", "theta")  # the angle's arc arrow


def test_cart_pendulum_stands_on_the_cart_on_the_ground():
    sc = scene("cart_pendulum")
    cart = glyphs(sc, "mass", "x")[0]
    ys = [y for _, y in points(cart)]
    top, bottom = min(ys), max(ys)
    cm = circle(glyphs(sc, "cm")[0])
    assert cm.cy < top - 30  # standing: the rod's centre of mass above the cart (axis = "up")
    hinge = circle(glyphs(sc, "hinge")[0])
    assert hinge.cy == pytest.approx(top)  # hinged on the cart's top face
    wheels = [p for p in glyphs(sc, "wheels")[0].primitives if isinstance(p, Circle)]
    assert len(wheels) == 2
    assert all(w.cy > bottom for w in wheels)
    floor = [g for g in glyphs(sc, "ground") if min(y for _, y in points(g)) > bottom]
    assert floor
    assert glyphs(sc, "force", "F")


def test_half_car_axles_are_at_a_and_b_from_the_centre_of_mass():
    sc = scene("half_car")
    G = circle(glyphs(sc, "node", "z")[0])
    tops = {}
    for k in ("k_f", "k_r"):
        pts = points(glyphs(sc, "spring", k)[0])
        top = min(pts, key=lambda p: p[1])
        assert top[1] > G.cy  # the suspensions are under the body
        tops[k] = top[0]
    a, b = 1.2, 1.5  # from systems/half_car.toml
    ratio = abs(tops["k_f"] - G.cx) / abs(tops["k_r"] - G.cx)
    assert ratio == pytest.approx(a / b, rel=1e-6)
    assert (tops["k_f"] - G.cx) * (tops["k_r"] - G.cx) < 0  # on both sides of G
    # the two road inputs (driven carriages) under their springs
    for road in ("y_f", "y_r"):
        carriage = glyphs(sc, "carriage", road)[0]
        assert min(y for _, y in points(carriage)) > G.cy + 60


def test_rolling_cylinder_touches_the_ground_under_its_centre():
    sc = scene("rolling_cylinder")
    wheel = circle(glyphs(sc, "wheel", "x")[0])
    contact = [
        (p, g)
        for g in glyphs(sc, "ground")
        for p in g.primitives
        if isinstance(p, Circle) and p.fill == "black"
    ]
    assert len(contact) == 1
    dot, ground = contact[0]
    assert (dot.cx, dot.cy) == pytest.approx((wheel.cx, wheel.cy + wheel.r))
    line = ground.primitives[0].points  # the ground line itself
    assert line[0][1] == pytest.approx(wheel.cy + wheel.r) == pytest.approx(line[1][1])
    assert line[0][0] < wheel.cx < line[1][0]
    assert glyphs(sc, "coordinate", "phi")
    assert glyphs(sc, "coordinate", "x")


def test_atwood_masses_hang_from_the_rim_sides_their_directions_imply():
    """phi ccw with y1 = -r phi (y1 down) and y2 = -r phi (y2 up).

    A ccw turn (phi > 0) gives y1 < 0: m1 rises, so it hangs where the rim
    moves up in a ccw turn, the right; y2 < 0 is m2 going down: the left.
    """
    sc = scene("atwood_massive_pulley")
    wheel = circle(glyphs(sc, "pulley", "pulley")[0])
    centres = {}
    for n in ("y1", "y2"):
        pts = points(glyphs(sc, "mass", n)[0])
        centres[n] = (
            sum(x for x, _ in pts[:4]) / 4,
            sum(y for _, y in pts[:4]) / 4,
        )
        assert centres[n][1] > wheel.cy + wheel.r  # hanging under the pulley
    assert centres["y1"][0] > wheel.cx > centres["y2"][0]
    ropes = glyphs(sc, "rope", "pulley")
    assert len(ropes) == 2
    for rope in ropes:
        (x0, y0), (x1, _) = rope.primitives[0].points[:2]
        assert abs(abs(x0 - wheel.cx) - wheel.r) < 1e-6
        assert y0 == pytest.approx(wheel.cy)
        assert x1 == pytest.approx(x0)  # vertical, tangent to the rim


def test_large_angle_and_torque_on_a_bar_draw():
    """The exact (large-angle) pendulum and a torque on a bar's angle draw without overlaps."""
    theta = eg.Coordinate("theta", kind="rotational", positive="ccw")
    bar = eg.Bar("rod", angle="theta", m="m", J="J", cm="d", axis="down", large_angle=True)
    s = eg.System(
        "swing",
        (bar, eg.Torque("T", at="theta")),
        coordinates=(theta,),
        gravity=sp.Symbol("g", positive=True),
    )
    sc = draw(s).scene
    assert overlaps(sc) == []
    assert glyphs(sc, "torque", "T")
    d = eg.derive(s, method=eg.newton)
    assert overlaps(draw(d, body="theta").scene) == []
    assert math.isfinite(sc.width)
    assert sc.width < 1400
