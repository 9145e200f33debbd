"""Sensitivities against central finite differences worked here with NumPy (no eomgen code).

The two-mass system of 4.18 (m1, m2, k1, k2, b1, b2; k1 and b1 to the ground, k2 and
b2 between the masses) has no closed form for its poles: its sensitivities come from
the eigenvalue derivative. The 1-DOF suspension of 4.9 has ζ = c/(2√(km)) and
ωn = √(k/m): normalised sensitivities 1, -1/2, -1/2 and 1/2, -1/2, 0 by hand.
"""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import eomgen as eg
from eomgen.errors import StudyError

# the module (eomgen.study.sensitivity is also the name of the function in the package)
sens_module = importlib.import_module("eomgen.study.sensitivity")

# values where every derivative is large against the noise of a central difference (at the
# file's values, k2 = 1e4 N/m locks the masses and some derivatives are 1e-11)
TWO_MASS = {"m1": 2.0, "m2": 1.0, "k1": 100.0, "k2": 200.0, "b1": 3.0, "b2": 2.0}


def two_mass_poles(m1, m2, k1, k2, b1, b2):
    """The poles of M q'' + C q' + K q = 0 for the chain, from the matrices written here."""
    M = np.diag([m1, m2])
    C = np.array([[b1 + b2, -b2], [-b2, b2]])
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Mi @ K, -Mi @ C]])
    lam = np.linalg.eigvals(A)
    return lam[lam.imag > 0][np.argsort(np.abs(lam[lam.imag > 0]))]


def modal(values, what):
    lam = two_mass_poles(**values)
    return np.abs(lam) if what == "omega_n" else -lam.real / np.abs(lam)


def central(f, values, name, rel=1e-6):
    h = rel * values[name]
    up, down = dict(values), dict(values)
    up[name] += h
    down[name] -= h
    return (f(up) - f(down)) / (2 * h)


@pytest.mark.parametrize("metric", ["omega_n", "zeta"])
def test_two_mass_modes_against_finite_differences(metric):
    s = eg.sensitivity(eg.problem("4.18"), metric, at=TWO_MASS)
    assert s.method == "eigenvalue derivative"
    np.testing.assert_allclose(s.value, modal(TWO_MASS, metric), rtol=1e-10)
    for name in TWO_MASS:
        fd = central(lambda v: modal(v, metric), TWO_MASS, name)
        # a central difference keeps ~7 digits of the metric: its noise floor is 1e-7 m/p
        floor = 1e-7 * np.abs(modal(TWO_MASS, metric)).max() / TWO_MASS[name]
        np.testing.assert_allclose(s.partial[name], fd, rtol=1e-5, atol=floor)
        np.testing.assert_allclose(
            s.normalised[name], fd * TWO_MASS[name] / modal(TWO_MASS, metric), rtol=1e-5, atol=1e-6
        )


def test_two_mass_poles_against_finite_differences():
    s = eg.sensitivity(eg.problem("4.18"), "poles", at=TWO_MASS, params=["k2"])
    lam = s.value
    assert lam.shape == (4,)
    # the upper-half-plane poles, by |λ|, as two_mass_poles orders them
    upper = lam[lam.imag > 0]
    fd = central(lambda v: two_mass_poles(**v), TWO_MASS, "k2")
    np.testing.assert_allclose(s.partial["k2"][lam.imag > 0], fd, rtol=1e-5)
    np.testing.assert_allclose(upper, two_mass_poles(**TWO_MASS), rtol=1e-12)


def test_vectorised_over_a_sweep_equals_point_by_point():
    k2 = np.array([50.0, 200.0, 800.0])
    b1 = np.array([[0.5], [2.0]])
    s = eg.sensitivity(eg.problem("4.18"), "zeta", at={**TWO_MASS, "k2": k2, "b1": b1})
    assert s.value.shape == (2, 3, 2)  # b1 x k2 x modes
    for i, bi in enumerate(b1[:, 0]):
        for j, kj in enumerate(k2):
            point = {**TWO_MASS, "k2": kj, "b1": bi}
            for name in ("k2", "b1", "m1"):
                fd = central(lambda v: modal(v, "zeta"), point, name)
                floor = 1e-7 * np.abs(modal(point, "zeta")).max() / point[name]
                np.testing.assert_allclose(s.partial[name][i, j], fd, rtol=1e-5, atol=floor)


