r"""Figures of merit: :math:`\omega_n`, :math:`\zeta`, :math:`\omega_d`, :math:`\sigma`, modes, step figures.

The second-order figures read the characteristic polynomial
:math:`a_2 s^2 + a_1 s + a_0`: :math:`\omega_n = \sqrt{a_0/a_2}`,
:math:`\zeta = a_1/(2\sqrt{a_0a_2})`, :math:`\omega_d = \omega_n\sqrt{1-\zeta^2}`,
and the decay rate :math:`\sigma` is that of the slowest pole
(:math:`\zeta\omega_n` when underdamped). A symbolic transfer function gives
sympy formulas (the underdamped ones for :math:`\omega_d`, :math:`\sigma`); a
bound model gives floats.

Examples
--------
>>> import sympy as sp
>>> from eomgen.linear import TransferFunction
>>> from eomgen.notation import s
>>> m, c, k = sp.symbols("m c k", positive=True)
>>> H = TransferFunction(sp.Integer(1), m * s**2 + c * s + k, "F", "z")
>>> natural_frequency(H) == sp.sqrt(k / m), damping_ratio(H) == c / (2 * sp.sqrt(k * m))
(True, True)
>>> critical_damping(H, damper="c")
2*sqrt(k)*sqrt(m)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeAlias, overload

import numpy as np
import sympy as sp

from eomgen.derivation import derive
from eomgen.errors import ModelError
from eomgen.linear import (
    LinearModel,
    StateSpace,
    TransferFunction,
    characteristic_polynomial,
    linearize,
)
from eomgen.model import System
from eomgen.notation import s
from eomgen.numeric.bind import parameter_values
from eomgen.numeric.bound import (
    BoundLinearModel,
    BoundModel,
    BoundStateSpace,
    BoundTransferFunction,
    Model,
    SymbolicModel,
)
from eomgen.numeric.hold import constant_input
from eomgen.numeric.lti import default_window, excited
from eomgen.numeric.response import as_state_space, step_response
from eomgen.numeric.results import Modes, SteadyStateSource, StepInfo, TimeResponse

#: One output of a step response as a function of time (evaluated exactly from the model).
Curve: TypeAlias = Callable[[float], float]

__all__ = [
    "critical_damping",
    "damped_frequency",
    "damping_ratio",
    "decay_rate",
    "modes",
    "natural_frequency",
    "step_info",
    "time_constant",
]


def _coefficients(obj: Model) -> tuple[list[Any], bool]:
    """The characteristic polynomial's coefficients (highest first) and whether they are symbolic."""
    match obj:
        case TransferFunction():
            return sp.Poly(obj.den, s).all_coeffs(), True
        case LinearModel():
            return sp.Poly(characteristic_polynomial(obj), s).all_coeffs(), True
        case StateSpace():
            return sp.Poly((s * sp.eye(obj.A.shape[0]) - obj.A).det(), s).all_coeffs(), True
        case BoundTransferFunction():
            return obj.den.tolist(), False
        case BoundLinearModel() if len(obj.names) == 1 and obj.M[0, 0]:
            return [obj.M[0, 0], obj.C[0, 0], obj.K[0, 0]], False
    return np.real(np.poly(as_state_space(obj).A)).tolist(), False


def _second_order(obj: Model, what: str) -> tuple[Any, Any, Any, bool]:
    c, symbolic = _coefficients(obj)
    if len(c) != 3:
        msg = (
            f"{what} is defined for a second-order system; this one has order {len(c) - 1} "
            "(use poles(), modes() or decay_rate())"
        )
        raise ModelError(msg)
    if not symbolic and not c[2] / c[0] > 0:
        msg = f"{what}: the characteristic polynomial {c} has no natural frequency (unstable or integrating)"
        raise ModelError(msg)
    return c[0], c[1], c[2], symbolic


@overload
def natural_frequency(obj: SymbolicModel) -> sp.Expr: ...
@overload
def natural_frequency(obj: BoundModel) -> float: ...


def natural_frequency(obj: Model) -> sp.Expr | float:
    r"""Return :math:`\omega_n = \sqrt{a_0/a_2}` (rad/s) of a second-order system."""
    a2, _, a0, symbolic = _second_order(obj, "natural_frequency")
    return sp.sqrt(a0 / a2) if symbolic else math.sqrt(a0 / a2)


