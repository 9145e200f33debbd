"""The oracle itself, checked against answers worked by hand (no eomgen here).

Each test states its hand derivation; the oracle must reproduce it at random
complex frequencies. Parameter values are arbitrary positive numbers.
"""

from __future__ import annotations

import numpy as np
import pytest
from nodal import (
    GROUND,
    Network,
    Node,
    Output,
    Part,
    Term,
    analyse,
    order,
    relative_growth,
    solve,
    static,
)

S = np.array([0.7 + 1.1j, -0.4 + 2.0j, 1.3 + 0.2j, 0.05 + 0.9j])
m, k, c, J, r, l1, l2, g = 1.3, 2.9, 0.7, 0.45, 0.6, 0.8, 1.7, 9.81


def P(kind, name, nodes, *values, option=""):
    nodes = (nodes,) if isinstance(nodes, str) else tuple(nodes)
    return Part(kind, name, nodes, tuple((f"{name}_{i}", v) for i, v in enumerate(values)), option)


def force(name, at, sign=1):
    return Part("force", name, (at,), (), sign)


def out(spec, *terms):
    return Output(spec, tuple(Term(*t) for t in terms))


def close(a, b):
    return np.allclose(a, b, rtol=1e-10, atol=1e-13)


def test_sdof_position_velocity_reaction() -> None:
    # m x'' + c x' + k x = F; the spring and damper push the ground with k x + c x'
    net = Network(
        (Node("x"),),
        (
            P("mass", "m", "x", m),
            P("spring", "k", ("x", GROUND), k),
            P("damper", "c", (GROUND, "x"), c),
            force("F", "x"),
        ),
        (
            Output.of("x"),
            out("velocity(x)", (1, "velocity", "x")),
            out("reaction()", (1, "reaction")),
        ),
    )
    H = solve(net, S).response
    Z = m * S**2 + c * S + k
    assert close(H["F", "x"], 1 / Z)
    assert close(H["F", "velocity(x)"], S / Z)
    assert close(H["F", "reaction()"], (c * S + k) / Z)


def test_lever_pivot_between_416() -> None:
    # x_b = -(l2/l1) x: virtual work gives (m s^2 + (l2/l1)^2 (c s + k)) X = F
    net = Network(
        (Node("x"), Node("xb")),
        (
            P("lever", "bar", ("x", "xb"), l1, l2, option="between"),
            P("mass", "m", "x", m),
            P("spring", "k", ("xb", GROUND), k),
            P("damper", "c", ("xb", GROUND), c),
            force("F", "x"),
        ),
        (Output.of("x"), Output.of("xb")),
    )
    H = solve(net, S).response
    n2 = (l2 / l1) ** 2
    assert close(H["F", "x"], 1 / (m * S**2 + n2 * (c * S + k)))
    assert close(H["F", "xb"], -(l2 / l1) / (m * S**2 + n2 * (c * S + k)))


def test_lever_pivot_at_end_moves_ends_together() -> None:
    net = Network(
        (Node("x"), Node("xb")),
        (
            P("lever", "bar", ("x", "xb"), l1, l2, option="end"),
            P("mass", "m", "xb", m),
            P("spring", "k", ("x", GROUND), k),
            force("F", "xb"),
        ),
        (Output.of("x"),),
    )
    # x = (l1/l2) xb: (m s^2 + (l1/l2)^2 k) xb = F
    H = solve(net, S).response
    assert close(H["F", "x"], (l1 / l2) / (m * S**2 + (l1 / l2) ** 2 * k))


@pytest.mark.parametrize("cable_first", [True, False])
def test_three_to_one_tackle_any_order(cable_first: bool) -> None:
    # Pulley centre L with ends a, e; cable x_L = -x_a; so x_e = 2 L - x_a = 3 L.
    # Virtual work: F dx_e = 3 F dL, hence m L'' + k L = 3 F.
    parts = [
        P("pulley", "P", ("L", "a", "e")),
        P("cable", "rope", ("a", "L"), option=-1),
        P("mass", "m", "L", m),
        P("spring", "k", ("L", GROUND), k),
        force("F", "e"),
    ]
    if cable_first:
        parts[0], parts[1] = parts[1], parts[0]
    net = Network((Node("L"), Node("a"), Node("e")), tuple(parts), (Output.of("L"), Output.of("e")))
    H = solve(net, S).response
    assert close(H["F", "L"], 3 / (m * S**2 + k))
    assert close(H["F", "e"], 9 / (m * S**2 + k))


