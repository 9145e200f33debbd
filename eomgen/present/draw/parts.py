"""What the schematic shows of each element: names, parameter labels, sizes and directions.

These helpers read the :class:`~eomgen.model.System` only (no physics): the
label of an element (its name, and its coefficient when that is another
symbol), the screen direction a coordinate's ``positive`` words describe, and
drawing radii of rotors and pulleys from the parameter values when they
have them.

Examples
--------
>>> import eomgen as eg
>>> s = eg.System("s", (eg.Mass("car", at="x", m="M"), eg.Spring("k", between=("x", eg.GROUND))))
>>> element_text(s.element("car"))
'car: M'
"""

from __future__ import annotations

import re

import sympy as sp

from eomgen.model import System
from eomgen.notation import latex
from eomgen.present.draw.text import Run, Runs, name_runs, runs_of

__all__ = ["direction_word", "element_label", "element_text", "lengths", "symbol_label"]

_COEFF = {
    "Mass": "m",
    "Inertia": "J",
    "Spring": "k",
    "TorsionalSpring": "k",
    "Damper": "c",
    "RotationalDamper": "c",
    "Cord": "k",
    "Contact": "k",
}


def _coefficient(e: object) -> sp.Expr | None:
    key = _COEFF.get(type(e).__name__)
    if key is None:
        return None
    value = getattr(e, key, None)
    if value is None and getattr(e, "law", None) is not None:
        return None
    return value


def element_text(e: object) -> str:
    """Return the plain text of an element's label: its name, and its coefficient if different.

    Examples
    --------
    >>> import eomgen as eg
    >>> element_text(eg.Spring("k1", between=("x", eg.GROUND)))
    'k1'
    """
    name = e.name  # type: ignore[attr-defined]
    c = _coefficient(e)
    if c is not None and str(c) != name and (c.is_Symbol or c.is_Number):
        return f"{name}: {sp.sstr(c)}"
    return name


def element_label(e: object) -> tuple[Runs, str]:
    """Return the runs and LaTeX of an element's label (name, then ``: coefficient``).

    Examples
    --------
    >>> import eomgen as eg
    >>> element_label(eg.Mass("car", at="x", m="M"))[1]
    '$car: M$'
    """
    name = e.name  # type: ignore[attr-defined]
    runs = list(name_runs(name))
    tex = latex(sp.Symbol(name))
    c = _coefficient(e)
    law = getattr(e, "law", None)
    if c is not None and str(c) != name and (c.is_Symbol or c.is_Number):
        runs += [Run(": "), *runs_of(c)]
        tex += ": " + latex(c)
    elif law is not None:
        runs += [Run(": law")]
        tex += r"\text{: law}"
    return tuple(runs), f"${tex}$"


def symbol_label(name: str, dots: int = 0) -> tuple[Runs, str]:
    """Return the runs and LaTeX of a bare name (a coordinate, an input).

    Examples
    --------
    >>> symbol_label("x_p")[1]
    '$x_{p}$'
    """
    tex = latex(sp.Symbol(name))
    if dots == 1:
        tex = rf"\dot{{{tex}}}"
    return name_runs(name, dots), f"${tex}$"


def direction_word(positive: str) -> str:
    """Return ``up``, ``down``, ``left``, ``right``, ``toward``, ``away`` or ``""`` for a coordinate's words.

    Examples
    --------
    >>> direction_word("down, from the bridge"), direction_word("up the incline")
    ('down', 'up')
    >>> direction_word("cable wound onto drum 1"), direction_word("along F")
    ('toward', '')
    """
    words = re.findall(r"[a-z]+", positive.lower())
    for w in words:
        if w in ("up", "upward", "upwards", "uphill", "raising", "rising"):
            return "up"
        if w in ("down", "downward", "downwards", "downhill", "falling"):
            return "down"
        if w in ("left", "leftward"):
            return "left"
        if w in ("right", "rightward"):
            return "right"
    for w in words:
        if w in ("toward", "towards", "onto", "into", "in"):
            return "toward"
        if w in ("away", "out", "outward"):
            return "away"
    return ""


def lengths(
    system: System, exprs: dict[str, sp.Expr], lo: float, hi: float, default: dict[str, float]
) -> dict[str, float]:
    """Return drawing lengths for named sizes: proportional to their values, within ``[lo, hi]``.

    ``exprs`` maps a key to an expression (a radius, an arm); when every one
    has a numeric value the longest gets ``hi`` and the rest scale (but not
    below ``lo``); otherwise the ``default`` lengths are used, made unequal
    only where the expressions differ.

    Examples
    --------
    >>> import eomgen as eg
    >>> import sympy as sp
    >>> s = eg.System("s", (eg.Mass("m", at="x"),))
    >>> lengths(s, {"a": sp.Integer(1), "b": sp.Integer(2)}, 10, 100, {})
    {'a': 50.0, 'b': 100.0}
    """
    values = system.values()
    nums: dict[str, float] = {}
    for key, ex in exprs.items():
        try:
            v = float(sp.sympify(ex).xreplace(values))
        except (TypeError, ValueError):
            nums = {}
            break
        nums[key] = v
    if nums and all(v > 0 for v in nums.values()):
        top = max(nums.values())
        return {k: max(lo, hi * v / top) for k, v in nums.items()}
    return dict(default)
