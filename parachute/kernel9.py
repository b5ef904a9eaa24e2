"""The 9-DoF two-body right-hand side: canopy and payload joined at the confluence.

Plain-float kernel, like :mod:`parachute.kernel` (whose atmosphere, gravity and
aerodynamics it shares): scalar arithmetic and numpy ufuncs only, so it runs on
floats, on complex numbers (complex step; no conjugation anywhere) and under numba.
:class:`parachute.twobody.TwoBodyModel` calls it.

Bodies, frames and the joint
----------------------------
* Body 1, the canopy: mass m_c with its centre of mass at O, own inertia
  diag(I_ct, I_ct, I_cz) about O, the whole apparent-inertia tensor (A11, A33, A55,
  A15 per unit density, as in the 6-DoF kernel) and the aerodynamic force at O.
  Its frame is the 6-DoF body frame (z down the canopy axis) and its attitude the
  3-2-1 Euler angles φ, θ, ψ.
* Body 2, the payload: a homogeneous sphere (mass m_p, inertia I_p about its
  centre, isotropic) without drag, whose centre hangs L2 along its own z axis
  below the confluence C.  Its attitude is the unit quaternion
  ``e0 e1 e2 e3`` (scalar first, payload to NED): no Euler singularity.
* The joint: spherical, at C = (0, 0, l_c) in canopy axes.  A torsional spring of
  potential V = (K_j/2)(3 − tr R12) (K_j (1 − cos ϑ) for a relative rotation ϑ;
  K_j ϑ²/2 when small) and a damper D_j on the relative angular velocity act
  between the bodies.  R12 = R1ᵀ R2 turns payload axes into canopy axes.

State (:data:`STATE9`, 19): the 6-DoF state ``u v w p q r phi theta psi north
east h`` (velocity of O and ω1 in canopy axes, canopy Euler angles, NED position of
O), then ``p2 q2 r2`` (ω2 in payload axes) and the quaternion ``e0 e1 e2 e3``.

Parameters ``p`` (:data:`N_PARAMS9`): ``m_c, I_ct, I_cz, m_p, I_p, l_c, L2, K_j,
D_j, A11/ρ, A33/ρ, A55/ρ, A15/ρ, S``.

Equations (Newton-Euler per body, the joint force eliminated)
-------------------------------------------------------------
With ν = (v, ω1, ω2) the velocity of the payload's centre in canopy axes is
v2 = v + ω1 × c + R12 (ω2 × ℓ), c = (0, 0, l_c), ℓ = (0, 0, L2), and its
acceleration a2 = J ν̇ + b with J = [1, −[c]×, −R12 [ℓ]×] and
b = ω1 × v + ω1 × (ω1 × c) + R12 (ω2 × (ω2 × ℓ)).  The joint force on the canopy is
F_J = W_p − m_p a2.  Kirchhoff's equations for the canopy (impulse (P1, H1) = M1 ν1,
M1 = B1 + ρA) and Euler's for the payload then combine into

    M9 ν̇ = f9,   M9 = diag(M1, I_p 1) + m_p Jᵀ J,
    f9 = [F_a + W_c − ω1 × P1;  −ω1 × H1 − v × P1 + T_J;  −R21 T_J] + Jᵀ (W_p − m_p b),

where T_J = (K_j/2) vee(R12 − R12ᵀ) + D_j (R12 ω2 − ω1) is the joint torque on
the canopy.  M9 is symmetric positive definite; :func:`accelerations` solves it by its
structure (block-diagonal D plus the rank-3 joint term, Woodbury).
"""

from __future__ import annotations

import numpy as np

from . import kernel

__all__ = [
    "KERNEL_ID", "STATE9", "N_STATE9", "N_DYNAMIC9", "N_PARAMS9", "I_P2", "I_Q2", "I_R2", "I_E0", "I_E1", "I_E2",
    "I_E3", "DYNAMIC9", "euler_dcm", "quaternion_dcm", "relative_dcm", "system", "solve", "rhs",
    "canopy_inertia", "forcing", "accelerations",
    "energy", "impulse_ned", "joint_angle",
]  # fmt: skip

