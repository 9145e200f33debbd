r"""Linear forms: :math:`M\ddot q + C\dot q + K q = B_0 u + B_1\dot u + B_2\ddot u + f_0`.

For a linear EOM the matrices are read off the stamped forcing term by
term (no Jacobian of the whole EOM is formed). A nonlinear EOM is
linearized about an operating point, usually an :func:`equilibrium` for
constant inputs; the result is then in deviation variables.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field, replace
from typing import cast

import sympy as sp

from eomgen import display
from eomgen.derivation import EOM
from eomgen.derivation.bulk import paused_gc
from eomgen.derivation.linearity import affine_parts
from eomgen.derivation.sparse import sparse_matrix
from eomgen.errors import ModelError, NonlinearError
from eomgen.kinematics import Reduction
from eomgen.notation import Values, dot, entries, s, t

__all__ = ["LinearModel", "OperatingPoint", "equilibrium", "linearize"]


@dataclass(frozen=True, slots=True)
class OperatingPoint:
    r"""Values of coordinates, velocities and inputs about which to linearize.

    ``values`` maps each :math:`q_j`, :math:`\dot q_j` and input function to a
    value (a number or an expression in the parameters).
    """

    values: tuple[tuple[sp.Expr, sp.Expr], ...]

    def as_dict(self) -> dict[sp.Expr, sp.Expr]:
        """Return the values as a dict."""
        return dict(self.values)

    def __getitem__(self, key: sp.Expr) -> sp.Expr:
        return self.as_dict()[key]


@dataclass(frozen=True, slots=True)
class LinearModel(display.Shown):
    r"""The linear (or linearized) model :math:`M\ddot q + C\dot q + Kq = B_0u + B_1\dot u + B_2\ddot u + f_0`.

    Examples
    --------
    >>> import eomgen as eg
    >>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
    ...                         eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
    >>> lin = linearize(eg.derive(car).eom)
    >>> lin.M, lin.C, lin.K
    (Matrix([[m]]), Matrix([[c]]), Matrix([[k]]))
    >>> lin.order
    2
    """

    names: tuple[str, ...]
    q: tuple[sp.Expr, ...]
    inputs: tuple[sp.Expr, ...]
    M: sp.ImmutableSparseMatrix
    C: sp.ImmutableSparseMatrix
    K: sp.ImmutableSparseMatrix
    B0: sp.ImmutableSparseMatrix
    B1: sp.ImmutableSparseMatrix
    B2: sp.ImmutableSparseMatrix
    f0: sp.ImmutableMatrix
    rates: tuple[tuple[sp.Expr, sp.Expr], ...] = ()
    operating_point: OperatingPoint | None = None
    system_name: str = ""
    reduction: Reduction | None = field(default=None, compare=False, repr=False)

    @property
    def n(self) -> int:
        """The number of generalized coordinates."""
        return len(self.q)

    def input_index(self, name: str) -> int:
        """Return the column of input ``name`` (the name of its time function)."""
        for k, u in enumerate(self.inputs):
            if u.func.__name__ == name:
                return k
        known = ", ".join(u.func.__name__ for u in self.inputs) or "none"
        msg = f"system '{self.system_name}' has no input '{name}' (inputs: {known})"
        raise ModelError(msg)

    def impedance(self) -> sp.Matrix:
        r"""Return :math:`Z(s) = M s^2 + C s + K`."""
        return sp.Matrix(self.M) * s**2 + sp.Matrix(self.C) * s + sp.Matrix(self.K)

    def input_matrix(self) -> sp.Matrix:
        r"""Return :math:`B(s) = B_0 + B_1 s + B_2 s^2`, velocity inputs folded in.

        A velocity input :math:`v` drives its node's position :math:`w = v/s`.
        """
        B = sp.Matrix(self.B0) + sp.Matrix(self.B1) * s + sp.Matrix(self.B2) * s**2
        for w, v in self.rates:
            if w in self.inputs:
                kw = self.inputs.index(w)
                kv = self.inputs.index(v)
                B[:, kv] = B[:, kv] + B[:, kw] / s
                B[:, kw] = B[:, kw] * 0
        return B

    @property
    def is_symmetric(self) -> bool:
        """Whether M, C and K are symmetric."""
        return all(sp.expand(X - X.T) == sp.zeros(self.n, self.n) for X in (self.M, self.C, self.K))

    @property
    def order(self) -> int:
        r"""The system's order: the degree in :math:`s` of :math:`\det(Ms^2 + Cs + K)`.

        Computed exactly with random rational values for the parameters (the
        degree is generic); an N-body chain with every mass present is 2N.
        """
        M = self.M
        if all(M[i, i] != 0 for i in range(self.n)) and len(M.todok()) == self.n:
            return 2 * self.n
        Z = self.impedance()
        rng = random.Random(1234)
        syms = sorted(Z.free_symbols - {s}, key=str)
        vals = {x: sp.Rational(rng.randint(2, 97), rng.randint(2, 97)) for x in syms}
        det = Z.xreplace(vals).det(method="berkowitz")
        det = sp.expand(det)
        return int(sp.Poly(det, s).degree()) if det != 0 else 0

    def subs(self, values: Values) -> LinearModel:
        """Return the model with parameters substituted (``values`` keyed by symbol)."""

        def sub(X: sp.MatrixBase) -> sp.ImmutableSparseMatrix:
            return sp.ImmutableSparseMatrix(X.xreplace(values))

        return replace(
            self,
            M=sub(self.M),
            C=sub(self.C),
            K=sub(self.K),
            B0=sub(self.B0),
            B1=sub(self.B1),
            B2=sub(self.B2),
            f0=sp.ImmutableMatrix(self.f0.xreplace(values)),
        )

    def _repr_latex_(self) -> str:
        from eomgen.notation import latex

        q = sp.Matrix(self.q)
        lhs = latex(sp.Matrix(self.M)) + latex(q.diff(t, 2)) + " + " + latex(sp.Matrix(self.C))
        lhs += latex(q.diff(t)) + " + " + latex(sp.Matrix(self.K)) + latex(q)
        u = sp.Matrix(self.inputs)
        terms = [
            latex(sp.Matrix(B)) + latex(v)
            for B, v in ((self.B0, u), (self.B1, u.diff(t)), (self.B2, u.diff(t, 2)))
            if u.rows and any(x != 0 for x in entries(sp.Matrix(B)))
        ]
        if any(x != 0 for x in entries(sp.Matrix(self.f0))):
            terms.append(latex(sp.Matrix(self.f0)))
        rhs = " + ".join(terms) or "0"
        return f"$${lhs} = {rhs}$$"


def _sparse(n: int, m: int, d: dict[tuple[int, int], sp.Expr]) -> sp.ImmutableSparseMatrix:
    return sparse_matrix(n, m, d)


Placeholders = dict[sp.Expr, sp.Symbol]  # q, q', q'', inputs and rates -> plain symbols


def _placeholders(eom: EOM) -> tuple[Placeholders, dict[sp.Symbol, sp.Expr]]:
    """Replace q, q', q'', inputs and their rates by plain symbols (for differentiation)."""
    forward: dict[sp.Expr, sp.Symbol] = {}
    for j, qj in enumerate(eom.q):
        for d in (2, 1):
            forward[dot(qj, d)] = sp.Dummy(f"{eom.names[j]}_d{d}")
        forward[qj] = sp.Dummy(eom.names[j])
    for u in eom.inputs:
        for d in (2, 1):
            forward[dot(u, d)] = sp.Dummy(f"{u.func.__name__}_d{d}")
        forward[u] = sp.Dummy(u.func.__name__)
    back = {v: k for k, v in forward.items()}
    return forward, back


