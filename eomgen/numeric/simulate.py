r"""Simulate nonlinear and one-sided systems: :math:`M(q)\ddot q = f(q,\dot q,u,t)` with events.

:math:`M` and :math:`f` are lambdified separately and :math:`M` is solved numerically at
every step (never inverted symbolically); nonlinear laws are used as declared. Cords and
contacts are switched on and off: the integration runs piecewise between the terminal
events of :func:`scipy.integrate.solve_ivp`, each switch located on the dense output.

* A taut cord goes **slack** when its tension :math:`k(e-L)+c\dot e` falls to zero; a
  closed contact **opens** when its compression :math:`P=-k(e+g)-c\dot e` would turn tensile.
* A released element is massless: with damping it relaxes as :math:`k u + c\dot u = 0`
  from the stretch it had, and re-engages (**taut**, **close**) when the body catches up
  with its relaxing end (without damping: when its stretch crosses zero again).
* Velocity zero crossings are **turning point** events (the low point A of 4.2).

Examples
--------
>>> import eomgen as eg
>>> rotor = eg.System("4.12", (eg.Inertia("I", at="theta"), eg.Torque("tau", at="theta"), eg.RotationalDamper(
...     "C", between=("theta", eg.GROUND), law=sp.Symbol("a", positive=True) * eg.OMEGA**3)))
>>> sim = simulate(rotor, 5.0, values={"I": 1.0, "a": 1.0}, inputs={"tau": 8.0}, outputs=["velocity(theta)"])
>>> round(float(sim.output("velocity(theta)")[-1]), 6)  # the equilibrium speed (tau/a)**(1/3)
2.0
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any, TypeAlias, cast

import numpy as np
import sympy as sp

from eomgen.derivation import EOM, derive
from eomgen.errors import ModelError, SimulationError, UnboundParameterError
from eomgen.kinematics import Reduction
from eomgen.linear.language import ElementForce, Engaged, Motion, Term, parse_output
from eomgen.model import GROUND, Contact, Cord, System
from eomgen.notation import t
from eomgen.numeric.bind import parameter_values
from eomgen.numeric.bound import ParameterValues
from eomgen.numeric.results import Event, EventKind, Simulation
from eomgen.numeric.units import unit_of_quantity

__all__ = ["InitialValues", "Inputs", "engaged_at_end", "simulate"]

#: A simulation's inputs: name -> a constant, a sympy expression in ``t``, a function of
#: ``t``, or ``(time, value)`` pairs (piecewise constant).
Inputs: TypeAlias = Mapping[
    str, float | sp.Expr | Callable[[float], float] | Sequence[tuple[float, float]]
]
#: A simulation's initial values: ``{"y": 0, "velocity(y)": 4.47}`` or a velocity name.
InitialValues: TypeAlias = Mapping[str, float]
#: One integration segment: start, stop, dense output, modes, turning times.
_Segment: TypeAlias = tuple[float, float, Any, list[bool], list[float]]

_UNITS = {
    "translational": ("m", "m/s", "m/s^2", "N"),
    "rotational": ("rad", "rad/s", "rad/s^2", "N*m"),
}
_SWITCH: dict[bool, tuple[EventKind, EventKind]] = {
    True: ("slack", "taut"),
    False: ("open", "close"),
}  # Cord? -> (release, engage)
_MAX_SWITCHES = 10_000  # segments (switches and input jumps) before a run is stopped
_TINY = 1e-300  # an event function's exact zero, moved to the side the element is on


def _signal(
    name: str, spec: object
) -> tuple[tuple[Callable[[float], float], ...], tuple[float, ...]]:
    """Return the (value, rate, second rate) functions of an input, and its jump times."""
    if isinstance(spec, int | float) and not isinstance(spec, bool):
        spec = sp.Float(spec)
    if isinstance(spec, sp.Expr):
        f0, f1, f2 = (sp.lambdify(t, spec.diff(t, k), "math") for k in range(3))
        return (lambda s: float(f0(s)), lambda s: float(f1(s)), lambda s: float(f2(s))), ()
    if (
        isinstance(spec, list | tuple)
        and spec
        and all(isinstance(p, list | tuple) and len(p) == 2 for p in spec)
    ):
        times, vals = np.array([[float(a), float(b)] for a, b in spec]).T
        if np.any(np.diff(times) <= 0):
            msg = f"input '{name}': piecewise times must increase, got {list(times)}"
            raise ModelError(msg)
        piece = np.concatenate([[0.0], vals])  # zero before the first time
        return (
            lambda s: float(piece[np.searchsorted(times, s, "right")]),
            lambda _s: 0.0,
            lambda _s: 0.0,
        ), tuple(times)
    if callable(spec):
        f, h, h2 = spec, 1e-6, 1e-4
        return (
            lambda s: float(f(s)),
            lambda s: (f(s + h) - f(s - h)) / (2 * h),
            lambda s: (f(s + h2) - 2 * f(s) + f(s - h2)) / h2**2,
        ), ()
    msg = f"input '{name}': expected a number, a sympy expression in t, a function of t or a list of (time, value) pairs, got {spec!r}"
    raise ModelError(msg)


class _Plant:
    """The lambdified EOM and its one-sided elements; every function takes the flat arguments.

    They are ``t, q, q', q'', u, u', u'', S`` (``S``: 1 for each engaged one-sided element, else 0).
    """

    def __init__(self, eom: EOM, vals: dict[sp.Symbol, float], inputs: Inputs | None) -> None:
        red = cast(Reduction, eom.reduction)  # simulate() checked it
        self.red, self.system, self.n, self.vals = red, red.system, len(eom.q), vals
        self.inputs = (
            *eom.inputs,
            *(w for w, _ in eom.rates if w not in eom.inputs),
        )  # w' = v: w is a state
        self._floats, n, m = {k: sp.Float(v) for k, v in vals.items()}, self.n, len(self.inputs)
        self.Q, self.V, self.A = (sp.symbols(f"{p}0:{n}", real=True) for p in "QVA")
        U, DU, DDU = (sp.symbols(f"{p}0:{m}", real=True) for p in ("U", "DU", "DDU"))
        self.one_sided = [b for b in self.system.branches if isinstance(b, Cord | Contact)]
        self.S = sp.symbols(f"S0:{len(self.one_sided)}", real=True)
        self.rule = {
            x.diff(t, k): sym[k]
            for x, *sym in (
                *zip(eom.q, self.Q, self.V, self.A, strict=True),
                *zip(self.inputs, U, DU, DDU, strict=True),
            )
            for k in range(3)
        }
        self.args = (t, *self.Q, *self.V, *self.A, *U, *DU, *DDU, *self.S)
        self.rate_index = [(self.inputs.index(w), self.inputs.index(v)) for w, v in eom.rates]
        settable = [
            u.func.__name__ for k, u in enumerate(self.inputs) if k not in dict(self.rate_index)
        ]
        if bad := [key for key in inputs or {} if key not in settable]:
            msg = f"system '{self.system.name}' has no input '{bad[0]}' (inputs: {', '.join(settable) or 'none'})"
            raise ModelError(msg)
        sig = [
            _signal(u.func.__name__, (inputs or {}).get(u.func.__name__, 0.0)) for u in self.inputs
        ]
        self.signals, self.breaks = [s for s, _ in sig], sorted({b for _, br in sig for b in br})
        Mmat = sp.Matrix(eom.mass_matrix)
        self.inertial = [i for i in range(n) if any(Mmat[i, j] != 0 for j in range(n))]
        self.massless = [i for i in range(n) if i not in self.inertial]
        f, gens = sp.Matrix(eom.forcing), []
        for b in self.one_sided:
            e, ed = self.extension(b)
            jac = sp.Matrix([e.diff(q) for q in eom.q])
            f += b.tension(e, ed) * jac  # the forcing without this element (derived engaged)
            sigma, offset = (1, b.slack_length) if isinstance(b, Cord) else (-1, -b.gap)
            gens.append(
                (-b.tension(e, ed) * jac, sigma * (e - offset), sigma * ed, sigma * ed.diff(t))
            )
        self.M, self.f = self.fn(Mmat), self.fn(f)
        self.gen = [tuple(self.fn(x) for x in g) for g in gens]
        self.kc = [(float(self.bound(b.k)), float(self.bound(b.c))) for b in self.one_sided]

    def extension(self, b: Any) -> tuple[sp.Expr, sp.Expr]:
        (a, c), red = b.between, self.red
        return red.position_of(c) - red.position_of(a), red.velocity_of(c) - red.velocity_of(a)

    def bound(self, expr: sp.Expr | sp.MatrixBase | None) -> sp.Expr:
        out = sp.sympify(sp.sympify(expr).xreplace(self.rule).xreplace(self._floats))
        if free := sorted(str(x) for x in out.free_symbols - set(self.args)):
            msg = f"system '{self.system.name}': no value for parameter(s) {', '.join(free)} (give values=..., or --set on the command line)"
            raise UnboundParameterError(msg)
        return out

    def fn(self, expr: sp.Expr | sp.MatrixBase) -> Callable[..., Any]:
        return sp.lambdify(self.args, self.bound(expr), "numpy", cse=True)

    def point(
        self, tt: float, x: np.ndarray, modes: list[bool], *, accelerations: bool = False
    ) -> list[float]:
        """Return the argument list at a state, with q'' solved from M q'' = f.

        With ``accelerations`` the massless coordinates' q'' are solved too (for
        outputs; the integration needs only the inertial ones).
        """
        n, ii = self.n, self.inertial
        u, du, ddu = ([s[k](tt) for s in self.signals] for k in range(3))
        for k, (iw, iv) in enumerate(
            self.rate_index
        ):  # a velocity-driven node's position is a state
            u[iw], du[iw], ddu[iw] = x[n + len(ii) + k], u[iv], du[iv]
        v = np.zeros(n)
        v[ii] = x[n : n + len(ii)]  # massless rates: solved below
        args = [tt, *x[:n], *v, *np.zeros(n), *u, *du, *ddu, *(1.0 if s else 0.0 for s in modes)]
        if self.massless:
            self._massless_rates(args)
        if ii:
            Mm = np.atleast_2d(np.asarray(self.M(*args), dtype=float))
            for c, a in zip(
                ii, np.linalg.solve(Mm[np.ix_(ii, ii)], self.forces(args)[ii]), strict=True
            ):
                args[1 + 2 * n + c] = a
        if accelerations and self.massless:
            self._massless_accelerations(args)
        return args

    def forces(self, args: list[float]) -> np.ndarray:
        """Return f with the engaged one-sided elements' generalized forces added."""
        flags = args[len(args) - len(self.S) :]
        return sum(
            (
                np.asarray(g(*args), dtype=float).reshape(-1)
                for on, (g, *_) in zip(flags, self.gen, strict=True)
                if on
            ),
            np.asarray(self.f(*args), dtype=float).reshape(-1),
        )

    def _rate_jacobian(self, args: list[float], r: np.ndarray) -> np.ndarray:
        """Return G = d f_z / d q'_z of the massless rows (forward differences; r = f_z)."""
        z, base = self.massless, 1 + self.n
        G = np.empty((len(z), len(z)))
        for c, j in enumerate(z):
            trial, h = list(args), 1e-6 * max(1.0, abs(args[base + j]))
            trial[base + j] += h
            G[:, c] = (self.forces(trial)[z] - r) / h
        return G

    def _massless_accelerations(self, args: list[float]) -> None:
        r"""Solve :math:`\frac{d}{dt} f_z = 0` for the massless coordinates' accelerations.

        The massless rows :math:`f_z` stay zero along the motion, so their time
        derivative does: the derivative along the known rates (t; q by q'; the
        inertial q' by q''; each input by its rate), taken by a central difference,
        plus :math:`G\,\ddot q_z` with :math:`G = \partial f_z/\partial \dot q_z`.
        """
        z, n, m = self.massless, self.n, len(self.inputs)
        v0, a0, u0 = 1 + n, 1 + 2 * n, 1 + 3 * n
        tau = 1e-6 * max(1.0, abs(args[0]))

        def along(h: float) -> np.ndarray:
            a = list(args)
            a[0] += h
            for j in range(n):
                a[1 + j] += h * args[v0 + j]
            for j in self.inertial:
                a[v0 + j] += h * args[a0 + j]
            for k in range(m):
                a[u0 + k] += h * args[u0 + m + k]
                a[u0 + m + k] += h * args[u0 + 2 * m + k]
            return self.forces(a)[z]

        rate = (along(tau) - along(-tau)) / (2 * tau)
        G = self._rate_jacobian(args, self.forces(args)[z])
        for c, acc in zip(z, np.linalg.solve(G, -rate), strict=True):
            args[a0 + c] = acc

    def _massless_rates(self, args: list[float]) -> None:
        """Solve the rows f_z(q, q') = 0 of massless coordinates for their rates (Newton)."""
        z, base = self.massless, 1 + self.n
        for _ in range(30):
            r = self.forces(args)[z]
            G = self._rate_jacobian(args, r)
            try:
                dv = np.linalg.solve(G, -r)
            except np.linalg.LinAlgError:
                msg = f"massless coordinate(s) {', '.join(self.red.names[j] for j in z)} carry no damper: simulate cannot integrate them (use the linear responses)"
                raise ModelError(msg) from None
            for c, j in enumerate(z):
                args[base + j] += dv[c]
            if np.all(np.abs(dv) <= 1e-13 * (1 + np.abs([args[base + j] for j in z]))):
                return

    def derivative(self, modes: list[bool]) -> Callable[[float, np.ndarray], np.ndarray]:
        """Return F of x' = F(t, x) for these engagement states."""
        n, ii, iu = self.n, self.inertial, 1 + 3 * self.n

        def fun(tt: float, x: np.ndarray) -> np.ndarray:
            a = self.point(tt, x, modes)
            return np.array(
                [
                    *a[1 + n : 1 + 2 * n],
                    *(a[1 + 2 * n + i] for i in ii),
                    *(a[iu + iv] for _, iv in self.rate_index),
                ],
                dtype=float,
            )

        return fun

    def stretch(self, i: int, args: list[float]) -> tuple[float, float, float]:
        """Return element ``i``'s stretch (positive when engaged), its rate and its force."""
        s, r = float(self.gen[i][1](*args)), float(self.gen[i][2](*args))
        return s, r, self.kc[i][0] * s + self.kc[i][1] * r

    def engages(self, i: int, tt: float, x: np.ndarray, modes: list[bool], tol: float) -> bool:
        """Decide whether element ``i`` is engaged at this state, as event-driven simulators do.

        Stretched and loaded (the force it would carry ``k s + c s'`` not tensile): engaged;
        slack: released. At zero stretch the sign of the stretch rate decides (approaching:
        engaged), and at zero rate too the stretch acceleration of the free motion (the
        element released: it carries no force there either way). With no approach at all
        (a contact at rest) the element keeps its state: no event.
        """
        st, rate, force = self.stretch(i, self.point(tt, x, modes))
        if abs(st) > tol * (1 + abs(st)):
            return st > 0 and force >= 0
        if abs(rate) > tol * (1 + abs(rate)):
            return rate > 0
        free = [on and k != i for k, on in enumerate(modes)]
        accel = float(self.gen[i][3](*self.point(tt, x, free)))
        return accel > 0 if abs(accel) > tol * (1 + abs(accel)) else modes[i]


