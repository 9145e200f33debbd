"""Regenerate docs/gallery.md and its PNGs: python docs/make_gallery.py (needs cairosvg)."""

from __future__ import annotations

from pathlib import Path

import eomgen as eg

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "gallery"


def main() -> None:
    OUT.mkdir(exist_ok=True)
    lines = [
        "# Gallery",
        "",
        "The schematic of every file in `systems/`, as `eomgen draw FILE -o FILE.png` draws it",
        "(PNG converted from the SVG; regenerate with `python docs/make_gallery.py`).",
        "",
    ]
    for f in sorted((ROOT / "systems").glob("*.toml")):
        system = eg.load(f)
        eg.draw(system).save(OUT / f"{f.stem}.png", scale=0.8)
        lines += [
            f"## `{f.stem}`: {system.name}",
            "",
            f"![{system.name}](gallery/{f.stem}.png)",
            "",
        ]
    hoist = eg.load(ROOT / "systems" / "4.4_hoist.toml")
    eg.draw(eg.derive(hoist, method=eg.newton), body="phi").save(
        OUT / "fbd_4.4_hoist_phi.png", scale=0.8
    )
    two = eg.load(ROOT / "systems" / "4.18_two_mass.toml")
    eg.draw(eg.derive(two, method=eg.newton), body="x1").save(
        OUT / "fbd_4.18_two_mass_x1.png", scale=0.8
    )
    (ROOT / "docs" / "gallery.md").write_text("\n".join(lines), encoding="utf-8")


if __name__ == "__main__":
    main()
