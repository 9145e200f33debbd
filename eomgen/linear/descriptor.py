r"""The descriptor form of a linear model and its reduction to a proper ODE.

A linear model :math:`M\ddot q + C\dot q + Kq = B_0u + B_1\dot u + B_2\ddot u`
is written in first order, with the velocities :math:`v = \dot q` as variables
and the position :math:`w` of each velocity-driven node that matters as one
more (:math:`\dot w` is its velocity input):

.. math:: E\dot x = Ax + \sum_k B_k u^{(k)}, \qquad x = (q, v, w),\quad
          E = \operatorname{diag}(I, M, I).

Its pencil :math:`sE - A` has the determinant of :math:`Ms^2 + Cs + K` (up to a
constant), so the system's order is its number of finite eigenvalues. Where
:math:`E` is singular (massless coordinates, a damping matrix that is singular
among them, a mass matrix of rank less than its size), :func:`reduce_descriptor`
removes the algebraic part one step at a time: the rows of :math:`E` that are
combinations of the others give constraints :math:`0 = Gx + \sum_k G_k u^{(k)}`;
as many variables as there are constraints are solved for (velocities of
massless coordinates first, then their positions, the last declared first) and
substituted into the remaining rows, whose :math:`E` is then smaller. Each step
keeps the determinant up to a constant factor, so the end is an ODE
:math:`\dot x = Fx + \sum_k H_k u^{(k)}` with exactly as many states as the
system's order (plus the driven positions). The rank decisions are generic
(:mod:`eomgen.linear.generic`).

Examples
--------
>>> import eomgen as eg
>>> from eomgen.linear import linearize
>>> series = eg.System("series", (eg.Force("F", at="x"), eg.Spring("k", between=("x", "y")),
...     eg.Damper("c", between=("y", eg.GROUND))))
>>> lin = linearize(eg.derive(series).eom)
>>> ode = reduce_descriptor(descriptor(lin, ["F"], set()))
>>> [v.label for v in ode.variables]
['y']
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.polys.matrices import DomainMatrix
from sympy.polys.matrices.exceptions import DMError

from eomgen.errors import ModelError
from eomgen.linear.generic import GenericPoint
from eomgen.linear.mck import LinearModel
from eomgen.notation import t

__all__ = ["Descriptor", "Variable", "descriptor", "reduce_descriptor"]


@dataclass(frozen=True, slots=True)
class Variable:
    """A descriptor variable: a coordinate's position or velocity, or a driven node's position.

    ``rank`` orders the elimination: the lowest is solved for first (see :func:`descriptor`).
    """

    label: str
    expr: sp.Expr
    rank: tuple[int, int]


@dataclass(frozen=True, slots=True)
class Descriptor:
    r""":math:`E\dot x = Ax + \sum_k B_k u^{(k)}`, with :math:`x_0 = Px + \sum_k Q_k u^{(k)}`.

    ``x0`` are the variables of the first-order form (``original``); ``P`` and
    ``Q`` express them in the current ``variables`` and the inputs' derivatives.
    ``B[k]`` and ``Q[k]`` multiply :math:`u^{(k)}`. Once :math:`E` is the
    identity this is the ODE :math:`\dot x = Ax + \sum_k B_k u^{(k)}`.
    """

    E: sp.Matrix
    A: sp.Matrix
    B: tuple[sp.Matrix, ...]
    variables: tuple[Variable, ...]
    original: tuple[Variable, ...]
    P: sp.Matrix
    Q: tuple[sp.Matrix, ...]
    system_name: str = ""


def _cols(X: sp.MatrixBase, cols: list[int]) -> sp.Matrix:
    return sp.Matrix(X.rows, len(cols), lambda i, j: X[i, cols[j]])


def _input_columns(lin: LinearModel, chosen: list[str]) -> tuple[list[sp.Matrix], list[int]]:
    """B_0, B_1, B_2 on the chosen inputs, with each driven position's columns folded onto its velocity."""
    n, m = lin.n, len(chosen)
    col = {name: k for k, name in enumerate(chosen)}
    Bs = [sp.zeros(n, m) for _ in range(3)]
    for order, X in enumerate((lin.B0, lin.B1, lin.B2)):
        for (i, j), e in X.todok().items():
            u = lin.inputs[j]
            name = u.func.__name__
            if name in col:
                Bs[order][i, col[name]] += e
    driven = []
    for w, v in lin.rates:
        if w not in lin.inputs or v.func.__name__ not in col:
            continue
        kw, kv = lin.inputs.index(w), col[v.func.__name__]
        for order, X in ((0, lin.B1), (1, lin.B2)):  # w' = v, w'' = v'
            for i in range(n):
                Bs[order][i, kv] += X[i, kw]
        driven.append(kw)
    return Bs, driven


