"""Closed-form textbook results: seed problems 4.4, 4.13, 4.15, 4.16, 4.18 and classics.

Every expected equation is derived by hand in the comments and typed in the
test; transfer functions are solved by hand (Cramer's rule) and compared
with the Laplace transform of eomgen's equations, which is what is under test.
Both derivation methods are checked against the same hand result.
"""

from __future__ import annotations

import pytest
import sympy as sp

import eomgen as eg

t = eg.t
s = sp.Symbol("s")
METHODS = [eg.newton, eg.lagrange]
G = eg.GROUND


def P(names: str):
    return sp.symbols(names, positive=True)


def fn(name: str) -> sp.Expr:
    return sp.Function(name)(t)


def zero(expr) -> bool:
    return sp.simplify(sp.cancel(sp.expand(expr))) == 0


def same_matrix(a, b) -> bool:
    a, b = sp.Matrix(a), sp.Matrix(b)
    return a.shape == b.shape and all(zero(x) for x in a - b)


def residual(eom) -> sp.Matrix:
    """M q'' - f from eomgen's mass matrix and forcing."""
    qdd = sp.Matrix([qi.diff(t, 2) for qi in eom.q])
    return sp.Matrix(eom.mass_matrix) * qdd - sp.Matrix(eom.forcing)


def mck(eom) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """M, C, K of a linear EOM as Jacobians of its residual (computed here, with sympy)."""
    r = residual(eom)
    q = list(eom.q)
    return (
        r.jacobian([qi.diff(t, 2) for qi in q]),
        r.jacobian([qi.diff(t) for qi in q]),
        r.jacobian(q),
    )


def laplace(expr: sp.Expr, funcs: dict[sp.Expr, sp.Symbol]) -> sp.Expr:
    """Laplace transform with zero initial conditions: f^(n)(t) -> s^n F(s)."""
    for f, F in funcs.items():
        expr = expr.subs(f.diff(t, 3), s**3 * F).subs(f.diff(t, 2), s**2 * F)
        expr = expr.subs(f.diff(t), s * F).subs(f, F)
    return expr


def solve_tf(eom, inputs: dict[sp.Expr, sp.Symbol]) -> dict[sp.Symbol, sp.Expr]:
    """Solve the Laplace-transformed eomgen equations for the coordinates."""
    unknowns = {
        qi: sp.Symbol(f"{name.upper()}_s") for qi, name in zip(eom.q, eom.names, strict=True)
    }
    eqs = [laplace(e.lhs - e.rhs, {**unknowns, **inputs}) for e in eom.equations]
    sol = sp.solve(eqs, list(unknowns.values()), dict=True)
    assert len(sol) == 1
    return {name: sol[0][unknowns[qi]] for qi, name in zip(eom.q, eom.names, strict=True)}


# ---------------------------------------------------------------------------
# 1-DOF mass-spring-damper
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_sdof_equation_and_transfer_function(sdof, method):
    m, k, c = P("m k c")
    x, F = fn("x"), fn("F")
    eom = eg.derive(sdof, method=method).eom
    # FBD of m: m x'' = F - k x - c x'
    assert eom.q == (x,)
    assert same_matrix(eom.mass_matrix, [[m]])
    assert same_matrix(eom.forcing, [F - k * x - c * x.diff(t)])
    Fs = sp.Symbol("F_s")
    H = solve_tf(eom, {F: Fs})["x"] / Fs
    assert zero(H - 1 / (m * s**2 + c * s + k))


# ---------------------------------------------------------------------------
# 4.18: two masses
# ---------------------------------------------------------------------------


def _hand_418():
    m1, m2, k1, k2, b1, b2 = P("m1 m2 k1 k2 b1 b2")
    x1, x2, F = fn("x1"), fn("x2"), fn("F")
    # FBD of m1: m1 x1'' = F - k1 x1 - b1 x1' + k2 (x2 - x1) + b2 (x2' - x1')
    # FBD of m2: m2 x2'' = -k2 (x2 - x1) - b2 (x2' - x1')
    f = [
        F - k1 * x1 - b1 * x1.diff(t) + k2 * (x2 - x1) + b2 * (x2 - x1).diff(t),
        -k2 * (x2 - x1) - b2 * (x2 - x1).diff(t),
    ]
    return (m1, m2, k1, k2, b1, b2), (x1, x2, F), f


