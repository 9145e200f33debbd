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
from dataclasses import dataclass, field
from functools import reduce

import sympy as sp
from sympy.polys.constructor import construct_domain
from sympy.polys.domains import EX, QQ, ZZ
from sympy.polys.rings import PolyElement, PolyRing

from eomgen.errors import ModelError
from eomgen.linear.mck import LinearModel
from eomgen.linear.outputs import Output, output
from eomgen.linear.polyalg import ExprLane, PolyLane, ShadowLane, Singular, bareiss, exquo, min_degree_order, to_expr
from eomgen.notation import latex, s

__all__ = ["NestedTransfer", "TransferFunction", "characteristic_polynomial", "nested_transfer", "transfer"]


@dataclass(frozen=True, slots=True, init=False, repr=False)
class TransferFunction:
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
    _cache: dict = field(init=False, compare=False, hash=False, repr=False)

    def __init__(self, num_poly: PolyElement | sp.Expr, den_poly: PolyElement | sp.Expr, input: str,  # noqa: A002
                 output: str, system_name: str = "", quantity: str = "") -> None:
        if not (isinstance(num_poly, PolyElement) and isinstance(den_poly, PolyElement)
                and num_poly.ring == den_poly.ring and num_poly.ring.symbols[:1] == (s,)):
            num_poly, den_poly = _ring_pair(*(to_expr(x) if isinstance(x, PolyElement) else sp.sympify(x)
                                              for x in (num_poly, den_poly)))
        for name, value in (("num_poly", num_poly), ("den_poly", den_poly), ("input", input), ("output", output),
                            ("system_name", system_name), ("quantity", quantity), ("_cache", {})):
            object.__setattr__(self, name, value)

    @property
    def num(self) -> sp.Expr:
        """The numerator, a sympy expression collected on s."""
        return self._memo("num", lambda: _collect_s(self.num_poly))

    @property
    def den(self) -> sp.Expr:
        """The denominator, a sympy expression collected on s."""
        return self._memo("den", lambda: _collect_s(self.den_poly))

    @property
    def expr(self) -> sp.Expr:
        """The ratio as one sympy expression."""
        return self._memo("expr", lambda: self.num / self.den)

    @property
    def order(self) -> int:
        """The degree of the denominator: the order of the input–output equation."""
        return _sdeg(self.den_poly)

    @property
    def relative_degree(self) -> int:
        """Degree of the denominator minus that of the numerator."""
        return self.order - _sdeg(self.num_poly) if self.num_poly else self.order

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
        if _sdeg(self.num_poly) <= 0:
            return []
        return _roots(self.num, "zeros", self)

    def characteristic_polynomial(self) -> sp.Expr:
        """Return the denominator (the characteristic polynomial of this input–output pair)."""
        return self.den

    def subs(self, values: dict) -> TransferFunction:  # type: ignore[type-arg]
        """Return the transfer function with parameters substituted, reduced again."""
        ring = self.den_poly.ring
        vals = {sp.sympify(k): sp.sympify(v) for k, v in values.items()}
        if ring.domain in (ZZ, QQ) and all(k in ring.symbols[1:] and v.is_Rational for k, v in vals.items()):
            qring = ring.clone(domain=QQ)
            pts = [(qring.gens[ring.symbols.index(k)], QQ(v.p, v.q)) for k, v in vals.items()]
            num, den = (f.set_ring(qring).evaluate(pts) if pts else f.set_ring(qring)
                        for f in (self.num_poly, self.den_poly))
            num, den = num.cancel(den)
            (cn, num), (cd, den) = num.clear_denoms(), den.clear_denoms()
            zring = num.ring.clone(domain=ZZ)
            num, den = _normalize((num * cd).set_ring(zring), (den * cn).set_ring(zring))
        else:
            num, den = sp.fraction(sp.cancel(self.num.xreplace(vals) / self.den.xreplace(vals)))
        return TransferFunction(num, den, self.input, self.output, self.system_name, self.quantity)

    def _memo(self, key: str, build):  # noqa: ANN001, ANN202
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    def __repr__(self) -> str:
        size = len(self.num_poly) + len(self.den_poly)
        body = (f"num={self.num}, den={self.den}" if size <= 400 else
                f"num=<{len(self.num_poly)} terms>, den=<{len(self.den_poly)} terms, order {self.order}>")
        return (f"TransferFunction({body}, input={self.input!r}, output={self.output!r}, "
                f"system_name={self.system_name!r}, quantity={self.quantity!r})")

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

    def evaluate(self, values: dict) -> sp.Expr:  # type: ignore[type-arg]
        """Substitute ``values`` (parameters and possibly s) pivot by pivot; cheap for long chains."""
        env = {sp.sympify(k): sp.sympify(v) for k, v in values.items()}
        for sym, value in self.definitions:
            v = value.xreplace(env)
            env[sym] = sp.expand(v) if v.is_number else v
        out = self.expr.xreplace(env)
        return sp.expand(out) if out.is_number else out

    def _repr_latex_(self) -> str:
        lines = [f"H(s) &= {latex(self.expr)}"] + [f"{latex(k)} &= {latex(v)}" for k, v in self.definitions]
        return "$$\\begin{aligned}" + r" \\ ".join(lines) + "\\end{aligned}$$"


