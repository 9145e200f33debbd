r"""Frequency responses: numeric Bode data, symbolic :math:`M(\omega)`, :math:`\phi(\omega)`, peaks.

A bound state space is evaluated in modal form: one eigendecomposition of the
(balanced) :math:`A`, then :math:`H(j\omega) = \sum_i r_i/(j\omega - \lambda_i) + D`
for all frequencies at once. Where the modal terms cancel (a bound on their
sum exceeds :math:`1000|H|`) and when :math:`A` is defective or its
eigenvectors are ill-conditioned (a critically damped pair), the frequency is
solved directly, :math:`(j\omega I - A)x = B`, batched; balancing keeps that
solve accurate even for an output far from the force at high frequency. A bound transfer function is evaluated from its accurately
computed zeros, poles and gain. Neither goes through polynomial coefficients.
Frequencies are in rad/s (``omega``) unless a name says Hz.

Examples
--------
>>> from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction, Model
>>> H = BoundTransferFunction.from_coefficients([1], [1, 1, 100])  # 4.17: m = 1, b = 1, k = 100
>>> f = frequency_response(H, [10.0])
>>> round(float(abs(f.H[0, 0])), 12)  # 1/(b*omega) at omega = sqrt(k/m)
0.1
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import cast, overload

import numpy as np
import numpy.typing as npt
import sympy as sp

from eomgen.errors import ModelError, NumericalError
from eomgen.linear import TransferFunction
from eomgen.notation import omega as w_symbol
from eomgen.notation import s
from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction, Model
from eomgen.numeric.lti import excited
from eomgen.numeric.response import as_state_space
from eomgen.numeric.results import FrequencyResponse, MagnitudePhase, Sinusoid

__all__ = [
    "Extremum",
    "Peaks",
    "amplitude_ratio",
    "frequency_response",
    "low_frequency_limit",
    "magnitude_phase",
    "peaks",
    "steady_state_sinusoid",
]

_CHUNK = 1 << 16  # entries per block of the vectorized evaluation (stays in cache)
_SMALLEST = 1e-290  # |H| below this (near underflow) has lost its relative accuracy: refused


def _direct(
    A: np.ndarray, b: np.ndarray, C: np.ndarray, d: np.ndarray
) -> Callable[[np.ndarray], np.ndarray]:
    """One LU solve of (j omega I - A) x = b per frequency, batched (A balanced: keeps its sparsity)."""
    n, eye, bc = len(A), np.eye(len(A)), b.astype(complex)

    def evaluate(w: np.ndarray) -> np.ndarray:
        out = np.empty((C.shape[0], w.size), complex)
        step = max(1, _CHUNK // max(1, n * n))
        for i in range(0, w.size, step):
            jw = 1j * w[i : i + step]
            X = np.linalg.solve(
                jw[:, None, None] * eye - A, np.broadcast_to(bc, (jw.size, n))[..., None]
            )
            out[:, i : i + step] = C @ X[..., 0].T + d
        return out

    return evaluate


def _banded(
    A: np.ndarray, b: np.ndarray, C: np.ndarray, d: np.ndarray
) -> Callable[[np.ndarray], np.ndarray] | None:
    """Banded LU solves of (j omega I - A) x = b (LAPACK gbsv, partial pivoting), O(n w^2) each.

    The states are reordered by reverse Cuthill-McKee; ``None`` when the band is
    not narrow (then the dense solve is as cheap). A chain's interleaved states
    give a band of a few entries: a solve costs O(n), and elimination on the band
    perturbs only its entries, so a far output keeps its relative accuracy.
    """
    from scipy.linalg.lapack import get_lapack_funcs
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    n = len(A)
    perm = reverse_cuthill_mckee(csr_matrix((A != 0) | (A.T != 0)), symmetric_mode=True)
    P = A[np.ix_(perm, perm)]
    rows, cols = np.nonzero(P)
    kl, ku = max(0, int((rows - cols).max(initial=0))), max(0, int((cols - rows).max(initial=0)))
    if n < 32 or (kl + ku + 1) ** 2 > n:
        return None
    ab = np.zeros((2 * kl + ku + 1, n), complex)  # kl rows of room for the pivoting's fill
    ab[kl + ku + rows - cols, cols] = -P[rows, cols]
    diagonal, bp, Cp = ab[kl + ku].copy(), b[perm].astype(complex), C[:, perm]
    (gbsv,) = get_lapack_funcs(("gbsv",), (ab,))

    def evaluate(w: np.ndarray) -> np.ndarray:
        X = np.empty((n, w.size), complex)
        for i, wi in enumerate(w):
            ab[kl + ku] = diagonal + 1j * wi
            X[:, i] = gbsv(kl, ku, ab, bp, overwrite_ab=False, overwrite_b=False)[2]
        return Cp @ X + d

    return evaluate


def _solver(
    A: np.ndarray, b: np.ndarray, C: np.ndarray, d: np.ndarray
) -> Callable[[np.ndarray], np.ndarray]:
    """The direct solve (banded when it can be), with what it cannot represent marked NaN.

    A solve's relative accuracy is lost where :math:`|H|` leaves the normal
    floating-point range (below :data:`_SMALLEST`); those entries are NaN here and
    :func:`frequency_response` refuses them.
    """
    solve = _banded(A, b, C, d) or _direct(A, b, C, d)

    def evaluate(w: np.ndarray) -> np.ndarray:
        H = solve(w)
        H[~np.isfinite(H) | (np.abs(H) < _SMALLEST)] = np.nan
        return H

    return evaluate


def _modal(
    A: np.ndarray, b: np.ndarray, C: np.ndarray, d: np.ndarray
) -> Callable[[np.ndarray], np.ndarray] | None:
    """Modal evaluation, a conjugate pair summed as one real second-order term (real arithmetic).

    Where the modal terms cancel (the bound on their sum exceeds 1000 |H|: an
    antiresonance, a far output at high frequency) the frequency is solved directly.
    """
    lam, V = np.linalg.eig(A)
    if not np.isfinite(V).all() or np.linalg.cond(V) > 1e6:
        return None
    R = (C @ V) * np.linalg.solve(V, b.astype(complex))[None, :]
    tol = 1e-12 * max(1.0, np.abs(lam).max(initial=0))
    real, upper = np.abs(lam.imag) <= tol, lam.imag > tol
    if (
        upper.sum() != (lam.imag < -tol).sum()
    ):  # pragma: no cover - A is real, its eigenvalues pair up
        return None
    lr, rr = lam[real].real[:, None], R[:, real].real
    lu, ru = lam[upper][:, None], R[:, upper]
    d0, e = np.abs(lu) ** 2, 2 * lu.real
    a, c0, ru2, rr2 = 2 * ru.real, -2 * (ru * np.conj(lu.T)).real, np.abs(ru) ** 2, rr**2
    direct = _solver(A, b, C, d)
    unreached = ~(R != 0).any(axis=1)

    def evaluate(w: np.ndarray) -> np.ndarray:
        out = np.empty((C.shape[0], w.size), complex)
        step = max(1, _CHUNK // max(1, lam.size))
        for i in range(0, w.size, step):
            x = w[None, i : i + step]
            # division by zero: an undamped mode at its frequency; overflow: w beyond ~1e77
            with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
                x2 = x * x
                dr = d0 - x2
                di = e * x  # minus the imaginary part of the pair's denominator
                inv = 1 / (dr * dr + di * di)
                m2 = 1 / (lr * lr + x2)
                dr *= inv  # real part of 1/denominator
                di *= inv  # imaginary part of 1/denominator
                re = c0 @ dr - (a @ di) * x - rr @ (lr * m2) + d
                im = c0 @ di + (a @ dr) * x - rr @ (x * m2)
                out[:, i : i + step].real, out[:, i : i + step].imag = re, im
                out[:, i : i + step][~np.isfinite(out[:, i : i + step])] = np.inf  # undamped mode
                lost = (inv == 0).any(axis=0) | (m2 == 0).any(axis=0)  # a denominator overflowed
                inv *= d0 + x2
                bound = lam.size * (ru2 @ inv * 2 + rr2 @ m2)
                cancel = (bound > 1e6 * (re * re + im * im)).any(axis=0)
            risky = i + np.flatnonzero(cancel | lost)
            if risky.size:
                out[:, risky] = direct(w[risky])
        out[unreached] = d[unreached]  # outputs the input does not reach: exactly D
        return out

    return evaluate


def _evaluator(
    model: Model, input: str | None
) -> tuple[Callable[[np.ndarray], np.ndarray], BoundStateSpace | None]:
    """Return ``omega -> H`` (outputs x frequencies) for one input, and the state space (if any)."""
    if isinstance(model, BoundTransferFunction):

        def factored(w: np.ndarray) -> np.ndarray:
            H = model.evaluate(1j * np.asarray(w, float))[None, :]
            if model.gain:  # a nonzero H that underflowed has no relative accuracy: refused
                H[np.abs(H) < _SMALLEST] = np.nan
            return H

        return factored, None
    from scipy.linalg import matrix_balance

    ss = as_state_space(model)
    k = ss.input_index(input)
    d = ss.D[:, k : k + 1].copy()
    if ss.n_states == 0:
        return (lambda w: np.repeat(d.astype(complex), np.size(w), axis=1)), ss
    A, (scale, _) = matrix_balance(ss.A, permute=False, separate=True)
    b, C = ss.B[:, k] / scale, ss.C * scale[None, :]
    inner = _modal(A, b, C, d) or _solver(A, b, C, d)
    return (lambda w: inner(np.asarray(w, float))), ss


def _omega(omega: npt.ArrayLike | None, hz: npt.ArrayLike | None, model: Model) -> np.ndarray:
    if omega is not None and hz is not None:
        msg = "give the frequencies either in rad/s (omega=) or in Hz (hz=), not both"
        raise ModelError(msg)
    if omega is None and hz is None:
        return _default_grid(model)
    w = np.asarray(omega if omega is not None else 2 * np.pi * np.asarray(hz, float), float).ravel()
    if not np.isfinite(w).all() or (w < 0).any():
        msg = "frequencies must be finite and >= 0"
        raise ModelError(msg)
    return w


def _default_grid(model: Model, n: int = 1000) -> np.ndarray:
    roots = (
        np.concatenate([model.poles, model.zeros])
        if isinstance(model, BoundTransferFunction)
        else as_state_space(model).poles()
    )
    f = np.abs(roots[np.abs(roots) > 0])
    lo, hi = (f.min() / 10, f.max() * 10) if f.size else (0.1, 10.0)
    # around each lightly damped root, a fine grid over a few half-power bandwidths, so that a
    # resonance peak or a notch (a close zero-pole pair, 4.18 near 100 rad/s) is resolved
    local = []
    for r in roots[np.abs(roots) > 0]:
        zeta = abs(r.real) / abs(r)
        if r.imag > 0 and zeta < 0.3:
            half = min(max(zeta, 1e-5) * 8, 0.5)  # never reaching 0 or below
            local.append(abs(r) * np.linspace(1 - half, 1 + half, 161))
    w = np.unique(
        np.concatenate([np.geomspace(lo, hi, n), f, np.abs(roots.imag[roots.imag > 0]), *local])
    )
    # points a rounding error apart would make noise look like a peak: keep one of them
    keep = np.concatenate([[True], np.diff(w) > 1e-6 * w[1:]])
    return w[keep]


def frequency_response(
    model: Model,
    omega: npt.ArrayLike | None = None,
    *,
    hz: npt.ArrayLike | None = None,
    input: str | None = None,
) -> FrequencyResponse:
    """Return :math:`H(j\\omega)` of every output of a bound model for one input.

    Parameters
    ----------
    model : BoundStateSpace, BoundTransferFunction or BoundLinearModel
        The bound model.
    omega : array_like, optional
        Frequencies in rad/s.
    hz : array_like, optional
        Frequencies in Hz (give ``omega`` or ``hz``, not both). With neither, a
        logarithmic grid from a tenth of the smallest to ten times the largest
        pole or zero frequency, with each pole's frequency included.
    input : str, optional
        The input (needed when there are several).

    Returns
    -------
    FrequencyResponse
        ``omega`` in rad/s (``.hz`` in Hz), complex ``H`` per output.
    """
    w = _omega(omega, hz, model)
    evaluate, ss = _evaluator(model, input)
    H = evaluate(w)
    if ss is None:  # a bound transfer function: the one model _evaluator does not realize
        tf = cast(BoundTransferFunction, model)
        if np.isnan(H).any():
            _refuse(H, w, (tf.output,), ss, tf, input)
        return FrequencyResponse(
            omega=w,
            H=H,
            input=tf.input,
            outputs=(tf.output,),
            units=(tf.unit,),
            title=tf.title,
            values=tf.values,
            model=tf,
        )
    if np.isnan(H).any():
        _refuse(H, w, ss.outputs, ss, model, input)
    name = ss.inputs[ss.input_index(input)]
    return FrequencyResponse(
        omega=w,
        H=H,
        input=name,
        outputs=ss.outputs,
        units=ss.units,
        title=ss.title,
        values=ss.values,
        model=model if isinstance(model, BoundStateSpace | BoundLinearModel) else ss,
    )


def _refuse(
    H: np.ndarray,
    w: np.ndarray,
    outputs: tuple[str, ...],
    ss: BoundStateSpace | None,
    model: Model,
    input: str | None,
) -> None:
    """Raise :class:`NumericalError` for the first output with entries that cannot be computed."""
    row = int(np.flatnonzero(np.isnan(H).any(axis=1))[0])
    bad = np.isnan(H[row])
    name = (
        ss.inputs[ss.input_index(input)]
        if ss is not None
        else cast(BoundTransferFunction, model).input
    )
    good = w[~bad]
    hint = (
        f"; it can be computed up to omega = {good[good < w[bad].min()].max():.6g} rad/s"
        if (good < w[bad].min()).any()
        else ""
    )
    msg = (
        f"|{outputs[row]}/{name}| cannot be computed accurately in double precision at "
        f"{int(bad.sum())} of the {w.size} frequencies, from omega = {w[bad].min():.6g} rad/s: "
        f"it falls below {_SMALLEST:.0e} there (the floating-point range), so no number is "
        f"returned{hint}"
    )
    raise NumericalError(msg, float(w[bad].min()))


def _parts(p: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Real and imaginary parts of the polynomial ``p`` at s = j omega (real coefficients)."""
    terms = sp.Poly(p, s).terms()
    re = sp.Add(*(c * (-1) ** (k // 2) * w_symbol**k for (k,), c in terms if k % 2 == 0))
    im = sp.Add(*(c * (-1) ** (k // 2) * w_symbol**k for (k,), c in terms if k % 2 == 1))
    return re, im


def magnitude_phase(tf: TransferFunction | BoundTransferFunction) -> MagnitudePhase:
    r"""Return :math:`M(\omega)` and :math:`\phi(\omega)` with :math:`H(j\omega) = M e^{j\phi}`.

    The phase is :math:`\operatorname{atan2}` of the numerator's imaginary and
    real parts minus that of the denominator's, so it is correct in every quadrant.

    Examples
    --------
    >>> from eomgen.notation import omega
    >>> m, b, k = sp.symbols("m b k", positive=True)
    >>> M, phi = magnitude_phase(TransferFunction(sp.Integer(1), m * s**2 + b * s + k, "F", "x"))
    >>> M == 1 / sp.sqrt((k - m * omega**2)**2 + (b * omega)**2), phi == -sp.atan2(b * omega, k - m * omega**2)
    (True, True)
    """
    if isinstance(tf, BoundTransferFunction):
        num = sp.Add(*(sp.Float(c) * s**k for k, c in enumerate(reversed(tf.num.tolist()))))
        den = sp.Add(*(sp.Float(c) * s**k for k, c in enumerate(reversed(tf.den.tolist()))))
    else:
        num, den = tf.num, tf.den
    (nr, ni), (dr, di) = _parts(num), _parts(den)
    magnitude = sp.sqrt(nr**2 + ni**2) / sp.sqrt(dr**2 + di**2)
    return MagnitudePhase(magnitude, sp.atan2(ni, nr) - sp.atan2(di, dr))


def steady_state_sinusoid(
    model_or_tf: Model,
    amplitude: float | sp.Expr,
    omega: npt.ArrayLike | sp.Expr,
    *,
    output: str | None = None,
    input: str | None = None,
) -> Sinusoid:
    r"""Return the steady-state output to the input :math:`a\sin(\Omega t)` (4.6(c), 4.8(c), 4.14).

    Parameters
    ----------
    model_or_tf : TransferFunction or a bound model
        Symbolic (the answer is a formula) or bound (numbers).
    amplitude : float or sympy.Expr
        The input amplitude :math:`a`.
    omega : float, array_like or sympy.Expr
        :math:`\Omega` in rad/s.
    output, input : str, optional
        The output and input (needed when there are several).

    Returns
    -------
    Sinusoid

    Examples
    --------
    >>> from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction, Model
    >>> rotor = BoundTransferFunction.from_coefficients([1], [0.2, 2.0])  # 1/(I s + 2b), I = 0.2, b = 1
    >>> y = steady_state_sinusoid(rotor, 10.0, 10.0)
    >>> round(y.amplitude, 6), round(float(np.degrees(y.phase)), 6)
    (3.535534, -45.0)
    """
    if isinstance(model_or_tf, TransferFunction):
        M, phi = magnitude_phase(model_or_tf)
        at = cast(sp.Expr | float, omega)  # a formula takes one frequency: a number or symbol
        return Sinusoid(
            amplitude=amplitude * M.subs(w_symbol, at),
            phase=phi.subs(w_symbol, at),
            omega=omega,
            output=model_or_tf.output,
            input=model_or_tf.input,
        )
    w = np.asarray(omega, dtype=float)
    fr = frequency_response(model_or_tf, w.ravel(), input=input)
    i = _output_index(fr, output)
    H = fr.H[i].reshape(w.shape)
    ss = as_state_space(model_or_tf)
    poles = excited(ss.A, ss.C, ss.B[:, ss.input_index(fr.input)])
    decays = bool((poles.real < -1e-12 * max(1.0, np.abs(poles).max(initial=0))).all())
    out = (float(amplitude) * np.abs(H), np.angle(H))
    if w.ndim == 0:
        out = (float(out[0]), float(out[1]))
    return Sinusoid(
        amplitude=out[0],
        phase=out[1],
        omega=float(w) if w.ndim == 0 else w,
        output=fr.outputs[i],
        input=fr.input,
        unit=fr.units[i],
        decays=decays,
    )


def _output_index(fr: FrequencyResponse, output: str | None) -> int:
    if output is None and len(fr.outputs) == 1:
        return 0
    if output in fr.outputs:
        return fr.outputs.index(output)
    msg = (
        f"choose an output: one of {', '.join(fr.outputs)}"
        if output is None
        else (f"no output '{output}' (outputs: {', '.join(fr.outputs)})")
    )
    raise ModelError(msg)


def low_frequency_limit(
    model: Model, *, output: str | None = None, input: str | None = None
) -> float:
    r"""Return :math:`\lim_{\omega\to 0}|H(j\omega)|` (``inf`` for an integrator; 4.8(d)'s :math:`A_0/T_a`)."""
    if isinstance(model, BoundTransferFunction):
        return abs(model.dc_gain())
    ss = as_state_space(model)
    return float(abs(ss.dc_gain()[ss.output_index(output), ss.input_index(input)]))


@overload
def amplitude_ratio(
    model: Model,
    omega: float,
    *,
    hz: None = ...,
    output: str | None = ...,
    input: str | None = ...,
) -> float: ...
@overload
def amplitude_ratio(
    model: Model,
    omega: None = ...,
    *,
    hz: float,
    output: str | None = ...,
    input: str | None = ...,
) -> float: ...
@overload
def amplitude_ratio(
    model: Model,
    omega: npt.ArrayLike | None = ...,
    *,
    hz: npt.ArrayLike | None = ...,
    output: str | None = ...,
    input: str | None = ...,
) -> float | np.ndarray: ...


def amplitude_ratio(
    model: Model,
    omega: npt.ArrayLike | None = None,
    *,
    hz: npt.ArrayLike | None = None,
    output: str | None = None,
    input: str | None = None,
) -> float | np.ndarray:
    r"""Return :math:`A(\Omega)/A_0 = |H(j\Omega)|/|H(0)|` (4.8(d)), a float for a scalar frequency.

    Examples
    --------
    >>> from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction, Model
    >>> round(amplitude_ratio(BoundTransferFunction.from_coefficients([1], [0.2, 2.0]), 10.0), 6)
    0.707107
    """
    shape = np.shape(np.asarray(omega if omega is not None else hz))
    fr = frequency_response(
        model,
        None if omega is None else np.ravel(omega),
        hz=None if hz is None else np.ravel(hz),
        input=input,
    )
    ratio = np.abs(fr.H[_output_index(fr, output)]) / low_frequency_limit(
        model, output=output, input=input
    )
    return float(ratio[0]) if shape == () else ratio.reshape(shape)


@dataclass(frozen=True, slots=True, kw_only=True)
class Extremum:
    """A local extremum of one output's :math:`|H|`, with every output's :math:`|H|` there."""

    omega: float
    magnitude: float
    outputs: tuple[str, ...]
    magnitudes: tuple[float, ...]

    @property
    def hz(self) -> float:
        """The frequency in Hz."""
        return self.omega / (2 * np.pi)

    def magnitude_of(self, label: str) -> float:
        """Return :math:`|H|` of output ``label`` at this frequency."""
        if label not in self.outputs:
            msg = f"no output '{label}' (outputs: {', '.join(self.outputs)})"
            raise KeyError(msg)
        return self.magnitudes[self.outputs.index(label)]


@dataclass(frozen=True, slots=True, kw_only=True)
class Peaks:
    """Resonances (local maxima) and antiresonances (local minima) of one output's :math:`|H|`."""

    output: str
    resonances: tuple[Extremum, ...]
    antiresonances: tuple[Extremum, ...]


def _refine(
    evaluate: Callable[[np.ndarray], np.ndarray] | None,
    i: int,
    w: np.ndarray,
    mag: np.ndarray,
    j: int,
    highest: bool,
) -> float:
    """The extremum's frequency: Brent on |H|^2 with the model, else a parabola in log-log."""
    sign = -1.0 if highest else 1.0
    lo, hi = np.log(w[j - 1]), np.log(w[j + 1])
    if evaluate is None:
        x, y = np.log(w[j - 1 : j + 2]), np.log(mag[j - 1 : j + 2])
        a, b, _ = np.polyfit(x - x[1], y, 2)
        return (
            float(np.exp(x[1] + np.clip(-b / (2 * a), lo - x[1], hi - x[1]))) if a else float(w[j])
        )
    from scipy.optimize import minimize_scalar

    scale = mag[j] ** 2 or 1.0
    res = minimize_scalar(
        lambda x: sign * abs(evaluate(np.array([np.exp(x)]))[i, 0]) ** 2 / scale,
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-14},
    )
    return float(np.exp(res.x))


def peaks(
    response: FrequencyResponse | Model, output: str | None = None, *, input: str | None = None
) -> Peaks:
    """Return the resonances and antiresonances of one output, refined between samples.

    Parameters
    ----------
    response : FrequencyResponse or a bound model
        Sampled data (refined with its model when it has one) or a model
        (sampled on the default grid first, which includes every pole frequency).
    output : str, optional
        Whose :math:`|H|` is searched (needed when there are several outputs).
    input : str, optional
        The input, when ``response`` is a model with several.

    Returns
    -------
    Peaks
        Each :class:`Extremum` also carries the other outputs' :math:`|H|`
        (4.18: the motion of m2 where that of m1 is extreme).

    Examples
    --------
    >>> from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction, Model
    >>> (top,) = peaks(BoundTransferFunction.from_coefficients([1], [1, 1, 100])).resonances  # 4.17
    >>> round(top.omega, 6), round(top.magnitude, 6)  # sqrt(k/m - b^2/(2m^2)), 1/(b sqrt(k/m - b^2/4m^2))
    (9.974969, 0.100125)
    """
    fr = (
        response
        if isinstance(response, FrequencyResponse)
        else frequency_response(response, input=input)
    )
    i = _output_index(fr, output)
    order = np.argsort(fr.omega)
    w, H = fr.omega[order], fr.H[:, order]
    mag = np.abs(H[i])
    evaluate = _evaluator(fr.model, fr.input)[0] if fr.model is not None else None
    found: dict[bool, list[Extremum]] = {True: [], False: []}
    tol = 1 + 1e-10
    for j in range(1, w.size - 1):
        if w[j - 1] <= 0:
            continue
        highest = mag[j] > mag[j - 1] * tol and mag[j] * tol >= mag[j + 1]
        if not (highest or (mag[j] * tol < mag[j - 1] and mag[j] <= mag[j + 1] * tol)):
            continue
        wj = _refine(evaluate, i, w, mag, j, highest)
        if evaluate is not None:
            here = np.abs(evaluate(np.array([wj]))[:, 0])
        else:
            here = np.array([np.interp(wj, w, np.abs(h)) for h in H])
        found[highest].append(
            Extremum(
                omega=wj,
                magnitude=float(here[i]),
                outputs=fr.outputs,
                magnitudes=tuple(float(x) for x in here),
            )
        )
    return Peaks(
        output=fr.outputs[i], resonances=tuple(found[True]), antiresonances=tuple(found[False])
    )
