"""Drawings: every system file draws without overlaps, with every name; FBD labels are the Newton terms.

The SVG is read back with ElementTree (as a reader of the file would): glyph
groups carry ``data-name`` (and, for FBD arrows, ``data-term``/``data-sense``),
labels are ``<text>`` elements whose visible text is the concatenation of
their ``<tspan>`` children. Expected names are written here from the system
files' names with an independent rule (``_`` and digits become subscripts,
Greek names their letters); force terms are parsed back with sympy's parser
and compared with the Newton derivation's force list, body by body.
"""

from __future__ import annotations

import collections
import importlib.util
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from sympy.parsing.sympy_parser import parse_expr

import eomgen as eg
from eomgen.cli import main
from eomgen.errors import EomgenError, ModelError
from eomgen.present import report, to_latex, to_markdown
from eomgen.present.draw import draw, fbd_svgs, schematic_svg
from eomgen.present.draw.scene import overlaps

ROOT = Path(__file__).resolve().parents[2]
SYSTEMS = sorted((ROOT / "systems").glob("*.toml"))
NS = {"s": "http://www.w3.org/2000/svg"}
GREEK = {
    "theta": "θ",
    "phi": "φ",
    "tau": "τ",
    "beta": "β",
    "omega": "ω",
    "Omega": "Ω",
    "alpha": "α",
}


def visible(name: str) -> str:
    """What a reader sees of a symbol name: theta1 -> θ1, F_mesh -> Fmesh, x_p -> xp."""
    head, _, tail = name.partition("_")
    base = head.rstrip("0123456789")
    digits = head[len(base) :]
    return GREEK.get(base, base) + digits + tail.replace("_", ",")


def read(svg: str):
    root = ET.fromstring(svg)
    glyphs = [
        g for g in root.iter("{http://www.w3.org/2000/svg}g") if "glyph" in g.get("class", "")
    ]
    texts = []
    for t in root.iter("{http://www.w3.org/2000/svg}text"):
        text = "".join(t.itertext()).replace("\u00a0", " ")
        texts.append((t.get("class", ""), t.get("data-ref", ""), text))
    return glyphs, texts


@pytest.fixture(scope="module")
def derivations():
    return {p.stem: eg.derive(eg.load(p), method=eg.newton) for p in SYSTEMS}


@pytest.mark.parametrize("path", SYSTEMS, ids=[p.stem for p in SYSTEMS])
def test_schematic_draws_every_name_without_overlaps(path):
    system = eg.load(path)
    pic = draw(system)
    assert overlaps(pic.scene) == []
    glyphs, texts = read(pic.svg())
    shown = [text for _, _, text in texts]
    for e in system.elements:
        want = visible(e.name)
        assert any(t in (want, want + "(t)") or t.startswith(want + ":") for t in shown), (
            e.name,
            shown,
        )
    for n in system.node_names:
        assert visible(n) in shown, (n, shown)
    if system.gravity is not None:
        assert any(g.get("class") == "glyph gravity" for g in glyphs)
    # fits a page: no wider than a portrait page at 96 dpi with margins, or it is scaled in TikZ
    assert pic.scene.width < 1400


def _symbols_by_name(expr: sp.Basic) -> sp.Basic:
    """Replace symbols by plain ones of the same name (the parser makes plain symbols)."""
    return expr.xreplace({s_: sp.Symbol(s_.name) for s_ in expr.free_symbols})


@pytest.mark.parametrize("path", SYSTEMS, ids=[p.stem for p in SYSTEMS])
def test_fbd_labels_are_the_newton_terms(path, derivations):
    d = derivations[path.stem]
    svgs = fbd_svgs(d)
    steps = [st for st in d.steps if st.kind == "fbd"]
    assert list(svgs) == [st.body for st in steps]
    t = sp.Symbol("t")
    for st in steps:
        names = {"t": t}
        for f in st.forces:
            names.update({s_.name: sp.Symbol(s_.name) for s_ in f.value.free_symbols})
        glyphs, texts = read(svgs[st.body])
        arrows = [g for g in glyphs if g.get("data-term")]
        drawn = collections.Counter()
        for g in arrows:
            term = parse_expr(g.get("data-term"), local_dict=names)
            drawn[sp.srepr(sp.expand(int(g.get("data-sense")) * term))] += 1
        want = collections.Counter(
            sp.srepr(sp.expand(_symbols_by_name(f.value))) for f in st.forces
        )
        assert drawn == want, (st.body, drawn, want)
        # every arrow is labelled, and its positive direction is drawn with its name
        assert len([c for c, _, _ in texts if "term" in c]) == len(st.forces)
        assert any("coordinate" in c and text == visible(st.body) for c, _, text in texts)
        assert overlaps(draw(d, body=st.body).scene) == []


