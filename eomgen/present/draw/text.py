r"""Labels as text runs: names and sympy terms set with sub- and superscripts, no TeX.

A label is a tuple of :class:`Run` (plain text, a subscript or a superscript,
italic or upright). The SVG renderer turns runs into ``<tspan>`` elements; the
TikZ renderer uses the LaTeX of the same expression instead. Widths are
estimated from the character count (the fonts are DejaVu Sans / Helvetica
class, whose average advance is close to 0.6 em), which is what the layout
uses for the bounding boxes of labels.

Examples
--------
>>> import sympy as sp
>>> k2 = sp.Symbol("k2")
>>> plain(runs_of(k2 * sp.Symbol("x")))
'k2 x'
"""

from __future__ import annotations

import unicodedata
from dataclasses import dataclass

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.conventions import split_super_sub

__all__ = ["Run", "name_runs", "plain", "runs_of", "text_width"]

GREEK = {
    "alpha": "α",
    "beta": "β",
    "gamma": "γ",
    "delta": "δ",
    "epsilon": "ε",
    "zeta": "ζ",
    "eta": "η",
    "theta": "θ",
    "iota": "ι",
    "kappa": "κ",
    "lambda": "λ",
    "lamda": "λ",
    "mu": "μ",
    "nu": "ν",
    "xi": "ξ",
    "pi": "π",
    "rho": "ρ",
    "sigma": "σ",
    "tau": "τ",
    "upsilon": "υ",
    "phi": "φ",
    "chi": "χ",
    "psi": "ψ",
    "omega": "ω",
    "Gamma": "Γ",
    "Delta": "Δ",
    "Theta": "Θ",
    "Lambda": "Λ",
    "Xi": "Ξ",
    "Pi": "Π",
    "Sigma": "Σ",
    "Phi": "Φ",
    "Psi": "Ψ",
    "Omega": "Ω",
}
DOTS = {1: "\u0307", 2: "\u0308", 3: "\u20db"}
MINUS = "−"


@dataclass(frozen=True, slots=True)
class Run:
    """A piece of label text: ``shift`` is ``""``, ``"sub"`` or ``"sup"``."""

    text: str
    shift: str = ""
    italic: bool = False


Runs = tuple[Run, ...]


def plain(runs: Runs) -> str:
    """Return the runs' characters joined (what a reader of the SVG text sees).

    Examples
    --------
    >>> plain((Run("k", italic=True), Run("2", "sub")))
    'k2'
    """
    return "".join(r.text for r in runs)


def text_width(runs: Runs, size: float) -> float:
    """Return the estimated advance width of ``runs`` at font ``size`` (px).

    Examples
    --------
    >>> round(text_width((Run("ab"),), 10), 1)
    12.4
    """
    w = 0.0
    for r in runs:
        scale = 0.72 if r.shift else 1.0
        for ch in r.text:
            if ch in "\u0307\u0308\u20db":
                continue
            adv = 0.33 if ch in " ()|.,'il" else 0.62
            w += adv * size * scale
    return w


def _base(word: str) -> tuple[str, bool]:
    if word in GREEK:
        return GREEK[word], True
    return word, len(word) == 1


def name_runs(name: str, dots: int = 0) -> Runs:
    """Return the runs of a symbol name: ``F_mesh`` is F with the subscript mesh.

    Examples
    --------
    >>> name_runs("theta1")
    (Run(text='θ', shift='', italic=True), Run(text='1', shift='sub', italic=False))
    """
    base, sups, subs = split_super_sub(name)
    text, italic = _base(base)
    if dots:
        text = unicodedata.normalize("NFC", text[0] + DOTS.get(dots, "\u0307" * dots) + text[1:])
    out = [Run(text, "", italic)]
    if subs:
        words = [GREEK.get(s, s) for s in subs]
        out.append(Run(",".join(words), "sub", all(len(w) == 1 and w.isalpha() for w in words)))
    if sups:
        out.append(Run(",".join(GREEK.get(s, s) for s in sups), "sup"))
    return tuple(out)


def _negative(term: sp.Basic) -> bool:
    return bool(term.could_extract_minus_sign())


def _atomic(expr: sp.Basic) -> bool:
    return isinstance(expr, sp.Symbol | AppliedUndef | sp.Derivative) or (
        expr.is_Integer and expr >= 0
    )


