"""Rigid bars, pendulums, massive pulleys and rolling (issue 14) against textbook results.

Every expected value is worked here from the textbook formula (never from
eomgen's output); every system is derived by Newton and by Lagrange, which
must agree.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import eomgen as eg
from eomgen.errors import DeclarationError, ModelError

SYSTEMS = Path(__file__).resolve().parents[2] / "systems"
t = sp.Symbol("t")


def large(name: str) -> str:
    """A system file's text with its bar turned large-angle (the exact, nonlinear EOM)."""
    text = (SYSTEMS / f"{name}.toml").read_text()
    assert "\nlarge_angle" not in text
    return text.replace('kind = "bar"\n', 'kind = "bar"\nlarge_angle = true\n')


def P(names: str):
    return sp.symbols(names, positive=True)


def both(system: eg.System):
    """Newton's and Lagrange's EOM, which must state the same equations."""
    n, lg = eg.newton(system).eom, eg.lagrange(system).eom
    assert n.equivalent(lg)
    return n


def values(system: eg.System) -> dict:
    return system.values()


def natural_frequencies(lin, vals) -> np.ndarray:
    """sqrt of the eigenvalues of M^-1 K (numpy), ascending."""
    M = np.array(sp.Matrix(lin.M).xreplace(vals), dtype=float)
    K = np.array(sp.Matrix(lin.K).xreplace(vals), dtype=float)
    return np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real))


# -- pendulums ------------------------------------------------------------------
def test_simple_pendulum_frequency_and_equilibria():
    small = eg.linearize(both(eg.load(SYSTEMS / "pendulum_simple.toml")))
    system = eg.loads(large("pendulum_simple"))
    eom = both(system)
    (theta,) = eom.q
    m, L, g = P("m L g")
    # the exact EOM: m L^2 theta'' = -m g L sin(theta)
    assert sp.simplify(eom.mass_matrix[0, 0] - m * L**2) == 0
    assert sp.simplify(eom.forcing[0] + m * g * L * sp.sin(theta)) == 0
    hanging = eg.linearize(eom, at={theta: 0})
    inverted = eg.linearize(eom, at={theta: sp.pi})
    # hanging: omega = sqrt(g/L); inverted: K < 0, a real pole +sqrt(g/L): unstable
    assert sp.simplify(sp.sqrt(hanging.K[0, 0] / hanging.M[0, 0]) - sp.sqrt(g / L)) == 0
    assert sp.simplify(inverted.K[0, 0] / inverted.M[0, 0] + g / L) == 0
    assert sp.simplify(sp.Matrix(small.K) - sp.Matrix(hanging.K)) == sp.zeros(1)
    vals = values(system)
    w = natural_frequencies(hanging, vals)[0]
    assert w == pytest.approx(math.sqrt(9.81 / 1.2), rel=1e-12)
    pol = np.roots(
        [float(inverted.M[0, 0].xreplace(vals)), 0, float(inverted.K[0, 0].xreplace(vals))]
    )
    assert max(pol.real) == pytest.approx(math.sqrt(9.81 / 1.2), rel=1e-9)


def test_physical_pendulum_frequency():
    system = eg.load(SYSTEMS / "pendulum_physical.toml")
    lin = eg.linearize(both(system))
    m, l, d, g = P("m l d g")
    J_O = m * l**2 / 12 + m * d**2  # parallel axis theorem
    assert sp.simplify(lin.M[0, 0] - J_O) == 0
    assert sp.simplify(lin.K[0, 0] - m * g * d) == 0
    w = natural_frequencies(lin, values(system))[0]
    J_num = 2 * 1**2 / 12 + 2 * 0.3**2
    assert w == pytest.approx(math.sqrt(2 * 9.81 * 0.3 / J_num), rel=1e-12)


def test_rotor_with_offset_centre_of_mass_is_a_physical_pendulum():
    # a rotor (J about its centre of mass) whose centre is d below the pivot: m g d sin(theta)
    m, d, J, g = P("m d J g")
    rotor = eg.Bar("rotor", angle="theta", m=m, J=J, cm=d, axis="down", large_angle=True)
    eom = both(eg.System("rotor", (rotor,), gravity=g))
    (theta,) = eom.q
    assert sp.simplify(eom.forcing[0] + m * g * d * sp.sin(theta)) == 0
    assert sp.simplify(eom.mass_matrix[0, 0] - (J + m * d**2)) == 0