def test_fbd_label_text_reads_like_the_equation(derivations):
    """The visible labels, written out by hand from the textbook equations."""
    _, texts = read(fbd_svgs(derivations["4.18_two_mass"])["x1"])
    terms = sorted(text for c, _, text in texts if "term" in c)
    assert terms == sorted(["k1 x1", "b1 ẋ1", "k2 (x2 − x1)", "b2 (ẋ2 − ẋ1)", "F"])
    _, texts = read(fbd_svgs(derivations["4.4_hoist"])["X"])
    assert sorted(text for c, _, text in texts if "term" in c) == ["M g sin β", "Tcable"]
    _, texts = read(fbd_svgs(derivations["4.4_hoist"])["phi"])
    assert sorted(text for c, _, text in texts if "term" in c) == [
        "Fmesh R",
        "Tdrum1 r1",
        "Tdrum2 r2",
    ]


def test_internal_force_on_both_bodies_in_opposite_senses(derivations):
    svgs = fbd_svgs(derivations["4.4_hoist"])
    senses = {}
    for body in ("theta", "phi"):
        glyphs, _ = read(svgs[body])
        senses[body] = {
            g.get("data-name"): int(g.get("data-sense")) for g in glyphs if g.get("data-term")
        }
    # the tooth force turns the pinion against theta and the gear along phi (textbook: F r, F R)
    assert senses["theta"]["mesh"] == -1
    assert senses["phi"]["mesh"] == 1


def test_drawing_api(tmp_path):
    s = eg.load(ROOT / "systems" / "4.18_two_mass.toml")
    pic = eg.draw(s)
    assert pic._repr_svg_().startswith("<?xml")
    pic.save(tmp_path / "s.svg")
    assert (tmp_path / "s.svg").read_text(encoding="utf-8").startswith("<?xml")
    pytest.importorskip("cairosvg")
    pic.save(tmp_path / "s.png")
    assert (tmp_path / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pic.save(tmp_path / "s.pdf")
    assert (tmp_path / "s.pdf").read_bytes()[:5] == b"%PDF-"
    with pytest.raises(EomgenError, match=r"\.gif"):
        pic.save(tmp_path / "s.gif")
    with pytest.raises(ModelError, match="no free-body diagrams"):
        eg.draw(eg.derive(s, method=eg.lagrange), body="x1")
    with pytest.raises(ModelError, match="bodies: x1, x2"):
        eg.draw(eg.derive(s, method=eg.newton), body="y")
    both = eg.draw(eg.derive(s, method=eg.newton))
    assert both.svg().count("label caption") == 2
    assert "<svg" in schematic_svg(s)


def test_documents_embed_the_drawings():
    s = eg.load(ROOT / "systems" / "4.16_lever.toml")
    r = report(s, methods=[eg.newton])
    tex = to_latex(r, standalone=True)
    assert tex.count(r"\begin{tikzpicture}") == 1 + 2  # the schematic, then x and y
    assert r"\usepackage{tikz}" in tex
    assert r"\begin{tikzpicture}" not in to_latex(r)  # a fragment stays TikZ-free
    md = to_markdown(r)
    assert md.count("](data:image/svg+xml;base64,") == 3


def test_cli_draw(tmp_path, capsys):
    f = str(ROOT / "systems" / "4.4_hoist.toml")
    assert main(["draw", f]) == 0
    assert "<svg" in capsys.readouterr().out
    assert main(["draw", f, "--fbd", "X", "-o", str(tmp_path / "x.svg")]) == 0
    assert 'data-body="X"' in (tmp_path / "x.svg").read_text(encoding="utf-8")
    pytest.importorskip("cairosvg")
    assert main(["draw", f, "--all", "-o", str(tmp_path / "all.png")]) == 0
    assert (tmp_path / "all.png").read_bytes()[:4] == b"\x89PNG"
    assert main(["draw", f, "--fbd", "nope"]) == 2
    assert "no body 'nope'" in capsys.readouterr().err
    assert main(["draw", f, "-o", str(tmp_path / "x.gif")]) == 2


def test_cli_draw_svg_imports_no_matplotlib(tmp_path):
    code = (
        "import sys; from eomgen.cli import main; "
        f"main(['draw', {str(ROOT / 'systems' / '4.4_hoist.toml')!r}, '-o', {str(tmp_path / 'a.svg')!r}]); "
        "print(sorted(m for m in sys.modules if m == 'matplotlib' or m.startswith('matplotlib.')))"
    )
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True, cwd=ROOT
    )
    assert out.stdout.strip() == "[]"


def _networks():
    spec = importlib.util.spec_from_file_location(
        "_eomgen_props", ROOT / "tests" / "derive" / "test_properties.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules["_eomgen_props"] = module
    spec.loader.exec_module(module)
    return module.networks


@settings(
    max_examples=12,
    deadline=None,
    database=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(_networks()(max_bodies=4))
def test_random_networks_draw(net):
    system = net.system()
    pic = draw(system)
    assert overlaps(pic.scene) == []
    _, texts = read(pic.svg())
    shown = [text.replace(",", "") for _, _, text in texts]
    for e in system.elements:
        want = visible(e.name).replace(",", "")
        assert any(t in (want, want + "(t)") or t.startswith(want + ":") for t in shown), (
            e.name,
            shown,
        )
    d = eg.derive(system, method=eg.newton)
    for st in (s_ for s_ in d.steps if s_.kind == "fbd"):
        assert overlaps(draw(d, body=st.body).scene) == []
