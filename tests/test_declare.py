"""Tests of system files, :mod:`eomgen.model.declare` and :mod:`eomgen.model.schema`.

Expected equations of motion are derived by hand (free-body diagrams or virtual
work) and written out below; expected unit conversions are worked from the
exact definitions 1 lb = 0.45359237 kg, g0 = 9.80665 m/s^2, 1 in = 0.0254 m,
1 deg = pi/180 rad.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
import tomllib
import typing
from pathlib import Path

import pytest
import sympy as sp

from eomgen.derivation import derive, lagrange, newton
from eomgen.errors import DeclarationError, KinematicsError
from eomgen.kinematics import reduce
from eomgen.model import (
    DELTA,
    GROUND,
    OMEGA,
    RATE,
    Cable,
    Coordinate,
    Damper,
    Drum,
    Force,
    Gear,
    Inertia,
    Mass,
    Motion,
    Parameter,
    Pulley,
    Spring,
    System,
    Torque,
)
from eomgen.model.declare import dump, load, loads
from eomgen.model.schema import ALIASES, KINDS, kind_of, toml_line, toml_value
from eomgen.model.system import Element
from eomgen.notation import coordinate, input_function, parameter, t

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = sorted((ROOT / "systems").glob("*.toml"))
DOC = ROOT / "docs" / "system-files.md"
DOC_EXAMPLES = re.findall(r"```toml\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S)

LB = 0.45359237  # kg
LBF = LB * 9.80665  # N
INCH = 0.0254  # m


def eom(system: System, method=lagrange):
    return derive(system, method=method).eom


def same_eom(a: System, b: System) -> bool:
    return eom(a).equivalent(eom(b))


# -- the files in systems/ and the examples in the docs ---------------------------


def test_there_are_system_files_and_doc_examples() -> None:
    assert len(SYSTEMS) >= 9
    assert len(DOC_EXAMPLES) >= 10


@pytest.mark.parametrize("path", SYSTEMS, ids=lambda p: p.name)
def test_system_file_round_trip(path: Path) -> None:
    system = load(path)
    assert system.source
    assert system.description
    text = dump(system)
    again = loads(text, path=f"{path.name} (dumped)")
    assert same_eom(system, again)
    assert again.parameters == system.parameters
    assert again.coordinates == system.coordinates
    assert (again.gravity, again.independent, again.outputs) == (
        system.gravity,
        system.independent,
        system.outputs,
    )
    assert dump(again) == text  # writing is stable


@pytest.mark.parametrize("path", SYSTEMS, ids=lambda p: p.name)
def test_system_file_newton_agrees_with_lagrange(path: Path) -> None:
    system = load(path)
    assert eom(system, newton).equivalent(eom(system, lagrange))


@pytest.mark.parametrize("index", range(len(DOC_EXAMPLES)))
def test_doc_example_loads_and_round_trips(index: int) -> None:
    system = loads(DOC_EXAMPLES[index], path=f"{DOC.name}[{index}]")
    again = loads(dump(system))
    assert same_eom(system, again)
    assert again.parameters == system.parameters


def test_docs_show_every_kind() -> None:
    written = {
        entry["kind"] for text in DOC_EXAMPLES for entry in tomllib.loads(text).get("elements", [])
    }
    assert written >= set(KINDS) - {"drum"} | set(ALIASES)
    text = "\n".join(DOC_EXAMPLES)
    for needle in ("law =", 'gravity = "-sin(beta)"', "independent =", "outputs ="):
        assert needle in text
    assert "= {}" in text  # a parameter without a value


# -- files against the same systems built in Python ----------------------------------

P = parameter
x, X, w = (coordinate(n) for n in ("x", "X", "w"))


def test_sdof_file_matches_python() -> None:
    python = System(
        "sdof",
        (
            Mass("m", at="x"),
            Spring("k", between=("x", GROUND)),
            Damper("c", between=("x", GROUND)),
            Force("F", at="x"),
        ),
    )
    system = load(ROOT / "systems" / "sdof.toml")
    assert same_eom(system, python)
    m, c, k = P("m"), P("c"), P("k")
    e = eom(system)
    # m x'' = F - c x' - k x
    assert e.mass_matrix[0] == m
    assert sp.expand(e.forcing[0] - (input_function("F") - c * x.diff(t) - k * x)) == 0


def test_hoist_file_matches_python_and_the_hand_derivation() -> None:
    r, R, r1, r2, M, J = (P(n) for n in ["r", "R", "r1", "r2", "M", "J"])
    g, beta = P("g"), P("beta")
    python = System(
        "hoist",
        (
            Torque("tau", at="theta"),
            Gear("mesh", between=("theta", "phi"), r_a=r, r_b=R),
            Inertia("J", at="phi"),
            Drum("drum1", between=("phi", "a"), r=r1),
            Drum("drum2", between=("phi", "b"), r=r2),
            Pulley("P", center="p", ends=("a", "b")),
            Cable("cable", between=("p", "X")),
            Mass("M", at="X"),
        ),
        coordinates=(
            Coordinate("theta", "rotational", "cw"),
            Coordinate("phi", "rotational", "ccw"),
            Coordinate("a"),
            Coordinate("b"),
            Coordinate("p"),
            Coordinate("X", gravity=-sp.sin(beta)),
        ),
        gravity=g,
        independent=("X",),
    )
    system = load(ROOT / "systems" / "4.4_hoist.toml")
    assert same_eom(system, python)
    e = eom(system, newton)
    assert e.q == (X,)
    # (M + 4 J/(r1 + r2)^2) X'' = 2 R tau / (r (r1 + r2)) - M g sin(beta)
    assert sp.cancel(e.mass_matrix[0] - (M + 4 * J / (r1 + r2) ** 2)) == 0
    tau = input_function("tau")
    expected = 2 * R * tau / (r * (r1 + r2)) - M * g * sp.sin(beta)
    assert sp.cancel(e.forcing[0] - expected) == 0


def test_hoist_values_in_si() -> None:
    values = {p.name: p.value for p in load(ROOT / "systems" / "4.4_hoist.toml").parameters}
    assert values == pytest.approx(
        {
            "R": 0.4,
            "r": 0.05,
            "r1": 0.2,
            "r2": 0.3,
            "J": 5.0,
            "M": 50.0,
            "g": 9.8,
            "beta": math.pi / 6,
        },
        rel=1e-12,
    )


def test_modeling_practice_file_matches_python_and_the_hand_derivation() -> None:
    python = System(
        "4.15",
        (
            Motion("w", at="top"),
            Spring("k1", between=("top", "x")),
            Damper("c1", between=("top", "x")),
            Mass("M", at="x"),
            Spring("k2", between=("x", GROUND)),
            Damper("c2", between=("x", GROUND)),
            Force("F", at="x", sign=-1),
        ),
        coordinates=(Coordinate("top"), Coordinate("x", gravity=1)),
        gravity=P("g"),
    )
    system = load(ROOT / "systems" / "4.15_modeling_practice.toml")
    assert same_eom(system, python)
    M, k1, c1, k2, c2, g = (P(n) for n in ["M", "k1", "c1", "k2", "c2", "g"])
    w_, F = input_function("w"), input_function("F")
    # M x'' = M g - k1 (x - w) - c1 (x' - w') - k2 x - c2 x' - F
    expected = M * g - k1 * (x - w_) - c1 * (x.diff(t) - w_.diff(t)) - k2 * x - c2 * x.diff(t) - F
    e = eom(system)
    assert e.mass_matrix[0] == M
    assert sp.expand(e.forcing[0] - expected) == 0


def test_lever_file_reflects_the_spring_and_damper() -> None:
    m, k, b, l1, l2 = (P(n) for n in ["m", "k", "b", "l1", "l2"])
    e = eom(load(ROOT / "systems" / "4.16_lever.toml"))
    # y = -(l2/l1) x: m x'' = F - (l2/l1)^2 (k x + b x')
    expected = input_function("F") - (l2 / l1) ** 2 * (k * x + b * x.diff(t))
    assert e.mass_matrix[0] == m
    assert sp.cancel(e.forcing[0] - expected) == 0


def test_element_parameters_stay_symbols() -> None:
    system = load(ROOT / "systems" / "4.18_two_mass.toml")
    assert system.element("m1").m == P("m1")
    assert system.values()[P("k2")] == 1e4
    assert eom(system).mass_matrix.free_symbols == {P("m1"), P("m2")}


# -- parameters, roles and units --------------------------------------------------


def one_mass(params: str, *, mass: str = "", extra: str = "", head: str = "") -> str:
    """A valid file: a mass on a spring, with the given [parameters] lines."""
    return (
        f'[system]\nname = "test"\n{head}\n[parameters]\n{params}\n{extra}\n'
        f'[[elements]]\nkind = "mass"\nname = "m"\nat = "x"\n{mass}\n'
        '[[elements]]\nkind = "spring"\nname = "k"\nbetween = ["x", "ground"]\n'
    )


def values(text: str) -> dict[str, Parameter]:
    return {p.name: p for p in loads(text).parameters}


def test_weight_given_for_a_mass_is_divided_by_g0() -> None:
    p = values(one_mass('m = "2500 lbf"\nk = {}'))["m"]
    assert p.value == pytest.approx(2500 * LB, rel=1e-12)  # 1133.980925 kg
    assert (p.unit, p.given) == ("kg", "2500 lbf")


def test_weight_with_an_explicit_role_in_a_compound_expression() -> None:
    text = one_mass('W = { value = "2500 lbf", role = "mass" }\nk = {}', mass='m = "2*W"')
    assert values(text)["W"].value == pytest.approx(2500 * LB, rel=1e-12)


def test_compound_use_without_role_accepts_any_unit_in_si_base_units() -> None:
    p = values(one_mass('W = "2500 lbf"\nk = {}', mass='m = "W/2"'))["W"]
    assert p.value == pytest.approx(2500 * LBF, rel=1e-12)
    assert p.unit == "kg*m/s^2"


def test_unit_key_with_a_plain_number() -> None:
    p = values(one_mass('m = {}\nk = { value = 18000, unit = "lbf/in" }'))["k"]
    assert p.value == pytest.approx(18000 * LBF / INCH, rel=1e-12)
    assert (p.unit, p.given) == ("N/m", "18000 lbf/in")


def test_plain_numbers_are_si_and_value_less_parameters_get_their_role_unit() -> None:
    ps = values(one_mass("m = 5\nk = { value = 2.5e3 }"))
    assert (ps["m"].value, ps["m"].unit) == (5.0, "kg")
    assert (ps["k"].value, ps["k"].unit) == (2500.0, "N/m")
    none = values(one_mass('m = { description = "the mass" }\nk = {}'))["m"]
    assert (none.value, none.unit, none.description) == (None, "kg", "the mass")


def test_angle_inside_sin_and_gravity_roles() -> None:
    text = one_mass(
        'm = {}\nk = {}\ng = "32.174 ft/s^2"\nbeta = "30 deg"',
        head='gravity = "g"',
        extra='[coordinates]\nx = { gravity = "-sin(beta)" }',
    )
    ps = values(text)
    assert ps["beta"].value == pytest.approx(math.pi / 6, rel=1e-12)
    assert ps["beta"].unit == "rad"
    assert ps["g"].value == pytest.approx(32.174 * 0.3048, rel=1e-12)


def test_gear_teeth_may_be_dimensionless() -> None:
    text = (
        '[system]\nname = "t"\n[parameters]\nJ = {}\nN1 = { value = 20, role = '
        '"dimensionless" }\nN2 = "60 mm"\n[[elements]]\nkind = "inertia"\nname = "J"\n'
        'at = "a"\n[[elements]]\nkind = "gear"\nname = "g"\nbetween = ["a", "b"]\n'
        'r_a = "N1"\nr_b = "N2"\n'
    )
    ps = values(text)
    assert (ps["N1"].value, ps["N1"].unit) == (20.0, "")
    assert (ps["N2"].value, ps["N2"].unit) == (pytest.approx(0.06), "m")


def test_law_variables_are_the_model_symbols() -> None:
    text = (
        '[system]\nname = "t"\n[parameters]\nm = {}\nk1 = {}\nk3 = {}\nc3 = {}\n'
        "a = {}\n"
        'J = {}\n[[elements]]\nkind = "mass"\nname = "m"\nat = "x"\n'
        '[[elements]]\nkind = "spring"\nname = "s"\nbetween = ["x", "ground"]\n'
        'law = "k1*delta + k3*delta**3"\n'
        '[[elements]]\nkind = "damper"\nname = "d"\nbetween = ["x", "ground"]\n'
        'law = "c3*v**3"\n[[elements]]\nkind = "inertia"\nname = "J"\nat = "th"\n'
        '[[elements]]\nkind = "rotational_damper"\nname = "r"\n'
        'between = ["th", "ground"]\n'
        'law = "a*omega**3"\n'
    )
    system = loads(text)
    k1, k3, c3, a = (P(n) for n in ("k1", "k3", "c3", "a"))
    assert system.element("s").law == k1 * DELTA + k3 * DELTA**3
    assert system.element("d").law == c3 * RATE**3
    assert system.element("r").law == a * OMEGA**3


def test_rack_pinion_is_a_drum_and_is_written_as_one() -> None:
    text = (
        '[system]\nname = "t"\n[parameters]\nJ = {}\nr = {}\nm = {}\n'
        '[[elements]]\nkind = "inertia"\nname = "J"\nat = "th"\n'
        '[[elements]]\nkind = "rack_pinion"\nname = "rack"\nbetween = ["th", "x"]\n'
        'r = "r"\n[[elements]]\nkind = "mass"\nname = "m"\nat = "x"\n'
    )
    system = loads(text)
    assert isinstance(system.element("rack"), Drum)
    assert 'kind = "drum"' in dump(system)


# -- writing ---------------------------------------------------------------------


def test_dump_writes_given_units_else_si() -> None:
    python = System(
        "sdof",
        (Mass("m", at="x"), Spring("k", between=("x", GROUND))),
        parameters=(
            Parameter("m", "body", "kg", 1133.980925, "2500 lbf"),
            Parameter("k", "", "N/m", 5e4),
        ),
    )
    text = dump(python)
    assert 'm = { value = "2500 lbf", description = "body" }' in text
    assert 'k = { value = "50000.0 N/m" }' in text
    assert loads(text).parameters == (
        Parameter("m", "body", "kg", pytest.approx(1133.980925, rel=1e-12), "2500 lbf"),
        Parameter("k", "", "N/m", 5e4, "50000.0 N/m"),
    )


def test_dump_of_a_python_system_lists_every_symbol_and_round_trips() -> None:
    beta = P("beta")
    python = System(
        "incline",
        (
            Mass("M", at="X", m=2 * P("m0") + sp.Rational(1, 3)),
            Spring("k", between=("X", GROUND), free_length=P("L")),
            Damper("c", between=("X", GROUND), law=P("c2") * RATE * sp.Abs(RATE)),
            Force("F", at="X", sign=-1),
        ),
        coordinates=(Coordinate("X", positive="up", gravity=-sp.sin(beta) * sp.E),),
        gravity=P("g"),
        outputs=("X", "k"),
    )
    text = dump(python)
    assert "[parameters]\nL = {}\nbeta = {}\nc2 = {}\ng = {}\nk = {}\nm0 = {}\n" in text
    again = loads(text)
    assert again.elements == python.elements
    assert again.coordinates == python.coordinates
    assert same_eom(python, again)


def test_toml_emitter_round_trips_awkward_strings() -> None:
    awkward = 'quote " backslash \\ tab \t newline \n unicode β and \x7f' + " w" * 60
    data = {"a b": awkward, "n": [1, -2], "f": 0.1, "t": True, "tbl": {"k": "v"}}
    lines = [toml_line(k, v) for k, v in data.items()]
    assert tomllib.loads("\n".join(lines)) == data
    assert len(toml_line("description", awkward).splitlines()) > 1
    assert toml_value({}) == "{}"
    with pytest.raises(ValueError, match="non-finite"):
        toml_value(math.inf)


def test_registry_covers_every_model_element_class() -> None:
    classes = set(typing.get_args(Element))
    assert {spec.cls for spec in KINDS.values()} == classes
    for kind, spec in KINDS.items():
        if spec.build is not None:  # a special case of another kind (a disk is a bar)
            assert kind_of(spec.cls.__new__(spec.cls)) != kind
            continue
        assert kind_of(spec.cls.__new__(spec.cls)) == kind
    assert set(ALIASES.values()) <= set(KINDS)


def test_importing_declare_does_not_import_pint() -> None:
    code = "import sys, eomgen.model.declare; assert 'pint' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True)


# -- bad files --------------------------------------------------------------------

PARAMS = "m = {}\nk = {}"
MASS = '[[elements]]\nkind = "mass"\nname = "m"\nat = "x"\n'
SPRING = '[[elements]]\nkind = "spring"\nname = "k"\nbetween = ["x", "ground"]\n'


def gears(r3: str = "r1") -> str:
    """Three gears in a loop; consistent only when the last one is internal."""
    gear = '[[elements]]\nkind = "gear"\nname = "{}"\nbetween = {}\n'
    gear += 'r_a = "{}"\nr_b = "{}"\n'
    return (
        '[system]\nname = "t"\n[parameters]\nJ = {}\nr1 = {}\nr2 = {}\nr3 = {}\n'
        '[[elements]]\nkind = "inertia"\nname = "J"\nat = "a"\n'
        + gear.format("g1", '["a", "b"]', "r1", "r2")
        + gear.format("g2", '["b", "c"]', "r2", "r3")
        + gear.format("g3", '["c", "a"]', "r3", r3)
    )


BAD = {
    "malformed TOML": ('[system]\nname = "t"\nx = \n', "malformed TOML", "line 3"),
    "unknown top-level key": (
        'name = "t"\n' + one_mass(PARAMS),
        "top-level key 'name'",
        "[system] table",
    ),
    "unknown table": (one_mass(PARAMS) + "[foo]\na = 1\n", "'foo'", "unknown"),
    "unknown element kind": (
        one_mass(PARAMS).replace('"mass"', '"masss"'),
        "element 'm'",
        "unknown kind 'masss' (kinds: mass, inertia,",
    ),
    "unknown key": (
        one_mass(PARAMS, mass='mas = "m"'),
        "element 'm' (mass)",
        "unknown key 'mas' (allowed: kind, name, at, m)",
    ),
    "missing name": (
        one_mass(PARAMS).replace('name = "m"\n', ""),
        "elements[0]",
        "missing required key 'name'",
    ),
    "missing kind": (
        one_mass(PARAMS).replace('kind = "spring"\n', ""),
        "element 'k'",
        "missing required key 'kind'",
    ),
    "missing required key": (
        gears().replace('r_b = "r2"\n', "", 1),
        "element 'g1'",
        "missing required key 'r_b' for a gear",
    ),
    "dangling node": (
        one_mass(PARAMS, extra="[coordinates]\nx = {}").replace(
            '["x", "ground"]', '["y", "ground"]'
        ),
        "element 'k'",
        "unknown node 'y'",
    ),
    "dangling inferred node": (
        one_mass(PARAMS).replace('["x", "ground"]', '["x", "y"]'),
        "node 'y'",
        "held only by element 'k'",
    ),
    "missing number": (one_mass('m = "kg"\nk = {}'), "parameter 'm'", "has no number"),
    "undeclared name": (
        one_mass(PARAMS, mass='m = "mm"'),
        "element 'm'",
        "unknown name 'mm'",
    ),
    "undeclared default parameter": (one_mass("k = {}"), "element 'm'", "not declared"),
    "wrong unit": (
        one_mass('m = {}\nk = "2 in"'),
        "parameter 'k'",
        "unit 'in' (a length) does not fit a stiffness; expected N/m",
    ),
    "negative mass": (
        one_mass('m = "-3 kg"\nk = {}'),
        "parameter 'm'",
        "must be positive",
    ),
    "negative mass inline": (
        one_mass(PARAMS, mass="m = -3"),
        "element 'm'",
        "positive",
    ),
    "zero stiffness": (one_mass("m = {}\nk = 0"), "parameter 'k'", "must be positive"),
    "zero stiffness inline": (
        one_mass(PARAMS) + "k = 0\n",
        "element 'k'",
        "stiffness must be positive",
    ),
    "__import__": (
        one_mass(PARAMS, mass="m = \"__import__('os').system('x')\""),
        "element 'm', key 'm'",
        "only plain function names may be called",
    ),
    "attribute access": (
        one_mass(PARAMS, mass='m = "m.__class__"'),
        "element 'm', key 'm'",
        "attribute access",
    ),
    "lambda": (
        one_mass(PARAMS, mass='m = "(lambda: 1)()"'),
        "element 'm', key 'm'",
        "lambda",
    ),
    "huge power": (
        one_mass(PARAMS, mass='m = "9**9**9**9"'),
        "element 'm', key 'm'",
        "too large",
    ),
    "10,000-character expression": (
        one_mass(PARAMS, mass='m = "' + "m+" * 4999 + 'mm"'),
        "element 'm', key 'm'",
        "too long",
    ),
    "duplicate element names": (
        one_mass(PARAMS).replace('name = "k"', 'name = "m"\nk = "k"'),
        "two elements are named 'm'",
        "system 'test'",
    ),
    "wrong domain": (
        one_mass(PARAMS, extra='[coordinates]\nx = { kind = "rotational" }'),
        "element 'm'",
        "is translational but coordinate 'x' is rotational",
    ),
    "gravity component without gravity": (
        one_mass(PARAMS, extra="[coordinates]\nx = { gravity = 1 }"),
        "coordinate 'x'",
        "declares no gravity",
    ),
    "gravity on a rotation": (
        gears().replace(
            "[[elements]]",
            '[coordinates]\na = { kind = "rotational", gravity = 1 }\n[[elements]]',
            1,
        ),
        "coordinate 'a'",
        "rotation has no gravity component",
    ),
    "unknown coordinate kind": (
        one_mass(PARAMS, extra='[coordinates]\nx = { kind = "linear" }'),
        "coordinate 'x'",
        "kind must be 'translational' or 'rotational'",
    ),
    "unknown coordinate key": (
        one_mass(PARAMS, extra='[coordinates]\nx = { knd = "linear" }'),
        "coordinate 'x'",
        "unknown key 'knd'",
    ),
    "non-string node": (
        one_mass(PARAMS).replace('at = "x"', "at = 3"),
        "element 'm'",
        "'at' must be a string, got an integer 3",
    ),
    "non-string source": (
        one_mass(PARAMS, head="source = 4.4"),
        "[system]",
        "'source' must be a string, got a float 4.4",
    ),
    "three nodes in between": (
        one_mass(PARAMS).replace('["x", "ground"]', '["x", "ground", "y"]'),
        "element 'k'",
        "must name 2 nodes",
    ),
    "bad sign": (
        one_mass(PARAMS) + '[[elements]]\nkind = "force"\nname = "F"\nat = "x"\nsign = 2\n',
        "element 'F'",
        "'sign' must be 1 or -1",
    ),
    "bad choice": (
        gears("r1").replace('r_b = "r1"', 'r_b = "r1"\nmesh = "outside"'),
        "element 'g3'",
        "'mesh' must be one of external, internal",
    ),
    "conflicting roles": (
        one_mass("m = {}", mass="").replace('name = "k"', 'name = "k"\nk = "m"'),
        "parameter 'm'",
        "used as a mass (element 'm', key 'm') and as a stiffness (element 'k', key 'k')",
    ),
    "role against its use": (
        one_mass('m = { role = "force" }\nk = {}'),
        "parameter 'm'",
        "role 'force' does not fit its use as a mass",
    ),
    "unknown role": (
        one_mass('m = { role = "weight" }\nk = {}'),
        "parameter 'm'",
        "unknown role",
    ),
    "unknown parameter key": (
        one_mass("m = { valu = 1 }\nk = {}"),
        "parameter 'm'",
        "unknown key 'valu'",
    ),
    "reserved parameter name": (
        one_mass(PARAMS + "\nt = {}"),
        "parameter 't'",
        "reserved",
    ),
    "parameter named like a coordinate": (
        one_mass(PARAMS + "\nx = {}"),
        "parameter 'x'",
        "also a coordinate",
    ),
    "unknown output": (
        one_mass(PARAMS, head='outputs = ["y"]'),
        "[system]",
        "output 'y'",
    ),
    "unknown independent coordinate": (
        one_mass(PARAMS, head='independent = ["y"]'),
        "independent coordinate 'y'",
        "not a coordinate",
    ),
    "law in the wrong variable": (
        one_mass("m = {}\nk3 = {}").replace(
            'between = ["x", "ground"]', 'between = ["x", "ground"]\nlaw = "k3*v**3"'
        ),
        "element 'k', key 'law'",
        "unknown name 'v'",
    ),
    "boolean expression": (
        one_mass(PARAMS, mass="m = true"),
        "element 'm'",
        "got a boolean",
    ),
    "unit twice": (
        one_mass('m = { value = "2 kg", unit = "kg" }\nk = {}'),
        "parameter 'm'",
        "not in both",
    ),
    "no elements": ('[system]\nname = "t"\n', "[[elements]]", "no elements"),
    "no system table": (
        one_mass(PARAMS).replace('[system]\nname = "test"\n', ""),
        "[system]",
        "missing",
    ),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_bad_file_is_refused_with_a_one_line_message(case: str) -> None:
    text, where, problem = BAD[case]
    with pytest.raises(DeclarationError) as info:
        loads(text, path="systems/bad.toml")
    message = str(info.value)
    assert message.startswith("systems/bad.toml: ")
    assert "\n" not in message
    assert where in message
    assert problem in message


def test_inconsistent_gear_loop_is_found_when_deriving() -> None:
    # The kinematics layer owns the loop check (one mechanism, not two): the file
    # loads, and reducing it names the transformer that closes the bad loop.
    system = loads(gears(), path="loop.toml")
    with pytest.raises(KinematicsError, match=r"'g3'.*ratios disagree"):
        reduce(system)


def test_consistent_gear_loop_is_accepted() -> None:
    text = gears().replace('r_b = "r1"', 'r_b = "r1"\nmesh = "internal"')
    assert eom(loads(text)).q == (coordinate("a"),)


def test_load_reads_a_file_and_reports_unreadable_ones(tmp_path: Path) -> None:
    good = tmp_path / "good.toml"
    good.write_text(one_mass(PARAMS), encoding="utf-8")
    assert load(good).name == "test"
    bad = tmp_path / "bad.toml"
    bad.write_text(one_mass('m = {}\nk = "2 in"'), encoding="utf-8")
    with pytest.raises(DeclarationError, match=re.escape(f"{bad}: parameter 'k'")):
        load(bad)
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe[system]")
    with pytest.raises(DeclarationError, match="not UTF-8"):
        load(binary)
    with pytest.raises(DeclarationError, match="cannot read the file"):
        load(tmp_path / "missing.toml")
