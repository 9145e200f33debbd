"""Monte Carlo tolerance studies: the yield of a production against a spec, and what drives failures.

:func:`monte_carlo` draws ``n`` parameter sets from the given distributions
(:mod:`eomgen.study.distributions`), evaluates the spec's metrics on all of
them at once with :func:`eomgen.sweep` (vectorised kernels, never a loop
over parameter sets), and returns a :class:`MonteCarloResult`:

* the **yield**, the fraction of sets whose every metric lies in its spec
  range, with a **Wilson score interval** (not Clopper–Pearson: Wilson's
  coverage is close to the nominal level, where Clopper–Pearson's is above
  it by design, and it stays inside [0, 1] and well-behaved at a yield of
  0 or 1). A set whose metric cannot be computed (NaN) fails;
* the parameters **ranked by their influence on failures**: for each
  failure mode (a metric below its lower limit, above its upper limit, or
  not computed), the standardised difference of means
  :math:`d = (\\bar x_{fail} - \\bar x_{rest}) / s_x` of each parameter
  between the sets failing that way and all the others, in units of the
  parameter's spread :math:`s_x` over all sets (a mode that every set fails
  gets d = 0: no parameter within its law explains it); a parameter's score is
  :math:`\\sum_{mode} (n_{mode}/n_{fail})\\,|d_{mode}|`. Modes are kept apart
  because a two-sided spec fails on both sides: ζ too low (c small) and ζ
  too high (c large) would cancel in one difference of means.

Samples are mapped from points of the unit cube through each distribution's
inverse CDF. ``method="random"`` takes them from NumPy's ``default_rng``
(PCG64); ``"sobol"`` and ``"halton"`` from scrambled :mod:`scipy.stats.qmc`
sequences (Sobol points are balanced when ``n`` is a power of 2). The same
``seed`` gives the same samples and the same answer; without one, a seed is
drawn and recorded in the result. The Wilson interval is exact in its
assumptions for independent samples (``"random"``); for quasi-random points
the error of the yield is usually smaller, so it is then conservative.

Examples
--------
>>> import eomgen as eg
>>> r = monte_carlo(eg.problem("4.9"), {"c": eg.uniform(1000, 3000)}, n=4096,
...                 spec={"zeta": (0.0, 0.1)}, seed=1)
>>> r.passed, r.n
(0, 4096)
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from eomgen.errors import StudyError
from eomgen.study.distributions import Distribution

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from numpy.typing import NDArray

__all__ = ["METHODS", "MonteCarloResult", "monte_carlo", "sample", "wilson"]

#: The ways of drawing the points of the unit cube.
METHODS = ("random", "sobol", "halton")
#: The largest number of parameter sets one study draws.
LARGEST_N = 10**9

Bounds = tuple[float | None, float | None]


def wilson(passed: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion ``passed / n``.

    Parameters
    ----------
    passed, n : int
        Successes and trials (``n > 0``).
    confidence : float
        The confidence level, between 0 and 1.

    Returns
    -------
    tuple of float
        The lower and upper limits.

    Examples
    --------
    >>> lo, hi = wilson(81, 263)  # the worked example of Wilson (1927) in Newcombe (1998)
    >>> round(lo, 4), round(hi, 4)
    (0.2553, 0.3662)
    >>> wilson(10, 10)[1]
    1.0
    """
    from scipy.stats import norm

    if n <= 0:
        msg = f"wilson: the number of trials must be above 0, got {n}"
        raise StudyError(msg)
    z = float(norm.ppf(0.5 + confidence / 2))
    p = passed / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    lo = 0.0 if passed == 0 else max(0.0, centre - half)  # exactly 0 and 1 at the ends
    hi = 1.0 if passed == n else min(1.0, centre + half)
    return lo, hi


def _generator(seed: int | None) -> tuple[np.random.Generator, int]:
    """A generator and the seed that makes it again (drawn from the OS when not given)."""
    if seed is None:
        seed = int(np.random.SeedSequence().entropy % 2**63)  # type: ignore[operator]
    elif isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        msg = f"monte_carlo: the seed must be an integer >= 0, got {seed!r}"
        raise StudyError(msg)
    return np.random.default_rng(int(seed)), int(seed)


def _qmc(kind: str, d: int, rng: np.random.Generator) -> Any:
    from scipy.stats import qmc

    engine = qmc.Sobol if kind == "sobol" else qmc.Halton
    if "rng" in inspect.signature(engine).parameters:  # scipy >= 1.15
        return engine(d, scramble=True, rng=rng)
    return engine(d, scramble=True, seed=rng)  # pragma: no cover - older scipy


