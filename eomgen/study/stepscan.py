r"""Step figures of many models of any order: windows of the modal response where they matter.

The deviation from the final value, :math:`e(t) = \sum_i c_i e^{p_i t}`, is bounded by
:math:`B(t) = \sum_i |c_i| e^{\mathrm{Re}\,p_i t}`, convex and decreasing. Two scans,
all the sets of a block at once, in windows of :data:`_WINDOW` samples spaced for the
modes still above 1e-3 of the band there (24 samples per period or time constant):

* the **peak**, forward from 0, until :math:`B` falls below the largest deviation seen
  (or below 0.5 % of the final value): no later lobe can be higher;
* the **last exit** from each band, backward from :math:`T` where :math:`B(T)` = the band
  (Newton on :math:`B`, certified), until a window holds a sample above the band or a
  lobe that, refined, rises above it.

A lightly damped slow mode with a fast one (4.18) is then sampled densely only where
the fast mode is alive *and* the scan needs it: near the start for the peak, near
:math:`T` for the settling time — not over the whole response.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from eomgen.study.batched import golden

__all__ = ["scan_step_figures"]

#: Samples per window; samples per period (or time constant) of each live mode.
_WINDOW = 128
_PER_PERIOD = 24
#: Entries per evaluated block (sets x samples x poles): bounds the memory.
_BLOCK = 2**21
#: A final value below this fraction of the excursion is a return to the start (as step_info).
_RETURNS = 1e-8
#: Windows at most per scan (the whole response, at the densest, is far below this).
_MAX_WINDOWS = 100_000


def scan_step_figures(
    poles: np.ndarray, c: np.ndarray, yss: np.ndarray, returns: np.ndarray
) -> dict[str, np.ndarray]:
    r"""Settling times [s] and overshoot [%] of stable step responses of any order.

    ``poles`` and ``c`` are ``(n_sets, n)`` (modal coefficients :math:`c_i = r_i/p_i`,
    the poles that the output sees in the open left half plane, some :math:`c_i \ne 0`),
    ``yss`` the final values and ``returns`` the sets whose final value is a return to
    the start. The figures are those of :func:`eomgen.study.stepfigures.step_figures`.

    Examples
    --------
    >>> p = np.array([[-2 - 9.797958971j, -2 + 9.797958971j, -50.0]])
    >>> r = np.array([[0.0001020620726j, -0.0001020620726j, 0.0]])
    >>> c = np.where(r == 0, 0, r / p)
    >>> f = scan_step_figures(p, c, -c.sum(axis=1).real, np.zeros(1, bool))
    >>> round(float(f["overshoot"][0]), 3), round(float(f["settling_time_5pct"][0]), 4)
    (52.662, 1.3744)
    """
    n_sets, n = poles.shape
    out = {
        k: np.full(n_sets, np.nan)
        for k in ("settling_time_2pct", "settling_time_5pct", "overshoot")
    }
    step = max(1, _BLOCK // ((_WINDOW + 1) * max(n, 1)))
    for start in range(0, n_sets, step):
        s = slice(start, start + step)
        figs = _block(poles[s], c[s], yss[s], returns[s])
        for key, v in figs.items():
            out[key][s] = v
    return out


class _Modal:
    """The modal response of a block of sets and its bound."""

    def __init__(self, p: np.ndarray, c: np.ndarray) -> None:
        # a conjugate pair is one term 2 Re(c e^{pt}) of its pole with Im p > 0: half the exps
        weight = np.where(p.imag > 0, 2.0, np.where(p.imag < 0, 0.0, 1.0))
        order = np.argsort(weight == 0, axis=1, kind="stable")
        keep = max(int((weight > 0).sum(axis=1).max(initial=0)), 1)
        order = order[:, :keep]
        p = np.take_along_axis(p, order, axis=1)
        c = np.take_along_axis(c * weight, order, axis=1)
        c = np.where(np.take_along_axis(weight, order, axis=1) > 0, c, 0.0)
        self.p, self.c = p, c
        self.size = np.abs(c)
        self.sigma = np.where(self.size > 0, -p.real, np.inf)
        self.rate = np.where(
            self.size > 0, np.maximum(np.abs(p.imag), -p.real) * _PER_PERIOD / (2 * np.pi), 0.0
        )

    def e(self, rows: np.ndarray, t: np.ndarray) -> np.ndarray:
        """e(t) for rows at times ``(len(rows), G)``."""
        out = np.zeros(t.shape)
        for i in range(self.p.shape[1]):
            out += (self.c[rows, i, None] * np.exp(self.p[rows, i, None] * t)).real
        return out

    def bound(self, rows: np.ndarray, t: np.ndarray) -> np.ndarray:
        """B(t) = sum |c_i| e^{Re p_i t} at one time per row."""
        with np.errstate(all="ignore"):
            terms = np.where(
                self.size[rows] > 0, self.size[rows] * np.exp(-self.sigma[rows] * t[:, None]), 0.0
            )
        return terms.sum(axis=1)

    def bound_time(self, rows: np.ndarray, level: np.ndarray) -> np.ndarray:
        """A time T with B(t) <= level for every t >= T (Newton from below, certified)."""
        size, sigma = self.size[rows], self.sigma[rows]
        with np.errstate(all="ignore"):
            own = np.where(size > 0, np.log(np.maximum(size / level[:, None], 1.0)) / sigma, 0.0)
            t = own.max(axis=1)
            for _ in range(30):
                terms = np.where(size > 0, size * np.exp(-sigma * t[:, None]), 0.0)
                b = terms.sum(axis=1) - level
                d = -(np.where(size > 0, sigma * terms, 0.0)).sum(axis=1)
                t = np.where((b > 0) & (d < 0), t - b / d, t)
            b = self.bound(rows, t)
            slowest = np.where(size > 0, sigma, np.inf).min(axis=1)
            return t + np.log(np.maximum(b / level, 1.0)) / slowest

    def width(
        self, rows: np.ndarray, t: np.ndarray, level: np.ndarray, forward: bool
    ) -> np.ndarray:
        """The window's span from ``t`` (forward or backward): G samples for the live modes."""
        size, sigma, rate = self.size[rows], self.sigma[rows], self.rate[rows]
        with np.errstate(all="ignore"):
            # a mode is live while |c_i| e^{-sigma_i t} > 1e-3 level: until `alive`
            alive = np.where(
                size > 0, np.log(np.maximum(size / (1e-3 * level[:, None]), 1.0)) / sigma, 0.0
            )
            tt = t[:, None]
            if forward:
                live = alive > tt
                edge = np.where(live, alive, np.inf).min(axis=1) - t
            else:
                live = alive >= tt
                edge = t - np.where(alive < tt, alive, -np.inf).max(axis=1)
            dens = np.where(live, rate, 0.0).max(axis=1)
            dens = np.where(dens > 0, dens, self.rate[rows].max(axis=1))
            w = np.minimum((_WINDOW - 1) / dens, np.where(edge > 0, edge, np.inf))
            # a window at least a few samples of the live density (round-off at an edge)
            return np.maximum(w, 4.0 / dens)


