"""The ``identify`` command: parameters from recorded data, or from classic observations.

``eomgen identify FILE --data samples.csv --input F --output x --fit m,c,k``
fits the named parameters to a CSV file whose header names its columns (time
``t``, the input and the outputs, in SI); the other parameters take the
values declared in FILE or given with ``--set``. A fitted parameter given
with ``--set`` starts there; the others start from the record itself (its
steady state, period and decay, or time constant; :mod:`eomgen.numeric.record`),
so no guesses are needed. A column ``--omega`` makes it a frequency response: the output
columns hold magnitudes, and ``<output>_phase`` columns (degrees) the phases
when measured. ``--plot out.png`` draws the data with the fitted response.

``eomgen identify FILE --observe "half_cycle_ratio=-0.2" --observe "half_period=1.5 s"
--known "k=0.5 ozf/ft"`` turns observations into zeta, omega_n, omega_d (or
tau) and, with the known values (``--known``, ``--set`` and those declared in
FILE) and ``--relation``, into the element values, step by step.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="eomgen")
>>> register(parser.add_subparsers(dest="command"))
>>> parser.parse_args(["identify", "a.toml", "--observe", "zeta=1"]).observe
['zeta=1']
"""

from __future__ import annotations

import argparse
import csv
import io
import math
from typing import Any

from eomgen.cli.common import FILE_HELP, UsageError, add_common, emit, load_system, render
from eomgen.errors import DeclarationError, IdentificationError, ModelError

__all__ = ["read_columns", "register"]


def _fail(path: str, where: str, problem: str) -> DeclarationError:
    return DeclarationError(f"{path}: {where}{problem}")


def read_columns(path: str, names: list[str], increasing: str = "") -> dict[str, Any]:
    """Read the columns ``names`` of the CSV file ``path`` as float arrays.

    The first line that is not blank or a ``#`` comment is the header. Every
    problem is one line naming the file, the line and the column: a missing
    column, a value that is not a number, NaN or infinity, a short row, or
    values of the column ``increasing`` (the time) that do not increase.

    Examples
    --------
    >>> import os, tempfile
    >>> with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
    ...     _ = f.write("t,x\\n0,1\\n0.1,abc\\n")
    >>> read_columns(f.name, ["t", "x"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
      ...
    eomgen.errors.DeclarationError: ...csv: line 3, column 'x': 'abc' is not a number
    >>> os.unlink(f.name)
    """
    import numpy as np

    text = _text(path)
    fast = _fast_columns(text, names)
    if fast is not None and (not increasing or (np.diff(fast[increasing]) > 0).all()):
        return fast  # else the careful reader below names the lines
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        rows = [
            (reader.line_num, r)
            for r in reader
            if r and any(x.strip() for x in r) and not r[0].lstrip().startswith("#")
        ]
    except csv.Error as err:  # a field over the size limit, a NUL byte
        raise _fail(path, f"line {reader.line_num}: ", f"not a readable CSV line ({err})") from None
    if not rows:
        raise _fail(path, "", "no header line naming the columns (the file is empty)")
    header = [h.strip() for h in rows[0][1]]
    for name in names:
        if name not in header:
            raise _fail(path, "", f"no column '{name}' (columns: {', '.join(header)})")
    if len(rows) < 3:
        raise _fail(path, "", f"{len(rows) - 1} data line(s); at least 2 are needed")
    out: dict[str, list[float]] = {n: [] for n in names}
    where = [(name, header.index(name)) for name in names]
    for line, row in rows[1:]:
        if len(row) != len(header):
            raise _fail(
                path, f"line {line}: ", f"{len(row)} fields, but the header has {len(header)}"
            )
        for name, column in where:
            text = row[column].strip()
            try:
                value = float(text)
            except ValueError:
                raise _fail(
                    path, f"line {line}, column '{name}': ", f"{text!r} is not a number"
                ) from None
            if not math.isfinite(value):
                raise _fail(
                    path, f"line {line}, column '{name}': ", f"{text!r} is not a finite number"
                )
            out[name].append(value)
    data = {n: np.array(v) for n, v in out.items()}
    _check_increasing(path, data, increasing, [line for line, _ in rows[1:]])
    return data


