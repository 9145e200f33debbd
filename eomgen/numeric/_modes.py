r"""The modes of a hybrid simulation: the plant with friction signs as mode values, the switching rules.

:class:`_HybridPlant` lambdifies the EOM with every :math:`\operatorname{sgn}\dot e` of a
friction element replaced by a mode value and solves the accelerations with the stuck
frictions and seated stops as constraints (:math:`M\ddot q = f - J^T F`,
:math:`J\ddot q + h = 0`); :class:`_Run` holds the modes of one run and applies the
switches (stick, slip, impact, rest, leave, a backlash's band edges, cords and contacts).
:mod:`eomgen.numeric.hybrid` integrates between them.

Examples
--------
>>> import eomgen as eg
>>> has_modes(eg.System("s", (eg.Mass("m", at="x"), eg.Stop("wall", between=("x", eg.GROUND)))))
True
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, cast

import numpy as np
import sympy as sp

from eomgen.derivation import EOM
from eomgen.derivation.common import branch_jacobian
from eomgen.derivation.modes import friction_signs
from eomgen.errors import ModelError
from eomgen.kinematics import Reduction
from eomgen.model import Backlash, Cord, Friction, System
from eomgen.model.friction import Stop
from eomgen.model.schema import kind_of
from eomgen.model.units import unit_text
from eomgen.notation import t
from eomgen.numeric.results import Event, EventKind
from eomgen.numeric.simulate import _SWITCH, _UNITS, _events, _Plant

__all__ = ["REST_FRACTION", "has_modes"]

#: A stop's bounces have converged when the rebound speed is below this fraction of
#: the largest impact speed on it: the body is then at rest on the stop.
REST_FRACTION = 1e-6


def _event(time: float, kind: EventKind, element: str = "", detail: str = "") -> Event:
    return Event(time=time, kind=kind, element=element, detail=detail)


def has_modes(system: System) -> bool:
    """Return whether ``system`` has friction, rigid stops or backlash (simulated here).

    Examples
    --------
    >>> import eomgen as eg
    >>> has_modes(eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)))))
    False
    """
    return any(isinstance(b, Friction | Stop | Backlash) for b in system.branches)


#: Why a non-smooth element needs mass on its nodes (docs/system-files.md).
_WHY = {
    "friction": "a massless node at a Coulomb contact has no defined slip velocity (the "
    "friction force is fixed by the slip direction alone, so nothing sets the node's speed)",
    "stop": "an impact at it has no defined rebound (the impulse law needs the mass of what "
    "strikes)",
    "backlash": "its motion in the dead band is not defined (no torque crosses the band, so "
    "nothing sets the node's speed)",
}


def _massless_message(red: Reduction, system: System, j: int) -> str:
    """One line: the massless coordinate ``j``, the non-smooth element it touches and why."""
    name = red.names[j]
    carries = "mass" if system.coordinate(name).kind.value == "translational" else "inertia"
    fix = f"give '{name}' {'a mass' if carries == 'mass' else 'an inertia'} (or tie it to a node that has one)"
    for b in system.branches:
        if isinstance(b, Friction | Stop | Backlash) and j in branch_jacobian(red, b):
            why = _WHY[
                "friction"
                if isinstance(b, Friction)
                else "stop"
                if isinstance(b, Stop)
                else "backlash"
            ]
            kind = kind_of(b).replace("_", " ")
            return f"{kind} '{b.name}': node '{name}' carries no {carries}: {why}; {fix}"
    elements = ", ".join(
        f"'{b.name}'" for b in system.branches if isinstance(b, Friction | Stop | Backlash)
    )
    return (
        f"system '{system.name}': coordinate '{name}' carries no {carries}; a simulation with "
        f"friction, stops or backlash ({elements}) switches their modes on M q'' = f - J^T F, "
        f"which needs mass on every coordinate; {fix}"
    )


def _independent(J: np.ndarray, order: list[int]) -> list[int]:
    """The rows of ``J`` taken in ``order`` that are independent of the rows taken before.

    A body resting on a stop while a friction on the same motion sticks (a block pushed
    against a wall on a rough floor) holds one motion twice: the split of the load is
    statically indeterminate. The stop, listed first, carries it; the friction carries
    what the stop cannot (nothing while the stop holds), and takes over when it leaves.
    """
    keep: list[int] = []
    for r in order:
        if np.linalg.matrix_rank(J[[*keep, r]]) > len(keep):
            keep.append(r)
    return sorted(keep)


class _Constraint:
    """The numeric functions of one friction element or stop: e, e', J, e'' and its limits."""

    def __init__(self, plant: _HybridPlant, b: Friction | Stop) -> None:
        e, ed = plant.extension(b)
        q = plant.red.q
        self.element = b
        self.e = plant.fn(e)
        self.ed = plant.fn(ed)
        self.edd = plant.fn(ed.diff(t))
        self.J = plant.fn(cast(sp.Expr, sp.Matrix([[e.diff(qi) for qi in q]])))
        self.edot_bound = plant.bound(ed)
        name = b.name
        if isinstance(b, Friction):
            need = b.magnitudes()
            try:
                got = {w: float(plant.bound(v)) for w, v in need.items()}  # (or TypeError)
            except TypeError:
                shown = ", ".join(f"{w} = {v}" for w, v in need.items())
                msg = f"friction '{name}': {', '.join(need)} must be constants ({shown})"
                raise ModelError(msg) from None
            if "mu_k" in got and not 0 < got["mu_k"] <= got["mu_s"]:
                msg = f"friction '{name}': need 0 < mu_k <= mu_s, got mu_k = {got['mu_k']:g}, mu_s = {got['mu_s']:g}"
                raise ModelError(msg)
            for w, v in got.items():
                if not v > 0:
                    msg = f"friction '{name}': the {w} must be positive, got {v:g}"
                    raise ModelError(msg)
            self.slip = float(plant.bound(b.slip_force))
            self.limit = float(plant.bound(b.breakaway_force))
            if self.limit < self.slip:
                msg = f"friction '{name}': the breakaway torque torque_s = {self.limit:g} is below the slipping torque torque_k = {self.slip:g}"
                raise ModelError(msg)
        else:
            gap, r = float(plant.bound(b.gap)), float(plant.bound(b.restitution))
            if gap < 0:
                msg = f"stop '{name}': the gap must not be negative, got {gap:g}"
                raise ModelError(msg)
            if not 0 <= r <= 1:
                msg = f"stop '{name}': the coefficient of restitution must be in [0, 1], got {r:g}"
                raise ModelError(msg)
            self.gap, self.r = gap, r
        self.largest_impact = 0.0

    def jacobian(self, args: list[float]) -> np.ndarray:
        return np.asarray(self.J(*args), dtype=float).reshape(-1)


