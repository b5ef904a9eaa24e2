"""Opening loads against a flight log, and the distribution of the peak load (issue 36).

Two studies over the axial opening of :mod:`parachute.analysis.opening`:

* :func:`log_opening` reads what a flight log shows of an opening (anything with the
  ``tables`` of :class:`parachute.io.flightlog.FlightLog`: ``imu`` with body-axis specific
  force ``ax, ay, az`` and rates ``p, q, r``, ``flight`` with the flight computer's filtered
  ``velocity``, ``baro`` with its pressure ``altitude``, ``gnss`` with ``north, east``), and
  :func:`predict_opening` flies the model from the state at deployment over a set of fill
  constants, so that the two can be set side by side (chapter 15's Hedy section);
* :func:`peak_load_distribution` draws the uncertain inputs of an opening (fill constant,
  drag area, speed at line stretch, riser stiffness...) from stated ranges with a seeded
  generator and gives the distribution of the peak riser load, the number that sizes a riser.

The IMU measures specific force, the non-gravitational force per unit mass at its own
position.  Under the canopy that is the riser's pull F over the payload's mass m (the
payload's own drag neglected), what the model predicts as F / m; and only at the payload's
centre of mass and without rotation: a rolling or tumbling body adds ω² d at an IMU a
distance d off its axis, which the axial model has not got.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..analysis.opening import Inflation, Riser, elastic_opening, opening_load
from ..analysis.opening.checks import nonnegative, positive

__all__ = ["LogOpening", "log_opening", "OpeningPrediction", "predict_opening", "SPREAD_INPUTS",
           "PeakLoadDistribution", "peak_load_distribution"]


@dataclass(frozen=True)
class LogOpening:
    """What a flight log shows of an opening shock.

    Attributes
    ----------
    peak, peak_time : float
        The largest magnitude of the IMU's specific force [m/s²] and when [s].
    axial_at_peak, transverse_at_peak : float
        Its components along the body's long axis (abs(a_z), the riser's direction) and across it
        (√(a_x² + a_y²)) at that sample [m/s²].
    roll_rate_at_peak : float
        abs(r), the rate about the long axis at that sample [rad/s].
    roll_offset : float
        The distance off the roll axis d at which ω² d, the centripetal acceleration of the
        roll, equals ``transverse_at_peak`` [m] (the IMU's position is not in the log).
    axial_peak, axial_peak_time : float
        The largest abs(a_z) in the window [m/s²] and when [s].
    smoothed_peak, smoothed_peak_time : float
        The largest of the magnitude's centred moving mean over ``smoothing`` [m/s²] and when.
    line_stretch_time : float
        The time the model starts from [s] (given).
    speed : float
        The filter's speed at ``line_stretch_time`` [m/s] (the vertical velocity's magnitude).
    altitude : float
        The barometric (pressure) altitude there [m].
    horizontal_speed : float
        The GNSS ground speed over ``gnss_window`` [m/s], from the displacement between its
        first and last fixes (a held fix moves nothing, so the mean over the window is used).
    """

    peak: float
    peak_time: float
    axial_at_peak: float
    transverse_at_peak: float
    roll_rate_at_peak: float
    roll_offset: float
    axial_peak: float
    axial_peak_time: float
    smoothed_peak: float
    smoothed_peak_time: float
    line_stretch_time: float
    speed: float
    altitude: float
    horizontal_speed: float


def log_opening(log, line_stretch_time: float, window=(37.0, 40.0), *, smoothing: float = 0.1,
                gnss_window=(30.5, 36.4)) -> LogOpening:
    """The opening shock as a log shows it: the peak, its components, the state at line stretch.

    Parameters
    ----------
    log : FlightLog
        Anything with ``tables`` ``imu`` (``ax, ay, az, p, q, r``), ``flight``
        (``velocity``), ``baro`` (``altitude``) and ``gnss`` (``north, east``), indexed by t [s].
    line_stretch_time : float
        When the model starts [s] (the specific force leaves its near-free-fall level).
    window : tuple of float, optional
        The interval searched for the peak [s].
    smoothing : float, optional
        The moving mean's length [s], > 0 (default 0.1 s, ten samples at 100 Hz).
    gnss_window : tuple of float, optional
        The fixes whose displacement gives the horizontal speed [s].

    Returns
    -------
    LogOpening

    Raises
    ------
    ValueError
        For a window holding no IMU sample, or a non-positive ``smoothing``.
    """
    tab = log.tables
    imu = tab["imu"].loc[window[0]:window[1]]
    if imu.empty:
        raise ValueError(f"window {window!r} s holds no IMU sample")
    smoothing = positive("smoothing", smoothing, " [s]")
    mag = np.sqrt(imu["ax"] ** 2 + imu["ay"] ** 2 + imu["az"] ** 2)
    i = int(np.argmax(mag.to_numpy()))
    row = imu.iloc[i]
    trans = float(math.hypot(row["ax"], row["ay"]))
    roll = abs(float(row["r"]))
    j = int(np.argmax(np.abs(imu["az"].to_numpy())))
    dt = float(np.median(np.diff(imu.index.to_numpy())))
    n = max(int(round(smoothing / dt)), 1)
    smooth = mag.rolling(n, center=True).mean()
    k = int(np.nanargmax(smooth.to_numpy()))
    vel = tab["flight"]["velocity"]
    speed = abs(float(np.interp(line_stretch_time, vel.index.to_numpy(), vel.to_numpy())))
    alt = tab["baro"]["altitude"]
    altitude = float(np.interp(line_stretch_time, alt.index.to_numpy(), alt.to_numpy()))
    g = tab["gnss"].loc[gnss_window[0]:gnss_window[1]]
    span = float(g.index[-1] - g.index[0])
    horizontal = float(math.hypot(g["north"].iloc[-1] - g["north"].iloc[0],
                                  g["east"].iloc[-1] - g["east"].iloc[0]) / span) if span > 0 else float("nan")
    return LogOpening(
        peak=float(mag.iloc[i]), peak_time=float(imu.index[i]), axial_at_peak=abs(float(row["az"])),
        transverse_at_peak=trans, roll_rate_at_peak=roll, roll_offset=trans / roll**2 if roll > 0 else math.inf,
        axial_peak=abs(float(imu["az"].iloc[j])), axial_peak_time=float(imu.index[j]),
        smoothed_peak=float(smooth.iloc[k]), smoothed_peak_time=float(imu.index[k]),
        line_stretch_time=float(line_stretch_time), speed=speed, altitude=altitude, horizontal_speed=horizontal)


@dataclass(frozen=True, eq=False)
class OpeningPrediction:
    """The axial model's opening over a set of fill constants, as deceleration.

    Attributes
    ----------
    frame : pandas.DataFrame
        One row per fill constant: ``fill_constant`` [-], ``fill_time`` [s],
        ``ballistic_mass_ratio`` [-], ``peak_force`` [N], ``peak_specific_force`` = F_max / m
        [m/s²], ``peak_time`` (from line stretch) [s], ``peak_clock`` (on the log's clock) [s].
    runs : tuple of OpeningLoad
        The runs, in the frame's order.
    """

    frame: pd.DataFrame
    runs: tuple


def predict_opening(mass, drag_area, diameter, speed, density, fill_constants, *, line_stretch_time=0.0,
                    gravity=0.0, flight_path_angle=math.pi / 2, full_apparent_mass=0.0,
                    exponent=1.0) -> OpeningPrediction:
    """Fly the axial opening from the state at line stretch for each fill constant.

    Parameters
    ----------
    mass : float
        m [kg], > 0.
    drag_area : float
        CdS_0, the open canopy's drag area [m²], > 0.
    diameter : float
        D_0 of t_f = n_fill D_0 / V_s [m], > 0.
    speed : float
        V_s [m/s], > 0.
    density : float
        ρ [kg/m³], > 0.
    fill_constants : array_like
        n_fill values [-], each > 0.
    line_stretch_time : float, optional
        The log's clock at line stretch [s] (for ``peak_clock``).
    gravity : float, optional
        g [m/s²], >= 0.
    flight_path_angle : float, optional
        γ below the horizontal [rad].
    full_apparent_mass : float, optional
        m_a0 [kg], >= 0.
    exponent : float, optional
        n of the drag-area law [-].

    Returns
    -------
    OpeningPrediction
    """
    rows, runs = [], []
    for n_fill in np.atleast_1d(np.asarray(fill_constants, dtype=float)):
        infl = Inflation.from_fill_constant(drag_area, float(n_fill), diameter, speed, exponent=exponent,
                                            full_apparent_mass=full_apparent_mass)
        run = opening_load(mass, speed, infl, density, gravity=gravity, flight_path_angle=flight_path_angle,
                           apparent_mass=full_apparent_mass > 0, duration=2.0 * infl.fill_time)
        runs.append(run)
        rows.append({"fill_constant": float(n_fill), "fill_time": infl.fill_time,
                     "ballistic_mass_ratio": run.ballistic_mass_ratio, "peak_force": run.peak_force,
                     "peak_specific_force": run.peak_force / mass, "peak_time": run.peak_time,
                     "peak_clock": line_stretch_time + run.peak_time})
    return OpeningPrediction(pd.DataFrame(rows), tuple(runs))


#: The inputs :func:`peak_load_distribution` can draw, with their units.
SPREAD_INPUTS = {"fill_constant": "-", "drag_area": "m^2", "speed": "m/s", "density": "kg/m^3",
                 "mass": "kg", "exponent": "-", "riser_stiffness": "N/m", "riser_damping_ratio": "-"}


@dataclass(frozen=True, eq=False)
class PeakLoadDistribution:
    """The peak riser load over draws of the uncertain inputs.

    Attributes
    ----------
    samples : pandas.DataFrame
        One row per draw: each drawn input, ``peak_force`` [N] and ``peak_time`` [s].
    ranges : dict
        ``{input: (low, high)}`` drawn uniformly [its unit].
    seed : int
        The generator's seed.
    percentiles : dict
        ``{"p5", "p50", "p95", "p99", "max"}`` of the peak load [N].
    """

    samples: pd.DataFrame
    ranges: dict
    seed: int
    percentiles: dict


def peak_load_distribution(base: dict, ranges: dict, draws: int, seed: int, *, progress=None,
                           rtol: float = 1e-6) -> PeakLoadDistribution:
    """A seeded Monte Carlo of the opening's peak riser load over uniform input ranges.

    Parameters
    ----------
    base : dict
        The opening's inputs: ``mass`` [kg], ``drag_area`` [m²], ``diameter`` [m], ``speed``
        [m/s], ``density`` [kg/m³], ``fill_constant`` [-], and optionally ``gravity`` [m/s²],
        ``flight_path_angle`` [rad], ``full_apparent_mass`` [kg] (at ``density``; scaled with the
        drawn density), ``exponent`` [-], and, for an elastic riser,
        ``riser_stiffness`` [N/m], ``canopy_mass`` [kg] (part of ``mass``) and
        ``riser_damping_ratio`` [-].
    ranges : dict
        ``{input: (low, high)}``, inputs of :data:`SPREAD_INPUTS`, each drawn uniformly in
        [low, high] (low <= high, both > 0, or >= 0 for the damping ratio).
    draws : int
        How many draws, >= 1.
    seed : int
        Seed of ``numpy.random.default_rng``: the same seed gives the same draws.
    progress : callable, optional
        ``progress(done, total)`` after each draw (the CLI's bar).
    rtol : float, optional
        Each run's relative tolerance (default 1e-6: the spread of the inputs is far wider).

    Returns
    -------
    PeakLoadDistribution

    Raises
    ------
    ValueError
        For an unknown input, a range out of order, or a draw count < 1; before any run.
    """
    if isinstance(draws, bool) or not isinstance(draws, (int, np.integer)) or draws < 1:
        raise ValueError(f"draws must be an integer >= 1, got {draws!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    checked = {}
    for name, pair in ranges.items():
        if name not in SPREAD_INPUTS:
            raise ValueError(f"ranges: {name!r} is not an input that can be drawn; one of {sorted(SPREAD_INPUTS)}")
        lo, hi = (float(x) for x in pair)
        floor = nonnegative if name == "riser_damping_ratio" else positive
        floor(f"{name} low", lo)
        floor(f"{name} high", hi)
        if hi < lo:
            raise ValueError(f"{name}: the range's high {hi!r} must be >= its low {lo!r}")
        if name.startswith("riser") and "riser_stiffness" not in base:
            raise ValueError(f"{name} can be drawn only for an elastic riser (give riser_stiffness)")
        checked[name] = (lo, hi)
    rng = np.random.default_rng(int(seed))
    table = {name: rng.uniform(lo, hi, int(draws)) for name, (lo, hi) in checked.items()}
    rows = []
    for i in range(int(draws)):
        x = dict(base)
        x.update({name: float(v[i]) for name, v in table.items()})
        ma0 = base.get("full_apparent_mass", 0.0) * x["density"] / base["density"]
        infl = Inflation.from_fill_constant(x["drag_area"], x["fill_constant"], x["diameter"], x["speed"],
                                            exponent=x.get("exponent", 1.0), full_apparent_mass=ma0)
        common = dict(gravity=x.get("gravity", 0.0), flight_path_angle=x.get("flight_path_angle", math.pi / 2),
                      apparent_mass=ma0 > 0, duration=1.5 * infl.fill_time, rtol=rtol)
        if "riser_stiffness" in x:
            riser = Riser(x["riser_stiffness"], x["canopy_mass"], x.get("riser_damping_ratio", 0.0))
            run = elastic_opening(x["mass"] - x["canopy_mass"], x["speed"], infl, x["density"], riser, **common)
        else:
            run = opening_load(x["mass"], x["speed"], infl, x["density"], **common)
        rows.append({**{name: x[name] for name in checked}, "peak_force": run.peak_force,
                     "peak_time": run.peak_time})
        if progress is not None:
            progress(i + 1, int(draws))
    samples = pd.DataFrame(rows)
    f = samples["peak_force"].to_numpy()
    pct = {f"p{q}": float(np.percentile(f, q)) for q in (5, 50, 95, 99)}
    pct["max"] = float(f.max())
    return PeakLoadDistribution(samples, checked, int(seed), pct)
