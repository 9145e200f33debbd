"""Execute every example: scripts with Python, notebooks in a fresh kernel (nbclient).

A notebook whose cells fail does not land. Saved outputs must be cleared so the
repository holds what the notebook *does*, not a stale copy of what it once did.

Each notebook runs with its own folder (``examples/``) as the working
directory, as Jupyter opens it, and one runs from a copy outside the
repository, so no notebook may read a file relative to the repository root
(they load problems with ``eg.problem("4.9")``). The kernel imports this
checkout's ``eomgen`` (``PYTHONPATH``), as the tests do.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
NOTEBOOKS = sorted(EXAMPLES.glob("*.ipynb"))
SCRIPTS = sorted(EXAMPLES.glob("*.py"))


@pytest.mark.slow
@pytest.mark.parametrize("path", SCRIPTS, ids=[p.name for p in SCRIPTS])
def test_script_runs(path: Path, tmp_path: Path) -> None:
    paths = [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])]
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": os.pathsep.join(paths)}
    out = subprocess.run(
        [sys.executable, str(path)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr[-3000:]


def _execute(path: Path, cwd: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert not cell.get("outputs"), f"{path.name}: saved outputs must be cleared"
    monkeypatch.setenv("MPLBACKEND", "Agg")
    paths = [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])]
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(paths))
    client = nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(cwd)}}
    )
    client.execute()


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_executes_from_its_folder(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _execute(path, path.parent, monkeypatch)


@pytest.mark.slow
def test_notebook_executes_from_a_copy_outside_the_repository(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # 4.9 loads its problem, calls the CLI in a subprocess and plots
    copy = tmp_path / "4.9_car_suspension.ipynb"
    shutil.copy(EXAMPLES / copy.name, copy)
    _execute(copy, tmp_path, monkeypatch)


@pytest.mark.slow
def test_jupyter_nbconvert_executes_a_notebook_in_examples(tmp_path: Path) -> None:
    # what a user types: `jupyter nbconvert --execute` from examples/ (not the repository root)
    pytest.importorskip("nbconvert")
    paths = [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])]
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": os.pathsep.join(paths)}
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "nbconvert",
            "--to",
            "notebook",
            "--execute",
            "4.4_hoist.ipynb",
            "--output-dir",
            str(tmp_path),
        ],
        cwd=EXAMPLES,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    assert (tmp_path / "4.4_hoist.ipynb").is_file()
