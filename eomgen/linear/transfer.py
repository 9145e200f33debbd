r"""Symbolic transfer functions, computed fraction-free in a polynomial ring.

:math:`H(s) = c(s)\,Z(s)^{-1} b(s) + d(s)` with :math:`Z = Ms^2 + Cs + K`.
The rows of :math:`[Z \mid b]` and the output row are cleared of
denominators and placed in the ring :math:`\mathbb{Z}[s, \text{parameters}]`;
the bordered matrix :math:`\begin{bmatrix} Z & b \\ c & -d \end{bmatrix}` is
eliminated fraction-free in a fill-reducing order
(:func:`eomgen.linear.polyalg.bareiss`), so that
:math:`H = -\det(\text{bordered}) / \det Z` comes out as a product of pivots.
Numerator and denominator stay ring elements; their coprimality is certified
on a random line modulo a prime, and a gcd is taken only of the pivots that
the certificate shows to share a factor with the numerator (a pole--zero
cancellation). Sympy expressions are built only when asked for
(:attr:`TransferFunction.expr`). No blanket ``simplify`` is used.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import reduce
from typing import Any

import sympy as sp
from sympy.polys.domains import EX, QQ, ZZ
from sympy.polys.rings import PolyElement, PolyRing

from eomgen import display
from eomgen.errors import ModelError
from eomgen.linear.mck import LinearModel
from eomgen.linear.outputs import Coefficients, Output
from eomgen.linear.outputs import output as _output
from eomgen.linear.polyalg import (
    ExprLane,
    Lane,
    LaneValue,
    PolyLane,
    ShadowLane,
    Singular,
    bareiss,
    collect_s,
    exquo,
    min_degree_order,
    product,
    ring_of,
    sdeg,
    to_expr,
)
from eomgen.notation import Values, latex, s

__all__ = [
    "NestedTransfer",
    "TransferFunction",
    "characteristic_polynomial",
    "nested_transfer",
    "transfer",
]


@dataclass(frozen=True, slots=True, init=False, repr=False)
class TransferFunction(display.Shown):
    r"""A single-input single-output transfer function :math:`H(s) = N(s)/D(s)`, reduced.

    ``num_poly`` and ``den_poly`` are elements of a sympy polynomial ring whose
    first generator is :math:`s`; ``num`` and ``den`` are the same as sympy
    expressions collected on :math:`s`, built on first use. The constructor
    also takes sympy expressions.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
    ...                         eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
    >>> H = transfer(linearize(eg.derive(car).eom), "F", "z")
    >>> m, c, k = sp.symbols("m c k", positive=True)
    >>> sp.simplify(H.expr - 1 / (m * s**2 + c * s + k)) == 0
    True
    >>> H.den_poly.ring.symbols[0] == s, H.order
    (True, 2)
    """

    num_poly: PolyElement
    den_poly: PolyElement
    input: str
    output: str
    system_name: str = ""
    quantity: str = ""
    _cache: dict[str, sp.Expr] = field(init=False, compare=False, hash=False, repr=False)

    def __init__(
        self,
        num_poly: PolyElement | sp.Expr,
        den_poly: PolyElement | sp.Expr,
        input: str,
        output: str,
        system_name: str = "",
        quantity: str = "",
    ) -> None:
        if not (
            isinstance(num_poly, PolyElement)
            and isinstance(den_poly, PolyElement)
            and num_poly.ring == den_poly.ring
            and num_poly.ring.symbols[:1] == (s,)
        ):
            num_poly, den_poly = _ring_pair(
                *(
                    to_expr(x) if isinstance(x, PolyElement) else sp.sympify(x)
                    for x in (num_poly, den_poly)
                )
            )
        for name, value in (
            ("num_poly", num_poly),
            ("den_poly", den_poly),
            ("input", input),
            ("output", output),
            ("system_name", system_name),
            ("quantity", quantity),
            ("_cache", {}),
        ):
            object.__setattr__(self, name, value)

    @property
    def num(self) -> sp.Expr:
        """The numerator, a sympy expression collected on s."""
        return self._memo("num", lambda: collect_s(self.num_poly))

    @property
    def den(self) -> sp.Expr:
        """The denominator, a sympy expression collected on s."""
        return self._memo("den", lambda: collect_s(self.den_poly))

    @property
    def expr(self) -> sp.Expr:
        """The ratio as one sympy expression."""
        return self._memo("expr", lambda: self.num / self.den)

    @property
    def order(self) -> int:
        """The degree of the denominator: the order of the input–output equation."""
        return sdeg(self.den_poly)

    @property
    def relative_degree(self) -> int:
        """Degree of the denominator minus that of the numerator."""
        return self.order - sdeg(self.num_poly) if self.num_poly else self.order

    def dc_gain(self) -> sp.Expr:
        """Return :math:`H(0)` (``zoo`` when the system integrates)."""
        if not self.num_poly:
            return sp.Integer(0)
        n0, d0 = _at_s0(self.num_poly), _at_s0(self.den_poly)
        if not d0:  # num/den is reduced, so num(0) != 0
            return sp.zoo
        if n0.ring.domain == ZZ:
            n0, d0 = n0.cancel(d0)
            return to_expr(n0) / to_expr(d0)
        return sp.cancel(to_expr(n0) / to_expr(d0))

    def poles(self) -> list[sp.Expr]:
        """Return the roots of the denominator, with multiplicity (symbolic when solvable)."""
        return _roots(self.den, "poles", self)

    def zeros(self) -> list[sp.Expr]:
        """Return the roots of the numerator, with multiplicity."""
        if sdeg(self.num_poly) <= 0:
            return []
        return _roots(self.num, "zeros", self)

    def characteristic_polynomial(self) -> sp.Expr:
        """Return the denominator (the characteristic polynomial of this input–output pair)."""
        return self.den

    def subs(self, values: Values) -> TransferFunction:
        """Return the transfer function with parameters substituted, reduced again."""
        ring = self.den_poly.ring
        vals: dict[sp.Basic, sp.Basic] = {sp.sympify(k): sp.sympify(v) for k, v in values.items()}
        rational = {k: v for k, v in vals.items() if isinstance(v, sp.Rational)}
        if ring.domain in (ZZ, QQ) and all(k in ring.symbols[1:] and k in rational for k in vals):
            qring = ring.clone(domain=QQ)
            pts = [(qring.gens[ring.symbols.index(k)], QQ(v.p, v.q)) for k, v in rational.items()]
            num, den = (
                f.set_ring(qring).evaluate(pts) if pts else f.set_ring(qring)
                for f in (self.num_poly, self.den_poly)
            )
            num, den = num.cancel(den)
            (cn, num), (cd, den) = num.clear_denoms(), den.clear_denoms()
            zring = num.ring.clone(domain=ZZ)
            num, den = _normalize((num * cd).set_ring(zring), (den * cn).set_ring(zring))
        else:
            num, den = sp.fraction(sp.cancel(self.num.xreplace(vals) / self.den.xreplace(vals)))
        return TransferFunction(num, den, self.input, self.output, self.system_name, self.quantity)

    def _memo(self, key: str, build: Callable[[], sp.Expr]) -> sp.Expr:
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    def __repr__(self) -> str:
        size = len(self.num_poly) + len(self.den_poly)
        body = (
            f"num={self.num}, den={self.den}"
            if size <= 400
            else f"num=<{len(self.num_poly)} terms>, den=<{len(self.den_poly)} terms, order {self.order}>"
        )
        return (
            f"TransferFunction({body}, input={self.input!r}, output={self.output!r}, "
            f"system_name={self.system_name!r}, quantity={self.quantity!r})"
        )

    def _repr_latex_(self) -> str:
        label = sp.Function("H")(s)
        return f"$${latex(label)} = {latex(self.expr)}$$"


@dataclass(frozen=True, slots=True)
class NestedTransfer:
    r"""A transfer function as a short program: :math:`H` in pivots :math:`\Delta_k`, each defined by the earlier ones.

    For a chain this is the continued fraction
    :math:`\Delta_k = z_{kk}\Delta_{k-1} - z_{k,k-1}^2\Delta_{k-2}`; its size
    grows linearly where the expanded ratio has about :math:`4^N` terms. It is
    exact but not reduced (no pole--zero cancellation is attempted).
    """

    expr: sp.Expr
    definitions: tuple[tuple[sp.Symbol, sp.Expr], ...]
    input: str
    output: str
    system_name: str = ""
    quantity: str = ""

    def doit(self) -> sp.Expr:
        """Return :math:`H(s)` with the pivots substituted (nested, not expanded)."""
        out = self.expr
        for sym, value in reversed(self.definitions):
            out = out.xreplace({sym: value})
        return out

    def evaluate(self, values: Values) -> sp.Expr:
        """Substitute ``values`` (parameters and possibly s) pivot by pivot; cheap for long chains."""
        env: dict[sp.Basic, sp.Basic] = {sp.sympify(k): sp.sympify(v) for k, v in values.items()}
        for sym, value in self.definitions:
            v = value.xreplace(env)
            env[sym] = sp.expand(v) if v.is_number else v
        out = self.expr.xreplace(env)
        return sp.expand(out) if out.is_number else out

    def _repr_latex_(self) -> str:
        lines = [f"H(s) &= {latex(self.expr)}"] + [
            f"{latex(k)} &= {latex(v)}" for k, v in self.definitions
        ]
        return "$$\\begin{aligned}" + r" \\ ".join(lines) + "\\end{aligned}$$"


def _at_s0(f: PolyElement) -> PolyElement:
    return f.ring.from_dict({m: c for m, c in f.items() if m[0] == 0})


def _roots(p: sp.Expr, what: str, tf: TransferFunction) -> list[sp.Expr]:
    poly = sp.Poly(p, s)
    found = sp.roots(poly, multiple=True)
    if len(found) != poly.degree():
        msg = (
            f"the {what} of {tf.output}/{tf.input} are not expressible in closed form "
            f"(degree {poly.degree()}); bind numbers first"
        )
        raise ModelError(msg)
    return found


def _ring_pair(num: sp.Expr, den: sp.Expr) -> tuple[PolyElement, PolyElement]:
    ring, pairs = ring_of([num, den])
    (n1, d1), (n2, d2) = pairs
    if d1 == ring.one and d2 == ring.one:
        return n1, n2
    n_e, d_e = sp.fraction(sp.cancel(num / den))
    ring, ((n1, _), (n2, _)) = ring_of([n_e, d_e])
    return n1, n2


Rows = dict[int, dict[int, PolyElement]]  # i -> {j: entry}, sparse


def _divide(a: PolyElement, b: PolyElement) -> PolyElement:
    """``a / b`` where ``b`` is known to divide ``a``."""
    q = exquo(a, b)
    if q is None:
        msg = "internal error: an exact division left a remainder"
        raise ArithmeticError(msg)
    return q


def _rows(cells: list[tuple[int, int, sp.Expr]], size: int) -> tuple[PolyRing, Rows]:
    """Ring and cleared rows {i: {j: poly}} of the cells (i, j, expr); each row's scale is at column -1."""
    cells = [(i, j, e) for i, j, e in cells if e != 0]
    ring, pairs = ring_of([e for _, _, e in cells] or [sp.Integer(1)])
    full = [[(ring.zero, ring.one)] * size for _ in range(size)]
    for (i, j, _), pair in zip(cells, pairs, strict=False):
        full[i][j] = pair
    rows: Rows = {}
    for i, row in enumerate(full):  # times the lcm of its denominators: a solution is unchanged
        dens = [d for n_, d in row if n_ and d != ring.one]
        if ring.domain == ZZ:
            scale = reduce(lambda a, b: a.lcm(b), dens, ring.one)
        else:  # any common multiple clears the row
            scale = reduce(lambda a, b: a * b, dict.fromkeys(dens), ring.one)
        rows[i] = {j: n_ * _divide(scale, d) for j, (n_, d) in enumerate(row) if n_}
        rows[i][-1] = scale
    return ring, rows


