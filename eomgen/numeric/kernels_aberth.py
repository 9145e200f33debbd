r"""Roots of path determinants: divide and conquer over the path, Ehrlich--Aberth at each merge.

The :math:`2(b-a)` roots of :math:`f = \det Z_{a..b-1}(s)` (a block of a path-ordered
:math:`Z(s) = M s^2 + C s + K`, M diagonal and positive) are found bottom-up
over a tree of blocks. A block of at most :data:`LEAF` rows takes the eigenvalues
of its companion matrix (dense, batched); a longer one is cut in two and its roots
are found by the Ehrlich--Aberth iteration started from the roots of its halves,
as for the tridiagonal eigenvalue problems of Bini, Gemignani and Tisseur (2005)
and of Plestenjak (2006). The halves' roots are good starts exactly where a
starting guess is hard: a mode localized away from the cut (the near-multiple
roots of a periodic chain, copies of one mode in each period, 10^-14 apart) is
already a root of a half to round-off, and a mode spread over the path moves by
about its spacing. All blocks of one level go through the iteration together
(:func:`eomgen.numeric.kernels_pivots.log_derivative` takes all their points in
one vectorized pass per row).

The cut of a block ``a .. b-1`` is where the highest bit of ``a`` and ``b - 1``
differs, so that blocks are aligned to powers of two: the blocks of the whole
path and those of a head ``0 .. j`` or a tail ``j .. n-1`` (the zeros of a
transfer function) are mostly the same, and a :class:`Tree` computes each once.

The coefficients are real, so the roots come in conjugate pairs: a point in the
upper half-plane stands for itself and its mirror image (both are in the
repulsion sums, one is evaluated), a real point for itself. A block whose points
do not converge that way (two real roots that should become a complex pair)
is iterated again with every point on its own.

Examples
--------
>>> diag = np.array([[1.0, 0.2, 2.0], [1.0, 0.1, 1.0]])
>>> up = low = np.array([[0.0, -0.1, -1.0]])
>>> z = Tree(diag, up, low).roots(0, 2)
>>> Z = lambda s: np.array([[s * s + 0.2 * s + 2, -0.1 * s - 1], [-0.1 * s - 1, s * s + 0.1 * s + 1]])
>>> bool(max(abs(np.linalg.det(Z(s))) for s in z) < 1e-12)
True
"""

from __future__ import annotations

import numpy as np

from eomgen.numeric.kernels_pivots import Blocks, log_derivative
from eomgen.numeric.kernels_repulsion import repulsion

__all__ = ["LEAF", "Tree", "cut"]

#: Blocks of at most this many rows take the dense eigenvalues of their companion matrix.
LEAF = 32
_EPS = float(np.finfo(float).eps)
#: Iterations of a level with mirror images before its unfinished blocks go without them.
_MIRRORED = 40
_MAX_ITERATIONS = 300
#: Iterations of a block after which a stalled step of 10^-8 (relative) is round-off.
_PATIENCE = 25
#: Rounds of the check for two points on one root.
_CHECKS = 3
#: A far point for the empty slots of a block: it adds nothing to the repulsion sums.
_FAR = 1e300


def cut(a: int, b: int) -> int:
    """Where the block ``a .. b-1`` is cut in two: the highest bit in which a and b - 1 differ.

    Examples
    --------
    >>> cut(0, 2000), cut(1001, 2000), cut(1024, 2000)
    (1024, 1024, 1536)
    """
    h = (a ^ (b - 1)).bit_length() - 1
    return ((b - 1) >> h) << h