class _HybridPlant(_Plant):
    """The lambdified EOM with every friction sign a mode value; stops and backlash on the side."""

    def __init__(self, eom: EOM, vals: dict[sp.Symbol, float], inputs: Mapping | None) -> None:  # type: ignore[type-arg]
        super().__init__(eom, vals, inputs)
        if self.massless:
            raise ModelError(_massless_message(self.red, self.system, self.massless[0]))
        branches = self.system.branches
        self.frictions = [  # a friction between two prescribed nodes acts on the sources only
            _Constraint(self, b)
            for b in branches
            if isinstance(b, Friction) and branch_jacobian(self.red, b)
        ]
        self.stops = [
            _Constraint(self, s)
            for b in branches
            if isinstance(b, Stop) or (isinstance(b, Backlash) and b.rigid)
            for s in (b.sides() if isinstance(b, Backlash) else (b,))
        ]  # rigid backlash: a stop on each flank
        self.backlashes = [b for b in branches if isinstance(b, Backlash) and not b.rigid]
        self.sigma = sp.symbols(f"SIGMA0:{len(self.frictions)}", real=True)
        forcing: Any = sp.Matrix(eom.forcing)
        for b, flag in zip(self.one_sided, self.S, strict=True):  # cords, contacts: when engaged
            e, ed = self.extension(b)
            jac = sp.Matrix([e.diff(q) for q in eom.q])
            forcing += (1 - flag) * b.tension(e, ed) * jac
        forcing = self.bound(forcing)
        for c, s in zip(self.frictions, self.sigma, strict=True):
            forcing = friction_signs(forcing, c.edot_bound, s)
        if forcing.has(sp.sign):
            msg = f"system '{self.system.name}': a friction law could not be matched to its element"
            raise ModelError(msg)
        self.fs = sp.lambdify((*self.args, *self.sigma), forcing, "numpy", cse=True)
        self.band = [
            (self.fn(e), self.fn(ed), float(self.bound(b.half)))
            for b in self.backlashes
            for e, ed in [self.extension(b)]
        ]

    def with_signs(self, expr: sp.Expr) -> Callable[..., Any]:
        """Lambdify an output expression with the friction signs replaced by the mode values."""
        out = self.bound(expr)
        for c, s in zip(self.frictions, self.sigma, strict=True):
            out = friction_signs(out, c.edot_bound, s)
        return sp.lambdify((*self.args, *self.sigma), out, "numpy", cse=True)

    def base(self, tt: float, x: np.ndarray, flags: list[bool] | None = None) -> list[float]:
        """The argument list at a state, accelerations zero; ``flags``: the engaged cords, contacts."""
        n = self.n
        u, du, ddu = ([s[k](tt) for s in self.signals] for k in range(3))
        for k, (iw, iv) in enumerate(self.rate_index):  # a velocity-driven node's position
            u[iw], du[iw], ddu[iw] = x[2 * n + k], u[iv], du[iv]
        on = [1.0 if f else 0.0 for f in flags] if flags is not None else [0.0] * len(self.S)
        return [tt, *x[: 2 * n], *np.zeros(n), *u, *du, *ddu, *on]

    def solve(
        self,
        tt: float,
        x: np.ndarray,
        fmode: list[int],
        resting: list[bool],
        flags: list[bool] | None = None,
    ) -> tuple[list[float], list[float], np.ndarray]:
        """Return the arguments with q'' solved, the friction mode values and the constraint forces.

        ``fmode`` is each friction's slip direction (0: sticking); ``resting`` each stop's.
        The forces are in the order of the stuck frictions, then the resting stops.
        """
        n = self.n
        args = self.base(tt, x, flags)
        sigma = [float(d) for d in fmode]
        M = np.atleast_2d(np.asarray(self.M(*args), dtype=float))
        f = np.asarray(self.fs(*args, *sigma), dtype=float).reshape(-1)
        acc = np.linalg.solve(M, f)
        held = [c for c, d in zip(self.frictions, fmode, strict=True) if d == 0]
        held += [c for c, r in zip(self.stops, resting, strict=True) if r]
        forces = np.zeros(0)
        if held:
            args[1 + 2 * n : 1 + 3 * n] = acc
            J = np.array([c.jacobian(args) for c in held])
            edd = np.array([float(c.edd(*args)) for c in held])
            MiJ = np.linalg.solve(M, J.T)
            nf = len(held) - sum(resting)  # the stuck frictions come first, then the stops
            keep = _independent(J, [*range(nf, len(held)), *range(nf)])
            forces = np.zeros(len(held))
            forces[keep] = np.linalg.solve(J[keep] @ MiJ[:, keep], edd[keep])
            acc = acc - MiJ @ forces
            stuck = iter(forces)
            sigma = [
                s if d != 0 else next(stuck) / c.slip
                for s, d, c in zip(sigma, fmode, self.frictions, strict=True)
            ]
        args[1 + 2 * n : 1 + 3 * n] = acc
        return args, sigma, forces

    def seated(self, tt: float, x: np.ndarray, c: _Constraint) -> np.ndarray:
        r"""Return the state moved along :math:`M^{-1}J^T` onto the seat, :math:`e = -g` exactly.

        A resting constraint holds :math:`\ddot e = 0` to the integration's tolerance; this
        removes the drift of :math:`e` it leaves when the body leaves the seat.
        """
        n, args = self.n, self.base(tt, x)
        M = np.atleast_2d(np.asarray(self.M(*args), dtype=float))
        J = c.jacobian(args)
        MiJ = np.linalg.solve(M, J)
        out = np.array(x, dtype=float)
        out[:n] -= MiJ * (float(c.e(*args)) + c.gap) / float(J @ MiJ)
        return out

    def impulse(self, tt: float, x: np.ndarray, c: _Constraint, target: float) -> np.ndarray:
        r"""Return the state after an impulse along :math:`J` that sets :math:`\dot e` to ``target``."""
        n, args = self.n, self.base(tt, x)
        M = np.atleast_2d(np.asarray(self.M(*args), dtype=float))
        J = c.jacobian(args)
        MiJ = np.linalg.solve(M, J)
        change = (target - float(c.ed(*args))) / float(J @ MiJ)
        out = np.array(x, dtype=float)
        out[n : 2 * n] += MiJ * change
        return out


