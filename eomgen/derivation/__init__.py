"""The derivation layer: Newton and Lagrange, both ending in the same canonical EOM."""

from __future__ import annotations

from collections.abc import Callable

from eomgen.derivation.eom import EOM, Derivation, Force, Step
from eomgen.derivation.lagrange import lagrange
from eomgen.derivation.newton import newton
from eomgen.kinematics import Reduction
from eomgen.model import System

__all__ = ["EOM", "Derivation", "Force", "Step", "derive", "lagrange", "newton"]

Method = Callable[[System | Reduction], Derivation]


def derive(model: System | Reduction, method: Method = lagrange) -> Derivation:
    """Derive the equations of motion of ``model`` with ``method`` (Lagrange by default).

    Parameters
    ----------
    model : System or Reduction
        What to derive.
    method : callable
        :func:`eomgen.lagrange` or :func:`eomgen.newton` (a function, not a string).

    Returns
    -------
    Derivation

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> derive(s, method=newton).method
    'Newton'
    """
    return method(model)
