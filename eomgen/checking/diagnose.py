r"""Diagnose one answer row against one expected row, term by term, naming elements.

The answer row is first divided by its common factor :math:`\lambda` (the
ratio that makes most of its terms agree with the expected row; a negative
:math:`\lambda` is the equation with its sides swapped). Each term that still
differs is explained, if possible, by a single element: the element's
coefficient times :math:`\alpha` accounts for the difference with
:math:`\alpha = 0` (missing), :math:`-1` (wrong sign) or another number
(scaled); then by two elements missing or flipped together; a term no
element produces is extra, or misplaced when its coefficient belongs to an
element acting on another coordinate. Differences of one element in one row
are reported together.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from itertools import combinations

import sympy as sp

from eomgen.checking.result import Finding
from eomgen.checking.terms import Expected, Terms, constant_ratio, is_zero, rates, signature
from eomgen.derivation.contributions import Contribution
from eomgen.kinematics import Reduction
from eomgen.model import GROUND

__all__ = ["RowMatch", "diagnose_row", "match_row"]


@dataclass(frozen=True, slots=True)
class RowMatch:
    """How well an answer row matches an expected row: agreeing terms and the common factor.

    ``pairs`` holds, per candidate factor, an (answer, expected) pair of
    coefficients whose ratio it is: most agreeing terms first, and among
    equals the one agreeing on the leading term (the highest derivative of
    the row's own coordinate). The factors themselves are simplified only
    when asked for (:attr:`candidates`).
    """

    agree: int
    pairs: tuple[tuple[sp.Expr, sp.Expr], ...] = ()

    @property
    def candidates(self) -> tuple[sp.Expr, ...]:
        """The candidate factors, simplified."""
        return tuple(_ratio(a, b) for a, b in self.pairs)

    @property
    def factor(self) -> sp.Expr:
        """The best candidate factor (1 when no term agrees)."""
        return _ratio(*self.pairs[0]) if self.pairs else sp.Integer(1)


@lru_cache(maxsize=4096)
def _ratio(a: sp.Expr, b: sp.Expr) -> sp.Expr:
    return sp.factor(sp.cancel(sp.together(a / b)))


@lru_cache(maxsize=4096)
def _tidy(c: sp.Expr) -> sp.Expr:
    return sp.cancel(c) if not c.is_Atom else c


def match_row(answer: Terms, row: Terms, lead: sp.Expr | None = None) -> RowMatch:
    """Return how many terms agree at best, and the common factors that make them agree.

    Examples
    --------
    >>> from eomgen.notation import t
    >>> x = sp.Function("x")(t)
    >>> m, k = sp.symbols("m k", positive=True)
    >>> match_row({x.diff(t, 2): 1, x: k / m}, {x.diff(t, 2): m, x: k}).factor
    1/m
    """
    groups: dict[object, list[sp.Expr]] = {}
    for k in row:
        if k in answer:
            sig = signature(answer[k] / row[k])
            groups.setdefault(sig if sig is not None else k, []).append(k)
    ranked = sorted(groups.values(), key=lambda ks: (-len(ks), lead not in ks))
    ranked = [ks for ks in ranked if answer[ks[0]] != 0]
    if not ranked:
        return RowMatch(0)
    return RowMatch(len(ranked[0]), tuple((answer[ks[0]], row[ks[0]]) for ks in ranked))


def _rank(alpha: sp.Expr) -> int:
    if alpha == 0:
        return 0
    if alpha == -1:
        return 1
    if alpha.is_Rational:
        return 2
    return 3 if alpha.is_number else 9


def _transformer_path(red: Reduction, start: str, goal: str) -> list[str]:
    """The transformers linking node ``start`` to node ``goal`` (breadth first)."""
    links: dict[str, list[tuple[str, str]]] = {}
    for tr in red.system.transformers:
        nodes = [n for n in tr.nodes if n != GROUND]
        for a in nodes:
            for b in nodes:
                if a != b:
                    links.setdefault(a, []).append((b, tr.name))
    seen: dict[str, list[str]] = {start: []}
    frontier = [start]
    while frontier:
        nxt = []
        for n in frontier:
            for m, name in links.get(n, []):
                if m not in seen:
                    seen[m] = [*seen[n], name]
                    nxt.append(m)
        frontier = nxt
    return seen.get(goal, [])


def _node_of(c: Contribution, red: Reduction) -> tuple[str, ...]:
    e = red.system.element(c.element)
    if hasattr(e, "between"):
        return tuple(n for n in e.between if n != GROUND)
    if hasattr(e, "nodes"):  # a rigid body: its pivot, angle and points
        return tuple(n for n in e.nodes if n != GROUND)
    return (e.at,)


def _names(cs: Sequence[Contribution]) -> str:
    labels = [c.label for c in cs]
    if len(labels) == 1:
        return labels[0]
    return " or ".join(labels) + " (they contribute the same term)"


def _side(term: sp.Expr, q: tuple[sp.Expr, ...]) -> tuple[sp.Expr, str]:
    """A term as the EOM shows it: unknowns on the left, loads on the right (negated)."""
    if any(term.has(qi) for qi in q):
        return term, ""
    return -term, " on the right-hand side"


@dataclass
class _Raw:
    key: sp.Expr
    kind: str
    alpha: sp.Expr
    owners: tuple[Contribution, ...]
    expected: sp.Expr  # the owners' expected coefficient of key
    found: sp.Expr  # what the answer has in their place


def _explain(key: sp.Expr, a: sp.Expr, owners: list[tuple[Contribution, sp.Expr]]) -> list[_Raw]:
    r = sp.Add(*(c for _, c in owners))
    d = a - r
    best: list[tuple[int, sp.Expr, Contribution, sp.Expr]] = []
    for c, ce in owners:
        ratio = constant_ratio(ce + d, ce)
        alpha = ratio if ratio is not None else sp.Symbol("alpha")
        rank = _rank(alpha)
        if rank < 9:
            best.append((rank, alpha, c, ce))
    if best:
        top = min(b[0] for b in best)
        chosen = [b for b in best if b[0] == top]
        alpha = chosen[0][1]
        same = [b for b in chosen if is_zero(b[1] - alpha) and is_zero(b[3] - chosen[0][3])]
        if len(same) < len(chosen):
            same = chosen[:1]
        kind = {0: "missing", 1: "wrong_sign"}.get(top, "scaled")
        ce = same[0][3]
        return [_Raw(key, kind, alpha, tuple(b[2] for b in same), ce, ce + d)]
    for (c1, e1), (c2, e2) in combinations(owners, 2):
        for a1, a2 in ((0, 0), (-1, -1), (0, -1), (-1, 0)):
            if is_zero((a1 - 1) * e1 + (a2 - 1) * e2 - d):
                k1 = "missing" if a1 == 0 else "wrong_sign"
                k2 = "missing" if a2 == 0 else "wrong_sign"
                return [
                    _Raw(key, k1, sp.Integer(a1), (c1,), e1, a1 * e1),
                    _Raw(key, k2, sp.Integer(a2), (c2,), e2, a2 * e2),
                ]
    if len(owners) == 1:
        c, ce = owners[0]
        return [_Raw(key, "scaled", _ratio(a, ce), (c,), ce, a)]
    return [_Raw(key, "wrong_coefficient", sp.nan, tuple(c for c, _ in owners), r, a)]


def _elsewhere(exp: Expected, coeff: sp.Expr, j: int) -> Contribution | None:
    """An element whose coefficient (up to sign) is ``coeff`` in another row."""
    for i, row in enumerate(exp.parts):
        if i == j:
            continue
        for c, terms in row:
            if any(is_zero(v - coeff) or is_zero(v + coeff) for v in terms.values()):
                return c
    for c, terms in exp.parts[j]:
        if any(is_zero(v - coeff) or is_zero(v + coeff) for v in terms.values()):
            return c
    return None


def _term(terms: Terms) -> sp.Expr:
    return sp.Add(*(c * k for k, c in terms.items()))


def diagnose_row(
    answer: Terms, factor: sp.Expr, j: int, exp: Expected, red: Reduction
) -> list[Finding]:
    """Return the findings of an answer row read as row ``j`` divided by ``factor``.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.checking.terms import expected, split
    >>> red = eg.reduce(eg.load("systems/sdof.toml"))
    >>> x, F = red.q[0], red.inputs[0]
    >>> m, c, k = sp.symbols("m c k", positive=True)
    >>> answer = split(m * x.diff(eg.t, 2) + c * x.diff(eg.t) - k * x - F)
    >>> [f.text for f in diagnose_row(answer, sp.Integer(1), 0, expected(red), red)]
    ['the term of spring k in the equation of x has the wrong sign: expected k*x, got -k*x']
    """
    row = exp.rows[j]
    scaled = {k: v / factor for k, v in answer.items()} if factor != 1 else answer
    keys = list(row) + [k for k in scaled if k not in row]
    raws: list[_Raw] = []
    for key in keys:
        a = scaled.get(key, sp.Integer(0))
        if is_zero(a - row.get(key, sp.Integer(0))):
            continue
        owners = exp.owners(j, key)
        if owners:
            found = _explain(key, a, owners)
            if len(found) == 1 and found[0].kind == "scaled" and _rank(found[0].alpha) == 9:
                d = a - row.get(key, sp.Integer(0))
                if _elsewhere(exp, d, j) is not None:  # k*x' next to c*x': an extra term
                    found = [_Raw(key, "extra", sp.nan, (), sp.Integer(0), d)]
            raws.extend(found)
        else:
            raws.append(_Raw(key, "extra", sp.nan, (), sp.Integer(0), a))
    return _group(raws, j, exp, red)


def _extra(
    rs: list[_Raw], j: int, exp: Expected, red: Reduction, got: sp.Expr, found_term: sp.Expr
) -> Finding:
    """A term no element puts here: misplaced if its coefficient is another coordinate's."""
    name = exp.names[j]
    owner = _elsewhere(exp, rs[0].found, j) if len(rs) == 1 else None
    if owner is None:
        return Finding(
            "extra",
            ("an extra term ", got, f" in the equation of {name} belongs to no element"),
            name,
            None,
            sp.Integer(0),
            found_term,
        )
    own = dict(exp.parts[j]).get(owner)
    if own is not None:  # k*x' next to k*x: the coefficient of an element acting here
        return Finding(
            "extra",
            (
                "an extra term ",
                got,
                f" in the equation of {name} belongs to no element (its coefficient is that "
                f"of {owner.label}, whose term here is ",
                _term(own),
                ")",
            ),
            name,
            None,
            sp.Integer(0),
            found_term,
            (owner.element,),
        )
    acts = ", ".join(_node_of(owner, red))
    return Finding(
        "misplaced",
        (
            "the term ",
            got,
            f" in the equation of {name} belongs to {owner.label}, which does not act on "
            f"{name} directly (it acts on {acts})",
        ),
        name,
        owner.element,
        sp.Integer(0),
        found_term,
        (owner.element,),
    )


def _group(raws: list[_Raw], j: int, exp: Expected, red: Reduction) -> list[Finding]:
    name = exp.names[j]
    q = exp.q
    groups: dict[tuple, list[_Raw]] = {}
    for r in raws:
        tag = str(r.alpha) if r.kind == "scaled" else ""
        groups.setdefault((r.kind, tuple(c.label for c in r.owners), tag), []).append(r)
    out: list[Finding] = []
    for (kind, _labels, _tag), rs in groups.items():
        owners = rs[0].owners
        exp_term = sp.Add(*(r.expected * r.key for r in rs))
        found_term = sp.Add(*(_tidy(r.found) * r.key for r in rs))
        names = tuple(c.element for c in owners)
        element = names[0] if names else None
        shown, where = _side(exp_term, q)
        got, _ = _side(found_term, q)
        if kind == "extra":
            out.append(_extra(rs, j, exp, red, got, found_term))
            continue
        label = _names(owners)
        whole = len(owners) == 1 and {r.key for r in rs} == set(
            dict(exp.parts[j]).get(owners[0], {}) or {}
        )
        c0 = owners[0]
        if kind == "missing" and c0.kind == "inertia" and whole:
            nodes = _node_of(c0, red)
            path = _transformer_path(red, nodes[0], name) if nodes[0] != name else []
            if path:
                key = rs[0].key
                total = exp.rows[j].get(key, sp.Integer(0))
                if exp.mass_matrix is not None and key == rates(exp.q[j])[2]:
                    total = exp.mass_matrix[j, j]
                through = ", ".join(path)
                out.append(
                    Finding(
                        "reflected_inertia_missing",
                        (
                            f"the inertia of {c0.element} reflected through {through} is missing "
                            f"from the equation of {name}: expected ",
                            total * key,
                        ),
                        name,
                        c0.element,
                        total * key,
                        found_term,
                        names,
                    )
                )
                continue
        if c0.kind == "gravity" and kind == "wrong_sign":
            coord = red.system.coordinate(name)
            pos = f" for {name} positive {coord.positive}" if coord.positive else ""
            out.append(
                Finding(
                    "gravity_sign",
                    ("gravity: ", shown, f"{where} has the wrong sign{pos} (the {c0.label})"),
                    name,
                    c0.element,
                    exp_term,
                    found_term,
                    names,
                )
            )
            continue
        constant = all(r.key == 1 for r in rs)
        if kind == "missing":
            text: tuple = (
                f"{label} is missing from the equation of {name}: expected ",
                shown,
                where,
            )
            if not whole:
                text = (
                    f"a term of {label} is missing from the equation of {name}: expected ",
                    shown,
                    where,
                )
            if constant:
                kind = "static_offset"
                text = (
                    *text,
                    f" (a static term: {name} is measured from where the file says, "
                    "not from the static equilibrium)",
                )
        elif kind == "wrong_sign":
            if whole:
                text = (
                    f"the term of {label} in the equation of {name} has the wrong sign: expected ",
                    shown,
                    ", got ",
                    got,
                )
            else:
                text = (
                    f"part of the term of {label} in the equation of {name} has the wrong "
                    "sign: expected ",
                    shown,
                    ", got ",
                    got,
                )
                if c0.kind == "branch" and len(_node_of(c0, red)) == 2:
                    text = (*text, " (a sign error in the relative displacement?)")
        elif kind == "scaled":
            text = (
                f"the term of {label} in the equation of {name} is ",
                rs[0].alpha,
                " times what it should be: expected ",
                shown,
                ", got ",
                got,
            )
            if constant:
                kind = "static_offset"
        else:
            text = (
                "the coefficient of ",
                rs[0].key,
                f" in the equation of {name} is wrong: expected ",
                rs[0].expected,
                f" (from {', '.join(c.label for c in owners)}), got ",
                rs[0].found,
            )
            element = None
        out.append(Finding(kind, text, name, element, exp_term, found_term, names))
    return out
