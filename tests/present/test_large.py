"""Large models are rendered in proportion to their nonzeros (docs/cli.md, "Large models").

The expected entries are written here from the chain's structure (a spring
k_i between x_{i-1} and x_i), not taken from eomgen; sympy's own printers and
orderings are the reference for the fast paths of the presentation layer.
"""

from __future__ import annotations

import json
import random
import re
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from sympy.matrices.repmatrix import RepMatrix
from sympy.physics.vector.printing import VectorLatexPrinter

import eomgen as eg
from eomgen.cli import main
from eomgen.notation import _LatexPrinter, t
from eomgen.notation import latex as print_latex
from eomgen.present import report, to_json, to_latex, to_markdown, to_text
from eomgen.present.blocks import Document, Equations, Figure, Paragraph, Row, ordered_terms
from eomgen.present.forms import matrix_blocks
from eomgen.present.latex import DISPLAY_LINES, align_displays

# `document` as report.py registered its types on it: a doctest run of document.py under
# --import-mode=importlib can leave a second copy of that module in sys.modules
from eomgen.present.report import MAX_DRAWN, document

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from analyze_chain import chain_toml
from common import chain as _chain


def _chain_K(n: int) -> dict[tuple[int, int], sp.Expr]:
    """The stiffness matrix's nonzeros, 1-based, from the springs' placement."""
    k = sp.symbols(f"k1:{n + 2}", positive=True)
    out: dict[tuple[int, int], sp.Expr] = {}
    for i in range(1, n + 1):
        out[i, i] = k[i - 1] + (k[i] if i < n else 0)
        if i < n:
            out[i, i + 1] = out[i + 1, i] = -k[i]
    return out


@pytest.fixture(scope="module")
def chain300() -> eg.LinearModel:
    return eg.linearize(eg.derive(_chain(300), method=eg.newton).eom)


def _k_block(doc) -> Equations:
    blocks = list(doc.blocks)
    for i, b in enumerate(blocks):
        if not (isinstance(b, Paragraph) and "nonzero entries of" in b.content[0].text):
            continue
        if str(b.content[1].expr) == "K":  # the matrix's name, set in math
            return blocks[i + 1]
    raise AssertionError("no K entries")


def test_chain300_shows_the_nonzeros_of_K_and_no_others(chain300):
    n = 300
    expected = _chain_K(n)
    rows = _k_block(document(chain300)).rows
    assert len(rows) == len(expected) == 3 * n - 2  # proportional to the nonzeros
    by_name = {}
    for row in rows:
        i, j = (int(x) for x in row.lhs.indices)
        by_name[i, j] = row.rhs
    k = {s.name: s for s in chain300.K.free_symbols}
    for (i, j), value in expected.items():
        want = value.subs({s: k[s.name] for s in value.free_symbols})
        assert sp.simplify(by_name[i, j] - want) == 0, (i, j)


def test_chain300_renders_without_reading_every_entry(chain300, monkeypatch):
    reads = [0]
    getitem = RepMatrix.__getitem__

    def counted(self, key):
        reads[0] += 1
        return getitem(self, key)

    monkeypatch.setattr(RepMatrix, "__getitem__", counted)
    tex = to_latex(chain300)
    txt = to_text(chain300)
    monkeypatch.undo()
    # 300 coordinates: M, C, K are 300 x 300 (90000 entries each); none is read one by one
    assert reads[0] < 50
    assert len(re.findall(r"^\{\\mathbf\{K\}\}_\{", tex, flags=re.M)) == 3 * 300 - 2
    assert len(re.findall(r"^ *K\[\d+, \d+\] = ", txt, flags=re.M)) == 3 * 300 - 2
    assert r"{\mathbf{K}}_{300,300} &= k_{300}" in tex
    # no display longer than TeX comfortably holds, and no bmatrix of more than 10 columns
    for env in re.findall(r"\\begin\{align\*\}(.*?)\\end\{align\*\}", tex, flags=re.S):
        assert env.count("\\\\") < DISPLAY_LINES
    for m in re.findall(r"\\begin\{bmatrix\}(.*?)\\end\{bmatrix\}", tex, flags=re.S):
        assert max(row.count("&") for row in m.split("\\\\")) < 10


def test_dense_and_sparse_matrices_render_alike():
    a, b, c = sp.symbols("a b c")
    small = sp.Matrix([[a, 0, 0], [0, b, c]])
    big = sp.zeros(20, 20)
    big[0, 0], big[3, 17], big[19, 2] = a, -b, c / 2
    for X in (small, big):
        dense = matrix_blocks([("K", X)])
        sparse = matrix_blocks([("K", sp.ImmutableSparseMatrix(X))])
        for render in (to_latex, to_text, to_markdown):
            d = Document("x", tuple(dense))
            s = Document("x", tuple(sparse))
            assert render(d) == render(s)
    rows = matrix_blocks([("K", sp.ImmutableSparseMatrix(big))])[-1].rows
    assert [(r.lhs.indices, r.rhs) for r in rows] == [((1, 1), a), ((4, 18), -b), ((20, 3), c / 2)]


