"""The numeric commands through eomgen.cli.main (and one real subprocess), against hand numbers."""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from eomgen.cli import main

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "numeric"
CAR = str(ROOT / "systems" / "4.9_car_suspension.toml")  # m = 500 kg, k = 5e4 N/m, c = 2e3 N s/m
ROTOR = str(ROOT / "systems" / "4.12_nonlinear_rotor.toml")
BUNGEE = str(DATA / "bungee.toml")
FENDER = str(DATA / "fender.toml")
G0, FT, LBF = 9.80665, 0.3048, 4.4482216152605


def run(capsys, *argv):
    code = main([*argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_analyze_car_text_and_json(capsys):
    code, out, _ = run(capsys, "analyze", CAR)
    assert code == 0
    assert "-2 ± 9.79796j" in out  # sigma = c/2m = 2, wd = sqrt(100 - 4)
    code, out, _ = run(capsys, "analyze", CAR, "--format", "latex")
    assert r"\begin{tabular}" in out
    assert r"settling 2\% [s]" in out
    code, out, _ = run(capsys, "analyze", CAR, "--json")
    data = json.loads(out)
    (pole,) = data["poles"]
    assert pole["omega_n"] == pytest.approx(10.0)  # sqrt(k/m)
    assert pole["zeta"] == pytest.approx(0.2)  # c / (2 sqrt(k m))
    assert pole["time_constant"] == pytest.approx(0.5)  # 1/sigma
    (tf,) = data["transfer_functions"]
    assert tf["dc_gain"] == pytest.approx(1 / 5e4)
    # overshoot exp(-pi zeta / sqrt(1 - zeta^2))
    assert tf["overshoot_pct"] == pytest.approx(
        100 * math.exp(-math.pi * 0.2 / math.sqrt(0.96)), rel=1e-6
    )


def test_analyze_nonlinear_rotor_about_an_operating_point(capsys):
    code, out, _ = run(
        capsys, "analyze", ROTOR, "--set", "I=1", "--set", "a=1", "--about", "tau=8", "--json"
    )
    assert code == 0
    data = json.loads(out)
    # omega_e = (tau/a)^(1/3) = 2; I dw' = -3 a omega_e^2 dw + dtau: pole -12, tau = 1/12
    (tf,) = data["transfer_functions"]
    assert tf["poles"] == [pytest.approx({"re": -12.0, "im": 0.0})]
    assert tf["dc_gain"] == pytest.approx(1 / 12)


def test_step_with_units_csv_and_plot(capsys, tmp_path):
    csv_path, png = tmp_path / "z.csv", tmp_path / "z.png"
    code, out, _ = run(
        capsys,
        "step",
        CAR,
        "--input",
        "F",
        "--output",
        "z",
        "--output",
        "acceleration(z)",
        "--amplitude",
        "1000 lbf",
        "--t-final",
        "3",
        "--csv",
        str(csv_path),
        "--plot",
        str(png),
        "--json",
    )
    assert code == 0
    data = json.loads(out)
    assert data["amplitude"] == pytest.approx(1000 * LBF)
    z, acc = data["outputs"]
    assert z["steady_state"] == pytest.approx(1000 * LBF / 5e4)  # F/k
    assert z["peak_time"] == pytest.approx(math.pi / math.sqrt(96), rel=1e-6)  # pi / wd
    assert acc["peak"] == pytest.approx(1000 * LBF / 500)  # F/m at t = 0+
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t", "z", "acceleration(z)"]
    assert float(rows[-1][0]) == pytest.approx(3.0)
    assert png.stat().st_size > 10_000


def test_bode_breaks_and_peak(capsys, tmp_path):
    png = tmp_path / "bode.png"
    code, out, _ = run(
        capsys, "bode", CAR, "--input", "F", "--output", "z", "--hz", "--plot", str(png), "--json"
    )
    assert code == 0
    data = json.loads(out)
    (brk,) = data["breaks"]
    assert (brk["omega"], brk["order"], brk["zeta"]) == (pytest.approx(10.0), 2, pytest.approx(0.2))
    (peak,) = data["peaks"]
    assert peak["omega"] == pytest.approx(
        10 * math.sqrt(1 - 2 * 0.04), rel=1e-9
    )  # wn sqrt(1 - 2 zeta^2)
    assert peak["magnitude"] == pytest.approx(1 / (5e4 * 2 * 0.2 * math.sqrt(0.96)), rel=1e-9)
    assert png.stat().st_size > 10_000
    code, out, _ = run(capsys, "bode", CAR, "--format", "markdown")
    assert "| resonance |" in out


def test_simulate_bungee(capsys):
    code, out, _ = run(capsys, "simulate", BUNGEE, "--t-final", "6", "--output", "y", "--json")
    assert code == 0
    data = json.loads(out)
    taut = next(e for e in data["events"] if e["kind"] == "taut")
    assert taut["time"] == pytest.approx(
        math.sqrt(2 * 100 * FT / G0), rel=1e-9
    )  # free fall through L
    (y,) = data["outputs"]
    assert y["maximum"] == pytest.approx(
        (120 + math.sqrt(4400)) * FT, rel=1e-9
    )  # W (L + d) = k d^2 / 2
    assert data["engaged_at_end"] == {"bungee": False}
    code, out, _ = run(capsys, "simulate", BUNGEE, "--t-final", "8", "--set", "L=200 ft")
    assert "taut" in out
    assert "bungee: released at the end" in out


@pytest.mark.parametrize("zeta", [0.25, 1.0])
def test_simulate_fender_opens(capsys, zeta):
    m = 2000 * LBF / G0
    k = 4457.3 * LBF / 0.0254  # as declared in the file
    c = 2 * zeta * math.sqrt(k * m)
    wn = math.sqrt(k / m)
    if zeta == 1:
        t_open = 2 / wn  # P = m v wn e^{-wn t} (2 - wn t)
    else:
        wd = wn * math.sqrt(1 - zeta**2)
        t_open = (math.pi - math.atan2(2 * zeta * math.sqrt(1 - zeta**2), 1 - 2 * zeta**2)) / wd
    code, out, _ = run(
        capsys,
        "simulate",
        FENDER,
        "--set",
        f"c={c!r} N*s/m",
        "--initial",
        "velocity(x)=10 mph",
        "--t-final",
        "0.3",
        "--json",
    )
    assert code == 0
    data = json.loads(out)
    opened = [e for e in data["events"] if e["kind"] == "open"]
    assert opened[0]["time"] == pytest.approx(t_open, rel=1e-8)
    assert data["engaged_at_end"] == {"fender": False}


def test_simulate_rotor_piecewise_torque(capsys):
    code, out, _ = run(
        capsys,
        "simulate",
        ROTOR,
        "--set",
        "I=1",
        "--set",
        "a=1",
        "--input",
        "tau=8 N*m",
        "--output",
        "omega",
        "--t-final",
        "5",
        "--json",
    )
    assert code == 0
    assert json.loads(out)["outputs"][0]["final"] == pytest.approx(2.0, rel=1e-9)  # (tau/a)^(1/3)
    code, out, _ = run(
        capsys,
        "simulate",
        ROTOR,
        "--set",
        "I=1",
        "--set",
        "a=1",
        "--input",
        "tau=0:8,2:0",
        "--output",
        "omega",
        "--t-final",
        "4",
        "--json",
    )
    # after the torque is removed, I w' = -a w^3: w = 1/sqrt(1/w1^2 + 2 a (t - t1)/I), w1 ~ 2
    final = json.loads(out)["outputs"][0]["final"]
    assert final == pytest.approx(1 / math.sqrt(1 / 4 + 2 * 2.0), rel=1e-3)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["simulate", BUNGEE, "--output", "z"], "'z' is not a coordinate"),
        (["simulate", BUNGEE, "--initial", "q=1"], "initial condition 'q'"),
        (["simulate", FENDER, "--t-final", "0.1"], "no value for parameter(s) c"),
        (["simulate", BUNGEE, "--input", "F=1"], "no input 'F'"),
        (
            ["step", str(ROOT / "systems" / "4.15_modeling_practice.toml"), "--output", "x"],
            "step needs --input",
        ),
        (["analyze", CAR, "--set", "q=1"], "has no parameter 'q'"),
        (["step", CAR, "--input", "F", "--amplitude", "3 m"], "does not fit a force"),
    ],
)
def test_errors_are_one_line_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1
    assert message in err