@pytest.mark.parametrize("method", METHODS)
def test_two_mass_418_equations(two_mass_418, method):
    (m1, m2, *_), (x1, x2, _F), f = _hand_418()
    eom = eg.derive(two_mass_418, method=method).eom
    assert eom.q == (x1, x2)
    assert same_matrix(eom.mass_matrix, sp.diag(m1, m2))
    assert same_matrix(eom.forcing, f)


@pytest.mark.parametrize("method", METHODS)
def test_two_mass_418_transfer_functions(two_mass_418, method):
    (m1, m2, k1, k2, b1, b2), (_x1, _x2, F), _ = _hand_418()
    # Laplace transform of the hand equations:
    #   [m1 s^2 + (b1+b2) s + k1 + k2    -(b2 s + k2)    ] [X1]   [F]
    #   [-(b2 s + k2)                     m2 s^2 + b2 s + k2] [X2] = [0]
    # Cramer's rule:
    #   H1 = X1/F = (m2 s^2 + b2 s + k2) / Delta,  H2 = X2/F = (b2 s + k2) / Delta,
    #   Delta = (m1 s^2 + (b1+b2) s + k1+k2)(m2 s^2 + b2 s + k2) - (b2 s + k2)^2
    delta = (m1 * s**2 + (b1 + b2) * s + k1 + k2) * (m2 * s**2 + b2 * s + k2) - (b2 * s + k2) ** 2
    H1 = (m2 * s**2 + b2 * s + k2) / delta
    H2 = (b2 * s + k2) / delta
    Fs = sp.Symbol("F_s")
    sol = solve_tf(eg.derive(two_mass_418, method=method).eom, {F: Fs})
    assert zero(sol["x1"] / Fs - H1)
    assert zero(sol["x2"] / Fs - H2)


def test_two_mass_418_characteristic_polynomial(two_mass_418):
    (m1, m2, k1, k2, b1, b2), _, _ = _hand_418()
    M, C, K = mck(eg.derive(two_mass_418).eom)
    delta = (m1 * s**2 + (b1 + b2) * s + k1 + k2) * (m2 * s**2 + b2 * s + k2) - (b2 * s + k2) ** 2
    assert zero((M * s**2 + C * s + K).det() - delta)
    assert sp.degree(sp.expand(delta), s) == 4


# ---------------------------------------------------------------------------
# 4.4: the hoist
# ---------------------------------------------------------------------------


def _hoist_hand():
    r, R, r1, r2, M, J, g, beta = P("r R r1 r2 M J g beta")
    X, tau = fn("X"), fn("tau")
    # Kinematics (4.4a): a cw pinion turn theta turns the gear ccw by phi = r theta / R;
    # the drums wind in r1 phi and r2 phi of cable; the movable pulley rises by the
    # mean, X = (r1 + r2) phi / 2 = (r1 + r2) r theta / (2 R).
    # T = M X'^2/2 + J phi'^2/2 = (M + 4 J/(r1+r2)^2) X'^2 / 2
    # V = M g sin(beta) X;  delta W = tau delta theta = 2 R tau / (r (r1+r2)) delta X
    meff = M + 4 * J / (r1 + r2) ** 2
    rhs = 2 * R * tau / (r * (r1 + r2)) - M * g * sp.sin(beta)
    return (r, R, r1, r2, M, J, g, beta), (X, tau), meff, rhs


@pytest.mark.parametrize("method", METHODS)
def test_hoist_44_equation_in_X_alone(hoist_44, method):
    _, (X, tau), meff, rhs = _hoist_hand()
    eom = eg.derive(hoist_44, method=method).eom
    assert eom.q == (X,)
    assert eom.inputs == (tau,)
    assert same_matrix(eom.mass_matrix, [[meff]])
    assert same_matrix(eom.forcing, [rhs])
    (eq,) = eom.equations
    assert zero(eq.lhs - eq.rhs - (meff * X.diff(t, 2) - rhs))


