"""The kinematic reduction: transformers become constraints, coordinates are chosen.

Expected positions are worked out by hand from each transformer's geometry
(pitch circles rolling without slip, a lever turning a small angle about its
pivot, a rope over a movable pulley).
"""

from __future__ import annotations

import pytest
import sympy as sp

import eomgen as eg

t = eg.t
G = eg.GROUND


def P(names: str):
    return sp.symbols(names, positive=True)


def fn(name: str) -> sp.Expr:
    return sp.Function(name)(t)


def zero(expr) -> bool:
    return sp.simplify(expr) == 0


def rotors(*names: str) -> tuple:
    return tuple(eg.Inertia(f"J_{n}", at=n) for n in names)


# ---------------------------------------------------------------------------
# Plain systems
# ---------------------------------------------------------------------------


def test_sdof_reduction(sdof):
    red = eg.reduce(sdof)
    x = fn("x")
    assert red.names == ("x",)
    assert red.q == (x,)
    assert red.dof == 1
    assert red.position_of("x") == x
    assert red.position_of(G) == 0
    assert red.jacobian_of("x") == ((0, 1),)
    assert red.jacobian_of(G) == ()
    assert red.constraints == ()
    assert red.inputs == (fn("F"),)
    assert red.driven_of("x") == 0


def test_unknown_node_in_reduction(sdof):
    red = eg.reduce(sdof)
    with pytest.raises(eg.KinematicsError, match="'nowhere'"):
        red.position_of("nowhere")


def test_massless_nodes_stay_coordinates(trans_413, massless_series):
    assert eg.reduce(trans_413).names == ("x", "y")
    assert eg.reduce(massless_series).names == ("x", "y1", "y2")


# ---------------------------------------------------------------------------
# Transformers
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("sense_a", "sense_b", "mesh", "sign"),
    [
        # an external mesh reverses the direction of rotation
        ("ccw", "ccw", "external", -1),
        ("cw", "cw", "external", -1),
        ("ccw", "cw", "external", 1),
        ("cw", "ccw", "external", 1),
        # a ring (internal) gear turns the same way as its pinion
        ("ccw", "ccw", "internal", 1),
        ("ccw", "cw", "internal", -1),
    ],
)
def test_gear_ratio_and_senses(sense_a, sense_b, mesh, sign):
    ra, rb = P("r_a r_b")
    system = eg.System(
        "pair",
        (*rotors("a", "b"), eg.Gear("g", between=("a", "b"), r_a=ra, r_b=rb, mesh=mesh)),
        coordinates=(
            eg.Coordinate("a", kind="rotational", positive=sense_a),
            eg.Coordinate("b", kind="rotational", positive=sense_b),
        ),
        independent=("a",),
    )
    red = eg.reduce(system)
    # pitch points move together: r_a |theta_a'| = r_b |theta_b'|
    assert red.names == ("a",)
    assert zero(red.position_of("b") - sign * ra / rb * fn("a"))
    assert len(red.constraints) == 1
    assert not red.constraints[0].redundant


def test_gear_from_tooth_counts():
    system = eg.System(
        "teeth",
        (*rotors("a", "b"), eg.Gear("g", between=("a", "b"), r_a=12, r_b=36)),
        independent=("a",),
    )
    assert eg.reduce(system).position_of("b") == -fn("a") / 3


def test_lever_pivot_between_and_at_end():
    l1, l2 = P("l1 l2")
    xa = fn("xa")
    for pivot, sign in (("between", -1), ("end", 1)):
        system = eg.System(
            "lever",
            (
                eg.Mass("ma", at="xa"),
                eg.Mass("mb", at="xb"),
                eg.Lever("bar", between=("xa", "xb"), l1=l1, l2=l2, pivot=pivot),
            ),
            independent=("xa",),
        )
        # small rotation alpha: xa = l1 alpha, xb = -+ l2 alpha
        assert zero(eg.reduce(system).position_of("xb") - sign * l2 / l1 * xa)


