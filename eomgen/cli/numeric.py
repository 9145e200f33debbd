"""The numeric commands: ``analyze``, ``step``, ``bode`` and ``simulate``.

* ``eomgen analyze FILE [--input F] [--output x] [--about tau=8]``: poles (with ωn, ζ,
  ωd and the time constant of each), zeros, DC gains, step settling times.
* ``eomgen step FILE --input F --output x [--amplitude "1000 lbf"] [--t-final 3]
  [--plot out.png] [--csv out.csv]``: the step response and its figures of merit.
* ``eomgen bode FILE --input F --output x [--hz] [--plot out.png]``: break frequencies
  and resonance peaks.
* ``eomgen simulate FILE [--t-final 2] [--initial "velocity(x)=10 mph"] [--input tau=0.5]
  [--input "tau=0:0.5,3:0"] [--output y] [--plot out.png] [--csv out.csv]``: nonlinear
  and one-sided systems, with the events (a cord going slack, a contact opening).

Values may carry units (converted to SI for the input's or coordinate's role); every
command takes ``--set NAME=VALUE[unit]`` and prints a table (``--format text|markdown|
latex``) or JSON (``--json``). The engine and matplotlib load when a command runs.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="eomgen")
>>> register(parser.add_subparsers(dest="command"))
>>> parser.parse_args(["simulate", "a.toml", "--initial", "velocity(x)=4.47"]).initial
['velocity(x)=4.47']
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from eomgen.cli.common import FILE_HELP, UsageError, add_common, emit, load_system
from eomgen.cli.validate import piecewise, time_value

__all__ = ["register"]

Section = tuple[str, list[str], list[list[Any]]]  # a heading, column headers, rows


def _num(x: Any) -> Any:
    """A JSON-safe number: floats (None for NaN and infinities), complex as {re, im}."""
    if x is None:
        return None
    if isinstance(x, complex) or (hasattr(x, "imag") and getattr(x, "imag", 0) != 0):
        return {"re": _num(float(x.real)), "im": _num(float(x.imag))}
    x = float(getattr(x, "real", x))
    return x if math.isfinite(x) else None


def _fmt(x: Any) -> str:
    if x is None:
        return "—"
    if isinstance(x, str):
        return x
    if isinstance(x, complex):
        return (
            f"{x.real:.6g} {'+' if x.imag >= 0 else '-'} {abs(x.imag):.6g}j"
            if x.imag
            else f"{x.real:.6g}"
        )
    return f"{x + 0.0:.6g}" if math.isfinite(x) else ("∞" if x > 0 else "-∞")  # + 0.0: no "-0"


_DIGITS = 6  # significant digits of the printed tables


def _at_precision(values: list[Any], scale: float) -> list[Any]:
    """Values of one quantity, with those below the table's resolution of ``scale`` as 0.

    A table shows 6 significant digits of the quantity's largest magnitude; a value
    smaller than half a unit in that 6th digit (3.6e-15 m beside 0.15 m) prints as 0.
    The JSON keeps the computed numbers.

    Examples
    --------
    >>> _at_precision([3.6e-15, 0.15, -2e-7], 0.15)
    [0.0, 0.15, 0.0]
    """
    if not (scale and math.isfinite(scale)):
        return values
    floor = 0.5 * 10.0 ** (math.floor(math.log10(abs(scale))) + 1 - _DIGITS)
    return [
        0.0 if isinstance(v, float) and math.isfinite(v) and abs(v) < floor else v for v in values
    ]


def _tables(title: str, sections: list[Section], notes: list[str], fmt: str) -> str:
    """Render sections as aligned text, a Markdown or a LaTeX table."""
    from eomgen.present.latex import escape_text

    out = {"text": [title, ""], "markdown": [f"## {title}", ""]}.get(
        fmt, [rf"\section*{{{escape_text(title)}}}"]
    )
    for heading, headers, rows in sections:
        cells = [[_fmt(c) for c in row] for row in rows]
        if fmt == "markdown":
            bar = [h.replace("|", r"\|") for h in headers]
            out += [
                f"**{heading}**",
                "",
                "| " + " | ".join(bar) + " |",
                "|" + "---|" * len(headers),
            ]
            out += ["| " + " | ".join(c.replace("|", r"\|") for c in r) + " |" for r in cells] + [
                ""
            ]
        elif fmt == "latex":
            esc = escape_text
            out += [
                rf"\paragraph{{{esc(heading)}}}",
                rf"\begin{{tabular}}{{{'l' * len(headers)}}}",
                " & ".join(map(esc, headers)) + r" \\ \hline",
            ]
            out += [" & ".join(map(esc, r)) + r" \\" for r in cells] + [r"\end{tabular}", ""]
        else:
            widths = [
                max([len(str(h)), *(len(r[i]) for r in cells)]) for i, h in enumerate(headers)
            ]
            out += [
                heading,
                "  " + "  ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True)),
            ]
            out += [
                "  " + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in cells
            ] + [""]
    return "\n".join(out + [escape_text(n) if fmt == "latex" else n for n in notes]).rstrip() + "\n"


def _emit(
    args: argparse.Namespace, title: str, sections: list[Section], notes: list[str], data: dict
) -> int:
    if args.format == "json":
        emit(json.dumps(data, indent=2, ensure_ascii=False), args)
    else:
        emit(_tables(title, sections, notes, args.format), args)
    return 0


def _pair(item: str, what: str) -> tuple[str, str]:
    name, sep, value = item.partition("=")
    if not sep or not name.strip() or not value.strip():
        msg = f"{what}: expected NAME=VALUE[unit], got {item!r}"
        raise UsageError(msg)
    return name.strip(), value.strip()


def _si(text: str, role: str, option: str) -> float:
    """The SI value of an option's value; errors name the option (``--amplitude``)."""
    from eomgen.model.ranges import LARGEST, SMALLEST
    from eomgen.model.units import to_si

    value = to_si(text, role, context=option).value
    if value and not SMALLEST <= abs(value) <= LARGEST:
        msg = (
            f"{option}: the value {text!r} is outside the range eomgen computes with "
            f"({SMALLEST:g} to {LARGEST:g} in SI)"
        )
        raise UsageError(msg)
    return value


