"""parachute.plots.hover: the data a figure carries for the pointer, and where it sits in the image."""

from __future__ import annotations

import io
import json
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from parachute.plots.hover import MAX_VALUES, Grid, Lines, hover_figure  # noqa: E402


def _grid(**kw):
    args = dict(x=[0.0, 1.0, 2.0], y=[10.0, 20.0], z=np.arange(6.0).reshape(2, 3), label="z [m]", x_label="x [s]",
                y_label="y [kg]")  # fmt: skip
    args.update(kw)
    return Grid(**args)


def _payload(h) -> dict:
    m = re.search(r'<script type="application/json" class="pc-hover-data">(.*?)</script>', h._repr_html_(), re.S)
    return json.loads(m.group(1).replace("<\\/", "</"))


@pytest.mark.parametrize("xscale", ["linear", "log"])
def test_the_axes_box_and_limits_place_a_data_point_on_its_pixel(xscale):
    """A red dot drawn at (x, y) lies where the recorded box and limits put it, within a pixel."""
    fig, ax = plt.subplots(figsize=(4, 3), dpi=50, constrained_layout=True)
    x, y = (3.0, 0.25) if xscale == "linear" else (30.0, 0.25)
    ax.set_xscale(xscale)
    ax.set(xlim=(1.0, 5.0) if xscale == "linear" else (1.0, 1000.0), ylim=(0.0, 1.0))
    ax.plot([x], [y], "o", color=(1, 0, 0), ms=6, mew=0)
    h = hover_figure(fig, {ax: Lines({"a": ([x], [y])}, "x", "y")})
    plt.close(fig)
    img = plt.imread(io.BytesIO(h.png))
    assert img.shape[:2] == (2 * 150, 2 * 200)  # twice the dpi, the figure's own size: no cropping
    red = (img[..., 0] > 0.9) & (img[..., 1] < 0.2) & (img[..., 2] < 0.2)
    rows, cols = np.nonzero(red)
    ax_spec = _payload(h)["axes"][0]
    x0, y0, x1, y1 = ax_spec["bbox"]
    lo, hi = ax_spec["xlim"]
    tx = (np.log(x / lo) / np.log(hi / lo)) if xscale == "log" else (x - lo) / (hi - lo)
    want_col = (x0 + tx * (x1 - x0)) * img.shape[1]
    want_row = (1 - (y0 + y * (y1 - y0))) * img.shape[0]
    # the dot's centroid: antialiasing is symmetric, so within one pixel of the centre
    assert abs(cols.mean() + 0.5 - want_col) < 1.0 and abs(rows.mean() + 0.5 - want_row) < 1.0
    assert ax_spec["xscale"] == xscale


def test_grid_data_round_trip_and_notes_are_coded():
    notes = np.array([["coning", "stable", "coning"], ["stable", "stable", "coning"]])
    z = np.array([[0.1, np.nan, 0.3], [0.4, 0.5, 0.6]])
    fig, ax = plt.subplots()
    h = hover_figure(fig, {ax: _grid(z=z, notes=notes)}, alt='a "map" </script>')
    plt.close(fig)
    d = _payload(h)["axes"][0]["data"]
    assert d["z"] == [0.1, None, 0.3, 0.4, 0.5, 0.6]  # NaN has no JSON: none
    assert [d["words"][c] for c in d["notes"]] == list(notes.ravel())
    assert "&quot;map&quot; &lt;/script&gt;" in h._repr_html_()  # the alt text cannot end the markup
    assert h._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    assert h._repr_svg_() is None  # outside IPython no SVG is asked for
    fig, ax = plt.subplots()
    assert "<svg" in hover_figure(fig, {ax: _grid()}, svg=True)._repr_svg_()  # make reproduce's figNN.svg
    plt.close(fig)


@pytest.mark.parametrize("kw, match", [
    ({"x": [0.0, 0.0, 1.0]}, "Grid.x must be"), ({"y": [1.0]}, "Grid.y must be"),
    ({"z": np.zeros((3, 2))}, "shape"), ({"notes": [["a"]]}, "notes"), ({"digits": 0}, "digits"),
])  # fmt: skip
def test_grid_refuses_bad_input(kw, match):
    with pytest.raises(ValueError, match=match):
        _grid(**kw)


def test_lines_and_figure_refuse_bad_input():
    with pytest.raises(ValueError, match="at least one curve"):
        Lines({}, "x", "y")
    with pytest.raises(ValueError, match="one length"):
        Lines({"a": ([1, 2], [1])}, "x", "y")
    fig, ax = plt.subplots()
    other, oax = plt.subplots()
    with pytest.raises(ValueError, match="Axes of fig"):
        hover_figure(fig, {oax: _grid()})
    with pytest.raises(ValueError, match="Grid or Lines"):
        hover_figure(fig, {ax: [1, 2]})
    n = int(np.sqrt(MAX_VALUES)) + 1
    big = Grid(np.arange(n), np.arange(n), np.zeros((n, n)), "z", "x", "y")
    with pytest.raises(ValueError, match="MAX_VALUES"):
        hover_figure(fig, {ax: big})
    plt.close(fig)
    plt.close(other)
