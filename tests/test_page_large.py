"""The report page of a large model: poles by the numeric layer, or one sentence beyond the budget.

The chain's poles are checked against scipy's eigenvalues of the companion
matrix [[0, I], [-M^-1 K, -M^-1 C]] built here from the chain's parameters
(sharing no code with eomgen); a budget of one flop shows that the chain
takes the path kernel (no dense eigenproblem) while a general network is
refused in one sentence.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import eomgen as eg
from eomgen.present.page import report_page

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from analyze_chain import chain_toml
from edge_inputs import network

N = 30
_POLE = re.compile(r"<tr><td>(-?[0-9.e+-]+)(?: ± ([0-9.e+-]+)j)?\s*<span")


def _companion_poles(n: int) -> np.ndarray:
    """eig of the chain's state matrix: element i joins x(i-1) (ground for i = 1) to x(i)."""
    m = np.array([1 + 0.1 * (i % 7) for i in range(1, n + 1)])
    k = np.array([1000 + 37 * (i % 11) for i in range(1, n + 1)], dtype=float)
    c = np.array([2 + 0.3 * (i % 5) for i in range(1, n + 1)])

    def tridiagonal(v: np.ndarray) -> np.ndarray:
        X = np.diag(v + np.append(v[1:], 0.0))
        X -= np.diag(v[1:], 1) + np.diag(v[1:], -1)
        return X

    A = np.block(
        [
            [np.zeros((n, n)), np.eye(n)],
            [-tridiagonal(k) / m[:, None], -tridiagonal(c) / m[:, None]],
        ]
    )
    return scipy.linalg.eigvals(A)


def _page_poles(page: str) -> np.ndarray:
    table = page.split("Poles of the system (eigenvalues", 1)[1].split("</table>", 1)[0]
    out = []
    for re_part, im_part in _POLE.findall(table):
        if im_part:
            out.append(complex(float(re_part), float(im_part)))
        else:
            out.append(complex(float(re_part)))
    return np.array(out)


def test_chain_page_poles_equal_scipy_eigenvalues_within_one_flop(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv("EOMGEN_DENSE_FLOPS", "1")  # the path kernel needs no dense eigenproblem
    page = report_page(eg.loads(chain_toml(N)))
    shown = _page_poles(page)
    expected = _companion_poles(N)
    upper = np.array(sorted((p for p in expected if p.imag > 0), key=lambda p: p.imag))
    assert len(shown) == len(upper) == N  # one row per conjugate pair
    shown = np.array(sorted(shown, key=lambda p: p.imag))
    # the page prints six significant digits
    assert np.allclose(shown.imag, upper.imag, rtol=1e-5)
    assert np.allclose(shown.real, upper.real, rtol=1e-4, atol=1e-8)


def test_network_beyond_the_budget_gives_one_sentence(monkeypatch: pytest.MonkeyPatch) -> None:
    system = _driven_network()
    assert len(system.coordinates) == 10  # 20 states: beyond the exact order, not a chain
    monkeypatch.setenv("EOMGEN_DENSE_FLOPS", "1000")
    page = report_page(system)
    assert "The poles of these 20 states are not computed here" in page
    assert "eomgen analyze --modes 20" in page
    assert "Poles of the system (eigenvalues" not in page
    monkeypatch.delenv("EOMGEN_DENSE_FLOPS")
    assert "Poles of the system (eigenvalues" in report_page(system)  # within the default budget


def _driven_network() -> eg.System:
    return eg.loads(
        network(30).replace(
            '[[elements]]\nkind = "mass"\nname = "m0"',
            '[[elements]]\nkind = "force"\nname = "F"\nat = "x0"\n\n'
            '[[elements]]\nkind = "mass"\nname = "m0"',
        )
    )


@pytest.mark.parametrize("answer", [eg.poles, eg.zeros])
def test_api_poles_and_zeros_check_the_dense_budget(
    monkeypatch: pytest.MonkeyPatch, answer: object
) -> None:
    system = _driven_network()
    bound = eg.bind(eg.linearize(eg.derive(system).eom), system)
    kwargs = {} if answer is eg.poles else {"output": "x0"}
    monkeypatch.setenv("EOMGEN_DENSE_FLOPS", "1000")
    with pytest.raises(
        eg.numeric.DenseBudgetError, match=r"has 20 states.*instead: .*lowest_modes"
    ):
        answer(bound, **kwargs)  # type: ignore[operator]
    monkeypatch.delenv("EOMGEN_DENSE_FLOPS")
    found = answer(bound, **kwargs)  # type: ignore[operator]
    assert len(found) == 20 if answer is eg.poles else len(found) < 20  # in the default budget


def test_tf_of_a_large_chain_is_refused_in_one_line(tmp_path: Path) -> None:
    import os
    import subprocess

    path = tmp_path / "chain60.toml"
    path.write_text(chain_toml(60))
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}
    done = subprocess.run(
        [sys.executable, "-m", "eomgen", "tf", str(path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
        check=False,
    )
    assert done.returncode == 2
    assert done.stdout == ""
    err = done.stderr.strip()
    assert "\n" not in err
    assert "Traceback" not in err
    assert "'chain60' has 60 coordinates" in err
    assert "not formed beyond 8" in err
    assert "eomgen analyze" in err
    assert "eomgen bode --at" in err


def test_bode_at_with_plot_is_refused_in_one_line(tmp_path: Path) -> None:
    import os
    import subprocess

    path, plot = tmp_path / "chain3.toml", tmp_path / "b.png"
    path.write_text(chain_toml(3))
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}
    done = subprocess.run(
        [sys.executable, "-m", "eomgen", "bode", str(path), "--at", "1,10", "--plot", str(plot)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
        check=False,
    )
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1
    assert "--plot" in done.stderr
    assert "--at" in done.stderr
    assert not plot.exists()
