"""Batched glides, A_long and A_lat (Appendix A) and the lateral pair in closed form.

Part of :mod:`parachute.analysis.sweep` (its docstring describes the batched analysis).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...model.aero import PolynomialAero
from ...model.inertia import apparent_terms
from ..linear import appendix_a_lat, appendix_a_long
from ..equilibrium import eaton_glides

from .batch import ParameterBatch

__all__ = ["EquilibriumBatch", "equilibria", "long_matrices", "lat_matrices", "lateral_pair", "lateral_rules", "lateral_c2"]


@dataclass(frozen=True)
class EquilibriumBatch:
    """Eaton glides of a :class:`ParameterBatch` (NaN where there is none).

    Attributes
    ----------
    u, w : numpy.ndarray
        Body-axis velocity [m/s].
    theta : numpy.ndarray
        Pitch angle [rad].
    alpha : numpy.ndarray
        Angle of attack [rad].
    glide : numpy.ndarray of bool
        True where a gliding equilibrium exists.
    """

    u: np.ndarray
    w: np.ndarray
    theta: np.ndarray
    alpha: np.ndarray
    glide: np.ndarray

    @property
    def V(self) -> np.ndarray:  # noqa: N802 - the paper's symbol
        """Speed [m/s]."""
        return np.hypot(self.u, self.w)


def equilibria(batch: ParameterBatch) -> EquilibriumBatch:
    """Eaton gliding equilibria (Eqs. 14-17) of every set of ``batch``.

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets (polynomial aerodynamics, Eqs. 9-10).

    Returns
    -------
    EquilibriumBatch
        ``glide`` is False where :func:`parachute.analysis.equilibrium.eaton_equilibrium`
        raises :class:`~parachute.analysis.equilibrium.NoEquilibriumError` (no root below 89°,
        or C_T ≤ 0 at the root); u, w, θ, α are NaN there.

    Notes
    -----
    :func:`parachute.analysis.equilibrium.eaton_glides` of the batch, the function that
    :func:`~parachute.analysis.equilibrium.eaton_equilibrium` calls for one set; the one-set
    API's residual check of the nonlinear right-hand side is not repeated.
    """
    u, w, theta, alpha, ct = eaton_glides(batch)
    with np.errstate(invalid="ignore"):
        glide = ~np.isnan(alpha) & (ct > 0)
    return EquilibriumBatch(u=u, w=w, theta=theta, alpha=np.where(glide, alpha, np.nan), glide=glide)


def _coefficients(batch: ParameterBatch, eq: EquilibriumBatch):
    """C_N, C_T and their slopes [1/rad] at each set's α0 (Eqs. 9-10)."""
    aero = PolynomialAero.from_params(batch)  # arrays of slopes and trim angles
    cn0, ct0 = aero.coefficients(eq.alpha)
    dcn, dct = aero.derivatives(eq.alpha)
    return cn0, ct0, dcn, dct


def long_matrices(batch: ParameterBatch, eq: EquilibriumBatch | None = None) -> np.ndarray:
    """A_long over (u', w', q', θ') of every set, Appendix A Eqs. (32), (34), (36), (39).

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets.
    eq : EquilibriumBatch, optional
        Their equilibria (computed when omitted).

    Returns
    -------
    numpy.ndarray, shape (n, 4, 4)
        NaN where there is no glide.

    Notes
    -----
    :func:`parachute.analysis.linear.appendix_a_long` on arrays, the entries (and errata)
    that :func:`parachute.analysis.linear.appendix_a` uses for one set.
    """
    eq = equilibria(batch) if eq is None else eq
    cn0, ct0, dcn, dct = _coefficients(batch, eq)
    return appendix_a_long(batch, eq.u, eq.w, eq.theta, cn0, ct0, dcn, dct)


