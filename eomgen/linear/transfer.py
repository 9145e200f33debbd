r"""Symbolic transfer functions, computed fraction-free.

:math:`H(s) = c(s)\,Z(s)^{-1} b(s) + d(s)` with :math:`Z = Ms^2 + Cs + K`.
Each row of :math:`[Z \mid b]` is cleared of denominators, the system is
solved fraction-free over the polynomial ring of :math:`s` and the
parameters (:meth:`DomainMatrix.solve_den`, whose denominator is
:math:`\det Z`), and only the final ratio is reduced by a gcd in that ring.
No blanket ``simplify`` is used.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.polys.matrices import DomainMatrix

from eomgen.errors import ModelError
from eomgen.linear.mck import LinearModel
from eomgen.linear.outputs import Output, output
from eomgen.notation import latex, s

__all__ = ["TransferFunction", "characteristic_polynomial", "transfer"]


@dataclass(frozen=True, slots=True)
class TransferFunction:
    r"""A single-input single-output transfer function :math:`H(s) = N(s)/D(s)`, reduced.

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
    """

    num: sp.Expr
    den: sp.Expr
    input: str
    output: str
    system_name: str = ""
    quantity: str = ""

    @property
    def expr(self) -> sp.Expr:
        """The ratio as one sympy expression."""
        return self.num / self.den

    @property
    def order(self) -> int:
        """The degree of the denominator: the order of the input–output equation."""
        return int(sp.Poly(self.den, s).degree())

    @property
    def relative_degree(self) -> int:
        """Degree of the denominator minus that of the numerator."""
        return self.order - int(sp.Poly(self.num, s).degree()) if self.num != 0 else self.order

    def dc_gain(self) -> sp.Expr:
        """Return :math:`H(0)` (``zoo`` when the system integrates)."""
        d0 = self.den.subs(s, 0)
        n0 = self.num.subs(s, 0)
        if d0 == 0:
            return sp.zoo if n0 != 0 else sp.limit(self.expr, s, 0)
        return sp.cancel(n0 / d0)

    def poles(self) -> list[sp.Expr]:
        """Return the roots of the denominator, with multiplicity (symbolic when solvable)."""
        return _roots(self.den, "poles", self)

    def zeros(self) -> list[sp.Expr]:
        """Return the roots of the numerator, with multiplicity."""
        if self.num.free_symbols.isdisjoint({s}):
            return []
        return _roots(self.num, "zeros", self)

    def characteristic_polynomial(self) -> sp.Expr:
        """Return the denominator (the characteristic polynomial of this input–output pair)."""
        return self.den

    def subs(self, values: dict) -> TransferFunction:  # type: ignore[type-arg]
        """Return the transfer function with parameters substituted, reduced again."""
        num, den = sp.fraction(sp.cancel(self.num.xreplace(values) / self.den.xreplace(values)))
        return TransferFunction(_collect_s(num), _collect_s(den), self.input, self.output,
                                self.system_name, self.quantity)

    def _repr_latex_(self) -> str:
        label = sp.Function("H")(s)
        return f"$${latex(label)} = {latex(self.expr)}$$"


def _collect_s(p: sp.Expr) -> sp.Expr:
    """Write a polynomial in s as sum of (factored coefficient) * s**k, highest power first."""
    if p.is_number:
        return p
    poly = sp.Poly(p, s)
    terms = [(sp.factor(c) if len(sp.Add.make_args(c)) <= 6 else c) * s**k for (k,), c in poly.terms()]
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


def _cleared_rows(rows: list[list[sp.Expr]]) -> list[list[sp.Expr]]:
    """Multiply each row by the lcm of its denominators (the solution is unchanged)."""
    out = []
    for row in rows:
        tog = [sp.together(x) for x in row]
        dens = [sp.denom(x) for x in tog if x != 0]
        scale = sp.lcm(dens) if dens else sp.Integer(1)
        out.append([sp.cancel(x * scale) if scale != 1 else x for x in tog])
    return out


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
    Z = lin.impedance()
    rows = _cleared_rows([list(Z.row(i)) for i in range(lin.n)])
    dm = DomainMatrix.from_list_sympy(lin.n, lin.n, rows)
    return _collect_s(dm.det() if not hasattr(dm.det(), "as_expr") else dm.det().as_expr())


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
    k = lin.input_index(input)
    n = lin.n
    Z = lin.impedance()
    b = lin.input_matrix()[:, k]
    rows = [[*r, sp.Integer(0)] for r in _cleared_rows([[*Z.row(i), b[i]] for i in range(n)])]
    # output: c(s) x + d(s) u, cleared of denominators as well
    c = [y.cq[j] + y.cv[j] * s + y.ca[j] * s**2 for j in range(n)]
    d = y.d0[k] + y.d1[k] * s
    for w, v in lin.rates:  # a velocity input v drives its node's position w = v/s
        if v == lin.inputs[k] and w in lin.inputs:
            kw = lin.inputs.index(w)
            d += (y.d0[kw] + y.d1[kw] * s) / s
    (crow,) = _cleared_rows([[*c, d, sp.Integer(1)]])
    scale_y = crow[-1]  # y = (c' x + d' u) / scale_y
    dm = DomainMatrix.from_list_sympy(n + 1, n + 2, [*rows, crow])
    A, B = dm[:n, :n], dm[:n, n : n + 1]
    xnum, xden = A.solve_den(B)
    cvec = dm[n : n + 1, :n]
    dval = dm[n, n].element
    sy = dm[n, n + 1].element
    ring = dm.domain
    num = (cvec * xnum)[0, 0].element + dval * xden
    den = xden * sy
    if hasattr(num, "cancel") and ring.is_PolynomialRing:
        num, den = num.cancel(den)
        num_e, den_e = ring.to_sympy(num), ring.to_sympy(den)
    else:
        num_e, den_e = sp.fraction(sp.cancel(ring.to_sympy(num) / ring.to_sympy(den)))
    del scale_y
    num_e, den_e = _normalize(num_e, den_e)
    label_in = input
    return TransferFunction(num_e, den_e, label_in, y.label, lin.system_name, y.quantity)


def _normalize(num: sp.Expr, den: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Give the denominator's leading coefficient a positive sign; collect on s."""
    if num == 0:
        return sp.Integer(0), sp.Integer(1)
    lead = sp.Poly(den, s).LC()
    if lead.could_extract_minus_sign():
        num, den = -num, -den
    return _collect_s(sp.expand(num)), _collect_s(sp.expand(den))
