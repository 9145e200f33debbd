r"""Array kernels for large chains: poles, zeros and DC gain of a path-shaped M, C, K.

A model whose coordinates form a path (each one coupled to at most two others,
a chain of masses, a train of inertias on shafts) has a tridiagonal dynamic
stiffness :math:`Z(s) = M s^2 + C s + K` once the coordinates are put in path
order. Its determinant and the logarithmic derivative :math:`f'(s)/f(s)` follow
from the three-term recurrence of its leading minors (the continuants,
:mod:`eomgen.numeric.kernels_pivots`) in :math:`O(n)` per point, without forming a
polynomial (whose coefficients lose every digit beyond a few dozen states). The
:math:`2n` roots of :math:`\det Z` are found by divide and conquer over the path
(:mod:`eomgen.numeric.kernels_aberth`): the roots of the two halves of a block
start the Ehrlich--Aberth iteration for the block (as for the tridiagonal
eigenvalue problems of Bini, Gemignani and Tisseur 2005 and Plestenjak 2006), a
few iterations a level whatever n, the points of a conjugate pair iterated as
one. The work is :math:`O(n^2)` flops with a small constant (the far parts of
the Aberth sums from expansions, :mod:`eomgen.numeric.kernels_repulsion`) and
the memory :math:`O(n)`, instead of the :math:`O(n^3)` time and several dense
:math:`2n \times 2n` complex matrices of a dense eigenvalue solver.

The zeros of a coordinate output :math:`y = q_j` (or its velocity, or
acceleration) for a force at :math:`q_i` come from the same formula for the
entries of a tridiagonal inverse: :math:`(Z^{-1})_{ji}` is
:math:`\pm\prod z_{k,k\pm1}\,\theta_{a-1}\varphi_{b+1}/\det Z` with
:math:`a = \min(i,j)`, :math:`b = \max(i,j)`, :math:`\theta` the leading and
:math:`\varphi` the trailing principal minors, so the zeros are the roots of
two shorter path determinants and of the coupling terms between ``a`` and ``b``.
The blocks of those shorter paths are mostly blocks of the whole path: the kernel
keeps the last path's block roots (keyed by its coefficients), so that
:func:`path_transfer` after :func:`path_poles` of the same model computes only
the blocks that differ.

These functions take and return numpy arrays only (no eomgen types); a
function returns ``None`` when its structure does not apply (the caller then
takes the dense route) or when the iteration did not converge.

Examples
--------
>>> M, K = np.diag([1.0, 1.0]), np.array([[2.0, -1.0], [-1.0, 1.0]])
>>> C = 0.1 * K
>>> order = path_order(M, C, K)
>>> order.tolist()
[0, 1]
>>> p = path_poles(M, C, K, order)
>>> bool(np.allclose(np.sort_complex(p), np.sort_complex(np.linalg.eigvals(
...     np.block([[np.zeros((2, 2)), np.eye(2)], [-K, -C]])))))
True
"""

from __future__ import annotations

import hashlib
import threading
from dataclasses import dataclass

import numpy as np

from eomgen.numeric.kernels_aberth import Tree

__all__ = [
    "CANCEL",
    "PathTransfer",
    "cancel_common",
    "conjugate_pairs",
    "path_order",
    "path_poles",
    "path_transfer",
]

_EPS = float(np.finfo(float).eps)
_LAST: list[tuple[bytes, Tree]] = []
_LOCK = threading.Lock()
#: A zero and a pole closer than this (relative) cancel: an uncontrollable or unobservable mode.
CANCEL = 1e-10