def _fast_columns(text: str, names: list[str]) -> dict[str, Any] | None:
    """The columns by numpy's C reader when the file is clean (a 10^6-row file in about 1 s).

    Returns None when anything is unusual (a missing column, a field that is not
    a finite number, rows of different lengths, quotes), so that the careful
    reader of :func:`read_columns` names the line and column at fault.
    """
    import warnings

    import numpy as np

    lines = csv.reader(io.StringIO(text[:100_000], newline=""))
    try:
        header = next(
            (
                r
                for r in lines
                if r and any(x.strip() for x in r) and not r[0].lstrip().startswith("#")
            ),
            None,
        )
    except csv.Error:
        return None
    header = [h.strip() for h in header or []]
    if not header or any(n not in header for n in names) or '"' in text:
        return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            table = np.loadtxt(
                io.StringIO(text, newline=""),
                delimiter=",",
                comments="#",
                skiprows=lines.line_num,
                dtype=float,
                ndmin=2,
            )
    except (ValueError, OverflowError):
        return None
    if table.shape[0] < 2 or table.shape[1] != len(header) or not np.isfinite(table).all():
        return None
    return {n: np.ascontiguousarray(table[:, header.index(n)]) for n in names}


def _check_increasing(path: str, data: dict[str, Any], increasing: str, lines: list[int]) -> None:
    """Refuse a time (or frequency) column that does not increase, naming the lines."""
    import numpy as np

    if not increasing:
        return
    t = data[increasing]
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        i = int(bad[0])
        raise _fail(
            path,
            f"column '{increasing}': ",
            f"{increasing} must increase, but line {lines[i + 1]} ({t[i + 1]:g}) does not come "
            f"after line {lines[i]} ({t[i]:g})",
        )


def _text(path: str) -> str:
    """The text of a CSV file: a regular file under the input size limit, UTF-8, BOM dropped."""
    from eomgen.model.textfile import read_text

    return read_text(path, what="CSV file", data=True)