def _sdeg(f: PolyElement) -> int:
    return max((m[0] for m in f.itermonoms()), default=-1) if f else -1


def _at_s0(f: PolyElement) -> PolyElement:
    return f.ring.from_dict({m: c for m, c in f.items() if m[0] == 0})


def _collect_s(f: PolyElement) -> sp.Expr:
    """Write a polynomial in s as sum of (factored coefficient) * s**k, highest power first."""
    by_k: dict[int, dict] = {}
    for m, c in f.items():
        by_k.setdefault(m[0], {})[(0, *m[1:])] = c
    if set(by_k) <= {0}:
        return to_expr(f)
    terms = []
    for k, d in sorted(by_k.items(), reverse=True):
        coeff = to_expr(f.ring.from_dict(d))
        terms.append((sp.factor(coeff) if len(d) <= 6 else coeff) * s**k)
    return sp.Add(*terms)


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


def _ring_of(exprs: list[sp.Expr]) -> tuple[PolyRing, list[tuple[PolyElement, PolyElement]]]:
    """Place expressions in a ring with s first: a (numerator, denominator) pair each.

    Over ZZ when the coefficients are rational numbers (denominators cleared
    into the pair); otherwise in a ring of s alone over sympy's EX domain.
    """
    K, elems = construct_domain(exprs)
    if K.is_PolynomialRing or K.is_FractionField:
        syms, base = tuple(K.symbols), K.domain
    else:
        syms, base = (), K
    if base not in (ZZ, QQ) or any(g != s and g.has(s) for g in syms):
        ring = PolyRing((s,), EX)
        pairs = []
        for e in exprs:
            n_e, d_e = sp.fraction(sp.cancel(sp.together(e)))
            pairs.append(tuple(ring.from_dict({(k,): EX(c) for (k,), c in sp.Poly(x, s).as_dict().items()})
                               for x in (n_e, d_e)))
        return ring, pairs
    ring = PolyRing((s, *sorted((g for g in syms if g != s), key=str)), ZZ)
    pairs = []
    for el in elems:
        if K.is_FractionField:
            n_el, d_el = el.numer, el.denom
        elif K.is_PolynomialRing:
            n_el, d_el = el, K.ring.one
        else:
            n_el, d_el = (el.numerator, el.denominator) if base == QQ else (el, 1)
            n_el, d_el = ring(n_el), ring(d_el)
        pair = []
        for f in (n_el, d_el):
            if f.ring.domain == QQ:
                c, f = f.clear_denoms()
                pair.append((f.set_ring(f.ring.clone(domain=ZZ)), c))
            else:
                pair.append((f, 1))
        (n_p, cn), (d_p, cd) = pair
        pairs.append((n_p.set_ring(ring) * int(cd), d_p.set_ring(ring) * int(cn)))
    return ring, pairs


def _ring_pair(num: sp.Expr, den: sp.Expr) -> tuple[PolyElement, PolyElement]:
    ring, pairs = _ring_of([num, den])
    (n1, d1), (n2, d2) = pairs
    if d1 == ring.one and d2 == ring.one:
        return n1, n2
    n_e, d_e = sp.fraction(sp.cancel(num / den))
    ring, ((n1, _), (n2, _)) = _ring_of([n_e, d_e])
    return n1, n2


def _cleared(ring: PolyRing, rows: list[list[tuple[PolyElement, PolyElement]]]) -> list[list[PolyElement]]:
    """Multiply each row by the lcm of its denominators (a solution is unchanged)."""
    out = []
    for row in rows:
        dens = [d for n_, d in row if n_ and d != ring.one]
        if ring.domain == ZZ:
            scale = reduce(lambda a, b: a.lcm(b), dens, ring.one)
        else:  # any common multiple clears the row
            scale = reduce(lambda a, b: a * b, {d: None for d in dens}, ring.one)
        out.append([n_ * exquo(scale, d) if n_ else ring.zero for n_, d in row] + [scale])
    return out


def _impedance_rows(lin: LinearModel) -> dict[int, dict[int, sp.Expr]]:
    rows: dict[int, dict[int, sp.Expr]] = {}
    for X, w in ((lin.M, s**2), (lin.C, s), (lin.K, sp.Integer(1))):
        for (i, j), v in X.todok().items():
            rows.setdefault(i, {})[j] = rows.get(i, {}).get(j, sp.Integer(0)) + v * w
    return rows