def _cells(lin: LinearModel) -> list[tuple[int, int, sp.Expr]]:
    Z: dict[tuple[int, int], sp.Expr] = {}
    for X, w in ((lin.M, s**2), (lin.C, s), (lin.K, sp.Integer(1))):
        for (i, j), v in X.todok().items():
            Z[i, j] = Z.get((i, j), 0) + v * w
    return [(i, j, e) for (i, j), e in Z.items()]


def _bordered(lin: LinearModel, input: str, y: Output) -> tuple[PolyRing, Rows, PolyElement]:
    """Ring, cleared rows of [[Z, b], [c, -d]] and the output row's scale."""
    k, n = lin.input_index(input), lin.n
    b = lin.input_matrix()[:, k]
    c = [y.cq[j] + y.cv[j] * s + y.ca[j] * s**2 for j in range(n)]
    dd = y.dd
    d = y.d0[k] + y.d1[k] * s + dd[k] * s**2
    for w, v in lin.rates:  # a velocity input v drives its node's position w = v/s
        if v == lin.inputs[k] and w in lin.inputs:
            kw = lin.inputs.index(w)
            d += (y.d0[kw] + y.d1[kw] * s + dd[kw] * s**2) / s
    cells = (
        _cells(lin)
        + [(i, n, b[i]) for i in range(n)]
        + [(n, j, c[j]) for j in range(n)]
        + [(n, n, -d)]
    )
    ring, rows = _rows(cells, n + 1)
    scale_y = rows[n].pop(-1)
    for i in range(n):
        rows[i].pop(-1)
    return ring, rows, scale_y


