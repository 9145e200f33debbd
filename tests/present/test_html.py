"""HTML output: MathML from latex2mathml, the document model as sections, the report page.

The checks are structural: each ``<math>`` element is well-formed XML, the
folded steps are as many as the derivation's steps, the page loads nothing
from the network, and what a student reads (the equation of motion of 4.9,
m z'' + c z' + k z = F) is there as MathML tokens.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import pytest
import sympy as sp

import eomgen as eg
from eomgen.cli import main
from eomgen.present.html import _unstretch, mathml, to_html, unit_html
from eomgen.present.page import report_page

MATH = re.compile(r"<math\b.*?</math>", re.S)
NS = "{http://www.w3.org/1998/Math/MathML}"


def maths(html: str) -> list[ET.Element]:
    return [ET.fromstring(m) for m in MATH.findall(html)]


def tokens(element: ET.Element) -> list[str]:
    return [e.text for e in element.iter() if e.tag in (f"{NS}mi", f"{NS}mo", f"{NS}mn") and e.text]


def test_mathml_is_well_formed_and_upright_where_asked():
    m = ET.fromstring(mathml(r"F_{\mathrm{mesh}} + \mathrm{d} x"))
    normal = [e.text for e in m.iter(f"{NS}mi") if e.get("mathvariant") == "normal"]
    assert "".join(normal) == "mesh"
    assert any(e.text == "d" for e in m.iter(f"{NS}mtext"))  # one upright letter


def test_stretchy_parentheses_only_around_tall_content():
    assert _unstretch(r"r \left(r_{1} + r_{2}\right)") == "r (r_{1} + r_{2})"
    tall = r"\left(\frac{a}{b} + \left(c\right)\right)"
    assert _unstretch(tall) == r"\left(\frac{a}{b} + (c)\right)"
    assert _unstretch(r"\left( a \left( b\right)\right)") == "( a ( b))"


def test_units_are_upright_text():
    assert unit_html("N*s/m") == "N·s/m"
    assert unit_html("kg*m^2") == "kg·m²"
    assert unit_html("m/s^2") == "m/s²"


def test_eom_of_the_car_as_mathml():
    car = eg.problem("4.9")
    html = to_html(eg.derive(car).eom)
    assert '<table class="eqs">' in html
    lhs, rhs = maths(html)  # one row: the two sides, aligned at the equals sign
    assert lhs.get("displaystyle") == rhs.get("displaystyle") == "true"
    for name in ("m", "c", "k"):
        assert name in tokens(lhs)
    assert tokens(rhs)[:1] == ["="]
    assert "F" in tokens(rhs)


def test_derivation_steps_fold():
    car = eg.problem("4.9")
    d = eg.derive(car, method=eg.newton)
    html = to_html(d)
    assert html.count("<details>") == len(d.steps)
    assert html.count("<summary>") == len(d.steps)
    for math in maths(html):
        assert math is not None


@pytest.mark.parametrize(
    "make",
    [
        lambda car: car,
        lambda car: eg.derive(car),
        lambda car: eg.derive(car).eom,
        lambda car: eg.linearize(eg.derive(car).eom),
        lambda car: eg.state_space(eg.linearize(eg.derive(car).eom)),
        lambda car: eg.transfer(eg.linearize(eg.derive(car).eom), "F", "z"),
        lambda car: eg.bind(eg.transfer(eg.linearize(eg.derive(car).eom), "F", "z"), car),
        lambda car: eg.bind(eg.linearize(eg.derive(car).eom), car),
        lambda car: eg.bind(eg.state_space(eg.linearize(eg.derive(car).eom)), car),
    ],
    ids=[
        "System",
        "Derivation",
        "EOM",
        "LinearModel",
        "StateSpace",
        "TransferFunction",
        "BoundTransferFunction",
        "BoundLinearModel",
        "BoundStateSpace",
    ],
)
def test_every_object_has_html_and_a_readable_str(make):
    obj = make(eg.problem("4.9"))
    html = obj._repr_html_()
    assert html.startswith('<div class="eomgen">')
    assert maths(html)
    text = str(obj)
    assert type(obj).__name__ + "(" not in text  # not the dataclass dump
    assert "\n" in text or len(text) < 120


def test_str_of_a_bound_transfer_function_gives_numbers_with_units():
    car = eg.problem("4.9")  # m = 500 kg, c = 2000 N s/m, k = 5e4 N/m
    H = eg.bind(eg.transfer(eg.linearize(eg.derive(car).eom), "F", "z"), car)
    text = str(H)
    # poles -c/2m ± j sqrt(k/m - (c/2m)^2) = -2 ± 9.79796j, DC gain 1/k = 2e-5
    assert "-2 ± 9.79796j 1/s" in text
    assert "DC gain: 2e-05 (m per unit of F)" in text


def test_linear_model_latex_shows_the_whole_model():
    # 4.15: the position input w drives a spring and a damper: B_0 w and B_1 w'
    lin = eg.linearize(eg.derive(eg.problem("4.15")).eom)
    tex = lin._repr_latex_()
    assert r"\dots" not in tex
    assert any(x != 0 for x in sp.Matrix(lin.B1))
    assert r"\dot{w}" in tex


def test_report_page_is_self_contained(tmp_path):
    car = eg.problem("4.9")
    page = report_page(car, drawings=[("Schematic", '<svg width="40" height="20"></svg>')])
    head = page.split("<body", 1)[0]
    assert "<link" not in head
    assert "<script" not in page
    urls = re.findall(r"(?:src|href)=\"([^\"]+)\"", page)
    assert all(u.startswith(("#", "data:")) for u in urls), urls
    assert page.count("<figure>") >= 3  # the drawing, a step response and a Bode diagram
    newton, lagrange = eg.derive(car, method=eg.newton), eg.derive(car, method=eg.lagrange)
    own = [st for st in lagrange.steps if st.kind != "kinematics"]  # kinematics shown once
    assert page.count("<details>") == len(newton.steps) + len(own)
    for math in maths(page):
        assert math.tag == f"{NS}math"
    # the numbers section: poles -2 ± 9.79796j (see above), wn = sqrt(k/m) = 10, zeta = 0.2
    assert "-2 ± 9.79796j" in page
    assert ">10</mn>" in page
    assert ">0.2</mn>" in page


def test_report_command(tmp_path, capsys):
    out = tmp_path / "r.html"
    assert main(["report", "4.9", "-o", str(out)]) == 0
    assert out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    assert main(["report", "nowhere/x.toml"]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_report_page_in_us_units():
    # 4.5 after the blocks: K = 500 lbf/in, DC gain 1/(2K) = 0.001 in/lbf
    page = report_page(eg.problem("4.5_suspension_after"), units="US")
    assert "lbf/in" in page
    assert '>0.001</mn></mrow></math>\u2009<span class="unit">in/lbf</span>' in page
