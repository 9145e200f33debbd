"""Pieces both derivation methods share: node positions, extensions, the kinematics step."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from eomgen.derivation.eom import EOM, Step, is_expanded
from eomgen.derivation.sparse import sparse_matrix
from eomgen.kinematics import Reduction
from eomgen.model import (
    GROUND,
    Backlash,
    Contact,
    Cord,
    Damper,
    Force,
    Friction,
    Motion,
    MotionKind,
    Spring,
    Stop,
    TorsionalSpring,
)
from eomgen.model.system import Branch, Inertial
from eomgen.notation import coordinate, dot, equation, product, t

__all__ = [
    "branch_label",
    "display_position",
    "extension",
    "kinematics_steps",
]


def display_position(red: Reduction, node: str) -> sp.Expr:
    """Return a node's displacement as a free-body diagram shows it (its own symbol)."""
    if node == GROUND:
        return sp.Integer(0)
    if node in red.prescribed:
        return red.position_of(node)
    return coordinate(node)


def velocity(x: sp.Expr) -> sp.Expr:
    """Return the time derivative of a displacement (cached: nodes recur in many elements)."""
    return dot(x)


def extension(red: Reduction, b: Branch, *, reduced: bool) -> tuple[sp.Expr, sp.Expr]:
    r"""Return the extension :math:`e = x_b - x_a` of ``b`` and its rate.

    With ``reduced`` the nodes are expressed in the generalized coordinates;
    otherwise in their own symbols, as a free-body diagram shows them.
    """
    a, c = b.between
    pos = red.position_of if reduced else (lambda n: display_position(red, n))
    xa, xc = pos(a), pos(c)
    return xc - xa, red.rate_subs(velocity(xc) - velocity(xa))


def branch_label(b: Branch) -> str:
    """Describe a branch element in words ("spring k1")."""
    match b:
        case TorsionalSpring():
            kind = "torsional spring"
        case Spring():
            kind = "spring"
        case Cord():
            kind = "cord"
        case Contact():
            kind = "contact"
        case Friction():
            kind = "friction"
        case Stop():
            kind = "stop"
        case Backlash():
            kind = "backlash"
        case Damper() if b.domain.value == "rotational":
            kind = "rotational damper"
        case _:
            kind = "damper"
    return f"{kind} {b.name}"


def kinematics_steps(red: Reduction) -> tuple[Step, ...]:
    """Return the steps stating the constraints and the independent coordinates."""
    steps: list[Step] = []
    sysm = red.system
    motions = sysm.of_type(Motion)
    if motions:
        eqs = []
        for m in motions:
            w = coordinate(m.at)
            if m.kind == MotionKind.POSITION:
                eqs.append(equation(w, m.signal))
            else:
                eqs.append(equation(w.diff(t), m.signal))
        steps.append(
            Step(
                "Prescribed motions",
                "These nodes move as the inputs prescribe; they are not unknowns.",
                tuple(eqs),
                kind="kinematics",
            )
        )
    if red.constraints:
        eqs = []
        for c in red.constraints:
            lhs = sp.Add(*(a * display_position(red, n) for n, a in c.terms))
            eqs.append(equation(lhs, 0))
        redundant = [c.element for c in red.constraints if c.redundant]
        note = (
            " The constraint of "
            + ", ".join(redundant)
            + " is implied by the others (a consistent loop)."
            if redundant
            else ""
        )
        steps.append(
            Step(
                "Kinematic constraints",
                "Each ideal transformer relates the displacements of its nodes (no slip, "
                "inextensible cables, small lever motion)." + note,
                tuple(eqs),
                kind="kinematics",
            )
        )
    dependent = [
        (n, x)
        for n, x in zip(red.nodes, red.position, strict=True)
        if n not in red.names and n not in red.prescribed
    ]
    names = ", ".join(red.names)
    text = f"The independent coordinates are {names}."
    if dependent:
        text += " The other nodes follow from the constraints:"
    steps.append(
        Step(
            "Generalized coordinates",
            text,
            tuple(equation(coordinate(n), x) for n, x in dependent),
            kind="kinematics",
        )
    )
    return tuple(steps)


_E = sp.Dummy("e", real=True)
_ED = sp.Dummy("edot", real=True)


def branch_jacobian(red: Reduction, b: Branch) -> dict[int, sp.Expr]:
    r"""Return the nonzero :math:`\partial e/\partial q_j` of a branch's extension."""
    a, c = b.between
    out: dict[int, sp.Expr] = {}
    for j, k in red.jacobian_of(c):
        out[j] = out.get(j, 0) + k
    for j, k in red.jacobian_of(a):
        out[j] = out.get(j, 0) - k
    return {j: k for j, k in out.items() if k != 0}


def branch_input_extension(red: Reduction, b: Branch) -> tuple[sp.Expr, sp.Expr]:
    """Return the part of a branch's extension (and its rate) set by the inputs."""
    a, c = b.between
    e_u = red.driven_of(c) - red.driven_of(a)
    if e_u == 0:
        return e_u, e_u
    return e_u, red.rate_subs(sp.diff(e_u, t))


