"""Inputs: forces, torques and prescribed motions, each acting on one node.

The input's name is the name of its time function: ``Force("F", at="x")``
contributes :math:`F(t)` to the equations of motion of ``x``.

Examples
--------
>>> from eomgen.notation import input_function
>>> Force("F", at="x").signal == input_function("F")
True
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import sympy as sp

from eomgen.errors import ModelError
from eomgen.model.elements import GROUND, Domain
from eomgen.notation import input_function

__all__ = ["Force", "Motion", "MotionKind", "Torque"]


def _check(name: str, at: object, sign: object) -> None:
    if not isinstance(name, str) or not name.isidentifier():
        msg = f"source name {name!r} must be an identifier"
        raise ModelError(msg)
    if not isinstance(at, str) or not at or at == GROUND:
        msg = f"source '{name}': at must be a moving node, got {at!r}"
        raise ModelError(msg)
    if sign not in (1, -1):
        msg = f"source '{name}': sign must be +1 or -1, got {sign!r}"
        raise ModelError(msg)


@dataclass(frozen=True, slots=True)
class Force:
    """A force input acting on node ``at``, along its positive direction (``sign=-1``: against it).

    Examples
    --------
    >>> Force("F", at="x", sign=-1).load
    -F(t)
    """

    name: str
    at: str
    sign: int = 1

    domain = Domain.TRANSLATIONAL

    def __post_init__(self) -> None:
        _check(self.name, self.at, self.sign)

    @property
    def signal(self) -> sp.Expr:
        """The input's time function."""
        return input_function(self.name)

    @property
    def load(self) -> sp.Expr:
        """The force applied along the node's positive direction."""
        return self.sign * self.signal


@dataclass(frozen=True, slots=True)
class Torque(Force):
    """A torque input acting on the rotational node ``at``.

    Examples
    --------
    >>> Torque("tau", at="theta").load
    tau(t)
    """

    domain = Domain.ROTATIONAL


class MotionKind(StrEnum):
    """What a motion source prescribes."""

    POSITION = "position"
    VELOCITY = "velocity"


@dataclass(frozen=True, slots=True)
class Motion:
    r"""A prescribed motion of node ``at``: its position :math:`w(t)` or its velocity.

    The node's position becomes a known function of time; what is attached to
    it is driven by it (the spring and damper of problem 4.15 see
    :math:`w` and :math:`\dot w`).

    Examples
    --------
    >>> Motion("w", at="top").kind
    <MotionKind.POSITION: 'position'>
    """

    name: str
    at: str
    kind: MotionKind = MotionKind.POSITION

    def __post_init__(self) -> None:
        _check(self.name, self.at, 1)
        try:
            object.__setattr__(self, "kind", MotionKind(self.kind))
        except ValueError:
            msg = f"source '{self.name}': kind must be 'position' or 'velocity', got {self.kind!r}"
            raise ModelError(msg) from None

    @property
    def signal(self) -> sp.Expr:
        """The input's time function (a position or a velocity)."""
        return input_function(self.name)
