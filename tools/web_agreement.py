"""The exported page's pictures against `eggscene render`'s, scene by scene, in Chromium.

    python -m tools.web_agreement [--size 200] [--time 1.5] [CASE ...]

Each case (`eggscene.web.agreement.CASES`: the shipped scenes, then one per option) is
exported at the size, drawn by the page in headless Chromium (WebGL2 on SwiftShader) with
?hud=0&t=TIME, and compared with `eggscene render` (EGL) on the pixels that
`agreement.compared` says rasterisers agree on (given the page's GL_SUBPIXEL_BITS: the
column `snap` counts the pixels left out because the two rasterisers' vertex grids
alone move them by more than a level). Prints a table; exits 1 when a case misses the goal
(99 % within 1 level, none over 3).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

from eggscene.web import agreement, page
from eggscene.web.adapter import load
from tools import web_browser

SCENES = Path(__file__).resolve().parents[1] / "scenes"


def measure(browser: object, case: str, size: int, time: float, folder: Path
            ) -> tuple[agreement.Agreement, int, int]:  # fmt: skip
    """One case's figures: exported, drawn by the page, rendered, compared; with the page's
    sub-pixel bits and how many pixels `agreement.snap_sensitive` took from the compared."""
    import eggscene

    name, overrides = agreement.CASES[case]
    scene = load(SCENES / f"{name}.yaml", (f"window.size=[{size}, {size}]", *overrides))
    path = folder / f"{name}.html"
    path.write_text(page.page_html(scene), encoding="utf-8")
    opened = web_browser.open_page(browser, web_browser.url(path, hud=0, t=time), (size, size))
    try:
        shown = opened.pixels()
        bits = opened.subpixel_bits()
    finally:
        opened.page.context.close()
    base = agreement.compared(scene, time=time)  # what a rasteriser of exact vertices gives
    snap = agreement.snap_sensitive(scene, None, time, bits)
    return (agreement.agreement(shown, eggscene.render(scene, time=time), base & ~snap),
            bits, int(np.sum(base & snap)))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.web_agreement", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("cases", nargs="*", metavar="CASE", help="default: all of them")
    parser.add_argument("--size", type=int, default=200, help="window size, square (200)")
    parser.add_argument("--time", type=float, default=1.5, help="animation time (1.5 s)")
    args = parser.parse_args(argv)
    unknown = [c for c in args.cases if c not in agreement.CASES]
    if unknown:
        parser.error(f"unknown case {', '.join(unknown)}; known: {', '.join(agreement.CASES)}")
    missed = 0
    print(f"page (Chromium, SwiftShader) against eggscene render (EGL), {args.size}x{args.size}"
          f", t = {args.time} s; levels of 255 on the compared interior pixels")
    print(f"{'case':<28} {'pixels':>7} {'<= 1':>8} {'> 3':>5} {'max':>4} {'snap':>5}")
    bits = set()
    with tempfile.TemporaryDirectory() as folder, web_browser.chromium() as browser:
        for case in args.cases or agreement.CASES:
            a, case_bits, dropped = measure(browser, case, args.size, args.time, Path(folder))
            bits.add(case_bits)
            missed += not a.met
            note = "" if a.met else "  (goal missed)"
            print(f"{case:<28} {a.pixels:7d} {100 * a.within_1:7.2f}% {a.over_3:5d} {a.worst:4d}"
                  f" {dropped:5d}" + note, flush=True)
    print(f"snap: pixels left out, moved by more than {agreement.SNAP_LEVELS} "
          f"level by the page's {'/'.join(map(str, sorted(bits)))}-bit sub-pixel vertex grid")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
