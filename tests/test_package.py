"""The package surface: the lazy public API, light imports, the layer contract."""

from __future__ import annotations

import shutil
import subprocess
import sys

import eomgen


def test_every_public_name_resolves():
    for name in eomgen.__all__:
        assert getattr(eomgen, name) is not None, name


def test_public_functions_are_functions_not_modules():
    # a subpackage named like a function would shadow it once imported
    import types

    import eomgen.derivation
    import eomgen.linear

    for name in ("derive", "linearize", "transfer", "state_space", "reduce", "load"):
        assert not isinstance(getattr(eomgen, name), types.ModuleType), name


def test_import_is_light():
    code = (
        "import sys, eomgen; heavy = [m for m in ('sympy', 'matplotlib', 'control', 'pint', "
        "'scipy', 'scipy.optimize') if m in sys.modules]; print(','.join(heavy))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_help_does_not_import_plotting_or_units():
    code = (
        "import sys\n"
        "from eomgen.cli import main\n"
        "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
        "heavy = [m for m in ('matplotlib', 'control', 'pint', 'scipy.optimize') if m in sys.modules]\n"
        "print('HEAVY:' + ','.join(heavy), file=sys.stderr)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "usage" in out.stdout
    assert out.stderr.strip().splitlines()[-1] == "HEAVY:"


def test_layers_contract():
    # import-linter is a test dependency: a missing tool fails here, it is never skipped.
    assert shutil.which("lint-imports") is not None, (
        "install the test extra: pip install -e .[test]"
    )
    out = subprocess.run(["lint-imports"], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stdout + out.stderr


def _type_checking_imports(package=eomgen) -> dict[str, str]:
    """Name -> module of the imports under ``if TYPE_CHECKING:`` in a package's __init__.py.

    Each is ``from m import name as name``: an explicit re-export, the only form
    ``mypy --strict`` reads as public (``__all__`` is built at run time).
    """
    import ast
    from pathlib import Path

    tree = ast.parse(Path(package.__file__).read_text(encoding="utf-8"))
    block = next(
        n
        for n in tree.body
        if isinstance(n, ast.If) and isinstance(n.test, ast.Name) and n.test.id == "TYPE_CHECKING"
    )
    found: dict[str, str] = {}
    for node in block.body:
        assert isinstance(node, ast.ImportFrom), ast.dump(node)
        for alias in node.names:
            assert alias.asname == alias.name, f"{alias.name}: import it `as {alias.name}`"
            assert alias.name not in found, f"{alias.name} imported twice"
            found[alias.name] = node.module or ""
    return found


def test_type_checkers_see_the_numeric_registry():
    # eomgen.numeric's lazy names: each imported for type checkers too (the three functions
    # named like their modules are imported for real, at the top)
    import importlib

    import eomgen.numeric as num

    seen = _type_checking_imports(num)
    eager = {"bind", "simulate", "observe"}
    assert sorted([*seen, *eager]) == sorted(num._EXPORTS) == num.__all__
    for name, module in seen.items():
        assert module == num._EXPORTS[name], name
        assert getattr(importlib.import_module(module), name) is getattr(num, name), name


def test_type_checkers_see_the_lazy_registry():
    # One list of public names: the lazy registry (_EXPORTS), __all__ and what type checkers
    # and IDEs read (the `if TYPE_CHECKING:` imports) agree, and name the same objects.
    import importlib

    seen = _type_checking_imports()
    assert sorted(seen) == sorted(eomgen._EXPORTS) == eomgen.__all__
    for name, module in seen.items():
        assert getattr(importlib.import_module(module), name) is getattr(eomgen, name), name
