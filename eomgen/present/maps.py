"""Design maps: a metric over a grid of two parameters as a heat map, the spec region outlined.

:func:`design_map` draws what :func:`eomgen.sweep` computed (it computes no
physics): the metric as a colour map with labelled contour lines, the
region where the spec holds outlined in black and hatched, and the nominal
design marked. A sweep of one parameter gives a line plot with the region
shaded. matplotlib is imported inside the function.

Examples
--------
>>> import numpy as np
>>> import eomgen as eg
>>> r = eg.sweep(eg.problem("4.9"), eg.grid(k=eg.span(2e4, 8e4, 5), c=eg.span(1e3, 5e3, 4)), ["zeta"])
>>> fig, ax = design_map(r, "zeta", region=r["zeta"][..., 0] > 0.25)
>>> ax.get_xlabel(), ax.get_ylabel()
('k [N/m]', 'c [N·s/m]')
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from eomgen.errors import ModelError
from eomgen.model.units import unit_text

__all__ = ["design_map"]


def _unit(unit: str) -> str:
    return "" if unit in ("", "1") else unit_text(unit)


def _label(name: str, unit: str) -> str:
    shown = _unit(unit)
    return f"{name} [{shown}]" if shown else name


#: How the sweep's metrics are named on a plot.
_SHOWN = {
    "zeta": "damping ratio ζ",
    "omega_n": "natural frequency ωn",
    "poles": "poles",
    "dc_gain": "DC gain",
    "peak_gain": "peak gain",
    "resonance": "resonance frequency",
    "settling_time_2pct": "2 % settling time",
    "settling_time_5pct": "5 % settling time",
    "overshoot": "overshoot",
}


def _shown(metric: str) -> str:
    """A metric's name for a reader: ``zeta_2`` is "damping ratio ζ (mode 2)".

    >>> _shown("settling_time_2pct"), _shown("zeta_2"), _shown("peak_gain[x2 - x1]"), _shown("k/m")
    ('2 % settling time', 'damping ratio ζ (mode 2)', 'peak gain of x2 - x1', 'k/m')
    """
    base, _, output = metric.partition("[")
    if output.endswith("]") and base in _SHOWN:
        return f"{_SHOWN[base]} of {output[:-1]}"
    if metric in _SHOWN:
        return _SHOWN[metric]
    head, _, index = metric.rpartition("_")
    if head in ("zeta", "omega_n") and index.isdigit():
        return f"{_SHOWN[head]} (mode {index})"
    return metric


def _pretty(spec: str) -> str:
    """A condition as a reader writes it.

    >>> _pretty("0.3<=zeta<=0.7 and settling_time_2pct<1")
    '0.3 ≤ zeta ≤ 0.7 and settling_time_2pct < 1'
    """
    spec = spec.replace("<=", "≤").replace(">=", "≥")
    for op in ("≤", "≥", "<", ">"):
        spec = spec.replace(op, f" {op} ")
    return " ".join(spec.split())


def _metric_values(result: Any, metric: str) -> tuple[np.ndarray, str]:
    """The metric over the grid, and its label (a per-mode metric: the first mode)."""
    values = np.asarray(result[metric])
    shown = _shown(metric)
    if values.ndim > len(result.dims):
        several = values.size > result.size
        values = values.reshape(*result.shape, -1)[..., 0]
        metric = f"{shown} (mode 1)" if several else shown
    else:
        metric = shown
    if np.iscomplexobj(values):
        msg = f"design_map: the metric {metric!r} is complex; map a real metric"
        raise ModelError(msg)
    return values.astype(float), metric


def design_map(
    result: Any,
    metric: str,
    *,
    region: Any = None,
    region_label: str = "spec met",
    nominal: Mapping[str, float] | None = None,
    title: str | None = None,
    ax: Any = None,
) -> tuple[Any, Any]:
    """Draw a metric of a grid sweep: a heat map over two parameters (a line over one).

    Parameters
    ----------
    result : SweepResult
        A sweep over ``eg.grid(...)`` of one or two parameters.
    metric : str
        The metric to map (a per-mode metric shows its first mode).
    region : array of bool, optional
        Where the spec holds, over the grid: outlined and hatched.
    region_label : str
        The legend of the region.
    nominal : mapping, optional
        The nominal design (parameter -> value), marked with a cross.
    title : str, optional
        The title (default: the metric and the system).
    ax : matplotlib Axes, optional
        Where to draw (default: a new figure).

    Returns
    -------
    (Figure, Axes)

    Raises
    ------
    ModelError
        For a sweep that is not a grid of one or two parameters, or a complex metric.

    Examples
    --------
    >>> import eomgen as eg
    >>> r = eg.sweep(eg.problem("4.9"), eg.grid(c=eg.span(1e3, 5e3, 9)), ["zeta"])
    >>> fig, ax = design_map(r, "zeta", region=r["zeta"][:, 0] > 0.2)
    >>> ax.get_xlabel()
    'c [N·s/m]'
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    dims = tuple(result.dims)
    if not 1 <= len(dims) <= 2 or any(d not in result.coords for d in dims):
        msg = (
            f"design_map: a map needs a grid of one or two parameters (eg.grid); "
            f"this sweep has dimensions {', '.join(dims) or 'none'}"
        )
        raise ModelError(msg)
    z, label = _metric_values(result, metric)
    region_label = _pretty(region_label)
    unit = result.units.get(metric, "")
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.0, 5.2), layout="constrained")
    else:
        fig = ax.figure
    mask = None if region is None else np.broadcast_to(np.asarray(region, dtype=bool), z.shape)
    handles = []
    if len(dims) == 1:
        x = np.asarray(result.coords[dims[0]][1], dtype=float)
        ax.plot(x, z, color="tab:blue")
        if mask is not None and mask.any():
            low, high = np.nanmin(z[np.isfinite(z)]), np.nanmax(z[np.isfinite(z)])
            ax.fill_between(x, low, high, where=mask, color="tab:green", alpha=0.2, step="mid")
            handles.append(Patch(facecolor="tab:green", alpha=0.2, label=region_label))
        ax.set_xlabel(_label(dims[0], result.units.get(dims[0], "")))
        ax.set_ylabel(_label(label, unit))
        ax.ticklabel_format(axis="y", useOffset=False)
    else:
        x = np.asarray(result.coords[dims[0]][1], dtype=float)
        y = np.asarray(result.coords[dims[1]][1], dtype=float)
        shown = np.ma.masked_invalid(z.T)  # rows: the second parameter (y), columns: the first
        mesh = ax.pcolormesh(x, y, shown, shading="nearest", cmap="viridis")
        bar = fig.colorbar(mesh, ax=ax)
        bar.set_label(_label(label, unit))
        if np.isfinite(z).sum() > 3 and np.nanmax(z) > np.nanmin(z):
            lines = ax.contour(x, y, shown, levels=8, colors="white", linewidths=0.6, alpha=0.8)
            ax.clabel(lines, fontsize=7, fmt="%.3g")
        if mask is not None and mask.any() and not mask.all():
            inside = mask.T.astype(float)
            ax.contourf(x, y, inside, levels=[0.5, 1.5], colors="none", hatches=["//"])
            ax.contour(x, y, inside, levels=[0.5], colors="black", linewidths=1.8)
            handles.append(
                Patch(facecolor="none", edgecolor="black", hatch="//", label=region_label)
            )
        elif mask is not None and mask.all():
            handles.append(
                Patch(facecolor="none", edgecolor="none", label=f"{region_label}: everywhere")
            )
        elif mask is not None:
            handles.append(
                Patch(facecolor="none", edgecolor="none", label=f"{region_label}: nowhere")
            )
        ax.set_xlabel(_label(dims[0], result.units.get(dims[0], "")))
        ax.set_ylabel(_label(dims[1], result.units.get(dims[1], "")))
    if nominal and all(d in nominal for d in dims):
        if len(dims) == 2:
            (line,) = ax.plot(
                nominal[dims[0]],
                nominal[dims[1]],
                "x",
                color="red",
                ms=10,
                mew=2.5,
                label="nominal",
            )
        else:
            line = ax.axvline(nominal[dims[0]], color="red", ls="--", label="nominal")
        handles.append(line)
    if handles:
        ax.legend(handles=handles, loc="best", framealpha=0.85)
    system = getattr(result, "system", "")
    if title is None:
        title = f"{label[:1].upper()}{label[1:]} over {' and '.join(dims)}"
        title += f": {system}" if system else ""
    ax.set_title(title)
    return fig, ax
