"""The two-body (9-DoF) equations of :mod:`parachute.core.kernel9` derived afresh from the kinetic energy, and their gaps against the kernel.

Part of :mod:`parachute.analysis.symbolic` (its docstring describes the derivation).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from .rigid import A11, A15, A33, A55, Ixx, Iyy, Izz, K1, generalized_mass_matrix, m, p, q, r, u, v, w

__all__ = ["TWO_BODY_PARAMS", "two_body_symbols", "two_body_rotations", "two_body_kinetic_energy", "two_body_mass_matrix", "joint_potential", "joint_spring_force", "joint_spring_residual", "two_body_forcing", "two_body_energy", "two_body_gaps"]


# --------------------------------------------------------------------------- two bodies
# The 9-DoF canopy-payload model of parachute.core.kernel9, derived from its kinetic energy.

#: The kernel's parameter order (:mod:`parachute.core.kernel9`); ``a_ij`` is A_ij / ρ.
TWO_BODY_PARAMS: tuple[str, ...] = (
    "m_c", "I_ct", "I_cz", "m_p", "I_p", "l_c", "L_2", "K_j", "D_j",
    "a_11", "a_33", "a_55", "a_15", "S",
)  # fmt: skip


def _hat(a) -> sp.Matrix:
    """[a]×, the cross-product matrix."""
    return sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def _vee(m) -> sp.Matrix:
    """The vector of a skew matrix: vee([a]×) = a."""
    return sp.Matrix([m[2, 1], m[0, 2], m[1, 0]])


@lru_cache(maxsize=1)
def two_body_symbols() -> dict[str, sp.Symbol]:
    """The symbols of the two-body derivation, by name.

    Returns
    -------
    dict
        ``u v w p q r`` (velocity of O and ω1, canopy axes; the 6-DoF symbols),
        ``p_2 q_2 r_2`` (ω2, payload axes), ``phi theta psi`` (canopy 3-2-1 Euler
        angles), ``e_0 .. e_3`` (payload quaternion, scalar first), ``h`` (altitude
        of O), ``R_ij`` (i, j = 1..3: the entries of R12 as free symbols), the
        parameters :data:`TWO_BODY_PARAMS`, ``rho``, ``g``, ``C_N``, ``C_T``.
    """
    out = {s.name: s for s in (u, v, w, p, q, r)}
    extra = "p_2 q_2 r_2 phi theta psi e_0 e_1 e_2 e_3 h rho g C_N C_T " + " ".join(TWO_BODY_PARAMS)
    out.update({s.name: s for s in sp.symbols(extra, real=True)})
    names = [f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
    out.update({n: sp.Symbol(n, real=True) for n in names})
    return out


def _sym(names: str) -> list[sp.Symbol]:
    s = two_body_symbols()
    return [s[n] for n in names.split()]


def _nu() -> sp.Matrix:
    """ν = (v, ω1, ω2), the generalized speeds of kernel9."""
    return sp.Matrix(_sym("u v w p q r p_2 q_2 r_2"))


def _r12_free() -> sp.Matrix:
    s = two_body_symbols()
    return sp.Matrix(3, 3, lambda i, j: s[f"R_{i + 1}{j + 1}"])


@lru_cache(maxsize=1)
def two_body_rotations() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """R1 (canopy to NED), R2 (payload to NED) and R12 = R1ᵀ R2, symbolically.

    Returns
    -------
    (sympy.Matrix, sympy.Matrix, sympy.Matrix)
        R1 = R_z(ψ) R_y(θ) R_x(φ) built from the three elementary rotations (3-2-1
        Euler angles), R2 from sympy's own quaternion (``e_0`` scalar; not normalized
        beforehand, sympy's matrix divides by the norm), and R12.
    """
    phi, th, psi, e0, e1, e2, e3 = _sym("phi theta psi e_0 e_1 e_2 e_3")
    c, s = sp.cos, sp.sin
    rx = sp.Matrix([[1, 0, 0], [0, c(phi), -s(phi)], [0, s(phi), c(phi)]])
    ry = sp.Matrix([[c(th), 0, s(th)], [0, 1, 0], [-s(th), 0, c(th)]])
    rz = sp.Matrix([[c(psi), -s(psi), 0], [s(psi), c(psi), 0], [0, 0, 1]])
    r1 = rz * ry * rx
    r2 = sp.Quaternion(e0, e1, e2, e3).to_rotation_matrix()
    return r1, r2, r1.T * r2


@lru_cache(maxsize=1)
def two_body_kinetic_energy() -> sp.Expr:
    """T of canopy, fluid and payload, with R12 as nine free symbols ``R_ij``.

    Returns
    -------
    sympy.Expr
        T = ½ m_c ‖v‖² + ½ ω1ᵀ I_c ω1 + ½ ν1ᵀ (ρA) ν1 + ½ m_p ‖v2‖² + ½ I_p ‖ω2‖²,
        with I_c = diag(I_ct, I_ct, I_cz), ρA the 6-DoF apparent-inertia tensor
        (:func:`generalized_mass_matrix` with no body: A_11 = A_22, A_33, A_44 =
        A_55, A_15 = A_51 = −A_24 = −A_42, A_66 = 0, each ρ a_ij), ν1 = (v, ω1) and
        the payload centre's velocity v2 = v + ω1 × c + R12 (ω2 × ℓ), c = (0, 0, l_c),
        ℓ = (0, 0, L_2), in canopy axes.

    Notes
    -----
    Written from the bodies, independently of :mod:`parachute.core.kernel9`: the
    payload's velocity from the chain O → C → centre, the fluid's energy from the
    same tensor as the 6-DoF model (Eq. 2).
    """
    mc, ict, icz, mp, ip, lc, l2, rho, a11, a33, a55, a15 = _sym(
        "m_c I_ct I_cz m_p I_p l_c L_2 rho a_11 a_33 a_55 a_15"
    )
    nu = _nu()
    vel, om1, om2 = nu[0:3, 0], nu[3:6, 0], nu[6:9, 0]
    no_body = {m: 0, K1: 0, Ixx: 0, Iyy: 0, Izz: 0}
    per_rho = {A11: rho * a11, A33: rho * a33, A55: rho * a55, A15: rho * a15}
    fluid = generalized_mass_matrix().subs(no_body | per_rho, simultaneous=True)
    nu1 = nu[0:6, 0]
    c = sp.Matrix([0, 0, lc])
    ell = sp.Matrix([0, 0, l2])
    v2 = vel + om1.cross(c) + _r12_free() * om2.cross(ell)
    t_canopy = mc * vel.dot(vel) / 2 + (ict * (om1[0] ** 2 + om1[1] ** 2) + icz * om1[2] ** 2) / 2
    t_fluid = (nu1.T * fluid * nu1)[0] / 2
    t_payload = mp * v2.dot(v2) / 2 + ip * om2.dot(om2) / 2
    return sp.expand(t_canopy + t_fluid + t_payload)


@lru_cache(maxsize=1)
def two_body_mass_matrix() -> sp.Matrix:
    """M9 = ∂²T/∂ν², the Hessian of :func:`two_body_kinetic_energy`.

    Returns
    -------
    sympy.Matrix, shape (9, 9)
        In ν = (v, ω1, ω2) and the free entries ``R_ij`` of R12.
    """
    return sp.hessian(two_body_kinetic_energy(), list(_nu()))


def joint_potential() -> sp.Expr:
    """The joint spring's potential V = (K_j/2)(3 − tr R12), R12 as free symbols.

    Returns
    -------
    sympy.Expr
    """
    (kj,) = _sym("K_j")
    return kj * (3 - _r12_free().trace()) / 2


def _virtual(expr, body: int) -> sp.Matrix:
    """∂expr/∂δθ of a virtual rotation of one body in its own axes (at fixed ν).

    Canopy (body 1): R1 → R1 (1 + [δθ]×), so R12 → (1 − [δθ]×) R12; payload
    (body 2): R2 → R2 (1 + [δθ]×), so R12 → R12 (1 + [δθ]×).
    """
    r12 = _r12_free()
    out = []
    for k in range(3):
        e = sp.zeros(3, 1)
        e[k] = 1
        dr = -_hat(e) * r12 if body == 1 else r12 * _hat(e)
        out.append(sum(sp.diff(expr, r12[i, j]) * dr[i, j] for i in range(3) for j in range(3)))
    return sp.Matrix(out)


@lru_cache(maxsize=1)
def joint_spring_force() -> sp.Matrix:
    """The spring's generalized force on ν, −∂V/∂δθ, from :func:`joint_potential`.

    Returns
    -------
    sympy.Matrix, shape (9, 1)
        Zero on v; on ω1 −∂V/∂δθ1 = (K_j/2) vee(R12 − R12ᵀ), the kernel's spring
        torque T_J on the canopy; on ω2 −∂V/∂δθ2 = −(K_j/2) vee(R12 − R12ᵀ), which is
        the kernel's −R21 T_J because a rotation's axis is its own image
        (:func:`joint_spring_residual`).
    """
    vpot = joint_potential()
    force = sp.Matrix.vstack(sp.zeros(3, 1), -_virtual(vpot, 1), -_virtual(vpot, 2))
    return force.applyfunc(sp.expand)


def joint_spring_residual() -> sp.Matrix:
    """The spring force minus the kernel's [0; T_J; −R21 T_J], R12 from a quaternion.

    Returns
    -------
    sympy.Matrix, shape (9, 1)
        Simplifies to zero: with R12 the rotation of a unit quaternion, the
        variation of V is exactly the kernel's spring torque on both bodies.
    """
    a, b, c, d = sp.symbols("a b c d", real=True)
    rq = sp.Quaternion(a, b, c, d).to_rotation_matrix()
    r12 = _r12_free()
    kj = two_body_symbols()["K_j"]
    tj = kj / 2 * _vee(r12 - r12.T)
    kernel_force = sp.Matrix.vstack(sp.zeros(3, 1), tj, -r12.T * tj)
    sub = {r12[i, j]: rq[i, j] for i in range(3) for j in range(3)}
    return (joint_spring_force() - kernel_force).subs(sub).applyfunc(sp.simplify)


@lru_cache(maxsize=1)
def two_body_forcing() -> sp.Matrix:
    """f9 of M9 ν̇ = f9 from Hamel's (Boltzmann-Hamel) equations on SE(3) × SO(3).

    Returns
    -------
    sympy.Matrix, shape (9, 1)
        In ν, the free ``R_ij`` of R12, the gravity direction ``G_1 G_2 G_3``
        (down in canopy axes, R1ᵀ e_z), g, ρ, ``C_N``, ``C_T`` and the parameters.

    Notes
    -----
    With P = ∂T/∂v, H1 = ∂T/∂ω1, H2 = ∂T/∂ω2 and the virtual rotations δθ1, δθ2 of
    each body in its own axes, Hamel's equations for the body velocities (v, ω1) of
    the canopy and ω2 of the payload read

        d/dt P + ω1 × P = Q_v,
        d/dt H1 + ω1 × H1 + v × P − ∂T/∂δθ1 = Q_ω1,
        d/dt H2 + ω2 × H2 − ∂T/∂δθ2 = Q_ω2,

    where d/dt ∂T/∂ν = M9 ν̇ + Σ ∂²T/∂ν∂R_ij Ṙ_ij with Ṙ12 = R12 [ω2]× − [ω1]× R12.
    The generalized forces Q: the aerodynamic force at O (normal force C_N q S
    against the cross-flow, tangential C_T q S against w, as the 6-DoF kernel),
    the weights m_c g at O and m_p g at the payload's centre through ∂v2/∂ν, the
    spring (:func:`joint_spring_force`) and the damper from Rayleigh's function
    R = (D_j/2) ‖R12 ω2 − ω1‖², Q = −∂R/∂ν.
    """
    sy = two_body_symbols()
    g, rho, cn, ct, mc, mp, dj, area = (sy[n] for n in "g rho C_N C_T m_c m_p D_j S".split())
    gdir = sp.Matrix(sp.symbols("G_1 G_2 G_3", real=True))
    nu = _nu()
    nul = list(nu)
    vel, om1, om2 = nu[0:3, 0], nu[3:6, 0], nu[6:9, 0]
    r12 = _r12_free()
    T = two_body_kinetic_energy()
    grad = sp.Matrix([sp.diff(T, s) for s in nul])
    P, H1, H2 = grad[0:3, 0], grad[3:6, 0], grad[6:9, 0]
    r12dot = r12 * _hat(om2) - _hat(om1) * r12
    pairs = [(i, j) for i in range(3) for j in range(3)]
    config_rate = sp.Matrix(
        [sum(sp.diff(grad[k], r12[i, j]) * r12dot[i, j] for i, j in pairs) for k in range(9)]
    )
    gyro = sp.Matrix.vstack(om1.cross(P), om1.cross(H1) + vel.cross(P), om2.cross(H2))
    shape = sp.Matrix.vstack(sp.zeros(3, 1), _virtual(T, 1), _virtual(T, 2))
    # generalized forces
    s_xy = sp.sqrt(vel[0] ** 2 + vel[1] ** 2)
    qs = rho * vel.dot(vel) * area / 2
    f_aero = sp.Matrix([-cn * qs * vel[0] / s_xy, -cn * qs * vel[1] / s_xy, -ct * qs])
    c = sp.Matrix([0, 0, sy["l_c"]])
    ell = sp.Matrix([0, 0, sy["L_2"]])
    v2 = vel + om1.cross(c) + r12 * om2.cross(ell)
    j2 = v2.jacobian(nul)
    q_ext = sp.Matrix.vstack(f_aero + mc * g * gdir, sp.zeros(6, 1)) + j2.T * (mp * g * gdir)
    rel = r12 * om2 - om1
    rayleigh = dj * rel.dot(rel) / 2
    q_damp = -sp.Matrix([sp.diff(rayleigh, s) for s in nul])
    return q_ext + joint_spring_force() + q_damp - gyro + shape - config_rate


@lru_cache(maxsize=1)
def two_body_energy() -> sp.Expr:
    """Total energy E(x) of the two-body system as a function of its state.

    Returns
    -------
    sympy.Expr
        T + V + U with T and V of :func:`two_body_kinetic_energy` and
        :func:`joint_potential` at R12 of :func:`two_body_rotations`, and gravity's
        U = −g [(m_c + m_p) z_O + m_p (R1 (c + R12 ℓ))_z], z_O = −h (NED, down).
    """
    sy = two_body_symbols()
    r1, _, r12 = two_body_rotations()
    sub = {_r12_free()[i, j]: r12[i, j] for i in range(3) for j in range(3)}
    g, mc, mp, h = sy["g"], sy["m_c"], sy["m_p"], sy["h"]
    zc = (r1 * (sp.Matrix([0, 0, sy["l_c"]]) + r12 * sp.Matrix([0, 0, sy["L_2"]])))[2]
    pot = -g * ((mc + mp) * (-h) + mp * zc)
    return (two_body_kinetic_energy() + joint_potential()).subs(sub, simultaneous=True) + pot


_STATE9_SYMBOLS = "u v w p q r phi theta psi north east h p_2 q_2 r_2 e_0 e_1 e_2 e_3"


@lru_cache(maxsize=1)
def _two_body_numeric():
    """Lambdified functions of the two-body derivation (built once, a few seconds)."""
    sy = two_body_symbols()
    nu = list(_nu())
    r12 = list(_r12_free())
    pars = [sy[n] for n in TWO_BODY_PARAMS]
    gdir = list(sp.symbols("G_1 G_2 G_3", real=True))
    args = nu + r12 + pars + [sy["rho"], sy["g"], sy["C_N"], sy["C_T"]] + gdir
    r1, _, r12x = two_body_rotations()
    angles = _sym("phi theta psi e_0 e_1 e_2 e_3")
    north, east = sp.symbols("north east", real=True)
    sy_x = sy | {"north": north, "east": east}
    xs = [sy_x[n] for n in _STATE9_SYMBOLS.split()]
    e = two_body_energy()
    egrad = [sp.diff(e, s) for s in xs]
    return {
        "rot": sp.lambdify(angles, (r1, r12x), cse=True),
        "mm": sp.lambdify(args, two_body_mass_matrix(), cse=True),
        "f": sp.lambdify(args, two_body_forcing(), cse=True),
        "spring": sp.lambdify(args, joint_spring_force(), cse=True),
        "egrad": sp.lambdify(xs + pars + [sy["rho"], sy["g"]], egrad, cse=True),
        "energy": sp.lambdify(xs + pars + [sy["rho"], sy["g"]], e, cse=True),
    }


def two_body_gaps(x, params, rho: float, g: float, cn: float, ct: float) -> dict[str, float]:
    """The derivation against :func:`parachute.core.kernel9.system` at one state, as relative gaps.

    Parameters
    ----------
    x : array_like, shape (19,)
        State (:data:`parachute.core.kernel9.STATE9`) with a cross-flow (u, v) ≠ 0; the
        quaternion need not be unit.
    params : array_like, shape (14,)
        The kernel's parameters (:data:`TWO_BODY_PARAMS`,
        :func:`parachute.systems.twobody.pack_params9`).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] at the canopy.
    cn, ct : float
        Aerodynamic coefficients (any values: the check does not need them to
        belong to the angle of attack).

    Returns
    -------
    dict
        Relative gaps, each the largest absolute difference over the largest value
        (over K_j for the spring):

        * ``mass_matrix``: the kernel's M9 against ∂²T/∂ν² (:func:`two_body_mass_matrix`);
        * ``forcing``: the kernel's f9 against :func:`two_body_forcing`;
        * ``spring``: the kernel's f9 at rest (ν = 0) without gravity and
          aerodynamics, the spring's force alone, against :func:`joint_spring_force`;
        * ``power``: the residual dE/dt − F_a·v + D_j ‖R12 ω2 − ω1‖² over the sum of the
          magnitudes of the terms of dE/dt = ∇E · ẋ, with ẋ from
          :func:`parachute.core.kernel9.rhs` and E of :func:`two_body_energy`;
        * ``energy``: :func:`parachute.core.kernel9.energy` (kinetic plus spring)
          against :func:`two_body_energy` with g = 0.
    """
    from ...core import kernel9

    x = np.asarray(x, dtype=float)
    pv = np.asarray(params, dtype=float)
    fn = _two_body_numeric()
    r1, r12 = (np.asarray(a, dtype=float) for a in fn["rot"](*x[6:9], *x[15:19]))
    nu = np.r_[x[0:6], x[12:15]]
    args = [*nu, *r12.ravel(), *pv, rho, g, cn, ct, *r1[2, :]]
    mm_s = np.asarray(fn["mm"](*args), dtype=float)
    f_s = np.asarray(fn["f"](*args), dtype=float).ravel()
    spring_s = np.asarray(fn["spring"](*args), dtype=float).ravel()
    # |T_J| <= K_j: the spring's own scale (its largest entry vanishes near a half turn)
    spring_scale = max(pv[TWO_BODY_PARAMS.index("K_j")], np.max(np.abs(spring_s)), 1e-300)

    mm_k, f_k = np.zeros((9, 9)), np.zeros(9)
    kernel9.system(x, pv, rho, g, cn, ct, mm_k, f_k)
    # at rest, without gravity and aerodynamics, f9 is the spring's force alone
    rest = x.copy()
    rest[0:6] = rest[12:15] = 0.0
    spring_k = np.zeros(9)
    kernel9.system(rest, pv, rho, 0.0, 0.0, 0.0, np.zeros((9, 9)), spring_k)
    xdot = np.zeros(kernel9.N_STATE9)
    kernel9.rhs(x, pv, rho, g, cn, ct, xdot)
    terms = np.asarray(fn["egrad"](*x, *pv, rho, g), dtype=float) * xdot
    e_s = float(fn["energy"](*x, *pv, rho, 0.0))
    u_, v_, w_ = x[0:3]
    qs = 0.5 * rho * (u_**2 + v_**2 + w_**2) * pv[TWO_BODY_PARAMS.index("S")]
    p_aero = -cn * qs * np.hypot(u_, v_) - ct * qs * w_
    rel = r12 @ x[12:15] - x[3:6]
    p_damp = -pv[TWO_BODY_PARAMS.index("D_j")] * rel @ rel
    scale = np.sum(np.abs(terms)) + abs(p_aero) + abs(p_damp)
    return {
        "mass_matrix": float(np.max(np.abs(mm_k - mm_s)) / np.max(np.abs(mm_s))),
        "forcing": float(np.max(np.abs(f_k - f_s)) / np.max(np.abs(f_s))),
        "spring": float(np.max(np.abs(spring_k - spring_s)) / spring_scale),
        "power": float(abs(np.sum(terms) - p_aero - p_damp) / scale),
        "energy": float(abs(kernel9.energy(x, pv, rho) - e_s) / abs(e_s)),
    }
