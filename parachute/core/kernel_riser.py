"""The elastic-riser right-hand side: the canopy's 6-DoF body and a payload on a tension-only riser.

Plain-float kernel, like :mod:`parachute.core.kernel` (whose loads, impulses, kinematics,
atmosphere, gravity and aerodynamics it calls): scalar arithmetic and numpy ufuncs only, so it
runs on floats, on complex numbers (complex step) and under numba.
:class:`parachute.systems.riser.RiserModel` calls it.

Bodies and the riser
--------------------
* The canopy: the rigid body of :func:`parachute.core.kernel.rhs` with its own mass m_c, its
  centre of mass at O (K_1 = 0, z_CG = 0), its own inertia about O, the whole apparent-inertia
  tensor (A11, A33, A55, A15 per unit density) and the aerodynamic force at O.
* The payload: a point mass m_p with a drag area C_D S_p of its own (drag ½ ρ C_D S_p abs(V_p) V_p
  against its velocity, at the density the kernel receives, the canopy's: the two are tens of
  metres apart), and its weight.  A point mass has no attitude: the payload's own rotational
  inertia (for the Mars split 0.05 % of m_p d²) is left out.
* The riser: from the confluence C = O + R (0, 0, l_c) to the payload P, unstretched length L0,
  stiffness k [N/m] and damping c [N s/m].  With ℓ = abs(P − C), n = (P − C)/ℓ, the extension
  e = ℓ − L0 and its rate ė = n · (V_P − V_C), the tension is

      T = k e + c ė   where e > 0 and k e + c ė > 0,   T = 0 otherwise (a riser cannot push).

  It pulls the payload by −T n and the canopy at C by +T n.
* A damper D_c [N m s/rad] at the confluence on the rotation of the canopy relative to the
  riser's line, across it: τ = D_c (ω_r − ω_⊥) on the canopy, ω_r = n × (V_P − V_C) / ℓ the
  line's angular velocity and ω_⊥ the canopy's across n (a rope carries no twist).  The line
  is massless, so its reaction −τ reaches the bodies as the force pair F = −(τ × n) / ℓ on the
  payload and −F on the canopy at C; the pair dissipates D_c abs(ω_r − ω_⊥)².  The light canopy
  pivots about C on the riser's geometric stiffness T / ℓ (for the Mars split about 6 Hz),
  and the paper's model has no aerodynamic damping moment to damp it: D_c stands for the
  lines' and the canopy's damping of that swing (D_c = 0 leaves it undamped).

State (:data:`STATE_R`, 18): the 6-DoF state ``u v w p q r phi theta psi north east h`` of the
canopy, then ``dn2 de2 dd2`` (P − O in NED axes [m]) and ``vn2 ve2 vd2`` (the payload's NED
velocity [m/s]).

Parameters ``p`` (:data:`N_PARAMS_R`): the canopy's vector in the layout of
:mod:`parachute.core.kernel` (``m_c, 0, I_ct, I_ct, I_cz, A11/ρ, A33/ρ, A55/ρ, A15/ρ, 0, S``),
then ``m_p, l_c, L0, k, c, C_D S_p, D_c``.
"""

from __future__ import annotations

import numpy as np

from . import kernel

__all__ = [
    "KERNEL_ID", "STATE_R", "N_STATE_R", "N_PARAMS_R", "I_DN", "I_DE", "I_DD", "I_VN", "I_VE", "I_VD",
    "I_MP", "I_LC", "I_L0", "I_K", "I_C", "I_CDS", "I_DC", "DYNAMIC_R", "riser", "rhs", "energy", "impulse_ned",
]  # fmt: skip