@pytest.mark.parametrize("exact", [False, True], ids=["small angle", "linearized exact"])
def test_pendulum_on_a_cart_linearized_poles(exact):
    path = SYSTEMS / "cart_pendulum.toml"
    system = eg.loads(large("cart_pendulum")) if exact else eg.load(path)
    eom = both(system)
    theta = eom.q[1]
    lin = eg.linearize(eom, at={theta: 0}) if exact else eg.linearize(eom)
    # textbook (Ogata; Franklin-Powell): inverted pendulum, pivot-to-cm distance ell,
    # inertia I about the cm; besides the double pole at 0 (the cart),
    # s^2 = (M + m) m g ell / ((M + m)(I + m ell^2) - m^2 ell^2)
    M_, m, l, g = 1.0, 0.2, 0.6, 9.81
    ell, I = l / 2, m * l**2 / 12
    s2 = (M_ + m) * m * g * ell / ((M_ + m) * (I + m * ell**2) - (m * ell) ** 2)
    vals = values(system)
    Mn = np.array(sp.Matrix(lin.M).xreplace(vals), dtype=float)
    Kn = np.array(sp.Matrix(lin.K).xreplace(vals), dtype=float)
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(Mn, -Kn)).real)  # s^2 values
    assert lam[-1] == pytest.approx(s2, rel=1e-12)
    assert abs(lam[0]) < 1e-12
    # two routes: the state-space poles are +-sqrt(s2) and a double zero
    ss = eg.state_space(lin)
    A = np.array(sp.Matrix(ss.A).xreplace(vals), dtype=float)
    poles = np.sort(np.linalg.eigvals(A).real)
    assert poles[-1] == pytest.approx(math.sqrt(s2), rel=1e-9)
    assert poles[0] == pytest.approx(-math.sqrt(s2), rel=1e-9)
    # the force on the cart is its input
    F = sp.Function("F")(t)
    assert lin.B0[0, list(lin.inputs).index(F)] == 1


def test_double_pendulum_small_motion_textbook_matrices():
    m1, m2, L1, L2, g = P("m1 m2 L1 L2 g")
    system = eg.System(
        "double pendulum",
        (
            eg.Bar("upper", angle="th1", m=0, J=0, axis="down", points={"x1": L1}),
            eg.Mass("m1", at="x1"),
            eg.Bar("lower", angle="th2", pivot="x1", m=0, J=0, axis="down", points={"x2": L2}),
            eg.Mass("m2", at="x2"),
        ),
        gravity=g,
        independent=("th1", "th2"),
    )
    lin = eg.linearize(both(system))
    # textbook: M = [[(m1+m2) L1^2, m2 L1 L2], [m2 L1 L2, m2 L2^2]], K = diag((m1+m2) g L1, m2 g L2)
    M = sp.Matrix([[(m1 + m2) * L1**2, m2 * L1 * L2], [m2 * L1 * L2, m2 * L2**2]])
    K = sp.diag((m1 + m2) * g * L1, m2 * g * L2)
    assert sp.simplify(sp.Matrix(lin.M) - M) == sp.zeros(2)
    assert sp.simplify(sp.Matrix(lin.K) - K) == sp.zeros(2)
    # equal masses and lengths: omega^2 = (2 -+ sqrt 2) g / L
    vals = {m1: 1, m2: 1, L1: 1, L2: 1, g: 9.81}
    w = natural_frequencies(lin, vals)
    assert w == pytest.approx(np.sqrt([(2 - math.sqrt(2)) * 9.81, (2 + math.sqrt(2)) * 9.81]))


