"""eomgen against sympy.physics.mechanics, an independent derivation engine.

Each system is built a second time with sympy.physics.mechanics (particles,
rigid bodies, reference frames; ``LagrangesMethod`` with a hand-written
potential energy and the Rayleigh dissipation given as forces, or
``KanesMethod``, with dependent coordinates and speeds for the transformers),
and its mass matrix and forcing are compared with eomgen's, term by term,
after writing the generalized speeds as coordinate rates.

Coordinates are named alike, so sympy's ``dynamicsymbols("x")`` is eomgen's
``x(t)``; parameters are positive symbols in both.
"""

from __future__ import annotations

import pytest
import sympy as sp
import sympy.physics.mechanics as me

import eomgen as eg

t = me.dynamicsymbols._t
METHODS = [eg.newton, eg.lagrange]


def P(names: str):
    return sp.symbols(names, positive=True)


def zero(expr) -> bool:
    return sp.simplify(sp.cancel(sp.expand(expr))) == 0


def assert_same(eom, M, f) -> None:
    """eomgen's M and f equal the reference ones entry by entry."""
    Me, fe = sp.Matrix(eom.mass_matrix), sp.Matrix(eom.forcing)
    M, f = sp.Matrix(M), sp.Matrix(f)
    assert Me.shape == M.shape
    assert fe.shape == f.shape
    assert all(zero(x) for x in Me - M), (Me, M)
    assert all(zero(x) for x in fe - f), (fe, f)


def lagrange_reference(L, q, forcelist, frame):
    lm = me.LagrangesMethod(L, q, forcelist=forcelist, frame=frame)
    lm.form_lagranges_equations()
    return lm.mass_matrix, lm.forcing


def kane_reference(frame, q_ind, q_dep, config, bodies, loads):
    """Kane's equations for the independent speeds, dependent ones eliminated.

    Speeds are u_i = q_i'. The configuration constraints (solved for the
    dependent coordinates) give the velocity constraints by differentiation.
    Returns (M, f) with M u' = f, written in the coordinates and their rates.
    """
    q_all = [*q_ind, *q_dep]
    u = {qi: me.dynamicsymbols(f"u_{qi.func.__name__}") for qi in q_all}
    kd = [qi.diff(t) - u[qi] for qi in q_all]
    qd_to_u = {qi.diff(t): u[qi] for qi in q_all}
    velocity = [sp.diff(c, t).subs(qd_to_u) for c in config]
    kw = {}
    if q_dep:
        kw = {
            "q_dependent": q_dep,
            "configuration_constraints": config,
            "u_dependent": [u[qi] for qi in q_dep],
            "velocity_constraints": velocity,
        }
    kane = me.KanesMethod(frame, q_ind=list(q_ind), u_ind=[u[qi] for qi in q_ind], kd_eqs=kd, **kw)
    Fr, Frs = kane.kanes_equations(bodies, loads)
    dep_q = sp.solve(config, q_dep, dict=True)[0] if q_dep else {}
    dep_u = sp.solve(velocity, [u[qi] for qi in q_dep], dict=True)[0] if q_dep else {}
    dep_a = (
        sp.solve([sp.diff(c, t) for c in velocity], [u[qi].diff(t) for qi in q_dep], dict=True)[0]
        if q_dep
        else {}
    )
    acc = [u[qi].diff(t) for qi in q_ind]
    Frs = sp.Matrix(Frs).subs(dep_a).subs(dep_u)
    Fr = sp.Matrix(Fr).subs(dep_u)
    M = -Frs.jacobian(acc)
    f = Fr + Frs.subs(dict.fromkeys(acc, 0))
    back = {u[qi]: qi.diff(t) for qi in q_all}
    back_acc = {u[qi].diff(t): qi.diff(t, 2) for qi in q_all}
    M = M.subs(dep_q).subs(back_acc).subs(back)
    f = f.subs(back_acc).subs(back).subs(dep_q)
    return M, f


