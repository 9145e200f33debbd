r"""Hybrid simulation: modes of friction, rigid stops and backlash switched by located events.

The equations of motion hold each friction element in its slip law
:math:`T = \mu_k N \operatorname{sgn}\dot e`. Here every :math:`\operatorname{sgn}\dot e` is
replaced by a mode value :math:`\sigma`: the slip direction :math:`\pm 1`, or, while the
element sticks, :math:`F/(\mu_k N)` with the constraint force :math:`F` solved at every
step from

.. math:: M\ddot q = f - J^T F, \qquad J\ddot q + h = 0

(:math:`J = \partial e/\partial q`, :math:`\ddot e = J\ddot q + h`), so nothing is smoothed
and nothing chatters. A rigid stop resting on its seat is the same constraint, one-sided.
The integration runs piecewise between terminal events of
:func:`scipy.integrate.solve_ivp`, each located on the dense output:

* **stick**: a slipping element's relative velocity crosses zero and the stick force
  there is within :math:`\mu_s N` (else the slip reverses); **slip**: a sticking
  element's :math:`|F|` reaches :math:`\mu_s N`, slipping with :math:`\operatorname{sgn}\dot e
  = \operatorname{sgn} F`.
* **impact**: a stop closes (:math:`e = -g`); the impulse along :math:`J` maps
  :math:`\dot e^+ = -r\,\dot e^-`. When the rebound speed falls below
  :data:`REST_FRACTION` of the largest impact speed on that stop, the bounces have
  converged (a Zeno sequence): the body **rests** on the stop, which **releases** it when
  its force would pull.
* **close**/**open**: a backlash's twist reaches the edge of its band (the mesh law has a
  kink there; each piece is integrated on its own).
* cords and contacts switch as in :func:`eomgen.simulate` (**slack**, **taut**, **open**,
  **close**), their forces entering the same constrained equations.

The dissipation of each friction element :math:`\int T\dot e\,dt` (which is
:math:`\mu_k N\int|\dot e|\,dt` over the slip phases) is integrated with the state.

Examples
--------
>>> import eomgen as eg
>>> block = eg.System("block", (eg.Mass("m", at="x"), eg.Force("P", at="x"),
...     eg.Friction("f", between=("x", eg.GROUND), mu_k=0.4, mu_s=0.5, normal=10)))
>>> sim = eg.simulate(block, 2.0, values={"m": 1}, inputs={"P": [(1.0, 6.0)]})
>>> for e in sim.events:
...     print(f"{e.time:.6g} {e.kind}: {e.detail}")
0 initial: sticking: stick force 0 N within mu_s N = 5 N
1 slip: stick force reached mu_s N = 5 N

The log opens with one ``initial`` entry per friction element, stop and backlash: its
mode at t = 0 (a stop's as given, before an impact at t = 0); every later entry is a
change.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any, ParamSpec

import numpy as np

from eomgen.derivation import EOM, derive
from eomgen.errors import ModelError, SimulationError
from eomgen.model import Backlash, System
from eomgen.model.units import unit_text
from eomgen.numeric._modes import REST_FRACTION, _event, _HybridPlant, _Run, has_modes
from eomgen.numeric.bind import parameter_values
from eomgen.numeric.bound import ParameterValues
from eomgen.numeric.results import Event, Simulation
from eomgen.numeric.simulate import (
    _UNITS,
    InitialValues,
    Inputs,
    _checked_t_final,
    _compile,
    _initial,
    _solver_options,
    _switch_limit,
)
from eomgen.numeric.simulate import simulate as _simulate_smooth

__all__ = ["REST_FRACTION", "has_modes", "simulate", "simulate_modes"]

_P = ParamSpec("_P")


def _integrate(
    run: _Run, t_final: float, x: np.ndarray, options: dict[str, Any], limit: int
) -> tuple[list[Any], bool]:
    """Integrate piecewise between switches and input jumps; return the segments and whether stopped."""
    from scipy.integrate import solve_ivp

    p = run.p
    guard, tt = 1e-12 * max(t_final, 1.0), 0.0
    given = np.array(x, dtype=float)
    x = run.start(x)  # (logs an impact at t = 0 of a stop touched while approaching)
    stops, others = _initial_modes(run, given, x)
    run.events[:0] = stops  # the state given, then what happens to it at t = 0
    run.events += others
    segments: list = []  # type: ignore[type-arg]  # (start, stop, dense, fmode, resting, turning times)
    while tt < t_final and len(segments) < limit:
        t_end = min([b for b in p.breaks if b > tt + guard] + [t_final])
        events, what = run.event_functions(tt, guard)
        fmode, resting, engaged = list(run.fmode), list(run.resting), list(run.engaged)
        sol = solve_ivp(
            _rhs(p, fmode, resting, engaged),
            (tt, t_end),
            x,
            events=events,
            dense_output=True,
            **options,
        )
        if sol.status < 0:
            msg = f"the integration of '{p.system.name}' failed at t = {sol.t[-1]:.6g} s: {sol.message}"
            raise ModelError(msg)
        stop = float(sol.t[-1])
        segments.append((tt, stop, sol.sol, fmode, resting, engaged, []))
        for j, name in enumerate(p.red.names):
            for te, xe in zip(
                sol.t_events[len(what) + j], sol.y_events[len(what) + j], strict=True
            ):
                if tt + 10 * guard < te < stop:
                    acc = p.solve(float(te), xe, fmode, resting, engaged)[0][1 + 2 * p.n + j]
                    kind = "maximum" if acc < 0 else "minimum"
                    unit = _UNITS[p.system.coordinate(name).kind.value][0]
                    run.events.append(
                        _event(
                            float(te),
                            "turning point",
                            name,
                            f"{kind} of {name}: {xe[j]:.6g} {unit}",
                        )
                    )
                    segments[-1][6].append(float(te))
        tt, x = stop, np.array(sol.y[:, -1])
        if sol.status == 1:
            for (kind, k), te in zip(what, sol.t_events[: len(what)], strict=True):
                if len(te) and abs(te[0] - tt) <= guard:
                    x = run.switch(kind, k, tt, x)
                    break
        elif tt < t_final:  # an input jump: the modes are decided again
            x = run.decide_stops(tt, x)
            run.decide_frictions(tt, x, list(range(len(p.frictions))))
    return segments, tt < t_final


def _initial_modes(run: _Run, given: np.ndarray, x: np.ndarray) -> tuple[list[Event], list[Event]]:
    """The ``initial`` entries of the log: each stop's and each friction's, backlash's mode at t = 0.

    A stop's entry describes the state ``given`` (before an impact at t = 0); a friction's
    and a compliant backlash's the mode the run starts in (``x``, after it).
    """
    p, tol, at_rest = run.p, run.tol, run.p.base(0.0, given)
    stuck = sum(1 for d in run.fmode if d == 0)
    forces = run.forces(0.0, x)[2]
    pressed = {j: forces[stuck + sum(run.resting[:j])] for j, r in enumerate(run.resting) if r}
    stops: dict[str, str] = {}
    sides: dict[str, list[int]] = {}
    for j, c in enumerate(p.stops):
        sides.setdefault(c.element.name, []).append(j)
    for name, js in sides.items():
        u, vu, _, f = map(unit_text, _UNITS[p.stops[js[0]].element.domain.value])
        touching = [
            j
            for j in js
            if abs(float(p.stops[j].e(*at_rest)) + p.stops[j].gap) <= tol * (1 + p.stops[j].gap)
        ]
        rate = {j: float(p.stops[j].ed(*at_rest)) for j in touching}
        if isinstance(p.system.element(name), Backlash):  # the two flanks at twist +-h
            c0 = p.stops[js[0]]
            where = f"twist {float(c0.e(*at_rest)) + 0.0:.6g} rad, edges at ±{c0.gap:.6g} rad"
            seated = [j for j in js if run.resting[j]]
            struck = [j for j in touching if rate[j] < -tol]
            edge = {js[0]: "−", js[-1]: "+"}  # the flank (a, b) closes at twist -h
            stops[name] = (
                f"closing at the {edge[struck[0]]} edge at {-rate[struck[0]]:.6g} {vu} "
                f"({where}): an impact at t = 0"
                if struck
                else f"in mesh at the {edge[seated[0]]} edge ({where}): the teeth drive"
                if seated
                else f"in the band, no torque ({where})"
            )
            continue
        j, c = js[0], p.stops[js[0]]
        opening = float(c.e(*at_rest)) + c.gap
        stops[name] = (
            f"touching, closing at {-rate[j]:.6g} {vu}: an impact at t = 0"
            if j in touching and rate[j] < -tol
            else f"resting on it, pressed with {-float(pressed[j]):.6g} {f}"
            if run.resting[j]
            else f"open, {opening:.6g} {u} from its seat"
        )
    start = p.base(0.0, x)
    sigma = run.forces(0.0, x)[1]
    others: list[Event] = []
    for i, c in enumerate(p.frictions):
        rot = c.element.domain.value == "rotational"
        what, lim, unit = ("torque", "T_s", unit_text("N*m")) if rot else ("force", "mu_s N", "N")
        kinetic = "T_k" if rot else "mu_k N"
        v = float(c.ed(*start))
        if run.fmode[i] == 0:
            detail = (
                f"sticking: stick {what} {sigma[i] * c.slip + 0.0:.6g} {unit} within {lim} = "
                f"{c.limit:.6g} {unit}"
            )
        elif abs(v) > tol * (1 + abs(v)):
            detail = (
                f"slipping, relative velocity {v:.6g} {_UNITS[c.element.domain.value][1]}, "
                f"slip {what} {kinetic} = {c.slip:.6g} {unit}"
            )
        else:  # at rest, but the stick force would exceed the limit: it breaks away at once
            held = [0 if k == i else d for k, d in enumerate(run.fmode)]
            stick = p.solve(0.0, x, held, run.resting, run.engaged)[1][i] * c.slip
            detail = (
                f"slipping from rest: the stick {what} {stick:.6g} {unit} exceeds {lim} = "
                f"{c.limit:.6g} {unit}"
            )
        others.append(_event(0.0, "initial", c.element.name, detail))
    for b, (e, _, h) in zip(p.backlashes, p.band, strict=True):
        twist = float(e(*start)) + 0.0
        inside = abs(twist) < h - tol * (1 + h)
        where = f"twist {twist:.6g} rad, edges at ±{h:.6g} rad"
        detail = f"in the band, no torque ({where})" if inside else f"in mesh ({where})"
        others.append(_event(0.0, "initial", b.name, detail))
    return [_event(0.0, "initial", k, d) for k, d in stops.items()], others


def _rhs(
    p: _HybridPlant, fmode: list[int], resting: list[bool], engaged: list[bool]
) -> Callable[[float, np.ndarray], np.ndarray]:
    n = p.n

    def fun(tt: float, x: np.ndarray) -> np.ndarray:
        args, sigma, _ = p.solve(tt, x, fmode, resting, engaged)
        iu = 1 + 3 * n
        power = [s * c.slip * float(c.ed(*args)) for s, c in zip(sigma, p.frictions, strict=True)]
        return np.array(
            [*args[1 + n : 1 + 3 * n], *(args[iu + iv] for _, iv in p.rate_index), *power],
            dtype=float,
        )

    return fun


def _signature_of(
    smooth: Callable[_P, Simulation],
) -> Callable[[Callable[..., Simulation]], Callable[_P, Simulation]]:
    """Give the decorated route ``smooth``'s signature, for type checkers and ``help()``."""

    def give(route: Callable[..., Simulation]) -> Callable[_P, Simulation]:
        route.__signature__ = inspect.signature(smooth)  # type: ignore[attr-defined]
        return route

    return give