def _eliminate(
    rows: dict[int, dict[int, tuple[LaneValue, ...]]],
    n: int,
    lanes: list[Lane],
    border: int | None,
    system: str,
    on_pivot: Callable[[int, tuple[LaneValue, ...]], tuple[LaneValue, ...]] | None = None,
) -> dict[str, Any]:
    pattern = {(i, j) for i, r in rows.items() for j in r}
    keep = frozenset[int]() if border is None else frozenset({border})
    try:
        return bareiss(rows, min_degree_order(n, pattern, keep), lanes, border, on_pivot=on_pivot)
    except Singular:
        msg = (
            f"Z(s) = M s^2 + C s + K of '{system}' is singular (its determinant is 0), so there is "
            "no transfer function: is some part of it held by nothing?"
        )
        raise ModelError(msg) from None


def _normalize(num: PolyElement, den: PolyElement) -> tuple[PolyElement, PolyElement]:
    """Remove the integer content; give the leading coefficient in s a positive sign."""
    ring = den.ring
    if not num:
        return ring.zero, ring.one
    if ring.domain == ZZ:
        g = math.gcd(int(num.content()), int(den.content()))
        if g > 1:
            num, den = num.quo_ground(g), den.quo_ground(g)
    top = sdeg(den)
    lead = {m: c for m, c in den.items() if m[0] == top}
    negative = (
        to_expr(ring.from_dict(lead)).could_extract_minus_sign()
        if len(lead) <= 64
        else ring.domain.is_negative(den.LC)
    )
    return (-num, -den) if negative else (num, den)


