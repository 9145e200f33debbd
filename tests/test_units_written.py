"""Units are written one way per medium (docs/cli.md, "How units are written").

Data keep the parser's spelling (``N*s/m``, ``m/s^2``); terminal text, plots and HTML
write a centred dot and superscripts (``N·s/m``, ``m/s²``); LaTeX dots its products too.
The expected strings are written out here by hand.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from eomgen.model.units import to_si, unit_text
from eomgen.present.html import unit_html
from eomgen.present.latex import unit_latex

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    ("data", "text", "latex"),
    [
        ("N*s/m", "N·s/m", r"\mathrm{N}{\cdot}\mathrm{s}/\mathrm{m}"),
        ("kg*m^2", "kg·m²", r"\mathrm{kg}{\cdot}\mathrm{m}^{2}"),
        ("m/s^2", "m/s²", r"\mathrm{m}/\mathrm{s}^{2}"),
        ("N*m*s/rad", "N·m·s/rad", r"\mathrm{N}{\cdot}\mathrm{m}{\cdot}\mathrm{s}/\mathrm{rad}"),
        ("rad/s", "rad/s", r"\mathrm{rad}/\mathrm{s}"),
    ],
)
def test_one_spelling_per_medium(data: str, text: str, latex: str) -> None:
    assert unit_text(data) == text
    assert unit_html(data) == text  # HTML: the same text, escaped (nothing to escape here)
    assert unit_latex(data) == latex
    assert to_si(f"1 {data}", "any").unit  # the data spelling is what the parser reads


def _cli(*args: str) -> str:
    run = subprocess.run(
        [sys.executable, "-m", "eomgen", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    return run.stdout


def test_terminal_tables_write_the_dot_and_json_keeps_the_data_spelling() -> None:
    # flywheel_brake: T_k = mu_k N r = 0.3 * 500 * 0.15 = 22.5 N m
    args = ("simulate", "flywheel_brake", "--initial", "velocity(theta)=30", "--t-final", "3")
    text = _cli(*args)
    assert "-22.5 N·m" in text
    assert "N*m" not in text
    data = json.loads(_cli(*args, "--json"))
    (brake,) = [o for o in data["outputs"] if o["output"] == "force(brake)"]
    assert brake["unit"] == "N*m"
    assert brake["minimum"] == pytest.approx(-22.5, rel=1e-12)
