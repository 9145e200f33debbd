"""Kinematic reduction of transformer trains: eomgen.reduce vs the cost of writing the answer.

Two mechanisms of N transformers, every ratio a symbol:

  gears     rotors a0 ... aN, gear i between a(i-1) and ai with radii r_i, R_i;
            torque on a0. Every rotor follows a0: a_i = prod_k (-r_k/R_k) a0.
  pulleys   nodes x0 ... x(N+1), movable pulley i with centre x(i+1) and rope
            ends x(i), x(i-1) (x(-1) the ground); masses and springs on each.
            Two coordinates stay free (x0, x1); the rest follow by the
            recurrence x(i+1) = (x(i) + x(i-1))/2.

Columns (seconds; medians of the runs in one process, sympy's cache cleared
before each run):

  reduce     eomgen.reduce(system): exact fraction-free elimination over the
             parameters, every node's position, its Jacobian row
  floor      the answer written directly from the closed form (the products of
             ratios, or the recurrence), as sympy expressions
  ratio      reduce / floor

Usage: python benchmarks/reduce_train.py [--quick] [--runs R]
"""

from __future__ import annotations

import statistics
import time

from common import setup

SIZES = (5, 10, 20, 40, 80)


def gears(n: int):
    import sympy as sp

    import eomgen as eg

    els = [eg.Inertia("J0", at="a0"), eg.Torque("tau", at="a0")]
    for i in range(1, n + 1):
        els.append(eg.Inertia(f"J{i}", at=f"a{i}"))
        r, R = sp.symbols(f"r{i} R{i}", positive=True)
        els.append(eg.Gear(f"g{i}", between=(f"a{i - 1}", f"a{i}"), r_a=r, r_b=R))
    return eg.System(f"train of {n}", tuple(els), independent=("a0",))


def gears_floor(n: int):
    import sympy as sp

    a0 = sp.Function("a0")(sp.Symbol("t"))
    out, ratio = [a0], sp.Integer(1)
    for i in range(1, n + 1):
        r, R = sp.symbols(f"r{i} R{i}", positive=True)
        ratio = ratio * (-r / R)
        out.append(ratio * a0)
    return out


def pulleys(n: int):
    import eomgen as eg

    els = []
    for i in range(n + 2):
        els += [eg.Mass(f"m{i}", at=f"x{i}"), eg.Spring(f"k{i}", between=(f"x{i}", eg.GROUND))]
    for i in range(1, n + 1):
        low = f"x{i - 2}" if i >= 2 else eg.GROUND
        els.append(eg.Pulley(f"P{i}", center=f"x{i + 1}", ends=(f"x{i}", low)))
    return eg.System(f"ladder of {n}", tuple(els), independent=("x0", "x1"))


def pulleys_floor(n: int):
    import sympy as sp

    t = sp.Symbol("t")
    x = [sp.Function("x0")(t), sp.Function("x1")(t)]
    for _ in range(n):
        x.append(sp.expand((x[-1] + x[-2]) / 2))
    return x


def median(f, runs: int) -> float:
    from sympy.core.cache import clear_cache

    times = []
    for _ in range(runs):
        clear_cache()
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    args = setup(__doc__, "sizes 2 and 4, one run (CI smoke check)")
    import eomgen as eg

    sizes, runs = ((2, 4), 1) if args.quick else (SIZES, 3)
    print("| mechanism | N | reduce | floor | ratio |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for name, build, floor in (("gears", gears, gears_floor), ("pulleys", pulleys, pulleys_floor)):
        for n in sizes:
            system = build(n)
            red = eg.reduce(system)
            assert red.dof == (1 if name == "gears" else 2)
            t_red = median(lambda s=system: eg.reduce(s), runs)
            t_floor = median(lambda n=n, f=floor: f(n), runs)
            print(f"| {name} | {n} | {t_red:.4f} | {t_floor:.4f} | {t_red / t_floor:.1f} |")


if __name__ == "__main__":
    main()
