"""JSON output: :func:`to_json` returns plain dicts that :func:`json.dumps` accepts.

Every expression becomes ``{"text": ..., "latex": ...}`` (printed by
:func:`eomgen.notation.text` and :func:`eomgen.notation.latex`); a matrix of at most 400 entries is a list of rows of
such dicts, a larger one ``{"shape": [rows, columns], "nonzeros": [...]}`` with one
``{"row", "column", "text", "latex"}`` per nonzero entry (rows and columns counted
from 0), so the output of a large sparse model is proportional to its nonzeros;
numbers stay numbers.

Examples
--------
>>> import json
>>> import eomgen as eg
>>> s = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
>>> out = to_json(eg.derive(s).eom)
>>> out["equations"][0]["lhs"]["latex"], json.loads(json.dumps(out)) == out
('k x + m \\\\ddot{x}', True)
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any

import sympy as sp

from eomgen.derivation import EOM, Derivation, Step
from eomgen.linear import LinearModel, StateSpace, TransferFunction
from eomgen.model import System
from eomgen.notation import latex, text
from eomgen.present.forms import nonzeros
from eomgen.present.report import Report, TransferEntry
from eomgen.present.summary import TransferReport

__all__ = ["DENSE_ENTRIES", "expression", "to_json"]


#: A matrix with more entries than this is written by its nonzero entries.
DENSE_ENTRIES = 400


def expression(expr: object) -> dict[str, Any] | list[Any] | None:
    """Return ``{"text", "latex"}`` for an expression, nested lists for a small matrix.

    A matrix of more than :data:`DENSE_ENTRIES` entries is
    ``{"shape": [rows, columns], "nonzeros": [{"row", "column", "text", "latex"}, ...]}``
    (counted from 0, row by row); only its nonzeros are visited.

    Examples
    --------
    >>> expression(sp.Matrix([[sp.Symbol("k")]]))
    [[{'text': 'k', 'latex': 'k'}]]
    >>> big = expression(sp.SparseMatrix(30, 30, {(2, 5): sp.Symbol("k")}))
    >>> big["shape"], big["nonzeros"]
    ([30, 30], [{'row': 2, 'column': 5, 'text': 'k', 'latex': 'k'}])
    """
    if expr is None:
        return None
    if isinstance(expr, sp.MatrixBase):
        if expr.rows * expr.cols <= DENSE_ENTRIES:
            return [[expression(expr[i, j]) for j in range(expr.cols)] for i in range(expr.rows)]
        return {
            "shape": [expr.rows, expr.cols],
            "nonzeros": [{"row": i, "column": j, **_printed(v)} for (i, j), v in nonzeros(expr)],
        }
    if isinstance(expr, sp.Basic):
        return dict(_printed(expr))
    return {"text": text(expr), "latex": latex(expr)}


@functools.lru_cache(maxsize=1 << 18)
def _printed(expr: sp.Basic) -> dict[str, str]:
    """Both printings of an expression, once (the zeros of a matrix, a repeated term)."""
    return {"text": text(expr), "latex": latex(expr)}


def _matrix(X: object) -> sp.MatrixBase:
    return X if isinstance(X, sp.MatrixBase) else sp.Matrix(X)


def _column(items: object) -> list[Any]:
    return [expression(x) for x in items]  # type: ignore[attr-defined]


@functools.singledispatch
def to_json(obj: object) -> dict[str, Any]:
    """Return ``obj`` as a JSON-compatible dict.

    Parameters
    ----------
    obj : System, Derivation, EOM, LinearModel, StateSpace, TransferFunction or Report
        What to export.

    Returns
    -------
    dict

    Examples
    --------
    >>> to_json(1.5)
    Traceback (most recent call last):
      ...
    TypeError: eomgen cannot export an object of type float as JSON
    """
    msg = f"eomgen cannot export an object of type {type(obj).__name__} as JSON"
    raise TypeError(msg)


def _element(e: object) -> dict[str, Any]:
    from eomgen.model.schema import kind_of

    out: dict[str, Any] = {"name": e.name, "kind": kind_of(e)}  # type: ignore[attr-defined]
    for f in dataclasses.fields(e):  # type: ignore[arg-type]
        v = getattr(e, f.name)
        if f.name == "name" or v is None:
            continue
        out[f.name] = _field(v)
    return out


def _field(v: object) -> Any:
    """An element's field: an expression as text and LaTeX; a tuple (a bar's points
    ``(node, position)``) as a list of the same."""
    if isinstance(v, sp.Basic):
        return expression(v)
    if isinstance(v, tuple | list):
        return [_field(x) for x in v]
    return getattr(v, "value", v)


@to_json.register
def _(system: System) -> dict[str, Any]:
    return {
        "type": "system",
        "name": system.name,
        "source": system.source,
        "description": system.description,
        "gravity": expression(system.gravity),
        "parameters": [
            {
                "name": p.name,
                "description": p.description,
                "unit": p.unit,
                "value": p.value,
                "given": p.given,
                "symbol": expression(p.symbol),
            }
            for p in system.parameters
        ],
        "coordinates": [
            {
                "name": c.name,
                "kind": c.kind.value,
                "positive": c.positive,
                "gravity": expression(c.gravity),
                "velocity": c.velocity,
                "description": c.description,
            }
            for c in system.coordinates
        ],
        "elements": [_element(e) for e in system.elements],
        "inputs": [e.name for e in system.sources],
        "outputs": list(system.outputs),
    }


def _step(step: Step) -> dict[str, Any]:
    return {
        "title": step.title,
        "text": step.text,
        "kind": step.kind,
        "body": step.body,
        "forces": [
            {"label": f.label, "value": expression(f.value), "internal": f.internal}
            for f in step.forces
        ],
        "equations": [{"lhs": expression(e.lhs), "rhs": expression(e.rhs)} for e in step.equations],
    }


@to_json.register
def _(eom: EOM) -> dict[str, Any]:
    return {
        "type": "eom",
        "system": eom.system_name,
        "coordinates": list(eom.names),
        "inputs": [u.func.__name__ for u in eom.inputs],
        "linear": eom.is_linear,
        "equations": [{"lhs": expression(e.lhs), "rhs": expression(e.rhs)} for e in eom.equations],
        "mass_matrix": expression(_matrix(eom.mass_matrix)),
        "forcing": _column(eom.forcing),
    }


@to_json.register
def _(d: Derivation) -> dict[str, Any]:
    return {
        "type": "derivation",
        "method": d.method,
        "system": d.system_name,
        "steps": [_step(s) for s in d.steps],
        "eom": to_json(d.eom),
    }


@to_json.register
def _(lin: LinearModel) -> dict[str, Any]:
    point = lin.operating_point
    return {
        "type": "linear_model",
        "system": lin.system_name,
        "coordinates": list(lin.names),
        "inputs": [u.func.__name__ for u in lin.inputs],
        **{
            name: expression(_matrix(X))
            for name, X in (
                ("M", lin.M),
                ("C", lin.C),
                ("K", lin.K),
                ("B0", lin.B0),
                ("B1", lin.B1),
                ("B2", lin.B2),
                ("f0", lin.f0),
            )
        },
        "operating_point": None
        if point is None
        else [{"variable": expression(k), "value": expression(v)} for k, v in point.values],
    }


@to_json.register
def _(ss: StateSpace) -> dict[str, Any]:
    return {
        "type": "state_space",
        "system": ss.system_name,
        "states": _column(ss.states),
        "state_labels": list(ss.state_labels),
        "inputs": list(ss.inputs),
        "outputs": list(ss.outputs),
        **{name: expression(X) for name, X in (("A", ss.A), ("B", ss.B), ("C", ss.C), ("D", ss.D))},
    }


@to_json.register
def _(tf: TransferFunction) -> dict[str, Any]:
    return {
        "type": "transfer_function",
        "system": tf.system_name,
        "input": tf.input,
        "output": tf.output,
        "expr": expression(tf.expr),
        "num": expression(tf.num),
        "den": expression(tf.den),
        "order": tf.order,
    }


def _entry(e: TransferEntry) -> dict[str, Any]:
    return {
        "input": e.input,
        "output": e.output,
        "transfer_function": None if e.tf is None else to_json(e.tf),
        "note": e.note,
    }


@to_json.register
def _(r: Report) -> dict[str, Any]:
    return {
        "type": "report",
        "system": to_json(r.system),
        "derivations": [to_json(d) for d in r.derivations],
        "agree": r.agree,
        "eom": to_json(r.eom),
        "linear_model": None if r.linear is None else to_json(r.linear),
        "linear_note": r.linear_note,
        "order": r.order,
        "characteristic_polynomial": expression(r.characteristic),
        "characteristic_note": r.characteristic_note,
        "state_space": None if r.state_space is None else to_json(r.state_space),
        "state_space_note": r.state_space_note,
        "transfer_functions": [_entry(e) for e in r.transfers],
    }


def _complex(z: complex | None) -> dict[str, float] | None:
    return None if z is None else {"re": z.real, "im": z.imag}


@to_json.register
def _(rep: TransferReport) -> dict[str, Any]:
    return {
        "type": "transfer_report",
        "system": rep.system_name,
        "note": rep.note,
        "missing": list(rep.missing),
        "transfer_functions": [
            {
                **to_json(t.tf),
                "poles": None if t.poles is None else _column(t.poles),
                "zeros": None if t.zeros is None else _column(t.zeros),
                "roots_note": t.roots_note,
                "dc_gain": expression(t.dc_gain),
                "numeric": None
                if t.numeric is None
                else {
                    "expr": expression(t.numeric.expr),
                    "poles": [_complex(p) for p in t.numeric_poles],
                    "zeros": [_complex(z) for z in t.numeric_zeros],
                    "dc_gain": _complex(t.numeric_dc_gain),
                },
            }
            for t in rep.transfers
        ],
    }
