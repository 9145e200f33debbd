r"""What an element's value fields accept and what they hold: :data:`ExprLike` in, ``sp.Expr`` out.

An element takes a number, a parameter name or a sympy expression for each value
(``eg.Spring("k", k=100, between=("x", "ground"))``, ``k="k_1"``, ``k=2*k0``) and
``__post_init__`` normalises it to a sympy expression (:func:`~eomgen.model.elements.as_expr`),
so a field is read as ``sp.Expr``. A type checker sees both sides through the field's
annotation: :class:`Field` is a descriptor *type* whose ``__set__`` takes what the
constructor accepts and whose ``__get__`` returns what the field holds (mypy types a
dataclass's ``__init__`` parameter by a descriptor field's ``__set__``). No ``Field``
is ever made: the dataclasses keep their slots, and :func:`default` is the field's
plain default value.

Examples
--------
>>> import eomgen as eg
>>> eg.Spring("k", k=100, between=("x", "ground")).k
100
>>> eg.Mass("m", at="x", m="m_1").m
m_1
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Generic, TypeAlias, TypeVar, overload

import sympy as sp

__all__ = [
    "ExprField",
    "ExprLike",
    "Field",
    "GravityField",
    "Number",
    "OptionalExprField",
    "PointsField",
    "default",
]

#: A value an element accepts: a number, a parameter name, or a sympy expression.
ExprLike: TypeAlias = sp.Expr | int | float | str
#: A number or a sympy expression (a gravity component: no parameter names).
Number: TypeAlias = sp.Expr | int | float

In = TypeVar("In", contravariant=True)
Out = TypeVar("Out", covariant=True)


class Field(Generic[In, Out]):
    """The type of a field set from ``In`` and read as ``Out`` (for type checkers; never made).

    Examples
    --------
    >>> Field.__name__
    'Field'
    """

    @overload
    def __get__(self, obj: None, owner: type[Any]) -> Field[In, Out]: ...
    @overload
    def __get__(self, obj: object, owner: type[Any]) -> Out: ...
    def __get__(self, obj: object, owner: type[Any]) -> Out | Field[In, Out]:
        raise TypeError("Field is a type, not a descriptor in use")  # noqa: EM101

    def __set__(self, obj: object, value: In) -> None:
        raise TypeError("Field is a type, not a descriptor in use")  # noqa: EM101


#: A value field that always holds an expression (``None``: the default parameter).
ExprField: TypeAlias = Field[ExprLike | None, sp.Expr]
#: A value field that may stay ``None`` (an optional quantity).
OptionalExprField: TypeAlias = Field[ExprLike | None, sp.Expr | None]
#: A gravity component: a number or an expression.
GravityField: TypeAlias = Field[Number, sp.Expr]
#: A bar's points: node name to position, as a mapping or pairs.
PointsField: TypeAlias = Field[
    Mapping[str, ExprLike] | Sequence[tuple[str, ExprLike]], tuple[tuple[str, sp.Expr], ...]
]


def default(value: object = None) -> Any:
    """Return ``value``, typed to stand as the default of a :class:`Field` annotation.

    Examples
    --------
    >>> default(), default(sp.Integer(0))
    (None, 0)
    """
    return value
