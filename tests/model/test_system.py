"""System declaration: what is accepted, and clear errors for bad declarations.

Every bad declaration raises an eomgen error that is also a ``ValueError``,
with a message that names the element (or node) at fault.
"""

from __future__ import annotations

import dataclasses

import pytest
import sympy as sp

import eomgen as eg

G = eg.GROUND
t = eg.t


def raises(match: str, error: type[Exception] = eg.ModelError):
    return pytest.raises(error, match=match)


def test_every_error_is_a_value_error():
    for error in (eg.ModelError, eg.KinematicsError, eg.DeclarationError):
        assert issubclass(error, ValueError)
        assert issubclass(error, eg.EomgenError)


# ---------------------------------------------------------------------------
# Good declarations
# ---------------------------------------------------------------------------


def test_coordinates_are_inferred_in_order_with_their_domain():
    system = eg.System(
        "mixed",
        (
            eg.Torque("tau", at="phi"),
            eg.Inertia("J", at="phi"),
            eg.Drum("d", between=("phi", "x"), r="r"),
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", G)),
        ),
    )
    assert system.node_names == ("phi", "x")
    assert system.coordinate("phi").kind == "rotational"
    assert system.coordinate("x").kind == "translational"


def test_declared_coordinates_keep_their_metadata(modeling_415):
    x = modeling_415.coordinate("x")
    assert x.positive == "down"
    assert x.gravity == 1
    assert modeling_415.coordinates_with_gravity == (x,)


def test_queries(sdof):
    m, k, c = sp.symbols("m k c", positive=True)
    assert sdof.element("k").k == k
    assert [e.name for e in sdof.inertials] == ["m"]
    assert [e.name for e in sdof.branches] == ["k", "c"]
    assert [e.name for e in sdof.sources] == ["F"]
    assert sdof.transformers == ()
    assert sdof.of_type(eg.Spring) == (sdof.element("k"),)
    assert sdof.symbols == {m, k, c}
    with raises("'nothing'"):
        sdof.element("nothing")
    with raises("'y'"):
        sdof.coordinate("y")


def test_parameters_default_to_the_element_name_and_accept_expressions():
    a = sp.Symbol("a", positive=True)
    assert eg.Mass("body", at="x").m == sp.Symbol("body", positive=True)
    assert eg.Mass("body", at="x", m="m_s").m == sp.Symbol("m_s", positive=True)
    assert eg.Mass("body", at="x", m=2 * a).m == 2 * a
    assert eg.Spring("k", between=("x", G), k=2.5).k == sp.Rational(5, 2)


def test_system_is_frozen_and_edits_are_revalidated(sdof):
    with pytest.raises(dataclasses.FrozenInstanceError):
        sdof.name = "other"  # type: ignore[misc]
    bigger = sdof.with_elements((*sdof.elements, eg.Spring("k2", between=("x", G))))
    assert bigger.element("k2").name == "k2"
    assert sdof.of_type(eg.Spring) == (sdof.element("k"),)
    with raises("'k'"):
        sdof.with_elements((*sdof.elements, eg.Spring("k", between=("x", G))))


def test_a_free_mass_with_a_damper_is_well_posed():
    system = eg.System("free", (eg.Mass("m", at="x"), eg.Force("F", at="x")))
    assert system.node_names == ("x",)
    only_damper = eg.System("creep", (eg.Damper("c", between=("x", G)), eg.Force("F", at="x")))
    assert only_damper.node_names == ("x",)


# ---------------------------------------------------------------------------
# Unknown or mistyped nodes
# ---------------------------------------------------------------------------


def test_unknown_node_with_declared_coordinates():
    with raises("element 'k' refers to unknown node 'x2'"):
        eg.System(
            "s",
            (eg.Mass("m", at="x"), eg.Spring("k", between=("x2", G))),
            coordinates=(eg.Coordinate("x"),),
        )


def test_mistyped_node_of_a_branch():
    with raises("node 'x2' is held only by element 'k'"):
        eg.System(
            "s",
            (
                eg.Mass("m", at="x1"),
                eg.Spring("k", between=("x1", "x2")),
                eg.Damper("c", between=("x1", G)),
            ),
        )


