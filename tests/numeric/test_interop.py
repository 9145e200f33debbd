"""Handing bound models to python-control and scipy.signal, and the internal conversions."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from scipy import signal

import eomgen as eg
from eomgen.errors import ModelError
from eomgen.linear import linearize, transfer
from eomgen.notation import s
from eomgen.numeric import (
    BoundTransferFunction,
    bind,
    frequency_response,
    step_response,
    to_control,
    to_scipy,
)
from eomgen.numeric.lti import realization
from eomgen.numeric.polynomials import coefficients_and_roots

control = pytest.importorskip("control")


@pytest.fixture(scope="module")
def two_mass():
    s418 = eg.load("systems/4.18_two_mass.toml")
    return s418, linearize(eg.derive(s418).eom)


def test_transfer_function_to_control(two_mass):
    s418, lin = two_mass
    H = bind(transfer(lin, "F", "x2"), s418)
    G = to_control(H)
    assert isinstance(G, control.TransferFunction)
    np.testing.assert_allclose(G.num[0][0], H.num)
    np.testing.assert_allclose(G.den[0][0], H.den)
    assert G.input_labels == ["F"]
    assert G.output_labels == ["x2"]
    w = np.array([0.5, 1.9, 50.0])
    np.testing.assert_allclose(G(1j * w), H.evaluate(1j * w), rtol=1e-10)


def test_state_space_to_control_keeps_names_and_numbers(two_mass):
    _, lin = two_mass
    ss = bind(lin).state_space(outputs=["x1", "velocity(x2)"])
    sys = to_control(ss)
    assert isinstance(sys, control.StateSpace)
    for ours, theirs in zip((ss.A, ss.B, ss.C, ss.D), (sys.A, sys.B, sys.C, sys.D), strict=True):
        np.testing.assert_array_equal(ours, theirs)
    assert sys.output_labels == ["x1", "velocity of x2"]
    assert sys.state_labels == ["x1", "x2", "x1'", "x2'"]
    w = np.geomspace(0.1, 500, 300)
    np.testing.assert_allclose(
        control.frequency_response(sys, w).complex[:, 0, :], frequency_response(ss, w).H, rtol=1e-8
    )
    assert isinstance(
        to_control(bind(lin)), control.StateSpace
    )  # a linear model: every coordinate out


def test_to_scipy(two_mass):
    _, lin = two_mass
    ss = bind(lin).state_space(outputs=["x1"])
    sys = to_scipy(ss)
    assert isinstance(sys, signal.StateSpace)
    t = np.linspace(0, 10, 2001)
    ref = signal.step(sys, T=t)[1]
    np.testing.assert_allclose(
        step_response(ss, t).y[0], ref, rtol=1e-8, atol=1e-8 * np.abs(ref).max()
    )
    tf = to_scipy(BoundTransferFunction.from_coefficients([2], [1, 3, 2]))
    assert isinstance(tf, signal.TransferFunction)
    np.testing.assert_allclose(sorted(tf.poles), [-2, -1])


def test_realization_reproduces_the_transfer_function():
    H = BoundTransferFunction.from_coefficients(
        [1, 0, 0], [1, 4, 100]
    )  # s^2/(s^2 + 4 s + 100): D = 1
    A, B, C, D = realization(H.num, H.den)
    w = np.geomspace(0.1, 1e3, 50)
    ss_H = C @ np.linalg.solve(
        1j * w[:, None, None] * np.eye(2) - A, np.broadcast_to(B, (w.size, 2, 1))
    )
    # D + C x cancels at low frequency (H ~ 1e-4 there), hence 1e-10
    np.testing.assert_allclose(
        ss_H[:, 0, 0] + D[0, 0], (1j * w) ** 2 / ((1j * w) ** 2 + 4j * w + 100), rtol=1e-10
    )
    with pytest.raises(ModelError, match="improper"):
        BoundTransferFunction.from_coefficients([1, 0, 0], [1, 1]).state_space()


def test_irrational_coefficients_fall_back_to_double_precision():
    _num, den, z, p, k = coefficients_and_roots(sp.sqrt(2) * s + 1, s**2 + sp.sqrt(3) * s + 1)
    np.testing.assert_allclose(den, [1, np.sqrt(3), 1])
    np.testing.assert_allclose(
        sorted(p, key=lambda x: x.imag), np.sort_complex(np.roots([1, np.sqrt(3), 1]))
    )
    assert k == pytest.approx(np.sqrt(2))
    assert z[0] == pytest.approx(-1 / np.sqrt(2))


def test_only_bound_models_convert():
    with pytest.raises(TypeError, match="bound"):
        to_control(1.0)
