"""The reproduction scorecard: every item of the paper with one status and its evidence.

Generated, never typed: the book's scorecard page calls :func:`scorecard` when it
builds, and :func:`check` raises :class:`ScorecardError` for a status that breaks
its rule, so a dishonest status fails the build (and ``tests/test_scorecard.py``).

The statuses and their rules:

``match``
    Reproduced to the printed digits (a number of ``parachute.paper.PAPER``:
    ours rounds to the printed value) or, for a claim in words, the claim turned
    into a number holds (the verdict names the boolean measurement that says so).
    A result that moves with unprinted inputs by more than the printed digits is
    not a ``match``.
``match under gap values``
    Depends on inputs the paper does not print.  The verdict names the gap inputs
    (``gap``) and the measurements give the range of the result over their
    plausible ranges; the printed value must lie in it (or the claim must hold at
    every corner of the ranges).
``differs, explained``
    Needs a note that says what differs and why, and an evidence link (a MyST
    label of an assumptions-page section or a notebook cell) that shows it.
``not reproducible``
    Needs the reason.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .paper import FIGURES, INPUT_ERRATA, INPUTS, ITEMS, PAPER, TABLES, matches, tolerance

__all__ = [
    "STATUSES",
    "ScorecardError",
    "Verdict",
    "VERDICTS",
    "MARS_ENSEMBLE",
    "mars_ensemble",
    "gap_cases",
    "measurements",
    "our_values",
    "check",
    "check_coverage",
    "scorecard",
    "status_counts",
    "to_markdown",
    "book_labels",
    "inputs_table",
]

STATUSES = ("match", "match under gap values", "differs, explained", "not reproducible")


class ScorecardError(ValueError):
    """A status breaks its rule, or an item of the paper has no status."""


@dataclass(frozen=True)
class Verdict:
    """Our status for one item, with what backs it.

    Attributes
    ----------
    status : str
        One of ``STATUSES``.
    evidence : str
        MyST label of the page section that shows the evidence.
    ours : str
        What we find, a format string over :func:`measurements`.
    check : str
        Name of a boolean measurement that must be true (``match`` and
        ``match under gap values`` of a claim in words).
    gap : str
        The unprinted inputs the result depends on and their plausible ranges.
    note : str
        Why it differs (``differs, explained``), the reason (``not reproducible``)
        or a remark.
    """

    status: str
    evidence: str = ""
    ours: str = ""
    check: str = ""
    gap: str = ""
    note: str = ""


_GAP_TEXT = (
    "I_yy = I_xx from m z_CG^2 (all mass at the centre of mass) through the lumped "
    "model with a 0, 10 (preset) or 20 kg canopy; K_55 = 0, the Lamb estimate or twice it"
)

#: Verdicts of the PAPER numbers that are not plain matches.
_NUMBER_VERDICTS = {
    "sec4.cn_alpha_min": Verdict(
        "match under gap values", "sensitivity-gaps",
        "{sec4.cn_alpha_min:.5f} /deg with the preset; {sec4.cn_alpha_min.lo:.4f}-{sec4.cn_alpha_min.hi:.4f} over the gaps",
        gap=_GAP_TEXT,
    ),
    "fig11.theta_amplitude_deg": Verdict(
        "match under gap values", "sensitivity-gaps",
        "{fig11.theta_amplitude_deg:.1f} deg with the preset; {fig11.theta_amplitude_deg.lo:.1f}-"
        "{fig11.theta_amplitude_deg.hi:.1f} over the gaps",
        gap=_GAP_TEXT,
        note="no single I_yy reproduces both this and 0.012 /deg; the preset was not tuned",
    ),
}

_NR = "not reproducible"
_DX = "differs, explained"
_GV = "match under gap values"

#: Verdicts of ``parachute.paper.ITEMS``.
VERDICTS = {
    "table1": Verdict("match", "scorecard-inputs", "{inputs.table1} of 11 inputs as printed", check="inputs.table1_ok",
                      note="the units of C_N_alpha and C_T_alpha (per degree) are settled by Table 2"),
    "table2": Verdict("match", "table2", "{table2.matched} of 10 entries to the printed digits", check="table2.ok"),
    "table3": Verdict("match", "scorecard-inputs", "{inputs.table3} of 3 inputs as printed", check="inputs.table3_ok"),
    "table4": Verdict(_DX, "printed-zcg",
                      "z_CG = K_1/m = {mars.z_cg:.4f} m used; printed -9.186 m diverges "
                      "(long +{zcg.long_re:.3f} /s, lat +{zcg.lat_re:.3f} /s)",
                      note="Table 4 contradicts itself: K_1/m and I_yy put the centre of mass 47 m below the canopy, "
                           "z_CG = -9.186 m 9.2 m above it; the printed z_CG makes the glide diverge"),
    "table5": Verdict(_NR, "scorecard-inputs", "the four values used as printed",
                      note="the fit cannot be redone: the MSL aerodynamic model (ref. 6) it was fitted to is not printed"),
    "table6": Verdict("match", "ringsail", "K11 = {table6.K11:.4f}, K33 = {table6.K33:.4f}", check="table6.ok"),
    "table7": Verdict("match", "scorecard-inputs", "{inputs.table7} of 6 inputs as printed", check="inputs.table7_ok"),
    "fig01": Verdict("match", "fig1", "drawn from the preset's own D_P and z_CG; 3-2-1 angles give Eqs. (38)-(40)",
                     check="fig01.ok", note="the paper's nomenclature says x-y-z angles; its Appendix A uses 3-2-1"),
    "fig02": Verdict("match", "equilibrium", "C_N(alpha_t) = {fig02.cn_trim:.1e}, C_T(alpha_t) = {fig02.ct_trim:.3f}",
                     check="fig02.ok"),
    "fig03": Verdict("match", "fig3-claims",
                     "theta spans {fig03.theta_span:.1f} deg, V {fig03.V_span_pct:.1f} %, alpha {fig03.alpha_span_pct:.1f} %; "
                     "theta = {fig03.theta_at_k11:.1e} deg at K33 = K11", check="fig03.ok"),
    "fig04": Verdict(_DX, "fig4-range",
                     "over 0.01-1 /deg V spans {fig04.V_span_pct_wide:.0f} % and theta {fig04.theta_span_wide:.1f} deg; "
                     "over 0.1-1 /deg only {fig04.V_span_pct_narrow:.1f} % and {fig04.theta_span_narrow:.2f} deg",
                     note="'only slightly' holds only above about 0.1 /deg; below it (Section IV's 0.010-0.015 /deg "
                          "included) the glide moves a lot. The units do not explain it (per radian is worse)"),
    "fig05": Verdict("match", "equilibrium", "alpha, theta vary by {fig05.ptp:.0e} deg over the sweep", check="fig05.ok"),
    "fig06": Verdict(_GV, "fig6-fig7-claims",
                     "rises monotonically by x{fig06.rise:.2f} from rho = 0.05 to 1.5 (x{fig06.rise_lo:.2f}-{fig06.rise_hi:.2f} over the gaps)",
                     check="fig06.ok", gap=_GAP_TEXT),
    "fig07": Verdict(_GV, "fig6-fig7-claims",
                     "linear fit residual {fig07.residual_pct:.1f} % of the range (<= {fig07.residual_pct_max:.1f} % over the gaps); "
                     "{fig07.at_k0:.4f} /deg at k = 0 ({fig07.at_k0_20kg:.4f} with a 20 kg canopy)", check="fig07.ok",
                     gap=_GAP_TEXT + "; the k = 0 value needs inertia beyond m z_CG^2: with none the "
                     "point mass is stable for any C_N_alpha"),
    "fig08": Verdict("match", "decay-rates", "envelope {fig08.rate:.4f} /s vs Re lambda {fig08.re:.4f} /s", check="fig08.ok"),
    "fig09": Verdict("match", "fig9-linear-exit",
                     "grows at {fig09.rate:.4f} /s (Re lambda {fig09.re:.4f}); leaves the linear regime at "
                     "t = {fig09.exit:.1f} s (theta' = {fig09.exit_amp:.1f} deg)", check="fig09.ok",
                     note="run longer, it joins the Fig. 11 limit cycle"),
    "fig10": Verdict(_DX, "decay-rates",
                     "envelope {fig10.rate:.4f} /s, {fig10.slower_pct:.1f} % slower than Fig. 8",
                     note="slower, as printed, but by about one percent: not visible by eye; the period is "
                          "{fig10.period_change_pct:.2f} % longer"),
    "fig11": Verdict(_GV, "sensitivity-gaps", "limit cycle +-{fig11.theta_amplitude_deg:.1f} deg, symmetric",
                     check="fig11.ok", gap=_GAP_TEXT),
    "fig12": Verdict(_DX, "fig12-claims",
                     "lateral motion linear until t = {fig12.lateral_linear_until:.1f} s, theta' reaches 1 deg at "
                     "{fig12.theta_1deg_at:.1f} s; cone {fig12.cone_max:.0f} deg; V rises by {fig12.V_rise_pct:.0f} %",
                     note="coning and the rising speed as printed; the decoupling lasts a little longer than the "
                          "printed 5-10 s by both measures"),
    "fig13": Verdict(_NR, "ringsail", note="a photograph; only its result, a and c of Table 6, is used"),
    "fig14": Verdict("match", "mars-ensemble",
                     "max cone {fig14.cone_with:.0f} deg with and {fig14.cone_without:.0f} deg without apparent inertia; "
                     "theta {fig14.theta_start:.0f} -> {fig14.theta_end:.0f} deg", check="fig14.ok"),
    "fig15": Verdict("match", "mars-claims",
                     "v crosses zero {fig15.cycles_with} times with, {fig15.cycles_without} without; "
                     "V at the ground differs by {fig15.V_diff_pct:.1f} %", check="fig15.ok"),
    "fig16": Verdict("match", "mars-claims",
                     "alpha oscillates +-{fig16.osc_with:.1f} deg with, +-{fig16.osc_without:.1f} deg without; "
                     "mean {fig16.mean_with:.1f} vs {fig16.mean_without:.1f} deg", check="fig16.ok"),
    "fig17": Verdict("match", "mars-ensemble",
                     "median Omega {ens.with_p50:.2f} deg/s with ({ens.with_lo:.2f}-{ens.with_hi:.2f}), "
                     "{ens.without_p50:.2f} without ({ens.without_lo:.2f}-{ens.without_hi:.2f}); higher in "
                     "{ens.paired_pct:.0f} % of paired runs", check="ens.ok",
                     note="robust over the ensemble although the k = 0 case itself is ill-conditioned"),
    "fig17.msl": Verdict(_NR, "mars", note="the MSL reconstruction curve (ref. 11) is not printed as data"),
    "fig18": Verdict(_NR, "eaton", note="Eaton's curves and tabulated aerodynamics (ref. 10) are not printed; "
                                        "the stand-in run checks only self-consistency"),
    "fig19": Verdict(_NR, "eaton", note="as Fig. 18"),
    "fig20": Verdict(_NR, "eaton", note="as Fig. 18"),
    "text.k_later": Verdict("match", "sensitivity-k-later",
                            "laterally unstable, minimum C_N_alpha {k_later.cn_min:.4f} /deg at rho = 1", check="k_later.ok"),
    "text.k_range": Verdict("match", "ensembles", "the ensemble draws k from {k_range.lo:g}-{k_range.hi:g}", check="k_range.ok"),
    "text.k_ratio": Verdict("match", "sensitivity-k-later", "0.6/0.3 = {k_later.ratio:g}", check="k_later.ratio_ok"),
    "text.a33_gt_a11_moment": Verdict(_DX, "couple-direction",
                                      "at the White-Wolf glide the couple gives dq/dt = {couple.qdot:.4f} rad/s^2: "
                                      "u falls, w grows; alpha drops by {couple.alpha_drop:.3f} deg",
                                      note="the couple turns the axis toward the velocity: it reduces |u| and alpha, "
                                           "not |w| (which grows relative to V)"),
    "text.sec4_density": Verdict("match", "large", "runs at {sec4.density:g} kg/m^3", check="sec4.density_ok"),
    "text.stable_0015": Verdict("match", "longitudinal", "max Re lambda = {sec4.re_0015:.4f} /s", check="sec4.stable_ok"),
    "text.unstable_0010": Verdict("match", "longitudinal", "max Re lambda = +{sec4.re_0010:.4f} /s", check="sec4.unstable_ok"),
    "text.lateral_rule": Verdict("match", "lateral", "sign of Re lambda = sign of A33-A11 (proved)", check="lateral.rule_ok"),
    "text.lateral_rule_stable": Verdict(_DX, "lateral-proof",
                                        note="also needs c2 > 0; steep glides with A33 well below A11 diverge"),
    "text.lateral_depends_only": Verdict(_DX, "lateral-proof",
                                         note="the sign of the live pair's real part does; the c2 > 0 condition also "
                                              "involves m g z_CG cos theta0 and w0"),
    "text.ringsail_unstable": Verdict("match", "mars-lateral",
                                      "growing pair {mars.lat_re:.4f} +- {mars.lat_im:.4f}i /s; a 0.001 deg run at 8 km follows it "
                                      "within 1 % for 150 s, period {mars.sim_period:.2f} s; the descent cones with a "
                                      "{mars.coning_period:.1f} s period (large amplitude)", check="mars.lat_ok"),
    "text.k11_halved": Verdict("match", "ringsail", "halving gives Table 6; unhalved K11 = {k11.unhalved:.3f}", check="table6.ok"),
    "text.scaling": Verdict("match", "ringsail", "K11, K33 change by {scaling.change:.0e} at 10x size", check="scaling.ok"),
    "text.mars_environment": Verdict("match", "assumptions-gaps",
                                     "rho0 exp(-h/H) and GM/(R+h)^2 (constants from the NASA fact sheet, not printed)",
                                     check="mars.env_ok"),
    "eq1-6": Verdict("match", "model", "M symmetric positive definite, smallest eigenvalue {eq16.min_eig:.3f}", check="eq16.ok"),
    "eq7-8": Verdict(_DX, "model-errata", note="two sign errors in the u r terms and a missing yaw equation; "
                                             "sympy derivation of Kirchhoff's equations"),
    "eq9-10": Verdict("match", "equilibrium", "Fig. 2 and Table 2", check="fig02.ok"),
    "eq11-13": Verdict("match", "equilibrium", "Table 2, White-Wolf column", check="table2.ok"),
    "eq14-17": Verdict("match", "equilibrium", "residual {eq1417.residual:.0e}; Table 2, Eaton column", check="eq1417.ok"),
    "eq18-22": Verdict("match", "longitudinal", "Jacobian = Appendix A to {eq1822.diff:.0e}", check="eq1822.ok"),
    "eq23": Verdict("match", "longitudinal", "Fig. 7", check="fig07.ok"),
    "eq24-25": Verdict("match", "lateral", "Jacobian = Appendix A to {eq2425.diff:.0e}", check="eq2425.ok"),
    "eq26-30": Verdict("match", "ringsail", "Table 6 (Eq. 29's beta_0 is Lamb's alpha_0, equal for a = b)", check="table6.ok"),
    "eq31": Verdict("match", "mars", "Omega = |(p, q, r)|", check="eq31.ok"),
    "eq32-40": Verdict(_DX, "longitudinal-errata",
                       note="C_N,t for C_N,0 in Eqs. (35)-(36), I_yy + A_15 for I_yy + A_55 in Eq. (36), slopes per "
                            "radian; with these corrections Appendix A equals the Jacobian"),
}


class _Range(float):
    """A float that also carries the range ``lo``-``hi`` of the value over the gaps."""

    lo: float
    hi: float

    def __new__(cls, value, lo, hi):
        obj = super().__new__(cls, value)
        obj.lo, obj.hi = float(lo), float(hi)
        return obj


class _Namespace(dict):
    """Format-string access ``{a.b:.3f}`` and ``{a.b.lo}`` to flat ``"a.b"`` keys."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


