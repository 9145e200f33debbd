r"""Check a set of equations of motion against a system: normalize, match, diagnose.

Normalizations, tried in this order:

1. each side moved to the left (``lhs - rhs``), so terms may sit on either side;
2. a common factor per equation (``x'' + (k/m) x = F/m``), found as the ratio
   that makes most terms agree (a negative factor: the sides swapped);
3. the equations in another order (the assignment of answer equations to
   coordinates that makes most terms agree);
4. a node related to a coordinate by a transformer used as the coordinate
   (the hoist written in ``theta`` instead of ``X``): the node's expression in
   the coordinates is substituted, and the common factor absorbs the ratio;
5. a coordinate measured the other way: if reversing some coordinates makes
   the answer right, the verdict is *equivalent* and the note says which
   (when that cannot be told from a sign error of a load, both readings are
   given);
6. an inverted lever or gear ratio: if the answer is the EOM of the system
   with one transformer's ratio upside down, that is the diagnosis.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache
from itertools import combinations, permutations
from typing import cast

import sympy as sp

from eomgen.checking.diagnose import RowMatch, diagnose_row, match_row
from eomgen.checking.result import CheckResult, Finding, Verdict
from eomgen.checking.terms import Expected, Terms, expected, is_zero, rates, split
from eomgen.errors import KinematicsError
from eomgen.kinematics import Reduction, reduce
from eomgen.model import Gear, Lever
from eomgen.notation import equation

__all__ = ["check_rows", "expected_equations"]

KeyFilter = Callable[[sp.Expr], bool]


@dataclass(frozen=True, slots=True)
class _Reading:
    findings: tuple[Finding, ...]
    notes: tuple[tuple, ...]
    agree: int
    total: int
    alternatives: tuple[Finding, ...] = ()


def expected_equations(exp: Expected) -> tuple[sp.Eq, ...]:
    """The expected rows as equations: unknowns on the left, loads on the right."""
    if exp.equations:
        return exp.equations
    out = []
    for r in exp.residual:
        left = [a for a in sp.Add.make_args(sp.expand(r)) if any(a.has(qi) for qi in exp.q)]
        right = [-a for a in sp.Add.make_args(sp.expand(r)) if not any(a.has(qi) for qi in exp.q)]
        out.append(equation(sp.collect(sp.Add(*left), list(exp.q)), sp.Add(*right) if right else 0))
    return tuple(out)


def _restrict(exp: Expected, keep: KeyFilter | None) -> Expected:
    if keep is None:
        return exp
    rows = tuple({k: v for k, v in r.items() if keep(k)} for r in exp.rows)
    parts = tuple(
        tuple((c, d) for c, terms in row if (d := {k: v for k, v in terms.items() if keep(k)}))
        for row in exp.parts
    )
    return replace(exp, rows=rows, parts=parts, equations=())


def _assignments(n_a: int, n_e: int, fixed: bool) -> list[tuple[int | None, ...]]:
    if fixed or max(n_a, n_e) > 6:
        return [tuple(i if i < n_e else None for i in range(n_a))]
    size = max(n_a, n_e)
    out = []
    for p in permutations(range(size)):
        out.append(tuple(j if j < n_e else None for j in p[:n_a]))
    return out


def _read(
    answer: Sequence[Terms], exp: Expected, red: Reduction, *, fixed: bool, kind: str
) -> _Reading:
    n_a, n_e = len(answer), len(exp.rows)
    leads = [_lead(exp.q[j], r) for j, r in enumerate(exp.rows)]
    scores = [[match_row(a, r, leads[j]) for j, r in enumerate(exp.rows)] for a in answer]

    def score(assign: tuple[int | None, ...]) -> tuple[int, int]:
        agree = sum(scores[i][j].agree for i, j in enumerate(assign) if j is not None)
        return agree, sum(i == j for i, j in enumerate(assign))

    assign = max(_assignments(n_a, n_e, fixed), key=score)
    findings: list[Finding] = []
    alternatives: list[Finding] = []
    notes: list[tuple] = []
    if any(j is not None and j != i for i, j in enumerate(assign)):
        order = ", ".join(
            f"equation {i + 1} is that of {exp.names[j]}"
            for i, j in enumerate(assign)
            if j is not None
        )
        notes.append((f"your equations are in another order ({order})",))
    for i, j in enumerate(assign):
        if j is None:
            findings.append(
                Finding(
                    "extra_equation",
                    (f"equation {i + 1} is one more than this system has ({n_e})",),
                )
            )
            continue
        factor, found, other = _best_factor(answer[i], scores[i][j], j, exp, red)
        alternatives.extend(other)
        if factor not in (1, -1):
            notes.append(
                (f"equation {i + 1} is the equation of {exp.names[j]} multiplied by ", factor)
            )
        findings.extend(found)
    eqs = expected_equations(exp)
    for j in range(n_e):
        if j not in assign:
            massless = not any(k.has(rates(exp.q[j])[2]) for k in exp.rows[j])
            why = f" ({exp.names[j]} is a massless node: its forces balance)" if massless else ""
            findings.append(
                Finding(
                    "missing_equation",
                    (f"the equation of {exp.names[j]} is missing{why}: expected ", eqs[j]),
                    exp.names[j],
                    expected=eqs[j],
                )
            )
    agree = score(assign)[0]
    total = max(sum(map(len, answer)), sum(map(len, exp.rows)))
    return _Reading(tuple(findings), tuple(notes), agree, total, tuple(alternatives))


def _lead(qj: sp.Expr, row: Terms) -> sp.Expr | None:
    """The leading term of a row: the highest derivative of its own coordinate present."""
    for key in rates(qj)[::-1]:
        if key in row:
            return key
    return None


def _best_factor(
    answer: Terms, match: RowMatch, j: int, exp: Expected, red: Reduction
) -> tuple[sp.Expr, list[Finding], list[Finding]]:
    """The common factor giving the fewest findings (ties: the one agreeing on the leading term).

    Also returns the findings of an equally short reading with another factor
    (``-m x'' = F`` reads as "F has the wrong sign" or as "m has the wrong sign").
    """
    lead = _lead(exp.q[j], exp.rows[j])
    readings: list[tuple[tuple[int, bool], sp.Expr, list[Finding]]] = []
    for lam in match.candidates or (sp.Integer(1),):
        found = diagnose_row(answer, lam, j, exp, red)
        leads = (
            lead is not None and lead in answer and is_zero(answer[lead] - lam * exp.rows[j][lead])
        )
        readings.append(((len(found), not leads), lam, found))
        if not found:
            break
    readings.sort(key=lambda r: r[0])
    rank, lam, found = readings[0]
    same = [r[2] for r in readings[1:] if r[0][0] == rank[0] and rank[0] <= 2]
    names = {n for f in found for n in f.names}
    other = next((f for f in same if {n for g in f for n in g.names} != names), [])
    return lam, found, other


def _flip(rows: Sequence[sp.Expr], q: Sequence[sp.Expr]) -> list[sp.Expr]:
    table = {}
    for qi in q:
        table.update({x: -x for x in rates(qi)})
    return [r.xreplace(table) for r in rows]


def _subsets(n: int) -> list[tuple[int, ...]]:
    if n <= 4:
        return [c for size in range(1, n + 1) for c in combinations(range(n), size)]
    return [(i,) for i in range(n)]


def _ratio_text(tr: Lever | Gear) -> tuple:
    if isinstance(tr, Lever):
        right, wrong = tr.l2 / tr.l1, tr.l1 / tr.l2
        what = f"the lever ratio of {tr.name}"
    else:
        right, wrong = tr.ratio, 1 / tr.ratio
        what = f"the gear ratio of {tr.name}"
    return (f"{what} is inverted (", wrong, " where ", right, ")")


@lru_cache(maxsize=64)
def _inverted(red: Reduction, tr: Lever | Gear) -> Reduction | None:
    new: Lever | Gear
    if isinstance(tr, Lever):
        new = replace(tr, l1=tr.l2, l2=tr.l1)
    else:
        new = replace(tr, r_a=tr.r_b, r_b=tr.r_a)
    system = red.system.with_elements([new if e is tr else e for e in red.system.elements])
    try:
        return reduce(system)
    except KinematicsError:
        return None


def check_rows(
    texts: Sequence[str],
    residuals: Sequence[sp.Expr],
    red: Reduction,
    *,
    foreign: Sequence[str] = (),
    timed: Sequence[str] = (),
    nodes: Sequence[str] = (),
    keep: KeyFilter | None = None,
    fixed: bool = False,
    kind: str = "eom",
) -> CheckResult:
    r"""Check answer rows (residuals ``lhs - rhs``) against the system of ``red``.

    Parameters
    ----------
    texts : sequence of str
        The answer as given (for the record).
    residuals : sequence of sympy.Expr
        Its equations, each as ``lhs - rhs``.
    red : Reduction
        The system, reduced.
    foreign, timed : sequence of str
        Names the system does not have: all of them, and those used as
        functions of time (coordinates of some other system).
    nodes : sequence of str
        Dependent nodes the answer used as coordinates.
    keep : callable, optional
        Compare only the terms whose time factor passes (the ``--mck`` check
        keeps :math:`q, \dot q, \ddot q`).
    fixed : bool
        Keep the answer's equation order (no reordering).
    kind : str
        Recorded in the result: ``"eom"`` or ``"mck"``.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import eomgen as eg
    >>> red = eg.reduce(eg.load("systems/sdof.toml"))
    >>> x, F = red.q[0], red.inputs[0]
    >>> m, c, k = sp.symbols("m c k", positive=True)
    >>> r = check_rows(["m*x'' + k*x = F"], [m * x.diff(eg.t, 2) + k * x - F], red)
    >>> print(r.verdict, "|", r.findings[0].text)
    incorrect | damper c is missing from the equation of x: expected c*x'
    """
    exp = _restrict(expected(red), keep)
    eqs = expected_equations(exp)

    def terms(rows: Sequence[sp.Expr]) -> list[Terms]:
        out = [split(r) for r in rows]
        return [{k: v for k, v in r.items() if keep(k)} for r in out] if keep else out

    def result(verdict: Verdict, reading: _Reading, notes=(), alternatives=()) -> CheckResult:
        return CheckResult(
            red.system.name,
            kind,
            tuple(texts),
            verdict,
            (*pre, *reading.notes, *notes),
            reading.findings,
            tuple(alternatives) or reading.alternatives,
            eqs,
        )

    pre: list[tuple] = []
    if nodes:
        rel = [(n, dict(zip(red.nodes, red.position, strict=True))[n]) for n in nodes]
        for n, x in rel:
            pre.append(
                (f"written in {n} instead of {', '.join(red.names)}: ", equation(sp.Symbol(n), x))
            )
    direct = _read(terms(residuals), exp, red, fixed=fixed, kind=kind)
    if timed:
        own = ", ".join(red.names)
        other = Finding(
            "other_system",
            (
                f"this answer is not for {red.system.name}: it uses {', '.join(timed)}, which "
                f"{'is not a coordinate' if len(timed) == 1 else 'are not coordinates'} of this "
                f"system (its coordinates: {own})",
            ),
        )
        return CheckResult(
            red.system.name, kind, tuple(texts), Verdict.OTHER_SYSTEM, (), (other,), (), eqs
        )
    unknown: tuple[Finding, ...] = ()
    if foreign:
        known = ", ".join(sorted(map(str, red.system.symbols), key=str.lower))
        unknown = (
            Finding(
                "unknown_names",
                (
                    f"{', '.join(foreign)} {'is not a parameter' if len(foreign) == 1 else 'are not parameters'} "
                    f"of this system (its parameters: {known})",
                ),
            ),
        )
    if direct.total and direct.agree * 3 < direct.total and (foreign or direct.agree == 0):
        other = Finding(
            "other_system",
            (
                f"this answer does not describe {red.system.name}: only {direct.agree} of its "
                f"{direct.total} terms match the expected equations",
            ),
        )
        return CheckResult(
            red.system.name,
            kind,
            tuple(texts),
            Verdict.OTHER_SYSTEM,
            (),
            (other, *unknown),
            (),
            eqs,
        )
    if not direct.findings and not unknown:
        return result(Verdict.CORRECT, direct)
    # reversing coordinates only changes signs: it can fix nothing but sign errors
    signs_only = all(f.kind in ("wrong_sign", "gravity_sign") for f in direct.findings)
    if not unknown and signs_only:
        for subset in _subsets(len(red.q)):
            flipped = _flip(residuals, [red.q[i] for i in subset])
            reading = _read(terms(flipped), exp, red, fixed=fixed, kind=kind)
            if not reading.findings:
                names = [red.names[i] for i in subset]
                notes = []
                for n in names:
                    positive = red.system.coordinate(n).positive
                    way = f" (the file has {n} positive {positive})" if positive else ""
                    notes.append((f"{n} is measured the other way{way}",))
                return result(
                    Verdict.EQUIVALENT, reading, notes, (*direct.findings, *direct.alternatives)
                )
    best, extra = direct, cast("tuple[Finding, ...]", ())
    for tr in red.system.of_type(Lever, Gear):
        alt = _inverted(red, tr)
        if alt is None:
            continue
        reading = _read(
            terms(residuals), _restrict(expected(alt), keep), alt, fixed=fixed, kind=kind
        )
        if len(reading.findings) < len(best.findings) and reading.agree > best.agree:
            finding = Finding("ratio_inverted", _ratio_text(tr), element=tr.name)
            best, extra = reading, (finding,)
    reading = replace(best, findings=(*extra, *best.findings, *unknown))
    return result(Verdict.INCORRECT, reading)
