"""Shared pieces of the benchmark scripts: the N-mass chain every benchmark measures."""

from __future__ import annotations


def chain(n: int):
    """Return the N-mass chain: each mass with a spring and a damper to its neighbour, F on the last."""
    import eomgen as eg

    els, prev = [], eg.GROUND
    for i in range(1, n + 1):
        els += [eg.Mass(f"m{i}", at=f"x{i}"), eg.Spring(f"k{i}", between=(prev, f"x{i}")),
                eg.Damper(f"c{i}", between=(prev, f"x{i}"))]
        prev = f"x{i}"
    els.append(eg.Force("F", at=f"x{n}"))
    return eg.System(f"chain of {n}", tuple(els))