#: Names of the state components: the canopy's 6-DoF state, then the payload's.
STATE_R: tuple[str, ...] = kernel.STATE + ("dn2", "de2", "dd2", "vn2", "ve2", "vd2")
#: Length of the state vector.
N_STATE_R = len(STATE_R)
#: Index of the payload's position relative to O (NED) and of its NED velocity.
I_DN, I_DE, I_DD, I_VN, I_VE, I_VD = range(kernel.N_STATE, N_STATE_R)
#: The states that enter the dynamics (all but the position of O).
DYNAMIC_R: tuple[str, ...] = kernel.STATE[: kernel.N_DYNAMIC] + STATE_R[kernel.N_STATE :]
#: Length of the parameter vector.
N_PARAMS_R = kernel.N_PARAMS + 7
#: Index of m_p, l_c, L0, k, c, C_D S_p and D_c in the parameters.
I_MP, I_LC, I_L0, I_K, I_C, I_CDS, I_DC = range(kernel.N_PARAMS, N_PARAMS_R)
#: This kernel's id in ``p[0]`` of a packed vector (registered with its model, :mod:`parachute.systems.registry`).
KERNEL_ID = 6


def riser(x, p):
    """The riser's tension and geometry at the state ``x``.

    Parameters
    ----------
    x : array, shape (18,)
        State (:data:`STATE_R`).
    p : array, shape (18,)
        Parameters (module docstring).

    Returns
    -------
    tuple
        ``(T, nn, ne, nd, e, edot, R, ell, wn, we, wd)``: the tension [N], the unit vector n
        from C to the payload (NED), the extension e [m] and its rate [m/s], the 9 entries of
        R (canopy to NED, :func:`parachute.core.kernel.euler_rotation`), the length ℓ [m] and
        the payload's velocity relative to C (NED) [m/s].
    """
    u, v, w, pp, q = x[kernel.I_U], x[kernel.I_V], x[kernel.I_W], x[kernel.I_P], x[kernel.I_Q]
    rr = kernel.euler_rotation(np.sin(x[kernel.I_PHI]), np.cos(x[kernel.I_PHI]), np.sin(x[kernel.I_THETA]),
                               np.cos(x[kernel.I_THETA]), np.sin(x[kernel.I_PSI]), np.cos(x[kernel.I_PSI]))  # fmt: skip
    lc = p[I_LC]
    dn = x[I_DN] - rr[2] * lc  # P - C, NED
    de = x[I_DE] - rr[5] * lc
    dd = x[I_DD] - rr[8] * lc
    ell = np.sqrt(dn * dn + de * de + dd * dd)
    nn, ne, nd = dn / ell, de / ell, dd / ell
    # velocity of C: R (v + w x c), c = (0, 0, l_c)
    cx, cy, cz = u + q * lc, v - pp * lc, w
    vcn = rr[0] * cx + rr[1] * cy + rr[2] * cz
    vce = rr[3] * cx + rr[4] * cy + rr[5] * cz
    vcd = rr[6] * cx + rr[7] * cy + rr[8] * cz
    wn, we, wd = x[I_VN] - vcn, x[I_VE] - vce, x[I_VD] - vcd
    edot = nn * wn + ne * we + nd * wd
    e = ell - p[I_L0]
    t = 0.0 * e
    if e.real > 0.0:
        tt = p[I_K] * e + p[I_C] * edot
        if tt.real > 0.0:
            t = tt
    return t, nn, ne, nd, e, edot, rr, ell, wn, we, wd


