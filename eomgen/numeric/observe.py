r"""Classic observations -> behaviour: damping ratio, natural frequencies, time constant.

What a student sees on a stopwatch or a chart recorder (one half cycle took
1.5 s; the next extreme was 0.2 of the first, on the other side; it settled
2.5 in lower; it spins down with a time constant of 0.5 s) fixes the
*behaviour* of a linear model: :math:`\zeta`, :math:`\omega_n`,
:math:`\omega_d`, :math:`\tau`, a steady-state gain. Each elementary function
below states its formula and returns a float; :func:`observe` combines named
observations into a :class:`Behaviour` with the derivation steps a student
can read. :mod:`eomgen.numeric.identify` then turns behaviour into element
values.

Examples
--------
Problem 4.1: released at :math:`+a`, after one half cycle (1.5 s) the balloon
is at :math:`-0.2a`.

>>> b = observe(half_cycle_ratio=-0.2, half_period="1.5 s")
>>> round(b.zeta, 4), round(b.omega_d, 4), round(b.omega_n, 4)
(0.4559, 2.0944, 2.3532)
>>> [s.title for s in b.steps]  # doctest: +NORMALIZE_WHITESPACE
['Logarithmic decrement', 'Damping ratio', 'Damped natural frequency',
 'Undamped natural frequency']
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from types import MappingProxyType

import sympy as sp

from eomgen.derivation import Step
from eomgen.errors import ModelError
from eomgen.model.units import G0, to_si
from eomgen.notation import equation

__all__ = [
    "GAIN",
    "OBSERVATIONS",
    "OMEGA_D",
    "OMEGA_N",
    "TAU",
    "ZETA",
    "Behaviour",
    "damped_frequency",
    "damping_ratio",
    "logarithmic_decrement",
    "natural_frequency",
    "natural_frequency_from_deflection",
    "observe",
    "steady_state_gain",
    "stiffness_from_deflection",
    "time_constant",
]

#: The symbols of behaviour, shared with :mod:`eomgen.numeric.identify`.
ZETA = sp.Symbol("zeta", positive=True)
OMEGA_N = sp.Symbol("omega_n", positive=True)
OMEGA_D = sp.Symbol("omega_d", positive=True)
TAU = sp.Symbol("tau", positive=True)
GAIN = sp.Symbol("K_dc", real=True)
_DELTA, _T = sp.symbols("delta T", positive=True)
_RATIO = sp.Symbol("r", real=True)

#: The observations :func:`observe` understands: key -> (unit role, meaning).
OBSERVATIONS: Mapping[str, tuple[str, str]] = MappingProxyType(
    {
        "ratio": ("dimensionless", "x(later extreme)/x(earlier extreme), signed, over half_cycles"),
        "half_cycles": ("dimensionless", "half cycles between the two extremes of 'ratio'"),
        "half_cycle_ratio": ("dimensionless", "x_(n+1/2)/x_n: the next extreme, one half cycle on"),
        "cycle_ratio": ("dimensionless", "x_(n+1)/x_n: successive peaks on the same side"),
        "log_decrement": ("dimensionless", "ln(x_n/x_(n+1)), per full cycle"),
        "zeta": ("dimensionless", "the damping ratio, known"),
        "period": ("time", "the damped period T_d"),
        "half_period": ("time", "the time of one half cycle, T_d/2"),
        "omega_d": ("frequency", "the damped natural frequency"),
        "omega_n": ("frequency", "the undamped natural frequency"),
        "static_deflection": ("length", "the static deflection under the body's own weight"),
        "time_constant": ("time", "the time constant of a first-order decay or rise"),
        "gain": ("any", "the steady-state gain y_ss/u"),
        "steady_state": ("any", "the steady-state output for a constant input of size 'step'"),
        "step": ("any", "the size of the constant input that gave 'steady_state'"),
    }
)


# Observations that are durations, frequencies or deflections: only positive values mean anything.
_POSITIVE = frozenset({"time", "frequency", "length"})


def _f4(x: float) -> sp.Float:
    return sp.Float(x, 4)


def logarithmic_decrement(ratio: float, half_cycles: float = 2) -> float:
    r"""Return the logarithmic decrement per full cycle from a ratio of extremes.

    .. math:: \delta = \frac{2}{h}\ln\frac{1}{|r|},\qquad
              r = \frac{x(t_0 + hT_d/2)}{x(t_0)} = \left(-e^{-\zeta\pi/\sqrt{1-\zeta^2}}\right)^h

    Parameters
    ----------
    ratio : float
        The later extreme over the earlier, signed: after an odd number of
        half cycles the sign changes (4.1: :math:`-0.2`); a positive ratio
        over an odd number of half cycles is read as a ratio of magnitudes.
    half_cycles : int, optional
        How many half cycles separate the extremes (2: successive peaks).

    Raises
    ------
    ModelError
        Unless :math:`0 < |r| < 1`, or for a negative ratio over an even
        number of half cycles (impossible in a free decay).

    Examples
    --------
    >>> round(logarithmic_decrement(-0.2, half_cycles=1), 4)  # 2 ln 5
    3.2189
    """
    h = int(half_cycles)
    if h != half_cycles or h < 1:
        msg = f"half_cycles must be a positive whole number, got {half_cycles!r}"
        raise ModelError(msg)
    if not 0 < abs(ratio) < 1:
        msg = f"a ratio of extremes must be between -1 and 1 and not 0 (decaying), got {ratio!r}"
        raise ModelError(msg)
    if ratio < 0 and h % 2 == 0:
        msg = f"a negative ratio {ratio!r} after {h} half cycles: extremes an even number apart share a sign"
        raise ModelError(msg)
    return 2.0 / h * math.log(1.0 / abs(ratio))


def damping_ratio(ratio: float, half_cycles: float = 2) -> float:
    r"""Return :math:`\zeta` from a ratio of extremes :math:`h` half cycles apart.

    .. math:: \delta_{1/2} = \frac{1}{h}\ln\frac{1}{|r|},\qquad
              \zeta = \frac{\delta_{1/2}}{\sqrt{\pi^2 + \delta_{1/2}^2}}

    Examples
    --------
    >>> round(damping_ratio(-0.2, half_cycles=1), 4)  # 4.1
    0.4559
    >>> round(damping_ratio(0.5), 4)  # successive peaks halve
    0.1097
    """
    d = logarithmic_decrement(ratio, half_cycles) / 2
    return d / math.sqrt(math.pi**2 + d**2)


def damped_frequency(duration: float, half_cycles: float = 2) -> float:
    r"""Return :math:`\omega_d = h\pi/\Delta t` from the time of :math:`h` half cycles.

    Examples
    --------
    >>> round(damped_frequency(1.5, half_cycles=1), 4)  # 4.1: pi/1.5
    2.0944
    """
    if not duration > 0 or half_cycles <= 0:
        msg = f"a duration of {half_cycles} half cycles must be positive, got {duration!r}"
        raise ModelError(msg)
    return half_cycles * math.pi / duration


def natural_frequency(omega_d: float, zeta: float) -> float:
    r"""Return :math:`\omega_n = \omega_d/\sqrt{1 - \zeta^2}` (underdamped, :math:`\zeta < 1`).

    Examples
    --------
    >>> round(natural_frequency(4.0, 0.6), 4)
    5.0
    """
    if not 0 <= zeta < 1:
        msg = f"an oscillation with a damped frequency needs 0 <= zeta < 1, got {zeta!r}"
        raise ModelError(msg)
    return omega_d / math.sqrt(1 - zeta**2)


def natural_frequency_from_deflection(deflection: float, g: float = G0) -> float:
    r"""Return :math:`\omega_n = \sqrt{g/\delta_{st}}` for a body hanging on (or resting on) a spring.

    The spring carries the weight, :math:`k\delta_{st} = mg`, so
    :math:`k/m = g/\delta_{st}`.

    Examples
    --------
    >>> round(natural_frequency_from_deflection(0.127), 3)  # 4.5 before: 5 in
    8.787
    """
    if not deflection > 0:
        msg = f"a static deflection must be positive, got {deflection!r}"
        raise ModelError(msg)
    return math.sqrt(g / deflection)


def stiffness_from_deflection(load: float, deflection: float) -> float:
    r"""Return :math:`k = F/\delta` from the deflection :math:`\delta` under a known load :math:`F`.

    Examples
    --------
    >>> stiffness_from_deflection(100.0, 0.02)
    5000.0
    """
    if not deflection > 0:
        msg = f"a deflection must be positive, got {deflection!r}"
        raise ModelError(msg)
    return load / deflection


def time_constant(elapsed: float, remaining: float = math.exp(-1)) -> float:
    r"""Return :math:`\tau = t/\ln(1/f)` when the fraction :math:`f` of a first-order transient remains after :math:`t`.

    A spin-down to 10 % of the initial speed in 1.15 s has
    :math:`\tau = 1.15/\ln 10`; a rise to 63.2 % of the final value leaves
    :math:`f = e^{-1}` and :math:`\tau = t`.

    Examples
    --------
    >>> round(time_constant(math.log(10) * 0.5, 0.1), 4)  # 4.10's disk
    0.5
    """
    if not 0 < remaining < 1 or not elapsed > 0:
        msg = f"need elapsed > 0 and 0 < remaining < 1, got {elapsed!r} and {remaining!r}"
        raise ModelError(msg)
    return elapsed / math.log(1 / remaining)


def steady_state_gain(value: float, step: float) -> float:
    r"""Return the steady-state (dc) gain :math:`K = y_{ss}/u_0` for a constant input :math:`u_0`.

    Examples
    --------
    >>> steady_state_gain(50.0, 10.0)  # 4.8-like: 10 N*m gives 50 rad/s
    5.0
    """
    if step == 0:
        msg = "the input size 'step' must not be zero"
        raise ModelError(msg)
    return value / step


@dataclass(frozen=True, slots=True)
class Behaviour:
    r"""What observations tell about a linear model: :math:`\zeta, \omega_n, \omega_d, \tau, K`.

    Fields that the observations do not fix are ``None``; ``steps`` is the
    derivation, one :class:`~eomgen.derive.Step` per quantity.

    Examples
    --------
    >>> Behaviour(zeta=1.0).known()
    {zeta: 1.0}
    """

    zeta: float | None = None
    omega_n: float | None = None
    omega_d: float | None = None
    tau: float | None = None
    gain: float | None = None
    steps: tuple[Step, ...] = ()

    def known(self) -> dict[sp.Symbol, float]:
        r"""Return the known quantities keyed by their symbols (:data:`ZETA`, ...)."""
        syms = {"zeta": ZETA, "omega_n": OMEGA_N, "omega_d": OMEGA_D, "tau": TAU, "gain": GAIN}
        return {
            syms[f.name]: getattr(self, f.name)
            for f in fields(self)
            if f.name in syms and getattr(self, f.name) is not None
        }


def _read(key: str, value: float | str) -> float:
    if key not in OBSERVATIONS:
        msg = f"unknown observation {key!r}; known: {', '.join(OBSERVATIONS)}"
        raise ModelError(msg)
    role = OBSERVATIONS[key][0]
    si = to_si(value, role, name=key, context="observation").value
    if role in _POSITIVE and not si > 0:
        msg = f"observation: {key!r} must be positive, got {value!r}"
        raise ModelError(msg)
    return si


def _one_of(obs: dict[str, float], keys: tuple[str, ...]) -> str | None:
    given = [k for k in keys if k in obs]
    if len(given) > 1:
        msg = f"observations {', '.join(given)} say the same thing; give only one"
        raise ModelError(msg)
    return given[0] if given else None


def observe(
    observations: Mapping[str, float | str] | None = None, /, **kw: float | str
) -> Behaviour:
    r"""Turn named observations into :class:`Behaviour`, with the derivation steps.

    Parameters
    ----------
    observations : Mapping, optional
        Observations by name (see :data:`OBSERVATIONS`); numbers are SI,
        strings may carry units (``"1.5 s"``, ``"2.5 in"``, ``"2 Hz"``).
    **kw
        More observations, as keywords.

    Returns
    -------
    Behaviour

    Raises
    ------
    ModelError
        For an unknown or impossible observation, or two that say the same
        thing (``period`` and ``half_period``).

    Examples
    --------
    >>> b = observe(time_constant="0.5 s")  # 4.10
    >>> b.tau, b.steps[0].title
    (0.5, 'Time constant')
    >>> round(observe(zeta=1, static_deflection="5 in").omega_n, 3)  # 4.5
    8.787
    """
    obs = {k: _read(k, v) for k, v in {**(observations or {}), **kw}.items()}
    steps: list[Step] = []
    zeta = omega_d = omega_n = tau = gain = None
    key = _one_of(obs, ("ratio", "half_cycle_ratio", "cycle_ratio", "log_decrement", "zeta"))
    if "half_cycles" in obs and key != "ratio":
        msg = "'half_cycles' counts the half cycles of a 'ratio' observation; give the ratio too"
        raise ModelError(msg)
    if key == "zeta":
        zeta = obs["zeta"]
    elif key is not None:
        h: float
        if key == "log_decrement":
            r, h = math.exp(-obs[key]), 2
        else:
            r = obs[key]
            h = {"half_cycle_ratio": 1, "cycle_ratio": 2}.get(key) or obs.get("half_cycles", 1)
        zeta = damping_ratio(r, h)
        d = logarithmic_decrement(r, h) / 2
        n = int(h)
        apart = "one half cycle" if n == 1 else f"{n} half cycles"
        steps.append(
            Step(
                "Logarithmic decrement",
                (
                    f"Each half cycle multiplies the amplitude by -exp(-ζπ/√(1-ζ²)). The extremes are "
                    f"{apart} apart with the ratio r = {r:.4g}, so the decrement per half cycle is "
                    f"δ = ln(1/|r|){'' if n == 1 else f'/{n}'} = {d:.4g}."
                ),
                (
                    equation(sp.Abs(_RATIO), sp.exp(-n * sp.pi * ZETA / sp.sqrt(1 - ZETA**2))),
                    equation(_DELTA, sp.log(1 / sp.Abs(_RATIO)) / n),
                    equation(_DELTA, _f4(d)),
                ),
                kind="observation",
            )
        )
        steps.append(
            Step(
                "Damping ratio",
                f"Solving δ = πζ/√(1-ζ²) for ζ gives ζ = {zeta:.4g}.",
                (equation(ZETA, _DELTA / sp.sqrt(sp.pi**2 + _DELTA**2)), equation(ZETA, _f4(zeta))),
                kind="observation",
            )
        )
    if zeta is not None and zeta < 0:
        msg = f"the damping ratio must not be negative, got {zeta!r}"
        raise ModelError(msg)
    key = _one_of(obs, ("period", "half_period", "omega_d"))
    if key is not None:
        h = {"period": 2, "half_period": 1}.get(key, 0)
        omega_d = damped_frequency(obs[key], h) if h else obs[key]
        if h:
            steps.append(
                Step(
                    "Damped natural frequency",
                    (
                        f"{'One half cycle' if h == 1 else 'One full cycle'} of the damped oscillation takes "
                        f"T = {obs[key]:.4g} s, and a half cycle is π/ω_d, so ω_d = {'π' if h == 1 else '2π'}/T "
                        f"= {omega_d:.4g} rad/s."
                    ),
                    (equation(OMEGA_D, h * sp.pi / _T), equation(OMEGA_D, _f4(omega_d))),
                    kind="observation",
                )
            )
    key = _one_of(obs, ("omega_n", "static_deflection"))
    if key == "omega_n":
        omega_n = obs[key]
    elif key is not None:
        omega_n = natural_frequency_from_deflection(obs[key])
        dst = sp.Symbol("delta_st", positive=True)
        steps.append(
            Step(
                "Natural frequency from the static deflection",
                (
                    f"The spring carries the weight, k δ_st = m g, so ω_n² = k/m = g/δ_st with "
                    f"δ_st = {obs[key]:.4g} m: ω_n = {omega_n:.4g} rad/s."
                ),
                (
                    equation(OMEGA_N, sp.sqrt(sp.Symbol("g", positive=True) / dst)),
                    equation(OMEGA_N, _f4(omega_n)),
                ),
                kind="observation",
            )
        )
    if omega_d is not None and zeta is not None and omega_n is None:
        omega_n = natural_frequency(omega_d, zeta)
        steps.append(
            Step(
                "Undamped natural frequency",
                (f"The damped frequency is ω_d = ω_n √(1-ζ²), so ω_n = {omega_n:.4g} rad/s."),
                (
                    equation(OMEGA_N, OMEGA_D / sp.sqrt(1 - ZETA**2)),
                    equation(OMEGA_N, _f4(omega_n)),
                ),
                kind="observation",
            )
        )
    elif omega_d is not None and omega_n is not None and zeta is None:
        if not omega_d < omega_n:
            msg = f"the damped frequency {omega_d:.4g} must be below the natural one {omega_n:.4g}"
            raise ModelError(msg)
        zeta = math.sqrt(1 - (omega_d / omega_n) ** 2)
        steps.append(
            Step(
                "Damping ratio",
                f"From ω_d = ω_n √(1-ζ²): ζ = {zeta:.4g}.",
                (equation(ZETA, sp.sqrt(1 - OMEGA_D**2 / OMEGA_N**2)), equation(ZETA, _f4(zeta))),
                kind="observation",
            )
        )
    elif omega_n is not None and zeta is not None and zeta < 1 and omega_d is None:
        omega_d = omega_n * math.sqrt(1 - zeta**2)
    if "time_constant" in obs:
        tau = obs["time_constant"]
        steps.append(
            Step(
                "Time constant",
                (f"A first-order transient decays as exp(-t/τ), observed with τ = {tau:.4g} s."),
                (equation(TAU, _f4(tau)),),
                kind="observation",
            )
        )
    key = _one_of(obs, ("gain", "steady_state"))
    if key == "gain":
        gain = obs["gain"]
    elif key is not None:
        if "step" not in obs:
            msg = "a 'steady_state' observation needs the size of the constant input: give 'step'"
            raise ModelError(msg)
        gain = steady_state_gain(obs["steady_state"], obs["step"])
        y, u = sp.symbols("y_ss u_0", real=True)
        steps.append(
            Step(
                "Steady-state gain",
                (
                    f"A constant input u_0 = {obs['step']:.4g} settles the output at y_ss = "
                    f"{obs['steady_state']:.4g}: K = y_ss/u_0 = {gain:.4g}."
                ),
                (equation(GAIN, y / u), equation(GAIN, _f4(gain))),
                kind="observation",
            )
        )
    return Behaviour(zeta, omega_n, omega_d, tau, gain, tuple(steps))
