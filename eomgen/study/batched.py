r"""Batched numerics for sweeps: eigenvalues, modes, frequency and step figures of many models at once.

Every function takes stacked arrays (a leading axis of parameter sets) and
loops only over small fixed dimensions (states, grid points, iterations),
never over parameter sets.

* :func:`eigenvalues`: NumPy's stacked ``eigvals``; parts within round-off of
  zero are set to 0 by the rule of ``docs/numerics.md`` (condition numbers from
  the eigenvectors), computed only for the sets that have a small part.
* :func:`modes`: the poles grouped into modes :math:`s^2 + 2\zeta\omega_n s + \omega_n^2`.
* :func:`peak`: the largest :math:`|H(j\omega)|` over :math:`\omega \ge 0` and where
  it is, from a grid placed around the poles and a golden-section refinement.
* :func:`step_figures`: 2 % and 5 % settling times and the overshoot of the unit
  step response, from the modal form :math:`y(t) = y_\infty + \sum_i (r_i/p_i) e^{p_i t}`.

Examples
--------
>>> A = np.array([[[0.0, 1.0], [-100.0, -4.0]], [[0.0, 1.0], [-4.0, -5.0]]])
>>> wn, zeta = modes(sort_poles(eigenvalues(A)))
>>> wn.round(12).tolist(), zeta.round(12).tolist()
([[10.0], [2.0]], [[0.2], [1.25]])
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = [
    "companion",
    "eigenvalues",
    "modal_magnitude",
    "modes",
    "peak",
    "polynomial_magnitude",
    "residues",
    "sort_poles",
    "step_figures",
]

_U = np.finfo(float).eps / 2
_GOLDEN = (np.sqrt(5.0) - 1) / 2


def eigenvalues(A: np.ndarray) -> np.ndarray:
    """Return the eigenvalues of stacked real matrices ``(n_sets, n, n)``, round-off removed.

    A real or imaginary part (or the whole eigenvalue) smaller than
    :math:`\\kappa_i \\cdot 10 n u \\|A\\|_F` is set to 0 (as
    :func:`eomgen.numeric.roundoff.eigenvalues` does for one matrix); only the
    sets with a part below :math:`10\\sqrt{u}\\|A\\|_F` (where a defective eigenvalue
    split by round-off lies) are examined.

    Examples
    --------
    >>> eigenvalues(np.array([[[0.0, 1.0], [0.0, 0.0]]])).tolist()  # a free mass: a double pole at 0
    [[0j, 0j]]
    """
    n_sets, n = A.shape[0], A.shape[-1]
    if n == 0:
        return np.zeros((n_sets, 0), complex)
    finite = np.isfinite(A).all(axis=(1, 2))
    if not finite.all():
        A = np.where(finite[:, None, None], A, 0.0)
    lam = np.linalg.eigvals(A).astype(complex)
    norm = np.sqrt(np.einsum("bij,bij->b", A, A))
    small = np.minimum(np.abs(lam.real), np.abs(lam.imag))
    small = np.where(lam.imag == 0, np.abs(lam.real), small)
    suspect = np.flatnonzero(finite & (small < 10 * np.sqrt(_U) * norm[:, None]).any(axis=1))
    if suspect.size:
        lam[suspect] = _clean(A[suspect], lam[suspect], norm[suspect])
    lam[~finite] = np.nan
    return lam


def _clean(A: np.ndarray, lam: np.ndarray, norm: np.ndarray) -> np.ndarray:
    n = A.shape[-1]
    w, V = np.linalg.eig(A)
    # condition numbers: |x_i| |y_i| / |y_i^H x_i| with Y^H = V^-1 (so y_i^H x_i = 1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        try:
            W = np.linalg.inv(V)
            kappa = np.linalg.norm(V, axis=1) * np.linalg.norm(W, axis=2)
        except np.linalg.LinAlgError:  # an exactly defective basis somewhere: no bound
            kappa = np.full(w.shape, np.inf)
    kappa = np.where(np.isfinite(kappa), kappa, 1 / np.sqrt(_U))
    radius = kappa * 10.0 * n * _U * norm[:, None]
    re = np.where(np.abs(w.real) <= radius, 0.0, w.real)
    im = np.where(np.abs(w.imag) <= radius, 0.0, w.imag)
    out = re + 1j * im
    out[np.abs(w) <= radius] = 0.0
    return out


def sort_poles(poles: np.ndarray) -> np.ndarray:
    """Sort each row by magnitude, then imaginary part (a conjugate pair: the negative one first).

    Examples
    --------
    >>> sort_poles(np.array([[-1 - 2j, -3 + 0j, -1 + 2j]])).tolist()
    [[(-1-2j), (-1+2j), (-3+0j)]]
    """
    order = np.lexsort((poles.imag, np.abs(poles)), axis=-1)
    return np.take_along_axis(poles, order, axis=-1)


def modes(poles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r"""Group each row of poles into :math:`\lceil n/2 \rceil` modes: natural frequency and damping ratio.

    A conjugate pair :math:`p, \bar p` is one mode, :math:`\omega_n = |p|`,
    :math:`\zeta = -\mathrm{Re}\,p/|p|`. The real poles left are paired in order
    of magnitude as the roots of one quadratic, :math:`\omega_n = \sqrt{p_1 p_2}`,
    :math:`\zeta = -(p_1 + p_2)/(2\omega_n)` (an overdamped mode, ζ > 1); an odd one
    out is a first-order mode, :math:`\omega_n = |p|`, :math:`\zeta = \pm 1`. Modes
    are sorted by :math:`\omega_n`. Undefined values (ζ of a pole at 0, a pair of
    real poles of opposite signs) are NaN.

    Returns
    -------
    (ndarray, ndarray)
        ``omega_n`` and ``zeta``, each ``(n_sets, n_modes)``.
    """
    n_sets, n = poles.shape
    m = (n + 1) // 2
    if n == 0:
        return np.zeros((n_sets, 0)), np.zeros((n_sets, 0))
    upper = poles.imag > 0
    real = poles.imag == 0
    with np.errstate(invalid="ignore", divide="ignore"):
        a = np.abs(poles)
        wn_c = np.where(upper, a, np.nan)
        z_c = np.where(upper, -poles.real / a, np.nan)
        r = np.where(real, poles.real, np.nan)
        r = np.take_along_axis(r, np.argsort(np.where(real, np.abs(r), np.inf), axis=1), axis=1)
        if n % 2:
            r = np.concatenate([r, np.full((n_sets, 1), np.nan)], axis=1)
        r1, r2 = r[:, 0::2], r[:, 1::2]
        pair = ~np.isnan(r2)
        prod = r1 * r2
        wn_p = np.where(pair, np.sqrt(np.where(prod >= 0, prod, np.nan)), np.abs(r1))
        z_p = np.where(pair, -(r1 + r2) / (2 * wn_p), -np.sign(r1))
        z_p = np.where(~pair & (r1 == 0), np.nan, z_p)
        valid_p = ~np.isnan(r1)
    wn = np.concatenate([np.where(valid_p, wn_p, np.inf), np.where(upper, wn_c, np.inf)], axis=1)
    zeta = np.concatenate([z_p, z_c], axis=1)
    valid = np.concatenate([valid_p, upper], axis=1)
    key = np.where(valid, np.nan_to_num(wn, nan=np.inf, posinf=np.inf), np.inf)
    # valid entries first (stable on wn), then the empty slots
    order = np.lexsort((key, ~valid), axis=1)[:, :m]
    wn = np.take_along_axis(np.where(valid, wn, np.nan), order, axis=1)
    zeta = np.take_along_axis(np.where(valid, zeta, np.nan), order, axis=1)
    return wn, zeta


def companion(den: np.ndarray) -> np.ndarray:
    """Return the companion matrices ``(n_sets, d, d)`` of polynomials ``(n_sets, d + 1)`` (highest power first).

    Examples
    --------
    >>> np.sort(np.linalg.eigvals(companion(np.array([[1.0, -3.0, 2.0]])))).tolist()
    [[1.0, 2.0]]
    """
    n_sets, d = den.shape[0], den.shape[1] - 1
    out = np.zeros((n_sets, d, d))
    with np.errstate(divide="ignore", invalid="ignore"):
        out[:, 0, :] = -den[:, 1:] / den[:, :1]
    idx = np.arange(d - 1)
    out[:, idx + 1, idx] = 1.0
    return out


def _horner(coeffs: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Polynomials ``(n_sets, k)`` (highest power first) at points ``(n_sets, ...)``."""
    tail = (None,) * (x.ndim - 1)
    out = np.empty(
        x.shape, dtype=complex if np.iscomplexobj(x) or np.iscomplexobj(coeffs) else float
    )
    out[...] = coeffs[(slice(None), 0, *tail)]
    for j in range(1, coeffs.shape[1]):
        out *= x
        out += coeffs[(slice(None), j, *tail)]
    return out


