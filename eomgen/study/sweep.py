"""Design sweeps: metrics of a symbolic model over grids or samples of parameter values.

``eg.sweep(model, params, metrics, *, output=None, input=None, values=None,
engine="numpy", chunk=None, progress=None) -> SweepResult``

**Grid or samples.** ``eg.grid(k=..., c=...)`` is a grid: every combination,
one dimension per parameter (named after it, in the order given), the values
as its coordinate. A plain mapping is taken as NumPy broadcasts it: 1-D arrays
of one common length are *samples* (one dimension ``"sample"``; a pandas
``DataFrame`` works the same way), N-D arrays broadcast to their common shape
(dimensions ``axis_0``, ``axis_1``, ...), scalars are fixed values. 1-D arrays
of different lengths are refused (a grid must be asked for with ``eg.grid``,
so a mistyped length never silently becomes a grid of all combinations).
``eg.span(start, stop, count, log=False)`` gives evenly (or log-) spaced values.

Parameters not swept take ``values=`` (numbers in SI or strings with units)
or the values declared in the system. Swept values are numbers in SI.

Examples
--------
>>> import eomgen as eg
>>> r = eg.sweep(eg.problem("4.9"), eg.grid(k=eg.span(2e4, 8e4, 4), c=[1e3, 2e3]),
...              ["zeta", "settling_time_2pct"])
>>> r.dims, r.shape, r["zeta"].shape
(('k', 'c'), (4, 2), (4, 2, 1))
>>> r["zeta"][:, 1, 0].round(3).tolist()
[0.316, 0.224, 0.183, 0.158]
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from eomgen.errors import ModelError
from eomgen.study.kernels import Context, Kernel, metric_kernel
from eomgen.study.model import prepare
from eomgen.study.results import SweepResult

__all__ = ["DEFAULT_CHUNK", "Grid", "Span", "Spec", "grid", "span", "sweep"]

#: Parameter sets evaluated together (and one Dask task's share): 2**18, about 2.6e5.
DEFAULT_CHUNK = 2**18


@dataclass(frozen=True)
class Span:
    """``count`` values from ``start`` to ``stop`` (see :func:`span`); checked when used."""

    start: float
    stop: float
    count: int
    log: bool = False

    def values(self, name: str) -> np.ndarray:
        """The values, or a :class:`~eomgen.errors.ModelError` naming parameter ``name``."""
        if isinstance(self.count, bool) or not float(self.count).is_integer():
            msg = f"parameter {name!r}: the count must be a whole number, not {self.count!r}"
            raise ModelError(msg)
        if self.count < 0:
            msg = f"parameter {name!r}: negative count {int(self.count)}"
            raise ModelError(msg)
        if self.count == 0:
            msg = f"parameter {name!r}: empty range (count 0)"
            raise ModelError(msg)
        if not (np.isfinite(self.start) and np.isfinite(self.stop)):
            msg = f"parameter {name!r}: the range {self.start}..{self.stop} is not finite"
            raise ModelError(msg)
        if self.log:
            if self.start <= 0 or self.stop <= 0:
                msg = f"parameter {name!r}: a log range needs positive ends, not {self.start}..{self.stop}"
                raise ModelError(msg)
            return np.geomspace(self.start, self.stop, int(self.count))
        return np.linspace(self.start, self.stop, int(self.count))


def span(start: float, stop: float, count: int, *, log: bool = False) -> Span:
    """Return ``count`` evenly spaced values from ``start`` to ``stop`` (both included).

    Parameters
    ----------
    start, stop : float
        The ends (SI).
    count : int
        How many values (at least 1).
    log : bool, optional
        Spaced evenly in the logarithm (``numpy.geomspace``) instead.

    Examples
    --------
    >>> span(1.0, 100.0, 3, log=True).values("k").tolist()
    [1.0, 10.0, 100.0]
    >>> span(1.0, 2.0, -5).values("k")
    Traceback (most recent call last):
      ...
    eomgen.errors.ModelError: parameter 'k': negative count -5
    """
    return Span(float(start), float(stop), count, log)


@dataclass(frozen=True)
class Grid:
    """Every combination of the values of each parameter (see :func:`grid`)."""

    axes: tuple[tuple[str, Any], ...]


def grid(**axes: Any) -> Grid:
    """Return a grid over the parameters: one dimension per keyword, in order.

    Parameters
    ----------
    **axes : array-like or Span
        Each parameter's values (1-D).

    Examples
    --------
    >>> g = grid(k=[1e4, 2e4, 3e4], c=span(500, 5000, 10))
    >>> Spec.of(g).shape
    (3, 10)
    """
    return Grid(tuple(axes.items()))


def _values(name: str, value: Any, *, one_d: bool) -> np.ndarray:
    if isinstance(value, Span):
        return value.values(name)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        msg = f"parameter {name!r}: values must be numbers (SI), not {type(value).__name__}"
        raise ModelError(msg) from None
    if one_d and arr.ndim != 1:
        msg = f"parameter {name!r}: a grid axis must be 1-D (got shape {arr.shape})"
        raise ModelError(msg)
    if arr.size == 0:
        msg = f"parameter {name!r}: empty range (no values)"
        raise ModelError(msg)
    return arr


@dataclass(frozen=True)
class Spec:
    """Where the parameter sets are: a grid (axes) or broadcast arrays, flattened in C order."""

    names: tuple[str, ...]
    dims: tuple[str, ...]
    shape: tuple[int, ...]
    axes: tuple[np.ndarray, ...] | None  # a grid: one 1-D array per name (= dims)
    arrays: tuple[np.ndarray, ...] | None  # otherwise: flattened broadcast arrays
    coords: Mapping[str, tuple[tuple[str, ...], np.ndarray]]  # parameter -> (dims, values)

    @property
    def size(self) -> int:
        """The number of parameter sets."""
        return int(np.prod(self.shape, dtype=np.int64))

    @classmethod
    def of(cls, params: Grid | Mapping[str, Any]) -> Spec:
        """Read a grid or a mapping of arrays (see the module docstring)."""
        if isinstance(params, Grid):
            names = tuple(n for n, _ in params.axes)
            axes = tuple(_values(n, v, one_d=True) for n, v in params.axes)
            axis_coords = {n: ((n,), a) for n, a in zip(names, axes, strict=True)}
            return cls(names, names, tuple(a.size for a in axes), axes, None, axis_coords)
        if not hasattr(params, "items"):
            msg = f"params must be a mapping of names to values or eg.grid(...), not {type(params).__name__}"
            raise ModelError(msg)
        raw = {str(k): _values(str(k), v, one_d=False) for k, v in params.items()}
        if not raw:
            msg = "params: no parameter to sweep"
            raise ModelError(msg)
        swept = {k: a for k, a in raw.items() if a.ndim > 0}
        if swept and all(a.ndim == 1 for a in swept.values()):
            lengths = {k: a.size for k, a in swept.items()}
            if len(set(lengths.values())) > 1:
                listed = ", ".join(f"{k} ({n} values)" for k, n in lengths.items())
                msg = (
                    f"params: 1-D arrays of different lengths ({listed}); samples need one "
                    "length, and a grid of all combinations is eg.grid(...)"
                )
                raise ModelError(msg)
        try:
            shape = np.broadcast_shapes(*(a.shape for a in raw.values()))
        except ValueError:
            listed = ", ".join(f"{k} {a.shape}" for k, a in raw.items())
            msg = f"params: the arrays do not broadcast together ({listed})"
            raise ModelError(msg) from None
        dims = ("sample",) if len(shape) == 1 else tuple(f"axis_{i}" for i in range(len(shape)))
        names = tuple(raw)
        arrays = tuple(
            np.ascontiguousarray(np.broadcast_to(a, shape)).reshape(-1) for a in raw.values()
        )
        coords: dict[str, tuple[tuple[str, ...], np.ndarray]] = {
            k: ((), a) if a.ndim == 0 else (dims, np.broadcast_to(a, shape)) for k, a in raw.items()
        }
        return cls(names, dims, tuple(shape), None, arrays, coords)

    def block(self, start: int, stop: int) -> dict[str, np.ndarray]:
        """The parameter values of sets ``start:stop`` (flat C order), 1-D each."""
        if self.arrays is not None:
            return {n: a[start:stop] for n, a in zip(self.names, self.arrays, strict=True)}
        index = np.unravel_index(np.arange(start, stop), self.shape)
        return {n: a[i] for n, a, i in zip(self.names, self.axes, index, strict=True)}  # type: ignore[arg-type]


@dataclass(frozen=True)
class Plan:
    """Kernels and parameter sets: everything a worker needs to evaluate a block (picklable)."""

    spec: Spec
    context: Context
    kernels: tuple[Kernel, ...]
    fixed: Mapping[str, float]

    def evaluate(self, start: int, stop: int) -> list[np.ndarray]:
        """Each kernel's values on sets ``start:stop``: ``(stop - start, *kernel.shape)``."""
        from eomgen.study.kernels import Batch

        batch = Batch(self.context, self.spec.block(start, stop), self.fixed)
        batch.size = stop - start
        return [k.evaluate(batch) for k in self.kernels]


