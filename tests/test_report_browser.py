"""The report as a reader sees it, in a real browser: headless Chromium renders index.html and its
scoreboard's coloured badges are on the screenshot. Skipped where no Chromium is installed (Debian's
`chromium` package: apt-get install chromium); the HTML itself is parsed in tests/test_report.py."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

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
