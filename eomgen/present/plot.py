"""matplotlib figures of eomgen's numeric results: time histories, cases, phase portraits, Bode, poles.

Each function returns the figure and its axes, with a title and axes labelled with the
quantity and its SI unit (``displacement [m]``, ``y [m]``, ``angular velocity [rad/s]``).
matplotlib is imported inside the functions; the backend is whatever matplotlib chose
(inline in Jupyter; the CLI uses Agg).

Examples
--------
>>> from eomgen.numeric.results import TimeResponse
>>> t = np.linspace(0, 1, 11)
>>> fig, axes = plot(TimeResponse(t=t, y=t[None, :], labels=("x",), units=("m",)))
>>> axes[0].get_ylabel()
'x [m]'
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from eomgen.errors import ModelError
from eomgen.model.units import unit_text
from eomgen.numeric.results import FrequencyResponse, Simulation, TimeResponse

if TYPE_CHECKING:  # matplotlib is imported when a plot is drawn
    from matplotlib.axes import Axes
    from matplotlib.figure import FigureBase

__all__ = ["bode", "downward", "human", "phase_portrait", "plot", "plot_cases", "pole_zero_map"]

_QUANTITY = {
    "m": "displacement",
    "rad": "angle",
    "m/s": "velocity",
    "rad/s": "angular velocity",
    "m/s^2": "acceleration",
    "rad/s^2": "angular acceleration",
    "N": "force",
    "N*m": "torque",
    "": "value",
}
_SWITCHES = ("slack", "taut", "open", "close", "stopped")
_COLORS = {
    "slack": "tab:red",
    "open": "tab:red",
    "taut": "tab:green",
    "close": "tab:green",
    "stopped": "black",
}


def _unit(unit: str) -> str:
    """Return a unit as it is printed on an axis (``m/s²``, ``N·m``)."""
    return unit_text(unit)


_CALL = re.compile(
    r"^(?P<sign>-?)\s*(?P<what>velocity|acceleration|force|reaction)\((?P<of>[^()]*)\)$"
)


def human(label: str) -> str:
    """An output label as words: ``acceleration(y)`` → ``acceleration of y``.

    Examples
    --------
    >>> human("acceleration(y)"), human("force(k1)"), human("-acceleration(x)"), human("x2 - x1")
    ('acceleration of y', 'force in k1', '−acceleration of x', 'x2 − x1')
    >>> human("reaction()")
    'reaction on the ground'
    """
    m = _CALL.match(label.strip())
    if m is None:
        return label.replace(" - ", " − ")
    what, of = m["what"], m["of"].strip()
    words = {
        "velocity": f"velocity of {of}",
        "acceleration": f"acceleration of {of}",
        "force": f"force in {of}",
        "reaction": f"reaction on {of or 'the ground'}",
    }[what]
    return ("−" if m["sign"] else "") + words


def downward(system: Any, labels: Sequence[str]) -> list[str]:
    """The output labels of ``system`` whose coordinate is positive downward (to plot downward).

    Examples
    --------
    >>> import eomgen as eg
    >>> downward(eg.problem("4.5_suspension_after"), ["y", "velocity(y)", "force(springs)"])
    ['y', 'velocity(y)']
    """
    down = {c.name for c in system.coordinates if c.positive.strip().lower().startswith("down")}
    vel = {c.velocity: c.name for c in system.coordinates if c.velocity}
    out = []
    for label in labels:
        m = _CALL.match(label.strip())
        base = m["of"].strip() if m and m["what"] in ("velocity", "acceleration") else label
        if not (m and m["sign"]) and vel.get(base, base) in down:
            out.append(label)
    return out


def _axis_label(name: str, unit: str) -> str:
    name = human(name)
    return f"{name} [{_unit(unit)}]" if unit else name


def _mark_step(ax: Any, info: Any, scale: float, unit: str) -> None:
    """Mark a step response: the final value and its ±2 % band, the peak, the 2 % settling time."""
    if info.steady_state is None:
        return
    final = info.steady_state * scale
    change = (info.steady_state - info.initial_value) * scale
    band = 0.02 * abs(change)
    u = f" {_unit(unit)}" if unit else ""
    ax.axhline(final, color="0.35", lw=0.8, ls="--", label=f"final value {final:.4g}{u}")
    ax.axhspan(final - band, final + band, color="tab:green", alpha=0.12, label="±2 % band")
    if info.overshoot is not None and info.overshoot > 0.05:
        ax.plot(
            [info.peak_time],
            [info.peak * scale],
            marker="o",
            color="tab:red",
            ms=5,
            ls="none",
            label=f"peak {info.peak * scale:.4g}{u} at {info.peak_time:.3g} s",
        )
    if info.settling_time_2pct is not None:
        ax.axvline(
            info.settling_time_2pct,
            color="tab:green",
            lw=0.9,
            ls=":",
            label=f"settling (2 %) {info.settling_time_2pct:.3g} s",
        )
    if info.rise_time is not None:
        ax.plot([], [], ls="none", label=f"rise time (10–90 %) {info.rise_time:.3g} s")


def _in_units(result: TimeResponse | Simulation, units: str) -> TimeResponse | Simulation:
    """The result with its outputs converted to ``units`` (``"US"``: in, lbf, in/s, …)."""
    if units == "SI":
        return result
    from dataclasses import replace

    from eomgen.model.units import convert

    pairs = [convert(1.0, u, units) for u in result.units]
    y = np.asarray(result.y, dtype=float) * np.array([f for f, _ in pairs])[:, None]
    return replace(result, y=y, units=tuple(u for _, u in pairs))


def _finish(ax: Any, xlabel: str, ylabel: str, title: str) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(visible=True, alpha=0.3)
    ax.set_title(title)


def _new(ax: Any, nrows: int = 1, **kw: Any) -> tuple[Any, Any]:
    if ax is not None:
        return ax.figure, ax
    import matplotlib.pyplot as plt

    return plt.subplots(nrows, 1, layout="constrained", **kw)


def _select(result: TimeResponse | Simulation, outputs: Sequence[str] | None) -> list[int]:
    if outputs is None:
        return list(range(len(result.labels)))
    if missing := [o for o in outputs if o not in result.labels]:
        msg = f"no output '{missing[0]}' in the result (outputs: {', '.join(result.labels)})"
        raise ModelError(msg)
    return [result.labels.index(o) for o in outputs]


def _tag(e: Any) -> str:
    return f"{e.kind} ({e.element})" if e.element else e.kind


def _mark_events(ax: Any, result: Simulation, index: list[int], *, legend: bool = True) -> None:
    """Dotted lines at switches and markers at turning points on their curve (in the legend once)."""
    labelled: set[str] = set() if legend else {"turning point", *(_tag(e) for e in result.events)}
    switches = [e for e in result.events if e.kind in _SWITCHES]
    for e in switches[:30]:
        tag = _tag(e)
        ax.axvline(
            e.time, color=_COLORS[e.kind], lw=0.8, ls=":", label=None if tag in labelled else tag
        )
        labelled.add(tag)
    for e in result.events:
        if (
            e.kind == "turning point"
            and e.element in result.labels
            and result.labels.index(e.element) in index
        ):
            value = np.interp(e.time, result.t, result.y[result.labels.index(e.element)])
            ax.plot(
                [e.time],
                [value],
                marker="v" if e.detail.startswith("maximum") else "^",
                color="black",
                ms=5,
                ls="none",
                label=None if "turning point" in labelled else "turning point",
            )
            labelled.add("turning point")


def plot(
    result: TimeResponse | Simulation | FrequencyResponse,
    *,
    outputs: Sequence[str] | None = None,
    ax: Axes | None = None,
    title: str | None = None,
    units: str = "SI",
    downward: Sequence[str] = (),
) -> tuple[FigureBase, tuple[Axes, ...]]:
    """Plot a result: time histories (one axes per unit, events marked) or a Bode diagram.

    Parameters
    ----------
    result : TimeResponse, Simulation or FrequencyResponse
        What to plot.
    outputs : sequence of str, optional
        Which outputs (default: all).
    ax : matplotlib Axes, optional
        Draw every output on this axes instead of a new figure.
    title : str, optional
        The figure title (default: the result's title).
    units : {"SI", "US"}
        The units of the axes (the values are converted: in, lbf, in/s, …).
    downward : sequence of str
        Outputs whose positive direction is down: their axes point down, so the
        curve moves the way the body does.

    Returns
    -------
    (Figure, tuple of Axes)

    Examples
    --------
    >>> from eomgen.numeric.results import Event, Simulation
    >>> sim = Simulation(t=np.linspace(0, 2, 21), y=np.vstack([np.linspace(0, 2, 21), np.ones(21)]),
    ...                  labels=("y", "force(c)"), units=("m", "N"),
    ...                  events=(Event(time=1.0, kind="taut", element="c"),), title="jump")
    >>> fig, axes = plot(sim)
    >>> [a.get_ylabel() for a in axes]
    ['y [m]', 'force in c [N]']
    >>> fig, axes = plot(sim, units="US", downward=["y"])
    >>> axes[0].get_ylabel(), bool(axes[0].yaxis_inverted())
    ('y [in] (positive down)', True)
    """
    if isinstance(result, FrequencyResponse):
        return bode(result, title=title, outputs=outputs)
    if not isinstance(result, TimeResponse | Simulation):
        msg = f"plot() takes a TimeResponse, Simulation or FrequencyResponse, not {type(result).__name__}"
        raise ModelError(msg)
    index = _select(result, outputs)
    infos = {}
    if isinstance(result, TimeResponse) and result.kind == "step":
        from eomgen.numeric import step_info

        infos = {i: step_info(result, output=result.labels[i]) for i in index}
    from eomgen.model.units import convert

    factors = [convert(1.0, u, units)[0] for u in result.units]
    result = _in_units(result, units)
    # one axes per unit shown (None: everything on the one axes given)
    shown: list[str | None] = (
        list(dict.fromkeys(result.units[i] for i in index)) if ax is None else [None]
    )
    fig, axes = (
        _new(ax, len(shown), sharex=True, figsize=(7, 2.2 + 1.8 * len(shown)), squeeze=False)
        if ax is None
        else (ax.figure, np.array([[ax]]))
    )
    axes = tuple(axes[:, 0])
    for a, unit in zip(axes, shown, strict=True):
        group = [i for i in index if unit is None or result.units[i] == unit]
        for i in group:
            a.plot(result.t, result.y[i], lw=1.5, label=human(result.labels[i]))
        if len(group) == 1 and group[0] in infos:
            _mark_step(a, infos[group[0]], factors[group[0]], result.units[group[0]])
        down = bool(group) and all(result.labels[i] in downward for i in group)
        if down:
            a.invert_yaxis()
        if len(group) == 1:
            label = _axis_label(result.labels[group[0]], result.units[group[0]])
            a.set_ylabel(label + (" (positive down)" if down else ""))
        else:
            u = result.units[group[0]] if len({result.units[i] for i in group}) == 1 else ""
            a.set_ylabel(_axis_label(_QUANTITY.get(u, "value"), u))
        if isinstance(result, Simulation):
            _mark_events(a, result, group, legend=a is axes[0])
        a.grid(visible=True, alpha=0.3)
        if len(group) > 1 or a.get_legend_handles_labels()[0][len(group) :]:
            a.legend(fontsize="small", loc="best")
    axes[-1].set_xlabel("time [s]")
    text = title if title is not None else _default_title(result)
    fig.suptitle(text) if len(axes) > 1 else axes[0].set_title(text)
    return fig, axes


def _default_title(result: TimeResponse | Simulation) -> str:
    if isinstance(result, TimeResponse) and result.kind:
        text = f"{result.kind.capitalize()} response" + (
            f" to {result.input}" if result.input else ""
        )
        return text + (f" ({result.title})" if result.title else "")
    return result.title or "Simulation"


def plot_cases(
    results: Sequence[TimeResponse | Simulation],
    labels: Sequence[str],
    output: str | None = None,
    *,
    ax: Axes | None = None,
    title: str | None = None,
) -> tuple[FigureBase, Axes]:
    """Plot one output of several results on the same axes (4.2(i): two jumps; 4.11: four damping ratios).

    Parameters
    ----------
    results : sequence of TimeResponse or Simulation
        The cases.
    labels : sequence of str
        One legend entry per case.
    output : str, optional
        The output to compare (default: each result's first).
    ax : matplotlib Axes, optional
        Draw on this axes.
    title : str, optional
        The title (default: the output's name).

    Returns
    -------
    (Figure, Axes)

    Examples
    --------
    >>> from eomgen.numeric.results import TimeResponse
    >>> tt = np.linspace(0, 1, 11)
    >>> fig, ax = plot_cases([TimeResponse(t=tt, y=tt[None], labels=("x",), units=("m",)),
    ...                       TimeResponse(t=tt, y=2 * tt[None], labels=("x",), units=("m",))],
    ...                      ["slow", "fast"])
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['slow', 'fast']
    """
    if len(results) != len(labels):
        msg = f"plot_cases: {len(results)} results but {len(labels)} labels"
        raise ModelError(msg)
    fig, ax = _new(ax, figsize=(7, 4))
    name, unit = output, ""
    for res, label in zip(results, labels, strict=True):
        i = _select(res, [output])[0] if output is not None else 0
        name, unit = res.labels[i], res.units[i]
        (line,) = ax.plot(res.t, res.y[i], lw=1.5, label=label)
        if isinstance(res, Simulation):
            for e in (e for e in res.events if e.kind in _SWITCHES[:4]):
                ax.plot(
                    [e.time],
                    [np.interp(e.time, res.t, res.y[i])],
                    "o",
                    color=line.get_color(),
                    ms=4,
                )
    ax.legend(fontsize="small")
    _finish(
        ax,
        "time [s]",
        _axis_label(name or "", unit),
        title if title is not None else f"{name}: {len(results)} cases",
    )
    return fig, ax


def _series(result: TimeResponse | Simulation, labels: list[str]) -> tuple[np.ndarray, str, str]:
    """The first of ``labels`` found among the outputs, then the states: (samples, unit, label)."""
    for label in labels:
        if label in result.labels:
            return (
                result.y[result.labels.index(label)],
                result.units[result.labels.index(label)],
                label,
            )
    for label in labels:
        if result.x is not None and label in result.state_labels:
            return result.x[result.state_labels.index(label)], "", label
    msg = f"no output or state '{labels[0]}' in the result (outputs: {', '.join(result.labels)})"
    raise ModelError(msg)


def phase_portrait(
    result: TimeResponse | Simulation,
    coordinate: str,
    *,
    velocity: str | None = None,
    ax: Axes | None = None,
    title: str | None = None,
) -> tuple[FigureBase, Axes]:
    """Plot the velocity against the displacement of a coordinate (the MATLAB plots of 4.5 and 4.11).

    Parameters
    ----------
    result : TimeResponse or Simulation
        It must hold ``coordinate`` and ``velocity(coordinate)`` as outputs or states.
    coordinate : str
        The coordinate.
    velocity : str, optional
        The velocity's label (default: ``velocity(x)``, ``velocity of x`` or the state ``x'``).
    ax : matplotlib Axes, optional
        Draw on this axes.
    title : str, optional
        The title.

    Returns
    -------
    (Figure, Axes)

    Examples
    --------
    >>> from eomgen.numeric.results import TimeResponse
    >>> tt = np.linspace(0, 6.3, 64)
    >>> r = TimeResponse(t=tt, y=np.vstack([np.sin(tt), np.cos(tt)]), labels=("x", "velocity(x)"),
    ...                  units=("m", "m/s"))
    >>> fig, ax = phase_portrait(r, "x")
    >>> ax.get_xlabel(), ax.get_ylabel()
    ('x [m]', 'velocity of x [m/s]')
    """
    x, ux, _ = _series(result, [coordinate])
    v, uv, vlabel = _series(
        result,
        [velocity]
        if velocity
        else [f"velocity({coordinate})", f"velocity of {coordinate}", f"{coordinate}'"],
    )
    uv = uv or {"m": "m/s", "rad": "rad/s"}.get(ux, "")  # a state's unit, from the coordinate's
    fig, ax = _new(ax, figsize=(5.5, 4.5))
    ax.plot(x, v, lw=1.5, color="tab:blue")
    ax.plot([x[0]], [v[0]], "o", color="tab:green", label="start")
    ax.plot([x[-1]], [v[-1]], "s", color="tab:red", label="end")
    if isinstance(result, Simulation):
        for e in (e for e in result.events if e.kind in _SWITCHES[:4]):
            ax.plot(
                [np.interp(e.time, result.t, x)],
                [np.interp(e.time, result.t, v)],
                "x",
                color=_COLORS[e.kind],
                label=f"{e.kind} ({e.element})",
            )
    keep = dict(zip(*ax.get_legend_handles_labels()[::-1], strict=True))  # each label once
    ax.legend(keep.values(), keep.keys(), fontsize="small")
    ax.axhline(0, color="gray", lw=0.6)
    ax.axvline(0, color="gray", lw=0.6)
    _finish(
        ax,
        _axis_label(coordinate, ux),
        _axis_label(vlabel, uv),
        title if title is not None else f"Velocity against displacement of {coordinate}",
    )
    return fig, ax


def _asymptote_lines(
    asymptotes: Any, omega: np.ndarray, label: str = ""
) -> list[tuple[np.ndarray, np.ndarray, str]]:
    """Asymptotes as (omega, |H|, label) from pairs, dicts label -> item, lists, or objects with magnitude(omega)."""
    if asymptotes is None:
        return []
    if isinstance(asymptotes, dict):
        return [line for key, a in asymptotes.items() for line in _asymptote_lines(a, omega, key)]
    if callable(getattr(asymptotes, "magnitude", None)):  # eomgen.numeric.asymptotes(...)
        return [(omega, np.asarray(asymptotes.magnitude(omega), dtype=float), label)]
    if hasattr(asymptotes, "omega"):
        return [
            (
                np.asarray(asymptotes.omega, dtype=float),
                np.asarray(asymptotes.magnitude, dtype=float),
                label,
            )
        ]
    items = list(asymptotes)
    if (
        len(items) == 2
        and all(
            np.ndim(x) == 1 and np.size(x) and np.isscalar(np.asarray(x).flat[0]) for x in items
        )
        and not any(callable(getattr(x, "magnitude", None)) for x in items)
    ):
        return [(np.asarray(items[0], dtype=float), np.asarray(items[1], dtype=float), label)]
    return [line for a in items for line in _asymptote_lines(a, omega, label)]


def bode(
    response: FrequencyResponse,
    *,
    hz: bool = False,
    asymptotes: Any = None,
    db: bool = True,
    outputs: Sequence[str] | None = None,
    title: str | None = None,
) -> tuple[FigureBase, tuple[Axes, Axes]]:
    """Draw a Bode diagram: magnitude (dB, or log-log) over phase (degrees), against frequency.

    Parameters
    ----------
    response : FrequencyResponse
        The frequency response (``omega`` in rad/s).
    hz : bool, optional
        Frequency axis in Hz instead of rad/s.
    asymptotes : optional
        Straight-line asymptotes to draw on the magnitude: the result of
        :func:`eomgen.numeric.asymptotes`, pairs ``(omega, |H|)`` (omega in rad/s), a
        list of these, or a dict label -> one of these.
    db : bool, optional
        Magnitude in decibels (default) or |H| on a logarithmic axis.
    outputs : sequence of str, optional
        Which outputs (default: all).
    title : str, optional
        The figure title.

    Returns
    -------
    (Figure, (Axes, Axes))
        The magnitude and phase axes.

    Examples
    --------
    >>> w = np.geomspace(0.1, 100, 200)
    >>> fr = FrequencyResponse(omega=w, H=(1 / (1j * w + 1))[None, :], input="F", outputs=("x",),
    ...                        units=("m",), title="lag")
    >>> fig, (mag, phase) = bode(fr, asymptotes=[([0.1, 1, 100], [1, 1, 0.01])])
    >>> mag.get_ylabel(), phase.get_ylabel(), phase.get_xlabel()
    ('|x/F| [dB]', 'phase [deg]', 'frequency [rad/s]')
    """
    fig, (mag_ax, ph_ax) = _new(None, 2, sharex=True, figsize=(7, 5.5))
    scale = 1 / (2 * np.pi) if hz else 1.0
    index = (
        [response.outputs.index(o) for o in outputs]
        if outputs is not None
        else range(len(response.outputs))
    )
    names = [f"{response.outputs[i]}/{response.input}" for i in index]
    for i, name in zip(index, names, strict=True):
        magnitude = np.abs(response.H[i])
        mag_ax.semilogx(
            response.omega * scale,
            20 * np.log10(magnitude) if db else magnitude,
            lw=1.5,
            label=name,
        )
        ph_ax.semilogx(
            response.omega * scale,
            np.degrees(np.unwrap(np.angle(response.H[i]))),
            lw=1.5,
            label=name,
        )
    if not db:
        mag_ax.set_yscale("log")
    for w, m, label in _asymptote_lines(asymptotes, response.omega):
        mag_ax.plot(
            w * scale,
            20 * np.log10(m) if db else m,
            ls="--",
            lw=1,
            color="gray",
            label=label
            or (
                "asymptotes" if "asymptotes" not in mag_ax.get_legend_handles_labels()[1] else None
            ),
        )
    unit = response.units[index[0]] if response.units and len(index) == 1 else ""
    label = f"|{names[0]}|" if len(names) == 1 else "|H|"
    mag_ax.set_ylabel(
        f"{label} [dB]"
        if db
        else _axis_label(label, f"{unit} per unit {response.input}" if unit else "")
    )
    ph_ax.set_ylabel("phase [deg]")
    ph_ax.set_xlabel("frequency [Hz]" if hz else "frequency [rad/s]")
    for a in (mag_ax, ph_ax):
        a.grid(visible=True, which="both", alpha=0.3)
    if len(names) > 1 or asymptotes is not None:
        mag_ax.legend(fontsize="small")
    phases = np.concatenate(
        [line.get_ydata() for line in ph_ax.get_lines()]
    )  # ticks every 45 degrees
    low = np.floor(phases.min() / 45 + 1e-9) * 45
    high = max(np.ceil(phases.max() / 45 - 1e-9) * 45, low + 45)
    ph_ax.set_yticks(np.arange(low, high + 1, 45 if high - low <= 360 else 90))
    ph_ax.set_ylim(low - 0.04 * (high - low), high + 0.04 * (high - low))
    default = f"Bode diagram of {', '.join(names)}" + (
        f" ({response.title})" if response.title else ""
    )
    fig.suptitle(title if title is not None else default)
    return fig, (mag_ax, ph_ax)


def pole_zero_map(
    poles: object,
    zeros: object = (),
    *,
    ax: Axes | None = None,
    title: str | None = None,
    annotate: bool = True,
) -> tuple[FigureBase, Axes]:
    r"""Plot poles (x) and zeros (o) in the complex s-plane; complex poles are annotated with :math:`\omega_n, \zeta`.

    Parameters
    ----------
    poles : array_like or transfer function
        The poles, or an object with ``poles`` (and ``zeros``), such as a bound transfer function.
    zeros : array_like, optional
        The zeros.
    ax : matplotlib Axes, optional
        Draw on this axes.
    title : str, optional
        The title.
    annotate : bool, optional
        Write :math:`\omega_n` and :math:`\zeta` next to each complex pole in the upper half plane.

    Returns
    -------
    (Figure, Axes)

    Examples
    --------
    >>> fig, ax = pole_zero_map([-2 + 9.8j, -2 - 9.8j], [-25.0])
    >>> ax.get_xlabel(), ax.get_ylabel()
    ('Re(s) [1/s]', 'Im(s) [rad/s]')
    """
    if hasattr(
        poles, "poles"
    ):  # a (bound) transfer function: poles and zeros are arrays or methods
        model: Any = poles  # (duck-typed: a TransferFunction or a bound one)
        poles = model.poles() if callable(model.poles) else model.poles
        zeros = (
            model.zeros()
            if callable(getattr(model, "zeros", None))
            else getattr(model, "zeros", ())
        )
        title = (
            title
            if title is not None
            else f"Poles and zeros of {getattr(model, 'output', 'y')}/{getattr(model, 'input', 'u')}"
        )
    try:
        p, z = (
            np.asarray([complex(x) for x in np.atleast_1d(cast(Any, v))], dtype=np.complex128)
            for v in (poles, zeros)
        )
    except TypeError:
        msg = "pole_zero_map needs numbers: bind the parameters first (eomgen.bind)"
        raise ModelError(msg) from None
    fig, ax = _new(ax, figsize=(6, 5))
    ax.axhline(0, color="gray", lw=0.8)
    ax.axvline(0, color="gray", lw=0.8)
    ax.plot(p.real, p.imag, "x", ms=9, mew=2, color="tab:red", ls="none", label="poles")
    if z.size:
        ax.plot(
            z.real,
            z.imag,
            "o",
            ms=8,
            mfc="none",
            mew=1.5,
            color="tab:blue",
            ls="none",
            label="zeros",
        )
    if annotate:
        for x in p[p.imag > 1e-12 * (1 + np.abs(p))]:
            wn = abs(x)
            ax.annotate(
                f"ωn = {wn:.4g} rad/s\nζ = {-x.real / wn:.3g}",
                (x.real, x.imag),
                textcoords="offset points",
                xytext=(8, 6),
                fontsize="small",
            )
    pts = np.concatenate([p, z, [0j]])
    span = max(np.abs(pts.real).max(), np.abs(pts.imag).max(), 1e-12)
    ax.set_xlim(min(pts.real.min(), 0) - 0.25 * span, max(pts.real.max(), 0) + 0.25 * span)
    ax.set_ylim(min(pts.imag.min(), 0) - 0.25 * span, max(pts.imag.max(), 0) + 0.25 * span)
    ax.legend(fontsize="small", loc="best")
    _finish(ax, "Re(s) [1/s]", "Im(s) [rad/s]", title if title is not None else "Poles and zeros")
    return fig, ax