def test_lever_reflected_mass():
    # M = ma + (l2/l1)^2 mb: T = ma xa'^2/2 + mb (l2 xa'/l1)^2/2
    ma, mb, l1, l2 = P("ma mb l1 l2")
    system = eg.System(
        "lever",
        (
            eg.Mass("ma", at="xa"),
            eg.Mass("mb", at="xb"),
            eg.Lever("bar", between=("xa", "xb"), l1=l1, l2=l2),
        ),
        independent=("xa",),
    )
    for method in (eg.newton, eg.lagrange):
        M = eg.derive(system, method=method).eom.mass_matrix
        assert zero(M[0, 0] - (ma + (l2 / l1) ** 2 * mb))


@pytest.mark.parametrize("sign", [1, -1])
def test_drum_and_cable(sign):
    r = sp.Symbol("r", positive=True)
    system = eg.System(
        "winch",
        (
            eg.Inertia("J", at="phi"),
            eg.Drum("d", between=("phi", "x"), r=r, sign=sign),
            eg.Cable("rope", between=("x", "y"), sign=-1),
            eg.Mass("m", at="y"),
        ),
        independent=("phi",),
    )
    red = eg.reduce(system)
    phi = fn("phi")
    # x = sign r phi (the line pays out r per radian); the rope reverses: y = -x
    assert zero(red.position_of("x") - sign * r * phi)
    assert zero(red.position_of("y") + sign * r * phi)
    assert red.jacobian_of("y") == ((0, -sign * r),)


def test_movable_pulley_with_one_end_on_the_ground():
    system = eg.System(
        "pulley",
        (eg.Mass("m", at="xa"), eg.Mass("mc", at="c"), eg.Pulley("P", center="c", ends=("xa", G))),
        independent=("xa",),
    )
    # the centre moves half as much as the free end
    assert eg.reduce(system).position_of("c") == fn("xa") / 2


def test_independent_choice_prefers_declared_then_massive():
    ra, rb = P("r_a r_b")
    elements = (
        eg.Torque("tau", at="a"),
        eg.Gear("g", between=("a", "b"), r_a=ra, r_b=rb),
        eg.Inertia("J", at="b"),
    )
    # a massless pinion is eliminated in favour of the rotor...
    assert eg.reduce(eg.System("train", elements)).names == ("b",)
    # ...unless the user asks for it
    red = eg.reduce(eg.System("train", elements, independent=("a",)))
    assert red.names == ("a",)
    assert zero(red.position_of("b") + ra / rb * fn("a"))


def test_chain_of_transformers_composes_ratios():
    r1, r2, r3, r4 = P("r1 r2 r3 r4")
    system = eg.System(
        "two stages",
        (
            *rotors("a", "b", "c"),
            eg.Gear("g1", between=("a", "b"), r_a=r1, r_b=r2),
            eg.Gear("g2", between=("b", "c"), r_a=r3, r_b=r4),
        ),
        independent=("a",),
    )
    red = eg.reduce(system)
    # two external meshes: c turns the same way as a, at (r1/r2)(r3/r4)
    assert red.names == ("a",)
    assert zero(red.position_of("c") - r1 * r3 / (r2 * r4) * fn("a"))
    assert dict(red.jacobian_of("c")) == {0: sp.factor(r1 * r3 / (r2 * r4))}


# ---------------------------------------------------------------------------
# Loops
# ---------------------------------------------------------------------------


def test_three_external_gears_in_a_loop_lock():
    # a -> b -> c reverses twice, so c turns like a; an external mesh c -> a
    # would need it to turn the other way: the train cannot move.
    system = eg.System(
        "triangle",
        (
            *rotors("a", "b", "c"),
            eg.Gear("g1", between=("a", "b"), r_a=1, r_b=2),
            eg.Gear("g2", between=("b", "c"), r_a=2, r_b=3),
            eg.Gear("g3", between=("c", "a"), r_a=3, r_b=1),
        ),
    )
    with pytest.raises(eg.KinematicsError, match="'g3'") as info:
        eg.reduce(system)
    assert isinstance(info.value, ValueError)
    with pytest.raises(eg.KinematicsError, match="'g3'"):
        eg.derive(system)