# -- half car -------------------------------------------------------------------
def test_half_car_pitch_bounce_frequencies_and_nodes():
    system = eg.load(SYSTEMS / "half_car.toml")
    assert (
        len(
            [
                ln
                for ln in (SYSTEMS / "half_car.toml").read_text().splitlines()
                if ln.strip() and not ln.startswith("#")
            ]
        )
        < 60
    )
    lin = eg.linearize(both(system))
    M, I, a, b, kf, kr = 1200.0, 1500.0, 1.2, 1.5, 35e3, 38e3
    # textbook (Thomson; Rao): with z up at the cm and theta nose up,
    # M I w^4 - (M (kf a^2 + kr b^2) + I (kf + kr)) w^2 + (kf + kr)(kf a^2 + kr b^2) - (kr b - kf a)^2 = 0
    k11, k12, k22 = kf + kr, kr * b - kf * a, kf * a**2 + kr * b**2
    A, B, C = M * I, -(M * k22 + I * k11), k11 * k22 - k12**2
    w2 = np.sort(
        [
            (-B - math.sqrt(B * B - 4 * A * C)) / (2 * A),
            (-B + math.sqrt(B * B - 4 * A * C)) / (2 * A),
        ]
    )
    w = natural_frequencies(lin, values(system))
    assert w == pytest.approx(np.sqrt(w2), rel=1e-12)
    # nodes: a mode z = X, theta = Theta has its node (no vertical motion) at a distance
    # -X/Theta ahead of the cm; from the first row (k11 - M w^2) X = k12 Theta... sign as in
    # K = [[k11, -k12], [-k12, k22]] for z up, theta nose up (front spring at +a)
    Kn = np.array(sp.Matrix(lin.K).xreplace(values(system)), dtype=float)
    Mn = np.array(sp.Matrix(lin.M).xreplace(values(system)), dtype=float)
    assert Kn == pytest.approx(np.array([[k11, -k12], [-k12, k22]]))
    for wi2 in w2:
        ratio = (-k12) / (M * wi2 - k11)  # X / Theta from the first row
        vals, vecs = np.linalg.eig(np.linalg.solve(Mn, Kn))
        v = vecs[:, np.argmin(abs(vals - wi2))]
        assert v[0] / v[1] == pytest.approx(ratio, rel=1e-9)
    # the road inputs drive the body through the springs
    road_f = sp.Function("road_f")(t)
    assert float(
        lin.B0[0, list(lin.inputs).index(road_f)].xreplace(values(system))
    ) == pytest.approx(kf)


# -- rolling, pulleys, rack and pinion --------------------------------------------
def test_rolling_cylinder_on_a_spring():
    system = eg.load(SYSTEMS / "rolling_cylinder.toml")
    lin = eg.linearize(both(system))
    m, r, _k = P("m r k")
    # effective mass m + J/r^2 with J = m r^2/2: omega = sqrt(2k/(3m))
    assert sp.simplify(lin.M[0, 0] - (m + m * r**2 / 2 / r**2)) == 0
    w = natural_frequencies(lin, values(system))[0]
    assert w == pytest.approx(math.sqrt(2 * 600 / (3 * 4)), rel=1e-12)


def test_atwood_machine_with_a_massive_pulley():
    system = eg.load(SYSTEMS / "atwood_massive_pulley.toml")
    eom = both(system)
    m1, m2, J, r, g = P("m1 m2 J r g")
    acc = eom.forcing[0] / eom.mass_matrix[0, 0]
    assert sp.simplify(acc - (m1 - m2) * g / (m1 + m2 + J / r**2)) == 0
    assert float(acc.xreplace(values(system))) == pytest.approx((3 - 2) * 9.81 / (5 + 0.02 / 0.01))


def test_movable_massive_pulley():
    # a pulley of mass m_p, inertia J, radius r hangs in a rope fixed at the top left
    # (xa = 0) and pulled at the right end; centre x_c = x_b / 2, spin phi = x_b / (2 r):
    # T = (m_p/4 + J/(4 r^2)) x_b'' gives the effective mass at the rope end
    m_p, J, r, g = P("m_p J r g")
    F = sp.Function("F")(t)
    system = eg.System(
        "movable pulley",
        (
            eg.Bar("wheel", angle="phi", pivot="xc", m=m_p, J=J, points={"ground": -r, "xb": r}),
            eg.Force("F", at="xb"),
        ),
        coordinates=(
            eg.Coordinate("xc", positive="down", gravity=1),
            eg.Coordinate("phi", kind="rotational"),
            eg.Coordinate("xb", positive="down", gravity=1),
        ),
        gravity=g,
        independent=("xb",),
    )
    eom = both(system)
    assert sp.simplify(eom.mass_matrix[0, 0] - (m_p / 4 + J / (4 * r**2))) == 0
    assert sp.simplify(eom.forcing[0] - (F + m_p * g / 2)) == 0