def _with_unit(value: float, role: str, system: str = "SI") -> str:
    """``value`` (SI, of ``role``) with its unit, in the units of ``system``."""
    from eomgen.model.units import ROLES

    return _quantity(value, ROLES.get(role, ""), system)


def _quantity(value: Any, unit: str, system: str = "SI") -> str:
    """``value`` in the SI ``unit``, converted to ``system`` and followed by its unit (as written)."""
    from eomgen.model.units import convert, unit_text

    if value is None:
        return "—"
    if isinstance(value, complex) or not math.isfinite(value):
        return f"{_fmt(value)} {unit_text(unit)}".strip()
    shown, shown_unit = convert(value, unit, system)
    return f"{_fmt(shown)} {unit_text(shown_unit)}".strip()


def _gain_unit(output_unit: str, input_role: str) -> str:
    from eomgen.model.roles import gain_unit

    return gain_unit(output_unit, input_role)


def _input_role(system: Any, name: str) -> str:
    from eomgen.model.roles import input_role

    return input_role(system, name)


def _state_role(system: Any, key: str) -> str:
    vel = {c.velocity: c.name for c in system.coordinates if c.velocity}
    name, order = (
        (key[9:-1], 1)
        if key.startswith("velocity(") and key.endswith(")")
        else (vel[key], 1)
        if key in vel
        else (key, 0)
    )
    if name not in system.node_names:
        return "any"
    rot = system.coordinate(name).kind.value == "rotational"
    return [["length", "velocity"], ["angle", "angular_velocity"]][rot][order]


def _linear(args: argparse.Namespace, system: Any) -> Any:
    """The linear model, about the equilibrium for the ``--about`` inputs when the EOM is nonlinear."""
    import eomgen as eg

    eom = eg.derive(system).eom
    about = dict(_pair(a, "--about") for a in args.about)
    if eom.is_linear and not about:
        return eg.linearize(eom)
    inputs = {k: _si(v, _input_role(system, k), f"--about {k}") for k, v in about.items()}
    near = dict(_pair(a, "--near") for a in getattr(args, "near", []))
    return eg.linearize(eom, eg.equilibrium(eom, inputs, near=_near_values(near)))


def _near_values(near: dict[str, str]) -> dict[str, Any]:
    """``--near theta=pi``: coordinate values (numbers, or pi) picking a steady state."""
    from eomgen.expr import parse_expression

    return {k: parse_expression(v, {}, context=f"--near {k}") for k, v in near.items()}


def _pairs(args: argparse.Namespace, system: Any, lin: Any) -> list[tuple[str, str]]:
    inputs = (
        [args.input]
        if args.input
        else [u.func.__name__ for u in lin.inputs if u not in {w for w, _ in lin.rates}]
    )
    branches = {b.name for b in system.branches}
    outs = (
        args.output
        or [f"force({o})" if o in branches else o for o in system.outputs]
        or list(lin.names)
    )
    return [(u, y) for u in inputs for y in outs]


def _pole_rows(poles: Any) -> tuple[list[list[Any]], list[dict]]:  # type: ignore[type-arg]
    rows, data = [], []
    for p in sorted(
        (complex(p) for p in poles if complex(p).imag >= -1e-12 * (1 + abs(complex(p)))),
        key=lambda p: (-p.real, p.imag),
    ):
        wn = abs(p)
        zeta = -p.real / wn if wn else None
        tau = -1 / p.real if p.real < 0 else math.inf if p.real == 0 else None
        pair = p.imag != 0  # the engine's poles carry no round-off (eomgen.numeric.roundoff)
        shown = complex(p.real, abs(p.imag))
        rows.append(
            [
                (f"{_fmt(p.real)} ± {_fmt(abs(p.imag))}j" if pair else _fmt(p.real)),
                wn if pair else None,
                zeta if pair else None,
                abs(p.imag) if pair else None,
                "∞ (free mode)" if p == 0 else "∞ (undamped)" if tau == math.inf else tau,
            ]
        )
        data.append(
            {
                "pole": _num(shown) if pair else _num(p.real),
                "conjugate_pair": pair,
                "omega_n": _num(wn) if pair else None,
                "zeta": _num(zeta) if pair else None,
                "omega_d": _num(abs(p.imag)) if pair else None,
                "time_constant": _num(tau),
                "free_mode": p == 0,
            }
        )
    return rows, data


