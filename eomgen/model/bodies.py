r"""Rigid bodies in plane motion: a bar (or disk, pulley wheel, pinion) with mass and inertia.

A :class:`Bar` is a rigid body referred to a point :math:`O` on it (its
*pivot*: the ground, or a translational node that moves across the bar) and
to its rotation :math:`\theta` (a rotational node). Positions along the bar
are signed lengths :math:`s` measured from :math:`O`. The centre of mass is
at :math:`s = d` (``cm``); ``J`` is the moment of inertia about it (or give
``J_pivot``, about :math:`O`: :math:`J = J_O - m d^2`).

Named *points* are nodes of the system at positions :math:`s` along the bar:
a point moves across the bar by

.. math:: x_P = x_O + s\,\theta  \quad(\text{small angle, the default})

so springs, dampers, forces and masses attach to it like to any node, and the
relation is one more linear kinematic constraint (its constraint force is the
force the bar exerts at that point). A point may be ``ground``: a disk whose
contact point is the ground rolls without slip (:math:`x_O = r\theta`).

The bar's ``axis`` says how it lies with respect to gravity in its reference
position: ``"down"`` (hanging from :math:`O`, a pendulum), ``"up"``
(standing on :math:`O`, inverted) or ``"horizontal"``. The height of a point
then changes by :math:`\gamma_a s \cos\theta + \gamma_t s \sin\theta`, which
gives a pendulum its :math:`m g d \sin\theta` and, in small motion, its
gravity stiffness :math:`\pm m g d`.

With ``large_angle`` the bar's own kinetic and potential energies are exact
(:math:`x_{cm} = x_O + d\sin\theta`, :math:`y_{cm} = d\cos\theta`) and the
equations of motion nonlinear, as for a pendulum on a cart; its points move
by :math:`x_O + s\sin\theta` and a mass on one of them is carried exactly
(both components of its motion). Its pivot is the ground, a plain node or
the point of another large-angle bar hanging (or standing) like it (a double
pendulum); its points are no transformer's node (docs/limits.md).

Examples
--------
>>> import sympy as sp
>>> L = sp.Symbol("L", positive=True)
>>> bob = Bar("pendulum", angle="theta", m="m", J=0, cm=L, axis="down")
>>> bob.J_about_pivot
L**2*m
>>> Bar("lever", angle="phi", m=0, J=0, points={"xa": -L, "xb": 2 * L}).rows()[1]
('xb', (('xb', 1), ('phi', -2*L)))
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, cast

import sympy as sp

from eomgen.errors import ModelError
from eomgen.model.elements import GROUND, Domain, _check_name, as_expr
from eomgen.model.fields import ExprField, ExprLike, OptionalExprField, PointsField, default
from eomgen.notation import parameter

__all__ = ["Axis", "Bar", "rolling_disk"]

Terms = tuple[tuple[str, sp.Expr], ...]


class Axis(StrEnum):
    """How a bar lies with respect to gravity in its reference position."""

    HORIZONTAL = "horizontal"
    DOWN = "down"
    UP = "up"


_ALONG = {Axis.HORIZONTAL: 0, Axis.DOWN: 1, Axis.UP: -1}


def _nonnegative(value: sp.Expr, name: str, what: str) -> sp.Expr:
    if value.is_number and not (value.is_extended_real and value >= 0):
        msg = f"element '{name}': {what} must not be negative, got {value}"
        raise ModelError(msg)
    if value.is_negative:
        msg = f"element '{name}': {what} {value} is negative"
        raise ModelError(msg)
    return value


def _points(name: str, value: object) -> tuple[tuple[str, sp.Expr], ...]:
    # anything else is refused below: not iterable, or not of pairs, raises TypeError/ValueError
    items = value.items() if isinstance(value, Mapping) else cast("Iterable[Any]", value)
    try:
        pairs = [(n, s) for n, s in items]
    except (TypeError, ValueError):
        msg = f"element '{name}': points must map node names to positions along the bar"
        raise ModelError(msg) from None
    out = []
    for node, s in pairs:
        if not isinstance(node, str) or not (node.isidentifier()):
            msg = f"element '{name}': point {node!r} must be a node name"
            raise ModelError(msg)
        pos = as_expr(s, default="s", element=name, what=f"position of point '{node}'")
        out.append((node, pos))
    nodes = [n for n, _ in out]
    if len(set(nodes)) != len(nodes):
        msg = f"element '{name}': a point is listed twice"
        raise ModelError(msg)
    return tuple(out)


@dataclass(frozen=True, slots=True)
class Bar:
    r"""A rigid bar in plane motion: mass, centre of mass, inertia, a pivot and named points.

    Parameters
    ----------
    name : str
        The element's name.
    angle : str
        The rotational node :math:`\theta` (positive when points at positive
        :math:`s` move in the positive direction of the pivot's coordinate).
    pivot : str
        The reference point :math:`O`: ``"ground"`` (a fixed pivot) or a
        translational node moving across the bar (a free bar's centre, a cart).
    m : expression
        The mass (``0`` for a massless bar: a lever with any number of points).
    J, J_pivot : expression
        The moment of inertia about the centre of mass, or about :math:`O`.
    cm : expression
        The position :math:`d` of the centre of mass along the bar.
    points : mapping
        Node name to position along the bar (``ground`` allowed).
    axis : {"horizontal", "down", "up"}
        The bar's direction (from :math:`O` toward positive :math:`s`) with
        respect to gravity.
    gravity : expression
        With a ground pivot, the gravity component across the bar along its
        positive direction (a multiple of g, like a coordinate's); with a node
        pivot it is the pivot coordinate's.
    large_angle : bool
        Exact kinematics of the bar itself (nonlinear EOM).

    Examples
    --------
    >>> b = Bar("car", angle="theta", pivot="z", m="M", J="I",
    ...         points={"zf": "a", "zr": -sp.Symbol("b", positive=True)})
    >>> [n for n, _ in b.points], b.nodes
    (['zf', 'zr'], ('z', 'theta', 'zf', 'zr'))
    """

    name: str
    angle: str
    pivot: str = GROUND
    m: ExprField = default()
    J: OptionalExprField = default()
    J_pivot: OptionalExprField = default()
    cm: ExprField = default(sp.Integer(0))
    points: PointsField = default(())
    axis: Axis = Axis.HORIZONTAL
    gravity: ExprField = default(sp.Integer(0))
    large_angle: bool = False

    force_name = "force at the point"
    force_symbol = "F"

    def __post_init__(self) -> None:
        name = self.name
        _check_name(name)
        if not isinstance(self.angle, str) or not self.angle.isidentifier() or self.angle == GROUND:
            msg = (
                f"element '{name}': angle must be the name of a rotational node, got {self.angle!r}"
            )
            raise ModelError(msg)
        if not isinstance(self.pivot, str) or not self.pivot.isidentifier():
            msg = f"element '{name}': pivot must be a node name or 'ground', got {self.pivot!r}"
            raise ModelError(msg)
        m = _nonnegative(as_expr(self.m, default=name, element=name, what="mass"), name, "mass")
        object.__setattr__(self, "m", m)
        d = as_expr(self.cm, default="d", element=name, what="centre of mass")
        object.__setattr__(self, "cm", d)
        if self.J is not None and self.J_pivot is not None:
            msg = f"element '{name}': give J (about the centre of mass) or J_pivot, not both"
            raise ModelError(msg)
        if self.J is None and self.J_pivot is None:
            msg = (
                f"element '{name}': give J (the moment of inertia about the centre of mass; "
                "0 for a point mass or a massless bar) or J_pivot"
            )
            raise ModelError(msg)
        if self.J_pivot is not None:
            Jo = as_expr(self.J_pivot, default="J_O", element=name, what="J_pivot")
            J = sp.expand(Jo - m * d**2)
        else:
            J = as_expr(self.J, default=f"J_{name}", element=name, what="inertia")
        object.__setattr__(self, "J", _nonnegative(J, name, "inertia about the centre of mass"))
        object.__setattr__(self, "J_pivot", None)
        object.__setattr__(self, "points", _points(name, self.points))
        try:
            object.__setattr__(self, "axis", Axis(self.axis))
        except ValueError:
            msg = f"element '{name}': axis must be 'horizontal', 'down' or 'up', got {self.axis!r}"
            raise ModelError(msg) from None
        g = as_expr(self.gravity, default="gamma", element=name, what="gravity component")
        object.__setattr__(self, "gravity", g)
        if g != 0 and self.pivot != GROUND:
            msg = (
                f"element '{name}': the gravity across a bar pivoted on node '{self.pivot}' "
                "is that coordinate's gravity component; declare it there"
            )
            raise ModelError(msg)
        if not isinstance(self.large_angle, bool):
            msg = f"element '{name}': large_angle must be true or false"
            raise ModelError(msg)
        for node, _ in self.points:
            if node in (self.pivot, self.angle):
                msg = f"element '{name}': point '{node}' is the bar's own pivot or angle"
                raise ModelError(msg)
        if m == 0 and J == 0 and not self.points:
            msg = f"element '{name}': a massless bar without points does nothing"
            raise ModelError(msg)

    @property
    def J_about_pivot(self) -> sp.Expr:
        r"""The moment of inertia about the pivot, :math:`J + m d^2`."""
        return self.J + self.m * self.cm**2

    @property
    def nodes(self) -> tuple[str, ...]:
        """The pivot, the angle and the points' nodes (ground included)."""
        return (self.pivot, self.angle, *(n for n, _ in self.points))

    @property
    def domains(self) -> tuple[Domain, ...]:
        """The domain of each of :attr:`nodes`."""
        return (Domain.TRANSLATIONAL, Domain.ROTATIONAL) + (Domain.TRANSLATIONAL,) * len(
            self.points
        )

    @property
    def along(self) -> int:
        r"""The gravity component along the bar's axis: 1 hanging, -1 standing, 0 horizontal."""
        return _ALONG[self.axis]

    @property
    def inertia(self) -> sp.Expr:
        """The mass (for a massive-node test: a bar with mass or inertia stores kinetic energy)."""
        return self.m + self.J

    def rows(self, senses: Mapping[str, object] | None = None) -> tuple[tuple[str, Terms], ...]:
        r"""Return one constraint :math:`x_P - x_O - s\theta = 0` per point, named by the point.

        Ground terms are dropped (a point on the ground: rolling without slip).
        A large-angle bar has no linear rows: its points move by
        :math:`x_O + s\sin\theta` (:meth:`point_position`).
        """
        if self.large_angle:
            return ()
        out = []
        for node, s in self.points:
            terms = ((node, sp.Integer(1)), (self.pivot, sp.Integer(-1)), (self.angle, -s))
            out.append((node, tuple((n, a) for n, a in terms if n != GROUND)))
        return tuple(out)

    def point_position(self, s: sp.Expr, x_o: sp.Expr, theta: sp.Expr) -> sp.Expr:
        r"""The displacement across the bar of the point at ``s``: :math:`x_O + s\sin\theta` (large angle).

        Examples
        --------
        >>> th = sp.Symbol("th")
        >>> Bar("b", angle="th", m=1, J=0, large_angle=True).point_position(2, 0, th)
        2*sin(th)
        """
        return x_o + s * (sp.sin(theta) if self.large_angle else theta)


def rolling_disk(
    name: str,
    center: str,
    angle: str,
    *,
    r: ExprLike | None = None,
    m: ExprLike | None = None,
    J: ExprLike | None = None,
    on: str = GROUND,
) -> Bar:
    r"""A disk rolling without slip on ``on`` (the ground or a moving surface node).

    The contact point is the disk's point at :math:`s = -r` from its centre,
    and it moves with the surface: :math:`x_c - r\theta = x_{on}`. The angle is
    positive when the disk rolls toward positive ``center``.

    Examples
    --------
    >>> d = rolling_disk("wheel", "x", "phi", r="r", m="m", J="J")
    >>> d.rows()
    (('ground', (('x', -1), ('phi', r))),)
    """
    radius = as_expr(r, default="r", element=name, what="radius")
    return Bar(
        name,
        angle=angle,
        pivot=center,
        # Bar's __post_init__ turns numbers and names into expressions
        m=cast(sp.Expr, m) if m is not None else parameter(name),
        J=cast("sp.Expr | None", J),
        points=((on, -radius),),
    )
