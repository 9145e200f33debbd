"""The harness of the bad-input corpus: a workspace of files, and `refused`, which runs one case.

`refused(argv, *needles)` runs ``eomgen.cli.main(argv)`` in-process and asserts
the promise of docs/cli.md for bad input: exit code 2, nothing on standard
output, exactly one line on standard error that starts with ``eomgen: ``,
contains every needle (the thing at fault: the option, the file, the element,
the parameter), has no traceback, that no file of the workspace changed (nor
its mode, nor a link, nor a device), and that it took less than BUDGET seconds
of wall time (a budget against hangs, not a benchmark).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import stat
import time
from pathlib import Path

import pytest

from eomgen.cli import main

DATA = Path(__file__).resolve().parents[1] / "data"
#: Seconds one bad-input case may take (a hang would take for ever).
BUDGET = 20.0


def snapshot(root: Path) -> dict[str, tuple]:
    """Every entry under root: its type, mode and content (regular files) or target (links)."""
    out: dict[str, tuple] = {}
    for folder, dirs, names in os.walk(root, followlinks=False):
        for name in dirs + names:
            p = os.path.join(folder, name)
            info = os.lstat(p)
            kind = stat.S_IFMT(info.st_mode)
            if stat.S_ISREG(info.st_mode):
                with open(p, "rb") as f:
                    content = hashlib.sha256(f.read()).hexdigest()
            elif stat.S_ISLNK(info.st_mode):
                content = os.readlink(p)
            else:
                content = ""
            out[os.path.relpath(p, root)] = (kind, stat.S_IMODE(info.st_mode), content)
    devnull = os.stat("/dev/null")
    out["/dev/null"] = (stat.S_ISCHR(devnull.st_mode), devnull.st_rdev)
    return out


@pytest.fixture(scope="session")
def workspace(tmp_path_factory) -> Path:
    """System files, data and awkward output targets, shared by every case (never changed)."""
    ws = tmp_path_factory.mktemp("corpus")
    shutil.copy(DATA / "quarter_car.toml", ws / "car.toml")
    shutil.copy(DATA / "identify" / "sdof.toml", ws / "sdof.toml")
    shutil.copy(DATA / "identify" / "sdof_step.csv", ws / "step.csv")
    (ws / "old.csv").write_text("t,x\n0,1\n")
    (ws / "old.tex").write_text("old\n")
    (ws / "readonly.tex").write_text("keep me\n")
    os.chmod(ws / "readonly.tex", 0o444)
    (ws / "readonly.csv").write_text("keep me\n")
    os.chmod(ws / "readonly.csv", 0o444)
    (ws / "readonly.png").write_bytes(b"keep me")
    os.chmod(ws / "readonly.png", 0o444)
    (ws / "folder.tex").mkdir()
    (ws / "folder.csv").mkdir()
    (ws / "folder.png").mkdir()
    (ws / "locked").mkdir()
    os.chmod(ws / "locked", 0o555)
    os.symlink("car.toml", ws / "link-to-car.toml")
    os.symlink("sdof.toml", ws / "link-to-sdof.toml")
    os.symlink("loop-b.toml", ws / "loop-a.toml")
    os.symlink("loop-a.toml", ws / "loop-b.toml")
    os.mkfifo(ws / "pipe")
    (ws / "systems").mkdir()
    shutil.copy(DATA / "quarter_car.toml", ws / "systems" / "car.toml")
    return ws


@pytest.fixture
def refused(workspace, capsys):
    """Run one bad-input case and check every promise about it; return the error line."""

    def run(argv: list[str], *needles: str) -> str:
        argv = [a.replace("{ws}", str(workspace)) for a in argv]
        needles = tuple(n.replace("{ws}", str(workspace)) for n in needles)
        before = snapshot(workspace)
        start = time.monotonic()
        code = main(argv)
        elapsed = time.monotonic() - start
        out, err = capsys.readouterr()
        assert elapsed < BUDGET, f"{argv}: {elapsed:.1f} s"
        assert code == 2, (code, err)
        assert out == "", out
        lines = err.splitlines()
        assert len(lines) == 1, err
        line = lines[0]
        assert line.startswith("eomgen: "), line
        assert "Traceback" not in err
        for needle in needles:
            assert needle in line, f"{needle!r} not in {line!r}"
        assert snapshot(workspace) == before, f"{argv} changed a file"
        return line.replace(str(workspace), "{ws}")

    return run
