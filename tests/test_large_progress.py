"""A large analyze names its stages on stderr while it runs (eomgen.cli.progress)."""

from __future__ import annotations

from pathlib import Path

import pytest

from eomgen.cli import main, progress


def _chain_file(path: Path, n: int) -> Path:
    lines = [f'[system]\nname = "chain"\noutputs = ["x{n}"]\n\n[parameters]']
    for i in range(1, n + 1):
        lines.append(
            f'm{i} = "{1 + 0.1 * (i % 3)} kg"\nk{i} = "{900 + 10 * i} N/m"\nc{i} = "2 N*s/m"'
        )
    for i in range(1, n + 1):
        prev = "ground" if i == 1 else f"x{i - 1}"
        lines += [
            f'[[elements]]\nkind = "mass"\nname = "m{i}"\nat = "x{i}"',
            f'[[elements]]\nkind = "spring"\nname = "k{i}"\nbetween = ["{prev}", "x{i}"]',
            f'[[elements]]\nkind = "damper"\nname = "c{i}"\nbetween = ["{prev}", "x{i}"]',
        ]
    lines.append(f'[[elements]]\nkind = "force"\nname = "F"\nat = "x{n}"')
    path.write_text("\n".join(lines) + "\n")
    return path


def test_analyze_of_a_chain_shows_its_stages(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(progress, "FIRST", 0.0)
    monkeypatch.setattr(progress, "EVERY", 0.01)
    monkeypatch.setenv("EOMGEN_PROGRESS", "1")
    announced: list[str] = []
    shown = progress.stage

    def stage(text: str) -> None:  # what analyze announces, whatever the heartbeat samples
        announced.append(text)
        shown(text)

    monkeypatch.setattr(progress, "stage", stage)
    assert main(["analyze", str(_chain_file(tmp_path / "chain.toml", 10))]) == 0
    captured = capsys.readouterr()
    assert "Poles of the system" in captured.out
    assert "eomgen: analyze" in captured.err  # the heartbeat ran (its samples depend on timing)
    expected = ["deriving and linearizing", "binding the linear model", "finding the poles"]
    assert [a for a in announced if a in expected] == expected  # each once, in this order
    assert "the transfer function x10/F" in announced


def test_no_progress_when_stderr_is_not_a_terminal(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(progress, "FIRST", 0.0)
    monkeypatch.delenv("EOMGEN_PROGRESS", raising=False)
    assert main(["analyze", str(_chain_file(tmp_path / "chain.toml", 3))]) == 0
    assert capsys.readouterr().err == ""