@overload
def damping_ratio(obj: SymbolicModel) -> sp.Expr: ...
@overload
def damping_ratio(obj: BoundModel) -> float: ...


def damping_ratio(obj: Model) -> sp.Expr | float:
    r"""Return :math:`\zeta = a_1/(2\sqrt{a_0 a_2})` of a second-order system."""
    a2, a1, a0, symbolic = _second_order(obj, "damping_ratio")
    return a1 / (2 * sp.sqrt(a0 * a2)) if symbolic else a1 / (2 * math.sqrt(a0 * a2))


@overload
def damped_frequency(obj: SymbolicModel) -> sp.Expr: ...
@overload
def damped_frequency(obj: BoundModel) -> float: ...


def damped_frequency(obj: Model) -> sp.Expr | float:
    r"""Return :math:`\omega_d = \omega_n\sqrt{1-\zeta^2}` (rad/s; 0 when not underdamped)."""
    a2, a1, a0, symbolic = _second_order(obj, "damped_frequency")
    if symbolic:
        return sp.sqrt(4 * a0 * a2 - a1**2) / (2 * a2)
    return math.sqrt(max(4 * a0 * a2 - a1**2, 0.0)) / (2 * a2)


@overload
def decay_rate(obj: SymbolicModel) -> sp.Expr: ...
@overload
def decay_rate(obj: BoundModel) -> float: ...


def decay_rate(obj: Model) -> sp.Expr | float:
    r"""Return :math:`\sigma`, the decay rate (1/s) of the slowest pole (:math:`\zeta\omega_n` if underdamped).

    A first-order system :math:`a_1 s + a_0` gives :math:`a_0/a_1`.
    """
    c, symbolic = _coefficients(obj)
    if symbolic:
        if len(c) not in (2, 3):
            msg = f"decay_rate: a symbolic formula needs order 1 or 2, not {len(c) - 1}; bind numbers first"
            raise ModelError(msg)
        return c[1] / c[0] if len(c) == 2 else c[1] / (2 * c[0])
    return float(-np.roots(c).real.max())


@overload
def time_constant(obj: SymbolicModel) -> sp.Expr: ...
@overload
def time_constant(obj: BoundModel) -> float: ...


def time_constant(obj: Model) -> sp.Expr | float:
    r"""Return :math:`\tau = 1/\sigma` (s): 4.10's spin-down time constant :math:`J/b`."""
    return 1 / decay_rate(obj)


@overload
def critical_damping(obj: SymbolicModel, damper: str) -> sp.Expr: ...
@overload
def critical_damping(obj: BoundModel | System, damper: str) -> float: ...


def critical_damping(obj: Model | System, damper: str) -> sp.Expr | float:
    r"""Return the value of ``damper`` that makes a second-order system critically damped (:math:`\zeta = 1`).

    Parameters
    ----------
    obj : TransferFunction, LinearModel, System or a bound model
        A symbolic object gives a formula (:math:`2\sqrt{km}` for 4.9); a
        System (with declared values) or a bound model gives a float.
    damper : str
        The damping parameter's name, or a damper element's name.

    Returns
    -------
    sympy.Expr or float
    """
    values: dict[str, float] | None = None
    model: Model | None  # what the characteristic polynomial is read from: symbolic if it can
    if isinstance(obj, System):
        values = {x.name: v for x, v in parameter_values(obj).items()}
        known = damper in {e.name for e in obj.elements}
        damping = getattr(obj.element(damper), "damping", None) if known else None
        if damping is not None:
            names = [str(x) for x in sp.sympify(damping).free_symbols]
            damper = names[0] if len(names) == 1 else damper
        model = linearize(derive(obj).eom)
    elif isinstance(obj, BoundTransferFunction | BoundStateSpace | BoundLinearModel):
        values = dict(obj.values)
        model = (
            obj.source.source
            if isinstance(obj.source, BoundTransferFunction | BoundLinearModel)
            else obj.source
        )
    else:
        model = obj
    if model is None:
        msg = "critical_damping needs a symbolic model: this bound one was built from numbers"
        raise TypeError(msg)
    c, _ = _coefficients(model)
    if len(c) != 3:
        msg = f"critical_damping needs a second-order system; this one has order {len(c) - 1}"
        raise ModelError(msg)
    found = [x for x in set().union(*(sp.sympify(a).free_symbols for a in c)) if x.name == damper]
    if not found:
        msg = f"critical_damping: '{damper}' does not appear in the characteristic polynomial"
        raise ModelError(msg)
    roots = sp.solve(sp.expand(c[1] ** 2 - 4 * c[0] * c[2]), found[0])
    subs = {
        x: sp.Rational(values[x.name])
        for r in roots
        for x in r.free_symbols
        if values and x.name in values
    }
    good = [r for r in roots if sp.sympify(r).xreplace(subs).is_positive is not False]
    if len(good) != 1:
        msg = f"critical_damping: no unique positive value of '{damper}' (solutions {roots})"
        raise ModelError(msg)
    return float(good[0].xreplace(subs)) if values is not None else good[0]


