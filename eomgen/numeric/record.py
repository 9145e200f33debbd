r"""A recorded response -> behaviour, and behaviour -> starting values of a fit.

What an engineer reads off a chart before fitting anything: where the record
settles (the mean of its tail), how long a half cycle of the oscillation about
that level takes (the zero crossings of :math:`y - y_{ss}`), by how much each
extreme shrinks (the logarithmic decrement), or, with no oscillation, how long
the transient takes to fall to :math:`e^{-1}` of its start (a time constant).
:func:`record_behaviour` turns those readings into a
:class:`~eomgen.numeric.observe.Behaviour` with the formulas of
:mod:`eomgen.numeric.observe`; :func:`starting_values` turns the behaviour into
values of the fitted parameters, by :func:`~eomgen.numeric.elements.element_values`
when the model is of first or second order and the readings determine the
parameters, otherwise by matching the model's slowest pole (and its dc gain)
to the readings numerically, the other directions held at reference values.

Examples
--------
A sdof (:math:`m = 1`, :math:`c = 1`, :math:`k = 4`: :math:`\zeta = 1/4`,
:math:`\omega_n = 2`) pushed by a unit step:

>>> import numpy as np
>>> t = np.linspace(0, 20, 2001)
>>> wd = np.sqrt(3.75)
>>> x = (1 - np.exp(-t / 2) * (np.cos(wd * t) + np.sin(wd * t) / (2 * wd))) / 4
>>> b = record_behaviour(t, x, u=np.ones_like(t))
>>> round(b.zeta, 2), round(b.omega_n, 2), round(b.gain, 3)
(0.25, 2.0, 0.25)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import sympy as sp

from eomgen.derivation import Step
from eomgen.errors import EomgenError, ModelError
from eomgen.linear import StateSpace
from eomgen.notation import equation
from eomgen.numeric.elements import element_values
from eomgen.numeric.observe import (
    OMEGA_D,
    TAU,
    ZETA,
    Behaviour,
    damped_frequency,
    damping_ratio,
    natural_frequency,
    steady_state_gain,
    time_constant,
)

__all__ = ["record_behaviour", "starting_values"]

_TAIL = 0.1  # the fraction of the record averaged for the steady state


def _noise(y: np.ndarray) -> float:
    """The noise level of a record: the median absolute second difference, scaled to a sigma."""
    d2 = np.diff(y, 2)
    return float(np.median(np.abs(d2)) / 0.6745 / math.sqrt(6)) if d2.size else 0.0


def _extremes(t: np.ndarray, z: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """The extremes of ``z``, one per lobe between crossings of the band ``|z| <= h``.

    A lobe starts where ``z`` leaves the band on the other side from the last
    lobe; the last lobe, cut off by the end of the record, is left out.
    """
    now = np.where(z > h, 1, np.where(z < -h, -1, 0))
    idx = np.flatnonzero(now)
    if not idx.size:
        return np.array([]), np.array([])
    first = np.concatenate([[0], np.flatnonzero(np.diff(now[idx])) + 1])
    signs, bounds = now[idx[first]], idx[first]
    bounds[0] = 0
    ts, zs = [], []
    for k in range(len(bounds) - 1):
        a, b = bounds[k], bounds[k + 1]
        j = a + int(np.argmax(signs[k] * z[a:b]))
        ts.append(t[j])
        zs.append(z[j])
    return np.array(ts), np.array(zs)


def record_behaviour(
    t: Sequence[float] | np.ndarray,
    y: Sequence[float] | np.ndarray,
    u: Sequence[float] | np.ndarray | float | None = None,
) -> Behaviour:
    r"""Read the behaviour of a recorded step or free response: gain, :math:`\zeta, \omega_n, \omega_d` or :math:`\tau`.

    The transient starts at the first sample (a free response, ``u`` None) or
    where the input first changes (a step); the steady state :math:`y_{ss}` is
    the mean of the last tenth of the record, and the gain is
    :math:`(y_{ss} - y_0)/(u_{ss} - u_0)`. The extremes of :math:`y - y_{ss}`
    between its zero crossings (counted only beyond three times the noise,
    estimated from second differences) give the half period (their mean
    spacing) and the decrement (the slope of :math:`\ln|z_i|`), then
    :math:`\zeta` and :math:`\omega_n` as in
    :func:`~eomgen.numeric.observe.observe`. With fewer than two extremes the
    record is read as a first-order transient: :math:`\tau` is the time its
    distance from :math:`y_{ss}` takes to fall to :math:`e^{-1}` of the start.

    Parameters
    ----------
    t : array_like
        Sample times, increasing (s).
    y : array_like
        One recorded output.
    u : array_like or float, optional
        The input samples (a float: a constant input from rest at ``t[0]``);
        None for a free response.

    Returns
    -------
    Behaviour
        With ``steps`` saying what was read.

    Raises
    ------
    ModelError
        When the record does not move (no transient to read).

    Examples
    --------
    4.10's disk spinning down with :math:`\tau = 0.5` s:

    >>> t = np.linspace(0, 5, 501)
    >>> round(record_behaviour(t, 100 * np.exp(-t / 0.5)).tau, 3)
    0.5
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    n = len(t)
    tail = slice(n - max(int(_TAIL * n), 1), n)
    y_ss = float(np.mean(y[tail]))
    k0, y0, du = 0, 0.0, 0.0
    if u is not None:
        uu = np.broadcast_to(np.asarray(u, dtype=float), t.shape)
        moved = np.flatnonzero(np.abs(uu - uu[0]) > 1e-12 * (1 + np.abs(uu).max()))
        if np.ndim(u) == 0 or not moved.size:
            u0, k0 = 0.0, 0  # a constant input from rest
        else:
            k0 = max(int(moved[0]) - 1, 0)
            u0 = float(np.mean(uu[: k0 + 1]))
        du = float(np.mean(uu[tail])) - u0
        y0 = float(np.mean(y[: k0 + 1])) if k0 else 0.0
    tt = t[k0:] - t[k0]
    size = float(np.abs(y[k0:] - y_ss).max())
    sigma = _noise(y)
    if not size > 3 * sigma or size == 0:
        msg = (
            "the record does not move beyond its noise: no transient to read starting values "
            "from; give initial guesses (--set NAME=VALUE, or initial=)"
        )
        raise ModelError(msg)
    how = "the mean of the last tenth of the record"
    for refine in (True, False):
        z = y[k0:] - y_ss
        te, ze = _extremes(tt, z, max(3 * sigma, 0.02 * size))
        keep = np.abs(ze) > 3 * sigma
        te, ze = te[keep], ze[keep]
        # successive extremes alternate in sign
        swinging = len(te) >= 2 and bool(np.all(np.sign(ze[1:]) != np.sign(ze[:-1])))
        if not swinging:
            break
        slope = float(np.polyfit(np.arange(len(ze)), np.log(np.abs(ze)), 1)[0])
        ratio = -math.exp(min(slope, -1e-9))
        if refine and len(ze) >= 3:
            # an oscillation not yet settled: the extremes are y_ss + a r^i, linear in y_ss and a
            X = np.column_stack([np.ones(len(ze)), ratio ** np.arange(len(ze))])
            y_ss = float(np.linalg.lstsq(X, ze + y_ss, rcond=None)[0][0])
            how = "the level the extremes y_ss + a r^i converge to"
            continue
        break
    gain = steady_state_gain(y_ss - y0, du) if abs(du) > 0 else None
    steps = [
        Step(
            "Steady state",
            f"From {how}: y_ss = {y_ss:.4g}"
            + (f"; the gain (y_ss - y_0)/(u_ss - u_0) = {gain:.4g}." if gain is not None else "."),
            kind="observation",
        )
    ]
    if swinging:
        half = float(np.mean(np.diff(te)))
        zeta = damping_ratio(ratio, 1)
        omega_d = damped_frequency(half, 1)
        omega_n = natural_frequency(omega_d, zeta)
        steps.append(
            Step(
                "Oscillation",
                f"{len(ze)} extremes of y - y_ss half a cycle apart: the half period is "
                f"{half:.4g} s and each half cycle multiplies the amplitude by {ratio:.4g}, so "
                f"ω_d = {omega_d:.4g} rad/s, ζ = {zeta:.4g} and ω_n = {omega_n:.4g} rad/s.",
                (equation(OMEGA_D, sp.Float(omega_d, 4)), equation(ZETA, sp.Float(zeta, 4))),
                kind="observation",
            )
        )
        return Behaviour(zeta, omega_n, omega_d, None, gain, tuple(steps))
    z0 = z[0] if abs(z[0]) > 0.5 * size else z[int(np.argmax(np.abs(z)))]
    i0 = int(np.flatnonzero(z == z0)[0])
    below = np.flatnonzero(np.abs(z[i0:]) <= abs(z0) * math.exp(-1))
    elapsed = float(tt[i0 + below[0]] - tt[i0]) if below.size else float(tt[-1] - tt[i0])
    tau = time_constant(max(elapsed, float(np.min(np.diff(t)))))
    steps.append(
        Step(
            "Time constant",
            f"No oscillation: the distance from y_ss falls to e^-1 of its start in τ = {tau:.4g} s.",
            (equation(TAU, sp.Float(tau, 4)),),
            kind="observation",
        )
    )
    return Behaviour(None, None, None, tau, gain, tuple(steps))