def test_parallel_gears_with_different_ratios_lock():
    system = eg.System(
        "parallel",
        (
            *rotors("a", "b"),
            eg.Gear("g1", between=("a", "b"), r_a=1, r_b=2),
            eg.Gear("g2", between=("a", "b"), r_a=1, r_b=3),
        ),
    )
    with pytest.raises(eg.KinematicsError, match="'g2'"):
        eg.reduce(system)


def test_symbolic_ratios_that_disagree_lock():
    ra, rb = P("r_a r_b")
    system = eg.System(
        "parallel",
        (
            *rotors("a", "b"),
            eg.Gear("g1", between=("a", "b"), r_a=ra, r_b=rb),
            eg.Gear("g2", between=("a", "b"), r_a=rb, r_b=ra),
        ),
    )
    with pytest.raises(eg.KinematicsError, match="'g2'"):
        eg.reduce(system)


def test_redundant_consistent_loop_is_accepted():
    ra, rb, rc = P("r_a r_b r_c")
    Ja, Jb, Jc = P("J_a J_b J_c")
    system = eg.System(
        "consistent triangle",
        (
            *rotors("a", "b", "c"),
            eg.Gear("g1", between=("a", "b"), r_a=ra, r_b=rb),
            eg.Gear("g2", between=("b", "c"), r_a=rb, r_b=rc),
            # a ring gear: same direction as a, at ra/rc, as the two external meshes give
            eg.Gear("g3", between=("a", "c"), r_a=ra, r_b=rc, mesh="internal"),
            eg.Torque("tau", at="a"),
        ),
        independent=("a",),
    )
    red = eg.reduce(system)
    assert red.names == ("a",)
    assert [c.redundant for c in red.constraints] == [False, False, True]
    a = fn("a")
    # T = (Ja + Jb (ra/rb)^2 + Jc (ra/rc)^2) a'^2 / 2
    Mhand = Ja + Jb * (ra / rb) ** 2 + Jc * (ra / rc) ** 2
    for method in (eg.newton, eg.lagrange):
        eom = eg.derive(system, method=method).eom
        assert zero(eom.mass_matrix[0, 0] - Mhand)
        assert zero(eom.forcing[0] - fn("tau"))
        assert eom.q == (a,)


def test_duplicated_gear_is_redundant():
    system = eg.System(
        "doubled",
        (
            *rotors("a", "b"),
            eg.Gear("g1", between=("a", "b"), r_a=1, r_b=2),
            eg.Gear("g2", between=("a", "b"), r_a=2, r_b=4),
        ),
        independent=("a",),
    )
    red = eg.reduce(system)
    assert [c.redundant for c in red.constraints] == [False, True]
    Ja, Jb = P("J_a J_b")
    assert eg.derive(system).eom.mass_matrix[0, 0] == Ja + Jb / 4


# ---------------------------------------------------------------------------
# Prescribed motions
# ---------------------------------------------------------------------------


def test_position_source(modeling_415):
    red = eg.reduce(modeling_415)
    assert red.names == ("x",)
    assert red.prescribed == ("top",)
    assert red.position_of("top") == fn("w")
    assert red.driven_of("top") == fn("w")
    assert set(red.inputs) == {fn("w"), fn("F")}
    assert red.rates == ()


def test_velocity_source(rot_413):
    red = eg.reduce(rot_413)
    shaft, Omega = fn("shaft"), fn("Omega")
    assert red.names == ("theta",)
    assert red.prescribed == ("shaft",)
    assert red.rates == ((shaft, Omega),)
    # the shaft's angle is the integral of Omega: its rate is replaced by Omega
    assert red.velocity_of("shaft") == Omega
    assert red.rate_subs(shaft.diff(t, 2)) == Omega.diff(t)