def _nest(flat: dict) -> dict:
    out: dict = {}
    for key, val in flat.items():
        head, _, tail = key.partition(".")
        if tail:
            out.setdefault(head, _Namespace())[tail] = val
        else:
            out[head] = val
    return out


def gap_cases():
    """The gap values of ``_GAP_TEXT`` as baseline parameter sets at ρ = 1 kg/m^3.

    Returns
    -------
    dict
        ``{name: Parachute}``: four inertias (m z_CG², and the lumped model with a
        0, 10 and 20 kg canopy) times three K_55 (0, the Lamb estimate, twice it).
    """
    from .presets import BASELINE, BASELINE_PAYLOAD_RADIUS, K55_ESTIMATE, lumped_inertia

    b = BASELINE.replace(density=1.0)
    inertias = {"I = m z_CG^2": b.mass * b.z_cg**2}
    for mc in (0.0, 10.0, 20.0):
        inertias[f"canopy {mc:g} kg"] = lumped_inertia(b.mass, b.z_cg, mc, b.diameter / 2, BASELINE_PAYLOAD_RADIUS)[0]
    k55s = {"K_55 = 0": 0.0, "K_55 Lamb": K55_ESTIMATE, "K_55 2x Lamb": 2 * K55_ESTIMATE}
    return {
        f"{ni}, {nk}": b.replace(ixx=i, iyy=i, k55=k)
        for (ni, i), (nk, k) in itertools.product(inertias.items(), k55s.items())
    }