def test_one_dof_eigenvalue_route_gives_the_textbook_values(monkeypatch):
    # force the eigenvalue route on a system that has a closed form: ζ = c/(2√(km))
    monkeypatch.setattr(sens_module, "_closed_form", lambda *a, **k: None)
    s = eg.sensitivity(eg.problem("4.9"), "zeta", at={"c": np.array([1e3, 3e3])})
    assert s.method == "eigenvalue derivative"
    m, k, c = 500.0, 5e4, np.array([1e3, 3e3])
    np.testing.assert_allclose(s.partial["c"][..., 0], 1 / (2 * np.sqrt(k * m)), rtol=1e-12)
    np.testing.assert_allclose(s.partial["k"][..., 0], -c / (4 * np.sqrt(m) * k**1.5), rtol=1e-10)
    np.testing.assert_allclose(s.normalised["c"][..., 0], 1.0, rtol=1e-12)
    np.testing.assert_allclose(s.normalised["m"][..., 0], -0.5, rtol=1e-10)
    w = eg.sensitivity(eg.problem("4.9"), "omega_n")
    np.testing.assert_allclose(w.normalised["k"], 0.5, rtol=1e-12)
    np.testing.assert_allclose(w.normalised["c"], 0.0, atol=1e-12)


def test_repeated_pole_is_refused(monkeypatch):
    monkeypatch.setattr(sens_module, "_closed_form", lambda *a, **k: None)
    # critical damping: c = 2√(km) = 10,000 N·s/m; the double pole has no derivative
    with pytest.raises(eg.NumericalError, match="repeated pole"):
        eg.sensitivity(eg.problem("4.9"), "zeta", at={"c": 1e4})


def test_unknown_parameter_is_named():
    with pytest.raises(StudyError, match=r"no parameter 'q'.*parameters: c, k, m"):
        eg.sensitivity(eg.problem("4.9"), "zeta", at={"q": 1.0})
    with pytest.raises(StudyError, match="no parameter 'q'"):
        eg.sensitivity(eg.problem("4.9"), "zeta", params=["q"])


def test_overdamped_mode_from_its_two_real_poles(monkeypatch):
    # c = 3e4 N·s/m > 2√(km) = 1e4: two real poles, one overdamped mode, ζ = c/(2√(km)) = 3
    monkeypatch.setattr(sens_module, "_closed_form", lambda *a, **k: None)
    s = eg.sensitivity(eg.problem("4.9"), "zeta", at={"c": 3e4})
    np.testing.assert_allclose(s.value, [3.0], rtol=1e-12)
    np.testing.assert_allclose(s.normalised["c"], [1.0], rtol=1e-10)
    np.testing.assert_allclose(s.normalised["k"], [-0.5], rtol=1e-10)
    w = eg.sensitivity(eg.problem("4.9"), "omega_n", at={"c": 3e4})
    np.testing.assert_allclose(w.value, [10.0], rtol=1e-12)  # √(p1 p2) = √(k/m)
    np.testing.assert_allclose(w.normalised["m"], [-0.5], rtol=1e-10)


def receptance(omega, m1, m2, k1, k2, b1, b2, out=0):
    """|X/F|(jω) of the chain, F on m1, from the dynamic stiffness written here."""
    M = np.diag([m1, m2])
    C = np.array([[b1 + b2, -b2], [-b2, b2]])
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    Z = -(omega**2) * M + 1j * omega * C + K
    return abs(np.linalg.solve(Z, np.array([1.0, 0.0]))[out])


