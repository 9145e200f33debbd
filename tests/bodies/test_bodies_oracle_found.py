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
