"""The eomgen command line: every command through main([...]), formats, -o, errors.

Numbers are hand-computed: the quarter car of tests/data has m = 500 kg,
c = 2000 N s/m, k = 5e4 N/m, so its poles are -c/2m ± j sqrt(k/m - (c/2m)^2)
= -2 ± 9.797959j and its DC gain is 1/k = 2e-5 m/N.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from eomgen.cli import main
from eomgen.cli.common import apply_settings
from eomgen.model.declare import load

DATA = Path(__file__).resolve().parent / "data"
CAR = str(DATA / "quarter_car.toml")
ROOT = Path(__file__).resolve().parents[1]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(code, err, *needles):
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("eomgen: ")
    assert "Traceback" not in err
    for n in needles:
        assert n in lines[0]


@pytest.mark.parametrize("command", [[], ["derive"], ["tf"], ["list"]])
def test_help(capsys, command):
    code, out, _ = run(capsys, *command, "--help")
    assert code == 0
    assert out.startswith("usage: eomgen")
    if command:
        assert "--format" in out
        assert "-o OUT, --output-file OUT" in out


def test_no_command_is_a_usage_error(capsys):
    code, _, err = run(capsys)
    assert_one_line_error(code, err, "required: COMMAND", "eomgen --help")


def test_help_imports_no_engine():
    code = (
        "import sys; from eomgen.cli import build_parser; build_parser(); "
        "print(sorted(m for m in ('sympy', 'numpy', 'matplotlib', 'control', 'pint', "
        "'scipy.optimize') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_derive_latex_default(capsys):
    code, out, err = run(capsys, "derive", CAR)
    assert code == 0, err
    assert r"\begin{align*}" in out
    assert r"\ddot{z}" in out
    assert "The Newton and Lagrange derivations agree." in out
    assert r"\documentclass" not in out


def test_derive_standalone_and_methods(capsys):
    code, out, _ = run(capsys, "derive", CAR, "--method", "lagrange", "--standalone")
    assert code == 0
    assert out.startswith(r"\documentclass")
    assert "Lagrange" in out
    assert "Newton" not in out


def test_derive_standalone_needs_latex(capsys):
    code, _, err = run(capsys, "derive", CAR, "--standalone", "--format", "markdown")
    assert_one_line_error(code, err, "--standalone")


@pytest.mark.parametrize("fmt", ["markdown", "text"])
def test_derive_other_formats(capsys, fmt):
    code, out, _ = run(capsys, "derive", CAR, "--format", fmt)
    assert code == 0
    assert ("z''" if fmt == "text" else r"\ddot{z}") in out


@pytest.mark.parametrize("flag", [["--format", "json"], ["--json"]])
def test_derive_json_parses(capsys, flag):
    code, out, _ = run(capsys, "derive", CAR, *flag)
    assert code == 0
    data = json.loads(out)
    assert data["type"] == "report"
    assert data["agree"] is True
    assert data["order"] == 2


def test_tf_numeric_poles_and_dc_gain(capsys):
    code, out, _ = run(capsys, "tf", CAR, "--input", "F", "--output", "z", "--json")
    assert code == 0
    (tf,) = json.loads(out)["transfer_functions"]
    poles = sorted(
        (complex(p["re"], p["im"]) for p in tf["numeric"]["poles"]), key=lambda z: z.imag
    )
    expected = [complex(-2, -9.797958971), complex(-2, 9.797958971)]
    assert all(abs(p - q) < 1e-6 for p, q in zip(poles, expected, strict=True))
    assert tf["numeric"]["dc_gain"]["re"] == pytest.approx(2e-5)
    assert tf["order"] == 2


def test_tf_text_and_set(capsys):
    code, out, _ = run(capsys, "tf", CAR)
    assert code == 0
    assert "Poles: -2 ± 9.79796j" in out
    assert "DC gain: 1/k" in out
    # c = 4000: -c/2m = -4, sqrt(100 - 16) = 9.16515
    code, out, _ = run(capsys, "tf", CAR, "--set", "c=4 kN*s/m")
    assert code == 0
    assert "-4 ± 9.16515j" in out


def test_tf_without_values_is_symbolic(capsys):
    code, out, _ = run(capsys, "tf", str(ROOT / "systems" / "sdof.toml"), "--format", "markdown")
    assert code == 0
    assert r"\frac{1}{m s^{2} + c s + k}" in out
    assert "no value" in out


def test_set_converts_to_si_for_the_role():
    car = apply_settings(load(CAR), ["k=18000 lbf/in", "m=2500 lbf"])
    assert car.parameter("k").value == pytest.approx(18000 * 4.4482216152605 / 0.0254)
    assert car.parameter("m").value == pytest.approx(2500 * 4.4482216152605 / 9.80665)
    assert car.parameter("k").given == "18000 lbf/in"


@pytest.mark.parametrize(
    ("setting", "needle"),
    [("k", "NAME=VALUE"), ("zz=3", "no parameter 'zz'"), ("k=3 kg", "does not fit a stiffness")],
)
def test_bad_set(capsys, setting, needle):
    code, _, err = run(capsys, "tf", CAR, "--set", setting)
    assert_one_line_error(code, err, needle, "quarter_car.toml")


def test_units_us(capsys):
    code, out, _ = run(capsys, "derive", CAR, "--format", "text", "--units", "US")
    assert code == 0
    # 5e4 N/m * 0.0254 m/in / 4.44822 N/lbf = 285.507 lbf/in
    assert "285.507 lbf/in" in out
    assert "US value" in out


def test_tf_unknown_input_names_the_file(capsys):
    code, _, err = run(capsys, "tf", CAR, "--input", "G")
    assert_one_line_error(code, err, "quarter_car.toml", "no input 'G'")


def test_list(capsys):
    code, out, _ = run(capsys, "list", str(ROOT / "systems"))
    assert code == 0
    for path in (ROOT / "systems").glob("*.toml"):
        assert path.name in out
    code, out, _ = run(capsys, "list", str(ROOT / "systems"), "--json")
    entries = json.loads(out)
    assert {"file", "name", "source", "description"} <= set(entries[0])


def test_list_reports_bad_files_and_bad_dirs(capsys):
    code, out, err = run(capsys, "list", str(DATA))
    assert code == 2
    assert "Quarter car" in out
    assert "malformed.toml" in err
    assert "Traceback" not in err
    code, _, err = run(capsys, "list", str(DATA / "nowhere"))
    assert_one_line_error(code, err, "not a directory")


def test_output_file_is_written_atomically(capsys, tmp_path):
    target = tmp_path / "car.tex"
    code, out, _ = run(capsys, "derive", CAR, "-o", str(target))
    assert code == 0
    assert out == ""
    _, direct, _ = run(capsys, "derive", CAR)
    assert target.read_text(encoding="utf-8") == direct
    assert sorted(os.listdir(tmp_path)) == ["car.tex"]  # no temporary file left behind
    target.write_text("old", encoding="utf-8")
    assert run(capsys, "derive", CAR, "--output-file", str(target))[0] == 0
    assert target.read_text(encoding="utf-8") == direct


def test_output_file_refuses_the_input(capsys, tmp_path):
    source = tmp_path / "car.toml"
    source.write_text(Path(CAR).read_text(encoding="utf-8"), encoding="utf-8")
    before = source.read_text(encoding="utf-8")
    code, _, err = run(capsys, "derive", str(source), "-o", str(source))
    assert_one_line_error(code, err, "refusing to overwrite the input file")
    assert source.read_text(encoding="utf-8") == before
    assert sorted(os.listdir(tmp_path)) == ["car.toml"]


def test_output_file_in_missing_directory(capsys, tmp_path):
    code, _, err = run(capsys, "derive", CAR, "-o", str(tmp_path / "no" / "x.tex"))
    assert_one_line_error(code, err, "-o", "does not exist")


@pytest.mark.parametrize(
    ("name", "needle"),
    [
        ("malformed.toml", "malformed TOML"),
        ("unknown_kind.toml", "unknown kind 'flux_capacitor'"),
        ("missing.toml", "cannot read the file"),
    ],
)
@pytest.mark.parametrize("command", ["derive", "tf"])
def test_bad_input_is_one_line(capsys, name, needle, command):
    code, out, err = run(capsys, command, str(DATA / name))
    assert out == ""
    assert_one_line_error(code, err, name, needle)


def test_python_dash_m(tmp_path):
    ok = subprocess.run(
        [sys.executable, "-m", "eomgen", "derive", CAR, "--format", "text"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=300,
        check=False,
    )
    assert ok.returncode == 0, ok.stderr
    assert "m*z'' + c*z' + k*z = F" in ok.stdout
    bad = subprocess.run(
        [sys.executable, "-m", "eomgen", "derive", str(DATA / "malformed.toml")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=300,
        check=False,
    )
    assert bad.returncode == 2
    assert bad.stdout == ""
    assert len(bad.stderr.strip().splitlines()) == 1
    assert "Traceback" not in bad.stderr
