r"""Round-off is not a result: eigenvalues and roots with their rounding noise removed.

An eigenvalue computed by a backward-stable method (LAPACK ``geev``) is an exact
eigenvalue of :math:`A + E` with :math:`\|E\| \le c\,n\,u\,\|A\|` (:math:`u` the unit
round-off, :math:`A` balanced). To first order it moves by at most
:math:`\kappa_i \|E\|`, where :math:`\kappa_i = 1/|y_i^H x_i|` is its condition number
(unit left and right eigenvectors). So any part of :math:`\lambda_i` smaller than

.. math:: r_i = \kappa_i \cdot 10\, n\, u\, \|A\|_F

cannot be told from zero: such a :math:`\lambda_i` is reported as 0 (a free
rigid-body mode), such a real part as 0 (an undamped mode), such an imaginary part
as 0 (a real, possibly repeated, root). The factor 10 covers the constant of the
backward error and the second-order term of a defective eigenvalue: a Jordan block
of size 2 at 0 (a free mass) splits into :math:`\pm\sqrt{\epsilon}` with
:math:`\kappa \approx 1/(2\sqrt{\epsilon/\|A\|})`, which the test catches whenever the
assumed backward error is at least twice the actual one. A genuine slow pole is
kept: for :math:`\|A\| = 10^3`, :math:`n = 4`, :math:`\kappa = 1` the radius is
:math:`4\cdot10^{-12}`. See ``docs/numerics.md``.

Examples
--------
>>> k, c, m1, m2 = 1234.5, 3.3, 1.3, 2.7  # two free masses joined by a spring and a damper
>>> A = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-k / m1, k / m1, -c / m1, c / m1],
...               [k / m2, -k / m2, c / m2, -c / m2]])
>>> bool(abs(np.linalg.eigvals(A)).min() > 1e-9)  # the free mode: a Jordan block, split by round-off
True
>>> lam = eigenvalues(A)
>>> lam[lam.real == 0].tolist(), np.round(lam[lam.real != 0], 6).tolist()
([0j, 0j], [(-1.880342+37.460672j), (-1.880342-37.460672j)])
"""

from __future__ import annotations

import numpy as np

__all__ = ["eigenvalues", "roots"]

_U = np.finfo(float).eps / 2
_SAFETY = 10.0


def eigenvalues(A: np.ndarray) -> np.ndarray:
    """Return the eigenvalues of a real matrix, each part within round-off of zero set to 0.

    Parameters
    ----------
    A : ndarray
        A real square matrix.

    Returns
    -------
    ndarray
        Complex eigenvalues (unsorted); conjugate pairs stay exact conjugates.
    """
    from scipy.linalg import eig
    from scipy.linalg.lapack import dgebal

    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    if n == 0:
        return np.zeros(0, complex)
    if not np.isfinite(A).all():
        return np.linalg.eigvals(A)  # let numpy report it
    Ab = dgebal(A, scale=1, permute=0)[0]  # the scaling geev itself does
    lam, vl, vr = eig(Ab, left=True, right=True)
    lam = lam.astype(complex)
    dots = np.abs(np.einsum("ij,ij->j", vl.conj(), vr))
    with np.errstate(divide="ignore"):
        kappa = np.where(dots > 0, 1 / dots, np.inf)
    radius = kappa * _SAFETY * n * _U * np.linalg.norm(Ab)
    re = np.where(np.abs(lam.real) <= radius, 0.0, lam.real)
    im = np.where(np.abs(lam.imag) <= radius, 0.0, lam.imag)
    zero = np.abs(lam) <= radius
    out = re + 1j * im
    out[zero] = 0.0
    return out


def roots(coefficients: np.ndarray) -> np.ndarray:
    """Return the roots of a real polynomial (highest power first), cleaned like :func:`eigenvalues`.

    The roots are the eigenvalues of the companion matrix (as :func:`numpy.roots`);
    exact zero trailing coefficients give exact zero roots.

    Examples
    --------
    >>> roots(np.array([1.0, 2.0, 1e-300])).tolist()  # s^2 + 2 s (+ a constant far below round-off)
    [0j, (-2+0j)]
    """
    c = np.trim_zeros(np.asarray(coefficients, dtype=float), "f")
    if c.size < 2:
        return np.zeros(0, complex)
    nz = np.flatnonzero(c)
    lead_zero_roots = c.size - 1 - nz[-1]
    c = c[: nz[-1] + 1]
    n = c.size - 1
    if n == 0:
        return np.zeros(lead_zero_roots, complex)
    companion = np.zeros((n, n))
    companion[0] = -c[1:] / c[0]
    companion[1:, :-1] = np.eye(n - 1)
    found = eigenvalues(companion)
    return np.concatenate(
        [found[np.argsort(-found.real, kind="stable")], np.zeros(lead_zero_roots, complex)]
    )
