"""What a descent cannot measure: the canopy's apparent mass, estimated and bounded."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...analysis.uncertainty import coloured_covariance
from ...model.environment import EARTH_GRAVITY, EarthStandardAtmosphere
from ...model.inertia import ellipsoid_estimate
from .fit import DescentEnvironment, DragAreaFit, drag_area_fit, fly, steady_rate
from .samples import channel_samples, positive

__all__ = ["TABLE6_DEPTH_RATIO", "ApparentMass", "canopy_apparent_mass", "ApparentMassBound", "apparent_mass_bound"]

#: Depth-to-radius ratio c/a of the canopy's ellipsoid in Table 6 (a = 12.3 m, c = 16.6 m),
#: the only canopy shape the paper gives; the default shape of :func:`canopy_apparent_mass`.
TABLE6_DEPTH_RATIO = 16.6 / 12.3


@dataclass(frozen=True)
class ApparentMass:
    """The canopy's apparent mass along its axis by Kidane's ellipsoid estimate.

    Attributes
    ----------
    diameter : float
        Inflated (projected) canopy diameter D_P [m].
    depth_ratio : float
        Semi-axis ratio c/a of the ellipsoid [-].
    density : float
        Air density [kg/m^3].
    k33 : float
        K33 of Eq. (28) [-].
    a33 : float
        ``A33 = K33 rho pi D_P^3 / 6`` [kg] (Eq. 4).
    mass : float
        The system's mass [kg].
    share : float
        ``A33 / (m + A33)``: the apparent mass's share of the inertia along the axis [-].
    """

    diameter: float
    depth_ratio: float
    density: float
    k33: float
    a33: float
    mass: float
    share: float


def canopy_apparent_mass(mass: float, density: float, diameter: float | None = None, *,
                         drag_area: float | None = None, drag_coefficient: float = 1.0,
                         depth_ratio: float = TABLE6_DEPTH_RATIO) -> ApparentMass:  # fmt: skip
    """The canopy's axial apparent mass A33 and its share of the system's inertia.

    Parameters
    ----------
    mass : float
        System mass m [kg] (> 0).
    density : float
        Air density [kg/m^3] (> 0).
    diameter : float, optional
        Inflated canopy diameter D_P [m]; when not known (a log's ``[vehicle]`` without
        ``canopy_diameter``), give ``drag_area`` instead.
    drag_area : float, optional
        Drag area C_D S [m^2]: then ``D_P = sqrt(4 C_D S / (pi C_D,P))``.
    drag_coefficient : float, optional
        C_D,P on the projected (inflated) area [-] (default 1.0).  A lower value gives a
        larger canopy, so a larger A33: small drogues have C_D,P from about 1 (flat and
        cross types inflated) to 1.5 (ribbon and hemispherical), Knacke (1991) Table 5-1
        referred to the inflated area; 1.0 is the generous end.
    depth_ratio : float, optional
        The ellipsoid's c/a (default :data:`TABLE6_DEPTH_RATIO`, the paper's Table 6).

    Returns
    -------
    ApparentMass

    Raises
    ------
    ValueError
        If neither or both of ``diameter`` and ``drag_area`` are given, or a value is not
        a finite positive number.

    Notes
    -----
    ``A33 = K33 rho pi D_P^3 / 6``, Eq. (4), with K33 from Kidane's ellipsoid of semi-axes
    ``a = D_P / 2``, ``c = depth_ratio a`` (Eq. 28,
    :func:`~parachute.model.inertia.ellipsoid_estimate`).
    """
    m = positive("mass", mass)
    rho = positive("density", density)
    if (diameter is None) == (drag_area is None):
        raise ValueError("give one of diameter (the canopy's D_P [m]) and drag_area (C_D S [m^2])")
    if diameter is None:
        cds = positive("drag_area", drag_area)
        cd = positive("drag_coefficient", drag_coefficient)
        d = math.sqrt(4.0 * cds / (math.pi * cd))
    else:
        d = positive("diameter", diameter)
    r = positive("depth_ratio", depth_ratio)
    est = ellipsoid_estimate(d / 2.0, r * d / 2.0)
    a33 = est.k33 * rho * math.pi * d**3 / 6.0
    return ApparentMass(d, r, rho, est.k33, a33, m, a33 / (m + a33))


@dataclass(frozen=True)
class ApparentMassBound:
    """What a descent's altitude record says about the apparent mass.

    Attributes
    ----------
    sd : float
        Corrected Cramér-Rao standard deviation of an apparent mass A33 fitted beside the
        drag area, the start altitude and the start rate [kg].
    sd_white : float
        Its white-noise standard deviation [kg].
    correlation : float
        Correlation of the A33 estimate with the drag area's [-].
    drag_area_change : float
        Relative change of the fitted drag area when ``a33`` is added to the inertia [-].
    a33 : float
        The apparent mass that was flown [kg].
    """

    sd: float
    sd_white: float
    correlation: float
    drag_area_change: float
    a33: float


def apparent_mass_bound(log_phase, fit: DragAreaFit, a33: float, atmosphere=None, *,
                        gravity=None) -> ApparentMassBound:  # fmt: skip
    """How well the fitted record determines an apparent mass, and what neglecting it costs.

    Parameters
    ----------
    log_phase : FlightLog
        The phase the fit was made on.
    fit : DragAreaFit
        A fit of it (``apparent_mass = 0``), from :func:`drag_area_fit`.
    a33 : float
        An apparent mass to fly [kg] (> 0), e.g. :func:`canopy_apparent_mass`'s.
    atmosphere : Atmosphere, optional
        As the fit's (default the ICAO standard atmosphere).
    gravity : Gravity, optional
        As the fit's.

    Returns
    -------
    ApparentMassBound
        The sd of A33 freed as a fourth parameter (at the fit's estimate, its residuals'
        colour included), and the relative change of the drag area when A33 is flown.

    Raises
    ------
    ValueError
        If ``a33`` is not > 0, or as :func:`drag_area_fit`.

    Notes
    -----
    The sensitivity of the altitude to the inertial mass ``M = m + A33`` is integrated
    beside the others (``d(dV/dt)/dM = -(dV/dt)/M``); A33 enters only through M, so its
    sd is that of M.  The bound is local (at the estimate) and, with the record's own
    residuals, includes their colour.
    """
    a = positive("a33", a33)
    atmosphere = EarthStandardAtmosphere() if atmosphere is None else atmosphere
    gravity = EARTH_GRAVITY if gravity is None else gravity
    t, z, _ = channel_samples(log_phase, fit.channel, fit.window)
    lo, hi = float(z.min()), float(z.max())
    pad = 0.25 * (hi - lo) + 200.0
    env = DescentEnvironment(atmosphere, gravity, max(lo - pad, -4999.0), hi + pad)
    theta = (fit.drag_area, fit.start_altitude, fit.start_rate)
    _, _, s_h, _ = fly(t, theta, fit.mass, fit.mass + fit.apparent_mass, env, mass_column=True)
    if fit.start_rate_model == "steady":
        _, dv_dc, dv_dh = steady_rate(theta, fit.mass, env)
        s_h = np.column_stack([s_h[:, 0] + dv_dc * s_h[:, 2], s_h[:, 1] + dv_dh * s_h[:, 2],
                               s_h[:, 3]])  # fmt: skip
    cc = coloured_covariance(s_h, fit.residuals, max_lag=fit.covariance.max_lag)
    with_a = drag_area_fit(log_phase, fit.mass, atmosphere, fit.window, gravity=gravity,
                           apparent_mass=fit.apparent_mass + a, channel=fit.channel,
                           start_rate=fit.start_rate_model,
                           max_lag=fit.covariance.max_lag)  # fmt: skip
    corr = float(cc.cov[0, -1] / math.sqrt(cc.cov[0, 0] * cc.cov[-1, -1]))
    change = (with_a.drag_area - fit.drag_area) / fit.drag_area
    return ApparentMassBound(float(cc.sd[-1]), float(cc.sd_white[-1]), corr, float(change), a)
