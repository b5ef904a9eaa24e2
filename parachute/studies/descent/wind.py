"""The steady wind under the canopy, per altitude band, from the GNSS drift.

Under a canopy the system's horizontal velocity relaxes to the wind's: a horizontal speed
``u`` relative to the air is opposed by ``(g / V) u`` per unit mass (the drag linearized
about the vertical descent at the rate V), a time constant ``V / g``, about 2.6 s at
25 m/s.  Over an altitude band that the system crosses in tens of seconds its mean drift
is then the band's mean wind.  ``wind_profile`` fits, in each band of barometric
altitude, ``north(t) = c_k + v_N t`` and ``east(t) = c_k + v_E t`` to the GNSS fixes by
least squares, one offset ``c_k`` per continuous run of fixes (so that a receiver that
re-acquires with a jump does not count the jump as drift), and bounds each velocity with
the Morelli-Klein coloured-residual covariance
(:func:`parachute.analysis.uncertainty.coloured_covariance`), since GNSS position errors
wander slowly.

Two kinds of fix carry no information and are left out, with their count reported:

* a **held** fix, whose north and east repeat the previous fix exactly (a receiver that
  logs its last solution again between updates, or holds it through an outage);
* any fix in an **outage**, a stretch longer than ``max_gap`` between fresh fixes: its
  endpoints are reported (``WindProfile.outages``) with the mean drift across them,
  which is no band's wind (it averages over the whole outage's altitude range).

Assumptions: a steady wind within each band; the payload's GNSS antenna moves with the
system (the swing, under a metre at 0.5 Hz, averages out over a band); no glide.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ...analysis.uncertainty import coloured_covariance
from .samples import phase_tables, positive

__all__ = ["WindProfile", "wind_profile"]


@dataclass(frozen=True, eq=False)
class WindProfile:
    """A steady wind per altitude band from the GNSS drift, with its intervals.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per band, highest first: ``h_low``, ``h_high`` [m] (barometric altitude),
        ``t0``, ``t1`` [s] (its first and last fresh fix; NaN without one), ``fixes``
        (fresh fixes in it), ``runs`` (continuous runs of them), ``north``, ``east``
        [m/s] (the wind's velocity, towards), ``north_sd``, ``east_sd`` [m/s] (coloured-
        corrected), ``north_sd_white``, ``east_sd_white`` [m/s], ``speed`` [m/s],
        ``speed_sd`` [m/s] (linearized), ``direction_from`` [rad] (where the wind blows
        from, clockwise from north, in [0, 2 pi)), and ``estimated`` (bool).  NaN where a
        band has too few fixes.
    outages : pandas.DataFrame
        One row per outage: ``t0``, ``t1`` [s], ``h0``, ``h1`` [m], ``held`` (held fixes
        logged in it), ``north``, ``east`` [m/s] (the mean drift across it).
    fixes : int
        All fixes in the window.
    fresh : int
        Fixes that are neither held nor in an outage.
    held : int
        Fixes that repeat the previous position exactly.
    band : float
        The bands' height [m].
    min_fixes : int
        The fresh fixes a band needs.
    min_span : float
        The time a band's fixes must span [s].
    max_gap : float
        The longest interval between fresh fixes within a run [s].
    """

    table: pd.DataFrame
    outages: pd.DataFrame
    fixes: int
    fresh: int
    held: int
    band: float
    min_fixes: int
    min_span: float
    max_gap: float

    @property
    def supported(self) -> bool:
        """Whether at least one band has a wind estimate."""
        return bool(self.table["estimated"].any())

    @property
    def estimated(self) -> pd.DataFrame:
        """The bands with an estimate."""
        return self.table[self.table["estimated"]]

    def as_wind(self):
        """The estimate as a model input: a :class:`~parachute.model.environment.Wind` with a knot at
        each estimated band's middle altitude.

        Linear between the bands' middles and constant beyond the highest and the lowest (so
        above a GNSS outage the wind is the highest band's: no band measures it there).

        Returns
        -------
        parachute.model.environment.Wind

        Raises
        ------
        ValueError
            If no band has an estimate.
        """
        from ...model.environment import Wind

        est = self.estimated
        if est.empty:
            raise ValueError("the wind profile has no estimated band to fly")
        est = est.assign(h_mid=0.5 * (est.h_low + est.h_high)).sort_values("h_mid")
        return Wind(tuple(est.h_mid), tuple(est.north), tuple(est.east))


def _band_fit(t: np.ndarray, y: np.ndarray, run: np.ndarray):
    """Least squares of ``y = c_run + v t``: v, its coloured and white sd."""
    runs = np.unique(run)
    tc = t - t.mean()
    X = np.column_stack([tc] + [(run == k).astype(float) for k in runs])
    beta, *_ = np.linalg.lstsq(X, y, rcond=None)
    res = y - X @ beta
    if res.size <= X.shape[1] or not np.any(res):
        return float(beta[0]), math.nan, math.nan
    try:
        cc = coloured_covariance(X, res)
        return float(beta[0]), float(cc.sd[0]), float(cc.sd_white[0])
    except ValueError:  # a short band whose lag cut falls where the autocorrelation swings negative
        sds = []
        for lag in range(0, max(1, res.size // 4) + 1):  # the largest sd over the lags that give one
            try:
                sds.append(float(coloured_covariance(X, res, max_lag=lag).sd[0]))
            except ValueError:
                continue
        white = float(coloured_covariance(X, res, max_lag=0).sd_white[0])
        return float(beta[0]), max(sds), white


def wind_profile(log_phase, window=None, *, band: float = 500.0, altitude: str = "baro.altitude",
                 min_fixes: int = 8, min_span: float = 10.0, max_gap: float = 5.0) -> WindProfile:  # fmt: skip
    """The steady wind in each altitude band, from the drift of the GNSS fixes.

    Parameters
    ----------
    log_phase : FlightLog
        A descent phase whose ``tables["gnss"]`` holds ``north``, ``east`` [m] (a
        ``[sensors.gnss]`` with latitude and longitude) and whose ``altitude`` channel
        gives each fix's altitude (interpolated at the fix's stamp).
    window : tuple of float, optional
        ``(t0, t1)`` [s] to use; default the whole phase.
    band : float, optional
        The bands' height [m] (default 500), edges at whole multiples of it.
    altitude : str, optional
        The altitude channel, ``"table.column"`` (default ``"baro.altitude"``).
    min_fixes : int, optional
        The fresh fixes a band needs for an estimate (default 8, >= 3).
    min_span : float, optional
        The time its fixes must span [s] (default 10: about four of the drift's
        relaxation times).
    max_gap : float, optional
        A longer interval between fresh fixes is an outage [s] (default 5).

    Returns
    -------
    WindProfile
        The bands' winds with their coloured-corrected sds, the outages, and the counts of
        fixes used, held and lost.

    Raises
    ------
    ValueError
        If there is no ``gnss`` table with ``north`` and ``east``, no such ``altitude``
        channel, the window holds no fix, or an argument is out of range.

    Notes
    -----
    The velocity's sd comes from the band's own residuals, corrected for their colour
    with Sokal's automatic lag window (where a short band's window gives no positive
    variance, the largest sd over the lags up to a quarter of its fixes that give one); fixes need not be uniform in time, and the lags
    are counted in fixes (a band's fixes are close to uniform after the held ones are
    dropped).
    """
    tables = phase_tables(log_phase)
    gnss = tables.get("gnss")
    if gnss is None or not {"north", "east"} <= set(gnss.columns):
        have = "no 'gnss' table" if gnss is None else f"a 'gnss' table with columns {', '.join(map(str, gnss.columns))}"
        raise ValueError(
            f"log_phase has {have}: the wind needs GNSS north and east (a [sensors.gnss] with "
            "latitude and longitude)"
        )
    table, _, column = altitude.partition(".")
    if table not in tables or column not in tables[table].columns:
        raise ValueError(f"log_phase has no altitude channel {altitude!r} to place the GNSS fixes in bands")
    dh = positive("band", band)
    span_min = positive("min_span", min_span, zero=True)
    gap = positive("max_gap", max_gap)
    if isinstance(min_fixes, bool) or not isinstance(min_fixes, (int, np.integer)) or min_fixes < 3:
        raise ValueError(f"min_fixes must be an integer >= 3; got {min_fixes!r}")
    t = gnss.index.to_numpy(dtype=float)
    north, east = gnss["north"].to_numpy(dtype=float), gnss["east"].to_numpy(dtype=float)
    ok = np.isfinite(t) & np.isfinite(north) & np.isfinite(east)
    t, north, east = t[ok], north[ok], east[ok]
    alt = tables[table][column].dropna()
    if t.size == 0 or alt.empty:
        raise ValueError("log_phase's GNSS or altitude holds no finite sample")
    h = np.interp(t, alt.index.to_numpy(dtype=float), alt.to_numpy(dtype=float))
    # held and fresh over the whole table, so that a window's first fix is judged by its predecessor
    held = np.zeros(t.size, bool)
    held[1:] = (north[1:] == north[:-1]) & (east[1:] == east[:-1])
    fresh = np.flatnonzero(~held)
    if window is not None:
        w0, w1 = (float(v) for v in window)
    else:
        w0, w1 = float(t[0]), float(t[-1])
    inside = (t >= w0) & (t <= w1)
    if not inside.any():
        raise ValueError(f"log_phase's GNSS holds no fix in the window [{w0:.6g}, {w1:.6g}] s")
    long = np.flatnonzero(np.diff(t[fresh]) > gap)
    outages = []
    for k in long:  # an outage that overlaps the window, between two fresh fixes
        a, b = fresh[k], fresh[k + 1]
        if t[b] < w0 or t[a] > w1:
            continue
        dt = t[b] - t[a]
        outages.append({"t0": t[a], "t1": t[b], "h0": h[a], "h1": h[b], "held": int(b - a - 1),
                        "north": (north[b] - north[a]) / dt, "east": (east[b] - east[a]) / dt})  # fmt: skip
    run = np.zeros(fresh.size, int)  # each continuous run of fresh fixes gets its own offset
    run[long + 1] = 1
    run = np.cumsum(run)
    sel = inside[fresh]
    fi, run = fresh[sel], run[sel]
    n_all, n_held = int(inside.sum()), int((held & inside).sum())
    tf, nf, ef, hf = t[fi], north[fi], east[fi], h[fi]
    lo = math.floor(float(h[inside].min()) / dh) * dh
    hi = math.ceil(float(h[inside].max()) / dh) * dh
    edges = np.arange(lo, hi + 0.5 * dh, dh) if hi > lo else np.array([lo, lo + dh])
    rows = []
    for a, b in zip(edges[::-1][1:], edges[::-1][:-1]):  # highest first, as the descent flies
        m = (hf >= a) & (hf < b)
        rt = run[m]
        span = sum(float(np.ptp(tf[m][rt == k])) for k in np.unique(rt)) if m.any() else 0.0
        row = {"h_low": a, "h_high": b, "t0": float(tf[m].min()) if m.any() else math.nan,
               "t1": float(tf[m].max()) if m.any() else math.nan, "fixes": int(m.sum()),
               "runs": int(np.unique(rt).size)}  # fmt: skip
        ok = m.sum() >= min_fixes and span >= span_min and m.sum() > np.unique(rt).size + 1
        if ok:
            vn, sn, wn = _band_fit(tf[m], nf[m], rt)
            ve, se, we = _band_fit(tf[m], ef[m], rt)
            speed = math.hypot(vn, ve)
            ssd = math.hypot(vn * sn, ve * se) / speed if speed > 0 else math.hypot(sn, se)
            row.update(north=vn, east=ve, north_sd=sn, east_sd=se, north_sd_white=wn, east_sd_white=we,
                       speed=speed, speed_sd=ssd, direction_from=math.atan2(-ve, -vn) % (2 * math.pi),
                       estimated=bool(math.isfinite(sn) and math.isfinite(se)))  # fmt: skip
        else:
            row.update(dict.fromkeys(("north", "east", "north_sd", "east_sd", "north_sd_white", "east_sd_white",
                                      "speed", "speed_sd", "direction_from"), math.nan), estimated=False)  # fmt: skip
        rows.append(row)
    out_cols = ["t0", "t1", "h0", "h1", "held", "north", "east"]
    return WindProfile(pd.DataFrame(rows), pd.DataFrame(outages, columns=out_cols), n_all,
                       int(fi.size), n_held, dh, int(min_fixes), span_min, gap)  # fmt: skip

