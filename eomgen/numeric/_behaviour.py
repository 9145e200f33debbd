r"""The symbolic core of behaviour -> element values in :mod:`eomgen.numeric.identify` (private).

The characteristic polynomial, rigid-body roots set aside, is matched to
:math:`s^2 + 2\zeta\omega_n s + \omega_n^2` or :math:`\tau s + 1`; with the
known values and relations the equations are counted against the unknowns,
solved by :func:`sympy.solve` and the real, positive solution is kept.

Examples
--------
>>> J, b = parameter("J"), parameter("b")
>>> poly, note = standard_form(J * s**2 + b * s)  # a rotor's angle: the root s = 0 aside
>>> match_behaviour(poly), note
([Eq(tau, J/b)], ' The free motion (a root s = 0) is set aside: dividing by s^1.')
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import cast

import sympy as sp

from eomgen.derivation import Step, derive
from eomgen.errors import IdentificationError, ModelError, UnboundParameterError
from eomgen.expr import parse_expression
from eomgen.linear import LinearModel, characteristic_polynomial, linearize, transfer
from eomgen.model import System
from eomgen.model.roles import parameter_roles
from eomgen.model.units import ROLES, to_si
from eomgen.notation import equation, parameter, s
from eomgen.numeric._budget import solve_seconds, time_limit
from eomgen.numeric.observe import GAIN, OMEGA_D, OMEGA_N, TAU, ZETA, Behaviour

__all__ = [
    "behaviour_equations",
    "behaviour_from",
    "declared",
    "element_steps",
    "linear",
    "match_behaviour",
    "relation",
    "roles",
    "si",
    "solve_positive",
    "split_unknowns",
    "standard_form",
    "units_of",
]


def roles(system: System) -> dict[str, str]:
    """Return the unit role of each parameter (:func:`eomgen.model.roles.parameter_roles`)."""
    return parameter_roles(system)


def si(
    values: Mapping[str, float | str] | None, roles: Mapping[str, str], what: str
) -> dict[str, float]:
    return {
        name: to_si(v, roles.get(name, "any"), name=name, context=what).value
        for name, v in (values or {}).items()
    }


def linear(model: System | LinearModel) -> tuple[LinearModel, System | None]:
    if isinstance(model, System):
        return linearize(derive(model).eom), model
    red = model.reduction
    return model, (red.system if red is not None else None)


def standard_form(p: sp.Expr) -> tuple[sp.Poly, str]:
    """Drop rigid-body roots s = 0; return the polynomial and a note when some were dropped."""
    poly = sp.Poly(sp.expand(p), s)
    low = min(k for (k,), _ in poly.terms())
    note = f" The free motion (a root s = 0) is set aside: dividing by s^{low}." if low else ""
    return sp.Poly(sp.expand(p / s**low), s), note


def match_behaviour(poly: sp.Poly) -> list[sp.Eq]:
    c = poly.all_coeffs()
    if poly.degree() == 2:
        return [
            sp.Eq(2 * ZETA * OMEGA_N, sp.cancel(c[1] / c[0]), evaluate=False),
            sp.Eq(OMEGA_N**2, sp.cancel(c[2] / c[0]), evaluate=False),
        ]
    if poly.degree() == 1:
        return [sp.Eq(TAU, sp.cancel(c[0] / c[1]), evaluate=False)]
    msg = (
        f"behaviour (zeta, omega_n, tau) describes a first- or second-order model; this "
        f"characteristic polynomial is of degree {poly.degree()}"
    )
    raise ModelError(msg)


def relation(text: str | sp.Eq) -> sp.Eq:
    if isinstance(text, sp.Eq):
        return text
    sides = text.split("=")
    if len(sides) != 2:
        msg = f"relation {text!r} must have exactly one '=' (as in 'k2 = 2*k')"
        raise ModelError(msg)
    lhs, rhs = (parse_expression(x, parameter, context=f"relation {text!r}") for x in sides)
    return sp.Eq(lhs, rhs, evaluate=False)


def solve_positive(
    eqs: list[sp.Eq], unknowns: list[sp.Symbol], values: dict[sp.Symbol, float]
) -> tuple[dict[sp.Symbol, sp.Expr], dict[sp.Symbol, float]]:
    """Solve ``eqs`` for ``unknowns``, symbolically (else with the numbers in); keep a real, positive solution."""
    numbers = {x: sp.Float(v) for x, v in values.items()}
    for system in (eqs, [e.xreplace(numbers) for e in eqs]):
        names = ", ".join(x.name for x in unknowns)
        try:
            with time_limit(solve_seconds(), f"solving the relations for {names}"):
                found = sp.solve(system, unknowns, dict=True)
            sols = [x for x in found if all(u in x for u in unknowns)]
        except NotImplementedError:
            sols = []
        for sol in sols:
            num = {u: complex(sp.N(sol[u].xreplace(numbers))) for u in unknowns}
            if all(
                abs(z.imag) < 1e-12 * (1 + abs(z)) and (z.real > 0 or not u.is_positive)
                for u, z in num.items()
            ):
                return sol, {u: z.real for u, z in num.items()}
    names = ", ".join(x.name for x in unknowns)
    msg = f"no positive solution for {names}: the observations and known values disagree"
    raise IdentificationError(msg)


def element_steps(
    poly: sp.Poly,
    note: str,
    eqs: list[sp.Eq],
    rel: list[sp.Eq],
    values: dict[sp.Symbol, float],
    sol: dict[sp.Symbol, sp.Expr],
    val: dict[sp.Symbol, float],
    units: dict[str, str],
) -> tuple[Step, ...]:
    """Return the derivation of element values from behaviour, step by step."""
    unknowns = list(val)
    names = ", ".join(x.name for x in unknowns)
    leading = poly.all_coeffs()[0]
    form = "s² + 2ζω_n s + ω_n²" if poly.degree() == 2 else "τ s + 1"
    return (
        Step(
            "Characteristic polynomial",
            f"The model's characteristic polynomial, det(Ms² + Cs + K).{note}",
            (equation(sp.Symbol("p(s)"), poly.as_expr()),),
            kind="identification",
        ),
        Step(
            "Standard form",
            f"Dividing by {leading} and matching {form} term by term.",
            tuple(equation(e.lhs, e.rhs) for e in eqs),
            kind="identification",
        ),
        *(
            (
                Step(
                    "Relations",
                    "The relations that hold between the parameters.",
                    tuple(equation(e.lhs, e.rhs) for e in rel),
                    kind="identification",
                ),
            )
            if rel
            else ()
        ),
        Step(
            "Known values",
            "The observed behaviour and the known values, in SI.",
            tuple(equation(x, sp.Float(v, 4)) for x, v in values.items()),
            kind="identification",
        ),
        Step(
            f"Solve for {names}",
            "Solving these equations for the unknowns.",
            tuple(equation(u, sol[u]) for u in unknowns),
            kind="identification",
        ),
        Step(
            "Element values",
            "; ".join(f"{u.name} = {val[u]:.4g} {units[u.name]}".strip() for u in unknowns) + ".",
            tuple(equation(u, sp.Float(val[u], 4)) for u in unknowns),
            kind="result",
        ),
    )


def behaviour_equations(
    lin: LinearModel, known: dict[sp.Symbol, float], transfer_pair: tuple[str, str] | None
) -> tuple[sp.Poly, str, list[sp.Eq]]:
    """Return the characteristic polynomial (rigid-body roots aside) and its behaviour equations."""
    poly, note = standard_form(characteristic_polynomial(lin))
    eqs = match_behaviour(poly)
    if OMEGA_D in known and not {ZETA, OMEGA_N} <= known.keys() and poly.degree() == 2:
        eqs.append(sp.Eq(OMEGA_D**2, OMEGA_N**2 * (1 - ZETA**2)))
    if GAIN in known:
        if transfer_pair is None:
            msg = "a steady-state gain was observed: give transfer_pair=(input, output)"
            raise ModelError(msg)
        eqs.append(sp.Eq(GAIN, transfer(lin, *transfer_pair).dc_gain()))
    return poly, note, eqs


def split_unknowns(
    eqs: list[sp.Eq],
    behaviour: dict[sp.Symbol, float],
    declared: dict[str, float],
    given: dict[str, float],
    solve_for: Sequence[str],
) -> tuple[dict[sp.Symbol, float], list[sp.Symbol]]:
    """Return the known values of the equations' symbols and the unknowns, checking that they match in number."""
    free = cast(set[sp.Symbol], set().union(*(e.free_symbols for e in eqs)) - {s})
    for n in [*given, *solve_for]:
        if parameter(n) not in free:
            msg = f"{n!r} is not a parameter of the model or the relations"
            raise ModelError(msg)
    values = {x: v for x, v in behaviour.items() if x in free}
    values |= {
        parameter(n): v for n, v in declared.items() if parameter(n) in free and n not in solve_for
    }
    values |= {parameter(n): v for n, v in given.items()}
    unknowns = sorted(free - values.keys(), key=lambda x: x.name)
    if len(eqs) != len(unknowns):
        more = (
            "give more known values or relations"
            if len(unknowns) > len(eqs)
            else "give fewer observations or known values"
        )
        names = ", ".join(x.name for x in unknowns) or "none"
        msg = (
            f"{len(eqs)} equation{'s' * (len(eqs) != 1)} for {len(unknowns)} "
            f"unknown{'s' * (len(unknowns) != 1)} ({names}): {more}"
        )
        raise ModelError(msg)
    return values, unknowns


