r"""Closed-form time responses of transfer functions, and the Laplace-transform route to them.

* :func:`step_closed_form`: the step response of a first- or second-order :math:`H(s)` in
  the underdamped, critically damped or overdamped form, chosen from the sign of
  :math:`a_1^2 - 4a_0a_2` (:math:`c^2-4mk`) when decidable, else all three with their conditions (4.9(a)).
* :func:`laplace_solution`: :math:`Y(s) = H(s)U(s)`, partial fractions, the inverse transform term by term, the result (4.9(e)).
* :func:`first_order_response`: spin-up under a constant input, decay after :math:`t_1` (4.10).
* :func:`modal_terms`: a bound transfer function's response as modal terms :math:`r\,t^j e^{pt}/j!`.

All hold for :math:`t \ge 0` from rest.

Examples
--------
>>> J, b, tau = sp.symbols("J b tau", positive=True)
>>> step_closed_form(TransferFunction(sp.Integer(1), J * s + b, "tau", "omega"), tau).y
tau/b - tau*exp(-b*t/J)/b
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol, TypeAlias, cast

import numpy as np
import numpy.typing as npt
import sympy as sp

from eomgen.derivation import Step
from eomgen.errors import ModelError
from eomgen.linear.transfer import TransferFunction
from eomgen.notation import s, t

__all__ = [
    "Case",
    "ClosedForm",
    "LaplaceSolution",
    "ModalResponse",
    "ModalTerm",
    "first_order_response",
    "laplace_solution",
    "modal_terms",
    "step_closed_form",
]

_T = sp.Symbol("t", positive=True)  # a real time for the algebra; results are in eomgen's t


@dataclass(frozen=True, slots=True)
class Case:
    """One form of a response: label, condition, y(t), and ``compact``: y in the names of ``definitions``.

    The names: ``omega_n``, ``zeta``, ``sigma``, ``omega_d``, the roots ``s_1``, ``s_2``, the time constant ``T``."""

    label: str
    condition: sp.Basic
    y: sp.Expr
    compact: sp.Expr
    definitions: tuple[sp.Eq, ...] = ()


@dataclass(frozen=True, slots=True)
class ClosedForm:
    """A closed-form response: one :class:`Case`, or several with their conditions.

    Examples
    --------
    >>> m, c, k = sp.symbols("m c k", positive=True)
    >>> form = step_closed_form(TransferFunction(sp.Integer(1), m * s**2 + c * s + k, "F", "z"))
    >>> [(case.label, case.condition) for case in form.cases][0]
    ('underdamped', c**2 < 4*k*m)
    """

    cases: tuple[Case, ...]
    input: str = ""
    output: str = ""

    @property
    def y(self) -> sp.Expr:
        """The response, when a single case applies (else a ``ModelError`` naming the cases)."""
        if len(self.cases) != 1:
            msg = f"the response has several forms ({', '.join(c.label for c in self.cases)}); pick one with .case(label) or bind numbers"
            raise ModelError(msg)
        return self.cases[0].y

    def case(self, label: str) -> Case:
        """Return the case called ``label``."""
        if found := [c for c in self.cases if c.label == label]:
            return found[0]
        msg = f"no case '{label}' (cases: {', '.join(c.label for c in self.cases)})"
        raise ModelError(msg)


class BoundRatio(Protocol):
    """A bound transfer function (:func:`eomgen.numeric.bind`) as read here.

    ``num`` and ``den`` are its coefficients, highest power first.
    """

    @property
    def num(self) -> npt.ArrayLike: ...
    @property
    def den(self) -> npt.ArrayLike: ...
    @property
    def poles(self) -> npt.ArrayLike: ...


class BoundZPK(Protocol):
    """A bound transfer function's zeros, poles and gain (:func:`eomgen.numeric.bind`)."""

    @property
    def zeros(self) -> npt.ArrayLike: ...
    @property
    def poles(self) -> npt.ArrayLike: ...
    @property
    def gain(self) -> float: ...


#: What the closed forms accept: a symbolic transfer function, a bound one, or H(s) itself.
TransferLike: TypeAlias = "TransferFunction | BoundRatio | sp.Expr"
#: A number or a sympy expression (an amplitude, a time, an initial value).
Quantity: TypeAlias = "sp.Expr | float"


