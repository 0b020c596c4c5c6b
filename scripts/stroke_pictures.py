"""The pictures of docs/swimming.md: for each shipped style, the simulation-only report's joint
angles through the cycle (phases shaded) and its key frames from the side window, screenshotted
from the report page with Playwright and Debian's chromium.

    .venv/bin/python scripts/stroke_pictures.py [--out docs/swimming] [STYLE ...]

Each style is swum 25 m (``strokelab report --style S``); the PNGs are
``<out>/<style>_angles.png`` and ``<out>/<style>_frames.png``.
"""

from __future__ import annotations

import argparse
import logging
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from app.pipeline.simreport import sim_report  # noqa: E402
from sim.style import available_styles  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
SECTIONS = {"angles": "#joints", "frames": "#frames"}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("styles", nargs="*", default=available_styles())
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "swimming")
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    from playwright.sync_api import sync_playwright

    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": 1200, "height": 900})
        for style in args.styles:
            folder = Path(tmp) / style
            sim_report(folder, style=style, video=False)
            page.goto((folder / "sim_report.html").as_uri())
            page.add_style_tag(content="nav { display: none !important; }")  # the sticky bar
            for name, selector in SECTIONS.items():
                path = args.out / f"{style}_{name}.png"
                page.locator(selector).screenshot(path=str(path))
                logging.info("wrote %s", path)
        browser.close()


if __name__ == "__main__":
    main()