def test_rack_and_pinion_with_pinion_inertia():
    # pinion inertia J, radius r, driving a rack of mass m: effective mass m + J/r^2
    m, J, r, _k = P("m J r k")
    system = eg.System(
        "rack and pinion",
        (
            eg.Bar("pinion", angle="phi", m=0, J=J, points={"x": r}),
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", eg.GROUND)),
            eg.Torque("tau", at="phi"),
        ),
    )
    eom = both(system)
    q = eom.names[0]
    tau = sp.Function("tau")(t)
    if q == "x":
        assert sp.simplify(eom.mass_matrix[0, 0] - (m + J / r**2)) == 0
        assert sp.simplify(eom.forcing[0].coeff(tau) - 1 / r) == 0
    else:
        assert sp.simplify(eom.mass_matrix[0, 0] - (J + m * r**2)) == 0


def test_massless_bar_generalises_the_lever():
    l1, l2, _m, k = P("l1 l2 m k")
    lever = eg.System(
        "lever",
        (
            eg.Lever("bar", between=("xa", "xb"), l1=l1, l2=l2),
            eg.Mass("m", at="xb"),
            eg.Spring("k", between=("xa", eg.GROUND)),
            eg.Force("F", at="xa"),
        ),
    )
    bar = eg.System(
        "bar",
        (
            eg.Bar("bar", angle="phi", m=0, J=0, points={"xa": -l1, "xb": l2}),
            eg.Mass("m", at="xb"),
            eg.Spring("k", between=("xa", eg.GROUND)),
            eg.Force("F", at="xa"),
        ),
    )
    a, b = both(lever), both(bar)
    assert a.names == b.names == ("xb",)
    assert sp.simplify(sp.Matrix(a.mass_matrix) - sp.Matrix(b.mass_matrix)) == sp.zeros(1)
    assert sp.simplify(sp.Matrix(a.forcing) - sp.Matrix(b.forcing)) == sp.zeros(1, 1)
    # a third point: the bar is a lever with any number of points
    three = eg.System(
        "three",
        (
            eg.Bar("bar", angle="phi", m=0, J=0, points={"xa": -l1, "xb": l2, "xc": 2 * l2}),
            eg.Mass("m", at="xb"),
            eg.Spring("k", between=("xa", eg.GROUND)),
            eg.Spring("k2", between=("xc", eg.GROUND)),
        ),
        independent=("xb",),
    )
    k2 = sp.Symbol("k2", positive=True)
    e = both(three)
    # xa = -l1/l2 xb, xc = 2 xb: stiffness k l1^2/l2^2 + 4 k2
    xb = e.q[0]
    assert sp.simplify(-e.forcing[0] - (k * l1**2 / l2**2 + 4 * k2) * xb) == 0


def test_bar_with_mass_on_a_moving_pivot_small_angle_and_point_mass_sag():
    # a massless rod L hanging from ground with a bob at its tip point is the simple pendulum
    _m, L, g = P("m L g")
    system = eg.System(
        "bob on a point",
        (
            eg.Bar("rod", angle="theta", m=0, J=0, axis="down", points={"x": L}),
            eg.Mass("m", at="x"),
        ),
        gravity=g,
        independent=("theta",),
    )
    lin = eg.linearize(both(system))
    assert sp.simplify(lin.K[0, 0] / lin.M[0, 0] - g / L) == 0


# -- declarations and refusals -----------------------------------------------------
@pytest.mark.parametrize(
    "name",
    [
        "half_car",
        "pendulum_simple",
        "pendulum_physical",
        "cart_pendulum",
        "rolling_cylinder",
        "atwood_massive_pulley",
    ],
)
def test_system_files_round_trip(name):
    system = eg.load(SYSTEMS / f"{name}.toml")
    again = eg.loads(eg.dump(system))
    assert eg.newton(again).eom.equivalent(eg.newton(system).eom)


