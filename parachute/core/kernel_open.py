"""The inflating canopy: Kirchhoff's equations with a growing apparent mass, dM/dt ν included.

The 6-DoF model of :mod:`parachute.core.kernel` flies a canopy that is open: its apparent
inertia A(ρ) = ρ A/ρ changes only with the density, and the paper leaves out the term
Ṁ ν that a changing A puts in Kirchhoff's equations.  During the opening the canopy and
the air it carries grow from nothing to their full size in a fraction of a second, and that
term is a large part of the opening load (:mod:`parachute.analysis.opening`).

Here the apparent inertia grows on a schedule, A(t) = s(t) ρ A/ρ, and the drag area with it,
S(t) = σ(t) S.  With ν = (v, ω) and the impulse (P, H) = (B + A(t)) ν, Kirchhoff's equations

    dP/dt + ω × P = F,    dH/dt + ω × H + v × P = M_O

give, since d/dt(M ν) = M ν̇ + Ṁ ν,

    M(t) ν̇ = f − Ṁ ν,   Ṁ = ṡ ρ A/ρ,

with f the forcing of :func:`parachute.core.kernel.rhs` (derived in sympy by
:mod:`parachute.analysis.symbolic.inflating`).  The density's own rate along the path is left
out, as in the paper: only the schedule changes A in time.  The apparent mass has inertia,
not weight: gravity acts on the physical mass m only.

The kernel is autonomous, as the compiled path wants: the time from line stretch is a
13th state, the clock ``t_open`` (:data:`I_CLOCK`, its rate 1), after the 12 canopy states of
:data:`parachute.core.kernel.STATE`.

The schedule (Knacke's power law, :class:`parachute.analysis.opening.Inflation`, with the
reefed stages of :class:`parachute.analysis.opening.Reefing`) is packed as growth pieces:
piece i starts at t0_i and grows the drag-area ratio from r_from_i to r_to_i over its fill
time f_i,

    σ(t) = r_from + (r_to − r_from) τ^n,   τ = clip((t − t0)/f, 0, 1),

the last piece whose t0 <= t holding (so a stage holds its ratio until the next disreef),
and the apparent mass follows it as s = σ^k (Inflation's law m_a = m_a0 (CdS/CdS_0)^k).

Parameters ``p`` (:data:`N_PARAMS` + 4 per piece, built by
:func:`parachute.systems.inflating.pack_inflating`): the 11 of
:func:`parachute.model.dynamics.pack_params`, then ``mass_rate_term`` (1: Ṁ ν in the
equations; 0: left out, the paper's equations), ``n``, ``k``, the number of pieces, and per
piece ``t0, fill, r_from, r_to``.
"""

from __future__ import annotations

import numpy as np

from . import kernel

__all__ = ["KERNEL_ID", "STATE_OPEN", "N_STATE_OPEN", "I_CLOCK", "N_PARAMS", "I_MASS_RATE_TERM",
           "I_EXPONENT", "I_MASS_EXPONENT", "I_PIECES", "PIECE", "schedule", "growth", "rhs"]  # fmt: skip

#: This kernel's id in ``p[0]`` of a packed vector (registered with its model,
#: :mod:`parachute.systems.registry`).
KERNEL_ID = 4
#: The state: the 6-DoF canopy state, then the clock ``t_open``, the time from line stretch [s].
STATE_OPEN: tuple[str, ...] = (*kernel.STATE, "t_open")
#: Length of the state.
N_STATE_OPEN = len(STATE_OPEN)
#: Index of the clock.
I_CLOCK = kernel.N_STATE
#: Index of the switch of the Ṁ ν term (1.0 on, 0.0 off).
I_MASS_RATE_TERM = kernel.N_PARAMS
#: Index of n, the drag-area growth exponent.
I_EXPONENT = kernel.N_PARAMS + 1
#: Index of k, the apparent-mass exponent (s = σ^k).
I_MASS_EXPONENT = kernel.N_PARAMS + 2
#: Index of the number of growth pieces.
I_PIECES = kernel.N_PARAMS + 3
#: Length of the parameters before the pieces.
N_PARAMS = kernel.N_PARAMS + 4
#: Numbers per piece: ``t0, fill, r_from, r_to``.
PIECE = 4

_M, _A11, _A33, _A55, _A15 = 0, 5, 6, 7, 8


