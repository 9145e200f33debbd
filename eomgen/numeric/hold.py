r"""Exact discretization of :math:`\dot x = Ax + Bu`: constant inputs and the first-order hold.

For an input that is constant on an interval the augmented state
:math:`z = (x, 1)` obeys :math:`\dot z = Fz` with :math:`F = [[A, Bu], [0, 0]]`,
so on a uniform grid :math:`z_{k} = \Phi^k z_0` with :math:`\Phi = e^{F\,\Delta t}`.
The powers are applied in blocks (:math:`\Phi^j`, :math:`j < L \approx \sqrt{N/n}`,
times :math:`\Phi^{Lb} z_0`): exact and vectorized (:func:`constant_input`).

For an input linear between samples (the first-order hold of
:func:`scipy.signal.lsim`) one step of length :math:`h` is
:math:`x_{k+1} = \Phi x_k + \Gamma_0 u_k + \Gamma_1 u_{k+1}`, with the three matrices
read off one exponential of a block matrix (:func:`first_order_hold`). This is the one
discretization of the hold: the responses (:mod:`eomgen.numeric.response`) and the
data fits (:mod:`eomgen.numeric._fitting`) both use it.

Examples
--------
>>> A, b = np.array([[-1.0]]), np.array([1.0])
>>> x = constant_input(A, b, np.zeros(1), 0.0, np.linspace(0.0, 5.0, 51))
>>> bool(abs(x[-1, 0] - (1 - np.exp(-5))) < 1e-12)
True
"""

from __future__ import annotations

import numpy as np

__all__ = ["augmented", "constant_input", "expm", "first_order_hold", "first_order_hold_states"]


def expm(F: np.ndarray) -> np.ndarray:
    """Return the matrix exponential :math:`e^F` (:func:`scipy.linalg.expm`, imported on first use)."""
    from scipy.linalg import expm as _scipy_expm

    return _scipy_expm(F)


def _powers(Phi: np.ndarray, z: np.ndarray, count: int) -> np.ndarray:
    """Return ``[Phi^k z for k < count]`` (rows), by blocks of about sqrt(count/size) powers."""
    size = len(z)
    L = max(
        1, round(np.sqrt(count / size))
    )  # balances L size^3 (powers) against count/L size^2 (starts)
    P = np.empty((L, size, size))
    P[0] = np.eye(size)
    for j in range(1, L):
        P[j] = P[j - 1] @ Phi
    PL = P[-1] @ Phi
    nb = -(-count // L)
    S = np.empty((nb, size))
    S[0] = z
    for b in range(1, nb):
        S[b] = PL @ S[b - 1]
    Z = (P.reshape(L * size, size) @ S.T).reshape(L, size, nb)  # one BLAS product
    return Z.transpose(2, 0, 1).reshape(-1, size)[:count]


def augmented(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Return :math:`F = [[A, b], [0, 0]]`: the constant forcing ``b`` as a state of its own."""
    n = len(A)
    F = np.zeros((n + 1, n + 1))
    F[:n, :n], F[:n, n] = A, b
    return F


def constant_input(
    A: np.ndarray, b: np.ndarray, x0: np.ndarray, t0: float, times: np.ndarray
) -> np.ndarray:
    """States at ``times`` (>= t0) from ``x0`` at ``t0`` under the constant forcing ``b = B u``."""
    n = len(x0)
    F = augmented(A, b)
    z0 = np.append(x0, 1.0)
    if times.size == 0:
        return np.zeros((0, n))
    tau = times - t0
    first = expm(F * tau[0]) @ z0 if tau[0] else z0
    steps = np.diff(tau)
    if times.size < 3 or np.ptp(steps) <= 1e-9 * abs(steps.mean()):
        dt = (tau[-1] - tau[0]) / (times.size - 1) if times.size > 1 else 0.0
        return _powers(expm(F * dt), first, times.size)[:, :n]
    mu, W = np.linalg.eig(F)  # a non-uniform grid: modal form when F is diagonalizable
    if np.isfinite(W).all() and np.linalg.cond(W) < 1e6:
        w = np.linalg.solve(W, first.astype(complex))
        return ((W * w[None, :]) @ np.exp(np.outer(mu, tau - tau[0]))).real.T[:, :n]
    Z = np.empty((times.size, n + 1))
    Z[0] = first
    cache: dict[float, np.ndarray] = {}
    for k, h in enumerate(steps):
        if h not in cache:
            cache[h] = expm(F * h)
        Z[k + 1] = cache[h] @ Z[k]
    return Z[:, :n]


def first_order_hold(
    A: np.ndarray, B: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Return :math:`(\Phi, \Gamma_0, \Gamma_1)` of one step ``dt`` with the input linear between samples.

    :math:`x_{k+1} = \Phi x_k + \Gamma_0 u_k + \Gamma_1 u_{k+1}` is exact for such an input:
    the three blocks of :math:`e^{M\,dt}`, :math:`M = [[A, B, 0], [0, 0, I/dt], [0, 0, 0]]`.

    Examples
    --------
    >>> Phi, G0, G1 = first_order_hold(np.array([[0.0]]), np.array([[1.0]]), 2.0)
    >>> Phi.tolist(), G0.tolist(), G1.tolist()  # an integrator: the trapezoid rule
    ([[1.0]], [[1.0]], [[1.0]])
    """
    n, m = B.shape
    M = np.zeros((n + 2 * m, n + 2 * m))
    M[:n, :n], M[:n, n : n + m], M[n : n + m, n + m :] = A * dt, B * dt, np.eye(m)
    E = expm(M)
    return E[:n, :n], E[:n, n : n + m] - E[:n, n + m :], E[:n, n + m :]


def first_order_hold_states(
    A: np.ndarray, B: np.ndarray, U: np.ndarray, times: np.ndarray, x: np.ndarray
) -> np.ndarray:
    """Return the states at ``times`` from ``x`` for input samples ``U`` (inputs x times), linear between samples.

    One :func:`first_order_hold` per distinct step length.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> X = first_order_hold_states(np.zeros((1, 1)), np.ones((1, 1)), t[None, :], t, np.zeros(1))
    >>> round(float(X[-1, 0]), 12)  # the integral of u = t over [0, 1]
    0.5
    """
    n = A.shape[0]
    X = np.empty((times.size, n))
    X[0] = x
    cache: dict[float, tuple[np.ndarray, ...]] = {}
    for k, h in enumerate(np.diff(times)):
        if h not in cache:
            cache[h] = first_order_hold(A, B, h)
        Phi, G0, G1 = cache[h]
        X[k + 1] = Phi @ X[k] + G0 @ U[:, k] + G1 @ U[:, k + 1]
    return X
