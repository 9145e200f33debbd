r"""Drawings from the model: the schematic and every free-body diagram.

One drawing model (:mod:`~eomgen.present.draw.scene`: placed glyphs and
labels), two renderers: SVG (:mod:`~eomgen.present.draw.svg`, with drawsvg;
no TeX, no network) and TikZ (:mod:`~eomgen.present.draw.tikz`, for the
LaTeX output). The schematic reads the :class:`~eomgen.model.System`; a
free-body diagram reads a Newton :class:`~eomgen.derivation.Derivation`'s
step for that body (its arrows and labels are the step's force terms).
Nothing here computes physics.

Examples
--------
>>> import eomgen as eg
>>> car = eg.load("systems/4.9_car_suspension.toml")
>>> pic = draw(car)
>>> pic.svg().count('class="glyph spring"')
1
>>> fbd = draw(eg.derive(car, method=eg.newton), body="z")
>>> sorted(g.name for g in fbd.scene.glyphs if g.kind == "force")
['F', 'c', 'k']
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from eomgen.derivation import Derivation
from eomgen.errors import EomgenError, ModelError
from eomgen.model import System
from eomgen.present.draw.fbd import fbd_steps, free_body
from eomgen.present.draw.scene import Scene, _move_glyph, _move_label
from eomgen.present.draw.schematic import layout
from eomgen.present.draw.svg import to_svg
from eomgen.present.draw.tikz import to_tikz

__all__ = ["Drawing", "draw", "fbd_svgs", "schematic_svg"]

#: Widest a figure of several free-body diagrams gets before it wraps (drawing units).
ROW_WIDTH = 900.0


@dataclass(frozen=True, slots=True)
class Drawing:
    """A drawing (schematic or free-body diagrams) that renders as SVG, TikZ, PNG or PDF.

    Jupyter shows it through :meth:`_repr_svg_`.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.System("s", (eg.Mass("m", at="x"), eg.Spring("k", between=("x", eg.GROUND))))
    >>> draw(s).svg().startswith("<?xml")
    True
    """

    scene: Scene

    def svg(self) -> str:
        """Return the SVG document."""
        return to_svg(self.scene)

    def tikz(self, *, width_pt: float = 420.0) -> str:
        r"""Return the ``tikzpicture`` (needs ``\usepackage{tikz}``)."""
        return to_tikz(self.scene, width_pt=width_pt)

    def _repr_svg_(self) -> str:
        return self.svg()

    def save(self, path: str | os.PathLike[str], *, scale: float = 1.0) -> None:
        """Write the drawing to ``path``: ``.svg``, ``.png`` or ``.pdf`` (by its suffix).

        PNG and PDF are converted from the SVG by cairosvg (``pip install
        eomgen[draw]``), imported only here.

        Raises
        ------
        EomgenError
            An unknown suffix, or cairosvg is not installed for PNG/PDF.
        """
        path = os.fspath(path)
        data = self.to_bytes(os.path.splitext(path)[1].lower().lstrip("."), scale=scale)
        with open(path, "wb") as f:
            f.write(data)

    def to_bytes(self, fmt: str, *, scale: float = 1.0) -> bytes:
        """Return the drawing as ``svg``, ``png`` or ``pdf`` bytes."""
        if fmt == "svg":
            return self.svg().encode("utf-8")
        if fmt not in ("png", "pdf"):
            msg = f"cannot save a drawing as '.{fmt}': use .svg, .png or .pdf"
            raise EomgenError(msg)
        try:
            import cairosvg
        except (ImportError, OSError) as err:
            msg = f"saving a drawing as .{fmt} needs cairosvg and the cairo library (pip install 'eomgen[draw]'): {err}"
            raise EomgenError(msg) from None
        convert = cairosvg.svg2png if fmt == "png" else cairosvg.svg2pdf
        return bytes(convert(bytestring=self.svg().encode("utf-8"), scale=scale))


def _combine(scenes: list[Scene], title: str) -> Scene:
    glyphs, labels = [], []
    x = y = row_h = 0.0
    width = 0.0
    for sc in scenes:
        if x > 0 and x + sc.width > ROW_WIDTH:
            x, y = 0.0, y + row_h + 10
            row_h = 0.0
        glyphs += [_move_glyph(g, x, y) for g in sc.glyphs]
        labels += [_move_label(lab, x, y) for lab in sc.labels]
        x += sc.width + 10
        width = max(width, x)
        row_h = max(row_h, sc.height)
    return Scene("fbd", title, width, y + row_h, tuple(glyphs), tuple(labels), "")


def draw(obj: System | Derivation, body: str | None = None) -> Drawing:
    """Draw a system's schematic, or free-body diagrams from a Newton derivation.

    Parameters
    ----------
    obj : System or Derivation
        A system (its schematic), or a Newton derivation (its free-body diagrams).
    body : str, optional
        With a derivation: the body (node) whose diagram to draw; all of them,
        side by side, when omitted.

    Returns
    -------
    Drawing

    Raises
    ------
    ModelError
        ``body`` is not a body of the derivation, or the derivation is not a
        Newton derivation, or ``body`` was given with a system.

    Examples
    --------
    >>> import eomgen as eg
    >>> s = eg.load("systems/4.18_two_mass.toml")
    >>> [g.term for g in draw(eg.derive(s, method=eg.newton), body="x2").scene.glyphs if g.kind == "force"]
    ['k2*(-x1(t) + x2(t))', 'b2*(-Derivative(x1(t), t) + Derivative(x2(t), t))']
    """
    if isinstance(obj, System):
        if body is not None:
            msg = "draw(system) draws the schematic; free-body diagrams need a Newton derivation"
            raise ModelError(msg)
        return Drawing(layout(obj).canvas.freeze("schematic", obj.name))
    if isinstance(obj, Derivation):
        red = obj.eom.reduction
        lay = layout(red.system) if red is not None else None
        if body is not None:
            return Drawing(free_body(obj, body, lay))
        steps = fbd_steps(obj)
        if not steps:
            free_body(obj, "", lay)  # raises: no free-body diagrams
        scenes = [free_body(obj, st.body, lay) for st in steps]
        return Drawing(_combine(scenes, f"Free-body diagrams of {obj.system_name}"))
    msg = f"draw() takes a System or a Derivation, not {type(obj).__name__}"
    raise ModelError(msg)


def schematic_svg(system: System) -> str:
    """Return the SVG text of ``system``'s schematic (for pages that inline it).

    Examples
    --------
    >>> import eomgen as eg
    >>> "<svg" in schematic_svg(eg.load("systems/sdof.toml"))
    True
    """
    return draw(system).svg()


def fbd_svgs(derivation: Derivation) -> dict[str, str]:
    """Return the SVG text of each body's free-body diagram, by body name, in order.

    Examples
    --------
    >>> import eomgen as eg
    >>> list(fbd_svgs(eg.derive(eg.load("systems/4.18_two_mass.toml"), method=eg.newton)))
    ['x1', 'x2']
    """
    red = derivation.eom.reduction
    lay = layout(red.system) if red is not None else None
    return {st.body: to_svg(free_body(derivation, st.body, lay)) for st in fbd_steps(derivation)}
