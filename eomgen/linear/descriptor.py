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

from eomgen.errors import ModelError
from eomgen.linear.generic import GenericPoint
from eomgen.linear.mck import LinearModel
from eomgen.linear.rows import Rows, by_shape, solve
from eomgen.notation import dot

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
    identity this is the ODE :math:`\dot x = Ax + \sum_k B_k u^{(k)}`. The
    matrices are sparse :class:`~eomgen.linear.rows.Rows` (``.to_sparse()``
    gives the sympy matrix): every step walks their nonzeros only.
    """

    E: Rows
    A: Rows
    B: tuple[Rows, ...]
    variables: tuple[Variable, ...]
    original: tuple[Variable, ...]
    P: Rows
    Q: tuple[Rows, ...]
    system_name: str = ""


def _by_column(X: sp.MatrixBase) -> dict[int, list[tuple[int, sp.Expr]]]:
    out: dict[int, list[tuple[int, sp.Expr]]] = {}
    for (i, j), e in X.todok().items():
        out.setdefault(j, []).append((i, e))
    return out


def _input_columns(lin: LinearModel, chosen: list[str]) -> tuple[list[Rows], list[int]]:
    """B_0, B_1, B_2 on the chosen inputs, with each driven position's columns folded onto its velocity."""
    n, m = lin.n, len(chosen)
    col = {name: k for k, name in enumerate(chosen)}
    items: list[list[tuple[tuple[int, int], sp.Expr]]] = [[], [], []]
    for order, X in enumerate((lin.B0, lin.B1, lin.B2)):
        for (i, j), e in X.todok().items():
            name = lin.inputs[j].func.__name__
            if name in col:
                items[order].append(((i, col[name]), e))
    driven = []
    cols1, cols2 = _by_column(lin.B1), _by_column(lin.B2)
    for w, v in lin.rates:
        if w not in lin.inputs or v.func.__name__ not in col:
            continue
        kw, kv = lin.inputs.index(w), col[v.func.__name__]
        for order, by_col in ((0, cols1), (1, cols2)):  # w' = v, w'' = v'
            items[order] += [((i, kv), e) for i, e in by_col.get(kw, [])]
        driven.append(kw)
    return [Rows.from_items(n, m, its) for its in items], driven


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
    >>> d.E.to_matrix(), d.A.to_matrix()
    (Matrix([
    [1, 0],
    [0, m]]), Matrix([
    [ 0, 1],
    [-k, 0]]))
    """
    n, m = lin.n, len(chosen)
    Bs, _ = _input_columns(lin, chosen)
    col = {name: k for k, name in enumerate(chosen)}
    b0 = _by_column(lin.B0)
    ws = []
    for w, v in lin.rates:
        if w not in lin.inputs or v.func.__name__ not in col:
            continue
        kw = lin.inputs.index(w)
        if w in needed or b0.get(kw):
            ws.append((w, v, kw))
    N = 2 * n + len(ws)
    one = sp.Integer(1)
    E_items = [((i, i), one) for i in range(n)]
    E_items += [((n + i, n + j), e) for (i, j), e in lin.M.todok().items()]
    A_items = [((i, n + i), one) for i in range(n)]
    A_items += [((n + i, j), -e) for (i, j), e in lin.K.todok().items()]
    A_items += [((n + i, n + j), -e) for (i, j), e in lin.C.todok().items()]
    B_items: list[list[tuple[tuple[int, int], sp.Expr]]] = [
        [((n + i, j), e) for (i, j), e in Bk.items()] for Bk in Bs
    ]
    for a, (_w, v, kw) in enumerate(ws):
        r = 2 * n + a
        E_items.append(((r, r), one))
        B_items[0].append(((r, col[v.func.__name__]), one))
        A_items += [((n + i, r), e) for i, e in b0.get(kw, [])]
    E, A = Rows.from_items(N, N, E_items), Rows.from_items(N, N, A_items)
    B = [Rows.from_items(N, m, its) for its in B_items]
    # Elimination order: velocities of massless coordinates, then the positions of
    # massless ones held by no damper, then of damped ones, then inertial coordinates'
    # velocities and positions; the last declared first. Driven positions stay.
    M_rows = {i for (i, _), _e in lin.M.todok().items()}
    C_rows = {i for (i, _), _e in lin.C.todok().items()}
    massless = [i not in M_rows for i in range(n)]
    damped = [i in C_rows for i in range(n)]
    pos_rank = [(3 if damped[i] else 2) if massless[i] else 5 for i in range(n)]
    variables = [Variable(lin.names[i], lin.q[i], (pos_rank[i], -i)) for i in range(n)] + [
        Variable(f"{lin.names[i]}'", dot(lin.q[i]), (1 if massless[i] else 4, -i)) for i in range(n)
    ]
    variables += [Variable(w.func.__name__, w, (6, -a)) for a, (w, _, _) in enumerate(ws)]
    while len(B) > 1 and B[-1].is_zero:
        B.pop()
    return Descriptor(
        E,
        A,
        tuple(B),
        tuple(variables),
        tuple(variables),
        Rows.eye(N),
        tuple(Rows(N, m) for _ in B),
        lin.system_name,
    )


def _cancel(e: sp.Expr) -> sp.Expr:
    return sp.cancel(e) if not e.is_number else e


_by_shape_cancel = by_shape(_cancel)


def _tidy(X: Rows) -> Rows:
    return X.map(_by_shape_cancel)


def _pad(Xs: list[Rows], k: int, rows: int, cols: int) -> list[Rows]:
    return Xs + [Rows(rows, cols) for _ in range(k - len(Xs))]


def _step(d: Descriptor, point: GenericPoint) -> Descriptor:
    """One elimination of the algebraic part; ``d.E`` is singular."""
    N = d.E.rows
    m = d.B[0].cols
    rows = point.independent(d.E.T)  # a row basis of E, in row order
    in_rows = set(rows)
    others = [i for i in range(N) if i not in in_rows]
    ER = d.E.extract(rows, None)
    pcols = point.independent(ER)
    # alpha E_R = E_i on the pivot columns, for every other row i at once
    alpha = solve(ER.extract(None, pcols).T, d.E.extract(others, pcols).T).T
    G = _tidy(d.A.extract(others, None) - alpha @ d.A.extract(rows, None))
    Gk = [_tidy(Bk.extract(others, None) - alpha @ Bk.extract(rows, None)) for Bk in d.B]
    order = sorted(range(N), key=lambda j: d.variables[j].rank)
    a = point.independent(G, order)
    if len(a) < len(others):
        msg = (
            f"the linear model of '{d.system_name}' is singular (det(M s^2 + C s + K) = 0): "
            "is some part of it held by nothing?"
        )
        raise ModelError(msg)
    a = sorted(a)
    in_a = set(a)
    keep = [j for j in range(N) if j not in in_a]
    # x_a = S x_d + sum_k T_k u^(k)
    rhs = Rows.hstack(len(others), G.extract(None, keep), *Gk)
    sol = _tidy(-solve(G.extract(None, a), rhs))
    S = sol.columns(0, len(keep))
    T = [sol.columns(len(keep) + k * m, len(keep) + (k + 1) * m) for k in range(len(Gk))]
    T = _pad(T, len(T) + 1, len(a), m)  # T_k for k up to K; one more slot for the shift
    ER_d, ER_a = ER.extract(None, keep), ER.extract(None, a)
    AR = d.A.extract(rows, None)
    AR_d, AR_a = AR.extract(None, keep), AR.extract(None, a)
    K = len(d.B) + 1  # E_a x_a' brings T_k u^(k+1)
    BR = _pad([Bk.extract(rows, None) for Bk in d.B], K, len(rows), m)
    E2 = _tidy(ER_d + ER_a @ S)
    A2 = _tidy(AR_d + AR_a @ S)
    B2 = [
        _tidy(BR[k] + AR_a @ T[k] - (ER_a @ T[k - 1] if k else Rows(len(rows), m)))
        for k in range(K)
    ]
    P_a = d.P.extract(None, a)
    P2 = _tidy(d.P.extract(None, keep) + P_a @ S)
    Q = _pad(list(d.Q), K, d.P.rows, m)
    Q2 = [_tidy(Q[k] + P_a @ T[k]) for k in range(K)]
    while len(B2) > 1 and B2[-1].is_zero and Q2[-1].is_zero:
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
    if d.E.is_identity():
        return d
    unit: dict[int, int] = {}  # row -> the column of its one unit entry
    used: set[int] = set()
    for i in range(N):
        row = d.E.row(i)
        if len(row) == 1:
            ((j, v),) = row.items()
            if v == 1 and j not in used:
                unit[i] = j
                used.add(j)
    rhs = Rows.hstack(N, d.A, *d.B)
    out: dict[int, dict[int, sp.Expr]] = {j: dict(rhs.row(i)) for i, j in unit.items()}
    rest_r = [i for i in range(N) if i not in unit]
    rest_c = [j for j in range(N) if j not in used]
    if rest_r:
        known = list(unit.values())
        R = rhs.extract(rest_r, None)
        if known:
            solved = Rows(N, rhs.cols, out).extract(known, None)
            R = R - d.E.extract(rest_r, known) @ solved
        X = _tidy(solve(d.E.extract(rest_r, rest_c), R))
        for r, j in enumerate(rest_c):
            out[j] = dict(X.row(r))
    full = Rows(N, rhs.cols, out)
    m = d.B[0].cols
    return Descriptor(
        Rows.eye(N),
        full.columns(0, N),
        tuple(full.columns(N + k * m, N + (k + 1) * m) for k in range(len(d.B))),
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
    >>> [v.label for v in ode.variables], ode.A.to_matrix()
    (['y1'], Matrix([[-k1*k2/(c*k1 + c*k2)]]))
    """
    syms = set().union(*(X.free_symbols for X in (d.E, d.A, *d.B)))
    point = GenericPoint(syms)
    while d.E.rows and point.rank(d.E) < d.E.rows:
        d = _step(d, point)
    return _explicit(d)