def test_velocity_source_spring_force_issue9() -> None:
    # V drives b: b = V/s; m s^2 x = k (b - x) -> x = k b/(m s^2 + k);
    # force(k) = k (x - b) = -k m s V/(m s^2 + k)  (the issue's right answer)
    net = Network(
        (Node("b"), Node("x")),
        (
            Part("velocity", "V", ("b",)),
            Part("spring", "k", ("b", "x"), (("k", k),)),
            P("mass", "m", "x", m),
        ),
        (
            out("force(k)", (1, "force", "k")),
            Output.of("b"),
            out("x - b", (1, "position", "x"), (-1, "position", "b")),
        ),
    )
    H = solve(net, S).response
    Z = m * S**2 + k
    assert close(H["V", "force(k)"], -k * m * S / Z)
    assert close(H["V", "b"], 1 / S)
    assert close(H["V", "x - b"], -m * S / Z)


def test_velocity_source_on_shaft_419() -> None:
    # Omega drives the shaft end b; k and c in parallel between b and the propeller J:
    # J s^2 th = (k + c s)(b - th), b = Omega/s -> torque k (th - b) = -J k s Omega/(J s^2 + c s + k)
    net = Network(
        (Node("b", "R"), Node("th", "R")),
        (
            Part("velocity", "Om", ("b",)),
            Part("tspring", "k", ("b", "th"), (("k", k),)),
            Part("rdamper", "c", ("b", "th"), (("c", c),)),
            P("inertia", "J", "th", J),
        ),
        (out("force(k)", (1, "force", "k")),),
    )
    H = solve(net, S).response
    assert close(H["Om", "force(k)"], -J * k * S / (J * S**2 + c * S + k))


def test_velocity_node_held_by_a_damper_only_issue9() -> None:
    # b = v/s whatever holds it; m s^2 x + c s x + k x = c s b
    net = Network(
        (Node("b"), Node("x")),
        (
            Part("velocity", "v", ("b",)),
            Part("damper", "c", ("b", "x"), (("c", c),)),
            P("mass", "m", "x", m),
            Part("spring", "k", ("x", GROUND), (("k", k),)),
        ),
        (Output.of("b"), out("x - b", (1, "position", "x"), (-1, "position", "b"))),
    )
    H = solve(net, S).response
    Z = m * S**2 + c * S + k
    assert close(H["v", "b"], 1 / S)
    assert close(H["v", "x - b"], -(m * S**2 + k) / (S * Z))


def test_position_source_node_and_base_excitation() -> None:
    # w drives the top of k and c: m s^2 x = (k + c s)(w - x)
    net = Network(
        (Node("top"), Node("x")),
        (
            Part("position", "w", ("top",)),
            Part("spring", "k", ("top", "x"), (("k", k),)),
            Part("damper", "c", ("top", "x"), (("c", c),)),
            P("mass", "m", "x", m),
        ),
        (Output.of("top"), Output.of("x"), out("acceleration(top)", (1, "acceleration", "top"))),
    )
    H = solve(net, S).response
    assert close(H["w", "top"], np.ones_like(S))
    assert close(H["w", "x"], (k + c * S) / (m * S**2 + c * S + k))
    assert close(H["w", "acceleration(top)"], S**2)


@pytest.mark.parametrize(
    ("sense2", "mesh", "ratio_sign"),
    [
        ("cw", "external", 1),
        ("ccw", "external", -1),
        ("ccw", "internal", 1),
        ("cw", "internal", -1),
    ],
)
def test_gear_pair_senses(sense2: str, mesh: str, ratio_sign: int) -> None:
    # External mesh: the gears turn opposite ways, so th2 (cw) = +(r1/r2) th1 (ccw);
    # internal: the same way. (J1 + n^2 J2) s^2 th1 + n^2 k th1 = tau with n = r1/r2.
    r1, r2 = 0.6, 1.5
    n = r1 / r2
    net = Network(
        (Node("th1", "R", "ccw"), Node("th2", "R", sense2)),
        (
            Part("gear", "mesh", ("th1", "th2"), (("r1", r1), ("r2", r2)), mesh),
            P("inertia", "J1", "th1", J),
            P("inertia", "J2", "th2", 2 * J),
            Part("tspring", "k", ("th2", GROUND), (("k", k),)),
            Part("torque", "tau", ("th1",), (), 1),
        ),
        (Output.of("th1"), Output.of("th2")),
    )
    H = solve(net, S).response
    th1 = 1 / ((J + n**2 * 2 * J) * S**2 + n**2 * k)
    assert close(H["tau", "th1"], th1)
    assert close(H["tau", "th2"], ratio_sign * n * th1)


