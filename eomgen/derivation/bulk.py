"""Bulk symbolic work with Python's cyclic garbage collector paused.

Deriving or realizing a large model builds millions of sympy objects that
live on; each full pass of the cyclic collector walks all of them, so the
passes that allocation triggers make the work grow faster than the model
(a 3·10⁴-element network derived a third faster with the collector paused).
sympy's expressions hold no reference cycles of their own: reference counts
free what is dropped, and whatever cycles there are wait for the collector
until the block ends.

Examples
--------
>>> import gc
>>> with paused_gc():
...     gc.isenabled()
False
>>> gc.isenabled()
True
"""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["paused_gc"]


@contextmanager
def paused_gc() -> Iterator[None]:
    """Pause the cyclic garbage collector for the block (nested blocks are fine).

    Examples
    --------
    >>> with paused_gc(), paused_gc():
    ...     pass
    >>> gc.isenabled()
    True
    """
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()