def _initial(plant: _Plant, x0: InitialValues | None) -> np.ndarray:
    red, n, ii = plant.red, plant.n, plant.inertial
    x = np.zeros(n + len(ii) + len(plant.rate_index))
    keys: dict[object, int] = {
        k: j for j, (name, q) in enumerate(zip(red.names, red.q, strict=True)) for k in (name, q)
    }
    for c, j in enumerate(ii):
        vname = plant.system.coordinate(name := red.names[j]).velocity
        keys |= dict.fromkeys(
            [f"velocity({name})", red.q[j].diff(t), *([vname] if vname else [])], n + c
        )
    keys |= {
        plant.inputs[iw].func.__name__: n + len(ii) + k
        for k, (iw, _) in enumerate(plant.rate_index)
    }
    if bad := [key for key in x0 or {} if key not in keys]:
        msg = f"initial condition {bad[0]!r}: not a state of system '{plant.system.name}' (states: {', '.join(k for k in keys if isinstance(k, str))})"
        raise ModelError(msg)
    for key, value in (x0 or {}).items():
        x[keys[key]] = float(value)
    return x


def _events(
    plant: _Plant, modes: list[bool], release: list[tuple[float, float]], t0: float, guard: float
) -> list:  # type: ignore[type-arg]
    """Terminal switch events (one per one-sided element), then the turning points (velocity zero)."""
    out = []
    for i, on in enumerate(modes):
        (k, c), (t_r, d0), direction = plant.kc[i], release[i], (-1.0 if on else 1.0)

        def g(
            tt: float,
            x: np.ndarray,
            i: int = i,
            on: bool = on,
            t_r: float = t_r,
            d0: float = d0,
            k: float = k,
            c: float = c,
            direction: float = direction,
        ) -> float:
            if tt - t0 < guard:  # just switched: stay on the near side
                return -direction
            st, _, force = plant.stretch(i, plant.point(tt, x, modes))
            value = force if on else st - (d0 * np.exp(-(tt - t_r) * k / c) if c else 0.0)
            return value or -direction * _TINY  # zero is the near side: at rest, no event

        g.terminal, g.direction = True, direction  # type: ignore[attr-defined]
        out.append(g)
    return [
        *out,
        *(
            (lambda _tt, x, j=j: float(x[plant.n + j]) or _TINY)  # at rest: no turning point
            for j in range(len(plant.inertial))
        ),
    ]


