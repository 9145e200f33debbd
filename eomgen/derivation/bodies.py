r"""Rigid bars in the derivations: their inertia, their weight, and the weight carried along them.

Newton's route writes each bar's Newton–Euler equations in its own nodes
(the pivot :math:`x_O` and the angle :math:`\theta`, treated as independent)

.. math:: E_O = m\,\ddot X\,\frac{\partial X}{\partial x_O} + m\,\ddot Y\,\frac{\partial Y}{\partial x_O},
   \qquad E_\theta = m\,\ddot X\,\frac{\partial X}{\partial \theta}
   + m\,\ddot Y\,\frac{\partial Y}{\partial\theta} + J\ddot\theta

(:math:`X, Y` the centre of mass across and along the bar), adds them to the
free-body diagrams of those nodes and projects them on the generalized
coordinates like every body. Lagrange's route differentiates the bar's
kinetic energy :math:`\tfrac12 m (\dot X^2 + \dot Y^2) + \tfrac12 J\dot\theta^2`
in the generalized coordinates. Gravity is the virtual work of each weight
through the height of its point, :math:`h`, which includes the sag
:math:`\gamma_a s\cos\theta` along a hanging (or standing) bar: Newton
differentiates the exact height per node and linearizes the result for a
small-angle bar; Lagrange expands :math:`V = -W h` to second order and
differentiates it.
"""

from __future__ import annotations

from typing import cast

import sympy as sp

from eomgen.derivation.common import Assembly, display_position, velocity
from eomgen.derivation.eom import Force
from eomgen.kinematics import Reduction
from eomgen.model import GROUND, Bar
from eomgen.notation import coordinate, t

__all__ = [
    "body_node_terms",
    "has_bodies",
    "point_masses",
    "stamp_bodies_lagrange",
    "stamp_bodies_newton",
]


def has_bodies(red: Reduction) -> bool:
    """Whether the system has rigid bars."""
    return bool(red.system.bodies)


def point_masses(red: Reduction) -> set[str]:
    """The masses that sit on a bar's point (their weight goes through the bar's geometry)."""
    sysm = red.system
    return {m.name for m in sysm.inertials if sysm.bar_of_point(m.at) is not None}


def _node(red: Reduction, name: str) -> sp.Expr:
    return display_position(red, name)


def _reduce(red: Reduction, expr: sp.Expr) -> sp.Expr:
    """Express node functions in the generalized coordinates (velocity inputs substituted)."""
    reps = {
        coordinate(n): x
        for n, x in zip(red.nodes, red.position, strict=True)
        if n not in red.prescribed and coordinate(n) != x
    }
    out = expr.xreplace(reps).doit() if reps else expr
    return red.rate_subs(out)


def _along_height(red: Reduction, node: str, seen: tuple[str, ...] = ()) -> sp.Expr:
    r"""The height gained by ``node`` along the axes of the bars it hangs from (the sag)."""
    found = red.system.bar_of_point(node)
    if found is None or node in seen:
        return sp.Integer(0)
    bar, s = found
    theta = _node(red, bar.angle)
    return bar.along * s * sp.cos(theta) + _along_height(red, bar.pivot, (*seen, node))


def _across_gravity(red: Reduction, bar: Bar) -> sp.Expr:
    if bar.pivot == GROUND:
        return bar.gravity
    return red.system.coordinate(bar.pivot).gravity


def _sign(bar: Bar) -> int:
    """The direction of a swinging bar's axis in the common frame (down positive)."""
    return bar.along or 1


def _along_position(red: Reduction, node: str) -> sp.Expr:
    """How far a large-angle bar's point is along the common axis (for a bar hanging from it)."""
    found = red.system.bar_of_point(node)
    if found is None or not found[0].large_angle:
        return sp.Integer(0)
    bar, s = found
    theta = _node(red, bar.angle)
    return _sign(bar) * s * sp.cos(theta) + _along_position(red, bar.pivot)


