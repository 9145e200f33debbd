"""Large-angle bars against sympy.physics.mechanics' KanesMethod, at random states and in time.

``test_bodies_mechanics.py`` compares the nonlinear mass matrix and forcing
with ``LagrangesMethod`` symbolically for the bare pendulum on a cart and
double pendulum. Here the systems carry more (bobs on the bars' points, a
spring on a point that stays horizontal, a cart spring and damper, a force
and a torque), the reference is Kane's method (generalized speeds, no
Lagrangian, built from frames, points and forces here), and the comparison
is numeric:

* eomgen's ``M(q) q'' = f(q, q', u)`` (Newton and Lagrange) against Kane's
  ``M(q) u' = f(q, u)`` at random states, inputs and parameters far from the
  linearization point (angles up to +-3 rad): the accelerations they give;
* eomgen's ``simulate`` against scipy integrating Kane's equations from the
  same large-angle initial state, sample by sample.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pytest
import sympy as sp
import sympy.physics.mechanics as me
from scipy.integrate import solve_ivp

import eomgen as eg

t = me.dynamicsymbols._t


def _positive(names: str) -> tuple[sp.Symbol, ...]:
    return sp.symbols(names, positive=True)


@dataclass
class Case:
    """A system both ways: eomgen's and Kane's, with the arguments they are evaluated at."""

    system: eg.System
    q: list  # Kane's coordinates (dynamic symbols), in eomgen's coordinate order
    u: list
    inputs: list  # Kane's input functions, named like eomgen's inputs
    params: list  # parameter symbols, shared by both
    frame: me.ReferenceFrame
    bodies: list
    loads: list

    def reference(self):
        """Kane's ``(M, f)`` as numpy functions of (q, u, inputs, parameters)."""
        kd = [ui - qi.diff(t) for qi, ui in zip(self.q, self.u, strict=True)]
        km = me.KanesMethod(self.frame, q_ind=self.q, u_ind=self.u, kd_eqs=kd)
        km.kanes_equations(self.bodies, self.loads)
        args = (*self.q, *self.u, *self.inputs, *self.params)
        return sp.lambdify(args, km.mass_matrix, "numpy"), sp.lambdify(args, km.forcing, "numpy")

    def engine(self, eom: eg.EOM):
        """eomgen's ``(M, f)`` as numpy functions of the same arguments."""
        assert list(eom.names) == [qi.func.__name__ for qi in self.q]
        reps = {qi.diff(t): ui for qi, ui in zip(eom.q, self.u, strict=True)}
        reps |= dict(zip(eom.q, self.q, strict=True))
        by_name = {f.func.__name__: f for f in eom.inputs}
        reps |= {by_name[w.func.__name__]: w for w in self.inputs}
        M, f = (sp.Matrix(X).xreplace(reps) for X in (eom.mass_matrix, eom.forcing))
        args = (*self.q, *self.u, *self.inputs, *self.params)
        return sp.lambdify(args, M, "numpy"), sp.lambdify(args, f, "numpy")


def _accelerations(Mf, args) -> np.ndarray:
    M, f = Mf
    return np.linalg.solve(np.array(M(*args), float), np.array(f(*args), float).ravel())


