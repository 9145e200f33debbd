r"""Binding a large linear model to ``scipy.sparse``: M, C, K from their nonzeros, never dense.

:func:`bind_sparse` substitutes the parameter values into the nonzeros of a
:class:`~eomgen.linear.LinearModel`'s M, C, K and input matrices (read with
``todok()``, so a sympy ``SparseMatrix`` is never expanded) and returns a
:class:`SparseLinearModel` of CSR matrices. Each distinct entry (``k``,
``2*k``, ``-k``) is evaluated once, exactly (values as rationals, as
:func:`eomgen.bind` does), then rounded to double. Memory and time are
proportional to the nonzeros: a network of 33,333 masses binds in about a
second and 10 MB, where its dense M, C, K would take 27 GB.

:func:`output_vectors` gives an output's rows (``cq``, ``cv``, ``ca``) and
direct terms the same way, for :func:`eomgen.numeric.sparse_modes.transfer_at`.

Examples
--------
>>> import eomgen as eg
>>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
...                         eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
>>> lin = eg.linearize(eg.derive(car).eom)
>>> b = bind_sparse(lin, {"m": 500, "k": 5e4, "c": 2e3})
>>> b.K.toarray().tolist(), b.nnz
([[50000.0]], 3)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sps
import sympy as sp

from eomgen.errors import ModelError, UnboundParameterError
from eomgen.linear import LinearModel, output
from eomgen.linear.outputs import Coefficients
from eomgen.model import System
from eomgen.model.units import parameter_si
from eomgen.numeric.substitute import free_parameters
from eomgen.numeric.units import unit_of_quantity

__all__ = ["OutputVectors", "SparseLinearModel", "bind_sparse", "output_vectors"]


@dataclass(frozen=True, slots=True, eq=False)
class SparseLinearModel:
    r"""Numeric :math:`M\ddot q + C\dot q + Kq = B_0u + B_1\dot u + B_2\ddot u` as CSR matrices."""

    M: sps.csr_matrix
    C: sps.csr_matrix
    K: sps.csr_matrix
    B0: sps.csr_matrix
    B1: sps.csr_matrix
    B2: sps.csr_matrix
    names: tuple[str, ...]
    inputs: tuple[str, ...]
    values: tuple[tuple[str, float], ...] = ()
    title: str = ""
    #: The symbolic linear model it was bound from.
    source: LinearModel | None = field(default=None, repr=False)
    #: The exact values, for outputs bound later.
    exact: dict[sp.Symbol, sp.Expr] = field(default_factory=dict, repr=False)

    @property
    def coordinates(self) -> int:
        """The number of coordinates n (the state space has 2n states)."""
        return len(self.names)

    @property
    def nnz(self) -> int:
        """The nonzeros of M, C and K together."""
        return int(self.M.nnz + self.C.nnz + self.K.nnz)

    def input_index(self, name: str) -> int:
        """Return the column of input ``name``."""
        if name not in self.inputs:
            msg = (
                f"no input '{name}' of '{self.title}' (inputs: {', '.join(self.inputs) or 'none'})"
            )
            raise ModelError(msg)
        return self.inputs.index(name)

    def massless(self) -> int:
        """The number of coordinates without mass (a zero row of M)."""
        return int(np.count_nonzero(np.diff(self.M.indptr) == 0))


class _Evaluator:
    """Exact evaluation of entries, each distinct expression once."""

    def __init__(self, exact: dict[sp.Symbol, sp.Expr]) -> None:
        self.exact = exact
        self.cache: dict[sp.Expr, float] = {}

    def __call__(self, e: sp.Expr) -> float:
        try:
            return self.cache[e]
        except KeyError:
            value = self.cache[e] = float(e.xreplace(self.exact))
            return value

    def matrix(self, X: sp.MatrixBase) -> sps.csr_matrix:
        entries = X.todok()
        rows = np.fromiter((i for i, _ in entries), dtype=np.int64, count=len(entries))
        cols = np.fromiter((j for _, j in entries), dtype=np.int64, count=len(entries))
        vals = np.fromiter((self(v) for v in entries.values()), dtype=float, count=len(entries))
        out = sps.csr_matrix((vals, (rows, cols)), shape=X.shape)
        out.eliminate_zeros()
        return out

    def vector(self, exprs: Sequence[sp.Expr]) -> np.ndarray:
        out = np.zeros(len(exprs))
        nonzero = exprs.nonzero() if isinstance(exprs, Coefficients) else dict(enumerate(exprs))
        for i, e in nonzero.items():
            if e != 0:
                out[i] = self(sp.sympify(e))
        return out


def _values(lin: LinearModel, values: Mapping[Any, object] | System | None) -> dict[str, float]:
    red = lin.reduction
    system = values if isinstance(values, System) else (red.system if red is not None else None)
    given: dict[Any, object] = dict(values) if isinstance(values, Mapping) else {}
    if system is not None:
        return {x.name: v for x, v in system.values(given).items()}
    return {
        (k if isinstance(k, str) else getattr(k, "name", str(k))): parameter_si(str(k), v)
        for k, v in given.items()
    }


def bind_sparse(
    lin: LinearModel, values: Mapping[Any, object] | System | None = None
) -> SparseLinearModel:
    """Return ``lin`` with parameter values substituted, as ``scipy.sparse`` CSR matrices.

    Parameters
    ----------
    lin : LinearModel
        The symbolic linear model (its matrices may be dense or sparse sympy matrices).
    values : Mapping or System, optional
        As for :func:`eomgen.bind`: values keyed by name or symbol (numbers in
        SI, or strings with a unit), or a System; a model from a derivation
        starts from its own system's declared values.

    Raises
    ------
    UnboundParameterError
        Naming every parameter without a value.
    """
    by_name = _values(lin, values)
    free = free_parameters(lin)
    missing = sorted(x.name for x in free if x.name not in by_name)
    if missing:
        msg = f"cannot bind the linear model of '{lin.system_name}': no value for {', '.join(missing)}"
        raise UnboundParameterError(msg)
    exact: dict[sp.Symbol, sp.Expr] = {x: sp.Rational(by_name[x.name]) for x in free}
    ev = _Evaluator(exact)
    M, C, K, B0, B1, B2 = (ev.matrix(X) for X in (lin.M, lin.C, lin.K, lin.B0, lin.B1, lin.B2))
    return SparseLinearModel(
        M,
        C,
        K,
        B0,
        B1,
        B2,
        lin.names,
        tuple(u.func.__name__ for u in lin.inputs),
        tuple(sorted((x.name, float(by_name[x.name])) for x in free)),
        lin.system_name,
        lin,
        exact,
    )


@dataclass(frozen=True, slots=True)
class OutputVectors:
    """An output y = cq·q + cv·q' + ca·q'' + d0 u + d1 u' + d2 u'' for one input, as arrays."""

    label: str
    unit: str
    cq: np.ndarray
    cv: np.ndarray
    ca: np.ndarray
    d: tuple[float, float, float]


def output_vectors(model: SparseLinearModel, spec: str, input: str) -> OutputVectors:
    """Return the output ``spec`` (as in :func:`eomgen.linear.output`) for ``input`` as arrays.

    Examples
    --------
    >>> import eomgen as eg
    >>> s1 = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
    ...                      eg.Force("F", at="x")))
    >>> b = bind_sparse(eg.linearize(eg.derive(s1).eom), {"m": 1, "k": 4})
    >>> y = output_vectors(b, "velocity(x)", "F")
    >>> y.cq.tolist(), y.cv.tolist(), y.unit
    ([0.0], [1.0], 'm/s')
    """
    lin = model.source
    if lin is None:
        msg = "this sparse model has no symbolic source: bind a LinearModel"
        raise ModelError(msg)
    y = output(lin, spec)
    ev = _Evaluator(model.exact)
    try:
        cq, cv, ca = (ev.vector(v) for v in (y.cq, y.cv, y.ca))
        j = model.input_index(input)
        d = tuple(float(ev.vector((v[j],))[0]) for v in (y.d0, y.d1, y.dd))
    except TypeError:  # a symbol of the output without a value
        msg = f"output {y.label}: a parameter without a value"
        raise UnboundParameterError(msg) from None
    return OutputVectors(y.label, unit_of_quantity(y.quantity), cq, cv, ca, (d[0], d[1], d[2]))