#: Names of the state components, in order: the 6-DoF state, then the payload's.
STATE9: tuple[str, ...] = kernel.STATE + ("p2", "q2", "r2", "e0", "e1", "e2", "e3")
#: Length of the state vector.
N_STATE9 = len(STATE9)
#: Index of the payload's angular velocity and quaternion.
I_P2, I_Q2, I_R2, I_E0, I_E1, I_E2, I_E3 = range(kernel.N_STATE, N_STATE9)
#: Number of generalized speeds (v, ω1, ω2).
N_DYNAMIC9 = 9
#: The states that enter the dynamics (all but the position of O).
DYNAMIC9: tuple[str, ...] = kernel.STATE[: kernel.N_DYNAMIC] + STATE9[kernel.N_STATE :]

#: Length of the parameter vector.
N_PARAMS9 = 14
#: This kernel's id in ``p[0]`` of a packed vector (:func:`parachute.fast.register_kernel`).
KERNEL_ID = 1
_MC, _ICT, _ICZ, _MP, _IP, _LC, _L2, _KJ, _DJ, _A11, _A33, _A55, _A15, _S = range(N_PARAMS9)


#: R1, canopy to NED, for 3-2-1 Euler angles: :func:`parachute.kernel.euler_dcm` (the one rotation matrix).
euler_dcm = kernel.euler_dcm


def quaternion_dcm(e0, e1, e2, e3, out):
    """Fill ``out`` (3x3) with R2, payload to NED, of the quaternion (normalized here).

    Parameters
    ----------
    e0, e1, e2, e3 : float or complex
        Quaternion, scalar first (any non-zero norm).
    out : array, shape (3, 3)
    """
    n = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3)
    a, b, c, d = e0 / n, e1 / n, e2 / n, e3 / n
    out[0, 0] = a * a + b * b - c * c - d * d
    out[0, 1] = 2.0 * (b * c - a * d)
    out[0, 2] = 2.0 * (b * d + a * c)
    out[1, 0] = 2.0 * (b * c + a * d)
    out[1, 1] = a * a - b * b + c * c - d * d
    out[1, 2] = 2.0 * (c * d - a * b)
    out[2, 0] = 2.0 * (b * d - a * c)
    out[2, 1] = 2.0 * (c * d + a * b)
    out[2, 2] = a * a - b * b - c * c + d * d


def relative_dcm(x, r1, r2, r12):
    """Fill R1, R2 and R12 = R1ᵀ R2 (payload to canopy axes) from the state.

    Parameters
    ----------
    x : array, shape (19,)
        State (:data:`STATE9`).
    r1, r2, r12 : array, shape (3, 3)
        Filled.
    """
    kernel.euler_dcm(x[kernel.I_PHI], x[kernel.I_THETA], x[kernel.I_PSI], r1)
    quaternion_dcm(x[I_E0], x[I_E1], x[I_E2], x[I_E3], r2)
    for i in range(3):
        for j in range(3):
            r12[i, j] = r1[0, i] * r2[0, j] + r1[1, i] * r2[1, j] + r1[2, i] * r2[2, j]


def canopy_inertia(p, rho):
    """The canopy's generalized inertia with its fluid: ``(mx, mz, ix, iz, k)``.

    Parameters
    ----------
    p : array, shape (14,)
        Parameters (module docstring).
    rho : float
        Density at the canopy [kg/m^3].

    Returns
    -------
    tuple
        m_c + ρA11, m_c + ρA33 [kg], I_ct + ρA55, I_cz [kg m^2] and ρA15 [kg m]: the
        6-DoF kernel's M1 with no own first moment (O is the canopy's centre of mass).
    """
    mc = p[_MC]
    return mc + rho * p[_A11], mc + rho * p[_A33], p[_ICT] + rho * p[_A55], p[_ICZ], rho * p[_A15]


