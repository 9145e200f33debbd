"""The study commands: ``sweep`` (a design map over a grid) and ``montecarlo`` (a tolerance study).

* ``eomgen sweep FILE --vary "k=1e4:1e5:200" --vary "c=500:5000:200" --metric zeta
  --metric settling_time_2pct [--where "zeta>0.3"] [-o sweep.csv|.nc|.parquet]
  [--plot map.png]``: the metrics over the grid of the varied parameters (the
  others keep their values from the file or ``--set``). ``--vary NAME=LO:HI:COUNT``
  spaces COUNT values evenly from LO to HI (``:log`` at the end: geometrically);
  LO and HI may carry a unit (``"k=10 kN/m:100 kN/m:50"``). ``--where`` keeps the
  points meeting every condition (``"zeta>0.3"``, ``"0.3<=zeta<=0.7"``) in
  ``-o`` and outlines them on the plot. Without ``-o`` a summary is printed.
* ``eomgen montecarlo FILE --tol "k=5%" --tol "c=10%" --spec "zeta=0.3..0.7"
  [--spec "settling_time_2pct=..1"] [-n 1e6] [--seed S] [--method sobol]
  [--law normal] [--csv samples.csv]``: the yield with its Wilson interval, the
  failures by mode and the parameters ranked by their influence on failures.
  ``--tol k=5%`` is ``eg.tol(k, 5)``: **uniform over nominal ± 5 %**, or with
  ``--law normal`` normal with 3σ = 5 %.

Every malformed ``--vary``, ``--tol``, ``--spec``, ``--where``, count or seed is
one line naming the option and what is wrong, exit 2, before any work.

Examples
--------
>>> vary("k=1e4:1e5:200")
('k', '1e4', '1e5', 200, 'linear')
>>> spec_range("settling_time_2pct=..1", "--spec")
('settling_time_2pct', None, 1.0)
>>> conditions("0.3<=zeta<0.7")
[('zeta', '>=', 0.3), ('zeta', '<', 0.7)]
"""

from __future__ import annotations

import argparse
import math
import re
from typing import Any

from eomgen.cli.common import UsageError

__all__ = ["conditions", "count", "register", "spec_range", "tolerance", "vary"]

#: The most points a grid of the command line may have (memory: about 8 bytes per metric each).
LARGEST_GRID = 10**8
#: The most samples of one Monte Carlo run on the command line.
LARGEST_SAMPLES = 10**8
_NAME = r"[A-Za-z_][A-Za-z_0-9]*"
_METRIC = r"[A-Za-z_][A-Za-z_0-9@.+\-]*"
_OPS = ("<=", ">=", "<", ">")


def count(text: str, option: str, *, least: int = 1, most: int = LARGEST_SAMPLES) -> int:
    """Read a count: a whole number (``200``, ``1e6``) between ``least`` and ``most``.

    Examples
    --------
    >>> count("1e6", "-n")
    1000000
    >>> count("-5", "-n")
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: -n: expected a whole number >= 1, got '-5'
    """
    try:
        value = float(text)
    except (TypeError, ValueError):
        value = math.nan
    if not math.isfinite(value) or value != int(value) or value < least:
        msg = f"{option}: expected a whole number >= {least}, got {text!r}"
        raise UsageError(msg)
    if value > most:
        msg = f"{option}: {text!r} is above the limit of {most:g}"
        raise UsageError(msg)
    return int(value)


def vary(text: str) -> tuple[str, str, str, int, str]:
    """Read ``--vary NAME=LO:HI:COUNT[:log]``: the name, the limits as typed, the count, the spacing.

    Examples
    --------
    >>> vary("c = 500:5000:10:log")
    ('c', '500', '5000', 10, 'log')
    >>> vary("c=500:5000")
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: --vary 'c=500:5000': expected NAME=LO:HI:COUNT (e.g. k=1e4:1e5:200), optionally :log
    """
    name, sep, rest = text.partition("=")
    parts = [p.strip() for p in rest.split(":")]
    name = name.strip()
    spacing = "linear"
    if len(parts) == 4 and parts[3].lower() in ("log", "lin", "linear"):
        spacing = "log" if parts[3].lower() == "log" else "linear"
        parts = parts[:3]
    if not sep or not re.fullmatch(_NAME, name) or len(parts) != 3 or not all(parts):
        msg = f"--vary {text!r}: expected NAME=LO:HI:COUNT (e.g. k=1e4:1e5:200), optionally :log"
        raise UsageError(msg)
    n = count(parts[2], f"--vary {name}: the count", least=2, most=LARGEST_GRID)
    return name, parts[0], parts[1], n, spacing


