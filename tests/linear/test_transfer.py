"""Transfer functions against hand algebra (Cramer's rule) and against numpy.

The expected transfer functions are worked out in the comments from the
free-body equations, never taken from eomgen's output. The numeric checks
evaluate c (Z(s)^-1) b + d with numpy from the linear model's matrices at
random parameter values and compare it with the symbolic H(s).
"""

from __future__ import annotations

import random

import numpy as np
import sympy as sp

import eomgen as eg
from eomgen.linear import characteristic_polynomial, linearize, output, transfer
from eomgen.linear.transfer import TransferFunction, nested_transfer

s = eg.s
t = eg.t
G = eg.GROUND


def P(names: str):
    return sp.symbols(names, positive=True)


def lin_of(system: eg.System):
    return linearize(eg.derive(system).eom)


def chain(n: int, force_at: int | None = None) -> eg.System:
    """ground -(k1, c1)- m1 -(k2, c2)- m2 ... mN, force F on mass force_at (default N)."""
    els: list = []
    prev = G
    for i in range(1, n + 1):
        x = f"x{i}"
        els += [
            eg.Mass(f"m{i}", at=x),
            eg.Spring(f"k{i}", between=(prev, x)),
            eg.Damper(f"c{i}", between=(prev, x)),
        ]
        prev = x
    els.append(eg.Force("F", at=f"x{force_at or n}"))
    return eg.System(f"chain {n}", tuple(els))


def same(a, b) -> bool:
    return sp.expand(a - b) == 0


def same_ratio(H: TransferFunction, num, den) -> bool:
    """H equals num/den, and H's numerator and denominator are num, den up to a common constant."""
    num, den = sp.expand(num), sp.expand(den)
    ratio = sp.cancel(H.den / den)
    return ratio.is_number and ratio != 0 and same(H.num, ratio * num)


# ---------------------------------------------------------------------------
# 1 DOF
# ---------------------------------------------------------------------------


def test_one_dof(sdof):
    m, k, c = P("m k c")
    # m x'' + c x' + k x = F  ->  X/F = 1/(m s^2 + c s + k)
    H = transfer(lin_of(sdof), "F", "x")
    assert same(H.num, 1)
    assert same(H.den, m * s**2 + c * s + k)
    assert H.expr == 1 / (m * s**2 + c * s + k)
    assert (H.order, H.relative_degree) == (2, 2)
    assert H.dc_gain() == 1 / k
    assert same(H.characteristic_polynomial(), m * s**2 + c * s + k)
    # roots of m s^2 + c s + k: (-c +- sqrt(c^2 - 4 m k)) / (2 m)
    disc = sp.sqrt(c**2 - 4 * m * k)
    expected = {(-c + disc) / (2 * m), (-c - disc) / (2 * m)}
    assert {sp.simplify(p) for p in H.poles()} == {sp.simplify(p) for p in expected}
    assert H.zeros() == []
    assert "H" in H._repr_latex_()


def test_one_dof_subs_and_constructor(sdof):
    m, k, c = P("m k c")
    H = transfer(lin_of(sdof), "F", "x")
    Hn = H.subs({m: 2, k: sp.Rational(9, 2), c: 1})
    # 1/(2 s^2 + s + 9/2) = 2/(4 s^2 + 2 s + 9)
    assert same(Hn.num, 2)
    assert same(Hn.den, 4 * s**2 + 2 * s + 9)
    Hf = H.subs({m: 2.0, k: 4.5, c: 1.0})
    assert abs(complex(Hf.expr.subs(s, 1j)) - 1 / (2 * (1j) ** 2 + 1j + 4.5)) < 1e-12
    H2 = TransferFunction(sp.Integer(1), m * s**2 + c * s + k, "F", "x")
    assert H.__class__(H.num_poly, H.den_poly, "F", "x") == H2
    assert H2.order == 2
    assert H2.expr == H.expr


