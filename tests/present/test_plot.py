"""Plots: what is drawn, labelled and titled (built from hand-made results, Agg backend)."""

from __future__ import annotations

import subprocess
import sys

import matplotlib
import numpy as np
import pytest

from eomgen.errors import ModelError
from eomgen.numeric.results import Event, FrequencyResponse, Simulation, TimeResponse
from eomgen.present.plot import bode, phase_portrait, plot, plot_cases, pole_zero_map

matplotlib.use("Agg")


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


def bungee_like() -> Simulation:
    tt = np.linspace(0, 4, 81)
    y = np.where(tt < 2, 4.9 * tt**2, 19.6 + 19.6 * np.sin(tt - 2))
    force = np.where(tt < 2, 0.0, 100 * np.sin(tt - 2))
    x = np.vstack([y, np.gradient(y, tt), (tt >= 2).astype(float)])
    events = (
        Event(time=2.0, kind="taut", element="bungee"),
        Event(time=3.57, kind="turning point", element="y", detail="maximum of y: 39.2 m"),
    )
    return Simulation(
        t=tt,
        y=np.vstack([y, force]),
        labels=("y", "force(bungee)"),
        units=("m", "N"),
        events=events,
        title="jump",
        x=x,
        state_labels=("y", "velocity(y)", "engaged(bungee)"),
    )


def test_simulation_one_axes_per_unit_with_events(tmp_path):
    fig, axes = plot(bungee_like())
    assert len(axes) == 2
    assert [a.get_ylabel() for a in axes] == ["y [m]", "force in bungee [N]"]
    assert axes[-1].get_xlabel() == "time [s]"
    assert fig._suptitle.get_text() == "jump"
    legend = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert legend == ["y", "taut (bungee)", "turning point"]
    assert any(
        abs(line.get_xdata()[0] - 2.0) < 1e-12 for line in axes[1].get_lines()[1:]
    )  # the switch line
    path = tmp_path / "sim.png"
    fig.savefig(path)
    assert path.stat().st_size > 10_000


def test_time_response_groups_outputs_by_unit():
    tt = np.linspace(0, 1, 11)
    r = TimeResponse(
        t=tt,
        y=np.vstack([tt, 2 * tt, tt**2]),
        labels=("x1", "x2", "force in k"),
        units=("m", "m", "N"),
        input="F",
        kind="step",
        title="car",
    )
    fig, axes = plot(r)
    assert [a.get_ylabel() for a in axes] == ["displacement [m]", "force in k [N]"]
    assert len(axes[0].get_lines()) == 2
    assert fig._suptitle.get_text() == "Step response to F (car)"
    fig, axes = plot(r, outputs=["x2"], title="only x2")
    assert axes[0].get_title() == "only x2"
    assert axes[0].get_ylabel() == "x2 [m]"
    with pytest.raises(ModelError, match="no output 'z'"):
        plot(r, outputs=["z"])
    with pytest.raises(ModelError, match="plot\\(\\) takes"):
        plot([1, 2, 3])


def test_units_print_with_superscripts_and_dots():
    tt = np.linspace(0, 1, 5)
    r = TimeResponse(
        t=tt,
        y=np.vstack([tt, tt]),
        labels=("acceleration(x)", "torque in b"),
        units=("m/s^2", "N*m"),
    )
    _, axes = plot(r)
    assert [a.get_ylabel() for a in axes] == ["acceleration of x [m/s²]", "torque in b [N·m]"]


def test_plot_cases_and_switch_markers():
    a, b = bungee_like(), bungee_like()
    _fig, ax = plot_cases([a, b], ["100 ft", "200 ft"], "y", title="Two jumps")
    assert ax.get_title() == "Two jumps"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["100 ft", "200 ft"]
    assert ax.get_ylabel() == "y [m]"
    markers = [line for line in ax.get_lines() if line.get_marker() == "o"]
    assert len(markers) == 2  # one taut event per case
    with pytest.raises(ModelError, match="2 results but 1 labels"):
        plot_cases([a, b], ["one"])


def test_phase_portrait_reads_states():
    _fig, ax = phase_portrait(bungee_like(), "y")
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("y [m]", "velocity of y [m/s]")
    assert ax.get_title() == "Velocity against displacement of y"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["start", "end", "taut (bungee)"]
    with pytest.raises(ModelError, match="no output or state 'q'"):
        phase_portrait(bungee_like(), "q")


def test_bode_magnitude_phase_and_asymptotes():
    w = np.geomspace(0.1, 1000, 500)
    H = 1 / (1 - (w / 10) ** 2 + 0.4j * w / 10)  # wn = 10, zeta = 0.2
    fr = FrequencyResponse(
        omega=w, H=H[None, :], input="F", outputs=("z",), units=("m",), title="car"
    )
    fig, (mag, ph) = bode(
        fr, asymptotes={"low": ([0.1, 10], [1, 1]), "high": ([10, 1000], [1, 1e-4])}
    )
    assert mag.get_ylabel() == "|z/F| [dB]"
    assert ph.get_ylabel() == "phase [deg]"
    assert ph.get_xlabel() == "frequency [rad/s]"
    assert fig._suptitle.get_text() == "Bode diagram of z/F (car)"
    curve = mag.get_lines()[0]
    assert curve.get_ydata().max() == pytest.approx(
        20 * np.log10(1 / (2 * 0.2 * np.sqrt(1 - 0.04))), abs=0.05
    )
    assert [line.get_linestyle() for line in mag.get_lines()[1:]] == ["--", "--"]
    assert ph.get_lines()[0].get_ydata()[-1] == pytest.approx(-180, abs=2)
    assert list(ph.get_yticks()) == [-180, -135, -90, -45, 0]
    fig, (mag, ph) = bode(fr, hz=True, db=False)
    assert ph.get_xlabel() == "frequency [Hz]"
    assert mag.get_yscale() == "log"
    assert mag.get_lines()[0].get_xdata()[0] == pytest.approx(0.1 / (2 * np.pi))
    _, axes = plot(fr)  # plot() dispatches to bode
    assert len(axes) == 2


def test_pole_zero_map_from_arrays_and_models():
    class Bound:
        poles = np.array([-2 + 9.79795897j, -2 - 9.79795897j])
        zeros = np.array([-25.0])
        output, input = "z", "F"

    _, ax = pole_zero_map(Bound())
    assert ax.get_title() == "Poles and zeros of z/F"
    xs = ax.get_lines()[2]
    assert list(xs.get_xdata()) == [-2, -2]
    notes = [t.get_text() for t in ax.texts]
    assert notes == ["ωn = 10 rad/s\nζ = 0.2"]
    _fig, ax = pole_zero_map([-12.0])
    assert ax.get_title() == "Poles and zeros"
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("Re(s) [1/s]", "Im(s) [rad/s]")


def test_import_is_lazy():
    code = "import sys, eomgen.present.plot; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
