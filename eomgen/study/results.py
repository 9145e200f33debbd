"""The result of a sweep: metric arrays over the parameter sets, labelled, with units.

One type for grids and samples: a :class:`SweepResult` holds NumPy arrays with
named dimensions (the grid's parameters, or ``"sample"``; then ``"mode"`` or
``"pole"`` for per-mode metrics and poles) and converts on demand to an xarray
``Dataset`` (:attr:`SweepResult.dataset`: the parameters as coordinates, units
in ``attrs``) or a pandas ``DataFrame`` (:meth:`SweepResult.to_dataframe`: one
row per parameter set, ``zeta_1``, ``zeta_2`` columns per mode). Why one type:
a grid is naturally an N-D labelled array and samples a table, but a sweep's
code should not depend on which was asked, and both views are one call away;
NumPy arrays inside keep the core free of optional dependencies (xarray and
pandas are imported only when a view or a file is asked for).

Examples
--------
>>> import eomgen as eg
>>> r = eg.sweep(eg.problem("4.9"), eg.grid(c=[1e3, 2e3]), ["zeta", "dc_gain"])
>>> r.units["zeta"], r.units["dc_gain"], r.units["c"]
('1', 'm/N', 'N*s/m')
>>> list(r.to_dataframe().columns)
['c', 'zeta_1', 'dc_gain']
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from eomgen.errors import ModelError

__all__ = ["SweepResult"]

Labelled = tuple[tuple[str, ...], np.ndarray]


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Metrics over parameter sets (see the module docstring).

    Attributes
    ----------
    dims, shape : tuple
        The parameter sets' dimensions and their sizes.
    coords : Mapping[str, (dims, ndarray)]
        Each swept parameter's values (a grid axis, or an array over the dims).
    metrics : Mapping[str, (dims, ndarray)]
        Each metric's values; dims are ``dims`` plus ``"mode"`` or ``"pole"``.
    units : Mapping[str, str]
        SI units of the metrics and parameters (``"1"`` dimensionless, ``""`` unknown).
    fixed : Mapping[str, float]
        The values of the parameters that were not swept.
    system, input, output : str
        What was swept, and the input–output pair of the pair metrics.
    """

    dims: tuple[str, ...]
    shape: tuple[int, ...]
    coords: Mapping[str, Labelled]
    metrics: Mapping[str, Labelled]
    units: Mapping[str, str]
    fixed: Mapping[str, float]
    system: str = ""
    input: str = ""
    output: str = ""

    @classmethod
    def build(cls, plan: Any, data: list[np.ndarray], model: Any) -> SweepResult:
        """Label the flat arrays an engine returned."""
        spec = plan.spec
        metrics: dict[str, Labelled] = {}
        units: dict[str, str] = {k: model.units.get(k, "") for k in spec.names}
        for k, v in zip(plan.kernels, data, strict=True):
            extra = (k.dim,) if k.dim else ()
            metrics[k.metric] = ((*spec.dims, *extra), v.reshape(*spec.shape, *k.shape))
            units[k.metric] = k.unit
        return cls(
            spec.dims,
            spec.shape,
            dict(spec.coords),
            metrics,
            units,
            dict(plan.fixed),
            model.title,
            model.input or "",
            model.output or "",
        )

    def __getitem__(self, name: str) -> np.ndarray:
        """The values of a metric (or of a swept parameter, broadcast over the dims)."""
        if name in self.metrics:
            return self.metrics[name][1]
        if name in self.coords:
            dims, v = self.coords[name]
            if dims == self.dims:
                return v
            index = tuple(slice(None) if d in dims else None for d in self.dims)
            return np.broadcast_to(v[index] if dims else v, self.shape)
        msg = f"no metric or parameter {name!r} in this sweep ({', '.join([*self.metrics, *self.coords])})"
        raise ModelError(msg)

    def __contains__(self, name: object) -> bool:
        return name in self.metrics or name in self.coords

    @property
    def size(self) -> int:
        """The number of parameter sets."""
        return int(np.prod(self.shape, dtype=np.int64))

    @property
    def dataset(self) -> Any:
        """The result as an xarray ``Dataset`` (parameters as coordinates, units in attrs)."""
        import xarray as xr

        coords = {
            k: xr.Variable(d, v, {"units": self.units.get(k, "")})
            for k, (d, v) in self.coords.items()
        }
        data = {
            k: xr.Variable(d, v, {"units": self.units.get(k, "")})
            for k, (d, v) in self.metrics.items()
        }
        attrs: dict[str, str | float] = {
            "system": self.system,
            "input": self.input,
            "output": self.output,
        }
        attrs |= {f"fixed_{k}": v for k, v in self.fixed.items()}
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def columns(self) -> dict[str, np.ndarray]:
        """Flat columns, one row per parameter set: parameters, then metrics (``zeta_1``, ``poles_1_real``, ...)."""
        out = {k: np.ascontiguousarray(self[k]).reshape(-1) for k in self.coords}
        for k, (dims, v) in self.metrics.items():
            flat = v.reshape(self.size, -1)
            if len(dims) == len(self.dims):
                parts = [(k, flat[:, 0])]
            else:
                parts = [(f"{k}_{j + 1}", flat[:, j]) for j in range(flat.shape[1])]
            for name, col in parts:
                if np.iscomplexobj(col):
                    out[f"{name}_real"], out[f"{name}_imag"] = col.real, col.imag
                else:
                    out[name] = col
        return out

    def to_dataframe(self) -> Any:
        """The result as a pandas ``DataFrame``, one row per parameter set (units in ``attrs``)."""
        import pandas as pd

        frame = pd.DataFrame(self.columns())
        frame.attrs["units"] = dict(self.units)
        return frame

    def to_csv(self, path: str | Path) -> None:
        """Write the columns to a CSV file (units in the header: ``zeta_1 [1]``)."""
        cols = self.columns()
        header = [f"{k} [{self._unit(k)}]" if self._unit(k) else k for k in cols]
        table = np.column_stack(list(cols.values()))
        with open(path, "w", encoding="utf-8", newline="") as f:
            f.write(",".join(header) + "\n")
            np.savetxt(f, table, delimiter=",", fmt="%.17g")

    def to_netcdf(self, path: str | Path) -> None:
        """Write the dataset to netCDF (complex poles as ``_real``/``_imag`` variables).

        netCDF-4 through ``netCDF4`` or ``h5netcdf`` (with ``h5py``) when installed,
        else a netCDF-3 file through scipy.
        """
        ds = self.dataset
        for k in list(ds.data_vars):
            if np.iscomplexobj(ds[k].values):
                attrs = ds[k].attrs
                ds[f"{k}_real"] = ds[k].real.assign_attrs(attrs)
                ds[f"{k}_imag"] = ds[k].imag.assign_attrs(attrs)
                ds = ds.drop_vars(k)
        ds.to_netcdf(path, engine=_netcdf_engine())

    def to_parquet(self, path: str | Path) -> None:
        """Write the columns to a Parquet file (needs pandas and pyarrow; units in the metadata)."""
        import json

        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.table(self.columns())
        meta = dict(table.schema.metadata or {})
        meta[b"eomgen.units"] = json.dumps(dict(self.units)).encode()
        pq.write_table(table.replace_schema_metadata(meta), path)

    def _unit(self, column: str) -> str:  # the unit of a flat column (zeta_1 -> zeta)
        for k in sorted(self.units, key=len, reverse=True):
            if column == k or column.startswith(f"{k}_"):
                return self.units[k]
        return ""


def _netcdf_engine() -> str:
    import importlib.util

    if importlib.util.find_spec("netCDF4") is not None:
        return "netcdf4"
    if (
        importlib.util.find_spec("h5netcdf") is not None
        and importlib.util.find_spec("h5py") is not None
    ):
        return "h5netcdf"
    return "scipy"
