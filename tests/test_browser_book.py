"""The built book's embedded rerun viewers in real headless Chromium (browser tier).

Serves ``_build/html`` (or ``$PARACHUTE_BOOK_HTML``) on 127.0.0.1, loads each page that
embeds the viewer and asserts: the page's recording was fetched; the viewer's canvas
shows the scene (the canopy's orange in the 3D views, not only the viewer's chrome);
no page error; no failed request of ours; not one request left 127.0.0.1.  Screenshots
go to ``_build/browser/``.  ``make test-browser`` builds the book first and sets
``PARACHUTE_BROWSER_REQUIRED=1``, which turns a missing book or Chromium into a failure;
elsewhere the tier runs only with ``PARACHUTE_BROWSER=1``.
"""

from __future__ import annotations

import io
import os
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import browser  # noqa: E402

HTML = Path(os.environ.get("PARACHUTE_BOOK_HTML", ROOT / "_build" / "html"))
SHOTS = ROOT / "_build" / "browser"
REQUIRED = bool(os.environ.get("PARACHUTE_BROWSER_REQUIRED"))

#: page -> the recording its viewer must fetch
PAGES = {
    "notebooks/05_large_disturbances.html": "section4-web.rrd",
    "notebooks/08_mars_descent.html": "mars-web.rrd",
    "notebooks/09_ensembles.html": "ensemble-web.rrd",
    "notebooks/12_two_body.html": "two-body-web.rrd",
}
CANOPY_RGB = (230, 90, 40)  # parachute.viewer's canopy colour


def _missing(reason: str):
    if REQUIRED:
        pytest.fail(reason)
    pytest.skip(reason)


@pytest.fixture(scope="module")
def site():
    if not REQUIRED and not os.environ.get("PARACHUTE_BROWSER"):
        pytest.skip("browser tier: `make test-browser` (or PARACHUTE_BROWSER=1) runs it")
    if browser.chromium() is None:
        _missing("no Chromium (apt-get install -y chromium, or set CHROMIUM=/path)")
    if not (HTML / "_static" / "rerun" / "re_viewer_bg.wasm").is_file():
        _missing(f"no built book with the rerun viewer in {HTML}: run `make book`")
    SHOTS.mkdir(parents=True, exist_ok=True)
    with browser.serve(HTML) as base:
        yield base


def canopy_pixels(png: bytes, box: tuple[float, float, float, float]) -> int:
    """Pixels near the canopy's shaded orange inside ``box`` (fractions x0, y0, x1, y1)."""
    import numpy as np
    from PIL import Image

    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    h, w, _ = img.shape
    x0, y0, x1, y1 = box
    sub = img[int(y0 * h):int(y1 * h), int(x0 * w):int(x1 * w)]
    r, g, b = sub[..., 0], sub[..., 1], sub[..., 2]
    # shaded versions of (230, 90, 40): red dominant, green about 0.2-0.6 of red, little blue
    orange = (r > 90) & (g > 0.2 * r) & (g < 0.6 * r) & (b < 0.35 * r)
    return int(orange.sum())


def test_canopy_pixels_detects_orange_only():
    import numpy as np
    from PIL import Image

    img = np.full((100, 100, 3), 245, np.uint8)
    buf = io.BytesIO()
    Image.fromarray(img).save(buf, "PNG")
    assert canopy_pixels(buf.getvalue(), (0, 0, 1, 1)) == 0
    img[40:60, 40:60] = (180, 70, 30)  # a shaded canopy patch
    buf = io.BytesIO()
    Image.fromarray(img).save(buf, "PNG")
    assert canopy_pixels(buf.getvalue(), (0, 0, 1, 1)) == 400
    assert canopy_pixels(buf.getvalue(), (0.7, 0.7, 1, 1)) == 0


@pytest.mark.parametrize("page", list(PAGES))
def test_viewer_page(site, page):
    recording = PAGES[page]
    requests, errors, failed, fetched = [], [], [], []
    with browser.launch() as ctx:
        pg = ctx.new_page()
        ctx.on("request", lambda r: requests.append(r.url))
        pg.on("pageerror", lambda e: errors.append(str(e)))
        pg.on("requestfailed", lambda r: failed.append(f"{r.url} {r.failure}"))

        def on_response(r):
            if r.url.endswith("/recordings/" + recording) and r.ok:
                fetched.append(r.url)
            if r.status >= 400 and not r.url.endswith("favicon.ico"):
                failed.append(f"{r.url} HTTP {r.status}")

        ctx.on("response", on_response)
        pg.goto(f"{site}/{page}", wait_until="load")
        frame_el = pg.wait_for_selector("iframe.rerun-viewer", timeout=30_000)
        frame_el.scroll_into_view_if_needed()
        frame = frame_el.content_frame()
        assert frame is not None, "the viewer's iframe has no document"
        frame.wait_for_selector("#the_canvas_id", state="visible", timeout=120_000)
        # wait for the scene: the canopy drawn in the tracking views (upper left)
        deadline, count, shot = time.monotonic() + 120, 0, b""
        while time.monotonic() < deadline:
            shot = frame.locator("#the_canvas_id").screenshot()
            count = canopy_pixels(shot, (0.0, 0.06, 0.6, 0.6))
            if fetched and count > 300:
                break
            time.sleep(2)
        name = Path(page).stem
        (SHOTS / f"{name}-viewer.png").write_bytes(shot)
        pg.screenshot(path=str(SHOTS / f"{name}.png"))
    assert fetched, f"{recording} was never fetched"
    assert count > 300, f"no canopy in the 3D view ({count} orange pixels); see {SHOTS}"
    assert not errors, f"page errors: {errors}"
    assert not failed, f"failed requests: {failed}"
    away = sorted({u for u in requests if not browser.is_local(u)})
    assert not away, f"requests left 127.0.0.1: {away}"


def test_file_url_page_reads_well(site):
    """Opened from disk, a viewer page shows a note instead of a frame that cannot load."""
    page = HTML / "notebooks" / "08_mars_descent.html"
    requests = []
    with browser.launch() as ctx:
        ctx.on("request", lambda r: requests.append(r.url))
        pg = ctx.new_page()
        pg.goto(page.as_uri(), wait_until="load")
        assert pg.locator("iframe.rerun-viewer").count() == 0
        assert "needs the book served over HTTP" in pg.inner_text(".rerun-embed")
        assert pg.locator("img").count() > 0  # the matplotlib stills are there
        pg.screenshot(path=str(SHOTS / "08_mars_descent-file.png"))
    away = sorted({u for u in requests if not (u.startswith("file:") or browser.is_local(u))})
    assert not away, f"requests left the machine: {away}"