def _ratio(tf: TransferLike) -> tuple[sp.Expr, sp.Expr, str, str]:
    """Numerator, denominator (floats made exact), input and output labels of a transfer function."""
    if isinstance(tf, TransferFunction):
        num, den, u, y = tf.num, tf.den, tf.input, tf.output
    elif (
        hasattr(tf, "num") and hasattr(tf, "den") and hasattr(tf, "poles")
    ):  # a bound transfer function
        tf = cast(BoundRatio, tf)
        num, den = (
            sp.Add(
                *(
                    sp.nsimplify(float(a), rational=True) * s**k
                    for k, a in enumerate(reversed(list(p)))
                )
            )
            for p in (np.asarray(tf.num), np.asarray(tf.den))
        )
        u, y = getattr(tf, "input", "u"), getattr(tf, "output", "y")
    elif isinstance(tf, sp.Expr):
        (num, den), u, y = sp.fraction(sp.cancel(sp.together(tf))), "u", "y"
    else:
        msg = f"expected a transfer function or an expression in s, got {type(tf).__name__}"
        raise ModelError(msg)
    num, den = (sp.nsimplify(e, rational=True) if e.atoms(sp.Float) else e for e in (num, den))
    return sp.expand(num), sp.expand(den), u, y


def _tidy(e: sp.Expr) -> sp.Expr:
    return sp.factor(sp.cancel(e)) if e.free_symbols else sp.radsimp(sp.simplify(e))


