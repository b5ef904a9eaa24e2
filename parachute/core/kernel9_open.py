"""The inflating canopy on a swinging payload: the two-body equations with a growing apparent mass, dM/dt ν included.

:mod:`parachute.core.kernel9` with the canopy's apparent-inertia tensor and drag area on the
schedule of :mod:`parachute.core.kernel_open`: A(t) = s(t) ρ A/ρ and S(t) = σ(t) S.  The
apparent inertia belongs to the canopy (body 1) only, so the term the paper's equations leave
out enters the canopy's Kirchhoff rows alone:

    M9(t) ν̇ = f9 − [Ṁ1 ν1; 0],   Ṁ1 ν1 = ṡ ρ (A/ρ) ν1,   ν1 = (v, ω1),

with M9 and f9 those of :mod:`parachute.core.kernel9` at the grown tensor and drag area.  The
density's own rate along the path is left out, as there.

The kernel reuses kernel9's forcing and its structured solve unchanged: both read the density
only through ρ A_ij (the canopy's inertia) and ρ S C (the aerodynamic force), so they are called
with the density ρ s and the coefficients C σ/s, which gives ρ s A_ij and ρ σ S C (at s = 0,
the closed canopy at line stretch, both vanish).  With the growth finished (σ = s = 1, ṡ = 0)
it does kernel9's floating-point operations and returns its numbers.

State (:data:`STATE9_OPEN`, 20): :data:`parachute.core.kernel9.STATE9` and the clock ``t_open``
[s].  Parameters: the 14 of :func:`parachute.systems.twobody.pack_params9`, then the schedule in
the layout of :mod:`parachute.core.kernel_open` (``mass_rate_term, n, k``, the number of pieces,
the pieces), built by :func:`parachute.systems.inflating.pack_two_body_inflating`.
"""

from __future__ import annotations

from . import kernel, kernel9, kernel_open

__all__ = ["KERNEL_ID", "STATE9_OPEN", "N_STATE9_OPEN", "I_CLOCK9", "I_MASS_RATE_TERM9", "growth", "rhs"]

#: This kernel's id in ``p[0]`` of a packed vector (registered with its model,
#: :mod:`parachute.systems.registry`).
KERNEL_ID = 5
#: The state: the two-body state, then the clock ``t_open`` [s].
STATE9_OPEN: tuple[str, ...] = (*kernel9.STATE9, "t_open")
#: Length of the state.
N_STATE9_OPEN = len(STATE9_OPEN)
#: Index of the clock.
I_CLOCK9 = kernel9.N_STATE9
#: Index of the switch of the Ṁ ν term (1.0 on, 0.0 off).
I_MASS_RATE_TERM9 = kernel9.N_PARAMS9

_A11, _A33, _A55, _A15 = 9, 10, 11, 12


def growth(t, p):
    """The schedule of this kernel's parameters at the time ``t`` from line stretch.

    Parameters
    ----------
    t : float or complex
        The clock [s].
    p : array
        The kernel's parameters (module docstring).

    Returns
    -------
    tuple
        ``(sigma, s, s_dot)`` (:func:`parachute.core.kernel_open.schedule`).
    """
    return kernel_open.schedule(t, p, kernel9.N_PARAMS9)


def rhs(x, p, rho, g, cn, ct, out):
    """Fill ``out`` (20) with the state derivative of the inflating two-body system.

    Parameters
    ----------
    x : array, shape (20,)
        State (:data:`STATE9_OPEN`).
    p : array
        The kernel's parameters (module docstring).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] at the canopy.
    cn, ct : float
        Aerodynamic coefficients of the open canopy at its total angle of attack.
    out : array, shape (20,)
    """
    u, v, w, pp, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    sigma, s, s_dot = growth(x[I_CLOCK9], p)
    rs = rho * s
    if s.real > 0.0:
        scale = sigma / s
    else:  # line stretch: no tensor and no drag area (rs = 0)
        scale = 0.0 * s
    t = kernel9.forcing(x, p, rs, g, cn * scale, ct * scale)
    c = p[I_MASS_RATE_TERM9] * s_dot * rho
    if c != 0.0:  # inside a fill (the open canopy skips it: c * d would be exact zeros)
        d1, d2, d3, e1, e2, e3 = kernel.impulses(p[_A11], p[_A33], p[_A55], p[_A55], 0.0, p[_A15], u, v, w, pp, q, r)
    else:
        d1 = d2 = d3 = e1 = e2 = e3 = 0.0 * u
    acc = kernel9.mass_solve(p, rs, (t[9], t[10], t[11], t[12], t[13], t[14]),
                             (t[0] - c * d1, t[1] - c * d2, t[2] - c * d3, t[3] - c * e1, t[4] - c * e2,
                              t[5] - c * e3, t[6], t[7], t[8]))  # fmt: skip
    out[0] = acc[0]
    out[1] = acc[1]
    out[2] = acc[2]
    out[3] = acc[3]
    out[4] = acc[4]
    out[5] = acc[5]
    out[kernel9.I_P2] = acc[6]
    out[kernel9.I_Q2] = acc[7]
    out[kernel9.I_R2] = acc[8]
    kernel.kinematics(u, v, w, pp, q, r, x[6], x[7], x[8], out)
    e0, e1_, e2_, e3_ = x[kernel9.I_E0], x[kernel9.I_E1], x[kernel9.I_E2], x[kernel9.I_E3]
    p2, q2, r2 = x[kernel9.I_P2], x[kernel9.I_Q2], x[kernel9.I_R2]
    out[kernel9.I_E0] = -0.5 * (e1_ * p2 + e2_ * q2 + e3_ * r2)
    out[kernel9.I_E1] = 0.5 * (e0 * p2 + e2_ * r2 - e3_ * q2)
    out[kernel9.I_E2] = 0.5 * (e0 * q2 + e3_ * p2 - e1_ * r2)
    out[kernel9.I_E3] = 0.5 * (e0 * r2 + e1_ * q2 - e2_ * p2)
    out[I_CLOCK9] = 1.0 + 0.0 * x[I_CLOCK9]
