"""The gap engine: every input the paper does not print, and the scorecard's measurements over them.

The paper leaves inputs unprinted (the baseline's inertia and canopy mass, K_55, K_15; on
Mars the atmosphere's ρ0 and H, I_xx and K_55) and Table 4 needs a choice of z_CG.
:data:`GAPS` names each of them once, with its plausible range and the source of that
range.  :func:`gap_points` lays out the points every scorecard measurement is taken at:
the preset, every corner of the ranges and a seeded space-filling (scrambled Sobol')
sample.  :func:`measure_baseline` and :func:`measure_mars` turn one point into the
numbers the scorecard judges (flights on the compiled path, :mod:`parachute.integrate.fast`), and
:func:`sweep` runs them all.

The sweep takes minutes, so its record is committed as ``gap_sweep.json`` beside this file
(read-only) and kept by :mod:`parachute.io.cache`, keyed by :func:`study_spec` and the code the
measurements import; :func:`load` reads it, or recomputes into the user's cache folder when
the key has changed.  ``python -m parachute.repro.records refresh gap_sweep`` rewrites the committed
record.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ...integrate.simulate import LIMIT_CYCLE_DURATION, PITCHING_CASES, limit_cycle_amplitude, section4_start
from ...io.cache import Study
from ...io.cache import load as load_record

__all__ = [
    "Gap", "GAPS", "CASES", "START_SPREAD", "SAMPLE", "gaps_of", "gap_points", "params_at",
    "STUDY", "fly", "measure_baseline", "measure_lateral", "LATERAL_CHECK", "measure_mars", "inertia_margin", "sweep", "study_spec", "study_compute", "frames", "load",
    "gaps_table", "FIG10_WINDOW", "fig10_holds", "VANISHING_CN_ALPHA", "fig07_small_but_nonzero",
]  # fmt: skip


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


def _gaps() -> tuple[Gap, ...]:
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
GAPS = _gaps()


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
    return tuple(g for g in _gaps() if g.case == case)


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


def fly(params, x0, duration: float, dt: float = 0.05, environment=None, ground: bool = False,
        rtol: float = 1e-9, atol: float = 1e-9):
    """One flight on the compiled path, as a :class:`~parachute.integrate.simulate.Trajectory`.

    Parameters
    ----------
    params : Parachute
    x0 : array_like, shape (12,)
        Initial state.
    duration, dt : float
        Longest run and output interval [s].
    environment : Environment, optional
        Default: constant ``params.density`` and ``params.gravity``.
    ground : bool
        Stop at h = 0.
    rtol, atol : float
        RK45 tolerances.

    Returns
    -------
    Trajectory

    Raises
    ------
    RuntimeError
        If the integrator reports a failure.
    """
    from ...model.dynamics import Model
    from ...integrate.fast import STATUS_MESSAGES, pack, solve_one
    from ...integrate.simulate import Trajectory

    pp, ap, ep = pack(Model(params, None, environment))
    t, x, _, reason, status = solve_one(x0, pp, ap, ep, duration, dt, rtol=rtol, atol=atol, ground=ground)
    if status != 0:
        raise RuntimeError(f"compiled flight failed: {STATUS_MESSAGES.get(status, status)}")
    return Trajectory(t, x, "ground" if reason else "duration", "gap point", params)


def measure_baseline(p) -> dict:
    """The scorecard's measurements of the Table 1 baseline at one gap point.

    Parameters
    ----------
    p : Parachute
        The baseline with the point's gap values (:func:`params_at`).

    Returns
    -------
    dict
        Flat ``{"group.name": float or bool}``: Table 2 and Eqs. 11-13, the Section IV
        boundary and Fig. 11, Figs. 6-7, Figs. 8-10, Fig. 12, Section III.C, Section I.A's
        couple and the equations, each measured by its own function below.
    """
    from ...analysis.stability import analyze, min_cn_alpha

    m: dict = {}
    t2 = _measure_table2(p, m)
    p1 = p.replace(density=1.0)
    m["sec4.cn_alpha_min"] = min_cn_alpha(p1)
    _measure_fig11(p, m)
    _measure_figs6_7(p1, m)
    p15, p10 = p1.replace(cn_alpha=0.015), p1.replace(cn_alpha=0.010)
    rep15, rep10 = analyze(p15), analyze(p10)
    _measure_figs8_10(p, p15, p10, rep15, rep10, m)
    _measure_fig12(p, rep15, m)
    _measure_rule_couple_and_equations(p, p15, rep15, t2, m)
    return m


def _measure_table2(p, m: dict) -> list[str]:
    """Table 2 (both glides) and Eqs. 11-13; returns Table 2's paper keys."""
    from ...analysis.equilibrium import eaton_equilibrium, white_wolf_equilibrium
    from ..paper import PAPER, matches

    for model, eq in (("white_wolf", white_wolf_equilibrium(p)), ("eaton", eaton_equilibrium(p))):
        for k, v in eq.to_dict().items():
            m[f"table2.{model}.{k}"] = float(v)
    t2 = [k for k in PAPER if k.startswith("table2.")]
    m["table2.matched"] = float(sum(matches(k, m[k]) for k in t2))
    m["table2.ok"] = m["table2.matched"] == len(t2)
    m["eq1113.ok"] = all(matches(k, m[k]) for k in t2 if ".white_wolf." in k)
    return t2