def test_hoist_44a_kinematics(hoist_44, hoist_44_theta):
    (r, R, r1, r2, *_), (X, _), _, _ = _hoist_hand()
    theta = fn("theta")
    red = eg.reduce(hoist_44)
    assert red.names == ("X",)
    assert zero(red.position_of("theta") - 2 * R * X / (r * (r1 + r2)))
    assert zero(red.position_of("phi") - 2 * X / (r1 + r2))
    red = eg.reduce(hoist_44_theta)
    assert red.names == ("theta",)
    # equation (1) of 4.4: X = (r1 + r2) r theta / (2 R)
    assert zero(red.position_of("X") - (r1 + r2) * r * theta / (2 * R))


@pytest.mark.parametrize("method", METHODS)
def test_hoist_44_in_theta_is_the_same_motion(hoist_44_theta, method):
    (r, R, r1, r2, M, _J, g, beta), (_, tau), meff, _ = _hoist_hand()
    theta = fn("theta")
    n = (r1 + r2) * r / (2 * R)  # X = n theta
    eom = eg.derive(hoist_44_theta, method=method).eom
    # T = meff (n theta')^2/2, V = M g sin(beta) n theta, Q_theta = tau
    assert same_matrix(eom.mass_matrix, [[meff * n**2]])
    assert same_matrix(eom.forcing, [tau - M * g * sp.sin(beta) * n])
    assert eom.q == (theta,)


def test_hoist_44c_torque_for_a_tenth_g():
    # By hand: r1 + r2 = 0.5 m, 4 J/(r1 + r2)^2 = 80 kg, M + 80 = 130 kg;
    # 130 * 0.98 = 127.4 N, M g sin 30 = 245 N, sum 372.4 N;
    # r (r1 + r2)/(2 R) = 0.05 * 0.5 / 0.8 = 0.03125 m  ->  tau = 11.6375 N m.
    R, r2, r1, r, M, g, J = 0.4, 0.3, 0.2, 0.05, 50.0, 9.8, 5.0
    beta = sp.pi / 6
    tau = r * (r1 + r2) / (2 * R) * ((M + 4 * J / (r1 + r2) ** 2) * 0.1 * g + M * g * sp.sin(beta))
    assert float(tau) == pytest.approx(11.6375, rel=1e-12)


@pytest.mark.parametrize("method", METHODS)
def test_hoist_44c_torque_from_the_derived_equation(hoist_44, method):
    syms, (X, tau), _, _ = _hoist_hand()
    r, R, r1, r2, M, J, g, beta = syms
    values = {
        R: sp.Rational(2, 5),
        r2: sp.Rational(3, 10),
        r1: sp.Rational(1, 5),
        r: sp.Rational(1, 20),
        M: 50,
        g: sp.Rational(49, 5),
        J: 5,
        beta: sp.pi / 6,
    }
    (eq,) = eg.derive(hoist_44, method=method).eom.equations
    u = sp.Symbol("u")
    eq = (eq.lhs - eq.rhs).subs(values).subs(X.diff(t, 2), g.subs(values) / 10).subs(tau, u)
    (solution,) = sp.solve(eq, u)
    assert float(solution) == pytest.approx(11.6375, rel=1e-12)


def test_hoist_44d_without_the_gear_needs_more_torque():
    # 4.4(d): the motor drives the drums directly (theta = phi), so
    # tau_d = (r1 + r2)/2 * 372.4 N = 93.1 N m, R/r = 8 times the geared torque.
    r1, r2, M, J, g, beta = P("r1 r2 M J g beta")
    direct = eg.System(
        "4.4d",
        elements=(
            eg.Torque("tau", at="phi"),
            eg.Inertia("J", at="phi"),
            eg.Drum("drum1", between=("phi", "xa"), r="r1"),
            eg.Drum("drum2", between=("phi", "xb"), r="r2"),
            eg.Pulley("P", center="X", ends=("xa", "xb")),
            eg.Mass("M", at="X"),
        ),
        coordinates=(
            eg.Coordinate("phi", kind="rotational"),
            eg.Coordinate("xa"),
            eg.Coordinate("xb"),
            eg.Coordinate("X", gravity=-sp.sin(beta)),
        ),
        gravity=g,
        independent=("X",),
    )
    X, tau = fn("X"), fn("tau")
    (eq,) = eg.derive(direct, method=eg.newton).eom.equations
    values = {
        r2: sp.Rational(3, 10),
        r1: sp.Rational(1, 5),
        M: 50,
        g: sp.Rational(49, 5),
        J: 5,
        beta: sp.pi / 6,
    }
    u = sp.Symbol("u")
    (solution,) = sp.solve(
        (eq.lhs - eq.rhs).subs(values).subs(X.diff(t, 2), sp.Rational(49, 50)).subs(tau, u), u
    )
    assert float(solution) == pytest.approx(93.1, rel=1e-12)
    assert float(solution) / 11.6375 == pytest.approx(8.0)