def path_order(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> np.ndarray | None:
    """Return an ordering of the coordinates that makes M, C, K tridiagonal, or None.

    Applies when M is diagonal with positive entries, K is nonsingular on the
    path (checked by the caller's solve), and the couplings of C and K form one
    connected path (a chain); a model with a single coordinate is a path.

    Examples
    --------
    >>> K = np.array([[1.0, 0, -1], [0, 2, -1], [-1, -1, 2]])  # 0 - 2 - 1
    >>> path_order(np.eye(3), np.zeros((3, 3)), K).tolist()
    [0, 2, 1]
    >>> path_order(np.eye(3), np.zeros((3, 3)), np.ones((3, 3))) is None  # a triangle
    True
    """
    M, C, K = (np.asarray(X, dtype=float) for X in (M, C, K))
    n = M.shape[0]
    if n == 0 or not (np.isfinite(M).all() and np.isfinite(C).all() and np.isfinite(K).all()):
        return None
    d = np.diag(M)
    if (d <= 0).any() or np.count_nonzero(M) != n:
        return None
    link = (C != 0) | (K != 0) | (C.T != 0) | (K.T != 0)
    np.fill_diagonal(link, False)
    rows, cols = np.nonzero(link)
    degree = np.bincount(rows, minlength=n)
    if n == 1:
        return np.zeros(1, dtype=int)
    if (degree > 2).any() or (degree == 0).any() or rows.size != 2 * (n - 1):
        return None
    ends = np.flatnonzero(degree == 1)
    if ends.size != 2:
        return None
    neighbours: list[list[int]] = [[] for _ in range(n)]
    for i, j in zip(rows.tolist(), cols.tolist(), strict=True):
        neighbours[i].append(j)
    order, previous, here = [int(ends[0])], -1, int(ends[0])
    while len(order) < n:
        step = [j for j in neighbours[here] if j != previous]
        if not step:
            return None
        previous, here = here, step[0]
        order.append(here)
    return np.array(order) if len(set(order)) == n else None


def _bands(
    M: np.ndarray, C: np.ndarray, K: np.ndarray, order: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Coefficients (s^2, s, 1) of the diagonal, upper and lower bands of Z in path order."""
    here, after = order[:-1], order[1:]
    diag = np.stack([X[order, order] for X in (M, C, K)], axis=1).astype(float)
    up = np.stack([X[here, after] for X in (M, C, K)], axis=1).astype(float)
    low = np.stack([X[after, here] for X in (M, C, K)], axis=1).astype(float)
    return diag, up.reshape(-1, 3), low.reshape(-1, 3)


def conjugate_pairs(z: np.ndarray) -> np.ndarray | None:
    """Real roots made real and complex ones exact conjugate pairs; None if they do not pair.

    Each root in the upper half-plane is paired with the nearest unpaired mirrored
    root of the lower one and both become the mean's conjugates. Where a cluster
    of near-multiple roots (a periodic chain's, 10^-14 apart, each known only to
    about 10^-6: their conditioning) cannot be paired one to one, the upper
    half-plane's roots are taken with their conjugates.

    Examples
    --------
    >>> conjugate_pairs(np.array([-1 + 2j, -1 - 2.0000000001j, -3 + 1e-14j])).tolist()
    [(-3+0j), (-1+2.00000000005j), (-1-2.00000000005j)]
    """
    size = np.abs(z)
    real = np.abs(z.imag) <= 1e-10 * size
    upper, lower = z[~real & (z.imag > 0)], z[~real & (z.imag < 0)]
    if upper.size != lower.size:
        return None
    lower = np.conj(lower)
    if upper.size:  # each root's partner: the nearest mirrored root not yet taken
        from scipy.spatial import cKDTree

        k = min(8, lower.size)  # a near-double root (10^-14 apart) has two candidates
        gap, near = cKDTree(np.column_stack([lower.real, lower.imag])).query(
            np.column_stack([upper.real, upper.imag]), k=k
        )
        gap, near = gap.reshape(upper.size, k), near.reshape(upper.size, k)
        tol = 1e-6 * max(1.0, float(size.max()))
        taken = np.zeros(lower.size, dtype=bool)
        match = np.empty(upper.size, dtype=int)
        for i in np.argsort(gap[:, 0]):
            free = [j for g, j in zip(gap[i], near[i], strict=True) if g <= tol and not taken[j]]
            if not free:  # a cluster of near-multiple roots, as accurate as its conditioning
                return np.concatenate([z[real].real.astype(complex), upper, np.conj(upper)])
            match[i] = free[0]
            taken[free[0]] = True
        lower = lower[match]
    mid = (upper + lower) / 2
    return np.concatenate([z[real].real.astype(complex), mid, np.conj(mid)])


def _stiff(diag: np.ndarray, up: np.ndarray, low: np.ndarray) -> bool:
    """Whether K is safely nonsingular: its pivots (the recurrence at s = 0) stay off round-off."""
    k, e = diag[:, 2], up[:, 2] * low[:, 2]
    size = float(np.abs(k).max(initial=0.0)) + float(np.sqrt(np.abs(e)).max(initial=0.0))
    r = k[0] if k.size else 1.0
    small = abs(r) <= 1e3 * k.size * _EPS * size
    for kk in range(1, k.size):
        if r == 0:
            return False
        r = k[kk] - e[kk - 1] / r
        small = small or abs(r) <= 1e3 * k.size * _EPS * size
    return not small


def _tree(diag: np.ndarray, up: np.ndarray, low: np.ndarray) -> Tree:
    """The block tree of this path: the last one again when the bands are the same.

    :func:`path_poles` and then :func:`path_transfer` of the same model share the
    roots of the blocks that the whole path and its head and tail have in common.
    """
    key = hashlib.blake2b(
        b"".join(x.tobytes() for x in (diag, up, low)) + bytes(diag.shape[0])
    ).digest()
    with _LOCK:
        if _LAST and _LAST[0][0] == key:
            return _LAST[0][1]
        tree = Tree(diag, up, low)
        _LAST[:] = [(key, tree)]
        return tree


def _det_roots(
    diag: np.ndarray, up: np.ndarray, low: np.ndarray, a: int, b: int
) -> np.ndarray | None:
    """The roots of det Z over the rows a .. b-1 of the path, exact conjugate pairs; None: not found."""
    if b <= a:
        return np.zeros(0, complex)
    if not _stiff(
        diag[a:b], up[a : b - 1], low[a : b - 1]
    ):  # roots at (or within round-off of) s = 0
        return None
    z = _tree(diag, up, low).roots(a, b)
    if z is None or not np.isfinite(z).all():
        return None
    z = conjugate_pairs(z)
    if z is None:
        return None
    # a real part below round-off of the root is none (an undamped mode), as in numeric.roundoff
    return np.where(np.abs(z.real) <= 2 * _EPS * np.abs(z), 0.0 + 1j * z.imag, z)


def _sorted(z: np.ndarray) -> np.ndarray:
    return z[np.lexsort((-z.imag, -z.real))]


def path_poles(M: np.ndarray, C: np.ndarray, K: np.ndarray, order: np.ndarray) -> np.ndarray | None:
    """Return the 2n roots of det(M s^2 + C s + K) of a path-ordered model (None: not converged).

    Parameters
    ----------
    M, C, K : ndarray
        The bound mass, damping and stiffness matrices (n x n).
    order : ndarray
        A path ordering from :func:`path_order`.

    Returns
    -------
    ndarray or None
        Complex roots, slowest first (as :func:`eomgen.numeric.poles`), conjugate
        pairs exact conjugates, real roots exactly real.

    Examples
    --------
    >>> p = path_poles(np.eye(1), np.eye(1) * 2.0, np.eye(1) * 101.0, np.zeros(1, int))
    >>> p.tolist()  # s^2 + 2 s + 101
    [(-1+10j), (-1-10j)]
    """
    diag, up, low = _bands(M, C, K, order)
    z = _det_roots(diag, up, low, 0, diag.shape[0])
    return None if z is None else _sorted(z)


@dataclass(frozen=True, slots=True)
class PathTransfer:
    r"""Zeros, poles, gain and DC gain of one coordinate output for one force on a path model.

    :math:`H(s) = k \prod (s - z_i) / \prod (s - p_i)`, common roots cancelled.
    """

    zeros: np.ndarray
    poles: np.ndarray
    gain: float
    dc_gain: float


def cancel_common(
    zeros: np.ndarray, poles: np.ndarray, tol: float = CANCEL
) -> tuple[np.ndarray, np.ndarray]:
    """Remove the pairs of a zero and a pole closer than ``tol`` times their size.

    Examples
    --------
    >>> z, p = cancel_common(np.array([-1.0 + 0j, -3.0]), np.array([-1.0 + 0j, -2.0]))
    >>> z.tolist(), p.tolist()
    ([(-3+0j)], [(-2+0j)])
    """
    keep_z = np.ones(zeros.size, dtype=bool)
    keep_p = np.ones(poles.size, dtype=bool)
    for i, zi in enumerate(zeros.tolist()):
        if not poles.size:
            break
        dist = np.abs(poles - zi)
        dist[~keep_p] = np.inf
        j = int(dist.argmin())
        if dist[j] <= tol * max(1.0, abs(zi)):
            keep_z[i], keep_p[j] = False, False
    return zeros[keep_z], poles[keep_p]


def _solve(
    diag: np.ndarray, up: np.ndarray, low: np.ndarray, s: complex, b: np.ndarray
) -> np.ndarray:
    from scipy.linalg import solve_banded

    n = diag.shape[0]

    def poly(c: np.ndarray) -> np.ndarray:
        return np.asarray((c[:, 0] * s + c[:, 1]) * s + c[:, 2])

    ab = np.zeros((3, n), dtype=complex if isinstance(s, complex) else float)
    ab[1] = poly(diag)
    if n > 1:
        ab[0, 1:] = poly(up)
        ab[2, :-1] = poly(low)
    return solve_banded((1, 1), ab, b)


def path_transfer(
    M: np.ndarray,
    C: np.ndarray,
    K: np.ndarray,
    order: np.ndarray,
    force: int,
    output: int,
    derivative: int = 0,
    poles: np.ndarray | None = None,
) -> PathTransfer | None:
    """Return the transfer function of coordinate ``output`` (or its derivative) to a force at ``force``.

    Parameters
    ----------
    M, C, K : ndarray
        The bound matrices; K must be nonsingular (the DC gain is a solve with it).
    order : ndarray
        A path ordering from :func:`path_order`.
    force, output : int
        Coordinate indices (in the model's own order) of the force and of the output.
    derivative : int, optional
        0 for the position, 1 for the velocity, 2 for the acceleration.
    poles : ndarray, optional
        The roots of det Z when already known (from :func:`path_poles`).

    Returns
    -------
    PathTransfer or None
        None when an iteration did not converge or K is singular.

    Examples
    --------
    >>> H = path_transfer(np.eye(1), np.eye(1) * 2.0, np.eye(1) * 101.0, np.zeros(1, int), 0, 0)
    >>> H.zeros.tolist(), H.gain, round(H.dc_gain * 101, 12)
    ([], 1.0, 1.0)
    """
    diag, up, low = _bands(M, C, K, order)
    n = diag.shape[0]
    where = np.empty(n, dtype=int)
    where[order] = np.arange(n)
    i, j = int(where[force]), int(where[output])
    a, b = min(i, j), max(i, j)
    if poles is None:
        poles = _det_roots(diag, up, low, 0, n)
        if poles is None:
            return None
    head = _det_roots(diag, up, low, 0, a)
    tail = _det_roots(diag, up, low, b + 1, n)
    if head is None or tail is None:
        return None
    links = up[a:b] if j <= i else low[a:b]
    coupling = [np.roots(np.trim_zeros(c, "f")) for c in links]
    zeros = np.concatenate(
        [head, tail, *[r.astype(complex) for r in coupling], np.zeros(derivative, complex)]
    )
    zeros, kept = cancel_common(zeros, np.asarray(poles, dtype=complex))
    unit = np.zeros(n)
    unit[i] = 1.0
    try:
        static = _solve(diag, up, low, 0.0, unit)[j] if derivative == 0 else 0.0
    except (np.linalg.LinAlgError, ValueError):
        return None
    # the leading coefficient: (-1)^(b-a) times the couplings' over the masses' from a to b
    lead = [float(np.trim_zeros(c, "f")[0]) for c in links]
    with np.errstate(over="ignore", under="ignore"):
        gain = float((-1) ** (b - a) * np.prod(lead) / np.prod(diag[a : b + 1, 0]))
    if not np.isfinite(static):
        return None
    return PathTransfer(_sorted(zeros), _sorted(kept), gain, float(np.real(static)))