def starting_values(
    model: object,
    matrices: Callable[[np.ndarray], tuple[np.ndarray, ...]],
    behaviour: Behaviour,
    fit: Sequence[str],
    fixed: Mapping[str, float],
    reference: Mapping[str, float],
    transfer_pair: tuple[str, str] | None,
) -> tuple[dict[str, float], str]:
    r"""Return starting values of the parameters ``fit`` for ``behaviour``, and how they were found.

    First by :func:`~eomgen.numeric.elements.element_values` (the
    characteristic polynomial of a first- or second-order model matched to
    :math:`s^2 + 2\zeta\omega_n s + \omega_n^2` or :math:`\tau s + 1`, the dc
    gain to its transfer function); when that does not apply (a higher order,
    more parameters than readings), numerically: the parameters' logarithms
    are moved from ``reference`` (declared values, else 1 in SI) until the
    model's slowest pole and dc gain match the readings, a weak pull towards
    the reference fixing the directions the readings leave free.

    ``matrices`` gives the numeric A, B, C, D for the parameter vector
    ``[*fit, *fixed]``, as :func:`eomgen.numeric._fitting.prepare` builds it.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.numeric.observe import observe
    >>> sdof = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
    ...     eg.Damper("c", between=("x", eg.GROUND)), eg.Force("F", at="x")))
    >>> b = Behaviour(zeta=0.25, omega_n=2.0, gain=0.25)
    >>> v, how = starting_values(sdof, None, b, ["m", "c", "k"], {}, {}, ("F", "x"))
    >>> {n: round(x, 6) for n, x in v.items()}, how
    ({'m': 1.0, 'c': 1.0, 'k': 4.0}, 'element values')
    """
    if model is not None and not _is_state_space(model):
        b = Behaviour(behaviour.zeta, behaviour.omega_n, None, behaviour.tau, behaviour.gain)
        try:
            ev = element_values(
                model,  # type: ignore[arg-type]
                b,
                known=dict(fixed),
                solve_for=list(fit),
                transfer_pair=transfer_pair if b.gain is not None else None,
            )
            found = dict(ev.values)
            if all(n in found and math.isfinite(found[n]) and found[n] > 0 for n in fit):
                return {n: found[n] for n in fit}, "element values"
        except (EomgenError, ValueError, TypeError, ZeroDivisionError):
            pass
    return _match_poles(matrices, behaviour, fit, fixed, reference), "slowest pole"


