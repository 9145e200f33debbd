r"""Step figures of many models at once, from the modal form: settling times and overshoot.

:math:`y(t) = y_\infty + \sum_i c_i e^{p_i t}` with :math:`c_i = r_i/p_i`, sampled
per set with a piecewise density, refined by bisection and golden section on
the exact modal response; no loop over parameter sets (see :func:`step_figures`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from eomgen.study.batched import golden
from eomgen.study.steppair import pair_step_figures

__all__ = ["step_figures"]

#: Samples per period of the fastest mode, and the bounds on samples per set (powers of 2).
_PER_PERIOD = 24
_MIN_SAMPLES, _MAX_SAMPLES = 2**7, 2**17
#: Entries per evaluated block (sets x samples): bounds the memory of the step figures.
_BLOCK = 2**21
#: A final value below this fraction of the excursion is a return to the start (as step_info).
_RETURNS = 1e-8


def step_figures(poles: np.ndarray, res: np.ndarray, direct: np.ndarray) -> dict[str, np.ndarray]:
    r"""Return the 2 % and 5 % settling times [s] and the overshoot [%] of unit step responses.

    The response is the modal form :math:`y(t) = y_\infty + \sum_i c_i e^{p_i t}` with
    :math:`c_i = r_i/p_i` and :math:`y_\infty = D - \sum_i c_i` (simple poles). It is
    sampled on :math:`[0, T]`, :math:`T` the time after which the bound
    :math:`\sum_i |c_i| e^{\mathrm{Re}\,p_i t}` stays within 0.5 % of the final value, with
    24 samples per period (or time constant) of each mode as long as it exceeds 1e-3 of
    that band, and at least 128 samples (sets grouped by the number of samples they
    need, in powers of 2, and evaluated in blocks of bounded size). The last exit from the band is then
    found by bisection on the exact modal response, and every later lobe whose
    sampled extreme comes within 10 % of the band is refined (golden section), so a
    lobe peaking between samples is not missed; the overshoot's peak is refined the
    same way. An unstable or undamped set does not settle: ``inf`` and overshoot NaN.
    A response that returns to its start (final change below 1e-8 of its excursion)
    has no overshoot (NaN) and bands relative to its excursion.

    Examples
    --------
    >>> p = np.array([[-2 + 9.797958971j, -2 - 9.797958971j]])  # 1/(500 s^2 + 2000 s + 5e4): 4.9
    >>> r = np.array([[-0.0001020620726j, 0.0001020620726j]])
    >>> f = step_figures(p, r, np.zeros(1))
    >>> round(float(f["overshoot"][0]), 3), round(float(f["settling_time_5pct"][0]), 4)
    (52.662, 1.3744)
    """
    n_sets, n = poles.shape
    out = {
        k: np.full(n_sets, np.nan)
        for k in ("settling_time_2pct", "settling_time_5pct", "overshoot")
    }
    with np.errstate(all="ignore"):
        c = np.where(res == 0, 0.0, res / poles)
        yss = (direct - c.sum(axis=1)).real
        size = np.abs(c)
        active = size > 0
        # a pole on or right of the axis that the output sees: it never settles
        unstable = ((res != 0) & (poles.real >= 0)).any(axis=1) & np.isfinite(res).all(axis=1)
        bad = (~np.isfinite(c).all(axis=1) | ~np.isfinite(yss)) & ~unstable
        total = size.sum(axis=1)
        returns = np.abs(yss) <= _RETURNS * total
        scale = np.where(returns, 0.01 * total, np.abs(yss))
        sigma = np.where(active, -poles.real, np.inf)
        times = np.where(
            active, np.log(np.maximum(n * size / (0.005 * scale[:, None]), 1.0)) / sigma, 0.0
        )
        window = times.max(axis=1, initial=0.0)
        window = np.where(window > 0, window, 1.0)  # within the band from the start
        # sampling density: 24 samples per period (or time constant) of each mode while it
        # is above 1e-3 of the window's band, and at least 128 over the window
        rate = np.where(
            active, np.maximum(np.abs(poles.imag), sigma) * _PER_PERIOD / (2 * np.pi), 0.0
        )
        alive = np.where(
            active, np.log(np.maximum(n * size / (5e-6 * scale[:, None]), 1.0)) / sigma, 0.0
        )
        alive = np.minimum(alive, window[:, None])
        order = np.argsort(alive, axis=1)
        ends = np.take_along_axis(alive, order, axis=1)
        dens = np.take_along_axis(rate, order, axis=1)
        dens = np.maximum.accumulate(dens[:, ::-1], axis=1)[:, ::-1]  # modes alive in segment k
        base = (_MIN_SAMPLES / window)[:, None]
        starts = np.concatenate([np.zeros((n_sets, 1)), ends], axis=1)
        ends = np.concatenate([ends, window[:, None]], axis=1)
        dens = np.maximum(np.concatenate([dens, np.zeros((n_sets, 1))], axis=1), base)
        cum = np.concatenate(
            [np.zeros((n_sets, 1)), np.cumsum(dens * (ends - starts), axis=1)], axis=1
        )
        need = cum[:, -1] + 1
    for k in ("settling_time_2pct", "settling_time_5pct"):
        out[k][unstable] = np.inf
    ok = ~bad & ~unstable
    none = ok & (total == 0)  # a zero response: settled at once, no overshoot defined
    out["settling_time_2pct"][none] = out["settling_time_5pct"][none] = 0.0
    ok &= total > 0
    if n == 2:  # one mode: zeros and extrema in closed form, no sampling
        rows = np.flatnonzero(ok)
        figs = pair_step_figures(poles[rows], c[rows], yss[rows], returns[rows])
        for key, v in figs.items():
            out[key][rows] = v
        return out
    samples = np.clip(2 ** np.ceil(np.log2(np.maximum(need, 1.0))), _MIN_SAMPLES, _MAX_SAMPLES)
    for g in np.unique(samples[ok]):
        idx = np.flatnonzero(ok & (samples == g))
        step = max(1, _BLOCK // int(g))
        for start in range(0, idx.size, step):
            rows = idx[start : start + step]
            times_ = _times(starts[rows], dens[rows], cum[rows], int(g))
            figs = _step_block(
                poles[rows], c[rows], yss[rows], np.zeros(rows.size), times_, returns[rows]
            )
            for key, v in figs.items():
                out[key][rows] = v
    return out


def _times(starts: np.ndarray, dens: np.ndarray, cum: np.ndarray, g: int) -> np.ndarray:
    """``g`` sample times per row, spaced evenly in the cumulative sample count (piecewise density)."""
    u = cum[:, -1:] * np.linspace(0.0, 1.0, g)[None, :]
    seg = (u[:, :, None] >= cum[:, None, 1:-1]).sum(axis=2)
    take = np.take_along_axis
    t = take(starts, seg, axis=1) + (u - take(cum, seg, axis=1)) / take(dens, seg, axis=1)
    t[:, 0] = 0.0
    return t


def _response(c: np.ndarray, p: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Sum_i Re(c_i e^{p_i t}) for rows of c, p ``(K, n)`` at times ``(K, G)``."""
    e = np.zeros(t.shape)
    for i in range(p.shape[1]):
        e += (c[:, i, None] * np.exp(p[:, i, None] * t)).real
    return e