class Tree:
    """The roots of the blocks of one path, each block computed once.

    Parameters
    ----------
    diag, up, low : ndarray
        The (s^2, s, 1) coefficients of the diagonal (n, 3) and of the upper and
        lower bands (n - 1, 3) of Z(s) in path order; the s^2 coefficients of the
        diagonal positive, of the bands zero.

    Examples
    --------
    >>> t = Tree(np.array([[1.0, 2.0, 101.0]]), np.zeros((0, 3)), np.zeros((0, 3)))
    >>> np.sort_complex(t.roots(0, 1)).tolist()  # s^2 + 2 s + 101
    [(-1-10j), (-1+10j)]
    """

    def __init__(self, diag: np.ndarray, up: np.ndarray, low: np.ndarray) -> None:
        self.diag, self.up, self.low = diag, up, low
        #: block (a, b) -> (points, mirrored): a mirrored point stands for itself and its conjugate
        self.known: dict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = {}
        self.failed = False

    def roots(self, a: int, b: int) -> np.ndarray | None:
        """The 2(b - a) roots of det Z over rows a .. b-1; None when the iteration did not converge.

        Examples
        --------
        >>> d = np.array([[1.0, 0.0, 1.0]] * 40)
        >>> u = np.array([[0.0, 0.0, 0.5]] * 39)
        >>> z = Tree(d, u, u).roots(0, 40)  # s^2 + 1 + cos(pi j / 41): 1 - cos ... 1 + cos
        >>> w = 1 + np.cos(np.pi * np.arange(1, 41) / 41)
        >>> bool(np.allclose(np.sort(np.abs(z.imag))[::2], np.sqrt(np.sort(w))))
        True
        """
        if b <= a:
            return np.zeros(0, complex)
        self._solve([(a, b)])
        if (a, b) not in self.known:
            return None
        z, mirrored = self.known[(a, b)]
        return np.concatenate([z, np.conj(z[mirrored])])

    def _solve(self, spans: list[tuple[int, int]]) -> None:
        """Compute the roots of ``spans`` and of the blocks below them, level by level."""
        need: dict[tuple[int, int], tuple[tuple[int, int], ...]] = {}
        todo = list(spans)
        while todo:
            a, b = todo.pop()
            if (a, b) in self.known or (a, b) in need:
                continue
            if b - a <= LEAF:
                need[(a, b)] = ()
            else:
                m = cut(a, b)
                need[(a, b)] = ((a, m), (m, b))
                todo += [(a, m), (m, b)]
        leaves = [s for s, kids in need.items() if not kids]
        self._leaves(leaves)
        pending = {s: kids for s, kids in need.items() if kids}
        while pending and not self.failed:
            ready = [s for s, kids in pending.items() if all(k in self.known for k in kids)]
            self._merge(ready, [pending.pop(s) for s in ready])

    def _leaves(self, spans: list[tuple[int, int]]) -> None:
        """Dense eigenvalues of the companion matrices, batched by size."""
        by_size: dict[int, list[tuple[int, int]]] = {}
        for a, b in spans:
            by_size.setdefault(b - a, []).append((a, b))
        for size, group in by_size.items():
            A = np.zeros((len(group), 2 * size, 2 * size))
            idx = np.arange(size)
            A[:, idx, size + idx] = 1.0
            for g, (a, b) in enumerate(group):
                m = self.diag[a:b, 0]
                for col, band in ((0, 2), (size, 1)):  # -M^-1 K, -M^-1 C
                    A[g, size + idx, col + idx] = -self.diag[a:b, band] / m
                    A[g, size + idx[:-1], col + idx[1:]] = -self.up[a : b - 1, band] / m[:-1]
                    A[g, size + idx[1:], col + idx[:-1]] = -self.low[a : b - 1, band] / m[1:]
            w = np.linalg.eigvals(A)  # a real matrix: pairs are exact conjugates
            starts = [
                (w[g][w[g].imag >= 0], w[g][w[g].imag >= 0].imag > 0) for g in range(len(group))
            ]
            # polished by the iteration: the companion matrix's eigenvalues are accurate
            # relative to its norm, a slow root relative to itself only after this
            found = _aberth(Blocks.of(self.diag, self.up, self.low, group), starts)
            if found is None:
                self.failed = True
                return
            for span, result in zip(group, found, strict=True):
                self.known[span] = result

    def _merge(self, spans: list[tuple[int, int]], kids: list[tuple[tuple[int, int], ...]]) -> None:
        """Ehrlich--Aberth for the blocks ``spans`` together, from their halves' roots."""
        starts = [
            (
                np.concatenate([self.known[k][0] for k in pair]),
                np.concatenate([self.known[k][1] for k in pair]),
            )
            for pair in kids
        ]
        found = _aberth(Blocks.of(self.diag, self.up, self.low, spans), starts)
        if found is None:
            self.failed = True
            return
        for span, result in zip(spans, found, strict=True):
            self.known[span] = result