class Assembly:
    """Sparse accumulation of M and of the forcing rows, coefficient by coefficient.

    Linear contributions are *stamped*: a coefficient is added to the entry of
    a (row, variable) pair, so an N-body chain costs O(N) and no expression is
    expanded. Nonlinear contributions are kept as whole terms.
    """

    def __init__(self, red: Reduction) -> None:
        self.red = red
        n = red.dof
        self.n = n
        self.mass: dict[tuple[int, int], list[sp.Expr]] = {}
        self.coeff: list[dict[sp.Expr, list[sp.Expr]]] = [{} for _ in range(n)]
        self.other: list[list[sp.Expr]] = [[] for _ in range(n)]
        self.qd = [velocity(qi) for qi in red.q]

    def add_mass(self, j: int, l_: int, value: sp.Expr) -> None:
        """Add ``value`` to :math:`M_{jl}`."""
        self.mass.setdefault((j, l_), []).append(value)

    def add(self, j: int, variable: sp.Expr, value: sp.Expr) -> None:
        """Add ``value * variable`` to forcing row ``j`` (``variable`` 1 for a constant)."""
        self.coeff[j].setdefault(variable, []).append(value)

    def add_term(self, j: int, term: sp.Expr) -> None:
        """Add a whole (nonlinear) term to forcing row ``j``."""
        self.other[j].append(term)

    def add_linear(self, j: int, expr: sp.Expr, scale: sp.Expr) -> None:
        """Add ``scale * expr`` for an expression linear in known variables (inputs, rates)."""
        for term in sp.Add.make_args(sp.expand(expr)):
            factors = sp.Mul.make_args(term)
            var = [f for f in factors if isinstance(f, sp.Function | sp.Derivative)]
            if len(var) == 1:
                rest = sp.Mul(*(f for f in factors if f is not var[0]))
                self.add(j, var[0], scale * rest)
            else:
                self.add_term(j, scale * term)

    def mass_matrix(self) -> sp.ImmutableSparseMatrix:
        """Return the accumulated :math:`M`."""
        from eomgen.derivation.eom import tidy_coefficient

        entries = {k: tidy_coefficient(sp.Add(*v)) for k, v in self.mass.items()}
        return sparse_matrix(self.n, self.n, entries)

    def rows(self) -> list[sp.Expr]:
        """Return the forcing rows, collected on their variables."""
        from eomgen.derivation.eom import tidy_coefficient

        out = []
        for j in range(self.n):
            terms = []
            for var, parts in self.coeff[j].items():
                c = tidy_coefficient(sp.Add(*parts))
                if c != 0:
                    terms.append(product(c, var))
            terms += self.other[j]
            out.append(sp.Add(*terms))
        return out


def branch_law(b: Branch, tension: bool) -> tuple[sp.Expr | None, sp.Expr | None, sp.Expr]:
    """Return the (stiffness, damping, constant) of a linear branch, or ``(None, None, 0)``.

    With ``tension`` the coefficients are read from the element's force law
    (Newton), otherwise from its energy and dissipation functions (Lagrange).
    The law of a linear element is affine and its energy quadratic, so values
    at a few points give the coefficients exactly (central differences are
    exact for polynomials of degree two): no symbolic differentiation.
    """
    if getattr(b, "law", None) is not None:
        return None, None, sp.Integer(0)
    if tension:
        t0 = _expand(b.tension(_ZERO, _ZERO))
        # expanded like the Lagrange branch below: k (1 - L) + k L must read k
        return _expand(b.tension(_ONE, _ZERO) - t0), _expand(b.tension(_ZERO, _ONE) - t0), t0
    k, k1 = _differences(b.potential_energy)
    c, c1 = _differences(b.dissipation)
    return k, c, _expand(k1 + c1)


_ZERO, _ONE, _HALF = sp.Integer(0), sp.Integer(1), sp.Rational(1, 2)


def _expand(x: sp.Expr) -> sp.Expr:
    return x if is_expanded(x) else sp.expand(x)


def _differences(f: Callable[[sp.Expr], sp.Expr]) -> tuple[sp.Expr, sp.Expr]:
    """Return the central second and first differences of ``f`` at 0 with step 1.

    :math:`f(1) + f(-1) - 2 f(0)` and :math:`(f(1) - f(-1))/2` (the second
    expanded); a function that is zero at the three points gives zeros at once.
    """
    p, m, z = f(_ONE), f(-_ONE), f(_ZERO)
    if p == 0 and m == 0 and z == 0:
        return _ZERO, _ZERO
    second = _expand(p + m - 2 * z if z != 0 else p + m)
    return second, (p - m) * _HALF