POLE_HEADERS = ["pole [1/s]", "ωn [rad/s]", "ζ (dimensionless)", "ωd [rad/s]", "τ [s]"]


def _bound_transfer(lin: Any, u: str, y: str, vals: dict[Any, float]) -> Any:
    """The bound transfer function y/u: the values go in before the elimination.

    A numeric command needs the transfer function at the file's values only, so
    the linear model is bound first (exact rationals) and eliminated over the
    numbers: the polynomials stay small, where the fully symbolic ratio grows like
    4^N terms for an N-mass chain.
    """
    import sympy as sp

    import eomgen as eg
    from eomgen.numeric import bind

    exact = {x: sp.Rational(v) for x, v in vals.items()}
    return bind(eg.transfer(lin.subs(exact), u, y), vals)


#: A transfer function with more zeros than this lists them in a table of their own,
#: one zero (or conjugate pair) per row, instead of in one cell of its row.
ZEROS_INLINE = 6


def _zero_rows(zeros: list[complex]) -> list[list[Any]]:
    """One row per real zero or conjugate pair (``a ± bj``), as the poles table orders them."""
    upper = (z for z in zeros if z.imag >= -1e-12 * (1 + abs(z)))
    return [
        [f"{_fmt(z.real)} ± {_fmt(abs(z.imag))}j" if z.imag else _fmt(z.real)]
        for z in sorted(upper, key=lambda z: (-z.real, z.imag))
    ]


#: Above this many poles analyze skips the step figures of a large chain (a dense simulation).
STEP_ORDER = 200
#: The lowest modes ``analyze`` gives of a model beyond the dense budget (``--modes``).
MODES = 20


def _is_path(sparse: Any) -> bool:
    """Whether a sparse bound model is a chain: diagonal M, each coordinate coupled to <= 2, a tree."""
    import numpy as np
    import scipy.sparse as sps

    M = sparse.M
    if M.nnz != (M.diagonal() != 0).sum():
        return False
    pattern = sps.csr_matrix((abs(sparse.C) + abs(sparse.K)) != 0)
    pattern.setdiag(False)
    pattern.eliminate_zeros()
    degree = np.diff(pattern.indptr)
    n = sparse.coordinates
    if degree.max(initial=0) > 2 or pattern.nnz // 2 != n - 1:
        return False
    from scipy.sparse.csgraph import connected_components

    return bool(connected_components(pattern, directed=False)[0] == 1)  # no ring beside a node


def _modes_route(args: argparse.Namespace, system: Any, lin: Any, sparse: Any, count: int) -> int:
    """``analyze`` of a large model by its lowest modes: sparse shift-invert, no dense matrix."""

    from eomgen.cli.progress import stage
    from eomgen.numeric.sparse_bind import output_vectors
    from eomgen.numeric.sparse_modes import lowest_modes, static_solve
    from eomgen.numeric.units import unit_of_quantity

    if sparse.massless():
        msg = (
            f"analyze --modes: '{system.name}' has {sparse.massless()} coordinates without mass; "
            "the sparse modes need a mass (or inertia) on every coordinate"
        )
        raise UsageError(msg)
    n = sparse.coordinates
    index = {name: i for i, name in enumerate(sparse.names)}
    kinds = {c.name: c.kind.value for c in system.coordinates}
    units = {  # a coordinate's unit, without the O(n) search of _state_role for each
        q: unit_of_quantity("angle" if kinds.get(q) == "rotational" else "length")
        if q in kinds
        else unit_of_quantity(_state_role(system, q))
        for q in sparse.names
    }
    stage(f"the {count} lowest modes of {2 * n:,} states (sparse shift-invert)")
    found = lowest_modes(sparse.M, sparse.C, sparse.K, count)
    rows, pole_data = _pole_rows(found.poles)
    mode_rows = [[j + 1, w, w / (2 * math.pi)] for j, w in enumerate(found.omega)]
    sections: list[Section] = [
        (
            f"The {found.omega.size} lowest undamped natural frequencies",
            ["mode", "ωn [rad/s]", "f [Hz]"],
            mode_rows,
        ),
        (
            f"The {found.poles.size} slowest poles (of the damped modes nearest s = 0)",
            POLE_HEADERS,
            rows,
        ),
    ]
    tfs = []
    statics: dict[str, Any] = {}  # input -> K^-1 b0: one sparse solve per input
    gain_rows = []
    for u, y in _pairs(args, system, lin):
        if u not in statics:
            stage(f"the static deflection under {u} (a sparse solve)")
            j = sparse.input_index(u)
            statics[u] = (
                static_solve(sparse.K, sparse.B0[:, [j]].toarray().ravel()),
                _input_role(system, u),
            )
        deflection, role = statics[u]
        if y in index:  # a coordinate: its entry
            label, unit = y, units[y]
            gain = float(deflection[index[y]])
        else:
            out = output_vectors(sparse, y, u)
            label, unit = out.label, out.unit
            gain = float(out.cq @ deflection + out.d[0])
        gain_unit = _gain_unit(unit, role)
        gain_rows.append([f"{label}/{u}", _quantity(gain, gain_unit, args.units)])
        tfs.append(
            {
                "input": u,
                "output": label,
                "unit": unit,
                "order": 2 * n,
                "dc_gain": _num(gain),
                "dc_gain_unit": gain_unit,
            }
        )
    if gain_rows:
        sections.append(("DC gains (static solves)", ["transfer function", "dc gain"], gain_rows))
    notes = [
        f"The {found.omega.size} lowest modes of {2 * n:,} states, by sparse shift-invert "
        f"(--modes N; LU fill {found.fill:.2g}): ωn are the undamped natural frequencies, the "
        "poles those of the damped model nearest s = 0. Zeros and settling times need the "
        'dense route (docs/numerics.md, "Large models that are not chains").',
    ]
    data = {
        "system": system.name,
        "order": lin.order,
        "route": "sparse lowest modes",
        "modes": [{"mode": j + 1, "omega_n": _num(w)} for j, w in enumerate(found.omega)],
        "poles": pole_data,
        "transfer_functions": tfs,
    }
    title = f"Lowest modes of {system.name} (order {lin.order})"
    return _emit(args, title, sections, notes, data)


