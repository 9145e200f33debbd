"""Conversions between representations of a bound linear model.

To python-control and scipy.signal (:func:`to_control`, :func:`to_scipy`,
which import those libraries inside the functions); and within eomgen: exact
coefficients to accurate roots (:func:`coefficients_and_roots`), a state
space to its poles, zeros and DC gain, a transfer function to a balanced
state-space realization (:func:`realization`) and to its straight-line Bode
magnitude (:func:`asymptotes`).

Examples
--------
>>> from eomgen.numeric.bind import BoundTransferFunction
>>> H = BoundTransferFunction.from_coefficients([1], [500, 2000, 5e4], input="F", output="z")
>>> G = to_control(H)
>>> G.input_labels, G.output_labels, G.den[0][0].tolist()
(['F'], ['z'], [1.0, 4.0, 100.0])
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import sympy as sp

from eomgen.errors import ModelError
from eomgen.linear import LinearModel, TransferFunction
from eomgen.notation import s
from eomgen.numeric.bind import BoundLinearModel, BoundTransferFunction
from eomgen.numeric.response import as_state_space
from eomgen.numeric.results import BoundStateSpace

__all__ = [
    "Asymptotes",
    "BreakFrequency",
    "Segment",
    "asymptotes",
    "coefficients_and_roots",
    "dc_gain",
    "poles",
    "realization",
    "to_control",
    "to_scipy",
    "zeros",
]


def _kind(bound: Any) -> str:
    if isinstance(bound, BoundTransferFunction):
        return "tf"
    if isinstance(bound, BoundStateSpace | BoundLinearModel):
        return "ss"
    msg = f"expected a bound transfer function or state space (see eomgen.bind), not {type(bound).__name__}"
    raise TypeError(msg)


def to_control(bound: Any) -> Any:
    """Return the python-control form of a bound model, with its signal names.

    Parameters
    ----------
    bound : BoundTransferFunction, BoundStateSpace or BoundLinearModel
        A bound linear model (a linear model goes through its state space with
        every coordinate as an output).

    Returns
    -------
    control.TransferFunction or control.StateSpace
    """
    import control

    if _kind(bound) == "tf":
        return control.tf(
            list(bound.num),
            list(bound.den),
            inputs=[bound.input],
            outputs=[bound.output],
            name=bound.title or None,
        )
    ss = bound if isinstance(bound, BoundStateSpace) else bound.state_space()
    return control.ss(
        ss.A,
        ss.B,
        ss.C,
        ss.D,
        inputs=list(ss.inputs),
        outputs=list(ss.outputs),
        states=list(ss.states),
        name=ss.title or None,
    )


def to_scipy(bound: Any) -> Any:
    """Return the :class:`scipy.signal.lti` form of a bound model.

    Examples
    --------
    >>> from eomgen.numeric.bind import BoundTransferFunction
    >>> sys = to_scipy(BoundTransferFunction.from_coefficients([1], [1, 1]))
    >>> type(sys).__name__, sys.poles.tolist()
    ('TransferFunctionContinuous', [-1.0])
    """
    from scipy import signal

    if _kind(bound) == "tf":
        return signal.lti(np.asarray(bound.num), np.asarray(bound.den))
    ss = bound if isinstance(bound, BoundStateSpace) else bound.state_space()
    return signal.lti(ss.A, ss.B, ss.C, ss.D)


def dc_gain(model: Any) -> Any:
    """Return the DC gain: a matrix for a state space, a number for a transfer function.

    For a singular :math:`A` the limit :math:`s \\to 0` is taken (Richardson
    extrapolation of two nearby evaluations): finite where the pole at the
    origin cancels (python-control #640), ``inf`` where it does not.
    """
    if isinstance(model, TransferFunction | BoundTransferFunction):
        return model.dc_gain()
    ss = as_state_space(model)
    A, B, C, D = ss.A, ss.B, ss.C, ss.D
    if ss.n_states == 0:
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


def poles(model: Any) -> Any:
    """Return the poles (rad/s): a numpy array for a bound model, sympy roots for a symbolic one."""
    if isinstance(model, TransferFunction):
        return model.poles()
    if isinstance(model, BoundTransferFunction):
        return model.poles
    if isinstance(model, BoundLinearModel) and isinstance(model.source, LinearModel):
        from eomgen.numeric.large import EXACT_ORDER, path_model_poles

        fast = path_model_poles(model, model.source) if model.source.order > EXACT_ORDER else None
        if fast is not None:  # a large chain: no dense 2N x 2N eigenproblem
            return fast
    return as_state_space(model).poles()


def zeros(model: Any, *, input: str | None = None, output: str | None = None) -> Any:
    """Return the zeros of one input-output pair (transmission zeros of a state space)."""
    if isinstance(model, TransferFunction):
        return model.zeros()
    if isinstance(model, BoundTransferFunction):
        return model.zeros
    from scipy.linalg import eigvals

    ss = as_state_space(model)
    i, k, n = ss.output_index(output), ss.input_index(input), ss.n_states
    pencil = np.block([[ss.A, ss.B[:, k : k + 1]], [ss.C[i : i + 1], ss.D[i : i + 1, k : k + 1]]])
    with np.errstate(divide="ignore", invalid="ignore"):
        z = eigvals(pencil, np.diag([1.0] * n + [0.0]))
    size = max(1.0, np.abs(ss.A).max(initial=0))
    z = z[np.isfinite(z) & (np.abs(z) < 1e10 * size)]
    return z[np.lexsort((-z.imag, -z.real))]


def realization(tf: Any) -> tuple[np.ndarray, ...]:
    """Return ``(A, B, C, D)`` of a proper transfer function: companion form, then balanced.

    Raises
    ------
    ModelError
        If the numerator's degree exceeds the denominator's (the output would
        need derivatives of the input).
    """
    from scipy.linalg import matrix_balance

    num, den = np.asarray(tf.num, float), np.asarray(tf.den, float)
    n = len(den) - 1
    if len(num) > n + 1:
        msg = (
            f"{tf.output}/{tf.input} is improper (numerator of higher degree): no state-space form"
        )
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


def _poly(expr: sp.Expr) -> sp.Poly | None:
    try:
        return sp.Poly(expr, s, domain=sp.QQ)
    except (sp.polys.polyerrors.PolynomialError, sp.polys.polyerrors.CoercionFailed):
        return None


def _roots(P: sp.Poly) -> list[complex]:
    """Roots of an exact polynomial: square-free parts, each solved at 40 digits."""
    import mpmath

    out: list[complex] = []
    for f, mult in P.sqf_list()[1]:
        c = f.all_coeffs()
        if f.degree() == 1:
            found = [complex(-c[1] / c[0])]
        else:
            with mpmath.workdps(40):
                try:
                    r = mpmath.polyroots(
                        [mpmath.mpf(x.p) / x.q for x in c], maxsteps=400, extraprec=200
                    )
                except mpmath.libmp.NoConvergence:  # pragma: no cover - very clustered roots
                    r = np.roots([float(x) for x in c])
                found = [complex(z) for z in r]
        out += found * mult
    return sorted(out, key=lambda z: (-z.real, -z.imag))


def coefficients_and_roots(num: sp.Expr, den: sp.Expr) -> tuple[Any, ...]:
    """Return ``(num, den, zeros, poles, gain)`` of ``num/den`` in s, reduced, with a monic denominator.

    With rational coefficients the common factors are cancelled exactly and the
    roots are found at 40 digits from the square-free factors, so that repeated
    and clustered roots keep full double precision.

    Examples
    --------
    >>> n, d, z, p, k = coefficients_and_roots(s + 1, (s + 1) * (s**2 + 2 * s + 1))
    >>> d, p.tolist(), k
    ([1.0, 2.0, 1.0], [(-1+0j), (-1+0j)], 1.0)
    """
    P, Q = _poly(num), _poly(den)
    if P is not None and Q is not None and not Q.is_zero:
        g = P.gcd(Q)
        P, Q = P.quo(g), Q.quo(g)
        P, Q = P * (1 / Q.LC()), Q.monic()
        num_c = [float(c) for c in P.all_coeffs()]
        den_c = [float(c) for c in Q.all_coeffs()]
        zeros = _roots(P) if not P.is_zero else []
        poles = _roots(Q)
        gain = float(P.LC()) if not P.is_zero else 0.0
    else:  # irrational coefficients: double precision
        num_c, den_c = (
            [complex(c).real for c in sp.Poly(sp.N(e, 30), s).all_coeffs()] for e in (num, den)
        )
        lead = den_c[0]
        num_c, den_c = [c / lead for c in num_c], [c / lead for c in den_c]
        zeros, poles = list(np.roots(num_c)), list(np.roots(den_c))
        gain = next((c for c in num_c if c != 0), 0.0)
    return (num_c, den_c, np.array(zeros, dtype=complex), np.array(poles, dtype=complex), gain)


@dataclass(frozen=True, slots=True)
class BreakFrequency:
    """A corner of the straight-line Bode magnitude: a real root or a complex pair (rad/s)."""

    omega: float
    kind: str  # "pole" or "zero"
    order: int  # 1 for a real root, 2 for a complex pair
    damping_ratio: (
        float  # -Re(root)/|root|: 1 for a stable real root, negative in the right half-plane
    )

    @property
    def hz(self) -> float:
        """The frequency in Hz."""
        return self.omega / (2 * np.pi)


@dataclass(frozen=True, slots=True)
class Segment:
    """One straight piece of the asymptotic magnitude, from ``omega_from`` to ``omega_to`` (rad/s)."""

    omega_from: float
    omega_to: float
    slope_db_per_decade: float
    magnitude_from: float  # the asymptote's |H| at omega_from (0 or inf at omega = 0 with a slope)


@dataclass(frozen=True, slots=True, eq=False)
class Asymptotes:
    r"""The straight-line (asymptotic) Bode magnitude :math:`|k|\prod\max(\omega,|z|)/\prod\max(\omega,|p|)`."""

    gain: float
    zeros: np.ndarray
    poles: np.ndarray
    breaks: tuple[BreakFrequency, ...]
    segments: tuple[Segment, ...]

    @property
    def break_frequencies(self) -> np.ndarray:
        """The distinct break frequencies (rad/s), ascending."""
        return np.unique([b.omega for b in self.breaks])

    def magnitude(self, omega: Any) -> np.ndarray:
        """Return the asymptotic :math:`|H|` at ``omega`` (rad/s)."""
        w = np.asarray(omega, dtype=float)
        out = np.full(w.shape, abs(self.gain))
        with np.errstate(divide="ignore", invalid="ignore"):
            for z in self.zeros:
                out = out * np.maximum(w, abs(z))
            for p in self.poles:
                out = out / np.maximum(w, abs(p))
        return out


def asymptotes(tf: Any) -> Asymptotes:
    """Return the break frequencies and straight-line segments of a bound transfer function's magnitude.

    Each nonzero real root breaks the slope by 20 dB/decade at its :math:`|r|`,
    each complex pair by 40 dB/decade at its natural frequency :math:`|r|`;
    roots at s = 0 set the slope at low frequency (4.8(e)).

    Examples
    --------
    >>> from eomgen.numeric.bind import BoundTransferFunction
    >>> a = asymptotes(BoundTransferFunction.from_coefficients([1], [0.2, 2.0]))  # 1/(I s + 2b)
    >>> a.break_frequencies.tolist(), [g.slope_db_per_decade for g in a.segments]
    ([10.0], [0.0, -20.0])
    """
    if not isinstance(tf, BoundTransferFunction):
        msg = f"asymptotes() needs a bound transfer function (eomgen.bind(H, ...)), not {type(tf).__name__}"
        raise TypeError(msg)
    roots = [(z, "zero") for z in tf.zeros] + [(p, "pole") for p in tf.poles]
    size = max([1.0, *(abs(r) for r, _ in roots)])
    breaks = sorted(
        (
            BreakFrequency(
                float(abs(r)),
                kind,
                2 if abs(r.imag) > 1e-12 * abs(r) else 1,
                float(-r.real / abs(r)),
            )
            for r, kind in roots
            if abs(r) > 1e-12 * size and r.imag >= -1e-12 * abs(r)
        ),
        key=lambda b: b.omega,
    )
    origin = sum((1 if kind == "zero" else -1) for r, kind in roots if abs(r) <= 1e-12 * size)
    result = Asymptotes(tf.gain, tf.zeros, tf.poles, tuple(breaks), ())
    edges = [0.0, *np.unique([b.omega for b in breaks]).tolist(), np.inf]
    slope, segments = 20.0 * origin, []
    for lo, hi in itertools.pairwise(edges):
        slope += 20.0 * sum(
            b.order * (1 if b.kind == "zero" else -1) for b in breaks if b.omega == lo
        )
        segments.append(Segment(lo, hi, slope, float(result.magnitude(lo))))
    return replace(result, segments=tuple(segments))
