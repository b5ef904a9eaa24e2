"""The rerun web viewer embedded in the static book (an edge module, like ``viewer``).

``make book`` extracts rerun's version-matched web viewer from the installed rerun-sdk
(``tools/extract_webviewer.py``) into ``_static/rerun/`` of the built book, and the
``rerun_web`` Sphinx extension (``book/_ext``) copies there every recording that a page
embeds.  A notebook cell writes a recording with :func:`write_recording` and shows it
with :func:`embed`: an ``<iframe>`` on ``_static/rerun/index.html?url=recordings/NAME``.

The viewer is WebAssembly, which browsers refuse to load from ``file://``: serve the
book over HTTP (``make serve``).  On ``file://`` the frame is replaced by a short note
and the page's matplotlib still stands on its own.

The recordings written here carry their own blueprint, laid out for a reader
(:func:`reader_blueprint`): one large 3D view per compared run (at most two), each
titled with the run's name and following its body without rotating
(``runs/<name>/follow``, logged beside :mod:`parachute.viewer.rerun`'s entities), so the
canopy, lines and payload stay in view at a readable size while they cone; below them
the paths of every run and the two or three time series that carry the page's point,
each run in its own colour and under its own name.  Playback starts on load, looping,
at a speed that shows the whole run in about 20 s, so the coning is visible at once.

The page does not download the viewer (about 40 MB of WebAssembly) until the reader
asks for it: :func:`iframe_html` writes a poster with a button "Load the interactive 3D
viewer (N MB)" and a link to the full-page viewer; the ``<iframe>`` is created on click.
"""

from __future__ import annotations

import base64
import html
import io
import os
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

__all__ = ["RECORDINGS_DIR", "VIEWER_PATH", "READER_PLOTS", "MAX_TITLE_CHARS", "embed", "iframe_html", "reader_blueprint",
           "write_recording"]

from .rerun import FOLLOW, eye_distance, tracking_blueprint  # noqa: E402,F401 - re-exported for callers

#: Where notebooks write recordings, relative to the notebook (``notebooks/_recordings``).
RECORDINGS_DIR = "_recordings"
#: The viewer inside the built book, relative to a page under ``notebooks/``.
VIEWER_PATH = "../_static/rerun/index.html"
#: The time series a reader's blueprint shows by default, with their panel titles.
READER_PLOTS = {"cone_deg": "cone [°]", "omega_deg_s": "Ω [°/s]", "theta_deg": "θ [°]",
                "alpha_deg": "α [°]", "phi_deg": "φ [°]", "psi_deg": "ψ [°]", "V": "V [m/s]",
                "h": "h [m]"}  # fmt: skip
#: The most characters a view's title may have and still show whole in a 400 px page.  Each
#: view gets half the viewer's width (two followed runs side by side; the paths beside the
#: plots stacked), and at 400 px such a view showed 7 characters of its title and an ellipsis
#: ("with ap…", issue 34): 8 glyphs in all.
MAX_TITLE_CHARS = 8
#: One colour per run (matplotlib's tab10 without its orange, the canopy's colour).
RUN_COLORS = [(31, 119, 180), (44, 160, 44), (148, 103, 189), (214, 39, 40), (140, 86, 75),
              (227, 119, 194), (127, 127, 127), (23, 190, 207)]  # fmt: skip
#: Seconds that one loop of the playback lasts, about.
LOOP_SECONDS = 20.0
#: The built viewer's WebAssembly, for the size on the load button (absent before a build).
_WASM = Path(__file__).resolve().parents[2] / "_build" / ".rerun-web" / "rerun" / "re_viewer_bg.wasm"


def _speed(duration: float) -> float:
    """A playback speed from 1, 2, 5, 10, 20, ... that plays ``duration`` s in about 20 s."""
    want = max(float(duration), 0.0) / LOOP_SECONDS
    for s in (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000):
        if s >= 0.8 * want:
            return float(s)
    return 1000.0


