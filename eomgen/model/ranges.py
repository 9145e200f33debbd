"""What values and expressions a system accepts: finite, real, in the range of their role.

One rule for every way a value arrives (a system file, ``--set``, the
Python API), so a value refused in one place is refused in all:

* a parameter value is a finite real number;
* a mass, inertia, stiffness, damping, length or acceleration is positive,
  every other parameter is not negative (the sign goes in the expression);
* a value other than zero lies between :data:`SMALLEST` and :data:`LARGEST`
  in SI, the range in which the floating-point answers (products and
  squares of parameters in the characteristic polynomial) stay meaningful;
* an expression has no imaginary part and no constant part that overflows.

Examples
--------
>>> value_problem("mass", -3.0, "-3")
"a mass must be positive, got '-3'"
>>> value_problem("stiffness", 5e4, "5e4") is None
True
"""

from __future__ import annotations

import math

import sympy as sp

from eomgen.expr import approximate
from eomgen.model.schema import POSITIVE_ROLES

__all__ = ["LARGEST", "NEGLIGIBLE", "SMALLEST", "expression_problem", "value_problem"]

#: The largest magnitude of a parameter value, in SI.
LARGEST = 1e100
#: The smallest magnitude of a non-zero parameter value, in SI.
SMALLEST = 1e-100
#: Roles whose element may be neglected by a value of zero given on the command line
#: (``--set c=0``: no damping); a mass or inertia of zero would change the order.
NEGLIGIBLE = frozenset({"damping", "rotational_damping", "stiffness", "rotational_stiffness"})
_MASSLESS = {"mass": "a massless node", "inertia": "a node without inertia"}


def value_problem(role: str, value: float, given: str, *, neglect: bool = False) -> str | None:
    """Return what is wrong with the SI ``value`` of a parameter of ``role``, or None.

    Parameters
    ----------
    role : str
        The parameter's unit role (a key of :data:`eomgen.model.units.ROLES`).
    value : float
        The value in SI.
    given : str
        The value as written, quoted in the message.
    neglect : bool
        Accept zero for the roles of :data:`NEGLIGIBLE` (a ``--set`` that
        neglects a damper or a spring).

    Returns
    -------
    str or None
        The problem, one clause naming the value; None if the value is fine.

    Examples
    --------
    >>> value_problem("mass", 0.0, "0 kg")
    "a mass must be positive, got '0 kg' (for a massless node, remove the mass element)"
    >>> value_problem("damping", 0.0, "0", neglect=True) is None
    True
    >>> value_problem("force", 1e300, "1e300")
    "the value '1e300' (1e+300 in SI) is outside the range eomgen computes with (1e-100 to 1e+100 in SI)"
    """
    if isinstance(value, complex) and value.imag:
        return f"the value {given!r} is not a real number"
    value = float(getattr(value, "real", value))
    if not math.isfinite(value):
        return f"the value {given!r} is not a finite number"
    if (
        role in POSITIVE_ROLES
        and value <= 0
        and not (neglect and role in NEGLIGIBLE and value == 0)
    ):
        noun = "an" if role[0] in "aeiou" else "a"
        massless = role in _MASSLESS and value == 0
        hint = f" (for {_MASSLESS[role]}, remove the {role} element)" if massless else ""
        return f"{noun} {role.replace('_', ' ')} must be positive, got {given!r}{hint}"
    if value < 0:
        return f"parameters are positive symbols, got {given!r}; put the sign in the expression"
    if value and not SMALLEST <= abs(value) <= LARGEST:
        return (
            f"the value {given!r} ({value:g} in SI) is outside the range eomgen computes "
            f"with ({SMALLEST:g} to {LARGEST:g} in SI)"
        )
    return None


def expression_problem(expr: sp.Expr) -> str | None:
    """Return what is wrong with an expression of a system file, or None.

    An expression must be real: no imaginary unit (``sqrt(-1)``), no
    number outside :data:`SMALLEST` to :data:`LARGEST` (``k*1e308*10``), and no
    constant part whose value is complex (``acos(2)``) or beyond a float.

    Examples
    --------
    >>> k = sp.Symbol("k", positive=True)
    >>> expression_problem(sp.I * k)
    'the expression is not real (it contains the imaginary unit)'
    >>> expression_problem(k * sp.acos(2))
    'the expression is not real (acos(2) is complex)'
    >>> expression_problem(k * sp.sqrt(2)) is None
    True
    """
    if expr.has(sp.I):
        return "the expression is not real (it contains the imaginary unit)"
    for number in expr.atoms(sp.Number):
        try:
            size = abs(float(number))
        except (OverflowError, TypeError, ValueError):
            size = math.inf
        if size and not SMALLEST <= size <= LARGEST:
            shown = f"{size:g}" if math.isfinite(size) else "a number beyond 1.8e308"
            return (
                f"the number {shown} is outside the range eomgen computes with "
                f"({SMALLEST:g} to {LARGEST:g})"
            )
    for part in sp.preorder_traversal(expr):
        if part.free_symbols or part.is_Atom:
            continue
        try:
            value = approximate(part)
        except (OverflowError, ZeroDivisionError, ValueError):
            return f"{part} is too large to evaluate"
        if value is not None and abs(value.imag) > 1e-12 * (1 + abs(value)):
            return f"the expression is not real ({part} is complex)"
    return None