def _subs_state(expr: sp.Basic, forward: Placeholders) -> sp.Expr:
    # derivatives first: replacing q(t) inside Derivative(q(t), t) would break it
    return expr.xreplace(forward)


def linearize(eom: EOM, at: OperatingPoint | Values | None = None) -> LinearModel:
    r"""Return the linear model of ``eom`` (about ``at`` if it is nonlinear).

    Parameters
    ----------
    eom : EOM
        The equations of motion.
    at : OperatingPoint or dict, optional
        Where to linearize; required when the EOM is nonlinear. Keys are the
        coordinates, their velocities and the inputs (missing ones are 0).

    Returns
    -------
    LinearModel
        With ``f0`` the constant forcing (gravity, preloads) for a linear EOM,
        or the deviation-variable model about ``at``.

    Raises
    ------
    NonlinearError
        When the EOM is nonlinear and no operating point is given.

    Examples
    --------
    >>> import eomgen as eg
    >>> a, I, tau = sp.symbols("a I tau", positive=True)
    >>> rotor = eg.System("rotor", (eg.Inertia("I", at="theta"), eg.Torque("tau", at="theta"),
    ...     eg.RotationalDamper("d", between=("theta", eg.GROUND), law=a * eg.OMEGA**3)))
    >>> eom = eg.derive(rotor).eom
    >>> lin = linearize(eom, at=equilibrium(eom, {"tau": tau}))
    >>> sp.simplify(lin.C[0, 0] - 3 * a * (tau / a) ** sp.Rational(2, 3)) == 0
    True
    """
    with paused_gc():
        return _linearize(eom, at)


