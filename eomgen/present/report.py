r"""The full "derive" document and the transfer-function summary, assembled for the CLI.

:func:`report` is the one place that decides which engine functions a
derivation document calls: :func:`~eomgen.derive` once per method, then
:func:`~eomgen.linear.linearize` (about the zero-input equilibrium when the
equations are nonlinear), :func:`~eomgen.linear.characteristic_polynomial`,
:func:`~eomgen.linear.state_space` and :func:`~eomgen.linear.transfer` for
every input and output. What cannot be done (a nonlinear system without an
equilibrium, a polynomial too large to print) is recorded as a sentence.
The result is a frozen :class:`Report` that every format renders.

Examples
--------
>>> import eomgen as eg
>>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND)),
...                         eg.Damper("c", between=("z", eg.GROUND)), eg.Force("F", at="z")))
>>> r = report(car)
>>> r.agree, r.order, [str(e.tf.expr) for e in r.transfers]
(True, 2, ['1/(c*s + k + m*s**2)'])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import sympy as sp

from eomgen.derivation import EOM, Derivation, Step, derive, lagrange, newton
from eomgen.errors import EomgenError, NonlinearError
from eomgen.kinematics import Reduction, reduce
from eomgen.linear import (
    LinearModel,
    StateSpace,
    TransferFunction,
    characteristic_polynomial,
    equilibrium,
    linearize,
    state_space,
    transfer,
)
from eomgen.model import System
from eomgen.notation import coordinate, s
from eomgen.present.blocks import (
    Block,
    Document,
    Equations,
    Figure,
    Heading,
    Paragraph,
    Row,
    Text,
    line,
)
from eomgen.present.document import (
    coordinate_order,
    derivation_names,
    document,
    listed,
    method_title,
    step_blocks,
)
from eomgen.present.forms import MatrixName, descending, signal, tf_rows

__all__ = [
    "MAX_COORDINATES",
    "MAX_DRAWN",
    "MAX_TERMS",
    "Report",
    "TransferEntry",
    "io_pairs",
    "linear_model",
    "report",
    "too_large",
]

#: Polynomials with more terms than this are described, not printed.
MAX_TERMS = 200
#: Beyond this many coordinates the document has no drawings (schematic, free-body
#: diagrams): a drawing of more bodies is not legible on a page, and laying one out costs
#: more than the whole rest of the document (docs/cli.md, "Large models").
MAX_DRAWN = 12
#: Beyond this many coordinates the symbolic determinants are not formed at all: a coupled
#: model's expand to about 4^N terms (N = 5 is already over MAX_TERMS), so they would not be
#: printed anyway, and forming them costs minutes and gigabytes (a 100-mass chain: over 10 GB).
MAX_COORDINATES = 8

Method = Callable[[System | Reduction], Derivation]


def too_large(expr: sp.Expr, limit: int = MAX_TERMS) -> int:
    """Return the number of terms of ``expr`` expanded if it exceeds ``limit``, else 0.

    Examples
    --------
    >>> x, y = sp.symbols("x y")
    >>> too_large((x + y) ** 30, limit=20), too_large(x + y)
    (31, 0)
    """
    n = len(sp.Add.make_args(sp.expand(expr)))
    return n if n > limit else 0


@dataclass(frozen=True, slots=True)
class TransferEntry:
    """The transfer function from ``input`` to ``output``, or why it is not shown."""

    input: str
    output: str
    tf: TransferFunction | None
    note: str = ""


@dataclass(frozen=True, slots=True)
class Report:
    """Everything the "derive" document shows, computed once.

    ``agree`` is ``None`` for one method; ``linear_note`` says how the linear
    model was obtained (or why there is none); ``characteristic`` is
    :math:`\\det(Ms^2 + Cs + K)` unless it is too large (``None``, with a note).
    """

    system: System
    derivations: tuple[Derivation, ...]
    agree: bool | None
    linear: LinearModel | None
    linear_note: str
    order: int | None
    characteristic: sp.Expr | None
    characteristic_note: str
    state_space: StateSpace | None
    state_space_note: str
    transfers: tuple[TransferEntry, ...]

    @property
    def eom(self) -> EOM:
        """The equations of motion (of the first method)."""
        return self.derivations[0].eom

    def _repr_markdown_(self) -> str:
        from eomgen.present.markdown import to_markdown

        return to_markdown(self)


def linear_model(eom: EOM) -> tuple[LinearModel | None, str]:
    """Return the linear model of ``eom`` and a sentence on how it was obtained.

    A linear EOM is taken as it is (empty sentence); a nonlinear one is
    linearized about its equilibrium for zero inputs; ``None`` when that
    equilibrium does not exist or is not unique.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> lin, note = linear_model(eg.derive(s).eom)
    >>> lin.order, note
    (2, '')
    """
    try:
        return linearize(eom), ""
    except NonlinearError:
        pass
    try:
        point = equilibrium(eom)
        lin = linearize(eom, at=point)
    except EomgenError as err:
        return None, (
            f"The equations of motion are nonlinear and have no unique equilibrium "
            f"for zero inputs ({err}); no linear model is given."
        )
    return lin, (
        "The equations of motion are nonlinear. They are linearized about their "
        "equilibrium for zero (constant) inputs; the linear model, state space and "
        "transfer functions below are in deviations from it."
    )


def io_pairs(
    system: System, lin: LinearModel, ss: StateSpace | None
) -> tuple[list[str], list[str]]:
    """Return the default inputs (not velocity-driven positions) and outputs of a system.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)),
    ...                     eg.Force("F", at="x")))
    >>> io_pairs(s, eg.linearize(eg.derive(s).eom), None)
    (['F'], ['x'])
    """
    driven = {w for w, _ in lin.rates}
    inputs = (
        list(ss.inputs)
        if ss is not None
        else [u.func.__name__ for u in lin.inputs if u not in driven]
    )
    outputs = list(system.outputs) or list(lin.names)
    return inputs, outputs


def _entry(lin: LinearModel, u: str, y: str, limit: int) -> TransferEntry:
    try:
        tf = transfer(lin, u, y)
    except EomgenError as err:
        return TransferEntry(u, y, None, f"It cannot be formed: {err}.")
    for part, poly in (("numerator", tf.num_poly), ("denominator", tf.den_poly)):
        n = len(poly)  # terms of the expanded polynomial in s and the parameters
        if n > limit:
            return TransferEntry(u, y, None, f"Its {part} has {n} terms; it is too large to print.")
    return TransferEntry(u, y, tf)


def report(
    system: System,
    methods: Sequence[Method] = (newton, lagrange),
    *,
    limit: int = MAX_TERMS,
) -> Report:
    """Derive ``system`` with each method and assemble the whole document.

    Parameters
    ----------
    system : System
        The system.
    methods : sequence of callables
        Derivation methods, :func:`eomgen.newton` and/or :func:`eomgen.lagrange`.
    limit : int
        Polynomials with more terms than this are not printed.

    Returns
    -------
    Report

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> r = report(s, methods=[eg.lagrange])
    >>> r.agree is None, r.state_space.n_states
    (True, 2)
    """
    if not methods:
        msg = "report() needs at least one derivation method"
        raise ValueError(msg)
    reduction = reduce(system)  # once, shared by the methods
    derivations = tuple(derive(reduction, method=m) for m in methods)
    eom = derivations[0].eom
    agree = all(eom.equivalent(d.eom) for d in derivations[1:]) if len(derivations) > 1 else None
    lin, linear_note = linear_model(eom)
    order = char = ss = None
    char_note = ss_note = ""
    entries: list[TransferEntry] = []
    if lin is not None:
        order = lin.order
        big = lin.n > MAX_COORDINATES
        char = None if big else characteristic_polynomial(lin)
        n = 0 if char is None else too_large(char, limit)
        if big:
            char_note = (
                f"The characteristic polynomial of these {lin.n} coordinates is not formed "
                f"(beyond {MAX_COORDINATES} its expansion has thousands of terms)."
            )
        if n:
            char, char_note = (
                None,
                f"The characteristic polynomial has {n} terms; it is not printed.",
            )
        try:
            ss = state_space(lin, outputs=list(system.outputs) or None)
        except EomgenError as err:
            ss_note = f"No state-space form is given: {err}."
        inputs, outputs = io_pairs(system, lin, ss)
        entries = [
            TransferEntry(
                u, y, None, f"It is not formed for {lin.n} coordinates; too large to print."
            )
            if big
            else _entry(lin, u, y, limit)
            for u in inputs
            for y in outputs
        ]
    return Report(
        system,
        derivations,
        agree,
        lin,
        linear_note,
        order,
        char,
        char_note,
        ss,
        ss_note,
        tuple(entries),
    )


def _kinematic(step: Step) -> bool:
    return step.kind == "kinematics"


def _method_blocks(
    d: Derivation, names: dict[str, sp.Basic], skip_kinematics: bool, drawn: bool
) -> list[Block]:
    blocks: list[Block] = [Heading(1, line(f"Derivation by {method_title(d)}"))]
    order = coordinate_order(d)
    for st in d.steps:
        if not (skip_kinematics and _kinematic(st)):
            more = step_blocks(st, names, order)
            if drawn and st.kind == "fbd" and st.body:
                more.insert(1, Figure(d, st.body))  # the diagram next to its equations
            blocks += more
    return blocks


def _agreement(r: Report) -> str:
    labels = " and ".join(d.method for d in r.derivations)
    if r.agree:
        return f"The {labels} derivations agree."
    return f"The {labels} derivations do NOT agree; this is a bug in eomgen, please report it."


def _linear_blocks(r: Report, units: str) -> list[Block]:
    M, C, K = (MatrixName(n) for n in "MCK")
    blocks: list[Block] = [Heading(1, line("Linear model"))]
    if r.linear_note:
        blocks.append(Paragraph(line(r.linear_note)))
    if r.linear is None:
        return blocks
    blocks += document(r.linear, units=units).blocks
    end = ":" if r.characteristic is not None else "."
    blocks.append(
        Paragraph(
            line(
                f"The system is of order {r.order}, the degree in ",
                s,
                " of its characteristic polynomial, the determinant of ",
                (M * s**2, C * s, K),
                " (up to a constant factor)",
                end,
            )
        )
    )
    if r.characteristic is not None:
        blocks.append(Equations((Row(sp.Function("Delta")(s), descending(r.characteristic)),)))
    elif r.characteristic_note:
        blocks.append(Paragraph(line(r.characteristic_note)))
    blocks.append(Heading(1, line("State space")))
    if r.state_space is None:
        blocks.append(Paragraph(line(r.state_space_note)))
    else:
        blocks += document(r.state_space, units=units).blocks
    blocks.append(Heading(1, line("Transfer functions")))
    if not r.transfers:
        blocks.append(Paragraph(line("The system has no inputs.")))
    for e in r.transfers:
        intro = line("From ", signal(e.input), " to ", signal(e.output), ":" if e.tf else ". ")
        if e.tf is None:
            blocks.append(Paragraph((*intro, Text(e.note))))
        else:
            blocks += [
                Paragraph(intro),
                Equations(tf_rows(e.tf)),
                Paragraph(line(f"The input–output equation is of order {e.tf.order}.")),
            ]
    return blocks


@document.register
def _(r: Report, *, units: str = "SI") -> Document:
    sysdoc = document(r.system, units=units)
    blocks: list[Block] = list(sysdoc.blocks)
    n = len(r.system.coordinates)
    drawn = n <= MAX_DRAWN
    blocks.insert(  # the schematic, under the system's heading
        1,
        Figure(r.system)
        if drawn
        else Paragraph(
            line(
                f"The system has {n} coordinates: beyond {MAX_DRAWN} the schematic and the "
                "free-body diagrams are not drawn (every equation is still written out)."
            )
        ),
    )
    first = r.derivations[0]
    names = derivation_names(first)
    kin = [st for st in first.steps if _kinematic(st)]
    if kin:
        blocks.append(Heading(1, line("Kinematics")))
        order = coordinate_order(first)
        for st in kin:
            blocks += step_blocks(st, names, order)
    for d in r.derivations:
        blocks += _method_blocks(d, derivation_names(d), skip_kinematics=bool(kin), drawn=drawn)
    blocks.append(Heading(1, line("Result")))
    text = "" if r.agree is None else _agreement(r) + " "
    kind = "linear" if r.eom.is_linear else "nonlinear"
    q = listed(coordinate(n) for n in r.eom.names)
    blocks.append(
        Paragraph(line(f"{text}In terms of ", *q, f", the equations of motion ({kind}) are"))
    )
    blocks += document(r.eom, units=units).blocks
    blocks += _linear_blocks(r, units)
    return Document(r.system.name, tuple(blocks), sysdoc.subtitle)
