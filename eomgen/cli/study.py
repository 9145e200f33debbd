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

from eomgen.cli.common import FILE_HELP, UsageError, add_common, load_system

__all__ = ["conditions", "count", "register", "spec_range", "tolerance", "vary"]

#: The most points a grid of the command line may have (memory: about 8 bytes per metric each).
LARGEST_GRID = 10**8
#: The most samples of one Monte Carlo run on the command line.
LARGEST_SAMPLES = 10**8
_NAME = r"[A-Za-z_][A-Za-z_0-9]*"
_METRIC = r"[A-Za-z_][A-Za-z_0-9@.+\-]*(\[[^\[\]]+\])?"  # zeta, magnitude@10, peak_gain[x2 - x1]
_OPS = ("<=", ">=", "<", ">")
#: The sampling methods of ``--method`` (those of :data:`eomgen.study.montecarlo.METHODS`;
#: named here so that building the parser imports no engine).
METHODS = ("random", "sobol", "halton")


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
    from eomgen.model.ranges import value_problem
    from eomgen.model.units import role_of, to_si

    role = role_of(_parameter(system, name, option).unit) or "any"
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


def _progress() -> bool:
    """Whether the sweep shows its tqdm bar: when progress is shown (see eomgen.cli.progress)."""
    from eomgen.cli import progress

    return progress.enabled()


#: The data files ``sweep -o`` writes, by extension.
DATA_FORMATS = (".csv", ".nc", ".parquet")


def _data_format(path: str) -> str:
    """The data format of ``-o`` by its extension; a device or pipe (``/dev/stdout``) gets CSV."""
    import os
    import stat

    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):
        mode = 0
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode) or path.startswith("/dev/"):
        return ".csv"
    ext = os.path.splitext(path)[1].lower()
    if ext not in DATA_FORMATS:
        msg = (
            f"-o {path}: sweep writes {', '.join(DATA_FORMATS)} files "
            f"(CSV, netCDF, Parquet by the extension), not {ext or 'a file without extension'!r}"
        )
        raise UsageError(msg)
    return ext


def _values_of(result: Any, name: str, option: str) -> Any:
    """A metric or parameter over the points, ``(points, values per point)``; named when unknown."""
    import numpy as np

    if name in result:
        return np.asarray(result[name]).reshape(result.size, -1)
    columns = result.columns()
    if name in columns:
        return np.asarray(columns[name]).reshape(result.size, 1)
    known = ", ".join([*result.metrics, *result.coords])
    msg = f"{option}: '{name}' is neither a metric nor a varied parameter of the sweep (known: {known})"
    raise UsageError(msg)


def _where_mask(result: Any, where: list[tuple[str, str, float]]) -> Any:
    """Where every condition holds, over the grid (a per-mode metric: in every mode)."""
    import numpy as np

    mask = np.ones(result.size, dtype=bool)
    for name, op, value in where:
        v = _values_of(result, name, "--where")
        if np.iscomplexobj(v):
            msg = f"--where: '{name}' is complex; compare a real metric"
            raise UsageError(msg)
        with np.errstate(invalid="ignore"):
            hit = {"<": v < value, "<=": v <= value, ">": v > value, ">=": v >= value}[op]
        mask &= hit.all(axis=1)
    return mask.reshape(result.shape)


def _kept(result: Any, mask: Any) -> Any:
    """The points where ``mask`` holds, as samples (one dimension ``point``)."""
    from dataclasses import replace

    import numpy as np

    flat = np.ravel(mask)
    n = int(flat.sum())
    coords = {k: (("point",), np.ravel(np.asarray(result[k]))[flat]) for k in result.coords}
    metrics = {}
    for k, (dims, v) in result.metrics.items():
        extra = dims[len(result.dims) :]
        rest = v.shape[len(result.dims) :]
        metrics[k] = (("point", *extra), v.reshape(result.size, *rest)[flat])
    return replace(result, dims=("point",), shape=(n,), coords=coords, metrics=metrics)


def _data_file(args: argparse.Namespace, result: Any, mask: Any, ext: str) -> None:
    """Stage ``-o`` (CSV, netCDF or Parquet): written with the other outputs at the end."""
    import os
    import tempfile
    from dataclasses import replace

    from eomgen.cli import files

    if mask is not None and ext == ".nc":
        data = replace(result, metrics={**result.metrics, "where": (result.dims, mask)})
    elif mask is not None:
        data = _kept(result, mask)
    else:
        data = result
    writer = {".csv": data.to_csv, ".nc": data.to_netcdf, ".parquet": data.to_parquet}[ext]
    with tempfile.TemporaryDirectory(prefix="eomgen-sweep-") as folder:
        path = os.path.join(folder, f"sweep{ext}")
        try:
            writer(path)
        except ImportError as err:
            need = {
                ".nc": "xarray (and netCDF4 or h5netcdf, or scipy)",
                ".parquet": "pandas and pyarrow",
            }
            msg = (
                f"-o {args.output_file}: writing {ext} files needs {need.get(ext, 'pandas')} "
                f"(pip install 'eomgen[sweep]'): {err}"
            )
            raise UsageError(msg) from None
        with open(path, "rb") as f:
            files.stage(args, "output_file", f.read())


