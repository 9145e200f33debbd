r"""Ideal massless transformers: linear kinematic constraints between nodes.

Each transformer states one homogeneous linear relation
:math:`\sum_i a_i x_i = 0` between the displacements of its nodes (the
ground has :math:`x = 0`). Its constraint force :math:`\lambda` (a tooth
force, a cable tension, a lever's end load) acts on node :math:`i` as
:math:`a_i \lambda`; it does no net work, which is why the Newton
derivation can eliminate it.

Examples
--------
>>> import sympy as sp
>>> r1 = sp.Symbol("r1", positive=True)
>>> Drum("d", between=("phi", "x"), r=r1).terms({}) == (("phi", -r1), ("x", 1))
True
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum

import sympy as sp

from eomgen.errors import ModelError
from eomgen.model.elements import GROUND, Domain, _check_between, _check_name, as_expr
from eomgen.model.fields import ExprField, default

__all__ = ["Cable", "Drum", "Gear", "Lever", "Mesh", "Pivot", "Pulley", "Sense"]

Terms = tuple[tuple[str, sp.Expr], ...]


class Sense(StrEnum):
    """The positive sense of a rotational coordinate."""

    CCW = "ccw"
    CW = "cw"


class Mesh(StrEnum):
    """External gears turn opposite ways; an internal (ring) gear turns the same way."""

    EXTERNAL = "external"
    INTERNAL = "internal"


class Pivot(StrEnum):
    """Where a lever's pivot is: between its two ends or at one end."""

    BETWEEN = "between"
    END = "end"


def _positive(value: sp.Expr, name: str, what: str) -> sp.Expr:
    if value.is_number and not value > 0:
        msg = f"element '{name}': {what} must be positive, got {value}"
        raise ModelError(msg)
    if value.is_nonpositive:  # e.g. -l with l positive: a sign belongs in mesh/pivot/sign
        msg = f"element '{name}': {what} {value} is not positive"
        raise ModelError(msg)
    return value


def _drop_ground(terms: Terms) -> Terms:
    return tuple((n, a) for n, a in terms if n != GROUND)


@dataclass(frozen=True, slots=True)
class Gear:
    r"""A gear pair between two rotational nodes; ``r_a``, ``r_b`` are radii or tooth counts.

    The pitch circles roll without slip: :math:`r_a \dot\theta_a = \mp r_b \dot\theta_b`
    in a common sense of rotation (an external mesh reverses the direction).
    The coordinates' declared senses (``cw``/``ccw``) are taken into account.
    The constraint force is the tooth force.

    Examples
    --------
    >>> import sympy as sp
    >>> r, R = sp.symbols("r R", positive=True)
    >>> Gear("mesh", between=("pinion", "gear"), r_a=r, r_b=R).ratio == r / R
    True
    """

    name: str
    between: tuple[str, str]
    r_a: ExprField = default()
    r_b: ExprField = default()
    mesh: Mesh = Mesh.EXTERNAL

    domains = (Domain.ROTATIONAL, Domain.ROTATIONAL)
    force_name = "tooth force"
    force_symbol = "F"

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "between", _check_between(self.name, self.between))
        for f in ("r_a", "r_b"):
            value = as_expr(getattr(self, f), default=f, element=self.name, what=f)
            object.__setattr__(self, f, _positive(value, self.name, f))
        try:
            object.__setattr__(self, "mesh", Mesh(self.mesh))
        except ValueError:
            msg = f"element '{self.name}': mesh must be 'external' or 'internal', got {self.mesh!r}"
            raise ModelError(msg) from None

    @property
    def nodes(self) -> tuple[str, ...]:
        """The nodes the constraint relates."""
        return self.between

    @property
    def ratio(self) -> sp.Expr:
        r"""The speed ratio :math:`|\dot\theta_b / \dot\theta_a| = r_a / r_b`."""
        return self.r_a / self.r_b

    def terms(self, senses: Mapping[str, Sense]) -> Terms:
        """Return the constraint as ``((node, coefficient), ...)``."""
        a, b = self.between
        sa = -1 if senses.get(a) == Sense.CW else 1
        sb = -1 if senses.get(b) == Sense.CW else 1
        flip = 1 if self.mesh == Mesh.EXTERNAL else -1
        return _drop_ground(((a, sa * self.r_a), (b, flip * sb * self.r_b)))


@dataclass(frozen=True, slots=True)
class Drum:
    r"""A drum, a pulley on a shaft or a rack and pinion: :math:`x = \pm r\,\theta`.

    ``between=(shaft, line)``: the line node (a cable end, a rack) moves
    :math:`r\theta` when the shaft turns :math:`\theta` (``sign=-1`` reverses).
    The constraint force is the cable tension (or rack force).

    Examples
    --------
    >>> Drum("d", between=("theta", "x"), r=2, sign=-1).terms({})
    (('theta', 2), ('x', 1))
    """

    name: str
    between: tuple[str, str]
    r: ExprField = default()
    sign: int = 1

    domains = (Domain.ROTATIONAL, Domain.TRANSLATIONAL)
    force_name = "cable tension"
    force_symbol = "T"

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "between", _check_between(self.name, self.between))
        r = as_expr(self.r, default="r", element=self.name, what="radius")
        object.__setattr__(self, "r", _positive(r, self.name, "radius"))
        if self.sign not in (1, -1):
            msg = f"element '{self.name}': sign must be +1 or -1"
            raise ModelError(msg)

    @property
    def nodes(self) -> tuple[str, ...]:
        """The nodes the constraint relates."""
        return self.between

    def terms(self, senses: Mapping[str, Sense]) -> Terms:
        """Return the constraint as ``((node, coefficient), ...)``."""
        shaft, line = self.between
        return _drop_ground(((shaft, -self.sign * self.r), (line, sp.Integer(1))))


