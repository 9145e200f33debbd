"""Bars against sympy.physics.mechanics: the pendulum on a cart and the double pendulum.

The reference systems are built with reference frames, particles and rigid
bodies and derived with ``LagrangesMethod``, independently of eomgen.
"""

from __future__ import annotations

import sympy as sp
import sympy.physics.mechanics as me

import eomgen as eg

t = me.dynamicsymbols._t


def P(names: str):
    return sp.symbols(names, positive=True)


def zero(expr) -> bool:
    return sp.simplify(sp.expand(expr)) == 0


def test_pendulum_on_a_cart_nonlinear_eom():
    M, m, d, J, g = P("M m d J g")
    x, theta = me.dynamicsymbols("x theta")
    F = sp.Function("F")(t)
    # reference: cart along N.x; rod standing up (N.y) from the pivot, theta positive
    # when its top moves toward +x; centre of mass at d, inertia J about it
    N = me.ReferenceFrame("N")
    B = N.orientnew("B", "Axis", [-theta, N.z])
    O = me.Point("O")
    O.set_vel(N, 0)
    cart = O.locatenew("C", x * N.x)
    cart.set_vel(N, x.diff(t) * N.x)
    cm = cart.locatenew("G", d * B.y)
    cm.v2pt_theory(cart, N, B)
    rod = me.RigidBody("rod", cm, B, m, (me.inertia(B, 0, 0, J), cm))
    body = me.Particle("cart", cart, M)
    rod.potential_energy = m * g * d * sp.cos(theta)
    L = me.Lagrangian(N, body, rod)
    lm = me.LagrangesMethod(L, [x, theta], forcelist=[(cart, F * N.x)], frame=N)
    lm.form_lagranges_equations()
    Mref, fref = lm.mass_matrix, lm.forcing
    bar = eg.Bar("rod", pivot="x", angle="theta", m=m, J=J, cm=d, axis="up", large_angle=True)
    system = eg.System("cart", (eg.Mass("M", at="x"), eg.Force("F", at="x"), bar), gravity=g)
    for method in (eg.newton, eg.lagrange):
        eom = method(system).eom
        assert all(zero(a) for a in sp.Matrix(eom.mass_matrix) - Mref)
        assert all(zero(a) for a in sp.Matrix(eom.forcing) - fref)
    # and the small-angle bar is its linearization about theta = 0
    small = system.with_elements(
        (*system.elements[:2], eg.Bar("rod", pivot="x", angle="theta", m=m, J=J, cm=d, axis="up"))
    )
    lin_small = eg.linearize(eg.lagrange(small).eom)
    lin_large = eg.linearize(eg.newton(system).eom, at={theta: 0})
    for A, B_ in (
        (lin_small.M, lin_large.M),
        (lin_small.K, lin_large.K),
        (lin_small.B0, lin_large.B0),
    ):
        assert all(zero(a) for a in sp.Matrix(A) - sp.Matrix(B_))


def test_double_pendulum_small_motion_against_mechanics():
    m1, m2, L1, L2, J1, J2, g = P("m1 m2 L1 L2 J1 J2 g")
    th1, th2 = me.dynamicsymbols("th1 th2")
    # reference: two uniform-ish rods (cm at L/2, inertia J about the cm), the second
    # hinged at the tip (L1) of the first; nonlinear Lagrange, then linearized at rest
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [th1, N.z])
    B = N.orientnew("B", "Axis", [th2, N.z])
    O = me.Point("O")
    O.set_vel(N, 0)
    G1 = O.locatenew("G1", -L1 / 2 * A.y)
    G1.v2pt_theory(O, N, A)
    tip = O.locatenew("P", -L1 * A.y)
    tip.v2pt_theory(O, N, A)
    G2 = tip.locatenew("G2", -L2 / 2 * B.y)
    G2.v2pt_theory(tip, N, B)
    r1 = me.RigidBody("r1", G1, A, m1, (me.inertia(A, 0, 0, J1), G1))
    r2 = me.RigidBody("r2", G2, B, m2, (me.inertia(B, 0, 0, J2), G2))
    r1.potential_energy = m1 * g * G1.pos_from(O).dot(N.y)  # m g (height)
    r2.potential_energy = m2 * g * G2.pos_from(O).dot(N.y)
    lm = me.LagrangesMethod(me.Lagrangian(N, r1, r2), [th1, th2], frame=N)
    lm.form_lagranges_equations()
    at = {th1: 0, th2: 0}
    Mref = lm.mass_matrix.subs(at)
    f = lm.forcing
    Kref = -f.jacobian([th1, th2]).subs({**at, th1.diff(t): 0, th2.diff(t): 0})
    system = eg.System(
        "double pendulum",
        (
            eg.Bar("r1", angle="th1", m=m1, J=J1, cm=L1 / 2, axis="down", points={"tip": L1}),
            eg.Bar("r2", angle="th2", pivot="tip", m=m2, J=J2, cm=L2 / 2, axis="down"),
        ),
        gravity=g,
        independent=("th1", "th2"),
    )
    for method in (eg.newton, eg.lagrange):
        lin = eg.linearize(method(system).eom)
        assert all(zero(a) for a in sp.Matrix(lin.M) - Mref)
        assert all(zero(a) for a in sp.Matrix(lin.K) - Kref)


def test_double_pendulum_nonlinear_against_mechanics():
    m1, m2, L1, L2, J1, J2, g = P("m1 m2 L1 L2 J1 J2 g")
    th1, th2 = me.dynamicsymbols("th1 th2")
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [th1, N.z])
    B = N.orientnew("B", "Axis", [th2, N.z])
    O = me.Point("O")
    O.set_vel(N, 0)
    G1 = O.locatenew("G1", -L1 / 2 * A.y)
    G1.v2pt_theory(O, N, A)
    tip = O.locatenew("P", -L1 * A.y)
    tip.v2pt_theory(O, N, A)
    G2 = tip.locatenew("G2", -L2 / 2 * B.y)
    G2.v2pt_theory(tip, N, B)
    r1 = me.RigidBody("r1", G1, A, m1, (me.inertia(A, 0, 0, J1), G1))
    r2 = me.RigidBody("r2", G2, B, m2, (me.inertia(B, 0, 0, J2), G2))
    r1.potential_energy = m1 * g * G1.pos_from(O).dot(N.y)
    r2.potential_energy = m2 * g * G2.pos_from(O).dot(N.y)
    lm = me.LagrangesMethod(me.Lagrangian(N, r1, r2), [th1, th2], frame=N)
    lm.form_lagranges_equations()
    system = eg.System(
        "double pendulum",
        (
            eg.Bar(
                "r1",
                angle="th1",
                m=m1,
                J=J1,
                cm=L1 / 2,
                axis="down",
                points={"tip": L1},
                large_angle=True,
            ),
            eg.Bar(
                "r2", angle="th2", pivot="tip", m=m2, J=J2, cm=L2 / 2, axis="down", large_angle=True
            ),
        ),
        gravity=g,
    )
    for method in (eg.newton, eg.lagrange):
        eom = method(system).eom
        assert eom.names == ("th1", "th2")
        assert all(zero(a) for a in sp.Matrix(eom.mass_matrix) - lm.mass_matrix)
        assert all(zero(a) for a in sp.Matrix(eom.forcing) - lm.forcing)
