r"""Documents of the linear forms: LinearModel, StateSpace and TransferFunction.

Matrices are shown whole when they fit on a line (a 1×1 matrix as its entry),
otherwise by their nonzero entries; a transfer function too wide for one line
is shown as :math:`N(s)/D(s)` with the two polynomials below it.

Examples
--------
>>> import eomgen as eg
>>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
...                         eg.Force("F", at="z")))
>>> H = eg.transfer(eg.linearize(eg.derive(car).eom), "F", "z")
>>> tf_rows(H)[0].lhs
z(s)/F(s)
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import sympy as sp

from eomgen.linear import LinearModel, StateSpace, TransferFunction
from eomgen.notation import coordinate, input_function, s, t
from eomgen.present.blocks import Block, Document, Equations, Paragraph, Ratio, Row, line, width
from eomgen.present.document import document, listed

__all__ = [
    "FEEDTHROUGH",
    "OUTPUT_MATRIX",
    "MatrixName",
    "column",
    "descending",
    "matrix_blocks",
    "nonzeros",
    "operator_symbol",
    "ratio_rows",
    "shortest_form",
    "signal",
    "tf_label",
    "tf_rows",
]

_MATRIX_WIDTH = 70

#: The names the documents give the state-space output and feedthrough matrices:
#: :math:`\mathbf{C}` is the damping matrix of :math:`M\ddot q + C\dot q + Kq`, so the
#: output equation reads :math:`y = \mathbf{C}_y x + \mathbf{D}_y u` (docs/engine.md).
OUTPUT_MATRIX, FEEDTHROUGH = "C_y", "D_y"


class MatrixName(sp.Symbol):
    r"""The name of a matrix in a displayed equation: bold in LaTeX (:math:`\mathbf{M}`).

    So the mass matrix :math:`\mathbf{M}` is not mistaken for a mass :math:`M`.
    """

    def _latex(self, printer: Any) -> str:
        base, _, sub = self.name.partition("_")
        bold = rf"\mathbf{{{printer._print(sp.Symbol(base))}}}"
        return bold + (rf"_{{{printer._print(sp.Symbol(sub))}}}" if sub else "")


def operator_symbol(name: str) -> sp.Symbol:
    r"""Return a matrix name that keeps its place in a product (noncommutative).

    Examples
    --------
    >>> from eomgen.notation import latex
    >>> latex(operator_symbol("M") * sp.Function("q", commutative=False)(t).diff(t, 2))
    '\\mathbf{M} \\ddot{q}'
    """
    return MatrixName(name, commutative=False)


def _vec(name: str) -> sp.Expr:
    return sp.Function(name, commutative=False)(t)


class _Ellipsis(sp.Symbol):
    r"""The elided middle of a long vector: :math:`\cdots` in LaTeX, ``...`` in text."""

    def _latex(self, printer: Any) -> str:
        return r"\cdots"

    def _sympystr(self, printer: Any) -> str:
        return "..."


#: A vector of more items than this is written with its first three and its last one
#: (:math:`[x_1\ x_2\ x_3 \cdots x_{200}]^T`); every item is listed elsewhere in the document.
_COLUMN_ITEMS = 10


def column(items: Iterable[sp.Basic]) -> sp.Basic:
    r"""Return a column vector written as a transposed row (a lone item as itself).

    A vector of more than 10 items shows its first three and its last, with
    :math:`\cdots` between them (a bmatrix holds at most 10 columns).

    Examples
    --------
    >>> column([sp.Symbol("a"), sp.Symbol("b")]), column([sp.Symbol("a")])
    (Matrix([[a, b]]).T, a)
    >>> from eomgen.present.text import text_math
    >>> text_math(column(sp.symbols("x1:21")))
    '[x1, x2, x3, ..., x20]^T'
    """
    items = list(items)
    if len(items) > _COLUMN_ITEMS:
        items = [*items[:3], _Ellipsis("cdots"), items[-1]]
    return items[0] if len(items) == 1 else sp.Transpose(sp.Matrix([items]))


#: A matrix with more rows than this is given by its nonzero entries even when it is
#: narrow (the input matrix B of a 100-mass chain: one nonzero in 200 rows).
_MATRIX_ROWS = 12


def _whole(X: sp.MatrixBase) -> bool:
    """Whether ``X`` is printed whole: few rows, and its columns fit on a line."""
    if X.rows > _MATRIX_ROWS or 3 * X.cols + 1 > _MATRIX_WIDTH:
        return False  # too tall, or too wide even with one-character entries
    return width(X) <= _MATRIX_WIDTH


def nonzeros(X: sp.MatrixBase) -> list[tuple[tuple[int, int], sp.Expr]]:
    """Return the nonzero entries of a dense or sparse matrix, row by row.

    Only the nonzeros are visited for a sparse matrix (:meth:`~sympy.matrices.MatrixBase.todok`).

    Examples
    --------
    >>> nonzeros(sp.ImmutableSparseMatrix(2, 3, {(1, 0): 4, (0, 2): 5}))
    [((0, 2), 5), ((1, 0), 4)]
    """
    return sorted(X.todok().items(), key=lambda item: item[0])


def matrix_blocks(matrices: Iterable[tuple[str, sp.MatrixBase]]) -> list[Block]:
    """Return ``label = X`` rows in one block; a 1×1 matrix is shown as its entry.

    A matrix too wide to print on a line, or with more than 12 rows, is given by
    its nonzero entries instead; dense and sparse matrices alike, only the
    nonzeros are visited.

    Examples
    --------
    >>> [len(b.rows) for b in matrix_blocks([("M", sp.eye(2)), ("C", sp.Matrix([[3]]))])]
    [2]
    """
    rows: list[Row] = []
    blocks: list[Block] = []
    for label, X in matrices:
        if not isinstance(X, sp.MatrixBase):
            X = sp.Matrix(X)
        if 0 in X.shape:
            continue  # no inputs: an empty B or D says nothing
        if X.shape == (1, 1):
            rows.append(Row(MatrixName(label), X[0, 0]))
        elif _whole(X):
            rows.append(Row(MatrixName(label), X))
        else:
            name = MatrixName(label)
            base = sp.IndexedBase(name)
            entries = tuple(Row(base[i + 1, j + 1], v) for (i, j), v in nonzeros(X))
            blocks += [
                Paragraph(line("The nonzero entries of ", name, " (the others are zero):")),
                Equations(entries),
            ]
    return ([Equations(tuple(rows))] if rows else []) + blocks


def _is_zero(X: sp.MatrixBase) -> bool:
    return not X.todok()


@document.register
def _(lin: LinearModel, *, units: str = "SI") -> Document:
    q, u = _vec("q"), _vec("u")
    lhs = (
        operator_symbol("M") * q.diff(t, 2),
        operator_symbol("C") * q.diff(t),
        operator_symbol("K") * q,
    )
    rhs = [
        (operator_symbol("B_0") * u, lin.B0),
        (operator_symbol("B_1") * u.diff(t), lin.B1),
        (operator_symbol("B_2") * u.diff(t, 2), lin.B2),
        (operator_symbol("f_0"), lin.f0),
    ]
    used = [(term, X) for term, X in rhs if not _is_zero(X)]
    rows = [
        Row(lhs, tuple(term for term, _ in used) or sp.Integer(0)),
        Row(sp.Symbol("q"), column(lin.q)),
    ]
    if lin.inputs:
        rows.append(Row(sp.Symbol("u"), column(lin.inputs)))
    blocks: list[Block] = [Paragraph(line("The linear model:")), Equations(tuple(rows))]
    if lin.operating_point is not None:
        blocks.append(Paragraph(line("It holds in deviations from the operating point:")))
        blocks.append(Equations(tuple(Row(k, v) for k, v in lin.operating_point.values)))
    mats = [("M", lin.M), ("C", lin.C), ("K", lin.K)]
    mats += [
        (label, X)
        for (_, X), label in zip(rhs, ("B_0", "B_1", "B_2", "f_0"), strict=True)
        if not _is_zero(X)
    ]
    blocks += matrix_blocks(mats)
    return Document(lin.system_name, tuple(blocks))


def signal(label: str) -> sp.Basic | str:
    """Return an input or output label as math when it is a name, else as text.

    Examples
    --------
    >>> signal("x"), signal("x2 - x1")
    (x(t), 'x2 - x1')
    """
    return coordinate(label) if label.isidentifier() else label


@document.register
def _(ss: StateSpace, *, units: str = "SI") -> Document:
    x, u, y = _vec("x"), _vec("u"), _vec("y")
    driven = bool(ss.inputs)  # a system without inputs has no B, D and u
    rows = [
        Row(
            x.diff(t),
            (operator_symbol("A") * x, operator_symbol("B") * u)
            if driven
            else operator_symbol("A") * x,
        ),
        Row(
            y,
            (operator_symbol(OUTPUT_MATRIX) * x, operator_symbol(FEEDTHROUGH) * u)
            if driven
            else operator_symbol(OUTPUT_MATRIX) * x,
        ),
        Row(sp.Symbol("x"), column(ss.states)),
    ]
    if driven:
        rows.append(Row(sp.Symbol("u"), column([input_function(n) for n in ss.inputs])))
    outs = listed(signal(o) for o in ss.outputs)
    blocks: list[Block] = [
        Paragraph(line(f"The state-space form ({ss.n_states} states):")),
        Equations(tuple(rows)),
        Paragraph(line("with the outputs ", *outs, ".")),  # type: ignore[arg-type]
    ]
    blocks += matrix_blocks((("A", ss.A), ("B", ss.B), (OUTPUT_MATRIX, ss.C), (FEEDTHROUGH, ss.D)))
    return Document(ss.system_name, tuple(blocks))


def tf_label(tf: TransferFunction) -> sp.Basic:
    r"""Return :math:`Y(s)/U(s)` for identifier names, else :math:`H(s)`.

    Examples
    --------
    >>> import eomgen as eg
    >>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
    ...                         eg.Force("F", at="z")))
    >>> lin = eg.linearize(eg.derive(car).eom)
    >>> tf_label(eg.transfer(lin, "F", "z")), tf_label(eg.transfer(lin, "F", "velocity(z)"))
    (z(s)/F(s), H(s))
    """
    if tf.output.isidentifier() and tf.input.isidentifier():
        return sp.Function(tf.output)(s) / sp.Function(tf.input)(s)
    return sp.Function("H")(s)


_S_LAST = sp.Symbol("s", commutative=False)  # prints like s, but after its coefficient


def descending(p: sp.Expr) -> tuple[sp.Expr, ...]:
    r"""Return the terms of a polynomial in s for display: highest power first, s last.

    The coefficients of a power of s are factored where that shortens them
    (:func:`shortest_form`): :math:`2R r_1 + 2R r_2` is shown as
    :math:`2R(r_1 + r_2)`; a sum with no common factor stays as it is.

    Examples
    --------
    >>> m, k, c = sp.symbols("m k c")
    >>> from eomgen.notation import latex
    >>> [latex(x) for x in descending(k + m * s**2 + s * (c + m))]
    ['m s^{2}', '\\left(c + m\\right) s', 'k']
    """
    groups: dict[int, list[tuple[sp.Expr, sp.Expr]]] = {}
    for term in sp.Add.make_args(p):
        groups.setdefault(sp.degree(term, s), []).append(term.as_independent(s, as_Add=False))
    out = []
    for degree in sorted(groups, reverse=True):
        pairs = groups[degree]
        if len(pairs) > 1 and len({power for _, power in pairs}) == 1:
            total = sp.Add(*(c for c, _ in pairs))
            short = shortest_form(total)
            if not isinstance(short, sp.Add):  # a common factor: one term, 2 R (r_1 + r_2)
                pairs = [(short, pairs[0][1])]
        for coeff, power in pairs:
            coeff = shortest_form(coeff)
            out.append(coeff * power.xreplace({s: _S_LAST}) if power != 1 else coeff)
    return tuple(out)


_FACTOR_OPS = 60  # sympy's factor on larger coefficients is left out (slow, rarely shorter)


def shortest_form(coeff: sp.Expr) -> sp.Expr:
    r"""Return ``coeff`` factored where that shortens it (:math:`2R(r_1 + r_2)`), else as it is.

    The common factors of a sum are pulled out (:func:`sympy.factor_terms`) and,
    for a small coefficient, the sum is factored (:func:`sympy.factor`); the
    shortest of the forms, by printed length, is kept. The value is unchanged.

    Examples
    --------
    >>> R, r1, r2, c, k = sp.symbols("R r1 r2 c k", positive=True)
    >>> shortest_form(2 * R * r1 + 2 * R * r2)
    2*R*(r1 + r2)
    >>> shortest_form(c + k), shortest_form(-c - k)
    (c + k, -c - k)
    """
    if not isinstance(coeff, sp.Expr) or not coeff.free_symbols or not coeff.has(sp.Add):
        return coeff
    forms = [coeff, sp.factor_terms(coeff)]
    if sp.count_ops(coeff) <= _FACTOR_OPS:
        forms.append(sp.factor(coeff))
    return min(forms, key=lambda f: len(str(f)))  # the first (as given) on a tie


def ratio_rows(label: sp.Basic, num: sp.Expr, den: sp.Expr) -> tuple[Row, ...]:
    """Return ``label = num/den`` in descending powers of s; a wide ratio as N(s)/D(s) below.

    Examples
    --------
    >>> m, k = sp.symbols("m k")
    >>> [r.lhs for r in ratio_rows(sp.Symbol("H"), sp.Integer(1), m * s**2 + k)]
    [H]
    """
    ratio = Ratio(descending(num), descending(den))
    if den == 1:
        return (Row(label, ratio.num),)
    if width(ratio) <= 60:
        return (Row(label, ratio),)
    N, D = sp.Function("N")(s), sp.Function("D")(s)
    return (Row(label, N / D), Row(N, ratio.num), Row(D, ratio.den))


def tf_rows(tf: TransferFunction) -> tuple[Row, ...]:
    """Return the rows that show ``tf`` (see :func:`ratio_rows`).

    Examples
    --------
    >>> import eomgen as eg
    >>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
    ...                         eg.Force("F", at="z")))
    >>> len(tf_rows(eg.transfer(eg.linearize(eg.derive(car).eom), "F", "z")))
    1
    """
    return ratio_rows(tf_label(tf), tf.num, tf.den)


@document.register
def _(tf: TransferFunction, *, units: str = "SI") -> Document:
    blocks: list[Block] = [
        Paragraph(line("From ", signal(tf.input), " to ", signal(tf.output), ":")),
        Equations(tf_rows(tf)),
    ]
    return Document(tf.system_name, tuple(blocks))