def test_refusals():
    m, L = P("m L")
    text = (SYSTEMS / "half_car.toml").read_text()
    swing = eg.Bar("b", angle="th", m=m, J=0, cm=L, points={"x": L}, large_angle=True)
    with pytest.raises(ModelError, match="large-angle chains"):
        eg.System("c", (swing, eg.Bar("c", angle="ph", pivot="x", m=m, J=m, large_angle=True)))
    with pytest.raises(ModelError, match="cannot also be held by element 'rope'"):
        eg.System("c", (swing, eg.Mass("M", at="y"), eg.Cable("rope", between=("x", "y"))))
    with pytest.raises(ModelError, match="declares no gravity"):
        eg.System("p", (eg.Bar("b", angle="th", m=m, J=0, cm=L, axis="down"),))
    with pytest.raises(ModelError, match="axis must be"):
        eg.Bar("b", angle="th", m=m, J=0, axis="sideways")
    with pytest.raises(ModelError, match="give J"):
        eg.Bar("b", angle="th", m=m)
    with pytest.raises(DeclarationError, match="J"):
        eg.loads(text.replace('J = "I"\n', ""))
    with pytest.raises(ModelError, match="not both"):
        eg.Bar("b", angle="th", m=m, J=0, J_pivot=m)
    with pytest.raises(ModelError, match="must not be negative"):
        eg.Bar("b", angle="th", m=-1, J=0)
    with pytest.raises(ModelError, match="rotational"):
        eg.System("p", (eg.Bar("b", angle="x", m=m, J=m), eg.Mass("M", at="x")))
    with pytest.raises(DeclarationError, match="points"):
        eg.loads(text.replace('points = { z_f = "a", z_r = "-b" }', 'points = ["z_f"]'))
    with pytest.raises(DeclarationError, match="unknown name"):
        eg.loads(text.replace('z_r = "-b"', 'z_r = "-c"'))
    with pytest.raises(DeclarationError, match="large_angle"):
        eg.loads(text.replace('J = "I"', 'J = "I"\nlarge_angle = "yes"'))


def test_large_angle_points_move_by_l_sin_theta():
    # a rod (mass m, cm at d, inertia J) hanging from a pivot, a horizontal spring k at
    # s along it, a bob M at its tip L, a horizontal force F on the bob. Worked by hand:
    # T = (J + m d^2 + M L^2) th'^2 / 2, V = -m g d cos th - M g L cos th + k (s sin th)^2 / 2,
    # Q = F L cos th
    m, d, J, M, L, s, k, g = P("m d J M L s k g")
    th = sp.Function("th")(t)
    F = sp.Function("F")(t)
    rod = eg.Bar(
        "rod",
        angle="th",
        m=m,
        J=J,
        cm=d,
        axis="down",
        large_angle=True,
        points={"xs": s, "xb": L},
    )
    system = eg.System(
        "swing",
        (
            rod,
            eg.Mass("M", at="xb"),
            eg.Spring("k", between=("xs", eg.GROUND)),
            eg.Force("F", at="xb"),
        ),
        gravity=g,
    )
    eom = both(system)
    assert eom.names == ("th",)
    Mref = J + m * d**2 + M * L**2
    fref = (
        -(m * d + M * L) * g * sp.sin(th) - k * s**2 * sp.sin(th) * sp.cos(th) + F * L * sp.cos(th)
    )
    assert sp.simplify(eom.mass_matrix[0, 0] - Mref) == 0
    assert sp.simplify(eom.forcing[0] - fref) == 0
    # linearized about hanging: K = (m d + M L) g + k s^2; the bob's output is L theta
    lin = eg.linearize(eom, at={th: 0})
    assert sp.simplify(lin.K[0, 0] - ((m * d + M * L) * g + k * s**2)) == 0
    assert eg.output(lin, "xb").cq == (L,)
    # about the inverted position the spring still holds, the weight destabilizes
    up = eg.linearize(eom, at={th: sp.pi})
    assert sp.simplify(up.K[0, 0] - (k * s**2 - (m * d + M * L) * g)) == 0


