"""The inflating canopy's derivation: Kirchhoff's equations with a time-varying apparent-inertia tensor.

Part of :mod:`parachute.analysis.symbolic` (its docstring describes the derivation).  The
tensor grows on a schedule, A(t) = s(t) A with A the open canopy's (Section I.A), so the
generalized mass matrix M(t) = B + s(t) A depends on time.  The impulse is still P = ∂T/∂ν of
T = ½ νᵀ M(t) ν, and Kirchhoff's equations dP/dt + ω × P = F, dH/dt + ω × H + v × P = M_O
hold for it (they are the body-axes form of d/dt(R P) = R F, the momentum balance of body
and air); but now dP/dt has a part ∂P/∂t = ṡ A ν that does not come through ν̇.  Written
as M(t) ν̇ = f − Ṁ ν, the kernel's form (:func:`parachute.core.kernel_open.rhs`), the term
Ṁ ν = ṡ A ν is the one the paper's equations leave out (:func:`parachute.analysis.symbolic.omitted_term`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from .rigid import A11, A15, A33, A55, generalized_mass_matrix, kirchhoff_lhs, p, pd, q, qd, r, rd, u, ud, v, vd, w, wd

__all__ = ["s", "s_dot", "inflating_mass_matrix", "inflating_kirchhoff_lhs", "omitted_term", "inflating_gaps",
           "two_body_omitted_term", "two_body_inflating_gaps"]

#: s, the apparent-inertia ratio A(t)/A, and its rate ṡ [1/s].
s, s_dot = sp.symbols(r"s \dot{s}", real=True)

_NU = (u, v, w, p, q, r)
_RATES = dict(zip(_NU, (ud, vd, wd, pd, qd, rd)))


def _apparent_part() -> sp.Matrix:
    """A, the apparent part of :func:`parachute.analysis.symbolic.rigid.generalized_mass_matrix`."""
    m = generalized_mass_matrix()
    return m - m.subs({A11: 0, A33: 0, A55: 0, A15: 0})


def inflating_mass_matrix() -> sp.Matrix:
    """M(t) = B + s A, the generalized mass matrix with the apparent inertia grown to the ratio s.

    Returns
    -------
    sympy.Matrix
        6 x 6, in the symbols of :mod:`parachute.analysis.symbolic.rigid` and ``s``.
    """
    m = generalized_mass_matrix()
    return m.subs({A11: 0, A33: 0, A55: 0, A15: 0}) + s * _apparent_part()


@lru_cache(maxsize=1)
def inflating_kirchhoff_lhs() -> sp.Matrix:
    """Left-hand side of Kirchhoff's equations with M(t), equal to (ΣF, ΣM_O).

    The impulses P = ∂T/∂v, H = ∂T/∂ω of T = ½ νᵀ M(t) ν; their time derivative by the
    chain rule through ν (the rates ν̇) and through s(t) (the rate ``s_dot``), then
    dP/dt + ω × P and dH/dt + ω × H + v × P.

    Returns
    -------
    sympy.Matrix
        The six rows, expanded.
    """
    nu = sp.Matrix(_NU)
    T = sp.expand((nu.T * inflating_mass_matrix() * nu)[0] / 2)
    vel, om = sp.Matrix([u, v, w]), sp.Matrix([p, q, r])
    P = sp.Matrix([sp.diff(T, x) for x in (u, v, w)])
    H = sp.Matrix([sp.diff(T, x) for x in (p, q, r)])

    def ddt(expr):
        return sum(sp.diff(expr, x) * rate for x, rate in _RATES.items()) + sp.diff(expr, s) * s_dot

    f = P.applyfunc(ddt) + om.cross(P)
    mo = H.applyfunc(ddt) + om.cross(H) + vel.cross(P)
    return sp.Matrix.vstack(f, mo).applyfunc(sp.expand)


def omitted_term() -> sp.Matrix:
    """What the time-varying tensor adds: the full left-hand side minus the paper's at the grown tensor.

    The paper's Kirchhoff equations (:func:`parachute.analysis.symbolic.kirchhoff_lhs`) with
    A replaced by s A are what a model gets that lets A change only as a parameter; the
    difference to :func:`inflating_kirchhoff_lhs` is Ṁ ν = ṡ A ν.

    Returns
    -------
    sympy.Matrix
        Six rows; ``omitted_term() - s_dot * A * nu`` expands to zero (``tests/test_symbolic.py``).
    """
    grown = kirchhoff_lhs().subs({A11: s * A11, A33: s * A33, A55: s * A55, A15: s * A15}, simultaneous=True)
    return (inflating_kirchhoff_lhs() - grown).applyfunc(sp.factor)


@lru_cache(maxsize=1)
def _lhs_function():
    from .rigid import Ixx, Iyy, Izz, K1, m

    args = (m, K1, Ixx, Iyy, Izz, A11, A33, A55, A15, s, s_dot, *_NU, *_RATES.values())
    return sp.lambdify(args, list(inflating_kirchhoff_lhs()), "numpy")


def inflating_gaps(pk, rho, g, cn, ct, x, rate=None) -> float:
    """Largest gap between the derived equations and the kernel at one state, relative to the terms' scale.

    Parameters
    ----------
    pk : numpy.ndarray
        The kernel's parameters (:mod:`parachute.core.kernel_open`).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2].
    cn, ct : float
        The open canopy's aerodynamic coefficients at the state's total angle of attack.
    x : numpy.ndarray, shape (13,)
        The state, its clock inside a fill for a non-zero ṡ.
    rate : float, optional
        The ṡ the derived equations take [1/s]; default the kernel's own (0 when its
        ``mass_rate_term`` is off).  Passing the schedule's ṡ to a kernel with the term off
        measures what leaving it out costs.

    Returns
    -------
    float
        max abs(lhs(ν, ν̇_kernel, s, ṡ) − (F, M_O)) / max abs of (F, M_O) and the lhs's
        terms, where ν̇_kernel is :func:`parachute.core.kernel_open.rhs`'s and (F, M_O) are
        :func:`parachute.core.kernel.loads` at the grown drag area.
    """
    from ...core import kernel, kernel_open

    out = np.empty(kernel_open.N_STATE_OPEN)
    kernel_open.rhs(x, pk, rho, g, cn, ct, out)
    sigma, s_, sd = kernel_open.growth(x[kernel_open.I_CLOCK], pk)
    loads = np.array(kernel.loads(x, pk, rho, g, cn * sigma, ct * sigma))
    a = [rho * pk[i] for i in (5, 6, 7, 8)]
    sd = pk[kernel_open.I_MASS_RATE_TERM] * sd if rate is None else float(rate)
    lhs = np.array(_lhs_function()(*pk[:5], *a, s_, sd, *x[:6], *out[:6]), dtype=float)
    scale = max(np.max(np.abs(loads)), np.max(np.abs(lhs)), np.max(np.abs(x[:6])) ** 2 * max(pk[0], 1.0))
    return float(np.max(np.abs(lhs - loads)) / scale)


# --------------------------------------------------------------------------- two bodies


def _nu9() -> sp.Matrix:
    """ν = (v, ω1, ω2), the two-body generalized speeds, in the two-body derivation's symbols."""
    from .twobody import two_body_symbols

    sy = two_body_symbols()
    return sp.Matrix([sy[n] for n in ("u", "v", "w", "p", "q", "r", "p_2", "q_2", "r_2")])