@_signature_of(_simulate_smooth)
def simulate(model: EOM | System, t_final: float, **options: Any) -> Simulation:
    r"""Integrate the equations of motion, switching friction, stops, backlash, cords and contacts.

    The parameters (the same names, defaults and types), the result and the errors are
    those of :func:`eomgen.numeric.simulate.simulate`, which runs a system without
    friction, rigid stops or backlash; a system with them runs here
    (:func:`simulate_modes`), with the states and events described there.

    Examples
    --------
    >>> import eomgen as eg
    >>> block = eg.System("block", (eg.Mass("m", at="x"), eg.Friction("f", between=("x", eg.GROUND),
    ...     mu_k=0.5, normal=2)))
    >>> sim = simulate(block, 3.0, values={"m": 1}, x0={"velocity(x)": 2})
    >>> [(e.kind, round(e.time, 9)) for e in sim.events if e.kind != "turning point"]
    [('initial', 0.0), ('stick', 2.0)]

    (it stops at :math:`t = m v_0/(\mu_k N)` = 2 s.)
    """
    system = model if isinstance(model, System) else getattr(model.reduction, "system", None)
    if system is None or not has_modes(system):
        return _simulate_smooth(model, t_final, **options)
    try:
        given = inspect.signature(_simulate_smooth).bind(model, t_final, **options)
    except TypeError as err:  # an unknown keyword: as Python words it for the smooth route
        msg = f"simulate() {err}"
        raise TypeError(msg) from None
    given.apply_defaults()  # the defaults are the smooth route's, declared once there
    a = given.arguments
    t_final = _checked_t_final(t_final)
    eom = derive(model).eom if isinstance(model, System) else model
    return simulate_modes(
        eom, t_final, values=a["values"], inputs=a["inputs"], x0=a["x0"], outputs=a["outputs"],
        options=_solver_options(a["method"], a["rtol"], a["atol"], a["max_step"]),
        limit=_switch_limit(a["max_switches"]), points=a["points"],
    )  # fmt: skip


