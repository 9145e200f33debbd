r"""The modes of non-smooth elements as derivation steps: slip, stick, breakaway, impact, dead band.

The canonical EOM holds friction in its **slip** mode,
:math:`T = \mu_k N \operatorname{sgn}\dot e`. The **stick** mode replaces the sign by
the unknown constraint force: :math:`T = F` with the constraint :math:`\dot e = 0`,
so :math:`\ddot e = 0`; solving :math:`M\ddot q = f(F)` and :math:`\ddot e(\ddot q) = 0`
together gives :math:`F` as a formula in the state and the inputs
(:func:`stick_force`). Both methods derive the same :math:`f`, so both give the same
mode equations (a test checks it).

Examples
--------
>>> import eomgen as eg
>>> m, k = sp.symbols("m k", positive=True)
>>> s = eg.System("belt", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
...     eg.Friction("f", between=("x", "b"), mu_k="mu_k", mu_s="mu_s", normal="N"),
...     eg.Motion("v_b", at="b", kind="velocity")))
>>> F = stick_force(eg.derive(s).eom, s.element("f"))
>>> F
k*x(t) + m*Derivative(v_b(t), t)
"""

from __future__ import annotations

from typing import cast

import sympy as sp

from eomgen.derivation.common import branch_jacobian, extension
from eomgen.derivation.eom import EOM, Step
from eomgen.errors import ModelError
from eomgen.kinematics import Reduction
from eomgen.model import GROUND, Backlash, Friction, RotationalFriction, Stop
from eomgen.notation import dot, equation, t

__all__ = ["friction_signs", "mode_steps", "stick_force"]


def friction_signs(expr: sp.Expr, edot: sp.Expr, replacement: sp.Expr) -> sp.Expr:
    r"""Replace every :math:`\operatorname{sgn}(\pm\dot e)` in ``expr`` by :math:`\pm` ``replacement``.

    Examples
    --------
    >>> v, w, s = sp.symbols("v w s", real=True)
    >>> friction_signs(3 * sp.sign(w - v) + sp.sign(v), v - w, s)
    -3*s + sign(v)
    """

    def swap(arg: sp.Expr) -> sp.Expr:
        if sp.expand(arg - edot) == 0:
            return replacement
        if sp.expand(arg + edot) == 0:
            return -replacement
        return sp.sign(arg)

    return cast(sp.Expr, expr.replace(sp.sign, swap))


def _accelerations(eom: EOM) -> tuple[sp.Symbol, ...]:
    return tuple(sp.Dummy(f"a_{n}") for n in eom.names)


def stick_force(eom: EOM, f: Friction) -> sp.Expr:
    r"""Return the force :math:`F` that keeps ``f`` stuck (:math:`\dot e = 0`), as a formula.

    The other friction elements stay in their slip law. :math:`F` is the tension
    (positive when it pulls the two ends together, like the slip law
    :math:`\mu_k N \operatorname{sgn}\dot e`); the element breaks away when
    :math:`|F| > \mu_s N` and then slips with :math:`\operatorname{sgn}\dot e = \operatorname{sgn} F`.

    Parameters
    ----------
    eom : EOM
        Equations of motion from a derivation (they carry their reduction).
    f : Friction
        One of the system's friction elements.

    Returns
    -------
    sympy.Expr
        :math:`F` in the coordinates, their rates and the inputs.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("floor", (eg.Mass("m", at="x"), eg.Force("P", at="x"),
    ...     eg.Friction("f", between=("x", eg.GROUND), mu_k="mu", normal="N")))
    >>> stick_force(eg.derive(s).eom, s.element("f"))
    -P(t)
    """
    red = eom.reduction
    if red is None:
        msg = "stick_force needs an EOM from a derivation (it carries its system)"
        raise ModelError(msg)
    _e, edot = extension(red, f, reduced=True)
    F = sp.Symbol(f"F_{f.name}", real=True)
    forcing = [
        friction_signs(eom.forcing[i], edot, F / f.slip_force) for i in range(eom.forcing.rows)
    ]
    acc = _accelerations(eom)
    rule = {q.diff(t, 2): a for q, a in zip(eom.q, acc, strict=True)}
    M = sp.Matrix(eom.mass_matrix)
    rows = [
        sp.Add(*(M[i, j] * acc[j] for j in range(len(acc)))) - forcing[i] for i in range(len(acc))
    ]
    constraint = sp.diff(edot, t).xreplace(rule)
    solution = sp.solve([*rows, constraint], [*acc, F], dict=True)
    if len(solution) != 1 or F not in solution[0]:
        msg = f"friction '{f.name}': the stick mode has no unique constraint force (the bodies it joins carry no mass?)"
        raise ModelError(msg)
    return sp.simplify(solution[0][F])