def descriptor(lin: LinearModel, chosen: list[str], needed: set[sp.Expr]) -> Descriptor:
    r"""Return the first-order descriptor form of ``lin`` for the inputs ``chosen``.

    Parameters
    ----------
    lin : LinearModel
        The linear model.
    chosen : list of str
        Input names (forces, torques, prescribed positions and velocities).
    needed : set of sympy.Expr
        Positions of velocity-driven nodes that an output needs; those that an
        element feels are added. Each becomes a variable with :math:`\dot w = v`.

    Returns
    -------
    Descriptor

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
    ...                         eg.Force("F", at="z")))
    >>> d = descriptor(linearize(eg.derive(car).eom), ["F"], set())
    >>> d.E, d.A
    (Matrix([
    [1, 0],
    [0, m]]), Matrix([
    [ 0, 1],
    [-k, 0]]))
    """
    n, m = lin.n, len(chosen)
    Bs, _ = _input_columns(lin, chosen)
    col = {name: k for k, name in enumerate(chosen)}
    ws = []
    for w, v in lin.rates:
        if w not in lin.inputs or v.func.__name__ not in col:
            continue
        kw = lin.inputs.index(w)
        if w in needed or any(lin.B0[i, kw] != 0 for i in range(n)):
            ws.append((w, v, kw))
    N = 2 * n + len(ws)
    M = sp.Matrix(lin.M)
    E = sp.zeros(N, N)
    A = sp.zeros(N, N)
    B = [sp.zeros(N, m) for _ in range(3)]
    for i in range(n):
        E[i, i] = 1
        A[i, n + i] = 1
    for (i, j), e in lin.M.todok().items():
        E[n + i, n + j] = e
    for (i, j), e in lin.K.todok().items():
        A[n + i, j] = -e
    for (i, j), e in lin.C.todok().items():
        A[n + i, n + j] = -e
    for order in range(3):
        B[order][n : 2 * n, :] = Bs[order]
    for a, (_w, v, kw) in enumerate(ws):
        r = 2 * n + a
        E[r, r] = 1
        B[0][r, col[v.func.__name__]] = 1
        for i in range(n):
            A[n + i, r] = lin.B0[i, kw]
    # Elimination order: velocities of massless coordinates, then the positions of
    # massless ones held by no damper, then of damped ones, then inertial coordinates'
    # velocities and positions; the last declared first. Driven positions stay.
    massless = [all(M[i, j] == 0 for j in range(n)) for i in range(n)]
    damped = [any(lin.C[i, j] != 0 for j in range(n)) for i in range(n)]
    pos_rank = [(3 if damped[i] else 2) if massless[i] else 5 for i in range(n)]
    variables = [Variable(lin.names[i], lin.q[i], (pos_rank[i], -i)) for i in range(n)] + [
        Variable(f"{lin.names[i]}'", lin.q[i].diff(t), (1 if massless[i] else 4, -i))
        for i in range(n)
    ]
    variables += [Variable(w.func.__name__, w, (6, -a)) for a, (w, _, _) in enumerate(ws)]
    while len(B) > 1 and B[-1].is_zero_matrix:
        B.pop()
    return Descriptor(
        E,
        A,
        tuple(B),
        tuple(variables),
        tuple(variables),
        sp.eye(N),
        tuple(sp.zeros(N, m) for _ in B),
        lin.system_name,
    )