def line_point(origin, frame, name, x, direction=None):
    direction = frame.x if direction is None else direction
    p = origin.locatenew(name, x * direction)
    p.set_vel(frame, x.diff(t) * direction)
    return p


# ---------------------------------------------------------------------------
# 1-DOF mass-spring-damper with a force
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_sdof_lagranges_method(sdof, method):
    m, k, c = P("m k c")
    x, F = me.dynamicsymbols("x F")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    p = line_point(O, N, "p", x)
    block = me.Particle("block", p, m)
    L = me.Lagrangian(N, block) - k * x**2 / 2
    # Rayleigh D = c x'^2/2 enters as the force -dD/dx' on the block
    M, f = lagrange_reference(L, [x], [(p, (F - c * x.diff(t)) * N.x)], N)
    assert_same(eg.derive(sdof, method=method).eom, M, f)


@pytest.mark.parametrize("method", METHODS)
def test_sdof_kanes_method(sdof, method):
    m, k, c = P("m k c")
    x, F = me.dynamicsymbols("x F")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    p = line_point(O, N, "p", x)
    loads = [(p, (F - k * x - c * x.diff(t)) * N.x)]
    M, f = kane_reference(N, [x], [], [], [me.Particle("block", p, m)], loads)
    assert_same(eg.derive(sdof, method=method).eom, M, f)


# ---------------------------------------------------------------------------
# 4.18: two masses
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_two_mass_418(two_mass_418, method):
    m1, m2, k1, k2, b1, b2 = P("m1 m2 k1 k2 b1 b2")
    x1, x2, F = me.dynamicsymbols("x1 x2 F")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    p1, p2 = line_point(O, N, "p1", x1), line_point(O, N, "p2", x2)
    L = me.Lagrangian(N, me.Particle("m1", p1, m1), me.Particle("m2", p2, m2))
    L -= k1 * x1**2 / 2 + k2 * (x2 - x1) ** 2 / 2
    D = b1 * x1.diff(t) ** 2 / 2 + b2 * (x2.diff(t) - x1.diff(t)) ** 2 / 2
    forces = [
        (p1, (F - sp.diff(D, x1.diff(t))) * N.x),
        (p2, -sp.diff(D, x2.diff(t)) * N.x),
    ]
    M, f = lagrange_reference(L, [x1, x2], forces, N)
    assert_same(eg.derive(two_mass_418, method=method).eom, M, f)


# ---------------------------------------------------------------------------
# 4.4: the hoist
# ---------------------------------------------------------------------------


def _hoist_bodies():
    r, R, r1, r2, M, J, g, beta = P("r R r1 r2 M J g beta")
    X, phi, theta, tau = me.dynamicsymbols("X phi theta tau")
    N = me.ReferenceFrame("N")  # N.y up, the incline along cos(beta) N.x + sin(beta) N.y
    O = me.Point("O")
    O.set_vel(N, 0)
    up_slope = sp.cos(beta) * N.x + sp.sin(beta) * N.y
    p = line_point(O, N, "p", X, up_slope)
    gear = N.orientnew("gear", "Axis", [phi, N.z])  # ccw
    pinion = N.orientnew("pinion", "Axis", [-theta, N.z])  # cw
    mass = me.Particle("mass", p, M)
    drums = me.RigidBody("drums", O, gear, 0, (me.inertia(gear, 0, 0, J), O))
    # tau turns the pinion cw: the torque vector is -tau N.z
    loads = [(p, -M * g * N.y), (pinion, -tau * N.z)]
    return (
        (r, R, r1, r2, M, J, g, beta),
        (X, phi, theta),
        N,
        (mass, drums),
        loads,
        (O, p, gear, pinion),
    )


@pytest.mark.parametrize("method", METHODS)
def test_hoist_44_kane_with_dependent_coordinates(hoist_44, method):
    (r, R, r1, r2, *_), (X, phi, theta), N, bodies, loads, _ = _hoist_bodies()
    # no slip at the mesh: R phi = r theta; the cable over the movable pulley:
    # 2 X = (r1 + r2) phi (both drums wind in their ends)
    config = [R * phi - r * theta, 2 * X - (r1 + r2) * phi]
    M, f = kane_reference(N, [X], [phi, theta], config, list(bodies), loads)
    assert_same(eg.derive(hoist_44, method=method).eom, M, f)