def simulate_modes(
    eom: EOM,
    t_final: float,
    *,
    values: ParameterValues | None,
    inputs: Inputs | None,
    x0: InitialValues | None,
    outputs: list[str] | tuple[str, ...] | None,
    options: dict[str, Any],
    limit: int,
    points: int,
) -> Simulation:
    """Simulate a system with friction, rigid stops or backlash (called by :func:`eomgen.simulate`).

    The arguments are :func:`eomgen.simulate`'s. Besides the outputs, the states ``x``
    hold for each friction element ``mode(name)`` (0 sticking, ±1 the slip direction),
    ``force(name)`` (its tension: the slip force or the stick force) and
    ``dissipated(name)`` (the energy it has dissipated), and for each stop
    ``engaged(name)`` (1 while a body rests on it) and ``force(name)`` (its tension
    then, negative when it pushes).

    Examples
    --------
    >>> import eomgen as eg
    >>> import sympy as sp
    >>> drop = eg.System("drop", (eg.Mass("m", at="y"), eg.Stop("floor", between=(eg.GROUND, "y"),
    ...     restitution=0.5)), coordinates=(eg.Coordinate("y", positive="up", gravity=-1),),
    ...     gravity=sp.Integer(10))
    >>> sim = eg.simulate(drop, 1.0, values={"m": 1}, x0={"y": 0.2})
    >>> [e.kind for e in sim.events][:4]
    ['initial', 'impact', 'turning point', 'impact']
    """
    red = eom.reduction
    assert red is not None  # simulate() checked it
    plant = _HybridPlant(eom, parameter_values(red.system, values), inputs)
    system = plant.system
    names = {b.name for b in system.branches}
    declared = [f"force({o})" if o in names else o for o in system.outputs]
    default = declared or [
        *red.names,
        *(f"force({c.element.name})" for c in plant.frictions),
        *(f"force({b.name})" for b in plant.one_sided),
    ]
    specs = default if outputs is None else list(outputs)
    compiled = [_compile(plant, s) for s in specs]
    out_fns = [plant.with_signs(expr) for _, expr, _ in compiled]
    tol = max(float(options.get("atol", 1e-12)), 1e-12) * 1e3
    run = _Run(plant, tol)
    x = np.concatenate([_initial(plant, x0), np.zeros(len(plant.frictions))])
    segments, stopped = _integrate(run, float(t_final), x, options, limit)
    stop_names = list(dict.fromkeys(c.element.name for c in plant.stops))
    grid = np.linspace(0.0, float(t_final), max(int(points), 2))
    ts, ys, xs, n, nr = [], [], [], plant.n, len(plant.rate_index)
    for a, b, dense, fmode, resting, engaged, extra in segments:
        for s in [a, *sorted([*grid[(grid > a) & (grid < b)], *extra]), *([b] if b > a else [])]:
            state = dense(s)
            args, sigma, forces = plant.solve(float(s), state, fmode, resting, engaged)
            ts.append(s)
            ys.append([float(np.asarray(f(*args, *sigma), dtype=float)) for f in out_fns])
            held = iter(forces[sum(1 for d in fmode if d == 0) :])
            seats = dict.fromkeys(stop_names, (0.0, 0.0))
            for r, c in zip(resting, plant.stops, strict=True):
                if r:  # the flanks of a rigid backlash share its name: one of them is seated
                    seats[c.element.name] = (1.0, float(next(held)))
            stop_rows = [v for pair in seats.values() for v in pair]
            fr_rows = [
                v
                for d, sg, c, dis in zip(
                    fmode, sigma, plant.frictions, state[2 * n + nr :], strict=True
                )
                for v in (float(d), sg * c.slip, float(dis))
            ]
            flags = [1.0 if on else 0.0 for on in engaged]
            xs.append(
                [*args[1 : 1 + 2 * n], *state[2 * n : 2 * n + nr], *fr_rows, *stop_rows, *flags]
            )
    state_labels = (
        *red.names,
        *(f"velocity({q})" for q in red.names),
        *(plant.inputs[iw].func.__name__ for iw, _ in plant.rate_index),
        *(
            f"{what}({c.element.name})"
            for c in plant.frictions
            for what in ("mode", "force", "dissipated")
        ),
        *(f"{what}({name})" for name in stop_names for what in ("engaged", "force")),
        *(f"engaged({b.name})" for b in plant.one_sided),
    )
    sim = Simulation(
        t=np.array(ts),
        y=np.array(ys, dtype=float).T.reshape(len(compiled), -1),
        labels=tuple(c[0] for c in compiled),
        units=tuple(c[2] for c in compiled),
        events=tuple(sorted(run.events, key=lambda e: e.time)),
        title=f"Simulation of {system.name}",
        x=np.array(xs, dtype=float).T,
        state_labels=state_labels,
        values=tuple(sorted((str(k), float(v)) for k, v in plant.vals.items())),
    )
    if stopped:
        raise SimulationError(_stopped(system.name, run.events, float(t_final), limit), sim)
    return sim


def _stopped(name: str, events: list[Event], t_final: float, limit: int) -> str:
    """One line: where the run stopped, which elements switched and how fast."""
    switches = [e for e in events if e.kind not in ("turning point", "initial")]
    end = max((e.time for e in switches), default=0.0)
    who = ", ".join(sorted({e.element for e in switches})) or "the non-smooth elements"
    last = switches[-100:]
    pace = (
        f"; the last {len(last)} within {last[-1].time - last[0].time:.3g} s"
        if len(last) > 1
        else ""
    )
    return (
        f"simulation of '{name}' stopped at t = {end:.6g} s of {t_final:.6g} s: more than "
        f"{limit} mode switches of {who} (chattering or a Zeno sequence{pace}); the run is "
        "not a result: check the values and the initial state, raise max_switches, or "
        "simulate a shorter time"
    )
