"""Checking an answer for an N-mass chain: eg.check against the derivation it compares with.

The chain is ground -(k1, c1)- m1 -(k2, c2)- m2 ... mN with a force F on mN.
Columns (seconds; medians of the runs in one process, the system's expected
rows cached after the warm-up, as in a batch over a class):

  derive     eomgen.derive(system): the EOM itself
  correct    eg.check of the derived EOM as text (verdict: correct)
  one error  the same with spring k1's term sign-flipped in the last equation
  shuffled   the equations in reverse order, each times 2 (a normalization)
  ratio      "one error" / derive
  per class  "one error" times 200: a batch of 200 answers

Usage: python benchmarks/check_chain.py [--quick] [--runs R]
"""

from __future__ import annotations

import sys

from common import chain, setup, timed

SIZES = (1, 2, 3, 4, 6)


def answers(n: int):
    """The correct answer, one with an error, and a reordered scaled one, as text."""
    import eomgen as eg
    from eomgen.checking import reduction_of
    from eomgen.checking.terms import expected
    from eomgen.notation import text

    system = chain(n)
    exp = expected(reduction_of(system))
    correct = [f"{text(r)} = 0" for r in exp.residual]
    rows = list(exp.residual)
    spring = next(c for c, _ in exp.parts[-1] if c.element == f"k{n}")
    rows[-1] = rows[-1] - 2 * spring.rows[-1]
    wrong = [f"{text(r)} = 0" for r in rows]
    shuffled = [f"{text(2 * r)} = 0" for r in exp.residual][::-1]
    assert eg.check(correct, system).verdict == "correct"
    assert f"k{n}" in eg.check(wrong, system).elements
    assert eg.check(shuffled, system).verdict == "correct"
    return system, correct, wrong, shuffled


def main() -> int:
    args = setup(__doc__, "N = 1, 2 and one run: a smoke check")
    import eomgen as eg

    sizes = (1, 2) if args.quick else SIZES
    runs = 1 if args.quick else 3
    print("| N | derive | correct | one error | shuffled | ratio | per class |")
    print("|---|---|---|---|---|---|---|")
    for n in sizes:
        system, correct, wrong, shuffled = answers(n)
        t_derive, _ = timed(lambda system=system: eg.derive(system), runs)
        t_ok, _ = timed(lambda a=correct, s=system: eg.check(a, s), runs)
        t_err, _ = timed(lambda a=wrong, s=system: eg.check(a, s), runs)
        t_shuf, _ = timed(lambda a=shuffled, s=system: eg.check(a, s), runs)
        print(
            f"| {n} | {t_derive:.3f} | {t_ok:.3f} | {t_err:.3f} | {t_shuf:.3f} "
            f"| {t_err / t_derive:.1f} | {200 * t_err:.0f} s |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
