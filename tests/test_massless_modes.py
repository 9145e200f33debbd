"""A massless node at a friction element, a stop or a backlash: one line naming it and why.

The hybrid simulation switches modes on M q'' = f - J^T F; a coordinate without mass
there has no defined motion (a massless node at a Coulomb contact has no defined slip
velocity). The messages are the package's ModelError, one line, naming the element.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import eomgen as eg
from eomgen.errors import ModelError

ROOT = Path(__file__).resolve().parents[1]


def _message(system: eg.System, **kwargs: object) -> str:
    with pytest.raises(ModelError) as info:
        eg.simulate(system, 1.0, **kwargs)  # type: ignore[arg-type]
    text = str(info.value)
    assert "\n" not in text
    return text


def test_a_massless_node_at_a_friction_element() -> None:
    # x carries a spring and the friction to the floor, and no mass
    system = eg.System(
        "pad",
        (
            eg.Mass("m", at="z"),
            eg.Damper("c", between=("z", eg.GROUND)),
            eg.Spring("k", between=("x", eg.GROUND)),
            eg.Force("P", at="x"),
            eg.Friction("f", between=("x", eg.GROUND), mu_k=0.3, normal=1),
        ),
    )
    text = _message(system, values={"m": 1, "c": 1, "k": 1}, inputs={"P": 1.0})
    assert text.startswith("friction 'f': node 'x' carries no mass: ")
    assert "a massless node at a Coulomb contact has no defined slip velocity" in text
    assert text.endswith("give 'x' a mass (or tie it to a node that has one)")


def test_a_clutch_to_a_massless_shaft() -> None:
    system = eg.System(
        "clutch",
        (
            eg.Inertia("J", at="a"),
            eg.RotationalFriction("cl", between=("a", "b"), torque_k=2),
            eg.TorsionalSpring("kt", between=("b", eg.GROUND)),
        ),
    )
    text = _message(system, values={"J": 1, "kt": 1}, x0={"velocity(a)": 3})
    assert text.startswith("rotational friction 'cl': node 'b' carries no inertia: ")
    assert "no defined slip velocity" in text
    assert "give 'b' an inertia" in text


def test_a_stop_and_a_backlash_at_a_massless_node() -> None:
    stop = eg.System(
        "wall",
        (
            eg.Damper("c", between=("x", eg.GROUND)),
            eg.Force("P", at="x"),
            eg.Stop("w", between=("x", eg.GROUND), gap=0.1),
        ),
    )
    text = _message(stop, values={"c": 1}, inputs={"P": 1.0})
    assert text.startswith(
        "stop 'w': node 'x' carries no mass: an impact at it has no defined rebound"
    )
    play = eg.System(
        "play",
        (
            eg.Inertia("J", at="a"),
            eg.Backlash("bl", between=("a", "b"), band=0.1, k=100),
            eg.TorsionalSpring("kt", between=("b", eg.GROUND)),
        ),
    )
    text = _message(play, values={"J": 1, "kt": 1})
    assert text.startswith("backlash 'bl': node 'b' carries no inertia: ")
    assert "dead band" in text


def test_a_massless_node_elsewhere_names_the_system_and_its_elements() -> None:
    system = eg.System(
        "s",
        (
            eg.Mass("m", at="x"),
            eg.Friction("f", between=("x", eg.GROUND), mu_k=0.3, normal=1),
            eg.Spring("k", between=("x", "y")),
            eg.Damper("c", between=("y", eg.GROUND)),
        ),
    )
    text = _message(system, values={"m": 1, "k": 1, "c": 1})
    assert text.startswith("system 's': coordinate 'y' carries no mass; ")
    assert "friction, stops or backlash ('f')" in text
    eg.derive(system)  # the derivation itself states the equations


def test_the_cli_prints_one_line_with_the_file_and_exits_2(tmp_path: Path) -> None:
    text = (ROOT / "systems" / "clutch_engagement.toml").read_text(encoding="utf-8")
    text = text.replace('[[elements]]\nkind = "inertia"\nname = "J2"\nat = "theta_2"\n\n', "")
    text = text.replace('J2 = { value = "1.5 kg*m^2", description = "load inertia" }\n', "")
    text = text.replace("[parameters]\n", '[parameters]\nk_L = { value = "100 N*m/rad" }\n')
    text += (
        '\n[[elements]]\nkind = "torsional_spring"\nname = "k_L"\nbetween = ["theta_2", "ground"]\n'
    )
    path = tmp_path / "clutch.toml"
    path.write_text(text, encoding="utf-8")
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "eomgen",
            "simulate",
            str(path),
            "--initial",
            "velocity(theta_1)=100",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
        check=False,
    )
    assert run.returncode == 2
    (line,) = run.stderr.strip().splitlines()
    assert str(path) in line
    assert "rotational friction 'clutch': node 'theta_2' carries no inertia" in line
