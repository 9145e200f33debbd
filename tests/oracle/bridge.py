"""The engine's side of the comparison: build an eomgen System from a network, evaluate its answers.

Everything eomgen returns symbolically (transfer functions, state space,
characteristic polynomial, equilibrium) is evaluated here at the network's
parameter values and at complex frequencies, with numpy.

Examples
--------
>>> from nodal import GROUND, Network, Node, Output, Part
>>> net = Network((Node("x"),), (Part("mass", "m", ("x",), (("m", 2.0),)),
...     Part("spring", "k", ("x", GROUND), (("k", 8.0),)), Part("force", "F", ("x",), (), 1)),
...     outputs=(Output.of("x"),))
>>> e = Engine(net)
>>> H = e.transfer("F", "x")
>>> bool(abs(H([1j])[0] - 1 / (2 * (1j) ** 2 + 8)) < 1e-12)
True
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import sympy as sp
from nodal import GROUND, Network, Part

import eomgen as eg

__all__ = ["Engine", "build_system"]


def _rational(x: float) -> sp.Rational:
    f = Fraction(str(x))
    return sp.Rational(f.numerator, f.denominator)


_RATIOS = ("gear", "lever", "drum")


def _signed(name: str, v: float, numbers: bool) -> sp.Expr:
    """A body's parameter: exact, 0, or (symbolic) a positive symbol with the value's sign."""
    if numbers or v == 0:
        return _rational(v)
    sym = sp.Symbol(name, positive=True)
    return -sym if v < 0 else sym


def _body(p: Part, numbers: bool):
    n = p.nodes
    par = [_signed(name, v, numbers) for name, v in p.params]
    if p.kind == "disk":  # through the public helper: a bar whose point at -r rolls on n[2]
        m, J, r = par
        return eg.rolling_disk(p.name, n[0], n[1], r=r, m=m, J=J, on=n[2])
    m, J, d = par[:3]
    gamma = _rational(p.value(3))  # a multiple of g, like a coordinate's component
    points = dict(zip(n[2:], par[4:], strict=True))
    return eg.Bar(
        p.name,
        angle=n[1],
        pivot=n[0],
        m=m,
        J=J,
        cm=d,
        points=points,
        axis=str(p.option),
        gravity=gamma,
    )


def _element(p: Part, numbers: bool, radicals: bool = False):
    n = p.nodes
    if p.kind in ("bar", "disk"):
        return _body(p, numbers)
    par = [_rational(v) if numbers else name for name, v in p.params]
    if radicals and p.kind in _RATIOS:  # a radius or arm sqrt(a): the value is v, a = v^2
        par = [sp.sqrt(sp.Symbol(f"{name}_sq", positive=True)) for name, _ in p.params]
    match p.kind:
        case "mass":
            return eg.Mass(p.name, at=n[0], m=par[0])
        case "inertia":
            return eg.Inertia(p.name, at=n[0], J=par[0])
        case "spring":
            return eg.Spring(p.name, between=n, k=par[0], free_length=par[1] if len(par) > 1 else 0)
        case "tspring":
            return eg.TorsionalSpring(
                p.name, between=n, k=par[0], free_length=par[1] if len(par) > 1 else 0
            )
        case "cord":
            return eg.Cord(p.name, between=n, k=par[0], c=par[1], slack_length=par[2])
        case "contact":
            return eg.Contact(p.name, between=n, k=par[0], c=par[1], gap=par[2])
        case "damper":
            return eg.Damper(p.name, between=n, c=par[0])
        case "rdamper":
            return eg.RotationalDamper(p.name, between=n, c=par[0])
        case "gear":
            return eg.Gear(p.name, between=n, r_a=par[0], r_b=par[1], mesh=p.option)
        case "drum":
            return eg.Drum(p.name, between=n, r=par[0], sign=p.option)
        case "lever":
            return eg.Lever(p.name, between=n, l1=par[0], l2=par[1], pivot=p.option)
        case "pulley":
            return eg.Pulley(p.name, center=n[0], ends=n[1:])
        case "cable":
            return eg.Cable(p.name, between=n, sign=p.option)
        case "force":
            return eg.Force(p.name, at=n[0], sign=p.option or 1)
        case "torque":
            return eg.Torque(p.name, at=n[0], sign=p.option or 1)
        case "position" | "velocity":
            return eg.Motion(p.name, at=n[0], kind=p.kind)
    raise ValueError(p.kind)  # pragma: no cover


def build_system(net: Network, numbers: bool = False, radicals: bool = False) -> eg.System:
    """The eomgen System of ``net``: every coordinate declared.

    The parameters are symbols named as in the network, or with ``numbers``
    their values as exact rationals (the engine then works in s alone). With
    ``radicals`` the transformers' radii and arms are square roots of symbols
    (the engine's zero tests then meet functions of the parameters).
    """
    coords = []
    for x in net.nodes:
        if x.kind == "R":
            coords.append(
                eg.Coordinate(x.name, "rotational", positive=x.sense, velocity=x.velocity)
            )
        else:
            coords.append(eg.Coordinate(x.name, gravity=_rational(x.gravity)))
    gravity = None
    if net.g is not None:
        gravity = _rational(net.g) if numbers else sp.Symbol("g", positive=True)
    return eg.System(
        net.label or "random network",
        tuple(_element(p, numbers, radicals) for p in net.parts),
        coordinates=tuple(coords),
        gravity=gravity,
        independent=net.independent,
    )


def _values(net: Network) -> dict[str, float]:
    out = {name: v for p in net.parts for name, v in p.params}
    # a body's negative position is minus a positive symbol (see _signed)
    out |= {name: abs(v) for p in net.parts if p.kind in ("bar", "disk") for name, v in p.params}
    out |= {f"{name}_sq": v * v for p in net.parts if p.kind in _RATIOS for name, v in p.params}
    if net.g is not None:
        out["g"] = net.g
    return out


def poly_evaluator(p, subs: dict):
    """Return ``f(s_array)`` evaluating a ring polynomial (first generator s) numerically.

    ``subs`` maps the parameter symbols to values; a generator may be any
    expression in them (``sqrt(a)``).
    """
    ring = p.ring
    terms = list(p.terms())
    if not terms:
        return lambda s: np.zeros(len(s), dtype=complex)
    dom = ring.domain
    if dom.is_ZZ or dom.is_QQ:
        coeffs = np.array([float(dom.to_sympy(c)) for _, c in terms])
    else:
        coeffs = np.array([complex(dom.to_sympy(c).xreplace(subs)) for _, c in terms])
    E = np.array([m for m, _ in terms], dtype=float)
    v = np.array([1.0] + [complex(sp.sympify(x).xreplace(subs)) for x in ring.symbols[1:]])
    weights = coeffs * np.prod(v[None, 1:] ** E[:, 1:], axis=1)
    powers = E[:, 0]

    def f(s):
        s = np.asarray(s, dtype=complex)
        return (s[:, None] ** powers[None, :]) @ weights

    return f


def _numeric(X: sp.Matrix, subs: dict) -> np.ndarray:
    if X.shape[0] == 0 or X.shape[1] == 0:
        return np.zeros(X.shape, dtype=complex)
    return np.array(sp.Matrix(X).xreplace(subs).tolist(), dtype=complex)


class Engine:
    """eomgen's answers for one network, derived once and evaluated on demand."""

    def __init__(self, net: Network, numbers: bool = False, radicals: bool = False) -> None:
        self.net = net
        self._outputs: dict[str, object] = {}
        self.values = _values(net)
        self.subs = {sp.Symbol(n, positive=True): sp.Float(v, 17) for n, v in self.values.items()}
        self.system = build_system(net, numbers, radicals)
        method = eg.newton if net.method == "newton" else eg.lagrange
        self.eom = eg.derive(self.system, method=method).eom
        self.lin = eg.linearize(self.eom)

    def output(self, spec: str):
        """eomgen's Output for ``spec`` (parsed once; errors are raised each time)."""
        if spec not in self._outputs:
            try:
                self._outputs[spec] = eg.output(self.lin, spec)
            except eg.EomgenError as exc:
                self._outputs[spec] = exc
        y = self._outputs[spec]
        if isinstance(y, Exception):
            raise y
        return y

    def transfer(self, u: str, y: str):
        """``f(s)`` for the transfer function from input ``u`` to output ``y``."""
        H = eg.transfer(self.lin, u, self.output(y))
        num = poly_evaluator(H.num_poly, self.subs)
        den = poly_evaluator(H.den_poly, self.subs)
        return lambda s: num(s) / den(s)

    def state_space(self, outputs: list[str], inputs: list[str] | None = None):
        """``(f, inputs)``: f(s) gives C (sI - A)^-1 B + D (outputs x inputs) at each s."""
        ss = eg.state_space(self.lin, outputs=[self.output(y) for y in outputs], inputs=inputs)
        A, B, C, D = (_numeric(X, self.subs) for X in (ss.A, ss.B, ss.C, ss.D))

        def f(s):
            out = []
            for z in np.asarray(s, dtype=complex):
                n = A.shape[0]
                resolvent = (
                    np.linalg.solve(z * np.eye(n) - A, B) if n else np.zeros((0, B.shape[1]))
                )
                out.append(C @ resolvent + D)
            return np.array(out)

        self.n_states = ss.n_states
        return f, list(ss.inputs)

    def determinant(self):
        """``f(s)``: det(M s^2 + C s + K) as eomgen computes it."""
        expr = eg.characteristic_polynomial(self.lin).xreplace(self.subs)
        coeffs = [complex(c) for c in sp.Poly(expr, eg.s).all_coeffs()] if expr != 0 else [0j]
        return lambda s: np.polyval(coeffs, np.asarray(s, dtype=complex))

    @property
    def order(self) -> int:
        """The system order eomgen reports."""
        return self.lin.order

    def static(self, outputs: list[str]) -> np.ndarray:
        """The outputs at eomgen's equilibrium under gravity (inputs zero)."""
        point = eg.equilibrium(self.eom).as_dict()
        q0 = [point.get(qi, sp.Integer(0)) for qi in self.lin.q]
        vals = []
        for spec in outputs:
            y = self.output(spec)
            vals.append(
                complex(sp.Add(*(a * b for a, b in zip(y.cq, q0, strict=True))).xreplace(self.subs))
            )
        return np.array(vals)


def grounded_nodes(net: Network) -> set[str]:
    """Nodes with a branch to the ground (for labels)."""
    return {n for p in net.parts if GROUND in p.nodes for n in p.nodes if n != GROUND}
