"""The bad-input corpus, part 1: every flag of every command with bad values.

Each case is run in-process by the `refused` harness (conftest.py): exit 2, one
line on stderr naming the flag or value at fault, nothing on stdout, no file
changed, within the time budget. Values are generated per flag from the
classes {missing, wrong type, negative, zero, NaN, inf, huge, wrong unit}
wherever the class is bad for that flag (a negative step amplitude is not).
"""

from __future__ import annotations

import pytest

CAR = "{ws}/car.toml"
SDOF = "{ws}/sdof.toml"
COMMANDS_WITH_SET = ["derive", "tf", "analyze", "step", "bode", "simulate", "identify", "check"]
FIT = ["identify", SDOF, "--data", "{ws}/step.csv", "--fit", "k", "--input", "F"]
EXTRA = {  # identify needs one of --data/--observe, check an answer
    "identify": ["--observe", "zeta=0.5"],
    "check": ["--eom", "m*z'' + c*z' + k*z = F"],
}

# --set on a mass, a stiffness and a damping of the quarter car (all must be positive).
SET_VALUES = {
    "missing": ("", "expected NAME=VALUE"),
    "wrong type": ("abc", "unknown unit 'abc'"),
    "negative": ("-3", "must be positive"),
    "zero": ("0", "must be positive"),
    "nan": ("nan", "not a finite number"),
    "inf": ("inf", "not a finite number"),
    "huge": ("1e400", "not a finite number"),
    "tiny": ("1e-300", "outside the range"),
    "large": ("1e300", "outside the range"),
    "wrong unit": ("3 s", "does not fit"),
}
SET_UNITS = {"m": "kg", "k": "N/m", "c": "N*s/m"}


def _set_cases():
    for command in COMMANDS_WITH_SET:
        for name in SET_UNITS:
            for kind, (value, needle) in SET_VALUES.items():
                if kind == "zero" and name != "m":
                    continue  # --set c=0 neglects the damper (test_set_zero_neglects)
                text = f"{name}={value}" if value else name
                yield pytest.param(command, text, needle, id=f"{command}-set-{name}-{kind}")


@pytest.mark.parametrize(("command", "setting", "needle"), list(_set_cases()))
def test_set(refused, command, setting, needle):
    line = refused([command, CAR, "--set", setting, *EXTRA.get(command, [])], needle)
    assert "--set" in line


def test_set_zero_neglects_a_damper_not_a_mass(capsys, workspace):
    from eomgen.cli import main

    car = str(workspace / "car.toml")
    assert main(["analyze", car, "--set", "c=0", "--json"]) == 0
    import json

    poles = json.loads(capsys.readouterr().out)["poles"]
    # undamped: s = ±j sqrt(k/m) = ±j sqrt(5e4/500) = ±10j
    assert poles[0]["pole"]["re"] == pytest.approx(0, abs=1e-9)
    assert poles[0]["omega_n"] == pytest.approx(10)
    assert main(["analyze", car, "--set", "m=0"]) == 2
    assert "massless" in capsys.readouterr().err


@pytest.mark.parametrize("command", COMMANDS_WITH_SET)
def test_set_unknown_parameter(refused, command):
    refused([command, CAR, "--set", "mass=3", *EXTRA.get(command, [])], "no parameter 'mass'")


@pytest.mark.parametrize("command", COMMANDS_WITH_SET)
def test_set_without_value(refused, command):
    refused([command, CAR, "--set"], "--set", "expected one argument")


TIMES = {
    "wrong type": "abc",
    "negative": "-1",
    "zero": "0",
    "nan": "nan",
    "inf": "inf",
    "-inf": "-inf",
    "huge": "1e400",
    "too long": "1e12",
    "wrong unit": "3 kg",
}


@pytest.mark.parametrize("command", ["step", "simulate"])
@pytest.mark.parametrize("kind", TIMES)
def test_t_final(refused, command, kind):
    refused([command, CAR, f"--t-final={TIMES[kind]}"], "--t-final", repr(TIMES[kind]))


@pytest.mark.parametrize("command", ["step", "simulate"])
def test_t_final_missing(refused, command):
    refused([command, CAR, "--t-final"], "--t-final", "expected one argument")


AMPLITUDES = {
    "wrong type": ("abc", "unknown unit"),
    "nan": ("nan", "not a finite number"),
    "inf": ("inf", "not a finite number"),
    "huge": ("1e400", "not a finite number"),
    "large": ("1e300", "outside the range"),
    "wrong unit": ("3 kg", "does not fit a force"),
    "empty": ("", "cannot read"),
}