def test_subprocess_simulate_json():
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, "-m", "eomgen", "simulate", BUNGEE, "--t-final", "4", "--json"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert [e["kind"] for e in data["events"]][:2] == ["taut", "turning point"]


def test_step_defaults_to_the_only_input(capsys):
    # 4.9 has one input, F: `eomgen step` needs no --input. A unit step of force
    # on k = 5e4 N/m settles at 1/k = 2e-5 m.
    from eomgen.cli import main

    assert main(["step", CAR, "--output", "z", "--json"]) == 0
    import json

    data = json.loads(capsys.readouterr().out)
    assert data["input"] == "F"


PAD = """
[system]
name = "pad"
gravity = "g"
[parameters]
m = {{ value = "1 kg" }}
k = {{ value = "{k} N/m" }}
h = {{ value = "{h} m", role = "length" }}
g = {{ value = "9.80665 m/s^2" }}
[coordinates]
x = {{ kind = "translational", positive = "down", gravity = 1 }}
[[elements]]
kind = "mass"
name = "m"
at = "x"
[[elements]]
kind = "contact"
name = "pad"
between = ["x", "ground"]
k = "k"
gap = "h"
"""


def test_simulate_fender_at_rest_has_no_events(capsys):
    code, out, _ = run(capsys, "simulate", str(ROOT / "systems" / "4.11_fender.toml"), "--json")
    assert code == 0
    data = json.loads(out)
    assert data["events"] == []
    assert data["outputs"][0]["minimum"] == data["outputs"][0]["maximum"] == 0.0