def step_closed_form(tf: TransferLike, amplitude: Quantity = 1) -> ClosedForm:
    r"""Return the step response of a first- or second-order transfer function in closed form.

    Parameters
    ----------
    tf : TransferFunction, bound transfer function or sympy expression in s
        :math:`H(s) = (b_2 s^2 + b_1 s + b_0)/(a_2 s^2 + a_1 s + a_0)` or first order.
    amplitude : number or sympy expression, optional
        The step's height :math:`A` (a force in N, a torque in N·m, ...).

    Returns
    -------
    ClosedForm
        One :class:`Case` when the damping case is decidable (numbers, or a sign sympy
        can tell), else ``underdamped`` (:math:`a_1^2 < 4a_0a_2`), ``critically damped``
        and ``overdamped``, each with its condition. A first-order system gives
        :math:`y = A\,[H(0) + (b_1/a_1 - H(0))\,e^{-t/T}]`, :math:`T = a_1/a_0`.

    Raises
    ------
    ModelError
        For an order above two, an improper H, or a pole at s = 0 (use :func:`laplace_solution`).

    Examples
    --------
    >>> form = step_closed_form(1 / (500 * s**2 + 2000 * s + 50000))  # 4.9: m, c, k in SI
    >>> form.cases[0].label
    'underdamped'
    >>> sp.simplify(form.y - (1 - sp.exp(-2*t) * (sp.cos(4*sp.sqrt(6)*t) + sp.sin(4*sp.sqrt(6)*t) / (2*sp.sqrt(6)))) / 50000)
    0
    """
    num, den, u, y = _ratio(tf)
    A, D, N = sp.sympify(amplitude), sp.Poly(den, s), sp.Poly(num, s)
    order = D.degree()
    if order not in (1, 2) or N.degree() > order or D.eval(0) == 0:
        msg = (
            f"step_closed_form handles first- and second-order H(s) without a pole at s = 0 "
            f"(got denominator {den}); use laplace_solution or modal_terms"
        )
        raise ModelError(msg)
    direct = N.coeff_monomial(s**order) / D.LC()  # the part of H that passes straight through
    b = [*sp.Poly(sp.expand(num - direct * den), s).all_coeffs()[::-1], 0, 0]
    a = D.all_coeffs()[::-1]
    gain = _tidy(num.subs(s, 0) / a[0])  # H(0)
    if order == 1:
        T = sp.Symbol("T", positive=True)
        compact, defs = (
            A * gain + A * _tidy(direct - gain) * sp.exp(-t / T),
            (sp.Eq(T, _tidy(a[1] / a[0])),),
        )
        return ClosedForm(
            (Case("first order", sp.true, compact.subs(T, defs[0].rhs), compact, defs),), u, y
        )
    (a0, a1, a2), K = a, b[0] / a[0]
    P, Q = -K * a2, b[1] - K * a1  # H/s = gain/s + (P s + Q)/den, up to the direct part
    sig, wd = sp.symbols("sigma omega_d", positive=True)
    s1, s2 = sp.symbols("s_1 s_2")
    values = {sig: _tidy(a1 / (2 * a2)), wd: sp.sqrt(_tidy(4 * a0 * a2 - a1**2)) / (2 * a2)}
    values |= {
        s1: -values[sig] + (root := sp.sqrt(_tidy(a1**2 - 4 * a0 * a2)) / (2 * a2)),
        s2: -values[sig] - root,
    }
    c_cos, c_sin = _tidy(P / a2), _tidy((Q - P * values[sig]) / a2)  # Q - P sigma = b1 - K a1 / 2
    r1, r2 = (
        (b[1] + K * a2 * sb) / (a2 * (sa - sb)) for sa, sb in ((s1, s2), (s2, s1))
    )  # s1 + s2 = -a1/a2
    forms = {
        "underdamped": (
            sp.StrictLessThan(a1**2, 4 * a0 * a2),
            (sig, wd),
            sp.exp(-sig * t) * (c_cos * sp.cos(wd * t) + c_sin / wd * sp.sin(wd * t)),
        ),
        "critically damped": (
            sp.Eq(a1**2, 4 * a0 * a2, evaluate=False),
            (sig,),
            sp.exp(-sig * t) * (c_cos + c_sin * t),
        ),
        "overdamped": (
            sp.StrictGreaterThan(a1**2, 4 * a0 * a2),
            (s1, s2),
            r1 * sp.exp(s1 * t) + r2 * sp.exp(s2 * t),
        ),
    }
    disc = sp.expand(a1**2 - 4 * a0 * a2)
    decided = [
        n_
        for n_, known in zip(forms, (disc.is_negative, disc.is_zero, disc.is_positive), strict=True)
        if known
    ]
    chosen = decided or list(forms)
    common = (
        sp.Eq(sp.Symbol("omega_n", positive=True), sp.sqrt(_tidy(a0 / a2))),
        sp.Eq(sp.Symbol("zeta", positive=True), _tidy(a1 / (2 * sp.sqrt(a0 * a2)))),
    )
    cases = []
    for label in chosen:
        cond, names, part = forms[label]
        explicit = part.xreplace({n_: values[n_] for n_ in names if n_ in (s1, s2)})
        if label == "overdamped":  # tidy each exponential's coefficient and exponent
            explicit = sp.Add(
                *(
                    _tidy(c_) * sp.exp(_tidy(e_.args[0]))
                    for e_, c_ in sp.collect(
                        explicit,
                        [sp.exp(s1 * t).xreplace(values), sp.exp(s2 * t).xreplace(values)],
                        evaluate=False,
                    ).items()
                )
            )
        explicit = explicit.xreplace({n_: values[n_] for n_ in names})
        cases.append(
            Case(
                label,
                cond if not decided else sp.true,
                A * gain + A * explicit,
                A * gain + A * part,
                (*common, *(sp.Eq(n_, values[n_]) for n_ in names)),
            )
        )
    return ClosedForm(tuple(cases), u, y)


