r"""Symbolic state space :math:`\dot x = Ax + Bu`, :math:`y = Cx + Du` from a linear model.

The model is written as a descriptor system (:mod:`eomgen.linear.descriptor`)
in the positions, the velocities and the positions of the velocity-driven
nodes that matter, and its algebraic part is eliminated: an *inertial*
coordinate keeps two states, a *massless* one held by a damper one (its
position), a massless one held only by springs none, and a network whose
damping is singular among its massless nodes as many as its order. The
result has as many states as the system's order, plus one integrator
:math:`\dot w = v` per velocity-driven node whose position an element feels or
an output asks for. Input rates that the elimination (or a damper on a
prescribed motion, or a mass moved by a position source) brings in are
absorbed by the change of state
:math:`\tilde x = x - \sum_{k\ge1} G_k u^{(k-1)}`, so the realization is proper;
an output whose transfer function is improper is refused.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

from eomgen import display
from eomgen.derivation.bulk import paused_gc
from eomgen.errors import ModelError
from eomgen.linear.descriptor import Descriptor, descriptor, reduce_descriptor
from eomgen.linear.mck import LinearModel
from eomgen.linear.outputs import Coefficients, Output, output
from eomgen.linear.rows import Rows, by_shape
from eomgen.notation import Values, latex, t

__all__ = ["StateSpace", "state_space"]


@dataclass(frozen=True, slots=True)
class StateSpace(display.Shown):
    """A symbolic state-space model with labelled states, inputs and outputs.

    ``quantities`` says what each output measures (``"length"``, ``"force"``, ...: a key
    of :data:`eomgen.model.units.ROLES`, ``""`` for a mixed sum), as the output language
    (:func:`eomgen.linear.language.parse_output`) reports it; a bound state space takes
    its outputs' units from it. Empty when the model was built by hand.

    :func:`state_space` gives ``A``, ``B``, ``C``, ``D`` as
    :class:`sympy.ImmutableSparseMatrix` (a 2000-mass chain's ``A`` has 14 thousand
    nonzeros among 16 million places): read them by their nonzeros (``A.todok()``).
    They compare equal to dense matrices of the same entries; a model built by
    hand may hold any sympy matrices.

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

    A: sp.MatrixBase
    B: sp.MatrixBase
    C: sp.MatrixBase
    D: sp.MatrixBase
    states: tuple[sp.Expr, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    system_name: str = ""
    state_labels: tuple[str, ...] = ()
    quantities: tuple[str, ...] = ()

    @property
    def n_states(self) -> int:
        """The number of states."""
        return self.A.shape[0]

    def subs(self, values: Values) -> StateSpace:
        """Return the model with parameters substituted (``values`` keyed by symbol)."""

        def sub(X: sp.MatrixBase) -> sp.ImmutableSparseMatrix:
            return Rows.from_matrix(X).map(lambda e: e.xreplace(values)).to_sparse()

        return replace(self, A=sub(self.A), B=sub(self.B), C=sub(self.C), D=sub(self.D))

    def _repr_latex_(self) -> str:
        x = sp.Matrix(self.states)
        u = sp.Matrix([sp.Function(n)(t) for n in self.inputs])
        return (
            rf"$$\begin{{aligned}} \dot{{x}} &= {latex(self.A)} x + {latex(self.B)} u \\ "
            rf"y &= {latex(self.C)} x + {latex(self.D)} u \end{{aligned}}$$ with $x = {latex(x)}$, "
            rf"$u = {latex(u)}$"
        )


def _simplify_matrix(X: Rows) -> sp.ImmutableSparseMatrix:
    return X.map(by_shape(lambda e: sp.factor(sp.cancel(e)))).to_sparse()


def _chosen_inputs(lin: LinearModel, inputs: list[str] | None) -> list[str]:
    """The inputs to realize: every input but the velocity-driven positions, or those named."""
    driven = {w.func.__name__: v.func.__name__ for w, v in lin.rates}
    if inputs is None:
        return [u.func.__name__ for u in lin.inputs if u.func.__name__ not in driven]
    for name in inputs:
        lin.input_index(name)  # raises for an unknown name
        if name in driven:
            msg = (
                f"'{name}' is the position of a node driven at the velocity '{driven[name]}': "
                f"it is the integral of that input, not an input of its own (use '{driven[name]}')"
            )
            raise ModelError(msg)
    return list(inputs)


def _nonzeros(values: Coefficients) -> list[tuple[int, sp.Expr]]:
    return list(values.nonzero().items())


def _output_rows(
    lin: LinearModel, y: Output, chosen: list[str], d: Descriptor
) -> tuple[Rows, Rows, list[Rows]]:
    """Rows over the first-order variables x0 and their rates, and the D_k, of one output."""
    n, m = lin.n, len(chosen)
    col = {name: k for k, name in enumerate(chosen)}
    N0 = len(d.original)
    cx = [(j, v) for j, v in _nonzeros(y.cq)] + [(n + j, v) for j, v in _nonzeros(y.cv)]
    cxd = [(n + j, v) for j, v in _nonzeros(y.ca)]
    D: list[list[tuple[int, sp.Expr]]] = [[], [], []]
    wvar = {v.expr: 2 * n + a for a, v in enumerate(d.original[2 * n :])}
    rate_of = dict(lin.rates)
    d0, d1, dd = dict(_nonzeros(y.d0)), dict(_nonzeros(y.d1)), dict(_nonzeros(y.dd))
    for k in sorted(d0.keys() | d1.keys() | dd.keys()):
        u = lin.inputs[k]
        name = u.func.__name__
        zero = sp.Integer(0)
        if name in col:
            D[0].append((col[name], d0.get(k, zero)))
            D[1].append((col[name], d1.get(k, zero)))
            D[2].append((col[name], dd.get(k, zero)))
        elif u in rate_of:  # a velocity-driven position: w is a state, w' = v
            v = rate_of[u].func.__name__
            if k in d0 and u in wvar:
                cx.append((wvar[u], d0[k]))
            if v in col:
                D[0].append((col[v], d1.get(k, zero)))
                D[1].append((col[v], dd.get(k, zero)))
    rows = [Rows.from_items(1, m, (((0, j), e) for j, e in Dk)) for Dk in D]
    while len(rows) > 1 and rows[-1].is_zero:
        rows.pop()
    return (
        Rows.from_items(1, N0, (((0, j), e) for j, e in cx)),
        Rows.from_items(1, N0, (((0, j), e) for j, e in cxd)),
        rows,
    )


def _realize_output(
    cx: Rows, cxd: Rows, D: list[Rows], ode: Descriptor, G: list[Rows]
) -> tuple[Rows, list[Rows]]:
    r"""C and the coefficients of :math:`u^{(k)}` of one output in the shifted state.

    :math:`y = c_x x_0 + c_{\dot x} \dot x_0 + \sum_k D_k u^{(k)}`, :math:`x_0 = Px + \sum_k Q_k u^{(k)}`,
    :math:`\dot x = Fx + \sum_k H_k u^{(k)}` and :math:`x = \tilde x + \sum_{k\ge1} G_k u^{(k-1)}`.
    """
    F, H, P, Q = ode.A, ode.B, ode.P, ode.Q
    m = D[0].cols
    K = max(len(H), len(Q) + 1, len(D))

    def padded(X: list[Rows]) -> list[Rows | None]:
        return [*X, *[None] * (K + 1 - len(X))]

    Hk, Qk, Dk, Gk = padded(list(H)), padded(list(Q)), padded(D), padded(G)
    cxdP = cxd @ P
    C = cx @ P + cxdP @ F
    out = []
    for k in range(K + 1):
        term = Rows(1, m)
        if (q := Qk[k]) is not None:
            term += cx @ q
        if (h := Hk[k]) is not None:
            term += cxdP @ h
        if k and (q := Qk[k - 1]) is not None:
            term += cxd @ q
        if (dk := Dk[k]) is not None:
            term += dk
        if k + 1 < len(Gk) and (g := Gk[k + 1]) is not None:
            term += C @ g
        out.append(term)
    return C, out


def _absorb(ode: Descriptor) -> tuple[Rows, list[Rows]]:
    r"""B of the shifted state and the shifts :math:`G_k` (:math:`G_0` is B).

    :math:`G_K = H_K`, :math:`G_k = H_k + F G_{k+1}`: with
    :math:`\tilde x = x - \sum_{k\ge1} G_k u^{(k-1)}`, :math:`\dot{\tilde x} = F\tilde x + G_0 u`.
    """
    F, H = ode.A, list(ode.B)
    G = list(H)  # G_K = H_K; the others are overwritten below
    for k in range(len(H) - 2, -1, -1):
        G[k] = H[k] + F @ G[k + 1]
    return G[0], G


def _refuse_improper(y: Output, terms: list[Rows], chosen: list[str]) -> None:
    """Raise when an output needs an input's rate: the coefficients of u', u'', ... are not 0."""
    for k, term in enumerate(terms[1:], start=1):
        for (_, j), e in sorted(term.items()):
            if sp.cancel(e) != 0:
                what = "rate" if k == 1 else f"derivative of order {k}"
                msg = (
                    f"output {y.label} depends on the {what} of input {chosen[j]}: its "
                    "transfer function is improper, so it has no state-space form"
                )
                raise ModelError(msg)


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
        nodes are not inputs of their own but integrator states of their
        velocity inputs).

    Returns
    -------
    StateSpace
        With :math:`C(sI - A)^{-1}B + D` equal to :func:`eomgen.linear.transfer`
        for every output and input.

    Raises
    ------
    ModelError
        When the model is singular (a node held by nothing), or an output's
        transfer function is improper (it needs an input's derivative, such as
        the acceleration of a node driven at a prescribed velocity).

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> s2 = eg.System("series", (eg.Mass("M", at="x"), eg.Force("F", at="x"),
    ...     eg.Spring("K", between=("x", "y")), eg.Damper("C", between=("y", eg.GROUND))))
    >>> state_space(linearize(eg.derive(s2).eom), outputs=["x"]).n_states
    3
    """
    with paused_gc():
        return _state_space(lin, outputs, inputs)


def _state_space(
    lin: LinearModel, outputs: list[str | Output] | None, inputs: list[str] | None
) -> StateSpace:
    chosen = _chosen_inputs(lin, inputs)
    specs = outputs if outputs is not None else list(lin.names)
    ys = [output(lin, o) if isinstance(o, str) else o for o in specs]
    rates = dict(lin.rates)
    needed = {u for k, u in enumerate(lin.inputs) if u in rates and any(y.d0[k] != 0 for y in ys)}
    first = descriptor(lin, chosen, needed)
    ode = reduce_descriptor(first)
    B, G = _absorb(ode)
    rows_c, rows_d = [], []
    for y in ys:
        cx, cxd, D = _output_rows(lin, y, chosen, first)
        C, terms = _realize_output(cx, cxd, D, ode, G)
        _refuse_improper(y, terms, chosen)
        rows_c.append(C)
        rows_d.append(terms[0])
    nx, m = ode.A.rows, len(chosen)
    Cy = Rows.vstack(nx, *rows_c)
    Dy = Rows.vstack(m, *rows_d)
    return StateSpace(
        _simplify_matrix(ode.A),
        _simplify_matrix(B),
        _simplify_matrix(Cy),
        _simplify_matrix(Dy),
        tuple(v.expr for v in ode.variables),
        tuple(chosen),
        tuple(y.label for y in ys),
        lin.system_name,
        tuple(v.label for v in ode.variables),
        tuple(y.quantity for y in ys),
    )
