r"""Non-smooth elements: Coulomb friction, rigid stops with restitution, gear backlash.

They connect ``between=(a, b)`` like springs and dampers, with the same extension
:math:`e = x_b - x_a` and the same sign of the tension :math:`T` (positive when it
pulls the two ends together). What makes them non-smooth is decided by *modes*,
which the derivation states and the hybrid simulation
(:mod:`eomgen.numeric.hybrid`) switches with located events:

* :class:`Friction` — **slip**: :math:`T = \mu_k N \operatorname{sgn}\dot e`, against
  the relative velocity; **stick**: the constraint :math:`\dot e = 0` and a
  constraint force :math:`F` solved from the other forces; **breakaway** when
  :math:`|F| > \mu_s N`. Its law in the EOM is the slip law.
* :class:`RotationalFriction` — the same modes on a rotation: a brake (to the ground)
  or a slipping clutch (between two shafts), torque :math:`\mu_k N r_{eff}` or a
  torque capacity :math:`T_k` given directly.
* :class:`Stop` — a rigid stop closing at :math:`e = -g` (``gap``): an impact maps the
  relative velocity :math:`\dot e^+ = -r\,\dot e^-` (``restitution`` :math:`r`); it carries
  no force while open, so it adds nothing to the EOM.
* :class:`Backlash` — a dead band of width :math:`b` between two shafts (a gear
  mesh's play): no torque while :math:`|e| < b/2`, a stiff mesh :math:`k` beyond.

Examples
--------
>>> import sympy as sp
>>> f = Friction("pad", between=("belt", "x"), mu_k=0.3, mu_s=0.5, normal="N")
>>> f.tension(DELTA, RATE)
3*N*sign(v)/10
>>> Stop("floor", between=(GROUND, "y"), restitution=0.8).tension(DELTA, RATE)
0
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import sympy as sp

from eomgen.errors import ModelError
from eomgen.model.elements import (
    DELTA,
    GROUND,
    RATE,
    Domain,
    _check_between,
    _check_name,
    _check_positive,
    _integral,
    as_expr,
)
from eomgen.model.fields import ExprField, OptionalExprField, default
from eomgen.notation import product

__all__ = ["Backlash", "Friction", "RotationalFriction", "RotationalStop", "Stop"]

_ZERO = sp.Integer(0)


def _number_in(value: sp.Expr, lo: float, hi: float | None, name: str, what: str) -> None:
    """Refuse a numeric ``value`` outside ``[lo, hi]`` (symbols are checked when bound)."""
    if value.is_number and (
        not value.is_extended_real or value < lo or (hi is not None and value > hi)
    ):
        span = f"in [{lo:g}, {hi:g}]" if hi is not None else f"at least {lo:g}"
        msg = f"element '{name}': {what} must be {span}, got {value}"
        raise ModelError(msg)


@dataclass(frozen=True, slots=True)
class Friction:
    r"""Coulomb friction between two nodes: kinetic ``mu_k``, static ``mu_s``, normal force ``normal``.

    ``normal`` is the normal force :math:`N` (an expression, N); when omitted, the
    system takes the weight :math:`m g` of the masses on the one node of ``between``
    that carries mass (a block on a belt or on the floor), and refuses the element
    when neither or both nodes carry mass. ``mu_s`` defaults to ``mu_k`` and must not
    be below it.

    In the equations of motion friction is in its slip mode,
    :math:`T = \mu_k N \operatorname{sgn}\dot e` (a generalized non-conservative force in
    Lagrange's equation); the stick mode and the breakaway condition are steps of the
    derivation, and :func:`eomgen.simulate` switches between them.

    Examples
    --------
    >>> f = Friction("mu", between=("x", GROUND), mu_k="mu_k", normal=10)
    >>> f.mu_s, f.slip_force
    (mu_k, 10*mu_k)
    """

    name: str
    between: tuple[str, str]
    mu_k: OptionalExprField = default()
    mu_s: OptionalExprField = default()
    normal: OptionalExprField = default()

    domain = Domain.TRANSLATIONAL

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "between", _check_between(self.name, self.between))
        mu_k = as_expr(self.mu_k, default="mu_k", element=self.name, what="mu_k")
        mu_s = (
            mu_k
            if self.mu_s is None
            else as_expr(self.mu_s, default="mu_s", element=self.name, what="mu_s")
        )
        _number_in(mu_k, 0, None, self.name, "the kinetic coefficient mu_k")
        _check_positive(mu_k, self.name, "the kinetic coefficient mu_k")
        _number_in(mu_s, 0, None, self.name, "the static coefficient mu_s")
        if (mu_s - mu_k).is_number and mu_s < mu_k:
            msg = f"element '{self.name}': the static coefficient mu_s = {mu_s} is below the kinetic mu_k = {mu_k}"
            raise ModelError(msg)
        object.__setattr__(self, "mu_k", mu_k)
        object.__setattr__(self, "mu_s", mu_s)
        if self.normal is not None:
            normal = as_expr(self.normal, default="N", element=self.name, what="normal force")
            _check_positive(normal, self.name, "normal force")
            object.__setattr__(self, "normal", normal)

    @property
    def normal_force(self) -> sp.Expr:
        """The normal force :math:`N` (the system fills it in from the weight when omitted)."""
        if self.normal is None:
            msg = f"friction '{self.name}' has no normal force: give normal = ... (N), or put it in a System with gravity and a mass on one of its nodes"
            raise ModelError(msg)
        return self.normal

    @property
    def slip_force(self) -> sp.Expr:
        r"""The kinetic friction force :math:`\mu_k N`."""
        return product(cast(sp.Expr, self.mu_k), self.normal_force)

    @property
    def breakaway_force(self) -> sp.Expr:
        r"""The largest static friction force :math:`\mu_s N`."""
        return product(cast(sp.Expr, self.mu_s), self.normal_force)

    @property
    def law(self) -> sp.Expr:
        r"""The slip law in :data:`RATE`: :math:`\mu_k N \operatorname{sgn} v`."""
        return self.slip_force * sp.sign(RATE)

    @property
    def stiffness(self) -> sp.Expr | None:
        """Friction carries no stiffness."""
        return None

    @property
    def damping(self) -> sp.Expr | None:
        """Friction is not viscous."""
        return None

    @property
    def needs_normal(self) -> bool:
        """Whether the element's force is built from a normal force (always, for a sliding pad)."""
        return True

    def magnitudes(self) -> dict[str, sp.Expr]:
        """The named quantities a simulation needs as positive constants.

        Examples
        --------
        >>> sorted(Friction("f", between=("x", GROUND), mu_k=0.2, normal=5).magnitudes())
        ['mu_k', 'mu_s', 'normal force']
        """
        return {
            "mu_k": cast(sp.Expr, self.mu_k),
            "mu_s": cast(sp.Expr, self.mu_s),
            "normal force": self.normal_force,
        }

    def tension(self, e: sp.Expr, edot: sp.Expr) -> sp.Expr:
        r"""Return the slip-mode tension :math:`\mu_k N \operatorname{sgn}\dot e`."""
        return self.slip_force * sp.sign(edot)

    def potential_energy(self, e: sp.Expr) -> sp.Expr:
        """Friction stores nothing."""
        return _ZERO

    def dissipation(self, edot: sp.Expr) -> sp.Expr:
        """Zero: friction enters Lagrange's equation as a generalized force, not through D."""
        return _ZERO


@dataclass(frozen=True, slots=True)
class RotationalFriction(Friction):
    r"""Coulomb friction on a rotation: a brake (``between`` a shaft and the ground) or a clutch.

    The friction torque of a brake or a clutch is the textbook
    :math:`T = \mu N r_{eff}` (Shigley, Norton: the normal force :math:`N` pressing the
    linings, the effective friction radius :math:`r_{eff}` — the mean radius
    :math:`(r_o + r_i)/2` of an annular lining under uniform wear — and the friction
    coefficient; several friction surfaces multiply :math:`N`). Give ``mu_k``, ``mu_s``,
    ``normal`` (N) and ``radius`` (m), or the torque capacities directly: ``torque_k``
    (the slipping torque :math:`T_k`, N·m) and ``torque_s`` (the breakaway torque
    :math:`T_s`, defaults to :math:`T_k`), as a catalogue gives a brake's. Its modes are
    :class:`Friction`'s with the relative angular velocity
    :math:`\dot e = \dot\theta_b - \dot\theta_a`: slip,
    :math:`T = T_k \operatorname{sgn}\dot e`; stick, :math:`\dot e = 0` with the torque
    solved as a formula; breakaway when :math:`|T| > T_s`. The normal force is never
    taken from a weight: a brake's normal force is its actuator's.

    Examples
    --------
    >>> b = RotationalFriction("brake", between=("theta", GROUND), mu_k="mu_k", mu_s="mu_s",
    ...     normal="N", radius="r")
    >>> b.slip_force, b.breakaway_force
    (N*mu_k*r, N*mu_s*r)
    >>> RotationalFriction("clutch", between=("th1", "th2"), torque_k=12).breakaway_force
    12
    """

    radius: OptionalExprField = default()
    torque_k: OptionalExprField = default()
    torque_s: OptionalExprField = default()

    domain = Domain.ROTATIONAL

    def __post_init__(self) -> None:
        name = self.name
        _check_name(name)
        if self.torque_k is None and self.torque_s is not None:
            msg = f"element '{name}': the breakaway torque torque_s needs the slipping torque torque_k"
            raise ModelError(msg)
        if self.torque_k is None:
            if self.normal is None:
                msg = f"element '{name}': missing normal force; give normal = ... (N) and radius = ... (m), or the torque capacity torque_k = ... (N·m)"
                raise ModelError(msg)
            Friction.__post_init__(self)
            r = as_expr(self.radius, default=f"r_{name}", element=name, what="effective radius")
            _check_positive(r, name, "effective radius")
            object.__setattr__(self, "radius", r)
            return
        given = [w for w in ("mu_k", "mu_s", "normal", "radius") if getattr(self, w) is not None]
        if given:
            msg = f"element '{name}': give either the torque capacity torque_k (and torque_s) or mu_k, mu_s, normal and radius, not both ({', '.join(given)} given)"
            raise ModelError(msg)
        object.__setattr__(self, "between", _check_between(name, self.between))
        tk = as_expr(self.torque_k, default=f"T_k_{name}", element=name, what="torque_k")
        _number_in(tk, 0, None, name, "the slipping torque torque_k")
        _check_positive(tk, name, "slipping torque torque_k")
        ts = (
            tk
            if self.torque_s is None
            else as_expr(self.torque_s, default=f"T_s_{name}", element=name, what="torque_s")
        )
        _number_in(ts, 0, None, name, "the breakaway torque torque_s")
        if (ts - tk).is_number and ts < tk:
            msg = f"element '{name}': the breakaway torque torque_s = {ts} is below the slipping torque torque_k = {tk}"
            raise ModelError(msg)
        object.__setattr__(self, "torque_k", tk)
        object.__setattr__(self, "torque_s", ts)

    @property
    def needs_normal(self) -> bool:
        r"""Whether the torque is :math:`\mu N r_{eff}` (else a torque capacity is given)."""
        return self.torque_k is None

    @property
    def slip_force(self) -> sp.Expr:
        r"""The slipping torque :math:`T_k = \mu_k N r_{eff}` (or as given)."""
        if self.torque_k is not None:
            return self.torque_k
        return product(cast(sp.Expr, self.mu_k), self.normal_force, cast(sp.Expr, self.radius))

    @property
    def breakaway_force(self) -> sp.Expr:
        r"""The breakaway torque :math:`T_s = \mu_s N r_{eff}` (or as given)."""
        if self.torque_s is not None:
            return self.torque_s
        return product(cast(sp.Expr, self.mu_s), self.normal_force, cast(sp.Expr, self.radius))

    def magnitudes(self) -> dict[str, sp.Expr]:
        """The named quantities a simulation needs as positive constants.

        Examples
        --------
        >>> sorted(RotationalFriction("c", between=("a", "b"), torque_k=3).magnitudes())
        ['torque_k', 'torque_s']
        """
        if self.torque_k is not None:
            return {"torque_k": self.torque_k, "torque_s": cast(sp.Expr, self.torque_s)}
        return {**Friction.magnitudes(self), "effective radius": cast(sp.Expr, self.radius)}


@dataclass(frozen=True, slots=True)
class Stop:
    r"""A rigid stop: closes when :math:`e = x_b - x_a` reaches :math:`-g` (``gap``).

    The impact is instantaneous: the relative velocity reverses as
    :math:`\dot e^+ = -r\,\dot e^-` with the coefficient of restitution
    :math:`0 \le r \le 1` (``restitution``; 0: the bodies stay together, 1: elastic).
    Open, it carries no force (nothing in the EOM); resting on it, it pushes with
    whatever force keeps :math:`\dot e = 0` and lets go when that force would pull.
    A *compliant* stop (a spring that engages across a gap) is a
    :class:`~eomgen.model.elements.Contact`.

    Examples
    --------
    >>> s = Stop("floor", between=(GROUND, "y"), restitution=0.8)
    >>> s.gap, s.restitution
    (0, 4/5)
    """

    name: str
    between: tuple[str, str]
    gap: ExprField = default(_ZERO)
    restitution: ExprField = default(_ZERO)

    domain = Domain.TRANSLATIONAL

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "between", _check_between(self.name, self.between))
        gap = as_expr(self.gap, default="g_stop", element=self.name, what="gap")
        _number_in(gap, 0, None, self.name, "the gap")
        r = as_expr(self.restitution, default="e", element=self.name, what="restitution")
        _number_in(r, 0, 1, self.name, "the coefficient of restitution")
        object.__setattr__(self, "gap", gap)
        object.__setattr__(self, "restitution", r)

    @property
    def law(self) -> sp.Expr:
        """No force while open: the law is zero."""
        return _ZERO

    @property
    def stiffness(self) -> sp.Expr | None:
        """A rigid stop has no stiffness."""
        return None

    @property
    def damping(self) -> sp.Expr | None:
        """A rigid stop has no damping."""
        return None

    def tension(self, e: sp.Expr, edot: sp.Expr) -> sp.Expr:
        """Zero: the stop acts only through impacts and while resting."""
        return _ZERO

    def potential_energy(self, e: sp.Expr) -> sp.Expr:
        """A rigid stop stores nothing."""
        return _ZERO

    def dissipation(self, edot: sp.Expr) -> sp.Expr:
        """A rigid stop dissipates only in impacts."""
        return _ZERO