# ---------------------------------------------------------------------------
# two-mass chain: Cramer's rule
# ---------------------------------------------------------------------------


def _two_mass_hand():
    m1, m2, k1, k2, c1, c2 = P("m1 m2 k1 k2 c1 c2")
    # FBD m1: m1 x1'' = -k1 x1 - c1 x1' + k2 (x2 - x1) + c2 (x2' - x1')
    # FBD m2: m2 x2'' = -k2 (x2 - x1) - c2 (x2' - x1') + F
    # Z = [[z11, -z12], [-z12, z22]], z11 = m1 s^2 + (c1 + c2) s + k1 + k2,
    # z12 = c2 s + k2, z22 = m2 s^2 + c2 s + k2, b = (0, 1) for F on m2
    z11 = m1 * s**2 + (c1 + c2) * s + k1 + k2
    z12 = c2 * s + k2
    z22 = m2 * s**2 + c2 * s + k2
    delta = z11 * z22 - z12**2
    # Cramer: X1/F = det([[0, -z12], [1, z22]]) / delta = z12 / delta
    #         X2/F = det([[z11, 0], [-z12, 1]]) / delta = z11 / delta
    return (m1, m2, k1, k2, c1, c2), z11, z12, z22, delta


def test_two_mass_chain_cramer():
    (_m1, _m2, k1, k2, c1, c2), z11, z12, _z22, delta = _two_mass_hand()
    lin = lin_of(chain(2))
    H2 = transfer(lin, "F", "x2")
    H1 = transfer(lin, "F", "x1")
    assert same_ratio(H2, z11, delta)
    assert same(H2.den, delta)
    assert same_ratio(H1, z12, delta)
    assert (H2.order, H2.relative_degree, H1.relative_degree) == (4, 2, 3)
    assert same(H1.dc_gain() - k2 / (k1 * k2), 0)
    assert same(characteristic_polynomial(lin), delta)
    # output kinds, from x1 = z12 F/delta and x2 = z11 F/delta:
    cases = {
        "velocity(x2)": s * z11,
        "acceleration(x1)": s**2 * z12,
        "x2 - x1": z11 - z12,
        # force(k2) = k2 (x2 - x1): the tension of the spring between x1 and x2
        "force(k2)": k2 * (z11 - z12),
        "force(c2)": c2 * s * (z11 - z12),
        # the ground feels k1 x1 + c1 x1' (k1, c1 between ground and x1)
        "reaction()": (k1 + c1 * s) * z12,
        "2*x1 - x2": 2 * z12 - z11,
    }
    for spec, num in cases.items():
        H = transfer(lin, "F", spec)
        assert same_ratio(H, num, delta), spec


def test_two_mass_418_force_on_m1(two_mass_418):
    m1, m2, k1, k2, b1, b2 = P("m1 m2 k1 k2 b1 b2")
    # Cramer with b = (1, 0): X1/F = z22/delta, X2/F = z12/delta
    z11 = m1 * s**2 + (b1 + b2) * s + k1 + k2
    z12 = b2 * s + k2
    z22 = m2 * s**2 + b2 * s + k2
    delta = z11 * z22 - z12**2
    lin = lin_of(two_mass_418)
    assert same_ratio(transfer(lin, "F", "x1"), z22, delta)
    assert same_ratio(transfer(lin, "F", "x2"), z12, delta)


# ---------------------------------------------------------------------------
# cancellations: the result must be reduced
# ---------------------------------------------------------------------------


