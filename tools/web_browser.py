"""Driving the exported page in Debian's Chromium, headless, through Playwright.

WebGL2 comes from SwiftShader (`--use-angle=swiftshader`), the CPU rasteriser Chromium
ships, so the page draws the same on any machine without a GPU. Chromium's background
connections (updates, sync, field trials) are switched off: the machine may have no
network, and the page's tests assert that it makes no request of its own. Playwright's own
browser download is never used: `CHROMIUM` is the system's (apt-get install chromium).
"""

from __future__ import annotations

import base64
import contextlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import quote

import numpy as np

CHROMIUM = "/usr/bin/chromium"
ARGS = (
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox", "--disable-gpu",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--no-first-run", "--disable-default-apps", "--disable-extensions",
)
FRAME_TIMEOUT_MS = 60_000  # SwiftShader at 800 x 800 takes a fraction of a second a frame


class BrowserUnavailable(RuntimeError):
    """No Chromium (or no Playwright) to drive here."""


@contextlib.contextmanager
def chromium() -> Iterator[object]:
    """A headless Chromium with a fresh profile, closed on exit (a Playwright Browser)."""
    if not Path(CHROMIUM).exists():
        raise BrowserUnavailable(f"no {CHROMIUM}: apt-get install chromium")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as error:
        raise BrowserUnavailable("no Playwright: pip install playwright") from error
    # launch() gives each browser a fresh temporary profile of Playwright's own (it
    # refuses --user-data-dir), so nothing carries over from one run to the next.
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=list(ARGS))
        try:
            yield browser
        finally:
            browser.close()


@dataclass
class Opened:
    """A page of the browser showing an exported file, and every request it made."""

    page: object
    url: str
    requests: list[str] = field(default_factory=list)

    def frame(self) -> int:
        return int(self.page.evaluate("Number(document.body.dataset.frame)"))

    def wait_frame(self, after: int = 0) -> int:
        """Wait until the page has drawn a frame after frame `after`; the count."""
        self.page.wait_for_function(
            f"Number(document.body.dataset.frame) > {after} || document.body.dataset.failed",
            timeout=FRAME_TIMEOUT_MS)  # fmt: skip
        if self.page.evaluate("document.body.dataset.failed === '1'"):
            raise RuntimeError(f"the page failed: {self.page.inner_text('#error')}")
        return self.frame()

    def pixels(self) -> np.ndarray:
        """The canvas as (H, W, 3) uint8, top row first, read from its WebGL context."""
        width, height = self.page.evaluate("[document.getElementById('scene').width, "
                                           "document.getElementById('scene').height]")
        data = base64.b64decode(self.page.evaluate("window.eggscene.pixels()"))
        return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 3)

    def state(self) -> dict:
        return self.page.evaluate("window.eggscene.state()")

    def subpixel_bits(self) -> int:
        """The page's GL_SUBPIXEL_BITS: its rasteriser's vertex grid is 1 / 2^bits pixel."""
        return int(self.state()["subpixel_bits"])


def url(path: str | Path, sets: tuple[str, ...] = (), **params: object) -> str:
    """The file's URL with its parameters: each of `sets` as ?set=, then `params`."""
    query = [f"set={quote(s)}" for s in sets] + [f"{k}={quote(str(v))}" for k, v in params.items()]
    return Path(path).resolve().as_uri() + ("?" + "&".join(query) if query else "")


def open_page(browser: object, address: str, size: tuple[int, int] = (800, 800),
              scale: float = 1.0, init_script: str | None = None) -> Opened:  # fmt: skip
    """A new page (its own context, a viewport of `size` CSS pixels at device scale
    `scale`) at `address`, its first frame drawn; every request it makes is logged.
    `init_script` runs in the page before its own (a benchmark's counters)."""
    # bypass_csp: the page's own policy forbids eval, which the driver's waits use; and
    # without it a request the script made would still show in the log below, not be
    # blocked before it is made
    context = browser.new_context(viewport={"width": size[0], "height": size[1]},
                                  device_scale_factor=scale, bypass_csp=True)  # fmt: skip
    if init_script is not None:
        context.add_init_script(init_script)
    page = context.new_page()
    opened = Opened(page, address)
    page.on("request", lambda request: opened.requests.append(request.url))
    page.goto(address)
    opened.wait_frame()
    return opened


def png(image: np.ndarray) -> bytes:
    """`image` (H, W, 3) uint8 as PNG bytes (for a screenshot kept by a test)."""
    import io

    from PIL import Image

    out = io.BytesIO()
    Image.fromarray(image).save(out, format="PNG")
    return out.getvalue()


def data_url(image: np.ndarray) -> str:
    return "data:image/png;base64," + base64.b64encode(png(image)).decode("ascii")