def _reduced(
    lanes: tuple[PolyLane, ShadowLane],
    nums: list[tuple[PolyElement, list[int]]],
    dens: list[tuple[PolyElement, list[int]]],
) -> tuple[PolyElement, PolyElement]:
    """Expand num = prod(nums), den = prod(dens) (pairs of poly and shadow), cancelling common factors.

    A trivial gcd of the shadows certifies coprimality; otherwise the gcd is
    taken with each denominator factor whose shadow shares a factor with the
    numerator's.
    """
    poly, sh = lanes
    one = poly.one
    num = product([f for f, _ in nums], one)
    den = product([f for f, _ in dens], one)
    snum = reduce(sh.mul, [g for _, g in nums], [1])
    sden = reduce(sh.mul, [g for _, g in dens], [1])
    if not num or sh.gcd_degree(snum, sden) == 0:
        return _normalize(num, den)
    for f, g_f in dens:  # each occurrence: a factor may cancel with multiplicity
        while sh.gcd_degree(snum, g_f) > 0:
            g = num.gcd(f)
            if g.is_ground:
                break
            g_g = sh.image(g)
            num, den, f = _divide(num, g), _divide(den, g), _divide(f, g)
            snum, sden, g_f = sh.divide(snum, g_g), sh.divide(sden, g_g), sh.divide(g_f, g_g)
    if sh.gcd_degree(snum, sden) > 0:  # not expected: a factor shared in another way
        num, den = num.cancel(den)
    return _normalize(num, den)


