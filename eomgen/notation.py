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

from collections.abc import Iterable, Mapping
from functools import lru_cache
from typing import Any, cast

import sympy as sp
from sympy.core.basic import _args_sortkey
from sympy.core.function import AppliedUndef
from sympy.physics.vector import dynamicsymbols
from sympy.physics.vector.printing import VectorLatexPrinter, VectorStrPrinter
from sympy.printing.latex import LatexPrinter

__all__ = [
    "Expr",
    "Matrix",
    "Partial",
    "Substitution",
    "TimeDerivative",
    "Values",
    "coordinate",
    "ddt",
    "dot",
    "entries",
    "equation",
    "input_function",
    "latex",
    "ordered_terms",
    "parameter",
    "partial",
    "product",
    "s",
    "square",
    "t",
    "text",
    "textbook_order",
    "virtual",
]

Expr = sp.Expr
Matrix = sp.ImmutableMatrix
#: Values a user gives (``{"tau": 8}``, ``{k: 2.5, m: sp.Rational(1, 2)}``): keyed by name or
#: by sympy symbol or function, a number or an expression each. (The key is ``Any`` because
#: a mapping's key type is invariant: ``Mapping[str | sp.Basic, ...]`` would refuse a
#: ``dict[sp.Symbol, float]``.)
Values = Mapping[Any, "sp.Expr | complex"]
#: A substitution for ``Expr.subs``, typed as sympy's annotation asks (its key type is
#: invariant, so a ``dict[Symbol, Expr]`` is refused by the type checker).
Substitution = dict[sp.Basic | complex, sp.Expr | complex]

#: Time: the same symbol as sympy.physics.mechanics' (sympy sets ``_t`` on the function).
t: sp.Symbol = dynamicsymbols._t  # type: ignore[attr-defined]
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


def entries(m: sp.MatrixBase) -> Iterable[sp.Expr]:
    """Return the entries of matrix ``m``, row by row (``iter(m)``, typed).

    sympy's matrices iterate over their entries but do not declare it to type checkers.

    Examples
    --------
    >>> list(entries(sp.Matrix([[1, 2], [3, 4]])))
    [1, 2, 3, 4]
    """
    return cast("Iterable[sp.Expr]", m)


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
        return int(sp.degree(term, s)) if isinstance(term, sp.Expr) and term.is_polynomial(s) else 0
    except (sp.PolynomialError, TypeError, ValueError):
        return 0