def _unit_points(n: int, d: int, method: str, rng: np.random.Generator) -> NDArray[np.float64]:
    """``n`` points of the open unit cube of dimension ``d``."""
    import warnings

    if method == "random":
        u = rng.random((n, d))
    else:
        engine = _qmc(method, d, rng)
        with warnings.catch_warnings():  # Sobol's balance note for n not a power of 2
            warnings.filterwarnings("ignore", message=".*balance properties.*")
            u = engine.random(n)
    tiny = np.nextafter(0.0, 1.0)
    return np.clip(u, tiny, 1.0 - np.finfo(float).epsneg)  # inverse CDFs finite at both ends


def _count(n: object) -> int:
    try:
        value = float(n)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        value = math.nan
    if isinstance(n, bool) or not math.isfinite(value) or value != int(value) or value < 1:
        msg = f"monte_carlo: the number of samples must be a whole number >= 1, got {n!r}"
        raise StudyError(msg)
    if value > LARGEST_N:
        msg = f"monte_carlo: the number of samples {int(value)} is above the limit {LARGEST_N:g}"
        raise StudyError(msg)
    return int(value)


def sample(
    params: Mapping[str, Distribution],
    n: int,
    *,
    seed: int | None = None,
    method: str = "random",
) -> dict[str, NDArray[np.float64]]:
    """Draw ``n`` values of each parameter from its distribution, reproducibly.

    Parameters
    ----------
    params : mapping of str to Distribution
        The uncertain parameters.
    n : int
        The number of parameter sets.
    seed : int, optional
        The seed; the same seed gives the same values.
    method : {"random", "sobol", "halton"}
        Pseudo-random points, or a scrambled quasi-random sequence.

    Returns
    -------
    dict of str to ndarray
        ``n`` values per parameter, in the order of ``params``.

    Examples
    --------
    >>> import eomgen as eg
    >>> x = sample({"k": eg.uniform(1, 2)}, 8, seed=3, method="sobol")["k"]
    >>> x.shape, bool((x > 1).all() and (x < 2).all())
    ((8,), True)
    >>> bool((x == sample({"k": eg.uniform(1, 2)}, 8, seed=3, method="sobol")["k"]).all())
    True
    """
    count = _count(n)
    if method not in METHODS:
        msg = f"monte_carlo: unknown method {method!r} (methods: {', '.join(METHODS)})"
        raise StudyError(msg)
    if not params:
        msg = "monte_carlo: no uncertain parameter given"
        raise StudyError(msg)
    for name, law in params.items():
        if not isinstance(law, Distribution):
            msg = (
                f"monte_carlo: parameter '{name}': expected a distribution (eg.normal, eg.uniform, "
                f"eg.tol, ...), got {law!r}"
            )
            raise StudyError(msg)
    rng, _ = _generator(seed)
    u = _unit_points(count, len(params), method, rng)
    return {name: law.ppf(u[:, j]) for j, (name, law) in enumerate(params.items())}


def _bounds(spec: Mapping[str, Any]) -> dict[str, Bounds]:
    out: dict[str, Bounds] = {}
    if not spec:
        msg = "monte_carlo: the spec is empty (give metric ranges, e.g. spec={'zeta': (0.3, 0.7)})"
        raise StudyError(msg)
    for metric, limits in spec.items():
        try:
            lo, hi = limits
        except (TypeError, ValueError):
            msg = f"monte_carlo: spec '{metric}': expected (low, high), got {limits!r}"
            raise StudyError(msg) from None
        vals: list[float | None] = []
        for v in (lo, hi):
            if v is None:
                vals.append(None)
                continue
            try:
                x = float(v)
            except (TypeError, ValueError):
                x = math.nan
            if math.isnan(x):
                msg = f"monte_carlo: spec '{metric}': the limit {v!r} is not a number"
                raise StudyError(msg)
            vals.append(x)
        if vals[0] is None and vals[1] is None:
            msg = f"monte_carlo: spec '{metric}': give at least one limit"
            raise StudyError(msg)
        if vals[0] is not None and vals[1] is not None and not vals[0] < vals[1]:
            msg = f"monte_carlo: spec '{metric}': the range {vals[0]:g}..{vals[1]:g} is empty"
            raise StudyError(msg)
        out[str(metric)] = (vals[0], vals[1])
    return out