def _one_output(spec: str | Output | None, keyword: str | Output | None) -> str | Output:
    if spec is not None and keyword is not None and spec != keyword:
        msg = "give the output once: as the third argument or as output=..."
        raise TypeError(msg)
    chosen = spec if spec is not None else keyword
    if chosen is None:
        msg = "transfer() needs an output: transfer(lin, 'F', 'x') or output='x'"
        raise TypeError(msg)
    return chosen


def transfer(
    lin: LinearModel,
    input: str,
    output_spec: str | Output | None = None,
    *,
    output: str | Output | None = None,
) -> TransferFunction:
    r"""Return the transfer function from ``input`` to an output, as a reduced rational function of s.

    Parameters
    ----------
    lin : LinearModel
        The linear model.
    input : str
        The input's name (a force, a torque, a prescribed position or velocity).
    output_spec : str or Output
        See :func:`eomgen.linear.output` (``"x"``, ``"velocity(x)"``, ``"force(k)"``, ...).
    output : str or Output, optional
        The same by keyword: ``transfer(lin, input="F", output="z")``.

    Returns
    -------
    TransferFunction

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> J, b = sp.symbols("J b", positive=True)
    >>> disk = eg.System("disk", (eg.Inertia("J", at="theta"), eg.Torque("tau", at="theta"),
    ...     eg.RotationalDamper("b", between=("theta", eg.GROUND))),
    ...     coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),))
    >>> H = transfer(linearize(eg.derive(disk).eom), "tau", "omega")
    >>> H.expr == 1 / (J * s + b), H.order
    (True, 1)
    >>> transfer(linearize(eg.derive(disk).eom), input="tau", output="omega").expr == H.expr
    True
    """
    output_spec = _one_output(output_spec, output)
    y = _output(lin, output_spec) if isinstance(output_spec, str) else output_spec
    radicands = _radicands(lin, y)
    if radicands:
        return _through_roots(lin, input, y, radicands)
    ring, rows, scale_y = _bordered(lin, input, y)
    n = lin.n
    exact = ring.domain != EX  # else floats or algebraic numbers: expressions and cancel at the end
    sh = ShadowLane(ring.ngens)
    poly = PolyLane(ring)
    lanes: list[Lane] = [poly, sh] if exact else [poly]
    res = _eliminate(
        {
            i: {j: (x, sh.image(x)) if exact else (x,) for j, x in r.items()}
            for i, r in rows.items()
        },
        n,
        lanes,
        n,
        lin.system_name,
    )
    if res["border"] is None:
        return TransferFunction(ring.zero, ring.one, input, y.label, lin.system_name, y.quantity)
    lau, vals = res["border"]
    expo = dict(lau)
    for j, e in res["det"].items():
        expo[j] = expo.get(j, 0) - e
    fs = res["factors"]
    if not exact:
        e = (
            -to_expr(vals[0])
            / to_expr(scale_y)
            * sp.Mul(*(to_expr(fs[j][0]) ** k for j, k in expo.items()))
        )
        num, den = sp.fraction(sp.cancel(e))
        num, den = (-num, -den) if sp.Poly(den, s).LC().could_extract_minus_sign() else (num, den)
        return TransferFunction(
            sp.expand(num), sp.expand(den), input, y.label, lin.system_name, y.quantity
        )
    nums = [(-vals[0], sh.neg(vals[1]))] + [
        fs[j] for j, e in expo.items() for _ in range(max(e, 0))
    ]
    dens = [(scale_y, sh.image(scale_y))] + [
        fs[j] for j, e in expo.items() for _ in range(max(-e, 0))
    ]
    num, den = _reduced((poly, sh), nums, dens)
    return TransferFunction(num, den, input, y.label, lin.system_name, y.quantity)