@pytest.mark.parametrize(("metric", "out"), [("magnitude@12", 0), ("magnitude@12[x2]", 1)])
def test_closed_form_magnitude_against_finite_differences(metric, out):
    s = eg.sensitivity(eg.problem("4.18"), metric, at=TWO_MASS)
    assert s.method == "closed form"
    f = lambda v: receptance(12.0, **v, out=out)  # noqa: E731
    np.testing.assert_allclose(s.value, f(TWO_MASS), rtol=1e-10)
    for name in TWO_MASS:
        fd = central(f, TWO_MASS, name)
        floor = 1e-7 * f(TWO_MASS) / TWO_MASS[name]
        np.testing.assert_allclose(s.partial[name], fd, rtol=1e-5, atol=floor)


def test_closed_form_and_eigenvalue_routes_agree(monkeypatch):
    at = {"c": np.array([500.0, 2e3, 6e3]), "k": np.array([[3e4], [8e4]])}
    closed = {m: eg.sensitivity(eg.problem("4.9"), m, at=at) for m in ("zeta", "omega_n")}
    monkeypatch.setattr(sens_module, "_closed_form", lambda kernel: None)
    for metric, c in closed.items():
        e = eg.sensitivity(eg.problem("4.9"), metric, at=at)
        assert (c.method, e.method) == ("closed form", "eigenvalue derivative")
        np.testing.assert_allclose(e.value, c.value, rtol=1e-12)
        for p in ("m", "k", "c"):
            np.testing.assert_allclose(e.partial[p], c.partial[p], rtol=1e-9, atol=1e-15)


def test_a_user_expression_and_the_ranking():
    # ζ ωn = c/(2m): normalised sensitivities 1 (c), -1 (m), 0 (k)
    s = eg.sensitivity(eg.problem("4.9"), "zeta_1*omega_n_1")
    assert [p for p, _ in s.ranking] == ["c", "m", "k"]
    assert s.normalised["c"] == pytest.approx(1.0)
    assert s.normalised["m"] == pytest.approx(-1.0)
    assert s.normalised["k"] == pytest.approx(0.0, abs=1e-12)


def test_second_mode_of_two_masses():
    s = eg.sensitivity(eg.problem("4.18"), "omega_n_2", at=TWO_MASS, params=["k2"])
    fd = central(lambda v: modal(v, "omega_n")[1], TWO_MASS, "k2")
    assert s.value.shape == ()
    assert s.partial["k2"] == pytest.approx(fd, rel=1e-6)


def test_a_metric_without_a_derivative_is_refused():
    with pytest.raises(StudyError, match="'settling_time_2pct' has no closed form"):
        eg.sensitivity(eg.problem("4.9"), "settling_time_2pct")


def peak(values, out=0):
    """max over ω of the receptance, by a fine grid and a bounded scalar search (scipy)."""
    from scipy.optimize import minimize_scalar

    grid = np.linspace(0.01, 60.0, 6000)
    mags = np.array([receptance(w, **values, out=out) for w in grid])
    i = int(np.argmax(mags))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    found = minimize_scalar(
        lambda w: -receptance(w, **values, out=out),
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-12},
    )
    return -found.fun


def test_peak_gain_by_the_envelope_theorem_against_finite_differences():
    s = eg.sensitivity(eg.problem("4.18"), "peak_gain", at=TWO_MASS)
    assert s.method == "envelope of |H(jω)|"
    np.testing.assert_allclose(s.value, peak(TWO_MASS), rtol=1e-8)
    for name in ("k1", "k2", "b1", "m2"):
        fd = central(peak, TWO_MASS, name, rel=1e-4)
        np.testing.assert_allclose(s.partial[name], fd, rtol=2e-4)