def _measure_fig11(p, m: dict) -> None:
    """Fig. 11: the limit cycle's amplitude and whether it is steady."""
    from ...model.aero import DEG

    # Fig. 11: half the peak-to-peak theta after 80 s of a 120 s run (as simulate.pitching_amplitude)
    th11, cn11 = PITCHING_CASES["fig11"]
    q11, x11 = section4_start(cn11, p, theta=th11)
    tr11 = fly(q11, x11, LIMIT_CYCLE_DURATION, 0.05)
    m["sec4.theta_amplitude_deg"] = limit_cycle_amplitude(tr11.t, tr11["theta"] / DEG)
    th1, th2 = tr11["theta"][(tr11.t > 80) & (tr11.t <= 100)], tr11["theta"][tr11.t > 100]
    m["fig11.cycle_change_pct"] = float(100 * abs(np.ptp(th2) / np.ptp(th1) - 1))
    m["fig11.ok"] = m["fig11.cycle_change_pct"] < 1.0  # a limit cycle: amplitude steady to 1 % over 20 s


#: A vanishing normal-force slope [1/deg]: where a requirement that is "nonzero" must be unstable.
VANISHING_CN_ALPHA = 1e-6


def fig07_small_but_nonzero(re_vanishing: float, at_k0: float, at_k1: float) -> bool:
    """Fig. 7's words at k = 0 as a test: the requirement is "small but nonzero".

    *Nonzero*: without apparent inertia the glide is unstable at a vanishing
    C_Nα (:data:`VANISHING_CN_ALPHA`), so some positive slope is required; this is an
    eigenvalue, not a boundary search's floor.  *Small*: less than half the k = 1
    requirement, so the apparent inertia supplies most of it (the paper: it "greatly"
    increases the requirement).

    Parameters
    ----------
    re_vanishing : float
        max Re λ of A_long at k = 0 and C_Nα = :data:`VANISHING_CN_ALPHA` [1/s].
    at_k0, at_k1 : float
        The minimum C_Nα at k = 0 and k = 1 [1/deg].

    Returns
    -------
    bool
    """
    return bool(re_vanishing > 0 and 0 < at_k0 < 0.5 * at_k1)


