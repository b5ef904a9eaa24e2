"""Pflanz's closed form of the opening load: the ballistic mass ratio, X_1, V(t), the peak's time.

Without apparent mass and gravity, and with CdS = CdS_0 (t/t_f)^n, the axial opening of
:mod:`parachute.analysis.opening` has Pflanz's closed form (Knacke, NWC TP 6575, §5.5).
"""

from __future__ import annotations

import numpy as np

from .checks import positive

__all__ = ["ballistic_mass_ratio", "pflanz_x1", "pflanz_peak_time", "pflanz_speed_ratio"]


def ballistic_mass_ratio(mass, density, drag_area, line_stretch_speed, fill_time):
    """Knacke's ballistic mass ratio A = 2 m / (ρ CdS_0 V_s t_f) [-].

    Parameters
    ----------
    mass : float or array_like
        Payload mass m [kg], > 0.
    density : float
        Air density ρ [kg/m³], > 0.
    drag_area : float
        CdS_0, fully open [m²], > 0.
    line_stretch_speed : float
        V_s [m/s], > 0.
    fill_time : float
        t_f [s], > 0.

    Returns
    -------
    float or numpy.ndarray
        A: the payload's mass over the mass of the air column ½ ρ CdS_0 V_s t_f the canopy
        sweeps during the fill.  A → ∞ is the infinite-mass case (V = V_s throughout).

    Notes
    -----
    Knacke, NWC TP 6575, §5.5 (Pflanz's method).
    """
    m = np.asarray(mass, dtype=float)
    if m.size == 0 or not np.all(np.isfinite(m)) or np.any(m <= 0.0):
        raise ValueError(f"mass must be finite and > 0 [kg], got {mass!r}")
    rho = positive("density", density, " [kg/m^3]")
    s0 = positive("drag_area", drag_area, " [m^2]")
    vs = positive("line_stretch_speed", line_stretch_speed, " [m/s]")
    tf = positive("fill_time", fill_time, " [s]")
    a = 2.0 * m / (rho * s0 * vs * tf)
    return float(a) if a.ndim == 0 else a


def _pflanz_args(A, n):
    a = np.asarray(A, dtype=float)
    nn = np.asarray(n, dtype=float)
    if a.size == 0 or not np.all(np.isfinite(a)) or np.any(a <= 0.0):
        raise ValueError(f"A (the ballistic mass ratio) must be finite and > 0 [-], got {A!r}")
    if nn.size == 0 or not np.all(np.isfinite(nn)) or np.any(nn <= 0.0):
        raise ValueError(f"n (the drag-area growth exponent) must be finite and > 0 [-], got {n!r}")
    return a, nn


def pflanz_speed_ratio(tau, A, n):
    """Pflanz's V/V_s = 1 / (1 + τ^(n+1) / (A (n+1))) during the fill, 0 <= τ = t/t_f <= 1.

    Parameters
    ----------
    tau : float or array_like
        τ = t / t_f [-], >= 0 (held at 1 beyond the fill: use only τ <= 1).
    A : float or array_like
        The ballistic mass ratio [-], > 0.
    n : float or array_like
        The drag-area growth exponent [-], > 0.

    Returns
    -------
    float or numpy.ndarray
        V / V_s, broadcast over the arguments.

    Notes
    -----
    See :func:`pflanz_x1` for the derivation.
    """
    a, nn = _pflanz_args(A, n)
    t = np.asarray(tau, dtype=float)
    if not np.all(np.isfinite(t)) or np.any(t < 0.0):
        raise ValueError(f"tau must be finite and >= 0 [-], got {tau!r}")
    v = 1.0 / (1.0 + t ** (nn + 1.0) / (a * (nn + 1.0)))
    return float(v) if v.ndim == 0 else v


