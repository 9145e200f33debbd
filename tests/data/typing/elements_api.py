"""User code building elements from numbers, parameter names and sympy expressions.

Checked by mypy in tests/test_typing.py (each ``assert_type`` statically) and run as a
script (each at run time): a field accepts :data:`eomgen.ExprLike` and holds a sympy
expression once the element is made.
"""

from __future__ import annotations

from typing import assert_type

import sympy as sp

import eomgen as eg

k0 = sp.Symbol("k0", positive=True)

spring = eg.Spring("k", k=100, between=("x", "ground"))  # a number
damper = eg.Damper("c", c="c_1", between=("x", "ground"))  # a parameter name
mass = eg.Mass("m", at="x", m=2.5)
inertia = eg.Inertia("J", at="theta", J=2 * k0)  # an expression
cord = eg.Cord("bungee", between=("ground", "y"), k=k0, slack_length=30)
contact = eg.Contact("pad", between=("x", "ground"), gap=0.01, c=0)
friction = eg.Friction("f", between=("x", "ground"), mu_k=0.3, mu_s="mu_s", normal=10)
clutch = eg.RotationalFriction("cl", between=("a", "b"), torque_k=20, torque_s=25.0)
stop = eg.Stop("wall", between=("x", "ground"), gap=0.5, restitution=0.8)
play = eg.Backlash("play", between=("a", "b"), band=0.02, k="k_m")
gear = eg.Gear("mesh", between=("a", "b"), r_a=0.02, r_b="r_g")
lever = eg.Lever("lv", between=("a", "b"), l1=1, l2=2.5)
drum = eg.Drum("d", between=("theta", "x"), r=0.1)
bar = eg.Bar("car", angle="phi", pivot="z", m="M", J=0, cm=0.1, points={"zf": 1.2, "zr": "b"})
coordinate = eg.Coordinate("y", positive="up", gravity=-1)
system = eg.System("s", (spring, damper, mass), gravity=9.81)
value: eg.ExprLike = 3

assert_type(spring.k, sp.Expr | None)
assert_type(mass.m, sp.Expr)
assert_type(inertia.J, sp.Expr)
assert_type(cord.slack_length, sp.Expr)
assert_type(friction.mu_s, sp.Expr | None)
assert_type(stop.restitution, sp.Expr)
assert_type(gear.r_a, sp.Expr)
assert_type(bar.points, tuple[tuple[str, sp.Expr], ...])
assert_type(coordinate.gravity, sp.Expr)
assert_type(system.gravity, sp.Expr | None)

# what they hold: sympy expressions, whatever was given
for held in (spring.k, damper.c, mass.m, inertia.J, cord.k, contact.gap, friction.mu_k,
             friction.mu_s, clutch.torque_s, stop.gap, play.k, gear.r_b, lever.l2, drum.r,
             bar.m, bar.points[0][1], coordinate.gravity, system.gravity):  # fmt: skip
    assert isinstance(held, sp.Expr), held
assert spring.k == 100
assert mass.m == sp.Rational(5, 2)
assert damper.c == sp.Symbol("c_1", positive=True)