def test_simulate_caps_the_printed_events(capsys, tmp_path):
    # a mass dropped 1 m onto an undamped pad: close at sqrt(2h/g) = 0.4516 s, then a bounce about
    # every 0.9 s, with turning points between: more events in 8 s than the table shows
    path = tmp_path / "pad.toml"
    path.write_text(PAD.format(k=1000, h=1), encoding="utf-8")
    code, out, _ = run(capsys, "simulate", str(path), "--t-final", "8", "--json")
    assert code == 0
    events = json.loads(out)["events"]
    assert len(events) > 25
    assert events[0]["kind"] == "close"
    assert events[0]["time"] == pytest.approx(math.sqrt(2 / G0), rel=1e-9)
    code, out, _ = run(capsys, "simulate", str(path), "--t-final", "8")
    assert code == 0
    table = out.split("Outputs")[0]
    assert len([r for r in table.splitlines() if r.strip()[:1].isdigit()]) == 20
    assert f"{len(events) - 20} more" in table
    assert f"{len(events)} events: the table shows the first 15 and the last 5" in out


def test_simulate_stopped_by_the_switch_limit_exits_non_zero(capsys, tmp_path, monkeypatch):
    # elastic bounces of 1 um on a stiff pad: a switch every few ms for ever (true chattering)
    import importlib

    monkeypatch.setattr(importlib.import_module("eomgen.numeric.simulate"), "_MAX_SWITCHES", 30)
    path = tmp_path / "chatter.toml"
    path.write_text(PAD.format(k=1e6, h=1e-6), encoding="utf-8")
    code, out, err = run(capsys, "simulate", str(path), "--t-final", "10")
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1
    assert err.startswith(f"eomgen: {path}: simulation of 'pad' stopped at t = ")
    assert "after 30 switches of pad (chattering" in err


PAIR = """
[system]
name = "free pair"
[parameters]
m1 = { value = "1.3 kg" }
m2 = { value = "2.7 kg" }
k = { value = "1234.5 N/m" }
c = { value = "3.3 N*s/m" }
[[elements]]
kind = "mass"
name = "m1"
at = "x1"
[[elements]]
kind = "mass"
name = "m2"
at = "x2"
[[elements]]
kind = "spring"
name = "k"
between = ["x1", "x2"]
[[elements]]
kind = "damper"
name = "c"
between = ["x1", "x2"]
[[elements]]
kind = "force"
name = "F"
at = "x2"
"""


