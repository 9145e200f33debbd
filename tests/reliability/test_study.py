"""The bad-input corpus, part 3: the study commands (sweep, montecarlo) with bad specifications.

Each case is run in-process by the `refused` harness (conftest.py): exit 2, one line
on stderr naming the option and the thing at fault, nothing on stdout, no file
changed, within the time budget. The cases are generated per option from the
classes {malformed, unknown name, empty range, negative / zero / fractional / huge
count, not a number, out of range}.
"""

from __future__ import annotations

import pytest

CAR = "{ws}/car.toml"  # the quarter car: m = 500 kg, k = 5e4 N/m, c = 2e3 N s/m
SWEEP = ["sweep", CAR, "--metric", "zeta"]
GOOD_VARY = ["--vary", "k=1e4:1e5:5"]
MC = ["montecarlo", CAR, "-n", "200"]
GOOD_TOL = ["--tol", "k=5%"]
GOOD_SPEC = ["--spec", "zeta=0.1..0.5"]

VARY = {
    "no equals": ("k1e4:1e5:5", "expected NAME=LO:HI:COUNT"),
    "two fields": ("k=1e4:1e5", "expected NAME=LO:HI:COUNT"),
    "five fields": ("k=1:2:3:4:5", "expected NAME=LO:HI:COUNT"),
    "empty field": ("k=1e4::5", "expected NAME=LO:HI:COUNT"),
    "bad name": ("2k=1:2:3", "expected NAME=LO:HI:COUNT"),
    "unknown parameter": ("kk=1:2:3", "no parameter 'kk'"),
    "empty range": ("k=1e5:1e5:10", "is empty"),
    "reversed range": ("k=1e5:1e4:10", "is empty"),
    "negative count": ("k=1e4:1e5:-3", "the count: expected a whole number >= 2"),
    "zero count": ("k=1e4:1e5:0", "the count: expected a whole number >= 2"),
    "one value": ("k=1e4:1e5:1", "the count: expected a whole number >= 2"),
    "fractional count": ("k=1e4:1e5:2.5", "the count: expected a whole number"),
    "text count": ("k=1e4:1e5:many", "the count: expected a whole number"),
    "nan count": ("k=1e4:1e5:nan", "the count: expected a whole number"),
    "huge count": ("k=1e4:1e5:1e12", "above the limit"),
    "text limit": ("k=abc:1e5:5", "unknown unit 'abc'"),
    "nan limit": ("k=nan:1e5:5", "not a finite number"),
    "inf limit": ("k=1e4:inf:5", "not a finite number"),
    "negative stiffness": ("k=-1e4:1e5:5", "must be positive"),
    "wrong unit": ("k=1 kg:2 kg:5", "does not fit"),
    "log from zero": ("c=0:1e4:5:log", "needs LO above 0"),
    "mass from zero": ("m=0:500:5", "must be positive"),
}


@pytest.mark.parametrize("kind", VARY)
def test_sweep_vary(refused, kind):
    value, needle = VARY[kind]
    line = refused([*SWEEP, "--vary", value], needle)
    assert "--vary" in line


def test_sweep_grid_too_large(refused):
    refused(
        [*SWEEP, "--vary", "k=1e4:1e5:20000", "--vary", "c=1e3:5e3:20000"],
        "--vary",
        "more than 1e+08 points",
    )


def test_sweep_same_parameter_twice(refused):
    refused([*SWEEP, *GOOD_VARY, "--vary", "k=1:2:3"], "--vary k", "varied twice")


def test_sweep_without_vary_or_metric(refused):
    refused([*SWEEP], "at least one --vary")
    refused(["sweep", CAR, *GOOD_VARY], "at least one --metric")


METRICS = {
    "unknown": ("damping", "damping"),
    "code": ("__import__('os')", "__import__"),
    "syntax": ("zeta+", "zeta+"),
    "unknown output": ("peak_gain[nosuch]", "nosuch"),
}


@pytest.mark.parametrize("kind", METRICS)
def test_sweep_metric(refused, kind):
    value, needle = METRICS[kind]
    refused(["sweep", CAR, *GOOD_VARY, "--metric", value], needle)


WHERE = {
    "no operator": ("zeta", "expected NAME>NUMBER"),
    "equals": ("zeta=0.3", "expected NAME>NUMBER"),
    "no number": ("zeta>", "expected NAME>NUMBER"),
    "text number": ("zeta>abc", "expected NAME>NUMBER"),
    "nan": ("zeta>nan", "not a finite number"),
    "two names": ("zeta>omega_n", "expected NAME>NUMBER"),
    "unknown name": ("damping>0.3", "damping"),
}