def residues(poles: np.ndarray, num: np.ndarray, den: np.ndarray) -> np.ndarray:
    """Return the residues :math:`N(p_i)/D'(p_i)` of ``num/den`` at its (simple) poles."""
    k = den.shape[1] - 1
    dden = den[:, :-1] * np.arange(k, 0, -1)[None, :]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return _horner(num.astype(complex), poles) / _horner(dden.astype(complex), poles)


def polynomial_magnitude(num: np.ndarray, den: np.ndarray) -> Callable[..., np.ndarray]:
    r"""Return :math:`\omega \mapsto |N(j\omega)/D(j\omega)|^2` over ``(n_sets, ...)`` frequencies.

    Each polynomial is split into its even and odd parts in :math:`\omega^2` (real
    arithmetic): :math:`P(j\omega) = E(\omega^2) + j\omega\,O(\omega^2)`.
    """
    parts = [_even_odd(p) for p in (num, den)]

    def squared(omega: np.ndarray, rows: slice = slice(None)) -> np.ndarray:
        w2 = omega * omega
        (en, on), (ed, od) = ((_horner(e[rows], w2), _horner(o[rows], w2)) for e, o in parts)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            en *= en
            on *= on
            on *= w2
            en += on
            ed *= ed
            od *= od
            od *= w2
            ed += od
            en /= ed
        return en

    return squared