def _measure_figs6_7(p1, m: dict) -> None:
    """Figs. 6-7: the boundary against density and against the apparent-inertia scale."""
    from ...analysis.stability import BoundaryNotFoundError, boundary, max_real_long, min_cn_alpha

    # Figs. 6-7
    d = boundary(p1, "density", np.linspace(0.05, 1.5, 8))
    m["fig06.rise"] = float(d.cn_alpha_min.iloc[-1] / d.cn_alpha_min.iloc[0])
    m["fig06.ok"] = bool(np.all(np.diff(d.cn_alpha_min) > 0))
    k = boundary(p1, "ai_scale", np.linspace(0.25, 2.0, 8))
    fit = np.polyval(np.polyfit(k.ai_scale, k.cn_alpha_min, 1), k.ai_scale)
    m["fig07.residual_pct"] = float(100 * np.max(np.abs(fit - k.cn_alpha_min)) / np.ptp(k.cn_alpha_min))
    p0 = p1.replace(ai_scale=0.0)
    m["fig07.re_vanishing"] = max_real_long(p0.replace(cn_alpha=VANISHING_CN_ALPHA))
    try:
        m["fig07.at_k0"] = min_cn_alpha(p0, lo=VANISHING_CN_ALPHA)
    except BoundaryNotFoundError:  # stable for every C_N_alpha: no requirement at k = 0
        m["fig07.at_k0"] = 0.0
    m["fig07.at_k1"] = m["sec4.cn_alpha_min"]
    # "nearly linear": the straight line misses no point by more than 5 % of the range
    m["fig07.ok"] = bool(m["fig07.residual_pct"] < 5
                         and fig07_small_but_nonzero(m["fig07.re_vanishing"], m["fig07.at_k0"], m["fig07.at_k1"]))


#: The window of Fig. 10's comparison [s]: after the first extremum, while the 10° run is large.
FIG10_WINDOW = (2.5, 12.0)


def fig10_holds(re_lambda: float, rate_large: float, slower_pct: float, period_change_pct: float) -> bool:
    """Fig. 10's words as a test: "very similar ... the damping somewhat slower ... still stable".

    The stable case (Re λ < 0) whose 10° run still decays, more slowly than the 1° run by
    1-25 % of |Re λ| ("somewhat"), with the period within 5 % ("very similar").

    Parameters
    ----------
    re_lambda : float
        Re λ of the oscillatory longitudinal mode [1/s].
    rate_large : float
        The 10° run's fitted envelope rate [1/s].
    slower_pct : float
        :func:`parachute.analysis.response.slowdown`'s ``relative``, in per cent.
    period_change_pct : float
        The period's change, in per cent.

    Returns
    -------
    bool
    """
    return bool(re_lambda < 0 and rate_large < 0 and 1 < slower_pct < 25 and abs(period_change_pct) < 5)


def _measure_figs8_10(p, p15, p10, rep15, rep10, m: dict) -> None:
    """Section IV's stability at C_Nα = 0.015 and 0.010 /deg, and Figs. 8-10's runs against it."""
    from ...analysis import response as R
    from ...analysis.stability import max_real_long
    from ...model.aero import DEG

    # Section IV stability
    m["sec4.re_0015"], m["sec4.re_0010"] = max_real_long(p15), max_real_long(p10)
    m["sec4.stable_ok"], m["sec4.unstable_ok"] = m["sec4.re_0015"] < 0, m["sec4.re_0010"] > 0
    # Figs. 8-10
    runs = {}
    for key, (dth, cna) in {k: PITCHING_CASES[k] for k in ("fig08", "fig09", "fig10")}.items():
        q, x0 = section4_start(cna, p, theta=dth)
        runs[key] = fly(q, x0, 60.0, 0.02)
    for key, rep, (t0, t1) in (("fig08", rep15, (10, 45)), ("fig09", rep10, (5, 25))):
        tr = runs[key]
        f = R.envelope_fit(tr.t, tr["theta"] - rep.equilibrium.theta, t0, t1)
        lam = R.dominant_oscillatory(rep.linear.a_long)
        m[f"{key}.rate"], m[f"{key}.re"] = f.rate, lam.real
    m["fig08.ok"] = bool(m["fig08.rate"] < 0 and abs(m["fig08.rate"] / m["fig08.re"] - 1) < 0.01)
    # Fig. 10 against Fig. 8 while the 10 deg run is large: the first 12 s, after the first extremum.
    # The two rates' difference over the same window, against the exact linear rate (response.slowdown)
    early = {}
    for key in ("fig08", "fig10"):
        tr = runs[key]
        early[key] = R.envelope_fit(tr.t, tr["theta"] - rep15.equilibrium.theta, *FIG10_WINDOW)
        m[f"{key}.rate_early"], m[f"{key}.period_early"] = early[key].rate, early[key].period
    slow = R.slowdown(early["fig08"], early["fig10"], m["fig08.re"])
    m["fig10.slowdown"] = slow.rate
    m["fig10.slower_pct"] = 100 * slow.relative
    m["fig10.period_change_pct"] = 100 * slow.period_change
    m["fig10.ok"] = fig10_holds(m["fig08.re"], m["fig10.rate_early"], m["fig10.slower_pct"],
                                m["fig10.period_change_pct"])  # fmt: skip
    tr9 = runs["fig09"]
    lin = R.linear_response(rep10.linear.a_long, np.array([0.0, 0.0, 0.0, 1.0 * DEG]), tr9.t)
    dev9 = tr9["theta"] - rep10.equilibrium.theta
    m["fig09.exit"] = R.linear_regime_exit(tr9.t, dev9, lin[:, 3], 0.1)
    m["fig09.ok"] = bool(m["fig09.rate"] > 0 and abs(m["fig09.rate"] / m["fig09.re"] - 1) < 0.02)


