"""Output files written safely: checked before any work, written whole or not at all.

Every output option of every command (``-o``, ``--csv``, ``--plot``, and any
other listed in :data:`OUTPUTS`) goes through this module:

* :func:`check_outputs` runs before the command loads anything. It refuses
  a target that is the input file (FILE, ``--data``) or another output of
  the same command, a directory, a read-only file, a block device or socket,
  a folder that does not exist or cannot be written, and a plot whose
  extension matplotlib cannot write. Symbolic links are followed: the file
  a link points to is written, the link stays.
* :func:`stage` keeps a file's content in memory until the command has
  computed everything; :func:`commit` then writes each staged file. A
  regular file is written to a temporary file beside it and renamed over
  it (a reader never sees half a file, and a failure leaves the old file as
  it was); a character device or named pipe (``/dev/null``,
  ``/dev/stdout``) is written directly, never replaced.
* Every error names the option and the path the user typed, never the
  temporary file.

Examples
--------
>>> import argparse, os, tempfile
>>> folder = tempfile.mkdtemp()
>>> out = os.path.join(folder, "x.csv")
>>> args = argparse.Namespace(file=None, csv=out)
>>> _ = check_outputs(args)
>>> stage(args, "csv", "t,x\\n0,1\\n")
>>> commit(args)
>>> with open(out) as f:
...     f.read()
't,x\\n0,1\\n'
>>> check_outputs(argparse.Namespace(file=out, csv=out))  # doctest: +ELLIPSIS
Traceback (most recent call last):
  ...
eomgen.cli.common.UsageError: --csv ...x.csv: refusing to overwrite the input file FILE
"""

from __future__ import annotations

import argparse
import errno
import os
import stat
import sys
import tempfile
from dataclasses import dataclass

from eomgen.cli.common import UsageError

__all__ = [
    "INPUTS",
    "OUTPUTS",
    "Target",
    "check_outputs",
    "check_target",
    "commit",
    "figure_data",
    "figure_formats",
    "stage",
    "write",
    "write_stdout",
]

#: Attributes of a command's arguments that name output files, with their option.
OUTPUTS = {"output_file": "-o", "csv": "--csv", "plot": "--plot"}
#: Attributes that name input files, which no output may overwrite.
INPUTS = {"file": "FILE", "data": "--data", "batch": "--batch"}
#: Options whose file is a figure: its extension must be a format matplotlib writes.
FIGURES = frozenset({"plot"})
_CHECKED = "_eomgen_targets"
_STAGED = "_eomgen_staged"


@dataclass(frozen=True, slots=True)
class Target:
    """An output file, checked: the option, the path as typed, the file written."""

    option: str
    path: str
    real: str  # the path with symbolic links resolved
    direct: bool  # a device or pipe: written in place, never renamed over
    mode: int | None  # the permissions of an existing regular file


def _fail(option: str, path: str, problem: str) -> UsageError:
    return UsageError(f"{option} {path}: {problem}")


def figure_formats() -> dict[str, str]:
    """Return the figure formats matplotlib writes, by extension.

    Examples
    --------
    >>> "png" in figure_formats() and "svg" in figure_formats()
    True
    """
    from matplotlib.backend_bases import FigureCanvasBase

    return dict(FigureCanvasBase.get_supported_filetypes())


def _figure_format(path: str, option: str) -> None:
    ext = os.path.splitext(path)[1].lstrip(".").lower()
    formats = figure_formats()
    if ext not in formats:
        known = ", ".join(sorted(formats))
        problem = (
            f"unknown figure format {ext!r}" if ext else "the file name has no extension"
        ) + f" (formats: {known})"
        raise _fail(option, path, problem)


def check_target(path: object, option: str) -> Target:
    """Check that ``path`` can be written by ``option``; return the checked target.

    Raises
    ------
    UsageError
        Naming the option and the path, when the target cannot or must not be
        written.

    Examples
    --------
    >>> check_target("/dev/null", "-o").direct
    True
    >>> check_target("/no/such/folder/out.tex", "-o")
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: -o /no/such/folder/out.tex: the folder '/no/such/folder' does not exist
    """
    if not isinstance(path, str) or not path.strip():
        raise _fail(option, repr(path), "expected a file name")
    if "\0" in path:
        raise _fail(option, repr(path), "the file name contains a NUL character")
    try:
        info = os.stat(path)  # through every link, as the kernel follows them
    except FileNotFoundError:
        info = None  # a new file, or a link to one
    except (OSError, ValueError) as err:  # a loop of links, a name too long
        raise _fail(
            option, path, f"cannot follow the path: {getattr(err, 'strerror', None) or err}"
        ) from None
    if info is not None and (stat.S_ISCHR(info.st_mode) or stat.S_ISFIFO(info.st_mode)):
        if not os.access(path, os.W_OK):
            raise _fail(option, path, "the device or pipe cannot be written (permission denied)")
        return Target(option, path, path, direct=True, mode=None)  # /dev/stdout -> a pipe
    real = os.path.realpath(path)
    if info is None:
        folder = os.path.dirname(real) or "."
        shown = os.path.dirname(path) or "."
        if not os.path.isdir(folder):
            raise _fail(option, path, f"the folder {shown!r} does not exist")
        if not os.access(folder, os.W_OK | os.X_OK):
            raise _fail(option, path, f"cannot create a file in the folder {shown!r}")
        return Target(option, path, real, direct=False, mode=None)
    mode = info.st_mode
    if stat.S_ISDIR(mode):
        raise _fail(option, path, "is a directory; give a file name")
    if not stat.S_ISREG(mode):
        kind = "a block device" if stat.S_ISBLK(mode) else "a socket or special file"
        raise _fail(option, path, f"is {kind}; refusing to write to it")
    if not mode & 0o222 or not os.access(real, os.W_OK):
        raise _fail(option, path, "the file is read-only; not overwritten")
    folder = os.path.dirname(real) or "."
    if not os.access(folder, os.W_OK | os.X_OK):
        shown = os.path.dirname(path) or "."
        raise _fail(option, path, f"cannot replace a file in the folder {shown!r}")
    return Target(option, path, real, direct=False, mode=stat.S_IMODE(mode))