def test_pole_zero_cancellation_twin_branches():
    M, K, m, k = P("M K m k")
    # y (mass M, spring K to ground, force F) carries two identical branches
    # y -k- a (mass m) and y -k- b (mass m). With q = m s^2 + k:
    #   Z = [[M s^2 + K + 2k, -k, -k], [-k, q, 0], [-k, 0, q]]
    #   det Z = q ((M s^2 + K + 2k) q - 2 k^2); Y/F = q^2 / det Z = q / ((M s^2 + K + 2k) q - 2 k^2)
    # The antisymmetric mode (a - b, root of q) is not seen from y: order 4, not 6.
    twin = eg.System(
        "twin",
        (
            eg.Mass("M", at="y"),
            eg.Spring("K", between=(G, "y")),
            eg.Force("F", at="y"),
            eg.Mass("ma", at="a", m=m),
            eg.Spring("ka", between=("y", "a"), k=k),
            eg.Mass("mb", at="b", m=m),
            eg.Spring("kb", between=("y", "b"), k=k),
        ),
    )
    lin = lin_of(twin)
    q = m * s**2 + k
    reduced = (M * s**2 + K + 2 * k) * q - 2 * k**2
    H = transfer(lin, "F", "y")
    assert H.order == 4
    assert same_ratio(H, q, reduced)
    # A/F = k q / det Z = k / reduced; a - b is never excited
    assert same_ratio(transfer(lin, "F", "a"), k, reduced)
    assert transfer(lin, "F", "a - b").num == 0
    assert same(characteristic_polynomial(lin), q * reduced)


def test_decoupled_part_cancels():
    m1, k1, m2, k2, c2 = P("m1 k1 m2 k2 c2")
    # two separate oscillators; F on the first: X1/F = 1/(m1 s^2 + k1), X2/F = 0
    dec = eg.System(
        "dec",
        (
            eg.Mass("m1", at="x1"),
            eg.Spring("k1", between=(G, "x1")),
            eg.Force("F", at="x1"),
            eg.Mass("m2", at="x2"),
            eg.Spring("k2", between=(G, "x2")),
            eg.Damper("c2", between=(G, "x2")),
        ),
    )
    lin = lin_of(dec)
    H = transfer(lin, "F", "x1")
    assert same(H.num, 1)
    assert same(H.den, m1 * s**2 + k1)
    H2 = transfer(lin, "F", "x2")
    assert H2.num == 0
    assert H2.den == 1
    assert same(characteristic_polynomial(lin), (m1 * s**2 + k1) * (m2 * s**2 + c2 * s + k2))


def test_massless_series_cancellation(massless_series):
    m, k1, c1, k2 = P("m k1 c1 k2")
    # x: m x'' = F - k1 (x - y1); y1: k1 (x - y1) = c1 (y1' - y2'); y2: c1 (y1' - y2') = k2 y2
    # Z = [[m s^2 + k1, -k1, 0], [-k1, k1 + c1 s, -c1 s], [0, -c1 s, c1 s + k2]], b = (1, 0, 0)
    # det Z = (m s^2 + k1)(c1 (k1 + k2) s + k1 k2) - k1^2 (c1 s + k2)
    #       = m s^2 (c1 (k1 + k2) s + k1 k2) + k1 c1 k2 s = s z',
    # z' = m s (c1 (k1 + k2) s + k1 k2) + k1 c1 k2: the order is 3, not 4 (4.13).
    # Cramer, column 3 replaced by b: Y2/F = k1 c1 s / det Z = k1 c1 / z' (s cancels)
    zp = m * s * (c1 * (k1 + k2) * s + k1 * k2) + k1 * c1 * k2
    lin = lin_of(massless_series)
    H = transfer(lin, "F", "y2")
    assert same_ratio(H, k1 * c1, zp)
    assert H.order == 2
    # force(k2) = k2 (0 - y2) (between y2 and ground)
    assert same_ratio(transfer(lin, "F", "force(k2)"), -k2 * k1 * c1, zp)
    # X/F = det([[k1 + c1 s, -c1 s], [-c1 s, c1 s + k2]]) / det Z = (c1 (k1 + k2) s + k1 k2) / (s z')
    assert same_ratio(transfer(lin, "F", "x"), c1 * (k1 + k2) * s + k1 * k2, s * zp)
    assert same(characteristic_polynomial(lin), s * zp)


# ---------------------------------------------------------------------------
# rational coefficients and motion inputs
# ---------------------------------------------------------------------------


