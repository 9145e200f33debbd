"""A design sweep of the two-mass system of 4.18: eomgen vs a python-control loop and a NumPy floor.

10^6 parameter sets (seeded uniform samples of m1, m2, k1, k2, b1, b2 within
+-50 % of the declared values) and three metrics: zeta and omega_n of both
modes, and the peak |X1/F| with its frequency. Rows:

* `eomgen numpy`: `eg.sweep(P, samples, ["zeta", "omega_n", "peak_gain"])`
  (chunks of 2^18 sets), after a warm-up on 10^3 sets (compilation, imports).
* `NumPy floor`: the same formulas written by hand for this system only: the
  stacked state matrices from M, C, K, stacked `eigvals`, the modes of the
  upper-half poles, and the same peak search (candidate grid around the modes,
  40 golden-section steps) on the hand-written polynomials of X1/F — no
  sympy, no round-off cleaning, no generality. Its results must equal eomgen's
  to 1e-9.
* `python-control loop`: what a user writes without eomgen, per set:
  `control.ss`, `control.damp`, `control.frequency_response` on 2000 log-spaced
  frequencies and the largest magnitude; timed on a subsample and extrapolated
  (its peak is only as good as its grid: the error is shown).
* memory: the peak traced allocation (tracemalloc) of the NumPy engine for 10^6
  sets at two chunk sizes, minus the result arrays: bounded by the chunk, not by
  the number of sets.
* Dask: `engine="dask"` on a `distributed.LocalCluster(n_workers=2,
  processes=True, threads_per_worker=1)` against the NumPy engine for 10^7 sets
  of a grid (which travels to the workers as its axes), results compared bit for
  bit.

Usage: python benchmarks/sweep_4_18.py [--quick] [--threads N]
"""

from __future__ import annotations

import sys
import time

from common import setup  # shared pieces (benchmarks/common.py)

SPREAD = 0.5
NAMES = ("m1", "m2", "k1", "k2", "b1", "b2")
DECLARED = {"m1": 25.0, "m2": 1.0, "k1": 100.0, "k2": 1e4, "b1": 1.0, "b2": 1.0}


def samples(n: int, seed: int = 418):
    import numpy as np

    rng = np.random.default_rng(seed)
    return {k: DECLARED[k] * rng.uniform(1 - SPREAD, 1 + SPREAD, n) for k in NAMES}


