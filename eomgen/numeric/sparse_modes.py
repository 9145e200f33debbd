r"""Sparse kernels for large models: the lowest modes and H(jω) of :math:`M\ddot q + C\dot q + Kq = Bu`.

A large model that is not a chain (a spring network: any sparse graph of
couplings) has sparse M, C, K with a few nonzeros per row. These kernels never
form a dense matrix:

* :func:`undamped_modes`: the ``count`` lowest natural frequencies of the
  undamped model, :math:`K\phi = \omega^2 M\phi`, by the symmetric Lanczos
  iteration (ARPACK, ``scipy.sparse.linalg.eigsh``) in shift-invert mode about
  a shift below the spectrum (a Gershgorin lower bound when every coordinate
  has its spring to the ground, else just left of 0): one sparse LU of
  :math:`K - \sigma M` (positive definite even when K is singular, a free
  mode), then a sparse solve per iteration.
* :func:`damped_poles`: the ``2 count`` poles nearest the origin (the slowest,
  a conjugate pair per lightly damped mode), as eigenvalues of the first
  companion linearization :math:`A = [[0, I], [-M^{-1}K, -M^{-1}C]]` by the
  Arnoldi iteration (``eigs``) on :math:`(A - \sigma I)^{-1}`, applied without
  forming A: :math:`y_1 = -Z(\sigma)^{-1}(M x_2 + (C + \sigma M) x_1)`,
  :math:`y_2 = x_1 + \sigma y_1` with :math:`Z(s) = s^2 M + s C + K` and one
  sparse LU of :math:`Z(\sigma)`. Each pole is then refined by two Newton
  steps on the two-sided Rayleigh functional of the quadratic problem
  (for symmetric M, C, K).
* :func:`transfer_at`: :math:`H(j\omega) = c(s)^T Z(s)^{-1} b(s) + d(s)` by one
  sparse complex LU per frequency.

The work is that of a sparse LU of Z plus ``O(nnz(L + U))`` per iteration; for
a graph whose LU fills little (a chain, a union of cycles, a mesh with a
good ordering) it is proportional to the model's size. :func:`factor_fill`
reports the fill of an LU (nonzeros of L + U over those of the matrix).

These functions take and return numpy arrays and ``scipy.sparse`` matrices
only (no eomgen types).

Examples
--------
>>> import scipy.sparse as sps
>>> n = 40  # a fixed-free chain of unit masses and unit springs
>>> K = sps.diags([-np.ones(n - 1), np.r_[2 * np.ones(n - 1), 1.0], -np.ones(n - 1)], [-1, 0, 1])
>>> w = undamped_modes(sps.eye(n), K, 3)
>>> exact = 2 * np.sin((2 * np.arange(1, 4) - 1) * np.pi / (2 * (2 * n + 1)))
>>> bool(np.allclose(w, exact, rtol=1e-12))
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

__all__ = [
    "LowestModes",
    "components",
    "damped_poles",
    "factor_fill",
    "lowest_modes",
    "static_solve",
    "transfer_at",
    "undamped_modes",
]

#: A connected part of at most this many coordinates is solved densely (ARPACK above it).
DENSE_BELOW = 60
_NEWTON_STEPS = 2
_U = float(np.finfo(float).eps) / 2
#: ARPACK's tolerance: 0 is machine precision, which also finds every copy of a repeated mode.
_TOL = 0


@dataclass(frozen=True, slots=True)
class LowestModes:
    """The lowest modes of a large model.

    ``omega`` are the undamped natural frequencies (rad/s, ascending), ``poles``
    the damped poles nearest the origin (conjugate pairs together, slowest
    first), ``fill`` the fill ratio of the LU that shift-invert used.
    """

    omega: np.ndarray
    poles: np.ndarray
    fill: float


def _csc(X: sps.spmatrix | sps.sparray | np.ndarray) -> sps.csc_matrix:
    return sps.csc_matrix(X, dtype=float)


def factor_fill(Z: sps.spmatrix | sps.sparray) -> tuple[spla.SuperLU, float]:
    """Return the sparse LU of ``Z`` and its fill: nnz(L + U) / nnz(Z).

    Examples
    --------
    >>> lu, fill = factor_fill(sps.diags([1.0, 2.0, 3.0]))
    >>> fill
    1.0
    """
    A = sps.csc_matrix(Z)
    lu = spla.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0)
    fill = (lu.L.nnz + lu.U.nnz - A.shape[0]) / max(A.nnz, 1)
    return lu, float(fill)


def _start(n: int) -> np.ndarray:
    """A fixed starting vector for ARPACK: the same answer on every run."""
    return np.random.default_rng(20261217).standard_normal(n)


def _spectral_scale(M: sps.csc_matrix, K: sps.csc_matrix) -> float:
    """A typical eigenvalue size: mean |diag K| / mean |diag M| (1 when either is zero)."""
    m, k = float(np.abs(M.diagonal()).mean()), float(np.abs(K.diagonal()).mean())
    return k / m if m > 0 and k > 0 else 1.0


def _lower_shift(M: sps.csc_matrix, K: sps.csc_matrix) -> float:
    """A shift below every eigenvalue of (K, M), as close to the lowest as is safe.

    For a diagonal M, Gershgorin's theorem on M^-1/2 K M^-1/2 bounds the spectrum
    below by g = min_i (K_ii - sum_j |K_ij|) / M_ii (the springs to the ground,
    where they are all there); the shift is g less a thousandth of it, so the
    lowest modes are the largest of (K - σM)^-1 M by a wide margin even when they
    cluster (long rings: gaps of 10^-5 relative). Otherwise, just left of 0.
    """
    scale = _spectral_scale(M, K)
    diagonal = M.nnz == np.count_nonzero(M.diagonal())
    if diagonal:
        d = M.diagonal()
        off = np.asarray(abs(K).sum(axis=1)).ravel() - np.abs(K.diagonal())
        g = float(np.min((K.diagonal() - off) / d)) if d.min() > 0 else 0.0
        if g > 1e-8 * scale:
            return g * (1 - 1e-3)
    return -1e-6 * scale


def undamped_modes(
    M: sps.spmatrix | sps.sparray | np.ndarray,
    K: sps.spmatrix | sps.sparray | np.ndarray,
    count: int,
) -> np.ndarray:
    """Return the ``count`` lowest undamped natural frequencies (rad/s, ascending).

    M must be symmetric positive definite and K symmetric positive
    semidefinite (a free mode has ω = 0).

    Examples
    --------
    >>> undamped_modes(np.diag([1.0, 1.0]), np.array([[2.0, -1.0], [-1.0, 2.0]]), 2).tolist()
    [1.0, 1.7320508075688772]
    """
    Ms, Ks = _csc(M), _csc(K)
    none = sps.csc_matrix(Ms.shape)
    parts = [_undamped(Ms[p][:, p], Ks[p][:, p], count)[0] for p in components(Ms, none, Ks)]
    return np.sort(np.concatenate(parts))[:count]


def _undamped(M: sps.csc_matrix, K: sps.csc_matrix, count: int) -> tuple[np.ndarray, float]:
    n = M.shape[0]
    count = min(count, n)
    if n < DENSE_BELOW or count >= n - 1:
        import scipy.linalg as sl

        lam = sl.eigh(K.toarray(), M.toarray(), eigvals_only=True)[:count]
        return np.sqrt(np.clip(lam, 0.0, None)), 1.0
    sigma = _lower_shift(M, K)
    lu, fill = factor_fill(K - sigma * M)
    op = spla.LinearOperator((n, n), matvec=lu.solve, dtype=float)
    lam = spla.eigsh(
        K,
        count,
        M,
        sigma=sigma,
        which="LM",
        OPinv=op,
        tol=_TOL,
        v0=_start(n),
        return_eigenvectors=False,
    )
    lam = np.sort(lam)
    return np.sqrt(np.clip(lam, 0.0, None)), fill


def damped_poles(
    M: sps.spmatrix | sps.sparray | np.ndarray,
    C: sps.spmatrix | sps.sparray | np.ndarray,
    K: sps.spmatrix | sps.sparray | np.ndarray,
    count: int,
) -> np.ndarray:
    """Return the ``2 count`` poles nearest the origin (conjugate pairs kept whole).

    Examples
    --------
    >>> p = damped_poles(np.eye(1), 0.2 * np.eye(1), np.eye(1), 1)
    >>> np.round(p, 12).tolist()
    [(-0.1+0.994987437107j), (-0.1-0.994987437107j)]
    """
    return _damped(_csc(M), _csc(C), _csc(K), count)[0]


def _dense_poles(M: sps.csc_matrix, C: sps.csc_matrix, K: sps.csc_matrix) -> np.ndarray:
    import scipy.linalg as sl

    n = M.shape[0]
    Md, Cd, Kd = M.toarray(), C.toarray(), K.toarray()
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Kd, -Cd]])
    E = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), Md]])
    lam = sl.eigvals(A, E)
    return np.asarray(lam[np.isfinite(lam)], dtype=complex)


def _shift(M: sps.csc_matrix, C: sps.csc_matrix, K: sps.csc_matrix) -> float:
    """A real shift just left of the origin (Z(0) = K is singular for a free mode)."""
    return -1e-6 * np.sqrt(_spectral_scale(M, K))


def _damped(
    M: sps.csc_matrix, C: sps.csc_matrix, K: sps.csc_matrix, count: int
) -> tuple[np.ndarray, float]:
    n = M.shape[0]
    want = min(2 * count, 2 * n)
    if n < DENSE_BELOW or want + 2 >= 2 * n - 1:
        lam, fill = _dense_poles(M, C, K), 1.0
    else:
        sigma = _shift(M, C, K)
        lu, fill = factor_fill(K + sigma * C + sigma**2 * M)
        CsM = C + sigma * M

        def apply(x: np.ndarray) -> np.ndarray:
            x1, x2 = x[:n], x[n:]
            y1 = -lu.solve(M @ x2 + CsM @ x1)
            return np.concatenate([y1, x1 + sigma * y1])

        op = spla.LinearOperator((2 * n, 2 * n), matvec=apply, dtype=float)
        nu = spla.eigs(
            op,
            min(want + 2, 2 * n - 2),
            which="LM",
            tol=_TOL,
            v0=_start(2 * n),
            return_eigenvectors=True,
        )
        values, vectors = nu
        lam = sigma + 1.0 / values
        lam = _refine(M, C, K, lam, vectors[:n])
    return _nearest(_clean(lam, n), want), fill


def _clean(lam: np.ndarray, n: int) -> np.ndarray:
    """Parts below round-off of each pole (10 n u |p|, as in :mod:`eomgen.numeric.roundoff`) are 0."""
    radius = 10.0 * n * _U * np.abs(lam)
    real = np.where(np.abs(lam.real) <= radius, 0.0, lam.real)
    imag = np.where(np.abs(lam.imag) <= radius, 0.0, lam.imag)
    return real + 1j * imag


def _refine(
    M: sps.csc_matrix, C: sps.csc_matrix, K: sps.csc_matrix, lam: np.ndarray, X: np.ndarray
) -> np.ndarray:
    """Newton on the two-sided Rayleigh functional x^T Z(λ) x = 0 (symmetric M, C, K only)."""
    symmetric = all(abs(A - A.T).max() <= 1e-14 * abs(A).max() for A in (M, C, K) if A.nnz)
    if not symmetric:
        return lam
    out = lam.copy()
    for k in range(lam.size):
        x, s = X[:, k], lam[k]
        Mx, Cx, Kx = M @ x, C @ x, K @ x
        m, c, q = x @ Mx, x @ Cx, x @ Kx
        for _ in range(_NEWTON_STEPS):
            d = 2 * s * m + c
            if d == 0:
                break
            s = s - (s * s * m + s * c + q) / d
        out[k] = s
    return out


def _nearest(lam: np.ndarray, want: int) -> np.ndarray:
    """The ``want`` eigenvalues of smallest modulus, conjugate pairs whole, slowest first."""
    size = max(float(np.abs(lam).max(initial=0.0)), 1e-300)
    lam = np.where(np.abs(lam.imag) <= 1e-13 * size, lam.real, lam)
    order = np.argsort(np.abs(lam), kind="stable")
    chosen = list(lam[order][:want])
    if (
        chosen
        and chosen[-1].imag != 0
        and not any(np.isclose(z, np.conj(chosen[-1]), rtol=1e-9, atol=0) for z in chosen[:-1])
    ):
        chosen.pop()  # its conjugate fell outside: the pair goes together
    out = np.array(chosen, dtype=complex)
    # exact conjugates: the upper one's mirror for each pair
    upper = out[out.imag > 0]
    real = out[out.imag == 0]
    pairs = np.concatenate([[z, np.conj(z)] for z in upper]) if upper.size else np.zeros(0, complex)
    out = np.concatenate([pairs, real.astype(complex)])
    return out[np.lexsort((-out.imag, np.abs(out)))]


def lowest_modes(
    M: sps.spmatrix | sps.sparray | np.ndarray,
    C: sps.spmatrix | sps.sparray | np.ndarray,
    K: sps.spmatrix | sps.sparray | np.ndarray,
    count: int,
) -> LowestModes:
    """Return the ``count`` lowest undamped modes and the ``2 count`` slowest damped poles.

    Without damping (C = 0) the poles are exactly ±jω of the undamped modes.

    Examples
    --------
    >>> m = lowest_modes(np.eye(2), np.zeros((2, 2)), np.array([[2.0, -1], [-1, 2]]), 1)
    >>> m.omega.tolist(), m.poles.tolist()
    ([1.0], [1j, -1j])
    """
    Ms, Cs, Ks = _csc(M), _csc(C), _csc(K)
    damped = Cs.nnz > 0 and bool(np.abs(Cs.data).max(initial=0.0))
    omegas, poles, fill = [], [], 1.0
    for part in components(Ms, Cs, Ks):
        Mp, Cp, Kp = (X[part][:, part] for X in (Ms, Cs, Ks))
        w, f = _undamped(Mp, Kp, count)
        omegas.append(w)
        fill = max(fill, f)
        if damped:
            p, f = _damped(Mp, Cp, Kp, count)
            poles.append(p)
            fill = max(fill, f)
    omega = np.sort(np.concatenate(omegas))[:count]
    if not damped:
        pairs = [p for w in omega for p in ((1j * w, -1j * w) if w else (0j, 0j))]
        return LowestModes(omega, np.array(pairs, dtype=complex), fill)
    return LowestModes(omega, _nearest(np.concatenate(poles), 2 * count), fill)


def components(
    M: sps.spmatrix | sps.sparray, C: sps.spmatrix | sps.sparray, K: sps.spmatrix | sps.sparray
) -> list[np.ndarray]:
    """Return the coordinates of each connected part of the coupling graph of M, C, K.

    The modes of uncoupled parts are the union of each part's modes, so each
    part is solved alone (a network that falls apart into rings: many small
    problems, each with its repeated modes found whole).

    Examples
    --------
    >>> K = sps.csc_matrix(np.array([[2.0, 0, -1], [0, 1, 0], [-1, 0, 2]]))
    >>> [c.tolist() for c in components(sps.eye(3), sps.csc_matrix((3, 3)), K)]
    [[0, 2], [1]]
    """
    from scipy.sparse.csgraph import connected_components

    pattern = abs(sps.csr_matrix(M)) + abs(sps.csr_matrix(C)) + abs(sps.csr_matrix(K))
    count, labels = connected_components(pattern, directed=False)
    order = np.argsort(labels, kind="stable")
    cuts = np.flatnonzero(np.diff(labels[order])) + 1
    return list(np.split(order, cuts)) if count > 1 else [np.arange(M.shape[0])]


def static_solve(K: sps.spmatrix | sps.sparray | np.ndarray, b: np.ndarray) -> np.ndarray:
    """Return K^-1 b by a sparse LU (``inf`` entries when K is singular: a free mode).

    Examples
    --------
    >>> static_solve(np.array([[2.0, -1.0], [-1.0, 2.0]]), np.array([1.0, 0.0])).tolist()
    [0.6666666666666666, 0.3333333333333333]
    """
    try:
        return np.asarray(factor_fill(_csc(K))[0].solve(np.asarray(b, dtype=float)), dtype=float)
    except RuntimeError:  # "Factor is exactly singular"
        return np.full(len(b), np.inf)


def transfer_at(
    M: sps.spmatrix | sps.sparray | np.ndarray,
    C: sps.spmatrix | sps.sparray | np.ndarray,
    K: sps.spmatrix | sps.sparray | np.ndarray,
    b: tuple[np.ndarray, np.ndarray, np.ndarray],
    c: tuple[np.ndarray, np.ndarray, np.ndarray],
    d: tuple[float, float, float],
    omegas: np.ndarray,
) -> np.ndarray:
    r"""Return :math:`H(j\omega)` for input columns ``b`` = (B0, B1, B2) and output rows ``c`` = (cq, cv, ca).

    :math:`H(s) = (c_q + s c_v + s^2 c_a)^T Z(s)^{-1} (b_0 + s b_1 + s^2 b_2) + d_0 + s d_1 + s^2 d_2`,
    one sparse LU of Z(jω) per frequency; ``inf`` where Z(jω) is singular (an undamped pole).

    Examples
    --------
    >>> one, zero = np.ones(1), np.zeros(1)
    >>> H = transfer_at(np.eye(1), np.zeros((1, 1)), 4 * np.eye(1), (one, zero, zero),
    ...                 (one, zero, zero), (0.0, 0.0, 0.0), np.array([0.0, 1.0]))
    >>> H.real.tolist()
    [0.25, 0.3333333333333333]
    """
    Ms, Cs, Ks = (sps.csc_matrix(X, dtype=complex) for X in (M, C, K))
    out = np.empty(len(omegas), dtype=complex)
    for k, w in enumerate(np.asarray(omegas, dtype=float)):
        s = 1j * w
        Z = sps.csc_matrix(Ks + s * Cs + (s * s) * Ms)
        rhs = b[0] + s * b[1] + s * s * b[2]
        row = c[0] + s * c[1] + s * s * c[2]
        try:
            x = spla.splu(Z, permc_spec="MMD_AT_PLUS_A").solve(rhs.astype(complex))
        except RuntimeError:  # "Factor is exactly singular": an undamped pole at jω
            out[k] = complex(np.inf)
            continue
        out[k] = row @ x + d[0] + s * d[1] + s * s * d[2]
    return out
