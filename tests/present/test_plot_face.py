"""Plots for a class: human labels, the user's units, downward coordinates drawn downward,
and the step response marked with its final value, ±2 % band, peak and settling time.

4.5 after the blocks: k = 2K = 1000 lbf/in, so a 1000 lbf step settles at 1 in;
zeta = 1/sqrt(2) gives a peak of 1 + exp(-pi) = 1.0432 in.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import eomgen as eg
from eomgen.model.units import to_si
from eomgen.present.plot import downward, plot

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")


@pytest.fixture
def after():
    system = eg.problem("4.5_suspension_after")
    ss = eg.bind(eg.state_space(eg.linearize(eg.derive(system).eom)), system)
    amp = to_si("1000 lbf", "force").value
    return system, eg.step_response(ss, amplitude=amp, input="F")


def test_step_plot_in_us_units_downward_and_marked(after):
    import matplotlib.pyplot as plt

    system, r = after
    fig, (ax,) = plot(r, units="US", downward=downward(system, r.labels))
    try:
        assert ax.get_ylabel() == "y [in] (positive down)"
        assert ax.yaxis_inverted()
        (curve, *_) = ax.get_lines()
        assert np.max(curve.get_ydata()) == pytest.approx(1 + math.exp(-math.pi), rel=1e-3)
        labels = ax.get_legend_handles_labels()[1]
        assert any(x.startswith("final value 1 in") for x in labels), labels
        assert "±2 % band" in labels
        assert any(x.startswith("peak 1.04") for x in labels)
        assert any(x.startswith("settling (2 %)") for x in labels)
        assert any(x.startswith("rise time") for x in labels)
    finally:
        plt.close(fig)


def test_human_labels():
    import matplotlib.pyplot as plt

    system = eg.problem("4.9")
    ss = eg.bind(eg.state_space(eg.linearize(eg.derive(system).eom), ["acceleration(z)"]), system)
    fig, (ax,) = plot(eg.step_response(ss))
    try:
        assert ax.get_ylabel() == "acceleration of z [m/s²]"
        assert not ax.yaxis_inverted()  # z is positive up
    finally:
        plt.close(fig)


def test_bode_grid_resolves_the_close_zero_pole_pair_of_4_18():
    # 4.18: |X1/F| has the antiresonance of m2 on k2, b2 (the zeros of m2 s^2 + b2 s + k2)
    # right by a lightly damped resonance near 100 rad/s. The sampled minimum of |H| must be
    # close to the true minimum, found here by scipy on the same H (an independent search).
    from scipy.optimize import minimize_scalar

    system = eg.problem("4.18")
    H = eg.bind(eg.transfer(eg.linearize(eg.derive(system).eom), "F", "x1"), system)
    fr = eg.frequency_response(H)
    mag = np.abs(fr.H[0])
    zeros = [z for z in H.zeros if z.imag > 0]
    assert zeros
    wz = abs(zeros[0])
    near = (fr.omega > 0.9 * wz) & (fr.omega < 1.1 * wz)
    true = minimize_scalar(
        lambda w: abs(H.evaluate(1j * w)),
        bounds=(0.95 * wz, 1.05 * wz),
        method="bounded",
        options={"xatol": 1e-10},
    )
    # the notch is sampled, not skipped (a plain 1000-point log grid misses it by 2.5 %)
    assert mag[near].min() <= 1.005 * true.fun


def test_default_frequency_grid_stays_positive_and_in_range():
    # 4.9: zeta = 0.2, wn = 10 rad/s; the grid spans a decade either side of the pole
    system = eg.problem("4.9")
    H = eg.bind(eg.transfer(eg.linearize(eg.derive(system).eom), "F", "z"), system)
    w = eg.frequency_response(H).omega
    assert w.min() > 0
    assert w.min() == pytest.approx(1.0, rel=1e-9)  # |p| / 10
    assert w.max() == pytest.approx(100.0, rel=1e-9)
    assert np.all(np.diff(w) > 0)