def tolerance(text: str) -> tuple[str, float]:
    """Read ``--tol NAME=PCT%``: the parameter and the half-width of its band in per cent.

    Examples
    --------
    >>> tolerance("k=5%")
    ('k', 5.0)
    >>> tolerance("k=5")
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: --tol 'k=5': expected NAME=PCT% (e.g. k=5%)
    """
    name, sep, rest = text.partition("=")
    name, rest = name.strip(), rest.strip()
    if not sep or not re.fullmatch(_NAME, name) or not rest.endswith("%"):
        msg = f"--tol {text!r}: expected NAME=PCT% (e.g. k=5%)"
        raise UsageError(msg)
    try:
        pct = float(rest[:-1])
    except ValueError:
        pct = math.nan
    if not math.isfinite(pct) or not 0 < pct < 100:
        msg = f"--tol {name}: the tolerance must be above 0 % and below 100 %, got {rest!r}"
        raise UsageError(msg)
    return name, pct


def _limit(text: str, option: str) -> float | None:
    if not text.strip():
        return None
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        msg = f"{option}: the limit {text.strip()!r} is not a finite number"
        raise UsageError(msg)
    return value


def spec_range(text: str, option: str = "--spec") -> tuple[str, float | None, float | None]:
    """Read ``METRIC=LO..HI`` (either side may be left empty: ``..1``, ``0.3..``).

    Examples
    --------
    >>> spec_range("zeta=0.3..0.7")
    ('zeta', 0.3, 0.7)
    >>> spec_range("zeta=0.7..0.3")
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: --spec zeta: the range 0.7..0.3 is empty
    """
    name, sep, rest = text.partition("=")
    name = name.strip()
    lo_text, dots, hi_text = rest.partition("..")
    if not sep or not re.fullmatch(_METRIC, name) or not dots:
        msg = f"{option} {text!r}: expected METRIC=LO..HI (e.g. zeta=0.3..0.7, settling_time_2pct=..1)"
        raise UsageError(msg)
    lo, hi = _limit(lo_text, f"{option} {name}"), _limit(hi_text, f"{option} {name}")
    if lo is None and hi is None:
        msg = f"{option} {name}: give at least one limit (LO.., ..HI or LO..HI)"
        raise UsageError(msg)
    if lo is not None and hi is not None and not lo < hi:
        msg = f"{option} {name}: the range {lo_text.strip()}..{hi_text.strip()} is empty"
        raise UsageError(msg)
    return name, lo, hi


def conditions(text: str) -> list[tuple[str, str, float]]:
    """Read ``--where``: ``NAME OP NUMBER`` or ``NUMBER OP NAME OP NUMBER`` (OP: <, <=, >, >=).

    Examples
    --------
    >>> conditions("settling_time_2pct < 1")
    [('settling_time_2pct', '<', 1.0)]
    >>> conditions("zeta=0.3")
    Traceback (most recent call last):
      ...
    eomgen.cli.common.UsageError: --where 'zeta=0.3': expected NAME>NUMBER, NAME<=NUMBER or LO<NAME<HI
    """
    pieces = [p.strip() for p in re.split(r"(<=|>=|<|>)", text)]
    bad = f"--where {text!r}: expected NAME>NUMBER, NAME<=NUMBER or LO<NAME<HI"
    flip = {"<": ">", ">": "<", "<=": ">=", ">=": "<="}

    def number(piece: str) -> float:
        try:
            value = float(piece)
        except ValueError:
            raise UsageError(bad) from None
        if not math.isfinite(value):
            msg = f"--where {text!r}: {piece!r} is not a finite number"
            raise UsageError(msg)
        return value

    if len(pieces) == 3 and re.fullmatch(_METRIC, pieces[0]):
        return [(pieces[0], pieces[1], number(pieces[2]))]
    if len(pieces) == 3 and re.fullmatch(_METRIC, pieces[2]):
        return [(pieces[2], flip[pieces[1]], number(pieces[0]))]
    if len(pieces) == 5 and re.fullmatch(_METRIC, pieces[2]):
        name = pieces[2]
        return [(name, flip[pieces[1]], number(pieces[0])), (name, pieces[3], number(pieces[4]))]
    raise UsageError(bad)


