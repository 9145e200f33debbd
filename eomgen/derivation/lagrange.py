r"""Lagrange's method: kinetic and potential energy, Rayleigh dissipation, generalized forces.

.. math::
   \frac{d}{dt}\frac{\partial T}{\partial \dot q_j} - \frac{\partial T}{\partial q_j}
   + \frac{\partial V}{\partial q_j} + \frac{\partial D}{\partial \dot q_j} = Q_j

Each element contributes its own energy as a function of its own extension;
the partial derivatives are taken element by element through the sparse
kinematic Jacobian and stamped into the rows, so an N-body chain costs O(N)
rather than the differentiation of a whole Lagrangian. With linear
transformers :math:`M` is constant and :math:`\partial T/\partial q = 0`.
"""

from __future__ import annotations

import sympy as sp

from eomgen.derivation.bodies import bar_energies, stamp_bodies_lagrange
from eomgen.derivation.common import (
    Assembly,
    combine,
    display_position,
    extension,
    kinematics_steps,
    result_step,
    stamp_branch,
    stamp_gravity,
    stamp_inertia,
    stamp_sources,
)
from eomgen.derivation.eom import EOM, Derivation, Step
from eomgen.derivation.modes import mode_steps
from eomgen.kinematics import Reduction, reduce
from eomgen.model import Friction, System
from eomgen.model.system import Inertial
from eomgen.notation import Substitution, ddt, dot, equation, partial, product, virtual

__all__ = ["lagrange"]

_V = sp.Dummy("v", real=True)
#: Lagrange equations are written out per coordinate up to this many coordinates.
MAX_SHOWN = 60


def _mass_coefficient(m: Inertial) -> sp.Expr:
    r"""The inertia coefficient read from the element's kinetic energy, a quadratic in v.

    :math:`T(1) + T(-1) - 2T(0)` is exactly :math:`\partial^2 T/\partial v^2` for a quadratic.
    """
    T = m.kinetic_energy
    one = sp.Integer(1)
    return sp.expand(T(one) + T(-one) - 2 * T(sp.Integer(0)))


def lagrange(model: System | Reduction) -> Derivation:
    r"""Derive the equations of motion with Lagrange's equation.

    Parameters
    ----------
    model : System or Reduction
        The system (reduced here) or an existing reduction.

    Returns
    -------
    Derivation
        The steps (kinematics; T, V, D and the generalized forces; each
        Lagrange equation) and the canonical EOM.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> from eomgen.notation import t
    >>> lagrange(s).eom.forcing[0] == -sp.Symbol("k", positive=True) * sp.Function("x")(t)
    True
    """
    red = model if isinstance(model, Reduction) else reduce(model)
    system = red.system
    n = red.dof
    kinetic, potential, dissipative, generalized = (Assembly(red) for _ in range(4))
    stamp_inertia(red, kinetic, _mass_coefficient)
    # V = springs + gravity (V_g = -m g gamma x, so dV/dq = -m g gamma dx/dq)
    gravity = Assembly(red)
    stamp_gravity(red, gravity)
    friction = Assembly(red)  # Coulomb friction: a generalized non-conservative force
    for b in system.branches:
        if isinstance(b, Friction):
            stamp_branch(red, friction, b, tension=True)
        else:
            stamp_branch(red, potential, b, tension=False, damping=dissipative)
    if system.bodies:
        stamp_bodies_lagrange(red, kinetic, gravity)
    stamp_sources(red, generalized)
    M = kinetic.mass_matrix()
    forcing = combine(
        [
            *((1, generalized), (1, gravity), (-1, potential), (-1, dissipative)),
            *((-1, friction), (-1, kinetic)),
        ]
    )
    eom = EOM(
        names=red.names,
        q=red.q,
        inputs=red.inputs,
        mass_matrix=M,
        forcing=sp.ImmutableMatrix(forcing),
        rates=red.rates,
        system_name=system.name,
        parameters=system.symbols,
        reduction=red,
    )

    modes = mode_steps(red, eom)  # at once: it also checks the friction elements

    def trail() -> tuple[Step, ...]:
        steps: list[Step] = [*kinematics_steps(red), *_energy_steps(red)]
        if n <= MAX_SHOWN:
            steps += _equation_steps(
                red, eom, kinetic, gravity, potential, dissipative, generalized, friction
            )
        steps += modes
        steps.append(result_step(red, eom))
        return tuple(steps)

    return Derivation("Lagrange", system.name, eom, trail)