@pytest.mark.parametrize("method", METHODS)
def test_hoist_44_one_dof_lagrangian(hoist_44, method):
    (r, R, r1, r2, M, J, g, beta), (X, _, _), N, _, _, _ = _hoist_bodies()
    tau = me.dynamicsymbols("tau")
    O = me.Point("O")
    O.set_vel(N, 0)
    p = line_point(O, N, "p", X, sp.cos(beta) * N.x + sp.sin(beta) * N.y)
    # one coordinate X: the gear and pinion angles follow from 4.4(a)
    gear = N.orientnew("gear", "Axis", [2 * X / (r1 + r2), N.z])
    pinion = N.orientnew("pinion", "Axis", [-2 * R * X / (r * (r1 + r2)), N.z])
    mass = me.Particle("mass", p, M)
    drums = me.RigidBody("drums", O, gear, 0, (me.inertia(gear, 0, 0, J), O))
    # T = M X'^2/2 + J phi'^2/2 (the reflected inertia), V = M g sin(beta) X
    L = me.Lagrangian(N, mass, drums) - M * g * sp.sin(beta) * X
    Mref, fref = lagrange_reference(L, [X], [(pinion, -tau * N.z)], N)
    assert_same(eg.derive(hoist_44, method=method).eom, Mref, fref)


@pytest.mark.parametrize("method", METHODS)
def test_hoist_44_kane_in_theta(hoist_44_theta, method):
    (r, R, r1, r2, *_), (X, phi, theta), N, bodies, loads, _ = _hoist_bodies()
    config = [R * phi - r * theta, 2 * X - (r1 + r2) * phi]
    M, f = kane_reference(N, [theta], [X, phi], config, list(bodies), loads)
    assert_same(eg.derive(hoist_44_theta, method=method).eom, M, f)


# ---------------------------------------------------------------------------
# A gear train
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_gear_train_kane(gear_train, method):
    J1, J2, c1, k, r1, r2 = P("J1 J2 c1 k r1 r2")
    theta1, theta2, tau = me.dynamicsymbols("theta1 theta2 tau")
    N = me.ReferenceFrame("N")
    O1, O2 = me.Point("O1"), me.Point("O2")
    O1.set_vel(N, 0)
    O2.set_vel(N, 0)
    A = N.orientnew("A", "Axis", [theta1, N.z])  # motor, ccw
    B = N.orientnew("B", "Axis", [-theta2, N.z])  # load, cw
    motor = me.RigidBody("motor", O1, A, 0, (me.inertia(A, 0, 0, J1), O1))
    load = me.RigidBody("load", O2, B, 0, (me.inertia(B, 0, 0, J2), O2))
    loads = [
        (A, (tau - c1 * theta1.diff(t)) * N.z),
        (B, k * theta2 * N.z),  # -k theta2 about the cw axis -N.z
    ]
    # external mesh, pitch points move together: r1 theta1' (ccw) = r2 theta2' (cw)
    M, f = kane_reference(N, [theta2], [theta1], [r1 * theta1 - r2 * theta2], [motor, load], loads)
    assert_same(eg.derive(gear_train, method=method).eom, M, f)


@pytest.mark.parametrize("method", METHODS)
def test_gear_train_kane_motor_coordinate(gear_train, method):
    J1, J2, c1, k, r1, r2 = P("J1 J2 c1 k r1 r2")
    theta1, theta2, tau = me.dynamicsymbols("theta1 theta2 tau")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    A = N.orientnew("A", "Axis", [theta1, N.z])
    B = N.orientnew("B", "Axis", [-theta2, N.z])
    bodies = [
        me.RigidBody("motor", O, A, 0, (me.inertia(A, 0, 0, J1), O)),
        me.RigidBody("load", O, B, 0, (me.inertia(B, 0, 0, J2), O)),
    ]
    loads = [(A, (tau - c1 * theta1.diff(t)) * N.z), (B, k * theta2 * N.z)]
    M, f = kane_reference(N, [theta1], [theta2], [r1 * theta1 - r2 * theta2], bodies, loads)
    system = eg.System(
        "gear train (motor)",
        gear_train.elements,
        coordinates=gear_train.coordinates,
        independent=("theta1",),
    )
    assert_same(eg.derive(system, method=method).eom, M, f)


