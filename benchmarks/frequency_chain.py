"""Bode data of a bound N-mass chain: eomgen vs a modal floor, python-control and polynomial coefficients.

The chain is ground -(k1, c1)- m1 -(k2, c2)- m2 ... mN with the force on mN;
values are random but seeded (m in [1, 2] kg, k in [1, 2] kN/m, c in [0.5, 1.5]
N*s/m). Each method evaluates X_N/F (the drive point) at 1e5 log-spaced
frequencies from 0.01 to 1000 rad/s; times are medians of warm repeats in one
process, and `eomgen/floor` is the ratio of the two (the target: at most 1.5).

The modal floor is the plain modal form: one eigendecomposition of A, then
H = sum r_i / (j w - lambda_i) vectorized over all frequencies.

Accuracy: the largest relative error against an independent reference, a direct
solve of the second-order form (K - w^2 M + j w C) x = b at 2000 of the
frequencies (its own LU per frequency, no state space), for X_N/F and for the
far output X_1/F, which falls like w^-2N at high frequency. Where |X_1/F| falls
below the floating-point range (N = 200 above about 170 rad/s) eomgen refuses
the response with a NumericalError instead of returning NaN or 0: the table
shows where, and the error is then measured on the frequencies below.
python-control and np.polyval are run up to N = 50 (slow or meaningless beyond).

Usage: python benchmarks/frequency_chain.py [--quick] [--threads N]
"""

from __future__ import annotations

import sys

from common import chain, setup, timed  # shared pieces (benchmarks/common.py)


def main() -> int:
    args = setup(__doc__, "N = 2, 10 and 1e4 frequencies")
    import control
    import numpy as np
    from scipy import signal

    import eomgen as eg
    from eomgen.numeric import bind, frequency_response

    sizes, n_freq, repeats = ((2, 10), 10_000, 3) if args.quick else ((2, 10, 50, 200), 100_000, 5)
    w = np.geomspace(0.01, 1e3, n_freq)
    sub = np.linspace(0, n_freq - 1, 2000).astype(int)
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
        lin = bind(eg.linearize(eg.derive(chain(n)).eom), vals)
        ss = lin.state_space(outputs=[f"x{n}", "x1"])
        # reference: the second-order form, solved directly, 100 frequencies at a time
        ref = np.empty((2, sub.size), complex)
        for i in range(0, sub.size, 100):
            ws = w[sub[i : i + 100]]
            Z = (
                lin.K[None]
                - (ws**2)[:, None, None] * lin.M[None]
                + 1j * ws[:, None, None] * lin.C[None]
            )
            X = np.linalg.solve(
                Z, np.broadcast_to(lin.B0[:, 0].astype(complex), (ws.size, n))[..., None]
            )[..., 0]
            ref[:, i : i + 100] = X[:, [n - 1, 0]].T

        def err(H, ref=ref, upto=np.inf):
            H = H[:, sub] if H.shape[1] == n_freq else H
            keep = w[sub] <= upto
            with np.errstate(divide="ignore", invalid="ignore"):
                e = np.abs(H[:, keep] - ref[:, keep]) / np.abs(ref[:, keep])
            return np.nanmax(np.where(np.isfinite(e), e, np.inf), axis=1)

        drive = ss.select(outputs=[f"x{n}"])  # timed on the drive point, as the floor's figures are
        t_eom, fr_drive = timed(lambda drive=drive: frequency_response(drive, w), repeats)
        try:
            far, refused = frequency_response(ss.select(outputs=["x1"]), w).H, np.inf
        except eg.NumericalError as stop:  # below the floating-point range: refused, not NaN
            refused = stop.where
            far = frequency_response(ss.select(outputs=["x1"]), w[w < refused]).H
            far = np.concatenate([far, np.full((1, n_freq - far.shape[1]), np.nan)], axis=1)
        H_eom = np.vstack([fr_drive.H, far])
        A, b, C, D = drive.A, drive.B[:, 0], drive.C, drive.D[:, 0]

        def modal(A=A, b=b, C=C, D=D):
            lam, V = np.linalg.eig(A)
            R = (C @ V) * np.linalg.solve(V, b.astype(complex))[None, :]
            return (
                R @ (1.0 / (1j * w[None, :] - lam[:, None])) + D[:, None]
            )  # (the floor's error: all outputs)

        t_floor, _ = timed(modal, repeats)
        with np.errstate(all="ignore"):
            H_floor = modal(C=ss.C, D=ss.D[:, 0])
        t_ctrl = t_poly = None
        e_ctrl = e_poly = (None, None)
        if n <= 50:
            sys_c = control.ss(A, drive.B, C, drive.D)
            t_ctrl, _ = timed(
                lambda s=sys_c: control.frequency_response(s, w).complex, max(1, repeats // 2)
            )
            H_ctrl = control.frequency_response(control.ss(A, ss.B, ss.C, ss.D), w[sub]).complex[
                :, 0, :
            ]
            nums, den = signal.ss2tf(A, drive.B, C, drive.D)

            def poly(nums=nums, den=den):
                jw = 1j * w
                return np.array([np.polyval(row, jw) for row in nums]) / np.polyval(den, jw)

            t_poly, _ = timed(poly, repeats)
            e_ctrl, e_poly = err(H_ctrl), err(poly(nums=signal.ss2tf(A, ss.B, ss.C, ss.D)[0]))
        e_eom = err(H_eom, upto=refused)
        rows.append(
            (n, t_eom, t_floor, t_ctrl, t_poly, e_eom, err(H_floor), e_ctrl, e_poly, refused)
        )

    def ms(t):
        return f"{1e3 * t:.1f}" if t is not None else "—"

    def sci(x):
        return f"{x:.1e}" if x is not None else "—"

    print(
        f"Bode of an N-mass chain, {n_freq:.0e} frequencies; medians of warm runs; "
        f"BLAS threads = {args.threads}; python {sys.version.split()[0]}, numpy {np.__version__}, "
        f"control {control.__version__}"
    )
    print(
        "\ntimes (ms)                 eomgen  modal floor  eomgen/floor  python-control  np.polyval"
    )
    for n, te, tf, tc, tp, *_ in rows:
        print(
            f"  N = {n:3d} ({2 * n:3d} states)   {ms(te):>7s}  {ms(tf):>11s}  {te / tf:12.2f}  "
            f"{ms(tc):>14s}  {ms(tp):>10s}"
        )
    print(
        "\nmax relative error vs a direct solve of (K - w^2 M + j w C) x = b"
        "\n                                 eomgen   modal floor  python-control  np.polyval"
    )
    for n, _, _, _, _, ee, ef, ec, ep, refused in rows:
        for k, label in enumerate((f"X{n}/F (drive point)", "X1/F (far output)")):
            print(
                f"  N = {n:3d}  {label:20s}  {sci(ee[k]):>8s}  {sci(ef[k]):>11s}  "
                f"{sci(ec[k]):>14s}  {sci(ep[k]):>10s}"
            )
        if np.isfinite(refused):
            print(
                f"           X1/F refused (NumericalError) from {refused:.4g} rad/s: |X1/F| is "
                "below the floating-point range there; its error is over the frequencies below"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