class _Run:
    """The mode state of one run and the switching rules."""

    def __init__(self, plant: _HybridPlant, tol: float) -> None:
        self.p, self.tol = plant, tol
        self.fmode = [0] * len(plant.frictions)
        self.resting = [False] * len(plant.stops)
        self.engaged = [False] * len(plant.one_sided)  # cords and contacts
        self.release: list[tuple[float, float]] = []
        self.events: list[Event] = []

    def forces(self, tt: float, x: np.ndarray) -> tuple[list[float], list[float], np.ndarray]:
        return self.p.solve(tt, x, self.fmode, self.resting, self.engaged)

    def load_time(self, tt: float) -> float:
        """The time whose inputs load a switch at ``tt``: an input jump just after it, if any.

        A switch caused by a jump of a piecewise input is located just before it (where the
        event function's sign changes); the forces that decide the new mode are those after.
        """
        jump = min((b for b in self.p.breaks if b >= tt), default=tt)
        return jump if jump - tt <= self.tol * max(1.0, abs(tt)) else tt

    def decide_frictions(self, tt: float, x: np.ndarray, candidates: list[int]) -> None:
        """Stick the candidates at rest whose stick force is within the limit; the others slip."""
        p, todo = self.p, []
        for i in candidates:  # moving relative to each other: slipping that way
            v = float(p.frictions[i].ed(*p.base(tt, x)))
            if abs(v) > self.tol * (1 + abs(v)):
                self.fmode[i] = 1 if v > 0 else -1
            else:
                todo.append(i)
        for _ in range(len(todo) + 1):
            for i in todo:
                self.fmode[i] = 0
            _, sigma, _ = self.forces(self.load_time(tt), x)
            over = [i for i in todo if abs(sigma[i]) * p.frictions[i].slip > p.frictions[i].limit]
            if not over:
                return
            worst = max(
                over, key=lambda i: abs(sigma[i]) * p.frictions[i].slip / p.frictions[i].limit
            )
            self.fmode[worst] = 1 if sigma[worst] > 0 else -1
            todo.remove(worst)

    def redecide_frictions(self, tt: float, x: np.ndarray, cause: str) -> None:
        """Decide every friction again after ``cause`` (an impact, a stop letting go); log changes.

        An impact changes velocities at once: a slipping friction may stop or reverse and
        a stuck one may be set slipping; a stop letting go changes the stick forces.
        """
        before = list(self.fmode)
        self.decide_frictions(tt, x, list(range(len(self.fmode))))
        for i, (was, now) in enumerate(zip(before, self.fmode, strict=True)):
            if was == now:
                continue
            c = self.p.frictions[i]
            rot = c.element.domain.value == "rotational"
            what, lim = ("stick torque", "T_s") if rot else ("stick force", "mu_s N")
            kind: EventKind = "stick" if now == 0 else "slip"
            detail = (
                f"{cause} stops the relative motion, {what} within {lim}"
                if now == 0
                else f"{cause} reverses the slip"
                if was
                else f"{cause} sets it slipping"
            )
            self.events.append(_event(tt, kind, c.element.name, detail))

    def seat(self, tt: float, x: np.ndarray, j: int) -> None:
        """A stop touched at zero relative speed: rest on it if it pushes, else stay open."""
        self.resting[j] = True
        _, _, forces = self.forces(tt, x)
        held = sum(1 for d in self.fmode if d == 0)
        self.resting[j] = bool(forces[held + sum(self.resting[:j])] <= 0)

    def decide_stops(self, tt: float, x: np.ndarray) -> np.ndarray:
        """After an input jump: a seated body leaves or is struck; an open stop may be struck."""
        p = self.p
        for j, c in enumerate(p.stops):
            args = p.base(tt, x)
            opening, rate = float(c.e(*args)) + c.gap, float(c.ed(*args))
            if not self.resting[j] and abs(opening) > self.tol * (1 + c.gap):
                continue
            if rate > self.tol * (1 + abs(rate)):
                if self.resting[j]:
                    self.resting[j] = False
                    x = p.seated(tt, x, c)
                    self.events.append(_event(tt, "leave", c.element.name, "the input jumped"))
            elif rate < -self.tol * (1 + abs(rate)):
                self.resting[j] = False
                x = self.impact(tt, x, j)
        return x

    def impact(self, tt: float, x: np.ndarray, j: int) -> np.ndarray:
        p, c = self.p, self.p.stops[j]
        before = float(c.ed(*p.base(tt, x)))
        c.largest_impact = max(c.largest_impact, abs(before))
        after = -c.r * before
        rests = abs(after) <= max(REST_FRACTION * c.largest_impact, 1e-12)
        x = p.impulse(tt, x, c, 0.0 if rests else after)
        unit = _UNITS[c.element.domain.value][1]
        detail = f"relative velocity {before:.6g} {unit} -> {0.0 if rests else after:.6g} {unit}"
        self.events.append(_event(tt, "impact", c.element.name, detail))
        if rests:
            self.seat(tt, x, j)
            if self.resting[j]:
                why = "no rebound: they move together" if c.r == 0 else "the bounces have converged"
                self.events.append(_event(tt, "rest", c.element.name, why))
        return x

    def start(self, x: np.ndarray) -> np.ndarray:
        p = self.p
        for j, c in enumerate(p.stops):
            args = p.base(0.0, x)
            opening, rate = float(c.e(*args)) + c.gap, float(c.ed(*args))
            if opening < -self.tol * (1 + c.gap):
                msg = f"stop '{c.element.name}': the initial state is inside the stop (e + g = {opening:.6g})"
                raise ModelError(msg)
            if abs(opening) <= self.tol * (1 + c.gap):
                if rate < -self.tol:
                    x = self.impact(0.0, x, j)
                elif abs(rate) <= self.tol:
                    self.seat(0.0, x, j)
        for i in range(len(p.one_sided)):  # at zero stretch the approach decides, as in simulate
            self.engaged[i] = p.engages(i, 0.0, x, self.engaged, self.tol)
        args = p.point(0.0, x, self.engaged)
        self.release = [(0.0, max(p.stretch(i, args)[0], 0.0)) for i in range(len(p.one_sided))]
        self.decide_frictions(0.0, x, list(range(len(p.frictions))))
        return x

    def event_functions(self, t0: float, guard: float) -> tuple[list[Any], list[tuple[str, int]]]:
        """Terminal switch events with what each one is, then the turning points."""
        p, out, what = self.p, [], []
        fmode, resting, engaged = list(self.fmode), list(self.resting), list(self.engaged)

        def make(fn: Callable[[float, np.ndarray], float], after: float, direction: float) -> Any:
            def g(tt: float, x: np.ndarray) -> float:
                return after if tt - t0 < guard else (fn(tt, x) or after * 1e-300)

            g.terminal, g.direction = True, direction  # type: ignore[attr-defined]
            return g

        for i, c in enumerate(p.frictions):
            d = fmode[i]
            if d:

                def rate(tt: float, x: np.ndarray, c: _Constraint = c) -> float:
                    return float(c.ed(*p.base(tt, x)))

                out.append(make(rate, d, -d))
            else:

                def excess(tt: float, x: np.ndarray, i: int = i, c: _Constraint = c) -> float:
                    sigma = p.solve(tt, x, fmode, resting, engaged)[1]
                    return abs(sigma[i]) * c.slip - c.limit

                out.append(make(excess, -1.0, 1.0))
            what.append(("friction", i))
        for j, c in enumerate(p.stops):
            if resting[j]:
                held = sum(1 for d in fmode if d == 0) + sum(resting[:j])

                def pull(tt: float, x: np.ndarray, held: int = held) -> float:
                    return float(p.solve(tt, x, fmode, resting, engaged)[2][held])

                out.append(make(pull, -1.0, 1.0))
            else:

                def opening(tt: float, x: np.ndarray, c: _Constraint = c) -> float:
                    return float(c.e(*p.base(tt, x))) + c.gap

                out.append(make(opening, 1.0, -1.0))
            what.append(("stop", j))
        for k, (e, ed, h) in enumerate(p.band):
            for edge in (h, -h):

                def g(
                    tt: float, x: np.ndarray, e: Any = e, ed: Any = ed, edge: float = edge
                ) -> float:
                    args = p.base(tt, x)
                    side = float(e(*args)) - edge
                    if tt - t0 < guard and abs(side) <= self.tol * (1 + abs(edge)):
                        return float(np.sign(float(ed(*args)))) or 1.0  # the side it moves to
                    return side or 1e-300

                g.terminal, g.direction = True, 0  # type: ignore[attr-defined]
                out.append(g)
                what.append(("backlash", k))
        one_sided = _events(p, engaged, self.release, t0, guard)[: len(p.one_sided)]
        out += one_sided  # the cords' and contacts' switches, as simulate locates them
        what += [("one-sided", i) for i in range(len(one_sided))]
        turning = [(lambda _tt, x, j=j: float(x[p.n + j]) or 1e-300) for j in range(p.n)]
        return out + turning, what

    def switch(self, kind: str, k: int, tt: float, x: np.ndarray) -> np.ndarray:
        """Apply the switch of element ``k`` of ``kind`` located at ``tt``."""
        p = self.p
        if kind == "friction":
            c = p.frictions[k]
            rot = c.element.domain.value == "rotational"  # a brake, a clutch: a torque
            what, lim = ("stick torque", "T_s") if rot else ("stick force", "mu_s N")
            if self.fmode[k]:  # slipping, came to relative rest
                x = p.impulse(tt, x, c, 0.0)  # removes the event's round-off
                self.decide_frictions(tt, x, [k])
                kind_: EventKind = "stick" if self.fmode[k] == 0 else "slip"
                detail = (
                    f"relative velocity zero, {what} within {lim}"
                    if kind_ == "stick"
                    else f"the slip reverses: the {what} would exceed {lim}"
                )
                self.events.append(_event(tt, kind_, c.element.name, detail))
            else:
                sigma = self.forces(self.load_time(tt), x)[1]
                self.fmode[k] = 1 if sigma[k] > 0 else -1
                self.events.append(
                    _event(
                        tt,
                        "slip",
                        c.element.name,
                        f"{what} reached {lim} = {c.limit:.6g} {unit_text('N*m') if rot else 'N'}",
                    )
                )
        elif kind == "one-sided":
            self._one_sided(k, tt, x)
        elif kind == "stop":
            if self.resting[k]:
                self.resting[k] = False
                x = p.seated(tt, x, p.stops[k])
                self.events.append(
                    _event(tt, "leave", p.stops[k].element.name, "the stop would pull")
                )
                cause = f"'{p.stops[k].element.name}' let go"
            else:
                x = self.impact(tt, x, k)
                cause = f"the impact at '{p.stops[k].element.name}'"
            self.redecide_frictions(tt, x, cause)
        else:
            b, (e, ed, h) = p.backlashes[k], p.band[k]
            args = p.base(tt, x)
            entering = float(e(*args)) * float(ed(*args)) < 0
            detail = f"twist at the band edge, |e| = {h:.6g} rad"
            self.events.append(_event(tt, "open" if entering else "close", b.name, detail))
        return x

    def _one_sided(self, i: int, tt: float, x: np.ndarray) -> None:
        """A cord or contact at its switch: engage or release it as :func:`simulate` does."""
        p, b = self.p, self.p.one_sided[i]
        st, rate, _ = p.stretch(i, p.point(tt, x, self.engaged))
        tol = self.tol
        grazing = abs(st) <= tol * (1 + abs(st)) and abs(rate) <= tol * (1 + abs(rate))
        now = p.engages(i, tt, x, self.engaged, tol) if grazing else not self.engaged[i]
        if now == self.engaged[i]:  # a touch without approach: no switch
            return
        self.engaged[i], self.release[i] = now, (tt, max(st, 0.0))
        u, v = _UNITS[b.domain.value][:2]
        kind: EventKind = _SWITCH[isinstance(b, Cord)][now]
        detail = f"stretch {st:.6g} {u}, stretch rate {rate:.6g} {v}"
        self.events.append(_event(tt, kind, b.name, detail))