@pytest.mark.parametrize("kind", AMPLITUDES)
def test_step_amplitude(refused, kind):
    value, needle = AMPLITUDES[kind]
    refused(["step", CAR, "--amplitude", value], "--amplitude", needle)


INITIAL = {
    "no value": ("z", "expected NAME=VALUE"),
    "wrong type": ("z=abc", "unknown unit"),
    "nan": ("z=nan", "not a finite number"),
    "inf": ("z=inf", "not a finite number"),
    "huge": ("z=1e400", "not a finite number"),
    "large": ("z=1e300", "outside the range"),
    "wrong unit": ("z=3 kg", "does not fit a length"),
    "wrong unit velocity": ("velocity(z)=3 m", "does not fit a velocity"),
}


@pytest.mark.parametrize("kind", INITIAL)
def test_simulate_initial(refused, kind):
    value, needle = INITIAL[kind]
    refused(["simulate", CAR, "--initial", value], "--initial", needle)


INPUTS = {
    "no value": ("F", "expected NAME=VALUE"),
    "wrong type": ("F=abc", "unknown unit"),
    "nan": ("F=nan", "not a finite number"),
    "inf": ("F=inf", "not a finite number"),
    "huge": ("F=1e400", "not a finite number"),
    "wrong unit": ("F=3 kg", "does not fit a force"),
    "piecewise text": ("F=0:abc,1:0", "unknown unit 'abc'"),
    "piecewise nan": ("F=0:nan,1:0", "not a finite number"),
    "piecewise time text": ("F=x:1", "the time 'x'"),
    "piecewise time nan": ("F=nan:1", "the time 'nan'"),
    "piecewise time inf": ("F=0:1,inf:0", "the time 'inf'"),
    "piecewise time negative": ("F=-1:1", "the time '-1'"),
    "piecewise order": ("F=0:1,2:0,1:5", "times must increase"),
    "piecewise pair": ("F=0:1,2", "TIME:VALUE"),
}


@pytest.mark.parametrize("kind", INPUTS)
def test_simulate_input(refused, kind):
    value, needle = INPUTS[kind]
    refused(["simulate", CAR, "--input", value], "--input", needle)


ABOUT = {
    "no value": ("F", "expected NAME=VALUE"),
    "wrong type": ("F=abc", "unknown unit"),
    "nan": ("F=nan", "not a finite number"),
    "inf": ("F=inf", "not a finite number"),
    "wrong unit": ("F=3 kg", "does not fit a force"),
}


@pytest.mark.parametrize("command", ["analyze", "step", "bode"])
@pytest.mark.parametrize("kind", ABOUT)
def test_about(refused, command, kind):
    value, needle = ABOUT[kind]
    refused([command, CAR, "--about", value], "--about", needle)


OUTPUTS = {
    "unknown": ("nosuch", "'nosuch'"),
    "inf factor": ("inf*z", "inf*z"),
    "huge factor": ("1e400*z", "not a finite number"),
    "large factor": ("1e300*z", "outside the range"),
    "syntax": ("z+", "z+"),
    "unknown element": ("force(nosuch)", "nosuch"),
    "code": ("__import__('os')", "__import__"),
}


@pytest.mark.parametrize("command", ["tf", "analyze", "step", "bode", "simulate"])
@pytest.mark.parametrize("kind", OUTPUTS)
def test_output(refused, command, kind):
    value, needle = OUTPUTS[kind]
    refused([command, CAR, "--output", value], needle)


@pytest.mark.parametrize("command", ["tf", "analyze", "step", "bode"])
def test_unknown_input(refused, command):
    refused([command, CAR, "--input", "nosuch"], "no input 'nosuch'")


@pytest.mark.parametrize("command", ["tf", "analyze", "step", "bode", "simulate"])
def test_input_without_value(refused, command):
    refused([command, CAR, "--input"], "--input", "expected one argument")


ALL = ["derive", "tf", "analyze", "step", "bode", "simulate", "identify", "list", "check"]


@pytest.mark.parametrize("command", ALL)
def test_unknown_flag(refused, command):
    refused([command, CAR, "--bogus"], f"{command}: unrecognized arguments: --bogus")


@pytest.mark.parametrize("command", ALL)
def test_unknown_format(refused, command):
    refused([command, CAR, "--format", "xml"], "--format", "invalid choice: 'xml'")


@pytest.mark.parametrize("command", [c for c in ALL if c != "list"])
def test_unknown_unit_system(refused, command):
    refused([command, CAR, "--units", "metric"], "--units", "invalid choice: 'metric'")