def forcing(x, p, rho, g, cn, ct, r1, rr2, r12, jac, f):
    """Fill the rotations, the payload Jacobian J and the forcing f9 of M9 ν̇ = f9.

    Parameters
    ----------
    x : array, shape (19,)
        State (:data:`STATE9`).
    p : array, shape (14,)
        Parameters (module docstring).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] at the canopy.
    cn, ct : float
        Aerodynamic coefficients at the canopy's total angle of attack.
    r1, rr2, r12 : array, shape (3, 3)
        Filled with R1, R2 and R12 (:func:`relative_dcm`).
    jac : array, shape (3, 9)
        Filled with J = [1, −[c]×, −R12 [ℓ]×] (module docstring).
    f : array, shape (9,)
        Filled with f9.

    Notes
    -----
    The derivation is in the module docstring; aerodynamics as in
    :func:`parachute.kernel.loads` (normal force against the cross-flow, tangential
    force against w, both at O).
    """
    u, v, w = x[kernel.I_U], x[kernel.I_V], x[kernel.I_W]
    pp, q, r = x[kernel.I_P], x[kernel.I_Q], x[kernel.I_R]
    p2, q2, r2 = x[I_P2], x[I_Q2], x[I_R2]
    relative_dcm(x, r1, rr2, r12)
    mc, mp = p[_MC], p[_MP]
    lc, l2, kj, dj = p[_LC], p[_L2], p[_KJ], p[_DJ]
    # canopy + fluid impulse, as the 6-DoF kernel with no own first moment
    mx, mz, ix, iz, k = canopy_inertia(p, rho)
    p1, p2_, p3, h1, h2, h3 = kernel.impulses(mx, mz, ix, ix, iz, k, u, v, w, pp, q, r)
    # gravity direction (down) in canopy axes
    gx, gy, gz = r1[2, 0], r1[2, 1], r1[2, 2]
    # aerodynamics at O
    fax, fay, faz = kernel.aero_force(u, v, w, rho, p[_S], cn, ct)
    # bias acceleration of the payload centre, b = w1 x v + w1 x (w1 x c) + R12 (w2 x (w2 x l))
    wcx, wcy = q * lc, -pp * lc  # w1 x c
    bx = (q * w - r * v) + (q * 0.0 - r * wcy)
    by = (r * u - pp * w) + (r * wcx - pp * 0.0)
    bz = (pp * v - q * u) + (pp * wcy - q * wcx)
    lx, ly, lz = r2 * p2 * l2, r2 * q2 * l2, -(p2 * p2 + q2 * q2) * l2  # payload axes
    bx = bx + r12[0, 0] * lx + r12[0, 1] * ly + r12[0, 2] * lz
    by = by + r12[1, 0] * lx + r12[1, 1] * ly + r12[1, 2] * lz
    bz = bz + r12[2, 0] * lx + r12[2, 1] * ly + r12[2, 2] * lz
    # y = W_p - m_p b, the joint force on the canopy less the payload's inertial part
    yx = mp * (g * gx - bx)
    yy = mp * (g * gy - by)
    yz = mp * (g * gz - bz)
    # joint torque on the canopy: spring (K_j/2) vee(R12 - R12^T) + damper D_j (R12 w2 - w1)
    wr1 = r12[0, 0] * p2 + r12[0, 1] * q2 + r12[0, 2] * r2 - pp
    wr2 = r12[1, 0] * p2 + r12[1, 1] * q2 + r12[1, 2] * r2 - q
    wr3 = r12[2, 0] * p2 + r12[2, 1] * q2 + r12[2, 2] * r2 - r
    tj1 = 0.5 * kj * (r12[2, 1] - r12[1, 2]) + dj * wr1
    tj2 = 0.5 * kj * (r12[0, 2] - r12[2, 0]) + dj * wr2
    tj3 = 0.5 * kj * (r12[1, 0] - r12[0, 1]) + dj * wr3
    # J = [1, -[c]x, -R12 [l]x] (3 x 9); [c]x = [[0,-lc,0],[lc,0,0],[0,0,0]]
    for i in range(3):
        for j in range(9):
            jac[i, j] = 0.0
    for i in range(3):
        jac[i, i] = 1.0
    jac[0, 4] = lc  # -[c]x
    jac[1, 3] = -lc
    for i in range(3):  # -R12 [l]x, [l]x = [[0,-L2,0],[L2,0,0],[0,0,0]]
        jac[i, 6] = -r12[i, 1] * l2
        jac[i, 7] = r12[i, 0] * l2
    wc = mc * g
    f[0] = fax + wc * gx - (q * p3 - r * p2_)
    f[1] = fay + wc * gy - (r * p1 - pp * p3)
    f[2] = faz + wc * gz - (pp * p2_ - q * p1)
    f[3] = -(q * h3 - r * h2) - (v * p3 - w * p2_) + tj1
    f[4] = -(r * h1 - pp * h3) - (w * p1 - u * p3) + tj2
    f[5] = -(pp * h2 - q * h1) - (u * p2_ - v * p1) + tj3
    f[6] = -(r12[0, 0] * tj1 + r12[1, 0] * tj2 + r12[2, 0] * tj3)
    f[7] = -(r12[0, 1] * tj1 + r12[1, 1] * tj2 + r12[2, 1] * tj3)
    f[8] = -(r12[0, 2] * tj1 + r12[1, 2] * tj2 + r12[2, 2] * tj3)
    for i in range(9):
        f[i] += jac[0, i] * yx + jac[1, i] * yy + jac[2, i] * yz