def _chunk(args: argparse.Namespace) -> int | None:
    """``--chunk``: parameter sets evaluated together (and one Dask task's share)."""
    if args.chunk is None:
        return None
    return count(args.chunk, "--chunk", most=10**8)


def _engine_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--engine",
        choices=("numpy", "dask"),
        default="numpy",
        help="numpy (default), or dask: chunks as tasks on the active scheduler (pip install 'eomgen[dask]')",
    )
    p.add_argument(
        "--chunk",
        metavar="N",
        help="parameter sets evaluated together (default 262144): bounds the memory",
    )


def _is_stdout(path: str) -> bool:
    import os

    try:
        return path in ("/dev/stdout", "/dev/fd/1") or os.path.samefile(path, "/dev/stdout")
    except (OSError, ValueError):
        return False


def _fmt(x: float) -> str:
    import math

    return f"{x:.6g}" if math.isfinite(x) else ("∞" if x > 0 else "-∞" if x < 0 else "—")


def sweep_command(args: argparse.Namespace) -> int:
    """Run ``eomgen sweep``."""
    import numpy as np

    from eomgen.cli.numeric import _emit, _quantity
    from eomgen.cli.progress import stage

    ext = _data_format(args.output_file) if args.output_file else None
    where = [c for item in args.where for c in conditions(item)]
    system = load_system(args)
    axes = _axes(args, system)
    if not args.metric:
        msg = "sweep needs at least one --metric (zeta, omega_n, settling_time_2pct, ...)"
        raise UsageError(msg)
    extra = [n for n, _, _ in where if n not in axes and n not in args.metric]
    metrics = list(dict.fromkeys([*args.metric, *extra]))
    size = int(np.prod([a.size for a in axes.values()]))
    from eomgen.study.sweep import grid, sweep

    bar = _progress()
    stage("" if bar else f"sweeping {size} points")
    result = sweep(
        system,
        grid(**axes),
        metrics,
        input=args.input,
        output=args.output,
        engine=args.engine,
        chunk=_chunk(args),
        progress=bar,
    )
    stage("writing")
    mask = _where_mask(result, where) if where else None
    units = dict(result.units)
    rows = []
    data_metrics = {}
    for name in metrics:
        v = np.asarray(result[name])
        shown_name = name
        if np.iscomplexobj(v):
            v, shown_name = v.real, f"{name} (real part)"
        finite = v[np.isfinite(v)]
        lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (np.nan, np.nan)
        unit = "" if units.get(name, "") == "1" else units.get(name, "")
        rows.append([shown_name, unit or "—", _fmt(lo), _fmt(hi), str(int(v.size - finite.size))])
        data_metrics[name] = {"unit": units.get(name, ""), "min": lo, "max": hi}
    varied = [
        f"{n} ({a.size} values, {_quantity(float(a[0]), units.get(n, ''), args.units)} to "
        f"{_quantity(float(a[-1]), units.get(n, ''), args.units)})"
        for n, a in axes.items()
    ]
    title = f"Sweep of {system.name}: {size} points"
    notes = ["varied: " + "; ".join(varied)]
    kept = None
    if mask is not None:
        kept = int(mask.sum())
        shown = " and ".join(args.where)
        notes.append(f"where {shown}: {kept} of {size} points ({100 * kept / size:.3g} %)")
    if args.plot:
        from eomgen.cli.numeric import _save_plot
        from eomgen.numeric import parameter_values
        from eomgen.present.maps import design_map

        nominal = {str(k): v for k, v in parameter_values(system).items()}
        label = " and ".join(args.where) if args.where else "spec met"
        _save_plot(
            args,
            lambda: design_map(
                result, metrics[0], region=mask, region_label=label, nominal=nominal
            ),
        )
    if ext is not None:
        _data_file(args, result, mask, ext)
        rows_out = size if mask is None or ext == ".nc" else kept
        notes.append(f"-o {args.output_file}: {rows_out} points")
        if _is_stdout(args.output_file):
            from eomgen.cli import files

            files.commit(args)  # the data is the output: no summary after it
            return 0
        args.output_file = None  # the data file is staged; the summary goes to standard output
    data = {
        "system": system.name,
        "points": size,
        "varied": {
            n: {"count": a.size, "from": float(a[0]), "to": float(a[-1]), "unit": units.get(n, "")}
            for n, a in axes.items()
        },
        "metrics": data_metrics,
        "where": {"conditions": args.where, "points": kept} if mask is not None else None,
    }
    headers = ["metric", "unit", "min", "max", "not computed"]
    return _emit(args, title, [("Metrics over the grid", headers, rows)], notes, data)