def _integrate(
    plant: _Plant, t_final: float, x: np.ndarray, options: dict[str, Any], limit: int
) -> tuple[list[_Segment], list[Event], bool]:
    """Integrate piecewise between switches and input jumps.

    Return the segments, the events and whether the run was stopped by the switch limit.
    """
    from scipy.integrate import solve_ivp

    tol = max(float(options.get("atol", 1e-12)), 1e-12)
    modes = [False] * len(plant.one_sided)
    for i in range(len(modes)):  # at zero stretch the approach decides (released if none)
        modes[i] = plant.engages(i, 0.0, x, modes, tol)
    args = plant.point(0.0, x, modes)
    release = [(0.0, max(plant.stretch(i, args)[0], 0.0)) for i in range(len(modes))]
    guard, n, nm, tt = 1e-12 * max(t_final, 1.0), plant.n, len(modes), 0.0
    segments: list[_Segment] = []
    events: list[Event] = []
    while tt < t_final and len(segments) < limit:
        t_end = min([b for b in plant.breaks if b > tt + guard] + [t_final])
        sol = solve_ivp(
            plant.derivative(list(modes)),
            (tt, t_end),
            x,
            events=_events(plant, modes, release, tt, guard),
            dense_output=True,
            **options,
        )
        if sol.status < 0:
            msg = f"the integration of '{plant.system.name}' failed at t = {sol.t[-1]:.6g} s: {sol.message}"
            raise ModelError(msg)
        segments.append((tt, stop := float(sol.t[-1]), sol.sol, list(modes), []))
        for j, coord in enumerate(plant.inertial):
            name = plant.red.names[coord]
            for te, xe in (
                (float(a), b)
                for a, b in zip(sol.t_events[nm + j], sol.y_events[nm + j], strict=True)
                if tt + 10 * guard < a < stop
            ):
                kind = "maximum" if plant.point(te, xe, modes)[1 + 2 * n + coord] < 0 else "minimum"
                unit = _UNITS[plant.system.coordinate(name).kind.value][0]
                events.append(
                    Event(
                        time=te,
                        kind="turning point",
                        element=name,
                        detail=f"{kind} of {name}: {xe[coord]:.6g} {unit}",
                    )
                )
                segments[-1][4].append(te)
        tt, x, args = stop, sol.y[:, -1], plant.point(stop, sol.y[:, -1], modes)
        for i, b in enumerate(plant.one_sided):
            if sol.status == 1 and len(sol.t_events[i]) and abs(sol.t_events[i][0] - tt) <= guard:
                st, rate, _ = plant.stretch(i, args)
                grazing = abs(st) <= tol * (1 + abs(st)) and abs(rate) <= tol * (1 + abs(rate))
                now = plant.engages(i, tt, x, modes, tol) if grazing else not modes[i]
                if now == modes[i]:  # a touch without approach: no switch
                    continue
                modes[i], release[i] = now, (tt, max(st, 0.0))
                kind = _SWITCH[isinstance(b, Cord)][modes[i]]
                node = next((n for n in b.between if n in plant.system.node_names), None)
                domain = plant.system.coordinate(node).kind.value if node else "translational"
                u, v = _UNITS[domain][:2]
                detail = f"stretch {st:.6g} {u}, stretch rate {rate:.6g} {v}"
                events.append(Event(time=tt, kind=kind, element=b.name, detail=detail))
    stopped = tt < t_final
    if stopped:
        events.append(
            Event(time=tt, kind="stopped", detail=f"more than {limit} switches (chattering)")
        )
    return segments, sorted(events, key=lambda e: e.time), stopped


