"""transfer() with square-root parameters: each sqrt(a) a ring generator, never sympy's cancel."""

from __future__ import annotations

import sympy as sp

import eomgen as eg
from eomgen.notation import s


def test_sqrt_stiffness_gives_the_hand_transfer_function() -> None:
    a, m = sp.symbols("a m", positive=True)
    sys1 = eg.System(
        "s",
        (
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", eg.GROUND), k=sp.sqrt(a)),
            eg.Force("F", at="x"),
        ),
    )
    H = eg.transfer(eg.linearize(eg.derive(sys1).eom), "F", "x")
    assert sp.simplify(H.expr - 1 / (m * s**2 + sp.sqrt(a))) == 0
    assert sp.sqrt(a) in H.num_poly.ring.symbols  # a generator: the polynomial route


def test_lever_with_sqrt_arms_matches_the_static_ratio() -> None:
    a, b, k = sp.symbols("a b k", positive=True)
    lever = eg.System(
        "lever",
        (
            eg.Mass("m", at="x2"),
            eg.Spring("k", between=("x2", eg.GROUND)),
            eg.Force("F", at="x1"),
            eg.Lever("L", between=("x1", "x2"), l1=sp.sqrt(a), l2=sp.sqrt(b)),
        ),
    )
    H = eg.transfer(eg.linearize(eg.derive(lever).eom), "F", "x2")
    # the lever multiplies the force by l1/l2 at x2 (sign by the pivot): |H(0)| = sqrt(a/b)/k
    assert sp.simplify(sp.Abs(H.dc_gain()) - sp.sqrt(a / b) / k) == 0