def lat_matrices(batch: ParameterBatch, eq: EquilibriumBatch | None = None) -> np.ndarray:
    """A_lat over (v', p', r', φ', ψ') of every set, Appendix A Eqs. (33), (35), (37), (38), (40).

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets.
    eq : EquilibriumBatch, optional
        Their equilibria (computed when omitted).

    Returns
    -------
    numpy.ndarray, shape (n, 5, 5)
        NaN where there is no glide.

    Notes
    -----
    :func:`parachute.analysis.linear.appendix_a_lat` on arrays, the entries (and errata)
    that :func:`parachute.analysis.linear.appendix_a` uses for one set.
    """
    eq = equilibria(batch) if eq is None else eq
    cn0, _ = PolynomialAero.from_params(batch).coefficients(eq.alpha)
    return appendix_a_lat(batch, eq.u, eq.w, eq.theta, cn0)


def lateral_pair(batch: ParameterBatch, eq: EquilibriumBatch | None = None):
    """The live lateral pair, roots of λ² − T λ + c₂ = 0, in closed form.

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets.
    eq : EquilibriumBatch, optional
        Their equilibria (computed when omitted).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray, numpy.ndarray)
        ``(trace, c2, growth, freq)``: T = tr A_lat [1/s], c₂ [1/s²] (the
        :func:`parachute.analysis.stability.lateral_margin` closed form), the larger real part
        of the pair [1/s] and its imaginary part abs(Im λ) [rad/s] (0 for a real pair).

    Notes
    -----
    A_lat has three zero eigenvalues (a zero ψ' column, a zero ṙ' row, and the
    glide's freedom of direction about the symmetry axis), so its characteristic
    polynomial is λ³ (λ² − T λ + c₂).
    """
    eq = equilibria(batch) if eq is None else eq
    a = lat_matrices(batch, eq)
    tr = a[:, 0, 0] + a[:, 1, 1]
    c2 = lateral_c2(batch, eq.w, eq.theta)
    disc = 0.25 * tr * tr - c2
    with np.errstate(invalid="ignore"):
        root = np.sqrt(np.abs(disc))
        growth = 0.5 * tr + np.where(disc > 0, root, 0.0)
        freq = np.where(disc < 0, root, 0.0)
    return tr, c2, growth, freq


def lateral_rules(params) -> np.ndarray:
    """Section III.C's rule of each set: ``"unstable"`` (A_33 > A_11), ``"neutral"`` or ``"stable"``.

    Parameters
    ----------
    params : Parachute or ParameterBatch
        One set (a batch of one) or many.

    Returns
    -------
    numpy.ndarray of str (object), shape (n,)
        ``"neutral"`` where A_33 and A_11 agree to 1e-12 relative (their rounding).
    """
    t = apparent_terms(params)
    a11, a33 = np.atleast_1d(t.a11), np.atleast_1d(t.a33)
    neutral = np.isclose(a33, a11, rtol=1e-12, atol=0.0)
    return np.where(neutral, "neutral", np.where(a33 > a11, "unstable", "stable")).astype(object)


def lateral_c2(params, w0, theta0) -> np.ndarray:
    """c₂, the product of the live lateral eigenvalues [1/s²], in closed form, on arrays.

    Parameters
    ----------
    params : Parachute or ParameterBatch
        One set (a batch of one) or many.
    w0 : array_like
        Equilibrium w [m/s].
    theta0 : array_like
        Equilibrium pitch θ0 [rad].

    Returns
    -------
    numpy.ndarray, shape (n,)
        c₂ = N / (z_CG det); negative means a real lateral divergence.

    Notes
    -----
    N = (A_33 − A_11) w0² [z_CG (m + A_33) − K] + m g z_CG cos θ0 [z_CG (m + A_11) − K],
    K = K_1 + A_15, det = (m + A_11)(I_xx + A_55) − K²
    (``parachute.analysis.symbolic.lateral_minor_sum_closed_form``).
    """
    t = apparent_terms(params)
    k = params.k1 + t.a15
    zc, m = params.z_cg, params.mass
    det = (m + t.a11) * (params.ixx + t.a55) - k * k
    num = (t.a33 - t.a11) * w0**2 * (zc * (m + t.a33) - k) + m * params.gravity * zc * np.cos(theta0) * (
        zc * (m + t.a11) - k
    )
    return np.atleast_1d(num / (zc * det))

