r"""Symbols and their printing: the one place where eomgen makes sympy symbols.

Time :data:`t` and the Laplace variable :data:`s` are shared by every layer.
Parameters are positive real symbols (a mass, a stiffness), coordinates and
inputs are undefined functions of time, so that time derivatives print with
dot notation (:math:`\dot x`, :math:`\ddot x`).

Examples
--------
>>> from eomgen.notation import coordinate, latex, parameter, t
>>> x = coordinate("x")
>>> latex(parameter("m") * x.diff(t, 2))
'm \\ddot{x}'
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.physics.vector import dynamicsymbols
from sympy.physics.vector.printing import VectorLatexPrinter, VectorStrPrinter
from sympy.printing.latex import LatexPrinter

__all__ = [
    "Expr",
    "Matrix",
    "Partial",
    "TimeDerivative",
    "coordinate",
    "ddt",
    "dot",
    "equation",
    "input_function",
    "latex",
    "parameter",
    "partial",
    "s",
    "t",
    "text",
    "virtual",
]

Expr = sp.Expr
Matrix = sp.ImmutableMatrix

#: Time.
t = dynamicsymbols._t  # the same time symbol as sympy.physics.mechanics
#: The Laplace variable.
s = sp.Symbol("s")
#: Angular frequency (rad/s) used by frequency-response formulas.
omega = sp.Symbol("omega", positive=True)


def parameter(name: str, *, positive: bool = True) -> sp.Symbol:
    """Return the symbol of a physical parameter (positive unless told otherwise).

    Examples
    --------
    >>> parameter("k").is_positive
    True
    >>> parameter("beta", positive=False).is_real
    True
    """
    if positive:
        return sp.Symbol(name, positive=True)
    return sp.Symbol(name, real=True)


@lru_cache(maxsize=8192)
def coordinate(name: str) -> sp.Expr:
    """Return the coordinate ``name`` as an undefined function of time.

    Examples
    --------
    >>> coordinate("theta")
    theta(t)
    """
    return sp.Function(name)(t)


@lru_cache(maxsize=8192)
def input_function(name: str) -> sp.Expr:
    """Return the input ``name`` (a force, torque or prescribed motion) of time.

    Examples
    --------
    >>> input_function("F").diff(t)
    Derivative(F(t), t)
    """
    return sp.Function(name)(t)


@lru_cache(maxsize=16384)
def dot(x: sp.Expr, n: int = 1) -> sp.Expr:
    """Return the ``n``-th time derivative of ``x``, built directly for functions of time.

    A coordinate or input :math:`x(t)` (or a time derivative of one) gets its
    :class:`~sympy.Derivative` without sympy's differentiation machinery: the
    result is the same expression ``x.diff(t, n)`` returns, at a fraction of
    the cost. Anything else is differentiated by sympy.

    Examples
    --------
    >>> x = coordinate("x")
    >>> dot(x, 2) == x.diff(t, 2)
    True
    >>> dot(dot(x)) == x.diff(t, 2)
    True
    """
    if n == 0:
        return x
    base, order = x, 0
    if isinstance(x, sp.Derivative) and len(x.variable_count) == 1:
        base, (wrt, order) = x.expr, x.variable_count[0]
        if wrt != t:
            return sp.diff(x, t, n)
    if isinstance(base, AppliedUndef) and base.args == (t,):
        return sp.Derivative(base, (t, order + n), evaluate=False)
    return sp.diff(x, t, n)


class _LatexPrinter(VectorLatexPrinter):
    """sympy's LaTeX printer with dot notation for time derivatives."""

    def _print_Function(self, expr: Any, exp: Any = None) -> str:
        # Coordinates and inputs print without "(t)"; ordinary functions as usual.
        if expr.args == (t,) and isinstance(type(expr), sp.core.function.UndefinedFunction):
            return VectorLatexPrinter._print_Function(self, expr, exp)  # type: ignore[no-any-return]
        return LatexPrinter._print_Function(self, expr, exp)


