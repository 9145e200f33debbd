"""eomgen sweep and eomgen montecarlo through eomgen.cli.main, against hand numbers.

The 4.9 suspension: m = 500 kg, k = 5e4 N/m, c = 2e3 N·s/m; ζ = c/(2√(km)),
ωn = √(k/m). The numbers expected below are worked from these formulas here.
"""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from eomgen.cli import main

ROOT = Path(__file__).resolve().parents[1]
CAR = str(ROOT / "systems" / "4.9_car_suspension.toml")
M = 500.0


def run(capsys, *argv):
    code = main([*argv])
    out, err = capsys.readouterr()
    return code, out, err


def zeta(k, c, m=M):
    return c / (2 * math.sqrt(k * m))


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def test_sweep_grid_to_csv_is_the_closed_form(capsys, tmp_path):
    out = tmp_path / "sweep.csv"
    code, text, err = run(
        capsys,
        "sweep",
        CAR,
        "--vary",
        "k=1e4:1e5:7",
        "--vary",
        "c=500:5000:5",
        "--metric",
        "zeta",
        "--metric",
        "omega_n",
        "-o",
        str(out),
    )
    assert code == 0, err
    assert "35 points" in text
    header, table = read_csv(out)
    assert header == ["k [N/m]", "c [N*s/m]", "zeta_1 [1]", "omega_n_1 [rad/s]"]
    assert len(table) == 35
    k, c = table[:, 0], table[:, 1]
    assert sorted(set(k)) == pytest.approx(np.linspace(1e4, 1e5, 7).tolist())
    np.testing.assert_allclose(table[:, 2], c / (2 * np.sqrt(k * M)), rtol=1e-12)
    np.testing.assert_allclose(table[:, 3], np.sqrt(k / M), rtol=1e-12)


def test_sweep_where_keeps_the_points_meeting_it(capsys, tmp_path):
    out = tmp_path / "spec.csv"
    code, text, err = run(
        capsys,
        "sweep",
        CAR,
        "--vary",
        "k=1e4:1e5:11",
        "--vary",
        "c=500:5000:11",
        "--metric",
        "zeta",
        "--where",
        "0.3<=zeta<=0.7",
        "-o",
        str(out),
    )
    assert code == 0, err
    ks, cs = np.meshgrid(np.linspace(1e4, 1e5, 11), np.linspace(500, 5000, 11), indexing="ij")
    z = cs / (2 * np.sqrt(ks * M))
    expected = int(((z >= 0.3) & (z <= 0.7)).sum())
    assert f"{expected} of 121 points" in text
    _, table = read_csv(out)
    assert len(table) == expected
    assert ((table[:, 2] >= 0.3) & (table[:, 2] <= 0.7)).all()


def test_sweep_log_spacing_units_json_and_a_where_metric_not_asked(capsys):
    code, text, err = run(
        capsys,
        "sweep",
        CAR,
        "--vary",
        "k=10 kN/m:100 kN/m:3:log",
        "--metric",
        "zeta",
        "--where",
        "settling_time_2pct<3",
        "--json",
    )
    assert code == 0, err
    data = json.loads(text)
    assert data["varied"]["k"] == {"count": 3, "from": 1e4, "to": 1e5, "unit": "N/m"}
    assert set(data["metrics"]) == {"zeta", "settling_time_2pct"}
    assert data["metrics"]["zeta"]["max"] == pytest.approx(zeta(1e4, 2e3))
    assert data["where"]["points"] <= 3


def test_sweep_plot_is_a_png(capsys, tmp_path):
    png = tmp_path / "map.png"
    code, _, err = run(
        capsys,
        "sweep",
        CAR,
        "--vary",
        "k=1e4:1e5:30",
        "--vary",
        "c=500:5000:30",
        "--metric",
        "zeta",
        "--where",
        "zeta>0.3",
        "--plot",
        str(png),
    )
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_sweep_netcdf_keeps_the_grid_and_marks_the_where(capsys, tmp_path):
    xr = pytest.importorskip("xarray")
    out = tmp_path / "sweep.nc"
    code, _, err = run(
        capsys,
        "sweep",
        CAR,
        "--vary",
        "k=1e4:1e5:4",
        "--vary",
        "c=500:5000:3",
        "--metric",
        "zeta",
        "--where",
        "zeta>0.3",
        "-o",
        str(out),
    )
    assert code == 0, err
    with xr.open_dataset(out) as ds:
        assert ds["zeta"].dims == ("k", "c", "mode")
        z = ds["c"].values[None, :] / (2 * np.sqrt(ds["k"].values[:, None] * M))
        np.testing.assert_allclose(ds["zeta"].values[..., 0], z, rtol=1e-12)
        assert (ds["where"].values == (z > 0.3)).all()