def _centre(red: Reduction, bar: Bar) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """The centre of mass across (X) and along (Y) the bar's reference axis, and theta."""
    x_o = _node(red, bar.pivot)
    theta = _node(red, bar.angle)
    d = bar.cm
    if bar.large_angle:
        y_o = _along_position(red, bar.pivot)
        return x_o + d * sp.sin(theta), _sign(bar) * d * sp.cos(theta) + y_o, theta
    return x_o + d * theta, sp.Integer(0), theta


def _particles(red: Reduction, bar: Bar) -> list[tuple[sp.Expr, sp.Expr, sp.Expr]]:
    """The bar's own mass and the masses on its points if it swings: (m, X, Y) each."""
    X, Y, _ = _centre(red, bar)
    out = [(bar.m, X, Y)] if bar.m != 0 else []
    if bar.large_angle:
        x_o, theta = _node(red, bar.pivot), _node(red, bar.angle)
        y_o = _along_position(red, bar.pivot)
        for node, s in bar.points:
            for m in red.system.inertials:
                if m.at == node:
                    X_p = x_o + s * sp.sin(theta)
                    out.append((m.inertia, X_p, _sign(bar) * s * sp.cos(theta) + y_o))
    return out


def _weights(red: Reduction) -> list[tuple[str, sp.Expr, sp.Expr, bool]]:
    """Every weight the bars' geometry carries: (label, weight, height, small angle)."""
    sysm = red.system
    g = sysm.gravity
    if g is None:
        return []
    out = []
    for bar in sysm.bodies:
        if bar.m == 0:
            continue
        _X, _, theta = _centre(red, bar)
        x_o = _node(red, bar.pivot)
        d = bar.cm
        gt = _across_gravity(red, bar)
        across = x_o + d * sp.sin(theta)
        h = gt * across + bar.along * d * sp.cos(theta) + _along_height(red, bar.pivot)
        if h != 0:
            out.append((f"weight of {bar.name}", bar.m * g, h, not bar.large_angle))
    for m in sysm.inertials:
        found = sysm.bar_of_point(m.at)
        if found is None:  # a prescribed point still sags with the bar: its weight acts on theta
            continue
        gamma = sysm.coordinate(m.at).gravity
        h = gamma * _node(red, m.at) + _along_height(red, m.at)
        if h != 0:
            out.append((f"weight of {m.name}", m.inertia * g, h, not found[0].large_angle))
    return out


def _is_angle(u: sp.Expr) -> bool:
    return bool(u.atoms(sp.Function) - {f for f in u.atoms(sp.Function) if not f.has(t)})


def _small_first(expr: sp.Expr) -> sp.Expr:
    r"""Linearize the trigonometry of the angles: :math:`\sin u \to u`, :math:`\cos u \to 1`."""
    # (sympy types replace() as returning Basic; on an expression it returns one)
    expr = cast(
        sp.Expr,
        expr.replace(lambda e: isinstance(e, sp.sin) and e.args[0].has(t), lambda e: e.args[0]),
    )
    return cast(
        sp.Expr, expr.replace(lambda e: isinstance(e, sp.cos) and e.args[0].has(t), lambda e: 1)
    )


def _small_second(expr: sp.Expr) -> sp.Expr:
    r"""Expand to second order: :math:`\sin u \to u`, :math:`\cos u \to 1 - u^2/2`."""
    expr = cast(
        sp.Expr,
        expr.replace(lambda e: isinstance(e, sp.sin) and e.args[0].has(t), lambda e: e.args[0]),
    )
    return cast(
        sp.Expr,
        expr.replace(
            lambda e: isinstance(e, sp.cos) and e.args[0].has(t),
            lambda e: 1 - e.args[0] ** 2 / 2,
        ),
    )


def _own_nodes(red: Reduction, bar: Bar) -> list[str]:
    return [n for n in (bar.pivot, bar.angle) if n != GROUND and n not in red.prescribed]


def _functions(expr: sp.Basic, red: Reduction) -> list[str]:
    """The (non-prescribed) nodes whose functions appear in ``expr`` (an expression or a tuple)."""
    return [n for n in red.nodes if n not in red.prescribed and expr.has(coordinate(n))]


