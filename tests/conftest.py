"""Shared systems for the model, kinematics and derivation tests, built in Python.

Each fixture is a seed problem (or a small classic) declared with the public
API. The expected equations live next to the tests that use them, derived by
hand in comments or with sympy.physics.mechanics, never from eomgen's output.

Parameter symbols are positive (``sp.Symbol(name, positive=True)``), as the
library makes them; coordinates and inputs are ``sp.Function(name)(t)``.
"""

from __future__ import annotations

import os

# Small dense matrices (2x2 to 100x100) are slower with threaded BLAS on two cores;
# set before numpy loads, and inherited by the notebook kernels.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

import pytest
import sympy as sp

import eomgen as eg

G = eg.GROUND


@pytest.fixture
def sdof() -> eg.System:
    """Mass m on spring k and damper c to ground, force F along x."""
    return eg.System(
        "sdof",
        elements=(
            eg.Mass("m", at="x"),
            eg.Spring("k", between=(G, "x")),
            eg.Damper("c", between=(G, "x")),
            eg.Force("F", at="x"),
        ),
    )


@pytest.fixture
def two_mass_418() -> eg.System:
    """Problem 4.18: ground -(k1, b1)- m1 -(k2, b2)- m2, F on m1 along x1."""
    return eg.System(
        "4.18",
        elements=(
            eg.Mass("m1", at="x1"),
            eg.Mass("m2", at="x2"),
            eg.Spring("k1", between=(G, "x1")),
            eg.Damper("b1", between=(G, "x1")),
            eg.Spring("k2", between=("x1", "x2")),
            eg.Damper("b2", between=("x1", "x2")),
            eg.Force("F", at="x1"),
        ),
    )


def _hoist_elements() -> tuple:
    return (
        eg.Torque("tau", at="theta"),
        eg.Gear("mesh", between=("theta", "phi"), r_a="r", r_b="R"),
        eg.Inertia("J", at="phi"),
        eg.Drum("drum1", between=("phi", "xa"), r="r1"),
        eg.Drum("drum2", between=("phi", "xb"), r="r2"),
        eg.Pulley("P", center="X", ends=("xa", "xb")),
        eg.Mass("M", at="X"),
    )


def _hoist_coordinates() -> tuple:
    beta = sp.Symbol("beta", positive=True)
    return (
        eg.Coordinate("theta", kind="rotational", positive="cw"),
        eg.Coordinate("phi", kind="rotational", positive="ccw"),
        eg.Coordinate("xa", positive="cable end wound on drum r1"),
        eg.Coordinate("xb", positive="cable end wound on drum r2"),
        eg.Coordinate("X", positive="up the incline", gravity=-sp.sin(beta)),
    )


@pytest.fixture
def hoist_44() -> eg.System:
    """Problem 4.4: pinion r (torque tau, cw) -> gear R with drums r1, r2 (inertia J)
    -> both cable ends -> movable pulley P -> mass M up an incline at beta.

    The gear and its drums turn ccw when the pinion turns cw; each drum winds
    in its cable end (xa = r1 phi, xb = r2 phi) and the pulley's centre moves
    with the mean of the two ends, X = (xa + xb)/2.
    """
    return eg.System(
        "4.4 hoist",
        elements=_hoist_elements(),
        coordinates=_hoist_coordinates(),
        gravity=sp.Symbol("g", positive=True),
        independent=("X",),
    )


@pytest.fixture
def hoist_44_theta() -> eg.System:
    """The hoist of 4.4 with the pinion angle theta as the generalized coordinate."""
    return eg.System(
        "4.4 hoist (theta)",
        elements=_hoist_elements(),
        coordinates=_hoist_coordinates(),
        gravity=sp.Symbol("g", positive=True),
        independent=("theta",),
    )


@pytest.fixture
def lever_416() -> eg.System:
    """Problem 4.16: mass m (force F) at lever end x (arm l1); spring k and damper b
    to ground at the other end xb (arm l2); pivot between the ends."""
    return eg.System(
        "4.16",
        elements=(
            eg.Mass("m", at="x"),
            eg.Force("F", at="x"),
            eg.Lever("bar", between=("x", "xb"), l1="l1", l2="l2", pivot="between"),
            eg.Spring("k", between=("xb", G)),
            eg.Damper("b", between=("xb", G)),
        ),
    )


@pytest.fixture
def modeling_415() -> eg.System:
    """Problem 4.15: x positive down with gravity on M; the position source w(t)
    (node "top") drives k1 and c1 to the mass; k2 and c2 to ground; F upward."""
    return eg.System(
        "4.15",
        elements=(
            eg.Mass("M", at="x"),
            eg.Motion("w", at="top"),
            eg.Spring("k1", between=("top", "x")),
            eg.Damper("c1", between=("top", "x")),
            eg.Spring("k2", between=("x", G)),
            eg.Damper("c2", between=("x", G)),
            eg.Force("F", at="x", sign=-1),
        ),
        coordinates=(
            eg.Coordinate("x", positive="down", gravity=1),
            eg.Coordinate("top", positive="down"),
        ),
        gravity=sp.Symbol("g", positive=True),
    )


@pytest.fixture
def rot_413() -> eg.System:
    """Problem 4.13(i): rotor J; damper C1 to a shaft turning at the prescribed
    angular velocity Omega(t); damper C2 to ground."""
    return eg.System(
        "4.13 rotational",
        elements=(
            eg.Inertia("J", at="theta"),
            eg.Motion("Omega", at="shaft", kind="velocity"),
            eg.RotationalDamper("C1", between=("shaft", "theta")),
            eg.RotationalDamper("C2", between=("theta", G)),
        ),
    )


@pytest.fixture
def trans_413() -> eg.System:
    """Problem 4.13(ii): mass M with force F, spring K1 to ground, and spring K2
    in series with damper C to ground through the massless node y."""
    return eg.System(
        "4.13 translational",
        elements=(
            eg.Mass("M", at="x"),
            eg.Force("F", at="x"),
            eg.Spring("K1", between=("x", G)),
            eg.Spring("K2", between=("x", "y")),
            eg.Damper("C", between=("y", G)),
        ),
    )


@pytest.fixture
def gear_train() -> eg.System:
    """Motor rotor J1 (torque tau, bearing damper c1, ccw) meshing r1:r2 with
    the load rotor J2 (torsional spring k to ground, positive cw)."""
    return eg.System(
        "gear train",
        elements=(
            eg.Inertia("J1", at="theta1"),
            eg.Torque("tau", at="theta1"),
            eg.RotationalDamper("c1", between=("theta1", G)),
            eg.Gear("mesh", between=("theta1", "theta2"), r_a="r1", r_b="r2"),
            eg.Inertia("J2", at="theta2"),
            eg.TorsionalSpring("k", between=("theta2", G)),
        ),
        coordinates=(
            eg.Coordinate("theta1", kind="rotational", positive="ccw"),
            eg.Coordinate("theta2", kind="rotational", positive="cw"),
        ),
        independent=("theta2",),
    )


@pytest.fixture
def massless_series() -> eg.System:
    """Mass m (force F) -- spring k1 -- node y1 -- damper c1 -- node y2 -- spring k2
    -- ground: two massless nodes in series."""
    return eg.System(
        "massless series",
        elements=(
            eg.Mass("m", at="x"),
            eg.Force("F", at="x"),
            eg.Spring("k1", between=("x", "y1")),
            eg.Damper("c1", between=("y1", "y2")),
            eg.Spring("k2", between=("y2", G)),
        ),
    )
