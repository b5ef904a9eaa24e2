"""The record's own split: the drag area of consecutive windows against the whole record's."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ...analysis.uncertainty import WindowConsistency, window_consistency
from ...integrate.simulate import check_keywords
from .fit import DragAreaFit, drag_area_fit
from .samples import positive

__all__ = ["DescentWindows", "drag_area_windows", "WindShift", "wind_shift"]


@dataclass(frozen=True, eq=False)
class DescentWindows:
    """Drag areas of consecutive windows, tested against the whole record's interval.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per window: ``t0``, ``t1`` [s], ``mean_altitude`` [m], ``drag_area``,
        ``sd``, ``sd_white``, ``lo95``, ``hi95`` [m^2], ``ratio``, ``lag1`` [-],
        ``samples``.
    consistency : WindowConsistency
        :func:`~parachute.analysis.uncertainty.window_consistency` of the windows'
        drag areas (their corrected sds) against the whole record, with the windows'
        mean altitude as the covariate (the drift per km).
    whole : DragAreaFit
        The whole record's fit.
    fits : tuple of DragAreaFit
        Each window's fit.
    """

    table: pd.DataFrame
    consistency: WindowConsistency
    whole: DragAreaFit
    fits: tuple[DragAreaFit, ...]

    @property
    def consistent(self) -> bool:
        """Whether the whole-record interval holds against its windows."""
        return self.consistency.consistent

    @property
    def sentence(self) -> str:
        """The verdict in words (``WindowConsistency.sentence``)."""
        return self.consistency.sentence

    @property
    def spread(self) -> float:
        """The windows' drag areas' own standard deviation (unweighted, ddof 1) [m^2]."""
        return float(self.table["drag_area"].std(ddof=1))

    @property
    def drift_per_km(self) -> float:
        """The windows' drag area's weighted drift per km of altitude [m^2/km]."""
        return 1000.0 * self.consistency.slope

    @property
    def drift_sd_per_km(self) -> float:
        """The drift's standard deviation [m^2/km]."""
        return 1000.0 * self.consistency.slope_sd


