r"""Energy-storing and dissipating elements: masses, inertias, springs, dampers.

Every two-terminal element connects ``between=(a, b)``; its *extension* is
:math:`e = x_b - x_a` (a twist for rotational elements) and its *tension*
:math:`T(e, \dot e)` is positive when it pulls the two terminals together:
the element pushes node ``a`` with :math:`+T` and node ``b`` with :math:`-T`.
A linear spring has :math:`T = k (e - L)`, a linear damper :math:`T = c \dot e`.

Nonlinear laws are sympy expressions in a fixed local variable:
:data:`DELTA` (extension or twist) for springs and :data:`RATE` (relative
velocity) / :data:`OMEGA` (relative angular velocity) for dampers. For
example the damper of problem 4.12 has ``law = a*OMEGA**3``.

Examples
--------
>>> import sympy as sp
>>> k = sp.Symbol("k", positive=True)
>>> s = Spring("k", between=("x1", "x2"))
>>> s.tension(DELTA, 0) == k * DELTA
True
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING, cast

import sympy as sp

from eomgen.errors import ModelError
from eomgen.model.fields import ExprField, OptionalExprField, default
from eomgen.notation import parameter, product, square

_HALF = sp.Rational(1, 2)

__all__ = [
    "DELTA",
    "GROUND",
    "OMEGA",
    "RATE",
    "Contact",
    "Cord",
    "Damper",
    "Domain",
    "Inertia",
    "Mass",
    "RotationalDamper",
    "Spring",
    "TorsionalSpring",
    "as_expr",
]

#: The name of the fixed reference node.
GROUND = "ground"

#: Local variable of spring laws: the extension (or twist) :math:`e = x_b - x_a`.
DELTA = sp.Symbol("delta", real=True)
#: Local variable of translational damper laws: the relative velocity :math:`\dot e`.
RATE = sp.Symbol("v", real=True)
#: Local variable of rotational damper laws: the relative angular velocity.
OMEGA = sp.Symbol("omega", real=True)


class Domain(StrEnum):
    """The physical domain of a coordinate."""

    TRANSLATIONAL = "translational"
    ROTATIONAL = "rotational"


def as_expr(value: object, *, default: str, element: str, what: str) -> sp.Expr:
    """Return ``value`` as a sympy expression; a string is a parameter *name*.

    ``None`` gives the parameter named ``default``. Strings are never parsed:
    the Python API takes parameter names or sympy expressions, the file loader
    parses expressions with :func:`eomgen.expr.parse_expression`.

    Examples
    --------
    >>> as_expr("m_s", default="m", element="body", what="mass")
    m_s
    >>> as_expr(None, default="m", element="body", what="mass")
    m
    """
    if value is None:
        return parameter(default)
    if isinstance(value, str):
        if not value.isidentifier():
            msg = (
                f"element '{element}': {what} {value!r} is not a parameter name; "
                "pass a sympy expression for anything else"
            )
            raise ModelError(msg)
        return parameter(value)
    if isinstance(value, bool):
        msg = f"element '{element}': {what} must be a number or expression, not {value!r}"
        raise ModelError(msg)
    if isinstance(value, int | float):
        return sp.nsimplify(value) if isinstance(value, float) else sp.Integer(value)
    if isinstance(value, sp.Expr):
        return value
    msg = f"element '{element}': {what} must be a number, a parameter name or an expression, not {type(value).__name__}"
    raise ModelError(msg)


def _check_positive(value: sp.Expr, element: str, what: str) -> None:
    if value.is_number and not (value.is_extended_real and value > 0):
        msg = f"element '{element}': {what} must be positive, got {value}"
        raise ModelError(msg)
    if value.is_nonpositive:
        msg = f"element '{element}': {what} {value} is not positive"
        raise ModelError(msg)


def _check_name(name: str) -> None:
    if not isinstance(name, str) or not name.isidentifier():
        msg = f"element name {name!r} must be an identifier (letters, digits, _)"
        raise ModelError(msg)


def _check_between(name: str, between: object) -> tuple[str, str]:
    if (
        not isinstance(between, tuple | list)
        or len(between) != 2
        or not all(isinstance(n, str) for n in between)
    ):
        msg = f"element '{name}': between must be two node names, got {between!r}"
        raise ModelError(msg)
    a, b = between
    if a == b:
        msg = f"element '{name}': both ends are on node '{a}'"
        raise ModelError(msg)
    return (a, b)


def _check_at(name: str, at: object) -> str:
    if not isinstance(at, str) or not at:
        msg = f"element '{name}': at must be a node name, got {at!r}"
        raise ModelError(msg)
    if at == GROUND:
        msg = f"element '{name}' is on the ground, which does not move"
        raise ModelError(msg)
    return at


@dataclass(frozen=True, slots=True)
class Mass:
    """A point mass (translational inertia) on node ``at``.

    Examples
    --------
    >>> Mass("m", at="x").kinetic_energy(2) == 2 * Mass("m", at="x").m
    True
    """

    name: str
    at: str
    m: ExprField = default()

    domain = Domain.TRANSLATIONAL

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "at", _check_at(self.name, self.at))
        m = as_expr(self.m, default=self.name, element=self.name, what="mass")
        _check_positive(m, self.name, "mass")
        object.__setattr__(self, "m", m)

    @property
    def inertia(self) -> sp.Expr:
        """The inertia coefficient (the mass)."""
        return self.m

    def kinetic_energy(self, velocity: sp.Expr) -> sp.Expr:
        r"""Return :math:`\tfrac12 m v^2`."""
        return product(_HALF, self.m, square(velocity))


@dataclass(frozen=True, slots=True)
class Inertia:
    """A rotational inertia (a rotor) on the rotational node ``at``.

    Examples
    --------
    >>> Inertia("J", at="theta").inertia
    J
    """

    name: str
    at: str
    J: ExprField = default()

    domain = Domain.ROTATIONAL

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "at", _check_at(self.name, self.at))
        J = as_expr(self.J, default=self.name, element=self.name, what="inertia")
        _check_positive(J, self.name, "inertia")
        object.__setattr__(self, "J", J)

    @property
    def inertia(self) -> sp.Expr:
        """The inertia coefficient."""
        return self.J

    def kinetic_energy(self, velocity: sp.Expr) -> sp.Expr:
        r"""Return :math:`\tfrac12 J \omega^2`."""
        return product(_HALF, self.J, square(velocity))


def _law(value: object, name: str, variable: sp.Symbol) -> sp.Expr | None:
    if value is None:
        return None
    if not isinstance(value, sp.Expr):
        msg = f"element '{name}': law must be a sympy expression in {variable}"
        raise ModelError(msg)
    others = {str(f) for f in value.free_symbols} & {"delta", "v", "omega"}
    others.discard(str(variable))
    if others or not value.has(variable):
        msg = f"element '{name}': law {value} must be an expression in {variable}"
        raise ModelError(msg)
    return value


def _integral(law: sp.Expr, variable: sp.Symbol, upper: sp.Expr) -> sp.Expr:
    r"""Return :math:`\int_0^{u} law(\xi)\,d\xi`: evaluated for a polynomial law, else unevaluated.

    An unevaluated integral still differentiates to the law exactly (fundamental
    theorem), which is all Lagrange's equation needs; integrating ``v*Abs(v)``
    would give a ``Piecewise`` that hides the equality with the force law.
    """
    xi = sp.Dummy("xi", real=True)
    integrand = law.xreplace({variable: xi})
    if integrand.is_polynomial(xi):
        return sp.integrate(integrand, (xi, 0, upper))
    return sp.Integral(integrand, (xi, 0, upper))


@dataclass(frozen=True, slots=True)
class Spring:
    r"""A translational spring between two nodes (``k`` linear or a ``law`` in DELTA).

    ``free_length`` :math:`L` is the extension at which the spring carries no
    force (zero when the coordinates are measured from the unstretched state).

    Examples
    --------
    >>> s = Spring("k", between=("x", GROUND))
    >>> s.potential_energy(DELTA) == s.k * DELTA**2 / 2
    True
    """

    name: str
    between: tuple[str, str]
    k: OptionalExprField = default()
    law: sp.Expr | None = None
    free_length: ExprField = default(sp.Integer(0))

    domain = Domain.TRANSLATIONAL
    law_variable = DELTA

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "between", _check_between(self.name, self.between))
        law = _law(self.law, self.name, self.law_variable)
        object.__setattr__(self, "law", law)
        if law is None:
            k = as_expr(self.k, default=self.name, element=self.name, what="stiffness")
            _check_positive(k, self.name, "stiffness")
            object.__setattr__(self, "k", k)
        elif self.k is not None:
            k = as_expr(self.k, default=self.name, element=self.name, what="stiffness")
            object.__setattr__(self, "k", k)
        object.__setattr__(
            self,
            "free_length",
            as_expr(self.free_length, default="L", element=self.name, what="free length"),
        )

    @property
    def stiffness(self) -> sp.Expr | None:
        """The linear stiffness, or ``None`` for a nonlinear law."""
        return self.k if self.law is None else None

    @property
    def damping(self) -> sp.Expr | None:
        """Springs carry no damping."""
        return None

    def spring_tension(self, e: sp.Expr) -> sp.Expr:
        """Return the force pulling the ends together at extension ``e``."""
        if self.law is not None:
            return self.law.xreplace({self.law_variable: e - self.free_length})
        k = cast(sp.Expr, self.k)  # linear: __post_init__ made it an expression
        return product(k, e if self.free_length == 0 else e - self.free_length)

    def tension(self, e: sp.Expr, edot: sp.Expr) -> sp.Expr:
        """Return the tension at extension ``e`` and extension rate ``edot``."""
        return self.spring_tension(e)

    def potential_energy(self, e: sp.Expr) -> sp.Expr:
        r"""Return the stored energy :math:`\int_0^{e-L} T\,d\xi`."""
        stretch = e if self.free_length == 0 else e - self.free_length
        if self.law is None:
            return product(_HALF, cast(sp.Expr, self.k), square(stretch))
        return _integral(self.law, self.law_variable, stretch)

    def dissipation(self, edot: sp.Expr) -> sp.Expr:
        """Springs dissipate nothing."""
        return sp.Integer(0)


@dataclass(frozen=True, slots=True)
class TorsionalSpring(Spring):
    """A torsional spring between two rotational nodes (``k`` in N·m/rad).

    Examples
    --------
    >>> TorsionalSpring("k_t", between=("theta", GROUND)).stiffness
    k_t
    """

    domain = Domain.ROTATIONAL


@dataclass(frozen=True, slots=True)
class Damper:
    r"""A translational viscous damper (``c`` linear or a ``law`` in RATE).

    Examples
    --------
    >>> d = Damper("c", between=("x", GROUND))
    >>> d.dissipation(RATE) == d.c * RATE**2 / 2
    True
    """

    name: str
    between: tuple[str, str]
    c: OptionalExprField = default()
    law: sp.Expr | None = None

    domain = Domain.TRANSLATIONAL
    law_variable = RATE

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "between", _check_between(self.name, self.between))
        law = _law(self.law, self.name, self.law_variable)
        object.__setattr__(self, "law", law)
        if law is None:
            c = as_expr(self.c, default=self.name, element=self.name, what="damping")
            _check_positive(c, self.name, "damping coefficient")
            object.__setattr__(self, "c", c)
        elif self.c is not None:
            c = as_expr(self.c, default=self.name, element=self.name, what="damping")
            object.__setattr__(self, "c", c)

    @property
    def stiffness(self) -> sp.Expr | None:
        """Dampers carry no stiffness."""
        return None

    @property
    def damping(self) -> sp.Expr | None:
        """The linear damping coefficient, or ``None`` for a nonlinear law."""
        return self.c if self.law is None else None

    def damper_tension(self, edot: sp.Expr) -> sp.Expr:
        """Return the damping force at extension rate ``edot``."""
        if self.law is not None:
            return self.law.xreplace({self.law_variable: edot})
        return product(cast(sp.Expr, self.c), edot)  # linear: set by __post_init__

    def tension(self, e: sp.Expr, edot: sp.Expr) -> sp.Expr:
        """Return the tension at extension ``e`` and extension rate ``edot``."""
        return self.damper_tension(edot)

    def potential_energy(self, e: sp.Expr) -> sp.Expr:
        """Dampers store nothing."""
        return sp.Integer(0)

    def dissipation(self, edot: sp.Expr) -> sp.Expr:
        r"""Return the (generalized) Rayleigh function :math:`\int_0^{\dot e} T\,d\xi`."""
        if self.law is None:
            return product(_HALF, cast(sp.Expr, self.c), square(edot))
        return _integral(self.law, self.law_variable, edot)


@dataclass(frozen=True, slots=True)
class RotationalDamper(Damper):
    """A rotational viscous damper (bearing friction, air drag), law in OMEGA.

    Examples
    --------
    >>> import sympy as sp
    >>> a = sp.Symbol("a", positive=True)
    >>> RotationalDamper("d", between=("theta", GROUND), law=a * OMEGA**3).damping is None
    True
    """

    domain = Domain.ROTATIONAL
    law_variable = OMEGA


@dataclass(frozen=True, slots=True)
class _OneSided:
    """A spring and a damper in parallel that carry force one way only (shared laws).

    Subclasses define the fields ``k`` and ``c`` and the ``free_length`` at
    which they engage.
    """

    if TYPE_CHECKING:  # the subclasses' fields, for the type checker (not dataclass fields)

        @property
        def k(self) -> sp.Expr | None: ...  # an expression once __post_init__ has run

        @property
        def c(self) -> sp.Expr: ...

        @property
        def free_length(self) -> sp.Expr: ...

    @property
    def stiffness(self) -> sp.Expr:
        """The stiffness while engaged."""
        return cast(sp.Expr, self.k)

    @property
    def damping(self) -> sp.Expr | None:
        """The damping while engaged (``None`` when zero)."""
        c = self.c
        return None if c == 0 else c

    def tension(self, e: sp.Expr, edot: sp.Expr) -> sp.Expr:
        """Return the tension while engaged."""
        return self.stiffness * (e - self.free_length) + self.c * edot

    def potential_energy(self, e: sp.Expr) -> sp.Expr:
        """Return the elastic energy while engaged."""
        return product(_HALF, self.stiffness, square(e - self.free_length))

    def dissipation(self, edot: sp.Expr) -> sp.Expr:
        """Return the Rayleigh function while engaged."""
        return product(_HALF, self.c, square(edot))


@dataclass(frozen=True, slots=True)
class Cord(_OneSided):
    r"""An elastic cord that only pulls (a bungee): slack below ``slack_length``.

    While taut (:math:`e > L`) its tension is :math:`k (e - L) + c \dot e`;
    the symbolic EOM describes the taut phase, and the numeric simulation
    switches the cord off when it goes slack.

    Examples
    --------
    >>> Cord("bungee", between=(GROUND, "y"), slack_length=100).stiffness
    bungee
    """

    name: str
    between: tuple[str, str]
    k: OptionalExprField = default()
    c: ExprField = default(sp.Integer(0))
    slack_length: ExprField = default(sp.Integer(0))

    domain = Domain.TRANSLATIONAL
    pulls = True

    def __post_init__(self) -> None:
        _init_one_sided(self, "slack_length")

    @property
    def free_length(self) -> sp.Expr:
        """The extension at which the cord becomes taut."""
        return self.slack_length


@dataclass(frozen=True, slots=True)
class Contact(_OneSided):
    r"""A contact (a fender on a barrier) that only pushes: a spring and damper in parallel.

    The contact is closed while the extension :math:`e = x_b - x_a` is below
    :math:`-g` (``gap``) and transmits the compression force
    :math:`P = -k (e + g) - c \dot e`; it opens when :math:`P` would turn tensile.

    Examples
    --------
    >>> Contact("fender", between=("x", GROUND)).tension(-1, 0) == -Contact("fender", between=("x", GROUND)).k
    True
    """

    name: str
    between: tuple[str, str]
    k: OptionalExprField = default()
    c: ExprField = default(sp.Integer(0))
    gap: ExprField = default(sp.Integer(0))

    domain = Domain.TRANSLATIONAL
    pulls = False

    def __post_init__(self) -> None:
        _init_one_sided(self, "gap")

    @property
    def free_length(self) -> sp.Expr:
        """The extension at which the contact closes (minus the gap)."""
        return -self.gap


def _init_one_sided(element: Cord | Contact, length_field: str) -> None:
    name = element.name
    _check_name(name)
    object.__setattr__(element, "between", _check_between(name, element.between))
    k = as_expr(element.k, default=name, element=name, what="stiffness")
    _check_positive(k, name, "stiffness")
    object.__setattr__(element, "k", k)
    c = as_expr(element.c, default=f"c_{name}", element=name, what="damping")
    if c.is_number and c < 0:
        msg = f"element '{name}': damping must not be negative, got {c}"
        raise ModelError(msg)
    object.__setattr__(element, "c", c)
    length = as_expr(getattr(element, length_field), default="L", element=name, what=length_field)
    object.__setattr__(element, length_field, length)
