"""Pressure to altitude (the ICAO standard atmosphere, the barometric formula) and latitude/longitude to north/east."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["G0", "R_AIR", "R_EARTH", "ISA_LAPSE", "WGS84_A", "WGS84_F", "isa_altitude", "barometric_altitude", "geodetic_to_local"]  # fmt: skip


# ------------------------------------------------------------------ atmospheres
#: ICAO 1993 constants (ICAO Doc 7488/3, Table A), as ``ambiance`` and so
#: :class:`parachute.model.environment.EarthStandardAtmosphere` use them.
G0 = 9.80665  # m/s^2
R_AIR = 287.05287  # J/(kg K)
R_EARTH = 6_356_766.0  # m, the radius of the geopotential conversion
#: ICAO layers: base geopotential height [m], base temperature [K], lapse dT/dH [K/m],
#: base pressure [Pa] (Table D; base pressures as ICAO tabulates them).
_ISA_LAYERS = np.array([
    [-5.0e3, 320.65, -6.5e-3, 1.77687e5],
    [0.0e3, 288.15, -6.5e-3, 1.01325e5],
    [11.0e3, 216.65, 0.0, 2.26320e4],
    [20.0e3, 216.65, 1.0e-3, 5.47487e3],
    [32.0e3, 228.65, 2.8e-3, 8.68014e2],
    [47.0e3, 270.65, 0.0, 1.10906e2],
    [51.0e3, 270.65, -2.8e-3, 6.69384e1],
    [71.0e3, 214.65, -2.0e-3, 3.95639e0],
    [80.0e3, 196.65, -2.0e-3, 8.86272e-1],
])  # fmt: skip
#: Lapse rate of the ICAO troposphere [K/m] (temperature falls with height).
ISA_LAPSE = 0.0065


def isa_altitude(pressure) -> np.ndarray:
    """Geometric pressure altitude [m] of the ICAO 1993 standard atmosphere.

    Parameters
    ----------
    pressure : array_like
        Static pressure [Pa], within the standard atmosphere's range (its pressure at
        80 km, 0.886 Pa, to its pressure at -5 km, 177687 Pa).  NaN stays NaN.

    Returns
    -------
    numpy.ndarray
        Geometric altitude above mean sea level [m].

    Raises
    ------
    ValueError
        If a pressure lies outside the range.

    Notes
    -----
    In a layer with base ``H_b, T_b, p_b`` and lapse ``L = dT/dH``,
    ``H = H_b + (T_b / L) ((p / p_b)^(-R L / g0) - 1)``, or for ``L = 0``
    ``H = H_b - (R T_b / g0) ln(p / p_b)``; then ``h = r H / (r - H)``
    (ICAO Doc 7488/3; the forward formulas of ``ambiance``, solved for H).
    """
    p = np.asarray(pressure, dtype=float)
    finite = np.isfinite(p)
    lo, hi = _ISA_LAYERS[-1, 3], _ISA_LAYERS[0, 3]
    bad = finite & ((p < lo) | (p > hi))
    if bad.any():
        raise ValueError(
            f"pressure {p[bad].flat[0]!r} Pa is outside the ICAO standard atmosphere's range "
            f"[{lo}, {hi}] Pa (-5 km to 80 km)"
        )
    # layer i holds p_b[i] >= p > p_b[i+1]; the base pressures fall with height
    layer = np.clip(np.searchsorted(-_ISA_LAYERS[:, 3], -np.where(finite, p, hi), side="right") - 1,
                    0, len(_ISA_LAYERS) - 2)  # fmt: skip
    hb, tb, lapse, pb = (_ISA_LAYERS[layer, k] for k in range(4))
    ratio = np.where(finite, p, hi) / pb
    iso = lapse == 0.0
    safe_lapse = np.where(iso, 1.0, lapse)
    geopotential = np.where(
        iso,
        hb - R_AIR * tb / G0 * np.log(ratio),
        hb + tb / safe_lapse * (ratio ** (-R_AIR * safe_lapse / G0) - 1.0),
    )
    h = R_EARTH * geopotential / (R_EARTH - geopotential)
    return np.where(finite, h, np.nan)


def barometric_altitude(pressure, reference_pressure: float, reference_temperature: float,
                        lapse_rate: float = ISA_LAPSE) -> np.ndarray:  # fmt: skip
    """Height [m] above the reference level by the standard barometric formula.

    Parameters
    ----------
    pressure : array_like
        Static pressure [Pa] (> 0).
    reference_pressure : float
        Pressure at the reference level [Pa] (> 0).
    reference_temperature : float
        Temperature at the reference level [K] (> 0).
    lapse_rate : float, optional
        Rate at which temperature falls with height [K/m] (default 0.0065, ICAO).

    Returns
    -------
    numpy.ndarray
        Geopotential height above the reference level [m].

    Raises
    ------
    ValueError
        If a pressure or a reference is not positive, or the lapse rate is not finite.

    Notes
    -----
    ``h = (T_ref / L) (1 - (p / p_ref)^(R L / g0))``; for ``L = 0``,
    ``h = (R T_ref / g0) ln(p_ref / p)``; ``R`` and ``g0`` as ICAO.
    """
    for name, v in (("reference_pressure", reference_pressure),
                    ("reference_temperature", reference_temperature)):  # fmt: skip
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a positive number, got {v!r}")
    if not (isinstance(lapse_rate, (int, float)) and math.isfinite(lapse_rate)):
        raise ValueError(f"lapse_rate must be a finite number [K/m], got {lapse_rate!r}")
    p = np.asarray(pressure, dtype=float)
    if (p <= 0).any():
        raise ValueError(f"pressure must be > 0 Pa; got {p[p <= 0].flat[0]!r}")
    ratio = p / reference_pressure
    if lapse_rate == 0.0:
        return R_AIR * reference_temperature / G0 * np.log(1.0 / ratio)
    return reference_temperature / lapse_rate * (1.0 - ratio ** (R_AIR * lapse_rate / G0))


# ------------------------------------------------------------------ geodesy
#: WGS-84 semi-major axis [m] and flattening (NIMA TR8350.2, 3rd ed., Table 3.1).
WGS84_A = 6_378_137.0
WGS84_F = 1.0 / 298.257223563
_E2 = WGS84_F * (2.0 - WGS84_F)


def _ecef(lat, lon, alt):
    n = WGS84_A / np.sqrt(1.0 - _E2 * np.sin(lat) ** 2)
    return (
        (n + alt) * np.cos(lat) * np.cos(lon),
        (n + alt) * np.cos(lat) * np.sin(lon),
        (n * (1.0 - _E2) + alt) * np.sin(lat),
    )


def geodetic_to_local(latitude, longitude, altitude=None, origin=None):
    """North, east and up [m] of WGS-84 positions in the tangent plane at ``origin``.

    Parameters
    ----------
    latitude, longitude : array_like
        Geodetic latitude and longitude [rad].
    altitude : array_like, optional
        Height above the ellipsoid [m]; without it every point is on the ellipsoid.
    origin : tuple of float, optional
        ``(latitude, longitude, altitude)`` of the plane's origin [rad, rad, m]; default
        the first point whose coordinates are all finite.

    Returns
    -------
    tuple of numpy.ndarray
        ``(north, east, up)`` [m].

    Raises
    ------
    ValueError
        If no point has finite coordinates (and no origin is given).

    Notes
    -----
    Geodetic to Earth-centred, Earth-fixed coordinates, then rotated into east-north-up
    at the origin: exact, with no flat-Earth approximation.
    """
    lat = np.asarray(latitude, dtype=float)
    lon = np.asarray(longitude, dtype=float)
    alt = np.zeros_like(lat) if altitude is None else np.asarray(altitude, dtype=float)
    if origin is None:
        ok = np.flatnonzero(np.isfinite(lat) & np.isfinite(lon) & np.isfinite(alt))
        if not ok.size:
            raise ValueError("no GNSS fix has finite latitude, longitude (and altitude)")
        origin = (lat[ok[0]], lon[ok[0]], alt[ok[0]])
    lat0, lon0, alt0 = origin
    x, y, z = _ecef(lat, lon, alt)
    x0, y0, z0 = _ecef(lat0, lon0, alt0)
    dx, dy, dz = x - x0, y - y0, z - z0
    sl, cl = math.sin(lat0), math.cos(lat0)
    so, co = math.sin(lon0), math.cos(lon0)
    east = -so * dx + co * dy
    north = -sl * co * dx - sl * so * dy + cl * dz
    up = cl * co * dx + cl * so * dy + sl * dz
    return north, east, up


