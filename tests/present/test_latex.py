"""LaTeX, Markdown, text and JSON output: structure, escaping and hand-derived fragments.

The expected fragments are written by hand from the textbook equations
(a mass-spring-damper obeys m x'' + c x' + k x = F, its transfer function is
1/(m s^2 + c s + k)), not copied from eomgen's output.
"""

from __future__ import annotations

import json
import re

import pytest
import sympy as sp

import eomgen as eg
from eomgen.present import (
    escape_text,
    report,
    to_json,
    to_latex,
    to_markdown,
    to_text,
)
from eomgen.present.blocks import Row
from eomgen.present.latex import align_lines, number_latex, unit_latex

G = eg.GROUND


@pytest.fixture
def sdof() -> eg.System:
    return eg.System(
        "sdof",
        (
            eg.Mass("m", at="x"),
            eg.Spring("k", between=("x", G)),
            eg.Damper("c", between=("x", G)),
            eg.Force("F", at="x"),
        ),
        parameters=(
            eg.Parameter("m", description="mass of the cart", unit="kg", value=2.0, given="2 kg"),
        ),
    )


@pytest.fixture
def underscored() -> eg.System:
    """Names with underscores and a title with LaTeX specials."""
    return eg.System(
        "wheel_hop & 100% test",
        (
            eg.Mass("m_s", at="x_s"),
            eg.Spring("left_spring", between=("x_s", G), k="k_1"),
            eg.Damper("shock_absorber", between=("x_s", G), c="c_1"),
            eg.Force("F_in", at="x_s"),
        ),
        description="A #1 test of {escaping}: T_drum ~ 5 $ and a backslash \\.",
    )


@pytest.fixture
def two_mass() -> eg.System:
    return eg.System(
        "two",
        (
            eg.Mass("m1", at="x1"),
            eg.Mass("m2", at="x2"),
            eg.Spring("k1", between=(G, "x1")),
            eg.Spring("k2", between=("x1", "x2")),
            eg.Damper("b2", between=("x1", "x2")),
            eg.Force("F", at="x1"),
        ),
    )


def _balanced(tex: str, env: str) -> bool:
    depth = 0
    for m in re.finditer(rf"\\(begin|end)\{{{re.escape(env)}\}}", tex):
        depth += 1 if m.group(1) == "begin" else -1
        if depth not in (0, 1):  # never nested, never negative
            return False
    return depth == 0


def test_dot_notation_and_balanced_align(sdof):
    tex = to_latex(eg.derive(sdof, method=eg.newton))
    assert r"\dot{x}" in tex
    assert r"\ddot{x}" in tex
    assert tex.count(r"\begin{align*}") >= 2
    assert _balanced(tex, "align*")
    assert _balanced(tex, "itemize")
    assert "(t)" not in tex  # coordinates print without their argument


def test_eom_golden_fragment(sdof):
    # m x'' + c x' + k x = F, accelerations first, then velocities, then positions
    tex = to_latex(eg.derive(sdof).eom)
    assert r"m \ddot{x} + c \dot{x} + k x &= F" in tex


def test_fbd_forces_listed_along_positive_direction(sdof):
    tex = to_latex(eg.derive(sdof, method=eg.newton))
    # the spring and damper to ground push back: -k x and -c x'; the input pushes +F
    assert r"\item spring $k$: $- k x$" in tex
    assert r"\item damper $c$: $- c \dot{x}$" in tex
    assert r"\item input $F$: $F$" in tex
    assert r"\subsection{Free-body diagram of $x$}" in tex
    assert r"m \ddot{x} &=" in tex  # Newton's second law follows the list


def test_lagrange_equation_in_textbook_order(sdof):
    tex = to_latex(eg.derive(sdof, method=eg.lagrange))
    line = next(x for x in tex.splitlines() if "Q_{x}" in x and r"\frac{d}{dt}" in x)
    # d/dt(dT/dx') - dT/dx + dV/dx + dD/dx' = Q_x
    assert line.startswith(r"\frac{d}{dt}\left(\frac{\partial T}{\partial \dot{x}}\right) - ")
    assert line.index(r"\partial V") < line.index(r"\partial D")


def test_escaping_of_names_and_text(underscored):
    tex = to_latex(underscored, standalone=True)
    assert r"left\_spring" in tex
    assert r"shock\_absorber" in tex
    assert r"wheel\_hop \& 100\% test" in tex
    assert (
        r"A \#1 test of \{escaping\}: T\_drum \textasciitilde{} 5 \$ and a backslash \textbackslash{}."
        in tex
    )
    assert "$k_{1}$" in tex  # the stiffness parameter prints as math


def test_escape_text_unicode_and_dashes():
    assert escape_text("a_b") == r"a\_b"
    assert escape_text("θ ≤ 30°") == r"\ensuremath{\theta} \ensuremath{\leq} 30\ensuremath{^\circ}"
    assert escape_text("--set") == "-{}-set"
    assert escape_text("café") == "café"