def system(x, p, rho, g, cn, ct, mm, f):
    """Fill the mass matrix ``mm`` (9x9) and the forcing ``f`` (9): M9 ν̇ = f9.

    Parameters
    ----------
    x : array, shape (19,)
        State (:data:`STATE9`).
    p : array, shape (14,)
        Parameters (module docstring).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] at the canopy.
    cn, ct : float
        Aerodynamic coefficients at the canopy's total angle of attack.
    mm : array, shape (9, 9)
        Filled with M9 = diag(M1, I_p 1) + m_p Jᵀ J (generalized speeds v, ω1 in canopy
        axes, ω2 in payload axes).
    f : array, shape (9,)
        Filled with f9 (:func:`forcing`).
    """
    zero = 0.0 * x[0]
    r1 = np.zeros((3, 3)) + zero
    rr2 = np.zeros((3, 3)) + zero
    r12 = np.zeros((3, 3)) + zero
    jac = np.zeros((3, 9)) + zero
    forcing(x, p, rho, g, cn, ct, r1, rr2, r12, jac, f)
    mx, mz, ix, iz, k = canopy_inertia(p, rho)
    mp, ip = p[_MP], p[_IP]
    for i in range(9):
        for j in range(9):
            mm[i, j] = mp * (jac[0, i] * jac[0, j] + jac[1, i] * jac[1, j] + jac[2, i] * jac[2, j])
    mm[0, 0] += mx
    mm[1, 1] += mx
    mm[2, 2] += mz
    mm[3, 3] += ix
    mm[4, 4] += ix
    mm[5, 5] += iz
    mm[0, 4] += k
    mm[4, 0] += k
    mm[1, 3] -= k
    mm[3, 1] -= k
    for i in range(6, 9):
        mm[i, i] += ip


