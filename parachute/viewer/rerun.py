"""3D coning and pitching in the rerun viewer (optional extra ``[viz]``).

Only this module imports ``rerun``.  A recording holds, per run, under
``runs/<name>/``:

* ``world`` axes declared north-east-down (``ViewCoordinates.FRD``: x forward =
  north, y right = east, z down), so "down" is down in the viewer;
* ``body``: a transform per sample (translation = NED position of O, rotation =
  the 3-2-1 attitude as an xyzw quaternion, rerun's order), with children drawn
  from the run's parameters: the canopy shell (an ellipsoid of semi-axes a, a, c;
  for presets without Table 6 shape, a hemisphere-like shell of diameter D_P),
  the suspension lines to the payload, the payload (to scale: the sphere of the system's
  split, :func:`parachute.systems.twobody.payload_sphere`), and body axes;
* ``velocity``: the velocity vector of O in NED;
* ``trail``: the path so far (static line strip);
* for a two-body run (a frame with :data:`parachute.integrate.simulate.PAYLOAD_COLUMNS`):
  ``payload``, a transform per sample (translation = the payload's centre, rotation
  = its own quaternion) with the payload drawn as its child; ``riser``, the line
  from the confluence to the payload's centre, per sample; and the suspension lines
  of ``body`` run to the confluence instead of z_CG.  Everything comes from the
  frame's columns, so a live run and a file read back draw the same;
* ``plots/<name>``: φ, θ, ψ, α, cone angle, Ω, V, h, one sample per output row,
  on the timeline ``time`` (seconds).

A blueprint puts the 3D view beside the time series.
"""

from __future__ import annotations

import importlib.util
import math
import os
from pathlib import Path
from typing import Mapping

import numpy as np
import pandas as pd
import rerun as rr
import rerun.blueprint as rrb
from scipy.spatial.transform import Rotation

from ..io.files import atomic_path

__all__ = [
    "attitude_quaternions", "log_frames", "log_trajectories", "show_inline", "PLOT_COLUMNS", "TIMELINE",
    "check_spawn", "ViewerUnavailable", "tracking_blueprint", "FOLLOW", "entity_path", "eye_distance",
]  # fmt: skip

TIMELINE = "time"
#: Columns plotted, with their panel names.
PLOT_COLUMNS = {
    "phi_deg": "phi [deg]", "theta_deg": "theta [deg]", "psi_deg": "psi [deg]",
    "alpha_deg": "alpha [deg]", "cone_deg": "cone [deg]", "omega_deg_s": "Omega [deg/s]",
    "V": "V [m/s]", "h": "h [m]",
}  # fmt: skip


def attitude_quaternions(phi, theta, psi) -> np.ndarray:
    """Body-to-NED rotations of 3-2-1 Euler angles [rad] as (x, y, z, w) quaternions.

    Parameters
    ----------
    phi, theta, psi : array_like
        Roll, pitch and yaw [rad].

    Returns
    -------
    numpy.ndarray, shape (n, 4)

    ``scipy``'s ``as_quat`` is scalar-last, which is rerun's order.
    """
    return Rotation.from_euler("ZYX", np.column_stack([psi, theta, phi])).as_quat()


class ViewerUnavailable(RuntimeError):
    """The rerun viewer cannot be opened here (not installed, or no display)."""


def _viewer_executable() -> str:
    """The ``rerun`` viewer: on the PATH, else beside this Python (an unactivated venv)."""
    import shutil
    import sys

    found = shutil.which("rerun")
    if found:
        return found
    beside = Path(sys.executable).parent / "rerun"
    if beside.is_file() and os.access(beside, os.X_OK):
        return str(beside)
    raise ViewerUnavailable("the rerun viewer is not installed: no 'rerun' executable on the PATH (pip install rerun-sdk)")