def first_order_response(
    tf: TransferLike,
    amplitude: Quantity = 1,
    *,
    t1: Quantity | None = None,
    initial: Quantity = 0,
) -> ClosedForm:
    r"""Return the response of :math:`H = b_0/(a_1 s + a_0)` to an input held at ``amplitude``, removed at ``t1``.

    With :math:`T = a_1/a_0`, :math:`y_\infty = A\,b_0/a_0`: :math:`y = y_\infty + (y_0 - y_\infty)\,e^{-t/T}`
    while the input acts, :math:`y = y(t_1)\,e^{-(t - t_1)/T}` after it is removed (4.10: a disk
    spun up by a constant torque, :math:`J\dot\omega + b\omega = \tau`, then spinning down).

    Parameters
    ----------
    tf : TransferFunction, bound transfer function or sympy expression in s
        A strictly proper first-order transfer function.
    amplitude, t1, initial : number or sympy expression, optional
        The constant input :math:`A`; when it is removed (``None``: never, one case); :math:`y(0)`.

    Returns
    -------
    ClosedForm
        Cases ``"input applied"`` (:math:`0 \le t < t_1`) and ``"input removed"``
        (:math:`t \ge t_1`); ``compact`` uses the time constant ``T`` and :math:`y(t_1)`.

    Examples
    --------
    >>> J, b, tau, t1 = sp.symbols("J b tau t_1", positive=True)
    >>> form = first_order_response(1 / (J * s + b), tau, t1=t1)
    >>> sp.simplify(form.case("input removed").y - tau / b * (1 - sp.exp(-b * t1 / J)) * sp.exp(-b * (t - t1) / J))
    0
    """
    num, den, u, y = _ratio(tf)
    if sp.Poly(den, s).degree() != 1 or num.has(s):
        msg = f"first_order_response needs b0/(a1 s + a0), got ({num})/({den})"
        raise ModelError(msg)
    a1, a0 = sp.Poly(den, s).all_coeffs()
    A, y0 = sp.sympify(amplitude), sp.sympify(initial)
    T, T_v, y_inf = sp.Symbol("T", positive=True), _tidy(a1 / a0), _tidy(A * num / a0)
    rise, defs = y_inf + (y0 - y_inf) * sp.exp(-t / T), (sp.Eq(T, T_v),)
    if t1 is None:
        return ClosedForm((Case("input applied", sp.true, rise.subs(T, T_v), rise, defs),), u, y)
    t1 = sp.sympify(t1)
    y1, y1_v = sp.Function(y if y.isidentifier() else "y")(t1), rise.subs({T: T_v, t: t1})
    decay = y1 * sp.exp(-(t - t1) / T)
    return ClosedForm(
        (
            Case("input applied", sp.And(sp.Le(0, t), sp.Lt(t, t1)), rise.subs(T, T_v), rise, defs),
            Case(
                "input removed",
                sp.Ge(t, t1),
                y1_v * sp.exp(-(t - t1) / T_v),
                decay,
                (*defs, sp.Eq(y1, y1_v)),
            ),
        ),
        u,
        y,
    )


@dataclass(frozen=True, slots=True)
class LaplaceSolution:
    """The Laplace-transform solution: the steps (transform, partial fractions, inverse) and y(t).

    Shaped like a :class:`~eomgen.derivation.Derivation` (``method``, ``system_name``, ``steps``).
    """

    method: str
    system_name: str
    steps: tuple[Step, ...]
    Y: sp.Expr
    y: sp.Expr
    input: str = ""
    output: str = ""