def _tidy(X: sp.Matrix) -> sp.Matrix:
    return X.applyfunc(lambda e: sp.cancel(e) if e != 0 and not e.is_number else e)


def _solve(Mat: sp.Matrix, rhs: sp.Matrix) -> sp.Matrix:
    """``Mat^-1 rhs`` for a small nonsingular symbolic matrix (diagonal ones by division).

    Solved over the field of the entries (rational functions of the
    parameters): sympy's ``LUsolve`` on expressions nests fractions that the
    cancel afterwards took minutes to undo for three coordinates coupled by
    bars (found by the oracle).
    """
    if Mat.is_diagonal():
        return sp.Matrix(rhs.rows, rhs.cols, lambda i, j: rhs[i, j] / Mat[i, i])
    try:
        dA, dB = DomainMatrix.from_Matrix(Mat).unify(DomainMatrix.from_Matrix(rhs))
        return dA.to_field().lu_solve(dB.to_field()).to_Matrix()
    except (DMError, ValueError, ZeroDivisionError):  # pragma: no cover - a domain it cannot place
        return Mat.LUsolve(rhs)


def _pad(Xs: list[sp.Matrix], k: int, rows: int, cols: int) -> list[sp.Matrix]:
    return Xs + [sp.zeros(rows, cols) for _ in range(k - len(Xs))]


def _step(d: Descriptor, point: GenericPoint) -> Descriptor:
    """One elimination of the algebraic part; ``d.E`` is singular."""
    N = d.E.rows
    m = d.B[0].cols
    rows = point.independent(d.E.T)  # a row basis of E, in row order
    others = [i for i in range(N) if i not in rows]
    ER = d.E.extract(rows, list(range(N)))
    pcols = point.independent(ER)
    G = sp.zeros(len(others), N)
    Gk = [sp.zeros(len(others), m) for _ in d.B]
    for r, i in enumerate(others):
        Ei = d.E.row(i)
        if Ei.is_zero_matrix:
            alpha = sp.zeros(1, len(rows))
        else:  # alpha E_R = E_i, solved on the pivot columns
            alpha = _solve(_cols(ER, pcols).T, _cols(Ei, pcols).T).T
        G[r, :] = d.A.row(i) - alpha * d.A.extract(rows, list(range(N)))
        for k, Bk in enumerate(d.B):
            Gk[k][r, :] = Bk.row(i) - alpha * Bk.extract(rows, list(range(m)))
    G, Gk = _tidy(G), [_tidy(X) for X in Gk]
    order = sorted(range(N), key=lambda j: d.variables[j].rank)
    a = point.independent(G, order)
    if len(a) < len(others):
        msg = (
            f"the linear model of '{d.system_name}' is singular (det(M s^2 + C s + K) = 0): "
            "is some part of it held by nothing?"
        )
        raise ModelError(msg)
    a = sorted(a)
    keep = [j for j in range(N) if j not in a]
    Ga = _cols(G, a)
    # x_a = S x_d + sum_k T_k u^(k)
    sol = _tidy(-_solve(Ga, sp.Matrix.hstack(_cols(G, keep), *Gk)))
    S = sol[:, : len(keep)]
    T = [sol[:, len(keep) + k * m : len(keep) + (k + 1) * m] for k in range(len(Gk))]
    T = _pad(T, len(T) + 1, len(a), m)  # T_k for k up to K; one more slot for the shift
    ER_d, ER_a = _cols(ER, keep), _cols(ER, a)
    AR = d.A.extract(rows, list(range(N)))
    AR_d, AR_a = _cols(AR, keep), _cols(AR, a)
    K = len(d.B) + 1  # E_a x_a' brings T_k u^(k+1)
    BR = _pad([Bk.extract(rows, list(range(m))) for Bk in d.B], K, len(rows), m)
    E2 = _tidy(ER_d + ER_a * S)
    A2 = _tidy(AR_d + AR_a * S)
    B2 = [
        _tidy(BR[k] + AR_a * T[k] - (ER_a * T[k - 1] if k else sp.zeros(len(rows), m)))
        for k in range(K)
    ]
    P_a = _cols(d.P, a)
    P2 = _tidy(_cols(d.P, keep) + P_a * S)
    Q = _pad(list(d.Q), K, d.P.rows, m)
    Q2 = [_tidy(Q[k] + P_a * T[k]) for k in range(K)]
    while len(B2) > 1 and B2[-1].is_zero_matrix and Q2[-1].is_zero_matrix:
        B2.pop()
        Q2.pop()
    return Descriptor(
        E2,
        A2,
        tuple(B2),
        tuple(d.variables[j] for j in keep),
        d.original,
        P2,
        tuple(Q2),
        d.system_name,
    )