@pytest.mark.parametrize("kind", WHERE)
def test_sweep_where(refused, kind):
    value, needle = WHERE[kind]
    line = refused([*SWEEP, *GOOD_VARY, "--where", value], needle)
    if kind != "unknown name":
        assert "--where" in line


@pytest.mark.parametrize("ext", ["txt", "xlsx", "json"])
def test_sweep_data_format(refused, ext):
    refused([*SWEEP, *GOOD_VARY, "-o", f"{{ws}}/out.{ext}"], "-o", f"not '.{ext}'")


TOL = {
    "no percent": ("k=5", "expected NAME=PCT%"),
    "no equals": ("k5%", "expected NAME=PCT%"),
    "bad name": ("1k=5%", "expected NAME=PCT%"),
    "text": ("k=abc%", "above 0 % and below 100 %"),
    "zero": ("k=0%", "above 0 % and below 100 %"),
    "negative": ("k=-5%", "above 0 % and below 100 %"),
    "hundred": ("k=100%", "above 0 % and below 100 %"),
    "nan": ("k=nan%", "above 0 % and below 100 %"),
    "unknown parameter": ("kk=5%", "no parameter 'kk'"),
}


@pytest.mark.parametrize("kind", TOL)
def test_montecarlo_tol(refused, kind):
    value, needle = TOL[kind]
    line = refused([*MC, "--tol", value, *GOOD_SPEC], needle)
    assert "--tol" in line


SPEC = {
    "no equals": ("zeta0.3..0.7", "expected METRIC=LO..HI"),
    "no dots": ("zeta=0.3-0.7", "expected METRIC=LO..HI"),
    "no limit": ("zeta=..", "at least one limit"),
    "empty range": ("zeta=0.7..0.3", "is empty"),
    "equal limits": ("zeta=0.5..0.5", "is empty"),
    "text limit": ("zeta=low..0.7", "not a finite number"),
    "inf limit": ("zeta=0.3..inf", "not a finite number"),
}


@pytest.mark.parametrize("kind", SPEC)
def test_montecarlo_spec(refused, kind):
    value, needle = SPEC[kind]
    line = refused([*MC, *GOOD_TOL, "--spec", value], needle)
    assert "--spec" in line


def test_montecarlo_unknown_metric(refused):
    refused([*MC, *GOOD_TOL, "--spec", "damping=0.3..0.7"], "damping")


COUNTS = {
    "negative": "-5",
    "zero": "0",
    "fractional": "2.5",
    "text": "many",
    "nan": "nan",
    "inf": "inf",
}


@pytest.mark.parametrize("kind", COUNTS)
def test_montecarlo_count(refused, kind):
    refused(
        ["montecarlo", CAR, "-n", COUNTS[kind], *GOOD_TOL, *GOOD_SPEC],
        "-n",
        "expected a whole number >= 1",
    )


def test_montecarlo_huge_count(refused):
    refused(["montecarlo", CAR, "-n", "1e12", *GOOD_TOL, *GOOD_SPEC], "-n", "above the limit")


@pytest.mark.parametrize("seed", ["-1", "abc", "1.5", "nan"])
def test_montecarlo_seed(refused, seed):
    refused([*MC, *GOOD_TOL, *GOOD_SPEC, "--seed", seed], "--seed", "whole number >= 0")


def test_montecarlo_repeated_and_missing(refused):
    refused([*MC, *GOOD_TOL, *GOOD_TOL, *GOOD_SPEC], "--tol k", "given twice")
    refused([*MC, *GOOD_TOL, *GOOD_SPEC, *GOOD_SPEC], "--spec zeta", "given twice")
    refused([*MC, *GOOD_SPEC], "at least one --tol")
    refused([*MC, *GOOD_TOL], "at least one --spec")
    refused([*MC, *GOOD_TOL, *GOOD_SPEC, "--method", "lhs"], "--method", "invalid choice")


@pytest.mark.parametrize("chunk", ["0", "-1", "abc", "2.5", "1e12"])
@pytest.mark.parametrize("command", ["sweep", "montecarlo"])
def test_chunk(refused, command, chunk):
    argv = [*SWEEP, *GOOD_VARY] if command == "sweep" else [*MC, *GOOD_TOL, *GOOD_SPEC]
    refused([*argv, "--chunk", chunk], "--chunk")


@pytest.mark.parametrize("command", ["sweep", "montecarlo"])
def test_engine(refused, command):
    argv = [*SWEEP, *GOOD_VARY] if command == "sweep" else [*MC, *GOOD_TOL, *GOOD_SPEC]
    refused([*argv, "--engine", "spark"], "--engine", "invalid choice")