def _solve_diagonal(mx, ix, k, inv_det, inv_mz, inv_iz, inv_ip, z, out):
    """out = D⁻¹ z for D = diag(M1, I_p 1): M1's (u, q) and (v, p) 2x2 blocks, w, r
    (``inv_det`` = 1/(mx ix − k²) and the other reciprocals, formed once per evaluation)."""
    out[0] = (ix * z[0] - k * z[4]) * inv_det
    out[4] = (mx * z[4] - k * z[0]) * inv_det
    out[1] = (ix * z[1] + k * z[3]) * inv_det
    out[3] = (mx * z[3] + k * z[1]) * inv_det
    out[2] = z[2] * inv_mz
    out[5] = z[5] * inv_iz
    out[6] = z[6] * inv_ip
    out[7] = z[7] * inv_ip
    out[8] = z[8] * inv_ip


def accelerations(x, p, rho, g, cn, ct, work, out):
    """Fill ``out`` (9) with ν̇ = M9⁻¹ f9, solved by its structure: no 9x9 elimination.

    M9 = D + m_p Jᵀ J with D = diag(M1, I_p 1) block diagonal (closed form) and J the
    payload Jacobian (3 x 9), so by the Woodbury identity (the Schur complement of
    the joint's constraint force)

        ν̇ = D⁻¹ f − Y λ,   Y = D⁻¹ Jᵀ,   (1/m_p + J Y) λ = J D⁻¹ f,

    a 3x3 symmetric positive definite system, solved by LDLᵀ.

    Parameters
    ----------
    x : array, shape (19,)
        State (:data:`STATE9`).
    p : array, shape (14,)
        Parameters (module docstring).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] at the canopy.
    cn, ct : float
        Aerodynamic coefficients at the canopy's total angle of attack.
    work : array, shape (99,)
        Scratch (rotations, J, f9, D⁻¹ f and Y).
    out : array, shape (9,)
        Filled with the accelerations (v̇, ω̇1 in canopy axes, ω̇2 in payload axes).
    """
    r1 = work[0:9].reshape((3, 3))
    rr2 = work[9:18].reshape((3, 3))
    r12 = work[18:27].reshape((3, 3))
    jac = work[27:54].reshape((3, 9))
    f = work[54:63]
    b = work[63:72]
    y = work[72:99].reshape((3, 9))  # row i: D^-1 J[i]
    forcing(x, p, rho, g, cn, ct, r1, rr2, r12, jac, f)
    mx, mz, ix, iz, k = canopy_inertia(p, rho)
    inv = (1.0 / (mx * ix - k * k), 1.0 / mz, 1.0 / iz, 1.0 / p[_IP])
    mp = p[_MP]
    _solve_diagonal(mx, ix, k, inv[0], inv[1], inv[2], inv[3], f, b)
    for i in range(3):
        _solve_diagonal(mx, ix, k, inv[0], inv[1], inv[2], inv[3], jac[i], y[i])
    # S = 1/m_p + J Y (symmetric) and c = J D^-1 f
    s00 = 1.0 / mp
    s11 = 1.0 / mp
    s22 = 1.0 / mp
    s10 = 0.0 * s00
    s20 = 0.0 * s00
    s21 = 0.0 * s00
    c0 = 0.0 * s00
    c1 = 0.0 * s00
    c2 = 0.0 * s00
    for j in range(9):
        s00 += jac[0, j] * y[0, j]
        s11 += jac[1, j] * y[1, j]
        s22 += jac[2, j] * y[2, j]
        s10 += jac[1, j] * y[0, j]
        s20 += jac[2, j] * y[0, j]
        s21 += jac[2, j] * y[1, j]
        c0 += jac[0, j] * b[j]
        c1 += jac[1, j] * b[j]
        c2 += jac[2, j] * b[j]
    # LDL^T of S
    l10 = s10 / s00
    l20 = s20 / s00
    d1 = s11 - l10 * s10
    l21 = (s21 - l20 * s10) / d1
    d2 = s22 - l20 * s20 - l21 * (s21 - l20 * s10)
    z1 = c1 - l10 * c0
    z2 = c2 - l20 * c0 - l21 * z1
    lam2 = z2 / d2
    lam1 = z1 / d1 - l21 * lam2
    lam0 = c0 / s00 - l10 * lam1 - l20 * lam2
    for j in range(9):
        out[j] = b[j] - (y[0, j] * lam0 + y[1, j] * lam1 + y[2, j] * lam2)