def body_node_terms(red: Reduction) -> dict[str, tuple[sp.Expr, list[Force]]]:
    r"""Each node's share of the bars' Newton–Euler equations, in the nodes' own symbols.

    Returns ``{node: (E, forces)}``: ``E`` is the inertial term (the bars'
    :math:`m\ddot X\,\partial X/\partial x_n + \dots` on this node) and
    ``forces`` the weights' generalized forces on it (linearized for a
    small-angle bar).
    """
    out: dict[str, tuple[sp.Expr, list[Force]]] = {}

    def entry(n: str) -> tuple[sp.Expr, list[Force]]:
        return out.setdefault(n, (sp.Integer(0), []))

    for bar in red.system.bodies:
        _, _, theta = _centre(red, bar)
        parts = _particles(red, bar)
        # every coordinate the bar moves, each term on its own: a sum could cancel
        # (a centre of mass at s = -1 has X = -theta, and theta + X = 0)
        moving = sp.Tuple(theta, *(e for _, X, Y in parts for e in (X, Y)))
        for n in _functions(moving, red):
            f = coordinate(n)
            E = sp.Add(
                *(
                    m * (sp.diff(X, t, 2) * sp.diff(X, f) + sp.diff(Y, t, 2) * sp.diff(Y, f))
                    for m, X, Y in parts
                )
            )
            if n == bar.angle:
                E += bar.J * sp.diff(theta, t, 2)
            E = sp.expand(red.rate_subs(E))
            if bar.large_angle:
                E = sp.expand(sp.trigsimp(E))
            old, forces = entry(n)
            out[n] = (old + E, forces)
    for label, W, h, small in _weights(red):
        for n in _functions(h, red):
            Q = W * sp.diff(h, coordinate(n))
            Q = _small_first(Q) if small else Q
            if Q != 0:
                entry(n)[1].append(Force(label, sp.expand(Q)))
    return out


def _distribute(expr: sp.Expr) -> sp.Expr:
    r"""Distribute products over sums but keep powers of sums (a reflected ratio's :math:`(a + b)^{-2}`).

    The reduced positions carry the transformers' ratios; expanding their
    powers into one long denominator made a symbolic network with a few levers
    and drums take minutes in the transfer function (found by the oracle).

    Examples
    --------
    >>> a, b, x = sp.symbols("a b x")
    >>> _distribute(x * (a + 1) / (a + b) ** 2)
    a*x/(a + b)**2 + x/(a + b)**2
    """
    return sp.expand(expr, multinomial=False, power_exp=False, power_base=False, log=False)


def _merge_fractions(c: sp.Expr) -> sp.Expr:
    """Write ``c`` as one fraction when a denominator is a sum (a ratio reflected through levers).

    Such coefficients arrive as many terms over powers of the same sums; as
    one fraction the transfer function's polynomial ring is built in a
    fraction of the time (found by the oracle: seconds instead of minutes on a
    symbolic network of levers, drums and a double pendulum). Coefficients
    over monomials (``m + J/r**2``) are left as they read.

    Examples
    --------
    >>> a, b, J, r = sp.symbols("a b J r")
    >>> _merge_fractions(J / r**2 + a)
    J/r**2 + a
    >>> _merge_fractions(a**2 / (a + b) ** 2 + 2 * a * b / (a + b) ** 2)
    a*(a + 2*b)/(a + b)**2
    """
    if any(sp.fraction(term)[1].has(sp.Add) for term in sp.Add.make_args(c)):
        return sp.together(c)
    return c


def _add_linear(asm: Assembly, j: int, expr: sp.Expr) -> None:
    """Stamp an expression linear in the coordinates, rates and inputs, term by term."""
    for term in sp.Add.make_args(_distribute(expr)):
        factors = sp.Mul.make_args(term)
        var = [f for f in factors if isinstance(f, sp.Function | sp.Derivative)]
        if len(var) == 1:
            asm.add(j, var[0], sp.Mul(*(f for f in factors if f is not var[0])))
        else:
            asm.add_term(j, term)


