"""Answer checking: every system file, every element, hostile text, another system's answer."""

from __future__ import annotations

import functools
import json
from pathlib import Path

import pytest
import sympy as sp
from sympy.core.function import AppliedUndef

import eomgen as eg
from eomgen.checking import Verdict, reduction_of
from eomgen.checking.terms import expected
from eomgen.cli import main
from eomgen.derivation.contributions import contributions
from eomgen.notation import t
from eomgen.notation import text as print_text

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "systems").glob("*.toml"))
IDS = [p.stem for p in FILES]
FAST = {"sdof"}


@functools.cache
def loaded(path: Path):
    system = eg.load(path)
    red = reduction_of(system)
    return system, red, eg.derive(red).eom


def as_text(expr: sp.Expr) -> str:
    return print_text(expr)


def eq_text(residual: sp.Expr) -> str:
    return f"{as_text(residual)} = 0"


def flip(expr: sp.Expr, q: sp.Expr) -> sp.Expr:
    return expr.xreplace({q.diff(t, 2): -q.diff(t, 2), q.diff(t): -q.diff(t), q: -q})


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_contributions_add_up_to_the_residual(path):
    _system, red, eom = loaded(path)
    parts = contributions(red)
    for j, r in enumerate(eom.residual()):
        total = sp.Add(*(c.rows[j] for c in parts))
        assert sp.expand(sp.cancel(total - r)) == 0


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_derived_eom_checks_as_correct_after_each_normalization(path):
    system, _red, eom = loaded(path)
    # as derived, sides as the EOM prints them
    answer = [f"{as_text(e.lhs)} = {as_text(e.rhs)}" for e in eom.equations]
    assert eg.check(answer, system).verdict == Verdict.CORRECT
    # a common factor, everything moved to the right, equations in reverse order
    factor = sorted(eom.parameters, key=str)[0] if eom.parameters else sp.Integer(3)
    moved = [f"0 = {as_text(-3 * factor * r)}" for r in eom.residual()][::-1]
    result = eg.check(moved, system)
    assert result.verdict == Verdict.CORRECT, result.summary()
    # each coordinate measured the other way (not inside the sign of a slip velocity against a
    # moving belt, sgn(v_b - x'): the belt keeps its direction, the checker cannot attribute it)
    if any(r.has(sp.sign) for r in eom.residual()):
        return
    for qi, name in zip(eom.q, eom.names, strict=True):
        flipped = [eq_text(flip(r, qi)) for r in eom.residual()]
        result = eg.check(flipped, system)
        if result.verdict == Verdict.CORRECT:  # a coordinate that only appears in even powers
            continue
        assert result.verdict == Verdict.EQUIVALENT, (name, result.summary())
        assert any(name in "".join(map(str, n)) and "other way" in str(n) for n in result.notes)


def _reproduces(answer_rows, exp, finding, red) -> bool:
    """Whether applying the finding to the expected rows gives the answer (up to a factor)."""
    if finding.element is None or finding.equation is None:
        return False
    j = red.names.index(finding.equation)
    beta = {"missing": 0, "wrong_sign": -1, "gravity_sign": -1}.get(finding.kind)
    if beta is None and finding.expected is not None and finding.found is not None:
        beta = sp.cancel(finding.found / finding.expected)
    if beta is None:
        return False
    rows = list(exp.residual)
    for c, _ in exp.parts[j]:
        if c.element == finding.element:
            rows[j] = rows[j] + (beta - 1) * c.rows[j]
            break
    ratio = sp.cancel(sp.expand(answer_rows[j]) / sp.expand(rows[j]))
    return not ratio.atoms(AppliedUndef)


def _mutations(path):
    _system, red, _eom = loaded(path)
    exp = expected(red)
    for j, row in enumerate(exp.parts):
        for c, _ in row:
            for how, alpha in (("removed", 0), ("sign-flipped", -1), ("scaled", 3)):
                rows = list(exp.residual)
                rows[j] = rows[j] + (alpha - 1) * c.rows[j]
                yield c, how, j, rows


def _check_mutations(path):
    system, red, _eom = loaded(path)
    exp = expected(red)
    for c, how, _j, rows in _mutations(path):
        result = eg.check([eq_text(r) for r in rows], system)
        assert result.verdict != Verdict.CORRECT, (c.label, how)
        if c.element in result.elements:
            continue
        # the same answer is one mistake of another element away (a two-term row such as
        # m x'' = F: "m with the wrong sign" reads as "F with the wrong sign")
        assert any(
            _reproduces(rows, exp, f, red) for f in (*result.findings, *result.alternatives)
        ), (
            c.label,
            how,
            result.summary(),
        )


