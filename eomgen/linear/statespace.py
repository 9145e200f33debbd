r"""Symbolic state space :math:`\dot x = Ax + Bu`, :math:`y = Cx + Du` from a linear model.

The coordinates split three ways. *Inertial* ones (a nonzero row of
:math:`M`) give two states, position and velocity. *Massless* ones with
damping (a spring in series with a damper) give one state, their position,
from a first-order equation. Massless ones with neither mass nor damping are
eliminated by static condensation. Inputs that enter through their rates (a
damper on a prescribed motion) are absorbed by the standard change of state
:math:`\tilde x = x - B_1 u`, so the realization stays proper.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from eomgen import display
from eomgen.errors import ModelError
from eomgen.linear.mck import LinearModel
from eomgen.linear.outputs import Output, output
from eomgen.notation import latex, t

__all__ = ["StateSpace", "state_space"]


@dataclass(frozen=True, slots=True)
class StateSpace:
    """A symbolic state-space model with labelled states, inputs and outputs.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
    ...                         eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
    >>> ss = state_space(linearize(eg.derive(car).eom), outputs=["z"])
    >>> m, c, k = sp.symbols("m c k", positive=True)
    >>> ss.A == sp.Matrix([[0, 1], [-k / m, -c / m]])
    True
    """

    A: sp.ImmutableMatrix
    B: sp.ImmutableMatrix
    C: sp.ImmutableMatrix
    D: sp.ImmutableMatrix
    states: tuple[sp.Expr, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    system_name: str = ""
    state_labels: tuple[str, ...] = ()

    @property
    def n_states(self) -> int:
        """The number of states."""
        return self.A.shape[0]

    def subs(self, values: dict) -> StateSpace:  # type: ignore[type-arg]
        """Return the model with parameters substituted."""
        return StateSpace(
            *(sp.ImmutableMatrix(X.xreplace(values)) for X in (self.A, self.B, self.C, self.D)),
            self.states,
            self.inputs,
            self.outputs,
            self.system_name,
            self.state_labels,
        )

    def _repr_latex_(self) -> str:
        x = sp.Matrix(self.states)
        u = sp.Matrix([sp.Function(n)(t) for n in self.inputs])
        return (
            rf"$$\begin{{aligned}} \dot{{x}} &= {latex(self.A)} x + {latex(self.B)} u \\ "
            rf"y &= {latex(self.C)} x + {latex(self.D)} u \end{{aligned}}$$ with $x = {latex(x)}$, "
            rf"$u = {latex(u)}$"
        )

    def __str__(self) -> str:
        """The plain-text rendering (``eomgen ... --format text``); see :mod:`eomgen.display`."""
        return display.text(self)

    def _repr_html_(self) -> str:
        """HTML with MathML for Jupyter; see :mod:`eomgen.display`."""
        return display.html(self)


def _simplify_matrix(X: sp.Matrix) -> sp.ImmutableMatrix:
    return sp.ImmutableMatrix(X.applyfunc(lambda e: sp.factor(sp.cancel(e)) if e != 0 else e))


def state_space(
    lin: LinearModel,
    outputs: list[str | Output] | None = None,
    inputs: list[str] | None = None,
) -> StateSpace:
    r"""Return the state-space form of ``lin`` for the chosen outputs and inputs.

    Parameters
    ----------
    lin : LinearModel
        The linear model.
    outputs : list of str or Output, optional
        Output specifications (default: every coordinate).
    inputs : list of str, optional
        Input names (default: every input; the positions of velocity-driven
        nodes are replaced by their velocity inputs).

    Returns
    -------
    StateSpace

    Raises
    ------
    ModelError
        When the massless part is singular (a node held by nothing) or an
        output needs an input derivative that the realization cannot supply.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> s2 = eg.System("series", (eg.Mass("M", at="x"), eg.Force("F", at="x"),
    ...     eg.Spring("K", between=("x", "y")), eg.Damper("C", between=("y", eg.GROUND))))
    >>> state_space(linearize(eg.derive(s2).eom), outputs=["x"]).n_states
    3
    """
    n = lin.n
    M, Cm, K = (sp.Matrix(X) for X in (lin.M, lin.C, lin.K))
    rate_of = dict(lin.rates)
    all_inputs = [u.func.__name__ for u in lin.inputs if u not in rate_of]
    chosen = inputs if inputs is not None else all_inputs
    cols = [lin.input_index(name) for name in chosen]
    # Input matrices in terms of the chosen inputs; a velocity-driven position w enters
    # as the integral of v: treat w as an extra integrator state when it is used.
    B0, B1, B2 = (sp.Matrix(X) for X in (lin.B0, lin.B1, lin.B2))
    inertial = [i for i in range(n) if any(M[i, j] != 0 for j in range(n))]
    rest = [i for i in range(n) if i not in inertial]
    damped = [i for i in rest if any(Cm[i, j] != 0 for j in rest)]
    static = [i for i in rest if i not in damped]
    for i in static:
        if any(Cm[i, j] != 0 for j in range(n)):
            msg = f"'{lin.names[i]}' is massless and damped only through inertial coordinates; not supported"
            raise ModelError(msg)
    integrators = [
        w
        for w, v in lin.rates
        if w in lin.inputs
        and any(X[i, lin.inputs.index(w)] != 0 for X in (B0, B1, B2) for i in range(n))
    ]
    # Build G(x, u): write the equations as E * d/dt [p, z, pdot, w] = F [p, z, pdot, w] + G u + H u'
    p, z, w_ = inertial, damped, static

    def sub(X: sp.Matrix, rows: list[int], cols_: list[int]) -> sp.Matrix:
        return X.extract(rows, cols_) if rows and cols_ else sp.zeros(len(rows), len(cols_))

    Bc0 = sp.Matrix.hstack(*[B0[:, k] for k in cols]) if cols else sp.zeros(n, 0)
    Bc1 = sp.Matrix.hstack(*[B1[:, k] for k in cols]) if cols else sp.zeros(n, 0)
    Bc2 = sp.Matrix.hstack(*[B2[:, k] for k in cols]) if cols else sp.zeros(n, 0)
    # velocity inputs: B0 column of w (position of a velocity-driven node) acts on its
    # integral; add integrator states for them.
    wcols = [lin.inputs.index(w) for w in integrators]
    Bw = sp.Matrix.hstack(*[B0[:, k] for k in wcols]) if wcols else sp.zeros(n, 0)
    Bw1 = sp.Matrix.hstack(*[B1[:, k] for k in wcols]) if wcols else sp.zeros(n, 0)
    if any(Bc2[i, j] != 0 for i in range(n) for j in range(Bc2.shape[1])):
        msg = "inputs that enter through their second derivative are not supported in state space"
        raise ModelError(msg)
    # static condensation: K_ww w = -K_wp p - K_wz z + B_w u (+ B_w1 u' must vanish)
    if w_:
        Kww = sub(K, w_, w_)
        if Kww.det() == 0:
            msg = "a massless, undamped node is not held by any spring: the model is singular"
            raise ModelError(msg)
        Kww_inv = Kww.inv()
        if any(e != 0 for e in sub(Bc1, w_, list(range(Bc1.shape[1])))):
            msg = "a massless, undamped node is driven by an input rate; not supported"
            raise ModelError(msg)
    nx = len(p) * 2 + len(z) + len(integrators)
    m = len(cols)
    # Unknown vector ordering: states x = [p, z, pdot, wint]
    idx_p = list(range(len(p)))
    idx_z = list(range(len(p), len(p) + len(z)))
    idx_v = list(range(len(p) + len(z), 2 * len(p) + len(z)))
    idx_w = list(range(2 * len(p) + len(z), nx))
    # q = S x + T u   for the non-static coordinates; static w = Ws x + Wu u
    Sq = sp.zeros(n, nx)
    Tq = sp.zeros(n, m)
    Sv = sp.zeros(n, nx)  # qdot = Sv x + Tv u  (for p: velocity states; z: from first-order eq.)
    Tv = sp.zeros(n, m)
    for a, i in enumerate(p):
        Sq[i, idx_p[a]] = 1
        Sv[i, idx_v[a]] = 1
    for a, i in enumerate(z):
        Sq[i, idx_z[a]] = 1
    U = sp.Matrix.hstack(Bc0, Bw) if wcols else Bc0  # forcing coefficient on [u, w_int]
    # express forcing from q and qdot: f = -C qdot - K q + Bc0 u + Bc1 u' + Bw wint + Bw1 v
    if w_:
        # w = Kww^-1 ( -K_w,nonstatic q_ns + B_w u + Bw_w wint )
        ns = p + z
        Ws = -Kww_inv * sub(K, w_, ns) * Sq.extract(ns, list(range(nx)))
        Ws += Kww_inv * (
            sub(Bw, w_, list(range(Bw.shape[1])))
            * sp.Matrix.hstack(*[sp.eye(nx)[k, :].T for k in idx_w]).T
            if wcols
            else sp.zeros(len(w_), nx)
        )
        Wu = Kww_inv * sub(Bc0, w_, list(range(m)))
        for a, i in enumerate(w_):
            Sq[i, :] = Ws[a, :]
            Tq[i, :] = Wu[a, :]
    # first-order equations for z: C_zz zdot = -C_zp pdot - K_z q + B_z u + B1_z u'
    A = sp.zeros(nx, nx)
    Bm = sp.zeros(nx, m)
    B1m = sp.zeros(nx, m)  # coefficient of u' in xdot (absorbed below)
    for a, _i in enumerate(p):
        A[idx_p[a], idx_v[a]] = 1
    wint = sp.zeros(Bw.shape[1], nx)
    for a, k in enumerate(idx_w):
        wint[a, k] = 1
    if z:
        Czz = sub(Cm, z, z)
        if Czz.det() == 0:
            msg = "the damping among massless nodes is singular"
            raise ModelError(msg)
        Czz_inv = Czz.inv()
        rhs_x = -sub(Cm, z, p) * Sv.extract(p, list(range(nx))) - K.extract(z, list(range(n))) * Sq
        rhs_u = -K.extract(z, list(range(n))) * Tq + sub(Bc0, z, list(range(m)))
        if wcols:
            rhs_x += sub(Bw, z, list(range(Bw.shape[1]))) * wint
        rhs_u1 = sub(Bc1, z, list(range(m)))
        zx = Czz_inv * rhs_x
        zu = Czz_inv * rhs_u
        zu1 = Czz_inv * rhs_u1
        for a, i in enumerate(z):
            A[idx_z[a], :] = zx[a, :]
            Bm[idx_z[a], :] = zu[a, :]
            B1m[idx_z[a], :] = zu1[a, :]
            Sv[i, :] = zx[a, :]
            Tv[i, :] = zu[a, :]
    T1v = sp.zeros(n, m)
    for a, i in enumerate(z):
        T1v[i, :] = B1m[idx_z[a], :]
    if p:
        Mpp_inv = sub(M, p, p).inv()
        allc = list(range(n))
        fx = -Cm.extract(p, allc) * Sv - K.extract(p, allc) * Sq
        fu = -Cm.extract(p, allc) * Tv - K.extract(p, allc) * Tq + sub(Bc0, p, list(range(m)))
        fu1 = -Cm.extract(p, allc) * T1v + sub(Bc1, p, list(range(m)))
        if wcols:
            fx += sub(Bw, p, list(range(Bw.shape[1]))) * wint
        ax, au, au1 = Mpp_inv * fx, Mpp_inv * fu, Mpp_inv * fu1
        for a, _i in enumerate(p):
            A[idx_v[a], :] = ax[a, :]
            Bm[idx_v[a], :] = au[a, :]
            B1m[idx_v[a], :] = au1[a, :]
    for a, w in enumerate(integrators):
        v = rate_of[w]
        kv = chosen.index(v.func.__name__) if v.func.__name__ in chosen else None
        if kv is None:
            msg = f"velocity input {v.func.__name__} must be among the inputs"
            raise ModelError(msg)
        Bm[idx_w[a], kv] = 1
    _ = U, Bw1
    # absorb u' terms: x~ = x - B1m u  ->  x~' = A x~ + (B + A B1m) u ; x = x~ + B1m u
    Bt = Bm + A * B1m
    # outputs
    specs = outputs if outputs is not None else list(lin.names)
    ys = [output(lin, o) if isinstance(o, str) else o for o in specs]
    Cy = sp.zeros(len(ys), nx)
    Dy = sp.zeros(len(ys), m)
    acc_x = sp.zeros(n, nx)
    acc_u = sp.zeros(n, m)
    for a, i in enumerate(p):
        acc_x[i, :] = A[idx_v[a], :]
        acc_u[i, :] = Bm[idx_v[a], :]
    for r, y in enumerate(ys):
        cq, cv, ca = sp.Matrix([list(y.cq)]), sp.Matrix([list(y.cv)]), sp.Matrix([list(y.ca)])
        if any(y.ca[i] != 0 for i in rest) or any(y.cv[i] != 0 for i in w_):
            msg = f"output {y.label} needs a derivative the state does not carry"
            raise ModelError(msg)
        row_x = cq * Sq + cv * Sv + ca * acc_x
        row_u = cq * Tq + cv * Tv + ca * acc_u
        row_u1 = cv * T1v
        for k, name in enumerate(chosen):
            kk = lin.input_index(name)
            row_u[0, k] += y.d0[kk]
            row_u1[0, k] += y.d1[kk]
        if any(e != 0 for e in row_u1):
            msg = f"output {y.label} depends on an input rate; it has no proper state-space form"
            raise ModelError(msg)
        # y = row_x x + row_u u with x = x~ + B1m u
        Cy[r, :] = row_x
        Dy[r, :] = row_u + row_x * B1m
    labels = [f"{lin.names[i]}" for i in p] + [f"{lin.names[i]}" for i in z]
    labels += [f"{lin.names[i]}'" for i in p] + [f"{w.func.__name__}" for w in integrators]
    states = (
        [lin.q[i] for i in p]
        + [lin.q[i] for i in z]
        + [lin.q[i].diff(t) for i in p]
        + list(integrators)
    )
    return StateSpace(
        _simplify_matrix(A),
        _simplify_matrix(Bt),
        _simplify_matrix(Cy),
        _simplify_matrix(Dy),
        tuple(states),
        tuple(chosen),
        tuple(y.label for y in ys),
        lin.system_name,
        tuple(labels),
    )
