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
* :func:`split_repeated`, :func:`residues`: the modal form of a transfer function
  (step figures from it: :mod:`eomgen.study.stepfigures`).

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
    "golden",
    "modal_magnitude",
    "modes",
    "peak",
    "polynomial_magnitude",
    "residues",
    "sort_poles",
    "split_repeated",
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

    Examples
    --------
    >>> wn, z = modes(np.array([[-1.0 + 0j, -4.0 + 0j, -3.0 + 4.0j, -3.0 - 4.0j]]))
    >>> wn.tolist(), z.tolist()  # the real poles -1, -4 are one overdamped mode
    ([[2.0, 5.0]], [[1.25, 0.6]])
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


#: Poles closer than twice this (relative) are split to ±this about their mean (see split).
_SPLIT = 1e-6


def split_repeated(poles: np.ndarray) -> np.ndarray:
    r"""Move poles that (nearly) coincide to :math:`m(1 \pm 10^{-6})` about their mean :math:`m`.

    A double pole (exactly critical damping) has no simple-pole partial fractions;
    the split poles are those of a denominator within :math:`10^{-12}` (relative, in
    its coefficients) of the true one, and their modal form then loses about
    :math:`u/10^{-6} \approx 10^{-10}` to cancellation. Two real poles split along the
    real axis, a conjugate pair along the imaginary axis (coefficients stay real).

    Examples
    --------
    >>> split_repeated(np.array([[-10.0 + 0j, -10.0 + 0j, -1.0 + 0j]])).round(8).tolist()
    [[(-9.99999+0j), (-10.00001+0j), (-1+0j)]]
    """
    p = poles.copy()
    n = p.shape[1]
    for i in range(n):
        for j in range(i + 1, n):
            m = 0.5 * (p[:, i] + p[:, j])
            size = np.abs(m)
            close = (np.abs(p[:, i] - p[:, j]) < 2 * _SPLIT * size) & (size > 0)
            if not close.any():
                continue
            real = (p[:, i].imag == 0) & (p[:, j].imag == 0)
            step = np.where(real, _SPLIT * size, 1j * _SPLIT * size)
            m_re = np.where(real, m, m.real)
            p[:, i] = np.where(close, m_re + step, p[:, i])
            p[:, j] = np.where(close, m_re - step, p[:, j])
    return p


def residues(poles: np.ndarray, num: np.ndarray, den: np.ndarray) -> np.ndarray:
    r"""Return the residues :math:`N(p_i)/(d_0 \prod_{k \ne i}(p_i - p_k))` of ``num/den`` at simple poles.

    ``den``'s leading coefficient :math:`d_0` and the poles give the factored
    denominator (so poles moved by :func:`split_repeated` give the exact residues
    of the nearby denominator).

    Examples
    --------
    >>> residues(np.array([[-1.0 + 0j, -2.0 + 0j]]), np.array([[1.0]]), np.array([[1.0, 3.0, 2.0]])).real.tolist()
    [[1.0, -1.0]]
    """
    n = poles.shape[1]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        out = _horner(num.astype(complex), poles) / den[:, :1]
        for k in range(n):
            diff = poles - poles[:, k : k + 1]
            diff[:, k] = 1.0
            out = out / diff
    return out


def polynomial_magnitude(num: np.ndarray, den: np.ndarray) -> Callable[..., np.ndarray]:
    r"""Return :math:`\omega \mapsto |N(j\omega)/D(j\omega)|^2` over ``(n_sets, ...)`` frequencies.

    Each polynomial is split into its even and odd parts in :math:`\omega^2` (real
    arithmetic): :math:`P(j\omega) = E(\omega^2) + j\omega\,O(\omega^2)`. The
    function takes frequencies ``(n_sets, G)`` and optionally the rows they are for.

    Examples
    --------
    >>> h2 = polynomial_magnitude(np.array([[1.0]]), np.array([[500.0, 2000.0, 5e4]]))
    >>> float(np.sqrt(h2(np.array([[10.0]])))[0, 0]) * 2000 * 10  # at omega_n: 1/(c omega_n)
    1.0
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
    r"""Return :math:`\omega \mapsto |D + \sum_i r_i/(j\omega - p_i)|^2` over ``(n_sets, G)`` frequencies.

    Examples
    --------
    >>> h2 = modal_magnitude(np.array([[-1.0 + 0j]]), np.array([[1.0 + 0j]]), np.zeros(1))
    >>> float(h2(np.array([[1.0]]))[0, 0])  # |1/(j + 1)|^2
    0.5
    """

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

    Examples
    --------
    >>> h2 = polynomial_magnitude(np.array([[1.0]]), np.array([[1.0, 0.2, 1.0]]))  # zeta = 0.1
    >>> gain, w = peak(h2, np.array([[1.0]]), np.array([[0.1]]))
    >>> round(float(gain[0]), 10), round(float(w[0]), 8)  # 1/(2 zeta sqrt(1 - zeta^2)), sqrt(1 - 2 zeta^2)
    (5.0251890763, 0.98994949)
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
    w_best, v_best = golden(squared, left, right, iterations)
    better = v_best > best
    omega = np.where(better, w_best, cand[rows, j])
    value = np.where(better, v_best, best)
    value[value == -np.inf] = np.inf  # every candidate at a pole: undamped
    gain = np.sqrt(value)
    gain[np.isnan(wn).all(axis=1) & (wn.shape[1] > 0)] = np.nan
    return gain, omega


def golden(
    f: Callable[[np.ndarray], np.ndarray], a: np.ndarray, b: np.ndarray, iterations: int
) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised golden-section search for the maximum of ``f`` on ``[a, b]`` (per row).

    ``f`` maps points ``(n_sets, 1)`` to values ``(n_sets, 1)``; returns the
    arguments and values of the maxima found after ``iterations`` steps.

    Examples
    --------
    >>> x, v = golden(lambda w: -((w - np.array([[1.0], [2.0]])) ** 2), np.zeros(2), np.full(2, 3.0), 60)
    >>> x.round(8).tolist(), v.round(12).tolist()
    ([1.0, 2.0], [-0.0, -0.0])
    """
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