def _measure_fig12(p, rep15, m: dict) -> None:
    """Fig. 12: the coning run, its linear regime and its decoupling."""
    from ...analysis import response as R
    from ...model.aero import DEG

    # Fig. 12
    q12, x12 = section4_start(0.015, p, phi=1.0)
    cone = fly(q12, x12, 60.0, 0.05)
    lin12 = R.linear_response(rep15.linear.a_lat, np.array([0.0, 0.0, 0.0, 1.0 * DEG, 0.0]), cone.t)
    m["fig12.lateral_linear_until"] = R.linear_regime_exit(cone.t, cone["phi"], lin12[:, 3], 0.1)
    long_dev = np.abs(cone["theta"] - rep15.equilibrium.theta) / DEG
    m["fig12.theta_1deg_at"] = float(cone.t[np.argmax(long_dev > 1.0)]) if np.any(long_dev > 1.0) else np.inf
    m["fig12.cone_max"] = float(cone.cone.max() / DEG)
    m["fig12.V_rise_pct"] = float(100 * (cone.V[-1] / cone.V[0] - 1))
    # "decoupled for the first 5-10 s" (printed to whole seconds): theta' reaches 1 deg within
    # 4.5-10.5 s; "coning": the cone grows past 10x the 1 deg start; "the total velocity increases"
    m["fig12.ok"] = bool(4.5 <= m["fig12.theta_1deg_at"] < 10.5 and m["fig12.cone_max"] > 10
                         and m["fig12.V_rise_pct"] > 0)  # fmt: skip


def _measure_rule_couple_and_equations(p, p15, rep15, t2: list[str], m: dict) -> None:
    """Section III.C's lateral rule, Section I.A's couple, and the checks of Eqs. 14-25."""
    from ...analysis.equilibrium import eaton_equilibrium, equilibrium_residual, white_wolf_equilibrium
    from ...analysis.linear import appendix_a, linearize
    from ...analysis.stability import lateral_criterion
    from ...model.dynamics import IDX, Model
    from ...model.inertia import mass_matrix
    from ..paper import matches

    # Section III.C
    m["lateral.re_0015"] = float(np.max(rep15.lat_eigenvalues.real))
    m["lateral.rule_ok"] = bool(lateral_criterion(p15) == "unstable" and m["lateral.re_0015"] > 0
                                and lateral_criterion(p15.replace(k33=p15.k11)) == "neutral")  # fmt: skip
    # Section I.A: the couple at the White-Wolf glide; |w| reduced needs sign(w) q' u < 0
    ww = white_wolf_equilibrium(p)
    x = ww.state(h=1000.0)
    qdot = float(Model(p).rhs(0.0, x)[IDX["q"]])
    m["couple.qdot"] = qdot
    m["couple.w_reduced"] = bool(np.sign(x[IDX["w"]]) * qdot * x[IDX["u"]] < 0)
    eq = eaton_equilibrium(p)
    m["couple.alpha_drop"] = float(ww.alpha_deg - eq.alpha_deg)
    # equations
    mm = mass_matrix(p)
    m["eq16.min_eig"] = float(np.linalg.eigvalsh(mm).min())
    m["eq16.ok"] = bool(np.array_equal(mm, mm.T) and m["eq16.min_eig"] > 0)
    m["eq1417.residual"] = float(equilibrium_residual(eq, Model(p)))
    # the Eaton glide solves Eqs. (14)-(17) (solver tolerance 1e-8) and gives Table 2's Eaton column
    m["eq1417.ok"] = bool(m["eq1417.residual"] < 1e-8 and all(matches(k, m[k]) for k in t2 if ".eaton." in k))
    e15 = eaton_equilibrium(p15)
    lin15, ap15 = linearize(e15), appendix_a(e15)
    for key, part in (("eq1822", "a_long"), ("eq2425", "a_lat")):
        j, a = getattr(lin15, part), getattr(ap15, part)
        m[f"{key}.diff"] = float(np.max(np.abs(j - a)) / np.max(np.abs(j)))
        m[f"{key}.ok"] = m[f"{key}.diff"] < 1e-10