def _samples_csv(frame: Any) -> str:
    """The samples as CSV: units in the header (``k [N/m]``, as ``sweep -o`` writes), passed as 1/0."""
    units = frame.attrs.get("units", {})

    def unit(column: str) -> str:
        for name in sorted(units, key=len, reverse=True):
            if column == name or column.startswith(f"{name}_"):
                return units[name]
        return ""

    shown = frame.assign(passed=frame["passed"].astype(int))
    shown.columns = [f"{c} [{unit(c)}]" if unit(c) else c for c in shown.columns]
    return shown.to_csv(index=False, float_format="%.17g")


def montecarlo_command(args: argparse.Namespace) -> int:
    """Run ``eomgen montecarlo``."""
    from eomgen.cli.numeric import _emit, _quantity
    from eomgen.cli.progress import stage

    tols = [tolerance(t) for t in args.tol]
    specs = [spec_range(s) for s in args.spec]
    n = count(args.n, "-n")
    seed = None if args.seed is None else count(args.seed, "--seed", least=0, most=2**63 - 1)
    system = load_system(args)
    if not tols:
        msg = "montecarlo needs at least one --tol NAME=PCT% (e.g. --tol k=5%)"
        raise UsageError(msg)
    if not specs:
        msg = "montecarlo needs at least one --spec METRIC=LO..HI (e.g. --spec zeta=0.3..0.7)"
        raise UsageError(msg)
    from eomgen.numeric import parameter_values
    from eomgen.study.distributions import tol
    from eomgen.study.montecarlo import monte_carlo

    nominal = {str(k): v for k, v in parameter_values(system).items()}
    laws = {}
    for name, pct in tols:
        _parameter(system, name, f"--tol {name}")
        if name in laws:
            msg = f"--tol {name}: the parameter is given twice"
            raise UsageError(msg)
        if name not in nominal or not nominal[name]:
            msg = f"--tol {name}: the parameter has no nominal value other than 0 (give it with --set)"
            raise UsageError(msg)
        laws[name] = tol(nominal[name], pct, law=args.law)
    spec = {}
    for metric, lo, hi in specs:
        if metric in spec:
            msg = f"--spec {metric}: the metric is given twice"
            raise UsageError(msg)
        spec[metric] = (lo, hi)
    bar = _progress()
    stage("" if bar else f"evaluating {n} parameter sets")
    r = monte_carlo(
        system,
        laws,
        n,
        spec=spec,
        seed=seed,
        method=args.method,
        input=args.input,
        output=args.output,
        engine=args.engine,
        chunk=_chunk(args),
        progress=bar,
    )
    stage("writing")
    if args.csv:
        from eomgen.cli import files

        files.stage(args, "csv", _samples_csv(r.samples))
    units = {p.name: p.unit for p in system.parameters}
    lo, hi = r.ci
    digits = _distinguishing_digits(100 * lo, 100 * hi)
    rows = [
        [
            f"{100 * r.rate:.{digits}g} %",
            f"{100 * lo:.{digits}g} % to {100 * hi:.{digits}g} %",
            str(r.passed),
            str(r.n),
        ]
    ]
    law_rows = [
        [
            name,
            _quantity(nominal[name], units.get(name, ""), args.units),
            f"± {pct:g} %",
            "uniform over the band" if args.law == "uniform" else "normal, 3σ = the band",
        ]
        for name, pct in tols
    ]
    spec_rows = [
        [m, "—" if a is None else _fmt(a), "—" if b is None else _fmt(b)]
        for m, (a, b) in r.spec.items()
    ]
    fail_rows = [
        [mode, str(count_), f"{100 * count_ / r.n:.3g} %"]
        for mode, count_ in r.failures.items()
        if count_
    ]
    modes = [m for m, c in r.failures.items() if c]
    rank_rows = [
        [p, _fmt(score), *(_fmt(float(r.influence.loc[p, m])) for m in modes)]
        for p, score in r.ranking
    ]
    sections = [
        ("Tolerances", ["parameter", "nominal", "band", "law"], law_rows),
        ("Spec", ["metric", "low", "high"], spec_rows),
        (
            "Yield",
            ["yield", f"{100 * r.confidence:g} % Wilson interval", "passed", "sets"],
            rows,
        ),
    ]
    if fail_rows:
        sections.append(("Failures", ["mode", "sets", "share"], fail_rows))
    if rank_rows:
        sections.append(
            (
                "Influence on failures",
                ["parameter", "score", *(f"d: {m}" for m in modes)],
                rank_rows,
            )
        )
    notes = [
        f"{r.n} sets, {r.method} samples, seed {r.seed} (--seed {r.seed} repeats this run). "
        "d is the difference of the parameter's mean between the sets failing that way and the "
        "other sets, in standard deviations of the parameter; the score weighs |d| by the "
        "share of the failures (docs/sweeps.md)."
    ]
    data = {
        "system": system.name,
        "n": r.n,
        "seed": r.seed,
        "method": r.method,
        "law": args.law,
        "tolerances": dict(tols),
        "spec": {m: {"low": a, "high": b} for m, (a, b) in r.spec.items()},
        "yield": r.rate,
        "passed": r.passed,
        "confidence": r.confidence,
        "interval": [lo, hi],
        "failures": r.failures,
        "ranking": [{"parameter": p, "score": s_} for p, s_ in r.ranking],
    }
    return _emit(args, f"Tolerance study of {system.name}", sections, notes, data)


