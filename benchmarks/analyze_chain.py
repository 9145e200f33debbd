"""``eomgen analyze`` of an N-mass chain: the path kernel against dense eigvals, then the whole command.

The chain is the one of the other scripts, with values: m_i, k_i, c_i varying
periodically along the chain (periods 7, 11, 5), F on m_N, output x_N.

Table 1, the kernel (``eomgen.numeric.kernels_large``), each N in a fresh process
with one BLAS thread, on the bound M, C, K of the chain:

  N          masses (2N poles)
  poles      seconds for ``path_poles``
  zeros      seconds for the zeros of x_N/F (``path_transfer`` given the poles)
  eigvals    seconds for ``scipy.linalg.eigvals`` of the 2N x 2N state matrix: the
             dense floor ("-" above --dense-max)
  ratio      (poles + zeros) / eigvals: below 1, the kernel is faster than the floor
  err        the largest distance of a pole from the nearest dense eigenvalue,
             relative to its size (and of a dense eigenvalue from the nearest pole)

After it: the growth exponent of poles + zeros (least-squares slope of log t
against log N for N >= 500; 2 is O(N^2)).

Table 2, the command: ``python -m eomgen analyze`` and ``derive`` on the chain's
TOML file, a fresh process each, timed from outside; the peak resident memory
is the children's ``ru_maxrss`` (the largest so far: the sizes ascend). Each run
is capped at --cap seconds (a capped run prints ">cap"); then the growth
exponent of analyze for N >= 200.

Usage: python benchmarks/analyze_chain.py [--quick] [--cap S] [--derive-max N]
       [--kernel-max N] [--dense-max N] [--kernel-only]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SIZES = (100, 200, 500, 1000, 2000)
KERNEL_SIZES = (200, 500, 1000, 2000, 4000)
ENV = {"PYTHONPATH": str(ROOT), "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}


def values(i: int) -> tuple[float, float, float]:
    """m_i, k_i, c_i of the chain (i from 1)."""
    return 1 + 0.1 * (i % 7), 1000.0 + 37 * (i % 11), 2 + 0.3 * (i % 5)


def chain_toml(n: int) -> str:
    """The N-mass chain as a system file with values."""
    out = [f'[system]\nname = "chain{n}"\noutputs = ["x{n}"]\n\n[parameters]']
    for i in range(1, n + 1):
        m, k, c = values(i)
        out.append(f'm{i} = "{m} kg"\nk{i} = "{k:g} N/m"\nc{i} = "{c} N*s/m"')
    for i in range(1, n + 1):
        prev = "ground" if i == 1 else f"x{i - 1}"
        out += [
            f'[[elements]]\nkind = "mass"\nname = "m{i}"\nat = "x{i}"',
            f'[[elements]]\nkind = "spring"\nname = "k{i}"\nbetween = ["{prev}", "x{i}"]',
            f'[[elements]]\nkind = "damper"\nname = "c{i}"\nbetween = ["{prev}", "x{i}"]',
        ]
    out.append(f'[[elements]]\nkind = "force"\nname = "F"\nat = "x{n}"')
    return "\n".join(out) + "\n"


def kernel_child(n: int, dense: bool) -> None:
    """One row of table 1, printed as JSON (run in a child with one BLAS thread)."""
    import numpy as np
    import scipy.linalg as sl
    from scipy.spatial import cKDTree

    from eomgen.numeric.kernels_large import path_order, path_poles, path_transfer

    m, k, c = (np.array(v) for v in zip(*(values(i) for i in range(1, n + 1)), strict=True))
    M, K, C = np.diag(m), np.zeros((n, n)), np.zeros((n, n))
    for X, v in ((K, k), (C, c)):
        X[np.arange(n), np.arange(n)] += v
        X[np.arange(n - 1), np.arange(n - 1)] += v[1:]
        X[np.arange(n - 1), np.arange(1, n)] -= v[1:]
        X[np.arange(1, n), np.arange(n - 1)] -= v[1:]
    order = path_order(M, C, K)
    t0 = time.perf_counter()
    p = path_poles(M, C, K, order)
    t1 = time.perf_counter()
    H = path_transfer(M, C, K, order, n - 1, n - 1, poles=p)
    t2 = time.perf_counter()
    row = {"n": n, "poles": t1 - t0, "zeros": t2 - t1, "ok": p is not None and H is not None}
    if dense:
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-K / m[:, None], -C / m[:, None]]])
        del M, K, C
        t3 = time.perf_counter()
        w = sl.eigvals(A, overwrite_a=True, check_finite=False)
        row["eigvals"] = time.perf_counter() - t3
        if p is not None:

            def gap(a: np.ndarray, b: np.ndarray) -> float:
                dist, _ = cKDTree(np.column_stack([b.real, b.imag])).query(
                    np.column_stack([a.real, a.imag])
                )
                return float((dist / np.abs(a)).max())

            row["err"] = max(gap(p, w), gap(w, p))
    print(json.dumps(row))


def kernel_row(n: int, dense: bool, cap: float) -> dict[str, float] | None:
    """Run :func:`kernel_child` in a fresh process; None when capped or failed."""
    cmd = [sys.executable, __file__, "--child", str(n)] + ([] if dense else ["--no-dense"])
    try:
        out = subprocess.run(
            cmd,
            env={**os.environ, **ENV},
            capture_output=True,
            text=True,
            timeout=cap,
            check=True,
        )
    except (subprocess.TimeoutExpired, subprocess.CalledProcessError):
        return None
    row: dict[str, float] = json.loads(out.stdout.strip().splitlines()[-1])
    return row


def run(command: str, path: str, cap: float) -> tuple[float | None, float]:
    """Seconds (None when capped) and peak RSS (MB) of one ``eomgen`` process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t0 = time.perf_counter()
    try:
        subprocess.run(
            [sys.executable, "-m", "eomgen", command, path],
            env={**os.environ, **ENV},
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            timeout=cap,
            check=True,
        )
        seconds: float | None = time.perf_counter() - t0
    except subprocess.TimeoutExpired:
        seconds = None
    rss = max(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, before) / 1024
    return seconds, rss