def _linearize(eom: EOM, at: OperatingPoint | Values | None) -> LinearModel:
    n, m = len(eom.q), len(eom.inputs)
    parts = affine_parts(eom) if at is None else None
    if parts is not None:
        f0 = sp.ImmutableMatrix([parts.f0.get(i, sp.Integer(0)) for i in range(n)])
        return LinearModel(
            eom.names,
            eom.q,
            eom.inputs,
            eom.mass_matrix,
            _sparse(n, n, parts.C),
            _sparse(n, n, parts.K),
            _sparse(n, m, parts.B0),
            _sparse(n, m, parts.B1),
            _sparse(n, m, parts.B2),
            f0,
            eom.rates,
            None,
            eom.system_name,
            eom.reduction,
        )
    if any(eom.forcing[i].has(sp.sign) for i in range(eom.forcing.rows)):  # Coulomb friction
        msg = (
            f"the equations of motion of '{eom.system_name}' hold Coulomb friction "
            "(the sign of a relative velocity), which has no linearization: simulate them"
        )
        raise NonlinearError(msg)
    if at is None:
        msg = (
            f"the equations of motion of '{eom.system_name}' are nonlinear: give an operating "
            "point, e.g. linearize(eom, at=equilibrium(eom, inputs))"
        )
        raise NonlinearError(msg)
    # (a user's numbers are kept as given: OperatingPoint holds them as they came)
    point = (
        at.as_dict() if isinstance(at, OperatingPoint) else cast("dict[sp.Expr, sp.Expr]", dict(at))
    )
    forward, _ = _placeholders(eom)
    f = [_subs_state(fi, forward) for fi in entries(eom.forcing)]
    values = {forward[k]: v for k, v in point.items() if k in forward}
    for _k, ph in forward.items():
        values.setdefault(ph, sp.Integer(0))

    # each row is differentiated by the placeholders it holds only (O(nonzeros))
    where: dict[sp.Symbol, tuple[str, int]] = {}
    for j, qj in enumerate(eom.q):
        where[forward[dot(qj)]] = ("C", j)
        where[forward[qj]] = ("K", j)
    for k, u in enumerate(eom.inputs):
        where[forward[u]] = ("B0", k)
        where[forward[dot(u)]] = ("B1", k)
        where[forward[dot(u, 2)]] = ("B2", k)
    jac: dict[str, dict[tuple[int, int], sp.Expr]] = {x: {} for x in ("C", "K", "B0", "B1", "B2")}
    for i, fi in enumerate(f):
        for x in fi.free_symbols:
            if (place := where.get(cast("sp.Symbol", x))) is None:
                continue
            name, col = place
            v = sp.diff(fi, x).xreplace(values)
            jac[name][i, col] = -v if name in ("C", "K") else v
    C, K, B0, B1, B2 = (jac[x] for x in ("C", "K", "B0", "B1", "B2"))
    M = _sparse(
        n,
        n,
        {ij: v.xreplace(forward).xreplace(values) for ij, v in eom.mass_matrix.todok().items()},
    )
    residual = sp.ImmutableMatrix([sp.simplify(fi.xreplace(values)) for fi in f])
    return LinearModel(
        eom.names,
        eom.q,
        eom.inputs,
        M,
        _sparse(n, n, C),
        _sparse(n, n, K),
        _sparse(n, m, B0),
        _sparse(n, m, B1),
        _sparse(n, m, B2),
        residual,
        eom.rates,
        at if isinstance(at, OperatingPoint) else OperatingPoint(tuple(point.items())),
        eom.system_name,
        eom.reduction,
    )


def _cyclic(eom: EOM, forward: Placeholders) -> list[int]:
    """Coordinates whose position appears nowhere (a free rotor): they may turn steadily."""
    out = []
    for j, qj in enumerate(eom.q):
        ph = forward[qj]
        if not any(_subs_state(fi, forward).has(ph) for fi in entries(eom.forcing)):
            out.append(j)
    return out


Solution = dict[sp.Symbol, sp.Expr]  # placeholder -> value (sympy.solve's dict=True form)


def _nearest(eom: EOM, forward: Placeholders, sols: list[Solution], near: Values) -> Solution:
    """The steady state whose coordinates are closest to ``near`` (parameters set to 1 to compare)."""
    wanted = {}
    for key, value in near.items():
        q = next((x for x in eom.q if x.func.__name__ == key or x == key), None)
        if q is None:
            msg = f"system '{eom.system_name}' has no coordinate '{key}' (near=)"
            raise ModelError(msg)
        wanted[forward[q]] = sp.sympify(value) if not isinstance(value, sp.Basic) else value

    def distance(sol: Solution) -> float:
        total = 0.0
        for ph, v in wanted.items():
            d = (sol.get(ph, ph) - v).xreplace(dict.fromkeys(eom.parameters, 1))
            try:
                total += abs(complex(sp.N(d)))
            except TypeError:
                total += float("inf")
        return total

    return min(sols, key=distance)