def solve(mm, f, out):
    """Solve ``mm @ out = f`` by Gaussian elimination without pivoting (M9 is SPD).

    Parameters
    ----------
    mm : array, shape (n, n)
        Symmetric positive definite; overwritten.
    f : array, shape (n,)
        Right-hand side; overwritten.
    out : array, shape (n,)
        Filled with the solution.
    """
    n = f.shape[0]
    for c in range(n):
        piv = mm[c, c]
        for i in range(c + 1, n):
            fac = mm[i, c] / piv
            if fac != 0.0:
                for j in range(c, n):
                    mm[i, j] -= fac * mm[c, j]
                f[i] -= fac * f[c]
    for i in range(n - 1, -1, -1):
        acc = f[i]
        for j in range(i + 1, n):
            acc -= mm[i, j] * out[j]
        out[i] = acc / mm[i, i]


def rhs(x, p, rho, g, cn, ct, out):
    """Fill ``out`` (19) with the state derivative of the two-body system.

    Parameters
    ----------
    x : array, shape (19,)
        State (:data:`STATE9`).
    p : array, shape (14,)
        Parameters (module docstring).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] at the canopy.
    cn, ct : float
        Aerodynamic coefficients at the canopy's total angle of attack.
    out : array, shape (19,)

    Notes
    -----
    Accelerations from :func:`accelerations` (the structured solve); the canopy's Euler and
    position kinematics :func:`parachute.kernel.kinematics`; the quaternion rate
    ė = ½ e ⊗ (0, ω2).
    """
    work = np.empty(108, x.dtype)  # every entry is written before it is read
    acc = work[99:108]
    accelerations(x, p, rho, g, cn, ct, work[:99], acc)
    out[kernel.I_U] = acc[0]
    out[kernel.I_V] = acc[1]
    out[kernel.I_W] = acc[2]
    out[kernel.I_P] = acc[3]
    out[kernel.I_Q] = acc[4]
    out[kernel.I_R] = acc[5]
    out[I_P2] = acc[6]
    out[I_Q2] = acc[7]
    out[I_R2] = acc[8]
    kernel.kinematics(x[kernel.I_U], x[kernel.I_V], x[kernel.I_W], x[kernel.I_P], x[kernel.I_Q], x[kernel.I_R],
                      x[kernel.I_PHI], x[kernel.I_THETA], x[kernel.I_PSI], out)  # fmt: skip
    e0, e1, e2, e3 = x[I_E0], x[I_E1], x[I_E2], x[I_E3]
    p2, q2, r2 = x[I_P2], x[I_Q2], x[I_R2]
    out[I_E0] = -0.5 * (e1 * p2 + e2 * q2 + e3 * r2)
    out[I_E1] = 0.5 * (e0 * p2 + e2 * r2 - e3 * q2)
    out[I_E2] = 0.5 * (e0 * q2 + e3 * p2 - e1 * r2)
    out[I_E3] = 0.5 * (e0 * r2 + e1 * q2 - e2 * p2)


def _payload_velocity(x, p, r12):
    """v2 = v + ω1 × c + R12 (ω2 × ℓ), canopy axes [m/s]."""
    lc, l2 = p[_LC], p[_L2]
    u, v, w = x[kernel.I_U], x[kernel.I_V], x[kernel.I_W]
    pp, q = x[kernel.I_P], x[kernel.I_Q]
    ax, ay = x[I_Q2] * l2, -x[I_P2] * l2
    return (
        u + q * lc + r12[0, 0] * ax + r12[0, 1] * ay,
        v - pp * lc + r12[1, 0] * ax + r12[1, 1] * ay,
        w + r12[2, 0] * ax + r12[2, 1] * ay,
    )


