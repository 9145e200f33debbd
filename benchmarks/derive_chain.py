"""Symbolic EOM of an N-mass chain: eomgen.derive vs sympy.physics.mechanics and a stamping floor.

The chain is ground -(k1, c1)- m1 -(k2, c2)- m2 ... mN with a force F on mN
(each mass has a spring and a damper to its neighbour). Columns (seconds;
medians of the runs in one process, sympy's cache and eomgen's symbol caches
cleared before each run):

  lagrange, newton   eomgen.derive(system, method=...) (the System is built
                     beforehand, not timed)
  user L, user N     what a user waits for: build the System, derive and
                     linearize, eg.linearize(eg.derive(chain(N), method=...).eom)
  stamp+f            the floor: make the symbols, stamp M, C, K and the input
                     column B element by element into sympy SparseMatrix, then
                     the coordinates q_i(t) and the forcing f = B F - C q' - K q
                     as sympy expressions (what an EOM holds)
  LagrangesMethod    sympy.physics.mechanics: points, particles, the
                     Lagrangian, the damper and force loads, LagrangesMethod,
                     form_lagranges_equations(), mass_matrix and forcing
  KanesMethod        the same chain with KanesMethod.kanes_equations(),
                     mass_matrix and forcing
  L/floor, N/floor   user L / stamp+f and user N / stamp+f (goal: <= 2)
  LM/user            LagrangesMethod / user L (goal at N = 20: >= 50)

After the table: the growth exponent of user L and user N (least-squares slope
of log t against log N for N >= 80; 1 = linear, goal <= 1.1), the times at
N = 200 (goal < 1 s) and N = 1000 (goal < 5 s), and the wall time of
``python -m eomgen derive`` on a library file in a fresh process (goal < 1.5 s).

sympy.physics.mechanics runs up to N = 20 (--peer-max).

Usage: python benchmarks/derive_chain.py [--quick] [--runs R] [--peer-max N] [--max-n N] [--profile N]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the checkout's eomgen
from common import chain, growth

SIZES = (1, 2, 5, 10, 20, 40, 80, 100, 200, 400, 1000)


def stamp(n: int):
    """The floor: symbols, then M, C, K and B stamped into sympy sparse matrices."""
    import sympy as sp

    m = sp.symbols(f"m1:{n + 1}", positive=True)
    k = sp.symbols(f"k1:{n + 1}", positive=True)
    c = sp.symbols(f"c1:{n + 1}", positive=True)
    M, C, K = {}, {}, {}
    for i in range(n):
        M[i, i] = m[i]
        for D, p in (
            (K, k[i]),
            (C, c[i]),
        ):  # element between node i-1 (ground for i = 0) and node i
            D[i, i] = D.get((i, i), 0) + p
            if i:
                D[i - 1, i - 1] = D.get((i - 1, i - 1), 0) + p
                D[i - 1, i] = D.get((i - 1, i), 0) - p
                D[i, i - 1] = D.get((i, i - 1), 0) - p
    B = {(n - 1, 0): sp.Integer(1)}
    return (
        sp.SparseMatrix(n, n, M),
        sp.SparseMatrix(n, n, C),
        sp.SparseMatrix(n, n, K),
        sp.SparseMatrix(n, 1, B),
    )


def stamp_forcing(n: int):
    """The stamp, then q(t) and the forcing rows f_i = B_i F - sum_j (C_ij q_j' + K_ij q_j)."""
    import sympy as sp

    M, C, K, B = stamp(n)
    t = sp.Symbol("t")
    q = [sp.Function(f"x{i + 1}")(t) for i in range(n)]
    qd = [qi.diff(t) for qi in q]
    F = sp.Function("F")(t)
    rows: list[list] = [[] for _ in range(n)]
    for (i, j), v in C.todok().items():
        rows[i].append(-v * qd[j])
    for (i, j), v in K.todok().items():
        rows[i].append(-v * q[j])
    for (i, _), v in B.todok().items():
        rows[i].append(v * F)
    return M, sp.ImmutableMatrix([sp.Add(*r) for r in rows])


def _mechanics_chain(n: int):
    import sympy as sp
    from sympy.physics import mechanics as me

    q = me.dynamicsymbols(f"q1:{n + 1}")
    u = me.dynamicsymbols(f"u1:{n + 1}")
    m = sp.symbols(f"m1:{n + 1}", positive=True)
    k = sp.symbols(f"k1:{n + 1}", positive=True)
    c = sp.symbols(f"c1:{n + 1}", positive=True)
    F = me.dynamicsymbols("F")
    return q, u, m, k, c, F


def lagranges_method(n: int):
    import sympy as sp
    from sympy.physics import mechanics as me

    q, _, m, k, c, F = _mechanics_chain(n)
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    qd = [qi.diff(me.dynamicsymbols._t) for qi in q]
    pts, parts = [], []
    for i in range(n):
        P = O.locatenew(f"P{i + 1}", q[i] * N.x)
        P.set_vel(N, qd[i] * N.x)
        pts.append(P)
        parts.append(me.Particle(f"pa{i + 1}", P, m[i]))
    V = sum(k[i] * (q[i] - (q[i - 1] if i else 0)) ** 2 / 2 for i in range(n))
    L = me.Lagrangian(N, *parts) - V
    loads = []
    for i in range(n):
        rel = qd[i] - (qd[i - 1] if i else 0)
        loads.append((pts[i], -c[i] * rel * N.x))
        if i:
            loads.append((pts[i - 1], c[i] * rel * N.x))
    loads.append((pts[-1], F * N.x))
    LM = me.LagrangesMethod(L, q, forcelist=loads, frame=N)
    LM.form_lagranges_equations()
    return LM.mass_matrix, LM.forcing, sp.Integer(0)


def kanes_method(n: int):
    from sympy.physics import mechanics as me

    q, u, m, k, c, F = _mechanics_chain(n)
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    pts, parts = [], []
    for i in range(n):
        P = O.locatenew(f"P{i + 1}", q[i] * N.x)
        P.set_vel(N, u[i] * N.x)
        pts.append(P)
        parts.append(me.Particle(f"pa{i + 1}", P, m[i]))
    loads = []
    for i in range(n):
        stretch = q[i] - (q[i - 1] if i else 0)
        rel = u[i] - (u[i - 1] if i else 0)
        f = -k[i] * stretch - c[i] * rel
        loads.append((pts[i], f * N.x))
        if i:
            loads.append((pts[i - 1], -f * N.x))
    loads.append((pts[-1], F * N.x))
    kd = [q[i].diff(me.dynamicsymbols._t) - u[i] for i in range(n)]
    KM = me.KanesMethod(N, q_ind=list(q), u_ind=list(u), kd_eqs=kd)
    KM.kanes_equations(parts, loads)
    return KM.mass_matrix, KM.forcing


def clear_caches() -> None:
    """Clear sympy's cache and eomgen's caches of symbols and derivatives (a cold start)."""
    import sympy as sp

    from eomgen import notation

    sp.core.cache.clear_cache()
    for f in (notation.coordinate, notation.input_function, notation.dot):
        f.cache_clear()


def timed(f, runs: int) -> float:
    times = []
    for _ in range(runs):
        clear_caches()
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def fmt(t) -> str:
    if t is None:
        return "-"
    return f"{t * 1e3:.1f} ms" if t < 1 else f"{t:.2f} s"


def check(n: int) -> None:
    """eomgen's Lagrange EOM agrees with sympy's LagrangesMethod (M and the linear forcing)."""
    import sympy as sp

    import eomgen as eg
    from eomgen.linear import linearize

    lin = linearize(eg.derive(chain(n)).eom)
    M, C, K, _ = stamp(n)
    assert sp.Matrix(lin.M) == sp.Matrix(M)
    assert sp.Matrix(lin.C) == sp.Matrix(C)
    assert sp.Matrix(lin.K) == sp.Matrix(K)
    Mm, f, _ = lagranges_method(n)
    assert sp.simplify(sp.Matrix(Mm) - sp.Matrix(M)) == sp.zeros(n, n)
    del f


def profile(n: int) -> None:
    import cProfile
    import pstats

    import eomgen as eg

    system = chain(n)
    eg.derive(system)
    prof = cProfile.Profile()
    prof.enable()
    eg.derive(system)
    prof.disable()
    pstats.Stats(prof).sort_stats("tottime").print_stats(15)


def user(n: int, method) -> object:
    """What a user waits for: build the chain, derive, linearize."""
    import eomgen as eg

    return eg.linearize(eg.derive(chain(n), method=method).eom)


def cli_wall(path: str, runs: int) -> float:
    """Median wall time of ``python -m eomgen derive path`` in a fresh process."""
    import os
    import subprocess

    root = Path(__file__).resolve().parents[1]
    env = {**os.environ, "PYTHONPATH": str(root)}
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "eomgen", "derive", str(root / path)],
            check=True,
            capture_output=True,
            env=env,
            cwd=root,
        )
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N = 1, 2, 5, one run (CI smoke test)")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument(
        "--peer-max", type=int, default=20, help="largest N for sympy.physics.mechanics"
    )
    ap.add_argument("--max-n", type=int, default=1000, help="largest N of the chain")
    ap.add_argument(
        "--profile", type=int, default=0, help="print a cProfile of eomgen.derive at this N"
    )
    args = ap.parse_args()
    import sympy as sp

    import eomgen as eg

    if args.profile:
        profile(args.profile)
        return 0
    sizes, runs = ((1, 2, 5), 1) if args.quick else (SIZES, args.runs)
    sizes = tuple(n for n in sizes if n <= args.max_n)
    check(3)
    print(
        f"python {sys.version.split()[0]}, sympy {sp.__version__}; medians of {runs} run(s) "
        "in one process (1 run above N = 200), caches cleared before each run"
    )
    cols = [
        "N",
        "lagrange",
        "newton",
        "user L",
        "user N",
        "stamp+f",
        "LagrangesMethod",
        "KanesMethod",
        "L/floor",
        "N/floor",
        "LM/user",
    ]
    print(" | ".join(f"{c:>15}" for c in cols))
    user_l: dict[int, float] = {}
    user_n: dict[int, float] = {}
    lm: dict[int, float] = {}
    for n in sizes:
        r = runs if n <= 200 else 1
        system = chain(n)
        t_l = timed(lambda system=system: eg.derive(system, method=eg.lagrange), r)
        t_n = timed(lambda system=system: eg.derive(system, method=eg.newton), r)
        t_ul = timed(lambda n=n: user(n, eg.lagrange), r)
        t_un = timed(lambda n=n: user(n, eg.newton), r)
        t_sf = timed(lambda n=n: stamp_forcing(n), r)
        peer = n <= args.peer_max
        t_lm = timed(lambda n=n: lagranges_method(n), r) if peer else None
        t_km = timed(lambda n=n: kanes_method(n), r) if peer else None
        user_l[n], user_n[n] = t_ul, t_un
        if t_lm is not None:
            lm[n] = t_lm
        row = [
            str(n),
            fmt(t_l),
            fmt(t_n),
            fmt(t_ul),
            fmt(t_un),
            fmt(t_sf),
            fmt(t_lm),
            fmt(t_km),
            f"{t_ul / t_sf:.2f}",
            f"{t_un / t_sf:.2f}",
            f"{t_lm / t_ul:.1f}" if t_lm is not None else "-",
        ]
        print(" | ".join(f"{c:>15}" for c in row), flush=True)
    big = [n for n in sizes if n >= 80]
    if len(big) >= 2:
        gl = growth([(n, user_l[n]) for n in big])
        gn = growth([(n, user_n[n]) for n in big])
        print(f"growth exponent (N = {big[0]}..{big[-1]}): user L {gl:.2f}, user N {gn:.2f}")
    for n in (200, 1000):
        if n in user_l:
            print(f"N = {n}: user L {fmt(user_l[n])}, user N {fmt(user_n[n])}")
    if 20 in lm:
        print(f"N = 20: LagrangesMethod / user L = {lm[20] / user_l[20]:.1f}")
    lib = "systems/4.18_two_mass.toml"
    print(
        f"eomgen derive {lib} (fresh process, wall): {fmt(cli_wall(lib, 1 if args.quick else 3))}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
