"""The transfer-function summary of ``eomgen tf``: H(s), poles, zeros, DC gain, and numbers.

:func:`transfer_report` decides which engine functions to call (derive,
linearize, transfer, and ``TransferFunction.subs`` when every parameter has a
value); the numeric poles and zeros are the roots of the bound polynomials'
coefficients, as eigenvalues of the companion matrix with the round-off
removed (:func:`eomgen.numeric.roundoff.roots`: a free mode's root is exactly 0). Symbolic poles are given up to degree
``max_degree`` (a quartic's closed form is too long to read).

Examples
--------
>>> import eomgen as eg
>>> import sympy as sp
>>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
...                         eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
>>> m, c, k = sp.symbols("m c k", positive=True)
>>> r = transfer_report(car, values={m: 1.0, c: 2.0, k: 5.0})
>>> poles = sorted(r.transfers[0].numeric_poles, key=lambda p: p.imag)
>>> [complex(round(p.real, 9), round(p.imag, 9)) for p in poles]  # roots of s^2 + 2 s + 5
[(-1-2j), (-1+2j)]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from eomgen.derivation import derive, lagrange
from eomgen.errors import EomgenError, ModelError
from eomgen.linear import TransferFunction, transfer
from eomgen.model import System
from eomgen.model.roles import gain_unit, input_role
from eomgen.model.units import convert
from eomgen.notation import s
from eomgen.numeric.units import unit_of_quantity
from eomgen.present.blocks import (
    Block,
    Document,
    Equations,
    Heading,
    Inline,
    Math,
    Number,
    Paragraph,
    Text,
    Unit,
    line,
)
from eomgen.present.document import document, listed
from eomgen.present.forms import ratio_rows, signal, tf_label, tf_rows
from eomgen.present.report import MAX_COORDINATES, io_pairs, linear_model

__all__ = ["Transfer", "TransferReport", "transfer_report"]


@dataclass(frozen=True, slots=True)
class Transfer:
    """One transfer function with its poles, zeros and DC gain, symbolic and numeric."""

    tf: TransferFunction
    poles: tuple[sp.Expr, ...] | None
    zeros: tuple[sp.Expr, ...] | None
    roots_note: str
    dc_gain: sp.Expr
    numeric: TransferFunction | None = None
    numeric_poles: tuple[complex, ...] = ()
    numeric_zeros: tuple[complex, ...] = ()
    numeric_dc_gain: complex | None = None
    gain_unit: str = ""  # SI unit of the gain, output per input (m/N)


@dataclass(frozen=True, slots=True)
class TransferReport:
    """The transfer functions asked for; ``missing`` lists parameters without values."""

    system_name: str
    note: str
    transfers: tuple[Transfer, ...]
    missing: tuple[str, ...] = ()


def _roots(p: sp.Expr) -> tuple[complex, ...]:
    """The roots of a bound polynomial, round-off removed (a free mode's root is exactly 0)."""
    from eomgen.numeric.roundoff import roots

    coeffs = [complex(c).real for c in sp.Poly(p, s).all_coeffs()]
    return tuple(complex(r) for r in roots(np.array(coeffs))) if len(coeffs) > 1 else ()


def _one(tf: TransferFunction, values: Mapping[sp.Symbol, float], max_degree: int) -> Transfer:
    poles = zeros = None
    notes = []
    # poles and zeros each when their polynomial is of low enough degree (a quartic
    # denominator does not hide the zeros of a quadratic numerator)
    for which, degree in (("poles", tf.order), ("zeros", sp.Poly(tf.num, s).degree())):
        if degree > max_degree:
            notes.append(f"Symbolic {which} are given up to degree {max_degree}.")
            continue
        try:
            found = tuple(tf.poles() if which == "poles" else tf.zeros())
        except EomgenError as err:
            notes.append(str(err))
            continue
        if which == "poles":
            poles = found
        else:
            zeros = found
    note = " ".join(notes)
    dc = tf.dc_gain()
    free = (tf.num.free_symbols | tf.den.free_symbols) - {s}
    if not free <= set(values):
        return Transfer(tf, poles, zeros, note, dc)
    num = tf.subs(dict(values))
    gain = complex(num.dc_gain()) if num.den.subs(s, 0) != 0 else None
    return Transfer(
        tf,
        poles,
        zeros,
        note,
        dc,
        num,
        _roots(num.den),
        _roots(num.num) if num.num.has(s) else (),
        gain,
    )


def transfer_report(
    system: System,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
    *,
    values: Mapping[sp.Symbol, float] | None = None,
    max_degree: int = 2,
) -> TransferReport:
    """Return the transfer functions from ``inputs`` to ``outputs`` (default: all pairs).

    Parameters
    ----------
    system : System
        The system.
    inputs, outputs : sequence of str, optional
        Input names and output specifications (see :func:`eomgen.linear.output`);
        by default every input and the system's outputs (or its coordinates).
    values : mapping, optional
        Parameter values (SI); when they cover a transfer function it is also
        given with numbers.
    max_degree : int
        Give symbolic poles and zeros only up to this degree.

    Returns
    -------
    TransferReport

    Raises
    ------
    ModelError
        Beyond :data:`~eomgen.present.report.MAX_COORDINATES` coordinates (the
        transfer functions are not formed, as in the derive document), naming
        ``eomgen analyze`` and ``eomgen bode --at`` instead.

    Examples
    --------
    >>> import eomgen as eg
    >>> disk = eg.System("disk", (eg.Inertia("J", at="theta"), eg.Torque("tau", at="theta"),
    ...     eg.RotationalDamper("b", between=("theta", eg.GROUND))),
    ...     coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),))
    >>> r = transfer_report(disk, outputs=["omega"])
    >>> r.transfers[0].poles, r.missing
    ((-b/J,), ('J', 'b'))
    """
    eom = derive(system, method=lagrange).eom
    lin, note = linear_model(eom)
    if lin is None:
        return TransferReport(system.name, note, ())
    if lin.n > MAX_COORDINATES:  # as the derive document: its expansion is about 4^N terms
        msg = (
            f"'{system.name}' has {lin.n:,} coordinates: its transfer functions are not "
            f"formed beyond {MAX_COORDINATES} (too large to print); instead: eomgen analyze "
            "(poles, zeros, DC gain by numbers) or eomgen bode --at W1,W2,... (|H| at given "
            "frequencies)"
        )
        raise ModelError(msg)
    ins, outs = io_pairs(system, lin, None)
    values = dict(values or {})
    out = []
    for u in inputs or ins:
        for y in outputs or outs:
            tf = transfer(lin, u, y)
            unit = gain_unit(unit_of_quantity(tf.quantity), input_role(system, u))
            out.append(replace(_one(tf, values, max_degree), gain_unit=unit))
    used = set().union(*((t.tf.num.free_symbols | t.tf.den.free_symbols) for t in out)) - {s}
    missing = tuple(sorted(x.name for x in used if x not in values))
    return TransferReport(system.name, note, tuple(out), missing)


def _complex(z: complex, pm: bool = False) -> list[Inline]:
    """A complex number as inline parts; ``pm`` writes ``a ± bj`` for a conjugate pair."""
    if abs(z.imag) <= 1e-12 * max(1.0, abs(z.real)):
        return [Number(z.real)]
    sign = " ± " if pm else (" + " if z.imag > 0 else " − ")
    return [Number(z.real), Text(sign), Number(abs(z.imag)), Math(sp.Symbol("j"))]


def _roots_line(roots: Sequence[complex]) -> list[Inline]:
    """The roots, a conjugate pair written once as ``a ± bj``; ``none`` when empty."""
    left = sorted(roots, key=lambda z: (z.real, -z.imag))
    parts: list[Inline] = []
    while left:
        z = left.pop(0)
        pair = next((w for w in left if abs(w - z.conjugate()) <= 1e-9 * max(1.0, abs(z))), None)
        if pair is not None and abs(z.imag) > 1e-12 * max(1.0, abs(z.real)):
            left.remove(pair)
        if parts:
            parts.append(Text(", "))
        parts += _complex(z, pm=pair is not None)
    return parts or [Text("none")]


def _rounded(e: sp.Expr) -> sp.Expr:
    """``e`` with its floats shown to six significant digits (integers as integers)."""

    def short(f: sp.Float) -> sp.Expr:
        x = float(f"{float(f):.6g}")
        return sp.Integer(int(x)) if x.is_integer() and abs(x) < 1e15 else sp.Float(x, 6)

    return e.xreplace({f: short(f) for f in e.atoms(sp.Float)})


def _values(items: Sequence[sp.Basic]) -> list[object]:
    return listed(items) if items else ["none"]


def _gain(t: Transfer, units: str) -> list[Inline]:
    """The numeric DC gain followed by its unit, in ``units`` (in/lbf for US)."""
    g = complex(t.numeric_dc_gain)  # type: ignore[arg-type]
    if abs(g.imag) > 1e-12 * max(1.0, abs(g)) or not t.gain_unit:
        return _complex(g)
    value, unit = convert(g.real, t.gain_unit, units)
    return [Number(value), Unit(" " + unit)]


@document.register
def _(rep: TransferReport, *, units: str = "SI") -> Document:
    blocks: list[Block] = [Heading(1, line("Transfer functions"))]
    if rep.note:
        blocks.append(Paragraph(line(rep.note)))
    for t in rep.transfers:
        tf = t.tf
        blocks += [
            Heading(2, line("From ", signal(tf.input), " to ", signal(tf.output))),
            Equations(tf_rows(tf)),
            Paragraph(line(f"The input–output equation is of order {tf.order}.")),
        ]
        roots: list[object] = []
        if t.poles is not None:
            roots += ["Poles: ", *_values(t.poles), ". "]
        if t.zeros is not None:
            roots += ["Zeros: ", *_values(t.zeros), "."]
        if roots:
            blocks.append(Paragraph(line(*roots)))  # type: ignore[arg-type]
        if t.roots_note:
            blocks.append(Paragraph(line(t.roots_note)))
        gain = line("unbounded (a pole at ", s, " = 0)") if t.dc_gain == sp.zoo else line(t.dc_gain)
        blocks.append(Paragraph(line("DC gain: ", *gain, ".")))
        if t.numeric is None:
            continue
        blocks += [
            Paragraph(line("With the parameter values:")),
            Equations(ratio_rows(tf_label(tf), _rounded(t.numeric.num), _rounded(t.numeric.den))),
        ]
        dc = [Text("unbounded")] if t.numeric_dc_gain is None else _gain(t, units)
        per_s = [Unit(" 1/s")]
        blocks.append(
            Paragraph(
                (
                    Text("Poles: "),
                    *_roots_line(t.numeric_poles),
                    *(per_s if t.numeric_poles else []),
                    Text(". Zeros: "),
                    *_roots_line(t.numeric_zeros),
                    *(per_s if t.numeric_zeros else []),
                    Text(". DC gain: "),
                    *dc,
                    Text("."),
                )
            )
        )
    if rep.missing and rep.transfers:
        blocks.append(
            Paragraph(
                line("No numbers: these parameters have no value: " + ", ".join(rep.missing) + ".")
            )
        )
    return Document(rep.system_name, tuple(blocks))
