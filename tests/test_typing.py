"""The type check CI runs: mypy strict on the strict packages, a baseline elsewhere that only shrinks."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _script():
    spec = importlib.util.spec_from_file_location(
        "mypy_baseline", ROOT / ".ci" / "mypy_baseline.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look the module up while building the class
    spec.loader.exec_module(module)
    return module


mb = _script()

OUTPUT = textwrap.dedent(
    """\
    eomgen/numeric/bind.py:12: error: Missing type arguments for generic type "dict"  [type-arg]
    eomgen/numeric/bind.py:40:5: error: Function is missing a type annotation  [no-untyped-def]
    eomgen/numeric/bind.py:41: note: Use "-> None" if function does not return a value
    eomgen/present/__init__.py:3: error: Name "x" is not defined  [name-defined]
    Found 3 errors in 2 files (checked 103 source files)
    """
)


def test_errors_are_counted_per_module_notes_are_not():
    assert mb.count_errors(OUTPUT) == {"eomgen.numeric.bind": 2, "eomgen.present": 1}


def test_a_count_that_disagrees_with_mypys_summary_is_refused():
    with pytest.raises(RuntimeError, match="summary says 4"):
        mb.count_errors(OUTPUT.replace("Found 3 errors", "Found 4 errors"))


def _baseline(**errors: int) -> object:
    return mb.Baseline(("eomgen.model", "eomgen.linear"), errors, ("eomgen",))


def test_the_baseline_holds_exactly():
    counts = {"eomgen.numeric.bind": 2, "eomgen.present": 1}
    assert mb.problems(counts, _baseline(**{"eomgen.numeric.bind": 2, "eomgen.present": 1})) == []


@pytest.mark.parametrize(
    ("counts", "errors", "expected"),
    [
        # any error in a strict package, or in a strict module, fails
        (
            {"eomgen.model.system": 1},
            {},
            "eomgen.model.system: 1 type error(s) in a strict package",
        ),
        ({"eomgen.linear": 1}, {}, "eomgen.linear: 1 type error(s) in a strict package"),
        ({"eomgen": 2}, {}, "eomgen: 2 type error(s) in a strict package"),
        # growth fails, in a listed module or a new one
        ({"eomgen.numeric.bind": 3}, {"eomgen.numeric.bind": 2}, "the baseline allows 2"),
        ({"eomgen.numeric.new": 1}, {}, "the baseline allows 0"),
        # shrinking fails too, until the record is lowered (no slack to let errors back in)
        ({"eomgen.numeric.bind": 1}, {"eomgen.numeric.bind": 2}, "lower it with"),
        ({}, {"eomgen.numeric.bind": 2}, "lower it with"),
        # a strict package keeps no entry
        ({}, {"eomgen.model.units": 0}, "is strict but has a baseline entry"),
    ],
)
def test_what_fails_the_check(counts, errors, expected):
    found = mb.problems(counts, _baseline(**errors))
    assert len(found) == 1
    assert expected in found[0]


def test_a_module_named_like_a_strict_package_is_not_in_it():
    baseline = _baseline(**{"eomgen.modeling": 1})
    assert mb.problems({"eomgen.modeling": 1}, baseline) == []


def test_the_checked_in_baseline_lists_real_modules_outside_the_strict_packages():
    baseline = mb.read_baseline()
    assert {"eomgen.model", "eomgen.kinematics", "eomgen.derivation", "eomgen.linear"} <= set(
        baseline.strict
    )
    for module, n in baseline.errors.items():
        assert n > 0, module
        assert not baseline.is_strict(module), module
        path = ROOT.joinpath(*module.split("."))
        assert path.with_suffix(".py").is_file() or (path / "__init__.py").is_file(), module


@pytest.mark.slow  # a cold mypy run: about 4 s
def test_a_type_error_in_a_strict_package_fails_the_check(tmp_path):
    # The project's own configuration, run on a package laid out like eomgen: an unannotated
    # function and a wrong assignment in eomgen.model fail the check. (mypy is in the test
    # extra: without it this fails, it does not skip.)
    pkg = tmp_path / "eomgen"
    (pkg / "model").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "model" / "__init__.py").write_text("")
    (pkg / "model" / "bad.py").write_text('def twice(x):\n    return 2 * x\n\n\nn: int = "one"\n')
    (pkg / "model" / "good.py").write_text("def twice(x: int) -> int:\n    return 2 * x\n")
    out = mb.run_mypy(["eomgen", "--cache-dir", str(tmp_path / "cache")], cwd=tmp_path)
    counts = mb.count_errors(out)
    assert counts == {"eomgen.model.bad": 2}, out
    policy = mb.read_baseline()  # the checked-in strict packages; no module baselined
    found = mb.problems(counts, mb.Baseline(policy.strict, {}, policy.strict_modules))
    assert found == ["eomgen.model.bad: 2 type error(s) in a strict package (none allowed)"]


def test_every_step_and_contribution_kind_in_the_code_is_declared():
    # mypy checks the strict packages; this also covers the baselined ones (numeric builds
    # observation and identification steps), by reading every Step(...) call in the package.
    import ast
    from typing import get_args

    from eomgen.derivation import StepKind
    from eomgen.derivation.contributions import ContributionKind

    declared = {"Step": set(get_args(StepKind)), "Contribution": set(get_args(ContributionKind))}
    position = {"Step": 3, "Contribution": 1}
    seen: dict[str, set[str]] = {"Step": set(), "Contribution": set()}
    for path in (ROOT / "eomgen").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.Call):
                continue
            name = getattr(node.func, "id", getattr(node.func, "attr", None))
            if name not in declared:
                continue
            values = [k.value for k in node.keywords if k.arg == "kind"]
            if len(node.args) > position[name]:
                values.append(node.args[position[name]])
            for v in values:
                assert isinstance(v, ast.Constant), f"{path}: a computed kind {ast.unparse(v)}"
                assert v.value in declared[name], f"{path}: {name} kind {v.value!r}"
                seen[name].add(v.value)
    assert seen["Step"] == declared["Step"] - {""}  # every declared kind is used
    assert seen["Contribution"] == declared["Contribution"]


@pytest.mark.slow  # mypy over the public API (warm cache: about 1 s; cold: a minute)
def test_the_public_numeric_api_is_typed():
    # tests/data/typing/numeric_api.py asserts what a type checker sees of bind, poles,
    # dc_gain, the figures, the responses and simulate (bind of a TransferFunction is a
    # BoundTransferFunction, natural_frequency of a bound model a float, of a symbolic one
    # an Expr); mypy checks every assert_type, and running the script checks each is the
    # value's real class.
    snippet = ROOT / "tests" / "data" / "typing" / "numeric_api.py"
    out = mb.run_mypy(["--follow-imports=silent", str(snippet)])
    assert "Success: no issues found" in out, out
    env = {**os.environ, "PYTHONPATH": str(ROOT)}  # this checkout's eomgen, not an installed one
    done = subprocess.run(
        [sys.executable, str(snippet)], env=env, capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr


@pytest.mark.slow  # mypy over the model layer (warm cache: about 1 s; cold: half a minute)
def test_elements_accept_numbers_names_and_expressions(tmp_path):
    # tests/data/typing/elements_api.py builds every element kind from numbers, parameter
    # names and sympy expressions (eg.Spring("k", k=100, ...)) and asserts each field reads
    # as a sympy expression; mypy must pass it and running it must too. A value of another
    # type (a list) is still a type error.
    snippet = ROOT / "tests" / "data" / "typing" / "elements_api.py"
    out = mb.run_mypy(["--follow-imports=silent", str(snippet)])
    assert "Success: no issues found" in out, out
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run(
        [sys.executable, str(snippet)], env=env, capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    bad = tmp_path / "bad_element.py"
    bad.write_text('import eomgen as eg\n\neg.Spring("k", k=[100], between=("x", "ground"))\n')
    out = mb.run_mypy(["--follow-imports=silent", str(bad)])
    assert 'Argument "k" to "Spring" has incompatible type "list[int]"' in out, out
