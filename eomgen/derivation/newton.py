r"""Newton's method: a free-body diagram per body, internal forces, then elimination.

Every node is a body (massive or massless). Its free-body diagram lists the
forces along its positive direction: element tensions, weights, inputs and
the constraint forces of the transformers it touches. Newton's second law
per body, the internal forces solved from the massless bodies, and finally
the projection of all bodies' equations on the generalized coordinates
(virtual work) eliminates the constraint forces, because
:math:`\sum_i a_i\,\partial x_i/\partial q_j = 0` for every constraint.
"""

from __future__ import annotations

import random

import numpy as np
import sympy as sp

from eomgen.derivation.bodies import _reduce, body_node_terms, stamp_bodies_newton
from eomgen.derivation.common import (
    Assembly,
    branch_label,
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
from eomgen.derivation.eom import EOM, Derivation, Force, Step, tidy, time_variables
from eomgen.derivation.modes import mode_steps
from eomgen.kinematics import Reduction, reduce
from eomgen.model import GROUND, System
from eomgen.notation import Substitution, dot, equation, product, t

__all__ = ["newton"]


def _node_forces(red: Reduction, *, reduced: bool) -> dict[str, list[Force]]:
    """Return the external forces on each node (constraint forces excluded)."""
    system = red.system
    forces: dict[str, list[Force]] = {n: [] for n in red.nodes}
    g = system.gravity
    for m in system.inertials:
        gamma = system.coordinate(m.at).gravity
        if gamma != 0 and g is not None and system.bar_of_point(m.at) is None:
            forces[m.at].append(Force(f"weight of {m.name}", m.inertia * g * gamma))
    for b in system.branches:
        e, edot = extension(red, b, reduced=reduced)
        tension = b.tension(e, edot)
        if tension == 0:  # a rigid stop acts only through impacts and while resting
            continue
        a, c = b.between
        label = branch_label(b)
        if a != GROUND:
            forces[a].append(Force(label, tension))
        if c != GROUND:
            forces[c].append(Force(label, -tension))
    for src in system.sources:
        if hasattr(src, "load"):
            forces[src.at].append(Force(f"input {src.name}", src.load))
    if system.bodies:
        for n, (E, weights) in body_node_terms(red).items():
            own = _own_acceleration(E, n, red)
            if reduced:
                forces[n] += [Force(f.label, _reduce(red, f.value)) for f in weights]
                forces[n].append(Force("bar inertia", -_reduce(red, E)))
            else:
                forces[n] += weights
                if n in red.swinging:  # no diagram of its own: all of it moves to the bar
                    forces[n].append(Force("bar inertia", -E))
                elif sp.expand(E - own) != 0:
                    forces[n].append(Force("bar inertia (other coordinates)", -sp.expand(E - own)))
    for n in sorted(red.swinging, key=lambda p: -_depth(system, p)):  # deepest first
        # a large-angle bar's point: its forces act on the bar
        found = system.bar_of_point(n)
        assert found is not None
        bar, pos = found
        theta = display_position(red, bar.angle)
        arms = [(bar.pivot, sp.Integer(1)), (bar.angle, pos * sp.cos(theta))]
        if reduced:
            arms = [
                (bar.pivot, sp.Integer(1)),
                (bar.angle, pos * sp.cos(red.position_of(bar.angle))),
            ]
        for target, arm in arms:
            if target != GROUND and target not in red.prescribed:
                forces[target] += [
                    Force(f"{f.label} at point {n}", arm * f.value) for f in forces[n]
                ]
        forces[n] = []
    return forces


def _depth(system: System, node: str) -> int:
    """How many large-angle bars ``node`` hangs below (a point of a bar hanging from a point...)."""
    depth, seen = 0, set()
    found = system.bar_of_point(node)
    while found is not None and node not in seen:
        seen.add(node)
        depth += 1
        node = found[0].pivot
        found = system.bar_of_point(node)
    return depth


def _own_acceleration(E: sp.Expr, node: str, red: Reduction) -> sp.Expr:
    """The part of a bar's inertial term on ``node`` that is its own acceleration."""
    acc = display_position(red, node).diff(t, 2)
    return sp.expand(E).coeff(acc) * acc


def _inertia(red: Reduction, *, bodies: bool = False) -> dict[str, sp.Expr]:
    out: dict[str, sp.Expr] = {n: sp.Integer(0) for n in red.nodes}
    for m in red.system.inertials:
        if m.at not in red.swinging:  # carried by its large-angle bar
            out[m.at] += m.inertia
    if bodies and red.system.bodies:  # the bars' own-acceleration coefficients (for display)
        for n, (E, _) in body_node_terms(red).items():
            acc = display_position(red, n).diff(t, 2)
            out[n] += sp.expand(E).coeff(acc)
    return out


def _constraint_forces(red: Reduction) -> dict[str, list[Force]]:
    out: dict[str, list[Force]] = {n: [] for n in red.nodes}
    for c in red.constraints:
        for n, a in c.terms:
            out[n].append(
                Force(
                    f"{c.force_name} {c.multiplier} ({c.element})", a * c.multiplier, internal=True
                )
            )
    return out


def _fbd_steps(red: Reduction) -> tuple[Step, ...]:
    forces = _node_forces(red, reduced=False)
    internal = _constraint_forces(red)
    inertia = _inertia(red, bodies=True)
    steps = []
    for n in red.nodes:
        if n in red.prescribed or n in red.swinging:
            continue
        coord = red.system.coordinate(n)
        all_forces = tuple(forces[n] + internal[n])
        x = display_position(red, n)
        lhs = product(inertia[n], dot(x, 2))
        rhs = sp.Add(*(f.value for f in all_forces))
        where = f" (positive {coord.positive})" if coord.positive else ""
        body = "body" if inertia[n] != 0 else "massless node"
        kind = "torques" if coord.kind.value == "rotational" else "forces"
        steps.append(
            Step(
                f"Free-body diagram of {n}",
                f"The {kind} on the {body} {n}{where}, each taken along its positive direction, "
                "and Newton's second law.",
                (equation(lhs, rhs),),
                kind="fbd",
                body=n,
                forces=all_forces,
            )
        )
    return tuple(steps)


def _rank(rows: list[list[sp.Expr]], subs: Substitution) -> int:
    if not rows:
        return 0
    num = np.array([[float(sp.sympify(a).subs(subs)) for a in r] for r in rows], dtype=np.float64)
    return int(np.linalg.matrix_rank(num))


def _internal_force_steps(red: Reduction, body_eqs: dict[str, sp.Expr]) -> tuple[Step, ...]:
    """Solve the body equations for the constraint forces (teaching step)."""
    cons = [c for c in red.constraints if not c.redundant]
    if not cons or len(cons) > 20 or any(c.redundant for c in red.constraints):
        return ()
    lam = [c.multiplier for c in cons]
    inertia = _inertia(red)
    pref = {n: i for i, n in enumerate(red.nodes)}
    order = sorted(
        (n for n in red.nodes if n not in red.prescribed and n not in red.swinging),
        key=lambda n: (inertia[n] != 0, n in red.names, pref[n]),
    )
    coeff = {n: [sp.diff(body_eqs[n], lk) for lk in lam] for n in order}
    rng = random.Random(7)
    symbols = set().union(*(sp.Matrix(coeff[n]).free_symbols for n in order))
    subs: Substitution = {s_: rng.uniform(0.5, 2.0) for s_ in symbols}
    chosen: list[str] = []
    for n in order:
        if _rank([coeff[m] for m in [*chosen, n]], subs) > len(chosen):
            chosen.append(n)
        if len(chosen) == len(lam):
            break
    if len(chosen) < len(lam):
        return ()
    A = sp.Matrix([coeff[n] for n in chosen])
    b = sp.Matrix(
        [-(body_eqs[n] - sum(a * lk for a, lk in zip(coeff[n], lam, strict=True))) for n in chosen]
    )
    sol = A.LUsolve(b)
    variables = time_variables(red.q, red.inputs)
    values: Substitution = {lk: tidy(v, variables) for lk, v in zip(lam, sol, strict=True)}
    steps = [
        Step(
            "Internal forces",
            "Solving the free-body equations of "
            + ", ".join(chosen)
            + " (written in the generalized coordinates) for the constraint forces:",
            tuple(equation(lk, v) for lk, v in values.items()),
            kind="internal",
        )
    ]
    rest = [n for n in order if n not in chosen]
    eqs = []
    for n in rest:
        e = sp.expand(body_eqs[n].subs(values))
        if e != 0:
            acc = [dot(qi, 2) for qi in red.q]
            lhs, rhs = _split_lhs(e, acc, red.q)
            eqs.append(equation(tidy(lhs, variables), tidy(rhs, variables)))
    if eqs:
        steps.append(
            Step(
                "Eliminate the internal forces",
                "Substituting them into the equations of " + ", ".join(rest) + ":",
                tuple(eqs),
                kind="internal",
            )
        )
    return tuple(steps)


def _split_lhs(e: sp.Expr, acc: list[sp.Expr], q: tuple[sp.Expr, ...]) -> tuple[sp.Expr, sp.Expr]:
    terms = sp.Add.make_args(e)
    lhs = sp.Add(*(a for a in terms if any(a.has(qi) for qi in q)))
    rhs = -sp.Add(*(a for a in terms if not any(a.has(qi) for qi in q)))
    return sp.collect(lhs, acc), rhs


def newton(model: System | Reduction) -> Derivation:
    r"""Derive the equations of motion from free-body diagrams (Newton's second law).

    Parameters
    ----------
    model : System or Reduction
        The system (reduced here) or an existing reduction.

    Returns
    -------
    Derivation
        The steps (kinematics, a free-body diagram per body, internal forces,
        elimination by virtual work) and the canonical EOM.

    Examples
    --------
    >>> import sympy as sp
    >>> import eomgen as eg
    >>> d = newton(eg.System("sdof", (eg.Mass("m", at="x"), eg.Damper("c", between=("x", eg.GROUND)))))
    >>> d.eom.mass_matrix[0, 0]
    m
    """
    red = model if isinstance(model, Reduction) else reduce(model)
    asm = Assembly(red)
    # m xddot = sum of forces: inertia from each body's own Newton's law
    stamp_inertia(red, asm, lambda m: m.inertia)
    loads = Assembly(red)
    stamp_gravity(red, loads)
    stamp_sources(red, loads)
    for b in red.system.branches:
        stamp_branch(red, asm, b, tension=True)
    if red.system.bodies:
        stamp_bodies_newton(red, asm, loads)
    # forcing = loads - (projected element tensions and input-driven inertia)
    forcing = sp.ImmutableMatrix(combine([(1, loads), (-1, asm)]))
    M = asm.mass_matrix()
    body_eqs: dict[str, sp.Expr] = {}
    if red.constraints:
        inertia = _inertia(red)
        forces = _node_forces(red, reduced=True)
        for i, node in enumerate(red.nodes):
            if node in red.prescribed or node in red.swinging:
                continue
            acc = red.rate_subs(sp.diff(red.position[i], t, 2))
            total = sp.Add(*(f.value for f in forces[node]))
            lam = sp.Add(
                *(a * c.multiplier for c in red.constraints for nn, a in c.terms if nn == node)
            )
            body_eqs[node] = inertia[node] * acc - total - lam
    eom = EOM(
        names=red.names,
        q=red.q,
        inputs=red.inputs,
        mass_matrix=M,
        forcing=forcing,
        rates=red.rates,
        system_name=red.system.name,
        parameters=red.system.symbols,
        reduction=red,
    )

    modes = mode_steps(red, eom)  # at once: it also checks the friction elements

    def trail() -> tuple[Step, ...]:
        steps = [*kinematics_steps(red), *_fbd_steps(red)]
        internal = _internal_force_steps(red, body_eqs)
        steps += internal
        if red.constraints and not internal:
            steps.append(
                Step(
                    "Project on the generalized coordinates",
                    r"Multiplying each body's equation by the partial derivative of its displacement "
                    "with respect to each generalized coordinate and adding (virtual work) cancels every "
                    "constraint force, which does no work. This gives one equation per coordinate:",
                    eom.equations,
                    kind="result",
                )
            )
        steps += modes
        steps.append(result_step(red, eom))
        return tuple(steps)

    return Derivation("Newton", red.system.name, eom, trail)