@dataclass(frozen=True, slots=True)
class RotationalStop(Stop):
    """A rigid stop between two rotational nodes (gap in rad).

    Examples
    --------
    >>> RotationalStop("limit", between=("theta", GROUND), gap=0.1).domain.value
    'rotational'
    """

    domain = Domain.ROTATIONAL


@dataclass(frozen=True, slots=True)
class Backlash:
    r"""Gear backlash: a dead band of width :math:`b` (``band``, rad) between two shafts.

    Inside the band, :math:`|e| < b/2` with :math:`e = \theta_b - \theta_a`, the mesh
    transmits no torque. At its edges the teeth meet: rigidly by default, an impact with
    the coefficient of restitution ``restitution`` (0: they stay in contact and drive,
    like a :class:`Stop` on each side of the band), or, with a mesh stiffness ``k``,
    through the law :math:`T = k\,(e - \operatorname{clip}(e, -b/2, b/2))`. Put it
    between the driving shaft and the pinion, the pinion tied to the gear by a
    :class:`~eomgen.model.transformers.Gear`: a tooth band :math:`\beta` on the
    pitch circle of radius :math:`r_p` is :math:`b = \beta / r_p` of pinion angle.

    Examples
    --------
    >>> bl = Backlash("play", between=("theta_m", "theta_p"), band=0.02, k="k_m")
    >>> bl.tension(sp.Rational(1, 20), 0)
    k_m/25
    >>> bl.tension(sp.Rational(1, 200), 0)
    0
    >>> [(s.between, s.gap) for s in Backlash("play", between=("a", "b"), band=0.02).sides()]
    [(('a', 'b'), 1/100), (('b', 'a'), 1/100)]
    """

    name: str
    between: tuple[str, str]
    band: OptionalExprField = default()
    k: OptionalExprField = default()
    restitution: ExprField = default(_ZERO)

    domain = Domain.ROTATIONAL

    def __post_init__(self) -> None:
        _check_name(self.name)
        object.__setattr__(self, "between", _check_between(self.name, self.between))
        band = as_expr(self.band, default="b", element=self.name, what="band")
        _check_positive(band, self.name, "band")
        object.__setattr__(self, "band", band)
        if self.k is not None:
            k = as_expr(self.k, default=self.name, element=self.name, what="mesh stiffness")
            _check_positive(k, self.name, "mesh stiffness")
            object.__setattr__(self, "k", k)
        r = as_expr(self.restitution, default="e", element=self.name, what="restitution")
        _number_in(r, 0, 1, self.name, "the coefficient of restitution")
        object.__setattr__(self, "restitution", r)
        if GROUND in self.between:
            msg = f"backlash '{self.name}' must sit between two shafts, not on the ground (a play against the frame is a pair of stops)"
            raise ModelError(msg)

    @property
    def half(self) -> sp.Expr:
        """Half the band, where the teeth touch."""
        return cast(sp.Expr, self.band) / 2

    @property
    def rigid(self) -> bool:
        """Whether the teeth meet rigidly (no mesh stiffness given)."""
        return self.k is None

    def sides(self) -> tuple[RotationalStop, RotationalStop]:
        """The two rigid flanks as stops: closing at :math:`e = -b/2` and at :math:`e = b/2`."""
        a, b = self.between
        return (
            RotationalStop(self.name, (a, b), gap=self.half, restitution=self.restitution),
            RotationalStop(self.name, (b, a), gap=self.half, restitution=self.restitution),
        )

    @property
    def law(self) -> sp.Expr:
        """The dead-band law in :data:`DELTA` (zero for rigid teeth: they act by impacts)."""
        return self.spring_tension(DELTA)

    @property
    def stiffness(self) -> sp.Expr | None:
        """Not linear: ``None``."""
        return None

    @property
    def damping(self) -> sp.Expr | None:
        """The mesh carries no damping."""
        return None

    def spring_tension(self, e: sp.Expr) -> sp.Expr:
        """The torque at twist ``e``: zero inside the band (and for rigid teeth)."""
        if self.k is None:
            return _ZERO
        h = self.half
        return self.k * (e - sp.Max(-h, sp.Min(h, e)))

    def tension(self, e: sp.Expr, edot: sp.Expr) -> sp.Expr:
        """Return the mesh torque at twist ``e``."""
        return self.spring_tension(e)

    def potential_energy(self, e: sp.Expr) -> sp.Expr:
        r"""The mesh energy :math:`\int_0^e T\,d\xi` (unevaluated: it differentiates to the law)."""
        if self.k is None:
            return _ZERO
        return _integral(self.spring_tension(DELTA), DELTA, e)

    def dissipation(self, edot: sp.Expr) -> sp.Expr:
        """The mesh dissipates nothing (rigid teeth: only in impacts)."""
        return _ZERO


def resolve_normal(f: Friction, masses: dict[str, sp.Expr], gravity: sp.Expr | None) -> Friction:
    """Return ``f`` with its normal force: as given, or the weight on its one massive node.

    ``masses`` maps a node to the total mass on it; ``gravity`` is the system's.

    Examples
    --------
    >>> f = Friction("pad", between=("belt", "x"), mu_k=0.2)
    >>> resolve_normal(f, {"x": sp.Symbol("m")}, sp.Symbol("g")).normal
    g*m
    """
    if f.normal is not None or not f.needs_normal:
        return f
    if isinstance(f, RotationalFriction):  # (a brake's normal force is its actuator's)
        msg = f"friction '{f.name}': missing normal force; give normal = ... (N)"
        raise ModelError(msg)
    loaded = [n for n in f.between if n != GROUND and n in masses]
    if gravity is None or len(loaded) != 1:
        why = (
            "the system declares no gravity"
            if gravity is None
            else "neither of its nodes carries a mass"
            if not loaded
            else "both of its nodes carry mass"
        )
        msg = f"friction '{f.name}': missing normal force ({why}); give normal = ... (N)"
        raise ModelError(msg)
    from dataclasses import replace

    return replace(f, normal=product(masses[loaded[0]], gravity))