def schedule(t, p, at):
    """The schedule packed in ``p`` after its first ``at`` entries, at the time ``t`` from line stretch.

    Parameters
    ----------
    t : float or complex
        The clock [s] (complex in a complex-step derivative: its real part picks the piece).
    p : array
        A kernel's parameters: ``at`` entries of its own, then ``mass_rate_term, n, k``, the
        number of pieces and the pieces (the module docstring's layout).
    at : int
        Where the schedule starts (:data:`parachute.core.kernel.N_PARAMS` here,
        :data:`parachute.core.kernel9.N_PARAMS9` for :mod:`parachute.core.kernel9_open`).

    Returns
    -------
    tuple
        ``(sigma, s, s_dot)``: σ = S(t)/S, s = σ^k = A(t)/A and ds/dt [1/s].

    Notes
    -----
    Hand-written (no scipy) because the compiled kernels call it at every evaluation.  The
    rate is that of the growth inside a fill, 0 on a hold; at a fill's end it jumps, as
    Knacke's law does.
    """
    n_pieces = int(p[at + 3])
    n = p[at + 1]
    k = p[at + 2]
    first = at + 4
    i = 0
    for j in range(1, n_pieces):
        if p[first + PIECE * j] <= t.real:
            i = j
    c = first + PIECE * i
    t0, fill, r0, r1 = p[c], p[c + 1], p[c + 2], p[c + 3]
    tau = (t - t0) / fill
    rate = 0.0 * tau
    if tau.real >= 1.0:  # the fill is over: the stage's ratio itself
        if r1 == 1.0:  # open: exactly 1, without a power (the rest of the descent evaluates this)
            return 1.0 + 0.0 * tau, 1.0 + 0.0 * tau, 0.0 * tau
        sigma = r1 + 0.0 * tau
    elif tau.real <= 0.0:
        sigma = r0 + 0.0 * tau
    else:
        sigma = r0 + (r1 - r0) * tau**n
        rate = (r1 - r0) * n * tau ** (n - 1.0) / fill
    if sigma.real <= 0.0:
        return 0.0 * sigma, 0.0 * sigma, 0.0 * rate
    s = sigma**k
    return sigma, s, k * s / sigma * rate


def growth(t, p):
    """The schedule of this kernel's parameters at the time ``t`` from line stretch (:func:`schedule`).

    Parameters
    ----------
    t : float or complex
        The clock [s].
    p : array
        The kernel's parameters (module docstring).

    Returns
    -------
    tuple
        ``(sigma, s, s_dot)``: σ = S(t)/S, s = σ^k = A(t)/A and ds/dt [1/s].
    """
    return schedule(t, p, kernel.N_PARAMS)


def rhs(x, p, rho, g, cn, ct, out):
    """Fill ``out`` (13) with the state derivative of the inflating canopy.

    Parameters
    ----------
    x : array, shape (13,)
        ``u v w p q r phi theta psi north east h t_open``.
    p : array
        The kernel's parameters (module docstring).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] at the canopy.
    cn, ct : float
        Aerodynamic coefficients of the open canopy at the current total angle of attack
        (scaled here by the drag-area ratio σ).
    out : array, shape (13,)

    Notes
    -----
    (B + s ρ A/ρ) ν̇ = f − ṡ ρ (A/ρ) ν with f the forcing of :func:`parachute.core.kernel.rhs`
    at the grown tensor and drag area.  With the growth finished (σ = s = 1, ṡ = 0) it does
    the floating-point operations of :func:`parachute.core.kernel.rhs`, so it returns the
    same numbers.
    """
    u, v, w, pp, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    sigma, s, s_dot = growth(x[I_CLOCK], p)
    rs = rho * s
    mx = p[_M] + rs * p[_A11]
    mz = p[_M] + rs * p[_A33]
    ix = p[2] + rs * p[_A55]
    iy = p[3] + rs * p[_A55]
    iz = p[4]
    k = p[1] + rs * p[_A15]
    fx, fy, fz, mox, moy, moz = kernel.loads(x, p, rho, g, cn * sigma, ct * sigma)
    p1, p2, p3, h1, h2, h3 = kernel.impulses(mx, mz, ix, iy, iz, k, u, v, w, pp, q, r)
    # Mdot nu = s_dot rho (A/rho) nu: the apparent part of the impulses (A66 = 0)
    c = p[I_MASS_RATE_TERM] * s_dot * rho
    if c != 0.0:  # inside a fill (the open canopy skips it: c * d would be exact zeros)
        d1, d2, d3, e1, e2, e3 = kernel.impulses(p[_A11], p[_A33], p[_A55], p[_A55], 0.0, p[_A15], u, v, w, pp, q, r)
    else:
        d1 = d2 = d3 = e1 = e2 = e3 = 0.0 * u
    f1 = fx - (q * p3 - r * p2) - c * d1
    f2 = fy - (r * p1 - pp * p3) - c * d2
    f3 = fz - (pp * p2 - q * p1) - c * d3
    f4 = mox - (q * h3 - r * h2) - (v * p3 - w * p2) - c * e1
    f5 = moy - (r * h1 - pp * h3) - (w * p1 - u * p3) - c * e2
    f6 = moz - (pp * h2 - q * h1) - (u * p2 - v * p1) - c * e3
    # the blocks of parachute.core.kernel.rhs: (u, q) [[mx, k], [k, iy]], (v, p) [[mx, -k], [-k, ix]]
    d_uq = mx * iy - k * k
    d_vp = mx * ix - k * k
    out[0] = (iy * f1 - k * f5) / d_uq
    out[4] = (mx * f5 - k * f1) / d_uq
    out[1] = (ix * f2 + k * f4) / d_vp
    out[3] = (mx * f4 + k * f2) / d_vp
    out[2] = f3 / mz
    out[5] = f6 / iz
    kernel.kinematics(u, v, w, pp, q, r, x[6], x[7], x[8], out)
    out[I_CLOCK] = 1.0 + 0.0 * x[I_CLOCK]
