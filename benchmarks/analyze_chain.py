"""``eomgen analyze`` and ``eomgen derive`` of an N-mass chain file: wall time and peak memory.

Each run is a fresh ``python -m eomgen`` process on a generated TOML file (the
chain of the other scripts, with values: m_i, k_i, c_i varying periodically
along the chain, F on m_N, output x_N), timed from outside; the peak resident
memory is the children's ``ru_maxrss`` (the largest so far: the sizes ascend). Columns:

  N          masses (the model has 2N states)
  analyze    seconds for ``eomgen analyze chain.toml``
  RSS        its peak resident memory, MB
  derive     seconds for ``eomgen derive chain.toml`` ("-" above --derive-max)
  RSS        its peak memory, MB

After the table: the growth exponent of analyze (least-squares slope of log t
against log N for N >= 200). Each run is capped at --cap seconds (a capped
run prints ">cap").

Usage: python benchmarks/analyze_chain.py [--quick] [--cap S] [--derive-max N]
"""

from __future__ import annotations

import argparse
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


def chain_toml(n: int) -> str:
    """The N-mass chain as a system file with values."""
    out = [f'[system]\nname = "chain{n}"\noutputs = ["x{n}"]\n\n[parameters]']
    for i in range(1, n + 1):
        out.append(
            f'm{i} = "{1 + 0.1 * (i % 7)} kg"\nk{i} = "{1000 + 37 * (i % 11)} N/m"\n'
            f'c{i} = "{2 + 0.3 * (i % 5)} N*s/m"'
        )
    for i in range(1, n + 1):
        prev = "ground" if i == 1 else f"x{i - 1}"
        out += [
            f'[[elements]]\nkind = "mass"\nname = "m{i}"\nat = "x{i}"',
            f'[[elements]]\nkind = "spring"\nname = "k{i}"\nbetween = ["{prev}", "x{i}"]',
            f'[[elements]]\nkind = "damper"\nname = "c{i}"\nbetween = ["{prev}", "x{i}"]',
        ]
    out.append(f'[[elements]]\nkind = "force"\nname = "F"\nat = "x{n}"')
    return "\n".join(out) + "\n"


def run(command: str, path: str, cap: float) -> tuple[float | None, float]:
    """Seconds (None when capped) and peak RSS (MB) of one ``eomgen`` process."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OPENBLAS_NUM_THREADS": "1"}
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t0 = time.perf_counter()
    try:
        subprocess.run(
            [sys.executable, "-m", "eomgen", command, path],
            env=env,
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


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="N = 20 and 40 only")
    p.add_argument("--cap", type=float, default=900.0, help="seconds per run (default 900)")
    p.add_argument("--derive-max", type=int, default=200, help="largest N for derive")
    args = p.parse_args()
    sizes = (20, 40) if args.quick else SIZES
    print(f"{'N':>6} | {'analyze':>8} | {'RSS':>6} | {'derive':>8} | {'RSS':>6}")
    times: list[tuple[int, float]] = []
    with tempfile.TemporaryDirectory() as folder:
        for n in sizes:
            path = os.path.join(folder, f"chain{n}.toml")
            Path(path).write_text(chain_toml(n))
            ta, ra = run("analyze", path, args.cap)
            td, rd = run("derive", path, args.cap) if n <= args.derive_max else (None, 0.0)
            show = lambda x: f">{args.cap:.0f}" if x is None else f"{x:.2f}"  # noqa: E731
            dshow = show(td) if n <= args.derive_max else "-"
            drss = f"{rd:.0f}" if n <= args.derive_max else "-"
            print(f"{n:>6} | {show(ta):>8} | {ra:>6.0f} | {dshow:>8} | {drss:>6}", flush=True)
            if ta is not None:
                times.append((n, ta))
    big = [(math.log(n), math.log(t)) for n, t in times if n >= 200]
    if len(big) >= 2:
        mx = sum(x for x, _ in big) / len(big)
        my = sum(y for _, y in big) / len(big)
        slope = sum((x - mx) * (y - my) for x, y in big) / sum((x - mx) ** 2 for x, _ in big)
        print(f"growth exponent of analyze (N >= 200): {slope:.2f}")


if __name__ == "__main__":
    main()