@pytest.mark.parametrize("sign", [1, -1])
def test_drum_hoist(sign: int) -> None:
    # x = sign r th: (J + m r^2) s^2 th + k r^2 th = tau
    net = Network(
        (Node("th", "R"), Node("x")),
        (
            Part("drum", "d", ("th", "x"), (("r", r),), sign),
            P("inertia", "J", "th", J),
            P("mass", "m", "x", m),
            Part("spring", "k", ("x", GROUND), (("k", k),)),
            Part("torque", "tau", ("th",), (), 1),
        ),
        (Output.of("x"),),
    )
    H = solve(net, S).response
    assert close(H["tau", "x"], sign * r / ((J + m * r**2) * S**2 + k * r**2))


def test_massless_node_series_spring_damper_413_order() -> None:
    # x: m, k1 to ground, k2 to the massless y, y damper c to ground: order 3;
    # Y = k2 X/(c s + k2); (m s^2 + k1 + k2 - k2^2/(c s + k2)) X = F
    k1, k2 = k, 1.9
    net = Network(
        (Node("x"), Node("y")),
        (
            P("mass", "m", "x", m),
            force("F", "x"),
            Part("spring", "k1", ("x", GROUND), (("k1", k1),)),
            Part("spring", "k2", ("x", "y"), (("k2", k2),)),
            Part("damper", "c", ("y", GROUND), (("c", c),)),
        ),
        (Output.of("x"),),
    )
    H = solve(net, S).response
    assert close(H["F", "x"], 1 / (m * S**2 + k1 + k2 - k2**2 / (c * S + k2)))
    assert order(net) == 3


def test_first_order_network_of_issue9_defect4() -> None:
    # F at y1; k1 y1-ground; k2 y2-ground; c y1-y2 (no mass): H = (c s + k2)/(c (k1+k2) s + k1 k2)
    k1, k2 = k, 1.9
    net = Network(
        (Node("y1"), Node("y2")),
        (
            force("F", "y1"),
            Part("spring", "k1", ("y1", GROUND), (("k1", k1),)),
            Part("spring", "k2", ("y2", GROUND), (("k2", k2),)),
            Part("damper", "c", ("y1", "y2"), (("c", c),)),
        ),
        (Output.of("y1"),),
    )
    assert close(solve(net, S).response["F", "y1"], (c * S + k2) / (c * (k1 + k2) * S + k1 * k2))
    assert order(net) == 1
    assert relative_growth(net)["F", "y1"] == 0


def test_gravity_static_deflection_two_springs() -> None:
    # m hangs from k1 (to ground) and carries m2 below it through k2, x positive down:
    # static: x1 = (m + m2) g/k1, x2 = x1 + m2 g/k2; force(k2) = k2 (x2 - x1) = m2 g
    m2, k1, k2 = 0.8, k, 1.9
    net = Network(
        (Node("x1", gravity=1.0), Node("x2", gravity=1.0)),
        (
            P("mass", "m", "x1", m),
            Part("mass", "m2", ("x2",), (("m2", m2),)),
            Part("spring", "k1", (GROUND, "x1"), (("k1", k1),)),
            Part("spring", "k2", ("x1", "x2"), (("k2", k2),)),
        ),
        (
            Output.of("x1"),
            Output.of("x2"),
            out("force(k2)", (1, "force", "k2")),
            out("reaction()", (1, "reaction")),
        ),
        g=g,
    )
    x1 = (m + m2) * g / k1
    # the spring k1 (ground, x1) pulls the ground toward x1 (down) with k1 x1 = total weight
    assert close(static(net), [x1, x1 + m2 * g / k2, m2 * g, (m + m2) * g])


def test_free_mass_has_no_static_position() -> None:
    net = Network(
        (Node("x", gravity=1.0),), (P("mass", "m", "x", m), force("F", "x")), (Output.of("x"),), g=g
    )
    assert static(net) is None
    assert close(solve(net, S).response["F", "x"], 1 / (m * S**2))


