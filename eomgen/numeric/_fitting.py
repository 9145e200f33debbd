r"""The numeric core of data fits in :mod:`eomgen.numeric.identify` (private).

* :func:`select` turns a System, LinearModel or StateSpace into the symbolic
  state space of one input and the chosen outputs.
* :func:`numeric` lambdifies its matrices once, as functions of a parameter vector.
* :func:`simulate` integrates :math:`\dot x = Ax + Bu`, :math:`y = Cx + Du` exactly
  for inputs linear between samples (the first-order hold of
  :mod:`eomgen.numeric.hold`, as :func:`scipy.signal.lsim`): one
  :func:`~eomgen.numeric.hold.first_order_hold` per step size and a
  modal recursion run by :func:`scipy.signal.lfilter` (a plain loop when the
  modes are nearly defective). It is called hundreds of times per fit, so it
  works on plain arrays; the fitted response itself comes from
  :mod:`eomgen.numeric.response`.
* :func:`frequency` evaluates :math:`C(j\omega I - A)^{-1}B + D`, batched.
* :func:`least_squares_log` fits log-parameters and returns the Jacobian at the
  solution by central differences; :func:`covariance` checks its rank.

Examples
--------
>>> A, B = np.array([[-1.0]]), np.array([[1.0]])
>>> y = simulate(A, B, np.eye(1), np.zeros((1, 1)), np.linspace(0, 5, 51), np.ones((51, 1)), None)
>>> bool(abs(y[0, -1] - (1 - np.exp(-5))) < 1e-12)
True
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import sympy as sp

from eomgen.derivation import Step, derive
from eomgen.errors import IdentificationError, ModelError, UnboundParameterError
from eomgen.linear import LinearModel, StateSpace, linearize, output, state_space
from eomgen.model import System
from eomgen.notation import equation, parameter
from eomgen.numeric._behaviour import roles, si
from eomgen.numeric.bind import bind
from eomgen.numeric.hold import first_order_hold
from eomgen.numeric.units import unit_of_quantity

__all__ = [
    "covariance",
    "finish",
    "frequency",
    "initial_state",
    "least_squares_log",
    "numeric",
    "prepare",
    "select",
    "simulate",
    "uniform_step",
]

Matrices = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
_RANK_RTOL = 1e-7  # singular values below this fraction of the largest count as zero


def select(
    model: System | LinearModel | StateSpace, input: str | None, outputs: Sequence[str]
) -> tuple[StateSpace, tuple[str, ...]]:
    """Return the state space from ``input`` (None: no input) to ``outputs``, and the outputs' SI units."""
    if isinstance(model, System):
        model = linearize(derive(model).eom)
    if isinstance(model, LinearModel):
        ss = state_space(model, outputs=list(outputs), inputs=[input] if input else [])
        units = tuple(unit_of_quantity(output(model, o).quantity) for o in outputs)
        return ss, units
    missing = [o for o in outputs if o not in model.outputs]
    if missing or (input and input not in model.inputs):
        what = f"output {missing[0]!r}" if missing else f"input {input!r}"
        msg = f"the state space has no {what} (inputs: {', '.join(model.inputs)}; outputs: {', '.join(model.outputs)})"
        raise ModelError(msg)
    rows = [model.outputs.index(o) for o in outputs]
    cols = [model.inputs.index(input)] if input else []
    B = model.B.extract(list(range(model.n_states)), cols) if cols else sp.zeros(model.n_states, 0)
    D = model.D.extract(rows, cols) if cols else sp.zeros(len(rows), 0)
    ss = StateSpace(
        model.A,
        sp.ImmutableMatrix(B),
        sp.ImmutableMatrix(model.C.extract(rows, list(range(model.n_states)))),
        sp.ImmutableMatrix(D),
        model.states,
        (input,) if input else (),
        tuple(outputs),
        model.system_name,
        model.state_labels,
        tuple(model.quantities[r] for r in rows) if model.quantities else (),
    )
    return ss, tuple(unit_of_quantity(q) for q in ss.quantities) or ("",) * len(outputs)


