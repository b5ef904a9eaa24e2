"""The motion under the canopy: excursions of the specific force, and the swing's spectrum."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import signal

from .samples import phase_tables, positive

__all__ = ["excursions", "SwingSpectrum", "swing_spectrum"]

#: The Hann window's own half-power (-3 dB) bandwidth in frequency bins (Harris 1978, Table 1).
_HANN_3DB_BINS = 1.44


# ------------------------------------------------------------------ events in the descent
def excursions(log_phase, threshold: float = 1.4, duration: float = 2.0,
               gravity: float = 9.80665) -> pd.DataFrame:  # fmt: skip
    """Stretches where the running mean of the specific force exceeds ``threshold`` g.

    Under a steady canopy the specific force is about g (the drag carries the weight); an
    opening, a second canopy or a tumble pulls harder.  The running mean over ``duration``
    smooths the swing and the spin's centripetal part (the IMU's lever arm is unknown).

    Parameters
    ----------
    log_phase : FlightLog
        A phase whose ``tables["imu"]`` holds ``specific_force`` [m/s^2].
    threshold : float, optional
        The level, in g (default 1.4: above the steady descent's largest 2 s means, about
        1.3 g for Hedy, a spinning airframe whose IMU sits off the spin axis).
    duration : float, optional
        The running mean's length [s] (default 2).
    gravity : float, optional
        g [m/s^2] (default 9.80665).

    Returns
    -------
    pandas.DataFrame
        One row per excursion: ``t_start``, ``t_end``, ``t_peak`` [s] and ``peak`` (the
        running mean's largest value [m/s^2]).

    Raises
    ------
    ValueError
        If there is no IMU table with ``specific_force``, or an argument is not > 0.
    """
    tables = phase_tables(log_phase)
    if "imu" not in tables or "specific_force" not in tables["imu"].columns:
        raise ValueError(
            "log_phase has no IMU table with a specific_force (an accelerometer) to search"
        )
    thr = positive("threshold", threshold)
    dur = positive("duration", duration)
    sf = tables["imu"]["specific_force"]
    t = sf.index.to_numpy(dtype=float)
    n = max(1, int(round(dur / float(np.median(np.diff(t))))))
    mean = sf.rolling(n, center=True, min_periods=1).mean().to_numpy()
    above = mean > thr * gravity
    edges = np.diff(np.concatenate([[0], above.astype(int), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    rows = []
    for a, b in zip(starts, ends):
        k = a + int(np.argmax(mean[a : b + 1]))
        rows.append({"t_start": t[a], "t_end": t[b], "t_peak": t[k], "peak": mean[k]})
    return pd.DataFrame(rows, columns=["t_start", "t_end", "t_peak", "peak"])


# ------------------------------------------------------------------ the swing
@dataclass(frozen=True, eq=False)
class SwingSpectrum:
    """The spectrum of the lateral angular rates de-spun about the long axis.

    Attributes
    ----------
    frequency : numpy.ndarray
        Frequencies [Hz].
    lateral : numpy.ndarray
        Power spectral density of the de-spun lateral rates, the two axes summed
        [(rad/s)^2/Hz].
    body : numpy.ndarray
        The same of the body-axis lateral rates before de-spinning [(rad/s)^2/Hz].
    torsion : numpy.ndarray
        The same of the rate about the long axis, its mean removed [(rad/s)^2/Hz].
    peak_frequency : float
        Frequency of the largest de-spun lateral peak within ``band`` [Hz].
    bandwidth : float
        Its half-power bandwidth [Hz] (interpolated between the bins).
    resolved : bool
        Whether the bandwidth exceeds twice the window's own half-power bandwidth
        (1.44 bins for the Hann window), so that it measures the motion's damping.
    damping : float or None
        ``bandwidth / (2 peak_frequency)`` when resolved, None otherwise.
    damping_bound : float
        ``bandwidth / (2 peak_frequency)`` regardless: an upper bound when not resolved [-].
    resolution : float
        The bin width ``fs / nperseg`` [Hz].
    segments : int
        The number of Welch segments averaged.
    roll_rate_median : float
        Median rate about the long axis [rad/s].
    roll_rate_p05, roll_rate_p95 : float
        Its 5th and 95th percentiles [rad/s].
    torsion_frequency : float
        Frequency of the largest torsion peak within ``band`` [Hz].
    torsion_amplitude : float
        ``sqrt(2)`` times the rms of the rate about the long axis less its median: the
        amplitude of a sinusoid of the same power [rad/s].
    spin_frequency : float
        ``|roll_rate_median| / (2 pi)`` [Hz].
    equivalent_length : float
        The simple pendulum's length that swings at the peak, ``g / (2 pi f)^2`` [m].
    riser_length : float or None
        The riser length given [m]; None when not given (a log's ``[vehicle]`` has none).
    pendulum_frequency : float or None
        ``sqrt(g / L) / (2 pi)`` of the given riser length [Hz]; None without one.
    """

    frequency: np.ndarray
    lateral: np.ndarray
    body: np.ndarray
    torsion: np.ndarray
    peak_frequency: float
    bandwidth: float
    resolved: bool
    damping: float | None
    damping_bound: float
    resolution: float
    segments: int
    roll_rate_median: float
    roll_rate_p05: float
    roll_rate_p95: float
    torsion_frequency: float
    torsion_amplitude: float
    spin_frequency: float
    equivalent_length: float
    riser_length: float | None
    pendulum_frequency: float | None


def _half_power(f: np.ndarray, p: np.ndarray, i: int) -> float:
    half = 0.5 * p[i]
    lo = i
    while lo > 0 and p[lo] > half:
        lo -= 1
    hi = i
    while hi < p.size - 1 and p[hi] > half:
        hi += 1
    f_lo = np.interp(half, [p[lo], p[lo + 1]], [f[lo], f[lo + 1]]) if p[lo] <= half else f[lo]
    f_hi = np.interp(half, [p[hi], p[hi - 1]], [f[hi], f[hi - 1]]) if p[hi] <= half else f[hi]
    return float(f_hi - f_lo)


def swing_spectrum(imu_phase, *, window=None, nperseg: int = 4096, band=(0.1, 5.0),
                   riser_length: float | None = None,
                   gravity: float = 9.80665) -> SwingSpectrum:  # fmt: skip
    """Welch spectrum of the de-spun lateral rates: the swing frequency and its damping.

    Parameters
    ----------
    imu_phase : FlightLog or pandas.DataFrame
        A phase whose ``tables["imu"]`` (or the DataFrame itself) holds the body rates
        ``p, q, r`` [rad/s] at uniform stamps [s], with body z along the long axis (the
        parachute's axis; Hedy's description maps the IMU's y there).
    window : tuple of float, optional
        ``(t0, t1)`` [s] to analyse; default the whole phase.
    nperseg : int, optional
        Welch segment length [samples] (default 4096: 41 s at 100 Hz, 0.024 Hz bins).
    band : tuple of float, optional
        The band searched for the peaks [Hz] (default 0.1 to 5 Hz).
    riser_length : float, optional
        Distance from the canopy to the payload's centre of mass [m], when known: then
        the simple pendulum's frequency ``sqrt(g / L) / (2 pi)`` is given beside the peak.
    gravity : float, optional
        g [m/s^2] for the pendulum (default 9.80665).

    Returns
    -------
    SwingSpectrum
        The three spectra, the swing peak, its bandwidth and damping, the torsion peak,
        the roll rate's median and spread, and the pendulum lengths.

    Raises
    ------
    ValueError
        If there is no IMU table or no ``p, q, r``, the stamps are not uniform, the window
        holds fewer than ``nperseg`` samples, or ``band`` is not within (0, fs/2).

    Notes
    -----
    The roll angle ``psi(t) = int r dt`` (trapezoidal, from 0) turns the body-axis lateral
    rates into axes that do not roll, ``p' = p cos psi - q sin psi``,
    ``q' = p sin psi + q cos psi``: a swing at f_s, which the rolling body sees at
    ``f_s +/- f_spin``, is one line again.  A lightly damped mode driven by broadband
    turbulence has the half-power bandwidth ``B = 2 zeta f_n`` (Bendat & Piersol 2010);
    the window widens every line by about 1.44 bins, so the damping is given only when B
    is at least twice that.  The angular rates are the same at every point of a rigid body,
    so the IMU's lever arm does not enter.
    """
    if hasattr(imu_phase, "tables"):
        tables = imu_phase.tables
        if "imu" not in tables:
            raise ValueError(
                f"imu_phase has no 'imu' table; its tables are: {', '.join(tables) or 'none'}"
            )
        df = tables["imu"]
    elif isinstance(imu_phase, pd.DataFrame):
        df = imu_phase
    else:
        raise ValueError(
            f"imu_phase must be a flight log phase or a DataFrame; got {type(imu_phase).__name__}"
        )
    missing = [c for c in "pqr" if c not in df.columns]
    if missing:
        raise ValueError(
            f"imu_phase's IMU table has no rate column {', '.join(missing)} (needs p, q, r [rad/s])"
        )
    t = df.index.to_numpy(dtype=float)
    if window is not None:
        t0, t1 = (float(v) for v in window)
        if not t1 > t0:
            raise ValueError(f"window ({t0:.6g}, {t1:.6g}) s is empty: t1 must exceed t0")
        keep = (t >= t0) & (t <= t1)
        df, t = df.loc[keep], t[keep]
    n_seg = int(nperseg)
    if isinstance(nperseg, bool) or n_seg < 16:
        raise ValueError(f"nperseg must be an integer >= 16; got {nperseg!r}")
    if t.size < n_seg:
        raise ValueError(f"the window holds {t.size} IMU samples, fewer than nperseg = {n_seg}")
    p, q, r = (df[c].to_numpy(dtype=float) for c in "pqr")
    if not (np.isfinite(p).all() and np.isfinite(q).all() and np.isfinite(r).all()):
        raise ValueError("imu_phase's rates hold NaN: cut the window to a stretch without them")
    dt = np.diff(t)
    med = float(np.median(dt))
    if np.abs(dt - med).max() > 0.01 * med:
        raise ValueError(
            f"imu_phase's stamps are not uniform (intervals {dt.min():.4g} to {dt.max():.4g} s): "
            "a Welch spectrum needs one rate"
        )
    fs = 1.0 / med
    lo, hi = (float(b) for b in band)
    if not 0 < lo < hi < fs / 2:
        raise ValueError(
            f"band ({lo!r}, {hi!r}) Hz must lie within (0, {fs / 2:.6g}) Hz (half the rate)"
        )
    psi = np.concatenate([[0.0], np.cumsum(0.5 * (r[1:] + r[:-1]) * dt)])
    c, s = np.cos(psi), np.sin(psi)
    pn, qn = p * c - q * s, p * s + q * c
    f, lat_p = signal.welch(pn, fs, nperseg=n_seg)
    _, lat_q = signal.welch(qn, fs, nperseg=n_seg)
    _, body_p = signal.welch(p, fs, nperseg=n_seg)
    _, body_q = signal.welch(q, fs, nperseg=n_seg)
    _, tors = signal.welch(r - r.mean(), fs, nperseg=n_seg)
    lateral, body = lat_p + lat_q, body_p + body_q
    inband = (f >= lo) & (f <= hi)
    idx = np.flatnonzero(inband)
    i = int(idx[np.argmax(lateral[idx])])
    j = int(idx[np.argmax(tors[idx])])
    fpk = float(f[i])
    bw = _half_power(f, lateral, i)
    res = fs / n_seg
    resolved = bool(bw >= 2.0 * _HANN_3DB_BINS * res)
    zeta = bw / (2.0 * fpk)
    segments = 1 + (t.size - n_seg) // (n_seg // 2)  # Welch's default overlap: half a segment
    if riser_length is not None:
        length = positive("riser_length", riser_length)
        f_pend = math.sqrt(gravity / length) / (2.0 * math.pi)
    else:
        length = f_pend = None
    med_r = float(np.median(r))
    return SwingSpectrum(
        frequency=f, lateral=lateral, body=body, torsion=tors, peak_frequency=fpk, bandwidth=bw,
        resolved=resolved, damping=zeta if resolved else None, damping_bound=float(zeta),
        resolution=float(res), segments=int(segments), roll_rate_median=med_r,
        roll_rate_p05=float(np.percentile(r, 5)), roll_rate_p95=float(np.percentile(r, 95)),
        torsion_frequency=float(f[j]),
        torsion_amplitude=float(math.sqrt(2.0 * np.mean((r - med_r) ** 2))),
        spin_frequency=abs(med_r) / (2.0 * math.pi),
        equivalent_length=gravity / (2.0 * math.pi * fpk) ** 2, riser_length=length,
        pendulum_frequency=f_pend,
    )  # fmt: skip
