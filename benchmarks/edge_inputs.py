"""Reading large inputs at the edge: a system file of N elements, a CSV of R rows.

Two tables. The first loads a spring network of N elements (N/3 masses, each
on a spring to the ground and a spring to another mass) from its TOML text:

  tomllib     the standard library's TOML parser
  rtoml       the Rust parser of the optional extra eomgen[fast] ("-" if absent)
  load        eomgen.model.declare.loads: the parser eomgen uses, the checks of
              every element, parameter and expression, and the System
  us/elem     load per element, in microseconds
  growth      load(N) / load(N/10): 10 when the cost is linear

The second reads the t, F, x columns of a CSV of R rows as ``eomgen identify``
does:

  careful     the line-by-line reader that names the line and column of a bad value
  read        eomgen.cli.identify.read_columns (numpy's C reader on a clean file,
              the careful reader otherwise)
  ratio       careful / read

Times are medians of --runs runs in one process (one run in --quick).

Usage: python benchmarks/edge_inputs.py [--quick] [--runs R]
"""

from __future__ import annotations

import io
import math
import os
import statistics
import sys
import tempfile
import time

from common import setup

NETWORKS = (1_000, 10_000, 100_000)
ROWS = (10_000, 100_000, 1_000_000)


def network(n: int) -> str:
    """The TOML text of a spring network of about ``n`` elements."""
    masses = max(n // 3, 2)
    parts = ['[system]\nname = "network"\n\n[parameters]\nm = "1 kg"\nk = "100 N/m"\n']
    for i in range(masses):
        parts.append(f'[[elements]]\nkind = "mass"\nname = "m{i}"\nm = "m"\nat = "x{i}"\n')
        parts.append(
            f'[[elements]]\nkind = "spring"\nname = "g{i}"\nk = "k"\nbetween = ["x{i}", "ground"]\n'
        )
        other = (i * 7919 + 1) % masses
        if other != i:
            parts.append(
                f'[[elements]]\nkind = "spring"\nname = "k{i}"\nk = "k"\n'
                f'between = ["x{i}", "x{other}"]\n'
            )
    return "\n".join(parts)


def csv_text(rows: int) -> str:
    out = io.StringIO()
    out.write("t,F,x\n")
    for i in range(rows):
        t = i * 1e-4
        out.write(f"{t:.6g},10,{0.2 * (1 - math.exp(-t)):.6g}\n")
    return out.getvalue()


def median(f, runs: int) -> float:
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    args = setup(__doc__, "sizes 100 and 1000, one run")
    runs = 1 if args.quick else 3
    import tomllib

    from eomgen.cli import identify
    from eomgen.model.declare import loads
    from eomgen.model.units import to_si

    to_si("1 kg", "mass")  # pint's registry, built once, outside the clock
    try:
        import rtoml
    except ImportError:
        rtoml = None
    sizes = (100, 1_000) if args.quick else NETWORKS
    print("| N | tomllib [s] | rtoml [s] | load [s] | us/elem | growth |")
    print("|---|---|---|---|---|---|")
    previous = None
    for n in sizes:
        text = network(n)
        count = text.count("[[elements]]")
        a = median(lambda text=text: tomllib.loads(text), runs)
        b = median(lambda text=text: rtoml.loads(text), runs) if rtoml else None
        c = median(lambda text=text: loads(text), runs)
        growth = f"{c / previous:.1f}" if previous else "-"
        shown = f"{b:.3f}" if b is not None else "-"
        print(f"| {count} | {a:.3f} | {shown} | {c:.3f} | {1e6 * c / count:.0f} | {growth} |")
        previous = c
    rows = (1_000, 10_000) if args.quick else ROWS
    print()
    print("| rows | careful [s] | read [s] | ratio |")
    print("|---|---|---|---|")
    folder = tempfile.mkdtemp()
    os.environ.setdefault("EOMGEN_MAX_DATA_SIZE", "1G")
    for r in rows:
        path = os.path.join(folder, f"rows{r}.csv")
        with open(path, "w") as f:
            f.write(csv_text(r))
        fast = median(lambda path=path: identify.read_columns(path, ["t", "F", "x"], "t"), runs)
        real = identify._fast_columns
        identify._fast_columns = lambda text, names: None  # force the careful reader
        try:
            slow = median(lambda path=path: identify.read_columns(path, ["t", "F", "x"], "t"), runs)
        finally:
            identify._fast_columns = real
        print(f"| {r} | {slow:.3f} | {fast:.3f} | {slow / fast:.1f} |")
        os.unlink(path)
    os.rmdir(folder)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