def _block(
    p: np.ndarray, c: np.ndarray, yss: np.ndarray, returns: np.ndarray
) -> dict[str, np.ndarray]:
    k = p.shape[0]
    m = _Modal(p, c)
    rows_all = np.arange(k)
    total = m.size.sum(axis=1)
    sign = np.sign(yss)
    # ---- forward: the peak of sign*y (and, for a return to the start, of |y|)
    best = np.where(returns, np.abs(yss), sign * yss)  # the final value itself
    # sampled local maxima within the sampling error of the best: refined at the end (a
    # sample 24 per period misses a lobe's top by at most (pi/24)^2 |p|^2/2 of its terms)
    cand_r, cand_t, cand_h, cand_v = [], [], [], []
    t0 = np.zeros(k)
    active = rows_all.copy()
    for _ in range(_MAX_WINDOWS):
        if active.size == 0:
            break
        level = np.where(returns[active], total[active], np.abs(yss[active]))
        w = m.width(active, t0[active], 0.02 * level, True)
        h = w / (_WINDOW - 1)
        t = t0[active, None] + h[:, None] * np.arange(_WINDOW)[None, :]
        y = yss[active, None] + m.e(active, t)
        v = np.where(returns[active, None], np.abs(y), sign[active, None] * y)
        pad = np.pad(v, ((0, 0), (1, 1)), constant_values=-np.inf)
        top = (v >= pad[:, :-2]) & (v >= pad[:, 2:])
        best[active] = np.maximum(best[active], v.max(axis=1))
        slack = 0.02 * m.bound(active, t0[active]) + 1e-3 * 0.02 * level
        keep = top & (v >= (best[active] - slack)[:, None])
        kr, kj = np.nonzero(keep)
        cand_r.append(active[kr])
        cand_t.append(t[kr, kj])
        cand_h.append(h[kr])
        cand_v.append(v[kr, kj] + slack[kr])
        t0[active] = t[:, -1]
        b = m.bound(active, t0[active])
        # after t0, v <= |y_ss| + B(t0): stop when that cannot beat the best (or 0.5 %)
        ya = np.abs(yss[active])
        stop = ya + b <= np.maximum(best[active], np.where(returns[active], 0.0, 1.005 * ya))
        active = active[~stop]
    # refine the candidate lobes (golden section between the sample's neighbours)
    if cand_r:
        cr, ct, ch, cv = (np.concatenate(x) for x in (cand_r, cand_t, cand_h, cand_v))
        near = cv >= best[cr]  # within its sampling error of the best
        cr, ct, ch = cr[near], ct[near], ch[near]
    if cand_r and cr.size:

        def peak_value(tt: np.ndarray, rows: np.ndarray = cr) -> np.ndarray:
            y = yss[rows, None] + m.e(rows, tt)
            return np.where(returns[rows, None], np.abs(y), sign[rows, None] * y)

        _, pv = golden(peak_value, np.maximum(ct - ch, 0.0), ct + ch, 40)
        np.maximum.at(best, cr, pv)
    excursion = np.where(returns, best, np.maximum(np.abs(yss), best))
    back = returns | (np.abs(yss) <= _RETURNS * excursion)
    final = np.where(back, 0.0, yss)
    offset = yss - final
    scale = np.where(back, excursion, np.abs(yss))
    with np.errstate(all="ignore"):
        over = 100 * np.maximum(0.0, best / np.abs(final) - 1)
    out: dict[str, np.ndarray] = {"overshoot": np.where(back, np.nan, over)}

    def deviation(rows: np.ndarray, tt: np.ndarray) -> np.ndarray:
        return np.abs(offset[rows] + m.e(rows, tt[:, None])[:, 0])

    # ---- backward: the last exit from each band
    for key, pct in (("settling_time_2pct", 0.02), ("settling_time_5pct", 0.05)):
        band = pct * scale
        settle = np.zeros(k)
        t1 = m.bound_time(rows_all, np.maximum(band - np.abs(offset), 0.5 * band))
        active = np.flatnonzero(t1 > 0)
        for _ in range(_MAX_WINDOWS):
            if active.size == 0:
                break
            w = np.minimum(m.width(active, t1[active], band[active], False), t1[active])
            h = w / (_WINDOW - 1)
            # G samples on [t1 - w, t1] and one beyond, so that a lobe at t1 is interior
            t = (t1[active] - w)[:, None] + h[:, None] * np.arange(_WINDOW + 1)[None, :]
            t[:, _WINDOW - 1] = t1[active]
            t[:, 0] = t1[active] - w
            dev = np.abs(offset[active, None] + m.e(active, t))
            hit = _last_exit(deviation, active, t, dev, band[active])
            done = np.isfinite(hit) | (t[:, 0] <= 0)
            settle[active[done]] = np.where(np.isfinite(hit[done]), hit[done], 0.0)
            t1[active] = t[:, 0]
            active = active[~done]
        out[key] = settle
    return out