def check_spawn(environ: Mapping[str, str] | None = None, platform: str | None = None) -> str:
    """Check, before any work, that a viewer can be opened; return its executable.

    Parameters
    ----------
    environ : mapping, optional
        The environment to look for a display in (default ``os.environ``).
    platform : str, optional
        ``sys.platform`` (default the running one).

    Returns
    -------
    str
        The path of the ``rerun`` executable.

    Raises
    ------
    ViewerUnavailable
        If no viewer is installed, or (on Linux) neither ``DISPLAY`` nor
        ``WAYLAND_DISPLAY`` is set, or no X server answers at ``DISPLAY``, so that a
        viewer could not show a window.
    """
    import sys

    environ = os.environ if environ is None else environ
    platform = sys.platform if platform is None else platform
    if platform.startswith("linux") and not (environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY")):
        raise ViewerUnavailable("no display: neither DISPLAY nor WAYLAND_DISPLAY is set, so no viewer window can open")
    exe = _viewer_executable()
    if platform.startswith("linux") and environ.get("DISPLAY") and not environ.get("WAYLAND_DISPLAY"):
        why = _x_server_missing(environ["DISPLAY"])
        if why:
            raise ViewerUnavailable(f"no display: DISPLAY={environ['DISPLAY']!r} {why}, so no viewer window can open")
    return exe


def _x_server_missing(display: str) -> str:
    """Why no X server answers at ``display`` (``""`` when one does): a socket connect, 1 s at most."""
    import re
    import socket

    m = re.fullmatch(r"(?:(?P<host>[^:/]*)/?)?(?:unix)?:(?P<num>\d+)(?:\.\d+)?", display.strip())
    if m is None:
        return "is not of the form [HOST]:N[.S]"
    host, num = m.group("host") or "", int(m.group("num"))
    if host in ("", "unix"):
        path = f"/tmp/.X11-unix/X{num}"
        for address in (path, "\0" + path):  # the file, then Linux's abstract socket of the same name
            with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sock:
                sock.settimeout(1.0)
                try:
                    sock.connect(address)
                    return ""
                except OSError:
                    continue
        return f"has no X server listening (no socket {path})"
    try:
        with socket.create_connection((host, 6000 + num), timeout=1.0):
            return ""
    except OSError as exc:
        return f"has no X server answering on {host}:{6000 + num} ({exc.strerror or exc})"


def _geometry(params, shape: tuple[float, float] | None):
    """Canopy semi-axes (a, c), the payload's distance below O and its radius [m].

    The payload is the sphere of the system's split (:func:`parachute.systems.twobody.payload_sphere`):
    drawn to scale, at its centre d = (I_yy − I_zz) / K_1 below O.  A parameter set with no
    such split (its payload is no sphere) draws a marker cube at z_CG instead, sized for
    visibility (0.06 a + 0.3 m), not to scale: the radius returned is then None.
    """
    from ..systems.twobody import payload_sphere

    d = params.diameter
    if shape is None:
        a, c = d / 2, 0.35 * d  # a shallow shell of the projected diameter
    else:
        a0, c0 = shape
        a, c = d / 2, d / 2 * c0 / a0  # the given proportions at the run's D_P
    sphere = payload_sphere(params)
    if sphere is None:
        return a, c, params.z_cg, None
    return a, c, sphere[0], sphere[1]


def entity_path(name: str) -> str:
    """A run's name as a rerun entity path component (letters, digits, ``-`` and ``_``).

    Parameters
    ----------
    name : str

    Returns
    -------
    str
        ``"run"`` for a name with nothing left.
    """
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name).strip("_") or "run"


#: Child of ``runs/<name>`` that moves with the body's origin O without rotating: the
#: origin of the tracking views, so the eye follows the parachute in north-east-down axes.
FOLLOW = "follow"


def eye_distance(params: Mapping[str, object], frames: Mapping[str, pd.DataFrame] | None = None) -> float:
    """An eye distance [m] that shows canopy, lines and payload: a few body lengths.

    A two-body frame adds its O-to-payload length.

    Parameters
    ----------
    params : mapping
        ``{run: Parachute or None}``.
    frames : mapping, optional
        ``{run: trajectory table}``.

    Returns
    -------
    float
        [m].
    """
    sizes = [max(abs(p.z_cg), p.diameter) for p in params.values() if p is not None]
    for df in (frames or {}).values():
        pose = _payload_pose(df)
        if pose is not None:
            o = np.column_stack([df["north"], df["east"], -df["h"]])
            sizes.append(float(np.max(np.linalg.norm(pose["center"] - o, axis=1))))
    return 2.5 * max(sizes) if sizes else 60.0


