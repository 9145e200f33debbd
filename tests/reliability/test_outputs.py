"""The bad-input corpus, part 3: output targets, and what writing promises when it succeeds.

Every output option of every command (-o, --csv, --plot) is aimed at a target
that must be refused: a missing folder, a directory, a read-only file, the input
file itself (directly or through a symbolic link), the --data file, the target
of another output, a named pipe nobody reads, a plot format matplotlib cannot
write, a disk that fails after the file was opened. The `refused` harness checks
exit 2, one line naming the option and the path as typed, and that no file
changed (no half-written file, no temporary file left behind).

Then what the writer promises on success: a symbolic link is followed (the link
stays a link), a device is written in place (it stays a device), an existing
file keeps its permissions, a pipe with a reader receives the data, all the
outputs of a command are written only once everything is computed.
"""

from __future__ import annotations

import errno
import os
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from eomgen.cli import files, main

CAR = "{ws}/car.toml"
SDOF = "{ws}/sdof.toml"
FIT = ["--data", "{ws}/step.csv", "--fit", "k", "--input", "F"]
# A command line per command that would succeed, and the output options it takes.
COMMANDS = {
    "derive": (["derive", CAR], ["-o"]),
    "tf": (["tf", CAR], ["-o"]),
    "analyze": (["analyze", CAR], ["-o"]),
    "step": (["step", CAR], ["-o", "--csv", "--plot"]),
    "bode": (["bode", CAR], ["-o", "--plot"]),
    "simulate": (["simulate", CAR, "--t-final", "0.5"], ["-o", "--csv", "--plot"]),
    "identify": (["identify", SDOF, *FIT], ["-o", "--plot"]),
    "list": (["list", "{ws}/systems"], ["-o"]),
    "check": (["check", CAR, "--eom", "m*z'' + c*z' + k*z = F"], ["-o"]),
    "sweep": (["sweep", CAR, "--vary", "k=1e4:1e5:5", "--metric", "zeta"], ["-o", "--plot"]),
    "montecarlo": (
        ["montecarlo", CAR, "--tol", "k=5%", "--spec", "zeta=0.1..0.5", "-n", "100"],
        ["-o", "--csv"],
    ),
}
EXT = {"-o": "tex", "--csv": "csv", "--plot": "png"}
TARGETS = {  # a target for an option (EXT is its extension) and what the message says
    "missing folder": ("{ws}/no/such/out.{ext}", "does not exist"),
    "directory": ("{ws}/folder.{ext}", "is a directory"),
    "read-only": ("{ws}/readonly.{ext}", "read-only"),
    "the system file": ("{ws}/car.toml", "input file"),
    "a link to the system file": ("{ws}/link-to-car.toml", "input file"),
    "a pipe nobody reads": ("{ws}/pipe", "no program is reading"),
    "empty name": ("", "expected a file name"),
    "link loop": ("{ws}/loop-a.toml", "loop-a.toml"),
}


def _cases():
    for command, (argv, options) in COMMANDS.items():
        for option in options:
            for kind, (target, needle) in TARGETS.items():
                if command == "identify" and "system file" in kind:
                    target = target.replace("car.toml", "sdof.toml")
                if kind in ("the system file", "a link to the system file") and command == "list":
                    continue  # list reads a folder, not a system file
                if kind == "a pipe nobody reads" and option == "--plot":
                    needle = "no extension"  # its name is refused first
                yield pytest.param(
                    argv,
                    option,
                    target.replace("{ext}", EXT[option]),
                    needle,
                    id=f"{command}{option}-{kind}",
                )


@pytest.mark.parametrize(("argv", "option", "target", "needle"), list(_cases()))
def test_refused_target(refused, argv, option, target, needle):
    line = refused([*argv, option, target], needle)
    assert line.startswith(f"eomgen: {option} {target or repr('')}:")  # the path as typed


@pytest.mark.parametrize("option", ["-o", "--plot"])
def test_identify_output_onto_the_data(refused, option):
    target = "{ws}/step.csv"
    refused(["identify", SDOF, *FIT, option, target], option)


@pytest.mark.parametrize(
    ("first", "second"), [("-o", "--csv"), ("-o", "--plot"), ("--csv", "--plot")]
)
@pytest.mark.parametrize("command", ["step", "simulate"])
def test_two_outputs_one_file(refused, command, first, second):
    target = "{ws}/same.png" if "--plot" in (first, second) else "{ws}/same.csv"
    refused([command, CAR, first, target, second, target], "writes the same file")


@pytest.mark.parametrize("ext", ["xyz", "txt", "tex", "PNG2"])
@pytest.mark.parametrize("command", ["step", "bode", "simulate"])
def test_unknown_plot_format(refused, command, ext):
    refused([command, CAR, "--plot", f"{{ws}}/out.{ext}"], "--plot", "unknown figure format")


