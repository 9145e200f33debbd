"""Round-off is not a result: free modes' poles are exactly 0, against systems whose free mode is known.

Each system below has a rigid-body (free) mode by construction, so det(M s^2 + C s + K)
has the factor s^r worked by hand in the comments; the other poles are the roots of
the remaining factor, computed here with the quadratic formula.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import eomgen as eg
from eomgen.numeric import bind, poles
from eomgen.numeric.roundoff import eigenvalues, roots


def free_pair(k: float, c: float, m1: float, m2: float) -> np.ndarray:
    """A of two free masses joined by k and c (states x1, x2, v1, v2), written out by hand."""
    return np.array(
        [
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [-k / m1, k / m1, -c / m1, c / m1],
            [k / m2, -k / m2, c / m2, -c / m2],
        ]
    )


@pytest.mark.parametrize("seed", range(20))
def test_two_free_masses_have_a_double_pole_at_zero_exactly(seed):
    # det = s^2 (m1 m2 s^2 + c (m1 + m2) s + k (m1 + m2)): s = 0 twice (translation), then
    # s = (-c mu +- sqrt(c^2 mu^2 - 4 k mu))/2 with 1/mu = m1 m2/(m1 + m2)
    rng = np.random.default_rng(seed)
    m1, m2 = 0.1 + 10 * rng.random(2)
    k, c = 10 ** rng.uniform(0, 6), 10 ** rng.uniform(-2, 2)
    lam = eigenvalues(free_pair(k, c, m1, m2))
    assert np.count_nonzero(lam == 0) == 2
    mu = (m1 + m2) / (m1 * m2)
    disc = complex(c * c * mu * mu - 4 * k * mu)
    expected = [(-c * mu + disc**0.5) / 2, (-c * mu - disc**0.5) / 2]
    moving = lam[lam != 0]
    assert sorted(moving, key=lambda z: (z.real, z.imag)) == pytest.approx(
        sorted(expected, key=lambda z: (z.real, z.imag)), rel=1e-9
    )


def test_a_free_mass_and_a_slow_genuine_pole():
    assert eigenvalues(np.array([[0.0, 1.0], [0.0, 0.0]])).tolist() == [0, 0]
    # a genuine slow pole well above round-off is kept: s = -1e-6 next to s = -1e3
    lam = eigenvalues(np.array([[-1e-6, 0.0], [1.0, -1e3]]))
    assert sorted(lam.real) == pytest.approx([-1e3, -1e-6], rel=1e-12)
    # polynomial roots: s (s + 2) with a constant term of pure round-off
    assert sorted(roots(np.array([1.0, 2.0, 1e-17 * 2])).real) == pytest.approx([-2.0, 0.0])
    assert 0 in roots(np.array([1.0, 2.0, 1e-17 * 2])).tolist()


def test_free_rotor_and_free_two_mass_poles_through_the_engine():
    # a free rotor J theta'' + b theta' = tau: poles 0 and -b/J exactly
    rotor = eg.System(
        "rotor",
        (
            eg.Inertia("J", at="theta"),
            eg.Torque("tau", at="theta"),
            eg.RotationalDamper("b", between=("theta", eg.GROUND)),
        ),
        coordinates=(eg.Coordinate("theta", "rotational"),),
    )
    p = poles(bind(eg.linearize(eg.derive(rotor).eom), {"J": 0.2, "b": 1.0}))
    assert sorted(p.real) == pytest.approx([-5.0, 0.0])
    assert 0 in p.tolist()
    pair = eg.System(
        "pair",
        (
            eg.Mass("m1", at="x1"),
            eg.Mass("m2", at="x2"),
            eg.Spring("k", between=("x1", "x2")),
            eg.Damper("c", between=("x1", "x2")),
            eg.Force("F", at="x2"),
        ),
    )
    m1, m2, k, c = 1.3, 2.7, 1234.5, 3.3
    p = poles(bind(eg.linearize(eg.derive(pair).eom), {"m1": m1, "m2": m2, "k": k, "c": c}))
    assert np.count_nonzero(p == 0) == 2
    mu = (m1 + m2) / (m1 * m2)
    assert sorted(p[p != 0].imag) == pytest.approx(
        [-math.sqrt(4 * k * mu - c * c * mu * mu) / 2, math.sqrt(4 * k * mu - c * c * mu * mu) / 2]
    )
