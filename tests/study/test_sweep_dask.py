"""The Dask engine: the same chunks as the NumPy engine, so the same bits (threaded and distributed)."""

from __future__ import annotations

import numpy as np
import pytest

import eomgen as eg

pytest.importorskip("dask")

METRICS = ["zeta", "omega_n", "poles", "peak_gain", "dc_gain", "zeta_1*omega_n_1"]


def _equal(a, b):
    assert a.metrics.keys() == b.metrics.keys()
    for k in a.metrics:
        assert a.metrics[k][0] == b.metrics[k][0]
        np.testing.assert_array_equal(a[k], b[k])  # NaN == NaN, and exact otherwise
        assert a[k].tobytes() == b[k].tobytes(), k


def test_threaded_scheduler_equals_numpy_bit_for_bit():
    P = eg.problem("4.18")
    g = eg.grid(k2=eg.span(2e3, 2e4, 60), b1=eg.span(0.5, 50, 50))
    a = eg.sweep(P, g, METRICS, chunk=700)
    b = eg.sweep(P, g, METRICS, chunk=700, engine="dask")
    _equal(a, b)
    # step figures too (well damped: few samples per set)
    g = eg.grid(k2=eg.span(2e3, 2e4, 8), b1=eg.span(100, 300, 5), b2=[40.0, 80.0])
    a = eg.sweep(P, g, ["overshoot", "settling_time_5pct"], chunk=30)
    b = eg.sweep(P, g, ["overshoot", "settling_time_5pct"], chunk=30, engine="dask")
    _equal(a, b)


@pytest.mark.slow
def test_local_cluster_of_two_processes_equals_numpy_bit_for_bit():
    distributed = pytest.importorskip("distributed")
    P = eg.problem("4.18")
    rng = np.random.default_rng(4)
    n = 200_000
    samples = {
        "k2": rng.uniform(2e3, 2e4, n),
        "b1": rng.uniform(0.5, 50, n),
        "m2": rng.uniform(0.5, 2, n),
    }
    a = eg.sweep(P, samples, METRICS, chunk=50_000)
    with (
        distributed.LocalCluster(
            n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        b = eg.sweep(P, samples, METRICS, chunk=50_000, engine="dask")
        assert len(client.scheduler_info()["workers"]) == 2
    _equal(a, b)