def rhs(x, p, rho, g, cn, ct, out):
    """Fill ``out`` (18) with the state derivative of canopy, riser and payload.

    Parameters
    ----------
    x : array, shape (18,)
        State (:data:`STATE_R`).
    p : array, shape (18,)
        Parameters (module docstring).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] at the canopy.
    cn, ct : float
        Aerodynamic coefficients at the canopy's total angle of attack.
    out : array, shape (18,)

    Notes
    -----
    The canopy's equations are those of :func:`parachute.core.kernel.rhs` (Kirchhoff's, with the
    apparent inertia) with the riser's pull +T n − F at C and the damper's torque τ added to the
    loads of :func:`parachute.core.kernel.loads` (moment c × R^T (T n − F) + R^T τ about O).  The
    closed-form solve of the 2x2 blocks is kernel.rhs's, repeated here because kernel.rhs
    computes its own loads inside.  The payload: m_p dV_P/dt = −T n + F + m_p g e_down − ½ ρ C_D S_p
    abs(V_P) V_P; d(P − O)/dt = V_P − V_O.
    """
    u, v, w, pp, q, r = x[kernel.I_U], x[kernel.I_V], x[kernel.I_W], x[kernel.I_P], x[kernel.I_Q], x[kernel.I_R]
    t, nn, ne, nd, _, _, rr, ell, wn, we, wd = riser(x, p)
    # the confluence damper: tau = D_c (w_r - w_perp), w_r = n x (V_P - V_C) / l
    dc = p[I_DC]
    an, ae, ad = rr[0] * pp + rr[1] * q + rr[2] * r, rr[3] * pp + rr[4] * q + rr[5] * r, rr[6] * pp + rr[7] * q + rr[8] * r
    along = an * nn + ae * ne + ad * nd
    taun = dc * ((ne * wd - nd * we) / ell - (an - along * nn))
    taue = dc * ((nd * wn - nn * wd) / ell - (ae - along * ne))
    taud = dc * ((nn * we - ne * wn) / ell - (ad - along * nd))
    # its reaction on the line: F = -(tau x n) / l on the payload, -F on the canopy at C
    fpn = -(taue * nd - taud * ne) / ell
    fpe = -(taud * nn - taun * nd) / ell
    fpd = -(taun * ne - taue * nn) / ell
    # the riser's pull on the canopy at C, NED (t n - F) to canopy axes (R^T)
    tn, te, td = t * nn - fpn, t * ne - fpe, t * nd - fpd
    bx = rr[0] * tn + rr[3] * te + rr[6] * td
    by = rr[1] * tn + rr[4] * te + rr[7] * td
    bz = rr[2] * tn + rr[5] * te + rr[8] * td
    lc = p[I_LC]
    fx, fy, fz, mox, moy, moz = kernel.loads(x, p, rho, g, cn, ct)
    fx, fy, fz = fx + bx, fy + by, fz + bz
    mox, moy = mox - lc * by, moy + lc * bx  # c x F, c = (0, 0, l_c)
    mox = mox + rr[0] * taun + rr[3] * taue + rr[6] * taud  # the damper's torque, canopy axes
    moy = moy + rr[1] * taun + rr[4] * taue + rr[7] * taud
    moz = moz + rr[2] * taun + rr[5] * taue + rr[8] * taud
    mx = p[0] + rho * p[5]
    mz = p[0] + rho * p[6]
    ix = p[2] + rho * p[7]
    iy = p[3] + rho * p[7]
    iz = p[4]
    k = p[1] + rho * p[8]
    p1, p2, p3, h1, h2, h3 = kernel.impulses(mx, mz, ix, iy, iz, k, u, v, w, pp, q, r)
    f1 = fx - (q * p3 - r * p2)
    f2 = fy - (r * p1 - pp * p3)
    f3 = fz - (pp * p2 - q * p1)
    f4 = mox - (q * h3 - r * h2) - (v * p3 - w * p2)
    f5 = moy - (r * h1 - pp * h3) - (w * p1 - u * p3)
    f6 = moz - (pp * h2 - q * h1) - (u * p2 - v * p1)
    d_uq = mx * iy - k * k
    d_vp = mx * ix - k * k
    out[kernel.I_U] = (iy * f1 - k * f5) / d_uq
    out[kernel.I_Q] = (mx * f5 - k * f1) / d_uq
    out[kernel.I_V] = (ix * f2 + k * f4) / d_vp
    out[kernel.I_P] = (mx * f4 + k * f2) / d_vp
    out[kernel.I_W] = f3 / mz
    out[kernel.I_R] = f6 / iz
    kernel.kinematics(u, v, w, pp, q, r, x[kernel.I_PHI], x[kernel.I_THETA], x[kernel.I_PSI], out)
    vn, ve, vd = x[I_VN], x[I_VE], x[I_VD]
    out[I_DN] = vn - out[kernel.I_NORTH]
    out[I_DE] = ve - out[kernel.I_EAST]
    out[I_DD] = vd + out[kernel.I_H]  # O's downward speed is -dh/dt
    mp = p[I_MP]
    drag = 0.5 * rho * p[I_CDS] * np.sqrt(vn * vn + ve * ve + vd * vd) / mp
    out[I_VN] = (fpn - t * nn) / mp - drag * vn
    out[I_VE] = (fpe - t * ne) / mp - drag * ve
    out[I_VD] = (fpd - t * nd) / mp + g - drag * vd


