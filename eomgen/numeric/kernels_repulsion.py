r"""The repulsion sums of the Ehrlich--Aberth iteration: :math:`\sum_{j \ne i} 1/(x_i - w_j)`.

Each active point :math:`x_i` of a block needs the sum over the block's other
points, the mirror images of its mirrored points included (a mirrored point
:math:`w = u + iv` stands for :math:`w` and :math:`\bar w`; the pair adds
:math:`2(x - u)/((x - u)^2 + v^2)`, one division).

A small block sums directly, all its active points at once. A large one (at least
:data:`FAR_FIELD` points) sums directly only over the sources near a point and
takes the far ones from multipole expansions: the sources, sorted by their
imaginary part, fall into boxes of :data:`BOX`; a box of center c and radius ρ
whose distance from x is over 2.5 ρ adds :math:`\sum_k m_k/(x - c)^{k+1}`, with
the moments :math:`m_k = \sum (w - c)^k`, to about :math:`0.4^{P}` of its size.
That is :math:`O(n/B \cdot P + B)` work per point instead of :math:`O(n)`.
The iteration's fixed points do not depend on these sums (its step is zero
where f is, whatever they are): an approximate sum changes how fast it gets
there, not where. The expansions are accurate to about 10^-4 of the sum; the
near sources, which keep two points from converging to one root, are exact.

Examples
--------
>>> z = np.array([[1.0 + 1.0j, 2.0 + 0.0j, 5.0 + 0.0j]])
>>> mirrored = np.array([[True, False, False]])
>>> used = np.ones((1, 3), dtype=bool)
>>> s = repulsion(z, mirrored, used, np.array([0]), np.array([1]))  # at x = 2
>>> bool(np.isclose(s[0], 1 / (1 - 1j) + 1 / (1 + 1j) + 1 / (2 - 5)))
True
"""

from __future__ import annotations

import numpy as np

__all__ = ["BOX", "FAR_FIELD", "repulsion"]

#: Blocks with at least this many points take the far sources from expansions.
FAR_FIELD = 384
#: Sources per box of the expansions.
BOX = 48
#: Terms of each box's expansion.
_TERMS = 10
#: A far point for the empty slots: its terms vanish and their squares stay finite.
_APART = 1e150
#: Pairs (point, source) formed together (memory per chunk).
_PAIRS = 1 << 20


def repulsion(
    z: np.ndarray, mirrored: np.ndarray, used: np.ndarray, rows: np.ndarray, cols: np.ndarray
) -> np.ndarray:
    """Sum of 1/(x - w) over the other points w of the block of each point x = z[rows, cols].

    Parameters
    ----------
    z : ndarray of complex, shape (blocks, slots)
        The points of each block.
    mirrored : ndarray of bool
        Which points also stand for their conjugate (an image in every sum, their own too).
    used : ndarray of bool
        Which slots hold a point.
    rows, cols : ndarray of int
        The points whose sums are wanted.

    Returns
    -------
    ndarray of complex
        One sum per point (``inf`` where another point is at the same place).

    Examples
    --------
    >>> z = np.array([[1j, 3j]])
    >>> both = np.ones((1, 2), dtype=bool)
    >>> s = repulsion(z, both, both, np.array([0, 0]), np.array([0, 1]))
    >>> bool(np.isclose(s[0], 1 / (1j - 3j) + 1 / (1j + 3j) + 1 / (2j)))  # its own image too
    True
    """
    out = np.empty(rows.size, dtype=complex)
    count = used.sum(axis=1)
    large = count[rows] >= FAR_FIELD
    if (~large).any():
        out[~large] = _direct(z, mirrored, used, rows[~large], cols[~large])
    for i in np.unique(rows[large]).tolist():
        here = np.flatnonzero(rows == i)
        out[here] = _expanded(z[i], mirrored[i], used[i], cols[here])
    return out