@functools.lru_cache(maxsize=1)
def measurements() -> dict:
    """Every number the scorecard quotes, computed from the package.

    Returns
    -------
    dict
        Flat ``{"group.name": value}``; booleans ``"*.ok"`` say whether a claim in
        words holds; values over the gaps carry ``.lo`` and ``.hi``.
    """
    from . import response as R
    from .aero import DEG, PolynomialAero
    from .dynamics import Model
    from .ensemble import default_vary
    from .environment import ExponentialAtmosphere, InverseSquareGravity
    from .equilibrium import eaton_equilibrium, equilibrium_residual, equilibrium_sweep, white_wolf_equilibrium
    from .inertia import apparent_terms, ellipsoid_estimate, mass_matrix
    from .linear import appendix_a, linearize
    from .presets import BASELINE, MARS_RINGSAIL, get_preset
    from .dynamics import IDX
    from .runs import coning_run, mars_descent, pitching_runs
    from .simulate import SECTION4_DENSITY, pitching_amplitude, simulate
    from .stability import analyze, boundary, lateral_criterion, max_real_long, min_cn_alpha

    m: dict = {}
    # ---- inputs
    inp = inputs_table()
    for t in ("table1", "table3", "table7"):
        rows = inp[inp.quantity.str.startswith(t + ".")]
        m[f"inputs.{t}"] = int((rows.status == "as printed").sum())
        m[f"inputs.{t}_ok"] = bool((rows.status == "as printed").all())
    # ---- Table 2, Table 6
    ours = our_values()
    t2 = [k for k in PAPER if k.startswith("table2.")]
    m["table2.matched"] = sum(matches(k, ours[k]) for k in t2)
    m["table2.ok"] = m["table2.matched"] == len(t2)
    m["table6.K11"], m["table6.K33"] = ours["table6.K11"], ours["table6.K33"]
    m["table6.ok"] = matches("table6.K11", ours["table6.K11"]) and matches("table6.K33", ours["table6.K33"])
    est = ellipsoid_estimate(12.3, 16.6)
    m["k11.unhalved"] = 2 * est.k11
    big = ellipsoid_estimate(123.0, 166.0)
    m["scaling.change"] = max(abs(big.k11 - est.k11), abs(big.k33 - est.k33))
    m["scaling.ok"] = m["scaling.change"] < 1e-12
    # ---- gaps: the two results that depend on them
    cases = gap_cases()
    cmin = [min_cn_alpha(p) for p in cases.values()]
    amps = [pitching_amplitude(p) for p in cases.values()]
    m["sec4.cn_alpha_min"] = _Range(ours["sec4.cn_alpha_min"], min(cmin), max(cmin))
    m["fig11.theta_amplitude_deg"] = _Range(ours["fig11.theta_amplitude_deg"], min(amps), max(amps))
    # ---- model and figures 1-5
    b = BASELINE
    mm = mass_matrix(b)
    m["eq16.min_eig"] = float(np.linalg.eigvalsh(mm).min())
    m["eq16.ok"] = bool(np.array_equal(mm, mm.T) and m["eq16.min_eig"] > 0)
    # Fig. 1 and the Euler convention: the drawn bodies' centre of mass is z_CG, and the 3-2-1
    # kinematics linearize to Eqs. (38)-(40) (rows of the Jacobian over u v w p q r phi theta psi)
    from .presets import BASELINE_CANOPY_MASS

    length = b.mass * b.z_cg / (b.mass - BASELINE_CANOPY_MASS)
    eq_b = eaton_equilibrium(b)
    a9 = linearize(eq_b).a
    m["fig01.ok"] = bool(
        abs((b.mass - BASELINE_CANOPY_MASS) * length / b.mass - b.z_cg) < 1e-12
        and abs(a9[6, 5] - np.tan(eq_b.theta)) < 1e-12 and abs(a9[7, 4] - 1) < 1e-12
        and abs(a9[8, 5] - 1 / np.cos(eq_b.theta)) < 1e-12
    )
    aero = PolynomialAero.from_params(b)
    cn_t, ct_t = aero.coefficients(b.alpha_trim_deg * DEG)
    m["fig02.cn_trim"], m["fig02.ct_trim"] = float(cn_t), float(ct_t)
    m["fig02.ok"] = abs(cn_t) < 1e-12 and abs(ct_t - b.ct_trim) < 1e-12
    s3 = equilibrium_sweep(b, "k33", np.linspace(0.25, 0.8, 23))
    m["fig03.theta_span"] = float(np.ptp(s3.theta_deg))
    m["fig03.alpha_span"] = float(np.ptp(s3.alpha_deg))
    m["fig03.V_span_pct"] = float(100 * np.ptp(s3.V) / s3.V.max())
    m["fig03.theta_at_k11"] = float(abs(s3.theta_deg.iloc[0]))
    # "relies heavily" / "do not vary substantially": theta moves by more than its Table 2 value,
    # V and alpha by less than 10 % of theirs
    m["fig03.alpha_span_pct"] = float(100 * m["fig03.alpha_span"] / b.alpha_trim_deg)
    m["fig03.ok"] = (m["fig03.theta_at_k11"] < 1e-6 and m["fig03.theta_span"] > PAPER["table2.eaton.theta_deg"][0]
                     and m["fig03.V_span_pct"] < 10 and m["fig03.alpha_span_pct"] < 10)  # fmt: skip
    for tag, lo in (("wide", 0.01), ("narrow", 0.1)):
        s4 = equilibrium_sweep(b, "cn_alpha", np.geomspace(lo, 1.0, 30))
        m[f"fig04.V_span_pct_{tag}"] = float(100 * np.ptp(s4.V) / s4.V.max())
        m[f"fig04.theta_span_{tag}"] = float(np.ptp(s4.theta_deg))
    s5 = equilibrium_sweep(b, "density", np.linspace(0.01, 1.4, 15))
    m["fig05.ptp"] = float(max(np.ptp(s5.alpha_deg), np.ptp(s5.theta_deg)))
    vr = s5.V * np.sqrt(s5.density)
    m["fig05.ok"] = m["fig05.ptp"] < 1e-8 and float(np.ptp(vr) / vr.mean()) < 1e-9
    eq = eaton_equilibrium(b)
    t = apparent_terms(b)
    m["couple.value"] = float((t.a33 - t.a11) * eq.u * eq.w)
    # Eq. (8): at the White-Wolf glide the couple alone drives q; q > 0 makes u' = -q w < 0
    # and w' = q u > 0: the axis turns toward the velocity, |u| and alpha fall, |w| grows
    ww = white_wolf_equilibrium(b)
    m["couple.qdot"] = float(Model(b).rhs(0.0, ww.state(h=1000.0))[IDX["q"]])
    m["couple.alpha_drop"] = float(ww.alpha_deg - eq.alpha_deg)
    m["eq1417.residual"] = float(equilibrium_residual(eq, Model(b)))
    m["eq1417.ok"] = m["eq1417.residual"] < 1e-8
    # ---- Figs. 6-7 at every gap corner
    rises, resid = [], []
    for name, p in cases.items():
        d = boundary(p, "density", np.linspace(0.05, 1.5, 8))
        rises.append(float(d.cn_alpha_min.iloc[-1] / d.cn_alpha_min.iloc[0]) if np.all(np.diff(d.cn_alpha_min) > 0) else -1.0)
        # from k = 0.25: at k = 0 a system with (nearly) all its mass at the centre of mass
        # is singular or stable for any C_N_alpha (the k = 0 value is reported separately)
        k = boundary(p, "ai_scale", np.linspace(0.25, 2.0, 8))
        fit = np.polyval(np.polyfit(k.ai_scale, k.cn_alpha_min, 1), k.ai_scale)
        resid.append(float(100 * np.max(np.abs(fit - k.cn_alpha_min)) / np.ptp(k.cn_alpha_min)))
    preset_i = list(cases).index("canopy 10 kg, K_55 Lamb")
    m["fig06.rise"] = rises[preset_i]
    m["fig06.rise_lo"], m["fig06.rise_hi"] = min(rises), max(rises)
    m["fig06.ok"] = min(rises) > 1.0
    m["fig07.residual_pct"], m["fig07.residual_pct_max"] = resid[preset_i], max(resid)
    m["fig07.at_k0"] = min_cn_alpha(BASELINE.replace(density=1.0, ai_scale=0.0))
    m["fig07.at_k0_20kg"] = min_cn_alpha(cases["canopy 20 kg, K_55 Lamb"].replace(ai_scale=0.0))
    m["fig07.ok"] = max(resid) < 10 and m["fig07.at_k0"] > 0
    # ---- Section IV: Figs. 8-12
    m["sec4.density"] = SECTION4_DENSITY
    m["sec4.density_ok"] = SECTION4_DENSITY == 1.0
    p15, p10 = BASELINE.replace(density=1.0, cn_alpha=0.015), BASELINE.replace(density=1.0, cn_alpha=0.010)
    m["sec4.re_0015"], m["sec4.re_0010"] = max_real_long(p15), max_real_long(p10)
    m["sec4.stable_ok"], m["sec4.unstable_ok"] = m["sec4.re_0015"] < 0, m["sec4.re_0010"] > 0
    runs = pitching_runs(duration=60.0, dt=0.02)
    for key, p, (t0, t1) in (("fig08", p15, (10, 45)), ("fig10", p15, (10, 45)), ("fig09", p10, (5, 25))):
        rep = analyze(p)
        tr = runs[f"fig{int(key[3:])}"]
        f = R.envelope_fit(tr.t, tr["theta"] - rep.equilibrium.theta, t0, t1)
        lam = R.dominant_oscillatory(rep.linear.a_long)
        m[f"{key}.rate"], m[f"{key}.re"], m[f"{key}.period"] = f.rate, lam.real, f.period
        m[f"{key}.period_lin"] = 2 * np.pi / lam.imag
    m["fig08.ok"] = abs(m["fig08.rate"] / m["fig08.re"] - 1) < 0.01
    m["fig10.slower_pct"] = 100 * (1 - m["fig10.rate"] / m["fig08.rate"])
    m["fig10.period_change_pct"] = 100 * (m["fig10.period"] / m["fig08.period"] - 1)
    rep9 = analyze(p10)
    tr9 = runs["fig9"]
    lin = R.linear_response(rep9.linear.a_long, np.array([0.0, 0.0, 0.0, 1.0 * DEG]), tr9.t)
    dev9 = tr9["theta"] - rep9.equilibrium.theta
    m["fig09.exit"] = R.linear_regime_exit(tr9.t, dev9, lin[:, 3], 0.1)
    m["fig09.exit_amp"] = float(np.max(np.abs(dev9[tr9.t <= m["fig09.exit"]])) / DEG)
    m["fig09.ok"] = abs(m["fig09.rate"] / m["fig09.re"] - 1) < 0.02 and 10 < m["fig09.exit"] < 60
    m["fig11.ok"] = m["fig11.theta_amplitude_deg"].lo <= PAPER["fig11.theta_amplitude_deg"][0] <= m["fig11.theta_amplitude_deg"].hi
    cone = coning_run(duration=60.0)
    rep15 = analyze(p15)
    lin12 = R.linear_response(rep15.linear.a_lat, np.array([0.0, 0.0, 0.0, 1.0 * DEG, 0.0]), cone.t)
    m["fig12.lateral_linear_until"] = R.linear_regime_exit(cone.t, cone["phi"], lin12[:, 3], 0.1)
    long_dev = np.abs(cone["theta"] - rep15.equilibrium.theta) / DEG
    m["fig12.theta_1deg_at"] = float(cone.t[np.argmax(long_dev > 1.0)])
    m["fig12.cone_max"] = float(cone.cone.max() / DEG)
    m["fig12.V_rise_pct"] = float(100 * (cone.V[-1] / cone.V[0] - 1))
    m["fig12.ok"] = m["fig12.cone_max"] > 20 and m["fig12.V_rise_pct"] > 0
    # ---- lateral rule
    m["lateral.rule_ok"] = (lateral_criterion(p15) == "unstable" and analyze(p15).lat_modes[0].eigenvalue.real > 0
                            and lateral_criterion(p15.replace(k33=p15.k11)) == "neutral")  # fmt: skip
    # ---- Eaton's later K values
    later = BASELINE.replace(density=1.0, k11=0.3, k33=0.6)
    m["k_later.cn_min"] = min_cn_alpha(later)
    m["k_later.ratio"] = later.k33 / later.k11
    m["k_later.ratio_ok"] = m["k_later.ratio"] == 2
    m["k_later.ok"] = lateral_criterion(later) == "unstable" and m["k_later.cn_min"] > ours["sec4.cn_alpha_min"]
    vary = default_vary(get_preset("mars-ringsail"))["ai_scale"]
    m["k_range.lo"], m["k_range.hi"] = vary.a, vary.b
    m["k_range.ok"] = (vary.a, vary.b) == (0.2, 1.0)
    # ---- Section V
    mars = MARS_RINGSAIL
    m["mars.z_cg"] = mars.z_cg
    zc = analyze(mars.replace(z_cg=-9.186))
    m["zcg.long_re"] = float(np.max(zc.long_eigenvalues.real))
    m["zcg.lat_re"] = float(np.max(zc.lat_eigenvalues.real))
    rm = analyze(mars)
    lam = R.dominant_oscillatory(rm.linear.a_lat)
    m["mars.lat_re"], m["mars.lat_im"] = lam.real, lam.imag
    x0 = rm.equilibrium.state(h=8000.0)
    x0[IDX["phi"]] += 1e-3 * DEG
    small = simulate(Model(mars), x0, 150.0, 0.05, ground=False)
    lin = R.linear_response(rm.linear.a_lat, np.array([0.0, 0.0, 0.0, 1e-3 * DEG, 0.0]), small.t)
    m["mars.sim_exit"] = R.linear_regime_exit(small.t, small["phi"], lin[:, 3], 0.01)
    m["mars.sim_period"] = R.zero_crossing_period(small.t, small["p"])
    m["mars.lat_ok"] = (lam.real > 0 and m["mars.sim_exit"] == np.inf
                        and abs(m["mars.sim_period"] * lam.imag / (2 * np.pi) - 1) < 0.01)  # fmt: skip
    env = get_preset("mars-ringsail").environment(mars)
    m["mars.env_ok"] = isinstance(env.atmosphere, ExponentialAtmosphere) and isinstance(env.gravity, InverseSquareGravity)
    w, wo = mars_descent(True), mars_descent(False)
    m["fig14.cone_with"], m["fig14.cone_without"] = float(w.cone.max() / DEG), float(wo.cone.max() / DEG)
    m["fig14.theta_start"], m["fig14.theta_end"] = float(w["theta"][0] / DEG), float(w.cone[-1] / DEG)
    m["fig14.ok"] = min(m["fig14.cone_with"], m["fig14.cone_without"]) > 0 and m["fig14.theta_end"] < m["fig14.theta_start"]
    m["mars.coning_period"] = R.zero_crossing_period(w.t, w["p"])
    m["fig15.cycles_with"] = len(R.zero_crossings(w.t, w["v"] - np.mean(w["v"])))
    m["fig15.cycles_without"] = len(R.zero_crossings(wo.t, wo["v"] - np.mean(wo["v"])))
    m["fig15.V_diff_pct"] = float(100 * abs(w.V[-1] - wo.V[-1]) / wo.V[-1])
    m["fig15.ok"] = m["fig15.cycles_with"] > 2 * m["fig15.cycles_without"] and m["fig15.V_diff_pct"] < 5
    late_w, late_wo = w.alpha[w.t > 10] / DEG, wo.alpha[wo.t > 10] / DEG
    m["fig16.osc_with"], m["fig16.osc_without"] = float(np.std(late_w)), float(np.std(late_wo))
    m["fig16.mean_with"], m["fig16.mean_without"] = float(np.mean(late_w)), float(np.mean(late_wo))
    m["fig16.ok"] = m["fig16.osc_with"] > m["fig16.osc_without"] and abs(m["fig16.mean_with"] - m["fig16.mean_without"]) < 5
    m["eq31.ok"] = bool(np.allclose(w.omega, np.linalg.norm(w.x[:, 3:6], axis=1)))
    ens = mars_ensemble()
    a, b_ = ens["with"], ens["without"]
    for tag, d in (("with", a), ("without", b_)):
        m[f"ens.{tag}_p50"] = float(d.median())
        m[f"ens.{tag}_lo"], m[f"ens.{tag}_hi"] = float(d.min()), float(d.max())
    m["ens.paired_pct"] = float(100 * np.mean(a.to_numpy() > b_.to_numpy()))
    m["ens.ok"] = m["ens.paired_pct"] == 100 and m["ens.with_p50"] > 2 * m["ens.without_p50"]
    # ---- linearization
    for key, part in (("eq1822", "a_long"), ("eq2425", "a_lat")):
        e = eaton_equilibrium(p15)
        j, ap = getattr(linearize(e), part), getattr(appendix_a(e), part)
        m[f"{key}.diff"] = float(np.max(np.abs(j - ap)) / np.max(np.abs(j)))
        m[f"{key}.ok"] = m[f"{key}.diff"] < 1e-10
    return m


