r"""The canonical equations of motion and the derivation trail that produced them.

Both derivation methods return a :class:`Derivation` whose :attr:`~Derivation.eom`
is an :class:`EOM` in the canonical form

.. math:: M(q)\,\ddot q = f(q, \dot q, u, t)

with rows ordered like ``q`` and :math:`M = \partial^2 T/\partial\dot q^2`.
Two EOMs from different methods can be compared with :meth:`EOM.equivalent`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal, TypeAlias

import sympy as sp
from sympy.core.function import AppliedUndef

from eomgen import display
from eomgen.kinematics import Reduction
from eomgen.notation import Values, dot, entries, equation, latex, product

__all__ = ["EOM", "Derivation", "Force", "Step", "StepKind", "tidy", "time_variables"]

#: What a derivation step is, for presentation: a free-body diagram (``"fbd"``), the
#: energies (``"energy"``), Lagrange's equation for a coordinate (``"lagrange"``), the
#: constraint forces solved (``"internal"``), the kinematics (``"kinematics"``), a Laplace
#: transform step (``"laplace"``), an observation or an identification of a response
#: (``"observation"``, ``"identification"``), a mode of friction, a stop or a backlash
#: (``"mode"``), the result (``"result"``), or untagged (``""``).
StepKind: TypeAlias = Literal[
    "",
    "energy",
    "fbd",
    "identification",
    "internal",
    "kinematics",
    "lagrange",
    "laplace",
    "mode",
    "observation",
    "result",
]


@dataclass(frozen=True, slots=True)
class Force:
    """One entry of a free-body diagram: a force (or torque) along the body's positive direction.

    ``value`` is the signed component along the positive direction of the
    body's coordinate; ``symbol`` is its short name when it is an internal
    (constraint) force.
    """

    label: str
    value: sp.Expr
    internal: bool = False


@dataclass(frozen=True, slots=True)
class Step:
    """One step of a derivation: a title, one sentence, and its equations.

    ``forces`` lists a free-body diagram when the step is one (``body`` names
    the body); ``kind`` tags the step for presentation (:data:`StepKind`: ``"fbd"``,
    ``"energy"``, ``"kinematics"``, ``"result"``, ...).
    """

    title: str
    text: str
    equations: tuple[sp.Eq, ...] = ()
    kind: StepKind = ""
    body: str = ""
    forces: tuple[Force, ...] = ()


def tidy_coefficient(c: sp.Expr) -> sp.Expr:
    """Merge like terms of a coefficient without rewriting its fractions.

    Products are distributed over sums (``k (1 - L) - k`` becomes ``-k L``) but
    powers of sums are kept, so a reflected inertia reads
    ``M + 4 J/(r1 + r2)**2`` rather than one expanded fraction.
    """
    if is_expanded(c):
        return c
    return sp.expand(c, multinomial=False, power_exp=False, power_base=False, log=False)


def is_expanded(c: sp.Expr) -> bool:
    """Whether ``c`` is a sum of products of atoms and integer powers of atoms.

    Such an expression is its own expansion (``sympy.expand`` returns it
    unchanged), which is the common case of a coefficient (``k1 + k2``,
    ``-c/2``): the expansion is skipped.

    Examples
    --------
    >>> k, c = sp.symbols("k c")
    >>> is_expanded(k + 2 * c / k**2), is_expanded(k * (k + c))
    (True, False)
    """
    for term in sp.Add.make_args(c):
        for f in sp.Mul.make_args(term):
            if not (f.is_Atom or (isinstance(f, sp.Pow) and f.base.is_Atom and f.exp.is_Integer)):
                return False
    return True


def tidy(expr: sp.Expr, variables: list[sp.Expr]) -> sp.Expr:
    """Collect ``expr`` on ``variables`` (each coefficient tidied), variables first."""
    expr = sp.expand(expr)
    if expr == 0:
        return expr
    present = [v for v in variables if expr.has(v)]
    if not present:
        return tidy_coefficient(expr)
    parts = sp.collect(expr, present, evaluate=False)
    out = []
    for key, c in parts.items():
        out.append(tidy_coefficient(c) * key)
    return sp.Add(*out)


def time_variables(q: tuple[sp.Expr, ...], inputs: tuple[sp.Expr, ...]) -> list[sp.Expr]:
    """The functions of time an EOM row is collected on: q'', q', q, then inputs and rates."""
    out = [dot(qi, 2) for qi in q] + [dot(qi) for qi in q] + list(q)
    out += [dot(u, 2) for u in inputs] + [dot(u) for u in inputs] + list(inputs)
    return out


