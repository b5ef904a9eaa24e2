"""Gliding equilibrium: Eaton's model (Eqs. 14-17) and White-Wolf's closed form (Eqs. 11-13).

Eaton's equilibrium reduces to one equation in α.  With u = V sin α, w = V cos α,
Eqs. (14) and (15) give q S = m g / √(C_N² + C_T²) and tan θ = −C_N / C_T, and Eq.
(16) becomes, after q cancels,

    f(α) = z_CG C_N(α) + 2 (A_33 − A_11) / (ρ S) · sin α cos α = 0.

Since A_ij ∝ ρ, f does not depend on density: α and θ are the same at every
altitude and V ∝ ρ^(-1/2) (the paper's Fig. 5 observation, proved here).
α = 0 always solves f = 0 (vertical descent, the trivial branch); the gliding
branch is the root nearest the aerodynamic trim α_t, which it joins continuously as
A_33 → A_11.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .aero import DEG, AeroModel, PolynomialAero
from .dynamics import IDX, N_STATE, Model
from .inertia import apparent_terms
from .params import Parachute

__all__ = [
    "Equilibrium",
    "NoEquilibriumError",
    "eaton_equilibrium",
    "white_wolf_equilibrium",
    "find_equilibrium",
    "couple_function",
    "equilibrium_sweep",
]


class NoEquilibriumError(RuntimeError):
    """No gliding equilibrium exists for these parameters; ``reason`` says why.

    Parameters
    ----------
    reason : str
        Why no glide exists.
    residual : float, optional
        The solver's best residual, where one was found.
    """

    def __init__(self, reason: str, residual: float | None = None):
        super().__init__(reason)
        self.reason = reason
        self.residual = residual


@dataclass(frozen=True)
class Equilibrium:
    """A steady glide: body velocity (u, 0, w), pitch θ, no rotation.

    Attributes
    ----------
    u, w : float
        Body-axis velocity of O [m/s].
    theta : float
        Pitch angle [rad].
    alpha : float
        Angle of attack atan(u / w) [rad], Eq. (17).
    model : str
        ``"eaton"`` or ``"white-wolf"``.
    residual : float
        Largest abs(ẋ) of the nonlinear model (without position) at this state, for
        the Eaton model; 0 for the closed form.
    params : Parachute
        The parameters it was found for.
    """

    u: float
    w: float
    theta: float
    alpha: float
    model: str
    residual: float
    params: Parachute = field(repr=False)

    @property
    def V(self) -> float:  # noqa: N802 - the paper's symbol
        """Speed √(u² + w²) [m/s]."""
        return math.hypot(self.u, self.w)

    @property
    def alpha_deg(self) -> float:
        """α [deg]."""
        return self.alpha / DEG

    @property
    def theta_deg(self) -> float:
        """θ [deg]."""
        return self.theta / DEG

    def state(self, h: float = 0.0) -> np.ndarray:
        """The 12-state vector at this equilibrium (position at the origin, altitude h)."""
        x = np.zeros(N_STATE)
        x[IDX["u"]], x[IDX["w"]], x[IDX["theta"]], x[IDX["h"]] = self.u, self.w, self.theta, h
        return x

    def to_dict(self) -> dict[str, float]:
        """``{"u", "w", "V", "alpha_deg", "theta_deg"}`` (m/s and degrees)."""
        return {
            "u": self.u,
            "w": self.w,
            "V": self.V,
            "alpha_deg": self.alpha_deg,
            "theta_deg": self.theta_deg,
        }

    def to_frame(self) -> pd.DataFrame:
        """One-row DataFrame of :meth:`to_dict`, indexed by model."""
        import pandas as pd

        return pd.DataFrame([self.to_dict()], index=pd.Index([self.model], name="model"))


def couple_function(params: Parachute, aero: AeroModel | None = None):
    """f(α) of the module docstring, the Eq. (16) balance after Eqs. (14)-(15).

    Parameters
    ----------
    params : Parachute
        Mass, geometry, apparent-inertia and aerodynamic parameters.
    aero : AeroModel, optional
        Canopy aerodynamics (default Eqs. 9-10 from ``params``).

    Returns
    -------
    callable
        f(α) [m], α in radians.
    """
    aero = PolynomialAero.from_params(params) if aero is None else aero
    t = apparent_terms(params)
    c = 2.0 * (t.a33 - t.a11) / (params.density * params.area)
    zc = params.z_cg

    def f(alpha):
        cn, _ = aero.coefficients(alpha)
        return zc * cn + c * np.sin(alpha) * np.cos(alpha)

    return f


def white_wolf_equilibrium(params: Parachute, aero: AeroModel | None = None) -> Equilibrium:
    """Closed-form glide without the apparent-inertia couple, Eqs. (11)-(13).

    Parameters
    ----------
    params : Parachute
        Mass, geometry and aerodynamic parameters.
    aero : AeroModel, optional
        Canopy aerodynamics (default Eqs. 9-10 from ``params``).

    Returns
    -------
    Equilibrium
        θ = 0, α = α_t, V = √(2 m g / (ρ π D²/4 C_T(α_t))).

    Notes
    -----
    Eq. (13) writes C_T0 for what Eq. (10) and Table 5 call C_Tt (C_T at trim).
    """
    aero = PolynomialAero.from_params(params) if aero is None else aero
    at = aero.alpha_trim
    _, ct = aero.coefficients(at)
    if not ct > 0:
        raise NoEquilibriumError(f"no gliding equilibrium: C_T at trim is {ct!r}; a glide needs C_T > 0")
    v = math.sqrt(2.0 * params.mass * params.gravity / (params.density * params.area * ct))
    return Equilibrium(
        u=v * math.sin(at), w=v * math.cos(at), theta=0.0, alpha=at,
        model="white-wolf", residual=0.0, params=params,
    )  # fmt: skip


def eaton_equilibrium(
    params: Parachute, aero: AeroModel | None = None, *, xtol: float = 1e-15
) -> Equilibrium:
    """Gliding equilibrium of Eaton's model, Eqs. (14)-(17), by a bracketing root search.

    Parameters
    ----------
    params : Parachute
        Parameter set.
    aero : AeroModel, optional
        Aerodynamics; defaults to Eqs. (9)-(10).
    xtol : float
        Absolute tolerance on α [rad] for ``scipy.optimize.brentq``.

    Returns
    -------
    Equilibrium

    Raises
    ------
    NoEquilibriumError
        If f(α) has no root in (0°, 89°) other than vertical descent (for the
        quadratic fit: when C_Nα is too small for the couple, z_CG C_Nα ≤
        2 (A_33 − A_11)/(ρ S) in radians, and no second root exists), or if the
        root found has C_T ≤ 0.

    Examples
    --------
    Table 2, Eaton column:

    >>> import math
    >>> from parachute.presets import get_preset
    >>> eq = eaton_equilibrium(get_preset("baseline").params)
    >>> round(eq.u, 3), round(eq.w, 3), round(math.degrees(eq.theta), 3)
    (3.539, 7.646, 5.209)
    """
    from scipy.optimize import brentq

    aero = PolynomialAero.from_params(params) if aero is None else aero
    f = couple_function(params, aero)
    at = aero.alpha_trim
    grid = np.linspace(1e-4, 89.0 * DEG, 1781)
    g = f(grid) / grid  # removes the trivial root at alpha = 0
    roots = []
    for i in np.nonzero(np.sign(g[:-1]) * np.sign(g[1:]) <= 0)[0]:
        if g[i] == 0.0:
            roots.append(grid[i])
        elif g[i + 1] != 0.0:
            roots.append(brentq(f, grid[i], grid[i + 1], xtol=xtol, rtol=4 * np.finfo(float).eps))
    if not roots:
        t = apparent_terms(params)
        couple = 2.0 * (t.a33 - t.a11) / (params.density * params.area)
        raise NoEquilibriumError(
            "no gliding equilibrium: the apparent-inertia couple "
            f"2(A33-A11)/(rho S) = {couple:.4g} m is not balanced by the gravity moment at any "
            f"angle of attack below 89 deg (z_CG C_N_alpha = {params.z_cg * params.cn_alpha / DEG:.4g} m "
            "per rad); C_N_alpha is too small for the couple"
        )
    alpha = min(roots, key=lambda a: abs(a - at))
    cn, ct = aero.coefficients(alpha)
    if not ct > 0:
        raise NoEquilibriumError(
            f"no gliding equilibrium: the glide root at alpha = {alpha / DEG:.3f} deg has "
            f"C_T = {ct:.3g} <= 0 (the aerodynamic fit pushes instead of drags there)"
        )
    qs = params.mass * params.gravity / math.hypot(cn, ct)
    v = math.sqrt(2.0 * qs / (params.density * params.area))
    theta = math.atan2(-cn, ct)
    eq = Equilibrium(
        u=v * math.sin(alpha), w=v * math.cos(alpha), theta=theta, alpha=alpha,
        model="eaton", residual=0.0, params=params,
    )  # fmt: skip
    res = equilibrium_residual(eq, Model(params, aero))
    scale = params.gravity
    if res > 1e-8 * scale:
        raise NoEquilibriumError(
            f"equilibrium residual {res:.3g} m/s^2 too large (solver did not converge)", res
        )
    return dataclasses.replace(eq, residual=res)


def equilibrium_residual(eq: Equilibrium, model: Model) -> float:
    """Largest abs(ẋ) over the nine dynamic states of ``model`` at ``eq`` [SI]."""
    return float(np.max(np.abs(model.rhs(0.0, eq.state())[:9])))


def find_equilibrium(
    params: Parachute, model: str = "eaton", aero: AeroModel | None = None
) -> Equilibrium:
    """Equilibrium of the named model (``"eaton"`` or ``"white-wolf"``).

    Parameters
    ----------
    params : Parachute
    model : {"eaton", "white-wolf"}
        Eqs. (14)-(17) or the closed form of Eqs. (11)-(13).
    aero : AeroModel, optional
        Aerodynamics (defaults to Eqs. 9-10).

    Returns
    -------
    Equilibrium

    Raises
    ------
    ValueError
        For an unknown model name.
    NoEquilibriumError
        When no glide exists.
    """
    if model == "eaton":
        return eaton_equilibrium(params, aero)
    if model in ("white-wolf", "white_wolf", "whitewolf"):
        return white_wolf_equilibrium(params, aero)
    raise ValueError(f"model must be 'eaton' or 'white-wolf', got {model!r}")


def equilibrium_sweep(params: Parachute, name: str, values, model: str = "eaton") -> pd.DataFrame:
    """Equilibrium against one parameter (Figs. 3-5).

    Parameters
    ----------
    params : Parachute
    name : str
        A field of :class:`~parachute.params.Parachute` (``"k33"``, ``"cn_alpha"``,
        ``"density"``...).
    values : sequence of float
    model : {"eaton", "white-wolf"}

    Returns
    -------
    pandas.DataFrame
        Columns ``[name, "u", "w", "V", "alpha_deg", "theta_deg"]``; rows without a
        glide hold NaN.
    """
    rows = []
    for v in values:
        try:
            d = find_equilibrium(params.replace(**{name: float(v)}), model).to_dict()
        except NoEquilibriumError:
            d = dict.fromkeys(("u", "w", "V", "alpha_deg", "theta_deg"), float("nan"))
        rows.append({name: float(v), **d})
    import pandas as pd

    return pd.DataFrame(rows)