def test_json_of_a_large_matrix_lists_its_nonzeros(chain300):
    out = json.loads(json.dumps(to_json(chain300)))
    K = out["K"]
    assert K["shape"] == [300, 300]
    got = {(e["row"] + 1, e["column"] + 1): e["text"] for e in K["nonzeros"]}
    assert set(got) == set(_chain_K(300))
    assert got[1, 2] == "-k2"
    assert got[300, 300] == "k300"
    small = to_json(eg.linearize(eg.derive(_chain(2)).eom))["K"]
    assert [[e["text"] for e in row] for row in small] == [["k1 + k2", "-k2"], ["-k2", "k2"]]


def test_ordered_terms_is_sympys_order():
    rng = random.Random(7)
    xs = [sp.Function(f"x{i}")(t) for i in range(50)]
    ps = list(sp.symbols("k0:50 m0:50"))
    A, B = sp.symbols("A B", commutative=False)
    pool = xs + ps + [x.diff(t) for x in xs[:10]] + [sp.sqrt(2), sp.pi, sp.I]
    for trial in range(6):
        terms = []
        for _ in range(rng.randint(257, 300)):
            f = sp.Rational(rng.choice([-3, -1, 1, 2, 5]), rng.randint(1, 3))
            for _ in range(rng.randint(0, 3)):
                f *= rng.choice(pool) ** rng.choice([1, 1, 2, -1, sp.Rational(1, 2)])
            if trial % 4 == 0 and rng.random() < 0.2:
                f *= rng.choice([A, B, A * B])
            terms.append(f)
        e = sp.Add(*terms)
        assert ordered_terms(e) == e.as_ordered_terms()


def test_dotted_derivatives_print_as_sympy_physics_prints_them():
    for name in ("x", "x1", "theta", "x_1", "theta_drum1", "omega_n"):
        f = sp.Function(name)(t)
        for n in range(1, 6):
            d = f.diff(t, n)
            assert print_latex(d) == VectorLatexPrinter._print_Derivative(_LatexPrinter({}), d)


def test_long_equation_blocks_split_into_displays():
    x = sp.symbols("x1:451")
    rows = [Row(x[i], x[i] ** 2) for i in range(450)]
    rows.insert(1, Row(None, 2 * x[0]))  # a chain: stays with its row
    displays = align_displays(rows)
    assert [len(d) for d in displays] == [200, 200, 51]
    assert displays[0][1] == "&= 2 x_{1}"
    tex = to_latex(Document("x", (Equations(tuple(rows)),)))
    assert tex.count(r"\begin{align*}") == 3


def test_drawings_stop_beyond_the_limit():
    small = document(report(_chain(2)))
    assert sum(isinstance(b, Figure) for b in small.blocks) == 3  # schematic and 2 FBDs
    big = document(report(_chain(MAX_DRAWN + 1)))
    assert not any(isinstance(b, Figure) for b in big.blocks)
    text = to_text(big)
    assert f"The system has {MAX_DRAWN + 1} coordinates: beyond {MAX_DRAWN}" in text
    assert "x1, x2, x3, ..., x13]^T" in text  # the state vector, elided
    assert text.count("Free-body diagram of ") == MAX_DRAWN + 1  # every step is still written


def _chain_zeros(n: int, path: Path) -> np.ndarray:
    """Zeros of x_n/F for the file's chain: the poles of masses 1..n-1 with x_n held."""
    text = path.read_text()
    val = {
        name: float(v.split()[0]) for name, v in re.findall(r'^([mkc]\d+) = "([^"]+)"', text, re.M)
    }
    m = np.array([val[f"m{i}"] for i in range(1, n)])
    k = np.array([val[f"k{i}"] for i in range(1, n + 1)])
    c = np.array([val[f"c{i}"] for i in range(1, n + 1)])

    def mat(e: np.ndarray) -> np.ndarray:  # x_n fixed: its spring and damper go to ground
        out = np.zeros((n - 1, n - 1))
        for i in range(n - 1):
            out[i, i] = e[i] + e[i + 1]
            if i + 1 < n - 1:
                out[i, i + 1] = out[i + 1, i] = -e[i + 1]
        return out

    Minv = np.diag(1 / m)
    A = np.block([[np.zeros((n - 1, n - 1)), np.eye(n - 1)], [-Minv @ mat(k), -Minv @ mat(c)]])
    return np.linalg.eigvals(A)


def test_analyze_lists_many_zeros_one_per_row(tmp_path, capsys):
    n = 5
    path = tmp_path / "chain5.toml"
    path.write_text(chain_toml(n))
    assert main(["analyze", str(path)]) == 0
    out = capsys.readouterr().out
    # no table line padded to the length of all the zeros
    assert max(len(x) for x in out.splitlines() if x.startswith("  ")) < 120
    want = _chain_zeros(n, path)
    assert f"{len(want)}, listed below" in out
    table = out.split(f"Zeros of x{n}/F")[1].split("\n\n")[0].splitlines()[2:]
    upper = sorted((z for z in want if z.imag >= 0), key=lambda z: (-z.real, z.imag))
    assert len(table) == len(upper)
    for line, z in zip(table, upper, strict=True):
        re_part, _, im_part = line.strip().partition(" ± ")
        assert float(re_part) == pytest.approx(z.real, rel=1e-5)
        assert float(im_part.rstrip("j")) == pytest.approx(z.imag, rel=1e-5)