def test_mistyped_node_of_a_force():
    with raises("'F'.*mistyped|mistyped.*'F'"):
        eg.System(
            "s",
            (eg.Mass("m", at="x1"), eg.Spring("k", between=("x1", G)), eg.Force("F", at="x11")),
        )


def test_declared_coordinate_without_elements():
    with raises("coordinate 'y' is not connected"):
        eg.System(
            "s", (eg.Mass("m", at="x"),), coordinates=(eg.Coordinate("x"), eg.Coordinate("y"))
        )


def test_unknown_independent_coordinate():
    with raises("independent coordinate 'y'"):
        eg.System("s", (eg.Mass("m", at="x"),), independent=("y",))


def test_elements_on_the_ground():
    with raises("element 'm' is on the ground"):
        eg.Mass("m", at=G)
    with raises("source 'F'"):
        eg.Force("F", at=G)
    with raises("'ground' is the fixed reference"):
        eg.Coordinate(G)


# ---------------------------------------------------------------------------
# Wrong domains
# ---------------------------------------------------------------------------


def test_spring_on_a_rotational_coordinate():
    with raises("element 'k' is translational but coordinate 'th' is rotational"):
        eg.System(
            "s",
            (eg.Inertia("J", at="th"), eg.Spring("k", between=("th", G))),
            coordinates=(eg.Coordinate("th", kind="rotational"),),
        )
    with raises("element 'k' is translational but node 'th' is rotational"):
        eg.System("s", (eg.Inertia("J", at="th"), eg.Spring("k", between=("th", G))))


def test_torsional_spring_and_torque_on_a_translational_coordinate():
    with raises("element 'kt' is rotational"):
        eg.System("s", (eg.Mass("m", at="x"), eg.TorsionalSpring("kt", between=("x", G))))
    with raises("element 'tau' is rotational"):
        eg.System("s", (eg.Mass("m", at="x"), eg.Torque("tau", at="x")))
    with raises("element 'F' is translational"):
        eg.System("s", (eg.Inertia("J", at="th"), eg.Force("F", at="th")))


def test_gear_between_translational_coordinates():
    with raises("element 'g' is rotational but coordinate 'a' is translational"):
        eg.System(
            "s",
            (
                eg.Mass("ma", at="a"),
                eg.Mass("mb", at="b"),
                eg.Gear("g", between=("a", "b"), r_a=1, r_b=2),
            ),
            coordinates=(eg.Coordinate("a"), eg.Coordinate("b")),
        )
    with raises("element 'g' is rotational but node 'a' is translational"):
        eg.System(
            "s",
            (
                eg.Mass("ma", at="a"),
                eg.Mass("mb", at="b"),
                eg.Gear("g", between=("a", "b"), r_a=1, r_b=2),
            ),
        )


def test_lever_between_rotational_and_drum_reversed():
    with raises("element 'bar' is translational"):
        eg.System(
            "s",
            (
                eg.Inertia("Ja", at="a"),
                eg.Inertia("Jb", at="b"),
                eg.Lever("bar", between=("a", "b"), l1=1, l2=2),
            ),
        )
    # a drum goes from the shaft to the line
    with raises("element 'd' is rotational but node 'x'"):
        eg.System(
            "s",
            (
                eg.Inertia("J", at="th"),
                eg.Mass("m", at="x"),
                eg.Drum("d", between=("x", "th"), r=1),
            ),
        )


def test_gravity_on_a_rotation():
    with raises("coordinate 'th'.*gravity"):
        eg.Coordinate("th", kind="rotational", gravity=1)


def test_bad_coordinate_kind():
    with raises("coordinate 'x': kind"):
        eg.Coordinate("x", kind="angular")


# ---------------------------------------------------------------------------
# Names and topology
# ---------------------------------------------------------------------------


def test_duplicate_element_names():
    with raises("two elements are named 'm'"):
        eg.System("s", (eg.Mass("m", at="x"), eg.Spring("m", between=("x", G))))
    with raises("two elements are named 'g'"):
        eg.System(
            "s",
            (
                eg.Inertia("J", at="a"),
                eg.Inertia("g", at="b"),
                eg.Gear("g", between=("a", "b"), r_a=1, r_b=2),
            ),
        )