@lru_cache(maxsize=1)
def two_body_omitted_term() -> sp.Matrix:
    """The term a growing canopy tensor adds to the two-body equations: ṡ (∂M9/∂s) ν.

    The apparent inertia enters the two-body kinetic energy
    (:func:`parachute.analysis.symbolic.two_body_kinetic_energy`) only as ρ a_ij, so
    A(t) = s(t) A is ρ → ρ s there; the impulse ∂T/∂ν = M9(s) ν then changes through s at
    the rate ṡ (∂M9/∂s) ν besides M9 ν̇.

    Returns
    -------
    sympy.Matrix
        Nine rows in the symbols of :func:`parachute.analysis.symbolic.two_body_symbols`
        and ``s_dot``: ṡ ρ A ν1 on the canopy's six, zero on the payload's three
        (``tests/test_symbolic.py``).
    """
    from .twobody import two_body_kinetic_energy, two_body_symbols

    rho = two_body_symbols()["rho"]
    nu = _nu9()
    t_grown = two_body_kinetic_energy().subs(rho, rho * s)
    m9 = sp.hessian(t_grown, list(nu))
    return (s_dot * m9.diff(s) * nu).applyfunc(sp.expand)


@lru_cache(maxsize=1)
def _two_body_term_function():
    from .twobody import TWO_BODY_PARAMS, two_body_symbols

    sy = two_body_symbols()
    args = (*(sy[n] for n in TWO_BODY_PARAMS), sy["rho"], s_dot, *_nu9())
    return sp.lambdify(args, list(two_body_omitted_term()), "numpy")


def two_body_inflating_gaps(pk, rho, g, cn, ct, x) -> float:
    """Largest gap between :mod:`parachute.core.kernel9_open`'s Ṁ ν term and the derivation's, relative.

    The kernel's accelerations ν̇ and kernel9's at the same grown tensor and drag area
    (density ρ s, coefficients C σ/s) differ by the term alone: M9 (ν̇_open − ν̇_9) must be
    −ṡ (∂M9/∂s) ν of :func:`two_body_omitted_term`.

    Parameters
    ----------
    pk : numpy.ndarray
        The kernel's parameters (:mod:`parachute.core.kernel9_open`).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2].
    cn, ct : float
        The open canopy's aerodynamic coefficients at the state's total angle of attack.
    x : numpy.ndarray, shape (20,)
        The state, its clock inside a fill.

    Returns
    -------
    float
        max abs(M9 Δν̇ + term) / max abs(term).
    """
    from ...core import kernel9, kernel9_open

    out = np.empty(kernel9_open.N_STATE9_OPEN)
    kernel9_open.rhs(x, pk, rho, g, cn, ct, out)
    sigma, s_, sd = kernel9_open.growth(x[kernel9_open.I_CLOCK9], pk)
    p9 = np.array(pk[: kernel9.N_PARAMS9], dtype=float)
    x9 = np.array(x[: kernel9.N_STATE9], dtype=float)
    ref = np.empty(kernel9.N_STATE9)
    kernel9.rhs(x9, p9, rho * s_, g, cn * sigma / s_, ct * sigma / s_, ref)
    mm, f = np.zeros((9, 9)), np.zeros(9)
    kernel9.system(x9, p9, rho * s_, g, cn * sigma / s_, ct * sigma / s_, mm, f)
    speeds = [0, 1, 2, 3, 4, 5, kernel9.I_P2, kernel9.I_Q2, kernel9.I_R2]
    nu = x9[speeds]
    term = np.array(_two_body_term_function()(*p9, rho, sd, *nu), dtype=float)
    resid = mm @ (out[speeds] - ref[speeds]) + term
    return float(np.max(np.abs(resid)) / np.max(np.abs(term)))