def drag_area_windows(log_phase, mass: float, atmosphere=None, window=None, *,
                      length: float | None = 10.0, n_windows: int | None = None,
                      level: float = 0.05, whole: DragAreaFit | None = None,
                      **fit) -> DescentWindows:  # fmt: skip
    """Refit the drag area in consecutive windows and test them against the whole record.

    Parameters
    ----------
    log_phase : FlightLog
        The descent phase (as :func:`drag_area_fit`).
    mass : float
        System mass [kg] (> 0).
    atmosphere : Atmosphere, optional
        As :func:`drag_area_fit`.
    window : tuple of float, optional
        ``(t0, t1)`` [s] of the whole record to split; default the whole phase.
    length : float, optional
        Each window's length [s] (default 10): the record is cut into
        ``floor(duration / length)`` equal windows (at least 2), which tile it.
    n_windows : int, optional
        The number of equal windows instead (>= 2); overrides ``length``.
    level : float, optional
        Significance level of the verdict (default 0.05).
    whole : DragAreaFit, optional
        The whole record's fit, if already made (it must be of the same window).
    **fit
        Further keywords of :func:`drag_area_fit` (``gravity``, ``apparent_mass``,
        ``channel``, ``max_lag``), the same for every window.

    Returns
    -------
    DescentWindows
        The windows' table, the verdict (with its sentence) and the fits.

    Raises
    ------
    ValueError
        If ``length`` is not > 0 or is longer than half the record (fewer than two
        windows), ``n_windows`` < 2, a window holds fewer than 10 samples, or an argument
        of :func:`drag_area_fit` is invalid.

    Notes
    -----
    Each window is fitted with its own start altitude and start rate, so a window's
    drag area rests on its own samples only; its sd is the coloured-corrected one of its
    own residuals.  :func:`~parachute.analysis.uncertainty.window_consistency` then tests
    the scatter (Cochran's chi-square) and a drift against the windows' mean altitude;
    when either rejects, its ``interval`` is None and the sentence says so, so that the
    whole-record interval is never quoted against its own split.
    """
    check_keywords("drag_area_windows", fit, drag_area_fit, taken=("log_phase", "mass", "atmosphere", "window"))
    if whole is None:
        whole = drag_area_fit(log_phase, mass, atmosphere, window, **fit)
    t0, t1 = whole.window
    duration = t1 - t0
    if n_windows is not None:
        integer = isinstance(n_windows, (int, np.integer)) and not isinstance(n_windows, bool)
        if not integer or n_windows < 2:
            raise ValueError(f"n_windows must be an integer >= 2; got {n_windows!r}")
        k = int(n_windows)
    else:
        ln = positive("length", length)
        if ln > duration:
            raise ValueError(
                f"length {ln:.6g} s is longer than the record to split ({duration:.6g} s, "
                f"[{t0:.6g}, {t1:.6g}] s)"
            )
        k = int(duration // ln)
        if k < 2:
            raise ValueError(
                f"length {ln:.6g} s leaves fewer than two windows in the {duration:.6g} s record; "
                "give at most half of it"
            )
    edges = np.linspace(t0, t1, k + 1)
    fits = []
    for a, b in zip(edges[:-1], edges[1:]):
        fits.append(drag_area_fit(log_phase, mass, atmosphere, (float(a), float(b)), **fit))
    table = pd.DataFrame({
        "t0": edges[:-1], "t1": edges[1:],
        "mean_altitude": [f.mean_altitude for f in fits],
        "drag_area": [f.drag_area for f in fits],
        "sd": [f.sd for f in fits], "sd_white": [f.sd_white for f in fits],
        "lo95": [f.interval[0] for f in fits], "hi95": [f.interval[1] for f in fits],
        "ratio": [f.ratio for f in fits], "lag1": [f.lag1 for f in fits],
        "samples": [f.t.size for f in fits],
    })  # fmt: skip
    verdict = window_consistency(
        table["drag_area"].to_numpy(), table["sd"].to_numpy(), whole.drag_area, whole.sd,
        table["mean_altitude"].to_numpy(), level=level, quantity="drag areas", unit="m^2",
        covariate_label="km of altitude", covariate_step=1000.0,
    )
    return DescentWindows(table, verdict, whole, tuple(fits))


@dataclass(frozen=True, eq=False)
class WindShift:
    """The drag area with a steady wind as the model's input against without it, window by window.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per window: ``t0``, ``t1`` [s], ``mean_altitude`` [m], ``calm``, ``windy``
        [m^2] (the drag area without and with the wind), ``change`` [m^2] (``windy - calm``),
        ``sd`` [m^2] (the calm window's corrected sd) and ``change_sd`` (``change / sd``).
    calm, windy : DescentWindows
        The two splits (:func:`drag_area_windows`), the same windows.
    wind : parachute.model.environment.Wind
        The wind flown.
    """

    table: pd.DataFrame
    calm: DescentWindows
    windy: DescentWindows
    wind: object

    @property
    def whole_change(self) -> float:
        """The whole record's drag area with the wind less without it [m^2]."""
        return float(self.windy.whole.drag_area - self.calm.whole.drag_area)

    @property
    def largest_change(self) -> float:
        """The largest abs(change) of a window [m^2]."""
        return float(self.table["change"].abs().max())

    @property
    def largest_change_sd(self) -> float:
        """The largest abs(change) of a window in its own corrected sds."""
        return float(self.table["change_sd"].abs().max())


def wind_shift(log_phase, mass: float, wind, atmosphere=None, window=None, *, length: float | None = 10.0,
               n_windows: int | None = None, calm: DescentWindows | None = None, **fit) -> WindShift:  # fmt: skip
    """How far the drag area moves when a steady wind is the model's input: every window fitted twice.

    Parameters
    ----------
    log_phase : FlightLog
        The descent phase (as :func:`drag_area_fit`).
    mass : float
        System mass [kg] (> 0).
    wind : Wind or WindProfile
        The wind (:class:`~parachute.model.environment.Wind`, or the GNSS estimate
        :func:`~parachute.studies.descent.wind_profile`'s, flown through its ``as_wind()``).
    atmosphere : Atmosphere, optional
        As :func:`drag_area_fit`.
    window : tuple of float, optional
        ``(t0, t1)`` [s] of the whole record; default the whole phase.
    length, n_windows : optional
        The windows, as :func:`drag_area_windows`.
    calm : DescentWindows, optional
        The still-air split, if already made (of the same record and windows).
    **fit
        Further keywords of :func:`drag_area_fit`, the same for both splits.

    Returns
    -------
    WindShift

    Raises
    ------
    ValueError
        As :func:`drag_area_windows`, or for a ``wind`` that is neither a Wind nor a
        WindProfile with an estimate, or a ``calm`` split of other windows.

    Notes
    -----
    A steady horizontal wind reaches the drag only through the air-relative horizontal
    speed, the lag of the drift behind the wind as the descent crosses a shear: about
    (V/g) W' V (the relaxation time V/g times the wind's rate along the path), so the speed
    and the drag area move by a fraction of order (V W' / g)^2 of themselves.  The vertical
    wind, which moves the drag area by about 2 w/V, is not in the input.
    """
    check_keywords("wind_shift", fit, drag_area_fit, taken=("log_phase", "mass", "atmosphere", "window", "wind"))
    from .fit import model_wind

    flown = model_wind(wind)
    if flown is None:
        raise ValueError("wind is calm: there is nothing to compare")
    split = dict(length=length, n_windows=n_windows)
    if calm is None:
        calm = drag_area_windows(log_phase, mass, atmosphere, window, **split, **fit)
    windy = drag_area_windows(log_phase, mass, atmosphere, calm.whole.window, **split, wind=flown, **fit)
    a, b = calm.table, windy.table
    if len(a) != len(b) or not np.allclose(a.t0, b.t0):
        raise ValueError("calm: its windows are not those of length/n_windows on its own record")
    change = b.drag_area.to_numpy() - a.drag_area.to_numpy()
    table = pd.DataFrame({"t0": a.t0, "t1": a.t1, "mean_altitude": a.mean_altitude, "calm": a.drag_area,
                          "windy": b.drag_area, "change": change, "sd": a.sd,
                          "change_sd": change / a.sd.to_numpy()})  # fmt: skip
    return WindShift(table, calm, windy, flown)