def energy(x, p, rho):
    """Kinetic energy of the bodies and the fluid plus the joint spring's [J].

    Parameters
    ----------
    x : array, shape (19,)
        State (:data:`STATE9`).
    p : array, shape (14,)
        Parameters.
    rho : float
        Density at the canopy [kg/m^3].

    Returns
    -------
    float
        ½ ν1ᵀ M1 ν1 + ½ m_p v2·v2 + ½ I_p ω2·ω2 + (K_j/2)(3 − tr R12).
    """
    r1 = np.zeros((3, 3))
    r2 = np.zeros((3, 3))
    r12 = np.zeros((3, 3))
    relative_dcm(x, r1, r2, r12)
    u, v, w = x[kernel.I_U], x[kernel.I_V], x[kernel.I_W]
    pp, q, r = x[kernel.I_P], x[kernel.I_Q], x[kernel.I_R]
    mx = p[_MC] + rho * p[_A11]
    mz = p[_MC] + rho * p[_A33]
    ix = p[_ICT] + rho * p[_A55]
    k = rho * p[_A15]
    t1 = 0.5 * (mx * (u * u + v * v) + mz * w * w + ix * (pp * pp + q * q) + p[_ICZ] * r * r)
    t1 += k * (u * q - v * pp)
    vx, vy, vz = _payload_velocity(x, p, r12)
    t2 = 0.5 * p[_MP] * (vx * vx + vy * vy + vz * vz)
    t2 += 0.5 * p[_IP] * (x[I_P2] ** 2 + x[I_Q2] ** 2 + x[I_R2] ** 2)
    spring = 0.5 * p[_KJ] * (3.0 - r12[0, 0] - r12[1, 1] - r12[2, 2])
    return t1 + t2 + spring


def impulse_ned(x, p, rho, out):
    """Fill ``out`` (3) with the linear impulse of bodies and fluid in NED axes [kg m/s].

    Parameters
    ----------
    x : array, shape (19,)
        State (:data:`STATE9`).
    p : array, shape (14,)
        Parameters.
    rho : float
        Density at the canopy [kg/m^3].
    out : array, shape (3,)
        R1 (P1 + m_p v2).
    """
    r1 = np.zeros((3, 3))
    r2 = np.zeros((3, 3))
    r12 = np.zeros((3, 3))
    relative_dcm(x, r1, r2, r12)
    u, v, w = x[kernel.I_U], x[kernel.I_V], x[kernel.I_W]
    pp, q = x[kernel.I_P], x[kernel.I_Q]
    mx = p[_MC] + rho * p[_A11]
    mz = p[_MC] + rho * p[_A33]
    k = rho * p[_A15]
    vx, vy, vz = _payload_velocity(x, p, r12)
    b = (mx * u + k * q + p[_MP] * vx, mx * v - k * pp + p[_MP] * vy, mz * w + p[_MP] * vz)
    for i in range(3):
        out[i] = r1[i, 0] * b[0] + r1[i, 1] * b[1] + r1[i, 2] * b[2]


def joint_angle(x):
    """Angle between the canopy's and the payload's z axes [rad].

    Parameters
    ----------
    x : array, shape (19,)
        State (:data:`STATE9`).

    Returns
    -------
    float
        The swing of the payload off the canopy axis: the angle whose cosine is
        (R12)_zz, taken as atan2 of the sine and the cosine (acos loses half the
        digits near a straight joint).
    """
    r1 = np.zeros((3, 3))
    r2 = np.zeros((3, 3))
    r12 = np.zeros((3, 3))
    relative_dcm(x, r1, r2, r12)
    return np.arctan2(np.sqrt(r12[0, 2] * r12[0, 2] + r12[1, 2] * r12[1, 2]), r12[2, 2])