def test_duplicate_coordinates_and_clashing_source_names():
    with raises("declared twice"):
        eg.System(
            "s", (eg.Mass("m", at="x"),), coordinates=(eg.Coordinate("x"), eg.Coordinate("x"))
        )
    with raises("source 'x' has the same name as a coordinate"):
        eg.System("s", (eg.Mass("m", at="x"), eg.Force("x", at="x")))


@pytest.mark.parametrize(
    "make",
    [
        lambda: eg.Spring("k", between=("x", "x")),
        lambda: eg.Damper("k", between=("x", "x")),
        lambda: eg.TorsionalSpring("k", between=("x", "x")),
        lambda: eg.Gear("k", between=("x", "x"), r_a=1, r_b=1),
        lambda: eg.Lever("k", between=("x", "x"), l1=1, l2=1),
        lambda: eg.Cable("k", between=("x", "x")),
        lambda: eg.Pulley("k", center="x", ends=("a", "a")),
        lambda: eg.Spring("k", between=(G, G)),
    ],
)
def test_self_loops(make):
    with raises("element 'k': both ends"):
        make()


def test_pulley_centre_must_be_its_own_node():
    with raises("element 'P': center"):
        eg.Pulley("P", center="a", ends=("a", "b"))


@pytest.mark.parametrize(
    "make",
    [
        lambda: eg.Spring("k", between=("x",)),
        lambda: eg.Spring("k", between="x"),
        lambda: eg.Damper("k", between=("x", 3)),
    ],
)
def test_malformed_between(make):
    with raises("element 'k': between"):
        make()


def test_names_must_be_identifiers():
    with raises("element name"):
        eg.Mass("my mass", at="x")
    with raises("coordinate name"):
        eg.Coordinate("2x")
    with raises("source name"):
        eg.Force("F 1", at="x")


def test_not_an_element():
    with raises("'k' is not an eomgen element"):
        eg.System("s", (eg.Mass("m", at="x"), "k"))


# ---------------------------------------------------------------------------
# No dynamics
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "elements",
    [
        (eg.Spring("k", between=("x", G)), eg.Spring("k2", between=("x", G))),
        (eg.Spring("k", between=("x", G)), eg.Force("F", at="x")),
        (
            eg.TorsionalSpring("k", between=("a", G)),
            eg.Gear("g", between=("a", "b"), r_a=1, r_b=2),
            eg.TorsionalSpring("k2", between=("b", G)),
        ),
    ],
)
def test_system_without_dynamics(elements):
    with raises("system 'statics' has no dynamics"):
        eg.System("statics", elements)


# ---------------------------------------------------------------------------
# Parameter values
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: eg.Mass("m", at="x", m=-1), "m"),
        (lambda: eg.Mass("m", at="x", m=0), "m"),
        (lambda: eg.Mass("m", at="x", m=sp.Symbol("a", negative=True)), "m"),
        (lambda: eg.Mass("m", at="x", m=-sp.Symbol("a", positive=True)), "m"),
        (lambda: eg.Inertia("J", at="x", J=-2), "J"),
        (lambda: eg.Spring("k", between=("x", G), k=0), "k"),
        (lambda: eg.Spring("k", between=("x", G), k=-3), "k"),
        (lambda: eg.TorsionalSpring("kt", between=("x", G), k=0), "kt"),
        (lambda: eg.Damper("c", between=("x", G), c=-1), "c"),
        (lambda: eg.Damper("c", between=("x", G), c=0), "c"),
        (lambda: eg.Gear("g", between=("a", "b"), r_a=0, r_b=1), "g"),
        (lambda: eg.Gear("g", between=("a", "b"), r_a=1, r_b=-1), "g"),
        (lambda: eg.Lever("bar", between=("a", "b"), l1=0, l2=1), "bar"),
        (
            lambda: eg.Lever("bar", between=("a", "b"), l1=-sp.Symbol("l", positive=True), l2=1),
            "bar",
        ),
        (lambda: eg.Drum("d", between=("a", "b"), r=-1), "d"),
        (lambda: eg.Drum("d", between=("a", "b"), r=-sp.Symbol("r", positive=True)), "d"),
    ],
)
def test_nonpositive_parameters(make, name):
    with raises(f"element '{name}'"):
        make()