def _stamp_inertial(red: Reduction, asm: Assembly, j: int, E: sp.Expr, linear: bool) -> None:
    r"""Stamp an inertial row term: its q'' coefficients into M, the rest into the row.

    A large-angle term is simplified first (the sum of a row's contributions:
    :math:`\sin^2 + \cos^2 = 1`, :math:`\cos a\cos b + \sin a\sin b = \cos(a - b)`).
    """
    E = _distribute(E) if linear else sp.expand(E)
    rest = E
    for l_, ql in enumerate(red.q):
        acc = ql.diff(t, 2)
        c = E.coeff(acc) if E.has(acc) else sp.S.Zero
        if c != 0:
            asm.add_mass(j, l_, _merge_fractions(c) if linear else sp.trigsimp(c))
            rest -= c * acc
    rest = _distribute(rest) if linear else sp.expand(rest)
    if rest != 0:
        if linear:
            _add_linear(asm, j, rest)
        else:
            asm.add_term(j, sp.trigsimp(rest))


def stamp_bodies_newton(red: Reduction, inertia: Assembly, loads: Assembly) -> None:
    """Project the bars' per-node Newton–Euler terms on the generalized coordinates."""
    linear = not any(b.large_angle for b in red.system.bodies)
    E_rows: dict[int, list[sp.Expr]] = {}
    Q_rows: dict[int, list[sp.Expr]] = {}
    for n, (E, forces) in body_node_terms(red).items():
        E_r = _reduce(red, E)
        Q_r = _reduce(red, sp.Add(*(f.value for f in forces)))
        for j, a in red.jacobian_of(n):
            if E_r != 0:
                E_rows.setdefault(j, []).append(a * E_r)
            if Q_r != 0:
                Q_rows.setdefault(j, []).append(a * Q_r)
    for j, parts in E_rows.items():  # one stamp per row: its terms simplify together
        _stamp_inertial(red, inertia, j, sp.Add(*parts), linear)
    for j, parts in Q_rows.items():
        if linear:
            _add_linear(loads, j, sp.Add(*parts))
        else:
            loads.add_term(j, sp.trigsimp(sp.expand(sp.Add(*parts))))


def bar_energies(
    red: Reduction, *, reduced: bool, small_only: bool = False
) -> tuple[list[sp.Expr], list[sp.Expr]]:
    """The bars' kinetic energies and the potential energies of the weights they carry.

    Reduced, a small-angle bar's potential energy is expanded to second order;
    ``small_only`` keeps only those weights.
    """
    T, V = [], []
    for bar in red.system.bodies:
        _, _, theta = _centre(red, bar)
        w = red.rate_subs(velocity(theta))
        kin = sp.Rational(1, 2) * bar.J * w**2
        for m, X, Y in _particles(red, bar):
            vx, vy = red.rate_subs(velocity(X)), red.rate_subs(velocity(Y))
            kin += sp.Rational(1, 2) * m * (vx**2 + vy**2)
        if kin != 0:
            T.append(_reduce(red, kin) if reduced else kin)
    for _label, W, h, small in _weights(red):
        if small_only and not small:
            continue
        v = -W * h
        if reduced:
            v = _reduce(red, v)
            v = _distribute(_small_second(v)) if small else v
        V.append(v)
    return T, V


def stamp_bodies_lagrange(red: Reduction, kinetic: Assembly, gravity: Assembly) -> None:
    r"""Stamp :math:`\frac{d}{dt}\partial T/\partial\dot q_j - \partial T/\partial q_j` and :math:`-\partial V/\partial q_j`."""
    linear = not any(b.large_angle for b in red.system.bodies)
    T, V = bar_energies(red, reduced=True)
    Tsum, Vsum = sp.Add(*T), sp.Add(*V)
    for j, qj in enumerate(red.q):
        if Tsum != 0:
            p = sp.diff(Tsum, qj.diff(t))
            E = red.rate_subs(sp.diff(p, t)) - sp.diff(Tsum, qj)
            _stamp_inertial(red, kinetic, j, E, linear)
        if Vsum != 0:
            Q = -sp.diff(Vsum, qj)
            if Q != 0:
                if linear:
                    _add_linear(gravity, j, Q)
                else:
                    gravity.add_term(j, Q)