def pflanz_peak_time(A, n):
    """τ at the peak of Pflanz's opening load: min(τ*, 1), τ* = (n A (n+1)/(n+2))^(1/(n+1)).

    Parameters
    ----------
    A : float or array_like
        The ballistic mass ratio [-], > 0.
    n : float or array_like
        The drag-area growth exponent [-], > 0.

    Returns
    -------
    float or numpy.ndarray
        τ_peak = t_peak / t_f [-], in (0, 1].

    Notes
    -----
    See :func:`pflanz_x1`.
    """
    a, nn = _pflanz_args(A, n)
    tau = np.minimum((nn * a * (nn + 1.0) / (nn + 2.0)) ** (1.0 / (nn + 1.0)), 1.0)
    return float(tau) if tau.ndim == 0 else tau


def pflanz_x1(A, n):
    """Pflanz's opening-load factor X_1 = F_max / (½ ρ V_s² CdS_0), vectorized over A (and n).

    Parameters
    ----------
    A : float or array_like
        The ballistic mass ratio A = 2 m / (ρ CdS_0 V_s t_f) [-], > 0
        (:func:`ballistic_mass_ratio`).
    n : float or array_like
        The drag-area growth exponent of CdS = CdS_0 (t/t_f)^n [-], > 0.

    Returns
    -------
    float or numpy.ndarray
        X_1 in (0, 1), broadcast over A and n.

    Raises
    ------
    ValueError
        For A or n not finite and > 0.

    Notes
    -----
    **Derivation.**  Without gravity or apparent mass, m dV/dt = −½ ρ V² CdS_0 τ^n with
    τ = t / t_f.  Separating, dV / V² = −(ρ CdS_0 t_f / 2m) τ^n dτ, and integrating from
    line stretch (τ = 0, V = V_s),

        1/V − 1/V_s = (ρ CdS_0 t_f / 2m) τ^(n+1) / (n+1),
        V / V_s = 1 / (1 + u),  u = τ^(n+1) / (A (n+1)),  A = 2 m / (ρ CdS_0 V_s t_f).

    The load is the drag, F / (½ ρ V_s² CdS_0) = f(τ) = τ^n / (1 + u)².  Its derivative,
    with du/dτ = τ^n / A,

        f'(τ) = τ^(n−1) (1 + u)^(−3) [n (1 + u) − 2 τ^(n+1) / A],

    vanishes where n + n τ^(n+1) / (A (n+1)) = 2 τ^(n+1) / A, i.e. where
    τ^(n+1) (n+2)/(A (n+1)) = n:

        τ* = (n A (n+1) / (n+2))^(1/(n+1)).

    f rises before τ* and falls after it (the bracket changes sign once, from +n), so
    X_1 = f(τ*) when τ* <= 1 and X_1 = f(1) = 1 / (1 + 1/(A (n+1)))² otherwise (the peak is
    at full open).  At τ*, u = n / (n+2), so for A <= (n+2) / (n (n+1))

        X_1 = ((n+2) / (2 (n+1)))² (n (n+1) A / (n+2))^(n/(n+1))  ∝  A^(n/(n+1)),

    which is the small-A behaviour (X_1 → 0 as A → 0; X_1 = 0.459 √A for n = 1); as A → ∞,
    X_1 → 1 (the infinite-mass case: V stays V_s and the load is the full drag).
    Knacke, NWC TP 6575, §5.5; Pflanz (1942).

    Examples
    --------
    >>> round(pflanz_x1(1e6, 1.0), 4)
    1.0
    >>> bool(abs(pflanz_x1(0.01, 1.0) / 0.1 - (3 / 4) ** 2 * (2 / 3) ** 0.5) < 1e-12)
    True
    """
    a, nn = _pflanz_args(A, n)
    tau = np.minimum((nn * a * (nn + 1.0) / (nn + 2.0)) ** (1.0 / (nn + 1.0)), 1.0)
    x1 = tau**nn / (1.0 + tau ** (nn + 1.0) / (a * (nn + 1.0))) ** 2
    return float(x1) if x1.ndim == 0 else x1


