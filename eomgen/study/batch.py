"""A batch: the parameter arrays of one chunk and the intermediate results its kernels share.

Kernels of one sweep evaluated on one :class:`Batch` compute the state
matrices, eigenvalues, modes, coefficients, modal forms, peaks and step figures
once, whichever metrics ask for them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from eomgen.study import batched
from eomgen.study.compiled import Compiled
from eomgen.study.model import Pair, StudyModel
from eomgen.study.stepfigures import step_figures

__all__ = ["Batch", "Context"]


@dataclass(frozen=True)
class Context:
    """What a batch needs of the model: the parameters' names (argument order) and the state matrix."""

    names: tuple[str, ...]
    system: tuple[Compiled, int] | None = None

    @classmethod
    def of(cls, model: StudyModel) -> Context:
        """The context of ``model`` with the pieces compiled so far."""
        return cls(tuple(model.symbols), model._cache.get("A"))


class Batch:
    """Parameter arrays (1-D, one entry per set) and the intermediate results shared by kernels."""

    def __init__(
        self, context: Context, arrays: Mapping[str, np.ndarray], fixed: Mapping[str, float]
    ) -> None:
        sizes = {np.shape(a)[0] for a in arrays.values()}
        self.size = sizes.pop() if sizes else 1
        self.context = context
        self.args = [
            np.asarray(arrays[k], dtype=float) if k in arrays else float(fixed[k])
            for k in context.names
        ]
        self.cache: dict[Any, Any] = {}

    def get(self, key: Any, build: Any) -> Any:
        """Compute ``build()`` once per batch."""
        if key not in self.cache:
            self.cache[key] = build()
        return self.cache[key]

    # shared intermediate results ------------------------------------------------------
    def poles(self) -> np.ndarray:
        """The system's poles, sorted by magnitude: ``(size, n)``."""

        def build() -> np.ndarray:
            compiled, n = self.context.system  # type: ignore[misc]
            A = compiled.matrix(self.size, (n, n), *self.args)
            return batched.sort_poles(batched.eigenvalues(A))

        return self.get("poles", build)

    def modes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(omega_n, zeta)`` of the system's modes: ``(size, n_modes)`` each."""
        return self.get("modes", lambda: batched.modes(self.poles()))

    def coefficients(self, pair: Pair) -> tuple[np.ndarray, np.ndarray]:
        """Numerator and denominator coefficients of a ``tf`` pair: ``(size, k)`` each."""

        def build() -> tuple[np.ndarray, np.ndarray]:
            assert pair.num is not None
            assert pair.den is not None
            num, den = (
                np.stack(c.values(self.size, *self.args), axis=1) for c in (pair.num, pair.den)
            )
            return num, den

        return self.get(("coefficients", pair.output), build)

    def modal(self, pair: Pair) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Poles, residues and direct term of the pair: ``H = D + Σ r_i/(s - p_i)``."""
        return self.get(("modal", pair.output), lambda: self._modal(pair))

    def _modal(self, pair: Pair) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = pair.n
        if pair.route == "tf":
            num, den = self.coefficients(pair)
            poles = batched.split_repeated(batched.eigenvalues(batched.companion(den)))
            direct = num[:, 0] / den[:, 0] if num.shape[1] == den.shape[1] else np.zeros(self.size)
            if num.shape[1] == den.shape[1]:
                num = num - direct[:, None] * den
            return poles, batched.residues(poles, num, den), direct
        A = pair.A.matrix(self.size, (n, n), *self.args)  # type: ignore[union-attr]
        bcd = np.stack(pair.BCD.values(self.size, *self.args), axis=1)  # type: ignore[union-attr]
        b, c, d = bcd[:, :n], bcd[:, n : 2 * n], bcd[:, 2 * n]
        poles, V = np.linalg.eig(A)
        with np.errstate(all="ignore"):
            try:
                vb = np.linalg.solve(V, b[:, :, None].astype(complex))[:, :, 0]
            except np.linalg.LinAlgError:
                vb = np.einsum("bij,bj->bi", np.linalg.pinv(V), b.astype(complex))
            res = np.einsum("bj,bji->bi", c.astype(complex), V) * vb
        return poles.astype(complex), res, d

    def peak(self, pair: Pair) -> tuple[np.ndarray, np.ndarray]:
        """Peak gain and resonance of the pair."""

        def build() -> tuple[np.ndarray, np.ndarray]:
            if pair.route == "tf":  # the system's poles include the pair's
                num, den = self.coefficients(pair)
                wn, zeta = (
                    self.modes() if self.context.system else batched.modes(self.modal(pair)[0])
                )
                return batched.peak(batched.polynomial_magnitude(num, den), wn, zeta)
            poles, res, d = self.modal(pair)
            return batched.peak(batched.modal_magnitude(poles, res, d), *batched.modes(poles))

        return self.get(("peak", pair.output), build)

    def step(self, pair: Pair) -> dict[str, np.ndarray]:
        """Settling times and overshoot of the pair's unit step response."""
        return self.get(("step", pair.output), lambda: step_figures(*self.modal(pair)))