def _equation_steps(
    red: Reduction,
    eom: EOM,
    kinetic: Assembly,
    gravity: Assembly,
    potential: Assembly,
    dissipative: Assembly,
    generalized: Assembly,
    friction: Assembly | None = None,
) -> list[Step]:
    """Write out each Lagrange equation: the partial derivatives, then the equation."""
    Tsym, Vsym, Dsym = sp.symbols("T V D")
    M = eom.mass_matrix
    qd = eom.qdot
    qdd = eom.qddot
    kin_rows = combine([(1, kinetic)])
    grav_rows = combine([(1, gravity)])
    spring_rows = combine([(1, potential)])
    damper_rows = combine([(1, dissipative)])
    Q_rows = combine([(1, generalized), *([(-1, friction)] if friction is not None else [])])
    mass_rows: list[list[tuple[int, sp.Expr]]] = [[] for _ in red.names]
    for (j, l_), v in sorted(M.todok().items()):
        mass_rows[j].append((l_, v))
    steps = []
    for j, name in enumerate(red.names):
        p_j = sp.Add(*(product(v, qd[l_]) for l_, v in mass_rows[j]))
        inertia_j = sp.Add(*(product(v, qdd[l_]) for l_, v in mass_rows[j]))
        driven = kin_rows[j]
        dV = sp.Add(spring_rows[j], -grav_rows[j])
        dD = damper_rows[j]
        Q = Q_rows[j]
        qj, qdj = red.q[j], qd[j]
        Qsym = sp.Symbol(f"Q_{name}")
        lhs = ddt(partial(Tsym, qdj)) - partial(Tsym, qj) + partial(Vsym, qj) + partial(Dsym, qdj)
        eqs: tuple[sp.Eq, ...] = (
            equation(
                partial(Tsym, qdj), p_j + (sp.Integer(0) if driven == 0 else sp.Symbol("p_u"))
            ),
            equation(ddt(partial(Tsym, qdj)), inertia_j + driven),
            equation(partial(Tsym, qj), 0),
            equation(partial(Vsym, qj), dV),
            equation(partial(Dsym, qdj), dD),
            equation(Qsym, Q),
            equation(lhs, Qsym),
            equation(inertia_j + driven + dV + dD, Q),
        )
        eqs = (equation(partial(Tsym, qdj), p_j), *eqs[1:]) if driven == 0 else eqs[1:]
        steps.append(
            Step(
                f"Lagrange's equation for {name}",
                "The partial derivatives of T, V and D with respect to this coordinate, the "
                "generalized force, and Lagrange's equation.",
                eqs,
                kind="lagrange",
                body=name,
            )
        )
    return steps


def _energy_steps(red: Reduction) -> tuple[Step, ...]:
    system = red.system
    T, V, D, work = [], [], [], []
    for m in system.inertials:
        x = display_position(red, m.at)
        if m.at not in red.swinging:  # else in its large-angle bar's energy
            T.append(m.kinetic_energy(red.rate_subs(dot(x))))
        gamma = system.coordinate(m.at).gravity
        if gamma != 0 and system.gravity is not None and system.bar_of_point(m.at) is None:
            V.append(-m.inertia * system.gravity * gamma * x)
    if system.bodies:
        T_bars, V_bars = bar_energies(red, reduced=False)
        T += T_bars
        V += V_bars
    for b in system.branches:
        e, edot = extension(red, b, reduced=False)
        if (v := b.potential_energy(e)) != 0:
            V.append(v)
        if (d := b.dissipation(edot)) != 0:
            D.append(d)
    for src in system.sources:
        if hasattr(src, "load"):
            work.append(src.load * virtual(display_position(red, src.at)))
    Tsym, Vsym, Dsym = sp.symbols("T V D")
    reduce_nodes: Substitution = {
        display_position(red, n): x
        for n, x in zip(red.nodes, red.position, strict=True)
        if n not in red.prescribed and display_position(red, n) != x
    }
    steps = []
    for sym, terms, title, text in (
        (Tsym, T, "Kinetic energy", "The kinetic energy of every mass and rotor:"),
        (
            Vsym,
            V,
            "Potential energy",
            "The elastic energy of the springs and the gravitational energy:",
        ),
        (
            Dsym,
            D,
            "Rayleigh dissipation function",
            "Half the damping coefficient times the squared relative velocity, per damper:",
        ),
    ):
        if not terms:
            steps.append(Step(title, "There is none.", (equation(sym, 0),), kind="energy"))
            continue
        total = sp.Add(*terms)
        eqs = [equation(sym, total)]
        if reduce_nodes and len(terms) <= 30:
            in_q = red.rate_subs(total.subs(reduce_nodes).doit())
            eqs.append(equation(sym, sp.factor_terms(in_q)))
        steps.append(Step(title, text, tuple(eqs), kind="energy"))
    if any(not b.large_angle for b in system.bodies):
        _, small = bar_energies(red, reduced=True, small_only=True)
        if small:
            steps.append(
                Step(
                    "Small angles",
                    "The bars turn through small angles: to second order, sin θ ≈ θ and "
                    "cos θ ≈ 1 − θ²/2, so the gravitational energy of the weights they carry is",
                    (equation(sp.Symbol("V_g"), sp.factor_terms(sp.Add(*small))),),
                    kind="energy",
                )
            )
    if work:
        steps.append(
            Step(
                "Generalized forces",
                "The virtual work of the applied forces and torques; the coefficient of each "
                "virtual displacement of a generalized coordinate is its generalized force.",
                (equation(virtual(sp.Symbol("W")), sp.Add(*work)),),
                kind="energy",
            )
        )
    return tuple(steps)