def energy(x, p, rho, g):
    """Kinetic energy of canopy, fluid and payload, the riser's elastic energy and the weights' [J].

    Parameters
    ----------
    x : array, shape (18,)
        State (:data:`STATE_R`).
    p : array, shape (18,)
        Parameters.
    rho, g : float
        Density [kg/m^3] (constant: the fluid's kinetic energy is ½ νᵀ A ν) and gravity [m/s^2].

    Returns
    -------
    float
        ½ νᵀ (B + ρA) ν + ½ m_p V_P·V_P + ½ k max(e, 0)² + g (m_c h_O + m_p h_P).  Conserved
        with the aerodynamics and the payload's drag off and c = D_c = 0.
    """
    u, v, w, pp, q, r = x[kernel.I_U], x[kernel.I_V], x[kernel.I_W], x[kernel.I_P], x[kernel.I_Q], x[kernel.I_R]
    mx = p[0] + rho * p[5]
    mz = p[0] + rho * p[6]
    ix = p[2] + rho * p[7]
    iy = p[3] + rho * p[7]
    k = p[1] + rho * p[8]
    t1 = 0.5 * (mx * (u * u + v * v) + mz * w * w + ix * pp * pp + iy * q * q + p[4] * r * r) + k * (u * q - v * pp)
    t2 = 0.5 * p[I_MP] * (x[I_VN] ** 2 + x[I_VE] ** 2 + x[I_VD] ** 2)
    e = riser(x, p)[4]
    spring = 0.5 * p[I_K] * e * e if e > 0.0 else 0.0
    h = x[kernel.I_H]
    return t1 + t2 + spring + g * (p[0] * h + p[I_MP] * (h - x[I_DD]))


def impulse_ned(x, p, rho, out):
    """Fill ``out`` (3) with the linear impulse of canopy, fluid and payload in NED axes [kg m/s].

    Parameters
    ----------
    x : array, shape (18,)
        State (:data:`STATE_R`).
    p : array, shape (18,)
        Parameters.
    rho : float
        Density [kg/m^3].
    out : array, shape (3,)
        R P_canopy + m_p V_P (conserved without gravity, aerodynamics and payload drag).
    """
    u, v, w, pp, q, r = x[kernel.I_U], x[kernel.I_V], x[kernel.I_W], x[kernel.I_P], x[kernel.I_Q], x[kernel.I_R]
    mx = p[0] + rho * p[5]
    mz = p[0] + rho * p[6]
    k = p[1] + rho * p[8]
    b = (mx * u + k * q, mx * v - k * pp, mz * w)
    rr = riser(x, p)[6]
    mp = p[I_MP]
    out[0] = rr[0] * b[0] + rr[1] * b[1] + rr[2] * b[2] + mp * x[I_VN]
    out[1] = rr[3] * b[0] + rr[4] * b[1] + rr[5] * b[2] + mp * x[I_VE]
    out[2] = rr[6] * b[0] + rr[7] * b[1] + rr[8] * b[2] + mp * x[I_VD]
