"""Exact derivatives of the poles and of the modes' ωn and ζ: the eigenvalue derivative, batched.

For a simple eigenvalue λ of the state matrix A with right eigenvector v and
left eigenvector w, :math:`\\partial\\lambda/\\partial p = w^H (\\partial A/\\partial p) v / (w^H v)`,
with :math:`\\partial A/\\partial p` symbolic. The rows of :math:`V^{-1}` are the
left eigenvectors scaled so that :math:`w_i^H v_i = 1`: a batch of points is
one stacked ``eig``, one stacked ``inv`` and an ``einsum``. The modes are
grouped as :func:`eomgen.study.batched.modes` groups them, and their ωn and
ζ differentiated by the chain rule. :func:`eomgen.sensitivity` uses this
where a metric has no closed form.

Examples
--------
>>> import sympy as sp
>>> k, m = sp.symbols("k m", positive=True)
>>> lam, d = pole_derivatives(sp.Matrix([[0, 1], [-k / m, 0]]), [k, m],
...                           [np.array(100.0), np.array(1.0)], [k])
>>> lam.imag.round(6).tolist(), d[k].imag.round(6).tolist()  # ±j√(k/m), ∂/∂k = ±j/(2√(km))
([-10.0, 10.0], [-0.05, 0.05])
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from eomgen.errors import StudyError

if TYPE_CHECKING:  # pragma: no cover
    import sympy as sp
    from numpy.typing import NDArray

__all__ = [
    "EIGEN_METRICS",
    "MODE",
    "broadcast",
    "eigen_route",
    "numeric_lambdify",
    "pole_derivatives",
]

#: The metrics differentiated through the eigenvalues when they have no closed form.
EIGEN_METRICS = ("poles", "omega_n", "zeta")


def numeric_lambdify(symbols: Sequence[sp.Symbol], exprs: Sequence[sp.Expr]) -> Callable:  # type: ignore[type-arg]
    import sympy as sp

    return sp.lambdify(list(symbols), list(exprs), modules="numpy", cse=True)


def broadcast(
    f: Callable,  # type: ignore[type-arg]
    args: Sequence[NDArray[np.float64]],
    shape: tuple[int, ...],
    dtype: Any = float,
) -> list[NDArray[Any]]:
    with np.errstate(all="ignore"):
        out = f(*args)
    return [np.broadcast_to(np.asarray(v, dtype=dtype), shape) for v in out]


def pole_derivatives(
    A: sp.Matrix,
    symbols: Sequence[sp.Symbol],
    points: Sequence[NDArray[np.float64]],
    wrt: Sequence[sp.Symbol],
) -> tuple[NDArray[np.complex128], dict[sp.Symbol, NDArray[np.complex128]]]:
    """The eigenvalues of ``A`` at the points and their exact derivatives (left/right eigenvectors).

    Parameters
    ----------
    A : sympy.Matrix
        The state matrix, symbolic in ``symbols``.
    symbols : sequence of sympy.Symbol
        Every free symbol of ``A``, in the order of ``points``.
    points : sequence of ndarray
        The values of each symbol, broadcast together to the points' shape.
    wrt : sequence of sympy.Symbol
        The parameters to differentiate by.

    Returns
    -------
    poles : ndarray
        Shape ``points + (n,)``, sorted at each point by ``(|λ|, Im λ)``.
    derivatives : dict
        Symbol -> ∂λ/∂p, in the same order.

    Raises
    ------
    NumericalError
        Where the eigenvectors are not independent (a repeated pole, as at
        critical damping): the derivative of a repeated pole is infinite.

    Examples
    --------
    >>> import sympy as sp
    >>> a = sp.Symbol("a")
    >>> lam, d = pole_derivatives(sp.Matrix([[-a, 0], [0, -2 * a]]), [a], [np.array(1.0)], [a])
    >>> lam.real.tolist(), d[a].real.tolist()
    ([-1.0, -2.0], [-1.0, -2.0])
    """
    n = A.shape[0]
    shape = np.broadcast_shapes(*(np.shape(p) for p in points))
    size = int(np.prod(shape, dtype=np.int64))
    flat = [
        np.ascontiguousarray(np.broadcast_to(np.asarray(p, float), shape)).reshape(size)
        for p in points
    ]
    from eomgen.notation import entries

    f_A = numeric_lambdify(symbols, list(entries(A)))
    # ∂A/∂p is sparse (a parameter enters a few entries): only its nonzero entries are used
    nonzero = {p: [(i, e) for i, e in enumerate(A.diff(p)) if e != 0] for p in wrt}
    f_d = {p: numeric_lambdify(symbols, [e for _, e in nz]) for p, nz in nonzero.items()}
    lam_all = np.empty((size, n), complex)
    d_all = {p: np.empty((size, n), complex) for p in wrt}
    for start in range(0, size, CHUNK):  # chunks bound the memory (not a loop over sets)
        stop = min(start + CHUNK, size)
        part = [a[start:stop] for a in flat]
        lam, V, W = _eigenvectors(_matrices(f_A, part, stop - start, n))
        order = np.lexsort((lam.imag, np.abs(lam)), axis=-1)
        lam_all[start:stop] = np.take_along_axis(lam, order, axis=-1)
        for p in wrt:
            # ∂λ_i = Σ_jk W_ij ∂A_jk V_ki over the nonzero entries (j, k) of ∂A/∂p
            dlam = np.zeros((stop - start, n), complex)
            values = broadcast(f_d[p], part, (stop - start,)) if nonzero[p] else []
            for (index, _), value in zip(nonzero[p], values, strict=True):
                j, k = divmod(index, n)
                dlam += W[:, :, j] * V[:, k, :] * value[:, None]
            d_all[p][start:stop] = np.take_along_axis(dlam, order, axis=-1)
    out = {p: d.reshape((*shape, n)) for p, d in d_all.items()}
    return lam_all.reshape((*shape, n)), out


#: Points whose eigenvectors are computed together (bounds the memory: ~10 matrices of n² each).
CHUNK = 2**16
#: The largest eigenvalue condition number accepted: beyond it the pole is (within
#: round-off) repeated and its derivative is lost (its error grows like κ² u).
LARGEST_KAPPA = 1e6


def _matrices(
    f: Callable[..., Any], part: Sequence[NDArray[np.float64]], size: int, n: int
) -> NDArray[np.float64]:
    entries = broadcast(f, part, (size,))
    return np.stack(entries, axis=-1).reshape(size, n, n)


def _eigenvectors(
    A: NDArray[np.float64],
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]:
    """Eigenvalues, right eigenvectors (columns) and left ones (rows, w_i^H v_i = 1)."""
    from eomgen.errors import NumericalError

    lam, V = np.linalg.eig(A)
    with np.errstate(all="ignore"):
        try:
            W = np.linalg.inv(V)
        except np.linalg.LinAlgError:
            W = np.full_like(V, np.nan)
        kappa = np.linalg.norm(W, axis=-1) * np.linalg.norm(V, axis=-2)  # |w_i| |v_i|
    if not np.all(np.isfinite(kappa)) or np.any(kappa > LARGEST_KAPPA):
        msg = (
            "the state matrix has a repeated pole at some of the points (eigenvectors not "
            "independent, as at critical damping): its derivative is infinite there"
        )
        raise NumericalError(msg)
    return lam, V, W


def _modes(
    lam: NDArray[np.complex128], dlam: NDArray[np.complex128]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """ωn and ζ of the modes, and their derivatives, from poles ``(sets, n)`` and theirs ``(k, sets, n)``.

    The modes as :func:`eomgen.study.batched.modes` groups them: a conjugate
    pair is one mode (ωn = |p|, ζ = -Re p/|p|); the real poles, by magnitude,
    pair into overdamped modes (ωn = √(p₁p₂), ζ = -(p₁ + p₂)/(2ωn)); an odd
    one out is first order (ωn = |p|, ζ = -sign p); sorted by ωn.
    """
    n_sets, n = lam.shape
    m = (n + 1) // 2
    upper = lam.imag > 0
    real = lam.imag == 0
    with np.errstate(all="ignore"):
        a = np.abs(lam)
        wn_c = np.where(upper, a, np.nan)
        z_c = np.where(upper, -lam.real / a, np.nan)
        dwn_c = (lam.real * dlam.real + lam.imag * dlam.imag) / a
        dz_c = -dlam.real / a - z_c * dwn_c / a
        order = np.argsort(np.where(real, a, np.inf), axis=1)
        r = np.take_along_axis(np.where(real, lam.real, np.nan), order, axis=1)
        dr = np.take_along_axis(np.where(real, dlam.real, np.nan), order[None], axis=2)
        if n % 2:
            r = np.concatenate([r, np.full((n_sets, 1), np.nan)], axis=1)
            dr = np.concatenate([dr, np.full((*dr.shape[:2], 1), np.nan)], axis=2)
        r1, r2, d1, d2 = r[:, 0::2], r[:, 1::2], dr[..., 0::2], dr[..., 1::2]
        pair = ~np.isnan(r2)
        prod = r1 * r2
        wn_p = np.where(pair, np.sqrt(np.where(prod >= 0, prod, np.nan)), np.abs(r1))
        z_p = np.where(pair, -(r1 + r2) / (2 * wn_p), -np.sign(r1))
        z_p = np.where(~pair & (r1 == 0), np.nan, z_p)
        dwn_p = np.where(pair, (d1 * r2 + r1 * d2) / (2 * wn_p), np.sign(r1) * d1)
        dz_p = np.where(pair, -(d1 + d2) / (2 * wn_p) - z_p * dwn_p / wn_p, 0.0)
        valid_p = ~np.isnan(r1)
    wn = np.concatenate([np.where(valid_p, wn_p, np.inf), np.where(upper, wn_c, np.inf)], axis=1)
    valid = np.concatenate([valid_p, upper], axis=1)
    key = np.where(valid, np.nan_to_num(wn, nan=np.inf, posinf=np.inf), np.inf)
    pick = np.lexsort((key, ~valid), axis=1)[:, :m]

    def take(x: NDArray[np.float64]) -> NDArray[np.float64]:
        idx = pick if x.ndim == 2 else np.broadcast_to(pick, (*x.shape[:-1], m))
        return np.take_along_axis(np.where(valid, x, np.nan), idx, axis=-1)

    return (
        take(wn),
        take(np.concatenate([z_p, z_c], axis=1)),
        take(np.concatenate([dwn_p, dwn_c], axis=-1)),
        take(np.concatenate([dz_p, dz_c], axis=-1)),
    )


def _from_poles(
    metric: str, lam: NDArray[np.complex128], dl: list[NDArray[np.complex128]]
) -> tuple[NDArray[Any], list[NDArray[Any]]]:
    """A pole metric and its derivatives from the poles ``(..., n)`` and theirs."""
    if metric == "poles":
        return lam, dl
    shape = lam.shape[:-1]
    flat = lam.reshape(-1, lam.shape[-1])
    dflat = np.stack([d.reshape(flat.shape) for d in dl])
    wn, zeta, dwn, dzeta = _modes(flat, dflat)
    value, deriv = (wn, dwn) if metric == "omega_n" else (zeta, dzeta)
    m = value.shape[-1]
    return value.reshape((*shape, m)), [d.reshape((*shape, m)) for d in deriv]


#: A metric of one mode: ``omega_n_2``, ``zeta_1``.
MODE = re.compile(r"^(omega_n|zeta)_([0-9]+)$")


def eigen_route(
    m: Any, metric: str, points: Mapping[str, NDArray[np.float64]], wrt: Sequence[str]
) -> tuple[NDArray[Any], list[NDArray[Any]]]:
    import sympy as sp

    compiled, n = m.system_matrix()
    A = sp.Matrix(n, n, list(compiled.exprs))
    args = [points[str(x)] for x in compiled.args]
    lam, dl = pole_derivatives(A, compiled.args, args, [m.symbols[p] for p in wrt])
    found = MODE.match(metric)
    base = found.group(1) if found else metric
    value, derivs = _from_poles(base, lam, [dl[m.symbols[p]] for p in wrt])
    if found:
        k = int(found.group(2))
        if not 1 <= k <= value.shape[-1]:
            msg = f"sensitivity: the model has {value.shape[-1]} modes; there is no '{metric}'"
            raise StudyError(msg)
        value, derivs = value[..., k - 1], [d[..., k - 1] for d in derivs]
    return value, derivs