def laplace_solution(
    tf: TransferLike,
    input: Literal["step", "impulse"] | sp.Expr = "step",
    amplitude: Quantity = 1,
) -> LaplaceSolution:
    r"""Solve for the response by the Laplace transform, step by step.

    :math:`Y(s) = H(s)U(s)`; partial fractions (:func:`sympy.apart`, over the complex
    roots when every parameter is a number); the inverse transform of each term
    (:func:`sympy.inverse_laplace_transform`); their sum, for :math:`t > 0` from rest.

    Parameters
    ----------
    tf : TransferFunction, bound transfer function or sympy expression in s
        :math:`H(s)`.
    input : {"step", "impulse"} or sympy expression in s, optional
        :math:`U(s)`: :math:`A/s`, :math:`A`, or :math:`A` times the expression.
    amplitude : number or sympy expression, optional
        :math:`A`.

    Returns
    -------
    LaplaceSolution
        ``steps`` (:class:`~eomgen.derivation.Step`), ``Y`` (in s) and ``y`` (in t).

    Examples
    --------
    >>> sol = laplace_solution(1 / (500 * s**2 + 2000 * s + 50000))  # 4.9(e)
    >>> [st.title for st in sol.steps]
    ['Input transform', 'Output transform', 'Partial fractions', 'Inverse transform, term by term', 'Response']
    >>> sp.simplify(sol.y - step_closed_form(1 / (500 * s**2 + 2000 * s + 50000)).y)
    0
    """
    num, den, u, y = _ratio(tf)
    A, H = sp.sympify(amplitude), num / den
    Uf, Yf, yf = sp.Function("U")(s), sp.Function("Y")(s), sp.Function("y")(t)
    choices = {
        "step": (A / s, f"a step of height {A} in {u}"),
        "impulse": (A, f"an impulse of area {A} in {u}"),
    }
    if isinstance(input, sp.Expr):
        U, text = A * input, f"the input {u} with transform {A * input}"
    elif isinstance(input, str) and input in choices:
        U, text = choices[input]
    else:
        msg = f"input must be 'step', 'impulse' or an expression in s, got {input!r}"
        raise ModelError(msg)
    Y = sp.factor(sp.cancel(H * U))
    numeric = not (Y.free_symbols - {s})
    parts = sp.apart(Y, s, full=numeric)
    terms = (
        [_tidy(term) for term in sp.Add.make_args(parts.doit())]
        if numeric
        else list(sp.Add.make_args(parts))
    )
    inverses = [sp.inverse_laplace_transform(term, s, _T) for term in terms]
    total = sp.Add(*inverses)
    if numeric:  # real form: conjugate pairs become e^{sigma t} (a cos + b sin)
        total = sp.expand(sp.expand_complex(total))
        exps = sorted(total.atoms(sp.exp), key=sp.default_sort_key)
        total = sp.Add(*(_tidy(c) * e for e, c in sp.collect(total, exps, evaluate=False).items()))
    at_t, name = {_T: t}, tf.system_name if isinstance(tf, TransferFunction) else ""
    steps = (
        Step("Input transform", f"The input is {text}.", (sp.Eq(Uf, U),), kind="laplace"),
        Step(
            "Output transform",
            f"From rest, Y(s) = H(s) U(s) with H the transfer function {y}/{u}.",
            (sp.Eq(Yf, sp.Mul(H, U, evaluate=False)), sp.Eq(Yf, Y)),
            kind="laplace",
        ),
        Step(
            "Partial fractions",
            "Y(s) expanded in partial fractions" + (" over its complex poles." if numeric else "."),
            (sp.Eq(Yf, sp.Add(*terms, evaluate=False)),),
            kind="laplace",
        ),
        Step(
            "Inverse transform, term by term",
            "Each term's inverse Laplace transform, for t > 0.",
            tuple(
                sp.Eq(sp.InverseLaplaceTransform(a, s, t, None), b.xreplace(at_t))
                for a, b in zip(terms, inverses, strict=True)
            ),
            kind="laplace",
        ),
        Step(
            "Response",
            f"The sum of the terms: the response of {y} for t > 0"
            + (
                "."
                if numeric
                else " (sympy writes the oscillatory form; it holds in the other cases by analytic continuation)."
            ),
            (sp.Eq(yf, total.xreplace(at_t)),),
            kind="result",
        ),
    )
    return LaplaceSolution("Laplace transform", name, steps, Y, total.xreplace(at_t), u, y)


@dataclass(frozen=True, slots=True)
class ModalTerm:
    r"""One modal term :math:`r\,t^{j}e^{pt}/j!` (a conjugate pair counted once, in real form ``expr``)."""

    pole: complex
    residue: complex
    power: int
    expr: sp.Expr


@dataclass(frozen=True, slots=True)
class ModalResponse:
    r"""A response written as a sum of modal terms, plus ``direct`` times :math:`\delta(t)`."""

    terms: tuple[ModalTerm, ...]
    direct: float = 0.0
    input: str = ""
    output: str = ""

    @property
    def expr(self) -> sp.Expr:
        """The response as one expression in t (t > 0)."""
        return sp.Add(*(term.expr for term in self.terms))

    def evaluate(self, times: object) -> np.ndarray:
        """Return the response at ``times`` (t > 0, the impulse part left out)."""
        tt = np.asarray(times, dtype=float)
        return sum(
            (
                np.real(
                    (1.0 if p.pole.imag == 0 else 2.0)
                    * p.residue
                    * tt**p.power
                    / float(sp.factorial(p.power))
                    * np.exp(p.pole * tt)
                )
                for p in self.terms
            ),
            np.zeros(tt.shape),
        )