def tracking_blueprint(names: Sequence[str], follow: Sequence[str] | None = None, *,
                       distance: float = 60.0):  # fmt: skip
    """A blueprint: 3D views that follow runs, the world view, and the time series.

    Parameters
    ----------
    names : sequence of str
        Run names as logged by :func:`parachute.viewer.rerun.log_frames` (``runs/<name>``).
    follow : sequence of str, optional
        Runs that get a 3D view tracking their body (default: the first run).
    distance : float
        Initial eye distance from the tracked body [m]; a few times the canopy-to-payload
        length reads well.

    Returns
    -------
    rerun.blueprint.Blueprint
    """
    names = [entity_path(n) for n in names]
    follow = names[:1] if follow is None else [entity_path(n) for n in follow]
    unknown = sorted(set(follow) - set(names))
    if unknown:
        raise ValueError(f"follow: {unknown} not among the runs {names}")
    d = float(distance)
    if not d > 0:
        raise ValueError(f"distance must be > 0 m, got {distance}")
    # eye offset in the run's north-east-down axes: behind, to the side and above
    offset = np.array([-0.8, -0.6, -0.45]) * d
    tracking = [
        rrb.Spatial3DView(
            origin=f"runs/{n}/{FOLLOW}", name=f"following {n}",
            contents=[f"runs/{n}/body/**", f"runs/{n}/payload/**", f"runs/{n}/riser", f"runs/{n}/velocity"],
            eye_controls=rrb.EyeControls3D(
                kind=rrb.Eye3DKind.Orbital, position=offset.tolist(), look_target=[0.0, 0.0, 0.0],
            ),
        )  # fmt: skip
        for n in follow
    ]
    plots = rrb.Grid(
        *[
            rrb.TimeSeriesView(origin="plots", name=label,
                               contents=[f"plots/{n}/{col}" for n in names])  # fmt: skip
            for col, label in PLOT_COLUMNS.items()
        ]
    )
    world = rrb.Spatial3DView(origin="runs", name="world (NED)")
    left = rrb.Vertical(rrb.Horizontal(*tracking), world, row_shares=[3, 2])
    return rrb.Blueprint(
        rrb.Horizontal(left, plots, column_shares=[3, 2]),
        rrb.TimePanel(state="collapsed"),
        collapse_panels=True,
    )


def _log_follow_frames(rec, frames: Mapping[str, pd.DataFrame]) -> None:
    """Log ``runs/<name>/follow``: the translation of ``runs/<name>/body``, no rotation."""
    for name, df in frames.items():
        t = df["t"].to_numpy(float)
        # the same NED position of O that parachute.viewer.rerun gives runs/<name>/body
        pos = np.column_stack([df["north"], df["east"], -(df["h"] - df["h"].iloc[0])])
        rec.send_columns(f"runs/{entity_path(name)}/{FOLLOW}",
                         indexes=[rr.TimeColumn(TIMELINE, duration=t)],
                         columns=rr.Transform3D.columns(translation=pos))  # fmt: skip


def log_frames(
    runs: Mapping[str, pd.DataFrame],
    path: str | Path | None = None,
    *,
    params: Mapping[str, object] | None = None,
    shape: tuple[float, float] | None = None,
    spawn: bool = False,
    application_id: str = "parachute",
) -> rr.RecordingStream:
    """Log trajectories given as DataFrames (``Trajectory.to_frame`` columns).

    A frame with :data:`~parachute.integrate.simulate.PAYLOAD_COLUMNS` (a two-body run, live or
    read back with :func:`parachute.io.files.read_trajectory`) poses its payload on its
    own, hanging from the riser at the confluence, all from its columns.

    Parameters
    ----------
    runs : mapping
        ``{name: DataFrame}``; each becomes ``runs/<name>``.
    path : path, optional
        Write the recording here (atomically).
    params : mapping, optional
        ``{name: Parachute}`` for the body geometry (else a generic canopy).
    shape : (a, c), optional
        Canopy ellipsoid proportions (Table 6).
    spawn : bool
        Also open a viewer.
    application_id : str
        The recording's application id in the viewer.

    Returns
    -------
    rerun.RecordingStream

    Raises
    ------
    ViewerUnavailable
        With ``spawn``, when no viewer can be opened (see :func:`check_spawn`).
    """
    rec = rr.RecordingStream(application_id, recording_id=f"{application_id}-{'-'.join(runs)}")
    if spawn:
        rr.spawn(executable_path=check_spawn(), recording=rec)
    for name, df in runs.items():
        ent = f"runs/{entity_path(name)}"
        _log_run(rec, ent, df, None if params is None else params.get(name), shape)
    _log_follow_frames(rec, runs)
    # the parachute in view on load: a 3D view following the first run, the world, the plots
    blueprint = tracking_blueprint(list(runs), distance=eye_distance(params or {}, runs))
    rec.send_blueprint(blueprint)
    if path is not None:
        with atomic_path(path) as tmp:
            rec.save(str(tmp))
            rec.flush()
            rec.disconnect()
    return rec


