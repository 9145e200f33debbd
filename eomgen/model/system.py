r"""The System: an immutable graph of coordinates, elements, transformers and sources.

A system is validated when it is built: every node an element refers to
exists (or, when no coordinates are declared, the coordinates are inferred
from the elements), every element sits on coordinates of its domain, names
are unique, and something in the system stores kinetic energy or dissipates.

Examples
--------
>>> from eomgen.model import Damper, Force, Mass, Spring, System, GROUND
>>> car = System("Quarter car", elements=(
...     Mass("m", at="z"), Spring("k", between=("z", GROUND)),
...     Damper("c", between=("z", GROUND)), Force("F", at="z")))
>>> [c.name for c in car.coordinates]
['z']
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any, Self, TypeVar, cast, overload

import sympy as sp

from eomgen import display
from eomgen.errors import ModelError
from eomgen.model.bodies import Bar
from eomgen.model.elements import (
    GROUND,
    Contact,
    Cord,
    Damper,
    Domain,
    Inertia,
    Mass,
    RotationalDamper,
    Spring,
    TorsionalSpring,
)
from eomgen.model.fields import Field, GravityField, Number, default
from eomgen.model.friction import (
    Backlash,
    Friction,
    RotationalFriction,
    RotationalStop,
    Stop,
    resolve_normal,
)
from eomgen.model.sources import Force, Motion, Torque
from eomgen.model.transformers import Cable, Drum, Gear, Lever, Pulley, Sense
from eomgen.model.units import parameter_si
from eomgen.notation import parameter

__all__ = [
    "Body",
    "Branch",
    "Coordinate",
    "Element",
    "Inertial",
    "Parameter",
    "Source",
    "System",
    "Transformer",
]

Inertial = Mass | Inertia
Branch = (
    Spring
    | TorsionalSpring
    | Damper
    | RotationalDamper
    | Cord
    | Contact
    | Friction
    | RotationalFriction
    | Stop
    | RotationalStop
    | Backlash
)
Transformer = Gear | Drum | Lever | Pulley | Cable
Source = Force | Torque | Motion
Body = Bar
Element = Inertial | Branch | Transformer | Source | Body

# (the element types of_type picks: one type variable per argument)
_E1 = TypeVar("_E1")
_E2 = TypeVar("_E2")
_E3 = TypeVar("_E3")
_E4 = TypeVar("_E4")
_E5 = TypeVar("_E5")

_INERTIAL = (Mass, Inertia)
_BRANCH = (Spring, Damper, Cord, Contact, Friction, Stop, Backlash)  # subclasses included
_TRANSFORMER = (Gear, Drum, Lever, Pulley, Cable)
_SOURCE = (Force, Motion)
_BODY = (Bar,)


# "clockwise" must not silently mean ccw: spelled-out senses are read too
_SENSES = {
    "cw": Sense.CW,
    "clockwise": Sense.CW,
    "ccw": Sense.CCW,
    "counterclockwise": Sense.CCW,
    "anticlockwise": Sense.CCW,
}


@dataclass(frozen=True, slots=True)
class Coordinate:
    r"""A generalized node: a displacement or a rotation with a declared positive direction.

    ``gravity`` is the component of the gravitational acceleration along the
    positive direction, as a multiple of :math:`g`: ``1`` for a coordinate
    positive downward, ``-1`` upward, :math:`-\sin\beta` up an incline.
    ``positive`` describes the positive direction in words; for a rotation it
    may be ``"cw"`` or ``"ccw"`` (the default), which gears take into account.
    ``velocity`` optionally names the velocity (``"omega"``) for outputs.

    Examples
    --------
    >>> Coordinate("x", positive="down", gravity=1).kind
    <Domain.TRANSLATIONAL: 'translational'>
    """

    name: str
    kind: Domain = Domain.TRANSLATIONAL
    positive: str = ""
    gravity: GravityField = default(sp.Integer(0))
    velocity: str = ""
    description: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            msg = f"coordinate name {self.name!r} must be an identifier"
            raise ModelError(msg)
        if self.name == GROUND:
            msg = f"'{GROUND}' is the fixed reference and cannot be declared as a coordinate"
            raise ModelError(msg)
        try:
            object.__setattr__(self, "kind", Domain(self.kind))
        except ValueError:
            msg = f"coordinate '{self.name}': kind must be 'translational' or 'rotational', got {self.kind!r}"
            raise ModelError(msg) from None
        g = self.gravity
        if isinstance(g, int | float) and not isinstance(g, bool):
            g = sp.nsimplify(g)
        if not isinstance(g, sp.Expr):
            msg = f"coordinate '{self.name}': gravity component must be a number or expression"
            raise ModelError(msg)
        object.__setattr__(self, "gravity", g)
        if g != 0 and self.kind == Domain.ROTATIONAL:
            msg = f"coordinate '{self.name}': a rotation has no gravity component (use a drum)"
            raise ModelError(msg)
        if self.velocity and not self.velocity.isidentifier():
            msg = f"coordinate '{self.name}': velocity name {self.velocity!r} must be an identifier"
            raise ModelError(msg)

    @property
    def sense(self) -> Sense | None:
        """The sense of positive rotation, when declared as cw/ccw (or spelled out)."""
        word = "".join(ch for ch in self.positive.lower() if ch.isalpha())
        return _SENSES.get(word)


@dataclass(frozen=True, slots=True)
class Parameter:
    """Metadata of a parameter: a description, its SI unit and optionally an SI value.

    Examples
    --------
    >>> Parameter("k", description="suspension stiffness", unit="N/m", value=5e4).value
    50000.0
    """

    name: str
    description: str = ""
    unit: str = ""
    value: float | None = None
    given: str = ""  # the value as the user wrote it (e.g. "2500 lbf")

    @property
    def symbol(self) -> sp.Symbol:
        """The parameter's symbol."""
        return sp.Symbol(self.name, positive=True)


