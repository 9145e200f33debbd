r"""Check a student's answer against a system: say which element's term is wrong.

:func:`check` reads an answer (equations of motion, a transfer function, or
the matrices M, C, K) with the whitelist answer grammar
(:mod:`eomgen.checking.answer`), normalizes it (terms on either side, a common
factor, another equation order, a dependent node as coordinate, a coordinate
measured the other way) and compares it term by term with the EOM, whose
every coefficient is traced to the elements that put it there
(:func:`eomgen.derivation.contributions.contributions`). The result says
*what* is wrong: "the term of spring k2 in the equation of x1 has the wrong
sign", "the inertia of J reflected through mesh is missing", "the lever ratio
is inverted".

Examples
--------
>>> import eomgen as eg
>>> sdof = eg.load("systems/sdof.toml")
>>> eg.check("m*x'' + c*x' + k*x = F", sdof).verdict
<Verdict.CORRECT: 'correct'>
>>> print(eg.check("m*x'' + c*x' - k*x = F", sdof).findings[0].text)
the term of spring k in the equation of x has the wrong sign: expected k*x, got -k*x
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence

from eomgen.checking.answer import parse_equation, parse_transfer, vocabulary
from eomgen.checking.equations import check_rows
from eomgen.checking.mck import check_mck
from eomgen.checking.result import CheckResult, Finding, Verdict
from eomgen.checking.transfer import check_transfer
from eomgen.derivation import EOM, Derivation
from eomgen.errors import ExpressionError
from eomgen.kinematics import Reduction, reduce
from eomgen.model import System
from eomgen.model.declare import load

__all__ = ["CheckResult", "Finding", "Verdict", "check", "reduction_of"]

_TRANSFER = re.compile(r"^\s*[^\W\d]\w*\s*\(\s*s\s*\)")


def reduction_of(model: System | Derivation | EOM | Reduction | str | os.PathLike) -> Reduction:
    """Return the reduction behind a system (or system file), derivation or EOM.

    Examples
    --------
    >>> reduction_of("systems/sdof.toml").names
    ('x',)
    """
    if isinstance(model, str | os.PathLike):
        model = load(model)
    if isinstance(model, Reduction):
        return model
    if isinstance(model, Derivation):
        model = model.eom
    if isinstance(model, EOM):
        if model.reduction is None:
            msg = "this EOM does not carry its reduction; check against the system"
            raise ExpressionError(msg)
        return model.reduction
    return reduce(model)


def _equations(answer: str | Sequence[str]) -> list[str]:
    texts = [answer] if isinstance(answer, str) else list(answer)
    out: list[str] = []
    for text in texts:
        if not isinstance(text, str):
            msg = f"answer: expected text, got {type(text).__name__}"
            raise ExpressionError(msg)
        out.extend(p for p in re.split(r"[;\n]", text) if p.strip())
    if not out:
        msg = "answer: empty"
        raise ExpressionError(msg)
    return out


def check(
    answer: str | Sequence[str] | Mapping[str, str],
    model: System | Derivation | EOM | Reduction | str | os.PathLike,
    *,
    input: str | None = None,
    output: str | None = None,
) -> CheckResult:
    """Check an answer against a system and say what is wrong, element by element.

    Parameters
    ----------
    answer : str, sequence of str, or mapping
        Equations of motion (one string per equation, or one string with the
        equations separated by ``;`` or new lines), e.g. ``"m*x'' + c*x' +
        k*x = F"``; a transfer function ``"X(s)/F(s) = 1/(m*s^2 + c*s + k)"``;
        or ``{"M": ..., "C": ..., "K": ...}`` with matrices as text.
    model : System, Derivation, EOM, Reduction or path
        What the answer should describe (a path is loaded as a system file).
    input, output : str, optional
        For a transfer function: its input and output (default: from the
        answer's left side, ``X(s)/F(s)``).

    Returns
    -------
    CheckResult
        The verdict, the normalizations applied, and the findings.

    Raises
    ------
    ExpressionError
        For answer text the parser refuses (nothing is evaluated).

    Examples
    --------
    >>> import eomgen as eg
    >>> hoist = eg.load("systems/4.4_hoist.toml")
    >>> r = eg.check("M*X'' = 2*R*tau/(r*(r1 + r2)) - M*g*sin(beta)", hoist)
    >>> r.findings[0].kind
    'reflected_inertia_missing'
    >>> eg.check("X(s)/F(s) = 1/(m*s^2 + c*s + k)", eg.load("systems/sdof.toml")).verdict
    <Verdict.CORRECT: 'correct'>
    """
    red = reduction_of(model)
    vocab = vocabulary(red)
    if isinstance(answer, Mapping):
        return check_mck(answer, red, vocab)
    texts = _equations(answer)
    if len(texts) == 1 and (input or output or _TRANSFER.match(texts[0].split("=")[0])):
        return check_transfer(parse_transfer(texts[0], vocab), red, input=input, output=output)
    parsed = [
        parse_equation(x, vocab, context=f"answer equation {i + 1}" if len(texts) > 1 else "answer")
        for i, x in enumerate(texts)
    ]
    foreign = tuple(
        dict.fromkeys(
            n for p in parsed for n in p.foreign if n not in {x for p2 in parsed for x in p2.timed}
        )
    )
    timed = tuple(dict.fromkeys(n for p in parsed for n in p.timed))
    nodes = tuple(dict.fromkeys(n for p in parsed for n in p.nodes))
    return check_rows(
        [p.text for p in parsed],
        [p.residual for p in parsed],
        red,
        foreign=foreign,
        timed=timed,
        nodes=nodes,
    )