def _vanishes(e: sp.Expr) -> bool:
    """Whether ``e`` is identically zero; trigonometric identities are tried when it has sines."""
    if sp.expand(sp.cancel(e)) == 0:
        return True
    if not e.has(sp.sin, sp.cos):  # a large-angle bar's terms: sin^2 + cos^2, cos(a - b)
        return False
    return sp.expand(sp.trigsimp(sp.expand(sp.expand_trig(e)))) == 0


def negate(term: sp.Expr) -> sp.Expr:
    """Return ``-term`` with the sign taken into a sum factor: ``(c1 + c2) x``, not ``-(-c1 - c2) x``."""
    factors = list(sp.Mul.make_args(term))
    for i, f in enumerate(factors):
        if isinstance(f, sp.Add):
            factors[i] = -f
            return product(*factors)
    return -term


def _has_coordinate(term: sp.Expr, qset: set[sp.Expr], known: set[sp.Expr]) -> bool:
    """Whether ``term`` contains a coordinate; ``known`` holds q, q' and q'' (found at once)."""
    rest = []
    for f in sp.Mul.make_args(term):
        if f in known:
            return True
        if not f.is_Atom:
            rest.append(f)
    return any(f.atoms(AppliedUndef) & qset for f in rest)


@dataclass(frozen=True, slots=True)
class EOM(display.Shown):
    r"""Equations of motion :math:`M(q)\ddot q = f(q,\dot q,u,t)`.

    Attributes
    ----------
    names : tuple of str
        The generalized coordinates' names.
    q : tuple of sympy.Expr
        The generalized coordinates (functions of time).
    inputs : tuple of sympy.Expr
        The input functions (forces, torques, prescribed motions).
    mass_matrix : sympy.ImmutableSparseMatrix
        :math:`M`, symmetric positive semi-definite (zero rows for massless coordinates).
    forcing : sympy.ImmutableMatrix
        :math:`f`, a column.
    rates : tuple
        ``(w, v)`` pairs: the position of a velocity-driven node and its velocity input.
    parameters : frozenset of sympy.Symbol
        The parameters that appear.

    Examples
    --------
    >>> import eomgen as eg
    >>> sdof = eg.System("sdof", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
    ...                           eg.Force("F", at="x")))
    >>> eom = eg.derive(sdof).eom
    >>> m, k = sp.symbols("m k", positive=True)
    >>> from eomgen.notation import t
    >>> x, F = sp.Function("x")(t), sp.Function("F")(t)
    >>> eom.equations[0] == sp.Eq(m * x.diff(t, 2) + k * x, F)
    True
    """

    names: tuple[str, ...]
    q: tuple[sp.Expr, ...]
    inputs: tuple[sp.Expr, ...]
    mass_matrix: sp.ImmutableSparseMatrix
    forcing: sp.ImmutableMatrix
    rates: tuple[tuple[sp.Expr, sp.Expr], ...] = ()
    system_name: str = ""
    parameters: frozenset[sp.Symbol] = field(default_factory=frozenset)
    reduction: Reduction | None = field(default=None, compare=False, repr=False)

    @property
    def qdot(self) -> tuple[sp.Expr, ...]:
        """The generalized velocities."""
        return tuple(dot(qi) for qi in self.q)

    @property
    def qddot(self) -> tuple[sp.Expr, ...]:
        """The generalized accelerations."""
        return tuple(dot(qi, 2) for qi in self.q)

    def _inertia_rows(self) -> list[sp.Expr]:
        acc = self.qddot
        rows: list[list[sp.Expr]] = [[] for _ in self.q]
        for (i, j), v in self.mass_matrix.todok().items():
            rows[i].append(product(v, acc[j]))
        return [sp.Add(*r) for r in rows]

    def residual(self) -> sp.ImmutableMatrix:
        r"""Return :math:`M\ddot q - f` (zero along solutions)."""
        return sp.ImmutableMatrix(
            [a - f for a, f in zip(self._inertia_rows(), entries(self.forcing), strict=True)]
        )

    @property
    def equations(self) -> tuple[sp.Eq, ...]:
        """The equations, unknowns on the left and inputs, gravity and constants on the right."""
        qset = set(self.q)
        known = qset | set(self.qdot) | set(self.qddot)
        out = []
        for inertia, f in zip(self._inertia_rows(), entries(self.forcing), strict=True):
            lhs = [inertia]
            rhs = []
            for term in sp.Add.make_args(f):
                if _has_coordinate(term, qset, known):
                    lhs.append(negate(term))
                else:
                    rhs.append(term)
            out.append(equation(sp.Add(*lhs), sp.Add(*rhs)))
        return tuple(out)

    def equivalent(self, other: EOM) -> bool:
        """Return whether ``other`` states the same equations (mathematically, not structurally).

        Examples
        --------
        >>> import eomgen as eg
        >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Damper("c", between=("x", eg.GROUND))))
        >>> eg.derive(s, method=eg.newton).eom.equivalent(eg.derive(s, method=eg.lagrange).eom)
        True
        """
        if self.q != other.q:
            return False
        if self.mass_matrix.shape != other.mass_matrix.shape:
            return False
        mine, theirs = self.mass_matrix.todok(), other.mass_matrix.todok()
        zero = sp.Integer(0)
        dm = [mine.get(ij, zero) - theirs.get(ij, zero) for ij in mine.keys() | theirs.keys()]
        df = [a - b for a, b in zip(entries(self.forcing), entries(other.forcing), strict=True)]
        return all(e == 0 or _vanishes(e) for e in (*dm, *df))

    @property
    def is_linear(self) -> bool:
        """Whether :math:`f` is affine in q, its rates, the inputs and their rates."""
        from eomgen.derivation.linearity import affine_parts

        return affine_parts(self) is not None

    def subs(self, values: Values) -> EOM:
        """Return the EOM with parameters substituted (``values`` keyed by symbol)."""
        return EOM(
            self.names,
            self.q,
            self.inputs,
            sp.ImmutableSparseMatrix(self.mass_matrix.subs(values)),
            sp.ImmutableMatrix(self.forcing.subs(values)),
            self.rates,
            self.system_name,
            frozenset(x for x in self.parameters if x not in values),
            self.reduction,
        )

    def _repr_latex_(self) -> str:
        body = r" \\ ".join(f"{latex(e.lhs)} &= {latex(e.rhs)}" for e in self.equations)
        return rf"$\begin{{aligned}} {body} \end{{aligned}}$"


