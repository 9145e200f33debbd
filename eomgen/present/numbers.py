"""Documents of the bound (numeric) models: transfer function, state space, linear model.

What ``print(eg.bind(H, car))`` and a notebook show: the numbers in SI, six
significant digits, with the poles, zeros and DC gain of a transfer function
each followed by its unit. Nothing is computed here beyond formatting: the
poles, zeros and gain are the bound model's own.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.present import to_text
>>> H = eg.bind(eg.transfer(eg.linearize(eg.derive(eg.problem("4.9")).eom), "F", "z"), eg.problem("4.9"))
>>> print(to_text(H).splitlines()[-1])
Poles: -2 ± 9.79796j 1/s. Zeros: none. DC gain: 2e-05 (m per unit of F).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import sympy as sp

from eomgen.notation import s
from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction
from eomgen.present.blocks import Block, Document, Equations, Inline, Paragraph, Text, Unit, line
from eomgen.present.document import document
from eomgen.present.forms import FEEDTHROUGH, OUTPUT_MATRIX, matrix_blocks, ratio_rows, signal

__all__ = ["complex_text", "number", "roots_line"]


def number(value: float) -> sp.Float | sp.Integer:
    """Return ``value`` as a sympy number of six significant digits (an integer when it is one).

    Examples
    --------
    >>> number(50000.0), number(0.123456789)
    (50000, 0.123457)
    """
    v = float(value)
    if v.is_integer() and abs(v) < 1e15:
        return sp.Integer(int(v))
    shown = f"{v:.6g}"
    digits = len(shown.split("e")[0].replace("-", "").replace(".", "").lstrip("0"))
    return sp.Float(shown, max(digits, 2 if "e" in shown else 1))


def _poly(coeffs: Sequence[float]) -> sp.Expr:
    c = list(np.real_if_close(np.asarray(coeffs)))
    n = len(c) - 1
    return sp.Add(*(number(float(np.real(x))) * s ** (n - i) for i, x in enumerate(c) if x != 0))


def complex_text(z: complex) -> str:
    """Return a root as text: ``-2``, ``-2 ± 9.79796j`` for the upper of a pair.

    Examples
    --------
    >>> complex_text(complex(-2, 9.797958971)), complex_text(-0.5)
    ('-2 ± 9.79796j', '-0.5')
    """
    z = complex(z)
    if abs(z.imag) <= 1e-12 * (1 + abs(z)):
        return f"{z.real:.6g}"
    return f"{z.real:.6g} ± {abs(z.imag):.6g}j"


def roots_line(roots: Sequence[complex]) -> str:
    """Return roots as text, each complex pair once (the one with positive imaginary part).

    Examples
    --------
    >>> roots_line([complex(-1, 2), complex(-1, -2), -3.0]), roots_line([])
    ('-1 ± 2j, -3', 'none')
    """
    shown = [complex(r) for r in roots if complex(r).imag >= -1e-12 * (1 + abs(complex(r)))]
    shown.sort(key=lambda r: (-r.real, r.imag))
    return ", ".join(complex_text(r) for r in shown) or "none"


@document.register
def _(H: BoundTransferFunction, *, units: str = "SI") -> Document:
    label = (
        sp.Function(H.output)(s) / sp.Function(H.input)(s)
        if (H.output.isidentifier() and H.input.isidentifier())
        else sp.Function("H")(s)
    )
    gain = H.dc_gain()
    facts: list[Inline] = [
        Text(f"Poles: {roots_line(H.poles)}"),
        Unit(" 1/s") if len(H.poles) else Text(""),
    ]
    facts += [Text(f". Zeros: {roots_line(H.zeros)}"), Unit(" 1/s") if len(H.zeros) else Text("")]
    per = f" ({H.unit} per unit of {H.input})" if H.unit else ""
    facts += [Text(f". DC gain: {gain:.6g}{per}.")]
    blocks: list[Block] = [
        Paragraph(
            line("From ", signal(H.input), " to ", signal(H.output), ", with numbers in SI:")
        ),
        Equations(ratio_rows(label, _poly(H.num), _poly(H.den))),
        Paragraph(tuple(facts)),
    ]
    return Document(H.title or f"{H.output}/{H.input}", tuple(blocks))


def _matrix(X: Any) -> sp.MatrixBase:
    """The numbers of an array (dense, or scipy sparse) as a sympy matrix of their nonzeros."""
    if hasattr(X, "tocoo"):  # a scipy sparse matrix: its nonzeros only
        coo = X.tocoo()
        rows, cols, vals = coo.row, coo.col, coo.data
        shape = coo.shape
    else:
        dense = np.atleast_2d(np.asarray(X, dtype=float))
        rows, cols = np.nonzero(dense)
        vals, shape = dense[rows, cols], dense.shape
    entries = {(int(i), int(j)): number(v) for i, j, v in zip(rows, cols, vals, strict=True) if v}
    return sp.ImmutableSparseMatrix(shape[0], shape[1], entries)


@document.register
def _(ss: BoundStateSpace, *, units: str = "SI") -> Document:
    outs = ", ".join(
        f"{o} [{u}]" if u else o
        for o, u in zip(ss.outputs, ss.units or [""] * len(ss.outputs), strict=False)
    )
    blocks: list[Block] = [
        Paragraph(
            line(
                f"State space with numbers in SI ({len(ss.states)} states: {', '.join(ss.states)}; "
                f"inputs: {', '.join(ss.inputs) or 'none'}; outputs: {outs or 'none'}):"
            )
        ),
        *matrix_blocks(
            (
                ("A", _matrix(ss.A)),
                ("B", _matrix(ss.B)),
                (OUTPUT_MATRIX, _matrix(ss.C)),
                (FEEDTHROUGH, _matrix(ss.D)),
            )
        ),
        Paragraph(line(f"Poles: {roots_line(ss.poles())}", Unit(" 1/s"), ".")),
    ]
    return Document(ss.title or "State space", tuple(blocks))


def _size(X: Any) -> int:
    return int(np.prod(X.shape)) if hasattr(X, "tocoo") else int(np.size(X))


def _any(X: Any) -> bool:
    return bool(X.count_nonzero()) if hasattr(X, "tocoo") else bool(np.any(np.asarray(X) != 0))


@document.register
def _(lin: BoundLinearModel, *, units: str = "SI") -> Document:
    mats = [
        ("M", lin.M),
        ("C", lin.C),
        ("K", lin.K),
        ("B_0", lin.B0),
        ("B_1", lin.B1),
        ("B_2", lin.B2),
    ]
    shown = [(n, _matrix(X)) for n, X in mats if _size(X) and (n in "MCK" or _any(X))]
    rates = {"B_0": "u", "B_1": "u'", "B_2": "u''"}
    rhs = " + ".join(f"{n} {rates[n]}" for n, _ in shown if n in rates) or "0"
    blocks: list[Block] = [
        Paragraph(
            line(
                f"The linear model M q'' + C q' + K q = {rhs} with numbers in SI "
                f"(q = {', '.join(lin.names)}; u = {', '.join(lin.inputs) or 'none'}):"
            )
        ),
        *matrix_blocks(shown),
    ]
    return Document(lin.title or "Linear model", tuple(blocks))