def test_kinematic_rank_decisions() -> None:
    R = lambda n: Node(n, "R")  # noqa: E731
    ring = Network(
        (R("a"), R("b"), R("c")),
        tuple(
            Part("gear", f"g{i}", pair, (("ra", 1.0), ("rb", 2.0)), "internal")
            for i, pair in enumerate([("a", "b"), ("b", "c"), ("c", "a")])
        ),
    )
    assert analyse(ring).locked == ["a", "b", "c"]  # ratios multiply to 1/8, not 1
    consistent = Network(
        (R("a"), R("b"), R("c")),
        (
            Part("gear", "g1", ("a", "b"), (("ra", 1.0), ("rb", 2.0)), "internal"),
            Part("gear", "g2", ("b", "c"), (("ra", 1.0), ("rb", 1.0)), "internal"),
            Part("gear", "g3", ("a", "c"), (("ra", 1.0), ("rb", 2.0)), "internal"),
        ),
    )
    an = analyse(consistent)
    assert (an.locked, an.redundant, an.dof) == ([], 1, 1)
    conflict = Network(
        (Node("a"), Node("b")),
        (
            Part("position", "w1", ("a",)),
            Part("position", "w2", ("b",)),
            Part("cable", "rope", ("a", "b"), (), 1),
        ),
    )
    assert analyse(conflict).conflict


def test_acceleration_through_a_pulley_from_a_position_source() -> None:
    # L = (w + b)/2; with w = 0, L = b/2: T = M (b'/2)^2/2 + m2 b'^2/2, V = k (b/2)^2/2, Q_b = F
    # -> (M/4 + m2) b'' + (k/4) b = F, so acceleration(L)/F = 2 s^2/((M + 4 m2) s^2 + k): proper
    M, m2 = 1.4, 0.9
    net = Network(
        (Node("a"), Node("L"), Node("b")),
        (
            Part("position", "w", ("a",)),
            Part("pulley", "P", ("L", "a", "b")),
            P("mass", "M", "L", M),
            Part("spring", "k", ("L", GROUND), (("k", k),)),
            P("mass", "m2", "b", m2),
            force("F", "b"),
        ),
        (
            out("acceleration(L)", (1, "acceleration", "L")),
            out("acceleration(b)", (1, "acceleration", "b")),
        ),
    )
    H = solve(net, S).response
    assert close(H["F", "acceleration(L)"], 2 * S**2 / ((M + 4 * m2) * S**2 + k))
    assert close(H["F", "acceleration(b)"], 4 * S**2 / ((M + 4 * m2) * S**2 + k))  # b = 2L - w
    growth = relative_growth(net)
    assert growth["F", "acceleration(L)"] == 0
    assert growth["w", "acceleration(L)"] == 2  # improper for w: its refusal is right


# ---------------------------------------------------------------------------
# Rigid bodies: bars, pendulums, massive pulleys, rolling disks
# ---------------------------------------------------------------------------

d, L = 0.55, 0.9


def bar(name, pivot, angle, points=(), *, m=0.0, J=0.0, d=0.0, gamma=0.0, axis="horizontal"):
    params = ((f"m_{name}", m), (f"J_{name}", J), (f"d_{name}", d), (f"gamma_{name}", gamma))
    params += tuple((f"s_{name}_{n}", s) for n, s in points)
    nodes = (pivot, angle, *(n for n, _ in points))
    return Part("bar", name, nodes, params, axis)


def torque(name, at):
    return Part("torque", name, (at,), (), 1)


@pytest.mark.parametrize(("axis", "sign"), [("down", 1), ("up", -1)])
def test_physical_pendulum_hanging_and_inverted(axis: str, sign: int) -> None:
    # J_O = J + m d^2; V = -(+-) m g d cos(theta): J_O theta'' + (+-) m g d theta = tau
    net = Network(
        (Node("th", "R"),),
        (bar("rod", GROUND, "th", m=m, J=J, d=d, axis=axis), torque("tau", "th")),
        (Output.of("th"),),
        g=g,
    )
    H = solve(net, S).response
    assert close(H["tau", "th"], 1 / ((J + m * d**2) * S**2 + sign * m * g * d))


