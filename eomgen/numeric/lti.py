r"""Array kernels of a linear time-invariant model :math:`(A, B, C, D)`.

Plain numpy arrays in, plain arrays out; no labels, no binding. The bound
models (:mod:`eomgen.numeric.bound`) and the algorithms above them call these:

* :func:`realization`: a proper transfer function's coefficients to a balanced
  companion state space;
* :func:`dc_gain_matrix`: :math:`D - CA^{-1}B`, or the limit :math:`s \to 0` for a
  singular :math:`A`;
* :func:`transmission_zeros`: the zeros of one input-output pair;
* :func:`modal_weights`, :func:`excited`: which poles a state direction excites
  and the outputs see;
* :func:`default_window`: a time window that shows those poles settle.

Examples
--------
>>> A, B, C, D = realization([1.0], [1.0, 4.0, 100.0])
>>> dc_gain_matrix(A, B, C, D).round(12).tolist()
[[0.01]]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from eomgen.errors import ModelError

__all__ = [
    "dc_gain_matrix",
    "default_window",
    "excited",
    "modal_weights",
    "realization",
    "transmission_zeros",
]


def realization(
    num: ArrayLike, den: ArrayLike, *, name: str = "the transfer function"
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Return ``(A, B, C, D)`` of a proper transfer function: companion form, then balanced.

    Parameters
    ----------
    num, den : array_like
        Coefficients in s, highest power first.
    name : str, optional
        How an error message names the transfer function (``"z/F"``).

    Raises
    ------
    ModelError
        If the numerator's degree exceeds the denominator's (the output would
        need derivatives of the input).

    Examples
    --------
    >>> A, B, C, D = realization([2.0, 0.0], [1.0, 1.0])  # 2 s/(s + 1) = 2 - 2/(s + 1)
    >>> A.tolist(), (C @ B).tolist(), D.tolist()
    ([[-1.0]], [[-2.0]], [[2.0]])
    """
    from scipy.linalg import matrix_balance

    num, den = np.asarray(num, float), np.asarray(den, float)
    n = len(den) - 1
    if len(num) > n + 1:
        msg = f"{name} is improper (numerator of higher degree): no state-space form"
        raise ModelError(msg)
    num = np.concatenate([np.zeros(n + 1 - len(num)), num])
    d = num[0] / den[0]
    r = num[1:] - d * den[1:]
    A = np.zeros((n, n))
    if n:
        A[0] = -den[1:] / den[0]
        A[1:, :-1] = np.eye(n - 1)
    B = np.eye(n, 1)
    C = (r / den[0]).reshape(1, n)
    if n:
        A, (scale, _) = matrix_balance(A, permute=False, separate=True)
        B, C = B / scale[:, None], C * scale[None, :]
    return A, B, C, np.array([[d]])


def dc_gain_matrix(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray) -> np.ndarray:
    """Return the DC gain :math:`D - C A^{-1} B` (``inf`` where a pole at s = 0 does not cancel).

    For a singular :math:`A` the limit :math:`s \\to 0` is taken (Richardson
    extrapolation of two nearby evaluations): finite where the pole at the
    origin cancels (python-control #640), ``inf`` where it does not.

    Examples
    --------
    >>> one = np.ones((1, 1))
    >>> dc_gain_matrix(np.zeros((1, 1)), one, one, 0 * one).tolist()  # an integrator
    [[inf]]
    """
    if A.shape[0] == 0:
        return D.copy()
    lam = np.linalg.eigvals(A)
    size = max(1.0, np.abs(lam).max())
    if np.abs(lam).min() > 1e-9 * size:
        return D - C @ np.linalg.solve(A, B)
    moving = np.abs(lam) > 1e-9 * size
    h = 1e-5 * (np.abs(lam[moving]).min() if moving.any() else size)
    g1, g2 = (C @ np.linalg.solve(e * np.eye(len(A)) - A, B) + D for e in (h, h / 2))
    finite = np.abs(g2) <= 1.5 * np.abs(g1) + 1e-300
    return np.where(finite, 2 * g2 - g1, np.copysign(np.inf, g2))