def _element_nodes(e: Element) -> tuple[str, ...]:
    match e:
        case Mass() | Inertia() | Force() | Motion():
            return (e.at,)
        case Pulley() | Bar():
            return e.nodes
        case _:
            return tuple(e.between)


def _element_domains(e: Element) -> tuple[Domain | None, ...]:
    match e:
        case Gear() | Drum() | Lever() | Pulley() | Cable() | Bar():
            return tuple(e.domains)
        case Motion():
            return (None,)
        case _:
            return (e.domain,) * len(_element_nodes(e))


@dataclass(frozen=True, slots=True)
class System(display.Shown):
    """A lumped mechanical system: coordinates, elements and inputs, validated on construction.

    Parameters
    ----------
    name : str
        The system's name.
    elements : tuple
        Masses, inertias, springs, dampers, transformers and sources.
    coordinates : tuple of Coordinate, optional
        Declared coordinates (kind, positive direction, gravity component).
        When empty they are inferred from the elements' domains.
    gravity : sympy.Expr, optional
        The gravitational acceleration (a symbol ``g`` or a number); required
        when any coordinate has a gravity component.
    independent : tuple of str, optional
        Coordinates to prefer as the independent (generalized) coordinates.
    outputs : tuple of str, optional
        Default outputs for transfer functions (all coordinates when empty).
    parameters : tuple of Parameter, optional
        Descriptions, units and values of the parameters.
    source, description : str
        Where the system comes from (a problem number) and what it is.

    Examples
    --------
    >>> from eomgen.model import Mass, Spring, GROUND
    >>> System("sdof", elements=(Mass("m", at="x"), Spring("k", between=("x", GROUND)))).node_names
    ('x',)
    """

    name: str
    elements: tuple[Element, ...]
    coordinates: tuple[Coordinate, ...] = ()
    gravity: Field[Number | None, sp.Expr | None] = default()
    independent: tuple[str, ...] = ()
    outputs: tuple[str, ...] = ()
    parameters: tuple[Parameter, ...] = ()
    source: str = ""
    description: str = ""
    # built by __post_init__ (None only until then)
    _index: dict[str, Element] = field(default=None, repr=False, compare=False)  # type: ignore[arg-type]
    _coords: dict[str, Coordinate] = field(default=None, repr=False, compare=False)  # type: ignore[arg-type]
    _velocities: dict[str, str] = field(default=None, repr=False, compare=False)  # type: ignore[arg-type]

    def __post_init__(self) -> None:
        object.__setattr__(self, "elements", tuple(self.elements))
        object.__setattr__(self, "coordinates", tuple(self.coordinates))
        object.__setattr__(self, "independent", tuple(self.independent))
        object.__setattr__(self, "outputs", tuple(self.outputs))
        object.__setattr__(self, "parameters", tuple(self.parameters))
        if self.gravity is not None and not isinstance(self.gravity, sp.Basic):
            if isinstance(self.gravity, bool) or not isinstance(self.gravity, int | float):
                msg = f"system '{self.name}': gravity must be a number or a sympy expression"
                raise ModelError(msg)
            object.__setattr__(self, "gravity", sp.nsimplify(self.gravity))
        self._validate()

    # -- validation -------------------------------------------------------
    def _validate(self) -> None:
        self._resolve_normals()
        index: dict[str, Element] = {}
        for e in self.elements:
            if not isinstance(e, _INERTIAL + _BRANCH + _TRANSFORMER + _SOURCE + _BODY):
                msg = f"system '{self.name}': {e!r} is not an eomgen element"
                raise ModelError(msg)
            if e.name in index:
                msg = f"system '{self.name}': two elements are named '{e.name}'"
                raise ModelError(msg)
            index[e.name] = e
        declared = {c.name: c for c in self.coordinates}
        if len(declared) != len(self.coordinates):
            msg = f"system '{self.name}': a coordinate is declared twice"
            raise ModelError(msg)
        coords = dict(declared) if declared else self._infer_coordinates()
        for e in self.elements:
            for node, dom in zip(_element_nodes(e), _element_domains(e), strict=True):
                if node == GROUND:
                    continue
                if node not in coords:
                    known = ", ".join(sorted(coords)) or "none"
                    msg = f"element '{e.name}' refers to unknown node '{node}' (declared: {known})"
                    raise ModelError(msg)
                if dom is not None and coords[node].kind != dom:
                    msg = (
                        f"element '{e.name}' is {dom.value} but coordinate '{node}' "
                        f"is {coords[node].kind.value}"
                    )
                    raise ModelError(msg)
        used = {n for e in self.elements for n in _element_nodes(e)}
        for name in coords:
            if name not in used:
                msg = f"coordinate '{name}' is not connected to any element"
                raise ModelError(msg)
        self._check_names(index, coords)
        self._check_senses(coords)
        self._check_dangling(coords)
        if not any(
            isinstance(e, (*_INERTIAL, Damper, Cord, Contact)) for e in self.elements
        ) and not any(b.inertia != 0 for b in self.bodies):
            msg = f"system '{self.name}' has no dynamics: no mass, inertia or damper"
            raise ModelError(msg)
        grav = [c.name for c in coords.values() if c.gravity != 0]
        if grav and self.gravity is None:
            msg = (
                f"coordinate '{grav[0]}' has a gravity component but system "
                f"'{self.name}' declares no gravity"
            )
            raise ModelError(msg)
        self._check_large_angle(coords)
        for b in self.of_type(*_BODY):
            if (b.along or b.gravity != 0) and self.gravity is None:
                msg = (
                    f"bar '{b.name}' lies in gravity (axis {b.axis.value!r}) but system "
                    f"'{self.name}' declares no gravity"
                )
                raise ModelError(msg)
        for name in self.independent:
            if name not in coords:
                msg = f"independent coordinate '{name}' is not a coordinate of '{self.name}'"
                raise ModelError(msg)
        object.__setattr__(self, "coordinates", tuple(coords.values()))
        object.__setattr__(self, "_index", index)
        object.__setattr__(self, "_coords", coords)
        velocities = {c.velocity: c.name for c in coords.values() if c.velocity}
        object.__setattr__(self, "_velocities", velocities)

    def _resolve_normals(self) -> None:
        """Give each friction element without a normal force the weight on its massive node."""
        if not any(isinstance(e, Friction) and e.normal is None for e in self.elements):
            return
        masses: dict[str, sp.Expr] = {}
        for m in self.elements:
            if isinstance(m, Mass):
                masses[m.at] = masses.get(m.at, sp.Integer(0)) + m.m
        object.__setattr__(
            self,
            "elements",
            tuple(
                resolve_normal(e, masses, self.gravity) if isinstance(e, Friction) else e
                for e in self.elements
            ),
        )

    def _infer_coordinates(self) -> dict[str, Coordinate]:
        kinds: dict[str, tuple[Domain, str]] = {}
        order: dict[str, None] = {}  # the nodes in order of first use (a dict: O(1) lookups)
        for e in self.elements:
            for node, dom in zip(_element_nodes(e), _element_domains(e), strict=True):
                if node == GROUND:
                    continue
                order.setdefault(node, None)
                if dom is None:
                    continue
                if node in kinds and kinds[node][0] != dom:
                    other = kinds[node][1]
                    msg = (
                        f"element '{e.name}' is {dom.value} but node '{node}' is "
                        f"{kinds[node][0].value} (from element '{other}')"
                    )
                    raise ModelError(msg)
                kinds.setdefault(node, (dom, e.name))
        return {n: Coordinate(n, kinds.get(n, (Domain.TRANSLATIONAL, ""))[0]) for n in order}

    def _check_names(self, index: dict[str, Element], coords: dict[str, Coordinate]) -> None:
        signals = {e.name for e in self.elements if isinstance(e, _SOURCE)}
        for name in signals & set(coords):
            msg = f"source '{name}' has the same name as a coordinate"
            raise ModelError(msg)
        for c in coords.values():
            if c.velocity and (c.velocity in coords or c.velocity in signals):
                msg = f"coordinate '{c.name}': velocity name '{c.velocity}' is already used"
                raise ModelError(msg)

    def _check_senses(self, coords: dict[str, Coordinate]) -> None:
        # A gear reads the sense of rotation from the coordinate: say it plainly.
        for e in self.elements:
            if isinstance(e, Gear):
                for node in e.between:
                    c = coords.get(node)
                    if c is not None and c.positive and c.sense is None:
                        msg = (
                            f"element '{e.name}': coordinate '{node}' has positive direction "
                            f"{c.positive!r}; a geared rotation must be 'cw' or 'ccw'"
                        )
                        raise ModelError(msg)

    def _check_large_angle(self, coords: dict[str, Coordinate]) -> None:
        """A large-angle bar hangs from a plain node; its points are nobody's pivot or rope."""
        bars = self.of_type(*_BODY)
        points = {n: b for b in bars for n, _ in b.points}
        swinging = [b for b in bars if b.large_angle]
        for b in swinging:
            parent = points.get(b.pivot)
            if parent is not None and parent.large_angle and parent.along != 0 and b.along != 0:
                continue  # a chain of hanging (or standing) large-angle bars: exact in the plane
            if b.pivot in points:
                msg = (
                    f"bar '{b.name}' turns through large angles but hangs from point "
                    f"'{b.pivot}' of bar '{points[b.pivot].name}': large-angle chains of bars "
                    "are beyond eomgen's one-line nodes (docs/limits.md)"
                )
                raise ModelError(msg)
        for b in swinging:
            for n, _ in b.points:
                if n == GROUND:
                    msg = f"bar '{b.name}': a large-angle bar cannot roll (a point on the ground)"
                    raise ModelError(msg)
                others = [
                    e.name
                    for e in self.elements
                    if e is not b
                    and n in _element_nodes(e)
                    and isinstance(e, (*_TRANSFORMER, *_BODY, Motion))
                    and not (isinstance(e, Bar) and e in swinging and e.pivot == n)
                ]
                if others or n in self.independent:
                    what = f"element '{others[0]}'" if others else "the independent list"
                    msg = (
                        f"point '{n}' of large-angle bar '{b.name}' moves by x_O + s sin(theta) "
                        f"and cannot also be held by {what} (docs/limits.md)"
                    )
                    raise ModelError(msg)

    def _check_dangling(self, coords: dict[str, Coordinate]) -> None:
        touch: dict[str, list[Element]] = {n: [] for n in coords}
        for e in self.elements:
            for node in _element_nodes(e):
                if node != GROUND:
                    touch[node].append(e)
        for node, els in touch.items():
            if els and all(isinstance(e, _SOURCE) for e in els):
                names = ", ".join(f"'{e.name}'" for e in els)
                msg = (
                    f"node '{node}' is acted on only by source {names} (no mass, spring, "
                    "damper or transformer is there): is the node name mistyped?"
                )
                raise ModelError(msg)
            if (
                len(els) == 1
                and isinstance(els[0], _BRANCH)
                and GROUND not in _element_nodes(els[0])
            ):
                msg = (
                    f"node '{node}' is held only by element '{els[0].name}' "
                    "(nothing else acts on it): is the node name mistyped?"
                )
                raise ModelError(msg)

    # -- queries ----------------------------------------------------------
    @property
    def node_names(self) -> tuple[str, ...]:
        """The coordinate names, in declaration order."""
        return tuple(c.name for c in self.coordinates)

    def has_node(self, name: str) -> bool:
        """Whether ``name`` is a coordinate of the system (in O(1)).

        Examples
        --------
        >>> from eomgen.model import Mass
        >>> s = System("s", (Mass("m", at="x"),))
        >>> s.has_node("x"), s.has_node("y")
        (True, False)
        """
        return name in self._coords

    @property
    def velocity_names(self) -> Mapping[str, str]:
        """The velocity names the coordinates declare, each mapped to its coordinate's name.

        Examples
        --------
        >>> from eomgen.model import Coordinate, Mass
        >>> s = System("s", (Mass("m", at="x"),), coordinates=(Coordinate("x", velocity="v"),))
        >>> dict(s.velocity_names)
        {'v': 'x'}
        """
        return MappingProxyType(self._velocities)

    def coordinate(self, name: str) -> Coordinate:
        """Return the coordinate called ``name``."""
        if name in self._coords:
            return self._coords[name]
        msg = f"system '{self.name}' has no coordinate '{name}'"
        raise ModelError(msg)

    def element(self, name: str) -> Element:
        """Return the element called ``name``.

        Examples
        --------
        >>> from eomgen.model import Mass, Spring, GROUND
        >>> System("s", (Mass("m", at="x"), Spring("k", between=("x", GROUND)))).element("k").k
        k
        """
        try:
            return self._index[name]
        except KeyError:
            msg = f"system '{self.name}' has no element '{name}'"
            raise ModelError(msg) from None

    @overload
    def of_type(self, kind: type[_E1], /) -> tuple[_E1, ...]: ...
    @overload
    def of_type(self, k1: type[_E1], k2: type[_E2], /) -> tuple[_E1 | _E2, ...]: ...
    @overload
    def of_type(
        self, k1: type[_E1], k2: type[_E2], k3: type[_E3], /
    ) -> tuple[_E1 | _E2 | _E3, ...]: ...
    @overload
    def of_type(
        self, k1: type[_E1], k2: type[_E2], k3: type[_E3], k4: type[_E4], /
    ) -> tuple[_E1 | _E2 | _E3 | _E4, ...]: ...
    @overload
    def of_type(
        self, k1: type[_E1], k2: type[_E2], k3: type[_E3], k4: type[_E4], k5: type[_E5], /
    ) -> tuple[_E1 | _E2 | _E3 | _E4 | _E5, ...]: ...
    def of_type(self, *types: type[Any]) -> tuple[Any, ...]:  # (typed by the overloads)
        """Return the elements that are instances of ``types``, in order."""
        return tuple(e for e in self.elements if isinstance(e, types))

    @property
    def inertials(self) -> tuple[Inertial, ...]:
        """Masses and inertias."""
        return self.of_type(*_INERTIAL)

    @property
    def branches(self) -> tuple[Branch, ...]:
        """Springs, dampers, cords, contacts, friction elements, stops and backlash."""
        return tuple(e for e in self.elements if isinstance(e, _BRANCH))

    @property
    def transformers(self) -> tuple[Transformer, ...]:
        """Gears, drums, levers, pulleys and cables."""
        return self.of_type(*_TRANSFORMER)

    @property
    def bodies(self) -> tuple[Body, ...]:
        """Rigid bodies (bars, disks, pulley wheels)."""
        return self.of_type(*_BODY)

    def bar_of_point(self, node: str) -> tuple[Bar, sp.Expr] | None:
        """Return the bar that ``node`` is a point of, and the point's position, if any."""
        for b in self.bodies:
            for n, s in b.points:
                if n == node:
                    return b, s
        return None

    @property
    def sources(self) -> tuple[Source, ...]:
        """Forces, torques and motions."""
        return self.of_type(*_SOURCE)

    @property
    def symbols(self) -> frozenset[sp.Symbol]:
        """Every parameter symbol that appears in the system."""
        out: set[sp.Basic] = set()  # free symbols: sympy types them Basic
        for e in self.elements:
            for f in e.__dataclass_fields__:
                v = getattr(e, f)
                if isinstance(v, sp.Basic):
                    out |= {
                        x
                        for x in v.free_symbols
                        if isinstance(x, sp.Symbol) and x.name not in ("delta", "v", "omega")
                    }
                elif f == "points":
                    out |= {x for _, pos in v for x in pos.free_symbols}
        for c in self.coordinates:
            out |= c.gravity.free_symbols
        if self.gravity is not None and (
            self.coordinates_with_gravity or any(b.along or b.gravity != 0 for b in self.bodies)
        ):
            out |= self.gravity.free_symbols
        return frozenset(cast("set[sp.Symbol]", out))

    @property
    def coordinates_with_gravity(self) -> tuple[Coordinate, ...]:
        """Coordinates with a nonzero gravity component."""
        return tuple(c for c in self.coordinates if c.gravity != 0)

    def parameter(self, name: str) -> Parameter | None:
        """Return the metadata of parameter ``name``, if declared."""
        for p in self.parameters:
            if p.name == name:
                return p
        return None

    def values(
        self, overrides: Mapping[str | sp.Symbol, object] | None = None
    ) -> dict[sp.Symbol, float]:
        """Return the SI values of the parameters: those declared, updated by ``overrides``.

        This is the one map from parameters to numbers: the CLI, :func:`eomgen.bind`,
        :func:`eomgen.simulate` and the figures all use it. Each value is keyed by the
        symbol the system *uses* (a symbol declared in Python as ``sp.Symbol("k")``,
        without assumptions, is the key, not the positive ``k`` of the declaration), so
        that substituting the map into the system's expressions replaces every
        parameter that has a value.

        Parameters
        ----------
        overrides : Mapping, optional
            Values keyed by name or symbol: numbers (SI), pint quantities or strings
            with a unit (``"5e4 N/m"``, ``"2500 lbf"`` for a mass), converted with
            :func:`eomgen.model.units.parameter_si` for the role of the declared unit.

        Returns
        -------
        dict
            Symbol (as it appears in the system) -> float.

        Raises
        ------
        UnitError
            An override that cannot be read or whose unit does not fit the parameter.

        Examples
        --------
        >>> k = sp.Symbol("k")  # no assumptions: not the declared positive k
        >>> s = System("s", (Mass("m", at="x"), Spring("k", between=("x", GROUND), k=k)),
        ...            parameters=(Parameter("m", unit="kg", value=2.0), Parameter("k", value=5.0)))
        >>> s.values()[k]
        5.0
        >>> sorted((str(x), v) for x, v in s.values({"m": "3 kg"}).items())
        [('k', 5.0), ('m', 3.0)]
        """
        used = {x.name: x for x in self.symbols}
        out = {
            used.get(p.name, p.symbol): float(p.value)
            for p in self.parameters
            if p.value is not None
        }
        for key, value in (overrides or {}).items():
            name = key if isinstance(key, str) else key.name
            declared = self.parameter(name)
            unit = declared.unit if declared is not None else ""
            out[used.get(name, parameter(name))] = parameter_si(name, value, unit)
        return out

    def with_elements(self, elements: Iterable[Element]) -> Self:
        """Return a copy with other elements (validated again)."""
        return replace(self, elements=tuple(elements))
