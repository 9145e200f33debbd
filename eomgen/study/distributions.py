"""Distributions of uncertain parameters for tolerance studies, wrapping :mod:`scipy.stats`.

A :class:`Distribution` is a frozen description (its family and the numbers
that define it) with the inverse CDF :meth:`Distribution.ppf`, through which
:func:`eomgen.monte_carlo` maps uniform points (pseudo-random or
quasi-random) to parameter values. The families take the numbers an
engineer states on a drawing:

* :func:`normal` ``(mean, sd=... | rel=...)``: a normal law, its standard
  deviation absolute or relative to the mean;
* :func:`uniform` ``(lo, hi)``: every value between the limits alike;
* :func:`lognormal` ``(mean, sd=... | rel=...)``: a positive quantity whose
  logarithm is normal, given by the **mean and standard deviation of the
  quantity itself** (not of its logarithm), so ``lognormal(5e4, rel=0.05)``
  and ``normal(5e4, rel=0.05)`` have the same mean and spread;
* :func:`triangular` ``(lo, mode, hi)``;
* :func:`tol` ``(nominal, pct)``: a tolerance band ``nominal ± pct %``. It is
  **uniform over the band** by default (a band is a guarantee of limits, not
  a statement of a spread: uniform is the least-informed law that respects
  it, and the conservative one for a yield); ``tol(..., law="normal")``
  takes the band as three standard deviations (3σ = pct %, 99.73 % of the
  parts inside it). ``eomgen montecarlo --tol k=5%`` means ``tol(k, 5)``.

Examples
--------
>>> d = tol(5e4, 5)
>>> d
uniform(47500, 52500)
>>> float(d.ppf(0.5)), float(d.mean), float(d.sd) == 2500 / 3**0.5
(50000.0, 50000.0, True)
>>> normal(10, rel=0.1).sd
1.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from eomgen.errors import StudyError

if TYPE_CHECKING:  # pragma: no cover
    from numpy.typing import ArrayLike, NDArray

__all__ = ["LAWS", "Distribution", "lognormal", "normal", "tol", "triangular", "uniform"]

#: The laws a tolerance band may be read as (:func:`tol`).
LAWS = ("uniform", "normal")


def _number(value: object, what: str) -> float:
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        msg = f"{what}: expected a number, got {value!r}"
        raise StudyError(msg) from None
    if not math.isfinite(x):
        msg = f"{what}: expected a finite number, got {value!r}"
        raise StudyError(msg)
    return x


@dataclass(frozen=True, slots=True)
class Distribution:
    """A distribution of one parameter: its family and defining numbers, and scipy's law.

    Build one with :func:`normal`, :func:`uniform`, :func:`lognormal`,
    :func:`triangular` or :func:`tol`.

    Attributes
    ----------
    family : str
        ``"normal"``, ``"uniform"``, ``"lognormal"`` or ``"triangular"``.
    args : tuple of float
        The numbers as given: ``(mean, sd)``, ``(lo, hi)``, ``(mean, sd)``,
        ``(lo, mode, hi)``.

    Examples
    --------
    >>> d = triangular(1, 2, 4)
    >>> float(d.ppf(0.0)), float(d.ppf(1.0)), round(float(d.mean), 6)
    (1.0, 4.0, 2.333333)
    """

    family: str
    args: tuple[float, ...]

    @property
    def law(self) -> Any:
        """The frozen :mod:`scipy.stats` distribution.

        Examples
        --------
        >>> round(float(normal(0, sd=1).law.cdf(1.96)), 4)
        0.975
        """
        from scipy import stats

        match self.family:
            case "normal":
                mean, sd = self.args
                return stats.norm(loc=mean, scale=sd)
            case "uniform":
                lo, hi = self.args
                return stats.uniform(loc=lo, scale=hi - lo)
            case "lognormal":
                mu, sigma = _log_parameters(*self.args)
                return stats.lognorm(s=sigma, scale=math.exp(mu))
            case "triangular":
                lo, mode, hi = self.args
                return stats.triang(c=(mode - lo) / (hi - lo), loc=lo, scale=hi - lo)
        msg = f"unknown distribution family {self.family!r}"  # pragma: no cover
        raise StudyError(msg)  # pragma: no cover

    def ppf(self, u: ArrayLike) -> NDArray[np.float64]:
        """The inverse CDF: the values below which fractions ``u`` of the population lie.

        Examples
        --------
        >>> uniform(2, 4).ppf([0, 0.25, 1])
        array([2. , 2.5, 4. ])
        """
        return np.asarray(self.law.ppf(np.asarray(u, dtype=float)), dtype=float)

    @property
    def mean(self) -> float:
        """The mean of the distribution."""
        return float(self.law.mean())

    @property
    def sd(self) -> float:
        """The standard deviation of the distribution."""
        return float(self.law.std())

    @property
    def support(self) -> tuple[float, float]:
        """The smallest and largest values the distribution takes (infinite for normal tails).

        Examples
        --------
        >>> normal(1, sd=1).support
        (-inf, inf)
        """
        lo, hi = self.law.support()
        return float(lo), float(hi)

    def __repr__(self) -> str:
        shown = ", ".join(f"{a:.6g}" for a in self.args)
        if self.family in ("normal", "lognormal"):
            shown = f"{self.args[0]:.6g}, sd={self.args[1]:.6g}"
        return f"{self.family}({shown})"


def _spread(mean: float, sd: float | None, rel: float | None, what: str) -> float:
    if (sd is None) == (rel is None):
        msg = f"{what}: give the spread as sd= or as rel=, one of them"
        raise StudyError(msg)
    if sd is not None:
        spread = _number(sd, f"{what}: sd")
    else:
        spread = _number(rel, f"{what}: rel") * abs(mean)
    if spread <= 0:
        msg = f"{what}: the standard deviation must be above 0, got {spread:g}"
        raise StudyError(msg)
    return spread


def _log_parameters(mean: float, sd: float) -> tuple[float, float]:
    """The mean and standard deviation of ln X for X lognormal with this mean and sd."""
    sigma2 = math.log1p((sd / mean) ** 2)
    return math.log(mean) - sigma2 / 2, math.sqrt(sigma2)


def normal(mean: float, sd: float | None = None, *, rel: float | None = None) -> Distribution:
    """A normal distribution of mean ``mean`` and standard deviation ``sd`` (or ``rel * |mean|``).

    Raises
    ------
    StudyError
        When neither or both spreads are given, or the spread is not above 0.

    Examples
    --------
    >>> normal(5e4, rel=0.05)
    normal(50000, sd=2500)
    >>> normal(1, sd=-1)
    Traceback (most recent call last):
      ...
    eomgen.errors.StudyError: normal: the standard deviation must be above 0, got -1
    """
    m = _number(mean, "normal: mean")
    return Distribution("normal", (m, _spread(m, sd, rel, "normal")))


def uniform(lo: float, hi: float) -> Distribution:
    """A uniform distribution on ``[lo, hi]``.

    Raises
    ------
    StudyError
        When ``hi`` is not above ``lo``.

    Examples
    --------
    >>> float(uniform(500, 5000).mean)
    2750.0
    >>> uniform(2, 1)
    Traceback (most recent call last):
      ...
    eomgen.errors.StudyError: uniform: the upper limit 1 must be above the lower limit 2
    """
    a, b = _number(lo, "uniform: lo"), _number(hi, "uniform: hi")
    if not b > a:
        msg = f"uniform: the upper limit {b:g} must be above the lower limit {a:g}"
        raise StudyError(msg)
    return Distribution("uniform", (a, b))


def lognormal(mean: float, sd: float | None = None, *, rel: float | None = None) -> Distribution:
    """A lognormal distribution with this mean and standard deviation (of the quantity, not its log).

    With :math:`\\sigma^2 = \\ln(1 + (sd/mean)^2)` and
    :math:`\\mu = \\ln(mean) - \\sigma^2/2`, :math:`\\ln X` is normal
    :math:`(\\mu, \\sigma)`; the median is :math:`e^\\mu`.

    Raises
    ------
    StudyError
        When the mean is not above 0, or the spread is not given once and above 0.

    Examples
    --------
    >>> d = lognormal(5e4, rel=0.05)
    >>> round(d.mean), round(d.sd)
    (50000, 2500)
    """
    m = _number(mean, "lognormal: mean")
    if m <= 0:
        msg = f"lognormal: the mean must be above 0, got {m:g}"
        raise StudyError(msg)
    return Distribution("lognormal", (m, _spread(m, sd, rel, "lognormal")))


def triangular(lo: float, mode: float, hi: float) -> Distribution:
    """A triangular distribution from ``lo`` to ``hi``, most likely at ``mode``.

    Raises
    ------
    StudyError
        Unless ``lo <= mode <= hi`` and ``lo < hi``.

    Examples
    --------
    >>> float(triangular(0, 0, 1).ppf(0.75))
    0.5
    """
    a, c, b = (_number(v, f"triangular: {w}") for v, w in ((lo, "lo"), (mode, "mode"), (hi, "hi")))
    if not (a <= c <= b and a < b):
        msg = f"triangular: expected lo <= mode <= hi with lo < hi, got ({a:g}, {c:g}, {b:g})"
        raise StudyError(msg)
    return Distribution("triangular", (a, c, b))


def tol(nominal: float, pct: float, *, law: str = "uniform") -> Distribution:
    """A tolerance band ``nominal ± pct %``: uniform over it, or normal with 3σ = ``pct`` %.

    Parameters
    ----------
    nominal : float
        The nominal value (not 0).
    pct : float
        The half-width of the band in per cent of ``|nominal|``, above 0 and below 100.
    law : {"uniform", "normal"}
        ``"uniform"`` (default): every value in the band alike; ``"normal"``:
        mean ``nominal`` and standard deviation ``pct/3 %`` of it.

    Raises
    ------
    StudyError
        For a zero nominal, a band not between 0 and 100 %, or an unknown law.

    Examples
    --------
    >>> tol(2000, 10)
    uniform(1800, 2200)
    >>> tol(2000, 6, law="normal")
    normal(2000, sd=40)
    >>> tol(2000, 120)
    Traceback (most recent call last):
      ...
    eomgen.errors.StudyError: tol: the tolerance must be above 0 % and below 100 %, got 120 %
    """
    x = _number(nominal, "tol: nominal")
    p = _number(pct, "tol: pct")
    if x == 0:
        msg = "tol: a tolerance in per cent needs a nominal value other than 0"
        raise StudyError(msg)
    if not 0 < p < 100:
        msg = f"tol: the tolerance must be above 0 % and below 100 %, got {p:g} %"
        raise StudyError(msg)
    half = abs(x) * p / 100
    match law:
        case "uniform":
            return Distribution("uniform", (x - half, x + half))
        case "normal":
            return Distribution("normal", (x, half / 3))
    msg = f"tol: unknown law {law!r} (laws: {', '.join(LAWS)})"
    raise StudyError(msg)