def test_hoist_44b_free_body_diagrams_and_internal_forces(hoist_44):
    (r, R, r1, r2, _M, J, _g, _beta), (X, tau), _, _ = _hoist_hand()
    d = eg.derive(hoist_44, method=eg.newton)
    fbd = {st.body: st for st in d.steps if st.kind == "fbd"}
    # pinion, gear + drums, both cable ends, pulley / mass
    assert set(fbd) == {"theta", "phi", "xa", "xb", "X"}
    assert any(f.internal for f in fbd["theta"].forces)  # the tooth force
    assert any(f.internal for f in fbd["X"].forces)  # the rope tension
    internal = next(st for st in d.steps if st.title == "Internal forces")
    values = {str(e.lhs): e.rhs for e in internal.equations}
    # massless pinion: tau = r F  ->  F = tau / r
    assert zero(values["F_mesh"] - tau / r)
    # gear: J phi'' = R F - (r1 + r2) T with phi'' = 2 X''/(r1 + r2)
    T = (R * tau / r - J * 2 * X.diff(t, 2) / (r1 + r2)) / (r1 + r2)
    assert zero(values["T_P"] - T)
    assert not any(e.rhs.has(*values) for e in d.steps[-1].equations)  # eliminated


# ---------------------------------------------------------------------------
# 4.16: lever, small motion
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_lever_416(lever_416, method):
    m, k, b, l1, l2 = P("m k b l1 l2")
    x, F = fn("x"), fn("F")
    # xb = -(l2/l1) x;  T = m x'^2/2, V = k xb^2/2, D = b xb'^2/2
    # => m x'' + (l2/l1)^2 (b x' + k x) = F
    eom = eg.derive(lever_416, method=method).eom
    assert eom.q == (x,)
    assert same_matrix(eom.mass_matrix, [[m]])
    assert same_matrix(eom.forcing, [F - (l2 / l1) ** 2 * (b * x.diff(t) + k * x)])
    Fs = sp.Symbol("F_s")
    H = solve_tf(eom, {F: Fs})["x"] / Fs
    assert zero(H - 1 / (m * s**2 + (l2 / l1) ** 2 * (b * s + k)))


# ---------------------------------------------------------------------------
# 4.15: position source, gravity, force against the positive direction
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_modeling_415(modeling_415, method):
    M, k1, c1, k2, c2, g = P("M k1 c1 k2 c2 g")
    x, w, F = fn("x"), fn("w"), fn("F")
    # FBD of M (down positive): weight +M g, F up -F, upper spring/damper
    # -k1 (x - w) - c1 (x' - w'), lower -k2 x - c2 x'.
    eom = eg.derive(modeling_415, method=method).eom
    assert eom.q == (x,)
    assert set(eom.inputs) == {w, F}
    assert same_matrix(eom.mass_matrix, [[M]])
    f = M * g - F - k1 * (x - w) - c1 * (x - w).diff(t) - k2 * x - c2 * x.diff(t)
    assert same_matrix(eom.forcing, [f])


# ---------------------------------------------------------------------------
# 4.13: a first-order rotational system and a third-order translational one
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_rotational_413(rot_413, method):
    J, C1, C2 = P("J C1 C2")
    theta, Omega = fn("theta"), fn("Omega")
    om = sp.Function("omega")(t)
    eom = eg.derive(rot_413, method=method).eom
    assert eom.q == (theta,)
    assert Omega in eom.inputs
    # FBD of the rotor: J w' = C1 (Omega - w) - C2 w, with w = theta'
    assert same_matrix(eom.mass_matrix, [[J]])
    assert same_matrix(eom.forcing, [C1 * (Omega - theta.diff(t)) - C2 * theta.diff(t)])
    # the angle itself never appears: a first-order equation in w
    assert not eom.forcing[0].subs(theta.diff(t), om).has(theta)
    first = residual(eom)[0].subs(theta.diff(t, 2), om.diff(t)).subs(theta.diff(t), om)
    assert zero(first - (J * om.diff(t) + (C1 + C2) * om - C1 * Omega))