def declared(system: System | None) -> dict[str, float]:
    """Return the values the system declares, by name (SI)."""
    return {p.name: p.value for p in system.parameters if p.value is not None} if system else {}


def behaviour_from(poly: sp.Poly, note: str, values: dict[sp.Symbol, float]) -> Behaviour:
    """Return the behaviour of a first- or second-order characteristic polynomial with numbers."""
    missing = sorted(x.name for x in poly.free_symbols - values.keys() - {s})
    if missing:
        msg = f"no values for {', '.join(missing)}"
        raise UnboundParameterError(msg)
    c = [float(x.xreplace(values)) for x in poly.all_coeffs()]
    eqs = match_behaviour(poly)
    if poly.degree() == 1:
        tau = c[0] / c[1]
        return Behaviour(
            tau=tau,
            steps=(
                Step(
                    "Time constant",
                    f"τ = {tau:.4g} s.{note}",
                    (equation(eqs[0].lhs, eqs[0].rhs), equation(TAU, sp.Float(tau, 4))),
                    kind="result",
                ),
            ),
        )
    wn = math.sqrt(c[2] / c[0])
    zeta = c[1] / (2 * math.sqrt(c[2] * c[0]))
    wd = wn * math.sqrt(1 - zeta**2) if zeta < 1 else None
    return Behaviour(
        zeta,
        wn,
        wd,
        steps=(
            Step(
                "Behaviour",
                (f"Matching s² + 2ζω_n s + ω_n²: ω_n = {wn:.4g} rad/s, ζ = {zeta:.4g}.{note}"),
                (
                    *(equation(e.lhs, e.rhs) for e in eqs),
                    equation(OMEGA_N, sp.Float(wn, 4)),
                    equation(ZETA, sp.Float(zeta, 4)),
                ),
                kind="result",
            ),
        ),
    )


_UNITS = {ZETA: "", OMEGA_N: "rad/s", OMEGA_D: "rad/s", TAU: "s", GAIN: ""}


def units_of(unknowns: list[sp.Symbol], roles: Mapping[str, str]) -> dict[str, str]:
    """Return the SI unit of each unknown: behaviour quantities, else from the parameter's role."""
    return {
        u.name: _UNITS[u] if u in _UNITS else ROLES.get(roles.get(u.name, "any"), "")
        for u in unknowns
    }