@dataclass(frozen=True)
class MonteCarloResult:
    """The outcome of a tolerance study.

    Attributes
    ----------
    n, passed : int
        Parameter sets drawn, and those meeting every spec.
    rate : float
        The yield ``passed / n``.
    ci : tuple of float
        The Wilson score interval of the yield at ``confidence``.
    confidence : float
        The level of ``ci``.
    method : str
        How the samples were drawn.
    seed : int
        The seed that draws them again.
    spec : dict
        Metric -> (low, high); None for an open side.
    failures : dict
        Failure mode (``"zeta < 0.3"``, ``"zeta > 0.7"``, ``"zeta not computed"``) -> count.
    ranking : tuple of (str, float)
        Parameters by decreasing influence on failures (the score of the module docs).
    influence : pandas.DataFrame
        One row per parameter: the standardised difference of means of each
        failure mode, and the score.
    samples : pandas.DataFrame
        The parameter sets, the metrics (``zeta_1``, ``zeta_2`` for a metric
        per mode) and ``passed``; ``samples.attrs["units"]`` holds the SI units.
    distributions : dict
        Parameter -> its distribution.
    """

    n: int
    passed: int
    rate: float
    ci: tuple[float, float]
    confidence: float
    method: str
    seed: int
    spec: dict[str, Bounds]
    failures: dict[str, int]
    ranking: tuple[tuple[str, float], ...]
    influence: pd.DataFrame = field(repr=False)
    samples: pd.DataFrame = field(repr=False)
    distributions: dict[str, Distribution] = field(repr=False, default_factory=dict)

    def summary(self) -> str:
        """A few lines: the yield and its interval, the failure modes, the ranking.

        Examples
        --------
        >>> import eomgen as eg
        >>> r = eg.monte_carlo(eg.problem("4.9"), {"c": eg.uniform(1000, 3000)}, n=1000,
        ...                    spec={"zeta": (0.0, 0.1)}, seed=1)
        >>> print(r.summary().splitlines()[0])
        yield 0 % of 1000 sets (95 % Wilson interval 0 % to 0.383 %), random samples, seed 1
        """
        lo, hi = self.ci
        lines = [
            f"yield {100 * self.rate:.4g} % of {self.n} sets ({100 * self.confidence:g} % Wilson "
            f"interval {100 * lo:.3g} % to {100 * hi:.3g} %), {self.method} samples, seed {self.seed}"
        ]
        lines += [f"  fails {mode}: {count}" for mode, count in self.failures.items() if count]
        if self.ranking:
            lines.append(
                "influence on failures: " + ", ".join(f"{p} {s:.3g}" for p, s in self.ranking)
            )
        return "\n".join(lines)


def _modes(
    computed: Mapping[str, NDArray[Any]], bounds: Mapping[str, Bounds]
) -> tuple[NDArray[np.bool_], dict[str, NDArray[np.bool_]]]:
    """Whether each set passes, and the sets failing in each mode.

    A metric with one value per mode or pole (``zeta`` of two masses) fails
    when any of its values does.
    """
    n = len(next(iter(computed.values())))
    ok = np.ones(n, dtype=bool)
    modes: dict[str, NDArray[np.bool_]] = {}
    for metric, (lo, hi) in bounds.items():
        v = np.asarray(computed[metric])
        if np.iscomplexobj(v):
            msg = f"monte_carlo: spec '{metric}': the metric is complex; give a real one (a pole's real part: a user expression)"
            raise StudyError(msg)
        v = v.reshape(n, -1).astype(float)
        with np.errstate(invalid="ignore"):
            if lo is not None:
                modes[f"{metric} < {lo:g}"] = np.asarray((v < lo).any(axis=1))
            if hi is not None:
                modes[f"{metric} > {hi:g}"] = np.asarray((v > hi).any(axis=1))
        modes[f"{metric} not computed"] = np.isnan(v).any(axis=1)
    for mask in modes.values():
        ok &= ~mask
    return ok, modes


def _frame(
    draws: Mapping[str, NDArray[np.float64]],
    computed: Mapping[str, NDArray[Any]],
    ok: NDArray[np.bool_],
) -> pd.DataFrame:
    """The samples as a table: the parameters, each metric (``zeta_1``, ``zeta_2`` per mode), ``passed``."""
    import pandas as pd

    columns: dict[str, Any] = dict(draws)
    for name, v in computed.items():
        flat = v.reshape(len(ok), -1)
        if v.ndim == 1:
            columns[name] = v
        else:
            for i in range(flat.shape[1]):
                columns[f"{name}_{i + 1}"] = flat[:, i]
    columns["passed"] = ok
    return pd.DataFrame(columns)


