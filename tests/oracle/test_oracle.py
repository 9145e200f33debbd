"""eomgen against the independent nodal oracle on seeded random networks.

Every network (see ``networks.py``) is derived once; every (input, output)
pair is compared by two engine routes (``transfer`` and ``state_space``) with
the oracle at several random complex frequencies, and so are the
characteristic polynomial (up to a constant), the order, the static response
under gravity and whether the network is accepted at all. Each comparison is
a case; the suite runs well over 1,000 of them. Most networks give eomgen
their parameter values as exact rationals (fast); a share keep every
parameter symbolic, and the symbolic answers are evaluated at the same values.

A disagreement is filed in a defect class (``agreement.classify``). The test
per class asserts that the class is empty; classes of known engine defects
are ``xfail(strict=True)`` until the fix lands, so a fix turns them into
errors that ask for the mark to go.

Networks with rigid bodies (bars with a pivot or free, pendulums in small
motion, massive pulleys fixed and movable, rolling disks: ``random_network(seed,
bodies=True)``) are compared the same way; their features are asserted too.

``benchmarks/oracle_nightly.py`` runs the same comparison on 100,000 cases.
"""

from __future__ import annotations

import pytest
from agreement import FOUND, KNOWN, Case, run_network, tally
from networks import issue_networks, network_of, random_network

NUMERIC_SEEDS = range(0, 26)
SYMBOLIC_SEEDS = range(10_000, 10_008)
#: networks with rigid bodies, chosen to cover every body feature in a few seconds (9 and
#: 195 are where the oracle found engine defects: tests/bodies/test_bodies_oracle_found.py)
BODY_NUMERIC_SEEDS = (9, 72, 80, 81, 113, 142, 195)
BODY_SYMBOLIC_SEEDS = (7, 113)

#: Classes of engine defects not yet fixed on this branch: class -> reason.
XFAIL: dict[str, str] = {}
CLASSES = [*KNOWN, *FOUND, "unexplained"]


@pytest.fixture(scope="module")
def cases() -> list[Case]:
    out: list[Case] = []
    for seed in NUMERIC_SEEDS:
        out += run_network(random_network(seed), numbers=True)
    for seed in SYMBOLIC_SEEDS:
        out += run_network(random_network(seed), numbers=False)
    for seed in BODY_NUMERIC_SEEDS:
        out += run_network(random_network(seed, bodies=True), numbers=True)
    for seed in BODY_SYMBOLIC_SEEDS:
        out += run_network(random_network(seed, bodies=True), numbers=False)
    for net in issue_networks():
        out += run_network(net, numbers=False)
    return out


def _network(label: str):
    if label.startswith(("seed ", "bodies ")):
        return network_of(label)
    return next(n for n in issue_networks() if n.label == label)


def _report(bad: list[Case]) -> str:
    lines = []
    for c in bad[:6]:
        net = _network(c.network)
        parts = "; ".join(
            f"{p.kind} {p.name} {p.nodes}" + (f" {p.option}" if p.option != "" else "")
            for p in net.parts
        )
        lines.append(f"{c.network} [{c.route}] {c.input} -> {c.output}: {c.detail}\n    {parts}")
    return f"{len(bad)} disagreement(s):\n" + "\n".join(lines)


def test_enough_cases_and_every_kind(cases: list[Case]) -> None:
    assert len(cases) >= 1000
    routes = {c.route for c in cases}
    assert routes >= {
        "acceptance",
        "transfer",
        "state space",
        "determinant",
        "order",
        "static",
        "states",
    }
    outputs = " ".join(c.output for c in cases)
    for kind in ("velocity(", "acceleration(", " - ", "force(", "reaction()", "om", "2*"):
        assert kind in outputs, kind
    feats = {f for c in cases for f in c.features}
    for f in (
        "mass",
        "inertia",
        "massless node",
        "lever (between)",
        "lever (end)",
        "cable (+)",
        "cable (-)",
        "pulley",
        "gear (external)",
        "gear (internal)",
        "drum",
        "force",
        "torque",
        "position",
        "velocity",
        "gravity",
        "cord",
        "contact",
        "free length",
        "independent preference",
    ):
        assert f in feats, f
    agree = tally(cases)["all"]["agree"]
    assert agree >= 0.8 * len(cases)


BODY_FEATURES = (
    "bar (pivot)",
    "bar (free)",
    "bar with 2+ points",
    "bar centre of mass offset",
    "massless bar",
    "pendulum (hanging)",
    "pendulum (inverted)",
    "pendulum on a cart",
    "double pendulum",
    "point-mass pendulum",
    "massive pulley (fixed)",
    "massive pulley (movable)",
    "rolling disk",
    "rolling on a moving surface",
    "body point on the ground",
    "mass on a body point",
    "source on a body point",
    "gravity on a body",
)


def test_bodies_every_kind_compared(cases: list[Case]) -> None:
    body = [c for c in cases if c.network.startswith("bodies ")]
    assert len(body) >= 500
    compared = {
        f for c in body if c.status == "agree" and c.route == "transfer" for f in c.features
    }
    for f in BODY_FEATURES:
        assert f in compared, f
    routes = {c.route for c in body if c.status == "agree"}
    assert routes >= {"transfer", "state space", "determinant", "order", "static", "states"}


@pytest.mark.parametrize(
    "defect",
    [
        pytest.param(d, marks=pytest.mark.xfail(strict=True, reason=XFAIL[d])) if d in XFAIL else d
        for d in CLASSES
    ],
)
def test_no_disagreement_in_class(cases: list[Case], defect: str) -> None:
    bad = [c for c in cases if c.status == "disagree" and c.defect == defect]
    assert not bad, _report(bad)