def reader_blueprint(names: Sequence[str], follow: Sequence[str] | None = None, *, distance: float = 60.0,
                     plots: Sequence[str] = ("cone_deg", "omega_deg_s"), duration: float | None = None):  # fmt: skip
    """A blueprint for a page: large following 3D views, the paths and a few plots.

    Parameters
    ----------
    names : sequence of str
        Run names as given to :func:`write_recording` (readable; the entity paths are
        derived from them as :mod:`parachute.viewer.rerun` does).
    follow : sequence of str, optional
        Runs that get a large 3D view tracking their body, at most two (default: the
        first two runs).
    distance : float
        Initial eye distance from each tracked body [m].
    plots : sequence of str
        Columns of :data:`READER_PLOTS` shown as time series, every run in each.
    duration : float, optional
        Length of the runs [s]; sets the playback speed (about 20 s a loop).  Without
        it playback runs at 1x.

    Returns
    -------
    rerun.blueprint.Blueprint

    Raises
    ------
    ValueError
        For an unknown run or plot, more than two followed runs, a followed run whose name
        (its view's title) is longer than :data:`MAX_TITLE_CHARS`, or a distance that is not
        positive.
    """
    import rerun.blueprint as rrb

    from .rerun import entity_path

    names = list(names)
    follow = names[:2] if follow is None else list(follow)
    unknown = sorted(set(follow) - set(names))
    if unknown:
        raise ValueError(f"follow: {unknown} not among the runs {names}")
    if not 1 <= len(follow) <= 2:
        raise ValueError(f"follow: one or two runs (large views), got {len(follow)}")
    long = [n for n in follow if len(n) > MAX_TITLE_CHARS]
    if long:
        raise ValueError(f"follow: the run names {long} title their views and must be at most {MAX_TITLE_CHARS} "
                         "characters to show whole at 400 px; name the runs shortly and say in the caption what "
                         "each is")  # fmt: skip
    bad = [c for c in plots if c not in READER_PLOTS]
    if bad or not plots:
        raise ValueError(f"plots: {bad or 'none'}; choose from {sorted(READER_PLOTS)}")
    d = float(distance)
    if not d > 0:
        raise ValueError(f"distance must be > 0 m, got {distance}")
    # behind, to the side and above (NED), at 0.65 of the tracking view's distance: the
    # canopy fills about a third of a view's height, the payload still in frame
    offset = (np.array([-0.8, -0.6, -0.45]) * 0.65 * d).tolist()
    views = []
    for n in follow:
        e = entity_path(n)
        views.append(rrb.Spatial3DView(
            origin=f"runs/{e}/{FOLLOW}", name=n,
            contents=[f"runs/{e}/body/**", f"runs/{e}/payload/**", f"runs/{e}/riser", f"runs/{e}/velocity"],
            eye_controls=rrb.EyeControls3D(kind=rrb.Eye3DKind.Orbital, position=offset, look_target=[0.0, 0.0, 0.0]),
        ))  # fmt: skip
    series = [
        rrb.TimeSeriesView(origin="plots", name=READER_PLOTS[c], contents=[f"plots/{entity_path(n)}/{c}" for n in names],
                           plot_legend=rrb.PlotLegend(visible=False))  # fmt: skip  (the legend hid curves)
        for c in plots
    ]
    paths = [f"runs/{entity_path(n)}/{part}" for n in names for part in ("trail", "label")]
    world = rrb.Spatial3DView(origin="runs", name="paths", contents=paths)
    speed = 1.0 if duration is None else _speed(duration)
    return rrb.Blueprint(
        # the paths beside the plots stacked: every view half the width, so its title shows whole
        rrb.Vertical(rrb.Horizontal(*views), rrb.Horizontal(world, rrb.Vertical(*series)), row_shares=[3, 2]),
        rrb.TimePanel(state="collapsed", play_state="Playing", loop_mode="All", playback_speed=speed),
        collapse_panels=True,
    )


def _label_runs(rec, frames: Mapping[str, pd.DataFrame], plots: Sequence[str]) -> None:
    """Give every run its colour and readable name: trail, start label, plot series."""
    import rerun as rr

    from .rerun import PLOT_COLUMNS, entity_path

    for i, (name, df) in enumerate(frames.items()):
        e, color = entity_path(name), RUN_COLORS[i % len(RUN_COLORS)]
        # the same path parachute.viewer.rerun draws (NED, the start's altitude as zero), coloured
        pos = np.column_stack([df["north"], df["east"], -(df["h"] - df["h"].iloc[0])]).astype(float)
        rec.log(f"runs/{e}/trail", rr.LineStrips3D([pos], colors=[color]), static=True)
        # each run's name at its own point along its path (runs that end together would stack at the end)
        at = pos[int((0.35 + 0.5 * (i + 1) / (len(frames) + 1)) * (len(pos) - 1))]
        rec.log(f"runs/{e}/label", rr.Points3D([at], colors=[color], radii=[0.5], labels=[name]),
                static=True)  # fmt: skip
        for col in PLOT_COLUMNS:
            if col in df.columns:
                rec.log(f"plots/{e}/{col}", rr.SeriesLines(colors=[color], names=[name], widths=[2.0]),
                        static=True)  # fmt: skip


