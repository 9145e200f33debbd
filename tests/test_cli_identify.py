"""``eomgen identify``: fits to CSV samples, classic observations, and one-line errors.

``tests/data/identify/sdof_step.csv`` was made with scipy.signal.lsim from
m = 2 kg, c = 0.8 N*s/m, k = 50 N/m, a 10 N step at t = 0.5 s and 1 mm of
Gaussian noise (numpy seed 42); ``sdof.toml`` declares values (1, 1, 30), which
the fits do not use as starting guesses (they start from the record).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from eomgen.cli import main

DATA = Path(__file__).parent / "data" / "identify"
SDOF, STEP = str(DATA / "sdof.toml"), str(DATA / "sdof_step.csv")
TRUE = {"m": 2.0, "c": 0.8, "k": 50.0}


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_fit_m_c_k_to_a_recorded_step(capsys):
    code, out, err = run(
        capsys,
        "identify",
        SDOF,
        "--data",
        STEP,
        "--input",
        "F",
        "--output",
        "x",
        "--fit",
        "m,c,k",
        "--json",
    )
    assert (code, err) == (0, "")
    result = json.loads(out)
    assert result["success"]
    for name, true in TRUE.items():
        p = result["parameters"][name]
        assert abs(p["value"] - true) < 3 * p["stderr"], name
    assert result["parameters"]["k"]["unit"] == "N/m"
    assert result["residual_rms"] == pytest.approx(1e-3, rel=0.15)


def test_fit_table_and_plot(capsys, tmp_path):
    png = tmp_path / "fit.png"
    code, out, _ = run(
        capsys,
        "identify",
        SDOF,
        "--data",
        STEP,
        "--input",
        "F",
        "--output",
        "x",
        "--fit",
        "m,c,k",
        "--plot",
        str(png),
    )
    assert code == 0
    assert "estimate" in out
    assert "std. error" in out
    assert "N·s/m" in out  # the unit as written for a terminal (docs/cli.md)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_fit_with_us_units(capsys):
    code, out, _ = run(
        capsys,
        "identify",
        SDOF,
        "--data",
        STEP,
        "--input",
        "F",
        "--output",
        "x",
        "--fit",
        "k",
        "--set",
        "m=2 kg",
        "--set",
        "c=0.8 N*s/m",
        "--units",
        "US",
    )
    assert code == 0
    assert "lbf/in" in out
    # 50 N/m = 50 * 0.0254 / 4.4482216152605 lbf/in
    assert f"{50 * 0.0254 / 4.4482216152605:.4f}"[:5] in out


def test_balloon_41_from_observations(capsys):
    code, out, err = run(
        capsys,
        "identify",
        str(DATA / "balloon.toml"),
        "--observe",
        "half_cycle_ratio=-0.2",
        "--observe",
        "half_period=1.5 s",
        "--known",
        "k=0.5 ozf/ft",
        "--json",
    )
    assert (code, err) == (0, "")
    values = {n: v["value"] for n, v in json.loads(out)["values"].items()}
    delta = math.log(5)
    zeta = delta / math.sqrt(math.pi**2 + delta**2)
    wn = (math.pi / 1.5) / math.sqrt(1 - zeta**2)
    k = 0.5 * (0.45359237 * 9.80665 / 16) / 0.3048
    assert values["zeta"] == pytest.approx(zeta)
    assert values["omega_n"] == pytest.approx(wn)
    assert values["k"] == pytest.approx(k)
    assert values["m"] == pytest.approx(k / wn**2)
    assert values["b"] == pytest.approx(2 * zeta * wn * k / wn**2)


def test_balloon_41_text_shows_the_steps(capsys):
    code, out, _ = run(
        capsys,
        "identify",
        str(DATA / "balloon.toml"),
        "--observe",
        "half_cycle_ratio=-0.2",
        "--observe",
        "half_period=1.5 s",
        "--known",
        "k=0.5 ozf/ft",
    )
    assert code == 0
    for title in ("Logarithmic decrement", "Damping ratio", "Standard form", "Element values"):
        assert title in out


def test_disk_410_uses_the_declared_inertia(capsys):
    code, out, _ = run(
        capsys, "identify", str(DATA / "disk.toml"), "--observe", "time_constant=0.5 s", "--json"
    )
    assert code == 0
    values = json.loads(out)["values"]
    assert values["b"]["value"] == pytest.approx(1e-3 / 0.5)  # b = J/tau
    assert values["J"]["from"] == "known"


def test_observations_alone_give_the_behaviour(capsys):
    code, out, _ = run(
        capsys, "identify", str(DATA / "balloon.toml"), "--observe", "cycle_ratio=0.04", "--json"
    )
    assert code == 0
    result = json.loads(out)
    assert "zeta" in result["values"]
    assert "2 equations for 4 unknowns (b, k, m, omega_n)" in result["problem"]


def test_frequency_response_csv(capsys, tmp_path):
    w = np.logspace(-1, 1, 60)
    H = 1 / (TRUE["m"] * (1j * w) ** 2 + TRUE["c"] * 1j * w + TRUE["k"])
    rng = np.random.default_rng(8)
    H = H * (1 + rng.normal(0, 0.01, w.size) + 1j * rng.normal(0, 0.01, w.size))
    path = tmp_path / "bode.csv"
    rows = "\n".join(f"{a},{abs(h)},{np.degrees(np.angle(h))}" for a, h in zip(w, H, strict=True))
    path.write_text("omega,x,x_phase\n" + rows + "\n")
    code, out, _ = run(
        capsys,
        "identify",
        SDOF,
        "--data",
        str(path),
        "--omega",
        "omega",
        "--input",
        "F",
        "--output",
        "x",
        "--fit",
        "m,c,k",
        "--json",
    )
    assert code == 0
    for name, true in TRUE.items():
        p = json.loads(out)["parameters"][name]
        assert abs(p["value"] - true) < 3 * p["stderr"], name


def test_free_decay_is_not_identifiable(capsys, tmp_path):
    t = np.linspace(0, 10, 501)
    wn, zeta = math.sqrt(25.0), 0.8 / (2 * math.sqrt(100.0))
    wd = wn * math.sqrt(1 - zeta**2)
    x = 0.1 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    x += np.random.default_rng(9).normal(0, 1e-3, t.size)
    path = tmp_path / "decay.csv"
    path.write_text("t,x\n" + "\n".join(f"{a},{b}" for a, b in zip(t, x, strict=True)) + "\n")
    code, out, err = run(
        capsys,
        "identify",
        SDOF,
        "--data",
        str(path),
        "--output",
        "x",
        "--fit",
        "m,c,k",
        "--x0",
        "x=0.1",
    )
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1
    assert "not identifiable from this data: m, c, k cannot be told apart" in err


@pytest.mark.parametrize(
    ("name", "words"),
    [
        ("missing_column.csv", "no column 'x' (columns: t, F)"),
        ("non_numeric.csv", "line 3, column 'x': 'oops' is not a number"),
        ("non_numeric_time.csv", "line 3, column 't': 'zero' is not a number"),
        (
            "non_monotonic.csv",
            "column 't': t must increase, but line 4 (0.1) does not come after line 3",
        ),
        ("nan.csv", "line 3, column 'x': 'nan' is not a finite number"),
        ("empty.csv", "no header line"),
        ("no_such_file.csv", "No such file or directory"),
    ],
)
def test_bad_csv_gives_one_line_and_exit_2(capsys, name, words):
    csv = str(DATA / name)
    code, out, err = run(
        capsys, "identify", SDOF, "--data", csv, "--input", "F", "--output", "x", "--fit", "m,c,k"
    )
    assert code == 2
    assert out == ""
    assert err.startswith("eomgen: ")
    assert err.count("\n") == 1
    assert csv in err
    assert words in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        ([], "give --data CSV"),
        (["--data", STEP, "--observe", "zeta=1"], "give --data CSV"),
        (["--data", STEP, "--input", "F"], "--data needs --fit"),
        (["--data", STEP, "--input", "F", "--fit", "q"], "cannot fit 'q'"),
        (["--observe", "zeta"], "--observe: expected NAME=VALUE"),
        (["--observe", "wobble=1"], "unknown observation 'wobble'"),
        (["--data", STEP, "--input", "F", "--fit", "k", "--x0", "y=1"], "x0: no state 'y'"),
    ],
)
def test_bad_arguments_give_one_line_and_exit_2(capsys, argv, words):
    code, out, err = run(capsys, "identify", SDOF, *argv)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1
    assert words in err
