"""Loops of transformers are decided by rank, whatever the declaration order.

The 3:1 tackle worked by hand (virtual work): a movable pulley P whose centre
carries the load L, with rope ends a and e, gives x_L = (x_a + x_e)/2. The rope
end a runs over a fixed pulley back to the load (``Cable(sign=-1)``):
x_a = -x_L. Hence x_e = 2 x_L - x_a = 3 x_L: the effort end moves three times
as far as the load. A force F on e does the virtual work F dx_e = 3 F dx_L,
the mass m and the spring k on L give m L'' + k L = 3 F.
"""

from __future__ import annotations

import itertools

import pytest
import sympy as sp

import eomgen as eg

t = eg.t
G = eg.GROUND


def fn(name: str) -> sp.Expr:
    return sp.Function(name)(t)


def tackle_elements() -> dict[str, object]:
    return {
        "P": eg.Pulley("P", center="L", ends=("a", "e")),
        "rope": eg.Cable("rope", between=("a", "L"), sign=-1),
        "m": eg.Mass("m", at="L"),
        "k": eg.Spring("k", between=("L", G)),
        "F": eg.Force("F", at="e"),
    }


@pytest.mark.parametrize("order", list(itertools.permutations(["P", "rope", "m", "F"])))
def test_tackle_reduces_in_every_order(order):
    els = tackle_elements()
    system = eg.System("tackle", tuple(els[n] for n in (*order, "k")))
    red = eg.reduce(system)
    L = fn("L")
    assert red.names == ("L",)  # the only mass: the preferred coordinate
    assert red.position_of("e") == 3 * L
    assert red.position_of("a") == -L
    assert [c.redundant for c in red.constraints] == [False, False]


@pytest.mark.parametrize("first", ["P", "rope"])
@pytest.mark.parametrize("method", [eg.newton, eg.lagrange])
def test_tackle_equation_of_motion(first, method):
    els = tackle_elements()
    order = [first, "rope" if first == "P" else "P", "m", "k", "F"]
    eom = eg.derive(eg.System("tackle", tuple(els[n] for n in order)), method=method).eom
    m, k = sp.symbols("m k", positive=True)
    L = fn("L")
    (eq,) = eom.equations
    # m L'' + k L = 3 F (virtual work, module docstring)
    assert sp.simplify(eq.lhs - eq.rhs - (m * L.diff(t, 2) + k * L - 3 * fn("F"))) == 0


def test_pulley_and_cable_between_its_ends_order_free():
    # A pulley (centre c, ends a, b) and a cable tying b to the driven top: the
    # pulley leaves two freedoms among {c, a, b}, the cable takes one, whatever
    # comes first: x_b = w, x_c = (x_a + w)/2.
    els = {
        "P": eg.Pulley("P", center="c", ends=("a", "b")),
        "cab": eg.Cable("cab", between=("top", "b")),
        "w": eg.Motion("w", at="top"),
        "m": eg.Mass("m", at="a"),
        "k": eg.Spring("k", between=("c", G)),
    }
    for order in itertools.permutations(["P", "cab", "w"]):
        red = eg.reduce(eg.System("s", tuple(els[n] for n in (*order, "m", "k"))))
        assert red.names == ("a",)
        assert sp.simplify(red.position_of("c") - (fn("a") + fn("w")) / 2) == 0


@pytest.mark.parametrize("order", list(itertools.permutations(["g1", "g2", "g3"])))
def test_gear_ring_locks_in_every_order(order):
    els = {
        "g1": eg.Gear("g1", between=("a", "b"), r_a=1, r_b=2),
        "g2": eg.Gear("g2", between=("b", "c"), r_a=2, r_b=3),
        "g3": eg.Gear("g3", between=("c", "a"), r_a=3, r_b=1),
    }
    rotors = tuple(eg.Inertia(f"J_{n}", at=n) for n in "abc")
    system = eg.System("ring", (*rotors, *(els[n] for n in order)))
    # whichever comes last closes the loop
    with pytest.raises(eg.KinematicsError, match=f"'{order[-1]}' closes a loop"):
        eg.reduce(system)


def test_jam_beside_a_pinned_lever_is_refused_in_every_order():
    # y meshes with a gear fixed to the ground (pinned); two gear pairs of
    # different ratios between y and z jam whether or not the pin holds them.
    els = {
        "pin": eg.Gear("pin", between=("y", G), r_a=1, r_b=2),
        "g1": eg.Gear("g1", between=("y", "z"), r_a=1, r_b=2),
        "g2": eg.Gear("g2", between=("y", "z"), r_a=1, r_b=3),
    }
    rest = (eg.Mass("m", at="x"), eg.Spring("k", between=("x", G)), eg.Inertia("J", at="z"))
    # pinned alone, or with one gear pair, the system is fine
    eg.reduce(eg.System("pinned", (*rest, els["pin"], els["g1"])))
    for order in itertools.permutations(els):
        system = eg.System("jam", (*rest, *(els[n] for n in order)))
        with pytest.raises(eg.KinematicsError, match="closes a loop"):
            eg.reduce(system)


def test_inputs_that_disagree_lock():
    # two cables tie x to the driven top, one over a fixed pulley: x = w and x = -w
    els = (
        eg.Motion("w", at="top"),
        eg.Cable("c1", between=("top", "x")),
        eg.Cable("c2", between=("top", "x"), sign=-1),
        eg.Mass("m", at="x"),
        eg.Mass("m2", at="y"),
        eg.Spring("k", between=("y", G)),
    )
    with pytest.raises(eg.KinematicsError, match=r"'c2'.*requires w\(t\) = 0"):
        eg.reduce(eg.System("two", els))


def test_symbolic_ratio_that_cancels_only_after_expansion_is_redundant():
    # gear a-b at (r1 + r2)/r2 and again at (r1**2 - r2**2)/(r2 (r1 - r2)): equal
    r1, r2 = sp.symbols("r1 r2", positive=True)
    els = (
        eg.Inertia("Ja", at="a"),
        eg.Inertia("Jb", at="b"),
        eg.Gear("g1", between=("a", "b"), r_a=r1 + r2, r_b=r2),
        eg.Gear("g2", between=("a", "b"), r_a=r1**2 - r2**2, r_b=r2 * (r1 - r2)),
    )
    red = eg.reduce(eg.System("same", els))
    assert [c.redundant for c in red.constraints] == [False, True]
