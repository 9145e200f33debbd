r"""Step figures of second-order pairs in closed form: the lobes of the modal response.

For two poles the deviation from the final value,
:math:`e(t) = c_1 e^{p_1 t} + c_2 e^{p_2 t}`, has its zeros and extrema in closed form:

* a conjugate pair :math:`p = -\sigma + j\omega`: :math:`e = A e^{-\sigma t}\cos(\omega t + \varphi)`
  with zeros at :math:`\omega t + \varphi = \pi/2 + k\pi` and extrema a phase
  :math:`\arg p` earlier, of height :math:`A (\omega/\omega_n) e^{-\sigma t_k}`, decreasing
  in :math:`k`; so the last extremum above a band is found from the envelope in one step;
* two real poles: at most one zero :math:`\ln(-c_2/c_1)/(p_1 - p_2)` and one extremum
  :math:`\ln(-c_2 p_2/(c_1 p_1))/(p_1 - p_2)`.

Between consecutive zeros and extrema :math:`|e|` is monotone, so the last exit from a
band is bracketed exactly and refined by safeguarded Newton steps on the exact response
(bisection where a step leaves the bracket), all sets at once. The overshoot is the
largest of the response at 0 and at its first extrema. No sampling, no loop over sets.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["pair_step_figures"]

#: Newton iterations at most (each halves the bracket at worst; Newton converges in ~6).
_ITERATIONS = 80
#: A final value below this fraction of the excursion is a return to the start (as step_info).
_RETURNS = 1e-8


def pair_step_figures(
    poles: np.ndarray, c: np.ndarray, yss: np.ndarray, returns: np.ndarray
) -> dict[str, np.ndarray]:
    r"""Settling times [s] and overshoot [%] of stable two-pole step responses, in closed form.

    ``poles`` and ``c`` are ``(n_sets, 2)`` (modal coefficients :math:`c_i = r_i/p_i` of the
    unit step, both poles in the open left half plane, some :math:`c_i \ne 0`), ``yss`` the
    final values and ``returns`` the sets whose final value is a return to the start.
    The figures are those of :func:`eomgen.study.stepfigures.step_figures`.

    Examples
    --------
    >>> p = np.array([[-2 - 9.797958971j, -2 + 9.797958971j]])  # 1/(500 s^2 + 2000 s + 5e4): 4.9
    >>> r = np.array([[0.0001020620726j, -0.0001020620726j]])
    >>> c = r / p
    >>> f = pair_step_figures(p, c, -c.sum(axis=1).real, np.zeros(1, bool))
    >>> round(float(f["overshoot"][0]), 3), round(float(f["settling_time_5pct"][0]), 4)
    (52.662, 1.3744)
    """
    n_sets = poles.shape[0]
    with np.errstate(all="ignore"):
        pair = poles.imag != 0
        pair = pair[:, 0] | pair[:, 1]
        # a conjugate pair: the pole with Im > 0 and its coefficient (both halves averaged)
        up = np.where(poles[:, 0].imag > 0, 0, 1)
        rows = np.arange(n_sets)
        pu = poles[rows, up]
        cu = c[rows, up] + np.conj(c[rows, 1 - up])  # e = Re(cu e^{pu t})
        sigma, omega = -pu.real, np.abs(pu.imag)
        amp, phi = np.abs(cu), np.angle(cu)
        arg = np.angle(pu)  # in (pi/2, pi)
        period = np.pi / omega
        first = (np.pi / 2 - phi - arg) / omega  # an extremum (any k)
        # two real poles
        p1, p2 = poles[:, 0].real, poles[:, 1].real
        c1, c2 = c[:, 0].real, c[:, 1].real
        # e(t) = a1 e^{s1 t} cos(w t + f) + a2 e^{s2 t}, in real arithmetic
        a1 = np.where(pair, amp, c1)
        s1 = np.where(pair, -sigma, p1)
        w = np.where(pair, omega, 0.0)
        f = np.where(pair, phi, 0.0)
        a2 = np.where(pair, 0.0, c2)
        s2 = np.where(pair, 0.0, p2)
        cr = np.stack([a1, a2], axis=1)
        pr = np.stack([s1, s2], axis=1)

        def response(t: np.ndarray, rows: np.ndarray = rows) -> np.ndarray:
            """e(t) per set."""
            return a1[rows] * np.exp(s1[rows] * t) * np.cos(w[rows] * t + f[rows]) + a2[
                rows
            ] * np.exp(s2[rows] * t)

        def slope(t: np.ndarray, rows: np.ndarray = rows) -> np.ndarray:
            """e'(t) per set."""
            x, ww, ss = w[rows] * t + f[rows], w[rows], s1[rows]
            return a1[rows] * np.exp(ss * t) * (ss * np.cos(x) - ww * np.sin(x)) + a2[rows] * s2[
                rows
            ] * np.exp(s2[rows] * t)

        # the real case's zero and extremum (NaN where there is none)
        zero_r = np.log(-c2 / c1) / (p1 - p2)
        ext_r = np.log(-c2 * p2 / (c1 * p1)) / (p1 - p2)
        zero_r = np.where(np.isfinite(zero_r) & (zero_r > 0) & ~pair, zero_r, np.nan)
        ext_r = np.where(np.isfinite(ext_r) & (ext_r > 0) & ~pair, ext_r, np.nan)
        # excursion and overshoot candidates: 0, the first two extrema at t >= 0 (pair),
        # the extremum (real); the response's later extrema are smaller
        k0 = np.ceil(-first / period)
        e1 = np.where(pair, first + k0 * period, ext_r)
        e2 = np.where(pair, e1 + period, np.nan)
        cand = np.stack([np.zeros(n_sets), e1, e2], axis=1)
        vals = np.stack([response(cand[:, i]) for i in range(3)], axis=1)
        vals = np.where(np.isnan(cand), np.nan, vals)
        y = yss[:, None] + vals
        excursion = np.nanmax(np.abs(y), axis=1)
        back = returns | (np.abs(yss) <= _RETURNS * excursion)
        final = np.where(back, 0.0, yss)
        offset = yss - final
        scale = np.where(back, np.nanmax(np.abs(y - final[:, None]), axis=1), np.abs(yss))
        sign = np.sign(final)
        peak = np.nanmax(
            np.concatenate([sign[:, None] * y, sign[:, None] * yss[:, None]], axis=1), axis=1
        )
        over = 100 * np.maximum(0.0, peak / np.abs(final) - 1)
    out: dict[str, np.ndarray] = {"overshoot": np.where(back, np.nan, over)}
    pairs, reals = np.flatnonzero(pair), np.flatnonzero(~pair)

    def deviation(t: np.ndarray, sub: np.ndarray) -> np.ndarray:
        """|y - final| at times t (one per set), computed on the sets ``sub`` only (else 0)."""
        dev = np.zeros(n_sets)
        dev[sub] = np.abs(offset[sub] + response(t[sub], sub))
        return dev

    size = np.abs(cr)
    for key, pct in (("settling_time_2pct", 0.02), ("settling_time_5pct", 0.05)):
        band = pct * scale
        with np.errstate(all="ignore"):
            # an upper bound: every term below band/2 after it
            bound = np.nanmax(
                np.where(
                    size > 0, np.log(np.maximum(2 * size / band[:, None], 1.0)) / -pr.real, 0.0
                ),
                axis=1,
            )
            # the pair: the last extremum above the band, from the envelope
            top = np.log(amp * np.sin(arg) / band) / sigma
            k = np.floor((top - first) / period)
            k = np.where(np.isfinite(k), k, -np.inf)
            # round-off at the envelope's edge: step to the last extremum really above
            tk = first + k * period
            under = deviation(np.where(np.isfinite(tk), np.maximum(tk, 0.0), 0.0), pairs) <= band
            k = np.where(under & np.isfinite(k) & (tk > 0), k - 1, k)
            tn = first + (k + 1) * period
            over_ = deviation(np.where(np.isfinite(tn), tn, 0.0), pairs) > band
            k = np.where(over_ & np.isfinite(k) & (tn > 0) & pair, k + 1, k)
            tk = first + k * period
            lo_p = np.maximum(tk, 0.0)
            hi_p = tk + arg / omega  # the next zero
            # the real pair: the last breakpoint (0, zero, extremum) above the band
            bps = np.stack([np.zeros(n_sets), zero_r, ext_r], axis=1)
            bps = np.sort(np.where(np.isnan(bps), -1.0, bps), axis=1)  # -1: absent
            bv = np.stack([deviation(np.maximum(bps[:, i], 0.0), reals) for i in range(3)], axis=1)
            above = (bv > band[:, None]) & (bps >= 0)
            j = 2 - np.argmax(above[:, ::-1], axis=1)
            nxt = np.concatenate([bps[:, 1:], np.full((n_sets, 1), np.inf)], axis=1)
            nxt = np.where(nxt < 0, np.inf, nxt)
            lo_r = bps[rows, j]
            hi_r = np.minimum(nxt[rows, j], bound)
            lo = np.where(pair, lo_p, lo_r)
            hi = np.where(pair, np.minimum(hi_p, np.maximum(bound, lo_p)), hi_r)
            settles = np.where(pair, np.isfinite(k) & (hi_p > 0), above.any(axis=1))
            settles &= deviation(np.where(np.isfinite(lo), lo, 0.0), rows) > band
        settle = np.zeros(n_sets)
        idx = np.flatnonzero(settles)
        noise = 8 * np.finfo(float).eps * (size.sum(axis=1) + np.abs(offset))[idx]
        # start from the envelope's time, at or after the crossing (a pair), else the end
        with np.errstate(all="ignore"):
            env = np.log(amp / band) / sigma
        start = np.where(pair & (env > lo) & (env < hi), env, hi)
        settle[idx] = _fall(
            response, slope, idx, lo[idx], hi[idx], start[idx], offset[idx], band[idx], noise
        )
        out[key] = settle
    return out