#: The seeded ensemble around the nominal Mars case (:func:`mars_ensemble`).
MARS_ENSEMBLE = {"n": 40, "seed": 7}


def mars_ensemble(n: int | None = None, seed: int | None = None) -> pd.DataFrame:
    """Median Ω [deg/s] of each run of a small seeded ensemble, with and without apparent inertia.

    The two ensembles share their draws (paired runs): z_CG normal about K_1/m with
    a 1 cm sigma, φ normal(0.5°, 0.1°), θ normal(50°, 0.5°), p, q, r normal(0,
    0.002 rad/s); nothing else varies.

    Parameters
    ----------
    n : int, optional
        Runs per ensemble (default ``MARS_ENSEMBLE["n"]``).
    seed : int, optional
        Seed of the draws (default ``MARS_ENSEMBLE["seed"]``).

    Returns
    -------
    pandas.DataFrame
        Columns ``with`` and ``without`` (median Ω per run [deg/s]) and the drawn values.
    """
    from . import ensemble
    from .ensemble import Distribution as D
    from .presets import MARS_RINGSAIL, get_preset

    n = MARS_ENSEMBLE["n"] if n is None else n
    seed = MARS_ENSEMBLE["seed"] if seed is None else seed
    pr = get_preset("mars-ringsail")
    vary = {"z_cg": D("normal", MARS_RINGSAIL.z_cg, 0.01), "phi_deg": D("normal", 0.5, 0.1),
            "theta_deg": D("normal", 50.0, 0.5), "p": D("normal", 0.0, 0.002),
            "q": D("normal", 0.0, 0.002), "r": D("normal", 0.0, 0.002)}  # fmt: skip
    out = None
    for tag, k in (("with", 1.0), ("without", 0.0)):
        p = MARS_RINGSAIL.replace(ai_scale=k)
        d = ensemble.draw(pr, n, seed, vary, params=p, defaults=False)
        r = ensemble.run(d, pr, params=p, progress=False)
        if out is None:
            out = d.copy()
        out[tag] = r.omega_deg_s_median
    return out