def _parameter(system: Any, name: str, option: str) -> Any:
    """The system's parameter ``name`` (with its value and unit), or a one-line error."""
    known = {p.name: p for p in system.parameters}
    used = {x.name for x in system.symbols}
    if name not in known or name not in used:
        names = ", ".join(sorted(n for n in known if n in used)) or "none"
        msg = f"{option}: system '{system.name}' has no parameter '{name}' (parameters: {names})"
        raise UsageError(msg)
    return known[name]


def _bound(system: Any, name: str, text: str, option: str) -> float:
    """A limit of ``--vary`` in SI for the parameter's role, checked as ``--set`` checks a value."""
    from eomgen.cli.common import _role
    from eomgen.model.ranges import value_problem
    from eomgen.model.units import to_si

    role = _role(_parameter(system, name, option).unit)
    value = to_si(text, role, name=name, context=option).value
    problem = value_problem(role, value, text, neglect=True)
    if problem:
        msg = f"{option}: parameter '{name}': {problem}"
        raise UsageError(msg)
    return value


def _axes(args: argparse.Namespace, system: Any) -> dict[str, Any]:
    import numpy as np

    axes: dict[str, Any] = {}
    total = 1
    for item in args.vary:
        name, lo_text, hi_text, n, spacing = vary(item)
        option = f"--vary {name}"
        if name in axes:
            msg = f"{option}: the parameter is varied twice"
            raise UsageError(msg)
        lo, hi = (_bound(system, name, t, option) for t in (lo_text, hi_text))
        if not lo < hi:
            msg = f"{option}: the range {lo_text}..{hi_text} is empty (LO must be below HI)"
            raise UsageError(msg)
        if spacing == "log" and lo <= 0:
            msg = f"{option}: a :log range needs LO above 0, got {lo_text!r}"
            raise UsageError(msg)
        total *= n
        if total > LARGEST_GRID:
            msg = f"--vary: the grid has more than {LARGEST_GRID:g} points; use fewer values"
            raise UsageError(msg)
        axes[name] = np.geomspace(lo, hi, n) if spacing == "log" else np.linspace(lo, hi, n)
    if not axes:
        msg = "sweep needs at least one --vary NAME=LO:HI:COUNT"
        raise UsageError(msg)
    return axes


def _progress() -> Any:
    """A tqdm progress bar on standard error when progress is shown (see eomgen.cli.progress)."""
    from eomgen.cli import progress

    if not progress.enabled():
        return None
    return "tqdm"


def _where_mask(columns: Any, where: list[tuple[str, str, float]], option: str = "--where") -> Any:
    import numpy as np

    mask = None
    for name, op, value in where:
        if name not in columns:
            known = ", ".join(str(c) for c in columns)
            msg = f"{option}: '{name}' is neither a metric nor a varied parameter (known: {known})"
            raise UsageError(msg)
        v = np.asarray(columns[name], dtype=float)
        with np.errstate(invalid="ignore"):
            hit = {"<": v < value, "<=": v <= value, ">": v > value, ">=": v >= value}[op]
        mask = hit if mask is None else mask & hit
    return mask


def _data_file(args: argparse.Namespace, result: Any, mask: Any) -> None:
    """Stage ``-o`` as CSV, NetCDF or Parquet by its extension."""
    import io
    import os

    from eomgen.cli import files

    path = args.output_file
    ext = os.path.splitext(path)[1].lower()
    frame = result.to_dataframe().reset_index() if hasattr(result, "to_dataframe") else result
    if mask is not None:
        frame = frame[np.ravel(mask)] if False else frame[_flat(mask)]
    if ext == ".csv":
        files.stage(args, "output_file", frame.to_csv(index=False))
    elif ext == ".parquet":
        buffer = io.BytesIO()
        frame.to_parquet(buffer, index=False)
        files.stage(args, "output_file", buffer.getvalue())
    else:
        data = result if mask is None else result.assign(where=(tuple(result.dims), mask))
        files.stage(args, "output_file", bytes(data.to_netcdf()))


def _flat(mask: Any) -> Any:
    import numpy as np

    return np.ravel(np.asarray(mask))
