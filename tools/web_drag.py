"""The page's frame time during a drag, as `tools.bench`'s interaction section times the
window's: motion events on a light's button, a frame drawn after each, timed to its end.

    python -m tools.web_drag [--events 200] [--size 800]

Exports scenes/two_lights.yaml at the size, opens it in headless Chromium (WebGL2 on
SwiftShader, HUD and markers on as the page starts) and runs the page's own
`eggscene.benchDrag`: each event moves the blue light by (3, +-1) pixels and draws a
frame, finished by a one-pixel read (the GPU's work done, as the window's glFinish).
Prints the median and quartiles in milliseconds. `python -m tools.bench --only page` has
it against the window's drag frame in the same run, with a drag through Playwright's mouse.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

from eggscene.web.adapter import load
from eggscene.web.page import page_html
from tools import web_browser

SCENE = Path(__file__).resolve().parents[1] / "scenes" / "two_lights.yaml"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.web_drag", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--events", type=int, default=200)
    parser.add_argument("--size", type=int, default=800)
    args = parser.parse_args(argv)
    scene = load(SCENE, (f"window.size=[{args.size}, {args.size}]",))
    with tempfile.TemporaryDirectory() as folder, web_browser.chromium() as browser:
        path = Path(folder) / "two_lights.html"
        path.write_text(page_html(scene), encoding="utf-8")
        opened = web_browser.open_page(browser, web_browser.url(path), (args.size, args.size))
        opened.page.evaluate("window.eggscene.benchDrag('left', 10, 3, 1)")  # warm
        times = opened.page.evaluate(
            f"window.eggscene.benchDrag('left', {args.events}, 3, 1)")["frame"]
    q1, median, q3 = statistics.quantiles(times, n=4)
    print(f"page drag frame, {args.size}x{args.size}, {args.events} events (Chromium, "
          f"SwiftShader): median {median:.1f} ms (p25 {q1:.1f}, p75 {q3:.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
