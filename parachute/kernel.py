"""The one right-hand side: plain-float kernels shared by every path.

:meth:`parachute.dynamics.Model.rhs` (the reference path, also differentiated by the
complex step) calls these functions as ordinary Python; :mod:`parachute.fast`
compiles the *same functions* with numba.  There is no second copy of the equations.

They use only scalar arithmetic and numpy ufuncs (``np.sin``, ``np.sqrt``...), which
work on floats, on complex numbers (complex step) and under numba.

Parameter vector ``p`` (see :func:`pack`): ``m, K1, Ixx, Iyy, Izz, A11/ρ, A33/ρ,
A55/ρ, A15/ρ, z_CG, S``.  The generalized mass matrix of Section I.A splits into
the 2x2 blocks (u, q), (v, p) and the scalars w, r, solved in closed form.
"""

from __future__ import annotations

import numpy as np

__all__ = ["pack", "N_PARAMS", "total_alpha", "loads", "rhs", "polynomial_aero"]

N_PARAMS = 11
_M, _K1, _IXX, _IYY, _IZZ, _A11, _A33, _A55, _A15, _ZCG, _S = range(N_PARAMS)


def pack(params) -> np.ndarray:
    """The parameter vector of a :class:`~parachute.params.Parachute` (A_ij per unit ρ)."""
    from .inertia import apparent_terms

    t = apparent_terms(params, density=1.0)
    return np.array(
        [
            params.mass, params.k1, params.ixx, params.iyy, params.izz,
            t.a11, t.a33, t.a55, t.a15, params.z_cg, params.area,
        ],
        dtype=float,
    )  # fmt: skip


def polynomial_aero(alpha, cn_alpha, ct_trim, ct_alpha, alpha_trim):
    """Eqs. (9)-(10) in radians: ``(C_N, C_T)`` at ``alpha``."""
    cn = cn_alpha * alpha * (alpha / alpha_trim - 1.0)
    ct = ct_trim + 0.5 * ct_alpha * alpha_trim * (alpha * alpha / (alpha_trim * alpha_trim) - 1.0)
    return cn, ct


def total_alpha(u, v, w):
    """Total angle of attack atan2(√(u²+v²), w) [rad], complex-step safe."""
    s = np.sqrt(u * u + v * v)
    if w.real > 0.0:
        return np.arctan(s / w)
    if s.real > 0.0:
        return 0.5 * np.pi - np.arctan(w / s)
    return np.pi + 0.0 * w  # flying backwards along the axis


def loads(x, p, rho, g, cn, ct):
    """Force and moment about O in body axes, as six numbers.

    Parameters
    ----------
    x : array, shape (12,)
        State.
    p : array, shape (11,)
        From :func:`pack`.
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2].
    cn, ct : float
        Aerodynamic coefficients at the current angle of attack.

    Returns
    -------
    tuple
        ``(F_x, F_y, F_z, M_x, M_y, M_z)`` [N, N m].

    Notes
    -----
    Gravity acts at the centre of mass (0, 0, z_CG); the aerodynamic normal force
    C_N q S opposes the cross-flow (u, v) and the tangential force C_T q S opposes w,
    both at O (Eqs. 14-15), so they have no moment about O.
    """
    u, v, w = x[0], x[1], x[2]
    phi, theta = x[6], x[7]
    mg = p[_M] * g
    ct_ = np.cos(theta)
    fgx = -mg * np.sin(theta)
    fgy = mg * np.sin(phi) * ct_
    fgz = mg * np.cos(phi) * ct_
    s = np.sqrt(u * u + v * v)
    qs = 0.5 * rho * (u * u + v * v + w * w) * p[_S]
    if s.real > 1e-300:
        fn = cn * qs / s
    else:
        fn = 0.0 * s
    zc = p[_ZCG]
    return (
        fgx - fn * u,
        fgy - fn * v,
        fgz - ct * qs,
        -zc * fgy,
        zc * fgx,
        0.0 * fgx,
    )


def rhs(x, p, rho, g, cn, ct, out):
    """Fill ``out`` (12) with the state derivative: Kirchhoff's equations and kinematics.

    Parameters
    ----------
    x : array, shape (12,)
        ``u v w p q r phi theta psi north east h``.
    p : array, shape (11,)
        From :func:`pack`.
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] at the canopy.
    cn, ct : float
        Aerodynamic coefficients at the current total angle of attack.
    out : array, shape (12,)

    Notes
    -----
    With P = M ν and H the impulses, M ν̇ = [F − ω×P, M_O − ω×H − v×P].  For the
    axisymmetric tensor P = ((m+A11)u + K q, (m+A11)v − K p, (m+A33)w) and
    H = ((Ixx+A55)p − K v, (Iyy+A55)q + K u, Izz r) with K = K1 + A15.
    """
    u, v, w, pp, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    phi, theta, psi = x[6], x[7], x[8]
    mx = p[_M] + rho * p[_A11]
    mz = p[_M] + rho * p[_A33]
    ix = p[_IXX] + rho * p[_A55]
    iy = p[_IYY] + rho * p[_A55]
    iz = p[_IZZ]
    k = p[_K1] + rho * p[_A15]
    fx, fy, fz, mox, moy, moz = loads(x, p, rho, g, cn, ct)
    # impulses
    p1 = mx * u + k * q
    p2 = mx * v - k * pp
    p3 = mz * w
    h1 = ix * pp - k * v
    h2 = iy * q + k * u
    h3 = iz * r
    # right-hand sides of M nu_dot = f
    f1 = fx - (q * p3 - r * p2)
    f2 = fy - (r * p1 - pp * p3)
    f3 = fz - (pp * p2 - q * p1)
    f4 = mox - (q * h3 - r * h2) - (v * p3 - w * p2)
    f5 = moy - (r * h1 - pp * h3) - (w * p1 - u * p3)
    f6 = moz - (pp * h2 - q * h1) - (u * p2 - v * p1)
    # (u, q) block [[mx, k], [k, iy]], (v, p) block [[mx, -k], [-k, ix]]
    d_uq = mx * iy - k * k
    d_vp = mx * ix - k * k
    out[0] = (iy * f1 - k * f5) / d_uq
    out[4] = (mx * f5 - k * f1) / d_uq
    out[1] = (ix * f2 + k * f4) / d_vp
    out[3] = (mx * f4 + k * f2) / d_vp
    out[2] = f3 / mz
    out[5] = f6 / iz
    # 3-2-1 Euler kinematics, Eqs. (38)-(40) when linearized
    sf, cf = np.sin(phi), np.cos(phi)
    st, cth = np.sin(theta), np.cos(theta)
    sp, cp = np.sin(psi), np.cos(psi)
    a = q * sf + r * cf
    out[6] = pp + a * st / cth
    out[7] = q * cf - r * sf
    out[8] = a / cth
    # NED position of O; h = -z_NED
    out[9] = cth * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
    out[10] = cth * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
    out[11] = st * u - sf * cth * v - cf * cth * w