def modes(model: BoundLinearModel) -> Modes:
    r"""Return the undamped natural frequencies (rad/s) and mode shapes from :math:`K v = \omega^2 M v`.

    Massless coordinates are condensed out statically; their mode-shape
    components follow from the others.

    Examples
    --------
    >>> import eomgen as eg
    >>> two = eg.System("two", (eg.Mass("m1", at="x1"), eg.Mass("m2", at="x2"),
    ...     eg.Spring("k1", between=("x1", eg.GROUND)), eg.Spring("k2", between=("x1", "x2"))))
    >>> from eomgen.numeric.bind import bind
    >>> md = modes(bind(eg.linearize(eg.derive(two).eom), m1=1, m2=1, k1=1, k2=1))
    >>> md.natural_frequencies.round(6).tolist()  # sqrt((3 -+ sqrt 5)/2)
    [0.618034, 1.618034]
    """
    from scipy.linalg import eigh

    if not isinstance(model, BoundLinearModel):
        msg = f"modes() needs a bound linear model (eomgen.bind(linearize(eom))), not {type(model).__name__}"
        raise TypeError(msg)
    M, K, n = np.asarray(model.M), np.asarray(model.K), len(model.names)
    p = [i for i in range(n) if np.abs(M[i]).max() > 0]
    r = [i for i in range(n) if i not in p]
    Krr_inv_Krp = np.linalg.solve(K[np.ix_(r, r)], K[np.ix_(r, p)]) if r else np.zeros((0, len(p)))
    Kred = K[np.ix_(p, p)] - K[np.ix_(p, r)] @ Krr_inv_Krp
    w2, Vp = eigh((Kred + Kred.T) / 2, M[np.ix_(p, p)])
    V = np.zeros((n, len(p)))
    V[p], V[r] = Vp, -Krr_inv_Krp @ Vp
    V = V / V[np.abs(V).argmax(axis=0), np.arange(len(p))][None, :]
    return Modes(
        natural_frequencies=np.sqrt(np.clip(w2, 0, None)), shapes=V, coordinates=model.names
    )


def _crossing(f: Curve | None, a: float, b: float, fa: float, fb: float) -> float:
    """Where f crosses zero in [a, b]: Brent with the exact response, else linear interpolation."""
    if f is not None and fa * fb < 0:
        from scipy.optimize import brentq

        return float(brentq(f, a, b, xtol=1e-15 * max(b, 1e-300), rtol=1e-15))
    return a if fa == fb else a + (b - a) * fa / (fa - fb)


def _extreme(
    f: Curve | None, t: np.ndarray, y: np.ndarray, j: int, sign: float
) -> tuple[float, float]:
    """The extreme of sign*y near sample j, refined with the exact response when there is one."""
    if f is None or j in (0, t.size - 1):
        return float(t[j]), float(y[j])
    from scipy.optimize import minimize_scalar

    res = minimize_scalar(
        lambda x: -sign * f(x),
        bounds=(t[j - 1], t[j + 1]),
        method="bounded",
        options={"xatol": 1e-14 * t[j + 1]},
    )
    return (
        (float(res.x), float(f(res.x))) if -res.fun >= sign * y[j] else (float(t[j]), float(y[j]))
    )


