r"""Exact polynomials in s to accurate coefficients, roots and gain.

With rational coefficients (every bound value enters as the exact rational of
its float) the common factors of a numerator and a denominator cancel
exactly, and the roots come from the square-free factors at 40 digits, so that
repeated and clustered roots keep full double precision. The bound transfer
function (:mod:`eomgen.numeric.bound`) is built from these.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from eomgen.notation import s

__all__ = ["coefficients_and_roots"]


def _poly(expr: sp.Expr) -> sp.Poly | None:
    try:
        return sp.Poly(expr, s, domain=sp.QQ)
    except (sp.polys.polyerrors.PolynomialError, sp.polys.polyerrors.CoercionFailed):
        return None


def _roots(P: sp.Poly) -> list[complex]:
    """Roots of an exact polynomial: square-free parts, each solved at 40 digits."""
    import mpmath

    out: list[complex] = []
    for f, mult in P.sqf_list()[1]:
        c = f.all_coeffs()
        if f.degree() == 1:
            found = [complex(-c[1] / c[0])]
        else:
            with mpmath.workdps(40):
                try:
                    r = mpmath.polyroots(
                        [mpmath.mpf(x.p) / x.q for x in c], maxsteps=400, extraprec=200
                    )
                except mpmath.libmp.NoConvergence:  # pragma: no cover - very clustered roots
                    r = np.roots([float(x) for x in c])
                found = [complex(z) for z in r]
        out += found * mult
    return sorted(out, key=lambda z: (-z.real, -z.imag))


def coefficients_and_roots(
    num: sp.Expr, den: sp.Expr
) -> tuple[list[float], list[float], np.ndarray, np.ndarray, float]:
    """Return ``(num, den, zeros, poles, gain)`` of ``num/den`` in s, reduced, with a monic denominator.

    With rational coefficients the common factors are cancelled exactly and the
    roots are found at 40 digits from the square-free factors, so that repeated
    and clustered roots keep full double precision.

    Examples
    --------
    >>> n, d, z, p, k = coefficients_and_roots(s + 1, (s + 1) * (s**2 + 2 * s + 1))
    >>> d, p.tolist(), k
    ([1.0, 2.0, 1.0], [(-1+0j), (-1+0j)], 1.0)
    """
    P, Q = _poly(num), _poly(den)
    if P is not None and Q is not None and not Q.is_zero:
        g = P.gcd(Q)
        P, Q = P.quo(g), Q.quo(g)
        P, Q = P * (1 / Q.LC()), Q.monic()
        num_c = [float(c) for c in P.all_coeffs()]
        den_c = [float(c) for c in Q.all_coeffs()]
        zeros = _roots(P) if not P.is_zero else []
        poles = _roots(Q)
        gain = float(P.LC()) if not P.is_zero else 0.0
    else:  # irrational coefficients: double precision
        num_c, den_c = (
            [complex(c).real for c in sp.Poly(sp.N(e, 30), s).all_coeffs()] for e in (num, den)
        )
        lead = den_c[0]
        num_c, den_c = [c / lead for c in num_c], [c / lead for c in den_c]
        zeros, poles = list(np.roots(num_c)), list(np.roots(den_c))
        gain = next((c for c in num_c if c != 0), 0.0)
    return (num_c, den_c, np.array(zeros, dtype=complex), np.array(poles, dtype=complex), gain)