def _influence(
    draws: Mapping[str, NDArray[np.float64]],
    ok: NDArray[np.bool_],
    modes: Mapping[str, NDArray[np.bool_]],
) -> tuple[pd.DataFrame, tuple[tuple[str, float], ...]]:
    import pandas as pd

    failing = int((~ok).sum())
    rows: dict[str, dict[str, float]] = {}
    for name, x in draws.items():
        spread = float(np.std(x))
        row: dict[str, float] = {}
        score = 0.0
        for mode, mask in modes.items():
            count = int(mask.sum())
            if not count:
                continue
            rest = ~mask
            d = (
                (float(x[mask].mean()) - float(x[rest].mean())) / spread
                if spread and rest.any()
                else 0.0  # a mode every set fails: no parameter within its law explains it
            )
            row[mode] = d
            score += count / failing * abs(d)
        row["score"] = score
        rows[name] = row
    frame = pd.DataFrame.from_dict(rows, orient="index")
    if "score" in frame:
        frame = frame.sort_values("score", ascending=False, kind="stable")
    ranking = tuple((str(p), float(s)) for p, s in frame["score"].items()) if failing else ()
    return frame, ranking


def monte_carlo(
    model: Any,
    params: Mapping[str, Distribution],
    n: int = 100_000,
    *,
    spec: Mapping[str, Any],
    seed: int | None = None,
    method: str = "random",
    metrics: Sequence[str] = (),
    confidence: float = 0.95,
    input: str | None = None,
    output: str | None = None,
    values: Mapping[str, float] | None = None,
    engine: str = "numpy",
    chunk: int | None = None,
    progress: Any = None,
) -> MonteCarloResult:
    """The yield of a population of parameter sets against a spec, and the parameters that drive failures.

    Parameters
    ----------
    model : System, LinearModel or str
        What :func:`eomgen.sweep` accepts: a system, its linear model, a
        system file or a problem of the library.
    params : mapping of str to Distribution
        The uncertain parameters (``{"k": eg.normal(5e4, rel=0.05)}``); the
        others keep their nominal values (the system's, or ``values``).
    n : int
        The number of parameter sets (default 100,000).
    spec : mapping of str to (low, high)
        The metric ranges a set must meet (``{"zeta": (0.3, 0.7),
        "settling_time_2pct": (None, 1.0)}``); ``None`` leaves a side open.
        The metrics are those of :func:`eomgen.sweep`.
    seed : int, optional
        The seed; the same seed and arguments give the same answer.
    method : {"random", "sobol", "halton"}
        Pseudo-random samples, or scrambled quasi-random ones.
    metrics : sequence of str
        More metrics to keep in ``samples`` (not part of the spec).
    confidence : float
        The level of the yield's interval (default 0.95).
    input, output, values, engine, chunk, progress
        Passed to :func:`eomgen.sweep`.

    Returns
    -------
    MonteCarloResult
        The yield with its Wilson interval, the failure counts by mode, and
        the ranking of the parameters (see the module documentation).

    Raises
    ------
    StudyError
        For an empty spec or range, an unknown method, a count below 1 or a
        parameter without a distribution; :func:`eomgen.sweep` names an
        unknown parameter or metric.

    Examples
    --------
    ζ = c / (2√(km)) of the 4.9 suspension (m = 500 kg, k = 5e4 N/m) is in
    [0.2, 0.3] for c in [2000, 3000] N·s/m: with c uniform on [1000, 3000],
    half the population.

    >>> import eomgen as eg
    >>> r = eg.monte_carlo(eg.problem("4.9"), {"c": eg.uniform(1000, 3000)}, n=2**14,
    ...                    spec={"zeta": (0.2, 0.3)}, seed=7, method="sobol")
    >>> r.ci[0] < 0.5 < r.ci[1], round(r.rate, 2)
    (True, 0.5)
    """
    from eomgen.study.sensitivity import loaded
    from eomgen.study.sweep import sweep

    if not 0 < confidence < 1:
        msg = f"monte_carlo: the confidence must be between 0 and 1, got {confidence!r}"
        raise StudyError(msg)
    bounds = _bounds(spec)
    count = _count(n)
    _, used_seed = _generator(seed)
    draws = sample(params, count, seed=used_seed, method=method)
    wanted = list(dict.fromkeys([*bounds, *metrics]))
    result = sweep(
        loaded(model),
        draws,
        wanted,
        input=input,
        output=output,
        values=values,
        engine=engine,
        chunk=chunk,
        progress=progress,
    )
    computed = {name: np.asarray(result[name]) for name in wanted}
    ok, modes = _modes(computed, bounds)
    passed = int(ok.sum())
    influence, ranking = _influence(draws, ok, modes)
    table = _frame(draws, computed, ok)
    table.attrs["units"] = dict(result.units)
    return MonteCarloResult(
        n=count,
        passed=passed,
        rate=passed / count,
        ci=wilson(passed, count, confidence),
        confidence=confidence,
        method=method,
        seed=used_seed,
        spec=bounds,
        failures={mode: int(mask.sum()) for mode, mask in modes.items()},
        ranking=ranking,
        influence=influence,
        samples=table,
        distributions=dict(params),
    )