def our_values() -> dict[str, float]:
    """Our value for every key of ``parachute.paper.PAPER``."""
    from .equilibrium import eaton_equilibrium, white_wolf_equilibrium
    from .inertia import ellipsoid_estimate
    from .presets import BASELINE
    from .simulate import pitching_amplitude
    from .stability import min_cn_alpha

    out: dict[str, float] = {}
    for model, eq in (("white_wolf", white_wolf_equilibrium(BASELINE)), ("eaton", eaton_equilibrium(BASELINE))):
        for k, v in eq.to_dict().items():
            out[f"table2.{model}.{k}"] = v
    est = ellipsoid_estimate(12.3, 16.6)
    out["table6.K11"], out["table6.K33"] = est.k11, est.k33
    out["sec4.cn_alpha_min"] = min_cn_alpha(BASELINE.replace(density=1.0))
    out["fig11.theta_amplitude_deg"] = pitching_amplitude()
    return out


def _verdict_for(key: str) -> Verdict:
    if key in PAPER:
        return _NUMBER_VERDICTS.get(key, Verdict("match", _PAPER_EVIDENCE.get(key.split(".")[0], "")))
    return VERDICTS[key]


_PAPER_EVIDENCE = {"table2": "table2", "table6": "ringsail"}


def check(key: str, verdict: Verdict, meas: dict, labels: set[str] | None = None) -> None:
    """Raise :class:`ScorecardError` when ``verdict`` breaks the rule of its status.

    Parameters
    ----------
    key : str
        A key of ``parachute.paper.PAPER`` or ``parachute.paper.ITEMS``.
    verdict : Verdict
        The status and what backs it.
    meas : dict
        :func:`measurements` (and :func:`our_values` under the PAPER keys).
    labels : set of str, optional
        MyST labels that exist in the book; when given, the evidence must be one.

    Raises
    ------
    ScorecardError
        With the item, its status and the rule it breaks.
    """
    v = verdict

    def fail(why):
        raise ScorecardError(f"scorecard item {key!r} ({v.status!r}): {why}")

    if v.status not in STATUSES:
        fail(f"unknown status; use one of {STATUSES}")
    if v.status == "not reproducible":
        if not v.note:
            fail("'not reproducible' needs the reason in note")
        return
    if not v.evidence:
        fail("needs an evidence label")
    if labels is not None and v.evidence not in labels:
        fail(f"evidence label {v.evidence!r} is not a label of the book")
    if v.status == "differs, explained":
        if not v.note:
            fail("'differs, explained' needs a note that says what differs and why")
        return
    if v.status == "match under gap values" and not v.gap:
        fail("'match under gap values' must name the gap inputs and their ranges")
    if key in PAPER:
        value, ours = PAPER[key][0], meas[key]
        rng = meas.get(key) if isinstance(meas.get(key), _Range) else None
        if v.status == "match":
            if not matches(key, ours):
                fail(f"ours {ours!r} does not round to the printed {value!r}")
            if rng is not None and not (matches(key, rng.lo) and matches(key, rng.hi)):
                fail(f"moves with the gaps ({rng.lo:.6g}-{rng.hi:.6g}): not a plain match")
        else:
            if rng is None:
                fail("no range over the gap values was measured")
            tol = tolerance(key)
            if not (rng.lo - tol <= value <= rng.hi + tol):
                fail(f"the printed {value!r} is outside the range {rng.lo:.6g}-{rng.hi:.6g} over the gaps")
        return
    if not v.check:
        fail("a claim in words needs a check: the name of a boolean measurement")
    if meas.get(v.check) is not True:
        fail(f"its check {v.check!r} is {meas.get(v.check)!r}, not True")


