"""Fully symbolic X_N/F of an N-mass chain: eomgen.transfer vs sympy baselines on the same Z(s).

The chain is ground -(k1, c1)- m1 -(k2, c2)- m2 ... mN with the force F on mN;
every parameter is a symbol, so the reduced answer has about 4^N terms.

Columns (seconds; medians of the runs, in one process, sympy's cache cleared
before every run; the derivation and linearization are not timed):

  eomgen      eomgen.linear.transfer(lin, "F", "xN"): the reduced ratio as
              ring polynomials (what transfer() returns)
  +expr       building H.expr, the sympy expression, from those polynomials
  nested      eomgen.linear.transfer.nested_transfer (never expanded)
  floor       the continuant recurrence D_k = z_kk D_(k-1) - z_(k-1,k)^2 D_(k-2)
              on ring polynomials: chain-specific, the cost of the answer itself
  LU+cancel   sympy: Z.LUsolve(b), then cancel() of the last entry
  Berkowitz   sympy: Cramer's rule, det(Z with column N := b) / det(Z), both by
              Matrix.det(method="berkowitz") and expanded (no gcd: favours it)
  solve_den   sympy polys: DomainMatrix.solve_den over ZZ[s, params], then the
              ring gcd (what eomgen did before)

Each baseline run has a hard cap (--cap, default 60 s, run in a child process)
and a baseline is skipped for larger N once one of its runs took more than
30 s. A baseline answer is checked against eomgen's at a random rational
point ("ok" or "DIFF" next to its time).

Usage: python benchmarks/transfer_chain.py [--quick] [--max-n N] [--cap SECONDS] [--runs R]
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import random
import statistics
import sys
import time

from common import chain  # the shared N-mass chain (benchmarks/common.py)


def model(n: int):
    import eomgen as eg
    from eomgen.linear import linearize

    return linearize(eg.derive(chain(n)).eom)


# --- the methods: each takes the linear model and returns (numerator, denominator) or an expression


def m_eomgen(lin, n):
    from eomgen.linear import transfer

    return transfer(lin, "F", f"x{n}")


def m_expr(H, n):
    from eomgen.linear import TransferFunction

    fresh = TransferFunction(H.num_poly, H.den_poly, H.input, H.output)  # no cached expression
    return fresh.expr


def m_nested(lin, n):
    from eomgen.linear.transfer import nested_transfer

    return nested_transfer(lin, "F", f"x{n}")


def m_floor(lin, n):
    """D_k = z_kk D_(k-1) - z_(k-1,k) z_(k,k-1) D_(k-2) in ZZ[s, params]."""
    import sympy as sp
    from sympy.polys.rings import sring

    Z = lin.impedance()
    entries = [Z[i, i] for i in range(n)] + [Z[i, i + 1] for i in range(n - 1)]
    _, polys = sring(entries, sp.Symbol("s"), *sorted(Z.free_symbols - {sp.Symbol("s")}, key=str))
    diag, off = polys[:n], polys[n:]
    prev, cur = polys[0].ring.one, diag[0]
    for i in range(1, n):
        prev, cur = cur, diag[i] * cur - off[i - 1] ** 2 * prev
    return prev, cur


def m_lu(lin, n):
    import sympy as sp

    Z = lin.impedance()
    b = sp.zeros(n, 1)
    b[n - 1] = 1
    return sp.cancel(Z.LUsolve(b)[n - 1])


def m_berkowitz(lin, n):
    import sympy as sp

    Z = lin.impedance()
    Zb = Z.copy()
    Zb[:, n - 1] = sp.zeros(n, 1)
    Zb[n - 1, n - 1] = 1
    return sp.expand(Zb.det(method="berkowitz")), sp.expand(Z.det(method="berkowitz"))


def m_solve_den(lin, n):
    from sympy.polys.matrices import DomainMatrix

    Z = lin.impedance()
    A = DomainMatrix.from_list_sympy(n, n, Z.tolist())
    b = DomainMatrix.from_list_sympy(n, 1, [[0]] * (n - 1) + [[1]]).convert_to(A.domain)
    xnum, xden = A.solve_den(b)
    num, den = xnum[n - 1, 0].element.cancel(xden)
    return A.domain.to_sympy(num), A.domain.to_sympy(den)


BASELINES = {"LU+cancel": m_lu, "Berkowitz": m_berkowitz, "solve_den": m_solve_den}


def _value(result, point):
    """Evaluate an answer (TransferFunction, pair or expression) at a rational point."""
    import sympy as sp

    if hasattr(result, "num_poly"):
        return sp.cancel(result.expr.xreplace(point))
    if isinstance(result, tuple):
        return sp.cancel(result[0].xreplace(point) / result[1].xreplace(point))
    return sp.cancel(result.xreplace(point))


def _child(name, n, point, queue):
    import sympy as sp

    lin = model(n)
    sp.core.cache.clear_cache()
    t0 = time.perf_counter()
    out = BASELINES[name](lin, n)
    dt = time.perf_counter() - t0
    queue.put((dt, _value(out, point)))


def run_capped(name, n, point, cap):
    """Run baseline ``name`` in a child process; return (seconds, value) or (None, None) past the cap."""
    ctx = mp.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=_child, args=(name, n, point, q))
    p.start()
    try:
        dt, val = q.get(timeout=cap)
    except Exception:  # queue.Empty: over the cap
        p.kill()
        p.join()
        return None, None
    p.join()
    return dt, val


def timed(f, runs: int):
    import sympy as sp

    times, out = [], None
    for _ in range(runs):
        sp.core.cache.clear_cache()
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def fmt(t) -> str:
    if t is None:
        return "-"
    return f"{t * 1e3:.1f} ms" if t < 1 else f"{t:.2f} s"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--quick", action="store_true", help="N = 1..3, baselines to N = 2, one run (CI smoke test)"
    )
    ap.add_argument("--max-n", type=int, default=9, help="largest N for eomgen (default 9)")
    ap.add_argument(
        "--cap", type=float, default=60.0, help="hard cap for one baseline run, seconds"
    )
    ap.add_argument("--runs", type=int, default=3, help="runs per measurement (median)")
    args = ap.parse_args()
    max_n, runs, base_n = (3, 1, 2) if args.quick else (args.max_n, args.runs, 99)
    import sympy as sp

    print(
        f"python {sys.version.split()[0]}, sympy {sp.__version__}; medians of {runs} run(s) in one process, "
        "sympy cache cleared before each run; baselines capped at "
        f"{args.cap:.0f} s per run (child process), skipped after a run over 30 s"
    )
    cols = ["N", "terms", "eomgen", "+expr", "nested", "floor", *BASELINES, "LU/eomgen"]
    print(" | ".join(f"{c:>16}" if i else f"{c:>3}" for i, c in enumerate(cols)))
    skip: set[str] = set()
    rng = random.Random(1)
    for n in range(1, max_n + 1):
        lin = model(n)
        t_eg, H = timed(lambda lin=lin, n=n: m_eomgen(lin, n), runs)
        t_expr, _ = timed(lambda H=H, n=n: m_expr(H, n), 1 if n >= 8 else runs)
        t_nest, _ = timed(lambda lin=lin, n=n: m_nested(lin, n), runs)
        t_floor, (_, fden) = timed(lambda lin=lin, n=n: m_floor(lin, n), runs)
        assert len(fden) == len(H.den_poly), "floor and eomgen disagree on the denominator's size"
        symbols = sorted(H.den_poly.ring.symbols, key=str)
        point = {x: sp.Rational(rng.randint(2, 50), rng.randint(2, 50)) for x in symbols}
        expected = _value(H, point)
        row = [str(n), str(len(H.den_poly)), fmt(t_eg), fmt(t_expr), fmt(t_nest), fmt(t_floor)]
        t_lu = None
        for name in BASELINES:
            if name in skip or n > base_n:
                row.append("skipped")
                continue
            times, ok = [], True
            for _ in range(runs):
                dt, val = run_capped(name, n, point, args.cap)
                if dt is None:
                    times = None
                    break
                times.append(dt)
                ok = ok and val == expected
                if dt > 30:
                    break
            if times is None:
                row.append(f"> {args.cap:.0f} s")
                skip.add(name)
                continue
            t = statistics.median(times)
            if max(times) > 30:
                skip.add(name)
            if name == "LU+cancel":
                t_lu = t
            row.append(f"{fmt(t)} {'ok' if ok else 'DIFF'}")
        row.append(f"{t_lu / t_eg:.0f}x" if t_lu else "-")
        print(" | ".join(f"{c:>16}" if i else f"{c:>3}" for i, c in enumerate(row)), flush=True)
        if t_eg > 20:
            break
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