def slope(points: list[tuple[int, float]]) -> float | None:
    """Least-squares slope of log t against log N."""
    if len(points) < 2:
        return None
    xy = [(math.log(n), math.log(t)) for n, t in points]
    mx = sum(x for x, _ in xy) / len(xy)
    my = sum(y for _, y in xy) / len(xy)
    return sum((x - mx) * (y - my) for x, y in xy) / sum((x - mx) ** 2 for x, _ in xy)


def kernel_table(sizes: tuple[int, ...], dense_max: int, cap: float, since: int) -> None:
    print(f"{'N':>6} | {'poles':>7} | {'zeros':>7} | {'eigvals':>8} | {'ratio':>6} | {'err':>8}")
    times: list[tuple[int, float]] = []
    for n in sizes:
        row = kernel_row(n, n <= dense_max, cap)
        if row is None or not row["ok"]:
            print(f"{n:>6} | {'failed' if row else f'>{cap:.0f}':>7} |", flush=True)
            continue
        both = row["poles"] + row["zeros"]
        times.append((n, both))
        dense = f"{row['eigvals']:.2f}" if "eigvals" in row else "-"
        ratio = f"{both / row['eigvals']:.3f}" if "eigvals" in row else "-"
        err = f"{row['err']:.1e}" if "err" in row else "-"
        print(
            f"{n:>6} | {row['poles']:>7.2f} | {row['zeros']:>7.2f} | {dense:>8} | {ratio:>6} | {err:>8}",
            flush=True,
        )
    s = slope([(n, t) for n, t in times if n >= since])
    if s is not None:
        print(f"growth exponent of poles + zeros (N >= {since}): {s:.2f}")


def command_table(sizes: tuple[int, ...], derive_max: int, cap: float, since: int) -> None:
    print(f"{'N':>6} | {'analyze':>8} | {'RSS':>6} | {'derive':>8} | {'RSS':>6}")
    times: list[tuple[int, float]] = []
    with tempfile.TemporaryDirectory() as folder:
        for n in sizes:
            path = os.path.join(folder, f"chain{n}.toml")
            Path(path).write_text(chain_toml(n))
            ta, ra = run("analyze", path, cap)
            td, rd = run("derive", path, cap) if n <= derive_max else (None, 0.0)
            show = lambda x: f">{cap:.0f}" if x is None else f"{x:.2f}"  # noqa: E731
            dshow = show(td) if n <= derive_max else "-"
            drss = f"{rd:.0f}" if n <= derive_max else "-"
            print(f"{n:>6} | {show(ta):>8} | {ra:>6.0f} | {dshow:>8} | {drss:>6}", flush=True)
            if ta is not None:
                times.append((n, ta))
    s = slope([(n, t) for n, t in times if n >= since])
    if s is not None:
        print(f"growth exponent of analyze (N >= {since}): {s:.2f}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="N = 20 and 40 only")
    p.add_argument("--cap", type=float, default=900.0, help="seconds per run (default 900)")
    p.add_argument("--derive-max", type=int, default=200, help="largest N for derive")
    p.add_argument("--kernel-max", type=int, default=4000, help="largest N for table 1")
    p.add_argument("--dense-max", type=int, default=4000, help="largest N for eigvals")
    p.add_argument("--kernel-only", action="store_true", help="table 1 only")
    p.add_argument("--child", type=int, help=argparse.SUPPRESS)
    p.add_argument("--no-dense", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.child is not None:
        kernel_child(args.child, not args.no_dense)
        return
    kernel_sizes = (
        (20, 40) if args.quick else tuple(n for n in KERNEL_SIZES if n <= args.kernel_max)
    )
    kernel_table(kernel_sizes, args.dense_max, args.cap, 20 if args.quick else 500)
    if not args.kernel_only:
        print()
        command_table(
            (20, 40) if args.quick else SIZES, args.derive_max, args.cap, 20 if args.quick else 200
        )


if __name__ == "__main__":
    main()