def _group(expr: sp.Basic) -> Runs:
    inner = runs_of(expr)
    return (Run("("), *inner, Run(")"))


def _factor(expr: sp.Basic) -> Runs:
    if isinstance(expr, sp.Add):
        return _group(expr)
    return runs_of(expr)


def _product(factors: list[sp.Basic]) -> Runs:
    out: list[Run] = []
    for i, f in enumerate(factors):
        piece = _factor(f)
        if i:
            out.append(Run(" "))
        out += piece
    return tuple(out)


def _mul(expr: sp.Mul) -> Runs:
    num, den = sp.fraction(expr)
    nf = [f for f in sp.Mul.make_args(num) if f != 1]
    coeff = [f for f in nf if f.is_Number]
    rest = sorted((f for f in nf if not f.is_Number), key=lambda f: (isinstance(f, sp.Add), 0))
    top = _product(coeff + rest) if coeff or rest else (Run("1"),)
    if den == 1:
        return top
    df = list(sp.Mul.make_args(den))
    bottom = _product(df)
    if len(df) > 1 or isinstance(den, sp.Add):
        bottom = (Run("("), *bottom, Run(")"))
    if len(nf) > 1 and any(isinstance(f, sp.Add) for f in nf):
        top = (Run("("), *top, Run(")"))
    return (*top, Run("/"), *bottom)


def _add(expr: sp.Add) -> Runs:
    terms = list(expr.as_ordered_terms())
    terms.sort(key=_negative)  # positive terms first: (x2 - x1)
    out: list[Run] = []
    for i, term in enumerate(terms):
        neg = _negative(term)
        body = runs_of(-term if neg else term)
        if i == 0:
            out += [Run(MINUS), *body] if neg else list(body)
        else:
            out += [Run(f" {MINUS} " if neg else " + "), *body]
    return tuple(out)


def runs_of(expr: sp.Basic) -> Runs:
    """Return the runs of a sympy term: coordinates without ``(t)``, rates with dots.

    Examples
    --------
    >>> import sympy as sp
    >>> t = sp.Symbol("t")
    >>> x1, x2 = sp.Function("x1")(t), sp.Function("x2")(t)
    >>> plain(runs_of(sp.Symbol("k2") * (x2 - x1)))
    'k2 (x2 − x1)'
    >>> plain(runs_of(sp.Symbol("c") * x1.diff(t)))
    'c ẋ1'
    """
    if isinstance(expr, sp.Symbol):
        return name_runs(expr.name)
    if isinstance(expr, AppliedUndef):
        return name_runs(type(expr).__name__)
    if isinstance(expr, sp.Derivative) and isinstance(expr.expr, AppliedUndef):
        n = sum(c for _, c in expr.variable_count)
        return name_runs(type(expr.expr).__name__, dots=n)
    if expr.is_Integer or expr.is_Float:
        value = str(expr) if expr >= 0 else str(-expr)
        return (Run(value),) if expr >= 0 else (Run(MINUS + value),)
    if expr.is_Rational:
        p, q = expr.p, expr.q  # type: ignore[attr-defined]
        return (Run((MINUS if p < 0 else "") + f"{abs(p)}/{q}"),)
    if expr is sp.pi:
        return (Run("π"),)
    if isinstance(expr, sp.Add):
        return _add(expr)
    if isinstance(expr, sp.Mul):
        if _negative(expr):
            inner = runs_of(-expr)
            return (Run(MINUS), *inner)
        return _mul(expr)
    if isinstance(expr, sp.Pow):
        base, e = expr.args
        if e == sp.Rational(1, 2):
            return (Run("√"), *(_group(base) if not _atomic(base) else runs_of(base)))
        if _negative(e):
            return _mul(expr)
        b = runs_of(base) if _atomic(base) else _group(base)
        return (*b, Run(sp.sstr(e), "sup"))
    if isinstance(expr, sp.Abs):
        return (Run("|"), *runs_of(expr.args[0]), Run("|"))
    if isinstance(expr, sp.Function):
        name = type(expr).__name__
        args: list[Run] = []
        for i, a in enumerate(expr.args):
            if i:
                args.append(Run(", "))
            args += runs_of(a)
        if len(expr.args) == 1 and _atomic(expr.args[0]) and name in ("sin", "cos", "tan"):
            return (Run(name + " "), *args)
        return (Run(name + "("), *args, Run(")"))
    return (Run(sp.sstr(expr)),)