def test_equilibria_hanging_and_inverted_by_near():
    system = eg.loads(large("pendulum_simple"))
    eom = eg.lagrange(system).eom
    (theta,) = eom.q
    with pytest.raises(eg.NonlinearError, match=r"2 steady states.*theta = 0; theta = pi"):
        eg.equilibrium(eom)
    down = eg.equilibrium(eom, near={"theta": 0.1})
    up = eg.equilibrium(eom, near={"theta": 3})
    assert down[theta] == 0
    assert up[theta] == sp.pi
    m, L, g = P("m L g")
    # stable hanging: K = m g L > 0; inverted: K = -m g L < 0 (a saddle)
    assert sp.simplify(eg.linearize(eom, down).K[0, 0] - m * g * L) == 0
    assert sp.simplify(eg.linearize(eom, up).K[0, 0] + m * g * L) == 0


def test_cli_analyze_near_picks_the_inverted_cart_pendulum(capsys, tmp_path):
    from eomgen.cli import main

    path = str(tmp_path / "cart_pendulum_exact.toml")
    Path(path).write_text(large("cart_pendulum"))
    assert main(["analyze", path, "--near", "theta=0"]) in (0, None)
    upright = capsys.readouterr().out
    # the textbook pole sqrt(s2) of test_pendulum_on_a_cart_linearized_poles
    M_, m, l, g = 1.0, 0.2, 0.6, 9.81
    ell, I = l / 2, m * l**2 / 12
    pole = math.sqrt((M_ + m) * m * g * ell / ((M_ + m) * (I + m * ell**2) - (m * ell) ** 2))
    assert f"{pole:.5g}" in upright
    assert main(["analyze", path]) == 2
    assert "--near" in capsys.readouterr().err


def test_double_pendulum_large_angle_point_masses_textbook():
    # the textbook double pendulum (point masses on massless rods), exact:
    # M = [[(m1+m2) L1^2, m2 L1 L2 cos(th1-th2)], [., m2 L2^2]],
    # f1 = -m2 L1 L2 sin(th1-th2) th2'^2 - (m1+m2) g L1 sin th1,
    # f2 = m2 L1 L2 sin(th1-th2) th1'^2 - m2 g L2 sin th2
    m1, m2, L1, L2, g = P("m1 m2 L1 L2 g")
    th1, th2 = sp.Function("th1")(t), sp.Function("th2")(t)
    rod1 = eg.Bar("r1", angle="th1", m=0, J=0, axis="down", points={"tip": L1}, large_angle=True)
    rod2 = eg.Bar(
        "r2", angle="th2", pivot="tip", m=0, J=0, axis="down", points={"bob": L2}, large_angle=True
    )
    system = eg.System(
        "double pendulum", (rod1, eg.Mass("m1", at="tip"), rod2, eg.Mass("m2", at="bob")), gravity=g
    )
    eom = both(system)
    c, s_ = sp.cos(th1 - th2), sp.sin(th1 - th2)
    M = sp.Matrix([[(m1 + m2) * L1**2, m2 * L1 * L2 * c], [m2 * L1 * L2 * c, m2 * L2**2]])
    f = sp.Matrix(
        [
            -m2 * L1 * L2 * s_ * th2.diff(t) ** 2 - (m1 + m2) * g * L1 * sp.sin(th1),
            m2 * L1 * L2 * s_ * th1.diff(t) ** 2 - m2 * g * L2 * sp.sin(th2),
        ]
    )
    assert all(sp.simplify(a) == 0 for a in sp.Matrix(eom.mass_matrix) - M)
    assert all(sp.simplify(a) == 0 for a in sp.Matrix(eom.forcing) - f)
    # small motion about hanging equals the small-angle chain of test_double_pendulum_small_motion
    lin = eg.linearize(eom, at={th1: 0, th2: 0})
    K = sp.diag((m1 + m2) * g * L1, m2 * g * L2)
    assert sp.simplify(sp.Matrix(lin.K) - K) == sp.zeros(2)