def test_rolling_disk_on_a_spring() -> None:
    # x = r phi: T = (m + J/r^2) x'^2/2, so ((m + J/r^2) s^2 + k) X = F and phi = x/r
    disk = Part("disk", "w", ("x", "phi", GROUND), (("m", m), ("J", J), ("r", r)))
    net = Network(
        (Node("x"), Node("phi", "R")),
        (disk, P("spring", "k", ("x", GROUND), k), force("F", "x")),
        (Output.of("x"), Output.of("phi")),
    )
    H = solve(net, S).response
    Z = (m + J / r**2) * S**2 + k
    assert close(H["F", "x"], 1 / Z)
    assert close(H["F", "phi"], 1 / (r * Z))


def test_disk_rolling_on_a_moving_surface() -> None:
    # the contact point moves with the belt b (prescribed): x = b + r phi;
    # T = m x'^2/2 + J ((x - b)'/r)^2/2, spring k on x: (m + J/r^2) s^2 X + k X = (J/r^2) s^2 B
    disk = Part("disk", "w", ("x", "phi", "b"), (("m", m), ("J", J), ("r", r)))
    net = Network(
        (Node("x"), Node("phi", "R"), Node("b")),
        (disk, P("spring", "k", ("x", GROUND), k), Part("position", "B", ("b",))),
        (Output.of("x"),),
    )
    H = solve(net, S).response
    assert close(H["B", "x"], (J / r**2) * S**2 / ((m + J / r**2) * S**2 + k))


def test_atwood_machine_with_a_massive_pulley() -> None:
    # y1 down and y2 up both equal -r phi: (m1 + m2 + J/r^2) a = (m1 - m2) g + F
    m1, m2 = 1.7, 0.6
    net = Network(
        (Node("y1", gravity=1.0), Node("y2", gravity=-1.0), Node("phi", "R")),
        (
            bar("pulley", GROUND, "phi", (("y1", -r), ("y2", -r)), m=0.3, J=J),
            P("mass", "m1", "y1", m1),
            P("mass", "m2", "y2", m2),
            force("F", "y1"),
        ),
        (out("acceleration(y1)", (1, "acceleration", "y1")),),
        g=g,
    )
    H = solve(net, S).response
    assert close(H["F", "acceleration(y1)"], np.full(len(S), 1 / (m1 + m2 + J / r**2)))


def test_movable_massive_pulley_with_one_rope_end_tied() -> None:
    # centre c, end a (at -r) on the ceiling, end b (at +r) pulled by F: x_c = r phi, x_b = 2 x_c;
    # T = (m + J/r^2) x_c'^2/2, virtual work F dx_b = 2 F dx_c: ((m + J/r^2) s^2 + k) X_c = 2 F
    net = Network(
        (Node("c"), Node("phi", "R"), Node("b")),
        (
            bar("wheel", "c", "phi", ((GROUND, -r), ("b", r)), m=m, J=J),
            P("spring", "k", ("c", GROUND), k),
            force("F", "b"),
        ),
        (Output.of("b"), Output.of("phi")),
    )
    H = solve(net, S).response
    Z = (m + J / r**2) * S**2 + k
    assert close(H["F", "b"], 4 / Z)
    assert close(H["F", "phi"], 2 / (r * Z))


def test_half_car_free_bar() -> None:
    # z at the centre of mass, front point at a, rear at -b on springs to the ground:
    # [m s^2 + kf + kr, kf a - kr b; kf a - kr b, J s^2 + kf a^2 + kr b^2] [Z; TH] = [F; 0]
    a, b, kf, kr = 1.2, 0.7, 2.3, 1.6
    net = Network(
        (Node("z"), Node("th", "R"), Node("zf"), Node("zr")),
        (
            bar("body", "z", "th", (("zf", a), ("zr", -b)), m=m, J=J),
            P("spring", "kf", ("zf", GROUND), kf),
            P("spring", "kr", (GROUND, "zr"), kr),
            force("F", "z"),
        ),
        (Output.of("z"), Output.of("th"), Output.of("zf")),
    )
    H = solve(net, S).response
    for i, z in enumerate(S):
        A = np.array(
            [
                [m * z**2 + kf + kr, kf * a - kr * b],
                [kf * a - kr * b, J * z**2 + kf * a**2 + kr * b**2],
            ]
        )
        Zz, Th = np.linalg.solve(A, [1.0, 0.0])
        assert close(H["F", "z"][i], Zz)
        assert close(H["F", "th"][i], Th)
        assert close(H["F", "zf"][i], Zz + a * Th)


