"""Step response of a bound N-mass chain, 1e4 samples: eomgen vs the expm loop floor, python-control, scipy.

The chain is the one of ``frequency_chain.py`` (force on the last mass, its
displacement the output). The floor is a numpy loop over a precomputed
``expm`` of the augmented matrix (x_{k+1} = Phi x_k + Gamma u, exact for a
step); its discretization is not timed. Times are medians of warm repeats in
one process; the error column is the largest difference from the floor's
samples relative to the largest |y|.

Usage: python benchmarks/step_chain.py [--quick] [--threads N]
"""

from __future__ import annotations

import sys

from common import chain, setup, timed  # shared pieces (benchmarks/common.py)


def main() -> int:
    args = setup(__doc__, "N = 2, 10 and fewer repeats")
    import control
    import numpy as np
    from scipy import signal
    from scipy.linalg import expm

    import eomgen as eg
    from eomgen.numeric import bind, step_response

    sizes, repeats = ((2, 10), 3) if args.quick else ((2, 10, 50), 7)
    T = np.linspace(0.0, 10.0, 10_000)
    rows = []
    for n in sizes:
        rng = np.random.default_rng(n)
        vals = {}
        for i in range(1, n + 1):
            vals.update(
                {
                    f"m{i}": 1 + rng.random(),
                    f"k{i}": 1e3 * (1 + rng.random()),
                    f"c{i}": 0.5 + rng.random(),
                }
            )
        ss = bind(eg.linearize(eg.derive(chain(n)).eom), vals).state_space(outputs=[f"x{n}"])
        A, B, C, D = ss.A, ss.B, ss.C, ss.D
        k = len(A)
        F = np.zeros((k + 1, k + 1))
        F[:k, :k], F[:k, k] = A, B[:, 0]
        E = expm(F * (T[1] - T[0]))
        Phi, Gam = E[:k, :k], E[:k, k]

        def loop(Phi=Phi, Gam=Gam, C=C, D=D, k=k):
            x, X = np.zeros(k), np.empty((T.size, k))
            for j in range(T.size):
                X[j] = x
                x = Phi @ x + Gam
            return (X @ C.T)[:, 0] + D[0, 0]

        t_floor, y_ref = timed(loop, repeats)
        t_eom, r = timed(lambda ss=ss: step_response(ss, T), repeats)
        sys_c, lti = control.ss(A, B, C, D), signal.lti(A, B, C, D)
        t_ctrl, yc = timed(lambda s=sys_c: control.step_response(s, T).outputs, repeats)
        t_sci, ys = timed(lambda s=lti: signal.step(s, T=T)[1], repeats)
        scale = np.abs(y_ref).max()
        rows.append(
            (
                n,
                k,
                t_eom,
                t_floor,
                t_ctrl,
                t_sci,
                *(np.abs(np.ravel(y) - y_ref).max() / scale for y in (r.y[0], yc, ys)),
            )
        )

    print(
        f"Step response of an N-mass chain, {T.size} samples; medians of warm runs; BLAS threads = "
        f"{args.threads}; python {sys.version.split()[0]}, numpy {np.__version__}, control {control.__version__}"
    )
    print(
        "\ntimes (ms)                 eomgen  expm loop (floor)  eomgen/floor  python-control  scipy.signal.step"
    )
    for n, k, te, tf, tc, ts, *_ in rows:
        print(
            f"  N = {n:3d} ({k:3d} states)   {1e3 * te:7.2f}  {1e3 * tf:17.1f}  {te / tf:12.3f}  "
            f"{1e3 * tc:14.1f}  {1e3 * ts:17.1f}"
        )
    print("\nmax |y - y_floor| / max |y|      eomgen  python-control  scipy.signal.step")
    for n, _, _, _, _, _, ee, ec, es in rows:
        print(f"  N = {n:3d}                     {ee:8.1e}  {ec:14.1e}  {es:17.1e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