def transmission_zeros(A: np.ndarray, b: np.ndarray, c: np.ndarray, d: float) -> np.ndarray:
    """Return the zeros of the single input-output pair ``(A, b, c, d)``, slowest first.

    ``b`` is the input's column of B, ``c`` the output's row of C, ``d`` their
    entry of D; the zeros are the finite generalized eigenvalues of the
    Rosenbrock pencil.

    Examples
    --------
    >>> A = np.array([[0.0, 1.0], [-2.0, -3.0]])  # (s + 4)/((s + 1)(s + 2))
    >>> transmission_zeros(A, np.array([0.0, 1.0]), np.array([4.0, 1.0]), 0.0).round(12).tolist()
    [(-4+0j)]
    """
    from scipy.linalg import eigvals

    n = A.shape[0]
    pencil = np.block([[A, np.reshape(b, (n, 1))], [np.reshape(c, (1, n)), np.full((1, 1), d)]])
    with np.errstate(divide="ignore", invalid="ignore"):
        z = eigvals(pencil, np.diag([1.0] * n + [0.0]))
    size = max(1.0, np.abs(A).max(initial=0))
    z = z[np.isfinite(z) & (np.abs(z) < 1e10 * size)]
    return z[np.lexsort((-z.imag, -z.real))]


def modal_weights(
    A: np.ndarray, C: np.ndarray, x: np.ndarray
) -> tuple[np.ndarray, np.ndarray | None]:
    """Return the poles and, when A is diagonalizable, each mode's largest contribution to the outputs.

    Examples
    --------
    >>> lam, w = modal_weights(np.diag([-1.0, -2.0]), np.array([[1.0, 0.0]]), np.array([1.0, 1.0]))
    >>> lam.tolist(), w.tolist()  # the output sees only the first mode
    ([-1.0, -2.0], [1.0, 0.0])
    """
    lam, V = np.linalg.eig(A)
    if not np.isfinite(V).all() or np.linalg.cond(V) > 1e10:
        return lam, None
    w = np.linalg.solve(V, x.astype(complex))
    return lam, np.abs(w) * np.abs(C @ V).max(axis=0, initial=0.0)


def excited(A: np.ndarray, C: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Return the poles a state direction ``x`` (an input column, an initial state) excites and the outputs ``C`` see.

    All the poles when A is defective or the weights cannot be told apart.

    Examples
    --------
    >>> excited(np.diag([-1.0, -2.0]), np.array([[1.0, 0.0]]), np.array([1.0, 1.0])).tolist()
    [-1.0]
    """
    if A.shape[0] == 0:
        return np.zeros(0, complex)
    lam, weight = modal_weights(A, C, x)
    if weight is None or not weight.any():
        return lam
    return lam[weight > 1e-9 * weight.max()]


def default_window(lam: np.ndarray, n: int) -> float:
    """Return a window (s) that shows the slowest pole of ``lam`` settle, sampled finely enough (``n`` samples) to see the fastest.

    Seven time constants of the slowest stable pole; ten periods of the slowest
    undamped one; shortened so that the fastest oscillation gets 20 samples a period.

    Examples
    --------
    >>> default_window(np.array([-2.0]), 1000)  # 7 time constants of 0.5 s
    3.5
    """
    if lam.size == 0:
        return 1.0
    size = max(np.abs(lam).max(), 1e-300)
    rate = -lam.real
    stable = rate > 1e-9 * size
    if stable.all():
        end = 7.0 / rate.min()
    else:
        moving = np.abs(lam) > 1e-9 * size
        end = 10.0 / np.abs(lam[moving]).min() if moving.any() else 1.0
        if (rate < -1e-9 * size).any():
            end = min(end, 5.0 / -rate.min())
    spin = np.abs(lam.imag).max()
    if spin > 0:
        end = min(end, max(n / 20, 1) * 2 * np.pi / spin)
    return float(end)