def test_parameter_strings_are_names_not_expressions():
    with raises("element 'm': mass '2\\*m' is not a parameter name"):
        eg.Mass("m", at="x", m="2*m")
    with raises("element 'm'"):
        eg.Mass("m", at="x", m=True)


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (
            lambda: eg.Gear("g", between=("a", "b"), r_a=1, r_b=2, mesh="sideways"),
            "element 'g': mesh",
        ),
        (
            lambda: eg.Lever("L", between=("a", "b"), l1=1, l2=2, pivot="middle"),
            "element 'L': pivot",
        ),
        (lambda: eg.Drum("d", between=("a", "b"), r=1, sign=2), "element 'd': sign"),
        (lambda: eg.Cable("c", between=("a", "b"), sign=0), "element 'c': sign"),
        (lambda: eg.Force("F", at="x", sign=2), "source 'F': sign"),
        (lambda: eg.Motion("w", at="x", kind="acceleration"), "source 'w': kind"),
    ],
)
def test_bad_options(make, name):
    with raises(name):
        make()


# ---------------------------------------------------------------------------
# Gravity
# ---------------------------------------------------------------------------


def test_gravity_component_without_gravity():
    with raises("coordinate 'x' has a gravity component but system 's' declares no gravity"):
        eg.System(
            "s",
            (eg.Mass("m", at="x"), eg.Spring("k", between=("x", G))),
            coordinates=(eg.Coordinate("x", gravity=1),),
        )


def test_gravity_without_a_component_does_nothing(sdof):
    g = sp.Symbol("g", positive=True)
    with_g = eg.System("sdof+g", sdof.elements, gravity=g)
    assert g not in with_g.symbols
    assert eg.derive(with_g).eom.forcing == eg.derive(sdof).eom.forcing


# ---------------------------------------------------------------------------
# Transformer loops (checked when the system is reduced)
# ---------------------------------------------------------------------------


def _rotors(*names):
    return tuple(eg.Inertia(f"J_{n}", at=n) for n in names)


def test_three_external_gears_in_a_loop():
    system = eg.System(
        "triangle",
        (
            *_rotors("a", "b", "c"),
            eg.Gear("g1", between=("a", "b"), r_a=1, r_b=2),
            eg.Gear("g2", between=("b", "c"), r_a=2, r_b=3),
            eg.Gear("g3", between=("c", "a"), r_a=3, r_b=1),
        ),
    )
    with raises("transformer 'g3' closes a loop", eg.KinematicsError):
        eg.derive(system)


def test_gear_ratios_that_disagree():
    system = eg.System(
        "parallel",
        (
            *_rotors("a", "b"),
            eg.Gear("g1", between=("a", "b"), r_a=1, r_b=2),
            eg.Gear("g2", between=("a", "b"), r_a=1, r_b=3),
        ),
    )
    with raises("transformer 'g2'", eg.KinematicsError):
        eg.derive(system, method=eg.newton)


def test_redundant_consistent_loop_is_accepted():
    system = eg.System(
        "consistent",
        (
            *_rotors("a", "b", "c"),
            eg.Gear("g1", between=("a", "b"), r_a=1, r_b=2),
            eg.Gear("g2", between=("b", "c"), r_a=2, r_b=4),
            eg.Gear("g3", between=("a", "c"), r_a=1, r_b=4, mesh="internal"),
        ),
        independent=("a",),
    )
    Ja, Jb, Jc = sp.symbols("J_a J_b J_c", positive=True)
    # b = -a/2, c = a/4:  M = Ja + Jb/4 + Jc/16
    for method in (eg.newton, eg.lagrange):
        eom = eg.derive(system, method=method).eom
        assert sp.simplify(eom.mass_matrix[0, 0] - (Ja + Jb / 4 + Jc / 16)) == 0
