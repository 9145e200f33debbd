r"""Check an answer given as the matrices :math:`M`, :math:`C`, :math:`K`.

Each matrix is text: ``"[[m1, 0], [0, m2]]"``, ``"m1, 0; 0, m2"`` or, for one
coordinate, ``"m"``; its entries are read by the whitelist parser, and rows
and columns follow the order of the system's coordinates. The matrices become
the rows :math:`M\ddot q + C\dot q + Kq` and are checked like equations, on
those terms only (the inputs and constant loads are not part of the answer);
each row may carry a common factor, but the order is fixed.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

import sympy as sp

from eomgen.checking.answer import Vocabulary, _normalize, _Resolver
from eomgen.checking.equations import check_rows
from eomgen.checking.result import CheckResult
from eomgen.errors import ExpressionError
from eomgen.expr import parse_expression
from eomgen.kinematics import Reduction
from eomgen.notation import t

__all__ = ["check_mck", "parse_matrix"]

_ROW_BREAK = re.compile(r"\]\s*,\s*\[")


def _top_level_split(text: str, sep: str) -> list[str]:
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif ch == sep and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return parts


def parse_matrix(text: str, n: int, vocab: Vocabulary, *, name: str = "M") -> sp.ImmutableMatrix:
    """Parse an ``n`` by ``n`` matrix of parameters.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.checking.answer import vocabulary
    >>> v = vocabulary(eg.reduce(eg.load("systems/4.18_two_mass.toml")))
    >>> parse_matrix("[[m1, 0], [0, m2]]", 2, v)
    Matrix([
    [m1,  0],
    [ 0, m2]])
    >>> parse_matrix("k1 + k2, -k2; -k2, k2", 2, v, name="K")[0, 1]
    -k2
    """
    body = _normalize(text, f"--mck {name}").strip()
    if body.startswith("[[") and body.endswith("]]"):
        rows = _ROW_BREAK.split(body[2:-2])
    elif body.startswith("[") and body.endswith("]") and n == 1:
        rows = [body[1:-1]]
    else:
        rows = body.split(";")
    resolve = _Resolver(vocab, laplace=True)
    cells = [
        [parse_expression(c, resolve, context=f"--mck {name}") for c in _top_level_split(r, ",")]
        for r in rows
    ]
    if len(cells) != n or any(len(r) != n for r in cells):
        shape = f"{len(cells)} rows of " + "/".join(str(len(r)) for r in cells)
        msg = f"--mck {name}: expected a {n} by {n} matrix (the coordinates), got {shape}"
        raise ExpressionError(msg)
    return sp.ImmutableMatrix(cells)


def check_mck(matrices: Mapping[str, str], red: Reduction, vocab: Vocabulary) -> CheckResult:
    r"""Check :math:`M`, :math:`C`, :math:`K` given as text (a missing one means zero).

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.checking.answer import vocabulary
    >>> red = eg.reduce(eg.load("systems/sdof.toml"))
    >>> check_mck({"M": "m", "C": "c", "K": "-k"}, red, vocabulary(red)).findings[0].kind
    'wrong_sign'
    """
    unknown = sorted(set(matrices) - {"M", "C", "K"})
    if unknown:
        msg = f"--mck: unknown matrix {unknown[0]!r} (give M=..., C=..., K=...)"
        raise ExpressionError(msg)
    n = red.dof
    zero = sp.zeros(n, n)
    M, C, K = (
        parse_matrix(matrices[k], n, vocab, name=k) if k in matrices else zero for k in "MCK"
    )
    q = red.q
    rows = [
        sum(
            (
                M[j, l_] * q[l_].diff(t, 2) + C[j, l_] * q[l_].diff(t) + K[j, l_] * q[l_]
                for l_ in range(n)
            ),
            sp.Integer(0),
        )
        for j in range(n)
    ]
    keys = {x for qi in q for x in (qi, qi.diff(t), qi.diff(t, 2))}
    texts = tuple(f"{k} = {v}" for k, v in matrices.items())
    return check_rows(texts, rows, red, keep=keys.__contains__, fixed=True, kind="mck")