def chain(n=3):
    """n masses in a chain to the ground, springs and dampers between, a force on the first."""
    nodes = [f"x{i + 1}" for i in range(n)]
    elements = [eg.Force("F", at="x1")]
    for i, x in enumerate(nodes):
        elements.append(eg.Mass(f"m{i + 1}", at=x))
        other = eg.GROUND if i == 0 else nodes[i - 1]
        elements += [
            eg.Spring(f"k{i + 1}", between=(x, other)),
            eg.Damper(f"c{i + 1}", between=(x, other)),
        ]
    return eg.System("chain", tuple(elements))


CHAIN = {
    "m1": 1.0,
    "m2": 2.0,
    "m3": 1.5,
    "k1": 400.0,
    "k2": 300.0,
    "k3": 200.0,
    "c1": 2.0,
    "c2": 1.5,
    "c3": 1.0,
}


def chain_response(omega, out, **v):
    """X_out/F at jω of the three-mass chain, from its dynamic stiffness written here."""
    M = np.diag([v["m1"], v["m2"], v["m3"]])

    def tri(a, b, c):
        return np.array([[a + b, -b, 0.0], [-b, b + c, -c], [0.0, -c, c]])

    K, C = tri(v["k1"], v["k2"], v["k3"]), tri(v["c1"], v["c2"], v["c3"])
    x = np.linalg.solve(-(omega**2) * M + 1j * omega * C + K, np.array([1.0, 0.0, 0.0]))
    return x[out]


@pytest.mark.parametrize(
    ("metric", "f"),
    [
        ("dc_gain[x3]", lambda v: chain_response(0.0, 2, **v).real),
        ("magnitude@7[x2]", lambda v: abs(chain_response(7.0, 1, **v))),
        ("magnitude@30", lambda v: abs(chain_response(30.0, 0, **v))),
    ],
)
def test_state_space_gains_of_three_masses_against_finite_differences(metric, f):
    s = eg.sensitivity(chain(), metric, at=CHAIN)
    assert s.expr is None  # order 6: no closed form, the state-space route
    np.testing.assert_allclose(s.value, f(CHAIN), rtol=1e-10)
    for name in CHAIN:
        fd = central(f, CHAIN, name)
        floor = 1e-7 * abs(f(CHAIN)) / CHAIN[name]
        np.testing.assert_allclose(s.partial[name], fd, rtol=1e-5, atol=floor)


def test_gain_routes_agree_with_the_closed_form(monkeypatch):
    at = {**TWO_MASS, "k2": np.array([100.0, 200.0, 400.0])}
    closed = eg.sensitivity(eg.problem("4.18"), "magnitude@12[x2]", at=at)
    assert closed.method == "closed form"
    monkeypatch.setattr(sens_module, "_closed_form", lambda kernel: None)
    derived = eg.sensitivity(eg.problem("4.18"), "magnitude@12[x2]", at=at)
    assert derived.method == "derivative of H(jω)"
    np.testing.assert_allclose(derived.value, closed.value, rtol=1e-12)
    for p in TWO_MASS:
        np.testing.assert_allclose(derived.partial[p], closed.partial[p], rtol=1e-9, atol=1e-18)


def test_peak_gain_of_three_masses_from_the_state_space():
    from scipy.optimize import minimize_scalar

    def chain_peak(v):
        grid = np.linspace(0.05, 40.0, 8000)
        mags = np.abs([chain_response(w, 2, **v) for w in grid])
        i = int(np.argmax(mags))
        found = minimize_scalar(
            lambda w: -abs(chain_response(w, 2, **v)),
            bounds=(grid[i - 1], grid[i + 1]),
            method="bounded",
            options={"xatol": 1e-12},
        )
        return -found.fun

    s = eg.sensitivity(chain(), "peak_gain[x3]", at=CHAIN, params=["k2", "c3", "m1"])
    assert s.method == "envelope of |H(jω)|"
    np.testing.assert_allclose(s.value, chain_peak(CHAIN), rtol=1e-8)
    for name in ("k2", "c3", "m1"):
        fd = central(chain_peak, CHAIN, name, rel=1e-4)
        np.testing.assert_allclose(s.partial[name], fd, rtol=2e-4)
