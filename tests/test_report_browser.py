"""The report as a reader sees it, in a real browser: headless Chromium renders index.html and its
scoreboard's coloured badges are on the screenshot; folded, it is at most 15,000 px tall at 1400 px wide and
no table runs off the page; the pages the reproduced report links are HTML. Skipped where no Chromium is installed (Debian's
`chromium` package: apt-get install chromium); the HTML itself is parsed in tests/test_report.py."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = [pytest.mark.browser,
              pytest.mark.skipif(CHROMIUM is None, reason="no Chromium installed (apt-get install chromium)")]

#: the scoreboard's badge colours (report/html.py): reproduced, deviates, not reproducible
GREEN, RED, BROWN = (0x2E, 0x7D, 0x32), (0xC6, 0x28, 0x28), (0x6D, 0x4C, 0x41)


def _has_colour(image: np.ndarray, rgb: tuple[int, int, int], tolerance: int = 12) -> bool:
    pixels = (image[..., :3] * 255).round().astype(int)
    return bool(np.any(np.all(np.abs(pixels - np.array(rgb)) <= tolerance, axis=-1)))


def test_the_report_renders_with_its_scoreboard_in_chromium(tmp_path, scenario_output):
    from matplotlib.image import imread

    from cosim.report.html import build_report
    # Table 3.4: the slider-crank's friction works deviate, the Scotch-yoke's case c works are not reproducible
    index = build_report([scenario_output("chapter3/table-3.4-slider-crank.yaml"),
                          scenario_output("chapter3/table-3.4-scotch-yoke.yaml")], tmp_path / "report")
    page = index.read_text()
    assert all(f'class="badge {kind}"' in page for kind in ("reproduced", "deviates", "not-reproducible"))
    shot = tmp_path / "shot.png"
    done = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                           "--disable-background-networking", "--disable-component-update", "--disable-sync",
                           f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1280,1400",
                           f"--screenshot={shot}", index.as_uri()], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and shot.is_file(), done.stderr[-2000:]
    image = imread(shot)
    assert image.shape[0] >= 1000 and image.shape[1] >= 1200
    assert float(np.std(image[..., :3])) > 0.05  # not a blank page
    # the badges of reproduced, deviating and not reproducible rows
    assert _has_colour(image, GREEN) and _has_colour(image, RED) and _has_colour(image, BROWN)


#: the report's budget (issue 36): index.html at 1400 px wide, everything folded, at most this tall
MAX_HEIGHT_PX, WIDTH_PX = 15_000, 1400
#: ... and its findings at a glance within the first screen (a 1400 x 1050 px window)
FIRST_SCREEN_PX = 1050


def _measure(page, tmp_path, unfold: bool = False, element: str = "") -> tuple[int, ...]:
    """(height, width) in px of a page as headless Chromium lays it out WIDTH_PX wide, images loaded, and
    the bottom of the first `element` (a CSS selector) when given; with `unfold` every <details> opened. A
    copy of the page beside it carries the measuring script."""
    import re
    bottom = (f"+' '+Math.round(document.querySelector('{element}').getBoundingClientRect().bottom)" if element else "")
    script = ("<script>window.addEventListener('load',()=>{" + ("document.querySelectorAll('details')"
              ".forEach(d=>d.open=true);" if unfold else "") + "var e=document.documentElement;"
              f"document.title='size '+e.scrollHeight+' '+e.scrollWidth{bottom};}});</script>")
    probe = page.with_name(f".measure-{page.name}")
    probe.write_text(page.read_text().replace("</body>", script + "</body>"))
    try:
        done = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                               "--disable-background-networking", "--disable-component-update", "--disable-sync",
                               f"--user-data-dir={tmp_path / 'profile'}", f"--window-size={WIDTH_PX},1000",
                               "--hide-scrollbars", "--virtual-time-budget=20000", "--dump-dom", probe.as_uri()],
                              capture_output=True, text=True, timeout=180)
    finally:
        probe.unlink()
    found = re.search(r"<title>size ([\d ]+)</title>", done.stdout)
    assert found, done.stderr[-2000:]
    return tuple(int(x) for x in found.group(1).split())


def test_the_folded_index_fits_its_height_and_the_page_width(tmp_path, scenario_output):
    from cosim.report.html import build_report
    index = build_report([scenario_output("chapter3/table-3.1-slider-crank.yaml"),
                          scenario_output("chapter3/table-3.4-scotch-yoke.yaml")], tmp_path / "report")
    height, width = _measure(index, tmp_path)
    assert height <= MAX_HEIGHT_PX and width <= WIDTH_PX  # no table runs off the page
    open_height, open_width = _measure(index, tmp_path, unfold=True)
    assert open_height > 2 * height and open_width <= WIDTH_PX  # the detail is there, folded, and fits the width


REPORT = ROOT / "reports" / "index.html"


@pytest.mark.skipif(not REPORT.is_file(), reason="no reports/index.html (cosim reproduce --out reports writes it)")
def test_the_reproduced_report_fits_and_links_only_html_pages(tmp_path):
    """The report `cosim reproduce` wrote: index.html at most MAX_HEIGHT_PX tall folded, no wider than the page;
    every page it links is there and is HTML (never Markdown shown as text), and no wider than the page."""
    import re
    text = REPORT.read_text()
    height, width, glance = _measure(REPORT, tmp_path, element="table.glance")
    assert height <= MAX_HEIGHT_PX and width <= WIDTH_PX, (height, width)
    assert glance <= FIRST_SCREEN_PX, glance  # the findings at a glance, one row per chapter, on the first screen
    links = {link.split("#")[0] for link in re.findall(r'href="([^"#][^"]*)"', text)}
    pages = {p for p in links if not p.endswith(".png")}  # the key figures link to their images
    assert pages and all(p.endswith(".html") for p in pages), sorted(pages)
    assert all((REPORT.parent / page).is_file() for page in pages), sorted(pages)
    # each kind of page laid out once (every study's page, one design sheet, one calibration): a few seconds
    kinds = {page.split("/")[0] if page.endswith("/index.html") else Path(page).name: page for page in sorted(pages)}
    for page in kinds.values():
        assert _measure(REPORT.parent / page, tmp_path)[1] <= WIDTH_PX, page