def _start_draws(n: int, seed: int) -> pd.DataFrame:
    from ...studies.ensemble import Distribution

    rng = np.random.default_rng(seed)
    return pd.DataFrame({k: Distribution(*v).sample(rng, n) for k, v in START_SPREAD.items()})


def _mars_start(p, row=None):
    from ...systems.presets import get_preset
    from ...integrate.simulate import initial_state

    pr = get_preset("mars-ringsail")
    if row is None:
        return initial_state(pr, p)
    from dataclasses import replace

    init = dict(pr.initial)
    init.update({k: float(v) for k, v in row.items()})
    return initial_state(replace(pr, initial=init), p)


def _crossflow_revolutions(tr) -> float:
    """Turns of the crossflow's direction atan2(v, u) in the body frame: the coning precession."""
    az = np.unwrap(np.arctan2(tr["v"], tr["u"]))
    return float(abs(az[-1] - az[0]) / (2 * np.pi))


def _path_angle_deg(tr, i: int) -> float:
    """Angle of the velocity from the vertical at sample ``i`` [deg] (from the positions)."""
    j = (i, i + 1) if i >= 0 and i + 1 < len(tr.t) else (i - 1, i)
    dn = np.diff(tr["north"][list(j)])[0]
    de = np.diff(tr["east"][list(j)])[0]
    dh = np.diff(tr["h"][list(j)])[0]
    return float(np.degrees(np.arctan2(np.hypot(dn, de), -dh)))


#: The lateral check's window and its linear regime: three periods of the pair, at least
#: 150 s, started small enough that the linear envelope ends at 0.1 deg (an O(phi^2)
#: nonlinearity is then 3e-6 of the motion, far inside the 1 % band) and never above 0.001 deg.
LATERAL_CHECK = {"periods": 3, "min_duration": 150.0, "end_deg": 0.1, "max_start_deg": 1e-3, "band": 0.01}


def measure_lateral(p, start_deg: float | None = None) -> dict:
    """Section V.B's lateral pair at the 8 km glide, against a small-disturbance flight.

    Parameters
    ----------
    p : Parachute
        The ringsail at one gap point (constant density: ``p.density``).
    start_deg : float, optional
        φ'_0 [deg] instead of :data:`LATERAL_CHECK`'s (the old check's 0.001°, say).

    Returns
    -------
    dict
        ``lat_re``, ``lat_im`` (the growing pair [1/s]), ``lat_duration`` [s], ``lat_start_deg``
        and ``lat_end_deg`` (φ' at the start and the linear envelope at the end), ``lat_exit``
        (first time the flight leaves the 1 % band, ``inf`` if never), ``lat_exit_deg`` (the
        linear envelope of φ' there, NaN if never), ``sim_period`` [s] and
        ``lat_ok``: the pair grows, the flight follows exp(A_lat t) x'_0 within 1 % for the
        whole window and its period is the pair's within 1 %.

    Notes
    -----
    The window is :data:`LATERAL_CHECK`'s: at the preset the old fixed start (0.001°, flown
    for 174 s) grew to 3.8° and left the band at 154.7 s, so the check failed at the
    paper's own inputs (issue 33).  The lateral states start at zero apart from φ', and
    the symmetric glide does not force them, so the start can be small; the absolute
    tolerance is scaled with it (1e-6 φ'_0) so that the integrator resolves it.
    """
    from ...analysis import response as R
    from ...model.aero import DEG
    from ...model.dynamics import IDX
    from ...analysis.stability import analyze

    c = LATERAL_CHECK
    rm = analyze(p)
    lam = R.dominant_oscillatory(rm.linear.a_lat)
    period = 2 * np.pi / abs(lam.imag)
    duration = max(c["min_duration"], c["periods"] * period)
    growth = float(np.exp(max(lam.real, 0.0) * duration))
    start = (min(c["max_start_deg"], c["end_deg"] / growth) if start_deg is None else float(start_deg)) * DEG
    x0 = rm.equilibrium.state(h=8000.0)
    x0[IDX["phi"]] += start
    small = fly(p, x0, duration, 0.05, atol=1e-6 * start)
    lin = R.linear_response(rm.linear.a_lat, np.array([0.0, 0.0, 0.0, start, 0.0]), small.t)
    out = {"lat_re": float(lam.real), "lat_im": float(lam.imag), "lat_duration": float(duration),
           "lat_start_deg": float(start / DEG), "lat_end_deg": float(np.max(np.abs(lin[:, 3])) / DEG),
           "lat_exit": R.linear_regime_exit(small.t, small["phi"], lin[:, 3], c["band"])}
    env = np.maximum.accumulate(np.abs(lin[:, 3]))
    out["lat_exit_deg"] = float(np.interp(out["lat_exit"], small.t, env) / DEG) if np.isfinite(out["lat_exit"]) else np.nan
    try:
        out["sim_period"] = R.zero_crossing_period(small.t, small["p"])
    except ValueError:  # fewer than two upward crossings: no period to compare
        out["sim_period"] = np.nan
    out["lat_ok"] = bool(lam.real > 0 and out["lat_exit"] == np.inf
                         and abs(out["sim_period"] / period - 1) < c["band"])  # fmt: skip
    return out