def _modal(r: TimeResponse, i: int) -> tuple[np.ndarray, np.ndarray, float] | None:
    r"""The step response's modes :math:`y_i(t) = \sum_k c_k e^{\mu_k t} + d` as ``(c, mu, d)``.

    The step is a state of its own (:math:`\dot u = 0`), so the form holds with a
    singular :math:`A` too. ``None`` without a model, or where the modes are
    defective or ill-conditioned.
    """
    ss = r.model
    if r.kind != "step" or not isinstance(ss, BoundStateSpace):
        return None
    u = np.zeros(len(ss.inputs))
    u[ss.input_index(r.input)] = r.amplitude
    b, d, n = ss.B @ u, float(ss.D[i] @ u), ss.n_states
    F = np.zeros((n + 1, n + 1))
    F[:n, :n], F[:n, n] = ss.A, b
    mu, W = np.linalg.eig(F)
    if not (np.isfinite(W).all() and np.linalg.cond(W) < 1e6):
        return None
    coef = (np.append(ss.C[i], 0.0) @ W) * np.linalg.solve(W, np.eye(n + 1)[n].astype(complex))
    return coef, mu, d


def _exact(r: TimeResponse, i: int) -> Curve | None:
    """y_i(t) of a step response evaluated exactly (None when the response has no model)."""
    ss = r.model
    if r.kind != "step" or not isinstance(ss, BoundStateSpace):
        return None
    modal = _modal(r, i)
    if modal is not None:  # y(t) = sum c_k exp(mu_k t) + d
        coef, mu, d = modal
        return lambda time: float((coef @ np.exp(mu * float(time))).real) + d
    u = np.zeros(len(ss.inputs))
    u[ss.input_index(r.input)] = r.amplitude
    b, d0 = ss.B @ u, float(ss.D[i] @ u)
    x0 = np.zeros(ss.n_states)
    return lambda time: (
        float(ss.C[i] @ constant_input(ss.A, b, x0, 0.0, np.array([float(time)]))[0]) + d0
    )


def _tail(r: TimeResponse, i: int) -> float | None:
    r"""A bound on :math:`|y_i(t) - y_\infty|` for every t after the window (None if unknown).

    With :math:`A = V \Lambda V^{-1}`, the state at the window's end
    :math:`x(T) = \sum_k \alpha_k v_k` and the step's :math:`Bu = \sum_k \beta_k v_k`,
    a decaying mode :math:`\lambda_k` contributes
    :math:`(C v_k)(\alpha_k + \beta_k/\lambda_k) e^{\lambda_k (t - T)}` to the deviation, so
    the bound is :math:`\sum_k |C v_k|\,|\alpha_k + \beta_k/\lambda_k|` over them. The
    modes at :math:`\lambda = 0` (a free rotor's angle, a velocity-driven position) hold
    their value or ramp unseen by this output (a seen ramp has no steady state at all).
    """
    ss = r.model
    if r.kind != "step" or not isinstance(ss, BoundStateSpace) or r.x is None or not ss.n_states:
        return None
    lam, V = np.linalg.eig(ss.A)
    if not (np.isfinite(V).all() and np.linalg.cond(V) < 1e8):
        return None
    u = np.zeros(len(ss.inputs))
    u[ss.input_index(r.input)] = r.amplitude
    alpha, beta = np.linalg.solve(V, np.column_stack([r.x[:, -1], ss.B @ u]).astype(complex)).T
    size = max(1.0, float(np.abs(lam).max(initial=0.0)))
    k = lam.real < -1e-9 * size
    return float(np.sum(np.abs(ss.C[i] @ V[:, k]) * np.abs(alpha[k] + beta[k] / lam[k])))


def _less(f: Curve, a: float, b: float) -> Curve:
    """``t -> f(t) - a - b`` (subtracted in that order)."""
    return lambda x: f(x) - a - b


