r"""The logarithmic derivative of path determinants, by the pivot recurrence.

A block ``a .. b-1`` of a path-ordered dynamic stiffness :math:`Z(s) = M s^2 + C s + K`
(tridiagonal) has the determinant :math:`f(s) = \prod_k r_k(s)` with the pivots
:math:`r_1 = z_{11}`, :math:`r_k = z_{kk} - e_{k-1}/r_{k-1}`, where
:math:`e_k = z_{k,k+1} z_{k+1,k}` (a quartic in s). Its logarithmic derivative
:math:`f'/f = \sum_k r_k'/r_k` follows from the same pass, in :math:`O(b - a)` per
point and without forming a polynomial.

:class:`Blocks` holds the coefficients of several blocks at once (padded to one
length with identity rows, which add nothing to the sum), and :func:`log_derivative`
evaluates a (blocks, points) array of points, each at its own block: the points of
all blocks go through the recurrence together, one vectorized step per row, so that
the Python loop runs ``max(b - a)`` times whatever the number of blocks and points.
The values of the quadratics and quartics at the points come from small matrix
products (the coefficients times the powers of the points), not from a loop.

Examples
--------
>>> diag = np.array([[1.0, 0.0, 2.0], [1.0, 0.0, 1.0]])  # s^2 + 2 and s^2 + 1
>>> up = low = np.array([[0.0, 0.0, -1.0]])               # coupled by -1
>>> blocks = Blocks.of(diag, up, low, [(0, 2)])
>>> s = np.array([[0.5 + 1.0j]])                          # f = (s^2+2)(s^2+1) - 1
>>> f, fp = (s**2 + 2) * (s**2 + 1) - 1, 2 * s * (2 * s**2 + 3)
>>> bool(np.allclose(log_derivative(blocks, s), fp / f))
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Blocks", "log_derivative"]

#: Rows of the recurrence whose coefficients are evaluated together (memory per chunk).
_ROWS = 16
#: Points (all blocks together) that go through the recurrence together.
_POINTS = 4096


@dataclass(frozen=True, slots=True)
class Blocks:
    """Coefficients of the diagonals and of the coupling products of path blocks, padded.

    For block ``i`` and its row ``k``: ``diag[i, k]`` the (s^2, s, 1) coefficients
    of z_kk, ``coupling[i, k]`` the (s^4 .. 1) coefficients of z_(k-1,k) z_(k,k-1)
    (zero in the first row); ``length[i]`` the block's size. Rows past a block's
    end are identity rows.
    """

    diag: np.ndarray
    coupling: np.ndarray
    length: np.ndarray

    @classmethod
    def of(
        cls,
        diag: np.ndarray,
        up: np.ndarray,
        low: np.ndarray,
        spans: list[tuple[int, int]],
    ) -> Blocks:
        """The blocks ``a .. b-1`` for each ``(a, b)`` of ``spans`` of the path bands.

        ``diag`` (n, 3), ``up`` and ``low`` (n - 1, 3) are the (s^2, s, 1)
        coefficients of the diagonal, the upper and the lower band.

        Examples
        --------
        >>> d = np.array([[1.0, 0, 3], [2.0, 0, 4], [1.0, 0, 5]])
        >>> u = np.array([[0.0, 1, -1], [0.0, 0, -2]])
        >>> b = Blocks.of(d, u, u, [(0, 3), (1, 2)])
        >>> b.length.tolist(), b.diag[1, 1].tolist(), b.coupling[0, 1].tolist()
        ([3, 1], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0, -2.0, 1.0])
        """
        length = np.array([b - a for a, b in spans], dtype=int)
        rows = int(length.max(initial=1))
        d = np.zeros((len(spans), rows, 3))
        d[:, :, 2] = 1.0
        e = np.zeros((len(spans), rows, 5))
        u, lo = np.asarray(up, dtype=float), np.asarray(low, dtype=float)
        products = np.zeros((len(u), 5))  # (u2 s^2 + u1 s + u0)(l2 s^2 + l1 s + l0)
        for i in range(3):
            for j in range(3):
                products[:, i + j] += u[:, i] * lo[:, j]
        for i, (a, b) in enumerate(spans):
            d[i, : b - a] = diag[a:b]
            e[i, 1 : b - a] = products[a : b - 1]
        return cls(d, e, length)

    def take(self, nodes: np.ndarray) -> Blocks:
        """The blocks ``nodes`` only, padded to the longest of them.

        Examples
        --------
        >>> d = np.ones((3, 3))
        >>> Blocks.of(d, d[:2], d[:2], [(0, 3), (2, 3)]).take(np.array([1])).diag.shape
        (1, 1, 3)
        """
        rows = int(self.length[nodes].max(initial=1))
        return Blocks(self.diag[nodes, :rows], self.coupling[nodes, :rows], self.length[nodes])


def _powers(x: np.ndarray, degree: int) -> np.ndarray:
    """(blocks, degree + 1, 2 points): x^degree .. x^0, real and imaginary parts interleaved."""
    p = np.empty((*x.shape[:-1], degree + 1, x.shape[-1]), dtype=complex)
    p[..., degree, :] = 1.0
    for j in range(degree - 1, -1, -1):
        p[..., j, :] = p[..., j + 1, :] * x
    return p.view(float)


def _rescale_rows(blocks: Blocks, x: np.ndarray) -> np.ndarray:
    """Rows after which the continuants are brought back to unit size (before over- or underflow).

    A row multiplies them by at most |z_kk| + |e_(k-1)| (bounded from the coefficients
    and the largest point of the chunk): the rows where the summed size of those
    factors (in powers of two, taken both ways) reaches 400.
    """
    big = max(1.0, float(np.abs(x).max(initial=0.0)))
    powers = big ** np.arange(4, -1, -1)
    bd = np.abs(blocks.diag) @ powers[2:]
    be = np.abs(blocks.coupling) @ powers
    with np.errstate(divide="ignore"):
        size = np.abs(np.log2(np.maximum(bd, np.sqrt(be)) + 1e-300)) + 1.0
    total = np.cumsum(size.max(axis=0))
    marks = np.zeros(total.size, dtype=bool)
    budget = 400.0
    while True:
        over = np.flatnonzero(total >= budget)
        if not over.size:
            return marks
        marks[over[0]] = True
        budget = total[over[0]] + 400.0


def _chunk(blocks: Blocks, x: np.ndarray) -> np.ndarray:
    """f'/f at the points x (blocks, points) of their blocks, by the continuants.

    theta_k = z_kk theta_(k-1) - e_(k-1) theta_(k-2) and its derivative, both scaled
    by one factor now and then (which cancels in the ratio): no division by a
    pivot, so a point where a leading block's determinant vanishes (a root of the
    left half, the start of a merge) loses nothing.
    """
    rows = blocks.diag.shape[1]
    shape = x.shape
    powers = _powers(x, 4)  # quartic couplings; the quadratics use the last three
    d, e = blocks.diag, blocks.coupling
    dd = d[..., :2] * np.array([2.0, 1.0])  # derivative of a s^2 + b s + c
    de = e[..., :4] * np.array([4.0, 3.0, 2.0, 1.0])
    marks = _rescale_rows(blocks, x)
    th, th2 = np.ones(shape, complex), np.zeros(shape, complex)  # theta_(k-1), theta_(k-2)
    dth, dth2 = np.zeros(shape, complex), np.zeros(shape, complex)
    new, dnew = np.empty(shape, complex), np.empty(shape, complex)
    m = np.empty(shape, complex)
    for k0 in range(0, rows, _ROWS):
        k1 = min(rows, k0 + _ROWS)
        dv = np.matmul(d[:, k0:k1], powers[:, 2:]).view(complex)  # (blocks, rows, points)
        dp = np.matmul(dd[:, k0:k1], powers[:, 3:]).view(complex)
        ev = np.matmul(e[:, k0:k1], powers).view(complex)
        ep = np.matmul(de[:, k0:k1], powers[:, 1:]).view(complex)
        for k in range(k1 - k0):
            np.multiply(dv[:, k], th, out=new)  # theta = d theta1 - e theta2
            np.multiply(ev[:, k], th2, out=m)
            np.subtract(new, m, out=new)
            np.multiply(dp[:, k], th, out=dnew)  # theta' = d' theta1 + d theta1' - ...
            np.multiply(dv[:, k], dth, out=m)
            np.add(dnew, m, out=dnew)
            np.multiply(ep[:, k], th2, out=m)
            np.subtract(dnew, m, out=dnew)
            np.multiply(ev[:, k], dth2, out=m)
            np.subtract(dnew, m, out=dnew)
            th, th2, new = new, th, th2
            dth, dth2, dnew = dnew, dth, dth2
            if marks[k0 + k]:
                size = np.maximum(
                    np.abs(th.real) + np.abs(th.imag), np.abs(th2.real) + np.abs(th2.imag)
                )
                scale = 1.0 / np.where(size > 0, size, 1.0)
                for v in (th, th2, dth, dth2):
                    v *= scale
    return np.where(th == 0, np.inf, dth / th)  # f = 0: a root


def log_derivative(blocks: Blocks, z: np.ndarray) -> np.ndarray:
    """f'/f of the determinant of block ``i`` at the points ``z[i, :]``, for each block ``i``.

    Parameters
    ----------
    blocks : Blocks
        The blocks' coefficients (one row of ``z`` per block).
    z : ndarray of complex, shape (blocks, points)
        The points; a block with fewer points is padded with any finite value.

    Returns
    -------
    ndarray of complex, shape of ``z``
        The logarithmic derivatives (``inf`` where the last pivot vanishes: a root).

    Examples
    --------
    >>> d = np.array([[1.0, 1.0, 4.0]])  # s^2 + s + 4
    >>> b = Blocks.of(d, np.zeros((0, 3)), np.zeros((0, 3)), [(0, 1)])
    >>> complex(log_derivative(b, np.array([[1.0 + 0j]]))[0, 0])  # 3 / 6
    (0.5+0j)
    """
    z = np.asarray(z, dtype=complex)
    out = np.empty(z.shape, dtype=complex)
    if not z.size:
        return out
    width = max(1, _POINTS // z.shape[0])
    with np.errstate(all="ignore"):
        for c0 in range(0, z.shape[1], width):
            out[:, c0 : c0 + width] = _chunk(blocks, z[:, c0 : c0 + width])
    return out