def test_motion_through_a_lever():
    l1, l2 = P("l1 l2")
    system = eg.System(
        "driven lever",
        (
            eg.Motion("w", at="top"),
            eg.Lever("L", between=("top", "xb"), l1=l1, l2=l2),
            eg.Spring("k", between=("xb", "x")),
            eg.Mass("m", at="x"),
        ),
    )
    red = eg.reduce(system)
    assert red.names == ("x",)
    # the far end of the lever is driven: xb = -(l2/l1) w
    assert zero(red.position_of("xb") + l2 / l1 * fn("w"))
    assert zero(red.driven_of("xb") + l2 / l1 * fn("w"))
    assert red.jacobian_of("xb") == ()
    # m x'' = -k (x - xb) = -k x - k (l2/l1) w
    k, m = P("k m")
    x = fn("x")
    for method in (eg.newton, eg.lagrange):
        eom = eg.derive(system, method=method).eom
        assert zero(eom.mass_matrix[0, 0] - m)
        assert zero(eom.forcing[0] - (-k * x - k * l2 / l1 * fn("w")))


def test_two_motions_on_one_node():
    system = eg.System(
        "over-driven",
        (
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("top", "x")),
            eg.Motion("w", at="top"),
            eg.Motion("v", at="top"),
        ),
    )
    with pytest.raises(eg.KinematicsError, match=r"'w'.*'v'"):
        eg.reduce(system)


def test_nothing_left_free():
    system = eg.System(
        "all driven",
        (eg.Mass("m", at="x"), eg.Cable("c", between=("top", "x")), eg.Motion("w", at="top")),
    )
    with pytest.raises(eg.KinematicsError, match="'all driven'"):
        eg.reduce(system)


def test_lever_pinned_to_ground_fixes_its_other_end():
    # an end on the ground cannot move, so neither can the other (pivot fixed)
    system = eg.System(
        "pinned",
        (
            eg.Mass("m", at="x"),
            eg.Mass("m2", at="y"),
            eg.Spring("k", between=("x", "y")),
            eg.Lever("L", between=("y", G), l1=1, l2=2),
        ),
    )
    red = eg.reduce(system)
    assert red.names == ("x",)
    assert red.position_of("y") == 0
    k, m = P("k m")
    x = fn("x")
    for method in (eg.newton, eg.lagrange):
        eom = eg.derive(system, method=method).eom
        assert eom.q == (x,)
        assert zero(eom.mass_matrix[0, 0] - m)
        assert zero(eom.forcing[0] + k * x)


def test_cable_anchored_to_the_ground():
    system = eg.System(
        "anchored",
        (
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", "y")),
            eg.Mass("m2", at="y"),
            eg.Cable("tie", between=(G, "y")),
        ),
    )
    red = eg.reduce(system)
    assert red.names == ("x",)
    assert red.position_of("y") == 0


@pytest.mark.parametrize(
    ("positive", "sign"),
    [
        ("cw", 1),
        ("clockwise", 1),
        ("Clockwise", 1),
        ("ccw", -1),
        ("counter-clockwise", -1),
        ("anticlockwise", -1),
        ("", -1),
    ],
)
def test_spelled_out_senses_are_read(positive, sign):
    # a spelled-out "clockwise" used to be ignored silently (taken as ccw)
    system = eg.System(
        "pair",
        (*rotors("a", "b"), eg.Gear("g", between=("a", "b"), r_a=1, r_b=2)),
        coordinates=(
            eg.Coordinate("a", kind="rotational", positive="ccw"),
            eg.Coordinate("b", kind="rotational", positive=positive),
        ),
        independent=("a",),
    )
    assert eg.reduce(system).position_of("b") == sign * fn("a") / 2
