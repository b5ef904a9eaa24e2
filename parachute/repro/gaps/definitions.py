"""The unprinted inputs: each gap with its range and source, the cases, the sample and the points.

Part of :mod:`parachute.repro.gaps` (its docstring describes the gap engine).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pandas as pd

__all__ = ["Gap", "GAPS", "CASES", "START_SPREAD", "SAMPLE", "gaps_of", "gap_points", "params_at"]


@dataclass(frozen=True)
class Gap:
    """One unprinted input.

    Attributes
    ----------
    name : str
        ``"<case>.<input>"``; the case is ``"baseline"`` or ``"mars"``.
    symbol : str
        How the book writes it.
    unit : str
        Its unit (``"-"`` for none).
    lo, hi : float
        The plausible range.
    preset : float
        The value the preset uses (inside the range).
    source : str
        Where the range comes from.
    sets : str
        Which parameters it sets, and the identities kept.
    """

    name: str
    symbol: str
    unit: str
    lo: float
    hi: float
    preset: float
    source: str
    sets: str

    @property
    def case(self) -> str:
        """The case the gap belongs to (``"baseline"`` or ``"mars"``)."""
        return self.name.split(".", 1)[0]


def _presets():
    from ...systems.presets import BASELINE, BASELINE_CANOPY_MASS, K55_ESTIMATE, MARS_RINGSAIL

    return BASELINE, BASELINE_CANOPY_MASS, K55_ESTIMATE, MARS_RINGSAIL


def define_gaps() -> tuple[Gap, ...]:
    from ...model.environment import MARS_ATMOSPHERE

    base, canopy, k55, mars = _presets()
    m = mars.mass
    return (
        Gap("baseline.canopy_mass", "m_c", "kg", 0.0, 20.0, canopy,
            "the preset's 10 kg canopy and lines, from none (all mass in the payload: I close to "
            "m z_CG², the hard lower bound) to twice it",
            "I_xx = I_yy and I_zz by the lumped model (presets.lumped_inertia); K_1 = m z_CG"),
        Gap("baseline.k55", "K₅₅", "-", 0.0, 1.0, k55,
            "from 0 (neglected, as Eaton) to 1, the top of the K_ij range the paper states "
            "(Section I.A: 0.2-1); the preset's Lamb estimate 0.052 lies inside",
            "k55"),
        Gap("baseline.k15", "K₁₅", "-", -0.05, 0.05, 0.0,
            "the paper and Eaton take 0; ±0.05 makes A_15 about 6 % of K_1 at 1 kg/m³",
            "k15 (= -K_24)"),
        Gap("mars.rho0", "ρ₀", "kg/m³", 0.015, 0.025, MARS_ATMOSPHERE.rho0,
            "±25 % about the NASA Mars Fact Sheet's 0.020 kg/m³: the seasonal cycle of the "
            "surface pressure and the landing site's elevation",
            "the exponential atmosphere's ρ0 (and the 8 km density of the linear analyses)"),
        Gap("mars.scale_height", "H", "m", 10_000.0, 12_000.0, MARS_ATMOSPHERE.scale_height,
            "H = R T / g over T = 193-232 K (the fact sheet's 11.1 km is T = 215 K)",
            "the exponential atmosphere's H"),
        Gap("mars.iyy", "I_yy (= I_xx)", "kg m²", 7.4695e6, 7.4705e6, mars.iyy,
            "Table 4's printed I_yy = 7.470e6 kg m² over the rounding of its 4 digits (±0.007 %); I_xx is not "
            "printed and axisymmetry makes it I_yy. Both stay within the printed digits: I_yy − m z_CG² is only "
            "1 % of I_yy, so a wider range would move a printed input (chapter 08 shows that dependence)",
            "ixx = iyy (axisymmetric)"),
        Gap("mars.k55", "K₅₅", "-", 0.0, 1.0, k55,
            "as the baseline's: 0 to the top of the paper's K_ij range",
            "k55"),
        Gap("mars.z_cg", "z_CG", "m", 1.5745e5 / m, 1.5755e5 / m, mars.z_cg,
            "Table 4's printed z_CG = -9.186 m contradicts its K_1 and I_yy (scorecard item table4); "
            "z_CG = K_1/m, over the rounding of the printed K_1 = 1.575e5 kg m",
            "z_cg, with K_1 = m z_CG kept (an identity of the rigid body)"),
    )  # fmt: skip


#: The cases, in order.
CASES = ("baseline", "mars")

#: Table 7's start values that vary within every Mars point's ensemble (fig17): the
#: printed φ0 and θ0 within their last printed digit, the unprinted body rates about 0.
START_SPREAD = {
    "phi_deg": ("normal", 0.5, 0.05 / 2),
    "theta_deg": ("normal", 50.0, 0.5 / 2),
    "p": ("normal", 0.0, 0.002),
    "q": ("normal", 0.0, 0.002),
    "r": ("normal", 0.0, 0.002),
}

#: The seeded space-filling sample: 2**m scrambled Sobol' points per case, and the
#: ensemble of start values flown at every Mars point.
SAMPLE = {"sobol_m": 4, "seed": 22, "ensemble_n": 24, "ensemble_seed": 7}


#: Every unprinted input, once (:class:`Gap`: range, preset value, source of the range).
GAPS = define_gaps()


def gaps_of(case: str) -> tuple[Gap, ...]:
    """The gaps of one case.

    Parameters
    ----------
    case : str
        ``"baseline"`` or ``"mars"``.

    Returns
    -------
    tuple of Gap

    Raises
    ------
    ValueError
        For an unknown case.
    """
    if case not in CASES:
        raise ValueError(f"case must be one of {CASES}, got {case!r}")
    return tuple(g for g in define_gaps() if g.case == case)


def gap_points(case: str) -> pd.DataFrame:
    """The points a case's measurements are taken at: preset, corners, Sobol' sample.

    Parameters
    ----------
    case : str
        ``"baseline"`` or ``"mars"``.

    Returns
    -------
    pandas.DataFrame
        One column per gap (short name), ``kind`` (``"preset"``, ``"corner"``,
        ``"sample"``); index ``point`` (0 is the preset).
    """
    from scipy.stats import qmc

    gs = gaps_of(case)
    names = [g.name.split(".", 1)[1] for g in gs]
    lo, hi = np.array([g.lo for g in gs]), np.array([g.hi for g in gs])
    rows = [([g.preset for g in gs], "preset")]
    rows += [(list(c), "corner") for c in itertools.product(*[(g.lo, g.hi) for g in gs])]
    sob = qmc.Sobol(len(gs), scramble=True, seed=SAMPLE["seed"]).random_base2(SAMPLE["sobol_m"])
    rows += [(list(r), "sample") for r in qmc.scale(sob, lo, hi)]
    df = pd.DataFrame([v for v, _ in rows], columns=names)
    df["kind"] = [k for _, k in rows]
    df.index.name = "point"
    return df


def params_at(case: str, point) -> tuple:
    """Parameters and environment of one gap point.

    Parameters
    ----------
    case : str
        ``"baseline"`` or ``"mars"``.
    point : mapping
        Gap values by short name (a row of :func:`gap_points`).

    Returns
    -------
    (Parachute, Environment or None)
        The baseline at its Table 1 density (environment None: constant), or the
        ringsail at 8 km with its Mars environment.
    """
    from ...model.environment import MARS_GRAVITY, Environment, ExponentialAtmosphere
    from ...systems.presets import BASELINE_PAYLOAD_RADIUS, lumped_inertia

    base, _, _, mars = _presets()
    if case == "baseline":
        it, iz = lumped_inertia(base.mass, base.z_cg, float(point["canopy_mass"]), base.diameter / 2,
                                BASELINE_PAYLOAD_RADIUS)  # fmt: skip
        p = base.replace(ixx=it, iyy=it, izz=iz, k55=float(point["k55"]), k15=float(point["k15"]),
                         first_moment=None)  # fmt: skip
        return p, None
    if case != "mars":
        raise ValueError(f"case must be one of {CASES}, got {case!r}")
    atm = ExponentialAtmosphere(rho0=float(point["rho0"]), scale_height=float(point["scale_height"]),
                                source="gap point")  # fmt: skip
    z = float(point["z_cg"])
    i_t = float(point["iyy"])
    p = mars.replace(z_cg=z, first_moment=mars.mass * z, ixx=i_t, iyy=i_t, k55=float(point["k55"]),
                     density=atm.density(8000.0))  # fmt: skip
    return p, Environment(atm, MARS_GRAVITY)

