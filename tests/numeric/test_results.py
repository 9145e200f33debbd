"""Result types: keyword-only, equal by value without raising, kinds checked (issue 16, item 3).

Also: the numeric chain's layers contract names every module of ``eomgen.numeric``
(a module left out of it would be free to import upward), and ``forced_response``
never guesses that a list is a piecewise input.
"""

import math
import tomllib
from dataclasses import FrozenInstanceError, replace
from pathlib import Path

import numpy as np
import pytest

import eomgen.numeric as num
from eomgen.errors import ModelError
from eomgen.numeric.asymptotic import asymptotes
from eomgen.numeric.bound import BoundLinearModel, BoundStateSpace, BoundTransferFunction
from eomgen.numeric.response import Piecewise, forced_response, step_response
from eomgen.numeric.results import (
    Event,
    FrequencyResponse,
    Modes,
    Simulation,
    Sinusoid,
    StepInfo,
    TimeResponse,
)

ROOT = Path(__file__).resolve().parents[2]


def sdof() -> BoundTransferFunction:
    return BoundTransferFunction.from_coefficients([1], [1, 2, 100], input="F", output="z")


# ---- equality: by value, never "the truth value of an array is ambiguous" ----


def test_two_computations_of_one_step_response_are_equal():
    a, b = step_response(sdof(), n=101), step_response(sdof(), n=101)
    assert a is not b
    assert a == b
    assert a != step_response(sdof(), n=101, amplitude=2.0)
    assert a != replace(a, y=a.y + np.where(np.arange(a.y.size) == 3, 1e-9, 0.0))
    assert a != "a response"


def test_frequency_responses_sinusoids_modes_and_asymptotes_compare_by_value():
    f1, f2 = (num.frequency_response(sdof(), [1.0, 10.0, 100.0]) for _ in range(2))
    assert f1 == f2
    assert f1 != num.frequency_response(sdof(), [1.0, 10.0, 99.0])
    w = np.array([1.0, 10.0])
    s1, s2 = (num.steady_state_sinusoid(sdof(), 1.0, w) for _ in range(2))
    assert s1 == s2
    m = Modes(natural_frequencies=np.array([1.0]), shapes=np.eye(1), coordinates=("x",))
    assert m == Modes(natural_frequencies=np.array([1.0]), shapes=np.eye(1), coordinates=("x",))
    assert m != Modes(natural_frequencies=np.array([2.0]), shapes=np.eye(1), coordinates=("x",))
    assert asymptotes(sdof()) == asymptotes(sdof())


def test_simulations_compare_by_value_and_nan_equals_nan():
    t = np.linspace(0.0, 1.0, 5)
    y = np.vstack([t, np.full(5, np.nan)])

    def sim(events: tuple[Event, ...]) -> Simulation:
        return Simulation(t=t, y=y.copy(), labels=("x", "f"), units=("m", "N"), events=events)

    taut = (Event(time=0.5, kind="taut", element="cord"),)
    assert sim(taut) == sim(taut)
    assert sim(taut) != sim(())
    assert sim(taut) != replace(sim(taut), t=t[:4], y=y[:, :4])  # other shapes: unequal, no error


def test_array_results_are_not_hashable_but_plain_ones_are():
    with pytest.raises(TypeError):
        hash(step_response(sdof(), n=11))
    assert len({Event(time=1.0, kind="open"), Event(time=1.0, kind="open")}) == 1


def test_the_model_behind_a_response_is_not_part_of_its_value():
    a = step_response(sdof(), n=51)
    again = replace(a, model=None)
    assert a == again


# ---- keyword-only construction ----


@pytest.mark.parametrize(
    "cls",
    [TimeResponse, FrequencyResponse, Simulation, Event, StepInfo, Modes, Sinusoid],
)
def test_result_types_are_keyword_only(cls):
    with pytest.raises(TypeError, match="positional"):
        cls(np.zeros(2), np.zeros((1, 2)), ("x",), ("m",))


def test_step_info_is_read_by_name_and_frozen():
    info = num.step_info(sdof())
    # 1/(s^2 + 2 s + 100): wn = 10, zeta = 0.1, final value 1/100, overshoot exp(-pi zeta/sqrt(1-zeta^2))
    zeta = 0.1
    assert info.steady_state == pytest.approx(0.01, rel=1e-12)
    assert info.steady_state_from == "dc gain"
    assert info.overshoot == pytest.approx(
        100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-9
    )
    # the time of a flat maximum is found to about the square root of the round-off
    assert info.peak_time == pytest.approx(math.pi / (10 * math.sqrt(1 - zeta**2)), rel=1e-7)
    with pytest.raises(FrozenInstanceError):
        info.peak = 0.0  # type: ignore[misc]