@pytest.mark.parametrize("command", ["step", "bode", "simulate"])
def test_plot_without_extension(refused, command):
    refused([command, CAR, "--plot", "{ws}/out"], "--plot", "no extension")


BAD_RUNS = {  # bad input that is found after loading, with an existing CSV that must survive
    "bad output": ["--output", "nosuch"],
    "bad initial": ["--initial", "nosuch=1"],
    "bad t-final": ["--t-final=-1"],
}


@pytest.mark.parametrize("kind", BAD_RUNS)
@pytest.mark.parametrize("option", ["--csv", "-o", "--plot"])
def test_failure_keeps_existing_output(refused, kind, option):
    target = {"--csv": "{ws}/old.csv", "-o": "{ws}/old.tex", "--plot": "{ws}/readonly.png"}
    if option == "--plot":  # a plot target that exists must be writable: use a new name
        target["--plot"] = "{ws}/never.png"
    refused(["simulate", CAR, option, target[option], *BAD_RUNS[kind]], "")


def _disk_full(*args, **kwargs):
    raise OSError(errno.ENOSPC, "No space left on device")


@pytest.mark.parametrize("stage", ["replace", "fsync", "chmod"])
@pytest.mark.parametrize(
    ("argv", "option", "target"),
    [
        (["derive", CAR], "-o", "{ws}/old.tex"),
        (["step", CAR], "--csv", "{ws}/old.csv"),
        (["step", CAR], "--plot", "{ws}/new.png"),
        (["simulate", CAR, "--t-final", "0.5"], "--csv", "{ws}/new.csv"),
    ],
)
def test_failure_after_opening(refused, monkeypatch, stage, argv, option, target):
    monkeypatch.setattr(files.os, stage, _disk_full)
    line = refused([*argv, option, target], "No space left on device")
    assert line.startswith(f"eomgen: {option} {target}: cannot write")  # not the temporary file


# -- what succeeds --------------------------------------------------------------------------


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_output_through_a_link_writes_the_target(capsys, workspace, tmp_path):
    real = tmp_path / "real.tex"
    real.write_text("old\n")
    link = tmp_path / "link.tex"
    link.symlink_to(real)
    code, _, err = run(capsys, "derive", str(workspace / "car.toml"), "-o", str(link))
    assert code == 0, err
    assert link.is_symlink()
    assert os.readlink(link) == str(real)
    assert r"\ddot{z}" in real.read_text()


def test_dangling_link_creates_its_target(capsys, workspace, tmp_path):
    link = tmp_path / "link.csv"
    link.symlink_to(tmp_path / "made.csv")
    code, _, err = run(capsys, "step", str(workspace / "car.toml"), "--csv", str(link))
    assert code == 0, err
    assert link.is_symlink()
    assert (tmp_path / "made.csv").read_text().startswith("t,z")


@pytest.mark.parametrize("option", ["-o", "--csv"])
def test_dev_null_stays_a_device(capsys, workspace, option):
    before = os.stat("/dev/null")
    code, _, err = run(capsys, "step", str(workspace / "car.toml"), option, "/dev/null")
    assert code == 0, err
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode)
    assert after.st_rdev == before.st_rdev


def test_existing_file_keeps_its_permissions(capsys, workspace, tmp_path):
    out = tmp_path / "out.tex"
    out.write_text("old\n")
    os.chmod(out, 0o640)
    assert run(capsys, "tf", str(workspace / "car.toml"), "-o", str(out))[0] == 0
    assert stat.S_IMODE(out.stat().st_mode) == 0o640
    assert "old" not in out.read_text()
    assert [p.name for p in tmp_path.iterdir()] == ["out.tex"]  # no temporary file left


def test_pipe_with_a_reader_gets_the_data(capsys, workspace, tmp_path):
    pipe = tmp_path / "pipe"
    os.mkfifo(pipe)
    received = []

    def read():
        with open(pipe, "rb") as f:
            received.append(f.read())

    reader = threading.Thread(target=read)
    reader.start()
    try:
        for _ in range(200):  # wait until the reader has opened the pipe
            code, _, err = run(capsys, "step", str(workspace / "car.toml"), "--csv", str(pipe))
            if code == 0 or "no program is reading" not in err:
                break
            threading.Event().wait(0.01)
    finally:
        if reader.is_alive() and not received:
            with open(pipe, "wb"):
                pass  # release the reader if the command never wrote
        reader.join(10)
    assert code == 0, err
    assert received
    assert received[0].startswith(b"t,z")
    assert stat.S_ISFIFO(pipe.stat().st_mode)


def test_all_outputs_written_together(capsys, workspace, tmp_path):
    csv, png, tex = tmp_path / "a.csv", tmp_path / "a.png", tmp_path / "a.tex"
    code, _out, err = run(
        capsys, "step", str(workspace / "car.toml"), "--csv", str(csv), "--plot", str(png)
    )
    assert code == 0, err
    assert csv.read_text().startswith("t,z")
    assert png.read_bytes()[:4] == b"\x89PNG"
    code, _, err = run(
        capsys,
        "bode",
        str(workspace / "car.toml"),
        "-o",
        str(tex),
        "--plot",
        str(tmp_path / "b.svg"),
    )
    assert code == 0, err
    assert (tmp_path / "b.svg").read_bytes().lstrip().startswith(b"<?xml")
    assert tex.exists()