def measure_mars(p, environment, ensemble_n: int | None = None) -> dict:
    """The scorecard's measurements of the Mars descent at one gap point.

    Parameters
    ----------
    p : Parachute
        The ringsail with the point's gap values (:func:`params_at`).
    environment : Environment
        The point's Mars atmosphere and gravity.
    ensemble_n : int, optional
        Runs of the start-value ensemble (default ``SAMPLE["ensemble_n"]``).

    Returns
    -------
    dict
        Flat ``{"group.name": float or bool}``; Ω is the median over all output
        samples of a run (as the compiled summary), the ensemble's value the
        median of those over its runs.
    """
    from ...analysis import response as R
    from ...model.aero import DEG
    from ...model.dynamics import IDX
    from ...analysis.stability import analyze

    m: dict = {f"mars.{k}": v for k, v in measure_lateral(p).items()}
    runs = {}
    for tag, k in (("with", 1.0), ("without", 0.0)):
        q = p.replace(ai_scale=k)
        runs[tag] = tr = fly(q, _mars_start(q), 400.0, 0.05, environment, ground=True)
        late = tr.alpha[tr.t > 10] / DEG
        m[f"mars.{tag}.t_end"], m[f"mars.{tag}.V_end"] = float(tr.t[-1]), float(tr.V[-1])
        m[f"mars.{tag}.cone_max"] = float(tr.cone.max() / DEG)
        m[f"mars.{tag}.crossflow_rev"] = _crossflow_revolutions(tr)
        m[f"mars.{tag}.path_start"], m[f"mars.{tag}.path_end"] = _path_angle_deg(tr, 0), _path_angle_deg(tr, -1)
        m[f"mars.{tag}.v_crossings"] = float(len(R.zero_crossings(tr.t, tr["v"] - np.mean(tr["v"]))))
        m[f"mars.{tag}.alpha_std"], m[f"mars.{tag}.alpha_mean"] = float(np.std(late)), float(np.mean(late))
        m[f"mars.{tag}.omega_median"] = float(np.median(tr.omega) / DEG)
        m[f"mars.{tag}.ground"] = tr.reason == "ground"
    w, wo = "mars.with.", "mars.without."
    # Fig. 14, "the system cones while performing a gravity turn": both runs reach the ground with the
    # path turned toward the vertical (off it by less than half the start's angle), and both cone: the
    # crossflow's direction in the body frame turns through at least one revolution (a precession)
    m["fig14.ok"] = bool(all(
        m[t + "ground"] and m[t + "path_end"] < 0.5 * m[t + "path_start"] and m[t + "crossflow_rev"] >= 1
        for t in (w, wo)))  # fmt: skip
    m["fig15.V_diff_pct"] = float(100 * abs(m[w + "V_end"] - m[wo + "V_end"]) / m[wo + "V_end"])
    # Fig. 15: v oscillates faster with apparent inertia; "the overall velocity is similar": within 1 %
    # at the ground (4 m/s on the printed 0-450 m/s axis, about the width of a line)
    m["fig15.ok"] = bool(m[w + "v_crossings"] > m[wo + "v_crossings"] and m["fig15.V_diff_pct"] < 1.0)
    # Fig. 16: "alpha oscillates slightly" (std above the run without, and under 2 deg, a fifth of the
    # 8.9 deg trim) with "values similar" (means within 1 deg, an eighth of the trim)
    m["fig16.mean_diff"] = float(abs(m[w + "alpha_mean"] - m[wo + "alpha_mean"]))
    m["fig16.ok"] = bool(m[wo + "alpha_std"] < m[w + "alpha_std"] < 2.0 and m["fig16.mean_diff"] < 1.0)
    # Fig. 17 over a seeded ensemble of the start values (START_SPREAD), paired runs
    n = SAMPLE["ensemble_n"] if ensemble_n is None else ensemble_n
    draws = _start_draws(n, SAMPLE["ensemble_seed"])
    om = {}
    for tag, k in (("with", 1.0), ("without", 0.0)):
        q = p.replace(ai_scale=k)
        om[tag] = np.array([float(np.median(fly(q, _mars_start(q, row), 400.0, 0.05, environment,
                                                     ground=True).omega) / DEG)
                            for _, row in draws.iterrows()])  # fmt: skip
        m[f"ens.{tag}_p50"] = float(np.median(om[tag]))
        m[f"ens.{tag}_lo"], m[f"ens.{tag}_hi"] = float(om[tag].min()), float(om[tag].max())
    m["ens.paired_pct"] = float(100 * np.mean(om["with"] > om["without"]))
    m["ens.ratio"] = m["ens.with_p50"] / m["ens.without_p50"]
    # "much higher": higher in every paired run, and the medians at least twice
    m["ens.ok"] = bool(m["ens.paired_pct"] == 100 and m["ens.ratio"] > 2)
    return m