def _explicit(d: Descriptor) -> Descriptor:
    """Solve ``E x' = ...`` for ``x'`` (E nonsingular); unit rows of E are read directly."""
    N = d.E.rows
    if d.E.is_Identity:
        return d
    unit: dict[int, int] = {}  # row -> the column of its one unit entry
    for i in range(N):
        nz = [j for j in range(N) if d.E[i, j] != 0]
        if len(nz) == 1 and d.E[i, nz[0]] == 1 and nz[0] not in unit.values():
            unit[i] = nz[0]
    rhs = sp.Matrix.hstack(d.A, *d.B)
    out = sp.zeros(N, rhs.cols)
    for i, j in unit.items():
        out[j, :] = rhs.row(i)
    rest_r = [i for i in range(N) if i not in unit]
    rest_c = [j for j in range(N) if j not in unit.values()]
    if rest_r:
        known = list(unit.values())
        R = rhs.extract(rest_r, list(range(rhs.cols)))
        if known:
            R -= d.E.extract(rest_r, known) * out.extract(known, list(range(rhs.cols)))
        X = _tidy(_solve(d.E.extract(rest_r, rest_c), R))
        for r, j in enumerate(rest_c):
            out[j, :] = X.row(r)
    m = d.B[0].cols
    return Descriptor(
        sp.eye(N),
        out[:, :N],
        tuple(out[:, N + k * m : N + (k + 1) * m] for k in range(len(d.B))),
        d.variables,
        d.original,
        d.P,
        d.Q,
        d.system_name,
    )


def reduce_descriptor(d: Descriptor) -> Descriptor:
    r"""Return the ODE :math:`\dot x = Ax + \sum_k B_k u^{(k)}` equivalent to ``d`` (its ``E`` is the identity).

    Raises
    ------
    ModelError
        When the pencil is singular (``det(M s^2 + C s + K) = 0``).

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> two = eg.System("two", (eg.Force("F", at="y1"), eg.Spring("k1", between=("y1", eg.GROUND)),
    ...     eg.Spring("k2", between=("y2", eg.GROUND)), eg.Damper("c", between=("y1", "y2"))))
    >>> ode = reduce_descriptor(descriptor(linearize(eg.derive(two).eom), ["F"], set()))
    >>> [v.label for v in ode.variables], ode.A
    (['y1'], Matrix([[-k1*k2/(c*k1 + c*k2)]]))
    """
    syms = set().union(*(X.free_symbols for X in (d.E, d.A, *d.B)))
    point = GenericPoint(syms)
    while d.E.rows and point.rank(d.E) < d.E.rows:
        d = _step(d, point)
    return _explicit(d)