def _direct(
    z: np.ndarray, mirrored: np.ndarray, used: np.ndarray, rows: np.ndarray, cols: np.ndarray
) -> np.ndarray:
    """The sums, every source directly (mirrored pairs by the one-division formula)."""
    pair = used & mirrored
    u = np.where(pair, z.real, _APART)
    v2 = np.where(pair, z.imag**2, 0.0)
    single = used & ~mirrored
    plain = np.where(single, z, _APART) if single[np.unique(rows)].any() else None
    one = bool((rows == rows[0]).all()) if rows.size else True  # one block: no gather
    out = np.empty(rows.size, dtype=complex)
    step = max(1, _PAIRS // z.shape[1])
    for s0 in range(0, rows.size, step):
        r, c = rows[s0 : s0 + step], cols[s0 : s0 + step]
        x = z[r, c]
        pick = r[:1] if one else r
        d = x[:, None] - u[pick]
        d[np.arange(r.size), c] = _APART  # not itself (its own image: below)
        q = d * d
        q += v2[pick]
        np.divide(d, q, out=q)
        total = 2 * q.sum(axis=1)
        if plain is not None:
            w = x[:, None] - plain[pick]
            w[np.arange(r.size), c] = _APART
            total += (1.0 / w).sum(axis=1)
        own = mirrored[r, c]
        total[own] += 1.0 / (2j * x[own].imag)
        out[s0 : s0 + step] = total
    return out


def _expanded(
    z: np.ndarray, mirrored: np.ndarray, used: np.ndarray, cols: np.ndarray
) -> np.ndarray:
    """The sums for the points ``cols`` of one block: near sources directly, far boxes expanded."""
    slots = np.flatnonzero(used)
    images = slots[mirrored[slots]]
    w = np.concatenate([z[slots], np.conj(z[images])])
    where = np.full(z.size, -1)
    where[slots] = np.arange(slots.size)  # a point's own source (not in its sum)
    order = np.lexsort((w.real, w.imag))
    rank = np.empty(w.size, dtype=int)
    rank[order] = np.arange(w.size)
    boxes = -(-w.size // BOX)
    flat = np.full(boxes * BOX, _APART, dtype=complex)
    flat[: w.size] = w[order]
    member = flat.reshape(boxes, BOX)
    real = np.arange(boxes * BOX).reshape(boxes, BOX) < w.size
    centre = np.where(real, member, 0).sum(axis=1) / real.sum(axis=1)
    dev = np.where(real, member - centre[:, None], 0)
    radius = np.abs(dev).max(axis=1)
    moments = np.empty((boxes, _TERMS), dtype=complex)
    power = real.astype(complex)
    for k in range(_TERMS):
        moments[:, k] = power.sum(axis=1)
        power = power * dev
    x = z[cols]
    own = rank[where[cols]]  # the sorted position of each point's own source
    out = np.empty(cols.size, dtype=complex)
    step = max(1, _PAIRS // (boxes * _TERMS + 4 * BOX))
    for s0 in range(0, cols.size, step):
        xs, mine = x[s0 : s0 + step], own[s0 : s0 + step]
        gap = xs[:, None] - centre[None, :]
        near = np.abs(gap) <= 2.5 * radius[None, :]
        near[np.arange(xs.size), mine // BOX] = True
        inv = 1.0 / np.where(near, 1.0, gap)
        acc = np.broadcast_to(moments[:, _TERMS - 1], gap.shape).copy()
        for k in range(_TERMS - 2, -1, -1):
            acc *= inv
            acc += moments[:, k]
        acc *= inv
        total = np.where(near, 0, acc).sum(axis=1)
        t, b = np.nonzero(near)
        diff = xs[t, None] - member[b]
        hit = b == mine[t] // BOX
        diff[np.flatnonzero(hit), mine[t[hit]] % BOX] = _APART  # not itself
        part = (1.0 / diff).sum(axis=1)
        total += np.bincount(t, part.real, xs.size) + 1j * np.bincount(t, part.imag, xs.size)
        out[s0 : s0 + step] = total
    return out