def inertia_margin(iyy_values, point=None) -> pd.DataFrame:
    """The Mars descent's median Ω against I_yy − m z_CG², the margin Table 4 leaves.

    Parameters
    ----------
    iyy_values : array_like
        I_yy (= I_xx) values to fly [kg m²].
    point : mapping, optional
        The other Mars gap values (default the preset's point).

    Returns
    -------
    pandas.DataFrame
        One row per value: ``iyy``, ``margin`` ((I_yy − m z_CG²)/I_yy), and the Table 7
        descent's median Ω with and without apparent inertia [deg/s]
        (``omega_with``, ``omega_without``).

    Notes
    -----
    Table 4 prints I_yy to 4 digits (±0.007 %) and K_1 to 4 (so z_CG = K_1/m to ±0.03 %);
    the margin m z_CG² leaves is only 1 % of I_yy, so those roundings move it by ±0.7 % and
    ±6 %.  Issue 33 found that a gap moving I_yy by +2 % changed the median Ω with apparent
    inertia from 5.5 to 1.8 deg/s; this is that dependence.
    """
    from ...model.aero import DEG

    row = gap_points("mars").loc[0] if point is None else point
    rows = []
    for iyy in np.asarray(iyy_values, dtype=float):
        p, env = params_at("mars", {**dict(row), "iyy": float(iyy)})
        out = {"iyy": float(iyy), "margin": float((p.iyy - p.mass * p.z_cg**2) / p.iyy)}
        for tag, k in (("with", 1.0), ("without", 0.0)):
            q = p.replace(ai_scale=k)
            tr = fly(q, _mars_start(q), 400.0, 0.05, env, ground=True)
            out[f"omega_{tag}"] = float(np.median(tr.omega) / DEG)
        rows.append(out)
    return pd.DataFrame(rows)