# ---------------------------------------------------------------------------
# 4.16 lever, 4.15 position source, 4.13 massless node
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_lever_416_kane(lever_416, method):
    m, k, b, l1, l2 = P("m k b l1 l2")
    x, xb, F = me.dynamicsymbols("x xb F")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    pa, pb = line_point(O, N, "pa", x), line_point(O, N, "pb", xb)
    loads = [(pa, F * N.x), (pb, (-k * xb - b * xb.diff(t)) * N.x)]
    # pivot between the ends, small rotation alpha: x = l1 alpha, xb = -l2 alpha
    M, f = kane_reference(N, [x], [xb], [l2 * x + l1 * xb], [me.Particle("m", pa, m)], loads)
    assert_same(eg.derive(lever_416, method=method).eom, M, f)


@pytest.mark.parametrize("method", METHODS)
def test_modeling_415_lagranges_method(modeling_415, method):
    M, k1, c1, k2, c2, g = P("M k1 c1 k2 c2 g")
    x, w, F = me.dynamicsymbols("x w F")
    N = me.ReferenceFrame("N")  # N.x points down
    O = me.Point("O")
    O.set_vel(N, 0)
    p = line_point(O, N, "p", x)
    L = me.Lagrangian(N, me.Particle("M", p, M)) - (
        k1 * (x - w) ** 2 / 2 + k2 * x**2 / 2 - M * g * x
    )
    D = c1 * (x.diff(t) - w.diff(t)) ** 2 / 2 + c2 * x.diff(t) ** 2 / 2
    Mref, fref = lagrange_reference(L, [x], [(p, (-F - sp.diff(D, x.diff(t))) * N.x)], N)
    assert_same(eg.derive(modeling_415, method=method).eom, Mref, fref)


@pytest.mark.parametrize("method", METHODS)
def test_translational_413_massless_node(trans_413, method):
    M, K1, K2, C = P("M K1 K2 C")
    x, y, F = me.dynamicsymbols("x y F")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    px, py = line_point(O, N, "px", x), line_point(O, N, "py", y)
    L = me.Lagrangian(N, me.Particle("M", px, M)) - (K1 * x**2 / 2 + K2 * (y - x) ** 2 / 2)
    forces = [(px, F * N.x), (py, -C * y.diff(t) * N.x)]
    Mref, fref = lagrange_reference(L, [x, y], forces, N)
    assert Mref == sp.Matrix([[M, 0], [0, 0]])  # y has no inertia: a zero row
    assert_same(eg.derive(trans_413, method=method).eom, Mref, fref)


@pytest.mark.parametrize("method", METHODS)
def test_rotational_413_velocity_source(rot_413, method):
    J, C1, C2 = P("J C1 C2")
    theta, Omega = me.dynamicsymbols("theta Omega")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    rotor_frame = N.orientnew("rotor", "Axis", [theta, N.z])
    rotor = me.RigidBody("rotor", O, rotor_frame, 0, (me.inertia(rotor_frame, 0, 0, J), O))
    # Rayleigh D = C1 (theta' - Omega)^2/2 + C2 theta'^2/2 as a torque on the rotor
    D = C1 * (theta.diff(t) - Omega) ** 2 / 2 + C2 * theta.diff(t) ** 2 / 2
    L = me.Lagrangian(N, rotor)
    Mref, fref = lagrange_reference(
        L, [theta], [(rotor_frame, -sp.diff(D, theta.diff(t)) * N.z)], N
    )
    assert_same(eg.derive(rot_413, method=method).eom, Mref, fref)