def test_numbers_and_units():
    assert number_latex(1e-5) == r"10^{-5}"
    assert number_latex(0.001) == "0.001"
    assert number_latex(0.523599) == "0.523599"
    assert unit_latex("N*s/m") == r"\mathrm{N}{\cdot}\mathrm{s}/\mathrm{m}"  # docs/cli.md


def test_long_equation_is_broken_between_terms():
    xs = sp.symbols("a0:14")
    lhs = sp.Symbol("y")
    lines = align_lines(
        [Row(lhs, sp.Add(*[x * sp.Symbol(f"long_name_{i}") for i, x in enumerate(xs)]))]
    )
    assert len(lines) > 1
    assert lines[0].startswith("y &= ")
    assert all(x.startswith(r"&\quad + ") for x in lines[1:])


def test_system_table_and_elements(sdof):
    tex = to_latex(sdof)
    assert r"\begin{tabular}" in tex
    assert "mass of the cart" in tex
    assert r"$2$ $\mathrm{kg}$" in tex
    assert r"\item Spring $k$ between $x$ and ground" in tex


def test_linear_forms_are_bmatrix(two_mass):
    lin = eg.linearize(eg.derive(two_mass).eom)
    tex = to_latex(lin)
    assert r"\mathbf{K} &= \begin{bmatrix}" in tex
    # K of the chain ground-k1-m1-k2-m2, by hand: [[k1 + k2, -k2], [-k2, k2]]
    assert r"k_{1} + k_{2} & - k_{2}\\- k_{2} & k_{2}" in tex
    ss = eg.state_space(lin)
    assert r"\mathbf{A} &= \begin{bmatrix}" in to_latex(ss)


def test_transfer_function_golden(sdof):
    H = eg.transfer(eg.linearize(eg.derive(sdof).eom), "F", "x")
    tex = to_latex(H)
    assert r"\frac{1}{m s^{2} + c s + k}" in tex  # descending powers of s
    assert r"\frac{x{\left(s \right)}}{F{\left(s \right)}}" in tex


def test_report_sections_and_agreement(sdof):
    tex = to_latex(report(sdof), standalone=True)
    assert tex.startswith(r"\documentclass")
    assert tex.rstrip().endswith(r"\end{document}")
    for needed in (
        r"\usepackage{amsmath}",
        r"\usepackage{amssymb}",
        r"\usepackage[T1]{fontenc}",
        "geometry",
    ):
        assert needed in tex
    assert "The Newton and Lagrange derivations agree." in tex
    assert r"\section{State space}" in tex
    assert "of order 2" in tex
    assert _balanced(tex, "align*")


def test_report_nonlinear_is_linearized_about_equilibrium():
    a = sp.Symbol("a", positive=True)
    rotor = eg.System(
        "rotor",
        (
            eg.Inertia("I", at="theta"),
            eg.Torque("tau", at="theta"),
            eg.RotationalDamper("d", between=("theta", G), law=a * eg.OMEGA**3),
        ),
    )
    r = report(rotor)
    assert r.linear is not None
    assert r.linear.operating_point is not None
    assert "nonlinear" in r.linear_note
    assert "nonlinear" in to_text(r)


def test_report_large_polynomials_are_described(two_mass):
    r = report(two_mass, limit=3)
    assert all(e.tf is None and "too large" in e.note for e in r.transfers)
    assert "too large to print" in to_latex(r)
    assert r.characteristic is None
    assert "terms" in r.characteristic_note


def test_markdown_numbered_with_display_math(sdof):
    md = to_markdown(report(sdof))
    assert md.startswith("# sdof")
    assert "## 1. The system" in md
    assert re.search(r"^### 3\.1 Free-body diagram of \$x\$$", md, re.M)
    assert md.count("$$") % 2 == 0
    assert "\\begin{aligned}" in md


def test_text_is_one_line_math(sdof):
    out = to_text(eg.derive(sdof).eom)
    assert out.strip() == "m*x'' + c*x' + k*x = F"


def test_json_round_trips(sdof):
    data = to_json(report(sdof))
    again = json.loads(json.dumps(data))
    assert again == data
    (eq,) = data["eom"]["equations"]
    assert set(eq["lhs"]) == {"text", "latex"}
    assert data["agree"] is True
    tf = data["transfer_functions"][0]["transfer_function"]
    assert sp.simplify(sp.sympify(tf["expr"]["text"]) - sp.sympify("1/(m*s**2 + c*s + k)")) == 0


def test_notebook_reprs_exist(sdof, two_mass):
    d = eg.derive(two_mass)
    lin = eg.linearize(d.eom)
    objects = [d.eom, lin, eg.state_space(lin), eg.transfer(lin, "F", "x2")]
    for obj in objects:
        out = obj._repr_latex_()
        assert out.startswith("$")
        assert out.count("{") == out.count("}")
    assert d._repr_markdown_().startswith("**")
    assert report(sdof)._repr_markdown_().startswith("# sdof")
