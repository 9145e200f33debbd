"""Progress on long work: a line on stderr every few seconds while a command runs.

When standard error is a terminal (or ``EOMGEN_PROGRESS=1``), a command
that runs longer than :data:`FIRST` seconds shows what it is doing and for
how long, ``eomgen: derive chain.toml: reading the system file (4 s)``,
rewritten in place on a terminal, every :data:`EVERY` seconds, and erases
it when the command ends. ``EOMGEN_PROGRESS=0`` turns it off. Commands
name their current step with :func:`stage`. Nothing is shown for short
work, nor when standard error is a file or a pipe (so logs and tests see
only the result or the one-line error).

Examples
--------
>>> with Heartbeat("derive a.toml", enabled=False):
...     stage("deriving the equations")
"""

from __future__ import annotations

import os
import sys
import threading
import time
from types import TracebackType

__all__ = ["EVERY", "FIRST", "Heartbeat", "enabled", "stage"]

#: Seconds of work before the first progress line.
FIRST = 2.0
#: Seconds between progress lines.
EVERY = 5.0
_current = {"stage": "working"}


def stage(text: str) -> None:
    """Name the step the command is now doing (shown in the next progress line).

    An empty text keeps the heartbeat quiet while a progress bar of the step
    (``eomgen sweep``'s tqdm bar) has the line.

    Examples
    --------
    >>> stage("simulating")
    """
    _current["stage"] = text


def enabled() -> bool:
    """Whether progress lines are shown: ``EOMGEN_PROGRESS``, else whether stderr is a terminal.

    Examples
    --------
    >>> isinstance(enabled(), bool)
    True
    """
    setting = os.environ.get("EOMGEN_PROGRESS", "").strip()
    if setting:
        return setting not in ("0", "no", "false", "off")
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


class Heartbeat:
    """A background thread printing the command's stage and elapsed time while it runs.

    Examples
    --------
    >>> with Heartbeat("tf a.toml", enabled=False) as beat:
    ...     beat.lines
    0
    """

    def __init__(self, what: str, *, enabled: bool | None = None) -> None:
        self.what = what
        self.enabled = globals()["enabled"]() if enabled is None else enabled
        self.lines = 0
        self._done = threading.Event()
        self._thread: threading.Thread | None = None
        self._tty = False

    def __enter__(self) -> Heartbeat:
        stage("working")
        if self.enabled:
            try:
                self._tty = sys.stderr.isatty()
            except (AttributeError, ValueError):
                self._tty = False
            self._start = time.monotonic()
            self._thread = threading.Thread(target=self._run, name="eomgen-progress", daemon=True)
            self._thread.start()
        return self

    def _run(self) -> None:
        wait = FIRST
        while not self._done.wait(wait):
            if not _current["stage"]:  # a progress bar has the line
                wait = EVERY
                continue
            seconds = time.monotonic() - self._start
            text = f"eomgen: {self.what}: {_current['stage']} ({seconds:.0f} s)"
            end = "\r" if self._tty else "\n"
            print(("\r\033[K" if self._tty else "") + text, end=end, file=sys.stderr, flush=True)
            self.lines += 1
            wait = EVERY

    def __exit__(
        self,
        kind: type[BaseException] | None,
        err: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self._done.set()
        if self._thread is not None:
            self._thread.join()
            if self._tty and self.lines:
                print("\r\033[K", end="", file=sys.stderr, flush=True)