class Partial(sp.Expr):
    r"""An unevaluated partial derivative label such as :math:`\partial T/\partial\dot x`.

    It only names a quantity in a derivation step; it never evaluates.
    """

    is_commutative = True

    def __new__(cls, of: sp.Basic, wrt: sp.Basic) -> Partial:
        return sp.Expr.__new__(cls, of, wrt)

    def _latex(self, printer: Any) -> str:
        of, wrt = self.args
        return rf"\frac{{\partial {printer._print(of)}}}{{\partial {printer._print(wrt)}}}"

    def _sympystr(self, printer: Any) -> str:
        of, wrt = self.args
        return f"d{printer._print(of)}/d({printer._print(wrt)})"


class TimeDerivative(sp.Expr):
    r"""An unevaluated total time derivative label :math:`\frac{d}{dt}(\cdot)`."""

    is_commutative = True

    def __new__(cls, of: sp.Basic) -> TimeDerivative:
        return sp.Expr.__new__(cls, of)

    def _latex(self, printer: Any) -> str:
        return rf"\frac{{d}}{{dt}}\left({printer._print(self.args[0])}\right)"

    def _sympystr(self, printer: Any) -> str:
        return f"d/dt({printer._print(self.args[0])})"


class Virtual(sp.Expr):
    r"""A virtual displacement label :math:`\delta x` for a virtual-work step."""

    is_commutative = True

    def __new__(cls, of: sp.Basic) -> Virtual:
        return sp.Expr.__new__(cls, of)

    def _latex(self, printer: Any) -> str:
        return rf"\delta {printer._print(self.args[0])}"

    def _sympystr(self, printer: Any) -> str:
        return f"delta {printer._print(self.args[0])}"


def virtual(of: sp.Basic) -> Virtual:
    r"""Return the label :math:`\delta\,\mathrm{of}` (a virtual displacement).

    Examples
    --------
    >>> latex(virtual(coordinate("x")))
    '\\delta x'
    """
    return Virtual(of)


def partial(of: sp.Basic, wrt: sp.Basic) -> Partial:
    r"""Return the label :math:`\partial\,\mathrm{of}/\partial\,\mathrm{wrt}` for a derivation step.

    Examples
    --------
    >>> latex(partial(sp.Symbol("T"), coordinate("x").diff(t)))
    '\\frac{\\partial T}{\\partial \\dot{x}}'
    """
    return Partial(of, wrt)


def ddt(of: sp.Basic) -> TimeDerivative:
    r"""Return the label :math:`\frac{d}{dt}(\mathrm{of})` for a derivation step.

    Examples
    --------
    >>> text(ddt(sp.Symbol("p")))
    'd/dt(p)'
    """
    return TimeDerivative(of)


def equation(lhs: Any, rhs: Any) -> sp.Eq:
    """Return the unevaluated equation ``lhs = rhs`` (a derivation step never simplifies it).

    Examples
    --------
    >>> equation(sp.Symbol("T"), 0)
    Eq(T, 0)
    """
    return sp.Eq(lhs, rhs, evaluate=False)


def latex(expr: Any, **settings: Any) -> str:
    r"""Print ``expr`` as LaTeX with dot notation for time derivatives.

    Examples
    --------
    >>> from eomgen.notation import coordinate, t
    >>> latex(coordinate("x").diff(t))
    '\\dot{x}'
    """
    return _LatexPrinter(settings).doprint(expr)


class _StrPrinter(VectorStrPrinter):
    pass


def text(expr: Any) -> str:
    """Print ``expr`` as plain text (``x'`` for a time derivative).

    Examples
    --------
    >>> from eomgen.notation import coordinate, t
    >>> text(2 * coordinate("x").diff(t))
    "2*x'"
    """
    return _StrPrinter().doprint(expr)
