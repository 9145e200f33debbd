"""The symbolic model a study evaluates: parameters, declared values, and compiled pieces.

:func:`prepare` takes what a user has — a :class:`~eomgen.model.System`, a
:class:`~eomgen.linear.LinearModel` or a symbolic
:class:`~eomgen.linear.TransferFunction` — and returns a :class:`StudyModel`:
its parameters by name, their declared values and units, the default input and
output (chosen as ``eomgen analyze`` chooses them), and the sympy pieces every
kernel is compiled from (state matrix, transfer function coefficients, state
space of an input–output pair), each built once.

Examples
--------
>>> import eomgen as eg
>>> m = prepare(eg.problem("4.9"))
>>> list(m.symbols), m.input, m.output, m.declared["k"]
(['c', 'k', 'm'], 'F', 'z', 50000.0)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from eomgen.errors import ModelError, UnboundParameterError
from eomgen.linear import (
    LinearModel,
    TransferFunction,
    characteristic_polynomial,
    linearize,
    state_space,
    transfer,
)
from eomgen.model import System
from eomgen.model.roles import gain_unit, input_role
from eomgen.notation import s
from eomgen.study.compiled import Compiled

__all__ = ["Pair", "StudyModel", "prepare"]

#: Transfer functions up to this order are evaluated from their coefficients (closed
#: forms in the parameters); higher orders from the state space (batched eigenvectors).
CLOSED_FORM_ORDER = 4


@dataclass(frozen=True, eq=False)
class Pair:
    """One input–output pair, compiled: coefficients (order ≤ 4) or a state space.

    ``route`` is ``"tf"`` (``num``, ``den``: coefficients in s, highest first,
    compiled in the model's parameters) or ``"ss"`` (``A``, ``B``, ``C``, ``D``
    entries of the pair's state space; ``n`` states).
    """

    input: str
    output: str
    unit: str
    route: str
    num: Compiled | None = None
    den: Compiled | None = None
    A: Compiled | None = None
    BCD: Compiled | None = None
    n: int = 0


@dataclass(frozen=True, eq=False)
class StudyModel:
    """A model ready for studies (see :func:`prepare`)."""

    title: str
    system: System | None
    lin: LinearModel | None
    tf: TransferFunction | None
    input: str | None
    output: str | None
    symbols: Mapping[str, sp.Symbol]
    declared: Mapping[str, float]
    units: Mapping[str, str]
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False)

    @property
    def args(self) -> tuple[sp.Symbol, ...]:
        """Every parameter's symbol, in name order (the arguments of compiled pieces)."""
        return tuple(self.symbols.values())

    def fixed(self, names: tuple[str, ...], values: Mapping[str, Any] | None) -> dict[str, float]:
        """Values of the parameters not in ``names``: ``values``, else declared; all must be known."""
        for key in list(values or {}) + list(names):
            if key not in self.symbols:
                msg = f"{self.title}: no parameter {key!r} (parameters: {', '.join(self.symbols) or 'none'})"
                raise ModelError(msg)
        given = dict(self.declared)
        if values:
            given |= _si_values(self, values)
        out = {k: given[k] for k in self.symbols if k not in names and k in given}
        missing = [k for k in self.symbols if k not in names and k not in out]
        if missing:
            msg = f"{self.title}: no value for {', '.join(missing)} (sweep it or give values=)"
            raise UnboundParameterError(msg)
        return out

    def piece(self, key: Any, build: Any) -> Any:
        """Build a compiled piece once per model."""
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    def system_matrix(self) -> tuple[Compiled, int]:
        """The state matrix whose eigenvalues are the system's poles (compiled, and its size)."""

        def build() -> tuple[Compiled, int]:
            if self.lin is not None:
                A = state_space(self.lin).A
            else:
                den = self._coeffs(self.tf.den)  # type: ignore[union-attr]
                n = len(den) - 1
                A = sp.zeros(n, n)
                for j in range(n):
                    A[0, j] = -den[j + 1] / den[0]
                for i in range(1, n):
                    A[i, i - 1] = 1
            return Compiled(_entries(A), self.args), A.shape[0]

        return self.piece("A", build)

    def characteristic(self) -> list[sp.Expr]:
        """Coefficients (highest power first) of the characteristic polynomial."""

        def build() -> list[sp.Expr]:
            p = characteristic_polynomial(self.lin) if self.lin is not None else self.tf.den  # type: ignore[union-attr]
            return self._coeffs(p)

        return self.piece("char", build)

    def pair(self, output: str | None = None) -> Pair:
        """The pair from the model's input to ``output`` (default: the model's output)."""
        y = output or self.output
        return self.piece(("pair", y), lambda: self._pair(y))

    def _pair(self, y: str | None) -> Pair:
        if self.tf is not None:
            if y not in (None, self.tf.output):
                msg = f"{self.title}: a transfer function has one output ({self.tf.output}), not {y!r}"
                raise ModelError(msg)
            return self._tf_pair(self.tf)
        if self.input is None or y is None:
            msg = f"{self.title}: this metric needs an input and an output; the system has no input"
            raise ModelError(msg)
        lin = self.lin
        assert lin is not None
        if lin.order <= CLOSED_FORM_ORDER:
            return self._tf_pair(transfer(lin, self.input, y))
        ss = state_space(lin, outputs=[y], inputs=[self.input])
        unit = self._unit(_quantity_of(lin, y), self.input)
        bcd = list(ss.B[:, 0]) + list(ss.C[0, :]) + [ss.D[0, 0]]
        return Pair(
            self.input,
            ss.outputs[0],
            unit,
            "ss",
            A=Compiled(_entries(ss.A), self.args),
            BCD=Compiled(bcd, self.args),
            n=ss.n_states,
        )

    def transfer(self, pair: Pair) -> TransferFunction | None:
        """The symbolic transfer function of ``pair``, when it is evaluated from coefficients.

        ``pair`` is one this model made (:meth:`pair`): its ``output`` is the output's
        label, which is not re-read as an output specification.
        """
        return self._cache.get(("tf", pair.output)) if pair.route == "tf" else None

    def _tf_pair(self, H: TransferFunction) -> Pair:
        self._cache["tf", H.output] = H
        unit = self._unit(H.quantity, H.input)
        num, den = self._coeffs(H.num), self._coeffs(H.den)
        return Pair(
            H.input,
            H.output,
            unit,
            "tf",
            num=Compiled(num, self.args),
            den=Compiled(den, self.args),
            n=len(den) - 1,
        )

    def _unit(self, quantity: str, input: str) -> str:
        from eomgen.numeric import unit_of_quantity

        out = unit_of_quantity(quantity)
        return gain_unit(out, input_role(self.system, input)) if self.system is not None else out

    @staticmethod
    def _coeffs(p: sp.Expr) -> list[sp.Expr]:
        return sp.Poly(sp.expand(p), s).all_coeffs()


def _entries(X: sp.MatrixBase) -> list[sp.Expr]:
    """The entries of a matrix, row by row."""
    return [X[i, j] for i in range(X.rows) for j in range(X.cols)]


def _quantity_of(lin: LinearModel, y: str) -> str:
    from eomgen.linear import output

    return output(lin, y).quantity


def _si_values(model: StudyModel, values: Mapping[str, Any]) -> dict[str, float]:
    if model.system is None:
        return {k: float(v) for k, v in values.items()}
    from eomgen.numeric import parameter_values

    got = parameter_values(model.system, dict(values))
    return {str(k): v for k, v in got.items() if str(k) in values}


#: The last models prepared, by identity (the model is kept, so its id is not reused):
#: repeated studies of one system derive it once.
_RECENT: dict[tuple[int, str | None, str | None], tuple[Any, StudyModel]] = {}
_RECENT_SIZE = 8


def prepare(
    model: System | LinearModel | TransferFunction | StudyModel,
    *,
    input: str | None = None,
    output: str | None = None,
) -> StudyModel:
    """Return ``model`` ready for studies: parameters, declared values, default input and output.

    Parameters
    ----------
    model : System, LinearModel, TransferFunction or StudyModel
        A declared or loaded system (derived by Lagrange and linearized; a
        nonlinear system needs its ``LinearModel`` about an operating point),
        its linear model, or one symbolic transfer function.
    input, output : str, optional
        The pair the input–output metrics use. Defaults as ``eomgen analyze``:
        the first input, and the system's first declared output (else its first
        coordinate).

    Returns
    -------
    StudyModel

    Examples
    --------
    >>> import eomgen as eg
    >>> m = prepare(eg.problem("4.18"), output="x2")
    >>> m.input, m.output, m.units["k1"]
    ('F', 'x2', 'N/m')
    """
    if isinstance(model, StudyModel):
        if input in (None, model.input) and output in (None, model.output):
            return model
        model = model.system or model.lin or model.tf  # type: ignore[assignment]
    key = (id(model), input, output)
    if key in _RECENT and _RECENT[key][0] is model:
        return _RECENT[key][1]
    prepared = _prepare(model, input, output)
    if len(_RECENT) >= _RECENT_SIZE:
        del _RECENT[next(iter(_RECENT))]
    _RECENT[key] = (model, prepared)
    return prepared


def _prepare(model: Any, input: str | None, output: str | None) -> StudyModel:
    system = model if isinstance(model, System) else None
    declared: dict[str, float] = {}
    units: dict[str, str] = {}
    if isinstance(model, TransferFunction):
        if input not in (None, model.input) or output not in (None, model.output):
            msg = f"the transfer function is {model.output}/{model.input}; it has no other pair"
            raise ModelError(msg)
        ring_syms = model.den_poly.ring.symbols[1:]
        return StudyModel(
            f"transfer function {model.output}/{model.input}",
            None,
            None,
            model,
            model.input,
            model.output,
            {str(x): x for x in sorted(ring_syms, key=str)},
            {},
            {},
        )
    if system is not None:
        from eomgen.derivation import derive

        eom = derive(system).eom
        if not eom.is_linear:
            msg = (
                f"{system.name}: the equations of motion are nonlinear; sweep its linear model "
                "about an operating point (eg.linearize(eom, eg.equilibrium(eom, ...)))"
            )
            raise ModelError(msg)
        lin = linearize(eom)
        declared = {p.name: float(p.value) for p in system.parameters if p.value is not None}
        units = {p.name: p.unit for p in system.parameters if p.unit}
        title = system.name
    elif isinstance(model, LinearModel):
        lin = model
        title = model.system_name or "linear model"
    else:
        msg = (
            f"cannot study a {type(model).__name__}: give a System, LinearModel or TransferFunction"
        )
        raise ModelError(msg)
    driving = [u.func.__name__ for u in lin.inputs if u not in {w for w, _ in lin.rates}]
    if input is not None:
        lin.input_index(input)  # names the inputs when unknown
    outs = list(system.outputs) if system is not None else []
    if system is not None:
        branches = {b.name for b in system.branches}
        outs = [f"force({o})" if o in branches else o for o in outs]
    syms: set[sp.Symbol] = set()
    for X in (lin.M, lin.C, lin.K, lin.B0, lin.B1, lin.B2):
        syms |= X.free_symbols
    syms -= {s}
    syms = {x for x in syms if isinstance(x, sp.Symbol)}
    return StudyModel(
        title,
        system,
        lin,
        None,
        input or (driving[0] if driving else None),
        output or (outs[0] if outs else lin.names[0]),
        {str(x): x for x in sorted(syms, key=str)},
        {k: v for k, v in declared.items() if k in {str(x) for x in syms}},
        units,
    )