def analyze_command(args: argparse.Namespace) -> int:
    """Run ``eomgen analyze``."""
    from eomgen.cli.progress import stage
    from eomgen.numeric import bind, poles, step_info
    from eomgen.numeric.dense_cost import (
        DenseBudgetError,
        analysis_cost,
        check,
        state_space_cost,
    )
    from eomgen.numeric.large import dense_analysis, path_analysis
    from eomgen.numeric.poles_zeros import EXACT_ORDER, path_model_poles

    system = load_system(args)
    stage("deriving and linearizing")
    lin, vals = _linear(args, system), system.values()
    large = lin.order > EXACT_ORDER
    count = getattr(args, "modes", None)
    if large or count:
        from eomgen.numeric.sparse_bind import bind_sparse

        stage("binding the linear model (sparse)")
        sparse = bind_sparse(lin, vals)
        if count:
            return _modes_route(args, system, lin, sparse, count)
        pairs = len(_pairs(args, system, lin))
        if not _is_path(sparse):
            try:
                check("analyze", system.name, analysis_cost(sparse.coordinates, pairs), "")
            except DenseBudgetError:
                return _modes_route(args, system, lin, sparse, MODES)
        else:
            check(
                "analyze",
                system.name,
                state_space_cost(sparse.coordinates),
                f"eomgen analyze --modes {MODES} (its lowest modes)",
                flops=math.inf,  # the chain kernel is O(n^2): only its dense M, C, K count
            )
    stage("binding the linear model")
    bound = bind(lin, vals)
    stage("finding the poles")
    fast = path_model_poles(bound, lin) if large else None
    if fast is not None:
        found = fast
    elif large:  # A alone (one output: not a row of C per coordinate)
        stage(f"the dense eigenvalues of {lin.order:,} states")
        found = bound.state_space([lin.names[0]]).poles()
    else:
        found = poles(bound)
    rows, pole_data = _pole_rows(found)
    sections: list[Section] = [("Poles of the system", POLE_HEADERS, rows)]
    tfs = []
    notes: list[str] = []
    for u, y in _pairs(args, system, lin):
        stage(f"the transfer function {y}/{u}")
        H: Any = path_analysis(bound, lin, u, y, fast) if fast is not None else None
        if H is None and large:  # not a chain: dense eigenvalues, still no polynomial
            stage(f"the dense poles and zeros of {y}/{u} ({lin.order:,} states)")
            H = dense_analysis(bound.state_space([y], [u]))
        if H is None:
            H = _bound_transfer(lin, u, y, vals)
            stable = all(p.real < 0 for p in H.poles)
            info = step_info(H) if stable else None
            gain = H.dc_gain()
        else:  # a large chain: no polynomials; the step figures only while a simulation is cheap
            stable = all(p.real < 0 for p in H.poles)
            info = (
                step_info(bound.state_space([y], [u])) if stable and H.order <= STEP_ORDER else None
            )
            gain = H.dc_gain
            if stable and H.order > STEP_ORDER:
                notes.append(
                    f"{H.output}/{u} has {H.order} poles: its settling times are not computed "
                    f"beyond {STEP_ORDER} (run eomgen step for the response)."
                )
        gain_unit = _gain_unit(H.unit, _input_role(system, u))
        zeros = [complex(z) for z in H.zeros]
        listed = len(zeros) > ZEROS_INLINE  # many zeros: a table of their own, below
        sections.append(
            (
                f"Transfer function {H.output}/{u}",
                ["zeros [1/s]", "dc gain", "settling 2% [s]", "settling 5% [s]", "overshoot [%]"],
                [
                    [
                        f"{len(zeros)}, listed below"
                        if listed
                        else ", ".join(_fmt(z) for z in zeros) or "none",
                        _quantity(gain, gain_unit, args.units),
                        info and info.settling_time_2pct,
                        info and info.settling_time_5pct,
                        info and info.overshoot,
                    ]
                ],
            )
        )
        if listed:
            sections.append((f"Zeros of {H.output}/{u}", ["zero [1/s]"], _zero_rows(zeros)))
        tfs.append(
            {
                "input": u,
                "output": H.output,
                "unit": H.unit,
                "order": H.order,
                "dc_gain": _num(gain),
                "dc_gain_unit": gain_unit,
                "zeros": [_num(complex(z)) for z in H.zeros],
                "poles": [_num(complex(p)) for p in H.poles],
                "settling_time_2pct": _num(info and info.settling_time_2pct),
                "settling_time_5pct": _num(info and info.settling_time_5pct),
                "overshoot_pct": _num(info and info.overshoot),
                "rise_time": _num(info and info.rise_time),
            }
        )
    title = f"Analysis of {system.name} (order {lin.order})"
    notes = [
        *notes,
        "τ is the time constant 1/σ of each pole (σ = -Re p; ∞ for a free mode, p = 0); a part "
        "of a pole within round-off of zero is 0 (docs/numerics.md); settling times are those "
        "of the step response.",
    ]
    data = {
        "system": system.name,
        "order": lin.order,
        "poles": pole_data,
        "transfer_functions": tfs,
    }
    return _emit(args, title, sections, notes, data)


