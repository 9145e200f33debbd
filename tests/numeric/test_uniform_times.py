"""Record times printed with few digits are still a uniform grid (identify's fast recursion)."""

from __future__ import annotations

import numpy as np

from eomgen.numeric._fitting import simulate, uniform_step


def test_printed_grid_is_uniform_and_irregular_is_not():
    t = np.linspace(0.0, 100.0, 200_001)
    printed = np.array([float(f"{x:.6g}") for x in t[::997]])  # %.6g, as a spreadsheet writes
    assert uniform_step(np.round(t, 4)) == 100.0 / 200_000
    assert uniform_step(printed) is not None
    assert uniform_step(np.array([0.0, 0.1, 0.3, 0.4])) is None
    assert uniform_step(np.array([0.0])) is None


def test_simulation_on_a_printed_grid_matches_the_closed_form():
    """x'' + 2 zeta wn x' + wn^2 x = F/m: the step response from its formula, at 6-digit times."""
    m, c, k, F = 2.0, 0.8, 50.0, 10.0
    A = np.array([[0.0, 1.0], [-k / m, -c / m]])
    B = np.array([[0.0], [1.0 / m]])
    C = np.array([[1.0, 0.0]])
    D = np.zeros((1, 1))
    t = np.array([float(f"{x:.6g}") for x in np.linspace(0.0, 20.0, 40_001)])
    y = simulate(A, B, C, D, t, np.full((len(t), 1), F), None)[0]
    wn, z = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    wd = wn * np.sqrt(1 - z * z)
    grid = np.linspace(0.0, 20.0, 40_001)
    exact = (
        F
        / k
        * (
            1
            - np.exp(-z * wn * grid)
            * (np.cos(wd * grid) + z / np.sqrt(1 - z * z) * np.sin(wd * grid))
        )
    )
    np.testing.assert_allclose(y, exact, atol=1e-9 * F / k)