@pytest.mark.parametrize("command", [c for c in ALL if c != "list"])
def test_missing_file_argument(refused, command):
    refused([command], "required: FILE")


def test_no_command(refused):
    refused([], "required: COMMAND")


def test_unknown_command(refused):
    refused(["drive", CAR], "invalid choice: 'drive'")


def test_derive_method(refused):
    refused(["derive", CAR, "--method", "hamilton"], "--method", "invalid choice")


def test_derive_standalone_needs_latex(refused):
    refused(["derive", CAR, "--standalone", "--format", "text"], "--standalone")


def test_bode_without_input(refused, workspace):
    free = workspace / "free.toml"
    if not free.exists():
        text = (workspace / "car.toml").read_text()
        free.write_text(text.split('[[elements]]\nkind = "force"')[0])
    refused(["bode", str(free)], "no input")


OBSERVE = {
    "no value": ("zeta", "expected NAME=VALUE"),
    "wrong type": ("zeta=abc", "zeta"),
    "nan": ("zeta=nan", "not a finite number"),
    "inf": ("zeta=inf", "not a finite number"),
    "negative period": ("half_period=-1 s", "half_period"),
    "zero period": ("half_period=0 s", "half_period"),
    "wrong unit": ("half_period=3 kg", "does not fit a time"),
    "unknown": ("colour=red", "colour"),
}


@pytest.mark.parametrize("kind", OBSERVE)
def test_identify_observe(refused, kind):
    value, needle = OBSERVE[kind]
    refused(["identify", SDOF, "--observe", value], needle)


KNOWN = {
    "no value": ("k", "expected NAME=VALUE"),
    "wrong type": ("k=abc", "k"),
    "nan": ("k=nan", "not a finite number"),
    "inf": ("k=inf", "not a finite number"),
    "unknown": ("spring=3", "spring"),
}


@pytest.mark.parametrize("kind", KNOWN)
def test_identify_known(refused, kind):
    value, needle = KNOWN[kind]
    refused(
        ["identify", SDOF, "--observe", "zeta=0.2", "--observe", "omega_n=3", "--known", value],
        needle,
    )


STEP = {
    "wrong type": ("abc", "--step"),
    "nan": ("nan", "not a finite number"),
    "inf": ("inf", "not a finite number"),
}


@pytest.mark.parametrize("kind", STEP)
def test_identify_step(refused, kind):
    refused(
        [*FIT, "--step", STEP[kind][0]],
        STEP[kind][1],
    )


def test_identify_needs_data_or_observe(refused):
    refused(["identify", SDOF], "--data", "--observe")


def test_identify_fit_unknown_parameter(refused):
    refused(["identify", SDOF, "--data", "{ws}/step.csv", "--fit", "q", "--input", "F"], "'q'")


def test_identify_fit_missing(refused):
    refused(["identify", SDOF, "--data", "{ws}/step.csv", "--input", "F"], "--fit")


def test_identify_unknown_time_column(refused):
    refused(
        [*FIT, "--time", "when"],
        "step.csv",
        "no column 'when'",
    )


ANSWERS = {
    "none": ([], "exactly one of"),
    "two kinds": (["--eom", "m*z'' = F", "--tf", "Z(s)/F(s) = 1/(m*s^2)"], "exactly one of"),
    "code": (["--eom", "__import__('os')"], "unknown function '__import__'"),
    "attribute": (["--eom", "m.__class__ = F"], "answer"),
    "bad mck": (["--mck", "Q=1"], "--mck"),
    "batch and eom": (["--batch", "{ws}/step.csv", "--eom", "m*z'' = F"], "--batch"),
}


@pytest.mark.parametrize("kind", ANSWERS)
def test_check_answers(refused, kind):
    extra, needle = ANSWERS[kind]
    refused(["check", CAR, *extra], needle)


BATCHES = {
    "device": ("/dev/zero", "character device"),
    "directory": ("{ws}/folder.csv", "directory"),
    "pipe": ("{ws}/pipe", "named pipe"),
    "missing": ("{ws}/nosuch.csv", "No such file"),
    "no answer column": ("{ws}/step.csv", "no 'answer' column"),
}


@pytest.mark.parametrize("kind", BATCHES)
def test_check_batch(refused, kind):
    path, needle = BATCHES[kind]
    refused(["check", CAR, "--batch", path], needle)


def test_check_output_onto_the_batch(refused):
    refused(["check", CAR, "--batch", "{ws}/step.csv", "-o", "{ws}/step.csv"], "--batch")