def _frames(runs) -> tuple[dict[str, pd.DataFrame], dict[str, object]]:
    """``{name: DataFrame}`` and ``{name: Parachute}`` from frames or Trajectory objects."""
    items = runs.items() if isinstance(runs, Mapping) else ((None, tr) for tr in runs)
    frames, params = {}, {}
    for i, (name, run) in enumerate(items):
        if isinstance(run, pd.DataFrame):
            frames[name if name is not None else f"run{i}"] = run
            continue
        name = name if name is not None else (run.label or f"run{i}")
        frames[name] = run.to_frame()
        params[name] = run.params
    return frames, params


def write_recording(runs, name: str, *, shape: tuple[float, float] | None = None,
                    follow: Sequence[str] | None = None, distance: float | None = None,
                    params: Mapping[str, object] | None = None,
                    directory: str | Path = RECORDINGS_DIR,
                    plots: Sequence[str] = ("cone_deg", "omega_deg_s")) -> Path:  # fmt: skip
    """Write a recording for the embedded viewer, laid out by :func:`reader_blueprint`.

    Parameters
    ----------
    runs : sequence of Trajectory, or mapping of str to Trajectory or DataFrame
        The runs, logged as by :func:`parachute.viewer.rerun.log_frames`; a sequence uses
        each trajectory's label as its name.
    name : str
        File name of the recording (``.rrd`` is added when missing).
    shape : (a, c), optional
        Canopy ellipsoid proportions (``Preset.canopy_shape``).
    follow : sequence of str, optional
        Runs that get a large tracking 3D view, one or two (default: the first two).
    distance : float, optional
        Initial eye distance from each tracked body [m] (default: 2.5 body lengths,
        the larger of ``z_cg`` and ``diameter``).
    params : mapping, optional
        ``{name: Parachute}`` for the body geometry when ``runs`` are DataFrames.
    directory : path
        Folder of the recording, relative to the working directory (the notebook's).
    plots : sequence of str
        Time series shown under the 3D views (keys of :data:`READER_PLOTS`).

    Returns
    -------
    pathlib.Path
        The recording written.

    Raises
    ------
    ValueError
        If ``name`` is not a plain file name, ``follow`` names an unknown run or more
        than two, or ``plots`` an unknown column.
    """
    from ..io.files import atomic_path
    from .rerun import eye_distance, log_frames

    if not name or Path(name).name != name:
        raise ValueError(f"name must be a plain file name, got {name!r}")
    if not name.endswith(".rrd"):
        name += ".rrd"
    frames, traj_params = _frames(runs)
    if not frames:
        raise ValueError("runs is empty")
    params = dict(params) if params is not None else traj_params
    if distance is None:
        distance = eye_distance(params, frames)
    duration = max(float(df["t"].iloc[-1] - df["t"].iloc[0]) for df in frames.values())
    blueprint = reader_blueprint(list(frames), follow, distance=distance, plots=plots, duration=duration)
    rec = log_frames(frames, None, params=params or None, shape=shape)  # logs the follow frames
    _label_runs(rec, frames, plots)
    out = Path(directory) / name
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(out) as tmp:
        rec.save(str(tmp), default_blueprint=blueprint)
        rec.send_blueprint(blueprint, make_active=True, make_default=True)
        rec.flush()
        rec.disconnect()
    return out