def _bordered(lin: LinearModel, input: str, y: Output):  # noqa: A002, ANN202
    """Ring, entries of [[Z, b], [c, -d]] (rows cleared) and the output row's scale."""
    k, n = lin.input_index(input), lin.n
    Z = _impedance_rows(lin)
    b = lin.input_matrix()[:, k]
    c = [y.cq[j] + y.cv[j] * s + y.ca[j] * s**2 for j in range(n)]
    d = y.d0[k] + y.d1[k] * s
    for w, v in lin.rates:  # a velocity input v drives its node's position w = v/s
        if v == lin.inputs[k] and w in lin.inputs:
            kw = lin.inputs.index(w)
            d += (y.d0[kw] + y.d1[kw] * s) / s
    cells = [(i, j, e) for i in range(n) for j, e in Z.get(i, {}).items()]
    cells += [(i, n, b[i]) for i in range(n)] + [(n, j, c[j]) for j in range(n)] + [(n, n, -d)]
    cells = [(i, j, e) for i, j, e in cells if e != 0]
    ring, pairs = _ring_of([e for _, _, e in cells] or [sp.Integer(0)])
    full = [[(ring.zero, ring.one)] * (n + 1) for _ in range(n + 1)]
    for (i, j, _), pair in zip(cells, pairs, strict=False):
        full[i][j] = pair
    rows = _cleared(ring, full)
    return ring, {i: {j: x for j, x in enumerate(r[:-1]) if x} for i, r in enumerate(rows)}, rows[n][-1]


def _eliminate(rows: dict, n: int, lanes: list, border: int | None, system: str, on_pivot=None) -> dict:  # noqa: ANN001
    pattern = {(i, j) for i, r in rows.items() for j in r}
    keep = frozenset() if border is None else frozenset({border})
    try:
        return bareiss(rows, min_degree_order(n, pattern, keep), lanes, border, on_pivot=on_pivot)
    except Singular:
        msg = (f"Z(s) = M s^2 + C s + K of '{system}' is singular (its determinant is 0), so there is "
               "no transfer function: is some part of it held by nothing?")
        raise ModelError(msg) from None


def _product(items: list[PolyElement], one: PolyElement) -> PolyElement:
    items = sorted((f for f in items if f != one), key=len)
    out = items[0] if items else one
    for f in items[1:]:
        out = out * f
    return out


def _normalize(num: PolyElement, den: PolyElement) -> tuple[PolyElement, PolyElement]:
    """Remove the integer content; give the leading coefficient in s a positive sign."""
    ring = den.ring
    if not num:
        return ring.zero, ring.one
    if ring.domain == ZZ:
        g = math.gcd(int(num.content()), int(den.content()))
        if g > 1:
            num, den = num.quo_ground(g), den.quo_ground(g)
    top = _sdeg(den)
    lead = {m: c for m, c in den.items() if m[0] == top}
    negative = (to_expr(ring.from_dict(lead)).could_extract_minus_sign() if len(lead) <= 64
                else ring.domain.is_negative(den.LC))
    return (-num, -den) if negative else (num, den)


def _reduced(lanes: list, nums: list[tuple], dens: list[tuple]) -> tuple[PolyElement, PolyElement]:
    """Expand num = prod(nums), den = prod(dens) (pairs of poly and shadow), cancelling common factors.

    A trivial gcd of the shadows certifies coprimality; otherwise the gcd is
    taken with each denominator factor whose shadow shares a factor with the
    numerator's.
    """
    poly, sh = lanes
    one = poly.one
    num = _product([f for f, _ in nums], one)
    den = _product([f for f, _ in dens], one)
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
            num, den, f = exquo(num, g), exquo(den, g), exquo(f, g)
            snum, sden, g_f = sh.exquo(snum, g_g), sh.exquo(sden, g_g), sh.exquo(g_f, g_g)
    if sh.gcd_degree(snum, sden) > 0:  # not expected: a factor shared in another way
        num, den = num.cancel(den)
    return _normalize(num, den)


