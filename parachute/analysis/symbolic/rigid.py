"""The rigid body's derivation: Kirchhoff's equations with the axisymmetric tensor, Eqs. (7)-(8) as printed and their errata, the lateral-stability proof.

Part of :mod:`parachute.analysis.symbolic` (its docstring describes the derivation).
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

__all__ = ["SYMBOLS", "generalized_mass_matrix", "kirchhoff_lhs", "paper_eq7_8", "eq7_8_errata", "kinetic_energy", "lateral_trace", "lateral_matrix", "lateral_null_residual", "lateral_minor_sum", "lateral_minor_sum_closed_form", "equilibrium_cn0_qs"]


t = sp.Symbol("t")
m, A11, A33, A55, A15, K1, Ixx, Iyy, Izz = sp.symbols(
    "m A_11 A_33 A_55 A_15 K_1 I_xx I_yy I_zz", real=True
)
u, v, w, p, q, r = sp.symbols("u v w p q r", real=True)
ud, vd, wd, pd, qd, rd = sp.symbols(r"\dot{u} \dot{v} \dot{w} \dot{p} \dot{q} \dot{r}", real=True)

#: The symbols, by name, for callers that build on the derivation.
SYMBOLS = {
    s.name: s
    for s in (m, A11, A33, A55, A15, K1, Ixx, Iyy, Izz, u, v, w, p, q, r, ud, vd, wd, pd, qd, rd)
}


def generalized_mass_matrix() -> sp.Matrix:
    """B + A about O for an axisymmetric canopy (A_66 = 0), symbolically."""
    k = K1 + A15
    return sp.Matrix(
        [
            [m + A11, 0, 0, 0, k, 0],
            [0, m + A11, 0, -k, 0, 0],
            [0, 0, m + A33, 0, 0, 0],
            [0, -k, 0, Ixx + A55, 0, 0],
            [k, 0, 0, 0, Iyy + A55, 0],
            [0, 0, 0, 0, 0, Izz],
        ]
    )


def kinetic_energy() -> sp.Expr:
    """T = ½ νᵀ M ν of body and fluid (Eq. 2 plus the body's own)."""
    nu = sp.Matrix([u, v, w, p, q, r])
    return sp.expand((nu.T * generalized_mass_matrix() * nu)[0] / 2)


@lru_cache(maxsize=1)
def kirchhoff_lhs() -> sp.Matrix:
    """Left-hand side of Kirchhoff's equations, equal to (ΣF, ΣM_O).

    The impulses are P = ∂T/∂v and H = ∂T/∂ω of :func:`kinetic_energy`;
    dP/dt + ω × P and dH/dt + ω × H + v × P.
    """
    T = kinetic_energy()
    vel = sp.Matrix([u, v, w])
    om = sp.Matrix([p, q, r])
    P = sp.Matrix([sp.diff(T, s) for s in (u, v, w)])
    H = sp.Matrix([sp.diff(T, s) for s in (p, q, r)])
    rates = {u: ud, v: vd, w: wd, p: pd, q: qd, r: rd}

    def ddt(expr):
        return sum(sp.diff(expr, s) * rates[s] for s in rates)

    f = P.applyfunc(ddt) + om.cross(P)
    mo = H.applyfunc(ddt) + om.cross(H) + vel.cross(P)
    return sp.Matrix.vstack(f, mo).applyfunc(sp.expand)


def paper_eq7_8(corrected: bool = False) -> sp.Matrix:
    """Eqs. (7)-(8) as printed (five rows), or with the errata corrected.

    The printed Eq. (7) second row has (m + A_11)(v̇ − u r) and Eq. (8) first row
    has −(K_1 + A_15)(v̇ − w p − u r); Kirchhoff's equations give + u r in both
    (``corrected=True``).  The printed equations also omit the third moment
    equation, I_zz ṙ + (I_yy − I_xx) p q = N (here zero for I_xx = I_yy).

    Parameters
    ----------
    corrected : bool
        False for the rows as printed, True with the sign of u r corrected.

    Returns
    -------
    sympy.Matrix
        The five left-hand sides, expanded.
    """
    k = K1 + A15
    s = 1 if corrected else -1
    rows = [
        (m + A11) * (ud - v * r) + (m + A33) * w * q + k * (qd + r * p),
        (m + A11) * (vd + s * u * r) - (m + A33) * w * p - k * (pd - q * r),
        (m + A33) * wd - (m + A11) * (u * q - v * p) - k * (p**2 + q**2),
        (Ixx + A55) * pd - k * (vd - w * p + s * u * r) - (Iyy + A55 - Izz) * q * r + (A33 - A11) * v * w,
        (Iyy + A55) * qd + k * (ud + w * q - v * r) + (Ixx + A55 - Izz) * p * r - (A33 - A11) * u * w,
    ]
    return sp.Matrix(rows).applyfunc(sp.expand)


def eq7_8_errata() -> dict[str, sp.Expr]:
    """Derived minus printed, row by row (zero rows are not listed).

    Returns
    -------
    dict
        ``{"F_y": 2 (m + A_11) u r, "M_x": -2 (K_1 + A_15) u r}`` for the
        printed equations, plus ``"N"`` for the missing yaw equation.
    """
    lhs = kirchhoff_lhs()
    printed = paper_eq7_8(corrected=False)
    names = ["F_x", "F_y", "F_z", "M_x", "M_y"]
    out = {}
    for i, name in enumerate(names):
        d = sp.factor(sp.expand(lhs[i] - printed[i]))
        if d != 0:
            out[name] = d
    out["N"] = sp.factor(lhs[5])
    return out


def equilibrium_cn0_qs() -> sp.Expr:
    """C_N0 q S at the Eaton equilibrium from Eqs. (14) and (16).

    Eq. (14): C_N0 q S = −m g sin θ0; Eq. (16): m g z_CG sin θ0 = (A_33 − A_11) u0 w0.
    Hence C_N0 q S = −(A_33 − A_11) u0 w0 / z_CG.
    """
    g, zc, th, u0, w0, cnqs = sp.symbols("g z_CG theta_0 u_0 w_0 C_N0qS", real=True)
    sol = sp.solve(
        [sp.Eq(cnqs, -m * g * sp.sin(th)), sp.Eq(m * g * zc * sp.sin(th), (A33 - A11) * u0 * w0)],
        [cnqs, sp.sin(th)],
        dict=True,
    )[0]
    return sp.simplify(sol[cnqs])


def lateral_trace() -> sp.Expr:
    """Trace of A_lat (Eqs. 33, 35) with C_N0 from :func:`equilibrium_cn0_qs`.

    The trace is the sum of the eigenvalues; A_lat has two zero eigenvalues, so the
    trace is the sum of the other three.  The result is (A_33 − A_11) times a
    factor that is positive for z_CG > 0, K_1 > 0 and w0 > 0: for A_33 > A_11 at
    least one eigenvalue has a positive real part.
    """
    zc, u0, w0, g, th = sp.symbols("z_CG u_0 w_0 g theta_0", positive=True)
    k = K1 + A15
    mx = m + A11
    mz = m + A33
    cnqs = -(A33 - A11) * u0 * w0 / zc
    # Y coefficient on v' in Eq. (33): -(1/2 rho A V0^2 C_N0 / u0) / (m + A11)
    yv = -cnqs / u0 / mx
    yp = mz * w0 / mx
    inv_p = 1 / (Ixx + A55 - k**2 / mx)
    pdot_v = inv_p * (k * yv - (A33 - A11) * w0)
    pdot_p = inv_p * k * (yp - w0)
    vdot_v = yv + k / mx * pdot_v
    return sp.factor(sp.simplify(vdot_v + pdot_p))


def lateral_matrix() -> tuple[sp.Matrix, dict]:
    """A_lat over (v', p', r', φ', ψ') from Eqs. (33), (35), (37), (38), (40), symbolically.

    sin θ0 is eliminated with Eq. (16), sin θ0 = (A_33 − A_11) u0 w0 / (m g z_CG),
    and C_N0 q S with :func:`equilibrium_cn0_qs`; cos θ0 stays a symbol ``c_0``.

    Returns
    -------
    (sympy.Matrix, dict)
        The 5x5 matrix and the symbols used (``u_0, w_0, z_CG, g, c_0``).
    """
    zc, u0, w0, g, c0 = sp.symbols("z_CG u_0 w_0 g c_0", positive=True)
    k = K1 + A15
    mx, mz, da = m + A11, m + A33, A33 - A11
    s0 = da * u0 * w0 / (m * g * zc)
    yv = da * w0 / (zc * mx)  # -(C_N0 q S / u0) / (m + A11)
    yp = mz * w0 / mx
    yphi = m * g * c0 / mx
    inv_p = 1 / (Ixx + A55 - k**2 / mx)
    pv = inv_p * (k * yv - da * w0)
    pp = inv_p * k * (yp - w0)
    pphi = inv_p * (k * yphi - m * g * zc * c0)
    a = sp.Matrix(
        [
            [yv + k / mx * pv, yp + k / mx * pp, -u0, yphi + k / mx * pphi, 0],
            [pv, pp, 0, pphi, 0],
            [0, 0, 0, 0, 0],
            [0, 1, s0 / c0, 0, 0],
            [0, 0, 1 / c0, 0, 0],
        ]
    )
    return a, {"u_0": u0, "w_0": w0, "z_CG": zc, "g": g, "c_0": c0, "sin_theta_0": s0}


def lateral_null_residual() -> sp.Matrix:
    """A_lat applied to (−u0, 0, 0, tan θ0, sec θ0); simplifies to zero.

    This vector is the turn of the axisymmetric body about its own z axis: the
    glide seen from a rotated body frame, an equilibrium too.  With the zero ψ'
    column and the zero r' row it makes zero a triple eigenvalue of A_lat, so the
    remaining pair has Re λ = trace(A_lat) / 2 (:func:`lateral_trace`).
    """
    a, s = lateral_matrix()
    vec = sp.Matrix([-s["u_0"], 0, 0, s["sin_theta_0"] / s["c_0"], 1 / s["c_0"]])
    return (a * vec).applyfunc(sp.simplify)


def lateral_minor_sum() -> sp.Expr:
    """Sum of the 2x2 principal minors of A_lat's (v', p', φ') block.

    With the triple zero eigenvalue, A_lat's characteristic polynomial is
    λ³ (λ² − T λ + c₂) with T the trace; the live pair is stable iff T < 0 and
    c₂ > 0.  The paper's rule covers T only.
    """
    a, _ = lateral_matrix()
    b = a.extract([0, 1, 3], [0, 1, 3])
    c2 = sum(b.extract([i, j], [i, j]).det() for i, j in ((0, 1), (0, 2), (1, 2)))
    return sp.factor(sp.simplify(c2))


def lateral_minor_sum_closed_form() -> sp.Expr:
    """c₂ = N / (z_CG det) with det = (m + A_11)(I_xx + A_55) − (K_1 + A_15)² and

    N = (A_33 − A_11) w0² [z_CG (m + A_33) − K] + m g z_CG cos θ0 [z_CG (m + A_11) − K],
    K = K_1 + A_15.  For K = m z_CG: N = z_CG [(A_33 − A_11) A_33 w0² + A_11 m g z_CG cos θ0].
    """
    _, s = lateral_matrix()
    zc, w0, g, c0 = s["z_CG"], s["w_0"], s["g"], s["c_0"]
    k = K1 + A15
    det = (m + A11) * (Ixx + A55) - k**2
    n = (A33 - A11) * w0**2 * (zc * (m + A33) - k) + m * g * zc * c0 * (zc * (m + A11) - k)
    return n / (zc * det)

