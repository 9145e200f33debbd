"""Exact derivatives of gains without a closed form: |H(jω)|, the DC gain and the peak gain.

Where a transfer-function metric has no closed form in the parameters (a
pair of order above 4, evaluated from its state space; or the peak gain,
whose frequency has none), its derivative still has one at each point:

* **from the state space** :math:`H = C (sI - A)^{-1} B + D`, with
  :math:`x = (sI - A)^{-1} B` and :math:`y^T = C (sI - A)^{-1}` (one solve each),
  :math:`\\partial H/\\partial p = y^T (\\partial A/\\partial p)\\, x + (\\partial C/\\partial p)\\, x
  + y^T (\\partial B/\\partial p) + \\partial D/\\partial p`;
* **from the coefficients** :math:`H = N/D`:
  :math:`\\partial H/\\partial p = (\\partial N\\, D - N\\, \\partial D)/D^2`;
* then :math:`\\partial|H|/\\partial p = \\mathrm{Re}(\\bar H\\, \\partial H)/|H|`.

The **peak gain** :math:`\\max_\\omega |H(j\\omega; p)|` is differentiated by the
envelope theorem: at the peak frequency ω* (the sweep's ``resonance``)
:math:`\\partial|H|/\\partial\\omega = 0` (or ω* = 0 is the edge, where the peak
stays), so :math:`d\\,\\mathrm{peak}/dp = \\partial|H(j\\omega^*)|/\\partial p`, the
frequency held. Every symbolic piece (∂A/∂p, ∂N/∂p, ...) is differentiated by
sympy and evaluated over the points at once.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.study.sensitivity import sensitivity
>>> s = sensitivity(eg.problem("4.9"), "peak_gain", params=["k"])
>>> s.method
'envelope of |H(jω)|'
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from eomgen.errors import StudyError
from eomgen.study.eigen_derivatives import broadcast, numeric_lambdify

__all__ = ["GAIN", "gain_route"]

#: The gain metrics differentiated here: ``dc_gain``, ``magnitude@W``, ``peak_gain``, each
#: optionally for another output (``peak_gain[x2 - x1]``).
GAIN = re.compile(r"^(dc_gain|peak_gain|magnitude@([^\[\]]+))(?:\[(.+)\])?$")


def _values(
    exprs: Sequence[Any], args: Sequence[Any], points: Sequence[NDArray[np.float64]], size: int
) -> NDArray[np.float64]:
    """``exprs`` in ``args`` at the flat points: shape ``(size, len(exprs))``."""
    if not exprs:
        return np.zeros((size, 0))
    got = broadcast(numeric_lambdify(args, list(exprs)), points, (size,))
    return np.stack(got, axis=-1)


def _omega(
    m: Any, kind: str, given: str | None, suffix: str, flat: Mapping[str, Any], size: int
) -> NDArray[np.float64]:
    from eomgen.study.kernels import metric_kernel

    if kind == "dc_gain":
        return np.zeros(size)
    if kind == "peak_gain":
        names = tuple(flat)
        kernel = metric_kernel(m, f"resonance{suffix}", names)
        return np.asarray(kernel(*(flat[n] for n in names)), dtype=float).reshape(size)
    try:
        w = float(str(given))
    except ValueError:
        w = float("nan")
    if not np.isfinite(w) or w < 0:
        msg = f"sensitivity: magnitude@{given}: the frequency must be a number >= 0 in rad/s"
        raise StudyError(msg)
    return np.full(size, w)


def _coefficient_route(
    pair: Any, s: NDArray[np.complex128], flat: Mapping[str, Any], wrt: Sequence[Any], size: int
) -> tuple[NDArray[np.complex128], list[NDArray[np.complex128]]]:
    import sympy as sp

    args = pair.num.args
    pts = [flat[str(a)] for a in args]
    num, den = list(pair.num.exprs), list(pair.den.exprs)
    powers = [s ** (len(c) - 1 - i) for c in (num, den) for i in range(len(c))]
    split = len(num)

    def poly(values: NDArray[np.float64]) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
        terms = values * np.stack(powers, axis=-1)
        return terms[:, :split].sum(axis=-1), terms[:, split:].sum(axis=-1)

    N, D = poly(_values(num + den, args, pts, size))
    H = N / D
    out = []
    for p in wrt:
        dN, dD = poly(_values([sp.diff(c, p) for c in num + den], args, pts, size))
        out.append((dN * D - N * dD) / D**2)
    return H, out


def _state_space_route(
    pair: Any, s: NDArray[np.complex128], flat: Mapping[str, Any], wrt: Sequence[Any], size: int
) -> tuple[NDArray[np.complex128], list[NDArray[np.complex128]]]:
    import sympy as sp

    n = pair.n
    args = pair.A.args
    pts = [flat[str(a)] for a in args]
    a_exprs, bcd = list(pair.A.exprs), list(pair.BCD.exprs)

    def pieces(values: NDArray[np.float64]) -> tuple[Any, Any, Any, Any]:
        A = values[:, : n * n].reshape(size, n, n)
        rest = values[:, n * n :]
        return A, rest[:, :n], rest[:, n : 2 * n], rest[:, 2 * n]

    A, B, C, D = pieces(_values(a_exprs + bcd, args, pts, size))
    Z = s[:, None, None] * np.eye(n) - A
    x = np.linalg.solve(Z, B[..., None])[..., 0]
    y = np.linalg.solve(np.swapaxes(Z, 1, 2), C[..., None])[..., 0]
    H = np.einsum("bi,bi->b", C, x) + D
    out = []
    for p in wrt:
        dA, dB, dC, dD = pieces(_values([sp.diff(e, p) for e in a_exprs + bcd], args, pts, size))
        dH = (
            np.einsum("bi,bij,bj->b", y, dA, x)
            + np.einsum("bi,bi->b", dC, x)
            + np.einsum("bi,bi->b", y, dB)
            + dD
        )
        out.append(dH)
    return H, out


def gain_route(
    m: Any, metric: str, points: Mapping[str, NDArray[np.float64]], wrt: Sequence[str]
) -> tuple[NDArray[np.float64], list[NDArray[np.float64]], str]:
    """A gain metric and its derivatives at the points (see the module docstring).

    Parameters
    ----------
    m : StudyModel
        The model (:func:`eomgen.study.model.prepare`).
    metric : str
        ``dc_gain``, ``magnitude@W`` or ``peak_gain``, optionally ``[OUTPUT]``.
    points : mapping of str to ndarray
        Every parameter's values, broadcast to one shape.
    wrt : sequence of str
        The parameters to differentiate by.

    Returns
    -------
    value : ndarray
        The metric at the points.
    derivatives : list of ndarray
        ∂metric/∂p for each parameter of ``wrt``.
    method : str
        How the derivative was taken.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.study.model import prepare
    >>> m = prepare(eg.problem("4.9"))
    >>> pts = {"c": np.array(2e3), "k": np.array(5e4), "m": np.array(500.0)}
    >>> value, (dk,), _ = gain_route(m, "dc_gain", pts, ["k"])
    >>> float(value), float(dk)  # 1/k and -1/k²
    (2e-05, -4e-10)
    """
    found = GAIN.match(metric)
    if found is None:  # pragma: no cover - the caller matched it
        msg = f"sensitivity: '{metric}' is not a gain metric"
        raise StudyError(msg)
    kind = "magnitude" if found.group(1).startswith("magnitude@") else found.group(1)
    out = found.group(3)
    suffix = f"[{out}]" if out else ""
    pair = m.pair(out)
    shape = np.broadcast_shapes(*(a.shape for a in points.values()))
    size = int(np.prod(shape, dtype=np.int64))
    flat = {
        k: np.ascontiguousarray(np.broadcast_to(v, shape)).reshape(size) for k, v in points.items()
    }
    omega = _omega(m, kind, found.group(2), suffix, flat, size)
    s: NDArray[np.complex128] = (1j * omega).astype(np.complex128)
    symbols = [m.symbols[p] for p in wrt]
    route = _coefficient_route if pair.route == "tf" else _state_space_route
    with np.errstate(all="ignore"):
        H, dH = route(pair, s, flat, symbols, size)
        if kind == "dc_gain":
            value, derivs = H.real, [d.real for d in dH]
        else:
            value = np.abs(H)
            derivs = [(H.real * d.real + H.imag * d.imag) / value for d in dH]
    how = {
        "peak_gain": "envelope of |H(jω)|",
        "magnitude": "derivative of H(jω)",
        "dc_gain": "derivative of H(0)",
    }[kind]
    return value.reshape(shape), [d.reshape(shape) for d in derivs], how