# ---- kinds ----


def test_response_kinds_are_the_documented_ones():
    t = np.linspace(0.0, 1.0, 3)
    assert TimeResponse(t=t, y=t[None], labels=("x",), units=("m",)).kind == ""
    assert step_response(sdof(), n=11).kind == "step"
    with pytest.raises(ModelError, match="kind must be one of"):
        TimeResponse(t=t, y=t[None], labels=("x",), units=("m",), kind="ramp")  # type: ignore[arg-type]


# ---- forced_response: the input's type says what it is ----


def two_inputs() -> BoundStateSpace:
    """x' = -x + u1 + u2, y = x."""
    return BoundStateSpace([[-1.0]], [[1.0, 1.0]], [[1.0]], [[0.0, 0.0]], inputs=("u1", "u2"))


def test_a_list_of_pairs_is_samples_not_a_piecewise_input():
    # two inputs, two samples: rows are inputs. u1 + u2 goes linearly from 4 to 6 over 0.1 s,
    # x' = -x + 4 + 20 t, x(0) = 0  =>  x = -16 + 20 t + 16 exp(-t)
    r = forced_response(two_inputs(), [[1.0, 2.0], [3.0, 4.0]], [0.0, 0.1])
    assert r.y[0, -1] == pytest.approx(-16 + 2 + 16 * math.exp(-0.1), rel=1e-12)


def test_piecewise_is_said_by_its_type():
    ss = two_inputs()
    # u1 = 1 from t = 0, 0 from t = 1; u2 = 0: x = 1 - exp(-t) until 1, then decays
    u = Piecewise([(0.0, [1.0, 0.0]), (1.0, [0.0, 0.0])])
    assert isinstance(u.steps, tuple)
    r = forced_response(ss, u, [0.0, 0.5, 1.0, 2.0])
    x1 = 1 - math.exp(-1.0)
    expected = [0.0, 1 - math.exp(-0.5), x1, x1 * math.exp(-1.0)]
    np.testing.assert_allclose(r.y[0], expected, rtol=1e-12, atol=1e-15)
    with pytest.raises(ModelError, match=r"Piecewise\("):
        forced_response(ss, [(0.0, 1.0), (1.0, 0.0)])  # no times: samples need t


def test_bound_models_say_where_they_came_from():
    H = sdof()
    ss = H.state_space()
    assert ss.source is H
    assert H.source is None
    lm = BoundLinearModel(
        *(np.eye(1),) * 3, np.ones((1, 1)), *(np.zeros((1, 1)),) * 2, np.zeros(1), ("x",), ("F",)
    )
    with pytest.raises(ModelError, match="no symbolic source"):
        lm.state_space()


# ---- the chain: every numeric module is placed in the layers contract ----


def test_every_numeric_module_is_in_the_chain():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    contracts = config["tool"]["importlinter"]["contracts"]
    (chain,) = [c for c in contracts if c.get("containers") == ["eomgen.numeric"]]
    assert chain["type"] == "layers"
    placed = {m.strip() for layer in chain["layers"] for m in layer.split("|")}
    modules = {p.stem for p in (ROOT / "eomgen" / "numeric").glob("*.py")} - {"__init__"}
    modules |= {
        p.name for p in (ROOT / "eomgen" / "numeric").iterdir() if (p / "__init__.py").exists()
    }
    assert modules - placed == set(), "modules outside the numeric chain's layers contract"
    assert placed - modules == set(), "the contract names modules that do not exist"
    assert chain["layers"][0] == "interop"  # the adapters on top
    assert "roundoff" in chain["layers"][-1]  # the kernels at the bottom


def test_two_fits_of_one_record_are_equal():
    import eomgen as eg

    disk = eg.System(
        "disk",
        (eg.Inertia("J", at="theta"), eg.RotationalDamper("b", between=("theta", eg.GROUND))),
        coordinates=(eg.Coordinate("theta", "rotational", velocity="omega"),),
    )
    t = np.linspace(0, 2, 51)
    kw = {"fit": "b", "output": "omega", "x0": {"theta'": 100.0}, "values": {"J": 1e-3}}
    f1, f2 = (
        num.fit_response(disk, t, 100 * np.exp(-t / 0.5), initial={"b": 0.01}, **kw)
        for _ in range(2)
    )
    assert f1.value("b") == pytest.approx(1e-3 / 0.5, rel=1e-9)  # tau = J/b
    assert f1 == f2
    assert f1 != replace(f1, residuals=f1.residuals + 1.0)
