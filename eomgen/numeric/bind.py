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

from collections.abc import Mapping
from typing import Any, Literal, overload

import sympy as sp

from eomgen.derivation import EOM
from eomgen.errors import UnboundParameterError
from eomgen.linear import LinearModel, StateSpace, TransferFunction
from eomgen.model import System
from eomgen.model.units import parameter_si
from eomgen.numeric.bound import (
    BoundEOM,
    BoundLinearModel,
    BoundStateSpace,
    BoundTransferFunction,
    ParameterValues,
    Values,
    bound_state_space,
)
from eomgen.numeric.dense_cost import DenseCost, check
from eomgen.numeric.polynomials import coefficients_and_roots
from eomgen.numeric.substitute import Exact, free_parameters, frozen_array, numeric_matrix
from eomgen.numeric.units import unit_of_quantity

__all__ = ["bind", "parameter_values"]


def parameter_values(
    system: System, overrides: ParameterValues | None = None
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
        :func:`eomgen.model.units.parameter_si` for the role of the declared unit.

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


#: What :func:`bind` takes: a symbolic model, or a bound one to bind again.
Bindable = (
    TransferFunction
    | StateSpace
    | LinearModel
    | EOM
    | BoundTransferFunction
    | BoundStateSpace
    | BoundLinearModel
    | BoundEOM
)
#: What :func:`bind` returns: a bound model (or, with ``partial``, the symbolic one).
Bound = BoundTransferFunction | BoundStateSpace | BoundLinearModel | BoundEOM


@overload
def bind(
    obj: TransferFunction | BoundTransferFunction,
    values: ParameterValues | System | None = ...,
    /,
    *,
    partial: Literal[False] = ...,
    **kw: object,
) -> BoundTransferFunction: ...
@overload
def bind(
    obj: StateSpace | BoundStateSpace,
    values: ParameterValues | System | None = ...,
    /,
    *,
    partial: Literal[False] = ...,
    **kw: object,
) -> BoundStateSpace: ...
@overload
def bind(
    obj: LinearModel | BoundLinearModel,
    values: ParameterValues | System | None = ...,
    /,
    *,
    partial: Literal[False] = ...,
    **kw: object,
) -> BoundLinearModel: ...
@overload
def bind(
    obj: EOM | BoundEOM,
    values: ParameterValues | System | None = ...,
    /,
    *,
    partial: Literal[False] = ...,
    **kw: object,
) -> BoundEOM: ...
@overload
def bind(
    obj: Bindable,
    values: ParameterValues | System | None = ...,
    /,
    *,
    partial: bool = ...,
    **kw: object,
) -> Bound | TransferFunction | StateSpace | LinearModel | EOM: ...


def bind(
    obj: Bindable,
    values: ParameterValues | System | None = None,
    /,
    *,
    partial: bool = False,
    **kw: object,
) -> Bound | TransferFunction | StateSpace | LinearModel | EOM:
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
        Of the kind of ``obj`` (type checkers see which); with ``partial`` and some
        parameter without a value, the symbolic ``obj`` with the others substituted.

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
            tf = bind(obj.source, merged, partial=partial, **kw)
            return tf.state_space() if isinstance(tf, BoundTransferFunction) else tf
        if obj.source is None:
            msg = f"bind() takes a symbolic model; this {type(obj).__name__} was built from numbers"
            raise TypeError(msg)
        return bind(obj.source, merged, partial=partial, **kw)
    free = free_parameters(obj)
    red = getattr(obj, "reduction", None)
    system = values if isinstance(values, System) else (red.system if red is not None else None)
    given: dict[Any, object] = {**(dict(values) if isinstance(values, Mapping) else {}), **kw}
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
            return bound_state_space(obj, exact, used)
        case LinearModel():
            n = len(obj.names)
            check(
                "bind",
                obj.system_name or "the model",
                DenseCost("its dense M, C, K", 2 * n, 24.0 * n * n, 0.0),
                "eomgen.numeric.bind_sparse (scipy.sparse M, C, K from the nonzeros)",
            )
            M, C, K, B0, B1, B2, f0 = (
                numeric_matrix(X, exact)
                for X in (obj.M, obj.C, obj.K, obj.B0, obj.B1, obj.B2, obj.f0)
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


def _bind_tf(tf: TransferFunction, exact: Exact, used: Values) -> BoundTransferFunction:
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