def _radicands(lin: LinearModel, y: Output) -> list[sp.Symbol]:
    """The positive symbols under a square root in the model or the output (radii sqrt(a))."""
    exprs = [lin.M, lin.C, lin.K, lin.B0, lin.B1, lin.B2, *y.cq, *y.cv, *y.ca, *y.d0, *y.d1, *y.dd]
    found: set[sp.Symbol] = set()
    for e in exprs:
        for p in sp.sympify(e).atoms(sp.Pow):
            if p.base.is_Symbol and p.base.is_positive and p.exp.is_Rational and p.exp.q == 2:
                found.add(p.base)
    return sorted(found, key=lambda x: x.name)


def _through_roots(
    lin: LinearModel, input: str, y: Output, radicands: list[sp.Symbol]
) -> TransferFunction:
    r"""The transfer function with each :math:`\sqrt{a}` a generator of its own.

    :math:`a = r^2` with a fresh positive symbol :math:`r`, so the model is
    polynomial in r, the elimination and the cancellation are exact in a
    polynomial ring (where ``cancel`` over algebraic expressions can take
    minutes), and the answer's ring has :math:`\sqrt{a}` in place of r.
    """
    fresh = {a: sp.Dummy(f"sqrt_{a.name}", positive=True) for a in radicands}
    forward = {a: r**2 for a, r in fresh.items()}

    def squared(x: Coefficients) -> Coefficients:
        return x.map(lambda e: sp.sympify(e).xreplace(forward))

    y2 = Output(
        y.label,
        squared(y.cq),
        squared(y.cv),
        squared(y.ca),
        squared(y.d0),
        squared(y.d1),
        quantity=y.quantity,
        d2=squared(y.dd),
    )
    H = transfer(lin.subs(forward), input, y2)
    ring = H.num_poly.ring
    back = {r: sp.sqrt(a) for a, r in fresh.items()}
    if ring.domain == EX:  # floats too: the expression route
        num, den = (to_expr(p).xreplace(back) for p in (H.num_poly, H.den_poly))
        return TransferFunction(num, den, input, y.label, lin.system_name, y.quantity)
    named = PolyRing([back.get(x, x) for x in ring.symbols], ring.domain, ring.order)
    num, den = (named.from_dict(dict(p.items())) for p in (H.num_poly, H.den_poly))
    return TransferFunction(num, den, input, y.label, lin.system_name, y.quantity)