def _compile(plant: _Plant, spec: str) -> tuple[str, sp.Expr, str]:
    """Read an output spec (the output language) into (label, expression in the arguments, SI unit)."""
    red, system = plant.red, plant.system
    flags = dict(zip((b.name for b in plant.one_sided), plant.S, strict=True))
    parsed = parse_output(system, str(spec))

    def tension(b: Any) -> sp.Expr:  # zero while a one-sided element is released
        return b.tension(*plant.extension(b)) * flags.get(b.name, 1)

    def term(x: Term) -> sp.Expr:
        match x:
            case Motion(node=node, order=order):
                return red.rate_subs(red.position_of(node).diff(t, order))
            case ElementForce(element=name):
                b = system.element(name)
                return (-1 if isinstance(b, Contact) else 1) * tension(b)
            case Engaged(element=name):
                return flags[name]
        tied = [b for b in system.branches if GROUND in b.between]  # reaction()
        return sp.Add(*(tension(b) * (1 if b.between[0] == GROUND else -1) for b in tied))

    expr = sp.Add(*(factor * term(x) for factor, x in parsed.terms))
    return parsed.text, expr, unit_of_quantity(parsed.quantity)


def simulate(
    model: EOM | System,
    t_final: float,
    *,
    values: ParameterValues | None = None,
    inputs: Inputs | None = None,
    x0: InitialValues | None = None,
    outputs: list[str] | tuple[str, ...] | None = None,
    max_step: float | None = None,
    rtol: float = 1e-9,
    atol: float = 1e-12,
    points: int = 1001,
    method: str = "DOP853",
    max_switches: int | None = None,
) -> Simulation:
    r"""Integrate the equations of motion from ``t = 0`` to ``t_final``, switching one-sided elements.

    Parameters
    ----------
    model : EOM or System
        What to simulate (a System is derived first).
    t_final : float
        The end time in seconds.
    values : mapping, optional
        Parameter values by name or symbol (SI numbers or strings with units) over the declared ones.
    inputs : mapping, optional
        Input name to a constant, a sympy expression in ``eg.t``, a function of ``t``, or a list
        of ``(time, value)`` pairs (piecewise constant, zero before the first time). Default 0.
    x0 : mapping, optional
        Initial values: ``{"y": 0, "velocity(y)": 4.47}`` (or a declared velocity name such as
        ``"omega"``). Default: rest at zero.
    outputs : sequence of str, optional
        ``"y"``, ``"omega"``, ``"velocity(y)"``, ``"acceleration(y)"``, ``"x2 - x1"``,
        ``"force(bungee)"`` (for a contact its compression; zero when released),
        ``"engaged(fender)"`` (1 or 0), ``"reaction()"``. Default: the system's outputs, else
        its coordinates and the one-sided elements' forces.
    max_step, rtol, atol, method : optional
        Passed to :func:`scipy.integrate.solve_ivp`.
    points : int, optional
        Evenly spaced samples; the turning points and the switch times (twice: just before
        and just after) are added.
    max_switches : int, optional
        Stop after this many integration segments (switches and input jumps; default 10,000).

    Returns
    -------
    Simulation
        Outputs, states ``x`` (with an ``engaged(name)`` row per one-sided element) and the
        events ``"slack"``, ``"taut"``, ``"open"``, ``"close"``, ``"turning point"``.

    Raises
    ------
    UnboundParameterError, ModelError
        A parameter without a value; an unknown input, initial condition or output.
    SimulationError
        The switch limit was reached before ``t_final`` (an element chattering); the
        error's ``simulation`` holds the run up to there, ending with a ``"stopped"`` event.

    Examples
    --------
    >>> import eomgen as eg
    >>> drop = eg.System("drop", (eg.Mass("m", at="x"), eg.Contact("pad", between=("x", eg.GROUND), gap=1)),
    ...     coordinates=(eg.Coordinate("x", positive="down", gravity=1),), gravity=sp.Integer(10))
    >>> sim = simulate(drop, 2.0, values={"m": 1, "pad": 1000})
    >>> [(e.kind, e.element) for e in sim.events if e.kind != "turning point"][:2]
    [('close', 'pad'), ('open', 'pad')]
    """
    t_final = _checked_t_final(t_final)
    eom = derive(model).eom if isinstance(model, System) else model
    if eom.reduction is None:
        msg = "simulate needs an EOM that came from a derivation (it carries its system)"
        raise ModelError(msg)
    plant = _Plant(eom, parameter_values(eom.reduction.system, values), inputs)
    default = [
        f"force({o})" if o in {b.name for b in plant.system.branches} else o
        for o in plant.system.outputs
    ] or [*plant.red.names, *(f"force({b.name})" for b in plant.one_sided)]
    compiled = [_compile(plant, s) for s in (default if outputs is None else outputs)]
    out_fn = sp.lambdify(plant.args, [plant.bound(e) for _, e, _ in compiled], "numpy", cse=True)
    limit = _switch_limit(max_switches)
    segments, events, stopped = _integrate(
        plant, t_final, _initial(plant, x0), _solver_options(method, rtol, atol, max_step), limit
    )
    grid = np.linspace(0.0, float(t_final), max(int(points), 2))
    ts, ys, xs, n = [], [], [], plant.n
    for a, b, dense, mode, extra in segments:
        for s in [a, *sorted([*grid[(grid > a) & (grid < b)], *extra]), *([b] if b > a else [])]:
            full = plant.point(float(s), state := dense(s), mode, accelerations=True)
            ts.append(s)
            ys.append(np.asarray(out_fn(*full), dtype=float).reshape(-1))
            xs.append(
                [
                    *full[1 : 1 + 2 * n],
                    *state[n + len(plant.inertial) :],
                    *full[len(full) - len(mode) :],
                ]
            )
    state_labels = (
        *plant.red.names,
        *(f"velocity({q})" for q in plant.red.names),
        *(plant.inputs[iw].func.__name__ for iw, _ in plant.rate_index),
        *(f"engaged({b.name})" for b in plant.one_sided),
    )
    sim = Simulation(
        t=np.array(ts),
        y=np.array(ys).T.reshape(len(compiled), -1),
        labels=tuple(c[0] for c in compiled),
        units=tuple(c[2] for c in compiled),
        events=tuple(events),
        title=f"Simulation of {plant.system.name}",
        x=np.array(xs).T,
        state_labels=state_labels,
        values=tuple(sorted((str(k), float(v)) for k, v in plant.vals.items())),
    )
    if stopped:
        raise SimulationError(_stopped_message(plant.system.name, events, float(t_final)), sim)
    return sim