def _same(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return os.path.realpath(a) == os.path.realpath(b)


def check_outputs(args: argparse.Namespace) -> dict[str, Target]:
    """Check every output option of ``args`` before the command runs.

    Returns the checked targets by attribute name, and keeps them in
    ``args`` for :func:`stage` and :func:`commit`.

    Examples
    --------
    >>> check_outputs(argparse.Namespace(output_file="a.txt", csv="./a.txt"))
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: --csv ./a.txt: -o writes the same file
    """
    targets: dict[str, Target] = {}
    for attr, option in OUTPUTS.items():
        path = getattr(args, attr, None)
        if path is None:
            continue
        target = check_target(path, option)
        for source, name in INPUTS.items():
            given = getattr(args, source, None)
            if isinstance(given, str) and given and _same(target.real, given):
                raise _fail(option, path, f"refusing to overwrite the input file {name}")
        if attr in FIGURES:
            _figure_format(path, option)
        for other in targets.values():
            devices = target.direct and other.direct  # /dev/null twice is harmless
            if not devices and _same(target.real, other.real):
                raise _fail(option, path, f"{other.option} writes the same file")
        targets[attr] = target
    setattr(args, _CHECKED, targets)
    setattr(args, _STAGED, {})
    return targets


def stage(args: argparse.Namespace, attr: str, data: str | bytes) -> None:
    """Keep ``data`` for the output ``attr`` until :func:`commit` (nothing is written yet).

    Examples
    --------
    >>> a = argparse.Namespace(csv="/dev/null")
    >>> stage(a, "csv", "t\\n")
    >>> commit(a)
    """
    if _CHECKED not in vars(args):
        check_outputs(args)
    getattr(args, _STAGED)[attr] = data


def commit(args: argparse.Namespace) -> None:
    """Write every staged output of ``args`` (see :func:`write`); forget them.

    Examples
    --------
    >>> commit(argparse.Namespace())
    """
    staged: dict[str, str | bytes] = vars(args).get(_STAGED) or {}
    targets: dict[str, Target] = vars(args).get(_CHECKED) or {}
    for attr in list(staged):
        write(targets.get(attr) or check_target(getattr(args, attr), OUTPUTS[attr]), staged[attr])
        del staged[attr]


def write(target: Target, data: str | bytes) -> None:
    """Write ``data`` to a checked target: atomically, or in place for a device or pipe.

    Examples
    --------
    >>> write(check_target("/dev/null", "-o"), "nothing")
    """
    raw = data.encode("utf-8") if isinstance(data, str) else data
    if target.direct:
        try:
            # O_NONBLOCK: a pipe nobody reads fails at once (ENXIO) instead of waiting
            fd = os.open(target.real, os.O_WRONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
        except OSError as err:
            problem = (
                "no program is reading the named pipe"
                if err.errno == errno.ENXIO
                else f"cannot write: {err.strerror or err}"
            )
            raise _fail(target.option, target.path, problem) from None
        try:
            os.set_blocking(fd, True)
            with os.fdopen(fd, "wb") as f:
                f.write(raw)
        except OSError as err:
            raise _fail(
                target.option, target.path, f"cannot write: {err.strerror or err}"
            ) from None
        return
    folder = os.path.dirname(target.real) or "."
    mode = target.mode if target.mode is not None else 0o666 & ~_umask()
    tmp = ""
    try:
        fd, tmp = tempfile.mkstemp(
            dir=folder, prefix=f".{os.path.basename(target.real)}.", suffix=".tmp"
        )
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, target.real)
        tmp = ""
    except OSError as err:
        raise _fail(target.option, target.path, f"cannot write: {err.strerror or err}") from None
    finally:
        if tmp and os.path.lexists(tmp):
            os.unlink(tmp)


def figure_data(fig: object, path: str, *, dpi: int = 120) -> bytes:
    """Return a matplotlib figure saved in the format of ``path``'s extension, as bytes.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> figure_data(Figure(), "a.svg").startswith(b"<?xml")
    True
    """
    import io

    buffer = io.BytesIO()
    ext = os.path.splitext(path)[1].lstrip(".").lower()
    fig.savefig(buffer, format=ext, dpi=dpi)  # type: ignore[attr-defined]
    return buffer.getvalue()


def write_stdout(text: str) -> None:
    """Write ``text`` to standard output and flush it.

    Examples
    --------
    >>> write_stdout("hello\\n")
    hello
    """
    sys.stdout.write(text)
    sys.stdout.flush()


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