def _step_block(
    p: np.ndarray,
    c: np.ndarray,
    yss: np.ndarray,
    y0: np.ndarray,
    t: np.ndarray,
    returns: np.ndarray,
) -> dict[str, np.ndarray]:
    k, g = t.shape
    with np.errstate(all="ignore"):
        e = _response(c, p, t)
    y = yss[:, None] + e
    excursion = np.abs(y - y0[:, None]).max(axis=1)
    back = returns | (np.abs(yss - y0) <= _RETURNS * excursion)
    final = np.where(back, y0, yss)
    scale = np.where(back, np.abs(y - final[:, None]).max(axis=1), np.abs(yss - y0))
    dev = np.abs(y - final[:, None])

    def deviation(rows: np.ndarray, tt: np.ndarray) -> np.ndarray:
        return np.abs(yss[rows] + _response(c[rows], p[rows], tt[:, None])[:, 0] - final[rows])

    out: dict[str, np.ndarray] = {}
    for key, pct in (("settling_time_2pct", 0.02), ("settling_time_5pct", 0.05)):
        band = pct * scale
        above = dev > band[:, None]
        anyabove = above.any(axis=1)
        last = g - 1 - np.argmax(above[:, ::-1], axis=1)
        settle = np.zeros(k)
        rows = np.flatnonzero(anyabove & (last < g - 1))
        settle[rows] = _crossing(
            deviation, rows, t[rows, last[rows]], t[rows, last[rows] + 1], band[rows]
        )
        tail = np.flatnonzero(anyabove & (last == g - 1))
        settle[tail] = t[tail, -1]
        # lobes after the last exit whose sampled extreme is near the band
        j = np.arange(1, g - 1)[None, :]
        lobe = (
            (dev[:, 1:-1] >= dev[:, :-2])
            & (dev[:, 1:-1] >= dev[:, 2:])
            & (dev[:, 1:-1] > 0.9 * band[:, None])
            & (dev[:, 1:-1] <= band[:, None])
            & (j > np.where(anyabove, last, -1)[:, None])
        )
        lr, lj = np.nonzero(lobe)
        if lr.size:
            lj = lj + 1

            def lobe_deviation(w: np.ndarray, r: np.ndarray = lr) -> np.ndarray:
                return deviation(r, w[:, 0])[:, None]

            tm, vm = golden(lobe_deviation, t[lr, lj - 1], t[lr, lj + 1], 40)
            hit = vm > band[lr]
            if hit.any():
                r2, j2 = lr[hit], lj[hit]
                later = _crossing(deviation, r2, tm[hit], t[r2, j2 + 1], band[r2])
                np.maximum.at(settle, r2, later)
        out[key] = settle
    sign = np.sign(final - y0)
    jpk = np.argmax(sign[:, None] * y, axis=1)
    rows = np.arange(k)
    lo, hi = t[rows, np.maximum(jpk - 1, 0)], t[rows, np.minimum(jpk + 1, g - 1)]
    _, peak = golden(lambda w: sign[:, None] * (yss[:, None] + _response(c, p, w)), lo, hi, 40)
    peak = np.maximum(peak, sign * y[rows, jpk])
    with np.errstate(all="ignore"):
        over = 100 * np.maximum(0.0, (peak - sign * y0) / np.abs(final - y0) - 1)
    out["overshoot"] = np.where(back, np.nan, over)
    return out


def _crossing(
    deviation: Callable[[np.ndarray, np.ndarray], np.ndarray],
    rows: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    band: np.ndarray,
    iterations: int = 52,
) -> np.ndarray:
    """The time in [a, b] where the deviation falls through the band (above at a, below at b)."""
    a, b = a.copy(), b.copy()
    for _ in range(iterations):
        mid = 0.5 * (a + b)
        above = deviation(rows, mid) > band
        a = np.where(above, mid, a)
        b = np.where(above, b, mid)
    return 0.5 * (a + b)
