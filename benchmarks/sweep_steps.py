"""Step metrics of a sweep: settling time and overshoot of 10^5 and 10^6 sets of 4.9 and 4.18.

Seeded uniform samples within +-50 % of the declared values (4.9: k, c, m, all
underdamped, zeta 0.07 to 0.6; 4.18: the six parameters, two lightly damped
modes). Rows, per system and size:

* `eomgen zeta`: `eg.sweep(P, samples, ["zeta"])`, the cheapest metric: what a sweep
  costs before any step figure (the batch, its eigenvalues).
* `eomgen steps`: `eg.sweep(P, samples, ["settling_time_2pct", "overshoot"])`.
* `NumPy floor` (4.9 only): the textbook formulas written by hand for
  x/F = 1/(m s^2 + c s + k) and nothing else: the deviation
  (wn/wd) e^{-sigma t} cos(wd t - psi), its last lobe above the band from the envelope
  e^{-sigma k pi/wd}, twelve Newton steps on the log of the deviation from the
  envelope's time, the overshoot
  exp(-pi zeta/sqrt(1 - zeta^2)). Its results must equal eomgen's to 1e-9.
* `python-control loop`: `control.step_info(control.tf(...), SettlingTimeThreshold=0.02)`
  per set, timed on a subsample and extrapolated; its error against eomgen is shown
  (its figures are read off a simulated grid).

Usage: python benchmarks/sweep_steps.py [--quick] [--threads N]
"""

from __future__ import annotations

import sys
import time

from common import setup  # shared pieces (benchmarks/common.py)

SPREAD = 0.5
SYSTEMS = {
    "4.9": {"k": 5e4, "c": 2000.0, "m": 500.0},
    "4.18": {"m1": 25.0, "m2": 1.0, "k1": 100.0, "k2": 1e4, "b1": 1.0, "b2": 1.0},
}
ITER = 12
STEPS = ["settling_time_2pct", "overshoot"]


def samples(declared: dict, n: int, seed: int = 15):
    import numpy as np

    rng = np.random.default_rng(seed)
    return {k: v * rng.uniform(1 - SPREAD, 1 + SPREAD, n) for k, v in declared.items()}


def floor_4_9(p, band: float = 0.02):
    """Hand-written 2 % settling time and overshoot of x/F = 1/(m s^2 + c s + k) (underdamped)."""
    import numpy as np

    k, c, m = p["k"], p["c"], p["m"]
    wn = np.sqrt(k / m)
    zeta = c / (2 * np.sqrt(k * m))
    sigma, wd = zeta * wn, wn * np.sqrt(1 - zeta**2)
    psi = np.arctan2(sigma, wd)
    amp = wn / wd

    # deviation from the final value, relative to it: amp e^{-sigma t} cos(wd t - psi);
    # its extrema at wd t = j pi have height e^{-sigma t} and the sign (-1)^j
    j = np.maximum(np.ceil(np.log(1 / band) / sigma * wd / np.pi) - 1, 0)  # last lobe above
    s = np.where(j % 2 == 0, 1.0, -1.0)
    lo = j * np.pi / wd  # the lobe's extremum, above the band
    hi = (psi + np.pi / 2 + j * np.pi) / wd  # the zero that ends it
    t = np.clip(np.log(amp / band) / sigma, lo, hi)  # the envelope's time: at or after
    for _ in range(ITER):  # Newton on ln(deviation) - ln(band), concave on [lo, hi]
        x = wd * t - psi
        v = s * np.cos(x) * amp * np.exp(-sigma * t)
        dv = s * amp * np.exp(-sigma * t) * (-sigma * np.cos(x) - wd * np.sin(x))
        t = (
            t
            - np.where(v > 0.5 * band, np.log(np.maximum(v, 0.5 * band) / band) * v, v - band) / dv
        )
    settle = np.where(j >= 0, t, 0.0)
    over = 100 * np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2))
    return settle, over


def control_loop(system: str, p, count: int):
    """python-control's step_info per set on the first ``count`` sets: (seconds per set, values)."""
    import control
    import numpy as np

    out = np.empty((count, 2))
    t0 = time.perf_counter()
    for i in range(count):
        v = {k: float(a[i]) for k, a in p.items()}
        if system == "4.9":
            G = control.tf([1.0], [v["m"], v["c"], v["k"]])
        else:  # X1/F of 4.18 from M, C, K
            m1, m2, k1, k2, b1, b2 = (v[k] for k in ("m1", "m2", "k1", "k2", "b1", "b2"))
            A = np.zeros((4, 4))
            A[0, 2] = A[1, 3] = 1.0
            A[2] = [-(k1 + k2) / m1, k2 / m1, -(b1 + b2) / m1, b2 / m1]
            A[3] = [k2 / m2, -k2 / m2, b2 / m2, -b2 / m2]
            G = control.ss(A, [[0], [0], [1 / m1], [0]], [[1, 0, 0, 0]], [[0]])
        info = control.step_info(G, SettlingTimeThreshold=0.02)
        out[i] = info["SettlingTime"], info["Overshoot"]
    return (time.perf_counter() - t0) / count, out


def main() -> int:
    args = setup(__doc__, "10^4 sets, a 10-set control loop")
    import numpy as np

    import eomgen as eg
    from eomgen.study import prepare

    sizes = [10_000] if args.quick else [100_000, 1_000_000]
    loop_count = 10 if args.quick else 100
    ok = True
    lines = [
        "| system | sets | route | time | per set |",
        "| --- | --- | --- | --- | --- |",
    ]
    for system, declared in SYSTEMS.items():
        P = prepare(eg.problem(system))
        eg.sweep(P, samples(declared, 100, 1), ["zeta", *STEPS])  # warm-up: compile
        for n in sizes:
            p = samples(declared, n)
            t0 = time.perf_counter()
            eg.sweep(P, p, ["zeta"])
            tz = time.perf_counter() - t0
            t0 = time.perf_counter()
            r = eg.sweep(P, p, STEPS)
            ts = time.perf_counter() - t0
            rows = [("eomgen zeta", tz), ("eomgen steps (2 % settling, overshoot)", ts)]
            if system == "4.9":
                t0 = time.perf_counter()
                fs, fo = floor_4_9(p)
                tf = time.perf_counter() - t0
                err = max(
                    float(np.max(np.abs(fs / r["settling_time_2pct"] - 1))),
                    float(np.max(np.abs(fo / r["overshoot"] - 1))),
                )
                ok &= err < 1e-9
                rows.append((f"NumPy floor (agrees to {err:.0e}; eomgen {ts / tf:.1f}x)", tf))
            for name, sec in rows:
                lines.append(
                    f"| {system} | {n:.0e} | {name} | {sec:.2f} s | {1e6 * sec / n:.2f} µs |"
                )
        per, vals = control_loop(system, samples(declared, loop_count), loop_count)
        ref = eg.sweep(P, samples(declared, loop_count), STEPS)
        err_s = np.max(np.abs(vals[:, 0] / ref["settling_time_2pct"] - 1))
        n = sizes[-1]
        lines.append(
            f"| {system} | {n:.0e} | python-control step_info loop ({loop_count} sets, "
            f"extrapolated; settling off by up to {100 * err_s:.1f} %) | {per * n:.0f} s | "
            f"{1e6 * per:.0f} µs |"
        )
    print("\n".join(lines))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
