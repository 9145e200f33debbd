r"""Check a transfer-function answer: order, DC gain, zeros, and whose poles it has.

The answer is compared with :func:`eomgen.linear.transfer` of the system's
linear model. When it differs, the diagnosis compares its parts: the order
(degree of the denominator), the DC gain, the numerator (a zero missing or
wrong), and the poles. Poles that are not the system's are compared with
those of the systems one mistake away: each mass, rotor, spring or damper
missing, with the wrong sign or doubled or halved, and each lever or gear
ratio inverted; a match names the element.
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import lru_cache

import sympy as sp

from eomgen.checking.answer import ParsedTransfer
from eomgen.checking.equations import _inverted
from eomgen.checking.result import CheckResult, Finding, Verdict
from eomgen.checking.terms import Expected, Terms, expected, is_zero
from eomgen.derivation import derive
from eomgen.errors import ExpressionError
from eomgen.kinematics import Reduction
from eomgen.linear import linearize, transfer
from eomgen.model import Gear, Lever
from eomgen.notation import s, t

__all__ = ["characteristic", "check_transfer"]

_SCALES = (
    (0, "missing"),
    (-1, "with the wrong sign"),
    (2, "doubled"),
    (sp.Rational(1, 2), "halved"),
)


def characteristic(rows: Iterable[Terms], q: tuple[sp.Expr, ...]) -> sp.Expr:
    r"""Return :math:`\det A(s)` of rows written as terms in :math:`q, \dot q, \ddot q`.

    Examples
    --------
    >>> x = sp.Function("x")(t)
    >>> m, k = sp.symbols("m k", positive=True)
    >>> characteristic([{x.diff(t, 2): m, x: k}], (x,))
    k + m*s**2
    """
    powers = {}
    for l_, qi in enumerate(q):
        powers.update({qi.diff(t, 2): (l_, s**2), qi.diff(t): (l_, s), qi: (l_, sp.Integer(1))})
    n = len(q)
    A = sp.zeros(n, n)
    for j, row in enumerate(rows):
        for key, c in row.items():
            if key in powers:
                l_, p = powers[key]
                A[j, l_] += c * p
    return sp.expand(A.det(method="berkowitz"))


def _proportional(a: sp.Expr, b: sp.Expr) -> bool:
    if a == 0 or b == 0:
        return a == b
    return not sp.cancel(a / b).has(s)


def _variants(red: Reduction, exp: Expected) -> list[tuple[str, str, sp.Expr]]:
    """(element, description, characteristic polynomial) of the systems one mistake away."""
    out = []
    seen: dict[str, tuple] = {}
    for j, row in enumerate(exp.parts):
        for c, terms in row:
            if c.kind in ("inertia", "branch"):
                seen.setdefault(c.label, (c, {}))[1][j] = terms
    for label, (c, by_row) in seen.items():
        for alpha, words in _SCALES:
            rows = []
            for j, terms in enumerate(exp.rows):
                new = dict(terms)
                for k, v in by_row.get(j, {}).items():
                    new[k] = new.get(k, 0) + (alpha - 1) * v
                rows.append(new)
            out.append((c.element, f"{label} {words}", characteristic(rows, exp.q)))
    for tr in red.system.of_type(Lever, Gear):
        alt = _inverted(red, tr)
        if alt is not None:
            kind = "lever" if isinstance(tr, Lever) else "gear"
            out.append(
                (
                    tr.name,
                    f"the {kind} ratio of {tr.name} inverted",
                    characteristic(expected(alt).rows, exp.q),
                )
            )
    return out


@lru_cache(maxsize=64)
def _linear(red: Reduction) -> object:
    return linearize(derive(red).eom)


def _names(name: str | None, pool: Iterable[str]) -> str | None:
    if name is None:
        return None
    pool = list(dict.fromkeys(pool))
    if name in pool:
        return name
    folded = [p for p in pool if p.lower() == name.lower()]
    return folded[0] if len(folded) == 1 else name


def check_transfer(
    answer: ParsedTransfer, red: Reduction, *, input: str | None = None, output: str | None = None
) -> CheckResult:
    """Check a transfer function against the system's, from ``input`` to ``output``.

    Parameters
    ----------
    answer : ParsedTransfer
        The parsed answer (:func:`eomgen.checking.answer.parse_transfer`).
    red : Reduction
        The system.
    input, output : str, optional
        The input and the output (default: the names on the answer's left
        side, ``X(s)/F(s)``, matched without regard to case, else the
        system's only input and first output).

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.checking.answer import parse_transfer, vocabulary
    >>> red = eg.reduce(eg.load("systems/sdof.toml"))
    >>> H = parse_transfer("X(s)/F(s) = 1/(m*s^2 + k)", vocabulary(red))
    >>> check_transfer(H, red).findings[0].kind
    'poles_of_other_system'
    """
    system = red.system
    inputs = [str(u.func) for u in red.inputs]
    outputs = list(system.outputs) or list(red.names)
    inp = _names(input or answer.input, inputs)
    out = _names(output or answer.output, [*red.names, *red.nodes])
    if inp is None:
        if len(inputs) != 1:
            msg = f"say which input the transfer function is from (--input: {', '.join(inputs)})"
            raise ExpressionError(msg)
        inp = inputs[0]
    out = out or outputs[0]
    lin = _linear(red)
    G = transfer(lin, inp, out).expr  # type: ignore[arg-type]
    given = sp.cancel(answer.expr)
    expected_tf = (sp.Eq(sp.Symbol(f"{out}(s)/{inp}(s)"), G),)

    def result(verdict: Verdict, findings: list[Finding]) -> CheckResult:
        return CheckResult(
            system.name, "transfer", (answer.text,), verdict, (), tuple(findings), (), expected_tf
        )

    if answer.foreign:
        own = ", ".join(sorted(map(str, system.symbols), key=str.lower))
        words = "is not a parameter" if len(answer.foreign) == 1 else "are not parameters"
        finding = Finding(
            "unknown_names",
            (f"{', '.join(answer.foreign)} {words} of this system (its parameters: {own})",),
        )
        if all(str(x) in answer.foreign for x in given.free_symbols if x != s):
            return result(Verdict.OTHER_SYSTEM, [finding])
        unknown = [finding]
    else:
        unknown = []
    if is_zero(sp.together(given - G)):
        return result(Verdict.CORRECT, [])
    Ne, De = sp.fraction(sp.cancel(G))
    Na, Da = sp.fraction(given)
    findings: list[Finding] = []
    de, da = sp.degree(De, s), sp.degree(Da, s)
    if de != da:
        findings.append(
            Finding(
                "order",
                (f"the order is wrong: expected {de} poles, got {da}: expected denominator ", De),
                expected=De,
                found=Da,
            )
        )
    if not _proportional(Da, De):
        exp = expected(red)
        matches = [v for v in _variants(red, exp) if _proportional(Da, v[2])]
        if matches:
            element, words, _ = matches[0]
            findings.append(
                Finding(
                    "poles_of_other_system",
                    (
                        f"the poles are those of the system with {words}: expected denominator ",
                        De,
                        ", got ",
                        Da,
                    ),
                    element=element,
                    expected=De,
                    found=Da,
                )
            )
        elif de == da:
            findings.append(
                Finding(
                    "poles",
                    ("the poles are wrong: expected denominator ", De, ", got ", Da),
                    expected=De,
                    found=Da,
                )
            )
    ne, na = sp.degree(Ne, s), sp.degree(Na, s)
    if na < ne:
        findings.append(
            Finding(
                "missing_zero",
                ("a zero is missing: expected numerator ", Ne, ", got ", Na),
                expected=Ne,
                found=Na,
            )
        )
    elif not _proportional(Na * De, Ne * Da) and not _proportional(Na, Ne):
        findings.append(
            Finding(
                "zeros",
                ("the zeros are wrong: expected numerator ", Ne, ", got ", Na),
                expected=Ne,
                found=Na,
            )
        )
    if De.subs(s, 0) != 0 and Da.subs(s, 0) != 0:
        g0, a0 = sp.cancel(Ne.subs(s, 0) / De.subs(s, 0)), sp.cancel(Na.subs(s, 0) / Da.subs(s, 0))
        if not is_zero(g0 - a0):
            findings.append(
                Finding(
                    "dc_gain",
                    ("the DC gain is wrong: expected ", g0, ", got ", a0),
                    expected=g0,
                    found=a0,
                )
            )
    if not findings:
        factor = sp.factor(sp.cancel(given / G))
        findings.append(
            Finding(
                "gain_factor",
                ("the transfer function is ", factor, " times the expected ", G),
                expected=G,
                found=given,
            )
        )
    return result(Verdict.INCORRECT, [*findings, *unknown])