def _save_plot(args: argparse.Namespace, draw: Any) -> None:
    """Render the figure in memory; it is written with the other outputs at the end."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from eomgen.cli import files

    fig = draw()[0]
    try:
        files.stage(args, "plot", files.figure_data(fig, args.plot))
    finally:
        plt.close(fig)


def _write_csv(args: argparse.Namespace, t: Any, columns: list[tuple[str, Any]]) -> None:
    """Make the CSV text; it is written with the other outputs at the end."""
    import csv
    import io

    from eomgen.cli import files

    text = io.StringIO(newline="")
    w = csv.writer(text)
    w.writerow(["t", *(name for name, _ in columns)])
    for i, ti in enumerate(t):
        w.writerow([repr(float(ti)), *(repr(float(c[i])) for _, c in columns)])
    files.stage(args, "csv", text.getvalue())


def step_command(args: argparse.Namespace) -> int:
    """Run ``eomgen step``."""
    from eomgen.cli.progress import stage
    from eomgen.numeric import bind, step_info, step_response
    from eomgen.numeric.dense_cost import response_cost
    from eomgen.present.plot import downward, plot

    system = load_system(args)
    stage("deriving and linearizing")
    lin = _linear(args, system)
    specs = args.output or [y for _, y in _pairs(args, system, lin)]
    if not args.input:
        driving = [u.func.__name__ for u in lin.inputs if u not in {w for w, _ in lin.rates}]
        if len(driving) != 1:
            msg = f"step needs --input NAME (the input that steps; inputs: {', '.join(driving) or 'none'})"
            raise UsageError(msg)
        args.input = driving[0]
    role = _input_role(system, args.input)
    amplitude = _si(args.amplitude, role, "--amplitude")
    title = f"Step of {_with_unit(amplitude, role, args.units)} in {args.input}: {system.name}"
    _check_dense("step", system, lin, response_cost(lin.order // 2 or 1, len(specs)))
    stage(f"the step response ({lin.order:,} states)")
    ss = bind(lin, system.values()).state_space(outputs=specs, inputs=[args.input])
    r = step_response(ss, amplitude=amplitude, t_final=args.t_final)
    keys = [
        "steady_state",
        "rise_time",
        "peak",
        "peak_time",
        "overshoot",
        "settling_time_2pct",
        "settling_time_5pct",
    ]
    infos = [step_info(r, output=label) for label in r.labels]
    shown = {"steady_state", "peak"}  # in the output's unit; the others are times and %
    rows = []
    for spec, unit, i, y in zip(specs, r.units, infos, r.y, strict=True):
        # the final value and the peak at the table's precision of the output's scale
        scale = float(abs(y).max()) if len(y) else 0.0
        at = dict(
            zip(
                ("steady_state", "peak"),
                _at_precision([i.steady_state, i.peak], scale),
                strict=True,
            )
        )
        cells = (_quantity(at[k], unit, args.units) if k in shown else getattr(i, k) for k in keys)
        rows.append([spec, *cells])
    if args.csv:
        _write_csv(args, r.t, list(zip(specs, r.y, strict=True)))
    if args.plot:
        down = downward(system, r.labels)
        _save_plot(args, lambda: plot(r, title=title, units=args.units, downward=down))
    headers = [
        "output",
        "final",
        "rise [s]",
        "peak",
        "peak at [s]",
        "overshoot [%]",
        "settling 2% [s]",
        "settling 5% [s]",
    ]
    data = {
        "system": system.name,
        "input": args.input,
        "amplitude": amplitude,
        "outputs": [
            {"output": s, "unit": u, **{k: _num(getattr(i, k)) for k in keys}}
            for s, u, i in zip(specs, r.units, infos, strict=True)
        ],
    }
    return _emit(args, title, [("Step response", headers, rows)], [], data)


def bode_command(args: argparse.Namespace) -> int:
    """Run ``eomgen bode``."""
    from eomgen.cli.progress import stage
    from eomgen.numeric import asymptotes, frequency_response, peaks
    from eomgen.numeric.dense_cost import analysis_cost
    from eomgen.present.plot import bode

    system = load_system(args)
    stage("deriving and linearizing")
    lin = _linear(args, system)
    pairs = _pairs(args, system, lin)
    if not pairs:
        msg = f"bode needs an input and an output; system '{system.name}' has no input"
        raise UsageError(msg)
    (u, y), *_ = pairs
    if args.at:
        if args.plot:
            msg = "bode: --plot draws the whole Bode diagram; --at W1,W2,... gives a table only (drop one)"
            raise UsageError(msg)
        return _bode_at(args, system, lin, u, y)
    _check_dense("bode", system, lin, analysis_cost(lin.order // 2 or 1))
    stage(f"the transfer function {y}/{u} ({lin.order:,} states)")
    H = _bound_transfer(lin, u, y, system.values())
    gain_unit = _gain_unit(H.unit, _input_role(system, u))
    fr, asym = frequency_response(H), asymptotes(H)
    found = peaks(fr)
    breaks = [
        [b.omega, b.hz, b.kind, b.order, b.damping_ratio if b.order == 2 else None]
        for b in asym.breaks
    ]
    peak_rows: list[tuple[str, float, float, float, float | None]] = [
        (
            kind,
            e.omega,
            e.hz,
            e.magnitude,
            20 * math.log10(e.magnitude) if e.magnitude > 0 else None,
        )
        for kind, group in (
            ("resonance", found.resonances),
            ("antiresonance", found.antiresonances),
        )
        for e in group
    ]
    slopes = [[g.omega_from, g.omega_to, g.slope_db_per_decade] for g in asym.segments]
    from eomgen.model.units import convert, unit_text

    factor, shown_unit = convert(1.0, gain_unit, args.units)  # |H| in the units asked for
    if args.plot:
        _save_plot(args, lambda: bode(fr, hz=args.hz, asymptotes=[asym]))
    sections: list[Section] = [
        (
            "Break frequencies",
            ["ω [rad/s]", "f [Hz]", "kind", "order", "ζ (dimensionless)"],
            breaks,
        ),
        (
            "Peaks",
            [
                "",
                "ω [rad/s]",
                "f [Hz]",
                f"|{H.output}/{u}| [{unit_text(shown_unit)}]",
                "level [dB]",
            ],
            [
                [k, w, f, m * factor, 20 * math.log10(m * factor) if m > 0 else None]
                for k, w, f, m, _ in peak_rows
            ],
        ),
        ("Asymptotes", ["from [rad/s]", "to [rad/s]", "slope [dB/decade]"], slopes),
    ]
    data = {
        "system": system.name,
        "input": u,
        "output": H.output,
        "dc_gain": _num(H.dc_gain()),
        "breaks": [
            dict(
                zip(
                    ["omega", "hz", "kind", "order", "zeta"],
                    [_num(v) if not isinstance(v, str) else v for v in b],
                    strict=True,
                )
            )
            for b in breaks
        ],
        "peaks": [
            dict(
                zip(
                    ["kind", "omega", "hz", "magnitude", "db"],
                    [p[0], *map(_num, p[1:])],
                    strict=True,
                )
            )
            for p in peak_rows
        ],
    }
    return _emit(
        args,
        f"Frequency response {H.output}/{u}: {system.name}",
        sections,
        [f"DC gain: {_quantity(H.dc_gain(), gain_unit, args.units)}"],
        data,
    )


#: What works on a model beyond the dense budget (named in the message).
INSTEAD = (
    f"eomgen analyze --modes {MODES} (its lowest modes) or eomgen bode --at W1,W2,... "
    "(|H| at given frequencies), both sparse"
)


def _check_dense(command: str, system: Any, lin: Any, cost: Any) -> None:
    """Refuse a dense step of a large model that is not a chain when it is beyond the budget.

    A chain (a path of couplings) has its own O(n^2) kernels; its dense M, C, K still count.
    """
    from eomgen.numeric.dense_cost import check, state_space_cost
    from eomgen.numeric.poles_zeros import EXACT_ORDER

    if lin.order <= EXACT_ORDER:
        return
    from eomgen.numeric.sparse_bind import bind_sparse

    if _is_path(bind_sparse(lin, system.values())):
        cost = state_space_cost(lin.order // 2)
    check(command, system.name, cost, INSTEAD)


def _frequencies(text: str) -> list[float]:
    """``--at 1,10,100``: frequencies (rad/s, or Hz with --hz), finite and not negative."""
    out = []
    for part in text.split(","):
        try:
            value = float(part)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and 0 <= value <= 1e12):
            msg = f"--at: expected frequencies such as 1,10,100 (finite, 0 or more), got {part.strip()!r}"
            raise argparse.ArgumentTypeError(msg)
        out.append(value)
    if not out or len(out) > 10_000:
        msg = "--at: give from 1 to 10000 frequencies"
        raise argparse.ArgumentTypeError(msg)
    return out


def _bode_at(args: argparse.Namespace, system: Any, lin: Any, u: str, y: str) -> int:
    """``bode --at``: H(jω) at the given frequencies, one sparse solve of Z(jω) each."""
    import numpy as np

    from eomgen.cli.progress import stage
    from eomgen.model.units import convert
    from eomgen.numeric.sparse_bind import bind_sparse, output_vectors
    from eomgen.numeric.sparse_modes import transfer_at

    stage("binding the linear model (sparse)")
    sparse = bind_sparse(lin, system.values())
    j = sparse.input_index(u)
    b0, b1, b2 = (
        np.asarray(B[:, [j]].toarray()).ravel() for B in (sparse.B0, sparse.B1, sparse.B2)
    )
    out = output_vectors(sparse, y, u)
    omegas = np.array(args.at) * (2 * math.pi if args.hz else 1.0)
    stage(f"{y}/{u} at {omegas.size} frequencies ({lin.order:,} states, sparse solves)")
    H = transfer_at(
        sparse.M, sparse.C, sparse.K, (b0, b1, b2), (out.cq, out.cv, out.ca), out.d, omegas
    )
    gain_unit = _gain_unit(out.unit, _input_role(system, u))
    factor, shown_unit = convert(1.0, gain_unit, args.units)
    rows, points = [], []
    for w, h in zip(omegas, H, strict=True):
        mag = abs(h)
        finite = math.isfinite(mag)
        phase = math.degrees(math.atan2(h.imag, h.real)) if finite and mag > 0 else None
        db = 20 * math.log10(mag * factor) if finite and mag > 0 else None
        rows.append([w, w / (2 * math.pi), mag * factor if finite else math.inf, db, phase])
        points.append(
            {
                "omega": _num(w),
                "hz": _num(w / (2 * math.pi)),
                "magnitude": _num(mag) if finite else None,
                "db": _num(db),
                "phase_deg": _num(phase),
                "re": _num(h.real) if finite else None,
                "im": _num(h.imag) if finite else None,
            }
        )
    data = {
        "system": system.name,
        "input": u,
        "output": out.label,
        "unit": gain_unit,
        "points": points,
    }
    sections: list[Section] = [
        (
            "Frequency response",
            ["ω [rad/s]", "f [Hz]", f"|{out.label}/{u}| [{shown_unit}]", "level [dB]", "phase [°]"],
            rows,
        )
    ]
    notes = [
        "One sparse LU of Z(jω) = K + jωC - ω²M per frequency (∞: an undamped pole at that ω)."
    ]
    return _emit(args, f"Frequency response {out.label}/{u}: {system.name}", sections, notes, data)


def _input_spec(system: Any, name: str, text: str) -> Any:
    role = _input_role(system, name)
    if ":" not in text:
        return _si(text, role, f"--input {name}")
    return piecewise(text, f"--input {name}", lambda value: _si(value, role, f"--input {name}"))


_HEAD, _TAIL = 15, 5  # events shown in the printed table; --json has them all


def _capped(rows: list[list[Any]]) -> tuple[list[list[Any]], int]:
    """Return the event rows to print (the first and the last, a "…" row between) and how many are left out."""
    if len(rows) <= _HEAD + _TAIL + 1:
        return rows, 0
    hidden = len(rows) - _HEAD - _TAIL
    return [*rows[:_HEAD], ["…", f"{hidden} more", "", ""], *rows[-_TAIL:]], hidden


def simulate_command(args: argparse.Namespace) -> int:
    """Run ``eomgen simulate``."""
    from eomgen.numeric import engaged_at_end, simulate
    from eomgen.present.plot import downward, plot

    system = load_system(args)
    inputs = {n: _input_spec(system, n, v) for n, v in (_pair(i, "--input") for i in args.input)}
    x0 = {
        k: _si(v, _state_role(system, k), f"--initial {k}")
        for k, v in (_pair(i, "--initial") for i in args.initial)
    }
    sim = simulate(
        system,
        args.t_final,
        values=system.values(),
        inputs=inputs,
        x0=x0,
        outputs=args.output or None,
        max_switches=args.max_switches,
    )
    one_sided = [s[len("engaged(") : -1] for s in sim.state_labels if s.startswith("engaged(")]
    ends = {name: engaged_at_end(sim, name) for name in one_sided}
    if args.csv:
        _write_csv(args, sim.t, list(zip(sim.labels, sim.y, strict=True)))
    if args.plot:
        down = downward(system, sim.labels)
        _save_plot(args, lambda: plot(sim, units=args.units, downward=down))
    rows = [
        [label, unit, *_at_precision([float(y[-1]), float(y.min()), float(y.max())], abs(y).max())]
        for label, unit, y in zip(sim.labels, sim.units, sim.y, strict=True)
    ]
    raw = [[float(y[-1]), float(y.min()), float(y.max())] for y in sim.y]
    table = [  # the table in the units asked for, each value with its unit
        [label, *(_quantity(float(v), unit, args.units) for v in (last, low, high))]
        for label, unit, last, low, high in rows
    ]
    events = [[e.time, e.kind, e.element, e.detail] for e in sim.events]
    shown_events, hidden = _capped(events)
    sections: list[Section] = [
        ("Events", ["t [s]", "event", "element", "detail (SI)"], shown_events),
        ("Outputs", ["output", "at the end", "minimum", "maximum"], table),
    ]
    notes = [
        f"{n}: {'engaged' if on else 'released'} at the end (t = {_fmt(float(sim.t[-1]))} s)"
        for n, on in ends.items()
    ]
    if hidden:
        notes.append(
            f"{len(events)} events: the table shows the first {_HEAD} and the last {_TAIL} "
            "(every event: --json)"
        )
    data = {
        "system": system.name,
        "t_final": _num(float(sim.t[-1])),
        "events": [
            {"time": e.time, "kind": e.kind, "element": e.element, "detail": e.detail}
            for e in sim.events
        ],
        "outputs": [
            {
                "output": r[0],
                "unit": r[1],
                "final": _num(v[0]),
                "minimum": _num(v[1]),
                "maximum": _num(v[2]),
            }
            for r, v in zip(rows, raw, strict=True)
        ],
        "engaged_at_end": ends,
    }
    return _emit(args, f"Simulation of {system.name}", sections, notes, data)


def _mode_count(text: str) -> int:
    """``--modes N``: a positive whole number of modes."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value <= 0 or value > 10_000:
        msg = f"--modes: expected a whole number of modes from 1 to 10000, got {text!r}"
        raise argparse.ArgumentTypeError(msg)
    return value