def _checked_t_final(t_final: float) -> float:
    """``t_final`` as a float, or the error: a finite time above 0 s, at most 1e9 s."""
    if isinstance(t_final, bool | complex | str) or not 0 < float(t_final) < 1e9:
        msg = f"simulate: t_final must be a finite time above 0 s (at most 1e9 s), got {t_final!r}"
        raise ModelError(msg)
    return float(t_final)


def _solver_options(
    method: str, rtol: float, atol: float, max_step: float | None
) -> dict[str, Any]:
    """The keyword arguments of :func:`scipy.integrate.solve_ivp` for :func:`simulate`'s options."""
    return {"method": method, "rtol": rtol, "atol": atol, "max_step": max_step or np.inf}


def _switch_limit(max_switches: int | None) -> int:
    """The number of integration segments a run may take (``max_switches``, default 10,000)."""
    return _MAX_SWITCHES if max_switches is None else int(max_switches)


def _stopped_message(name: str, events: list[Event], t_final: float) -> str:
    """One line: where the run stopped, which elements switched and how fast."""
    switches = [e for e in events if e.kind in {"slack", "taut", "open", "close"}]
    end = events[-1].time
    who = ", ".join(sorted({e.element for e in switches})) or "the one-sided elements"
    last = switches[-100:]
    pace = (
        f"; the last {len(last)} switches within {last[-1].time - last[0].time:.3g} s"
        if len(last) > 1
        else ""
    )
    return (
        f"simulation of '{name}' stopped at t = {end:.6g} s of {t_final:.6g} s after "
        f"{len(switches)} switches of {who} (chattering{pace}): the run is not a result; "
        "check the initial state and the element values, or simulate a shorter time"
    )


def engaged_at_end(sim: Simulation, element: str) -> bool:
    """Return whether the one-sided ``element`` is engaged (taut, closed) at the end of ``sim``.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("rest", (eg.Mass("m", at="x"), eg.Contact("pad", between=("x", eg.GROUND), c="c_pad")),
    ...     coordinates=(eg.Coordinate("x", positive="down", gravity=1),), gravity=sp.Integer(10))
    >>> engaged_at_end(simulate(s, 1.0, values={"m": 1, "pad": 100, "c_pad": 20}), "pad")
    True
    """
    if sim.x is None or (label := f"engaged({element})") not in sim.state_labels:
        msg = f"'{element}' is not a cord or contact of this simulation"
        raise ModelError(msg)
    return bool(sim.x[sim.state_labels.index(label)][-1] > 0.5)