def check_coverage() -> None:
    """Raise :class:`ScorecardError` unless every table, figure and item has one verdict.

    Raises
    ------
    ScorecardError
        Naming the table, figure or item without a status, or a verdict for
        nothing the paper prints.
    """
    missing = [k for k in ITEMS if k not in VERDICTS]
    extra = [k for k in VERDICTS if k not in ITEMS]
    sources = {src for _, src, _ in ITEMS.values()} | {src for *_, src in PAPER.values()}
    text = " ".join(sources)
    for n in TABLES:
        if f"Table {n}" not in text:
            missing.append(f"Table {n}")
    for n in FIGURES:
        if not any(s == f"Fig. {n}" for s in sources):
            missing.append(f"Fig. {n}")
    if missing or extra:
        raise ScorecardError(f"scorecard coverage: without a status {missing}; status for nothing {extra}")


def scorecard(labels: set[str] | None = None) -> pd.DataFrame:
    """One row per item: kind, source, paper, ours, status, evidence, note.

    Parameters
    ----------
    labels : set of str, optional
        MyST labels of the book; evidence must be one of them (see :func:`check`).

    Returns
    -------
    pandas.DataFrame

    Raises
    ------
    ScorecardError
        For a status that breaks its rule or an item without a status.
    """
    check_coverage()
    meas = dict(measurements())
    ours = our_values()
    meas.update({k: meas.get(k, ours[k]) for k in ours})
    ns = _nest(meas)
    rows = []
    for key in list(PAPER) + list(ITEMS):
        v = _verdict_for(key)
        check(key, v, meas, labels)
        if key in PAPER:
            value, decimals, source = PAPER[key]
            kind, paper_text = "number", f"{value:.{decimals}f}"
            ours_text = v.ours.format(**ns) if v.ours else f"{ours[key]:.{decimals + 2}f}"
        else:
            kind, source, paper_text = ITEMS[key]
            ours_text = v.ours.format(**ns) if v.ours else ""
        rows.append({"item": key, "kind": kind, "source": source, "paper": paper_text, "ours": ours_text,
                     "status": v.status, "evidence": v.evidence,
                     "note": "; ".join(x for x in (v.gap, v.note) if x)})  # fmt: skip
    return pd.DataFrame(rows)


