"""Engine defects on bodies that the impedance oracle found (tests/oracle), each worked by hand.

* A mass on a *prescribed* point of a hanging bar lost its weight: the
  engine skipped every weight on a prescribed node, but the point still sags
  with the bar (height s cos theta below the pivot), so its weight stiffens the
  bar's angle. Found on random networks ``bodies 9``, ``bodies 86`` and
  ``bodies 138`` (a pendulum's point driven by a position source, with a mass).
"""

from __future__ import annotations

import pytest
import sympy as sp

import eomgen as eg


@pytest.mark.parametrize("method", [eg.newton, eg.lagrange])
def test_weight_on_a_prescribed_point_of_a_hanging_bar(method) -> None:
    # A massless rod hangs from a cart x (mass M, spring k); its point P at L carries a mass
    # m_p and is driven horizontally by w. Then theta = (w - x)/L and, in small motion,
    # T = M x'^2/2 + m_p w'^2/2, V = k x^2/2 + m_p g L theta^2/2 = k x^2/2 + (m_p g/L)(w - x)^2/2,
    # so M x'' + k x + (m_p g/L)(x - w) = 0 and X/W = (m_p g/L)/(M s^2 + k + m_p g/L).
    M, k, mp, L, g = sp.symbols("M k m_p L g", positive=True)
    system = eg.System(
        "held bob",
        (
            eg.Mass("M", at="x"),
            eg.Spring("k", between=("x", eg.GROUND)),
            eg.Bar("rod", angle="theta", pivot="x", m=0, J=0, points={"P": L}, axis="down"),
            eg.Mass("m_p", at="P"),
            eg.Motion("w", at="P"),
        ),
        gravity=g,
    )
    lin = eg.linearize(method(system).eom)
    H = eg.transfer(lin, "w", "x")
    s = eg.s
    expected = (mp * g / L) / (M * s**2 + k + mp * g / L)
    assert sp.simplify(H.expr - expected) == 0


@pytest.mark.parametrize("method", [eg.newton, eg.lagrange])
def test_centre_of_mass_at_minus_one(method) -> None:
    # Newton lost a bar's whole inertia when its centre of mass sat at s = -1 (X = x_O - theta
    # cancelled theta in the sum of the coordinates it moves). Found on ``bodies 195`` (Newton's
    # determinant 0). A free bar on a cart z: T = m (z' - th')^2/2 + J th'^2/2, so
    # M = [[M_c + m, -m], [-m, J + m]].
    m, J, Mc = sp.symbols("m J M_c", positive=True)
    system = eg.System(
        "cm at -1",
        (
            eg.Mass("M_c", at="z"),
            eg.Force("F", at="z"),
            eg.Bar("rod", angle="theta", pivot="z", m=m, J=J, cm=-1),
            eg.TorsionalSpring("k", between=("theta", eg.GROUND)),
        ),
    )
    eom = method(system).eom
    assert eom.names == ("z", "theta")
    expected = sp.Matrix([[Mc + m, -m], [-m, J + m]])
    assert sp.simplify(sp.Matrix(eom.mass_matrix) - expected) == sp.zeros(2, 2)


def test_reflected_bar_inertia_stays_compact() -> None:
    # A pendulum (J_O = J + m d^2 about its pivot) drives y through a lever whose arm is a sum:
    # y = -(l2/l1) p with p = s theta, so theta = -(l1/(l2 s)) y and
    # M_yy = M_y + J_O l1^2/(l2 s)^2, K_yy = (m g d) l1^2/(l2 s)^2 (gravity stiffness, reflected).
    # The bar's terms keep the arm's sum whole in their denominators (expanded into one long
    # polynomial, they made the transfer function of ``bodies 10`` take minutes).
    m, J, d, s_, My, g, l1, a, b = sp.symbols("m J d s M_y g l1 a b", positive=True)
    l2 = a + b
    system = eg.System(
        "reflected pendulum",
        (
            eg.Bar("rod", angle="theta", m=m, J=J, cm=d, axis="down", points={"p": s_}),
            eg.Lever("lev", between=("p", "y"), l1=l1, l2=l2, pivot="between"),
            eg.Mass("M_y", at="y"),
            eg.Force("F", at="y"),
        ),
        gravity=g,
        independent=("y",),
    )
    for method in (eg.newton, eg.lagrange):
        lin = eg.linearize(method(system).eom)
        assert lin.names == ("y",)
        n2 = l1**2 / (l2 * s_) ** 2
        assert sp.simplify(lin.M[0, 0] - (My + (J + m * d**2) * n2)) == 0
        assert sp.simplify(lin.K[0, 0] - m * g * d * n2) == 0
        bar_terms = [t for t in sp.Add.make_args(lin.M[0, 0]) if t.has(J) or t.has(m)]
        assert bar_terms
        assert all(sp.fraction(t)[1].has(l2) for t in bar_terms), lin.M[0, 0]