@dataclass(frozen=True)
class Derivation(display.Shown):
    """The teaching trail of a derivation and the EOM it ends with.

    ``method`` is a label only ("Newton" or "Lagrange"). The EOM is derived at once;
    the steps shown to a reader (``steps``, in order) are built by ``trail`` the first
    time they are asked for, so that a caller who needs only the EOM (``linearize``,
    a sweep) does not wait for the teaching trail's expressions.
    """

    method: str
    system_name: str
    eom: EOM
    trail: Callable[[], tuple[Step, ...]] = field(repr=False, compare=False)

    @cached_property
    def steps(self) -> tuple[Step, ...]:
        """The steps of the derivation, in order (built once, on first use)."""
        return self.trail()

    def _repr_markdown_(self) -> str:
        lines = [f"**{self.method} derivation of {self.system_name}**", ""]
        for i, st in enumerate(self.steps, 1):
            lines.append(f"{i}. **{st.title}.** {st.text}")
            for f in st.forces:
                lines.append(f"   - {f.label}: ${latex(f.value)}$")
            if st.equations:
                eqs = r" \\ ".join(f"{latex(e.lhs)} &= {latex(e.rhs)}" for e in st.equations)
                lines.append(rf"   $$\begin{{aligned}} {eqs} \end{{aligned}}$$")
        return "\n".join(lines)
