"""The problem library: system files shipped as package data, found from any folder.

The expected orders and files are written out here (the folder listing of
the repository's ``systems/``), not taken from the code under test.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import eomgen as eg
from eomgen.cli import main
from eomgen.errors import DeclarationError
from eomgen.library import natural_key, problem_path, problems, problems_folder

ROOT = Path(__file__).resolve().parents[1]
FILES = sorted(p.stem for p in (ROOT / "systems").glob("*.toml"))


def test_systems_is_the_package_folder():
    # the repository's systems/ is the package data, so old paths keep working
    assert (ROOT / "systems").resolve() == problems_folder().resolve()
    assert (ROOT / "eomgen" / "problems").resolve() == problems_folder().resolve()
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert "problems/*.toml" in config["tool"]["setuptools"]["package-data"]["eomgen"]


def test_problems_are_every_file_in_natural_order():
    keys = problems()
    assert sorted(keys) == FILES
    # numbers by value: 4.1 < 4.2 < ... < 4.9 < 4.10 < ... < 4.19, then the named ones
    numbers = [k.partition("_")[0] for k in keys if k[0].isdigit()]
    as_pairs = [tuple(int(x) for x in n.split(".")) for n in numbers]
    assert as_pairs == sorted(as_pairs)
    assert keys.index("4.9_car_suspension") < keys.index("4.10_disk_drive")
    assert keys[-1] == "sdof"
    assert sorted(["x10", "x9", "x1"], key=natural_key) == ["x1", "x9", "x10"]


def test_problem_by_number_key_and_file_name():
    by_file = eg.load(ROOT / "systems" / "4.4_hoist.toml")
    for key in ("4.4", "4.4_hoist", "4.4_hoist.toml"):
        system = eg.problem(key)
        assert system.name == by_file.name
        assert system.elements == by_file.elements
        assert system.parameters == by_file.parameters
    assert eg.problem("4.4_hoist_direct").name.endswith("drums driven directly")
    assert eg.problems("4.2") == ["4.2_bungee_jump1", "4.2_bungee_jump2"]


@pytest.mark.parametrize(
    ("key", "needles"),
    [
        ("4.5", ("problem 4.5", "4.5_suspension_after", "4.5_suspension_before")),
        ("4.13", ("4.13_rotational", "4.13_translational")),
        ("7.1", ("7.1", "no such problem")),
    ],
)
def test_ambiguous_or_unknown_problem_is_a_declaration_error(key, needles):
    with pytest.raises(DeclarationError) as info:
        problem_path(key)
    for n in needles:
        assert n in str(info.value)


def test_cli_reads_a_problem_number_from_any_folder(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["tf", "4.9", "--format", "json"]) == 0
    from_number = json.loads(capsys.readouterr().out)
    assert main(["tf", str(ROOT / "systems" / "4.9_car_suspension.toml"), "--format", "json"]) == 0
    from_path = json.loads(capsys.readouterr().out)
    assert from_number == from_path
    assert main(["derive", "4.5"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "4.5_suspension_before" in err
    # a path that does not exist is still reported as an unreadable file
    assert main(["derive", "nowhere/4.4"]) == 2
    assert "cannot read the file" in capsys.readouterr().err


def test_list_from_any_folder_fits_80_columns_without_sympy(tmp_path):
    code = (
        "import sys\n"
        "from eomgen.cli import main\n"
        "status = main(['list'])\n"
        "assert 'sympy' not in sys.modules, 'eomgen list imported sympy'\n"
        "sys.exit(status)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT), "COLUMNS": "80"}
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert max(len(x) for x in lines) <= 80
    firsts = [x.split()[0] for x in lines[2:] if x and not x.startswith(" ")]
    assert firsts == sorted(FILES, key=natural_key)
    assert firsts.index("4.2_bungee_jump1") < firsts.index("4.10_disk_drive")


def test_list_json_of_the_library(capsys):
    assert main(["list", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [d["key"] for d in data] == sorted(FILES, key=natural_key)
    assert {"key", "file", "name", "source", "description"} <= set(data[0])
    assert all(Path(d["file"]).is_file() for d in data)


def test_dir_lists_public_names_only():
    names = dir(eg)
    assert "problem" in names
    assert "derive" in names
    assert all(not n.startswith("_") or n == "__version__" for n in names)
    assert "importlib" not in names
    assert "TYPE_CHECKING" not in names


def test_method_and_output_by_name():
    car = eg.problem("4.9")
    by_name = eg.derive(car, method="newton")
    assert by_name.method == "Newton"
    assert by_name.eom.equivalent(eg.derive(car, method=eg.newton).eom)
    lin = eg.linearize(by_name.eom)
    assert eg.transfer(lin, input="F", output="z").expr == eg.transfer(lin, "F", "z").expr
    with pytest.raises(eg.ModelError, match="unknown method 'euler'"):
        eg.derive(car, method="euler")