def sweep(cases=CASES, points: dict | None = None, ensemble_n: int | None = None) -> dict[str, pd.DataFrame]:
    """Measure every gap point of each case.

    Parameters
    ----------
    cases : sequence of str
        Which cases.
    points : dict, optional
        ``{case: DataFrame}`` of points (default :func:`gap_points`).
    ensemble_n : int, optional
        Runs of the Mars start-value ensemble (default ``SAMPLE["ensemble_n"]``).

    Returns
    -------
    dict
        ``{case: DataFrame}``: the point's gap values, ``kind`` and one column per
        measurement.
    """
    out = {}
    for case in cases:
        pts = gap_points(case) if points is None else points[case]
        rows = []
        for _, row in pts.iterrows():
            p, env = params_at(case, row)
            meas = measure_baseline(p) if case == "baseline" else measure_mars(p, env, ensemble_n)
            rows.append({**row.to_dict(), **meas})
        out[case] = pd.DataFrame(rows, index=pts.index)
    return out


def study_spec() -> dict:
    """The sweep's specification as written in code: the gaps, the sample, the start spread.

    Returns
    -------
    dict
        ``gaps`` (every :class:`Gap`), ``sample`` (:data:`SAMPLE`), ``start_spread``
        (:data:`START_SPREAD`) and ``points`` (``None``: every point of
        :func:`gap_points`; a reduced specification names ``{case: [point, ...]}``).
        :mod:`parachute.io.cache` keys the record on it.
    """
    return {"gaps": list(_gaps()), "sample": SAMPLE, "start_spread": START_SPREAD, "points": None}


def study_compute(spec: dict) -> dict:
    """Run the sweep a specification names (:func:`study_spec`).

    Parameters
    ----------
    spec : dict
        From :func:`study_spec`, possibly with ``points`` reduced.

    Returns
    -------
    dict
        JSON-ready ``{"cases": {case: DataFrame as pandas' "split" orientation}}``.
    """
    chosen = spec.get("points")
    cases = CASES if chosen is None else tuple(c for c in CASES if c in chosen)
    pts = None if chosen is None else {c: gap_points(c).loc[list(chosen[c])] for c in cases}
    result = sweep(cases, pts)
    return {"cases": {c: json.loads(df.to_json(orient="split", double_precision=15)) for c, df in result.items()}}


def frames(data: dict) -> dict[str, pd.DataFrame]:
    """The sweep's DataFrames from a record's payload (:func:`study_compute`).

    Parameters
    ----------
    data : dict
        The payload.

    Returns
    -------
    dict
        ``{case: DataFrame}`` indexed by ``point``.
    """
    return {c: pd.DataFrame(d["data"], columns=d["columns"], index=pd.Index(d["index"], name="point"))
            for c, d in data["cases"].items()}  # fmt: skip


def _reduced(spec: dict) -> dict:
    return {**spec, "points": {"baseline": [0, 1], "mars": [0]}}


#: The sweep as a stored study (:mod:`parachute.io.cache`): its record is committed beside this file.
STUDY = Study("gap_sweep", __name__, study_spec, study_compute, Path("parachute/repro/gap_sweep.json"), "json", _reduced)


def load(recompute: bool = True) -> dict:
    """The sweep's result: the committed record when current, else cached or computed.

    Parameters
    ----------
    recompute : bool
        When no record matches, compute it (into the cache folder,
        :func:`parachute.io.cache.cache_dir`); else raise.

    Returns
    -------
    dict
        ``{"cases": {case: DataFrame}, "cost_s": seconds the sweep took (measured when it
        ran), "cached": whether it came from a record, "key": its key}``.

    Raises
    ------
    parachute.io.cache.StaleStudyError
        When no record matches and ``recompute`` is False.
    """
    rec = load_record(STUDY, compute=recompute)
    return {"cases": frames(rec.data), "cost_s": rec.cost_s, "cached": rec.source != "computed", "key": rec.key}


def gaps_table() -> pd.DataFrame:
    """Every gap with its symbol, unit, range, preset value and source (for the book).

    Returns
    -------
    pandas.DataFrame
    """
    return pd.DataFrame([{"input": g.name, "symbol": g.symbol, "unit": g.unit, "low": g.lo, "preset": g.preset,
                          "high": g.hi, "sets": g.sets, "source of the range": g.source} for g in _gaps()])


