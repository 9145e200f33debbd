r"""TikZ renderer of a :class:`~eomgen.present.draw.scene.Scene`, for the LaTeX output.

The same glyphs and label positions as the SVG, as one ``tikzpicture``
scaled to fit the text width (at most 0.75 pt per drawing unit, like a
96-dpi screen); labels are set by TeX from the LaTeX of the same
expressions (``$k_{2} (x_{2} - x_{1})$``). It needs ``\usepackage{tikz}``
(Debian: ``texlive-pictures``), which the standalone LaTeX preamble loads.

Examples
--------
>>> from eomgen.present.draw.scene import Canvas, Line
>>> c = Canvas()
>>> c.glyph("spring", "k", [Line([(0, 0), (50, 0)])], [])
>>> tikz = to_tikz(c.freeze("schematic", "demo"))
>>> tikz.startswith(r"\begin{tikzpicture}") and r"\draw" in tikz
True
"""

from __future__ import annotations

from eomgen.present.draw.scene import Circle, Line, Scene

__all__ = ["to_tikz"]

WIDTH_PT = 420.0  # a little under the text width of the standalone document


def _color(name: str) -> str:
    if name.startswith("#") and len(name) == 7:
        r, g, b = (int(name[i : i + 2], 16) for i in (1, 3, 5))
        return f"{{rgb,255:red,{r};green,{g};blue,{b}}}"
    return name


def to_tikz(scene: Scene, *, width_pt: float = WIDTH_PT) -> str:
    r"""Return ``scene`` as a ``tikzpicture`` (y flipped, scaled to ``width_pt`` at most).

    Parameters
    ----------
    scene : Scene
        A schematic or a free-body diagram.
    width_pt : float
        The widest the picture may be, in TeX points.

    Returns
    -------
    str

    Examples
    --------
    >>> from eomgen.present.draw.scene import Canvas
    >>> "tikzpicture" in to_tikz(Canvas().freeze("fbd", "empty"))
    True
    """
    k = min(0.75, width_pt / max(scene.width, 1.0))

    def pt(x: float, y: float) -> str:
        return f"({x * k:.2f}pt,{-y * k:.2f}pt)"

    out = [r"\begin{tikzpicture}[line cap=round,line join=round]"]
    for g in scene.glyphs:
        for p in g.primitives:
            opts = [f"line width={max(p.width * k, 0.2):.2f}pt"]
            if p.color != "black":
                opts.append(f"draw={_color(p.color)}")
            if p.dash:
                opts.append("dashed")
            if isinstance(p, Circle):
                cmd = r"\filldraw" if p.fill != "none" else r"\draw"
                if p.fill != "none":
                    opts.append(f"fill={_color(p.fill)}")
                out.append(f"{cmd}[{','.join(opts)}] {pt(p.cx, p.cy)} circle ({p.r * k:.2f}pt);")
                continue
            assert isinstance(p, Line)
            path = " -- ".join(pt(x, y) for x, y in p.points)
            if p.closed:
                path += " -- cycle"
            cmd = r"\draw"
            if p.fill != "none":
                cmd = r"\filldraw"
                opts.append(f"fill={_color(p.fill)}")
            out.append(f"{cmd}[{','.join(opts)}] {path};")
    for lab in scene.labels:
        box = lab.box
        cx = (box[0][0] + box[1][0]) / 2
        size = lab.size * k * 0.95
        font = rf"\fontsize{{{size:.1f}}}{{{size * 1.2:.1f}}}\selectfont"
        out.append(
            rf"\node[anchor=base,inner sep=0pt,font={font}] at {pt(cx, lab.y)} {{{lab.latex}}};"
        )
    out.append(r"\end{tikzpicture}")
    return "\n".join(out)
