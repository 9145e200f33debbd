"""The one map from parameters to numbers: ``System.values`` (and the routes that use it).

Regression: with a user symbol ``k = sp.Symbol("k")`` (no assumptions) ``System.values()``
used to key the value by the declared positive ``k``, so substituting the map left ``k``
in place, while the CLI's map and :func:`eomgen.numeric.parameter_values` substituted it.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import pytest
import sympy as sp

import eomgen as eg
from eomgen.cli.common import apply_settings
from eomgen.errors import UnitError
from eomgen.numeric import bind, parameter_values, poles

SYSTEMS = sorted(Path(__file__).resolve().parents[2].joinpath("systems").glob("*.toml"))


def _user_symbol_system() -> tuple[eg.System, sp.Symbol, sp.Symbol]:
    k, m = sp.Symbol("k"), sp.Symbol("m", positive=True)
    system = eg.System(
        "user k",
        (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND), k=k)),
        parameters=(eg.Parameter("m", unit="kg", value=2.0), eg.Parameter("k", value=8.0)),
    )
    return system, k, m


def test_values_substitute_a_user_symbol():
    system, k, m = _user_symbol_system()
    vals = system.values()
    assert vals == {k: 8.0, m: 2.0}
    # substituting the map leaves no parameter: omega_n^2 = k/m = 4 worked by hand
    lin = eg.linearize(eg.derive(system).eom)
    w2 = (lin.K[0, 0] / lin.M[0, 0]).xreplace(vals)
    assert w2.free_symbols == set()
    assert float(w2) == 4.0


def test_the_routes_give_the_same_map_for_a_user_symbol():
    system, _, _ = _user_symbol_system()
    assert system.values() == parameter_values(system)
    # what the CLI binds: the file's values after --set (none here)
    assert apply_settings(system, []).values() == system.values()
    # and bind() uses it: the undamped natural frequency sqrt(k/m) = 2 rad/s
    bound = bind(eg.linearize(eg.derive(system).eom), system)
    assert sorted(abs(p) for p in poles(bound)) == pytest.approx([2.0, 2.0], rel=1e-12)


def test_overrides_by_name_or_symbol_with_units():
    system, k, m = _user_symbol_system()
    vals = system.values({k: "1 lbf/in", "m": "1 lb"})
    # 1 lbf/in = 4.4482216152605 N / 0.0254 m; 1 lb = 0.45359237 kg (exact definitions)
    assert vals[k] == pytest.approx(4.4482216152605 / 0.0254, rel=1e-12)
    assert vals[m] == pytest.approx(0.45359237, rel=1e-12)
    assert set(vals) == {k, m}
    with pytest.raises(UnitError, match=r"parameter 'm'.*does not fit a mass"):
        system.values({"m": "3 N/m"})


def test_cli_settings_and_overrides_agree():
    # two routes to the same new value: --set k=... then values(), or values({k: ...})
    system, k, _ = _user_symbol_system()
    by_setting = apply_settings(system, ["k=12 N/m", "m=3"]).values()
    by_override = system.values({"k": "12 N/m", "m": 3})
    assert by_setting == by_override == {k: 12.0, sp.Symbol("m", positive=True): 3.0}


@pytest.mark.parametrize("path", SYSTEMS, ids=[p.stem for p in SYSTEMS])
def test_the_routes_agree_on_every_library_file(path):
    system = eg.load(str(path))
    from eomgen.cli.common import load_system

    cli = load_system(argparse.Namespace(file=str(path), set=[]))
    vals = system.values()
    assert vals == parameter_values(system) == cli.values()
    used = {x.name: x for x in system.symbols}
    for x, v in vals.items():
        # keyed by the symbol the system uses, with the declared SI value
        assert used.get(x.name, x) == x
        declared = system.parameter(x.name)
        assert declared is not None
        assert declared.value == v
        assert math.isfinite(v)