def combine(parts: list[tuple[int, Assembly]]) -> list[sp.Expr]:
    """Return forcing rows as the signed sum of several assemblies, collected per variable."""
    from eomgen.derivation.eom import tidy_coefficient

    n = parts[0][1].n
    out = []
    for j in range(n):
        coeff: dict[sp.Expr, list[sp.Expr]] = {}
        other: list[sp.Expr] = []
        for sign, asm in parts:
            for var, vals in asm.coeff[j].items():
                coeff.setdefault(var, []).extend(vals if sign == 1 else [-v for v in vals])
            other.extend(asm.other[j] if sign == 1 else [-v for v in asm.other[j]])
        terms = []
        for var, vals in coeff.items():
            c = tidy_coefficient(sp.Add(*vals))
            if c != 0:
                terms.append(product(c, var))
        out.append(sp.Add(*terms, *other))
    return out


def stamp_inertia(
    red: Reduction,
    asm: Assembly,
    coefficient: Callable[[Inertial], sp.Expr],
    *,
    only: str | None = None,
) -> None:
    """Stamp every mass and rotor into M; input-driven accelerations into the rows.

    ``coefficient(element)`` returns the element's inertia coefficient (from
    :math:`m\\ddot x` for Newton, from :math:`\\partial^2 T/\\partial v^2` for Lagrange).
    With ``only`` just the element of that name is stamped (its contribution alone).
    """
    for m in red.system.inertials:
        if m.at in red.prescribed or m.at in red.swinging or (only is not None and m.name != only):
            continue  # a mass on a large-angle bar's point moves with the bar (bodies.py)
        jac = red.jacobian_of(m.at)
        mass = coefficient(m)
        driven = red.driven_of(m.at)
        acc_u = red.rate_subs(sp.diff(driven, t, 2)) if driven != 0 else driven
        for j, a in jac:
            for l_, b in jac:
                asm.add_mass(j, l_, mass * a * b)
            if acc_u != 0:
                asm.add_linear(j, acc_u, mass * a)


def stamp_branch(
    red: Reduction, asm: Assembly, b: Branch, *, tension: bool, damping: Assembly | None = None
) -> None:
    r"""Stamp one spring/damper/cord/contact into the rows (as :math:`+c_j T`, to be subtracted).

    With ``damping`` the dissipative part goes to that assembly instead (Lagrange
    keeps :math:`\partial V/\partial q` and :math:`\partial D/\partial \dot q` apart).
    """
    jac = branch_jacobian(red, b)
    if not jac:
        return
    dis = damping if damping is not None else asm
    k, c, const = branch_law(b, tension)
    if k is None or any(n in red.swinging for n in b.between):  # nonlinear law or kinematics
        e, edot = extension(red, b, reduced=True)
        if tension:
            parts = [(asm, b.tension(e, edot))]
        else:
            parts = [
                (asm, sp.diff(b.potential_energy(_E), _E).xreplace({_E: e})),
                (dis, sp.diff(b.dissipation(_ED), _ED).xreplace({_ED: edot})),
            ]
        for target, law in parts:
            if law != 0:
                for j, cj in jac.items():
                    target.add_term(j, cj * law)
        return
    e_u, edot_u = branch_input_extension(red, b)
    qd = asm.qd
    for j, cj in jac.items():
        for l_, cl in jac.items():
            if k != 0:
                asm.add(j, red.q[l_], cj * k * cl)
            if c != 0:
                dis.add(j, qd[l_], cj * c * cl)
        if const != 0:
            asm.add(j, sp.Integer(1), cj * const)
        if e_u != 0 and k != 0:
            asm.add_linear(j, e_u, cj * k)
        if edot_u != 0 and c != 0:
            dis.add_linear(j, edot_u, cj * c)


def stamp_gravity(red: Reduction, asm: Assembly, *, only: str | None = None) -> None:
    """Stamp the weights :math:`m g \\gamma\\,\\partial x/\\partial q_j` (``only``: one mass's)."""
    g = red.system.gravity
    if g is None:
        return
    for m in red.system.inertials:
        gamma = red.system.coordinate(m.at).gravity
        on_bar = red.system.bar_of_point(m.at) is not None  # its weight goes through the bar
        if gamma == 0 or m.at in red.prescribed or on_bar or (only is not None and m.name != only):
            continue
        for j, a in red.jacobian_of(m.at):
            asm.add(j, sp.Integer(1), m.inertia * g * gamma * a)


def stamp_sources(red: Reduction, asm: Assembly, *, only: str | None = None) -> None:
    """Stamp the applied forces and torques (their virtual work; ``only``: one source's)."""
    for src in red.system.sources:
        if isinstance(src, Force) and (only is None or src.name == only):  # (and Torque)
            for j, a in red.jacobian_of(src.at):
                asm.add(j, src.signal, a * src.sign)


def result_step(red: Reduction, eom: EOM) -> Step:
    """The last step of every derivation: the equations of motion in the coordinates' names."""
    return Step(
        "Equations of motion",
        "In terms of " + ", ".join(red.names) + ":",
        eom.equations,
        kind="result",
    )