def test_gear_reflected_inertia(gear_train):
    J1, J2, c1, k, r1, r2 = P("J1 J2 c1 k r1 r2")
    # theta1 = n theta2, n = r2/r1:  (J2 + J1 n^2) theta2'' + c1 n^2 theta2' + k theta2 = n tau
    # Theta2/tau = n / ((J2 + J1 n^2) s^2 + c1 n^2 s + k) = r1 r2 / ((J2 r1^2 + J1 r2^2) s^2 + c1 r2^2 s + k r1^2)
    den = (J2 * r1**2 + J1 * r2**2) * s**2 + c1 * r2**2 * s + k * r1**2
    lin = lin_of(gear_train)
    H = transfer(lin, "tau", "theta2")
    assert same_ratio(H, r1 * r2, den)
    assert same(H.num, r1 * r2)
    assert same(H.den, den)
    # Theta1/tau = n Theta2/tau = r2^2 / den;  torque in k: -k theta2
    assert same_ratio(transfer(lin, "tau", "theta1"), r2**2, den)
    assert same_ratio(transfer(lin, "tau", "force(k)"), -k * r1 * r2, den)
    assert same(
        sp.cancel(characteristic_polynomial(lin) / den) * den, characteristic_polynomial(lin)
    )


def test_velocity_input(rot_413):
    J, C1, C2 = P("J C1 C2")
    # J theta'' = C1 (Omega - theta') - C2 theta'  ->  (J s^2 + (C1 + C2) s) Theta = C1 Omega
    # Theta/Omega = C1 / (s (J s + C1 + C2)); omega/Omega = C1 / (J s + C1 + C2) (the s cancels)
    lin = lin_of(rot_413)
    H = transfer(lin, "Omega", "theta")
    assert same_ratio(H, C1, s * (J * s + C1 + C2))
    Hv = transfer(lin, "Omega", "velocity(theta)")
    assert Hv.order == 1
    assert same_ratio(Hv, C1, J * s + C1 + C2)
    # torque in C1 (between shaft and theta): C1 (theta' - Omega) = C1 (C1/(J s + C1 + C2) - 1) Omega
    assert same_ratio(transfer(lin, "Omega", "force(C1)"), -C1 * (J * s + C2), J * s + C1 + C2)


def test_position_input_drives_spring_and_damper(modeling_415):
    M, k1, c1, k2, c2 = P("M k1 c1 k2 c2")
    # M x'' = k1 (w - x) + c1 (w' - x') - k2 x - c2 x' (+ gravity and F)
    # X/W = (c1 s + k1) / (M s^2 + (c1 + c2) s + k1 + k2)
    den = M * s**2 + (c1 + c2) * s + k1 + k2
    lin = lin_of(modeling_415)
    assert same_ratio(transfer(lin, "w", "x"), c1 * s + k1, den)
    # force in k1 (between top and x): k1 (x - w) = k1 ((c1 s + k1) - den) W / den
    assert same_ratio(transfer(lin, "w", "force(k1)"), k1 * (c1 * s + k1 - den), den)


# ---------------------------------------------------------------------------
# numeric consistency: H(s) against numpy's c Z(s)^-1 b + d
# ---------------------------------------------------------------------------


def _numeric_h(lin, y, input_name, values, sval):
    k = lin.input_index(input_name)
    f = sp.lambdify([], 0)
    del f

    def num(X):
        return np.array(sp.Matrix(X).xreplace(values).evalf(), dtype=complex)

    M, C, K = num(lin.M), num(lin.C), num(lin.K)
    B = num(lin.B0)[:, k] + num(lin.B1)[:, k] * sval
    Z = M * sval**2 + C * sval + K
    c = np.array(
        [
            complex(sp.sympify(y.cq[j] + y.cv[j] * sval + y.ca[j] * sval**2).xreplace(values))
            for j in range(lin.n)
        ]
    )
    d = complex(sp.sympify(y.d0[k] + y.d1[k] * sval).xreplace(values))
    return c @ np.linalg.solve(Z, B) + d