def _even_odd(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients in w = ω² (highest first) of E and O with P(jω) = E(w) + jω O(w)."""
    k = p.shape[1] - 1  # degree
    powers = np.arange(k, -1, -1)
    ne, no = k // 2 + 1, (k - 1) // 2 + 1 if k >= 1 else 0
    even = np.zeros((p.shape[0], ne))
    odd = np.zeros((p.shape[0], max(no, 1)))
    for j, n in enumerate(powers):  # (jω)^n = j^n ω^n
        sign = 1.0 if (n // 2) % 2 == 0 else -1.0
        if n % 2 == 0:
            even[:, ne - 1 - n // 2] += sign * p[:, j]
        else:
            odd[:, odd.shape[1] - 1 - (n - 1) // 2] += sign * p[:, j]
    return even, odd


def modal_magnitude(
    poles: np.ndarray, res: np.ndarray, direct: np.ndarray
) -> Callable[..., np.ndarray]:
    r"""Return :math:`\omega \mapsto |D + \sum_i r_i/(j\omega - p_i)|^2` over ``(n_sets, G)`` frequencies."""

    def squared(omega: np.ndarray, rows: slice = slice(None)) -> np.ndarray:
        x = 1j * omega
        p, r = poles[rows], res[rows]
        h = np.broadcast_to(direct[rows, None], omega.shape).astype(complex)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for i in range(p.shape[1]):
                h = h + r[:, i, None] / (x - p[:, i, None])
        return h.real**2 + h.imag**2

    return squared


#: Offsets (in units of each mode's half-power width ζωn) of the points placed across it.
_AROUND = np.array([-4.0, -2.0, -1.0, -0.6, -0.3, 0.0, 0.3, 0.6, 1.0, 2.0, 4.0])
_LOG_POINTS = 24  # log-spaced points from 1e-3 min ωn to 1e3 max ωn (four per decade)
_ROWS = 8192  # parameter sets evaluated together on the candidate grid (cache-sized)


def peak(
    squared: Callable[..., np.ndarray],
    wn: np.ndarray,
    zeta: np.ndarray,
    *,
    iterations: int = 40,
) -> tuple[np.ndarray, np.ndarray]:
    r"""Return the peak gain :math:`\max_{\omega \ge 0} |H(j\omega)|` and the frequency of the peak.

    ``wn`` and ``zeta`` are the modes (:func:`modes`) of poles that include the
    poles of :math:`H`. The candidates are :math:`\omega = 0`, a log grid over six decades around
    the modes' natural frequencies and, for each mode, points
    :math:`\omega_d + u\,\zeta\omega_n` across its resonance
    (:math:`\omega_d = \omega_n\sqrt{1 - \zeta^2}`, 0 when overdamped); the best
    candidate is refined by golden-section search between its neighbours
    (``iterations`` steps shrink the bracket by :math:`0.618^{40} \approx 4\cdot10^{-9}`).
    A peak at :math:`\omega = 0` (no resonance) gives ``resonance = 0``; an
    undamped mode gives an infinite peak at its frequency.
    """
    gain = np.empty(wn.shape[0])
    omega = np.empty(wn.shape[0])
    for a in range(0, wn.shape[0], _ROWS):
        rows = slice(a, a + _ROWS)
        gain[rows], omega[rows] = _peak_rows(
            lambda w, r=rows: squared(w, r), wn[rows], zeta[rows], iterations
        )
    return gain, omega


def _peak_rows(
    squared: Callable[..., np.ndarray], wn: np.ndarray, zeta: np.ndarray, iterations: int
) -> tuple[np.ndarray, np.ndarray]:
    n_sets = wn.shape[0]
    known = np.isfinite(wn) & (wn > 0)
    with np.errstate(invalid="ignore"):
        lo = np.where(known, wn, np.inf).min(axis=1, initial=np.inf)
        hi = np.where(known, wn, 0.0).max(axis=1, initial=0.0)
        lo = np.where(np.isfinite(lo), lo, 1.0)
        hi = np.where(hi > 0, hi, 1.0)
        u = np.linspace(0.0, 1.0, _LOG_POINTS)
        logs = np.exp(np.log(lo * 1e-3)[:, None] + u[None, :] * np.log(hi / lo * 1e6)[:, None])
        z = np.where(np.isfinite(zeta), np.abs(zeta), 1.0)
        centre = wn * np.sqrt(np.maximum(1 - z * z, 0.0))
        width = np.maximum(np.minimum(z, 1.0) * wn, 1e-6 * wn)
        around = centre[:, :, None] + _AROUND[None, None, :] * width[:, :, None]
        around = np.where(known[:, :, None] & (around > 0), around, 0.0).reshape(n_sets, -1)
    cand = np.concatenate([np.zeros((n_sets, 1)), logs, around], axis=1)
    cand.sort(axis=1)
    values = squared(cand)
    values[np.isnan(values)] = -np.inf
    j = np.argmax(values, axis=1)
    rows = np.arange(n_sets)
    best = values[rows, j]
    last = cand.shape[1] - 1
    left = cand[rows, np.maximum(j - 1, 0)]
    right = cand[rows, np.minimum(j + 1, last)]
    w_best, v_best = _golden(squared, left, right, iterations)
    better = v_best > best
    omega = np.where(better, w_best, cand[rows, j])
    value = np.where(better, v_best, best)
    value[value == -np.inf] = np.inf  # every candidate at a pole: undamped
    gain = np.sqrt(value)
    gain[np.isnan(wn).all(axis=1) & (wn.shape[1] > 0)] = np.nan
    return gain, omega


def _golden(
    f: Callable[[np.ndarray], np.ndarray], a: np.ndarray, b: np.ndarray, iterations: int
) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised golden-section search for the maximum of ``f`` on ``[a, b]`` (per row)."""
    a, b = a.copy(), b.copy()
    c = b - _GOLDEN * (b - a)
    d = a + _GOLDEN * (b - a)
    fc, fd = f(c[:, None])[:, 0], f(d[:, None])[:, 0]
    for _ in range(iterations):
        go_left = fc >= fd  # the maximum is in [a, d]
        b = np.where(go_left, d, b)
        a = np.where(go_left, a, c)
        new = np.where(go_left, b - _GOLDEN * (b - a), a + _GOLDEN * (b - a))
        fnew = f(new[:, None])[:, 0]
        c, d, fc, fd = (
            np.where(go_left, new, d),
            np.where(go_left, c, new),
            np.where(go_left, fnew, fd),
            np.where(go_left, fc, fnew),
        )
    x = np.where(fc >= fd, c, d)
    return x, np.maximum(fc, fd)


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
    at least 24 samples per period of the fastest mode (sets grouped by the number of
    samples they need, in blocks of bounded size). The last exit from the band is then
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
        bad = ~np.isfinite(c).all(axis=1) | ~np.isfinite(yss)
        unstable = (active & (poles.real >= 0)).any(axis=1) & ~bad
        total = size.sum(axis=1)
        returns = np.abs(yss) <= _RETURNS * total
        scale = np.where(returns, 0.01 * total, np.abs(yss))
        sigma = np.where(active, -poles.real, np.inf)
        times = np.where(
            active, np.log(np.maximum(n * size / (0.005 * scale[:, None]), 1.0)) / sigma, 0.0
        )
        window = times.max(axis=1, initial=0.0)
        fastest = np.where(active, np.abs(poles.imag), 0.0).max(axis=1, initial=0.0)
        need = _PER_PERIOD * window * fastest / (2 * np.pi) + 1
    for k in ("settling_time_2pct", "settling_time_5pct"):
        out[k][unstable] = np.inf
    ok = ~bad & ~unstable
    none = ok & (total == 0)  # a zero response: settled at once, no overshoot defined
    out["settling_time_2pct"][none] = out["settling_time_5pct"][none] = 0.0
    ok &= total > 0
    samples = np.clip(2 ** np.ceil(np.log2(np.maximum(need, 1.0))), _MIN_SAMPLES, _MAX_SAMPLES)
    for g in np.unique(samples[ok]):
        idx = np.flatnonzero(ok & (samples == g))
        step = max(1, _BLOCK // int(g))
        for start in range(0, idx.size, step):
            rows = idx[start : start + step]
            figs = _step_block(
                poles[rows],
                c[rows],
                yss[rows],
                np.zeros(rows.size),
                window[rows],
                int(g),
                returns[rows],
            )
            for key, v in figs.items():
                out[key][rows] = v
    return out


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
    window: np.ndarray,
    g: int,
    returns: np.ndarray,
) -> dict[str, np.ndarray]:
    k = p.shape[0]
    h = window / (g - 1)
    t = h[:, None] * np.arange(g)[None, :]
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

            tm, vm = _golden(lobe_deviation, t[lr, lj - 1], t[lr, lj + 1], 40)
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
    _, peak = _golden(lambda w: sign[:, None] * (yss[:, None] + _response(c, p, w)), lo, hi, 40)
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