def _last_exit(
    deviation: Callable[[np.ndarray, np.ndarray], np.ndarray],
    rows: np.ndarray,
    t: np.ndarray,
    dev: np.ndarray,
    band: np.ndarray,
) -> np.ndarray:
    """The last exit from the band within samples ``t`` (the last one beyond the window): NaN if none."""
    k, g = t.shape
    g -= 1  # the window's samples; the last is only a neighbour
    above = dev[:, :g] > band[:, None]
    anyabove = above.any(axis=1)
    last = g - 1 - np.argmax(above[:, ::-1], axis=1)
    settle = np.full(k, np.nan)
    r = np.flatnonzero(anyabove)
    settle[r] = _crossing(deviation, rows[r], t[r, last[r]], t[r, last[r] + 1], band[r])
    # lobes after the last exit whose sampled extreme is near the band
    j = np.arange(1, g)[None, :]
    lobe = (
        (dev[:, 1:g] >= dev[:, : g - 1])
        & (dev[:, 1:g] >= dev[:, 2 : g + 1])
        & (dev[:, 1:g] > 0.9 * band[:, None])
        & (dev[:, 1:g] <= band[:, None])
        & (j > np.where(anyabove, last, -1)[:, None])
    )
    lr, lj = np.nonzero(lobe)
    if lr.size:
        lj = lj + 1

        def lobe_deviation(w: np.ndarray, r: np.ndarray = lr) -> np.ndarray:
            return deviation(rows[r], w[:, 0])[:, None]

        tm, vm = golden(lobe_deviation, t[lr, lj - 1], t[lr, lj + 1], 40)
        high = vm > band[lr]
        if high.any():
            r2, j2 = lr[high], lj[high]
            later = _crossing(deviation, rows[r2], tm[high], t[r2, j2 + 1], band[r2])
            acc = np.where(np.isnan(settle), -np.inf, settle)
            np.maximum.at(acc, r2, later)
            settle = np.where(acc == -np.inf, np.nan, acc)
    return settle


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