def floor(p, chunk: int = 2**18):
    """The hand-written NumPy floor: zeta, omega_n of both modes and the peak |X1/F|."""
    import numpy as np

    n = p["m1"].size
    wn_out, z_out, peak_out = np.empty((n, 2)), np.empty((n, 2)), np.empty(n)
    g = (np.sqrt(5.0) - 1) / 2
    around = np.array([-4.0, -2.0, -1.0, -0.6, -0.3, 0.0, 0.3, 0.6, 1.0, 2.0, 4.0])
    for a in range(0, n, chunk):
        s = slice(a, a + chunk)
        m1, m2, k1, k2, b1, b2 = (p[k][s] for k in NAMES)
        size = m1.size
        A = np.zeros((size, 4, 4))
        A[:, 0, 2] = A[:, 1, 3] = 1.0
        A[:, 2, 0], A[:, 2, 1] = -(k1 + k2) / m1, k2 / m1
        A[:, 2, 2], A[:, 2, 3] = -(b1 + b2) / m1, b2 / m1
        A[:, 3, 0], A[:, 3, 1] = k2 / m2, -k2 / m2
        A[:, 3, 2], A[:, 3, 3] = b2 / m2, -b2 / m2
        lam = np.linalg.eigvals(A)
        up = np.sort(np.where(lam.imag > 0, lam, np.inf), axis=1)[:, :2]  # underdamped here
        up = up[np.arange(size)[:, None], np.argsort(np.abs(up), axis=1)]
        wn = np.abs(up)
        zeta = -up.real / wn
        wn_out[s], z_out[s] = wn, zeta
        # X1/F = (m2 s^2 + b2 s + k2) / D(s), D the quartic; |H|^2 from even/odd parts in w = ω²
        d4, d3 = m1 * m2, m1 * b2 + m2 * (b1 + b2)
        d2, d1, d0 = m1 * k2 + m2 * (k1 + k2) + b1 * b2, b1 * k2 + b2 * k1, k1 * k2

        for r0 in range(0, size, 8192):
            r = slice(r0, r0 + 8192)

            cf = [v[r, None] for v in (k2, m2, b2, d4, d2, d0, d1, d3)]

            def h2(w, cf=cf):
                k2_, m2_, b2_, d4_, d2_, d0_, d1_, d3_ = cf
                x = w * w
                en = k2_ - m2_ * x
                ed = (d4_ * x - d2_) * x + d0_
                od = d1_ - d3_ * x
                return (en * en + x * b2_ * b2_) / (ed * ed + x * od * od)

            w, z = wn[r], zeta[r]
            lo, hi = w.min(axis=1), w.max(axis=1)
            u = np.linspace(0.0, 1.0, 24)
            logs = np.exp(np.log(lo * 1e-3)[:, None] + u[None, :] * np.log(hi / lo * 1e6)[:, None])
            near = (w * np.sqrt(np.maximum(1 - z * z, 0)))[:, :, None] + around * (z * w)[
                :, :, None
            ]
            cand = np.concatenate(
                [np.zeros((w.shape[0], 1)), logs, np.maximum(near, 0).reshape(w.shape[0], -1)],
                axis=1,
            )
            cand.sort(axis=1)
            v = h2(cand)
            j = v.argmax(axis=1)
            rows = np.arange(w.shape[0])
            lo_, hi_ = (
                cand[rows, np.maximum(j - 1, 0)],
                cand[rows, np.minimum(j + 1, cand.shape[1] - 1)],
            )
            c, d = hi_ - g * (hi_ - lo_), lo_ + g * (hi_ - lo_)
            fc, fd = h2(c[:, None])[:, 0], h2(d[:, None])[:, 0]
            for _ in range(40):
                left = fc >= fd
                hi_, lo_ = np.where(left, d, hi_), np.where(left, lo_, c)
                new = np.where(left, hi_ - g * (hi_ - lo_), lo_ + g * (hi_ - lo_))
                fn = h2(new[:, None])[:, 0]
                c, d, fc, fd = (
                    np.where(left, new, d),
                    np.where(left, c, new),
                    np.where(left, fn, fd),
                    np.where(left, fc, fn),
                )
            peak_out[a + r0 : a + r0 + w.shape[0]] = np.sqrt(
                np.maximum(np.maximum(fc, fd), v[rows, j])
            )
    return wn_out, z_out, peak_out


def control_loop(p, idx):
    import control
    import numpy as np

    w = np.geomspace(1e-2, 1e4, 2000)
    out = []
    for i in idx:
        m1, m2, k1, k2, b1, b2 = (float(p[k][i]) for k in NAMES)
        A = [
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [-(k1 + k2) / m1, k2 / m1, -(b1 + b2) / m1, b2 / m1],
            [k2 / m2, -k2 / m2, b2 / m2, -b2 / m2],
        ]
        sys_ = control.ss(A, [[0], [0], [1 / m1], [0]], [[1, 0, 0, 0]], [[0]])
        wn, _zeta, _ = control.damp(sys_, doprint=False)
        mag = np.abs(control.frequency_response(sys_, w).complex).max()
        out.append((np.unique(wn), mag))
    return out


