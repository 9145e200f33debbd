"""The lowest modes of a large spring network (not a chain): eomgen's sparse kernels vs scipy.

The network is the one of edge_inputs.py: N masses (1 kg), each on a spring to
the ground and a spring to the mass (7919 i + 1) mod N (100 N/m), a damper
(0.5 N s/m) to the ground on every third mass: a general sparse graph (here a
union of rings, so many modes repeat). M, C, K are stamped in the script.

  undamped      eomgen lowest 20 undamped ωn (sparse_modes.undamped_modes)
  floor         scipy.sparse.linalg.eigsh(K, 20, M, sigma) on the whole K, M
                (ARPACK's default tolerance; it may miss copies of a repeated mode)
  ratio         undamped / floor
  damped        eomgen's 40 slowest damped poles (sparse_modes.lowest_modes)
  fill          nnz(L + U) / nnz(Z) of the shift-invert LU (per connected part)
  us/mass       damped time per mass: flat when the cost is linear
  dense err     the largest relative distance of a sparse pole to scipy.linalg.eig
                of the dense 2N-state matrix (only up to 600 masses)

Usage: python benchmarks/modes_network.py [--quick]
"""

from __future__ import annotations

import time

from common import setup

SIZES = (1_000, 3_333, 10_000, 33_333)
COUNT = 20


def network(masses: int):
    import numpy as np
    import scipy.sparse as sps

    rows, cols, vals = [], [], []
    for i in range(masses):
        rows.append(i)
        cols.append(i)
        vals.append(100.0)
        o = (i * 7919 + 1) % masses
        if o != i:
            rows += [i, o, i, o]
            cols += [i, o, o, i]
            vals += [100.0, 100.0, -100.0, -100.0]
    K = sps.csr_matrix((vals, (rows, cols)), shape=(masses, masses))
    C = sps.diags([0.5 if i % 3 == 0 else 0.0 for i in range(masses)]).tocsr()
    M = sps.eye(masses, format="csr")
    return M, C, K, np


def clock(f):
    t0 = time.perf_counter()
    out = f()
    return time.perf_counter() - t0, out


def main() -> None:
    args = setup(__doc__, "sizes 120 and 600, one run")
    import scipy.linalg as sl
    import scipy.sparse.linalg as spla

    from eomgen.numeric.sparse_modes import lowest_modes, undamped_modes

    sizes = (120, 600) if args.quick else SIZES
    print(
        "| masses | states | undamped [s] | floor [s] | ratio | damped [s] | fill | us/mass | dense err |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for n in sizes:
        M, C, K, np = network(n)
        t_u, _ = clock(lambda M=M, K=K: undamped_modes(M, K, COUNT))
        t_f, _ = clock(
            lambda M=M, K=K: spla.eigsh(
                K.tocsc(), COUNT, M.tocsc(), sigma=-1e-4, return_eigenvectors=False
            )
        )
        t_d, found = clock(lambda M=M, C=C, K=K: lowest_modes(M, C, K, COUNT))
        err = "-"
        if n <= 600:
            A = np.block([[np.zeros((n, n)), np.eye(n)], [-K.toarray(), -C.toarray()]])
            exact = sl.eigvals(A)
            worst = max(float(np.min(np.abs(exact - p)) / abs(p)) for p in found.poles)
            err = f"{worst:.1e}"
        print(
            f"| {n} | {2 * n} | {t_u:.2f} | {t_f:.2f} | {t_u / t_f:.2f} | {t_d:.2f} | "
            f"{found.fill:.2f} | {1e6 * t_d / n:.0f} | {err} |"
        )


if __name__ == "__main__":
    main()
