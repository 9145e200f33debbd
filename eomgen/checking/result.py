"""What a check returns: a verdict, the normalizations it applied, and findings per term.

A :class:`Finding` is one diagnosis ("the term of spring k2 in the equation of
x1 has the wrong sign"), attributed to an element when one explains it, with
the expected and the found term. Its message is kept as *parts*, text and
sympy expressions in order, so that each output format (text, Markdown,
LaTeX, JSON) typesets the expressions its own way.

Examples
--------
>>> import sympy as sp
>>> f = Finding("missing", ("damper ", "c", " is missing from the equation of ", "x"),
...             equation="x", element="c", expected=sp.Symbol("c"))
>>> f.text
'damper c is missing from the equation of x'
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import sympy as sp

from eomgen.notation import text as print_text

__all__ = ["CheckResult", "Finding", "Verdict", "message_text"]

#: A message: text and sympy expressions, in reading order.
Parts = tuple[str | sp.Basic, ...]


class Verdict(StrEnum):
    """The overall outcome of a check."""

    CORRECT = "correct"
    #: Right once a normalization the file does not make is accepted (a coordinate
    #: measured the other way); the notes say which.
    EQUIVALENT = "equivalent"
    INCORRECT = "incorrect"
    #: A well-formed answer that describes a different system.
    OTHER_SYSTEM = "other system"


def message_text(parts: Parts) -> str:
    """Join message parts into one line of plain text (expressions in ``x''`` notation).

    Examples
    --------
    >>> message_text(("expected ", sp.Symbol("k") * sp.Symbol("x")))
    'expected k*x'
    """
    return "".join(p if isinstance(p, str) else print_text(p) for p in parts)


@dataclass(frozen=True, slots=True)
class Finding:
    """One diagnosis of an answer.

    Attributes
    ----------
    kind : str
        ``"wrong_sign"``, ``"missing"``, ``"scaled"``, ``"extra"``,
        ``"misplaced"`` (a term of an element that does not act on this
        coordinate), ``"wrong_coefficient"``, ``"reflected_inertia_missing"``,
        ``"gravity_sign"``, ``"ratio_inverted"``, ``"static_offset"``,
        ``"missing_equation"``, ``"extra_equation"``, ``"unknown_names"``,
        ``"other_system"``; for a transfer function ``"order"``,
        ``"dc_gain"``, ``"missing_zero"``, ``"zeros"``, ``"poles"``,
        ``"poles_of_other_system"``, ``"gain_factor"``.
    parts : tuple
        The message, text and expressions in reading order.
    equation : str or None
        The coordinate whose equation the finding is about.
    element : str or None
        The element the finding is attributed to (several: ``elements``).
    expected, found : sympy.Expr or None
        The expected term and the answer's term.
    elements : tuple of str
        Every element named (when the same term could come from several).
    """

    kind: str
    parts: Parts
    equation: str | None = None
    element: str | None = None
    expected: sp.Basic | None = None
    found: sp.Basic | None = None
    elements: tuple[str, ...] = ()

    @property
    def text(self) -> str:
        """The message as one line of plain text."""
        return message_text(self.parts)

    @property
    def names(self) -> tuple[str, ...]:
        """Every element the finding names."""
        out = (self.element,) if self.element else ()
        return tuple(dict.fromkeys((*out, *self.elements)))


@dataclass(frozen=True, slots=True)
class CheckResult:
    """The outcome of checking one answer against one system.

    Attributes
    ----------
    system : str
        The system's name.
    kind : str
        ``"eom"``, ``"transfer"`` or ``"mck"``.
    answer : tuple of str
        The answer as given (one string per equation).
    verdict : Verdict
    notes : tuple of Parts
        The normalizations applied ("your equation of x is the expected one
        times 1/m", "x is measured the other way").
    findings : tuple of Finding
        What is wrong, per equation and term.
    alternatives : tuple of Finding
        An equally valid reading when two explanations cannot be told apart:
        a normalization or an error (``x`` measured the other way, or the sign
        of ``F`` wrong), or two elements (in ``-m*x'' = F`` the sign of ``m``
        or that of ``F``).
    expected : tuple of sympy.Basic
        The expected equations (or transfer function, or matrices).
    """

    system: str
    kind: str
    answer: tuple[str, ...]
    verdict: Verdict
    notes: tuple[Parts, ...] = ()
    findings: tuple[Finding, ...] = ()
    alternatives: tuple[Finding, ...] = ()
    expected: tuple[sp.Basic, ...] = ()

    @property
    def correct(self) -> bool:
        """Whether the answer is right as written (no normalization beyond algebra)."""
        return self.verdict == Verdict.CORRECT

    @property
    def elements(self) -> tuple[str, ...]:
        """Every element named by a finding or an alternative, in order."""
        names: list[str] = []
        for f in (*self.findings, *self.alternatives):
            names.extend(f.names)
        return tuple(dict.fromkeys(names))

    def summary(self) -> str:
        """One line: the verdict and the first finding.

        Examples
        --------
        >>> CheckResult("sdof", "eom", ("m*x'' = F",), Verdict.CORRECT).summary()
        'correct'
        """
        if not self.findings:
            return str(self.verdict)
        more = len(self.findings) - 1
        tail = f" (and {more} more)" if more else ""
        return f"{self.verdict}: {self.findings[0].text}{tail}"