def _settling(
    r: TimeResponse, i: int, f: Curve | None, ss_value: float, band: float
) -> tuple[float | None, str]:
    t, y = r.t, r.y[i]
    dev = y - ss_value
    out = np.flatnonzero(np.abs(dev) > band)
    if out.size and out[-1] == t.size - 1:
        return None, f"not settled within the window (t_final = {t[-1]:.6g} s)"
    bound = _tail(r, i) if f is not None else None
    if bound is not None and bound > band:  # the modes left could still leave the band
        return None, "may leave the band after the window: extend t_final"
    start = out[-1] if out.size else 0
    if f is not None:
        # a lobe after the last sample outside the band may still leave it between samples
        # (a lightly damped oscillation sampled a few times a period): refine each later
        # local extreme of the deviation with the exact response
        mag = np.abs(dev)
        later = np.arange(start + 1, t.size - 1)
        tops = later[(mag[later] >= mag[later - 1]) & (mag[later] >= mag[later + 1])]
        for m in tops[mag[tops] > 0.5 * band][::-1]:
            tm, ym = _extreme(f, t, y, int(m), float(np.sign(dev[m])))
            if abs(ym - ss_value) > band:
                s0 = np.sign(ym - ss_value)
                g = _less(f, ss_value, s0 * band)
                hi = float(t[m + 1])
                return _crossing(g, tm, hi, float(ym - ss_value - s0 * band), g(hi)), ""
    if not out.size:
        return float(t[0]), ""
    j = out[-1]
    s0 = np.sign(dev[j])
    last = _less(f, ss_value, s0 * band) if f is not None else None
    return _crossing(last, t[j], t[j + 1], dev[j] - s0 * band, dev[j + 1] - s0 * band), ""


def step_info(
    response: TimeResponse | Model,
    *,
    output: str | None = None,
    input: str | None = None,
    amplitude: float = 1.0,
    t_final: float | None = None,
    n: int = 1000,
    rise: tuple[float, float] = (0.1, 0.9),
) -> StepInfo:
    """Return the step-response figures of one output: rise, peak, overshoot, settling at 2 % and 5 %.

    Parameters
    ----------
    response : TimeResponse or a bound model
        A step response (exact refinement when it carries its model), or a
        model, whose step response is computed (the window doubled, up to
        three times, until it settles within 2 %).
    output : str, optional
        Which output (needed when there are several); any output works, e.g.
        an acceleration for a peak deceleration.
    input, amplitude, t_final, n
        For a model: the step (see :func:`eomgen.numeric.step_response`).
    rise : (float, float), optional
        The rise-time fractions of the change (10 % to 90 %).

    Returns
    -------
    StepInfo
        The steady state is the model's DC gain times the step when the
        response has a model (python-control #554, #640): never a fabricated
        last sample. The initial value is the output before the step (0 from
        rest), so a direct feed-through jump counts as rise; figures are
        relative to the change, so a negative-going response works (#337); a
        response that does not settle reports ``None`` with a flag (#564).

    Examples
    --------
    >>> from eomgen.numeric.bound import BoundTransferFunction
    >>> info = step_info(BoundTransferFunction.from_coefficients([1], [500, 2000, 5e4]))  # 4.9
    >>> round(info.overshoot, 3), round(info.settling_time_5pct, 4), info.settled_5pct
    (52.662, 1.3744, True)
    >>> step_info(BoundTransferFunction.from_coefficients([1], [1, 1, 0])).settling_time_2pct is None
    True
    """
    if not isinstance(response, TimeResponse):
        ss = as_state_space(response)
        info = None
        for attempt in range(4):
            r = step_response(
                ss,
                amplitude=amplitude,
                input=input,
                n=n * 2**attempt,
                t_final=None
                if attempt == 0 and t_final is None
                else (t_final or _window(ss, input, n)) * 2**attempt,
            )
            info = step_info(r, output=output, rise=rise)
            if info.settled_2pct or t_final is not None or info.steady_state is None:
                break
        return info  # type: ignore[return-value]
    r = response
    i = (
        r.labels.index(output)
        if output in r.labels
        else (0 if output is None and len(r.labels) == 1 else None)
    )
    if i is None:
        msg = (
            f"choose an output: one of {', '.join(r.labels)}"
            if output is None
            else (f"no output '{output}' (outputs: {', '.join(r.labels)})")
        )
        raise ModelError(msg)
    t, y = r.t, r.y[i]
    f = _exact(r, i)
    y0 = 0.0 if r.kind == "step" else float(y[0])
    yss, source, note = _steady_state(r, i)
    peak_t, peak = _extreme(
        f, t, y, int(np.abs(y).argmax()), 1.0 if y[np.abs(y).argmax()] >= 0 else -1.0
    )
    tmin, ymin = _extreme(f, t, y, int(y.argmin()), -1.0)
    tmax, ymax = _extreme(f, t, y, int(y.argmax()), 1.0)
    rise_time = overshoot = undershoot = None
    settle: list[float | None] = [None, None]
    settled = [False, False]
    if yss is not None:
        change = yss - y0
        if abs(change) <= _RETURNS * float(np.abs(y - y0).max(initial=0.0)):
            # the output comes back to where it started (a zero of H at s = 0): no rise
            # or overshoot is defined, and the settling band is relative to the excursion
            yss, change = y0, 0.0
            note = note or "the output returns to its initial value: no rise or overshoot"
        scale = abs(change) if change != 0 else np.abs(y - yss).max()
        if change != 0:
            rn = (y - y0) / change
            rise_time = _rise(f, t, rn, y0, change, rise)
            overshoot = 100 * max(0.0, ((ymax if change > 0 else ymin) - y0) / change - 1)
            undershoot = 100 * max(0.0, -((ymin if change > 0 else ymax) - y0) / change)
        for k, pct in enumerate((0.02, 0.05)):
            settle[k], why = _settling(r, i, f, yss, pct * scale)
            settled[k] = settle[k] is not None
            note = note or why
    return StepInfo(
        output=r.labels[i],
        unit=r.units[i] if i < len(r.units) else "",
        initial_value=y0,
        steady_state=yss,
        steady_state_from=source,
        rise_time=rise_time,
        peak=peak,
        peak_time=peak_t,
        overshoot=overshoot,
        undershoot=undershoot,
        settling_time_2pct=settle[0],
        settling_time_5pct=settle[1],
        settled_2pct=settled[0],
        settled_5pct=settled[1],
        minimum=ymin,
        minimum_time=tmin,
        maximum=ymax,
        maximum_time=tmax,
        t_final=float(t[-1]),
        note=note,
    )