def modal_terms(
    bound_tf: BoundZPK, input: Literal["step", "impulse"] = "step", amplitude: float = 1.0
) -> ModalResponse:
    r"""Write the step or impulse response of a bound transfer function as a sum of modal terms.

    Residues of :math:`Y = A\,H(s)U(s)` with distinct poles come from the factored form,
    :math:`r_i = A\,G\prod(p_i - z)/\prod_{j\ne i}(p_i - p_j)` (accurate at any order);
    repeated poles go through :func:`scipy.signal.residue`. A conjugate pair contributes
    :math:`2e^{\sigma t}(\Re r\cos\omega t - \Im r\sin\omega t)`.

    Parameters
    ----------
    bound_tf : bound transfer function
        With ``zeros``, ``poles`` and ``gain`` (from :func:`eomgen.numeric.bind`).
    input : {"step", "impulse"}, optional
        The input, of height (step) or area (impulse) ``amplitude``.
    amplitude : float, optional
        :math:`A`.

    Returns
    -------
    ModalResponse
        The terms (``expr`` in t, ``evaluate(times)``) and ``direct``, the impulse's :math:`\delta(t)` weight.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> H = SimpleNamespace(zeros=np.array([]), poles=np.array([-1.0, -4.0]), gain=4.0)
    >>> r = modal_terms(H)  # 4/((s+1)(s+4)) / s = 1/s - (4/3)/(s+1) + (1/3)/(s+4)
    >>> [round(term.residue.real, 12) for term in r.terms]
    [1.0, -1.333333333333, 0.333333333333]
    """
    zeros, poles = (
        np.asarray(bound_tf.zeros, dtype=complex),
        np.asarray(bound_tf.poles, dtype=complex),
    )
    if input not in ("step", "impulse") or len(zeros) > len(poles):
        msg = f"modal_terms needs a proper transfer function and input 'step' or 'impulse' (got {input!r})"
        raise ModelError(msg)
    gain = float(bound_tf.gain) * float(amplitude)
    poles = np.concatenate([[0.0], poles]) if input == "step" else poles
    gaps = np.abs(poles[:, None] - poles[None, :])
    np.fill_diagonal(gaps, np.inf)
    powers = np.zeros(len(poles), dtype=int)
    if len(poles) and gaps.min() > 1e-7 * (1 + np.abs(poles).max()):
        res = np.array(
            [
                gain * np.prod(p - zeros) / np.prod(np.delete(p - poles, i))
                for i, p in enumerate(poles)
            ]
        )
    else:  # repeated poles: r_1/(s - p) + r_2/(s - p)^2 + ...
        from scipy.signal import residue

        res, poles, _ = residue(np.real(np.poly(zeros)) * gain, np.real(np.poly(poles)), tol=1e-6)
        for i in range(1, len(poles)):
            powers[i] = (
                powers[i - 1] + 1
                if abs(poles[i] - poles[i - 1]) <= 1e-6 * (1 + abs(poles[i]))
                else 0
            )
    terms = []
    for p, r, j in zip(map(complex, poles), map(complex, res), powers, strict=True):
        if abs(p.imag) <= 1e-12 * (1 + abs(p)):
            p, r = complex(p.real, 0.0), complex(r.real, 0.0)
            shape = sp.Float(r.real)
        elif p.imag > 0:
            shape = sp.Float(2 * r.real) * sp.cos(sp.Float(p.imag) * t) - sp.Float(
                2 * r.imag
            ) * sp.sin(sp.Float(p.imag) * t)
        else:  # the conjugate partner, counted with its pair
            continue
        terms.append(
            ModalTerm(p, r, int(j), t**j / sp.factorial(j) * sp.exp(sp.Float(p.real) * t) * shape)
        )
    direct = gain if input == "impulse" and len(zeros) == len(poles) else 0.0
    return ModalResponse(
        tuple(terms), direct, getattr(bound_tf, "input", ""), getattr(bound_tf, "output", "")
    )