def sweep(
    model: Any,
    params: Grid | Mapping[str, Any],
    metrics: str | Sequence[str],
    *,
    output: str | None = None,
    input: str | None = None,
    values: Mapping[str, Any] | None = None,
    engine: str = "numpy",
    chunk: int | None = None,
    progress: bool | Callable[[int, int], None] | None = None,
) -> SweepResult:
    """Evaluate metrics of ``model`` over a grid or samples of parameter values.

    Parameters
    ----------
    model : System, LinearModel or TransferFunction
        The symbolic model (``eg.problem("4.9")``, ``eg.load(...)``).
    params : Grid or Mapping
        ``eg.grid(k=..., c=...)`` for all combinations, or a mapping of
        equal-length 1-D arrays (samples) or broadcastable arrays.
    metrics : str or sequence of str
        Names from :data:`eomgen.study.kernels.METRICS` (``"zeta"``,
        ``"peak_gain"``, ``"magnitude@10"``, ``"dc_gain[x2 - x1]"``, ...) or
        expressions in the parameters and scalar metrics (``"zeta_1*omega_n_1"``).
    output, input : str, optional
        The input–output pair of the pair metrics (defaults as ``eomgen analyze``).
    values : Mapping, optional
        Values of parameters that are not swept (else the declared values).
    engine : {"numpy", "dask"}
        ``"dask"`` evaluates the chunks as tasks on the active Dask scheduler
        (the threaded default, or a connected ``distributed.Client``); the
        results equal the NumPy engine's bit for bit.
    chunk : int, optional
        Parameter sets per evaluated block (default 2**18): bounds the memory.
    progress : bool or callable, optional
        ``True`` shows a tqdm bar (when tqdm is installed); a callable gets
        ``(done, total)`` after each chunk (the Dask engine calls it at the end).

    Returns
    -------
    SweepResult

    Raises
    ------
    ModelError
        An unknown parameter or metric, an empty range, a bad chunk or engine (named).

    Examples
    --------
    >>> import numpy as np
    >>> import eomgen as eg
    >>> r = eg.sweep(eg.problem("4.18"), {"k2": np.array([1e4, 2e4])}, ["omega_n", "peak_gain"])
    >>> r.dims, r["omega_n"].round(2).tolist()
    (('sample',), [[1.96, 101.98], [1.96, 144.22]])
    >>> eg.sweep(eg.problem("4.9"), {"kk": [1.0]}, ["zeta"])
    Traceback (most recent call last):
      ...
    eomgen.errors.ModelError: Car suspension: no parameter 'kk' (parameters: c, k, m)
    """
    from eomgen.study.engines import run

    metrics = [metrics] if isinstance(metrics, str) else list(metrics)
    if not metrics:
        msg = "sweep: no metric asked for"
        raise ModelError(msg)
    if engine not in ("numpy", "dask"):
        msg = f"sweep: unknown engine {engine!r} (numpy, dask)"
        raise ModelError(msg)
    size = DEFAULT_CHUNK if chunk is None else chunk
    if isinstance(size, bool) or not isinstance(size, int | np.integer) or size < 1:
        msg = f"sweep: chunk must be a positive whole number of parameter sets, not {chunk!r}"
        raise ModelError(msg)
    m = prepare(model, input=input, output=output)
    spec = Spec.of(params)
    fixed = m.fixed(spec.names, values)
    kernels = tuple(
        metric_kernel(m, name, spec.names, values=values) for name in dict.fromkeys(metrics)
    )
    plan = Plan(spec, Context.of(m), kernels, fixed)
    data = run(plan, engine, int(size), progress)
    return SweepResult.build(plan, data, m)
