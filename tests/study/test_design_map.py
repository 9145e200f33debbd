"""The design map a reader sees: metric names, units, the spec region's legend, the title."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

import eomgen as eg
from eomgen.present.maps import design_map


def test_a_settling_map_names_its_metric_units_and_spec():
    g = eg.grid(k=eg.span(2e4, 8e4, 6), c=eg.span(1e3, 5e3, 5))
    r = eg.sweep(eg.problem("4.9"), g, ["settling_time_2pct", "zeta"])
    ok = r["settling_time_2pct"] < 1.5
    fig, ax = design_map(
        r,
        "settling_time_2pct",
        region=ok,
        region_label="settling_time_2pct<1.5",
        nominal={"k": 5e4, "c": 2000.0},
    )
    try:
        assert (ax.get_xlabel(), ax.get_ylabel()) == ("k [N/m]", "c [N·s/m]")
        assert fig.axes[1].get_ylabel() == "2 % settling time [s]"
        assert ax.get_title() == "2 % settling time over k and c: Car suspension"
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert legend == ["settling_time_2pct < 1.5", "nominal"]
    finally:
        plt.close(fig)


def test_a_per_mode_metric_says_which_mode():
    g = eg.grid(k2=eg.span(5e3, 2e4, 4), b1=eg.span(1.0, 30.0, 3))
    r = eg.sweep(eg.problem("4.18"), g, ["zeta", "zeta_2"])
    for metric, shown in (
        ("zeta", "damping ratio ζ (mode 1)"),
        ("zeta_2", "damping ratio ζ (mode 2)"),
    ):
        fig, ax = design_map(r, metric, region=np.ones(r.shape, bool))
        try:
            assert fig.axes[1].get_ylabel() == shown
            assert ax.get_title().startswith(shown[:1].upper() + shown[1:] + " over k2 and b1")
        finally:
            plt.close(fig)