def transfer(lin: LinearModel, input: str, output_spec: str | Output) -> TransferFunction:  # noqa: A002
    r"""Return the transfer function from ``input`` to an output, as a reduced rational function of s.

    Parameters
    ----------
    lin : LinearModel
        The linear model.
    input : str
        The input's name (a force, a torque, a prescribed position or velocity).
    output_spec : str or Output
        See :func:`eomgen.linear.output` (``"x"``, ``"velocity(x)"``, ``"force(k)"``, ...).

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
    """
    y = output(lin, output_spec) if isinstance(output_spec, str) else output_spec
    ring, rows, scale_y = _bordered(lin, input, y)
    n = lin.n
    if ring.domain == EX:
        return _transfer_ex(ring, rows, scale_y, n, input, y, lin.system_name)
    sh = ShadowLane(ring.ngens)
    lanes = [PolyLane(ring), sh]
    rows2 = {i: {j: (x, sh.image(x)) for j, x in r.items()} for i, r in rows.items()}
    res = _eliminate(rows2, n, lanes, n, lin.system_name)
    if res["border"] is None:
        num, den = ring.zero, ring.one
    else:
        lau, (r_poly, r_sh) = res["border"]
        expo: dict[int, int] = dict(lau)
        for j, e in res["det"].items():
            expo[j] = expo.get(j, 0) - e
        fs = res["factors"]
        nums = [(-r_poly, sh.neg(r_sh))] + [fs[j] for j, e in expo.items() for _ in range(max(e, 0))]
        dens = [(scale_y, sh.image(scale_y))] + [fs[j] for j, e in expo.items() for _ in range(max(-e, 0))]
        num, den = _reduced(lanes, nums, dens)
    return TransferFunction(num, den, input, y.label, lin.system_name, y.quantity)


def _transfer_ex(ring: PolyRing, rows: dict, scale_y: PolyElement, n: int, input: str,  # noqa: A002
                 y: Output, system: str) -> TransferFunction:
    """Coefficients outside the rationals (floats, algebraic numbers): expressions and cancel."""
    lane = PolyLane(ring)
    res = _eliminate({i: {j: (x,) for j, x in r.items()} for i, r in rows.items()}, n, [lane], n, system)
    if res["border"] is None:
        return TransferFunction(sp.Integer(0), sp.Integer(1), input, y.label, system, y.quantity)
    lau, (r_poly,) = res["border"]
    e = -to_expr(r_poly) / to_expr(scale_y)
    for j, k in lau.items():
        e *= to_expr(res["factors"][j][0]) ** k
    for j, k in res["det"].items():
        e /= to_expr(res["factors"][j][0]) ** k
    num, den = sp.fraction(sp.cancel(e))
    lead = sp.Poly(den, s).LC()
    if lead.could_extract_minus_sign():
        num, den = -num, -den
    return TransferFunction(sp.expand(num), sp.expand(den), input, y.label, system, y.quantity)


def nested_transfer(lin: LinearModel, input: str, output_spec: str | Output) -> NestedTransfer:  # noqa: A002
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
    y = output(lin, output_spec) if isinstance(output_spec, str) else output_spec
    ring, rows, scale_y = _bordered(lin, input, y)
    if ring.domain == EX:
        msg = "nested_transfer needs rational coefficients; bind numbers as Rationals"
        raise ModelError(msg)
    n = lin.n
    sh = ShadowLane(ring.ngens)
    taken = set(ring.symbols) | {sp.Symbol(str(x)) for x in ring.symbols}
    syms, defs = [], []

    def on_pivot(k: int, vals: tuple) -> tuple:
        name = f"Delta_{k}"
        while sp.Symbol(name) in taken:
            name += "'"
        syms.append(sp.Symbol(name))
        defs.append(vals[1])
        return vals[0], syms[-1]

    rows2 = {i: {j: (sh.image(x), _collect_s(x)) for j, x in r.items()} for i, r in rows.items()}
    res = _eliminate(rows2, n, [sh, ExprLane()], n, lin.system_name, on_pivot)
    if res["border"] is None:
        expr = sp.Integer(0)
    else:
        lau, (_, r_expr) = res["border"]
        expr = -r_expr / _collect_s(scale_y)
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
    Z = _impedance_rows(lin)
    cells = [(i, j, e) for i in range(n) for j, e in Z.get(i, {}).items() if e != 0]
    ring, pairs = _ring_of([e for _, _, e in cells] or [sp.Integer(1)])
    full = [[(ring.zero, ring.one)] * n for _ in range(n)]
    for (i, j, _), pair in zip(cells, pairs, strict=False):
        full[i][j] = pair
    cleared = _cleared(ring, full)
    exact = ring.domain == ZZ
    lanes = [PolyLane(ring)] + ([ShadowLane(ring.ngens)] if exact else [])
    rows = {i: {j: (x, lanes[1].image(x)) if exact else (x,) for j, x in enumerate(r[:-1]) if x}
            for i, r in enumerate(cleared)}
    try:
        res = bareiss(rows, min_degree_order(n, {(i, j) for i, r in rows.items() for j in r}), lanes)
    except Singular:
        return sp.Integer(0)
    fs = res["factors"]
    pos = _product([fs[j][0] for j, e in res["det"].items() for _ in range(max(e, 0))], ring.one)
    for j, e in res["det"].items():
        for _ in range(max(-e, 0)):
            pos = exquo(pos, fs[j][0]) if exact else pos.exquo(fs[j][0])
    det = pos * res["sign"]
    return _collect_s(det) if det else sp.Integer(0)