def _is_state_space(model: object) -> bool:
    return isinstance(model, StateSpace)


def _match_poles(
    matrices: Callable[[np.ndarray], tuple[np.ndarray, ...]],
    behaviour: Behaviour,
    fit: Sequence[str],
    fixed: Mapping[str, float],
    reference: Mapping[str, float],
) -> dict[str, float]:
    from scipy.optimize import least_squares

    pf = np.array(list(fixed.values()), dtype=float)
    ref = np.log([reference.get(n, 1.0) for n in fit])
    if behaviour.omega_n is not None and behaviour.zeta is not None:
        wn, zeta = behaviour.omega_n, behaviour.zeta
        target = complex(-zeta * wn, wn * math.sqrt(max(1 - zeta**2, 0.0)))
    else:
        target = complex(-1 / behaviour.tau, 0.0)  # type: ignore[operator]

    def features(theta: np.ndarray) -> np.ndarray:
        A, B, C, D = matrices(np.concatenate([np.exp(theta), pf]))
        lam = np.linalg.eigvals(A)
        lam = lam[np.abs(lam) > 1e-9 * (1 + np.abs(lam).max())]  # rigid-body roots aside
        if not lam.size:
            return np.full(3, 1e3)
        near = lam[np.argmin(np.abs(np.log(lam.astype(complex)) - np.log(target)))]
        d = np.log(complex(near)) - np.log(target)
        out = [d.real, d.imag]
        if behaviour.gain is not None:
            try:
                g = float((D - C @ np.linalg.solve(A, B))[0, 0])
            except np.linalg.LinAlgError:
                g = 0.0
            out.append(math.log(abs(g) + 1e-300) - math.log(abs(behaviour.gain)))
        return np.array(out)

    def residual(theta: np.ndarray) -> np.ndarray:
        r = features(theta)
        return np.concatenate([np.where(np.isfinite(r), r, 1e3), 1e-3 * (theta - ref)])

    res = least_squares(residual, ref, method="trf")
    return {n: float(math.exp(x)) for n, x in zip(fit, res.x, strict=True)}