def _log_run(rec, ent: str, df: pd.DataFrame, params, shape) -> None:
    t = df["t"].to_numpy(float)
    times = [rr.TimeColumn(TIMELINE, duration=t)]
    # the run's world: NED with the start's altitude as zero, so the body starts at the origin
    shift = np.array([0.0, 0.0, float(df["h"].iloc[0])])
    o = np.column_stack([df["north"], df["east"], -df["h"]])
    pos = o + shift
    phi, th, psi = (np.radians(df[c].to_numpy(float)) for c in ("phi_deg", "theta_deg", "psi_deg"))
    quat = attitude_quaternions(phi, th, psi)
    rec.log(ent, rr.ViewCoordinates.FRD, static=True)
    rec.send_columns(f"{ent}/body", indexes=times,
                     columns=rr.Transform3D.columns(translation=pos, quaternion=quat))  # fmt: skip
    # velocity of O in NED
    vel = Rotation.from_quat(quat).apply(df[["u", "v", "w"]].to_numpy(float, copy=True))
    scale = 10.0 / max(np.max(np.linalg.norm(vel, axis=1)), 1e-9)
    rec.send_columns(f"{ent}/velocity", indexes=times,
                     columns=rr.Arrows3D.columns(origins=pos, vectors=vel * scale))  # fmt: skip
    rec.log(f"{ent}/trail", rr.LineStrips3D([pos], colors=[[200, 200, 200]]), static=True)
    # the body, drawn from its parameters, in body axes (static children of the transform)
    if params is not None:
        a, c, zp, rp = _geometry(params, shape)
    else:
        a, c, zp, rp = 3.0, 1.5, 8.0, None
    rec.log(f"{ent}/body/canopy", rr.Ellipsoids3D(half_sizes=[[a, a, c]], centers=[[0, 0, 0]],
            colors=[[230, 90, 40]], fill_mode="solid"), static=True)  # fmt: skip
    n = 16
    ang = np.linspace(0, 2 * math.pi, n, endpoint=False)
    rim = np.column_stack([a * np.cos(ang), a * np.sin(ang), np.zeros(n)])
    apex = np.array([0.0, 0.0, zp])

    def payload(centre):
        """The payload: its sphere to scale, or a marker cube where the split gives none."""
        if rp is None:
            return rr.Boxes3D(centers=[centre], half_sizes=[[0.06 * a + 0.3] * 3], colors=[[60, 60, 200]],
                              fill_mode="solid")  # fmt: skip
        return rr.Ellipsoids3D(centers=[centre], half_sizes=[[rp, rp, rp]], colors=[[60, 60, 200]],
                               fill_mode="solid")  # fmt: skip

    pose = _payload_pose(df)
    if pose is None:  # one rigid body: the payload's sphere at its centre on the axis
        rec.log(f"{ent}/body/payload", payload(apex), static=True)
    else:  # two bodies: lines to the confluence, the payload posed on its own, the riser between
        apex = pose["apex"]
        rec.send_columns(f"{ent}/payload", indexes=times,
                         columns=rr.Transform3D.columns(translation=pose["center"] + shift,
                                                        quaternion=pose["quaternion"]))  # fmt: skip
        rec.log(f"{ent}/payload/box", payload([0.0, 0.0, 0.0]), static=True)
        riser = np.stack([pose["top"] + shift, pose["center"] + shift], axis=1)  # (n, 2, 3): C to P
        grey = np.tile([40, 40, 40], (len(t), 1))
        rec.send_columns(f"{ent}/riser", indexes=times,
                         columns=rr.LineStrips3D.columns(strips=riser, colors=grey))  # fmt: skip
    lines = [[r, apex] for r in rim]
    rec.log(f"{ent}/body/lines", rr.LineStrips3D(lines, colors=[[120, 120, 120]]), static=True)
    rec.log(f"{ent}/body/axes", rr.TransformAxes3D(axis_length=a), static=True)
    name = ent.split("/", 1)[1]
    for col in PLOT_COLUMNS:
        rec.send_columns(f"plots/{name}/{col}", indexes=times,
                         columns=rr.Scalars.columns(scalars=df[col].to_numpy(float)))  # fmt: skip


