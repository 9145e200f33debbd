"""The linear layer: M, C, K, equilibria, outputs, state space and transfer functions."""

from __future__ import annotations

from eomgen.linear.mck import LinearModel, OperatingPoint, equilibrium, linearize
from eomgen.linear.outputs import Output, output
from eomgen.linear.statespace import StateSpace, state_space
from eomgen.linear.transfer import (
    NestedTransfer,
    TransferFunction,
    characteristic_polynomial,
    nested_transfer,
    transfer,
)

__all__ = [
    "LinearModel",
    "NestedTransfer",
    "OperatingPoint",
    "Output",
    "StateSpace",
    "TransferFunction",
    "characteristic_polynomial",
    "equilibrium",
    "linearize",
    "nested_transfer",
    "output",
    "state_space",
    "transfer",
]
