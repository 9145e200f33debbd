"""Time budgets for symbolic steps that may not end (``sympy.solve`` on a hard relation).

:func:`time_limit` stops the code it guards after a number of seconds with
:class:`~eomgen.errors.IdentificationError` ("too large to solve ...").
It uses ``SIGALRM``, so it only limits code running in the main thread
of a POSIX process (as the command line does); elsewhere the code runs
without a limit. The default budget is :data:`SOLVE_SECONDS`, or the
environment variable ``EOMGEN_SOLVE_SECONDS``.

The alarm raises in whatever Python code is running when it fires. Where an
exception cannot propagate (a garbage-collector callback, a ``__del__``) it
would be lost, so the collector is paused while the budget runs (no
callback can then be interrupted), and the alarm repeats every 50 ms after
it first fires until the guarded code has stopped.

Examples
--------
>>> with time_limit(5, "solving 'k = 2'"):
...     _ = sum(range(10))
"""

from __future__ import annotations

import contextlib
import gc
import os
import signal
import threading
from collections.abc import Iterator

from eomgen.errors import IdentificationError

__all__ = ["SOLVE_SECONDS", "solve_seconds", "time_limit"]

#: The default time budget of one symbolic solve, in seconds.
SOLVE_SECONDS = 20.0


class _OutOfTime(BaseException):  # not an Exception: sympy's `except Exception` lets it pass
    pass


def solve_seconds() -> float:
    """Return the solve budget: ``EOMGEN_SOLVE_SECONDS`` if set to a positive number, else 20.

    Examples
    --------
    >>> solve_seconds() > 0
    True
    """
    try:
        value = float(os.environ.get("EOMGEN_SOLVE_SECONDS", SOLVE_SECONDS))
    except ValueError:
        return SOLVE_SECONDS
    return value if value > 0 else SOLVE_SECONDS


@contextlib.contextmanager
def time_limit(seconds: float, what: str) -> Iterator[None]:
    """Run the guarded block for at most ``seconds``, else raise IdentificationError.

    Parameters
    ----------
    seconds : float
        The budget.
    what : str
        What the block does, for the message (``"solving for k, m"``).

    Examples
    --------
    >>> import time
    >>> with time_limit(0.05, "waiting"):
    ...     time.sleep(1)
    Traceback (most recent call last):
      ...
    eomgen.errors.IdentificationError: too large to finish in time: waiting took over 0.05 s (set EOMGEN_SOLVE_SECONDS to allow more)
    """
    usable = hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return

    def expire(signum: int, frame: object) -> None:
        raise _OutOfTime

    previous = signal.signal(signal.SIGALRM, expire)
    collecting = gc.isenabled()
    gc.disable()
    signal.setitimer(signal.ITIMER_REAL, seconds, 0.05)  # then again every 50 ms
    try:
        yield
    except _OutOfTime:
        msg = (
            f"too large to finish in time: {what} took over {seconds:g} s "
            "(set EOMGEN_SOLVE_SECONDS to allow more)"
        )
        raise IdentificationError(msg) from None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if collecting:
            gc.enable()
