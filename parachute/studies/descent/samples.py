"""The input of the descent study: a log phase's tables, one channel's samples, a checked number.

Shared by the parts of :mod:`parachute.studies.descent`; not part of its public API.
"""

from __future__ import annotations

import math

import numpy as np


def phase_tables(log_phase, name: str = "log_phase"):
    """The ``tables`` of a flight log phase, or a ValueError naming ``name``."""
    tables = getattr(log_phase, "tables", None)
    if tables is None:
        raise ValueError(
            f"{name} must be a flight log (parachute.io.flightlog.FlightLog, e.g. log.phase()) "
            f"with its tables; got {type(log_phase).__name__}"
        )
    return tables


def channel_samples(log_phase, channel: str, window) -> tuple[np.ndarray, np.ndarray, tuple[float, float]]:
    """Times and values of ``channel`` ("table.column") in ``window``, NaNs dropped."""
    tables = phase_tables(log_phase)
    if not isinstance(channel, str) or "." not in channel:
        raise ValueError(f"channel must be 'table.column' (e.g. 'baro.altitude'); got {channel!r}")
    table, _, column = channel.partition(".")
    if table not in tables:
        raise ValueError(
            f"log_phase has no {table!r} table, so no {channel!r} channel (a baro channel is "
            f"needed for the altitude); its tables are: {', '.join(tables) or 'none'}"
        )
    df = tables[table]
    if column not in df.columns:
        raise ValueError(
            f"log_phase's {table!r} table has no column {column!r}; its columns are: "
            f"{', '.join(map(str, df.columns))}"
        )
    t = df.index.to_numpy(dtype=float)
    z = df[column].to_numpy(dtype=float)
    ok = np.isfinite(t) & np.isfinite(z)
    t, z = t[ok], z[ok]
    if t.size < 10:
        raise ValueError(
            f"log_phase's {channel!r} has {t.size} finite samples; a fit needs at least 10"
        )
    span = (float(t[0]), float(t[-1]))
    if window is not None:
        try:
            t0, t1 = (float(v) for v in window)
        except (TypeError, ValueError):
            raise ValueError(f"window must be (t0, t1) in s; got {window!r}") from None
        if not (math.isfinite(t0) and math.isfinite(t1) and t1 > t0):
            raise ValueError(f"window ({t0:.6g}, {t1:.6g}) s is empty: t1 must exceed t0")
        if t1 - t0 > span[1] - span[0] + 1e-9:
            raise ValueError(
                f"window ({t0:.6g}, {t1:.6g}) s is {t1 - t0:.6g} s long, longer than the phase's "
                f"{channel!r} record [{span[0]:.6g}, {span[1]:.6g}] s ({span[1] - span[0]:.6g} s)"
            )
        if t0 < span[0] - 1e-9 or t1 > span[1] + 1e-9:
            raise ValueError(
                f"window ({t0:.6g}, {t1:.6g}) s lies outside the phase's {channel!r} record "
                f"[{span[0]:.6g}, {span[1]:.6g}] s"
            )
        keep = (t >= t0) & (t <= t1)
        t, z = t[keep], z[keep]
        if t.size < 10:
            raise ValueError(
                f"window ({t0:.6g}, {t1:.6g}) s holds {t.size} samples of {channel!r}; "
                "a fit needs at least 10"
            )
        span = (t0, t1)
    dt = np.diff(t)
    med = float(np.median(dt))
    if dt.max() > 1.5 * med:
        i = int(np.argmax(dt))
        raise ValueError(
            f"log_phase's {channel!r} has a gap of {dt[i]:.3g} s at t = {t[i]:.6g} s "
            f"({dt[i] / med:.3g} times its median interval): the coloured-residual correction "
            "counts lags in samples; cut the phase (window=) to a stretch without gaps"
        )
    return t, z, span


def positive(name: str, value, *, zero: bool = False) -> float:
    """``value`` as a finite float > 0 (>= 0 with ``zero``), or a ValueError naming ``name``."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    v = float(value) if ok else math.nan
    if not (math.isfinite(v) and (v >= 0 if zero else v > 0)):
        bound = ">= 0" if zero else "> 0"
        raise ValueError(f"{name} must be a finite number {bound}; got {value!r}")
    return v
