"""Drawing every system file: the schematic and all FBDs, after the derivation.

For each file in systems/: the time to derive by Newton (not part of the
drawing), then to lay out and render the schematic to SVG, and all of its
free-body diagrams to SVG. The target (issue 12) is under 0.2 s for a file's
drawings once the derivation exists; the last column is the ratio to that.

    python benchmarks/draw.py          # every file, best of 3
    python benchmarks/draw.py --quick  # two files, one run (CI smoke check)
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import eomgen as eg
from eomgen.present.draw import draw, fbd_svgs

ROOT = Path(__file__).resolve().parents[1]
TARGET = 0.2


def best(fn, runs: int) -> float:
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return min(out)


def main(argv: list[str]) -> int:
    quick = "--quick" in argv
    files = sorted((ROOT / "systems").glob("*.toml"))
    if quick:
        files = files[:2]
    runs = 1 if quick else 3
    print(
        f"{'file':28} | {'derive':>8} | {'schematic':>10} | {'FBDs':>8} | {'drawings':>9} | "
        f"{'/target':>8}"
    )
    worst = 0.0
    for f in files:
        system = eg.load(f)
        t0 = time.perf_counter()
        d = eg.derive(system, method=eg.newton)
        t_derive = time.perf_counter() - t0
        t_s = best(lambda: draw(system).svg(), runs)  # noqa: B023
        t_f = best(lambda: fbd_svgs(d), runs)  # noqa: B023
        total = t_s + t_f
        worst = max(worst, total)
        print(
            f"{f.stem:28} | {t_derive:8.3f} | {t_s:10.4f} | {t_f:8.4f} | {total:9.4f} | "
            f"{total / TARGET:8.2f}"
        )
    print(f"worst file: {worst:.4f} s = {worst / TARGET:.2f} of the 0.2 s target")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
