"""Every system file's standalone derivation compiles with pdflatex.

Skipped when pdflatex is not installed, except on CI (the environment variable
``CI`` is set), where a missing pdflatex is a failure: CI installs it.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from eomgen.model.declare import load
from eomgen.present import report, to_latex

SYSTEMS = sorted((Path(__file__).resolve().parents[2] / "systems").glob("*.toml"))


@pytest.fixture(scope="module")
def pdflatex() -> str:
    exe = shutil.which("pdflatex")
    if exe is None:
        if os.environ.get("CI"):
            pytest.fail("pdflatex is not installed, but CI must compile the derivations")
        pytest.skip("pdflatex is not installed")
    return exe


def test_there_are_system_files():
    assert SYSTEMS, "no systems/*.toml found"


@pytest.mark.parametrize("path", SYSTEMS, ids=[p.stem for p in SYSTEMS])
def test_standalone_derivation_compiles(path, pdflatex, tmp_path):
    tex = to_latex(report(load(path)), standalone=True)
    (tmp_path / "doc.tex").write_text(tex, encoding="utf-8")
    run = subprocess.run(
        [pdflatex, "-halt-on-error", "-interaction=nonstopmode", "doc.tex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    log = run.stdout[-3000:]
    assert run.returncode == 0, f"pdflatex failed on {path.name}:\n{log}"
    assert (tmp_path / "doc.pdf").stat().st_size > 1000
    text = (tmp_path / "doc.log").read_text(errors="replace")
    wide = [float(w) for w in re.findall(r"Overfull \\hbox \(([\d.]+)pt too wide\)", text)]
    assert max(wide, default=0) < 20, f"{path.name}: a line sticks {max(wide)}pt into the margin"