def _pairs(items: list[str] | None, option: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip() or not value.strip():
            msg = f"{option}: expected NAME=VALUE, got {item!r}"
            raise UsageError(msg)
        out[name.strip()] = value.strip()
    return out


def _number(text: str, option: str) -> float:
    from eomgen.model.units import to_si

    return to_si(text, "any", context=option).value


def _names(items: list[str] | None) -> list[str]:
    return [n.strip() for item in items or [] for n in item.split(",") if n.strip()]


def _shown(value: float, unit: str, units: str) -> tuple[float, str]:
    from eomgen.model.units import from_si, role_of

    role = role_of(unit)
    return from_si(value, role, units) if role and units != "SI" else (value, unit)


def _fit(args: argparse.Namespace, system: Any) -> int:
    import numpy as np

    from eomgen.cli.progress import stage
    from eomgen.numeric.identify import fit_frequency_response, fit_response

    fit = _names([args.fit] if args.fit else None)
    if not fit:
        msg = "--data needs --fit NAME[,NAME...]: the parameters to estimate"
        raise UsageError(msg)
    outputs = _names(args.output) or list(system.outputs or system.node_names)
    path = args.data
    try:
        lines = csv.reader(io.StringIO(_text(path), newline=""))
        header = next((r for r in lines if r and not r[0].lstrip().startswith("#")), [])
    except csv.Error:
        header = []  # read_columns names the line
    header = [h.strip() for h in header]
    stage(f"reading {path}")
    if args.omega:
        phases = [f"{o}_phase" for o in outputs if f"{o}_phase" in header]
        data = read_columns(path, [args.omega, *outputs, *phases], increasing=args.omega)
        w = data[args.omega]
        mag = np.array([data[o] for o in outputs])
        both = len(phases) == len(outputs)
        H = mag * np.exp(1j * np.radians(np.array([data[p] for p in phases]))) if both else mag
        if not args.input:
            msg = "a frequency response needs --input NAME"
            raise UsageError(msg)
        stage(f"fitting {', '.join(fit)} to {len(w)} frequencies")
        result = fit_frequency_response(
            system, w, H, fit=fit, input=args.input, output=outputs, magnitude_only=not both
        )
        what = f"{len(w)} frequencies of {', '.join(outputs)}"
    else:
        tcol = args.time or ("t" if "t" in header or "time" not in header else "time")
        cols = [tcol, *outputs, *([args.input] if args.input and args.step is None else [])]
        data = read_columns(path, cols, increasing=tcol)
        t = data[tcol]
        u = None
        if args.input:
            u = _number(args.step, "--step") if args.step is not None else data[args.input]
        x0 = {k: _number(v, f"--x0 {k}") for k, v in _pairs(args.x0, "--x0").items()} or None
        y = np.array([data[o] for o in outputs])
        given = {item.partition("=")[0].strip() for item in getattr(args, "set", None) or []}
        declared = {p.name: p.value for p in system.parameters if p.value is not None}
        initial = {n: declared[n] for n in fit if n in given and n in declared}
        stage(f"fitting {', '.join(fit)} to {len(t)} samples")
        result = fit_response(
            system, t, y, fit=fit, input=args.input, output=outputs, u=u, x0=x0, initial=initial
        )
        what = f"{len(t)} samples of {', '.join(outputs)}"
    if args.plot:
        _plot(result, data, outputs, args)
    return _report_fit(args, system, result, what)


def _residual_unit(result: Any) -> str:
    """`` m`` when every fitted output of a time response is in metres (the residuals' unit)."""
    units = set(getattr(getattr(result, "response", None), "units", ()) or ())
    return f" {units.pop()}" if len(units) == 1 and "" not in units else ""


def _report_fit(args: argparse.Namespace, system: Any, result: Any, what: str) -> int:
    import json

    import numpy as np

    unit = {n: _unit_of(n, system) for n, _ in result.values}
    rms = float(np.sqrt(np.mean(np.abs(result.residuals) ** 2)))
    if args.format == "json":
        out = {
            "file": args.file,
            "data": args.data,
            "samples": what,
            "success": result.success,
            "message": result.message,
            "cost": result.cost,
            "residual_rms": rms,
            "parameters": {
                n: {"value": v, "stderr": result.error(n), "unit": unit[n]}
                for n, v in result.values
            },
            "fixed": dict(result.fixed),
            "initial": dict(result.initial),
        }
        emit(json.dumps(out, indent=2, ensure_ascii=False), args)
        return 0
    from eomgen.notation import parameter
    from eomgen.present.blocks import (
        Document,
        Heading,
        Math,
        Number,
        Paragraph,
        Table,
        Text,
        Unit,
        line,
    )

    rows = []
    for n, v in result.values:
        (sv, su), (se, _) = (
            _shown(v, unit[n], args.units),
            _shown(result.error(n), unit[n], args.units),
        )
        rows.append(
            (
                (Math(parameter(n)),),
                (Number(sv),),
                (Number(se),),
                (Unit(su),) if su else (Text(""),),
            )
        )
    blocks: list[Any] = [
        Heading(1, line(f"Parameters of {system.name} fitted to {args.data}")),
        *(Paragraph(line(st.text)) for st in result.steps if st.kind != "result"),
        Table(("parameter", "estimate", "std. error", "unit"), tuple(rows)),
        Paragraph(
            line(
                f"Data: {what}. RMS residual {rms:.3g}{_residual_unit(result)}; optimizer: {result.message}"
            )
        ),
    ]
    emit(render(Document(f"eomgen identify {args.file}", tuple(blocks)), args), args)
    return 0


def _plot(result: Any, data: dict[str, Any], outputs: list[str], args: argparse.Namespace) -> None:
    import numpy as np
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 2.6 * len(outputs)), layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(outputs), 1, squeeze=False)[:, 0])
    resp = result.response
    for i, (ax, o) in enumerate(zip(axes, outputs, strict=True)):
        if args.omega:
            ax.loglog(resp.omega, np.abs(data[o]), ".", ms=3, label="data")
            ax.loglog(resp.omega, np.abs(resp.H[i]), label="fitted")
            ax.set_xlabel("omega [rad/s]")
        else:
            ax.plot(resp.t, data[o], ".", ms=2, label="data")
            ax.plot(resp.t, resp.y[i], label="fitted")
            ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{o} [{resp.units[i]}]" if resp.units[i] else o)
        ax.legend()
    from eomgen.cli import files

    files.stage(args, "plot", files.figure_data(fig, args.plot))


def _unit_of(name: str, system: Any) -> str:
    from eomgen.model.roles import parameter_roles
    from eomgen.model.units import ROLES

    return ROLES.get(parameter_roles(system).get(name, "any"), "")