def test_byte_order_marks_are_accepted(capsys, workspace, tmp_path):
    toml = tmp_path / "bom.toml"
    toml.write_bytes(b"\xef\xbb\xbf" + (workspace / "sdof.toml").read_bytes())
    csv = tmp_path / "bom.csv"
    csv.write_bytes(b"\xef\xbb\xbf" + (workspace / "step.csv").read_bytes())
    code, out, err = run(
        capsys,
        "identify",
        str(toml),
        "--data",
        str(csv),
        "--fit",
        "m,c,k",
        "--input",
        "F",
        "--json",
    )
    assert code == 0, err
    import json

    fitted = json.loads(out)["parameters"]
    # the data were made with m = 2 kg, c = 0.8 N*s/m, k = 50 N/m (tests/data/identify)
    assert fitted["k"]["value"] == pytest.approx(50, rel=0.05)
    assert fitted["m"]["value"] == pytest.approx(2, rel=0.05)


def test_size_limit_is_configurable(capsys, workspace, monkeypatch):
    monkeypatch.setenv("EOMGEN_MAX_INPUT_SIZE", "1M")
    assert run(capsys, "tf", str(workspace / "car.toml"))[0] == 0
    monkeypatch.setenv("EOMGEN_MAX_INPUT_SIZE", "500")
    code, _, err = run(capsys, "tf", str(workspace / "car.toml"))
    assert code == 2
    assert "too large" in err


def test_an_internal_error_is_one_line_with_exit_3(capsys, workspace, monkeypatch):
    import eomgen.present

    def broken(*args, **kwargs):
        raise KeyError("a bug")

    monkeypatch.setattr(eomgen.present, "transfer_report", broken)
    code, out, err = run(capsys, "tf", str(workspace / "car.toml"))
    assert code == 3
    assert out == ""
    assert len(err.splitlines()) == 1
    assert "internal error KeyError" in err
    assert "EOMGEN_DEBUG" in err


def test_a_hard_relation_stops_within_its_budget(capsys, monkeypatch):
    # sympy cannot solve this system of three equations (cos and sin of the unknowns);
    # the solve budget stops it and names what was being solved.
    monkeypatch.setenv("EOMGEN_SOLVE_SECONDS", "1")
    data = Path(__file__).resolve().parents[1] / "data" / "identify" / "sdof.toml"
    code, _, err = run(
        capsys,
        "identify",
        str(data),
        "--observe",
        "zeta=0.2",
        "--observe",
        "omega_n=3",
        "--solve",
        "m,k,c",
        "--relation",
        "c = cos(k) + k**5*sin(m)",
    )
    assert code == 2
    assert len(err.splitlines()) == 1
    assert "too large to finish in time" in err
    assert "c, k, m" in err


ROOT = Path(__file__).resolve().parents[2]


def _cli(*argv, **env):
    return subprocess.run(
        [sys.executable, "-m", "eomgen", *argv],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT), **env},
    )


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["derive", "/dev/zero"], "a character device"),
        (["derive", "tests/data/quarter_car.toml", "--bogus"], "unrecognized arguments"),
        (["step", "tests/data/quarter_car.toml", "--t-final", "nan"], "--t-final"),
    ],
)
def test_subprocess_one_line_exit_2(argv, needle):
    done = _cli(*argv)
    assert done.returncode == 2
    assert done.stdout == ""
    assert len(done.stderr.splitlines()) == 1
    assert needle in done.stderr


@pytest.mark.slow  # a fresh interpreter imports sympy (a few seconds)
def test_subprocess_output_to_dev_stdout():
    done = _cli("tf", "tests/data/quarter_car.toml", "-o", "/dev/stdout")
    assert done.returncode == 0, done.stderr
    assert "z" in done.stdout
    assert done.stderr == ""
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


@pytest.mark.slow  # a fresh interpreter imports sympy (a few seconds)
def test_no_progress_lines_into_a_pipe():
    done = _cli("tf", "tests/data/quarter_car.toml")
    assert done.returncode == 0
    assert done.stderr == ""


def test_progress_lines_on_long_work(capsys, monkeypatch):
    import time

    from eomgen.cli import progress

    monkeypatch.setattr(progress, "FIRST", 0.01)
    monkeypatch.setattr(progress, "EVERY", 0.01)
    with progress.Heartbeat("derive chain.toml", enabled=True) as beat:
        progress.stage("deriving the equations")
        time.sleep(0.2)
    err = capsys.readouterr().err
    assert beat.lines >= 2
    assert "eomgen: derive chain.toml: deriving the equations (0 s)" in err
