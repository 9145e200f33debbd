"""Textbook mathematics, checked structurally (no pasted output).

Problem 4.18: m1 is tied to the ground by k1, b1 and to m2 by k2, b2. On the
free-body diagram of m1 the spring k2 pulls with k2 (x2 - x1): a textbook writes
the positive term first. The EOM of m1 lists its terms coordinate by coordinate
(x1 before x2), and every polynomial in s is in descending powers.
"""

from __future__ import annotations

import re

import sympy as sp

import eomgen as eg
from eomgen.notation import latex, text
from eomgen.present import to_latex, to_text

K2_GROUP = re.compile(r"k_\{2\} \\left\((?P<inner>[^()]*)\\right\)")


def _newton():
    return eg.derive(eg.problem("4.18"), method=eg.newton)


def test_parenthesized_differences_start_with_a_positive_term():
    tex = to_latex(_newton())
    groups = K2_GROUP.findall(tex)
    assert groups, "k2 times a difference of coordinates is shown"
    for inner in groups:
        assert not inner.lstrip().startswith("-"), inner
        assert re.fullmatch(r"\s*x_\{[12]\} - x_\{[12]\}\s*", inner), inner
    plain = to_text(_newton())
    assert "k2*(-" not in plain
    assert re.search(r"k2\*\(x\d - x\d\)", plain)


def test_eom_terms_in_coordinate_order():
    eom = _newton().eom
    tex = to_latex(eom)
    first = tex.splitlines()[1]  # the equation of m1
    lhs = first.split("&=")[0]
    # each coordinate's terms: acceleration, velocity, position; x1 before x2 in each group
    pos_x1 = lhs.index(r"\right) x_{1}")  # (k1 + k2) x1
    pos_x2 = lhs.index(r"k_{2} x_{2}")  # - k2 x2
    assert pos_x1 < pos_x2
    assert lhs.index(r"\ddot{x}_{1}") < lhs.index(r"\dot{x}_{1}") < pos_x1


def _powers(tex: str) -> list[int]:
    """The powers of s of the terms of a printed polynomial, in print order."""
    out = []
    for term in re.split(r" [+-] ", tex.strip().lstrip("- ")):
        m = re.search(r"s\^\{(\d+)\}", term)
        out.append(int(m.group(1)) if m else (1 if re.search(r"(?<![a-z\\])s\b", term) else 0))
    return out


def test_polynomials_in_descending_powers_of_s():
    lin = eg.linearize(_newton().eom)
    tex = to_latex(eg.transfer(lin, "F", "x1"))
    for row in re.findall(r"[ND]\(s\) &= (.*)", tex):
        powers = _powers(row.replace(r"\\", "").replace("&\\quad", ""))
        assert powers == sorted(powers, reverse=True), (row, powers)


def test_multi_letter_subscripts_are_upright():
    tex = to_latex(eg.derive(eg.problem("4.4"), method=eg.newton))
    assert r"F_{\mathrm{mesh}}" in tex
    assert r"T_{\mathrm{drum1}}" in tex
    assert "F_{mesh}" not in tex
    assert latex(sp.Symbol("omega_n")) == r"\omega_{n}"  # a Greek or one-letter subscript stays
    assert latex(sp.Symbol("k_1")) == "k_{1}"
    assert text(sp.Symbol("T_drum1")) == "T_drum1"


def test_fractions_in_matrices_at_display_size():
    ss = eg.state_space(eg.linearize(_newton().eom))
    tex = to_latex(ss)
    a_row = next(x for x in tex.splitlines() if x.startswith(r"\mathbf{A}"))
    assert r"\dfrac" in a_row
    assert r"\frac{" not in a_row.replace(r"\dfrac", "")
    assert r"\\[0.6ex]" in a_row


def test_output_matrix_is_not_called_c():
    tex = to_latex(eg.state_space(eg.linearize(_newton().eom)))
    assert r"\mathbf{C_{y}}" in tex or r"\mathbf{C}_{y}" in tex
    assert not re.search(r"\\mathbf\{C\}(?!_)", tex)  # C alone is the damping matrix


def test_every_renderer_prints_s_in_descending_powers():
    from eomgen.present import to_json

    H = eg.transfer(eg.linearize(_newton().eom), "F", "x1")
    den_latex = H._repr_latex_().split(r"\frac{", 1)[1].split("}{", 1)[1]
    tex_powers = [int(p) for p in re.findall(r"s\^\{(\d+)\}", den_latex)]
    assert tex_powers == sorted(tex_powers, reverse=True)
    data = to_json(H)
    txt_powers = [int(p) for p in re.findall(r"s\*\*(\d+)", data["den"]["text"])]
    assert txt_powers == sorted(txt_powers, reverse=True)
    assert data["den"]["text"].rstrip().endswith("k1*k2")  # the constant term last
    assert text(H.den).startswith("m1*m2*s**4")


def test_displayed_steps_are_written_short():
    # 4.4: the drum tensions carry 1/(r1 + r2)^2 and 1/(r (r1 + r2)), not expanded forms
    d = eg.derive(eg.problem("4.4"), method=eg.newton)
    plain = to_text(d)
    assert "r1**2 + 2*r1*r2 + r2**2" not in plain
    assert "r*r1/2 + r*r2/2" not in plain
    assert "(r1 + r2)**2" in plain
    assert "r*(r1 + r2)" in plain
    # what is written is the same value the engine computed
    from eomgen.present.document import tidy

    for st in d.steps:
        for e in st.equations:
            assert sp.simplify(tidy(e.rhs) - e.rhs) == 0


# Numerators factored where it shortens them (a display change: the value is the same).


def _shown_value(terms):
    """The value of displayed terms: the stand-in for s (printed last) put back."""
    from eomgen.notation import s

    return sp.Add(*terms).subs({sp.Symbol("s", commutative=False): s})


def _tf(key, u, y):
    return eg.transfer(eg.linearize(eg.derive(eg.problem(key)).eom), u, y)


def test_hoist_numerator_prints_factored():
    from eomgen.present.forms import descending

    H = _tf("4.4", "tau", "X")
    (term,) = descending(H.num)  # one term, not the expanded 2 R r1 + 2 R r2
    assert isinstance(term, sp.Mul)
    sums = [a for a in term.args if isinstance(a, sp.Add)]
    assert len(sums) == 1
    assert {x.name for x in sums[0].free_symbols} == {"r1", "r2"}
    assert {str(a) for a in term.args if not isinstance(a, sp.Add)} == {"2", "R"}
    assert re.search(r"2 R \\left\(r_\{1\} \+ r_\{2\}\\right\)", to_latex(H))
    assert "2*R*(r1 + r2)" in to_text(H)


def test_factored_display_has_the_value_of_the_polynomial():
    from eomgen.present.forms import descending

    for key, u, y in (
        ("4.4", "tau", "X"),
        ("4.18", "F", "x1"),
        ("4.9", "F", "z"),
        ("4.16", "F", "x"),
    ):
        H = _tf(key, u, y)
        for poly in (H.num, H.den):
            assert sp.expand(_shown_value(descending(poly)) - poly) == 0, (key, poly)


def test_a_sum_with_no_common_factor_stays_expanded():
    from eomgen.notation import parameter, s
    from eomgen.present.forms import descending, shortest_form

    c, k, m = (parameter(n) for n in "ckm")

    assert shortest_form(c + k) == c + k
    assert len(descending(m * s**2 + c * s + k)) == 3
    assert len(descending(c * s + k * s)) == 2  # (c + k) s is no shorter than c s + k s