def equilibrium(
    eom: EOM, inputs: Values | None = None, near: Values | None = None
) -> OperatingPoint:
    r"""Return the steady state of ``eom`` for constant inputs (gravity included).

    Accelerations vanish; a coordinate whose position appears nowhere in the
    equations (a rotor on bearings) may turn at a steady speed, which is
    solved for; every other coordinate is at rest at its static position.

    Parameters
    ----------
    eom : EOM
        The equations of motion.
    inputs : dict, optional
        Constant input values keyed by input name (``{"tau": 8}``) or function;
        inputs not given are zero.
    near : dict, optional
        Coordinate values (keyed by name or function) that pick one of several
        steady states: a pendulum hangs at ``{"theta": 0}`` and is inverted at
        ``{"theta": sp.pi}``; the state whose coordinates are closest is chosen.

    Returns
    -------
    OperatingPoint

    Raises
    ------
    NonlinearError
        When no real steady state exists or it is not unique.

    Examples
    --------
    >>> import eomgen as eg
    >>> m, k, g = sp.symbols("m k g", positive=True)
    >>> s1 = eg.System("hang", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
    ...     eg.Damper("c", between=("x", eg.GROUND))),
    ...     coordinates=(eg.Coordinate("x", positive="down", gravity=1),), gravity=g)
    >>> equilibrium(eg.derive(s1).eom)[sp.Function("x")(eg.t)] == m * g / k
    True
    >>> L = sp.Symbol("L", positive=True)
    >>> bob = eg.Bar("p", angle="theta", m=m, J=0, cm=L, axis="down", large_angle=True)
    >>> pendulum = eg.derive(eg.System("pendulum", (bob,), gravity=g)).eom
    >>> equilibrium(pendulum, near={"theta": 3})[sp.Function("theta")(eg.t)]
    pi
    """
    forward, _ = _placeholders(eom)
    given = {}
    for key, value in (inputs or {}).items():
        u = next((x for x in eom.inputs if x.func.__name__ == key or x == key), None)
        if u is None:
            known = ", ".join(x.func.__name__ for x in eom.inputs) or "none"
            msg = f"system '{eom.system_name}' has no input '{key}' (inputs: {known})"
            raise ModelError(msg)
        given[u] = sp.sympify(value) if not isinstance(value, sp.Basic) else value
    cyclic = _cyclic(eom, forward)
    unknowns, point = [], {}
    for j, qj in enumerate(eom.q):
        point[forward[dot(qj, 2)]] = sp.Integer(0)
        if j in cyclic:
            point[forward[qj]] = sp.Integer(0)
            unknowns.append(forward[dot(qj)])
        else:
            point[forward[dot(qj)]] = sp.Integer(0)
            unknowns.append(forward[qj])
    for u in eom.inputs:
        for d in (1, 2):
            point[forward[dot(u, d)]] = sp.Integer(0)
        point[forward[u]] = given.get(u, sp.Integer(0))
    eqs = [_subs_state(fi, forward).xreplace(point) for fi in entries(eom.forcing)]
    eqs = [e for e in eqs if e != 0]
    if any(s.has(*unknowns) for e in eqs for s in e.atoms(sp.sign)):  # a friction's slip rate
        msg = f"the steady state of '{eom.system_name}' is a rate in the sign of a Coulomb friction: it has no equilibrium to solve for (simulate it)"
        raise NonlinearError(msg)
    sols = sp.solve(eqs, unknowns, dict=True) if eqs else [dict.fromkeys(unknowns, sp.Integer(0))]
    real = [sol for sol in sols if all(v.is_real is not False for v in sol.values())]
    if near and len(real) > 1:
        real = [_nearest(eom, forward, real, near)]
    if len(real) != 1:
        what = "no real steady state" if not real else f"{len(real)} steady states"
        msg = f"'{eom.system_name}' has {what} for these inputs"
        if len(real) > 1:
            back_ = {v: k for k, v in forward.items()}
            listed = "; ".join(
                ", ".join(f"{str(back_[k]).replace('(t)', '')} = {v}" for k, v in sol.items())
                for sol in real[:4]
            )
            msg += f" ({listed}): choose one with near= (the CLI's --near NAME=VALUE)"
        raise NonlinearError(msg)
    sol = real[0]
    values: list[tuple[sp.Expr, sp.Expr]] = []
    back = {v: k for k, v in forward.items()}
    for ph, v in point.items():
        key = back[ph]
        if key in eom.qddot or (
            v == 0 and isinstance(key, sp.Derivative) and key.expr in eom.inputs
        ):
            continue
        values.append((key, v))
    for ph in unknowns:
        values.append((back[ph], sol.get(ph, sp.Integer(0))))
    return OperatingPoint(tuple(values))
