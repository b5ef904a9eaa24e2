"""Real headless Chromium for the browser tests, and a static server on 127.0.0.1.

Debian's ``chromium`` (``apt-get install -y chromium``; or ``CHROMIUM=/path``) is driven
by Playwright from PyPI through ``executable_path``: Playwright cannot download its own
browsers here.  WebGL runs on SwiftShader.  The flags keep Chromium from reaching out
(no background networking, component updates, sync or first-run pages) and every launch
gets a fresh profile.
"""

from __future__ import annotations

import contextlib
import functools
import http.server
import os
import shutil
import tempfile
import threading
from pathlib import Path
from urllib.parse import urlsplit

CANDIDATES = ("chromium", "chromium-browser", "google-chrome")

ARGS = [
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--no-first-run", "--disable-default-apps", "--disable-features=Translate,MediaRouter",
]  # fmt: skip


def chromium() -> str | None:
    """Path of a Chromium executable (``$CHROMIUM`` or on ``PATH``), or ``None``."""
    env = os.environ.get("CHROMIUM")
    if env:
        return env if os.access(env, os.X_OK) else None
    for name in CANDIDATES:
        found = shutil.which(name)
        if found:
            return found
    return None


def is_local(url: str) -> bool:
    """Whether a request stays on this machine (127.0.0.1) or never hits the network."""
    parts = urlsplit(url)
    if parts.scheme in ("data", "blob", "about", "chrome-error", "devtools"):
        return True
    return parts.hostname == "127.0.0.1"


@contextlib.contextmanager
def launch(viewport=(1400, 900)):
    """A Playwright browser context on real headless Chromium, closed on exit."""
    from playwright.sync_api import sync_playwright

    exe = chromium()
    if exe is None:
        raise RuntimeError("no Chromium: apt-get install -y chromium, or set CHROMIUM=/path")
    with tempfile.TemporaryDirectory(prefix="chromium-profile-") as profile:
        with sync_playwright() as p:
            ctx = p.chromium.launch_persistent_context(
                profile, executable_path=exe, headless=True, args=ARGS,
                viewport={"width": viewport[0], "height": viewport[1]},
            )  # fmt: skip
            try:
                yield ctx
            finally:
                ctx.close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".rrd": "application/octet-stream"}  # fmt: skip

    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass


@contextlib.contextmanager
def serve(directory: str | Path):
    """Serve ``directory`` on 127.0.0.1 (a free port) in a thread; yields the base URL."""
    handler = functools.partial(_QuietHandler, directory=str(directory))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}"
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join(timeout=5)


def clip_screenshot(locator, **kwargs) -> bytes:
    """A screenshot of ``locator``'s box taken from the page, without waiting for it to be still.

    Playwright's element screenshot waits until the element's box is the same in two
    animation frames; JupyterLab's output area holding a playing viewer never is (its
    layout keeps settling while the widget draws), so that wait timed out under load. The
    page's screenshot clipped to the box takes the pixels as they are. The element must be
    in the viewport (scroll it there first).
    """
    box = locator.bounding_box()
    if box is None:
        raise AssertionError("the element has no box: it is not rendered")
    view = locator.page.viewport_size or {"width": box["x"] + box["width"], "height": box["y"] + box["height"]}
    x0, y0 = max(box["x"], 0.0), max(box["y"], 0.0)  # the part of the box inside the viewport
    x1 = min(box["x"] + box["width"], view["width"])
    y1 = min(box["y"] + box["height"], view["height"])
    if x1 <= x0 or y1 <= y0:
        raise AssertionError(f"the element's box {box} is outside the viewport {view}: scroll it into view")
    return locator.page.screenshot(clip={"x": x0, "y": y0, "width": x1 - x0, "height": y1 - y0}, **kwargs)


def canvas_stats(target, still: bool = True, timeout: float | None = None) -> dict:
    """Pixel statistics of a screenshot of ``target`` (a Playwright locator or element).

    Returns ``{"width", "height", "distinct", "nonbg"}``: the number of distinct colours
    (quantized to 64, each covering at least 0.05 % of the pixels) and the fraction of
    pixels that differ from the most common one.  ``still=False`` takes the page's
    screenshot clipped to the box (:func:`clip_screenshot`) for an element that never
    stops moving; ``timeout`` [ms] is the screenshot's (Playwright's default without it).
    """
    import io

    from PIL import Image

    kw = {} if timeout is None else {"timeout": timeout}
    shot = target.screenshot(**kw) if still else clip_screenshot(target, **kw)
    img = Image.open(io.BytesIO(shot)).convert("RGB")
    q = img.quantize(colors=64, method=Image.Quantize.MEDIANCUT)
    hist = sorted(q.histogram(), reverse=True)
    total = img.width * img.height
    return {
        "width": img.width, "height": img.height,
        "distinct": sum(1 for c in hist if c > 0.0005 * total),
        "nonbg": 1.0 - hist[0] / total,
    }  # fmt: skip
