r"""The bound models: numeric transfer functions, linear models and state spaces.

A *bound* model holds numpy arrays (read-only) with the labels and units of
its signals, the parameter values it was bound with (``values``: name, SI
value) and its provenance (``source``): the symbolic model it was bound from,
or, for a state space, the bound transfer function or linear model it was
realized from. :func:`eomgen.bind` makes them
(:mod:`eomgen.numeric.bind`); this module knows nothing of binding values
beyond substituting the ones a model already holds.

Examples
--------
>>> H = BoundTransferFunction.from_coefficients([1], [500, 2000, 5e4], input="F", output="z")
>>> ss = H.state_space()
>>> ss.poles().round(6).tolist(), isinstance(ss.source, BoundTransferFunction)
([(-2+9.797959j), (-2-9.797959j)], True)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any, TypeAlias

import numpy as np
import numpy.typing as npt
import sympy as sp

from eomgen import display
from eomgen.derivation import EOM
from eomgen.errors import ModelError
from eomgen.linear import LinearModel, StateSpace, TransferFunction, output, state_space
from eomgen.notation import s
from eomgen.numeric.dense_cost import check, state_space_cost
from eomgen.numeric.lti import dc_gain_matrix, realization
from eomgen.numeric.polynomials import coefficients_and_roots
from eomgen.numeric.roundoff import eigenvalues
from eomgen.numeric.substitute import (
    Exact,
    frozen_array,
    numeric_matrix,
    numeric_values,
    symbol_values,
)
from eomgen.numeric.units import unit_of_quantity

__all__ = [
    "BoundEOM",
    "BoundLinearModel",
    "BoundModel",
    "BoundStateSpace",
    "BoundTransferFunction",
    "Model",
    "ParameterValues",
    "StateSpaceSource",
    "SymbolicModel",
    "Values",
    "bound_state_space",
]

#: Bound parameter values: (name, SI value) pairs, sorted by name.
Values: TypeAlias = tuple[tuple[str, float], ...]


@dataclass(frozen=True, slots=True, eq=False)
class BoundTransferFunction(display.Shown):
    r"""A numeric SISO transfer function :math:`H(s) = k\,\prod(s - z_i)/\prod(s - p_i)`.

    ``num`` and ``den`` are coefficients in s, highest power first, with a
    monic denominator (for interoperability: evaluating them is inaccurate
    beyond about 8 states); ``zeros``, ``poles`` and ``gain`` are computed to
    full precision and are what :meth:`evaluate` uses.

    Examples
    --------
    >>> H = BoundTransferFunction.from_coefficients([1], [500, 2000, 5e4], output="z", input="F")
    >>> round(float(abs(H.evaluate(10j))) * 2000 * 10, 12)  # at omega_n, |H| = 1/(c omega_n)
    1.0
    """

    num: np.ndarray
    den: np.ndarray
    zeros: np.ndarray
    poles: np.ndarray
    gain: float
    input: str = "u"
    output: str = "y"
    unit: str = ""
    values: Values = ()
    title: str = ""
    #: The symbolic transfer function it was bound from (None when built from coefficients).
    source: TransferFunction | None = field(default=None, repr=False)

    @classmethod
    def from_coefficients(
        cls,
        num: npt.ArrayLike,
        den: npt.ArrayLike,
        *,
        input: str = "u",
        output: str = "y",
        unit: str = "",
    ) -> BoundTransferFunction:
        """Build from coefficient lists in s (highest power first); common factors are cancelled."""
        expr = [
            sp.Add(*(sp.Rational(float(c)) * s**k for k, c in enumerate(reversed(list(p)))))
            for p in (np.atleast_1d(num), np.atleast_1d(den))
        ]
        num_c, den_c, zeros, poles, gain = coefficients_and_roots(expr[0], expr[1])
        return cls(
            frozen_array(num_c, 1), frozen_array(den_c, 1), zeros, poles, gain, input, output, unit
        )

    @property
    def order(self) -> int:
        """The degree of the denominator."""
        return len(self.den) - 1

    def dc_gain(self) -> float:
        """Return H(0) (``inf`` for an uncancelled pole at s = 0)."""
        if self.den[-1] != 0:
            return float(self.num[-1] / self.den[-1])
        if self.num[-1] == 0:  # only left when the coefficients are not exact
            return float(np.polyval(self.num[:-1], 0) / np.polyval(self.den[:-1], 0))
        return math.copysign(math.inf, self.num[-1] * self.den[np.flatnonzero(self.den)[-1]])

    def evaluate(self, points: npt.ArrayLike) -> np.ndarray:
        """Return H at complex ``points`` (factored form: accurate at any order)."""
        x = np.asarray(points, dtype=complex)
        out = np.full(x.shape, self.gain, dtype=complex)
        zeros, poles = list(self.zeros), list(self.poles)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
            while zeros or poles:  # a zero and a pole at a time: no spurious overflow
                if zeros:
                    out *= x - zeros.pop()
                if poles:
                    out /= x - poles.pop()
        out[np.isinf(out) | (np.isnan(out) & ~np.isnan(x))] = np.inf  # at an undamped pole
        return out

    def state_space(self) -> BoundStateSpace:
        """Return a balanced companion realization (for time responses)."""
        A, B, C, D = realization(self.num, self.den, name=f"{self.output}/{self.input}")
        return BoundStateSpace(
            A,
            B,
            C,
            D,
            tuple(f"x{i}" for i in range(len(A))),
            (self.input,),
            (self.output,),
            (self.unit,),
            self.values,
            self.title,
            self,
        )


@dataclass(frozen=True, slots=True, eq=False)
class BoundLinearModel(display.Shown):
    r"""Numeric :math:`M\ddot q + C\dot q + Kq = B_0u + B_1\dot u + B_2\ddot u + f_0`."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    B0: np.ndarray
    B1: np.ndarray
    B2: np.ndarray
    f0: np.ndarray
    names: tuple[str, ...]
    inputs: tuple[str, ...]
    values: Values = ()
    title: str = ""
    #: The symbolic linear model it was bound from.
    source: LinearModel | None = field(default=None, repr=False)

    def state_space(
        self, outputs: list[str] | None = None, inputs: list[str] | None = None
    ) -> BoundStateSpace:
        """Return the numeric state space (numpy directly when every coordinate has mass).

        Outputs are specs as in :func:`eomgen.linear.output`; by default every coordinate.
        Massless coordinates, velocity inputs and input rates go through the
        symbolic :func:`eomgen.linear.state_space` with the numbers substituted.
        """
        lin = self.source
        if lin is None:
            msg = "this bound linear model has no symbolic source: bind a LinearModel (eomgen.bind)"
            raise ModelError(msg)
        specs = list(outputs) if outputs is not None else list(lin.names)
        chosen = list(inputs) if inputs is not None else [u.func.__name__ for u in lin.inputs]
        exact = {x: sp.Rational(v) for x, v in symbol_values(lin, dict(self.values)).items()}
        if (
            lin.rates
            or self.B1.any()
            or self.B2.any()
            or np.linalg.matrix_rank(self.M) < len(self.names)
        ):
            return bound_state_space(
                state_space(lin.subs(exact), outputs=[*specs], inputs=inputs),
                exact,
                self.values,
            )
        cols = [lin.input_index(u) for u in chosen]
        n = len(self.names)
        check(
            "state_space",
            self.title or "the model",
            state_space_cost(n, len(specs), len(cols)),
            "the sparse kernels (eomgen.numeric.bind_sparse, lowest_modes)",
        )
        sol = np.linalg.solve(self.M, np.hstack([self.K, self.C, self.B0[:, cols]]))
        Minv_K, Minv_C, Minv_B = sol[:, :n], sol[:, n : 2 * n], sol[:, 2 * n :]
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv_K, -Minv_C]])
        B = np.vstack([np.zeros((n, len(cols))), Minv_B])
        rows_c, rows_d, units, labels = [], [], [], []
        for spec in specs:
            y = output(lin, spec)
            cq, cv, ca, d0, d1 = (
                numeric_values(v, exact, y.label) for v in (y.cq, y.cv, y.ca, y.d0, y.d1)
            )
            if d1[cols].any() or numeric_values(y.dd, exact, y.label)[cols].any():
                msg = (
                    f"output {y.label} depends on an input rate; it has no proper state-space form"
                )
                raise ModelError(msg)
            rows_c.append(np.concatenate([cq - ca @ Minv_K, cv - ca @ Minv_C]))
            rows_d.append(d0[cols] + ca @ Minv_B)
            units.append(unit_of_quantity(y.quantity))
            labels.append(y.label)
        states = (*self.names, *(f"{q}'" for q in self.names))
        return BoundStateSpace(
            A,
            B,
            np.array(rows_c).reshape(len(specs), 2 * n),
            np.array(rows_d).reshape(len(specs), len(cols)),
            states,
            tuple(chosen),
            tuple(labels),
            tuple(units),
            self.values,
            self.title,
            self,
        )


