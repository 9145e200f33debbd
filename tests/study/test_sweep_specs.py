"""Sweep specifications: grids, samples, values, results and files; bad specs name what is wrong."""

from __future__ import annotations

import numpy as np
import pytest

import eomgen as eg
from eomgen.errors import ModelError, UnboundParameterError

P = eg.problem("4.9")


def test_grid_is_every_combination_in_order():
    r = eg.sweep(P, eg.grid(k=[2e4, 5e4, 8e4], c=eg.span(1e3, 4e3, 4)), ["zeta", "k/m"])
    assert r.dims == ("k", "c")
    assert r.shape == (3, 4)
    k, c = np.meshgrid([2e4, 5e4, 8e4], np.linspace(1e3, 4e3, 4), indexing="ij")
    np.testing.assert_allclose(r["zeta"][..., 0], c / (2 * np.sqrt(k * 500)))
    np.testing.assert_allclose(r["k/m"], k / 500)
    np.testing.assert_array_equal(r["k"], k)


def test_equal_length_arrays_are_samples_and_broadcasting_is_numpy():
    r = eg.sweep(P, {"k": [2e4, 5e4], "c": [1e3, 2e3], "m": 400.0}, ["omega_n"])
    assert r.dims == ("sample",)
    assert r.shape == (2,)
    np.testing.assert_allclose(r["omega_n"][:, 0], np.sqrt(np.array([2e4, 5e4]) / 400))
    r2 = eg.sweep(P, {"k": np.array([[2e4], [5e4]]), "c": np.array([1e3, 2e3, 3e3])}, ["zeta"])
    assert r2.dims == ("axis_0", "axis_1")
    assert r2["zeta"].shape == (2, 3, 1)


def test_values_and_declared_values_fill_the_rest():
    r = eg.sweep(P, {"c": [2e3]}, ["omega_n"], values={"m": "1000 kg"})
    assert r["omega_n"][0, 0] == pytest.approx(np.sqrt(5e4 / 1000))
    assert r.fixed == {"k": 5e4, "m": 1000.0}


def test_results_carry_units_and_write_files(tmp_path):
    pd = pytest.importorskip("pandas")
    xr = pytest.importorskip("xarray")
    r = eg.sweep(P, eg.grid(c=[1e3, 2e3], k=[5e4, 6e4]), ["zeta", "poles", "dc_gain"])
    assert r.units == {"c": "N*s/m", "k": "N/m", "zeta": "1", "poles": "1/s", "dc_gain": "m/N"}
    ds = r.dataset
    assert ds["zeta"].dims == ("c", "k", "mode")
    assert ds["poles"].dims == ("c", "k", "pole")
    assert ds["dc_gain"].attrs["units"] == "m/N"
    assert ds["c"].attrs["units"] == "N*s/m"
    r.to_csv(tmp_path / "s.csv")
    frame = pd.read_csv(tmp_path / "s.csv")
    assert list(frame.columns)[:3] == ["c [N*s/m]", "k [N/m]", "zeta_1 [1]"]
    np.testing.assert_array_equal(frame["dc_gain [m/N]"], r["dc_gain"].ravel())
    r.to_netcdf(tmp_path / "s.nc")
    back = xr.load_dataset(tmp_path / "s.nc")
    np.testing.assert_array_equal(back["poles_imag"].values, r["poles"].imag)
    r.to_parquet(tmp_path / "s.parquet")
    table = pd.read_parquet(tmp_path / "s.parquet")
    np.testing.assert_array_equal(table["zeta_1"], r["zeta"].ravel())


def test_progress_is_reported_per_chunk():
    seen = []
    eg.sweep(
        P,
        {"c": np.linspace(1e3, 5e3, 10)},
        ["zeta"],
        chunk=4,
        progress=lambda d, n: seen.append((d, n)),
    )
    assert seen == [(4, 10), (8, 10), (10, 10)]


@pytest.mark.parametrize(
    ("params", "metrics", "kwargs", "message"),
    [
        ({"kk": [1.0]}, ["zeta"], {}, "no parameter 'kk'"),
        (eg.grid(k=[]), ["zeta"], {}, "parameter 'k': empty range"),
        (eg.grid(k=eg.span(1, 2, 0)), ["zeta"], {}, "parameter 'k': empty range"),
        (eg.grid(k=eg.span(1, 2, -3)), ["zeta"], {}, "parameter 'k': negative count -3"),
        (eg.grid(k=eg.span(-1, 2, 3, log=True)), ["zeta"], {}, "parameter 'k': a log range"),
        ({"k": [1.0, 2.0], "c": [1.0]}, ["zeta"], {}, "k (2 values), c (1 values)"),
        ({"k": [1.0]}, ["damping"], {}, "unknown metric 'damping'"),
        ({"k": [1.0]}, ["zeta_3"], {}, "has 1 mode(s)"),
        ({"k": [1.0]}, ["magnitude@fast"], {}, "the frequency must be a number"),
        ({"k": [1.0]}, ["k/mm"], {}, "unknown name 'mm'"),
        ({"k": [1.0]}, ["__import__('os')"], {}, "metric"),
        ({"k": [1.0]}, ["peak_gain[nowhere]"], {}, "nowhere"),
        ({"k": [1.0]}, ["zeta"], {"engine": "spark"}, "unknown engine 'spark'"),
        ({"k": [1.0]}, ["zeta"], {"chunk": 0}, "chunk must be a positive"),
        ({"k": [1.0]}, [], {}, "no metric"),
        ({"k": ["soft"]}, ["zeta"], {}, "parameter 'k': values must be numbers"),
    ],
)
def test_bad_specs_raise_model_errors_naming_the_culprit(params, metrics, kwargs, message):
    with pytest.raises(ModelError, match=None) as err:
        eg.sweep(P, params, metrics, **kwargs)
    assert message in str(err.value)


def test_a_parameter_without_value_is_unbound():
    s = eg.System(
        "s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND)), eg.Force("F", at="x"))
    )
    with pytest.raises(UnboundParameterError, match="no value for m"):
        eg.sweep(s, {"k": [1.0]}, ["omega_n"])