def cart_pendulum() -> Case:
    """A rod hanging from a cart (spring k, damper c, force F) with a bob m_b at its tip, a
    horizontal spring k_t from the tip to the wall and a torque tau on the rod."""
    M, m, J, d, L, mb, k, c, kt, g = _positive("M m J d L m_b k c k_t g")
    x, th = me.dynamicsymbols("x theta")
    ux, uth = me.dynamicsymbols("u_x u_theta")
    F, tau = me.dynamicsymbols("F tau")
    system = eg.System(
        "cart pendulum with a bob",
        (
            eg.Mass("M", at="x"),
            eg.Spring("k", between=("x", eg.GROUND)),
            eg.Damper("c", between=("x", eg.GROUND)),
            eg.Force("F", at="x"),
            eg.Bar(
                "rod",
                pivot="x",
                angle="theta",
                m=m,
                J=J,
                cm=d,
                axis="down",
                points={"tip": L},
                large_angle=True,
            ),
            eg.Mass("m_b", at="tip"),
            eg.Spring("k_t", between=("tip", eg.GROUND)),
            eg.Torque("tau", at="theta"),
        ),
        gravity=g,
    )
    # reference: the rod's frame B turns by theta about N.z; it hangs along -B.y, so a point
    # at s along it is at C - s B.y = C + s (sin theta N.x - cos theta N.y)
    N = me.ReferenceFrame("N")
    B = N.orientnew("B", "Axis", [th, N.z])
    B.set_ang_vel(N, uth * N.z)
    O = me.Point("O")
    O.set_vel(N, 0)
    C = O.locatenew("C", x * N.x)
    C.set_vel(N, ux * N.x)
    G = C.locatenew("G", -d * B.y)
    G.v2pt_theory(C, N, B)
    P = C.locatenew("P", -L * B.y)
    P.v2pt_theory(C, N, B)
    bodies = [
        me.Particle("cart", C, M),
        me.RigidBody("rod", G, B, m, (me.inertia(B, 0, 0, J), G)),
        me.Particle("bob", P, mb),
    ]
    loads = [
        (C, (F - k * x - c * ux) * N.x),
        (G, -m * g * N.y),
        (P, -mb * g * N.y - kt * P.pos_from(O).dot(N.x) * N.x),
        (B, tau * N.z),
    ]
    return Case(
        system, [x, th], [ux, uth], [F, tau], [M, m, J, d, L, mb, k, c, kt, g], N, bodies, loads
    )


def double_pendulum() -> Case:
    """Two rods (m_i, J_i, centres at d_i) hinged at the tip of the first (L1), bobs b1 and b2
    at the tips, a torque on the upper rod and a rotational damper on the lower."""
    m1, m2, J1, J2, d1, d2, L1, L2, b1, b2, ct, g = _positive("m1 m2 J1 J2 d1 d2 L1 L2 b1 b2 c_t g")
    th1, th2 = me.dynamicsymbols("th1 th2")
    w1, w2 = me.dynamicsymbols("w1 w2")
    tau = me.dynamicsymbols("tau")
    system = eg.System(
        "double pendulum with bobs",
        (
            eg.Bar(
                "r1",
                angle="th1",
                m=m1,
                J=J1,
                cm=d1,
                axis="down",
                points={"tip1": L1},
                large_angle=True,
            ),
            eg.Bar(
                "r2",
                angle="th2",
                pivot="tip1",
                m=m2,
                J=J2,
                cm=d2,
                axis="down",
                points={"tip2": L2},
                large_angle=True,
            ),
            eg.Mass("b1", at="tip1"),
            eg.Mass("b2", at="tip2"),
            eg.Torque("tau", at="th1"),
            eg.RotationalDamper("c_t", between=("th2", eg.GROUND)),
        ),
        gravity=g,
    )
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [th1, N.z])
    A.set_ang_vel(N, w1 * N.z)
    B = N.orientnew("B", "Axis", [th2, N.z])
    B.set_ang_vel(N, w2 * N.z)
    O = me.Point("O")
    O.set_vel(N, 0)
    G1 = O.locatenew("G1", -d1 * A.y)
    G1.v2pt_theory(O, N, A)
    P1 = O.locatenew("P1", -L1 * A.y)
    P1.v2pt_theory(O, N, A)
    G2 = P1.locatenew("G2", -d2 * B.y)
    G2.v2pt_theory(P1, N, B)
    P2 = P1.locatenew("P2", -L2 * B.y)
    P2.v2pt_theory(P1, N, B)
    bodies = [
        me.RigidBody("r1", G1, A, m1, (me.inertia(A, 0, 0, J1), G1)),
        me.RigidBody("r2", G2, B, m2, (me.inertia(B, 0, 0, J2), G2)),
        me.Particle("bob1", P1, b1),
        me.Particle("bob2", P2, b2),
    ]
    # the rotational damper between th2 and the ground resists th2' (an absolute angle)
    loads = [
        (G1, -m1 * g * N.y),
        (G2, -m2 * g * N.y),
        (P1, -b1 * g * N.y),
        (P2, -b2 * g * N.y),
        (A, tau * N.z),
        (B, -ct * w2 * N.z),
    ]
    return Case(
        system,
        [th1, th2],
        [w1, w2],
        [tau],
        [m1, m2, J1, J2, d1, d2, L1, L2, b1, b2, ct, g],
        N,
        bodies,
        loads,
    )