def _random_values(symbols, seed):
    rng = random.Random(seed)
    return {x: sp.Rational(rng.randint(5, 40), rng.randint(3, 11)) for x in symbols}


def _check_numeric(lin, input_name, specs, seed=0):
    rng = random.Random(seed)
    for spec in specs:
        y = output(lin, spec)
        H = transfer(lin, input_name, spec)
        values = _random_values(sorted(H.den_poly.ring.symbols[1:], key=str), seed)
        Hn = sp.lambdify(s, H.expr.xreplace(values))
        for _ in range(3):
            sval = complex(rng.uniform(-2, 2), rng.uniform(0.1, 3))
            expected = _numeric_h(lin, y, input_name, values, sval)
            assert abs(Hn(sval) - expected) <= 1e-9 * max(1.0, abs(expected)), spec


def test_numeric_chain_outputs():
    lin = lin_of(chain(4))
    _check_numeric(
        lin,
        "F",
        [
            "x4",
            "x1",
            "x3 - x2",
            "velocity(x2)",
            "acceleration(x4)",
            "force(k3)",
            "force(c1) + force(k1)",
            "reaction()",
        ],
    )


def test_numeric_chain_force_inside():
    lin = lin_of(chain(4, force_at=2))
    _check_numeric(lin, "F", ["x4", "x1", "x2"], seed=3)


def test_numeric_network_with_loops():
    # every pair of three masses is joined (a triangle) and two touch ground:
    # the elimination fills in, which exercises Bareiss' exact divisions
    els = [eg.Mass(f"m{i}", at=f"x{i}") for i in range(1, 4)]
    for a, b in (("x1", "x2"), ("x2", "x3"), ("x1", "x3"), (G, "x1"), (G, "x3")):
        tag = f"{a}{b}".replace("x", "")
        els += [eg.Spring(f"k{tag}", between=(a, b)), eg.Damper(f"c{tag}", between=(a, b))]
    els += [eg.Force("F", at="x2")]
    lin = lin_of(eg.System("triangle", tuple(els)))
    _check_numeric(lin, "F", ["x1", "x2", "x3 - x1", "reaction()"], seed=5)


def test_numeric_motion_inputs(rot_413, modeling_415):
    _check_numeric(lin_of(modeling_415), "w", ["x", "force(k1)", "reaction()"], seed=7)
    _check_numeric(lin_of(modeling_415), "F", ["x"], seed=8)


# ---------------------------------------------------------------------------
# the nested form
# ---------------------------------------------------------------------------


def test_nested_form_matches_expanded():
    lin = lin_of(chain(3))
    for spec in ("x3", "x1", "force(k2)"):
        Hn = nested_transfer(lin, "F", spec)
        H = transfer(lin, "F", spec)
        assert sp.cancel(Hn.doit() - H.expr) == 0
        assert "Delta" in Hn._repr_latex_()


def test_nested_form_of_a_long_chain_is_linear_in_size():
    n = 20
    lin = lin_of(chain(n))
    Hn = nested_transfer(lin, "F", f"x{n}")
    # the continuant: Delta_k = z_kk Delta_{k-1} - z_{k,k-1}^2 Delta_{k-2}, H = Delta_{n-1}/Delta_n
    assert len(Hn.definitions) == n
    assert sum(sp.count_ops(v) for _, v in Hn.definitions) < 40 * n
    values = _random_values(
        sorted(lin.M.free_symbols | lin.C.free_symbols | lin.K.free_symbols, key=str), 11
    )
    sval = complex(0.3, 1.7)
    got = complex(Hn.evaluate({**values, s: sp.nsimplify(sval)}).evalf())
    expected = _numeric_h(lin, output(lin, f"x{n}"), "F", values, sval)
    assert abs(got - expected) <= 1e-9 * abs(expected)