def _s_last(expr: sp.Basic) -> sp.Basic | None:
    """``c s^n`` written with s after its coefficient (``(b_1 + b_2) s``), or None."""
    if not isinstance(expr, sp.Mul) or s not in expr.free_symbols:
        return None
    coeff, power = expr.as_independent(s, as_Add=False)
    if coeff == 1 or not (
        power == s
        or (
            isinstance(power, sp.Pow) and power.base == s and power.exp.is_Integer and power.exp > 0
        )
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


#: Sums of at most this many terms are ordered by sympy itself.
_FAST_TERMS = 256


def ordered_terms(expr: sp.Expr) -> list[sp.Basic]:
    """Return ``expr.as_ordered_terms()``, the same list, in O(n log n) for a long sum.

    sympy orders the terms of a sum by their exponent vectors over *every*
    generator of the sum, so the 2000 terms of a chain's kinetic energy cost
    2000 × 4000 exponents per comparison. Here each term's nonzero exponents alone
    form a key that sorts the same way (lexicographic, highest first; then the
    noncommutative factors and the coefficient, as sympy does), and Python's stable
    sort keeps sympy's order among equal keys.

    Examples
    --------
    >>> x = sp.symbols("x1:301")
    >>> e = sum(i * x[i] ** 2 - x[i - 1] * x[i] / 3 for i in range(1, 300))
    >>> ordered_terms(e) == e.as_ordered_terms()
    True
    """
    args = sp.Add.make_args(expr)
    if len(args) <= _FAST_TERMS:
        return list(expr.as_ordered_terms())
    from sympy.core.exprtools import decompose_power
    from sympy.core.sorting import default_sort_key

    rows: list[tuple[sp.Basic, complex, dict[sp.Basic, int], list[sp.Basic]]] = []
    gens: set[sp.Basic] = set()
    for term in args:
        if term.is_Order:
            return list(expr.as_ordered_terms())
        number, rest = term.as_coeff_Mul()
        coeff = complex(number)
        cpart: dict[sp.Basic, int] = {}
        ncpart: list[sp.Basic] = []
        if rest is not sp.S.One:
            for factor in sp.Mul.make_args(rest):
                if factor.is_number:
                    try:
                        coeff *= complex(factor)
                    except (TypeError, ValueError):
                        pass
                    else:
                        continue
                if factor.is_commutative:
                    base, exp = decompose_power(factor)
                    cpart[base] = exp
                    gens.add(base)
                else:
                    ncpart.append(factor)
        rows.append((term, coeff, cpart, ncpart))
    index = {g: i for i, g in enumerate(sorted(gens, key=default_sort_key))}

    def key(row: tuple[sp.Basic, complex, dict[sp.Basic, int], list[sp.Basic]]) -> tuple[Any, ...]:
        _, coeff, cpart, ncpart = row
        # the dense vector's descending lexicographic order, from its nonzeros: an
        # entry sorts before an absent one (0) when positive, after it when negative
        monom = tuple(
            (0, k, -e) if e > 0 else (2, -k, -e)
            for k, e in sorted((index[b], e) for b, e in cpart.items())
        )
        nc = tuple(f.sort_key() for f in ncpart)
        return (*monom, (1,)), nc, ((bool(coeff.imag), coeff.imag), (coeff.real, coeff.imag))

    return [row[0] for row in sorted(rows, key=key)]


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


_TWO = sp.Integer(2)


def _cannot_be_infinite(expr: sp.Expr) -> bool:
    """Whether no leaf of ``expr`` is (or may be declared) infinite: a cheap, sufficient test."""
    for a in expr.atoms(sp.Number, sp.Symbol, AppliedUndef):
        if isinstance(a, AppliedUndef):
            if type(a).default_assumptions.get("infinite") is not None:
                return False
        elif a.is_Number:
            if a.is_finite is not True:
                return False
        elif a.is_infinite is not False and a.is_extended_real:
            return False  # an extended-real symbol may be declared infinite
    return True


def square(x: sp.Expr) -> sp.Expr:
    """Return ``x**2`` without sympy's evaluation where it would leave the power as it is.

    The square of a sum of functions of time (an extension ``x2 - x1``, a
    relative velocity) is the commonest expression of a derivation. sympy's
    ``Pow`` asks whether either term of a two-term sum is infinite before it
    keeps the power, which costs a millisecond of assumption queries on
    undefined functions. When no leaf can be infinite the answer is known and
    the power is built directly: the result is the same expression.

    Examples
    --------
    >>> x, y = coordinate("x"), coordinate("y")
    >>> square(x - y) == (x - y) ** 2
    True
    >>> square(sp.Integer(3))
    9
    """
    if not isinstance(x, sp.Basic):
        return x**2  # a Python number
    if x.is_Add and not x.is_number and (len(x.args) > 2 or _cannot_be_infinite(x)):
        return sp.Pow(x, _TWO, evaluate=False)
    return x**2


def _number(x: object) -> sp.Expr:
    """A Python int or float as a sympy number; sympy objects as they are."""
    if isinstance(x, bool) or not isinstance(x, int | float):
        return x  # type: ignore[return-value]
    return sp.Integer(x) if isinstance(x, int) else sp.Float(x)


_FACTORS = (sp.Symbol, AppliedUndef, sp.Derivative, sp.Pow, sp.Add)


def product(*factors: sp.Expr) -> sp.Expr:
    """Return ``sympy.Mul(*factors)``, built directly when the factors are distinct powers.

    sympy's ``Mul`` rebuilds every power it is given (``k/2 * (x2 - x1)**2``
    builds the square again, with its assumption queries). When the factors
    are a numeric coefficient and powers of distinct, non-numeric bases, the
    canonical product is known: the coefficient, then the factors in sympy's
    canonical order. Anything else is left to ``sympy.Mul``. The factors must
    be canonical (evaluated) expressions; the result is the same expression.

    Examples
    --------
    >>> k = parameter("k")
    >>> x, y = coordinate("x"), coordinate("y")
    >>> product(sp.Rational(1, 2), k, square(x - y)) == k * (x - y) ** 2 / 2
    True
    >>> product(2, x + y)  # sympy distributes a number over a sum
    2*x(t) + 2*y(t)
    """
    factors = tuple(_number(f) for f in factors)
    coeff: sp.Expr = sp.S.One
    parts: list[sp.Expr] = []
    for f in factors:
        for g in f.args if f.is_Mul else (f,):
            if g.is_Number:
                coeff *= g
            else:
                parts.append(cast(sp.Expr, g))
    if not coeff.is_Rational or coeff.is_zero:
        return sp.Mul(*factors)
    if len(factors) == 2 and any(f.is_Rational for f in factors):
        other = factors[1] if factors[0].is_Rational else factors[0]
        if other.as_coeff_Mul()[1].is_Add:
            return sp.Mul(*factors)  # sympy's two-argument rule for a number times a sum
    bases = set()
    for g in parts:
        b = g.as_base_exp()[0]
        if not isinstance(g, _FACTORS) or not g.is_commutative or b.is_number or b in bases:
            return sp.Mul(*factors)
        bases.add(b)
    if coeff is not sp.S.One and len(parts) == 1 and parts[0].is_Add:
        return sp.Mul(*factors)  # distributed
    parts.sort(key=_args_sortkey)
    if not parts:
        return coeff
    if coeff is not sp.S.One:
        parts.insert(0, coeff)
    if len(parts) == 1:
        return parts[0]
    return sp.Mul._from_args(parts, True)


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
        if (order or self.order) is None:  # sympy's default order, found in O(n log n)
            return textbook_order(ordered_terms(expr))
        return textbook_order(super()._as_ordered_terms(expr, order=order))  # type: ignore[no-untyped-call]  # sympy's printers are unannotated

    def _print_Mul(self, expr: Any) -> str:
        moved = _s_last(expr)
        return super()._print_Mul(expr) if moved is None else self._print(moved)

    _DOTS = (r"\dot", r"\ddot", r"\dddot", r"\ddddot")

    def _print_Derivative(self, der: Any) -> str:
        # A coordinate's time derivative prints as sympy.physics.vector prints it, without
        # its re-evaluation (``doit``), which costs milliseconds on every dotted term.
        f, n = der.expr, der.derivative_count
        t_ = dynamicsymbols._t  # type: ignore[attr-defined]  # sympy's time symbol, as its printer tests
        if (
            1 <= n <= len(self._DOTS)
            and isinstance(f, AppliedUndef)
            and f.args == (t_,)
            and all(v == t_ for v in der.variables)
        ):
            base, *sub = self._print_Function(f).split("_", 1)
            return rf"{self._DOTS[n - 1]}{{{base}}}" + (f"_{sub[0]}" if sub else "")
        return str(super()._print_Derivative(der))  # type: ignore[no-untyped-call]  # sympy's printers are unannotated

    def _print_Function(self, expr: Any, exp: Any = None) -> str:
        # Coordinates and inputs print without "(t)"; ordinary functions as usual.
        if expr.args == (t,) and isinstance(type(expr), sp.core.function.UndefinedFunction):
            return VectorLatexPrinter._print_Function(self, expr, exp)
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
    return _LatexPrinter(settings).doprint(expr)  # type: ignore[no-untyped-call]  # sympy's printers are unannotated


class _StrPrinter(VectorStrPrinter):
    """sympy's string printer with ``x'`` for derivatives; sums in textbook order (x2 - x1)."""

    def _as_ordered_terms(self, expr: Any, order: Any = None) -> list[sp.Basic]:
        if (order or self.order) is None:  # sympy's default order, found in O(n log n)
            return textbook_order(ordered_terms(expr))
        return textbook_order(super()._as_ordered_terms(expr, order=order))  # type: ignore[no-untyped-call]  # sympy's printers are unannotated

    def _print_Mul(self, expr: Any) -> str:
        moved = _s_last(expr)
        return super()._print_Mul(expr) if moved is None else self._print(moved)  # type: ignore[no-untyped-call]


def text(expr: Any) -> str:
    """Print ``expr`` as plain text (``x'`` for a time derivative).

    Examples
    --------
    >>> from eomgen.notation import coordinate, t
    >>> text(2 * coordinate("x").diff(t))
    "2*x'"
    """
    return _StrPrinter().doprint(expr)  # type: ignore[no-untyped-call]  # sympy's printers are unannotated