@dataclass(frozen=True, slots=True)
class BoundEOM:
    """Equations of motion with every parameter replaced by its SI value."""

    eom: EOM
    values: Values = ()
    title: str = ""
    #: The symbolic equations it was bound from.
    source: EOM | None = field(default=None, repr=False, compare=False)


@dataclass(frozen=True, slots=True, eq=False)
class BoundStateSpace(display.Shown):
    r"""A numeric state-space model :math:`\dot x = Ax + Bu,\ y = Cx + Du` with labels and units.

    Examples
    --------
    >>> ss = BoundStateSpace([[0, 1], [-100, -4]], [[0], [0.002]], [[1, 0]], [[0]])
    >>> ss.poles().round(6).tolist(), ss.dc_gain().tolist()
    ([(-2+9.797959j), (-2-9.797959j)], [[2e-05]])
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...] = ()
    inputs: tuple[str, ...] = ()
    outputs: tuple[str, ...] = ()
    units: tuple[str, ...] = ()
    values: tuple[tuple[str, float], ...] = ()
    title: str = ""
    #: Where it came from: the symbolic state space it was bound from, or the bound
    #: transfer function or linear model it was realized from (None when built from arrays).
    source: StateSpaceSource = field(default=None, repr=False)

    def __post_init__(self) -> None:
        A, B, C, D = (frozen_array(X) for X in (self.A, self.B, self.C, self.D))
        n, m, p = A.shape[0], B.shape[1], C.shape[0]
        if A.shape != (n, n) or B.shape != (n, m) or C.shape != (p, n) or D.shape != (p, m):
            msg = (
                f"state-space shapes do not fit: A {A.shape}, B {B.shape}, C {C.shape}, D {D.shape}"
            )
            raise ModelError(msg)
        for name, X in zip("ABCD", (A, B, C, D), strict=True):
            object.__setattr__(self, name, X)
        defaults = {"states": (n, "x"), "inputs": (m, "u"), "outputs": (p, "y")}
        for attr, (k, stem) in defaults.items():
            if not getattr(self, attr):
                object.__setattr__(self, attr, tuple(f"{stem}{i}" for i in range(k)))
        if not self.units:
            object.__setattr__(self, "units", ("",) * p)

    @property
    def n_states(self) -> int:
        """The number of states."""
        return self.A.shape[0]

    def input_index(self, name: str | None) -> int:
        """Return the column of input ``name`` (``None``: the only input)."""
        return _index(self.inputs, name, "input", self.title)

    def output_index(self, name: str | None) -> int:
        """Return the row of output ``name`` (``None``: the only output)."""
        return _index(self.outputs, name, "output", self.title)

    def poles(self) -> np.ndarray:
        """Return the eigenvalues of A (rad/s), slowest first; round-off is not a pole.

        Each part within round-off of zero (see :mod:`eomgen.numeric.roundoff`) is
        exactly 0: a free rigid-body mode is the pole 0, not a pole of 1e-13.
        """
        lam = eigenvalues(self.A)
        size = max(1.0, np.abs(lam).max(initial=0))
        return lam[np.lexsort((-lam.imag, -np.round(lam.real / size, 12)))]

    def dc_gain(self) -> np.ndarray:
        """Return the DC gain matrix (``inf`` where a pole at s = 0 does not cancel)."""
        return dc_gain_matrix(self.A, self.B, self.C, self.D)

    def select(
        self, outputs: list[str] | None = None, inputs: list[str] | None = None
    ) -> BoundStateSpace:
        """Return the model restricted to some outputs and inputs (by label)."""
        rows = (
            [self.output_index(o) for o in outputs]
            if outputs is not None
            else list(range(len(self.outputs)))
        )
        cols = (
            [self.input_index(i) for i in inputs]
            if inputs is not None
            else list(range(len(self.inputs)))
        )
        return replace(
            self,
            B=self.B[:, cols],
            C=self.C[rows],
            D=self.D[np.ix_(rows, cols)],
            inputs=tuple(self.inputs[i] for i in cols),
            outputs=tuple(self.outputs[i] for i in rows),
            units=tuple(self.units[i] for i in rows),
        )


def _index(labels: tuple[str, ...], name: str | None, what: str, title: str) -> int:
    if name is None and len(labels) == 1:
        return 0
    if name in labels:
        return labels.index(name)
    where = f" of '{title}'" if title else ""
    msg = (
        f"choose an {what}{where}: one of {', '.join(labels)}"
        if name is None
        else f"no {what} '{name}'{where} ({what}s: {', '.join(labels) or 'none'})"
    )
    raise ModelError(msg)


def bound_state_space(ss: StateSpace, exact: Exact, used: Values) -> BoundStateSpace:
    """Return ``ss`` with the ``exact`` values substituted (``used`` records them).

    The outputs' units are those of the quantities ``ss`` carries (``""`` without one).
    """
    A, B, C, D = (numeric_matrix(X, exact) for X in (ss.A, ss.B, ss.C, ss.D))
    n, m, p = len(ss.states), len(ss.inputs), len(ss.outputs)
    labels = ss.state_labels or tuple(str(x) for x in ss.states)
    return BoundStateSpace(
        A.reshape(n, n),
        B.reshape(n, m),
        C.reshape(p, n),
        D.reshape(p, m),
        labels,
        ss.inputs,
        ss.outputs,
        tuple(unit_of_quantity(q) for q in ss.quantities) or ("",) * p,
        used,
        ss.system_name,
        ss,
    )


#: The provenance of a bound state space.
StateSpaceSource: TypeAlias = StateSpace | BoundTransferFunction | BoundLinearModel | None

#: Parameter values as a user gives them: keyed by name (``str``) or ``sp.Symbol``; numbers
#: (SI), pint quantities or strings with a unit (``"5e4 N/m"``). The key is ``Any`` because a
#: ``Mapping`` is invariant in its key: ``dict[str, float]`` is not a ``Mapping[str | Symbol, ...]``.
ParameterValues: TypeAlias = Mapping[Any, object]
#: A numeric model the algorithms take as it is.
BoundModel: TypeAlias = BoundTransferFunction | BoundStateSpace | BoundLinearModel
#: A symbolic linear model: the algorithms bind it first (every parameter must be a number).
SymbolicModel: TypeAlias = TransferFunction | StateSpace | LinearModel
#: What the numeric algorithms (responses, poles, frequency responses, figures) accept.
Model: TypeAlias = BoundModel | SymbolicModel
