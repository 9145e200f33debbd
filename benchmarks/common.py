"""Shared pieces of the benchmark scripts: the N-mass chain every benchmark measures."""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time


def chain(n: int):
    """Return the N-mass chain: each mass with a spring and a damper to its neighbour, F on the last."""
    import eomgen as eg

    els, prev = [], eg.GROUND
    for i in range(1, n + 1):
        els += [
            eg.Mass(f"m{i}", at=f"x{i}"),
            eg.Spring(f"k{i}", between=(prev, f"x{i}")),
            eg.Damper(f"c{i}", between=(prev, f"x{i}")),
        ]
        prev = f"x{i}"
    els.append(eg.Force("F", at=f"x{n}"))
    return eg.System(f"chain of {n}", tuple(els))


def growth(rows: list[tuple[int, float]]) -> float:
    """Least-squares slope of log t against log N."""
    xs = [math.log(n) for n, _ in rows]
    ys = [math.log(t) for _, t in rows]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sum(
        (x - mx) ** 2 for x in xs
    )


def setup(doc: str, quick_help: str) -> argparse.Namespace:
    """Parse ``--quick`` and ``--threads``; set the BLAS thread count before numpy loads."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--quick", action="store_true", help=quick_help)
    p.add_argument(
        "--threads", type=int, default=1, help="BLAS threads (default 1: small matrices)"
    )
    args = p.parse_args()
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = str(args.threads)  # before numpy is imported
    return args


def timed(f, repeats: int) -> tuple[float, object]:
    """Return the median time of ``repeats`` calls of ``f`` (after one warm-up) and its result."""
    out = f()  # warm-up (imports, caches)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out