@pytest.mark.parametrize("path", [p for p in FILES if p.stem in FAST], ids=sorted(FAST))
def test_each_element_mistake_is_named(path):
    _check_mutations(path)


@pytest.mark.slow
@pytest.mark.parametrize(
    "path",
    [p for p in FILES if p.stem not in FAST],
    ids=[p.stem for p in FILES if p.stem not in FAST],
)
def test_each_element_mistake_is_named_in_every_file(path):
    _check_mutations(path)


HOSTILE = [
    "__import__('os').system('touch PWNED')",
    "eval('1')",
    "().__class__.__bases__[0]",
    "(lambda: 0)()",
    "x**99999",
    "open('/etc/passwd')",
    "m*x'' = F; import os",
    "x" + "+x" * 2000,
    "m*x'' = F = 0",
]


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_answer_exits_2_with_one_line_and_runs_nothing(text, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)

    def no_derivation(*args, **kwargs):
        raise AssertionError("a derivation ran for unreadable answer text")

    import eomgen.checking.equations as equations

    monkeypatch.setattr(equations, "expected", no_derivation)
    path = str(ROOT / "systems" / "sdof.toml")
    assert main(["check", path, "--eom", text]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith("eomgen: ")
    assert not (tmp_path / "PWNED").exists()


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_another_systems_answer_is_reported_as_such(path):
    system, _red, _eom = loaded(path)
    other = (
        ROOT
        / "systems"
        / ("4.4_hoist.toml" if path.stem == "4.18_two_mass" else "4.18_two_mass.toml")
    )
    _, _, other_eom = loaded(other)
    answer = [f"{as_text(e.lhs)} = {as_text(e.rhs)}" for e in other_eom.equations]
    result = eg.check(answer, system)
    assert result.verdict == Verdict.OTHER_SYSTEM
    assert len(result.findings) <= 2


def sys_(name):
    return loaded(ROOT / "systems" / f"{name}.toml")[0]


def test_hoist_without_reflected_inertia():
    r = eg.check("M*X'' = 2*R*tau/(r*(r1 + r2)) - M*g*sin(beta)", sys_("4.4_hoist"))
    (f,) = r.findings
    assert f.kind == "reflected_inertia_missing"
    assert f.element == "J"
    J, M, r1, r2 = sp.symbols("J M r1 r2", positive=True)
    X = sp.Function("X")(t)
    assert sp.simplify(f.expected - (M + 4 * J / (r1 + r2) ** 2) * X.diff(t, 2)) == 0


def test_hoist_in_theta_is_correct():
    # with X = (r1 + r2) r theta / (2 R), Lagrange in theta gives
    # (J (r/R)^2 + M ((r1+r2) r/(2R))^2) theta'' = tau - M g sin(beta) (r1+r2) r/(2R)
    answer = (
        "(J*(r/R)**2 + M*((r1 + r2)*r/(2*R))**2)*theta'' = tau - M*g*sin(beta)*(r1 + r2)*r/(2*R)"
    )
    r = eg.check(answer, sys_("4.4_hoist"))
    assert r.verdict == Verdict.CORRECT
    assert any("theta" in str(n[0]) for n in r.notes)


def test_gravity_sign_names_the_direction():
    r = eg.check(
        "(M + 4*J/(r1 + r2)^2)*X'' = 2*R*tau/(r*(r1 + r2)) + M*g*sin(beta)", sys_("4.4_hoist")
    )
    (f,) = r.findings
    assert f.kind == "gravity_sign"
    assert "up the incline" in f.text


def test_lever_ratio_inverted():
    r = eg.check("m*x'' + (l1/l2)^2*(b*x' + k*x) = F", sys_("4.16_lever"))
    assert r.findings[0].kind == "ratio_inverted"
    assert r.findings[0].element == "lever"


def test_relative_displacement_sign():
    answer = [
        "m1*x1'' + (b1 + b2)*x1' - b2*x2' + (k1 + k2)*x1 + k2*x2 = F",
        "m2*x2'' + b2*(x2' - x1') + k2*(x2 - x1) = 0",
    ]
    (f,) = eg.check(answer, sys_("4.18_two_mass")).findings
    assert f.kind == "wrong_sign"
    assert f.element == "k2"
    assert f.equation == "x1"
    assert "relative displacement" in f.text


def test_missing_massless_node_equation_and_series_as_parallel():
    r = eg.check("M*X'' + C*X' + (K1 + K2)*X = F", sys_("4.13_translational"))
    kinds = {f.kind for f in r.findings}
    assert "missing_equation" in kinds
    assert "misplaced" in kinds
    assert any(f.element == "C" for f in r.findings if f.kind == "misplaced")


def test_extra_term_belongs_to_no_element():
    r = eg.check("m*x'' + c*x' + k*x + k*x' = F", sys_("sdof"))
    assert [f.kind for f in r.findings] == ["extra"]


def test_notations():
    sdof = sys_("sdof")
    for answer in (
        "m*ddot(x) + c*dot(x) + k*x(t) = F(t)",
        "m*diff(x, t, 2) + c*diff(x, t) + k*x = F",
        "m*ẍ + c*ẋ + k*x = F",
        "m*x_ddot + c*xdot + k*x − F = 0",
        "x'' = (F - c*x' - k*x)/m",
    ):
        assert eg.check(answer, sdof).verdict == Verdict.CORRECT, answer


def test_transfer_functions():
    sdof = sys_("sdof")
    assert eg.check("X(s)/F(s) = 1/(m*s^2 + c*s + k)", sdof).correct
    r = eg.check("X(s)/F(s) = 1/(m*s^2 + k)", sdof)
    assert r.findings[0].kind == "poles_of_other_system"
    assert r.findings[0].element == "c"
    r = eg.check("X(s)/F(s) = 1/(c*s + k)", sdof)
    assert "order" in {f.kind for f in r.findings}
    r = eg.check("X(s)/F(s) = 2/(m*s^2 + c*s + k)", sdof)
    assert {f.kind for f in r.findings} == {"dc_gain"}
    # 4.15: the road input w acts through k1 and c1, so X/W = (c1 s + k1)/(M s^2 + (c1+c2) s + k1+k2)
    practice = sys_("4.15_modeling_practice")
    right = "X(s)/W(s) = (c1*s + k1)/(M*s^2 + (c1 + c2)*s + k1 + k2)"
    assert eg.check(right, practice, input="w", output="x").correct
    r = eg.check("X(s)/W(s) = k1/(M*s^2 + (c1 + c2)*s + k1 + k2)", practice)
    assert "missing_zero" in {f.kind for f in r.findings}


def test_mck_answer():
    two = sys_("4.18_two_mass")
    good = {"M": "[[m1, 0], [0, m2]]", "C": "b1 + b2, -b2; -b2, b2", "K": "k1 + k2, -k2; -k2, k2"}
    assert eg.check(good, two).correct
    bad = {**good, "K": "k1 + k2, k2; k2, k2"}
    assert "k2" in eg.check(bad, two).elements


def test_every_format_renders(capsys):
    path = str(ROOT / "systems" / "4.4_hoist.toml")
    answer = "M*X'' = 2*R*tau/(r*(r1 + r2)) - M*g*sin(beta)"
    result = eg.check(answer, sys_("4.4_hoist"))
    assert "4*J" in eg.to_text(result)
    assert r"\frac{4 J}" in eg.to_markdown(result)
    assert r"\begin{itemize}" in eg.to_latex(result)
    assert main(["check", path, "--eom", answer, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["verdict"] == "incorrect"
    assert data["findings"][0]["element"] == "J"
    assert "4" in data["findings"][0]["expected"]["latex"]


def test_batch(tmp_path, capsys):
    csv = tmp_path / "answers.csv"
    csv.write_text(
        "id,kind,answer\n"
        "ann,eom,m*x'' + c*x' + k*x = F\n"
        "bob,eom,m*x'' + c*x' - k*x = F\n"
        "cy,tf,X(s)/F(s) = 1/(m*s^2 + k)\n"
        "dan,eom,__import__('os')\n",
        encoding="utf-8",
    )
    path = str(ROOT / "systems" / "sdof.toml")
    assert main(["check", path, "--batch", str(csv), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["verdict"] for r in rows] == ["correct", "incorrect", "incorrect", "unreadable"]
    assert rows[1]["findings"][0]["element"] == "k"
    assert main(["check", path, "--batch", str(csv)]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == "id,verdict,elements,findings"
    assert len(lines) == 5
