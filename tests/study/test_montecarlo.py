"""Monte Carlo yields against probabilities worked in closed form here, and reproducibility.

The 4.9 suspension (m = 500 kg, k = 5e4 N/m, c = 2000 N·s/m) has ζ = c/(2√(km)) =
c/10⁴ and ωn = √(k/m): with only c random and uniform, P(ζ in a range) is a ratio of
lengths; with only k lognormal, P(ωn in a range) is a difference of normal CDFs of
ln k. The expected values below use math only.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import eomgen as eg
from eomgen.errors import EomgenError, StudyError
from eomgen.study.montecarlo import sample, wilson

CAR = "4.9"


def phi(x: float) -> float:
    return 0.5 * (1 + math.erf(x / math.sqrt(2)))


@pytest.mark.parametrize("method", ["random", "sobol", "halton"])
def test_yield_of_a_uniform_damper_is_a_length_ratio(method):
    # ζ in [0.15, 0.35] <=> c in [1500, 3500] of [1000, 5000]: P = 2000/4000
    r = eg.monte_carlo(
        eg.problem(CAR),
        {"c": eg.uniform(1000, 5000)},
        2**14,
        spec={"zeta": (0.15, 0.35)},
        seed=11,
        method=method,
    )
    assert r.ci[0] <= 0.5 <= r.ci[1]
    assert r.rate == pytest.approx(0.5, abs=0.02)
    # the failures split as the lengths do: c < 1500 is 1/8, c > 3500 is 3/8
    assert r.failures["zeta < 0.15"] / r.n == pytest.approx(1 / 8, abs=0.015)
    assert r.failures["zeta > 0.35"] / r.n == pytest.approx(3 / 8, abs=0.015)
    assert r.failures["zeta < 0.15"] + r.failures["zeta > 0.35"] == r.n - r.passed


def test_yield_of_a_lognormal_spring_is_a_difference_of_normal_cdfs():
    mean, rel, m = 5e4, 0.1, 500.0
    sigma = math.sqrt(math.log(1 + rel**2))
    mu = math.log(mean) - sigma**2 / 2
    lo, hi = 9.7, 10.4  # ωn = √(k/m) in [lo, hi] <=> k in [m lo², m hi²]
    exact = phi((math.log(m * hi**2) - mu) / sigma) - phi((math.log(m * lo**2) - mu) / sigma)
    r = eg.monte_carlo(
        eg.problem(CAR),
        {"k": eg.lognormal(mean, rel=rel)},
        40_000,
        spec={"omega_n": (lo, hi)},
        seed=5,
    )
    assert r.ci[0] <= exact <= r.ci[1]
    assert r.rate == pytest.approx(exact, abs=0.01)


def test_the_interval_covers_the_exact_yield_about_95_percent_of_the_time():
    # 60 independent runs of 1000 sets: the 95 % interval misses p = 1/2 in about 3
    exact, misses = 0.5, 0
    for seed in range(60):
        r = eg.monte_carlo(
            eg.problem(CAR),
            {"c": eg.uniform(1000, 5000)},
            1000,
            spec={"zeta": (0.15, 0.35)},
            seed=seed,
        )
        misses += not (r.ci[0] <= exact <= r.ci[1])
    assert misses <= 9  # P(more than 9 misses | 5 % each) < 0.2 %


def test_same_seed_same_answer_other_seed_other_samples():
    laws = {"k": eg.tol(5e4, 10), "c": eg.normal(2000, rel=0.1)}
    spec = {"zeta": (0.18, 0.22)}
    a = eg.monte_carlo(eg.problem(CAR), laws, 5000, spec=spec, seed=42, method="sobol")
    b = eg.monte_carlo(eg.problem(CAR), laws, 5000, spec=spec, seed=42, method="sobol")
    c = eg.monte_carlo(eg.problem(CAR), laws, 5000, spec=spec, seed=43, method="sobol")
    assert (a.passed, a.ci, a.ranking) == (b.passed, b.ci, b.ranking)
    assert a.samples.equals(b.samples)
    assert not np.array_equal(a.samples["k"], c.samples["k"])
    unseeded = eg.monte_carlo(eg.problem(CAR), laws, 100, spec=spec)
    again = eg.monte_carlo(eg.problem(CAR), laws, 100, spec=spec, seed=unseeded.seed)
    assert unseeded.samples.equals(again.samples)


def test_samples_follow_their_laws():
    laws = {
        "a": eg.uniform(2.0, 4.0),
        "b": eg.normal(10.0, sd=2.0),
        "c": eg.lognormal(5.0, sd=1.0),
        "d": eg.triangular(0.0, 1.0, 4.0),
        "e": eg.tol(100.0, 6, law="normal"),
    }
    x = sample(laws, 2**16, seed=3, method="sobol")
    assert x["a"].min() >= 2.0
    assert x["a"].max() <= 4.0
    assert x["b"].mean() == pytest.approx(10.0, abs=0.01)
    assert x["b"].std() == pytest.approx(2.0, rel=0.01)
    assert x["c"].mean() == pytest.approx(5.0, rel=0.005)
    assert x["c"].std() == pytest.approx(1.0, rel=0.02)
    assert x["d"].mean() == pytest.approx(5 / 3, rel=0.005)  # (lo + mode + hi)/3
    assert x["e"].std() == pytest.approx(2.0, rel=0.01)  # 3σ = 6 % of 100
    assert np.isfinite(np.concatenate(list(x.values()))).all()


def test_ranking_agrees_with_the_first_order_sensitivities():
    # ζ ∝ c k^-1/2 m^-1/2: with ±10 % on each, c moves ζ twice as much as k or m
    laws = {"k": eg.tol(5e4, 10), "c": eg.tol(2000, 10), "m": eg.tol(500, 10)}
    r = eg.monte_carlo(eg.problem(CAR), laws, 20_000, spec={"zeta": (0.19, 0.21)}, seed=2)
    s = eg.sensitivity(eg.problem(CAR), "zeta_1")
    by_sensitivity = [p for p, _ in s.ranking]
    assert next(p for p, _ in r.ranking) == by_sensitivity[0] == "c"
    scores = dict(r.ranking)
    assert scores["c"] > 1.5 * max(scores["k"], scores["m"])
    # a high ζ comes with a large c and a small k: the signs of d
    assert r.influence.loc["c", "zeta > 0.21"] > 0 > r.influence.loc["k", "zeta > 0.21"]


def test_wilson_against_the_score_formula_solved_here():
    # the interval's ends solve (p - p̂)² = z² p (1 - p)/n
    passed, n, z = 37, 120, 1.959963984540054
    lo, hi = wilson(passed, n)
    for p in (lo, hi):
        assert (p - passed / n) ** 2 == pytest.approx(z**2 * p * (1 - p) / n, rel=1e-9)
    assert wilson(0, 50)[0] == 0.0
    assert wilson(50, 50)[1] == 1.0


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"spec": {}}, "spec is empty"),
        ({"spec": {"zeta": (0.7, 0.3)}}, "is empty"),
        ({"spec": {"zeta": (None, None)}}, "at least one limit"),
        ({"spec": {"zeta": 0.3}}, "expected (low, high)"),
        ({"method": "lhs"}, "unknown method 'lhs'"),
        ({"n": 0}, "whole number >= 1"),
        ({"n": -5}, "whole number >= 1"),
        ({"n": 2.5}, "whole number >= 1"),
        ({"seed": -1}, "seed must be an integer >= 0"),
        ({"confidence": 1.5}, "confidence"),
    ],
)
def test_bad_requests_are_named(kwargs, needle):
    args = {"n": 100, "spec": {"zeta": (0.1, 0.3)}, **kwargs}
    with pytest.raises(StudyError, match=needle.replace("(", r"\(").replace(")", r"\)")):
        eg.monte_carlo(eg.problem(CAR), {"c": eg.uniform(1000, 3000)}, **args)


def test_unknown_parameter_and_metric_are_named():
    with pytest.raises(EomgenError, match="no parameter 'q'"):
        eg.monte_carlo(eg.problem(CAR), {"q": eg.uniform(1, 2)}, 10, spec={"zeta": (0, 1)})
    with pytest.raises(EomgenError, match="damping"):
        eg.monte_carlo(eg.problem(CAR), {"c": eg.uniform(1, 2)}, 10, spec={"damping": (0, 1)})
    with pytest.raises(StudyError, match="parameter 'c': expected a distribution"):
        eg.monte_carlo(eg.problem(CAR), {"c": 3.0}, 10, spec={"zeta": (0, 1)})


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda: eg.normal(1.0), "sd= or as rel="),
        (lambda: eg.normal(1.0, sd=1, rel=0.1), "sd= or as rel="),
        (lambda: eg.normal(float("nan"), sd=1), "finite number"),
        (lambda: eg.uniform(3, 3), "must be above the lower limit"),
        (lambda: eg.lognormal(-1, rel=0.1), "mean must be above 0"),
        (lambda: eg.triangular(0, 5, 4), "lo <= mode <= hi"),
        (lambda: eg.tol(0, 5), "nominal value other than 0"),
        (lambda: eg.tol(10, 0), "above 0 % and below 100 %"),
        (lambda: eg.tol(10, 5, law="beta"), "unknown law 'beta'"),
    ],
)
def test_bad_distributions_are_named(make, needle):
    with pytest.raises(StudyError, match=needle.replace("(", r"\(")):
        make()


def test_a_per_mode_spec_must_hold_in_every_mode():
    # 4.18 with k2 and b2 uncertain: a set passes when ζ of both modes is in the range;
    # the flags against ζ of the poles of the matrices written here
    laws = {"k2": eg.uniform(5e3, 2e4), "b2": eg.uniform(0.5, 40.0)}
    r = eg.monte_carlo(eg.problem("4.18"), laws, 200, spec={"zeta": (0.0, 0.05)}, seed=8)
    values = {"m1": 25.0, "m2": 1.0, "k1": 100.0, "b1": 1.0}
    for row in r.samples.itertuples():
        k2, b2 = row.k2, row.b2
        M = np.diag([values["m1"], values["m2"]])
        C = np.array([[values["b1"] + b2, -b2], [-b2, b2]])
        K = np.array([[values["k1"] + k2, -k2], [-k2, k2]])
        Mi = np.linalg.inv(M)
        lam = np.linalg.eigvals(np.block([[np.zeros((2, 2)), np.eye(2)], [-Mi @ K, -Mi @ C]]))
        z = -lam.real / np.abs(lam)
        assert row.passed == bool(((z >= 0) & (z <= 0.05)).all())
    assert 0 < r.passed < r.n