def test_free_bar_centre_of_mass_offset() -> None:
    # reference point O at the bar's end, centre of mass at d: T = m (z' + d th')^2/2 + J th'^2/2;
    # a spring k at O and a torsional spring kt on th
    kt = 1.9
    net = Network(
        (Node("z"), Node("th", "R")),
        (
            bar("rod", "z", "th", m=m, J=J, d=d),
            P("spring", "k", ("z", GROUND), k),
            P("tspring", "kt", ("th", GROUND), kt),
            force("F", "z"),
        ),
        (Output.of("z"), Output.of("th")),
    )
    H = solve(net, S).response
    for i, z in enumerate(S):
        A = np.array([[m * z**2 + k, m * d * z**2], [m * d * z**2, (J + m * d**2) * z**2 + kt]])
        Zz, Th = np.linalg.solve(A, [1.0, 0.0])
        assert close(H["F", "z"][i], Zz)
        assert close(H["F", "th"][i], Th)


def test_double_pendulum_textbook_frequencies() -> None:
    # two equal bobs m on massless rods L: omega^2 = (2 -+ sqrt 2) g / L (any vibration text)
    net = Network(
        (Node("th1", "R"), Node("tip"), Node("th2", "R")),
        (
            bar("rod1", GROUND, "th1", (("tip", L),), axis="down"),
            P("mass", "bob1", "tip", m),
            bar("rod2", "tip", "th2", m=m, d=L, axis="down"),
        ),
        g=g,
    )
    assert order(net) == 4
    an = analyse(net)
    from nodal import _stamp  # the bordered matrix vanishes at the natural frequencies

    for w2 in ((2 - np.sqrt(2)) * g / L, (2 + np.sqrt(2)) * g / L):
        sv = np.linalg.svd(_stamp(net, an, 1j * np.sqrt(w2)), compute_uv=False)
        assert sv[-1] < 1e-10 * sv[0]
    assert np.linalg.svd(_stamp(net, an, 1j * np.sqrt(g / L)), compute_uv=False)[-1] > 1e-3


def test_pendulum_on_a_cart_poles() -> None:
    # point mass m at L below a cart M: (M + m) x'' + m L th'' = F, m L x'' + m L^2 th'' + m g L th = 0
    # -> poles s^2 = 0 and s^2 = -(M + m) g / (M L)
    Mc = 2.1
    net = Network(
        (Node("x"), Node("th", "R")),
        (
            P("mass", "M", "x", Mc),
            bar("rod", "x", "th", m=m, d=L, axis="down"),
            force("F", "x"),
        ),
        (Output.of("x"), Output.of("th")),
        g=g,
    )
    H = solve(net, S).response
    Den = S**2 * (Mc * L * S**2 + (Mc + m) * g)
    assert close(H["F", "th"], -(S**2) / Den)
    assert close(H["F", "x"], (L * S**2 + g) / Den)


def test_bar_statics_weight_across_and_sag() -> None:
    # a horizontal bar pivoted at O, centre of mass at d, gravity across it gamma = -1; a spring k
    # at its point s: k s^2 th = m g gamma d -> th = -m g d/(k s^2); the point at s th
    s_ = 1.4
    net = Network(
        (Node("th", "R"), Node("p", gravity=-1.0)),
        (
            bar("beam", GROUND, "th", (("p", s_),), m=m, J=J, d=d, gamma=-1.0),
            P("spring", "k", ("p", GROUND), k),
        ),
        (Output.of("th"), Output.of("p")),
        g=g,
    )
    th = -m * g * d / (k * s_**2)
    assert np.allclose(static(net).real, [th, s_ * th])
    # a hanging pendulum with a mass on its point: gravity stiffness (m d + m_p s) g, no static load
    hang = Network(
        (Node("th", "R"), Node("p")),
        (
            bar("rod", GROUND, "th", (("p", s_),), m=m, J=J, d=d, axis="down"),
            P("mass", "mp", "p", 0.8),
            torque("tau", "th"),
        ),
        (Output.of("th"),),
        g=g,
    )
    H = solve(hang, S).response
    assert close(H["tau", "th"], 1 / ((J + m * d**2 + 0.8 * s_**2) * S**2 + (m * d + 0.8 * s_) * g))
    assert np.allclose(static(hang), [0.0])
