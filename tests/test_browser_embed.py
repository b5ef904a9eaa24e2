"""What the book's embedded viewer is made of, without a browser (the fast tier).

``parachute.webviewer`` (recordings with the tracking blueprint, the iframe), the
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

from parachute import webviewer  # noqa: E402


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
    small = webviewer._default_distance({"a": baseline})
    big = webviewer._default_distance({"a": baseline.replace(diameter=baseline.diameter * 10)})
    assert small == pytest.approx(2.5 * max(abs(baseline.z_cg), baseline.diameter))
    assert big > small


def test_iframe_points_at_the_static_viewer():
    html = webviewer.iframe_html("mars-web.rrd", height=500, caption="Both <runs>")
    assert 'src="../_static/rerun/index.html?url=recordings/mars-web.rrd&amp;persist=0' in html
    assert 'height="500"' in html and "Both &lt;runs&gt;" in html
    assert "file:" in html and "make serve" in html  # the file:// note
    assert set(rerun_web._FRAME.findall(html)) == {"mars-web.rrd"}  # frame and full-page link
    with pytest.raises(ValueError, match="plain file name"):
        webviewer.iframe_html("a/b.rrd")


def test_embed_is_static_only(tmp_path, monkeypatch):
    rec = tmp_path / "x.rrd"
    with pytest.raises(FileNotFoundError, match="write_recording"):
        webviewer.embed(rec)
    rec.write_bytes(b"RRF2")
    monkeypatch.setenv("PARACHUTE_STATIC", "1")
    assert "<iframe" in webviewer.embed(rec).data
    monkeypatch.delenv("PARACHUTE_STATIC")
    assert "<iframe" not in webviewer.embed(rec).data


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