def _words(f: Friction) -> dict[str, str]:
    """The words of a sliding pad or of a brake / clutch in its mode steps."""
    if isinstance(f, RotationalFriction):
        return {
            "force": "torque",
            "surfaces": "linings",
            "slide": "slip",
            "v": "ω",
            "v_symbol": "omega",
            "F": "T",
            "limit": "T_s",
            "what": "brake" if GROUND in f.between else "clutch",
        }
    return {
        "force": "force",
        "surfaces": "surfaces",
        "slide": "slide",
        "v": "v",
        "v_symbol": "v",
        "F": "F",
        "limit": "μ_s N",
        "what": "friction",
    }


def _slip_rows(f: Friction, edot: sp.Expr) -> tuple[list[sp.Eq], sp.Symbol, sp.Eq]:
    """The slip law's rows (relative rate, normal force / capacity, law), the symbols F and F_s."""
    w = _words(f)
    v_rel, F = sp.Symbol(f"{w['v_symbol']}_{f.name}"), sp.Symbol(f"{w['F']}_{f.name}")
    rows = [equation(v_rel, edot)]
    if isinstance(f, RotationalFriction):
        Tk, Ts = sp.Symbol(f"T_k_{f.name}"), sp.Symbol(f"T_s_{f.name}")
        if f.needs_normal:
            N, r = sp.Symbol(f"N_{f.name}"), sp.Symbol(f"r_{f.name}")
            rows += [equation(N, f.normal_force), equation(r, cast(sp.Expr, f.radius))]
            rows.append(equation(Tk, f.mu_k * N * r))
            limit: sp.Expr = f.mu_s * N * r
        else:
            rows.append(equation(Tk, f.slip_force))
            limit = f.breakaway_force
        rows.append(equation(F, Tk * sp.sign(v_rel)))
        return rows, F, equation(Ts, limit)
    N = sp.Symbol(f"N_{f.name}")
    rows += [equation(N, f.normal_force), equation(F, f.mu_k * N * sp.sign(v_rel))]
    return rows, F, equation(sp.Symbol(f"Fmax_{f.name}"), f.mu_s * N)


def _friction_steps(red: Reduction, eom: EOM, f: Friction) -> list[Step]:
    _e, edot = extension(red, f, reduced=False)
    w = _words(f)
    law, F, limit = _slip_rows(f, edot)
    a, b = f.between
    formula = stick_force(eom, f) if len(eom.q) <= 6 else None
    v_fn = sp.Function(f"{w['v_symbol']}_{f.name}")(t)
    stick_rows = [equation(v_fn, 0), equation(dot(v_fn), 0)]
    if formula is not None:
        stick_rows.append(equation(F, formula))
    kinetic = "T_k" if isinstance(f, RotationalFriction) else "μ_k N"
    return [
        Step(
            f"Friction {f.name}: slip mode",
            f"While the {w['surfaces']} {w['slide']}, the friction {w['force']} has the kinetic "
            f"magnitude {kinetic} and opposes the relative {'angular ' if w['v'] == 'ω' else ''}"
            f"velocity of {b} with respect to {a}; it acts on {a} with +{w['F']} "
            f"and on {b} with −{w['F']} (this is the law in the equations of motion, a "
            "generalized non-conservative force in Lagrange's equation).",
            tuple(law),
            kind="mode",
            body=f.name,
        ),
        Step(
            f"Friction {f.name}: stick mode",
            f"While the {w['surfaces']} stick, the relative velocity is held at zero: a "
            f"constraint. The friction {w['force']} is then whatever keeps it there; solving "
            f"the equations of motion with the unknown {w['F']} and the constraint together "
            "gives it as a formula:",
            tuple(stick_rows),
            kind="mode",
            body=f.name,
        ),
        Step(
            f"Friction {f.name}: breakaway",
            f"The {w['surfaces']} stay stuck while |{w['F']}_{f.name}| ≤ {w['limit']}. They "
            f"break away when |{w['F']}_{f.name}| > {w['limit']} and then slip with "
            f"sgn {w['v']} = sgn {w['F']}. A slip phase ends when {w['v']} returns to zero "
            f"and the stick {w['force']} there is within {w['limit']} (else the slip reverses).",
            (limit,),
            kind="mode",
            body=f.name,
        ),
    ]