def _pack(
    starts: list[tuple[np.ndarray, np.ndarray]], width: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(blocks, width) arrays of the points, their mirror flags and the used slots."""
    z = np.full((len(starts), width), _FAR, dtype=complex)
    mirrored = np.zeros(z.shape, dtype=bool)
    used = np.zeros(z.shape, dtype=bool)
    for i, (p, m) in enumerate(starts):
        z[i, : p.size], mirrored[i, : p.size], used[i, : p.size] = _apart(p), m, True
    return z, mirrored, used


def _apart(p: np.ndarray) -> np.ndarray:
    """The points with exact repeats moved apart by a few units in the 12th digit.

    Two halves can share a root to the last bit (a mode localized in identical
    stretches of a periodic path); the repulsion sum needs distinct points.
    """
    order = np.lexsort((p.imag, p.real))
    q = p[order]
    repeat = np.flatnonzero(q[1:] == q[:-1]) + 1
    if not repeat.size:
        return p
    out = p.copy()
    spread = 1e-12 * np.exp(1j * np.arange(1, repeat.size + 1))  # distinct directions
    out[order[repeat]] = q[repeat] * (1 + spread)
    return out


def _aberth(
    blocks: Blocks, starts: list[tuple[np.ndarray, np.ndarray]]
) -> list[tuple[np.ndarray, np.ndarray]] | None:
    """Ehrlich--Aberth for each block from its starting points; None if one did not converge."""
    width = max(p.size for p, _ in starts)
    z, mirrored, used = _pack(starts, width)
    active = used.copy()
    last = np.full(z.shape, np.inf)
    since = np.zeros(len(starts), dtype=int)  # iterations of each block since its last reset
    size_scale = np.maximum(1.0, np.abs(np.where(used, z, 0)).max(axis=1))
    checks = 0
    with np.errstate(all="ignore"):
        for _ in range(_MAX_ITERATIONS):
            rows, cols = np.nonzero(active)
            if not rows.size:
                checks += 1
                if checks > _CHECKS or not _part_doubles(blocks, z, mirrored, used, active, last):
                    break
                rows, cols = np.nonzero(active)
            nodes, first, slot = np.unique(rows, return_index=True, return_inverse=True)
            rank = np.arange(rows.size) - first[slot]
            packed = np.zeros((nodes.size, int(rank.max()) + 1), dtype=complex)
            packed[slot, rank] = z[rows, cols]
            newton = 1.0 / log_derivative(blocks.take(nodes), packed)[slot, rank]
            repel = repulsion(z, mirrored, used, rows, cols)
            pull = newton * repel
            step = newton / (1.0 - pull)
            # on another point at a root: two points at a multiple root (Aberth puts the
            # second there); on another point elsewhere (two halves share a root that the
            # whole has not): the Aberth step is their tiny distance, and they would part
            # only by doubling it at each step; the Newton step parts them at once, in
            # directions of their own
            onto = ~np.isfinite(repel) & (newton == 0)
            step[onto] = 0.0
            crowded = (
                ~onto & ~(np.abs(pull) <= 1e3) & (np.abs(newton) > 1e-7 * np.abs(z[rows, cols]))
            )
            step[crowded] = newton[crowded] * np.exp(2.4j * (cols[crowded] + 1.0))
            bad = ~np.isfinite(step)
            # on a pivot's zero: nudge it, each point in its own direction
            step[bad] = 1e-8 * size_scale[rows[bad]] * np.exp(1j * (cols[bad] + 1.0))
            here = z[rows, cols] - step
            real = ~mirrored[rows, cols] & (z[rows, cols].imag == 0)
            here[real] = here[real].real  # a real point of a real function stays real
            size = np.abs(step)
            small = size <= 4 * _EPS * np.abs(here) + 1e-300
            z[rows, cols] = here
            # round-off reached: the step no longer shrinks once it is tiny (a little less
            # tiny after many steps: an ill-conditioned root)
            loose = np.where(since[rows] > _PATIENCE, 1e-8, 1e-10)
            stalled = (size >= last[rows, cols]) & (size <= loose * np.abs(here))
            # cubic convergence seen (small steps falling by 10^3 or more): the next step,
            # about size^4 / last^3, would be below round-off; stop without evaluating it
            before = last[rows, cols]
            cubic = (size <= 1e-3 * before) & (size**4 <= _EPS * np.abs(here) * before**3)
            cubic &= (before <= 1e-4 * np.abs(here)) & (size <= 1e-7 * np.abs(here))
            done = ((small | stalled | cubic) & ~bad & ~crowded) | onto
            last[rows, cols] = np.where(bad, np.inf, size)
            active[rows[done], cols[done]] = False
            since += 1
            late = np.flatnonzero(active.any(axis=1) & (since > _MIRRORED))
            for i in late.tolist():
                if not mirrored[i].any():
                    if since[i] > _MAX_ITERATIONS // 2:
                        return None
                    continue
                z, mirrored, used, active, last = _unmirror(i, z, mirrored, used, active, last)
                since[i] = 0
        if active.any():
            return None
    return [(z[i, used[i]], mirrored[i, used[i]]) for i in range(len(starts))]


def _part_doubles(
    blocks: Blocks,
    z: np.ndarray,
    mirrored: np.ndarray,
    used: np.ndarray,
    active: np.ndarray,
    last: np.ndarray,
) -> bool:
    """Two converged points within 10^-9 of each other: one root twice, or a double root?

    At a point x a little away from the pair's centre c, (x - c) times f'/f minus
    the other points' terms is the number of roots there: about 2 for a double root,
    about 1 when the two points sit on one simple root (a neighbour then lacks its
    point: in a cluster of near roots two points can settle together). Such a pair
    is parted (the second point moved by half the distance to the nearest other
    point) and iterated again. Returns whether any pair was parted.
    """
    from scipy.spatial import cKDTree

    found: list[tuple[int, int, int]] = []
    for i in range(z.shape[0]):
        slots = np.flatnonzero(used[i])
        if slots.size < 2:
            continue
        p = z[i, slots]
        tree = cKDTree(np.column_stack([p.real, p.imag]))
        tol = 1e-9 * float(np.abs(p).max())
        found += [(i, int(slots[j]), int(slots[k])) for j, k in sorted(tree.query_pairs(tol))]
    if not found:
        return False
    rows = np.array([f[0] for f in found])
    one, two = np.array([f[1] for f in found]), np.array([f[2] for f in found])
    c = (z[rows, one] + z[rows, two]) / 2
    rho = np.maximum(100 * np.abs(z[rows, one] - z[rows, two]), 1e-11 * np.abs(c))
    x = c + rho * np.exp(0.7j)
    nodes, first, slot = np.unique(rows, return_index=True, return_inverse=True)
    rank = np.arange(rows.size) - first[slot]  # rows ascend: the pairs of a block are together
    packed = np.zeros((nodes.size, int(rank.max()) + 1), dtype=complex)
    packed[slot, rank] = x
    ld = log_derivative(blocks.take(nodes), packed)[slot, rank]
    parted = False
    for i in np.unique(rows).tolist():
        w = z[i, used[i]]
        w = np.concatenate([w, np.conj(w[mirrored[i, used[i]]])])
        tree = cKDTree(np.column_stack([w.real, w.imag]))
        for q in np.flatnonzero(rows == i).tolist():
            j, k = int(one[q]), int(two[q])
            # the points within 10^5 rho: a farther one adds under 10^-5 to the count
            near = w[tree.query_ball_point([x[q].real, x[q].imag], 1e5 * rho[q])]
            others = (1.0 / (x[q] - near)).sum() - 1.0 / (x[q] - z[i, j]) - 1.0 / (x[q] - z[i, k])
            count = ((x[q] - c[q]) * (ld[q] - others)).real
            if not count < 1.5:  # about 2: a double root (NaN: no verdict), leave it
                continue
            dist, _ = tree.query([c[q].real, c[q].imag], k=min(w.size, 8))
            dist = np.atleast_1d(dist)
            beyond = dist[np.isfinite(dist) & (dist > rho[q])]
            reach = 0.5 * float(beyond[0]) if beyond.size else float(rho[q])
            z[i, k] = c[q] + reach * np.exp(2.4j * (k + 1.0))
            active[i, j] = active[i, k] = True
            last[i, j] = last[i, k] = np.inf
            parted = True
    return parted


def _unmirror(
    i: int,
    z: np.ndarray,
    mirrored: np.ndarray,
    used: np.ndarray,
    active: np.ndarray,
    last: np.ndarray,
) -> tuple[np.ndarray, ...]:
    """Block ``i`` with each mirrored point and its image as two points.

    The converged ones stay where they are (a root's conjugate is a root); the
    others move slightly apart, so that a point and its image no longer move alike.
    """
    p = z[i, used[i]]
    m = mirrored[i, used[i]]
    a = active[i, used[i]]
    both = np.concatenate([p, np.conj(p[m])])
    moving = np.concatenate([a, a[m]])
    rng = np.random.default_rng(both.size)  # reproducible
    kick = rng.standard_normal(both.size) + 1j * rng.standard_normal(both.size)
    both = np.where(moving, both * (1 + 1e-6 * kick), both)
    width = max(z.shape[1], both.size)
    if width > z.shape[1]:
        grow = width - z.shape[1]
        z = np.pad(z, ((0, 0), (0, grow)), constant_values=_FAR)
        mirrored, used, active = (np.pad(x, ((0, 0), (0, grow))) for x in (mirrored, used, active))
        last = np.pad(last, ((0, 0), (0, grow)), constant_values=np.inf)
    z[i], mirrored[i], used[i], active[i], last[i] = _FAR, False, False, False, np.inf
    z[i, : both.size], used[i, : both.size], active[i, : both.size] = both, True, moving
    return z, mirrored, used, active, last