def _fall(
    response: Callable[[np.ndarray, np.ndarray], np.ndarray],
    slope: Callable[[np.ndarray, np.ndarray], np.ndarray],
    rows: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    start: np.ndarray,
    offset: np.ndarray,
    band: np.ndarray,
    noise: np.ndarray,
) -> np.ndarray:
    r"""Where |offset + e| falls through the band in [a, b] (above at a, at or below at b).

    Safeguarded Newton on :math:`\ln|y - y_\infty| - \ln b` from ``start`` (concave on the
    falling half of a lobe, so from the envelope's time it converges without overshooting);
    a step that leaves the bracket is a bisection; a set
    is done when its residual is at the rounding level ``noise`` or its step or bracket
    is below the resolution of its time.
    """
    a, b = a.copy(), b.copy()
    s = np.sign(offset + response(a, rows))
    x = start.copy()
    active = np.arange(rows.size)
    for _ in range(_ITERATIONS):
        if active.size == 0:
            break
        r = rows[active]
        xa = x[active]
        with np.errstate(all="ignore"):
            v = s[active] * (offset[active] + response(xa, r))
            g = v - band[active]
            pos = g > 0
            aa = np.where(pos, xa, a[active])
            bb = np.where(pos, b[active], xa)
            # the log's step near the crossing; far below the band (near a zero) the
            # log is steep and the plain step is better
            ratio = v / band[active]
            step = np.where(ratio > 0.5, np.log(ratio) * v, g) / (s[active] * slope(xa, r))
            new = xa - step
            inside = np.isfinite(new) & (new > aa) & (new < bb)
            new = np.where(inside, new, 0.5 * (aa + bb))
        a[active], b[active] = aa, bb
        still = np.abs(g) <= noise[active]
        stalled = (np.abs(new - xa) <= 1e-14 * np.abs(xa)) & (np.abs(g) <= 1e-6 * band[active])
        done = still | stalled | (bb - aa <= 4e-16 * bb)
        x[active] = np.where(still, xa, new)
        active = active[~done]
    return x