def main() -> int:
    args = setup(__doc__, "10^4 sets, a 20-set control loop, Dask on 10^5 sets")
    import logging
    import tracemalloc

    import numpy as np

    import eomgen as eg
    from eomgen.study import prepare

    quick = args.quick
    n = 10_000 if quick else 1_000_000
    n_ctrl = 20 if quick else 200
    n_dask = 100_000 if quick else 10_000_000
    metrics = ["zeta", "omega_n", "peak_gain"]
    P = prepare(eg.problem("4.18"))  # derived once, outside the timings
    p = samples(n)
    eg.sweep(P, samples(1000, 1), metrics)  # warm-up: compile the kernels

    t0 = time.perf_counter()
    r = eg.sweep(P, p, metrics)
    t_eom = time.perf_counter() - t0
    t0 = time.perf_counter()
    wn_f, z_f, pk_f = floor(p)
    t_floor = time.perf_counter() - t0
    agree = max(
        float(np.max(np.abs(r["omega_n"] - wn_f) / wn_f)),
        float(np.max(np.abs(r["zeta"] - z_f) / z_f)),
        float(np.max(np.abs(r["peak_gain"] - pk_f) / pk_f)),
    )

    idx = np.linspace(0, n - 1, n_ctrl).astype(int)
    t0 = time.perf_counter()
    ctrl = control_loop(p, idx)
    t_ctrl = (time.perf_counter() - t0) / n_ctrl * n
    e_wn = max(
        float(np.max(np.abs(np.sort(w) - r["omega_n"][i]) / r["omega_n"][i]))
        for (w, _), i in zip(ctrl, idx, strict=True)
    )
    e_pk = max(
        abs(m - r["peak_gain"][i]) / r["peak_gain"][i] for (_, m), i in zip(ctrl, idx, strict=True)
    )

    # memory: peak traced allocation beyond the results, at two chunk sizes
    mem = []
    result_bytes = sum(v.nbytes for _, v in r.metrics.values())
    for chunk in (2**16, 2**18):
        tracemalloc.start()
        eg.sweep(P, p, metrics, chunk=chunk)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        mem.append((chunk, (peak - result_bytes) / 2**20))

    # Dask on a local cluster vs the NumPy engine, a grid of n_dask sets
    import distributed

    counts = (10, 10, 10, 10, 10, n_dask // 10**5)
    axes = {
        k: DECLARED[k] * np.linspace(1 - SPREAD, 1 + SPREAD, c)
        for k, c in zip(NAMES, counts, strict=True)
    }
    g = eg.grid(**axes)
    t0 = time.perf_counter()
    rn = eg.sweep(P, g, metrics)
    t_np = time.perf_counter() - t0
    with (
        distributed.LocalCluster(
            n_workers=2,
            processes=True,
            threads_per_worker=1,
            dashboard_address=None,
            silence_logs=logging.CRITICAL,  # the workers' heartbeat noise at shutdown
        ) as cluster,
        distributed.Client(cluster),
    ):
        eg.sweep(
            P, eg.grid(**{k: v[:2] for k, v in axes.items()}), metrics, engine="dask"
        )  # warm workers
        t0 = time.perf_counter()
        rd = eg.sweep(P, g, metrics, engine="dask")
        t_dask = time.perf_counter() - t0
    same = all(rn[k].tobytes() == rd[k].tobytes() for k in rn.metrics)

    print(
        f"Sweep of 4.18 (two masses), {n:.0e} parameter sets, metrics zeta, omega_n (2 modes) and "
        f"peak |X1/F|; one run; BLAS threads = {args.threads}; python {sys.version.split()[0]}, "
        f"numpy {np.__version__}; the machine is shared (loaded by other jobs)"
    )
    print("\n| route | time [s] | per set [µs] | ratio |")
    print("| --- | --- | --- | --- |")
    print(f"| eomgen sweep (numpy engine) | {t_eom:.2f} | {t_eom / n * 1e6:.2f} | 1 |")
    print(
        f"| hand-written NumPy floor | {t_floor:.2f} | {t_floor / n * 1e6:.2f} | eomgen/floor = {t_eom / t_floor:.2f} |"
    )
    print(
        f"| python-control loop ({n_ctrl} sets, extrapolated) | {t_ctrl:.0f} | {t_ctrl / n * 1e6:.0f} | "
        f"control/eomgen = {t_ctrl / t_eom:.0f} |"
    )
    print(f"\neomgen vs floor: largest relative difference {agree:.1e} (omega_n, zeta, peak)")
    print(
        f"python-control vs eomgen on its subsample: omega_n {e_wn:.1e}, peak {e_pk:.1e} "
        "(its peak is read off a 2000-point grid)"
    )
    print("\n| chunk [sets] | peak memory beyond the results [MiB] |")
    print("| --- | --- |")
    for chunk, mib in mem:
        print(f"| {chunk} | {mib:.0f} |")
    print(f"\n| {n_dask:.0e} sets (grid) | time [s] |\n| --- | --- |")
    print(f"| numpy engine | {t_np:.1f} |")
    print(f"| dask, LocalCluster 2 processes x 1 thread | {t_dask:.1f} |")
    print(f"\ndask/numpy = {t_dask / t_np:.2f}; results equal bit for bit: {same}")
    return 0 if same and agree < 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
