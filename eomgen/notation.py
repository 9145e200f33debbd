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
    "equation",
    "input_function",
    "latex",
    "parameter",
    "partial",
    "s",
    "t",
    "text",
    "textbook_order",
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


def _negative(term: sp.Basic) -> bool:
    return bool(isinstance(term, sp.Expr) and term.as_coeff_Mul()[0].is_extended_negative)


_S_LAST = sp.Symbol("s", commutative=False)  # prints like s, after its coefficient


def _s_degree(term: sp.Basic) -> int:
    try:
        return int(sp.degree(term, s)) if term.is_polynomial(s) else 0
    except (sp.PolynomialError, TypeError, ValueError):
        return 0


def _s_last(expr: sp.Basic) -> sp.Basic | None:
    """``c s^n`` written with s after its coefficient (``(b_1 + b_2) s``), or None."""
    if not isinstance(expr, sp.Mul) or s not in expr.free_symbols:
        return None
    coeff, power = expr.as_independent(s, as_Add=False)
    if coeff == 1 or not (
        power == s or (power.is_Pow and power.base == s and power.exp.is_Integer and power.exp > 0)
    ):
        return None
    return coeff * power.xreplace({s: _S_LAST})


def _has_fraction(term: sp.Basic) -> bool:
    """A quotient or a root: -b/(2m) + sqrt(...)/(2m) keeps sympy's order, as textbooks do."""
    return any(
        not (p.exp.is_Integer and p.exp > 0)
        for p in sp.preorder_traversal(term)
        if isinstance(p, sp.Pow)
    )


def textbook_order(terms: list[sp.Basic]) -> list[sp.Basic]:
    """Put a positive term first when sympy's order starts with a negative one: x_2 - x_1.

    Examples
    --------
    >>> x1, x2 = sp.symbols("x_1 x_2")
    >>> textbook_order([-x1, x2]), textbook_order([-x1, -x2])
    ([x_2, -x_1], [-x_1, -x_2])
    """
    terms = list(terms)
    if any(s in getattr(term, "free_symbols", ()) for term in terms):
        # a polynomial in s: descending powers (stable for the rest)
        return sorted(terms, key=lambda term: -_s_degree(term))
    if terms and _negative(terms[0]) and not any(map(_has_fraction, terms)):
        first = next((i for i, term in enumerate(terms) if not _negative(term)), None)
        if first is not None:
            terms.insert(0, terms.pop(first))
    return terms


def _wordy(sub: str) -> bool:
    """A subscript that is a word or a label (``mesh``, ``drum1``), printed upright."""
    return "\\" not in sub and sum(c.isalpha() for c in sub) >= 2


class _LatexPrinter(VectorLatexPrinter):
    """sympy's LaTeX printer with dot notation for time derivatives, in textbook style.

    Multi-letter subscripts are upright (:math:`F_{\\mathrm{mesh}}`,
    :math:`T_{\\mathrm{drum1}}`); one letter, a digit or a Greek name stays as it is
    (:math:`k_2`, :math:`x_p`, :math:`\\omega_n`). A sum that sympy would begin
    with a negative term begins with a positive one: :math:`k_2 (x_2 - x_1)`.
    """

    def _split_super_sub(self, name: str) -> tuple[str, list[str], list[str]]:
        base, supers, subs = super()._split_super_sub(name)
        return base, supers, [rf"\mathrm{{{x}}}" if _wordy(x) else x for x in subs]

    def _as_ordered_terms(self, expr: Any, order: Any = None) -> list[sp.Basic]:
        return textbook_order(super()._as_ordered_terms(expr, order=order))

    def _print_Mul(self, expr: Any) -> str:
        moved = _s_last(expr)
        return super()._print_Mul(expr) if moved is None else self._print(moved)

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
    """sympy's string printer with ``x'`` for derivatives; sums in textbook order (x2 - x1)."""

    def _as_ordered_terms(self, expr: Any, order: Any = None) -> list[sp.Basic]:
        return textbook_order(super()._as_ordered_terms(expr, order=order))

    def _print_Mul(self, expr: Any) -> str:
        moved = _s_last(expr)
        return super()._print_Mul(expr) if moved is None else self._print(moved)

    def _print_Mul(self, expr: Any) -> str:
        moved = _s_last(expr)
        return super()._print_Mul(expr) if moved is None else self._print(moved)


def text(expr: Any) -> str:
    """Print ``expr`` as plain text (``x'`` for a time derivative).

    Examples
    --------
    >>> from eomgen.notation import coordinate, t
    >>> text(2 * coordinate("x").diff(t))
    "2*x'"
    """
    return _StrPrinter().doprint(expr)
