"""Engines that run a sweep's plan: NumPy chunk by chunk, or the same chunks as Dask tasks.

Both engines split the flat parameter sets into the same chunks and evaluate
each chunk with the same code (:meth:`eomgen.study.sweep.Plan.evaluate`), so
their results are equal bit for bit. The Dask engine builds one ``dask.array``
over the chunk boundaries and ``map_blocks`` the evaluation over it — one task
per chunk, never one per parameter set — and computes it on whatever scheduler
is active: the threaded default, or a ``distributed.Client`` the user has
connected. A grid travels as its axes (each task computes its own sets from its
flat index range); samples travel as their arrays. Dask is imported only here,
only when asked for.

Examples
--------
>>> import eomgen as eg
>>> from eomgen.study.sweep import Plan, Spec, grid
>>> from eomgen.study.kernels import Context, metric_kernel
>>> from eomgen.study.model import prepare
>>> m = prepare(eg.problem("4.9"))
>>> spec = Spec.of(grid(c=[1e3, 2e3, 4e3]))
>>> k = metric_kernel(m, "zeta", spec.names)
>>> plan = Plan(spec, Context.of(m), (k,), m.fixed(spec.names, None))
>>> [a.ravel().tolist() for a in run(plan, "numpy", 2, None)]
[[0.1, 0.2, 0.4]]
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from eomgen.errors import ModelError

__all__ = ["chunks", "run"]


def chunks(size: int, chunk: int) -> list[tuple[int, int]]:
    """The ``(start, stop)`` of each chunk of ``size`` sets.

    Examples
    --------
    >>> chunks(5, 2)
    [(0, 2), (2, 4), (4, 5)]
    """
    return [(a, min(a + chunk, size)) for a in range(0, size, chunk)]


def run(
    plan: Any, engine: str, chunk: int, progress: bool | Callable[[int, int], None] | None
) -> list[np.ndarray]:
    """Evaluate ``plan`` with ``engine``: one flat array per kernel, ``(n_sets, *kernel.shape)``."""
    if engine == "dask":
        return _dask(plan, chunk, progress)
    return _numpy(plan, chunk, progress)


def _reporter(progress: bool | Callable[[int, int], None] | None, total: int) -> Any:
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:  # pragma: no cover - tqdm is optional
            return None, None
        bar = tqdm(total=total, unit="sets", unit_scale=True, desc="sweep")

        def update(done: int, _total: int) -> None:
            bar.n = done
            bar.refresh()

        return update, bar
    return (progress or None), None


def _numpy(
    plan: Any, chunk: int, progress: bool | Callable[[int, int], None] | None
) -> list[np.ndarray]:
    size = plan.spec.size
    out = [np.empty((size, *k.shape), dtype=k.dtype) for k in plan.kernels]
    report, bar = _reporter(progress, size)
    try:
        for start, stop in chunks(size, chunk):
            for target, values in zip(out, plan.evaluate(start, stop), strict=True):
                target[start:stop] = values
            if report is not None:
                report(stop, size)
    finally:
        if bar is not None:
            bar.close()
    return out


def _block(plan: Any, bounds: np.ndarray) -> np.ndarray:
    """One task: the kernels on the sets ``bounds[0, 0]:bounds[0, 1]``, packed as float columns."""
    start, stop = int(bounds[0, 0]), int(bounds[0, 1])
    cols = []
    for k, v in zip(plan.kernels, plan.evaluate(start, stop), strict=True):
        v = v.reshape(stop - start, -1)
        cols.append(np.concatenate([v.real, v.imag], axis=1) if k.dtype.kind == "c" else v)
    return np.concatenate(cols, axis=1) if cols else np.zeros((stop - start, 0))


def _dask(
    plan: Any, chunk: int, progress: bool | Callable[[int, int], None] | None
) -> list[np.ndarray]:
    try:
        import dask
        import dask.array as da
    except ImportError:
        msg = "engine='dask' needs Dask: pip install 'eomgen[dask]'"
        raise ModelError(msg) from None
    size = plan.spec.size
    parts = chunks(size, chunk)
    widths = [
        int(np.prod(k.shape, dtype=np.int64)) * (2 if k.dtype.kind == "c" else 1)
        for k in plan.kernels
    ]
    bounds = da.from_array(np.array(parts, dtype=np.int64).reshape(-1, 2), chunks=(1, 2))
    # the plan goes into the graph once (dask.delayed), not once per task
    shared = dask.delayed(plan, pure=True, traverse=False)
    packed = da.map_blocks(
        _block,
        shared,
        bounds,
        dtype=float,
        chunks=(tuple(b - a for a, b in parts), (sum(widths),)),
        meta=np.empty((0, 0)),
    )
    (table,) = dask.compute(packed)
    report, bar = _reporter(progress, size)
    if report is not None:
        report(size, size)
    if bar is not None:
        bar.close()
    out, col = [], 0
    for k, w in zip(plan.kernels, widths, strict=True):
        v = table[:, col : col + w]
        col += w
        if k.dtype.kind == "c":
            z = np.empty((size, w // 2), dtype=complex)
            z.real, z.imag = v[:, : w // 2], v[:, w // 2 :]
            v = z
        out.append(np.ascontiguousarray(v).reshape(size, *k.shape))
    return out