def nested_transfer(lin: LinearModel, input: str, output_spec: str | Output) -> NestedTransfer:
    r"""Return the transfer function in nested form, without expanding anything.

    The pivots of the fill-reducing elimination become symbols
    :math:`\Delta_k`, each defined in terms of the earlier ones; the cost is
    that of the elimination's structure, not of the expanded answer, so long
    chains (N = 20, 100) are fine. Use :func:`transfer` for the reduced,
    expanded ratio.

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> two = eg.System("two", (eg.Mass("m1", at="x1"), eg.Mass("m2", at="x2"),
    ...     eg.Spring("k1", between=(eg.GROUND, "x1")), eg.Spring("k2", between=("x1", "x2")),
    ...     eg.Force("F", at="x2")))
    >>> Hn = nested_transfer(linearize(eg.derive(two).eom), "F", "x2")
    >>> Hn.expr
    Delta_1/Delta_2
    >>> Hn.definitions[1]
    (Delta_2, Delta_1*(k2 + m2*s**2) - k2**2)
    """
    y = _output(lin, output_spec) if isinstance(output_spec, str) else output_spec
    ring, rows, scale_y = _bordered(lin, input, y)
    if ring.domain == EX:
        msg = "nested_transfer needs rational coefficients; bind numbers as Rationals"
        raise ModelError(msg)
    n = lin.n
    sh = ShadowLane(ring.ngens)
    taken = set(ring.symbols) | {sp.Symbol(str(x)) for x in ring.symbols}
    syms, defs = [], []

    def on_pivot(k: int, vals: tuple[LaneValue, ...]) -> tuple[LaneValue, ...]:
        name = f"Delta_{k}"
        while sp.Symbol(name) in taken:
            name += "'"
        syms.append(sp.Symbol(name))
        defs.append(vals[1])
        return vals[0], syms[-1]

    rows2 = {i: {j: (sh.image(x), collect_s(x)) for j, x in r.items()} for i, r in rows.items()}
    res = _eliminate(rows2, n, [sh, ExprLane()], n, lin.system_name, on_pivot)
    if res["border"] is None:
        expr = sp.Integer(0)
    else:
        lau, (_, r_expr) = res["border"]
        expr = -r_expr / collect_s(scale_y)
        for j, e in lau.items():
            expr *= syms[j] ** e
        for j, e in res["det"].items():
            expr *= syms[j] ** -e
    used: set[sp.Symbol] = set()
    todo = expr.free_symbols & set(syms)
    while todo:
        x = todo.pop()
        used.add(x)
        todo |= (defs[syms.index(x)].free_symbols & set(syms)) - used
    definitions = tuple((x, defs[i]) for i, x in enumerate(syms) if x in used)
    return NestedTransfer(expr, definitions, input, y.label, lin.system_name, y.quantity)


def characteristic_polynomial(lin: LinearModel) -> sp.Expr:
    r"""Return :math:`\det(Ms^2 + Cs + K)`, computed fraction-free (denominators cleared).

    Examples
    --------
    >>> import eomgen as eg
    >>> from eomgen.linear import linearize
    >>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND))))
    >>> characteristic_polynomial(linearize(eg.derive(car).eom))
    k + m*s**2
    """
    n = lin.n
    ring, rows = _rows(_cells(lin), n)
    exact = ring.domain == ZZ
    shadow = ShadowLane(ring.ngens) if exact else None
    lanes: list[Lane] = [PolyLane(ring)] + ([shadow] if shadow else [])
    entries = {
        i: {j: (x, shadow.image(x)) if shadow else (x,) for j, x in r.items() if j >= 0}
        for i, r in rows.items()
    }
    try:
        res = bareiss(
            entries, min_degree_order(n, {(i, j) for i, r in entries.items() for j in r}), lanes
        )
    except Singular:
        return sp.Integer(0)
    fs = res["factors"]
    pos = product([fs[j][0] for j, e in res["det"].items() for _ in range(max(e, 0))], ring.one)
    for j, e in res["det"].items():
        for _ in range(max(-e, 0)):
            pos = _divide(pos, fs[j][0]) if exact else pos.exquo(fs[j][0])
    det = pos * res["sign"]
    return collect_s(det) if det else sp.Integer(0)
