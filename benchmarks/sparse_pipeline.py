"""The symbolic pipeline of ``eomgen derive`` on large models: is it O(nonzeros)?

For the N-mass chain (``analyze_chain.chain_toml``) and the spring network
(``edge_inputs.network``: n elements, n/3 masses, couplings not on a path),
each loaded from its generated TOML text, the steps that follow loading are
timed in one process, with sympy's cache and eomgen's symbol caches cleared
before each model (a cold start). Columns (seconds):

  reduce     eomgen.kinematics.reduce (coordinates chosen)
  newton     derive by Newton
  lagrange   derive by Lagrange
  agree      EOM.equivalent (the two derivations agree)
  linearize  eomgen.linear.linearize (M, C, K, B from the stamped EOM)
  state      eomgen.linear.state_space (descriptor, its reduction, A, B, C, D)
  total      the sum: what ``eomgen derive`` computes before it prints
  nnz(A)     nonzeros of the state matrix (2N x 2N; dense would be 4N^2)

After each table: the growth exponent of the total (least-squares slope of
log t against log size; 1 = linear, goal <= 1.2 for the chain from N = 200
to 2000) and, for the chain, the total at N = 2000 (goal < 20 s). The
presentation (LaTeX of the result) is not timed: it is measured by the
present layer's own benchmarks.

Usage: python benchmarks/sparse_pipeline.py [--quick] [--network-max N]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the checkout's eomgen
sys.path.insert(0, str(Path(__file__).resolve().parent))
from analyze_chain import chain_toml
from common import growth
from edge_inputs import network

CHAIN = (200, 500, 1000, 2000)
NETWORK = (1000, 3000, 10_000, 30_000, 100_000)
STEPS = ("reduce", "newton", "lagrange", "agree", "linearize", "state")


def clear_caches() -> None:
    import sympy as sp

    from eomgen import notation

    sp.core.cache.clear_cache()
    for f in (notation.coordinate, notation.input_function, notation.dot):
        f.cache_clear()


def pipeline(text: str) -> tuple[dict[str, float], int]:
    """Seconds of each step after loading ``text``, and nnz(A)."""
    import eomgen as eg
    from eomgen.kinematics import reduce
    from eomgen.linear import linearize, state_space

    system = eg.loads(text)
    clear_caches()
    out: dict[str, float] = {}

    def step(name: str, f):
        t0 = time.perf_counter()
        r = f()
        out[name] = time.perf_counter() - t0
        return r

    red = step("reduce", lambda: reduce(system))
    dn = step("newton", lambda: eg.derive(red, method=eg.newton))
    dl = step("lagrange", lambda: eg.derive(red, method=eg.lagrange))
    agree = step("agree", lambda: dn.eom.equivalent(dl.eom))
    assert agree, "Newton and Lagrange disagree"
    lin = step("linearize", lambda: linearize(dn.eom))
    ss = step("state", lambda: state_space(lin, outputs=list(system.outputs) or None))
    return out, len(ss.A.todok())


def table(title: str, sizes: tuple[int, ...], make) -> list[tuple[int, float]]:
    print(f"\n{title}")
    cols = ["size", *STEPS, "total", "nnz(A)"]
    print(" | ".join(f"{c:>9}" for c in cols))
    totals = []
    for n in sizes:
        times, nnz = pipeline(make(n))
        total = sum(times.values())
        totals.append((n, total))
        row = [str(n), *(f"{times[s]:.2f}" for s in STEPS), f"{total:.2f}", str(nnz)]
        print(" | ".join(f"{c:>9}" for c in row), flush=True)
    if len(totals) >= 2:
        print(f"growth exponent ({sizes[0]}..{sizes[-1]}): {growth(totals):.2f}")
    return totals


def main() -> int:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="chain N = 20, 40; network 100, 300")
    ap.add_argument("--network-max", type=int, default=30_000, help="largest network size")
    args = ap.parse_args()
    chain_sizes = (20, 40) if args.quick else CHAIN
    net_sizes = (100, 300) if args.quick else tuple(n for n in NETWORK if n <= args.network_max)
    totals = table("N-mass chain (size = N)", chain_sizes, chain_toml)
    if not args.quick:
        print(f"chain N = {totals[-1][0]}: {totals[-1][1]:.1f} s (goal < 20 s)")
    table("spring network (size = elements)", net_sizes, network)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
