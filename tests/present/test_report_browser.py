"""The report page in a real browser: Debian's Chromium, driven headless by Playwright.

For the reports of several library systems the page must load with no console
error and no request leaving the file, every ``<math>`` element must have a
rendered box of non-zero size (Chromium's native MathML), and every SVG plot
and image must be visible. Screenshots go to the test's temporary folder
(``--basetemp`` keeps them); ``docs/report-4.9.png`` was taken the same way.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from eomgen.library import problem
from eomgen.present.page import report_page

CHROMIUM = os.environ.get("EOMGEN_CHROMIUM", "/usr/bin/chromium")
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
#: first and second order, two masses, gear train and pulleys, nonlinear, US units,
#: a one-sided cord without every value
SYSTEMS = [
    "4.9",
    "4.18",
    "4.4",
    "4.12",
    "4.5_suspension_after",
    "4.8",
    "4.2_bungee_jump1",
]

MEASURE = """() => {
  const box = (e) => { const r = e.getBoundingClientRect(); return [r.width, r.height]; };
  const shown = (e) => { const s = getComputedStyle(e);
    return s.display !== 'none' && s.visibility !== 'hidden' && parseFloat(s.opacity) > 0; };
  const maths = [...document.querySelectorAll('math')];
  const pics = [...document.querySelectorAll('svg, img')].filter(e => !e.closest('svg svg'));
  return {
    math: maths.length,
    emptyMath: maths.filter(m => { const [w, h] = box(m); return !(w > 0 && h > 0); })
                    .map(m => m.outerHTML.slice(0, 200)),
    pictures: pics.length,
    hidden: pics.filter(e => { const [w, h] = box(e); return !(w > 20 && h > 20 && shown(e)); })
                .map(e => e.outerHTML.slice(0, 120)),
    details: document.querySelectorAll('details').length,
  };
}"""


@pytest.fixture(scope="module")
def browser_context(tmp_path_factory):
    sync_api = pytest.importorskip("playwright.sync_api")
    if not (Path(CHROMIUM).is_file() or shutil.which(CHROMIUM)):
        if os.environ.get("CI"):  # .ci/run installs Debian's chromium: missing is a failure
            pytest.fail(f"no Chromium at {CHROMIUM}, but CI must test the report in a browser")
        pytest.skip(f"no Chromium at {CHROMIUM}")
    profile = tmp_path_factory.mktemp("chromium-profile")  # a fresh user-data-dir
    with sync_api.sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            str(profile),
            executable_path=CHROMIUM,
            args=ARGS,
            headless=True,
            viewport={"width": 1100, "height": 900},
        )
        try:
            yield context
        finally:
            context.close()


@pytest.mark.slow
@pytest.mark.parametrize("key", SYSTEMS)
def test_report_renders_in_chromium(browser_context, key, tmp_path):
    path = tmp_path / f"report-{key}.html"
    path.write_text(report_page(problem(key)), encoding="utf-8")
    page = browser_context.new_page()
    errors, requests = [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    try:
        page.goto(path.as_uri())
        page.wait_for_load_state("load")
        closed = page.evaluate("document.querySelectorAll('details:not([open])').length")
        page.evaluate("document.querySelectorAll('details').forEach(d => d.open = true)")
        found = page.evaluate(MEASURE)
        page.screenshot(path=str(tmp_path / f"report-{key}.png"), full_page=True)
    finally:
        page.close()
    assert errors == [], errors
    assert all(u.startswith(("file:", "data:", "about:")) for u in requests), requests
    assert found["math"] > 20
    assert found["emptyMath"] == [], found["emptyMath"][:3]
    assert found["hidden"] == [], found["hidden"][:3]
    assert closed == found["details"] > 3  # every step starts folded
    has_values = all(p.value is not None for p in problem(key).parameters)
    if has_values:
        assert found["pictures"] >= 2  # a step response and a Bode diagram at least
