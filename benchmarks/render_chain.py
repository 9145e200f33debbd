"""Rendering the derive document of an N-mass chain (or spring network): time per nonzero.

The symbolic pipeline (eomgen.present.report: derive by both methods, linearize,
state space) runs first and is timed on its own (column ``pipeline``); then the
presentation alone, which must cost in proportion to the output, that is to the
nonzero entries of the model's matrices:

  nnz        nonzero entries of M, C, K and of A, B, C_y, D_y
  pipeline   eomgen.present.report(system) (not the presentation; reported for scale)
  document   eomgen.present.document(report): the rendering-neutral blocks
  latex      eomgen.present.to_latex(document), the text of ``eomgen derive``
  text       eomgen.present.to_text(document)
  markdown   eomgen.present.to_markdown(document)
  json       json.dumps(eomgen.present.to_json(report))
  us/nnz     (document + latex) per nonzero, in microseconds
  kB         size of the LaTeX

The printers' caches and sympy's cache are cleared before each size. After the
table: the growth exponent of document + latex (least-squares slope of log t
against log nnz; 1 = linear, goal <= 1.2).

Usage: python benchmarks/render_chain.py [--quick] [--network] [--sizes N N ...]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="sizes 5 and 20")
    p.add_argument("--network", action="store_true", help="the spring network of edge_inputs")
    p.add_argument("--sizes", type=int, nargs="*", default=[100, 200, 500, 1000, 2000])
    args = p.parse_args()
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import sympy as sp
    from analyze_chain import chain_toml
    from edge_inputs import network

    import eomgen as eg
    from eomgen.present import blocks, latex, report, text, to_json, to_latex, to_markdown, to_text
    from eomgen.present import json as json_format
    from eomgen.present.document import document

    sizes = [5, 20] if args.quick else args.sizes
    make = network if args.network else chain_toml
    what = "spring network of N elements" if args.network else "N-mass chain"
    print(f"derive document of the {what}")
    head = ["N", "nnz", "pipeline", "document", "latex", "text", "markdown", "json", "us/nnz", "kB"]
    print("".join(f"{h:>10}" for h in head))
    points = []
    for n in sizes:
        sp.core.cache.clear_cache()
        for cached in (latex._printed, text._printed, blocks._basic_width, json_format._printed):
            cached.cache_clear()
        system = eg.loads(make(n))
        t0 = time.perf_counter()
        r = report(system)
        t1 = time.perf_counter()
        doc = document(r)
        t2 = time.perf_counter()
        tex = to_latex(doc)
        t3 = time.perf_counter()
        to_text(doc)
        t4 = time.perf_counter()
        to_markdown(doc)
        t5 = time.perf_counter()
        json.dumps(to_json(r))
        t6 = time.perf_counter()
        mats = [r.linear.M, r.linear.C, r.linear.K]
        if r.state_space is not None:
            mats += [r.state_space.A, r.state_space.B, r.state_space.C, r.state_space.D]
        nnz = sum(len(X.todok()) for X in mats)
        cost = (t2 - t1) + (t3 - t2)
        points.append((nnz, cost))
        row = [n, nnz, t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5]
        cells = [f"{x:>10}" if isinstance(x, int) else f"{x:>10.2f}" for x in row]
        cells += [f"{1e6 * cost / nnz:>10.0f}", f"{len(tex) // 1000:>10}"]
        print("".join(cells), flush=True)
    if len(points) >= 2:
        xs = [math.log(a) for a, _ in points]
        ys = [math.log(b) for _, b in points]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sum(
            (x - mx) ** 2 for x in xs
        )
        print(f"growth exponent of document + latex against nnz: {slope:.2f} (goal <= 1.2)")


if __name__ == "__main__":
    main()
