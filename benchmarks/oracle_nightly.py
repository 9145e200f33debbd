"""Nightly-size run of the independent oracle: eomgen vs nodal impedance on random networks.

Draws seeded random networks (``tests/oracle/networks.py``) until ``--n``
comparison cases have run (default 100,000: about 2,500 networks), compares
eomgen's transfer functions, state-space realizations, characteristic
polynomials, orders, static responses and acceptance with the oracle
(``tests/oracle/nodal.py``) and prints the agreement counts by class: by route,
by network feature and by defect class, then the first disagreements of each
defect class with their networks (a minimal reproduction to start from).

A share of the networks (``--symbolic``, default 0.25) keep every parameter
symbolic, and of those some (``--radicals``, default 0.03) give the radii and
lever arms as square roots of symbols; the others give eomgen exact rational
values. A share of the networks (``--bodies``, default 0.3) also have rigid
bodies: bars with a pivot or free, pendulums hanging, standing and double,
massive pulleys fixed and movable, rolling disks (``random_network(seed,
bodies=True)``). Seeds start at ``--start`` (default 1,000,000, away from the
CI seeds).

Exit status: 1 when a disagreement falls outside the known defect classes
(``KNOWN``: issue 9's; ``FOUND``: found by the oracle), else 0.

Usage: python benchmarks/oracle_nightly.py [--n 100000] [--start S] [--symbolic F]
       [--radicals F] [--bodies F] [--jobs J] [--quick]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ORACLE = Path(__file__).resolve().parents[1] / "tests" / "oracle"


def _chunk(args: tuple[int, int, float, float, int, float]) -> list:
    start, count, symbolic, radical, timeout, bodies = args
    from agreement import safe_run
    from networks import random_network

    out = []
    for seed in range(start, start + count):
        u = (seed * 0.6180339887) % 1.0
        numbers, radicals = u >= symbolic, u < radical
        kind = "radical" if radicals else "rational" if numbers else "symbolic"
        with_bodies = (seed * 0.7548776662) % 1.0 < bodies
        net = random_network(seed, bodies=with_bodies)
        for c in safe_run(net, numbers=numbers, radicals=radicals, timeout=timeout):
            c.features = [*c.features, f"{kind} parameters"]
            out.append(c)
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--n", type=int, default=100_000, help="comparison cases to run (default 100000)"
    )
    p.add_argument("--start", type=int, default=1_000_000, help="first seed")
    p.add_argument("--symbolic", type=float, default=0.25, help="share of symbolic networks")
    p.add_argument(
        "--radicals", type=float, default=0.03, help="share with radii and arms sqrt(a) (slow)"
    )
    p.add_argument("--bodies", type=float, default=0.3, help="share of networks with rigid bodies")
    p.add_argument("--timeout", type=int, default=60, help="seconds per network (default 60)")
    p.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--quick", action="store_true", help="about 300 cases: a smoke check")
    p.add_argument("--threads", type=int, default=1, help="BLAS threads (default 1)")
    args = p.parse_args()
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = str(args.threads)
    sys.path[:0] = [str(ORACLE.parents[1]), str(ORACLE)]
    from agreement import FOUND, KNOWN, tally

    target = 300 if args.quick else args.n
    cases: list = []
    seed, t0, last = args.start, time.perf_counter(), time.perf_counter()
    chunk = 4
    pool = None
    if args.jobs > 1:
        from concurrent.futures import ProcessPoolExecutor

        pool = ProcessPoolExecutor(args.jobs)
    while len(cases) < target:
        batch = [
            (seed + i * chunk, chunk, args.symbolic, args.radicals, args.timeout, args.bodies)
            for i in range(max(args.jobs, 1))
        ]
        seed += chunk * len(batch)
        results = pool.map(_chunk, batch) if pool else map(_chunk, batch)
        for r in results:
            cases += r
        if time.perf_counter() - last > 60:
            last = time.perf_counter()
            bad = {}
            for c in cases:
                if c.status == "disagree":
                    bad[c.defect] = bad.get(c.defect, 0) + 1
            agree = sum(c.status != "disagree" for c in cases)
            print(
                f"... {len(cases)} cases ({agree} agree or both refuse; disagreements {bad}), "
                f"seeds < {seed}, {last - t0:.0f} s",
                file=sys.stderr,
                flush=True,
            )
    elapsed = time.perf_counter() - t0
    networks = len({c.network for c in cases})
    print(
        f"oracle: {len(cases)} cases on {networks} networks (seeds {args.start}..{seed - 1}) in {elapsed:.1f} s"
    )
    print(f"{1e3 * elapsed / len(cases):.2f} ms per case, {elapsed / networks:.3f} s per network")
    print()
    print(
        f"| {'class':52s} | {'cases':>7s} | {'agree':>7s} | {'both refuse':>11s} | {'disagree':>8s} |"
    )
    print(f"|{'-' * 54}|{'-' * 9}|{'-' * 9}|{'-' * 13}|{'-' * 10}|")
    rows = tally(cases)
    for key in sorted(rows, key=lambda k: (k.split(":")[0] != "all", k)):
        r = rows[key]
        print(
            f"| {key:52s} | {r['cases']:7d} | {r['agree']:7d} | {r['refused-both']:11d} | {r['disagree']:8d} |"
        )
    bad = [c for c in cases if c.status == "disagree"]
    shown: dict[str, int] = {}
    if bad:
        print("\nFirst disagreements of each defect class:")
    from networks import network_of

    for c in bad:
        shown[c.defect] = shown.get(c.defect, 0) + 1
        if shown[c.defect] > 3:
            continue
        net = network_of(c.network)
        parts = "; ".join(
            f"{q.kind} {q.name} {q.nodes}" + (f" {q.option}" if q.option != "" else "")
            for q in net.parts
        )
        desc = {**KNOWN, **FOUND}.get(c.defect, "not a known defect class")
        print(
            f"- [{c.defect}: {desc}] {c.network} {c.route} {c.input} -> {c.output}: {c.detail[:300]}"
        )
        print(f"    {parts}")
    unexplained = [c for c in bad if c.defect not in KNOWN and c.defect not in FOUND]
    return 1 if unexplained else 0


if __name__ == "__main__":
    sys.exit(main())