@pytest.mark.parametrize("name", ["4.8_rotor", "4.10_disk_drive", "4.12_nonlinear_rotor"])
def test_analyze_reports_a_free_angle_as_the_pole_zero(capsys, name):
    # each rotor's angle is free (no spring to ground): det(M s^2 + C s + K) has the factor s
    path = str(ROOT / "systems" / f"{name}.toml")
    extra = ["--about", "tau=8"] if name.startswith("4.12") else []
    code, out, _ = run(capsys, "analyze", path, *extra, "--json")
    assert code == 0
    free = [p for p in json.loads(out)["poles"] if p["free_mode"]]
    assert free
    assert all(p["pole"] == 0.0 and p["time_constant"] is None for p in free)
    code, out, _ = run(capsys, "analyze", path, *extra)
    assert "∞ (free mode)" in out


def test_analyze_free_pair_poles_carry_no_round_off(capsys, tmp_path):
    # det = s^2 (m1 m2 s^2 + c (m1 + m2) s + k (m1 + m2)): a double pole at 0 (the free translation),
    # which the raw eigenvalues show as 2.7e-15 +- 1.1e-7 j; then sigma = c mu / 2, mu = (m1+m2)/(m1 m2)
    path = tmp_path / "pair.toml"
    path.write_text(PAIR, encoding="utf-8")
    code, out, _ = run(capsys, "analyze", str(path), "--json")
    assert code == 0
    poles = json.loads(out)["poles"]
    assert [p["pole"] for p in poles if p["free_mode"]] == [0.0, 0.0]
    mu = (1.3 + 2.7) / (1.3 * 2.7)
    (pair,) = [p for p in poles if p["conjugate_pair"]]
    assert pair["pole"]["re"] == pytest.approx(-3.3 * mu / 2, rel=1e-12)
    assert pair["omega_n"] == pytest.approx(math.sqrt(1234.5 * mu), rel=1e-12)
    code, out, _ = run(capsys, "analyze", str(path))
    assert "e-1" not in out.split("Transfer function")[0]
    assert out.count("∞ (free mode)") == 2


def test_simulate_table_prints_round_off_as_zero():
    from eomgen.cli.numeric import _at_precision

    # 6 significant digits of 0.15 m: anything below 5e-7 * 0.15 m prints as 0
    assert _at_precision([3.6e-15, 0.15, -4.9e-7, 5.1e-7], 0.15) == [0.0, 0.15, 0.0, 5.1e-7]
    assert _at_precision([3.6e-15, 2.5e-12], 1.5e-6) == [0.0, 0.0]  # 1.50000e-06: unit 1e-11
    assert _at_precision([None, 0.0], 0.0) == [None, 0.0]


@pytest.mark.parametrize(
    "name", ["4.4_hoist", "4.9_car_suspension", "4.18_two_mass", "4.19_propeller_shaft"]
)
def test_numeric_commands_bind_before_eliminating_with_the_same_answer(name):
    # Two routes to the bound transfer function: eliminate symbolically then bind (the
    # library route), or bind then eliminate over the numbers (what analyze and bode do).
    import numpy as np

    import eomgen as eg
    from eomgen.cli.numeric import _bound_transfer
    from eomgen.numeric import bind

    system = eg.load(f"systems/{name}.toml")
    lin = eg.linearize(eg.derive(system).eom)
    vals = system.values()
    points = np.array([0.3 + 1.7j, -0.2 + 11j, 2.5 + 0.4j])
    driven = {w for w, _ in lin.rates}  # a velocity-driven position is not an input
    for u in (i.func.__name__ for i in lin.inputs if i not in driven):
        for y in [*lin.names, *system.outputs]:
            first = bind(eg.transfer(lin, u, y), vals).evaluate(points)
            second = _bound_transfer(lin, u, y, vals).evaluate(points)
            assert np.allclose(first, second, rtol=1e-9), (u, y)