def test_rotational_413_order(rot_413):
    J, C1, C2 = P("J C1 C2")
    M, C, K = mck(eg.derive(rot_413).eom)
    # hand: J theta'' + (C1 + C2) theta' = C1 Omega  ->  det = J s^2 + (C1 + C2) s
    hand = J * s**2 + (C1 + C2) * s
    det = sp.expand((M * s**2 + C * s + K).det())
    assert zero(det - hand)
    assert sp.degree(det, s) == 2
    # the root s = 0 is the free angle; in the output w = theta' the order is 1
    assert sp.degree(sp.cancel(det / s), s) == 1


@pytest.mark.parametrize("method", METHODS)
def test_translational_413(trans_413, method):
    M_, K1, K2, C = P("M K1 K2 C")
    x, y, F = fn("x"), fn("y"), fn("F")
    eom = eg.derive(trans_413, method=method).eom
    assert eom.q == (x, y)
    # mass: M x'' = F - K1 x - K2 (x - y);  massless node y: 0 = K2 (x - y) - C y'
    assert same_matrix(eom.mass_matrix, sp.diag(M_, 0))
    assert same_matrix(eom.forcing, [F - K1 * x - K2 * (x - y), K2 * (x - y) - C * y.diff(t)])
    # X/F by hand: Y = K2 X/(C s + K2), X/F = (C s + K2)/((M s^2 + K1 + K2)(C s + K2) - K2^2)
    Fs = sp.Symbol("F_s")
    H = solve_tf(eom, {F: Fs})["x"] / Fs
    assert zero(H - (C * s + K2) / ((M_ * s**2 + K1 + K2) * (C * s + K2) - K2**2))


def test_translational_413_is_third_order(trans_413):
    M_, K1, K2, C = P("M K1 K2 C")
    M, Cm, K = mck(eg.derive(trans_413).eom)
    # det [[M s^2 + K1 + K2, -K2], [-K2, C s + K2]] = M C s^3 + M K2 s^2 + (K1 + K2) C s + K1 K2
    hand = M_ * C * s**3 + M_ * K2 * s**2 + (K1 + K2) * C * s + K1 * K2
    det = sp.expand((M * s**2 + Cm * s + K).det())
    assert zero(det - hand)
    assert sp.degree(det, s) == 3


@pytest.mark.parametrize("method", METHODS)
def test_massless_series(massless_series, method):
    m, k1, c1, k2 = P("m k1 c1 k2")
    x, y1, y2, F = fn("x"), fn("y1"), fn("y2"), fn("F")
    eom = eg.derive(massless_series, method=method).eom
    assert eom.q == (x, y1, y2)
    # m x'' = F - k1 (x - y1);  0 = k1 (x - y1) - c1 (y1' - y2');  0 = c1 (y1' - y2') - k2 y2
    assert same_matrix(eom.mass_matrix, sp.diag(m, 0, 0))
    f = [
        F - k1 * (x - y1),
        k1 * (x - y1) - c1 * (y1 - y2).diff(t),
        c1 * (y1 - y2).diff(t) - k2 * y2,
    ]
    assert same_matrix(eom.forcing, f)
    M, C, K = mck(eom)
    # (m s^2 + k1)[(k1 + c1 s)(c1 s + k2) - c1^2 s^2] - k1^2 (c1 s + k2): degree 3
    hand = (m * s**2 + k1) * ((k1 + c1 * s) * (c1 * s + k2) - c1**2 * s**2) - k1**2 * (c1 * s + k2)
    assert zero((M * s**2 + C * s + K).det() - hand)
    assert sp.degree(sp.expand(hand), s) == 3