def _observe(args: argparse.Namespace, system: Any) -> int:
    from eomgen.numeric.identify import element_values
    from eomgen.numeric.observe import observe

    behaviour = observe(_pairs(args.observe, "--observe"))
    pair = (args.input, _names(args.output)[0]) if args.input and args.output else None
    try:
        ev = element_values(
            system,
            behaviour,
            _pairs(args.known, "--known"),
            args.relation or (),
            solve_for=_names(args.solve),
            transfer_pair=pair,
        )
        problem = ""
    except (ModelError, IdentificationError) as err:
        if args.known or args.relation or args.solve:
            raise
        ev, problem = None, str(err)
    quantities = [
        ("zeta", behaviour.zeta, ""),
        ("omega_n", behaviour.omega_n, "rad/s"),
        ("omega_d", behaviour.omega_d, "rad/s"),
        ("tau", behaviour.tau, "s"),
        ("gain", behaviour.gain, ""),
    ]
    found = [(n, v, u, "observations") for n, v, u in quantities if v is not None]
    if ev is not None:
        seen = {q[0] for q in found}
        found += [(n, v, _unit_of(n, system), "known") for n, v in ev.known if n not in seen]
        found += [(n, v, ev.unit(n), "solved") for n, v in ev.values if n not in seen]
    if args.format == "json":
        import json

        out = {
            "file": args.file,
            "values": {n: {"value": v, "unit": u, "from": w} for n, v, u, w in found},
            "problem": problem,
        }
        emit(json.dumps(out, indent=2, ensure_ascii=False), args)
        return 0
    from eomgen.notation import parameter
    from eomgen.present.blocks import (
        Document,
        Heading,
        Math,
        Number,
        Paragraph,
        Table,
        Text,
        Unit,
        line,
    )
    from eomgen.present.document import step_blocks

    rows = tuple(
        ((Math(parameter(n)),), (Number(sv),), (Unit(su),) if su else (Text(""),), (Text(w),))
        for n, v, u, w in found
        for sv, su in [_shown(v, u, args.units)]
    )
    blocks: list[Any] = [
        Heading(1, line(f"Identification of {system.name} from observations")),
        Table(("quantity", "value", "unit", "from"), rows),
    ]
    if problem:
        blocks.append(Paragraph(line(f"The element values are not determined: {problem}.")))
    for s in (*behaviour.steps, *(ev.steps if ev else ())):
        blocks += step_blocks(s, {})
    emit(render(Document(f"eomgen identify {args.file}", tuple(blocks)), args), args)
    return 0


def identify_command(args: argparse.Namespace) -> int:
    """Run ``eomgen identify``."""
    if bool(args.data) == bool(args.observe):
        msg = "give --data CSV (fit recorded samples) or --observe KEY=VALUE (classic observations)"
        raise UsageError(msg)
    system = load_system(args)
    return _fit(args, system) if args.data else _observe(args, system)


def register(subparsers: Any) -> None:  # argparse's _SubParsersAction is private
    """Add ``identify`` to the ``eomgen`` command line."""
    p = subparsers.add_parser(
        "identify",
        help="identify parameters from recorded data or classic observations",
        description="Fit parameters of a system file to recorded samples (--data), or turn classic "
        "observations (--observe) into zeta, omega_n, omega_d, tau and element values.",
    )
    p.add_argument("file", metavar="FILE", help=FILE_HELP)
    g = p.add_argument_group("recorded data")
    g.add_argument(
        "--data", metavar="CSV", help="samples, with a header naming the columns (SI units)"
    )
    g.add_argument(
        "--fit",
        metavar="NAMES",
        help="the parameters to estimate, e.g. m,c,k (they start from the record unless --set gives a guess)",
    )
    g.add_argument(
        "--input", metavar="NAME", help="the input, and its column unless --step is given"
    )
    g.add_argument(
        "--output",
        action="append",
        metavar="NAME",
        help="an output and its column; repeatable (default: the system's outputs)",
    )
    g.add_argument("--time", metavar="COLUMN", help="the time column (default t, else time)")
    g.add_argument("--step", metavar="VALUE", help="a constant input of this size (SI), from rest")
    g.add_argument(
        "--x0",
        action="append",
        metavar="STATE=VALUE",
        help="an initial state, e.g. x=0.1 or x'=0 (default rest); repeatable",
    )
    g.add_argument(
        "--omega",
        metavar="COLUMN",
        help="frequencies (rad/s): the data are a frequency response (magnitudes, and "
        "OUTPUT_phase columns in degrees when measured)",
    )
    g.add_argument("--plot", metavar="PNG", help="draw the data and the fitted response")
    o = p.add_argument_group("observations")
    o.add_argument(
        "--observe",
        action="append",
        metavar="KEY=VALUE",
        help="an observation such as half_cycle_ratio=-0.2, 'half_period=1.5 s', "
        "'time_constant=0.5 s', zeta=1, 'static_deflection=5 in'; repeatable",
    )
    o.add_argument(
        "--known",
        action="append",
        metavar="NAME=VALUE",
        help="a known value, e.g. 'k=0.5 ozf/ft'; repeatable",
    )
    o.add_argument(
        "--relation",
        action="append",
        metavar="'LHS = RHS'",
        help="a relation between parameters, e.g. 'k2 = 2*k'; repeatable",
    )
    o.add_argument(
        "--solve",
        action="append",
        metavar="NAMES",
        help="solve for these even though FILE gives them values",
    )
    add_common(p)
    p.set_defaults(func=identify_command)