def _driven_friction_step(red: Reduction, f: Friction) -> Step:
    _, edot = extension(red, f, reduced=False)
    law, _F, _limit = _slip_rows(f, edot)
    return Step(
        f"Friction {f.name}",
        "Both of its ends move as prescribed: it slips whenever their relative velocity is "
        f"not zero, and its {_words(f)['force']} acts on the sources only (it is not in the "
        "equations of motion).",
        tuple(law),
        kind="mode",
        body=f.name,
    )


def _stop_steps(red: Reduction, s: Stop) -> list[Step]:
    e, _edot = extension(red, s, reduced=False)
    r = sp.Symbol(f"e_{s.name}")
    v_minus, v_plus = (
        sp.Symbol(rf"\dot{{e}}^-_{{{s.name}}}"),
        sp.Symbol(rf"\dot{{e}}^+_{{{s.name}}}"),
    )
    return [
        Step(
            f"Stop {s.name}: impact",
            "The stop carries no force while open (e > −g). It closes when e = −g; the "
            "impact is instantaneous and reverses the relative velocity by the coefficient "
            "of restitution. A body that comes to rest on it stays while the stop pushes, "
            "and leaves when the force would pull.",
            (
                equation(sp.Symbol("e"), e),
                equation(sp.Symbol("g"), s.gap),
                equation(r, s.restitution),
                equation(v_plus, -r * v_minus),
            ),
            kind="mode",
            body=s.name,
        )
    ]


def _backlash_steps(red: Reduction, bl: Backlash) -> list[Step]:
    e, _ = extension(red, bl, reduced=False)
    d, T, h = sp.Symbol("e"), sp.Symbol(f"T_{bl.name}"), bl.half
    if bl.rigid:
        r = sp.Symbol(f"e_{bl.name}")
        v_minus, v_plus = sp.Symbol(r"\dot{e}^-"), sp.Symbol(r"\dot{e}^+")
        return [
            Step(
                f"Backlash {bl.name}: dead band",
                f"The teeth transmit no torque inside the band |e| < b/2 (b = {bl.band}). They "
                "meet rigidly at either edge: an impact reverses the relative velocity by the "
                "coefficient of restitution; in contact they drive while the tooth force "
                "pushes, and separate when it would pull (a stop on each flank).",
                (
                    equation(d, e),
                    equation(T, 0),
                    equation(v_plus, -r * v_minus),
                    equation(r, bl.restitution),
                ),
                kind="mode",
                body=bl.name,
            )
        ]
    dead = sp.Piecewise((bl.k * (d - h), d > h), (bl.k * (d + h), d < -h), (0, True))
    return [
        Step(
            f"Backlash {bl.name}: dead band",
            f"The teeth transmit no torque inside the band |e| < b/2 (b = {bl.band}); in "
            "contact on either side the mesh stiffness acts. The simulation locates the "
            "edges of the band as events.",
            (equation(d, e), equation(T, dead)),
            kind="mode",
            body=bl.name,
        )
    ]


def mode_steps(red: Reduction, eom: EOM) -> list[Step]:
    """Return the mode steps of the system's friction elements, stops and backlash, in order.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("bounce", (eg.Mass("m", at="y"), eg.Stop("floor", between=(eg.GROUND, "y"),
    ...     restitution=0.5)))
    >>> [st.title for st in mode_steps(eg.reduce(s), eg.derive(s).eom)]
    ['Stop floor: impact']
    """
    steps: list[Step] = []
    rates: dict[str, sp.Expr] = {}
    for b in red.system.branches:
        if isinstance(b, Friction):
            edot = extension(red, b, reduced=True)[1]
            for other, rate in rates.items():
                if sp.expand(rate - edot) == 0 or sp.expand(rate + edot) == 0:
                    msg = f"friction elements '{other}' and '{b.name}' act on the same relative motion: combine them into one (their normal forces add)"
                    raise ModelError(msg)
            rates[b.name] = edot
    for b in red.system.branches:
        match b:
            case Friction() if not branch_jacobian(red, b):
                steps.append(_driven_friction_step(red, b))
            case Friction():
                steps += _friction_steps(red, eom, b)
            case Stop():
                steps += _stop_steps(red, b)
            case Backlash():
                steps += _backlash_steps(red, b)
    return steps
