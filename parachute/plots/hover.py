"""Figures that show their values under the pointer: a matplotlib PNG plus the data it draws.

The book's readers want a map's value at a point, or a curve's, without reading it off a
colour bar (issue 34).  :func:`hover_figure` keeps the figure a matplotlib PNG (so the
PDF and the notebook show it as before) and adds, per axes, the data drawn there and the
axes' place in the image.  The book's script (``book/_static/parachute.js``) turns the
pointer's place into data coordinates (linear or logarithmic axes) and shows the nearest
grid cell's or curve point's values in a tooltip; without the script the figure is a plain
image.  Nothing is fetched: the image is inline, as the other figures' are.

Why not plotly or bokeh: either would ship a megabyte-sized library into every page or
fetch it from the web (the book must build and read offline), and would replace the
matplotlib figures the PDF and the notebooks show.  The layer here is a few lines of
data per axes.
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

__all__ = ["Grid", "Lines", "HoverFigure", "hover_figure", "MAX_VALUES"]

#: The most numbers one figure may carry for the pointer (a 100 x 100 map with two layers is
#: 20,000): the page stays light, and a larger grid is refused rather than thinned silently.
MAX_VALUES = 60_000


def _finite_list(values, digits: int) -> list:
    """Values rounded to ``digits`` significant digits for the page, None for non-finite."""
    out = []
    for v in np.asarray(values, dtype=float).ravel():
        out.append(float(f"{v:.{digits}g}") if math.isfinite(v) else None)
    return out


@dataclass(frozen=True)
class Grid:
    """A map's values on a grid: the value of the cell nearest the pointer is shown.

    Attributes
    ----------
    x, y : array_like
        Grid coordinates along the axes (n and m values, increasing).
    z : array_like, shape (m, n)
        The value at each point (rows along ``y``); NaN where there is none.
    label : str
        What ``z`` is, with its unit, in plain text ("minimum C_Nα [1/deg]").
    x_label, y_label : str
        The axes' quantities in plain text, with units.
    notes : array_like of str, shape (m, n), optional
        A word per point shown beside the value (a verdict such as "coning").
    digits : int
        Significant digits shown (default 4).
    missing : str
        What a point without a value (NaN) shows instead of it (default "no value").
    """

    x: Sequence[float]
    y: Sequence[float]
    z: Sequence
    label: str
    x_label: str
    y_label: str
    notes: Sequence | None = None
    digits: int = 4
    missing: str = "no value"

    def __post_init__(self):
        x, y = np.asarray(self.x, float), np.asarray(self.y, float)
        z = np.asarray(self.z, float)
        for name, v in (("x", x), ("y", y)):
            if v.ndim != 1 or v.size < 2 or not np.all(np.isfinite(v)) or not np.all(np.diff(v) > 0):
                raise ValueError(f"Grid.{name} must be at least 2 finite, increasing values, got {v.size}")
        if z.shape != (y.size, x.size):
            raise ValueError(f"Grid.z must have the shape (len(y), len(x)) = {(y.size, x.size)}, got {z.shape}")
        if self.notes is not None and np.shape(self.notes) != z.shape:
            raise ValueError(f"Grid.notes must have z's shape {z.shape}, got {np.shape(self.notes)}")
        if not 1 <= int(self.digits) <= 17:
            raise ValueError(f"Grid.digits must be in 1..17, got {self.digits!r}")

    @property
    def size(self) -> int:
        """How many numbers the layer carries to the page."""
        return int(np.size(self.x) + np.size(self.y) + np.size(self.z))

    def data(self) -> dict:
        """The layer as the page's script reads it (plain JSON types)."""
        out = {"kind": "grid", "x": _finite_list(self.x, 10), "y": _finite_list(self.y, 10),
               "z": _finite_list(self.z, self.digits), "label": self.label, "xLabel": self.x_label,
               "yLabel": self.y_label, "missing": self.missing}  # fmt: skip
        if self.notes is not None:
            # each distinct word once, then one index per point
            words, codes = np.unique(np.asarray(self.notes).astype(str).ravel(), return_inverse=True)
            out["words"], out["notes"] = [str(w) for w in words], [int(c) for c in codes]
        return out


@dataclass(frozen=True)
class Lines:
    """Curves: the point nearest the pointer (within a few pixels) is shown with its curve's name.

    Attributes
    ----------
    series : mapping of str to (x, y)
        Each curve's name and its points.
    x_label, y_label : str
        The axes' quantities in plain text, with units.
    digits : int
        Significant digits shown (default 4).
    """

    series: dict
    x_label: str
    y_label: str
    digits: int = 4

    def __post_init__(self):
        if not self.series:
            raise ValueError("Lines.series must name at least one curve")
        for name, (x, y) in self.series.items():
            if np.shape(x) != np.shape(y) or np.ndim(x) != 1 or np.size(x) < 1:
                raise ValueError(f"Lines.series[{name!r}]: x and y must be 1-D of one length, got "
                                 f"{np.shape(x)} and {np.shape(y)}")  # fmt: skip
        if not 1 <= int(self.digits) <= 17:
            raise ValueError(f"Lines.digits must be in 1..17, got {self.digits!r}")

    @property
    def size(self) -> int:
        """How many numbers the layer carries to the page."""
        return int(sum(2 * np.size(x) for x, _ in self.series.values()))

    def data(self) -> dict:
        """The layer as the page's script reads it (plain JSON types)."""
        return {"kind": "lines", "xLabel": self.x_label, "yLabel": self.y_label,
                "series": [{"name": str(k), "x": _finite_list(x, self.digits + 2), "y": _finite_list(y, self.digits)}
                           for k, (x, y) in self.series.items()]}  # fmt: skip


