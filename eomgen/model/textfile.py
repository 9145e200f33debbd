"""Reading input files safely: regular files only, under a size limit, UTF-8 with or without BOM.

Every file eomgen reads (a system file, a CSV of samples) goes through
:func:`read_text`. A file that is not a regular file (``/dev/zero``, a
directory, a named pipe) or is larger than the limit is refused before a
byte is read, so a mistyped path never hangs the program or fills memory.
The limit is :data:`DEFAULT_MAX_BYTES` (32 MB, a network of about 250,000
elements) for a system file and :data:`DEFAULT_MAX_DATA_BYTES` (256 MB,
about 15 million rows of three columns) for a data file, unless the
environment variable ``EOMGEN_MAX_INPUT_SIZE`` (system files) or
``EOMGEN_MAX_DATA_SIZE`` (data files) sets another: bytes, or a number with
``k``, ``M`` or ``G`` (``"50M"``). A UTF-8 byte-order mark, which spreadsheet
programs write at the start of their exports, is accepted and dropped.

Examples
--------
>>> import os, tempfile
>>> with tempfile.NamedTemporaryFile("wb", suffix=".csv", delete=False) as f:
...     _ = f.write("\\ufefft,x\\n0,1\\n".encode())
>>> read_text(f.name, what="CSV file")
't,x\\n0,1\\n'
>>> os.unlink(f.name)
>>> read_text("/dev/zero")
Traceback (most recent call last):
  ...
eomgen.errors.DeclarationError: /dev/zero: not a regular file (a character device); give a file
"""

from __future__ import annotations

import os
import re
import stat

from eomgen.errors import DeclarationError

__all__ = [
    "DATA_ENVIRONMENT",
    "DEFAULT_MAX_BYTES",
    "DEFAULT_MAX_DATA_BYTES",
    "ENVIRONMENT",
    "max_input_bytes",
    "read_text",
]

#: The largest system file read unless ``EOMGEN_MAX_INPUT_SIZE`` says otherwise (32 MB).
DEFAULT_MAX_BYTES = 32_000_000
#: The largest data file (CSV) read unless ``EOMGEN_MAX_DATA_SIZE`` says otherwise (256 MB).
DEFAULT_MAX_DATA_BYTES = 256_000_000
#: The environment variable that sets the limit of system files.
ENVIRONMENT = "EOMGEN_MAX_INPUT_SIZE"
#: The environment variable that sets the limit of data files.
DATA_ENVIRONMENT = "EOMGEN_MAX_DATA_SIZE"
_SIZE = re.compile(r"\s*(\d+(?:\.\d*)?)\s*([kKMG]?)B?\s*")
_FACTORS = {"": 1, "k": 1e3, "K": 1e3, "M": 1e6, "G": 1e9}
_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a named pipe"),
    (stat.S_ISSOCK, "a socket"),
)


def max_input_bytes(*, data: bool = False) -> int:
    """Return the size limit in bytes of a system file, or of a data file if ``data``.

    Raises
    ------
    DeclarationError
        If the variable is set to something that is not a size.

    Examples
    --------
    >>> max_input_bytes() >= 1
    True
    """
    variable = DATA_ENVIRONMENT if data else ENVIRONMENT
    text = os.environ.get(variable, "")
    if not text.strip():
        return DEFAULT_MAX_DATA_BYTES if data else DEFAULT_MAX_BYTES
    match = _SIZE.fullmatch(text)
    if match is None or float(match[1]) <= 0:
        msg = f"{variable}={text!r}: expected a size in bytes such as 10000000 or '50M'"
        raise DeclarationError(msg)
    return max(1, int(float(match[1]) * _FACTORS[match[2]]))


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def _check(shown: str, info: os.stat_result, what: str, limit: int, variable: str) -> None:
    if not stat.S_ISREG(info.st_mode):
        msg = f"{shown}: not a regular file ({_kind(info.st_mode)}); give a file"
        raise DeclarationError(msg)
    if info.st_size > limit:
        msg = (
            f"{shown}: the {what} is too large ({info.st_size:,} bytes; the limit is "
            f"{limit:,} bytes, set {variable} to raise it)"
        )
        raise DeclarationError(msg)


def read_text(
    path: str | os.PathLike[str],
    *,
    what: str = "file",
    limit: int | None = None,
    data: bool = False,
) -> str:
    """Return the text of the regular file ``path`` (UTF-8, a leading BOM dropped).

    Parameters
    ----------
    path : str or path-like
        The file. Symbolic links are followed.
    what : str
        What the file is, for messages (``"system file"``, ``"CSV file"``).
    limit : int, optional
        The largest size accepted, in bytes (default :func:`max_input_bytes`).
    data : bool
        The file holds data (a CSV), with the larger limit of data files.

    Returns
    -------
    str
        The text, with a byte-order mark removed and line ends as written.

    Raises
    ------
    DeclarationError
        If the path is not a string or path, the file is missing, unreadable,
        not a regular file, larger than the limit, or not UTF-8; the message
        starts with the path.

    Examples
    --------
    >>> read_text("no/such.toml", what="system file")
    Traceback (most recent call last):
      ...
    eomgen.errors.DeclarationError: no/such.toml: cannot read the file: No such file or directory
    """
    if isinstance(path, bool) or not isinstance(path, str | os.PathLike):
        msg = f"expected the path of a {what} (a string), got {type(path).__name__} {path!r:.60}"
        raise DeclarationError(msg)
    shown = os.fspath(path)
    if not shown:
        msg = f"the path of the {what} is empty"
        raise DeclarationError(msg)
    variable = DATA_ENVIRONMENT if data else ENVIRONMENT
    if limit is None:
        limit = max_input_bytes(data=data)
    try:
        _check(shown, os.stat(path), what, limit, variable)  # before opening: a pipe would wait
        with open(path, "rb") as f:
            _check(shown, os.fstat(f.fileno()), what, limit, variable)  # the file opened
            raw = f.read(limit + 1)
    except OSError as err:
        msg = f"{shown}: cannot read the file: {err.strerror or err}"
        raise DeclarationError(msg) from None
    if len(raw) > limit:  # it grew while being read
        msg = f"{shown}: the {what} is too large (over {limit:,} bytes; set {variable})"
        raise DeclarationError(msg)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        msg = f"{shown}: the {what} is not UTF-8 text ({err.reason} at byte {err.start})"
        raise DeclarationError(msg) from None
    return text.removeprefix("\ufeff")