def register(subparsers: Any) -> None:
    """Add ``analyze``, ``step``, ``bode`` and ``simulate`` to the ``eomgen`` parser."""
    specs = {
        "analyze": (
            analyze_command,
            "poles, zeros, natural frequencies, damping ratios, time constants",
        ),
        "step": (
            step_command,
            "step response and its figures of merit (rise, overshoot, settling)",
        ),
        "bode": (bode_command, "frequency response: break frequencies, resonance peaks, Bode plot"),
        "simulate": (
            simulate_command,
            "nonlinear and one-sided simulation with events (slack, open, ...)",
        ),
    }
    for name, (func, text) in specs.items():
        p = subparsers.add_parser(name, help=text, description=text)
        p.add_argument("file", metavar="FILE", help=FILE_HELP)
        add_common(p)
        if name == "simulate":
            p.add_argument(
                "--t-final", type=time_value, default=5.0, help="end time in s (default 5)"
            )
            p.add_argument(
                "--initial",
                action="append",
                default=[],
                metavar="STATE=VALUE[unit]",
                help="initial value: x=0.1, 'velocity(x)=10 mph' or a velocity name; repeatable",
            )
            p.add_argument(
                "--input",
                action="append",
                default=[],
                metavar="NAME=VALUE[unit]",
                help="a constant input (tau=0.5) or piecewise 'tau=0:0.5,3:0' (time:value,...); repeatable",
            )
            p.add_argument(
                "--output",
                action="append",
                default=[],
                metavar="SPEC",
                help="an output: y, velocity(y), acceleration(y), force(cord), engaged(cord); repeatable",
            )
            p.add_argument(
                "--max-switches",
                type=int,
                default=None,
                metavar="N",
                help="stop (exit 2) after N mode switches and input jumps (default 10000): "
                "a chattering or Zeno run is not a result",
            )
        else:
            p.add_argument("--input", metavar="NAME", help="the input (default: every input)")
            p.add_argument(
                "--output",
                action="append",
                default=[],
                metavar="SPEC",
                help="an output: x, velocity(x), acceleration(x), force(k), x2 - x1; repeatable",
            )
            p.add_argument(
                "--about",
                action="append",
                default=[],
                metavar="INPUT=VALUE[unit]",
                help="constant input for the operating point of a nonlinear system; repeatable",
            )
            p.add_argument(
                "--near",
                action="append",
                default=[],
                metavar="COORDINATE=VALUE",
                help="pick the steady state nearest this (theta=pi: an inverted pendulum); repeatable",
            )
        if name == "step":
            p.add_argument(
                "--amplitude",
                default="1",
                help="the step's height, with a unit if wanted (default 1)",
            )
            p.add_argument(
                "--t-final",
                type=time_value,
                default=None,
                help="end time in s (default: from the poles)",
            )
        if name == "bode":
            p.add_argument("--hz", action="store_true", help="frequency axis of the plot in Hz")
            p.add_argument(
                "--at",
                type=_frequencies,
                default=None,
                metavar="W1,W2,...",
                help="|H|, dB and phase at these frequencies only (rad/s; Hz with --hz), one "
                "sparse solve each: the route for a large model",
            )
        if name in ("step", "simulate"):
            p.add_argument(
                "--csv", metavar="OUT.csv", help="write the time histories to a CSV file"
            )
        if name == "analyze":
            p.add_argument(
                "--modes",
                type=_mode_count,
                default=None,
                metavar="N",
                help=f"only the N lowest modes, by sparse shift-invert (default for a model "
                f"beyond the dense budget: {MODES}; docs/numerics.md)",
            )
        if name != "analyze":
            p.add_argument(
                "--plot", metavar="OUT.png", help="save a plot (PNG, PDF or SVG by extension)"
            )
        p.set_defaults(func=func)