def status_counts(card: pd.DataFrame) -> pd.Series:
    """Items per status, in the order of ``STATUSES`` (zeros included)."""
    return card.status.value_counts().reindex(list(STATUSES), fill_value=0)


def to_markdown(card: pd.DataFrame) -> str:
    """The scorecard as a MyST table whose evidence column links to its page section.

    Parameters
    ----------
    card : pandas.DataFrame
        From :func:`scorecard`.

    Returns
    -------
    str
        A pipe table; the evidence becomes a ``{ref}`` role, so a broken link fails
        a ``-n -W`` build.
    """

    def cell(x) -> str:
        return str(x).replace("|", "\\|").replace("\n", " ")

    cols = ["item", "source", "paper", "ours", "status", "evidence", "note"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for row in card.itertuples(index=False):
        d = row._asdict()
        d["evidence"] = f"{{ref}}`{d['evidence']} <{d['evidence']}>`" if d["evidence"] else ""
        lines.append("| " + " | ".join(cell(d[c]) for c in cols) + " |")
    return "\n".join(lines)


def book_labels(root) -> set[str]:
    """MyST labels ``(name)=`` of the book: notebooks' markdown cells and ``book/*.md``.

    Parameters
    ----------
    root : str or pathlib.Path
        The repository root.

    Returns
    -------
    set of str
    """
    import json
    import re
    from pathlib import Path

    root = Path(root)
    label = re.compile(r"^\(([\w-]+)\)=\s*$", re.M)
    texts = [p.read_text() for p in (root / "book").glob("*.md")]
    for nb in (root / "notebooks").glob("*.ipynb"):
        texts += ["".join(c["source"]) for c in json.loads(nb.read_text())["cells"] if c["cell_type"] == "markdown"]
    return {m for t in texts for m in label.findall(t)}


def inputs_table() -> pd.DataFrame:
    """The printed inputs beside what the presets use (Tables 1, 3-7)."""
    from .presets import get_preset

    rows = []
    for key, (value, source, preset, fld) in INPUTS.items():
        if preset == "-":
            used = value  # Table 6 geometry enters through ellipsoid_estimate(12.3, 16.6)
        elif fld.startswith("initial."):
            used = get_preset(preset).initial.get(fld.split(".", 1)[1], 0.0)
        else:
            used = getattr(get_preset(preset).params, fld)
        same = bool(np.isclose(used, value, rtol=1e-12, atol=0))
        rows.append(
            {
                "quantity": key, "source": source, "paper": value, "used": used,
                "status": "as printed" if same else "erratum",
                "note": INPUT_ERRATA.get(key, ""),
            }
        )  # fmt: skip
    return pd.DataFrame(rows)