def numeric(ss: StateSpace, symbols: Sequence[sp.Symbol]) -> Callable[[np.ndarray], Matrices]:
    """Return a function of the parameter vector giving the numeric A, B, C, D (one input column at least)."""
    n, p = ss.n_states, len(ss.outputs)
    B = ss.B if ss.B.shape[1] else sp.zeros(n, 1)
    D = ss.D if ss.D.shape[1] else sp.zeros(p, 1)
    f = sp.lambdify(
        [list(symbols)], [sp.Matrix(ss.A), sp.Matrix(B), sp.Matrix(ss.C), sp.Matrix(D)], "numpy"
    )

    def matrices(values: np.ndarray) -> Matrices:
        A, Bn, C, Dn = (np.asarray(X, dtype=float) for X in f(values))
        return A.reshape(n, n), Bn.reshape(n, -1), C.reshape(p, n), Dn.reshape(p, -1)

    return matrices


def _recurse(Phi: np.ndarray, drive: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """Return x_k with x_0 = x0 and x_{k+1} = Phi x_k + drive_k."""
    from scipy.signal import lfilter

    lam, V = np.linalg.eig(Phi)
    if np.linalg.cond(V) < 1e8:
        e = np.vstack(
            [np.linalg.solve(V, x0.astype(complex)), np.linalg.solve(V, drive.T.astype(complex)).T]
        )
        z = np.column_stack([lfilter([1.0], [1.0, -lam[i]], e[:, i]) for i in range(len(lam))])
        return (z @ V.T).real
    x = np.empty((len(drive) + 1, len(x0)))
    x[0] = x0
    for k, d in enumerate(drive):
        x[k + 1] = Phi @ x[k] + d
    return x


#: Sample times within this fraction of the largest |t| of a uniform grid are that grid.
UNIFORM = 1e-6


def uniform_step(t: np.ndarray) -> float | None:
    """Return the step of ``t`` when its samples are a uniform grid to the precision printed, else None.

    A CSV holds times rounded to some digits (``%.6g``: 99.9999 s beside a step
    of 1e-4 s), so the printed steps differ where the grid does not. The
    times are taken as the uniform grid t0 + k h, h = (t_end - t0)/(N - 1), when
    every sample is within ``UNIFORM`` times the largest |t| of it and within
    half a step (the grid has the same samples in the same order).

    Examples
    --------
    >>> t = np.round(np.linspace(0, 100, 1_000_001), 4)  # printed with 6 digits
    >>> uniform_step(t)
    0.0001
    >>> uniform_step(np.array([0.0, 1.0, 3.0])) is None
    True
    """
    if len(t) < 2:
        return None
    h = (float(t[-1]) - float(t[0])) / (len(t) - 1)
    if not h > 0:
        return None
    grid = float(t[0]) + h * np.arange(len(t))
    worst = float(np.abs(t - grid).max())
    scale = float(np.abs(t).max())
    return h if worst <= min(UNIFORM * scale, 0.5 * h) else None


def simulate(
    A: np.ndarray,
    B: np.ndarray,
    C: np.ndarray,
    D: np.ndarray,
    t: np.ndarray,
    u: np.ndarray,
    x0: np.ndarray | None,
) -> np.ndarray:
    """Return the outputs (n_out, N) for input samples ``u`` (N, m) held linear between samples."""
    n = A.shape[0]
    x0 = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float)
    dt = np.diff(t)
    step = uniform_step(t)
    if step is not None:
        Phi, G0, G1 = first_order_hold(A, B, step)
        x = _recurse(Phi, u[:-1] @ G0.T + u[1:] @ G1.T, x0)
    else:
        x = np.empty((len(t), n))
        x[0] = x0
        cache: dict[float, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        keys = np.round(dt, 12).tolist()
        for k, (h, key) in enumerate(zip(dt.tolist(), keys, strict=True)):
            Phi, G0, G1 = cache.get(key) or cache.setdefault(key, first_order_hold(A, B, h))
            x[k + 1] = Phi @ x[k] + G0 @ u[k] + G1 @ u[k + 1]
    return C @ x.T + D @ u.T


def frequency(
    A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, omega: np.ndarray
) -> np.ndarray:
    r"""Return :math:`H(j\omega)` of the first input, shape (n_out, len(omega))."""
    n = A.shape[0]
    Z = 1j * omega[:, None, None] * np.eye(n) - A
    X = np.linalg.solve(Z, np.broadcast_to(B[:, :1].astype(complex), (len(omega), n, 1)))
    return (C @ X)[:, :, 0].T + D[:, :1]


def _jacobian(
    fun: Callable[[np.ndarray], np.ndarray], theta: np.ndarray, h: float = 1e-5
) -> np.ndarray:
    cols = []
    for i in range(len(theta)):
        e = np.zeros_like(theta)
        e[i] = h
        cols.append((fun(theta + e) - fun(theta - e)) / (2 * h))
    return np.column_stack(cols)


def least_squares_log(
    fun: Callable[[np.ndarray], np.ndarray], p0: np.ndarray
) -> tuple[np.ndarray, np.ndarray, Any]:
    """Minimize ``|fun(log p)|²`` from ``p0``; return p, the Jacobian in log p, and scipy's result."""
    from scipy.optimize import least_squares

    def safe(theta: np.ndarray) -> np.ndarray:
        r = fun(theta)
        return np.where(np.isfinite(r), r, 1e150)

    res = least_squares(safe, np.log(p0), method="trf", x_scale=1.0)
    return np.exp(res.x), _jacobian(safe, res.x), res


def covariance(J: np.ndarray, residuals: np.ndarray, names: Sequence[str]) -> np.ndarray:
    """Return the covariance of the log-parameters, or raise when the Jacobian is rank deficient."""
    n, p = J.shape
    if n <= p:
        msg = f"{n} residuals cannot determine {p} parameters ({', '.join(names)})"
        raise IdentificationError(msg)
    norms = np.linalg.norm(J, axis=0)
    dead = [names[i] for i in range(p) if norms[i] <= _RANK_RTOL * max(norms.max(), 1e-300)]
    if dead:
        msg = (
            f"not identifiable from this data: the response does not depend on {', '.join(dead)}; "
            "fix them, or record data that shows them"
        )
        raise IdentificationError(msg)
    _, sv, Vt = np.linalg.svd(
        J / norms, full_matrices=False
    )  # columns scaled: relative sensitivities
    small = [i for i in range(p) if sv[i] < _RANK_RTOL * sv[0]]
    if small:
        N = Vt[small] / norms  # null directions of the log-parameters
        N = N / np.take_along_axis(N, np.abs(N).argmax(axis=1)[:, None], axis=1)
        v, null = N[0], np.abs(N).max(axis=0)
        bad = [i for i in range(p) if null[i] > 0.1]
        who = ", ".join(names[i] for i in bad)
        powers = ", ".join(f"λ^{v[i]:.2g}" for i in bad)
        msg = (
            f"not identifiable from this data: {who} cannot be told apart (multiplying them by "
            f"{powers}, for any λ > 0, leaves the response unchanged); fix one of them, or "
            "record data that shows it"
        )
        raise IdentificationError(msg)
    Vn = Vt / norms  # back to the unscaled log-parameters
    s2 = float(residuals @ residuals) / (n - p)
    return s2 * (Vn.T / sv**2) @ Vn


def prepare(
    model: System | LinearModel | StateSpace,
    input: str | None,
    outputs: Sequence[str] | None,
    fit: Sequence[str],
    values: Mapping[str, float | str] | None,
    initial: Mapping[str, float | str] | None,
    *,
    from_data: bool = False,
) -> tuple:  # type: ignore[type-arg]
    """Select the state space and split its parameters into fitted (with guesses) and fixed.

    With ``from_data``, fitted parameters given no guess in ``initial`` get NaN
    in the starting vector (to be read from the record), and declared values
    are not used as guesses.
    """
    if isinstance(fit, str):
        fit = [f.strip() for f in fit.split(",") if f.strip()]
    system = (
        model
        if isinstance(model, System)
        else getattr(getattr(model, "reduction", None), "system", None)
    )
    if outputs is None and isinstance(model, StateSpace):
        outputs = model.outputs
    elif outputs is None:
        outputs = (system.outputs or system.node_names) if system is not None else model.names  # type: ignore[union-attr]
    outputs = [outputs] if isinstance(outputs, str) else list(outputs)
    ss, units = select(model, input, outputs)
    known_roles = roles(system) if system is not None else {}
    declared = {p.name: p.value for p in system.parameters if p.value is not None} if system else {}
    fixed = declared | si(values, known_roles, "value")
    given = si(initial, known_roles, "initial guess")
    guess = ({n: v for n, v in fixed.items() if n not in fit} if from_data else fixed) | given
    symbols = sorted(
        ss.A.free_symbols | ss.B.free_symbols | ss.C.free_symbols | ss.D.free_symbols,
        key=lambda x: x.name,
    )
    names = [x.name for x in symbols]
    for name in fit:
        if name not in names:
            msg = f"cannot fit {name!r}: it is not a parameter of this response (parameters: {', '.join(names)})"
            raise ModelError(msg)
        if (name in guess and not guess[name] > 0) or (name not in guess and not from_data):
            msg = (
                f"give a positive initial guess for {name!r}: on the command line "
                f"--set {name}=VALUE, in Python the initial mapping of the fit"
            )
            raise ModelError(msg)
    rest = [n for n in names if n not in fit]
    unbound = [n for n in rest if n not in fixed]
    if unbound:
        msg = f"no values for {', '.join(unbound)}: give them (values= or --set) or fit them"
        raise UnboundParameterError(msg)
    order = [symbols[names.index(n)] for n in [*fit, *rest]]
    p0 = np.array([guess.get(n, np.nan) for n in fit], dtype=float)
    return (
        ss,
        tuple(outputs),
        units,
        numeric(ss, order),
        p0,
        np.array([fixed[n] for n in rest]),
        list(fit),
        {n: fixed[n] for n in rest},
        {n: fixed[n] for n in fit if n in fixed},
    )


def finish(
    ss: StateSpace,
    units: tuple[str, ...],
    fit: list[str],
    fixed: dict[str, float],
    p: np.ndarray,
    J: np.ndarray,
    r: np.ndarray,
    res: Any,
    what: str,
) -> dict[str, Any]:
    """Return the fields of a Fit: estimates, standard errors, covariance, fitted model and steps."""
    from dataclasses import replace

    cov = covariance(J, r, fit)
    values = tuple(zip(fit, map(float, p), strict=True))
    stderr = tuple(zip(fit, map(float, np.sqrt(np.diag(cov)) * p), strict=True))
    model = bind(ss, dict(fixed) | dict(values))
    if any(units):
        model = replace(model, units=units)
    text = "; ".join(
        f"{n} = {v:.4g} ± {e:.2g}" for (n, v), (_, e) in zip(values, stderr, strict=True)
    )
    steps = (
        Step(
            "Least squares",
            (
                f"The parameters {', '.join(fit)} are fitted to {what} by least squares on their "
                "logarithms (so they stay positive); the standard errors come from the Jacobian at "
                "the solution, scaled by the residual variance."
            ),
            kind="identification",
        ),
        Step(
            "Estimates",
            text + ".",
            tuple(equation(parameter(n), sp.Float(v, 4)) for n, v in values),
            kind="result",
        ),
    )
    return {
        "values": values,
        "stderr": stderr,
        "model": model,
        "cost": float(res.cost),
        "success": bool(res.success),
        "message": str(res.message),
        "fixed": tuple(fixed.items()),
        "covariance": cov * np.outer(p, p),
        "steps": steps,
    }


def initial_state(
    ss: StateSpace, x0: Mapping[str, float] | Sequence[float] | None
) -> np.ndarray | None:
    """Return the initial state vector from labels (``{"x": 0.1}``) or a sequence in state order."""
    if x0 is None:
        return None
    if isinstance(x0, Mapping):
        wrong = [k for k in x0 if k not in ss.state_labels]
        if wrong:
            msg = f"x0: no state {wrong[0]!r} (states: {', '.join(ss.state_labels)})"
            raise ModelError(msg)
        x0 = [float(x0.get(label, 0.0)) for label in ss.state_labels]
    out = np.asarray(x0, dtype=float)
    if out.shape != (ss.n_states,):
        msg = f"x0 has {out.size} values; the states are {', '.join(ss.state_labels)}"
        raise ModelError(msg)
    return out