CASES = {"cart pendulum": cart_pendulum, "double pendulum": double_pendulum}


@functools.cache
def _case(name: str) -> Case:
    return CASES[name]()


@functools.cache
def _eom(name: str, method: str) -> eg.EOM:
    return (eg.newton if method == "newton" else eg.lagrange)(_case(name).system).eom


def _random_args(case: Case, rng: np.random.Generator) -> list[float]:
    n = len(case.q)
    q = list(rng.uniform(-3.0, 3.0, n))
    u = list(rng.uniform(-2.0, 2.0, n))
    w = list(rng.uniform(-1.5, 1.5, len(case.inputs)))
    p = [9.81 if s.name == "g" else rng.uniform(0.3, 2.0) for s in case.params]
    return q + u + w + p


@pytest.mark.parametrize(
    ("name", "method"),
    [
        ("cart pendulum", "newton"),
        ("cart pendulum", "lagrange"),
        pytest.param("double pendulum", "newton", marks=pytest.mark.slow),
        ("double pendulum", "lagrange"),
    ],
)
def test_nonlinear_eom_against_kane_at_random_states(name: str, method: str) -> None:
    case = _case(name)
    ref, eng = case.reference(), case.engine(_eom(name, method))
    rng = np.random.default_rng(sum(map(ord, name)))
    for _ in range(25):
        args = _random_args(case, rng)
        a_ref, a_eng = _accelerations(ref, args), _accelerations(eng, args)
        assert np.allclose(a_eng, a_ref, rtol=1e-10, atol=1e-10), (args, a_eng, a_ref)


@pytest.mark.parametrize("name", list(CASES))
def test_simulation_against_kane_from_a_large_angle(name: str) -> None:
    case = _case(name)
    rng = np.random.default_rng(3)
    values = {
        s.name: (9.81 if s.name == "g" else float(rng.uniform(0.5, 1.5))) for s in case.params
    }
    p = [values[s.name] for s in case.params]
    inputs = {
        w.func.__name__: 0.4 * (i + 1) * sp.sin((1.3 + i) * eg.t) for i, w in enumerate(case.inputs)
    }
    u_num = [sp.lambdify(eg.t, e, "numpy") for e in inputs.values()]
    n = len(case.q)
    names = [qi.func.__name__ for qi in case.q]
    q0 = [0.3, 2.4] if n == 2 and name == "cart pendulum" else [2.0, -1.2]
    v0 = [0.5, -0.8]
    ref = case.reference()

    def rhs(time, y):
        args = [*y, *(f(time) for f in u_num), *p]
        return np.r_[y[n:], _accelerations(ref, args)]

    T = 3.0
    grid = np.linspace(0.0, T, 61)
    sol = solve_ivp(rhs, (0.0, T), [*q0, *v0], method="DOP853", rtol=1e-11, atol=1e-12, t_eval=grid)
    x0 = {
        **dict(zip(names, q0, strict=True)),
        **{f"velocity({q})": v for q, v in zip(names, v0, strict=True)},
    }
    sim = eg.simulate(
        _eom(name, "lagrange"), T, values=values, inputs=inputs, x0=x0, outputs=names, points=61
    )
    for j in range(n):
        y = np.interp(grid, sim.t, sim.y[j])
        assert np.allclose(y, sol.y[j], rtol=1e-6, atol=1e-6), (
            names[j],
            np.abs(y - sol.y[j]).max(),
        )
    assert np.abs(sol.y[1]).max() > 1.0  # large angles: far from any linearization
