"""The problem library: the system files that ship inside the package.

Each problem of the textbook chapter is a TOML file in ``eomgen/problems/``
(the repository's ``systems/`` folder is a link to it), so it is found from
any folder, a notebook copied out of the repository, or an installed wheel.
A file's *key* is its name without ``.toml`` (``"4.4_hoist_direct"``); its
*number* is the part before the first underscore (``"4.4"``).

:func:`problem` accepts a key, a number, or a key with ``.toml``. A number
that names one file picks it. When a problem has several files, the one
whose key is the start of every other key is the problem's main system
(``4.4_hoist`` before ``4.4_hoist_direct``); otherwise (``4.5`` has
``4.5_suspension_before`` and ``4.5_suspension_after``) the number is
ambiguous and the error lists the keys to choose from.

Nothing here imports sympy until :func:`problem` loads a system, so
``eomgen list`` stays fast.

Examples
--------
>>> from eomgen.library import problem, problems
>>> problems("4.5")
['4.5_suspension_after', '4.5_suspension_before']
>>> problem("4.4").name
'Hoisting mechanism'
"""

from __future__ import annotations

import errno
import os
import re
import stat
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

from eomgen.errors import DeclarationError

if TYPE_CHECKING:  # pragma: no cover
    from eomgen.model import System

__all__ = [
    "Entry",
    "entries",
    "natural_key",
    "problem",
    "problem_path",
    "problems",
    "problems_folder",
    "read_entry",
]

_DIGITS = re.compile(r"(\d+)")


def natural_key(name: str) -> tuple[tuple[int, int | str], ...]:
    """Sort key that orders numbers by value: 4.2 before 4.10, ``sdof`` after the numbers.

    Examples
    --------
    >>> sorted(["4.10_a", "sdof", "4.2_b", "4.1_c"], key=natural_key)
    ['4.1_c', '4.2_b', '4.10_a', 'sdof']
    """
    parts = _DIGITS.split(name.lower())
    key: list[tuple[int, int | str]] = []
    for i, part in enumerate(parts):
        if i % 2:
            key.append((0, int(part)))
        elif part:
            key.append((1, part))
    return tuple(key)


def problems_folder() -> Path:
    """Return the folder of the packaged system files.

    Examples
    --------
    >>> (problems_folder() / "sdof.toml").is_file()
    True
    """
    return Path(str(resources.files("eomgen") / "problems"))


def _keys() -> list[str]:
    folder = problems_folder()
    return sorted((p.stem for p in folder.glob("*.toml")), key=natural_key)


def _number(key: str) -> str:
    return key.partition("_")[0]


def problems(number: str | None = None) -> list[str]:
    """Return the keys of the library's systems, in natural order (4.1, 4.2, …, 4.10).

    Parameters
    ----------
    number : str, optional
        Only the systems of this problem (``"4.2"``).

    Returns
    -------
    list of str
        Keys that :func:`problem` accepts.

    Examples
    --------
    >>> problems()[:3]
    ['4.1_balloon', '4.2_bungee_jump1', '4.2_bungee_jump2']
    >>> problems("4.13")
    ['4.13_rotational', '4.13_translational']
    """
    keys = _keys()
    if number is None:
        return keys
    return [k for k in keys if _number(k) == str(number)]


def _resolve(key: str) -> str:
    name = str(key).strip()
    name = name.removesuffix(".toml")
    keys = _keys()
    if name in keys:
        return name
    candidates = [k for k in keys if _number(k) == name]
    if len(candidates) == 1:
        return candidates[0]
    main = [k for k in candidates if all(o.startswith(k) for o in candidates)]
    if len(main) == 1:
        return main[0]
    if candidates:
        msg = f"problem {name} has {len(candidates)} systems; name one: " + ", ".join(candidates)
    else:
        msg = f"{name}: no such problem in the library (eomgen list shows them)"
    raise DeclarationError(msg)


def problem_path(key: str) -> Path:
    """Return the path of a library system file.

    Parameters
    ----------
    key : str
        A key (``"4.4_hoist"``), a problem number (``"4.4"``) or a file name.

    Raises
    ------
    DeclarationError
        When no system, or more than one, fits ``key``.

    Examples
    --------
    >>> problem_path("4.10").name
    '4.10_disk_drive.toml'
    >>> problem_path("4.5")
    Traceback (most recent call last):
      ...
    eomgen.errors.DeclarationError: problem 4.5 has 2 systems; name one: 4.5_suspension_after, 4.5_suspension_before
    """
    return problems_folder() / f"{_resolve(key)}.toml"


def problem(key: str) -> System:
    """Load a system of the library by key or problem number.

    Parameters
    ----------
    key : str
        ``"4.9"``, ``"4.9_car_suspension"`` or ``"4.9_car_suspension.toml"``.

    Returns
    -------
    System

    Raises
    ------
    DeclarationError
        When no system, or more than one, fits ``key``.

    Examples
    --------
    >>> import eomgen as eg
    >>> eg.problem("4.9").name
    'Car suspension'
    >>> eg.problem("9.9")
    Traceback (most recent call last):
      ...
    eomgen.errors.DeclarationError: 9.9: no such problem in the library (eomgen list shows them)
    """
    from eomgen.model.declare import loads

    path = problem_path(key)
    return loads(path.read_text(encoding="utf-8"), path=f"systems/{path.name}")


@dataclass(frozen=True, slots=True)
class Entry:
    """One line of ``eomgen list``: a file's key, name, source and first sentence."""

    key: str
    file: str
    name: str
    source: str
    description: str


def _first_sentence(text: str, limit: int = 100) -> str:
    text = " ".join(text.split())
    end = text.find(". ")
    sentence = text if end < 0 else text[: end + 1]
    return sentence if len(sentence) <= limit else sentence[: limit - 1].rstrip() + "…"


def read_entry(path: str | os.PathLike[str]) -> Entry:
    """Read the ``[system]`` table of a file (TOML only; no sympy).

    Raises
    ------
    OSError, UnicodeDecodeError, tomllib.TOMLDecodeError
        When the file cannot be read or parsed.

    Examples
    --------
    >>> read_entry(problem_path("sdof")).name
    'Mass-spring-damper'
    """
    if not stat.S_ISREG(os.stat(path).st_mode):  # a pipe or device would block or never end
        raise OSError(errno.EINVAL, "not a regular file")
    with open(path, "rb") as f:
        data = tomllib.loads(f.read().decode("utf-8-sig"))  # a byte-order mark is accepted
    table = data.get("system", {})
    if not isinstance(table, dict):
        table = {}
    key = Path(path).stem
    return Entry(
        key=key,
        file=str(path),
        name=str(table.get("name", key)),
        source=str(table.get("source", "")),
        description=_first_sentence(str(table.get("description", ""))),
    )


def entries(folder: str | os.PathLike[str] | None = None) -> list[Path]:
    """Return the ``*.toml`` files of ``folder`` (default: the library) in natural order.

    Examples
    --------
    >>> [p.name for p in entries()][-1]
    'sdof.toml'
    """
    where = problems_folder() if folder is None else Path(folder)
    return sorted(where.glob("*.toml"), key=lambda p: natural_key(p.stem))
