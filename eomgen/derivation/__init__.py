"""The derivation layer: Newton and Lagrange, both ending in the same canonical EOM."""

from __future__ import annotations

from collections.abc import Callable

from eomgen.derivation.bulk import paused_gc
from eomgen.derivation.eom import EOM, Derivation, Force, Step, StepKind
from eomgen.derivation.lagrange import lagrange
from eomgen.derivation.newton import newton
from eomgen.errors import ModelError
from eomgen.kinematics import Reduction
from eomgen.model import System

__all__ = ["EOM", "Derivation", "Force", "Step", "StepKind", "derive", "lagrange", "newton"]

Method = Callable[[System | Reduction], Derivation]


#: ``method=`` by name.
METHODS: dict[str, Method] = {"lagrange": lagrange, "newton": newton}


def derive(model: System | Reduction, method: Method | str = lagrange) -> Derivation:
    """Derive the equations of motion of ``model`` with ``method`` (Lagrange by default).

    Parameters
    ----------
    model : System or Reduction
        What to derive.
    method : callable or str
        :func:`eomgen.lagrange` or :func:`eomgen.newton`, or their names
        ``"lagrange"``, ``"newton"`` (as ``eomgen derive --method``).

    Returns
    -------
    Derivation

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> derive(s, method=newton).method, derive(s, method="newton").method
    ('Newton', 'Newton')
    >>> derive(s, method="euler")
    Traceback (most recent call last):
      ...
    eomgen.errors.ModelError: unknown method 'euler'; expected 'lagrange' or 'newton' (or eomgen.lagrange, eomgen.newton)
    """
    if isinstance(method, str):
        chosen = METHODS.get(method.strip().lower())
        if chosen is None:
            msg = f"unknown method {method!r}; expected 'lagrange' or 'newton' (or eomgen.lagrange, eomgen.newton)"
            raise ModelError(msg)
        method = chosen
    with paused_gc():
        return method(model)
