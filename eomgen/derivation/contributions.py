r"""Which element put which term into the equations of motion: the stamping record as data.

Both derivation methods stamp every element into the rows of the EOM
through the sparse kinematic Jacobian (:mod:`eomgen.derivation.common`).
:func:`contributions` runs the same stamps one element at a time, each into
an assembly of its own, and returns what each element adds to the residual

.. math:: r(q, \dot q, \ddot q, u, t) = M(q)\,\ddot q - f(q, \dot q, u, t)

row by row. The contributions add up to :meth:`EOM.residual` exactly (a
test checks it for every system file), so a term of the EOM can be traced to
the elements that produced it. The derivations themselves are unchanged.

Examples
--------
>>> import eomgen as eg
>>> sdof = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
...                           eg.Force("F", at="x")))
>>> [(c.label, c.rows[0]) for c in contributions(sdof)]
[('mass m', m*Derivative(x(t), (t, 2))), ('spring k', k*x(t)), ('input F', -F(t))]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, TypeAlias

import sympy as sp

from eomgen.derivation.bodies import stamp_bodies_lagrange
from eomgen.derivation.common import (
    Assembly,
    branch_label,
    stamp_branch,
    stamp_gravity,
    stamp_inertia,
    stamp_sources,
)
from eomgen.kinematics import Reduction, reduce
from eomgen.model import Inertia, System
from eomgen.notation import dot

__all__ = ["Contribution", "ContributionKind", "contributions"]

#: What an element contributes: inertia (a mass or rotor), a branch (spring, damper, cord,
#: contact), gravity (the weight of a mass) or a load (an applied force or torque).
ContributionKind: TypeAlias = Literal["inertia", "branch", "gravity", "load"]


@dataclass(frozen=True, slots=True)
class Contribution:
    r"""What one element adds to each row of the residual :math:`M\ddot q - f`.

    Attributes
    ----------
    element : str
        The element's name in the system (a weight is named after its mass).
    kind : str
        ``"inertia"`` (a mass or rotor), ``"branch"`` (spring, damper, cord,
        contact), ``"gravity"`` (the weight of a mass) or ``"load"`` (an
        applied force or torque).
    label : str
        The element in words: ``"mass m"``, ``"spring k1"``, ``"weight of M"``,
        ``"input F"``.
    rows : tuple of sympy.Expr
        Its terms in each residual row, in the order of the coordinates.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Damper("c", between=("x", eg.GROUND))))
    >>> contributions(s)[1].kind
    'branch'
    """

    element: str
    kind: ContributionKind
    label: str
    rows: tuple[sp.Expr, ...]


def _inertial_rows(red: Reduction, asm: Assembly) -> list[sp.Expr]:
    r"""The rows of :math:`M \ddot q` for the mass matrix an assembly holds."""
    acc = [dot(qi, 2) for qi in red.q]
    inertial = [sp.Integer(0)] * red.dof
    for (i, j), v in asm.mass_matrix().todok().items():
        inertial[i] += v * acc[j]
    return inertial


def _inertia_rows(red: Reduction, name: str) -> tuple[sp.Expr, ...]:
    asm = Assembly(red)
    stamp_inertia(red, asm, lambda m: m.inertia, only=name)
    inertial = _inertial_rows(red, asm)
    return tuple(a + b for a, b in zip(inertial, asm.rows(), strict=True))


def _bodies_rows(red: Reduction) -> tuple[tuple[sp.Expr, ...], tuple[sp.Expr, ...]]:
    """The rigid bodies' terms together: their inertia, and the weights they carry."""
    kinetic, gravity = Assembly(red), Assembly(red)
    stamp_bodies_lagrange(red, kinetic, gravity)
    inertial = _inertial_rows(red, kinetic)
    moving = tuple(a + b for a, b in zip(inertial, kinetic.rows(), strict=True))
    return moving, tuple(-r for r in gravity.rows())


def contributions(model: System | Reduction) -> tuple[Contribution, ...]:
    r"""Return each element's terms in the residual :math:`M\ddot q - f`, in declaration order.

    Parameters
    ----------
    model : System or Reduction
        The system (reduced here) or an existing reduction.

    Returns
    -------
    tuple of Contribution
        One per mass or rotor, per spring, damper, cord or contact, per weight
        and per applied force or torque, and one for all the rigid bodies (bars,
        disks) together with the weights on their points; elements that stamp nothing
        (transformers, prescribed motions) act through the others' terms.
        Their sum is the EOM's residual.

    Examples
    --------
    >>> import eomgen as eg
    >>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
    ...                         eg.Damper("c", between=("z", eg.GROUND))))
    >>> total = sum((c.rows[0] for c in contributions(car)), sp.Integer(0))
    >>> sp.expand(total - eg.derive(car).eom.residual()[0])
    0
    """
    red = model if isinstance(model, Reduction) else reduce(model)
    system = red.system
    out: list[Contribution] = []
    branches = {b.name: b for b in system.branches}
    inertials = {m.name: m for m in system.inertials}
    sources = {s.name for s in system.sources if hasattr(s, "load")}
    bodies = [b.name for b in system.bodies]
    for e in system.elements:
        name = e.name
        if bodies and name == bodies[0]:
            # the bars are stamped together (their kinetic and potential energy, and the
            # weights of the masses on their points): one contribution for all of them
            label = ("bar " if len(bodies) == 1 else "bars ") + ", ".join(bodies)
            moving, weights = _bodies_rows(red)
            out.append(Contribution(name, "inertia", label, moving))
            if any(r != 0 for r in weights):
                out.append(Contribution(name, "gravity", f"weight on {label}", weights))
        elif name in inertials:
            kind = "rotor" if isinstance(e, Inertia) else "mass"
            out.append(Contribution(name, "inertia", f"{kind} {name}", _inertia_rows(red, name)))
            asm = Assembly(red)
            stamp_gravity(red, asm, only=name)
            rows = tuple(-r for r in asm.rows())
            if any(r != 0 for r in rows):
                out.append(Contribution(name, "gravity", f"weight of {name}", rows))
        elif name in branches:
            asm = Assembly(red)
            b = branches[name]
            stamp_branch(red, asm, b, tension=True)
            out.append(Contribution(name, "branch", branch_label(b), tuple(asm.rows())))
        elif name in sources:
            asm = Assembly(red)
            stamp_sources(red, asm, only=name)
            out.append(Contribution(name, "load", f"input {name}", tuple(-r for r in asm.rows())))
    return tuple(out)
