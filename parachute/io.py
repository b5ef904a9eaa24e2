"""File input and output at the edge: atomic writes and trajectory files.

A failed or interrupted write leaves no partial file.  Trajectories are written as
CSV or Parquet with the columns of :data:`parachute.simulate.OUTPUT_COLUMNS`.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["atomic_path", "check_writable", "write_trajectory", "read_trajectory", "save_toml", "TRAJECTORY_SUFFIXES"]

#: File types of :func:`write_trajectory` and :func:`read_trajectory`.
TRAJECTORY_SUFFIXES = (".csv", ".parquet")


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike):
    """Yield a temporary path beside ``path``; move it into place on success.

    The temporary file lives in the target's directory (so the final
    ``os.replace`` is atomic on POSIX) and is removed if the block raises.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.

    Yields
    ------
    pathlib.Path
        The temporary file to write to.

    Raises
    ------
    ValueError
        If the target cannot be written (see :func:`check_writable`).
    """
    target = check_writable(path)
    folder = target.parent
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=folder)
    except OSError as exc:
        raise ValueError(f"cannot write in {str(folder)!r}: {exc.strerror}") from None
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; new files follow the umask
    try:
        yield Path(tmp)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_writable(path: str | os.PathLike) -> Path:
    """Check, before any work, that ``path`` can be written as a new or replaced file.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ValueError
        If the folder does not exist or is not writable, the target is a directory,
        or the target exists and is read-only.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if target.is_dir():
        raise ValueError(f"output file {str(target)!r} is a directory")
    if not folder.is_dir():
        raise ValueError(f"output folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"output folder {str(folder)!r} is not writable")
    if target.exists() and not os.access(target, os.W_OK):
        raise ValueError(f"output file {str(target)!r} exists and is read-only; not replacing it")
    return target


def _suffix(path: Path, what: str) -> str:
    suffix = path.suffix.lower()
    if suffix not in TRAJECTORY_SUFFIXES:
        raise ValueError(f"{what} {str(path)!r}: suffix must be .csv or .parquet")
    return suffix


def write_trajectory(traj, path: str | os.PathLike) -> Path:
    """Write a trajectory as CSV or Parquet (by suffix), atomically.

    Parameters
    ----------
    traj : Trajectory
        The run (:meth:`~parachute.simulate.Trajectory.to_frame` gives the columns).
    path : str or os.PathLike
        ``*.csv`` or ``*.parquet``.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ValueError
        For another suffix or a missing folder.
    """
    path = Path(path)
    suffix = _suffix(path, "output file")
    df = traj.to_frame()
    with atomic_path(path) as tmp:
        if suffix == ".csv":
            df.to_csv(tmp, index=False)
        else:
            df.to_parquet(tmp, index=False)
    return path


def read_trajectory(path: str | os.PathLike):
    """Read a CSV or Parquet file written by :func:`write_trajectory` (checks the columns).

    Parameters
    ----------
    path : str or os.PathLike
        ``*.csv`` or ``*.parquet``.

    Returns
    -------
    pandas.DataFrame

    Raises
    ------
    ValueError
        For another suffix or missing columns.
    """
    import pandas as pd

    from .simulate import OUTPUT_COLUMNS

    path = Path(path)
    suffix = _suffix(path, "trajectory file")
    df = pd.read_csv(path) if suffix == ".csv" else pd.read_parquet(path)
    missing = [c for c in OUTPUT_COLUMNS if c not in df.columns]
    if missing:
        raise ValueError(f"trajectory file {str(path)!r} lacks columns {missing}")
    return df


def save_toml(params, path: str | os.PathLike) -> Path:
    """Write a parameter set as a TOML file that :func:`~parachute.params.load_toml` reads back.

    Parameters
    ----------
    params : Parachute
    path : str or os.PathLike
        The file (written atomically).

    Returns
    -------
    pathlib.Path
    """
    from .params import to_toml

    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text(to_toml(params), encoding="utf-8")
    return path