#: A final change below this fraction of the response's excursion is a return to the
#: start: the DC gain of a model with a pole at s = 0 comes from an extrapolation whose
#: error is of order (1e-5)^2 of the response's scale (docs/numerics.md).
_RETURNS = 1e-8


def _window(ss: BoundStateSpace, input: str | None, n: int) -> float:
    return default_window(excited(ss.A, ss.C, ss.B[:, ss.input_index(input)]), n)


def _steady_state(r: TimeResponse, i: int) -> tuple[float | None, SteadyStateSource, str]:
    ss = r.model
    if r.kind != "step" or not isinstance(ss, BoundStateSpace):
        return (
            float(r.y[i, -1]),
            "last sample",
            "steady state taken from the last sample (no model)",
        )
    k = ss.input_index(r.input)
    lam = excited(ss.A, ss.C[i : i + 1], ss.B[:, k])
    if (lam.real >= -1e-12 * max(1.0, np.abs(lam).max(initial=0))).any():
        return None, "", "no steady state: a pole on or right of the imaginary axis is excited"
    gain = float(ss.dc_gain()[i, k])
    if not math.isfinite(gain):
        return None, "", "no steady state: the DC gain is infinite"
    return gain * r.amplitude, "dc gain", ""


def _rise(
    f: Curve | None,
    t: np.ndarray,
    rn: np.ndarray,
    y0: float,
    change: float,
    rise: tuple[float, float],
) -> float | None:
    times = []
    for level in rise:
        above = np.flatnonzero(rn >= level)
        if not above.size:
            return None
        j = above[0]
        if j == 0:
            times.append(float(t[0]))
            continue
        g = (lambda x, lv=level: (f(x) - y0) / change - lv) if f is not None else None
        times.append(_crossing(g, t[j - 1], t[j], rn[j - 1] - level, rn[j] - level))
    return times[1] - times[0]