# ---------------------------------------------------------------------------
# Gear-reflected inertia
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_gear_train_reflected_inertia(gear_train, method):
    J1, J2, c1, k, r1, r2 = P("J1 J2 c1 k r1 r2")
    theta2, tau = fn("theta2"), fn("tau")
    # theta1 ccw, theta2 cw, external mesh: r1 theta1 = r2 theta2, theta1 = (r2/r1) theta2
    # T = (J1 (r2/r1)^2 + J2) theta2'^2/2, D = c1 (r2/r1)^2 theta2'^2/2, V = k theta2^2/2,
    # Q = (r2/r1) tau
    n = r2 / r1
    eom = eg.derive(gear_train, method=method).eom
    assert eom.q == (theta2,)
    assert same_matrix(eom.mass_matrix, [[J2 + J1 * n**2]])
    assert same_matrix(eom.forcing, [n * tau - c1 * n**2 * theta2.diff(t) - k * theta2])


def test_gear_train_reversed_sense_flips_the_torque(gear_train):
    J1, J2, c1, k, r1, r2 = P("J1 J2 c1 k r1 r2")
    theta2, tau = fn("theta2"), fn("tau")
    # both ccw: the external mesh reverses, theta1 = -(r2/r1) theta2, Q = -(r2/r1) tau
    ccw = eg.System(
        "gear train ccw",
        elements=gear_train.elements,
        coordinates=(
            eg.Coordinate("theta1", kind="rotational"),
            eg.Coordinate("theta2", kind="rotational"),
        ),
        independent=("theta2",),
    )
    n = r2 / r1
    eom = eg.derive(ccw).eom
    assert same_matrix(eom.mass_matrix, [[J2 + J1 * n**2]])
    assert same_matrix(eom.forcing, [-n * tau - c1 * n**2 * theta2.diff(t) - k * theta2])


def test_free_length_and_driven_pulley():
    # spring from ground with free length L: m x'' = -k (x - L)
    k, L = P("k L")
    x = fn("x")
    sys1 = eg.System("L", (eg.Mass("m", at="x"), eg.Spring("k", between=(G, "x"), free_length=L)))
    for method in METHODS:
        eom = eg.derive(sys1, method=method).eom
        assert same_matrix(eom.forcing, [-k * (x - L)])
    # and both methods print it alike (Newton once showed (-L k - k (1 - L)) x)
    assert eg.derive(sys1, method=eg.newton).eom.forcing == eg.derive(sys1).eom.forcing
    # pulley centre c = (w + xa)/2 with w prescribed, gravity down on Mc:
    # T = ma xa'^2/2 + Mc (w' + xa')^2/8, V = k xa^2/2 - Mc g (w + xa)/2
    # => (ma + Mc/4) xa'' = Mc g/2 - Mc w''/4 - k xa
    Mc, ma, g = P("Mc ma g")
    xa, w = fn("xa"), fn("w")
    sys2 = eg.System(
        "driven pulley",
        (
            eg.Motion("w", at="top"),
            eg.Pulley("P", center="c", ends=("top", "xa")),
            eg.Mass("Mc", at="c"),
            eg.Mass("ma", at="xa"),
            eg.Spring("k", between=("xa", G)),
        ),
        coordinates=(eg.Coordinate("top"), eg.Coordinate("c", gravity=1), eg.Coordinate("xa")),
        gravity=g,
        independent=("xa",),
    )
    for method in METHODS:
        eom = eg.derive(sys2, method=method).eom
        assert eom.q == (xa,)
        assert same_matrix(eom.mass_matrix, [[ma + Mc / 4]])
        assert same_matrix(eom.forcing, [Mc * g / 2 - Mc * w.diff(t, 2) / 4 - k * xa])


# ---------------------------------------------------------------------------
# Newton and Lagrange agree on every fixture
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "name",
    [
        "sdof",
        "two_mass_418",
        "hoist_44",
        "hoist_44_theta",
        "lever_416",
        "modeling_415",
        "rot_413",
        "trans_413",
        "gear_train",
        "massless_series",
    ],
)
def test_newton_equals_lagrange(request, name):
    system = request.getfixturevalue(name)
    a = eg.derive(system, method=eg.newton).eom
    b = eg.derive(system, method=eg.lagrange).eom
    assert a.q == b.q
    assert a.inputs == b.inputs
    assert same_matrix(a.mass_matrix, b.mass_matrix)
    assert same_matrix(a.forcing, b.forcing)
    assert a.equivalent(b)
    assert b.equivalent(a)