def _distinguishing_digits(lo: float, hi: float) -> int:
    """Significant digits (4 at least, 10 at most) that tell ``lo`` from ``hi`` when they differ.

    A yield of 100000 out of 100000 has the Wilson interval 99.996 % to 100 %: at four
    digits both ends would print as 100 %.

    Examples
    --------
    >>> _distinguishing_digits(42.0, 47.5), _distinguishing_digits(99.99616, 100.0)
    (4, 5)
    """
    digits = 4
    while digits < 10 and lo != hi and f"{lo:.{digits}g}" == f"{hi:.{digits}g}":
        digits += 1
    return digits


def register(subparsers: Any) -> None:
    """Add ``sweep`` and ``montecarlo`` to the ``eomgen`` parser."""
    text = "metrics over a grid of parameter values: a design map (CSV, netCDF, Parquet, plot)"
    p = subparsers.add_parser("sweep", help=text, description=text)
    p.add_argument("file", metavar="FILE", help=FILE_HELP)
    add_common(p)
    p.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="NAME=LO:HI:COUNT[:log]",
        help="a parameter's range: COUNT values from LO to HI (units allowed); repeatable",
    )
    p.add_argument(
        "--metric",
        action="append",
        default=[],
        metavar="METRIC",
        help="zeta, omega_n, poles, dc_gain, peak_gain, resonance, settling_time_2pct, "
        "overshoot, magnitude@W, or an expression (k/m); repeatable",
    )
    p.add_argument(
        "--where",
        action="append",
        default=[],
        metavar="CONDITION",
        help="keep the points where it holds: 'zeta>0.3', '0.3<=zeta<=0.7'; repeatable (and)",
    )
    p.add_argument("--input", metavar="NAME", help="the input of the transfer-function metrics")
    p.add_argument("--output", metavar="SPEC", help="the output of the transfer-function metrics")
    p.add_argument("--plot", metavar="OUT.png", help="save the design map (PNG, PDF or SVG)")
    _engine_options(p)
    p.set_defaults(func=sweep_command)

    text = "tolerance study: the yield against a spec and the parts that matter (Monte Carlo)"
    p = subparsers.add_parser("montecarlo", help=text, description=text)
    p.add_argument("file", metavar="FILE", help=FILE_HELP)
    add_common(p)
    p.add_argument(
        "--tol",
        action="append",
        default=[],
        metavar="NAME=PCT%",
        help="a tolerance band, nominal ± PCT %% (uniform; see --law); repeatable",
    )
    p.add_argument(
        "--spec",
        action="append",
        default=[],
        metavar="METRIC=LO..HI",
        help="a metric's range: zeta=0.3..0.7, settling_time_2pct=..1; repeatable",
    )
    p.add_argument("-n", default="100000", help="parameter sets (default 100000; 1e6 is fine)")
    p.add_argument("--seed", help="the seed, to repeat a run (default: a new one, printed)")
    p.add_argument("--method", choices=METHODS, default="random", help="how the samples are drawn")
    p.add_argument(
        "--law",
        choices=("uniform", "normal"),
        default="uniform",
        help="a --tol band as a uniform law (default) or a normal law with 3σ = the band",
    )
    p.add_argument("--input", metavar="NAME", help="the input of the transfer-function metrics")
    p.add_argument("--output", metavar="SPEC", help="the output of the transfer-function metrics")
    p.add_argument("--csv", metavar="OUT.csv", help="write every sample and its metrics")
    _engine_options(p)
    p.set_defaults(func=montecarlo_command)
