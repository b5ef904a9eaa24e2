"""Linearization at an equilibrium: the nonlinear model's Jacobian and Appendix A.

Two independent routes that must agree to rounding:

(a) :func:`jacobian`, the complex-step derivative of :meth:`Model.rhs
    <parachute.dynamics.Model.rhs>` with respect to the nine dynamic states
    (u v w p q r φ θ ψ): exact to machine precision, no step-size trade-off;
(b) :func:`appendix_a`, the paper's small-disturbance equations (32)-(40), coded as
    printed except for the errata listed in its docstring.

The longitudinal and lateral blocks are ``A_long`` over (u', w', q', θ') (Eq. 21)
and ``A_lat`` over (v', p', r', φ', ψ') (Eq. 24).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .aero import AeroModel, PolynomialAero
from .dynamics import DYNAMIC_STATES, Model
from .equilibrium import Equilibrium
from .inertia import apparent_terms

__all__ = [
    "LONG",
    "LAT",
    "LinearModel",
    "jacobian",
    "linearize",
    "appendix_a",
    "Mode",
    "modes",
]

#: Longitudinal state names, Eq. (21).
LONG = ("u", "w", "q", "theta")
#: Lateral state names, Eq. (24).
LAT = ("v", "p", "r", "phi", "psi")
_DYN = DYNAMIC_STATES


@dataclass(frozen=True)
class LinearModel:
    """ẋ' = A x' about an equilibrium, split as the paper does.

    Attributes
    ----------
    a : numpy.ndarray, shape (9, 9)
        Full Jacobian over (u v w p q r φ θ ψ).
    a_long : numpy.ndarray, shape (4, 4)
        Over (u', w', q', θ').
    a_lat : numpy.ndarray, shape (5, 5)
        Over (v', p', r', φ', ψ').
    coupling : float
        Largest absolute entry coupling the two blocks (zero in exact arithmetic).
    method : str
        How ``a`` was obtained.
    equilibrium : Equilibrium
    """

    a: np.ndarray
    a_long: np.ndarray
    a_lat: np.ndarray
    coupling: float
    method: str
    equilibrium: Equilibrium = field(repr=False)

    def frame(self, which: str = "long") -> pd.DataFrame:
        """``A_long`` or ``A_lat`` as a labelled DataFrame (row: derivative of)."""
        names = LONG if which == "long" else LAT
        mat = self.a_long if which == "long" else self.a_lat
        lab = [n + "'" for n in names]
        return pd.DataFrame(mat, index=lab, columns=lab)


def _split(a9: np.ndarray):
    il = [_DYN.index(n) for n in LONG]
    it = [_DYN.index(n) for n in LAT]
    coupling = max(np.max(np.abs(a9[np.ix_(il, it)])), np.max(np.abs(a9[np.ix_(it, il)])))
    return a9[np.ix_(il, il)], a9[np.ix_(it, it)], float(coupling)


def jacobian(model: Model, x0: np.ndarray, h: float = 1e-30) -> np.ndarray:
    """Complex-step Jacobian of the nine dynamic state rates at ``x0``.

    Parameters
    ----------
    model : Model
    x0 : numpy.ndarray, shape (12,)
        State to linearize about.
    h : float
        Imaginary step; any value far below the states' scale works (no
        subtractive cancellation).

    Returns
    -------
    numpy.ndarray, shape (n, n)
        ∂ẋ_i/∂x_j over ``model.dynamic_states`` (u v w p q r φ θ ψ for the 6-DoF).
    """
    x0 = np.asarray(x0, dtype=float)
    idx = [model.state_names.index(n) for n in model.dynamic_states]
    jac = np.empty((len(idx), len(idx)))
    for col, j in enumerate(idx):
        xc = x0.astype(complex)
        xc[j] += 1j * h
        jac[:, col] = np.imag(model.rhs(0.0, xc)[idx]) / h
    return jac


def linearize(
    eq: Equilibrium, aero: AeroModel | None = None, model: Model | None = None
) -> LinearModel:
    """Linearize the nonlinear model at ``eq`` by complex step.

    Parameters
    ----------
    eq : Equilibrium
    aero : AeroModel, optional
        Aerodynamics (defaults to Eqs. 9-10 from ``eq.params``).
    model : Model, optional
        A prebuilt model (overrides ``aero``).

    Returns
    -------
    LinearModel
    """
    model = Model(eq.params, aero) if model is None else model
    a9 = jacobian(model, eq.state())
    al, at, c = _split(a9)
    return LinearModel(a9, al, at, c, "complex-step", eq)


def appendix_a(eq: Equilibrium, aero: AeroModel | None = None) -> LinearModel:
    """The paper's small-disturbance equations (32)-(40) as matrices.

    Parameters
    ----------
    eq : Equilibrium
        Equilibrium to linearize about (u0, w0, θ0, α0).
    aero : AeroModel, optional
        Aerodynamics with ``coefficients`` and ``derivatives`` (defaults to Eqs. 9-10).

    Returns
    -------
    LinearModel
        ``method == "appendix-a"``; the 9x9 ``a`` holds both blocks and zeros.

    Notes
    -----
    Coded as printed, except:

    * Eqs. (35)-(36) write C_N,t where Eqs. (32)-(33) write C_N,0.  At trim C_N,t = 0
      by definition, but the equilibrium is at α0 ≠ α_t, so C_N,0 = C_N(α0) is meant.
    * Eq. (36) divides by I_yy + A_15 in its second line; I_yy + A_55 is meant.
    * The slopes C_Nα(2α0/α_T − 1) and C_Tα α0/α_T multiply (w0 u' − u0 w'), which
      is V0² δα in radians: the slopes must be per radian, although Tables 1 and 5
      print them per degree.
    * "A" in ½ρA is the reference area π D_P²/4, not an apparent-inertia term.
    """
    p = eq.params
    aero = PolynomialAero.from_params(p) if aero is None else aero
    t = apparent_terms(p)
    m, g, rho, s = p.mass, p.gravity, p.density, p.area
    k = p.k1 + t.a15
    mx = m + t.a11  # m + A11
    mz = m + t.a33  # m + A33
    iyy = p.iyy + t.a55
    ixx = p.ixx + t.a55
    da = t.a33 - t.a11
    zc = p.z_cg
    u0, w0, th0, a0 = eq.u, eq.w, eq.theta, eq.alpha
    cn0, ct0 = aero.coefficients(a0)
    dcn, dct = aero.derivatives(a0)  # C_Na(2 a0/aT - 1), C_Ta a0/aT for Eqs. (9)-(10)
    half = 0.5 * rho * s
    c0, s0 = np.cos(th0), np.sin(th0)

    # --- longitudinal, Eqs. (32), (34), (36), (39); columns (u', w', q', theta')
    # Eq. (32): u_dot' = inv_x * { ... }
    inv_x = 1.0 / (mx - k * k / iyy)
    bracket_m = np.array([-da * w0, -da * u0, k * w0, m * g * zc * c0])  # [K w0 q' - dA(...) + m g z th']
    aero_x = -half * np.array(
        [dcn * w0 + cn0 * 2 * u0, -dcn * u0 + cn0 * 2 * w0, 0.0, 0.0]
    )
    udot = inv_x * (
        np.array([0.0, 0.0, -mz * w0, 0.0])
        + (k / iyy) * bracket_m
        + np.array([0.0, 0.0, 0.0, -m * g * c0])
        + aero_x
    )
    # Eq. (34)
    aero_z = -half * np.array(
        [2 * u0 * ct0 + dct * w0, 2 * w0 * ct0 - dct * u0, 0.0, 0.0]
    )
    wdot = (np.array([0.0, 0.0, mx * u0, -m * g * s0]) + aero_z) / mz
    # Eq. (36): q_dot' = { -K [u_dot' + w0 q'] + dA (w0 u' + u0 w') - m g z th' cos } / Iyy'
    qdot = (
        -k * (udot + np.array([0.0, 0.0, w0, 0.0]))
        + np.array([da * w0, da * u0, 0.0, -m * g * zc * c0])
    ) / iyy
    thdot = np.array([0.0, 0.0, 1.0, 0.0])  # Eq. (39)
    a_long = np.vstack([udot, wdot, qdot, thdot])

    # --- lateral, Eqs. (33), (35), (37), (38), (40); columns (v', p', r', phi', psi')
    # Y = (m + A11)^-1 [ (m + A33) w0 p' + m g phi' cos - 1/2 rho A V0^2 C_N0 v'/u0 ]
    v2 = u0 * u0 + w0 * w0
    y = np.array([-half * v2 * cn0 / u0, mz * w0, 0.0, m * g * c0, 0.0]) / mx
    inv_p = 1.0 / (ixx - k * k / mx)
    pdot = inv_p * (
        k * (y - np.array([0.0, w0, 0.0, 0.0, 0.0]))
        + np.array([-da * w0, 0.0, 0.0, -m * g * zc * c0, 0.0])
    )  # Eq. (35)
    vdot = np.array([0.0, 0.0, -u0, 0.0, 0.0]) + y + (k / mx) * pdot  # Eq. (33)
    rdot = np.zeros(5)  # Eq. (37)
    phidot = np.array([0.0, 1.0, np.tan(th0), 0.0, 0.0])  # Eq. (38)
    psidot = np.array([0.0, 0.0, 1.0 / c0, 0.0, 0.0])  # Eq. (40)
    a_lat = np.vstack([vdot, pdot, rdot, phidot, psidot])

    a9 = np.zeros((9, 9))
    il = [_DYN.index(n) for n in LONG]
    it = [_DYN.index(n) for n in LAT]
    a9[np.ix_(il, il)] = a_long
    a9[np.ix_(it, it)] = a_lat
    return LinearModel(a9, a_long, a_lat, 0.0, "appendix-a", eq)


@dataclass(frozen=True)
class Mode:
    """One eigenvalue with its natural frequency, damping ratio and time scales.

    Attributes
    ----------
    eigenvalue : complex
        λ [1/s].
    wn : float
        Natural frequency abs(λ) [rad/s].
    zeta : float
        Damping ratio −Re λ / abs(λ) (nan for λ = 0).
    period : float
        2π / abs(Im λ) [s] (inf for a real λ).
    time_to_double_or_half : float
        ln 2 / abs(Re λ) [s] (inf for Re λ = 0): doubling when Re λ > 0, halving when < 0.
    kind : str
        ``"oscillatory"``, ``"real"`` or ``"zero"``.
    """

    eigenvalue: complex
    wn: float
    zeta: float
    period: float
    time_to_double_or_half: float
    kind: str

    @property
    def stable(self) -> bool:
        """Re λ < 0."""
        return self.eigenvalue.real < 0

    def to_dict(self) -> dict:
        """Plain-float record for JSON and DataFrames."""
        return {
            "re": float(self.eigenvalue.real),
            "im": float(self.eigenvalue.imag),
            "wn": self.wn,
            "zeta": self.zeta,
            "period": self.period,
            "time_to_double_or_half": self.time_to_double_or_half,
            "kind": self.kind,
        }


def modes(a: np.ndarray, zero_tol: float = 1e-6) -> list[Mode]:
    """Eigen-decomposition of ``a`` into :class:`Mode` records (like ``control.damp``).

    Parameters
    ----------
    a : numpy.ndarray, shape (n, n)
        A state matrix (``A_long`` or ``A_lat``).
    zero_tol : float
        Relative size below which an eigenvalue counts as zero.

    Returns
    -------
    list of Mode

    Complex pairs are reported once (Im λ > 0).  Eigenvalues with abs(λ) below
    ``zero_tol`` times the matrix norm are ``"zero"`` modes.  The tolerance is far
    above machine precision on purpose: A_lat's zero eigenvalue is defective (a
    Jordan chain through r' and ψ'), and rounding splits such an eigenvalue into
    ±√ε-sized values (about 4e-8 for the baseline).
    """
    lam = np.linalg.eigvals(a)
    scale = max(np.linalg.norm(a), 1.0)
    out = []
    for ev in sorted(lam, key=lambda z: (-z.real, -z.imag)):
        if ev.imag < -zero_tol * scale:
            continue
        ev = complex(ev.real, ev.imag if abs(ev.imag) > zero_tol * scale else 0.0)
        wn = abs(ev)
        if wn < zero_tol * scale:
            out.append(Mode(0j, 0.0, float("nan"), float("inf"), float("inf"), "zero"))
            continue
        re = ev.real
        period = 2 * np.pi / abs(ev.imag) if ev.imag != 0 else float("inf")
        t2 = np.log(2) / abs(re) if re != 0 else float("inf")
        out.append(
            Mode(ev, wn, -re / wn, period, t2, "oscillatory" if ev.imag != 0 else "real")
        )
    return out