@dataclass(frozen=True, slots=True)
class Lever:
    r"""A massless lever, small motion: end ``b`` moves :math:`\mp (l_2/l_1)` times end ``a``.

    ``l1`` is the arm from the pivot to end ``a``, ``l2`` to end ``b``. With
    the pivot between the ends (``pivot="between"``) the ends move in
    opposite directions; with the pivot at one end (``pivot="end"``) they
    move the same way. Both ends' coordinates are taken positive in the same
    direction.

    Examples
    --------
    >>> import sympy as sp
    >>> l1, l2 = sp.symbols("l1 l2", positive=True)
    >>> Lever("bar", between=("xa", "xb"), l1=l1, l2=l2).terms({}) == (("xa", l2), ("xb", l1))
    True
    """

    name: str
    between: tuple[str, str]
    l1: ExprField = default()
    l2: ExprField = default()
    pivot: Pivot = Pivot.BETWEEN

    domains = (Domain.TRANSLATIONAL, Domain.TRANSLATIONAL)
    force_name = "lever load"
    force_symbol = "F"

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "between", _check_between(self.name, self.between))
        for f in ("l1", "l2"):
            value = as_expr(getattr(self, f), default=f, element=self.name, what=f)
            object.__setattr__(self, f, _positive(value, self.name, f))
        try:
            object.__setattr__(self, "pivot", Pivot(self.pivot))
        except ValueError:
            msg = f"element '{self.name}': pivot must be 'between' or 'end', got {self.pivot!r}"
            raise ModelError(msg) from None

    @property
    def nodes(self) -> tuple[str, ...]:
        """The nodes the constraint relates."""
        return self.between

    def terms(self, senses: Mapping[str, Sense]) -> Terms:
        """Return the constraint as ``((node, coefficient), ...)``."""
        a, b = self.between
        side = 1 if self.pivot == Pivot.BETWEEN else -1
        return _drop_ground(((a, side * self.l2), (b, self.l1)))


@dataclass(frozen=True, slots=True)
class Pulley:
    r"""A movable pulley: its centre moves with the mean of the two rope ends.

    :math:`x_c = (x_a + x_b)/2`, every coordinate positive in the same
    direction (an end tied to the ground is ``"ground"``). The constraint
    force is the rope tension: the centre carries twice it.

    Examples
    --------
    >>> Pulley("P", center="xc", ends=("xa", "ground")).terms({})
    (('xc', 2), ('xa', -1))
    """

    name: str
    center: str
    ends: tuple[str, str]

    domains = (Domain.TRANSLATIONAL, Domain.TRANSLATIONAL, Domain.TRANSLATIONAL)
    force_name = "rope tension"
    force_symbol = "T"

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "ends", _check_between(self.name, self.ends))
        if not isinstance(self.center, str) or self.center in (*self.ends, GROUND):
            msg = f"element '{self.name}': center {self.center!r} must be its own moving node"
            raise ModelError(msg)

    @property
    def nodes(self) -> tuple[str, ...]:
        """The nodes the constraint relates (centre first)."""
        return (self.center, *self.ends)

    def terms(self, senses: Mapping[str, Sense]) -> Terms:
        """Return the constraint as ``((node, coefficient), ...)``."""
        a, b = self.ends
        minus = sp.Integer(-1)
        return _drop_ground(((self.center, sp.Integer(2)), (a, minus), (b, minus)))


@dataclass(frozen=True, slots=True)
class Cable:
    r"""An inextensible cable (over fixed pulleys if need be): :math:`x_b = \pm x_a`.

    Examples
    --------
    >>> Cable("rope", between=("xa", "xb")).terms({})
    (('xa', -1), ('xb', 1))
    """

    name: str
    between: tuple[str, str]
    sign: int = 1

    domains = (Domain.TRANSLATIONAL, Domain.TRANSLATIONAL)
    force_name = "cable tension"
    force_symbol = "T"

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "between", _check_between(self.name, self.between))
        if self.sign not in (1, -1):
            msg = f"element '{self.name}': sign must be +1 or -1"
            raise ModelError(msg)

    @property
    def nodes(self) -> tuple[str, ...]:
        """The nodes the constraint relates."""
        return self.between

    def terms(self, senses: Mapping[str, Sense]) -> Terms:
        """Return the constraint as ``((node, coefficient), ...)``."""
        a, b = self.between
        return _drop_ground(((a, sp.Integer(-self.sign)), (b, sp.Integer(1))))