@dataclass(frozen=True)
class HoverFigure:
    """A figure as the book shows it: the PNG and, per axes, its place and its data.

    ``_repr_html_`` and ``_repr_png_`` make it displayable and ``myst_nb.glue``-able like a
    Figure; the HTML is an ``<img>`` in a ``div.pc-hover`` with the data as JSON.

    Attributes
    ----------
    png : bytes
        The figure rendered at twice its dpi (sharp on HiDPI screens).
    width, height : float
        Its size at 1x [CSS px].
    axes : list of dict
        Per axes: ``bbox`` (x0, y0, x1, y1 as fractions of the image, origin bottom left),
        ``xlim``, ``ylim``, ``xscale``, ``yscale`` and the layer's ``data``.
    alt : str
        The image's text alternative.
    svg : str or None
        The figure as SVG, where the notebook's inline backend asks for SVG figures too
        (``make reproduce`` does, to write ``figNN.svg``); None otherwise.
    """

    png: bytes
    width: float
    height: float
    axes: list = field(default_factory=list)
    alt: str = ""
    svg: str | None = None

    def _repr_png_(self) -> bytes:
        return self.png

    def _repr_svg_(self) -> str | None:
        return self.svg

    def _repr_html_(self) -> str:
        b64 = base64.b64encode(self.png).decode("ascii")
        data = json.dumps({"axes": self.axes}, separators=(",", ":"), allow_nan=False)
        # "</" cannot end the script early: JSON allows "<\/"
        data = data.replace("</", "<\\/")
        return (f'<div class="pc-hover" style="max-width:{self.width:.0f}px">'
                f'<img src="data:image/png;base64,{b64}" width="{self.width:.0f}" alt="{html.escape(self.alt)}">'
                f'<script type="application/json" class="pc-hover-data">{data}</script>'
                '<div class="pc-hover-tip" role="status" aria-live="polite" hidden></div></div>')  # fmt: skip


def _svg_wanted() -> bool:
    """Whether the running IPython's inline backend renders figures as SVG too."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython comes with the book's extras
        return False
    ip = get_ipython()
    if ip is None:
        return False
    formats = ip.config.get("InlineBackend", {}).get("figure_formats", ())
    return "svg" in set(formats) if isinstance(formats, (set, list, tuple, frozenset)) else False


def hover_figure(fig, layers: dict, *, alt: str = "", svg: bool | None = None) -> HoverFigure:
    """The figure ``fig`` with the data of its axes for the pointer.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A drawn figure (use constrained or tight layout; it is saved at its own size,
        without cropping, so the axes' places stay where they are measured).
    layers : mapping of matplotlib.axes.Axes to Grid or Lines
        The data each axes shows.
    alt : str
        The image's text alternative.
    svg : bool, optional
        Also keep the figure as SVG (default: where the running IPython's inline backend
        renders SVG figures, as ``make reproduce`` configures it).

    Returns
    -------
    HoverFigure

    Raises
    ------
    ValueError
        For an axes that is not ``fig``'s, a layer that is neither Grid nor Lines, or more
        than :data:`MAX_VALUES` numbers in all.
    """
    total = 0
    for ax, layer in layers.items():
        if getattr(ax, "figure", None) is not fig:
            raise ValueError("layers: every key must be an Axes of fig")
        if not isinstance(layer, (Grid, Lines)):
            raise ValueError(f"layers: a layer must be a Grid or Lines, got {type(layer).__name__}")
        total += layer.size
    if total > MAX_VALUES:
        raise ValueError(f"layers: {total} numbers for the pointer, more than MAX_VALUES = {MAX_VALUES}; "
                         "pass a coarser grid")  # fmt: skip
    buf = io.BytesIO()
    dpi = fig.dpi
    # no bbox_inches="tight": the image must be the figure as laid out, or the boxes move.
    # The axes' places are read after the save, as the layout engine placed them for it
    # (a layout at another dpi rounds text extents differently).
    fig.savefig(buf, format="png", dpi=2 * dpi)
    axes = []
    for ax, layer in layers.items():
        box = ax.get_position()
        axes.append({"bbox": [float(box.x0), float(box.y0), float(box.x1), float(box.y1)],
                     "xlim": list(map(float, ax.get_xlim())), "ylim": list(map(float, ax.get_ylim())),
                     "xscale": ax.get_xscale(), "yscale": ax.get_yscale(), "data": layer.data()})  # fmt: skip
    w, h = fig.get_size_inches() * dpi
    vector = None
    if _svg_wanted() if svg is None else svg:
        sbuf = io.StringIO()
        fig.savefig(sbuf, format="svg")
        vector = sbuf.getvalue()
    return HoverFigure(buf.getvalue(), float(w), float(h), axes, alt, vector)
