"""Seed 5001246 with square-root radii once hung transfer() in cancel (docs/oracle.md)."""

from __future__ import annotations

import pytest
from agreement import run_network
from networks import random_network


@pytest.mark.slow
def test_seed_5001246_with_radicals_agrees_with_the_oracle() -> None:
    cases = run_network(random_network(5001246), radicals=True)
    assert cases
    assert all(c.status != "disagree" for c in cases)
    assert any(c.route == "transfer" and c.status == "agree" for c in cases)
