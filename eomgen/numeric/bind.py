r"""Binding: from symbolic models to numeric ones, with every parameter given a value.

:func:`bind` substitutes SI values (declared in the system file, or given as
numbers, pint quantities or strings such as ``"5e4 N/m"``) into a symbolic
:class:`~eomgen.linear.TransferFunction`, :class:`~eomgen.linear.StateSpace`,
:class:`~eomgen.linear.LinearModel` or :class:`~eomgen.derivation.EOM` and
returns a *bound* object holding numpy arrays. Values are substituted as exact
rationals (the exact binary value of each float), so a transfer function's
coefficients are reduced exactly and its poles and zeros are found at high
precision before they are rounded to double. A missing value is an
:class:`~eomgen.errors.UnboundParameterError` that names every missing symbol.

Examples
--------
>>> import eomgen as eg
>>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
...                         eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
>>> H = eg.transfer(eg.linearize(eg.derive(car).eom), "F", "z")
>>> Hn = bind(H, m="500 kg", k="5e4 N/m", c=2e3)
>>> Hn.den.tolist(), Hn.unit
([1.0, 4.0, 100.0], 'm')
>>> bind(H, m=500)
Traceback (most recent call last):
  ...
eomgen.errors.UnboundParameterError: cannot bind the transfer function z/F of 'car': no value for c, k
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sp

from eomgen import display
from eomgen.derivation import EOM
from eomgen.errors import ModelError, UnboundParameterError
from eomgen.linear import LinearModel, StateSpace, TransferFunction, output, state_space
from eomgen.model import System
from eomgen.model.units import parameter_si
from eomgen.notation import s, t
from eomgen.numeric.results import BoundStateSpace, frozen_array, unit_of_label, unit_of_quantity

__all__ = [
    "BoundEOM",
    "BoundLinearModel",
    "BoundStateSpace",
    "BoundTransferFunction",
    "bind",
    "parameter_values",
]

Values = tuple[tuple[str, float], ...]


def parameter_values(
    system: System, overrides: Mapping[Any, Any] | None = None
) -> dict[sp.Symbol, float]:
    """Return the SI values of ``system``'s parameters: those declared, updated by ``overrides``.

    The same map as :meth:`eomgen.System.values` (this is that method as a function).

    Parameters
    ----------
    system : System
        The system (its ``parameters`` carry the declared values).
    overrides : Mapping, optional
        Values keyed by name or symbol: numbers (SI), pint quantities or strings
        with a unit (``"5e4 N/m"``, ``"2500 lbf"`` for a mass), converted with
        :func:`eomgen.model.units.to_si` for the role of the declared unit.

    Returns
    -------
    dict
        Symbol (as it appears in the system) -> float.

    Examples
    --------
    >>> import eomgen as eg
    >>> s1 = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))),
    ...                parameters=(eg.Parameter("m", unit="kg", value=2.0),))
    >>> sorted((str(k), v) for k, v in parameter_values(s1, {"k": "3 N/m"}).items())
    [('k', 3.0), ('m', 2.0)]
    """
    return system.values(overrides)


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
    source: Any = field(default=None, repr=False)

    @classmethod
    def from_coefficients(
        cls, num: Any, den: Any, *, input: str = "u", output: str = "y", unit: str = ""
    ) -> BoundTransferFunction:
        """Build from coefficient lists in s (highest power first); common factors are cancelled."""
        expr = [
            sp.Add(*(sp.Rational(float(c)) * s**k for k, c in enumerate(reversed(list(p)))))
            for p in (np.atleast_1d(num), np.atleast_1d(den))
        ]
        from eomgen.numeric.interop import coefficients_and_roots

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

    def evaluate(self, points: Any) -> np.ndarray:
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
        from eomgen.numeric.interop import realization

        A, B, C, D = realization(self)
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
    source: Any = field(default=None, repr=False)

    def state_space(
        self, outputs: list[str] | None = None, inputs: list[str] | None = None
    ) -> BoundStateSpace:
        """Return the numeric state space (numpy directly when every coordinate has mass).

        Outputs are specs as in :func:`eomgen.linear.output`; by default every coordinate.
        Massless coordinates, velocity inputs and input rates go through the
        symbolic :func:`eomgen.linear.state_space` with the numbers substituted.
        """
        lin: LinearModel = self.source
        specs = list(outputs) if outputs is not None else list(lin.names)
        chosen = list(inputs) if inputs is not None else [u.func.__name__ for u in lin.inputs]
        exact = {x: sp.Rational(v) for x, v in _symbol_values(lin, dict(self.values)).items()}
        if (
            lin.rates
            or self.B1.any()
            or self.B2.any()
            or np.linalg.matrix_rank(self.M) < len(self.names)
        ):
            return _bind_ss(
                state_space(lin.subs(exact), outputs=specs, inputs=inputs),
                exact,
                self.values,
                lin.reduction.system if lin.reduction else None,
            )
        cols = [lin.input_index(u) for u in chosen]
        n = len(self.names)
        sol = np.linalg.solve(self.M, np.hstack([self.K, self.C, self.B0[:, cols]]))
        Minv_K, Minv_C, Minv_B = sol[:, :n], sol[:, n : 2 * n], sol[:, 2 * n :]
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv_K, -Minv_C]])
        B = np.vstack([np.zeros((n, len(cols))), Minv_B])
        rows_c, rows_d, units, labels = [], [], [], []
        for spec in specs:
            y = output(lin, spec)
            cq, cv, ca, d0, d1 = (
                _numbers(v, exact, y.label) for v in (y.cq, y.cv, y.ca, y.d0, y.d1)
            )
            if d1[cols].any() or _numbers(y.dd, exact, y.label)[cols].any():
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
    source: Any = field(default=None, repr=False, compare=False)


def _numbers(exprs: tuple[sp.Expr, ...], exact: dict, label: str) -> np.ndarray:  # type: ignore[type-arg]
    vals = [sp.sympify(e).xreplace(exact) for e in exprs]
    left = sorted({x.name for v in vals for x in v.free_symbols})
    if left:
        msg = f"output {label}: no value for {', '.join(left)}"
        raise UnboundParameterError(msg)
    return np.array([float(v) for v in vals], dtype=float)


def _free(obj: Any) -> set[sp.Symbol]:
    match obj:
        case TransferFunction():
            return (obj.num.free_symbols | obj.den.free_symbols) - {s}
        case StateSpace():
            return set().union(*(X.free_symbols for X in (obj.A, obj.B, obj.C, obj.D)))
        case LinearModel():
            return set().union(
                *(X.free_symbols for X in (obj.M, obj.C, obj.K, obj.B0, obj.B1, obj.B2, obj.f0))
            )
        case EOM():
            return (obj.mass_matrix.free_symbols | obj.forcing.free_symbols) - {t}
    msg = (
        f"bind() takes a TransferFunction, StateSpace, LinearModel or EOM, not {type(obj).__name__}"
    )
    raise TypeError(msg)


def _symbol_values(obj: Any, by_name: dict[str, float]) -> dict[sp.Symbol, float]:
    return {x: by_name[x.name] for x in _free(obj) if x.name in by_name}


def _describe(obj: Any) -> str:
    name = getattr(obj, "system_name", "")
    what = {
        TransferFunction: "the transfer function",
        StateSpace: "the state space",
        LinearModel: "the linear model",
        EOM: "the equations of motion",
    }[type(obj)]
    if isinstance(obj, TransferFunction):
        what += f" {obj.output}/{obj.input}"
    return f"{what} of '{name}'" if name else what


def bind(
    obj: Any,
    values: Mapping[Any, Any] | System | None = None,
    /,
    *,
    partial: bool = False,
    **kw: Any,
) -> Any:
    """Substitute parameter values into a symbolic model and return its numeric (bound) form.

    Parameters
    ----------
    obj : TransferFunction, StateSpace, LinearModel, EOM or a bound object
        What to bind. A bound object is bound again from its symbolic source,
        its values updated by the new ones (for parameter sweeps).
    values : Mapping or System, optional
        Values keyed by name or symbol, or a System whose declared values
        (and parameter units) are used. A LinearModel or EOM that came from a
        derivation starts from its own system's declared values.
    partial : bool, optional
        If some parameters have no value, return the symbolic object with the
        given values substituted instead of raising.
    **kw
        More values by name: numbers (SI), pint quantities or strings with units.

    Returns
    -------
    BoundTransferFunction, BoundStateSpace, BoundLinearModel or BoundEOM

    Raises
    ------
    UnboundParameterError
        Listing every parameter without a value (unless ``partial``).
    """
    if isinstance(obj, BoundStateSpace | BoundTransferFunction | BoundLinearModel | BoundEOM):
        if isinstance(obj.source, BoundLinearModel):
            msg = "bind the linear model again and take its state_space(): this one was derived from it"
            raise TypeError(msg)
        merged: dict[Any, Any] = dict(obj.values)
        merged.update(
            parameter_values(values) if isinstance(values, System) else dict(values or {})
        )
        if isinstance(obj.source, BoundTransferFunction):  # a realization of a transfer function
            return bind(obj.source, merged, partial=partial, **kw).state_space()
        return bind(obj.source, merged, partial=partial, **kw)
    free = _free(obj)
    red = getattr(obj, "reduction", None)
    system = values if isinstance(values, System) else (red.system if red is not None else None)
    given = {**(dict(values) if isinstance(values, Mapping) else {}), **kw}
    if system is not None:
        by_name = {x.name: v for x, v in system.values(given).items()}
    else:
        by_name = {
            (key if isinstance(key, str) else key.name): parameter_si(str(key), value)
            for key, value in given.items()
        }
    missing = sorted(x.name for x in free if x.name not in by_name)
    if missing and partial:
        return obj.subs({x: _display(by_name[x.name]) for x in free if x.name in by_name})
    if missing:
        unused = sorted(set(map(str, given)) - {x.name for x in free})
        extra = f" (given but not used: {', '.join(unused)})" if unused else ""
        msg = f"cannot bind {_describe(obj)}: no value for {', '.join(missing)}{extra}"
        raise UnboundParameterError(msg)
    used = tuple(sorted((x.name, float(by_name[x.name])) for x in free))
    exact = {x: sp.Rational(by_name[x.name]) for x in free}
    match obj:
        case TransferFunction():
            return _bind_tf(obj, exact, used)
        case StateSpace():
            return _bind_ss(obj, exact, used, system)
        case LinearModel():
            M, C, K, B0, B1, B2, f0 = (
                _array(X, exact) for X in (obj.M, obj.C, obj.K, obj.B0, obj.B1, obj.B2, obj.f0)
            )
            return BoundLinearModel(
                M,
                C,
                K,
                B0,
                B1,
                B2,
                f0.ravel(),
                obj.names,
                tuple(u.func.__name__ for u in obj.inputs),
                used,
                obj.system_name,
                obj,
            )
    return BoundEOM(obj.subs(exact), used, obj.system_name, obj)


def _display(v: float) -> sp.Expr:
    return sp.Integer(int(v)) if float(v).is_integer() else sp.Float(v)


def _array(X: sp.MatrixBase, exact: dict) -> np.ndarray:  # type: ignore[type-arg]
    out = np.zeros(X.shape)
    for (i, j), v in X.todok().items():
        out[i, j] = float(v.xreplace(exact))
    return frozen_array(out)


def _bind_ss(ss: StateSpace, exact: dict, used: Values, system: System | None) -> BoundStateSpace:  # type: ignore[type-arg]
    A, B, C, D = (_array(X, exact) for X in (ss.A, ss.B, ss.C, ss.D))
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
        tuple(unit_of_label(o, system) for o in ss.outputs),
        used,
        ss.system_name,
        ss,
    )


def _bind_tf(tf: TransferFunction, exact: dict, used: Values) -> BoundTransferFunction:  # type: ignore[type-arg]
    from eomgen.numeric.interop import coefficients_and_roots

    num, den, zeros, poles, gain = coefficients_and_roots(
        tf.num.xreplace(exact), tf.den.xreplace(exact)
    )
    zeros.setflags(write=False)
    poles.setflags(write=False)
    return BoundTransferFunction(
        frozen_array(num, 1),
        frozen_array(den, 1),
        zeros,
        poles,
        gain,
        tf.input,
        tf.output,
        unit_of_quantity(tf.quantity),
        used,
        tf.system_name,
        tf,
    )