def test_montecarlo_yield_is_the_length_ratio(capsys, tmp_path):
    # c uniform on 2000 ± 50 %: [1000, 3000]; ζ = c/1e4 in [0.15, 0.25] <=> c in [1500, 2500]: 1/2
    samples = tmp_path / "samples.csv"
    code, text, err = run(
        capsys,
        "montecarlo",
        CAR,
        "--tol",
        "c=50%",
        "--spec",
        "zeta=0.15..0.25",
        "-n",
        "2e4",
        "--seed",
        "3",
        "--json",
        "--csv",
        str(samples),
    )
    assert code == 0, err
    data = json.loads(text)
    assert data["n"] == 20000
    assert data["interval"][0] <= 0.5 <= data["interval"][1]
    assert data["failures"]["zeta < 0.15"] / 2e4 == pytest.approx(0.25, abs=0.015)
    header, table = read_csv(samples)
    assert header == ["c [N*s/m]", "zeta_1 [1]", "passed"]
    assert table[:, 0].min() >= 1000
    assert table[:, 0].max() <= 3000
    np.testing.assert_allclose(table[:, 1], table[:, 0] / 1e4, rtol=1e-12)
    assert (table[:, 2] == ((table[:, 1] >= 0.15) & (table[:, 1] <= 0.25))).all()
    assert table[:, 2].sum() == data["passed"]


def test_montecarlo_normal_law_same_seed_same_text(capsys):
    argv = [
        "montecarlo",
        CAR,
        "--tol",
        "k=10%",
        "--tol",
        "c=10%",
        "--spec",
        "zeta=0.19..0.21",
        "-n",
        "4096",
        "--seed",
        "9",
        "--law",
        "normal",
        "--method",
        "sobol",
    ]
    code, first, err = run(capsys, *argv)
    assert code == 0, err
    _, again, _ = run(capsys, *argv)
    assert first == again
    assert "normal, 3σ = the band" in first
    assert "--seed 9 repeats this run" in first
    ranking = first.split("Influence on failures")[1].splitlines()
    assert ranking[2].split()[0] == "c"  # ζ ∝ c k^-1/2: c matters twice as much


def test_montecarlo_in_a_subprocess_one_line_error():
    proc = subprocess.run(
        [sys.executable, "-m", "eomgen", "montecarlo", CAR, "--tol", "k=5", "--spec", "zeta=0..1"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.strip() == "eomgen: --tol 'k=5': expected NAME=PCT% (e.g. k=5%)"


def test_sweep_progress_bar_and_the_dask_engine_give_the_same_file(capsys, tmp_path, monkeypatch):
    pytest.importorskip("dask")
    pytest.importorskip("tqdm")
    files = {}
    for engine in ("numpy", "dask"):
        out = tmp_path / f"{engine}.csv"
        monkeypatch.setenv("EOMGEN_PROGRESS", "1")
        code, _, err = run(
            capsys,
            "sweep",
            CAR,
            "--vary",
            "k=1e4:1e5:20",
            "--vary",
            "c=500:5000:20",
            "--metric",
            "zeta",
            "--metric",
            "settling_time_2pct",
            "--engine",
            engine,
            "--chunk",
            "50",
            "-o",
            str(out),
        )
        assert code == 0, err
        assert "400/400" in err  # the tqdm bar reached the end
        files[engine] = out.read_bytes()
    assert files["numpy"] == files["dask"]


def test_montecarlo_chunks_do_not_change_the_answer(capsys):
    argv = [
        "montecarlo",
        CAR,
        "--tol",
        "c=20%",
        "--spec",
        "zeta=0.18..0.22",
        "-n",
        "3000",
        "--seed",
        "4",
        "--json",
    ]
    _, whole, _ = run(capsys, *argv)
    _, chunked, _ = run(capsys, *argv, "--chunk", "700")
    assert json.loads(whole) == json.loads(chunked)


def test_the_parser_names_the_engine_methods():
    from eomgen.cli import study
    from eomgen.study import montecarlo

    assert study.METHODS == montecarlo.METHODS


def test_the_heartbeat_keeps_quiet_while_a_bar_has_the_line(monkeypatch, capsys):
    import time

    from eomgen.cli import progress

    monkeypatch.setattr(progress, "FIRST", 0.01)
    monkeypatch.setattr(progress, "EVERY", 0.01)
    with progress.Heartbeat("sweep x", enabled=True) as beat:
        progress.stage("")
        time.sleep(0.2)
        quiet = beat.lines
        progress.stage("writing")
        time.sleep(0.2)
    assert quiet == 0
    assert beat.lines > 0
    assert "writing" in capsys.readouterr().err


def test_where_and_spec_take_a_metric_of_another_output(capsys):
    code, text, err = run(
        capsys,
        "sweep",
        str(ROOT / "systems" / "4.18_two_mass.toml"),
        "--vary",
        "b2=0.5:20:5",
        "--metric",
        "peak_gain[x2]",
        "--where",
        "peak_gain[x2 - x1] < 1e3",
        "--json",
    )
    assert code == 0, err
    assert json.loads(text)["where"]["points"] == 5
    four18 = str(ROOT / "systems" / "4.18_two_mass.toml")
    code, text, err = run(
        capsys,
        "montecarlo",
        four18,
        "--tol",
        "b2=50%",
        "--spec",
        "peak_gain[x2 - x1]=..1e3",
        "-n",
        "100",
        "--seed",
        "1",
        "--json",
    )
    assert code == 0, err
    assert json.loads(text)["yield"] == 1.0
