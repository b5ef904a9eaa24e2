"""What the book's embedded viewer is made of, without a browser (the fast tier).

``parachute.viewer.web`` (recordings with the tracking blueprint, the iframe), the
viewer extraction's ``index.html`` patch and the ``rerun_web`` extension's scan of the
built pages.  The browser itself is exercised by ``test_browser_book.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT / "book" / "_ext"))

rr = pytest.importorskip("rerun")
import extract_webviewer  # noqa: E402
import rerun_web  # noqa: E402

from parachute.viewer import web as webviewer  # noqa: E402


def _frame(n=50, north=0.0):
    t = np.linspace(0, 5, n)
    df = pd.DataFrame({"t": t, "north": north + 10 * t, "east": 0 * t, "h": 1000 - 20 * t,
                       "phi_deg": 0 * t, "theta_deg": 5 * np.sin(t), "psi_deg": 0 * t,
                       "u": 0 * t + 1, "v": 0 * t, "w": 0 * t + 20})  # fmt: skip
    for col in ("alpha_deg", "cone_deg", "omega_deg_s", "V"):
        df[col] = np.abs(np.sin(t))
    return df


def test_write_recording_and_follow_frames(tmp_path, baseline):
    runs = {"a run": _frame(), "b": _frame(north=50.0)}
    path = webviewer.write_recording(runs, "two", params={"a run": baseline, "b": baseline},
                                     follow=["a run", "b"], directory=tmp_path)  # fmt: skip
    assert path == tmp_path / "two.rrd" and path.stat().st_size > 10_000
    assert path.read_bytes()[:4] == b"RRF2"  # a rerun recording file


def test_tracking_blueprint_rejects_bad_input():
    with pytest.raises(ValueError, match="follow"):
        webviewer.tracking_blueprint(["a", "b"], follow=["c"])
    with pytest.raises(ValueError, match="distance"):
        webviewer.tracking_blueprint(["a"], distance=0)
    with pytest.raises(ValueError, match="plain file name"):
        webviewer.write_recording({"a": _frame()}, "../x", directory=".")


def test_default_distance_scales_with_the_body(baseline):
    small = webviewer.eye_distance({"a": baseline})
    big = webviewer.eye_distance({"a": baseline.replace(diameter=baseline.diameter * 10)})
    assert small == pytest.approx(2.5 * max(abs(baseline.z_cg), baseline.diameter))  # one product: an ulp, inside 1e-6
    assert big > small


def test_iframe_points_at_the_static_viewer():
    html = webviewer.iframe_html("mars-web.rrd", height=500, caption="Both <runs>", size_mb=43.2)
    assert 'data-src="../_static/rerun/index.html?url=recordings/mars-web.rrd&amp;persist=0' in html
    assert 'data-height="500"' in html and "height:500px" in html and "Both &lt;runs&gt;" in html
    assert "file:" in html and "make serve" in html  # the file:// note
    assert set(rerun_web._FRAME.findall(html)) == {"mars-web.rrd"}  # poster and full-page link
    with pytest.raises(ValueError, match="plain file name"):
        webviewer.iframe_html("a/b.rrd")
    with pytest.raises(ValueError, match="height"):
        webviewer.iframe_html("a.rrd", height=0)
    with pytest.raises(ValueError, match="size_mb"):
        webviewer.iframe_html("a.rrd", size_mb=-1)


def test_viewer_loads_on_demand():
    """No <iframe> in the page: the button creates it, so nothing is fetched before a click."""
    html = webviewer.iframe_html("mars-web.rrd", size_mb=43.2)
    assert "<iframe" not in html and 'createElement("iframe")' in html
    assert "Load the interactive 3D viewer (43 MB)" in html
    assert "(43 MB)" not in webviewer.iframe_html("mars-web.rrd")  # no size, no number


def test_the_poster_shows_a_still_inline():
    """Issue 34: the poster was an empty dark block; a still of the runs sits behind the button,
    inline (a data URI), so the page still fetches nothing of the viewer before the click."""
    import base64

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(2, 1))
    ax.plot([0, 1], [0, 1])
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    png = buf.getvalue()
    html = webviewer.iframe_html("mars-web.rrd", still=png)
    assert "url(data:image/png;base64," + base64.b64encode(png).decode() + ")" in html
    assert "background-image" not in webviewer.iframe_html("mars-web.rrd")
    with pytest.raises(ValueError, match="PNG"):
        webviewer.iframe_html("mars-web.rrd", still=b"GIF89a not a png")


def test_reader_blueprint_rejects_bad_input():
    with pytest.raises(ValueError, match="follow"):
        webviewer.reader_blueprint(["a", "b"], follow=["c"])
    with pytest.raises(ValueError, match="one or two"):
        webviewer.reader_blueprint(["a", "b", "c"], follow=["a", "b", "c"])
    with pytest.raises(ValueError, match="plots"):
        webviewer.reader_blueprint(["a"], plots=["nope"])
    with pytest.raises(ValueError, match="distance"):
        webviewer.reader_blueprint(["a"], distance=-1.0)
    with pytest.raises(ValueError, match="at most 8 characters"):
        webviewer.reader_blueprint(["with apparent inertia", "b"])  # cut to "with ap..." at 400 px


def test_every_view_title_fits_at_400px():
    """The panels' titles (plots and paths) are as short as the followed runs' names must be."""
    assert all(len(label) <= webviewer.MAX_TITLE_CHARS for label in webviewer.READER_PLOTS.values())
    assert len("paths") <= webviewer.MAX_TITLE_CHARS


@pytest.mark.parametrize("duration, speed", [(0.0, 1.0), (20.0, 1.0), (60.0, 5.0), (100.0, 5.0),
                                             (400.0, 20.0), (1e9, 1000.0)])  # fmt: skip
def test_playback_speed_shows_the_run_in_about_20_s(duration, speed):
    s = webviewer._speed(duration)
    assert s == speed
    # one of 1-2-5 per decade, and never slower than 1.25 x 20 s a loop (0.8 x the wanted speed)
    assert s in (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000)
    assert s >= min(0.8 * duration / webviewer.LOOP_SECONDS, 1000.0)


def test_embed_is_static_only(tmp_path, monkeypatch):
    rec = tmp_path / "x.rrd"
    with pytest.raises(FileNotFoundError, match="write_recording"):
        webviewer.embed(rec)
    rec.write_bytes(b"RRF2")
    monkeypatch.setenv("PARACHUTE_STATIC", "1")
    assert 'class="rerun-poster"' in webviewer.embed(rec).data
    assert "(7 MB)" in webviewer.embed(rec, size_mb=7.0).data
    monkeypatch.delenv("PARACHUTE_STATIC")
    assert "rerun-poster" not in webviewer.embed(rec).data


def test_patch_index():
    html = """<html><meta x/><head>
    <link rel="preconnect" href="https://fonts.googleapis.com" />
    <link rel="preconnect" href="https://fonts.gstatic.com" crossorigin />
    <link
      href="https://fonts.googleapis.com/css2?family=Inter:wght@100;500&display=swap"
      rel="stylesheet"
    />
    <script>const options = { url: query.getAll("url"), x: 1 };</script></head></html>"""
    out = extract_webviewer.patch_index(html)
    assert "googleapis" not in out and "gstatic" not in out
    assert 'new URL(u, location.href).href' in out
    assert "connect-src 'self'" in out and out.index("Content-Security-Policy") < out.index("<script>")
    with pytest.raises(extract_webviewer.ExtractError, match="url"):
        extract_webviewer.patch_index("<head></head>")


def test_extension_finds_embedded_recordings(tmp_path):
    (tmp_path / "notebooks").mkdir()
    (tmp_path / "notebooks" / "p.html").write_text(webviewer.iframe_html("a.rrd"))
    (tmp_path / "_static").mkdir()
    (tmp_path / "_static" / "q.html").write_text(webviewer.iframe_html("ignored.rrd"))
    assert rerun_web.embedded_recordings(tmp_path) == {"a.rrd": ["notebooks/p.html"]}


def test_the_still_draws_each_run_in_its_viewer_colour():
    """The poster's still and the viewer name the same run by the same colour (the review found
    "without" orange on the poster and green in the viewer)."""
    from matplotlib.colors import to_rgb

    from parachute.plots.paper import STILL_COLORS

    for still, viewer in zip(STILL_COLORS, webviewer.RUN_COLORS):
        assert np.allclose(to_rgb(still), np.array(viewer) / 255, atol=1 / 255), (still, viewer)
