"""Budgets of dense steps: what an O(n^3)-time, O(n^2)-memory step would cost, checked first.

A dense eigenvalue problem or a dense state matrix of a large model can take
hours or more memory than the machine has: a spring network of 33,333 masses
has 66,666 states, and its dense state matrix alone is 35 GB. Before such a
step, a command estimates its cost (:class:`DenseCost`: states, bytes, flops)
and :func:`check` compares it with the budget: :data:`DENSE_MEMORY` bytes
and :data:`DENSE_FLOPS` floating-point operations, or the environment
variables ``EOMGEN_DENSE_MEMORY`` (a size: ``2G``, ``500M``) and
``EOMGEN_DENSE_FLOPS`` (a number: ``1e13``). Beyond it, :class:`DenseBudgetError`
names the command, the model's size, the cost and what would work instead.

The flop counts are the textbook ones (Golub and Van Loan): about
:math:`10 n^3` for the eigenvalues of an n-by-n matrix (Hessenberg reduction
and the QR iteration), :math:`30 n^3` for a generalized (QZ) problem,
:math:`\\tfrac{2}{3} n^3` for an LU factorization.

Examples
--------
>>> cost = DenseCost("the dense state matrix", 66_666, 8 * 66_666**2, 10.0 * 66_666**3)
>>> cost.gigabytes > 35
True
>>> check("analyze", "network", cost, "eomgen analyze --modes 20", memory=2e9, flops=1e12)
Traceback (most recent call last):
  ...
eomgen.numeric.dense_cost.DenseBudgetError: analyze: 'network' has 66,666 states: the dense state matrix needs 35.6 GB and 3e+15 flops, beyond the budget of 2 GB and 1e+12 flops (EOMGEN_DENSE_MEMORY, EOMGEN_DENSE_FLOPS); instead: eomgen analyze --modes 20
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from eomgen.errors import NumericalError

__all__ = [
    "DENSE_FLOPS",
    "DENSE_MEMORY",
    "DenseBudgetError",
    "DenseCost",
    "analysis_cost",
    "budget",
    "check",
    "response_cost",
    "state_space_cost",
]

#: The default memory budget of one dense step, in bytes (``EOMGEN_DENSE_MEMORY``).
DENSE_MEMORY = 2e9
#: The default flop budget of one dense step (``EOMGEN_DENSE_FLOPS``): about a minute at 20 Gflop/s.
DENSE_FLOPS = 1e12
MEMORY_VARIABLE = "EOMGEN_DENSE_MEMORY"
FLOPS_VARIABLE = "EOMGEN_DENSE_FLOPS"
_SIZE = re.compile(r"\s*([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*([kKMGT]?)B?\s*")
_FACTORS = {"": 1.0, "k": 1e3, "K": 1e3, "M": 1e6, "G": 1e9, "T": 1e12}


class DenseBudgetError(NumericalError):
    """A dense step whose estimated memory or flops are beyond the budget (nothing was computed)."""


@dataclass(frozen=True, slots=True)
class DenseCost:
    """The estimated cost of a dense step: what it is, the states, the bytes and the flops."""

    what: str
    states: int
    bytes: float
    flops: float

    @property
    def gigabytes(self) -> float:
        """The memory in GB (10^9 bytes)."""
        return self.bytes / 1e9


def _read(variable: str, default: float, sizes: bool) -> float:
    text = os.environ.get(variable, "").strip()
    if not text:
        return default
    match = _SIZE.fullmatch(text)
    if match is None or float(match[1]) <= 0 or (match[2] and not sizes):
        form = "a size in bytes such as 2000000000 or '2G'" if sizes else "a number such as 1e12"
        msg = f"{variable}={text!r}: expected {form}"
        raise DenseBudgetError(msg)
    return float(match[1]) * _FACTORS[match[2]]


def budget() -> tuple[float, float]:
    """Return the budget (bytes, flops): the environment's, else the defaults.

    Raises
    ------
    DenseBudgetError
        If a variable is set to something that is not a positive size or number.

    Examples
    --------
    >>> budget() == (DENSE_MEMORY, DENSE_FLOPS) or min(budget()) > 0
    True
    """
    return _read(MEMORY_VARIABLE, DENSE_MEMORY, True), _read(FLOPS_VARIABLE, DENSE_FLOPS, False)


def state_space_cost(coordinates: int, outputs: int = 1, inputs: int = 1) -> DenseCost:
    """Return the cost of a dense state space of a model with ``coordinates`` (2n states).

    M^-1 [K C B] is one LU (2/3 n^3) and a solve with 2n + m right-hand sides
    (2 n^2 each); A is (2n)^2 floats beside M, C, K (3 n^2).

    Examples
    --------
    >>> c = state_space_cost(1000)
    >>> c.states, round(c.gigabytes, 3)
    (2000, 0.056)
    """
    n = coordinates
    states = 2 * n
    memory = 8.0 * (states * states + 3 * n * n + states * (outputs + inputs))
    flops = 2 / 3 * n**3 + 2.0 * n * n * (2 * n + inputs)
    return DenseCost("the dense state matrix", states, memory, flops)


def analysis_cost(coordinates: int, pairs: int = 1) -> DenseCost:
    """Return the cost of dense poles and zeros: eig(A) and one Rosenbrock pencil per pair.

    Examples
    --------
    >>> c = analysis_cost(3333)
    >>> c.states, f"{c.flops:.1e}"
    (6666, '1.2e+13')
    """
    base = state_space_cost(coordinates)
    n = base.states
    pencil = n + 2
    memory = base.bytes + 8.0 * 3 * pencil * pencil  # the pencil's two matrices and a work copy
    flops = base.flops + 10.0 * n**3 + pairs * 30.0 * pencil**3
    return DenseCost(
        "dense poles and zeros (eigenvalues of A and of the Rosenbrock pencil)", n, memory, flops
    )


def response_cost(coordinates: int, outputs: int = 1) -> DenseCost:
    """Return the cost of a dense time response: the state space, then an eigen- or
    exponential-based solution of the 2n states (about 30 (2n)^3 flops, four 2n-by-2n arrays).

    Examples
    --------
    >>> response_cost(100).states
    200
    """
    base = state_space_cost(coordinates, outputs)
    n = base.states
    return DenseCost(
        "a dense time response", n, base.bytes + 8.0 * 4 * n * n, base.flops + 30.0 * n**3
    )


def _size(x: float) -> str:
    return f"{x / 1e9:.3g} GB" if x >= 1e8 else f"{x / 1e6:.3g} MB"


def check(
    command: str,
    model: str,
    cost: DenseCost,
    instead: str,
    *,
    memory: float | None = None,
    flops: float | None = None,
) -> None:
    """Raise :class:`DenseBudgetError` when ``cost`` is beyond the budget; else return.

    Parameters
    ----------
    command : str
        What is asked (``"analyze"``, ``"step"``), for the message.
    model : str
        The model's name.
    cost : DenseCost
        The estimate.
    instead : str
        What would work instead (named in the message).
    memory, flops : float, optional
        The budget; by default :func:`budget`.

    Examples
    --------
    >>> check("step", "car", state_space_cost(2), "nothing")
    """
    limit_memory, limit_flops = budget()
    limit_memory = limit_memory if memory is None else memory
    limit_flops = limit_flops if flops is None else flops
    if cost.bytes <= limit_memory and cost.flops <= limit_flops:
        return
    msg = (
        f"{command}: '{model}' has {cost.states:,} states: {cost.what} needs {_size(cost.bytes)} "
        f"and {cost.flops:.0e} flops, beyond the budget of {_size(limit_memory)} and "
        f"{limit_flops:.0e} flops ({MEMORY_VARIABLE}, {FLOPS_VARIABLE}); instead: {instead}"
    )
    raise DenseBudgetError(msg)
