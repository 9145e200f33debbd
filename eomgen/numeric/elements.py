r"""Behaviour -> element values, and back: the symbolic route of identification.

:func:`element_values` matches the declared model's characteristic
polynomial to the standard forms :math:`s^2 + 2\zeta\omega_n s + \omega_n^2`
(second order) or :math:`\tau s + 1` (first order), adds the known element
values and relations, and solves for the unknown elements symbolically, then
numerically in SI. :func:`behaviour_of` goes the other way. The data fits of
:mod:`eomgen.numeric.identify` start from these.

Examples
--------
Problem 4.10: a disk of inertia :math:`J = 10^{-3}` kg m² spins down with
:math:`\tau = 0.5` s.

>>> import eomgen as eg
>>> from eomgen.numeric.observe import observe
>>> disk = eg.System("disk", (eg.Inertia("J", at="theta"),
...     eg.RotationalDamper("b", between=("theta", eg.GROUND))))
>>> ev = element_values(disk, observe(time_constant="0.5 s"), known={"J": "1e-3 kg*m^2"})
>>> ev.formulas, round(ev.value("b"), 6), ev.unit("b")
(((b, J/tau),), 0.002, 'N*m*s/rad')
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import sympy as sp

from eomgen.derivation import Step
from eomgen.linear import LinearModel, characteristic_polynomial
from eomgen.model import System
from eomgen.notation import parameter
from eomgen.numeric import _behaviour as sym
from eomgen.numeric.observe import Behaviour

__all__ = ["ElementValues", "behaviour_of", "element_values"]


@dataclass(frozen=True, slots=True, kw_only=True)
class ElementValues:
    r"""Element values solved from behaviour: formulas, SI values and units, with the steps.

    ``values`` holds every unknown solved for (elements, and behaviour the
    observations did not fix, such as :math:`\omega_n`), ``known`` the given
    values, both in SI; ``formulas`` the symbolic solution.

    Examples
    --------
    >>> b, J, tau = parameter("b"), parameter("J"), parameter("tau")
    >>> ev = ElementValues(values=(("b", 0.002),), units=(("b", "N*m*s/rad"),),
    ...                    formulas=((b, J / tau),))
    >>> ev.value("b"), ev.unit("b")
    (0.002, 'N*m*s/rad')
    """

    values: tuple[tuple[str, float], ...]
    units: tuple[tuple[str, str], ...]
    formulas: tuple[tuple[sp.Symbol, sp.Expr], ...]
    known: tuple[tuple[str, float], ...] = ()
    steps: tuple[Step, ...] = ()

    def value(self, name: str) -> float:
        """Return the SI value of ``name``."""
        return dict(self.values)[name]

    def unit(self, name: str) -> str:
        """Return the SI unit of ``name``."""
        return dict(self.units).get(name, "")


def element_values(
    model: System | LinearModel,
    behaviour: Behaviour,
    known: Mapping[str, float | str] | None = None,
    relations: Sequence[str | sp.Eq] = (),
    *,
    solve_for: Sequence[str] = (),
    transfer_pair: tuple[str, str] | None = None,
) -> ElementValues:
    r"""Solve the model's characteristic polynomial for the unknown element values.

    Parameters
    ----------
    model : System or LinearModel
        The declared model (first or second order, rigid-body roots aside).
    behaviour : Behaviour
        From :func:`eomgen.numeric.observe.observe`.
    known : Mapping, optional
        Known element values by name; strings may carry units (``"0.5 ozf/ft"``,
        ``"2500 lbf"`` for a mass), numbers are SI. Values declared in the
        system are known too, when they appear in the equations.
    relations : sequence of str or sympy.Eq, optional
        More equations, such as ``"m*g = k*d1"``; new names in them are
        further unknowns (or known, when given in ``known``).
    solve_for : sequence of str, optional
        Parameters to solve for even though the system declares values for them.
    transfer_pair : (str, str), optional
        ``(input, output)`` of the transfer function whose dc gain is
        ``behaviour.gain``; needed only when a gain was observed.

    Returns
    -------
    ElementValues

    Raises
    ------
    ModelError
        When the equations do not determine the unknowns (too few or too
        many), or the model is not of first or second order.
    IdentificationError
        When no positive solution exists.

    Examples
    --------
    4.1: the string's weight per length is the balloon's stiffness.

    >>> import eomgen as eg
    >>> from eomgen.numeric.observe import observe
    >>> balloon = eg.System("balloon", (eg.Mass("m", at="y"),
    ...     eg.Damper("b", between=("y", eg.GROUND)), eg.Spring("k", between=("y", eg.GROUND))))
    >>> ev = element_values(balloon, observe(half_cycle_ratio=-0.2, half_period="1.5 s"),
    ...                     known={"k": "0.5 ozf/ft"})
    >>> round(ev.value("m"), 4), round(ev.value("b"), 4), ev.unit("b")
    (0.0824, 0.1767, 'N*s/m')
    """
    lin, system = sym.linear(model)
    roles = sym.roles(system) if system is not None else {}
    given = sym.si(known, roles, "known value")
    bknown = behaviour.known()
    poly, note, eqs = sym.behaviour_equations(lin, bknown, transfer_pair)
    rel = [sym.relation(r) for r in relations]
    values, unknowns = sym.split_unknowns(eqs + rel, bknown, sym.declared(system), given, solve_for)
    sol, val = sym.solve_positive(eqs + rel, unknowns, values)
    units = sym.units_of(unknowns, roles)
    steps = sym.element_steps(poly, note, eqs, rel, values, sol, val, units)
    return ElementValues(
        values=tuple((u.name, val[u]) for u in unknowns),
        units=tuple(units.items()),
        formulas=tuple((u, sol[u]) for u in unknowns),
        known=tuple((x.name, v) for x, v in values.items()),
        steps=steps,
    )


def behaviour_of(
    model: System | LinearModel, values: Mapping[str, float | str] | None = None
) -> Behaviour:
    r"""Return :math:`\zeta, \omega_n, \omega_d` (second order) or :math:`\tau` (first order) for element values.

    ``values`` (SI numbers or strings with units) add to, or override, the
    values declared in the system.

    Examples
    --------
    4.5(d): blocking half the coils doubles the stiffness of a critically
    damped suspension, so :math:`\zeta = 1/\sqrt 2`.

    >>> import eomgen as eg
    >>> k = parameter("k")
    >>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Damper("b", between=("z", eg.GROUND)),
    ...     eg.Spring("springs", between=("z", eg.GROUND), k=2 * k)))
    >>> round(behaviour_of(car, {"m": 1.0, "k": 1.0, "b": 2.0}).zeta, 4)
    0.7071
    """
    lin, system = sym.linear(model)
    given = sym.declared(system) | sym.si(values, sym.roles(system) if system else {}, "value")
    vals = {parameter(n): v for n, v in given.items()}
    poly, note = sym.standard_form(characteristic_polynomial(lin))
    return sym.behaviour_from(poly, note, vals)
