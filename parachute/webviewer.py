"""The rerun web viewer embedded in the static book (an edge module, like ``viewer``).

``make book`` extracts rerun's version-matched web viewer from the installed rerun-sdk
(``tools/extract_webviewer.py``) into ``_static/rerun/`` of the built book, and the
``rerun_web`` Sphinx extension (``book/_ext``) copies there every recording that a page
embeds.  A notebook cell writes a recording with :func:`write_recording` and shows it
with :func:`embed`: an ``<iframe>`` on ``_static/rerun/index.html?url=recordings/NAME``.

The viewer is WebAssembly, which browsers refuse to load from ``file://``: serve the
book over HTTP (``make serve``).  On ``file://`` the frame is replaced by a short note
and the page's matplotlib still stands on its own.

The recordings written here carry their own blueprint: for each chosen run, a 3D view
whose origin moves with the run's body without rotating (``runs/<name>/follow``, logged
beside :mod:`parachute.viewer`'s entities), so the canopy, lines and payload stay in
view at a readable size while they cone; the world view of every path; the time series.
"""

from __future__ import annotations

import html
import os
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

__all__ = ["RECORDINGS_DIR", "VIEWER_PATH", "embed", "iframe_html", "write_recording"]

from .viewer import FOLLOW, _default_distance, tracking_blueprint  # noqa: E402,F401 - re-exported for callers

#: Where notebooks write recordings, relative to the notebook (``notebooks/_recordings``).
RECORDINGS_DIR = "_recordings"
#: The viewer inside the built book, relative to a page under ``notebooks/``.
VIEWER_PATH = "../_static/rerun/index.html"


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
                    directory: str | Path = RECORDINGS_DIR) -> Path:  # fmt: skip
    """Write a recording for the embedded viewer, with :func:`parachute.viewer.tracking_blueprint`.

    Parameters
    ----------
    runs : sequence of Trajectory, or mapping of str to Trajectory or DataFrame
        The runs, logged as by :func:`parachute.viewer.log_frames`; a sequence uses
        each trajectory's label as its name.
    name : str
        File name of the recording (``.rrd`` is added when missing).
    shape : (a, c), optional
        Canopy ellipsoid proportions (``Preset.canopy_shape``).
    follow : sequence of str, optional
        Runs that get a tracking 3D view (default: the first).
    distance : float, optional
        Initial eye distance from each tracked body [m] (default: 2.5 body lengths,
        the larger of ``z_cg`` and ``diameter``).
    params : mapping, optional
        ``{name: Parachute}`` for the body geometry when ``runs`` are DataFrames.
    directory : path
        Folder of the recording, relative to the working directory (the notebook's).

    Returns
    -------
    pathlib.Path
        The recording written.

    Raises
    ------
    ValueError
        If ``name`` is not a plain file name or ``follow`` names an unknown run.
    """
    from .io import atomic_path
    from .viewer import _default_distance, log_frames, tracking_blueprint

    if not name or Path(name).name != name:
        raise ValueError(f"name must be a plain file name, got {name!r}")
    if not name.endswith(".rrd"):
        name += ".rrd"
    frames, traj_params = _frames(runs)
    if not frames:
        raise ValueError("runs is empty")
    params = dict(params) if params is not None else traj_params
    if distance is None:
        distance = _default_distance(params)
    blueprint = tracking_blueprint(list(frames), follow, distance=distance)
    rec = log_frames(frames, None, params=params or None, shape=shape)  # logs the follow frames
    out = Path(directory) / name
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(out) as tmp:
        rec.save(str(tmp), default_blueprint=blueprint)
        rec.send_blueprint(blueprint, make_active=True, make_default=True)
        rec.flush()
        rec.disconnect()
    return out


def iframe_html(recording: str, *, height: int = 620, title: str = "rerun viewer",
                caption: str = "") -> str:
    """HTML of an ``<iframe>`` showing ``recording`` in the book's web viewer.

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

    Returns
    -------
    str
        The frame, a caption and a script that replaces the frame by a note on
        ``file://`` (browsers refuse WebAssembly there).
    """
    if Path(recording).name != recording:
        raise ValueError(f"recording must be a plain file name, got {recording!r}")
    if not int(height) > 0:
        raise ValueError(f"height must be > 0 px, got {height}")
    src = f"{VIEWER_PATH}?url=recordings/{recording}&persist=0&hide_welcome_screen"
    fid = "rerun-" + "".join(c if c.isalnum() else "-" for c in recording)
    src_a, title_a = html.escape(src, quote=True), html.escape(title, quote=True)
    lead = f"<p>{html.escape(caption)}</p>\n" if caption else ""
    return f"""<div class="rerun-embed" id="{fid}-box">
{lead}<iframe id="{fid}" class="rerun-viewer" src="{src_a}" title="{title_a}" width="100%"
 height="{int(height)}" style="border:1px solid #ccc; border-radius:4px" loading="eager"
 allow="fullscreen"></iframe>
<p class="rerun-caption"><small>Interactive rerun viewer (drag to orbit, scroll to zoom, the
timeline at the bottom plays the motion). It needs the book served over HTTP
(<code>make serve</code>); browsers refuse to load its WebAssembly from <code>file://</code>.
<a href="{src_a}" target="_blank" rel="noopener">Open full page</a>.</small></p>
<script>
if (window.location.protocol === "file:") {{
  document.getElementById("{fid}-box").innerHTML =
    "<p><em>The interactive 3D viewer needs the book served over HTTP " +
    "(<code>make serve</code>); the figure above shows the same runs.</em></p>";
}}
</script>
</div>"""


def embed(recording: str | Path, *, height: int = 620, title: str = "rerun viewer",
          caption: str = ""):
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
    return HTML(iframe_html(path.name, height=height, title=title, caption=caption))
