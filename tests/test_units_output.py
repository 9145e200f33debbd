"""Units end to end: --units US in every table, every printed number with its unit.

Hand values (problem 4.5, after the blocks): K = 500 lbf/in, so the springs give
k = 2K = 1000 lbf/in; a step of 1000 lbf settles at 1000/1000 = 1 in; the
damping ratio is 1/sqrt(2), so the overshoot is exp(-pi zeta/sqrt(1-zeta^2)) =
exp(-pi) = 4.32139 % and the peak 1.0432139 in. The DC gain is 1/k = 0.001 in/lbf.
In SI, K = 500 * 4.4482216152605 N / 0.0254 m = 87563.4 N/m.
"""

from __future__ import annotations

import itertools
import math
import re

import pytest

from eomgen.cli import main

AFTER = "4.5_suspension_after"
NUMBER = re.compile(r"^[-+]?(\d+(\.\d*)?|\.\d+)(e[-+]?\d+)?$")
UNIT = re.compile(r"^(\[?[A-Za-z°%(1][A-Za-z0-9·*/^()%²³]*\]?)$")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    assert code == 0, err
    return out


def test_parameters_in_us_and_si_units(capsys):
    out = run(capsys, "derive", AFTER, "--format", "text", "--units", "US")
    row = next(x for x in out.splitlines() if x.startswith("K "))
    assert row.split()[-2:] == ["500", "lbf/in"]  # the US value column
    out = run(capsys, "derive", AFTER, "--format", "text")
    row = next(x for x in out.splitlines() if x.startswith("K "))
    value, unit = row.split()[-2:]
    assert unit == "N/m"  # not kg/s^2
    assert float(value) == pytest.approx(500 * 4.4482216152605 / 0.0254, rel=1e-5)


def test_step_in_us_units(capsys):
    out = run(capsys, "step", AFTER, "--amplitude", "1000 lbf", "--units", "US")
    assert out.splitlines()[0].startswith("Step of 1000 lbf in F")
    header, row = [x.split("  ") for x in out.splitlines()[3:5]]
    cells = dict(
        zip(
            [h.strip() for h in header if h.strip()],
            [c.strip() for c in row if c.strip()],
            strict=True,
        )
    )
    final, unit = cells["final"].split()
    assert unit == "in"
    assert float(final) == pytest.approx(1.0, rel=1e-5)
    peak, unit = cells["peak"].split()
    assert unit == "in"
    assert float(peak) == pytest.approx(1 + math.exp(-math.pi), rel=1e-5)
    assert float(cells["overshoot [%]"]) == pytest.approx(100 * math.exp(-math.pi), rel=1e-5)


def test_dc_gain_in_us_units(capsys):
    out = run(capsys, "analyze", AFTER, "--units", "US")
    assert re.search(r"\b0\.001 in/lbf\b", out)
    out = run(capsys, "tf", AFTER, "--units", "US", "--format", "text")
    assert "DC gain: 0.001 in/lbf." in out
    out = run(capsys, "tf", "4.9", "--format", "text")  # 1/k = 1/5e4 N/m
    assert "DC gain: 2e-05 m/N." in out


def _table_cells(text: str):
    """(header, cell) of every table cell of the CLI's text tables."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if not line.startswith("  ") or i + 1 >= len(lines) or not lines[i + 1].startswith("  "):
            continue
        if i > 0 and lines[i - 1].startswith("  "):
            continue  # not a header line
        starts = [m.start() for m in re.finditer(r"(?<=  )\S", line)] + [len(line) + 200]
        headers = [line[a:b].strip() for a, b in itertools.pairwise(starts)]
        for row in lines[i + 1 :]:
            if not row.startswith("  "):
                break
            for h, a, b in zip(headers, starts, starts[1:], strict=False):
                yield h, row[a:b].strip()


@pytest.mark.parametrize(
    "argv",
    [
        ("analyze", "4.9"),
        ("analyze", "4.18"),
        ("step", "4.9", "--input", "F"),
        ("step", AFTER, "--units", "US"),
        ("bode", "4.17"),
        ("bode", AFTER, "--units", "US"),
        ("simulate", "4.2_bungee_jump1", "--set", "c=0", "--t-final", "6", "--units", "US"),
    ],
)
def test_every_number_in_a_table_has_a_unit(capsys, argv):
    out = run(capsys, *argv)
    cells = list(_table_cells(out))
    assert cells
    for header, cell in cells:
        tokens = cell.replace("±", " ").replace(",", " ").split()
        for k, tok in enumerate(tokens):
            if not NUMBER.match(tok.rstrip("j")):
                continue
            declared = bool(re.search(r"\[.+\]|\(dimensionless\)|order", header))
            followed = k + 1 < len(tokens) and UNIT.match(tokens[k + 1])
            assert declared or followed, f"{argv}: {tok!r} in column {header!r} has no unit"


def test_every_number_of_the_tf_summary_has_a_unit(capsys):
    out = run(capsys, "tf", "4.18", "--format", "text")
    facts = " ".join(x for x in out.split("\n\n") if x.lstrip().startswith("Poles: -"))
    assert facts
    # each group of roots ends with 1/s, and the gain with its unit
    for group in re.findall(r"(?:Poles|Zeros): ([^.]*(?:\.\d+[^.]*)*)\.", facts):
        if group != "none":
            assert group.split()[-1] == "1/s", group
    for gain in re.findall(r"DC gain: (\S+) (\S+)\.", facts):
        assert gain[1] in ("m/N",), gain


def test_tf_gives_the_zeros_of_a_quadratic_numerator(capsys):
    import json

    # 4.18: X1/F = (m2 s^2 + b2 s + k2)/D(s), D quartic: the zeros are the roots of the
    # quadratic, -b2/(2 m2) ± sqrt(b2^2 - 4 k2 m2)/(2 m2); the quartic's poles are not given
    data = json.loads(run(capsys, "tf", "4.18", "--output", "x1", "--json"))
    (tf,) = data["transfer_functions"]
    assert tf["poles"] is None
    assert tf["zeros"] is not None
    assert len(tf["zeros"]) == 2
    assert "sqrt(" in tf["zeros"][0]["text"]
    assert "poles are given up to degree 2" in tf["roots_note"]
    assert "zeros are given" not in tf["roots_note"]
