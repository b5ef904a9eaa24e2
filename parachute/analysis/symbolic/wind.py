"""Kirchhoff's equations in a steady wind, derived from the body's and the fluid's impulses.

Part of :mod:`parachute.analysis.symbolic`.  The body's impulse is taken relative to the
ground, the fluid's relative to the air: with ν = (v, ω) the ground velocity of O in body
axes and ν_r = (v − w_b, ω), w_b = Rᵀ W the wind in body axes,

    T_B = ½ νᵀ M_B ν,   T_A = ½ ν_rᵀ A ν_r,
    P = ∂T_B/∂v + ∂T_A/∂v_r,   H = ∂T_B/∂ω + ∂T_A/∂ω,
    dP/dt + ω × P = F,   dH/dt + ω × H + v × P_B + v_r × P_A = M_O,

where d/dt of ν_r is ν̇ − ẇ_b (:func:`parachute.analysis.symbolic.wind_kirchhoff_lhs`).  :func:`parachute.analysis.symbolic.wind_galilean_residual`
shows that a uniform wind, ẇ_b = −ω × w_b, gives the still-air equations in ν_r exactly,
and :func:`parachute.analysis.symbolic.wind_rhs_gap` measures :func:`parachute.core.kernel.rhs_wind` against the
derived equations at a state.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from .rigid import A11, A15, A33, A55, K1, Ixx, Iyy, Izz, kirchhoff_lhs, m, p, pd, q, qd, r, rd, u, ud, v, vd, w, wd

__all__ = ["WIND_SYMBOLS", "wind_kirchhoff_lhs", "wind_galilean_residual", "wind_rhs_gap"]

wx, wy, wz = sp.symbols("W_x W_y W_z", real=True)
wxd, wyd, wzd = sp.symbols(r"\dot{W}_x \dot{W}_y \dot{W}_z", real=True)

#: The wind's symbols: its body-axes components and their rates.
WIND_SYMBOLS = {s.name: s for s in (wx, wy, wz, wxd, wyd, wzd)}


def _matrix(mass, k1, ixx, iyy, izz, a11, a33, a55, a15) -> sp.Matrix:
    k = k1 + a15
    return sp.Matrix([
        [mass + a11, 0, 0, 0, k, 0],
        [0, mass + a11, 0, -k, 0, 0],
        [0, 0, mass + a33, 0, 0, 0],
        [0, -k, 0, ixx + a55, 0, 0],
        [k, 0, 0, 0, iyy + a55, 0],
        [0, 0, 0, 0, 0, izz],
    ])  # fmt: skip


@lru_cache(maxsize=1)
def wind_kirchhoff_lhs() -> sp.Matrix:
    """The left-hand side of Kirchhoff's equations in a wind, equal to (ΣF, ΣM_O).

    Returns
    -------
    sympy.Matrix, shape (6, 1)
        In the ground velocity ``u..r``, its rates, the wind ``W_x, W_y, W_z`` in body axes
        and its rates (module docstring); the loads F, M_O are those of the air-relative
        velocity.
    """
    mb = _matrix(m, K1, Ixx, Iyy, Izz, 0, 0, 0, 0)
    ma = _matrix(0, 0, 0, 0, 0, A11, A33, A55, A15)
    nu = sp.Matrix([u, v, w, p, q, r])
    nur = sp.Matrix([u - wx, v - wy, w - wz, p, q, r])
    pb, pa = mb * nu, ma * nur  # the impulses: ∂T_B/∂ν and ∂T_A/∂ν_r
    rates = {u: ud, v: vd, w: wd, p: pd, q: qd, r: rd, wx: wxd, wy: wyd, wz: wzd}

    def ddt(expr):
        return sum(sp.diff(expr, s) * rates[s] for s in rates)

    om, vel, velr = sp.Matrix([p, q, r]), nu[:3, 0], nur[:3, 0]
    lin, ang = pb[:3, 0] + pa[:3, 0], pb[3:, 0] + pa[3:, 0]
    f = lin.applyfunc(ddt) + om.cross(lin)
    mo = ang.applyfunc(ddt) + om.cross(ang) + vel.cross(pb[:3, 0]) + velr.cross(pa[:3, 0])
    return sp.Matrix.vstack(f, mo).applyfunc(sp.expand)


def wind_galilean_residual() -> sp.Matrix:
    """The wind's equations in a uniform wind, in the air-relative velocity, minus the still air's.

    Substitutes ν = ν_r + (w_b, 0), ν̇ = ν̇_r + (ẇ_b, 0) and ẇ_b = −ω × w_b (a constant W
    seen from the turning body) into :func:`wind_kirchhoff_lhs`, and subtracts
    :func:`parachute.analysis.symbolic.kirchhoff_lhs` of ν_r.

    Returns
    -------
    sympy.Matrix, shape (6, 1)
        Zero: the motion relative to the air is the still-air motion.
    """
    turn = -sp.Matrix([p, q, r]).cross(sp.Matrix([wx, wy, wz]))
    sub = {u: u + wx, v: v + wy, w: w + wz, ud: ud + turn[0], vd: vd + turn[1], wd: wd + turn[2],
           wxd: turn[0], wyd: turn[1], wzd: turn[2]}  # fmt: skip
    lhs = wind_kirchhoff_lhs().subs(sub, simultaneous=True)
    return (lhs - kirchhoff_lhs()).applyfunc(sp.expand)


@lru_cache(maxsize=1)
def _system():
    lhs = wind_kirchhoff_lhs()
    acc = [ud, vd, wd, pd, qd, rd]
    mat = lhs.jacobian(acc)
    rest = (lhs - mat * sp.Matrix(acc)).applyfunc(sp.expand)
    args = (m, K1, Ixx, Iyy, Izz, A11, A33, A55, A15, u, v, w, p, q, r, wx, wy, wz, wxd, wyd, wzd)
    return sp.lambdify(args, mat, "numpy"), sp.lambdify(args, rest, "numpy")


def wind_rhs_gap(x, params, rho: float, g: float, cn: float, ct: float, wind) -> float:
    """Largest gap between :func:`parachute.core.kernel.rhs_wind`'s accelerations and the derived ones.

    Parameters
    ----------
    x : array_like, shape (12,)
        State (ground velocity of O in body axes).
    params : array_like, shape (11,)
        :func:`parachute.model.dynamics.pack_params`.
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2].
    cn, ct : float
        Aerodynamic coefficients (any: the same enter both).
    wind : tuple of float
        ``(w_n, w_e, dw_n/dh, dw_e/dh)`` at the state's altitude [m/s, 1/s].

    Returns
    -------
    float
        max abs(ν̇_kernel − ν̇_derived) over the six speeds, where the derived ν̇ solves
        :func:`wind_kirchhoff_lhs` = the loads (:func:`parachute.core.kernel.loads` of the
        air-relative state) with ẇ_b = −ω × w_b + Rᵀ W' ḣ.
    """
    from ...core import kernel

    x = np.asarray(x, dtype=float)
    pk = np.asarray(params, dtype=float)
    wn, we, dwn, dwe = (float(c) for c in wind)
    out = np.empty(kernel.N_STATE)
    kernel.rhs_wind(x, pk, rho, g, cn, ct, wn, we, dwn, dwe, out)
    rm = np.empty((3, 3))
    kernel.euler_dcm(x[kernel.I_PHI], x[kernel.I_THETA], x[kernel.I_PSI], rm)
    wb = rm.T @ np.array([wn, we, 0.0])
    hdot = -(rm @ x[:3])[2]
    wbd = -np.cross(x[3:6], wb) + rm.T @ np.array([dwn, dwe, 0.0]) * hdot
    xr = x.copy()
    xr[:3] = x[:3] - wb
    loads = np.array(kernel.loads(xr, pk, rho, g, cn, ct), dtype=float)
    mass, k1, ixx, iyy, izz, a11, a33, a55, a15 = pk[0], pk[1], pk[2], pk[3], pk[4], *(rho * pk[5:9])
    args = (mass, k1, ixx, iyy, izz, a11, a33, a55, a15, *x[:6], *wb, *wbd)
    mat_f, rest_f = _system()
    derived = np.linalg.solve(np.asarray(mat_f(*args), float), loads - np.asarray(rest_f(*args), float).ravel())
    return float(np.max(np.abs(out[:6] - derived)))