def log_trajectories(trajectories, path=None, *, spawn: bool = False, shape=None):
    """Log :class:`~parachute.integrate.simulate.Trajectory` objects, each under its label.

    Parameters
    ----------
    trajectories : sequence of Trajectory
    path : path, optional
        Write the recording here (atomically).
    spawn : bool
        Also open a viewer.
    shape : (a, c), optional
        Canopy ellipsoid proportions (``Preset.canopy_shape``; Table 6 for the ringsail).

    Returns
    -------
    rerun.RecordingStream

    Notes
    -----
    Each run is logged from its :meth:`~parachute.integrate.simulate.Trajectory.to_frame`
    by :func:`log_frames`, the path a file read back takes too: a two-body (9-DoF)
    run poses its payload separately, hanging from the riser at the confluence.
    """
    runs, params = {}, {}
    for i, tr in enumerate(trajectories):
        name = tr.label or f"run{i}"
        runs[name] = tr.to_frame()
        params[name] = tr.params
    return log_frames(runs, path, params=params, shape=shape, spawn=spawn)


#: Columns of a frame's payload quaternion, in rerun's (x, y, z, w) order.
_XYZW = ("e1", "e2", "e3", "e0")


def _payload_pose(frame) -> dict | None:
    """Where a two-body frame's payload and riser are, from its payload columns.

    Parameters
    ----------
    frame : pandas.DataFrame or Trajectory
        ``Trajectory.to_frame`` columns (a Trajectory is converted).

    Returns
    -------
    dict or None
        None for a frame without :data:`~parachute.integrate.simulate.PAYLOAD_COLUMNS`; else
        ``center`` and ``top`` (n, 3), the payload's centre and the confluence in
        NED (down = -h) [m]; ``quaternion`` (n, 4), the payload's attitude as unit
        xyzw; ``apex`` (3,), the confluence in canopy axes (the median over the
        samples; (0, 0, l_c) for a run of the kernel) [m].

    Raises
    ------
    ValueError
        For a frame with some of the payload columns but not all
        (:func:`parachute.io.files.read_trajectory` refuses such a file first).
    """
    from ..integrate.simulate import PAYLOAD_COLUMNS

    df = frame.to_frame() if hasattr(frame, "to_frame") else frame
    missing = [c for c in PAYLOAD_COLUMNS if c not in df.columns]
    if len(missing) == len(PAYLOAD_COLUMNS):
        return None
    if missing:
        raise ValueError(f"a two-body frame has all of the payload columns or none; this one lacks {missing}")
    q = df[list(_XYZW)].to_numpy(float, copy=True)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    centre = np.column_stack([df["payload_north"], df["payload_east"], -df["payload_h"]])
    top = np.column_stack([df["confluence_north"], df["confluence_east"], -df["confluence_h"]])
    o = np.column_stack([df["north"], df["east"], -df["h"]])
    phi, th, psi = (np.radians(df[c].to_numpy(float)) for c in ("phi_deg", "theta_deg", "psi_deg"))
    r1 = Rotation.from_quat(attitude_quaternions(phi, th, psi))
    apex = np.median(r1.inv().apply(top - o), axis=0)
    return {"center": centre, "top": top, "quaternion": q, "apex": apex}


def show_inline(trajectories, *, shape=None) -> bool:
    """Show the runs in rerun's notebook viewer when a live Jupyter session can.

    Parameters
    ----------
    trajectories : sequence of Trajectory
        The runs to show.
    shape : (a, c), optional
        Canopy ellipsoid proportions (Table 6).

    Returns
    -------
    bool
        Whether a viewer was shown.

    Needs the ``rerun-notebook`` package (in the ``[viz]`` extra).  Does nothing and
    returns ``False`` when it is missing or when ``PARACHUTE_STATIC`` is set (the
    book build and nbval set it: a static page cannot hold the live viewer).
    """
    if os.environ.get("PARACHUTE_STATIC") or importlib.util.find_spec("rerun_notebook") is None:
        return False
    rec = log_trajectories(trajectories, None, shape=shape)
    rec.notebook_show()
    return True
