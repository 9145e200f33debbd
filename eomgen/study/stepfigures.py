r"""Step figures of many models at once, from the modal form: settling times and overshoot.

:math:`y(t) = y_\infty + \sum_i c_i e^{p_i t}` with :math:`c_i = r_i/p_i`. The sets are
classified here (unstable, undefined, zero response); one mode is solved in closed form
(:mod:`eomgen.study.steppair`), any order by windows of the modal response
(:mod:`eomgen.study.stepscan`); no loop over parameter sets (see :func:`step_figures`).
"""

from __future__ import annotations

import numpy as np

from eomgen.study.steppair import pair_step_figures
from eomgen.study.stepscan import scan_step_figures

__all__ = ["step_figures"]

#: A final value below this fraction of the excursion is a return to the start (as step_info).
_RETURNS = 1e-8


def step_figures(poles: np.ndarray, res: np.ndarray, direct: np.ndarray) -> dict[str, np.ndarray]:
    r"""Return the 2 % and 5 % settling times [s] and the overshoot [%] of unit step responses.

    The response is the modal form :math:`y(t) = y_\infty + \sum_i c_i e^{p_i t}` with
    :math:`c_i = r_i/p_i` and :math:`y_\infty = D - \sum_i c_i` (simple poles). Two poles
    (one mode): the zeros and extrema of the deviation in closed form, the last exit from
    each band by Newton in the bracket they give, the overshoot at the first extrema
    (:func:`eomgen.study.steppair.pair_step_figures`). More poles: the peak scanned
    forward, the last exit backward from where the bound
    :math:`\sum_i |c_i| e^{\mathrm{Re}\,p_i t}` equals the band, in windows of samples
    spaced for the modes alive there, refined by bisection and golden section on the
    exact response (:func:`eomgen.study.stepscan.scan_step_figures`); a lobe peaking
    between samples is refined when its sample comes within 10 % of the band.
    An unstable or undamped set does not settle: ``inf`` and overshoot NaN.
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
        # a pole on or right of the axis that the output sees: it never settles
        unstable = ((res != 0) & (poles.real >= 0)).any(axis=1) & np.isfinite(res).all(axis=1)
        bad = (~np.isfinite(c).all(axis=1) | ~np.isfinite(yss)) & ~unstable
        total = size.sum(axis=1)
        returns = np.abs(yss) <= _RETURNS * total
    for k in ("settling_time_2pct", "settling_time_5pct"):
        out[k][unstable] = np.inf
    ok = ~bad & ~unstable
    none = ok & (total == 0)  # a zero response: settled at once, no overshoot defined
    out["settling_time_2pct"][none] = out["settling_time_5pct"][none] = 0.0
    ok &= total > 0
    rows = np.flatnonzero(ok)
    # one mode: zeros and extrema in closed form; else windows of the modal response
    figures = pair_step_figures if n == 2 else scan_step_figures
    figs = figures(poles[rows], c[rows], yss[rows], returns[rows])
    for key, v in figs.items():
        out[key][rows] = v
    return out