def iframe_html(recording: str, *, height: int = 620, title: str = "rerun viewer",
                caption: str = "", size_mb: float | None = None, still: bytes | None = None) -> str:
    """HTML of the book's web viewer on ``recording``, loaded when the reader asks.

    Parameters
    ----------
    recording : str
        File name of the recording (as copied to ``_static/rerun/recordings/``).
    height : int
        Frame height [px].
    title : str
        Accessible title of the frame.
    caption : str
        A sentence shown above the frame (plain text).
    size_mb : float, optional
        What loading the viewer downloads [MB], shown on the button.
    still : bytes, optional
        A PNG of the same runs, shown on the poster behind the button (inline, so
        nothing is fetched for it).

    Returns
    -------
    str
        A poster of the frame's size (on the still, if given) with a button that creates the ``<iframe>`` (so
        nothing of the viewer is fetched before the click), a link to the full-page
        viewer, and a script that replaces both by a note on ``file://`` (browsers
        refuse WebAssembly there).

    Raises
    ------
    ValueError
        If ``recording`` is not a plain file name, ``height`` is not positive or
        ``size_mb`` is negative.
    """
    if Path(recording).name != recording:
        raise ValueError(f"recording must be a plain file name, got {recording!r}")
    if not int(height) > 0:
        raise ValueError(f"height must be > 0 px, got {height}")
    if size_mb is not None and not float(size_mb) >= 0:
        raise ValueError(f"size_mb must be >= 0 MB, got {size_mb}")
    src = f"{VIEWER_PATH}?url=recordings/{recording}&persist=0&hide_welcome_screen"
    fid = "rerun-" + "".join(c if c.isalnum() else "-" for c in recording)
    src_a, title_a = html.escape(src, quote=True), html.escape(title, quote=True)
    lead = f"<p>{html.escape(caption)}</p>\n" if caption else ""
    size = f" ({float(size_mb):.0f} MB)" if size_mb is not None else ""
    if still is not None and not bytes(still[:8]) == b"\x89PNG\r\n\x1a\n":
        raise ValueError("still must be PNG bytes")
    backdrop = ""
    if still is not None:
        data = base64.b64encode(bytes(still)).decode("ascii")
        backdrop = (f"background-image: linear-gradient(rgba(20, 22, 28, 0.35), rgba(20, 22, 28, 0.55)), "
                    f"url(data:image/png;base64,{data}); background-size: contain; background-repeat: no-repeat; "
                    f"background-position: center; background-color: #fff;")  # fmt: skip
    return f"""<div class="rerun-embed" id="{fid}-box">
{lead}<div class="rerun-poster" id="{fid}-poster" data-src="{src_a}" data-title="{title_a}"
 data-height="{int(height)}" style="height:{int(height)}px;{backdrop}">
<button type="button" class="rerun-load" id="{fid}-load">&#9654; Load the interactive 3D viewer{size}</button>
<p class="rerun-poster-note">Nothing is downloaded until you click. Then drag to orbit, scroll to
zoom; the motion plays on its own, and the timeline at the bottom pauses or scrubs it.</p>
</div>
<p class="rerun-caption"><small>Interactive rerun viewer. It needs the book served over HTTP
(<code>make serve</code>); browsers refuse to load its WebAssembly from <code>file://</code>.
<a href="{src_a}" target="_blank" rel="noopener">Open it full page</a>.</small></p>
<script>
(function () {{
  var box = document.getElementById("{fid}-box");
  if (window.location.protocol === "file:") {{
    box.innerHTML = "<p><em>The interactive 3D viewer needs the book served over HTTP " +
      "(<code>make serve</code>); the figure above shows the same runs.</em></p>";
    return;
  }}
  document.getElementById("{fid}-load").addEventListener("click", function () {{
    var poster = document.getElementById("{fid}-poster");
    var frame = document.createElement("iframe");
    frame.id = "{fid}";
    frame.className = "rerun-viewer";
    frame.src = poster.dataset.src;
    frame.title = poster.dataset.title;
    frame.width = "100%";
    frame.height = poster.dataset.height;
    frame.allow = "fullscreen";
    frame.style.border = "1px solid #ccc";
    frame.style.borderRadius = "4px";
    poster.replaceWith(frame);
  }});
}})();
</script>
</div>"""


def embed(recording: str | Path, *, height: int = 680, title: str = "rerun viewer",
          caption: str = "", size_mb: float | None = None, still=None):
    """The web viewer showing ``recording``, for a notebook cell of the static book.

    Parameters
    ----------
    recording : path
        A recording written by :func:`write_recording` (under ``_recordings/``).
    height : int
        Frame height [px].
    title : str
        Accessible title of the frame.
    caption : str
        A sentence shown above the frame (plain text).
    size_mb : float, optional
        The download shown on the load button [MB] (default: the recording plus the
        built viewer's WebAssembly, when the viewer has been extracted).
    still : matplotlib.figure.Figure, optional
        A still of the same runs for the poster (drawn once to PNG).

    Returns
    -------
    IPython.display.HTML or IPython.display.Markdown
        The frame when ``PARACHUTE_STATIC`` is set (the book build; its ``rerun_web``
        extension copies the recording next to the viewer), else a one-line note: a
        live session has no built viewer to point at.

    Raises
    ------
    FileNotFoundError
        If the recording does not exist.
    """
    from IPython.display import HTML, Markdown

    path = Path(recording)
    if not path.is_file():
        raise FileNotFoundError(f"no recording at {path}: write it with write_recording() first")
    if not os.environ.get("PARACHUTE_STATIC"):
        return Markdown(f"*The static book embeds the web viewer here; in a live session open "
                        f"`{path}` with `rerun`, or see the inline viewer above.*")  # fmt: skip
    if size_mb is None and _WASM.is_file():
        size_mb = (path.stat().st_size + _WASM.stat().st_size) / 1e6
    png = None
    if still is not None:
        buf = io.BytesIO()
        still.savefig(buf, format="png", dpi=110)
        png = buf.getvalue()
    return HTML(iframe_html(path.name, height=height, title=title, caption=caption, size_mb=size_mb, still=png))
