"""The statuses and the claims: for every item, the measurement that says whether it holds.

Part of :mod:`parachute.repro.scorecard` (its docstring gives the rule of each status).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["STATUSES", "COUNTED_AS_MATCH", "ScorecardError", "Claim", "CLAIMS"]


STATUSES = ("match", "match under gap values", "holds in the model's range", "differs, explained",
            "not reproducible", "not checkable")  # fmt: skip
MATCH, GAP, IN_RANGE, DIFFERS, NOT_REPRODUCIBLE, NOT_CHECKABLE_STATUS = STATUSES
#: The statuses that count as reproducing the paper.
COUNTED_AS_MATCH = (MATCH, GAP)


class ScorecardError(ValueError):
    """A computed status breaks its rule, or an item of the paper has no claim."""


@dataclass(frozen=True)
class Claim:
    """How one item of the paper is measured.

    Attributes
    ----------
    case : str or None
        The gap case it is measured over (``"baseline"``, ``"mars"``), or None when it
        depends on no gap input (measured once, :func:`gap_free_measurements`).
    holds : str
        Name of the boolean measurement that says whether the statement holds; for a
        ``PAPER`` number, the measurement of the number (it holds when it rounds to
        the print).
    shows : tuple of str
        Measurements whose range over the gaps the scorecard shows.
    ours : str
        What we find, a format string over the preset point's measurements.
    evidence : str
        MyST label of the page section that shows it.
    note : str
        The explanation, shown where the statement does not hold everywhere.
    in_range : str
        Name of the boolean measurement that says whether the statement holds over the
        model's range (a search inside its fits' validity), for a statement whose
        counterexamples all lie outside it; empty when there is none.
    """

    case: str | None
    holds: str
    shows: tuple = ()
    ours: str = ""
    evidence: str = ""
    note: str = ""
    in_range: str = ""


_B, _M, _0 = "baseline", "mars", None


def _t2(model, var):
    return Claim(_B, f"table2.{model}.{var}", (f"table2.{model}.{var}",), evidence="table2")


#: How every ``PAPER`` number and ``ITEMS`` entry is measured (items of NOTHING_PRINTED and
#: NOT_CHECKABLE have no claim: they are not measured).
CLAIMS = {
    **{f"table2.{m}.{v}": _t2(m, v) for m in ("white_wolf", "eaton") for v in ("u", "w", "V", "alpha_deg", "theta_deg")},
    "table6.K11": Claim(_0, "table6.K11", ("table6.K11",), evidence="ringsail"),
    "table6.K33": Claim(_0, "table6.K33", ("table6.K33",), evidence="ringsail"),
    "sec4.cn_alpha_min": Claim(_B, "sec4.cn_alpha_min", ("sec4.cn_alpha_min",), evidence="sensitivity-gaps",
                               note="depends on the unprinted inertia and K_55; the preset was not tuned to it"),
    "fig11.theta_amplitude_deg": Claim(
        _B, "sec4.theta_amplitude_deg", ("sec4.theta_amplitude_deg", "sec4.cn_alpha_min"), evidence="sensitivity-gaps",
        note="no gap point reproduces both this amplitude and the minimum C_N_alpha of 0.012 /deg: where the "
             "minimum rounds to 0.012 the amplitude is larger than printed"),
    "table2": Claim(_B, "table2.ok", ("table2.eaton.V", "table2.eaton.theta_deg"),
                    "{table2.matched:.0f} of 10 entries to the printed digits", "table2"),
    "table4": Claim(_0, "table4.ok", ("table4.zcg_printed",),
                    "printed z_CG = {table4.zcg_printed:.3f} m against K_1/m = {table4.zcg_k1:.4f} m; with the printed "
                    "value the glide diverges (long +{table4.long_re:.3f} /s, lat +{table4.lat_re:.3f} /s)",
                    "printed-zcg",
                    "Table 4 contradicts itself: K_1/m and I_yy put the centre of mass 47 m below O, the canopy's "
                    "centre of pressure, while the printed z_CG = -9.186 m would put it 9.2 m above O; the preset "
                    "uses K_1/m"),
    "table6": Claim(_0, "table6.ok", ("table6.K11", "table6.K33"), "K11 = {table6.K11:.4f}, K33 = {table6.K33:.4f}",
                    "ringsail"),
    "fig01": Claim(_0, "fig01.ok", ("fig01.diff",), "3-2-1 angles linearize to Eqs. (38)-(40) (largest difference {fig01.diff:eng})",
                   "fig1", "the paper's nomenclature says x-y-z angles; its Appendix A uses 3-2-1"),
    "fig03": Claim(_0, "fig03.ok", ("fig03.theta_span", "fig03.V_span_pct"),
                   "theta spans {fig03.theta_span:.1f} deg, V {fig03.V_span_pct:.1f} %, alpha {fig03.alpha_span_pct:.1f} %; "
                   "theta = {fig03.theta_at_k11:eng} deg at K33 = K11", "fig3-claims"),
    "fig05": Claim(_0, "fig05.ok", ("fig05.ptp",), "largest change of alpha and theta over the sweep: {fig05.ptp:eng} deg", "equilibrium"),
    "fig06": Claim(_B, "fig06.ok", ("fig06.rise",), "rises monotonically, x{fig06.rise:.2f} from rho = 0.05 to 1.5",
                   "fig6-fig7-claims"),
    "fig07": Claim(_B, "fig07.ok", ("fig07.residual_pct", "fig07.at_k0"),
                   "straight-line residual {fig07.residual_pct:.1f} % of the range; {fig07.at_k0:.5f} /deg at k = 0 "
                   "(k = 1: {fig07.at_k1:.4f})", "fig6-fig7-claims",
                   "'nonzero': without apparent inertia the glide is unstable at a vanishing C_N_alpha (an "
                   "eigenvalue, no search floor); 'small': under half the k = 1 requirement. With no canopy mass "
                   "the k = 0 requirement falls to about 1e-5 /deg, still nonzero"),
    "fig08": Claim(_B, "fig08.ok", ("fig08.rate",), "envelope {fig08.rate:.4f} /s vs Re lambda {fig08.re:.4f} /s",
                   "decay-rates"),
    "fig09": Claim(_B, "fig09.ok", ("fig09.rate", "fig09.exit"),
                   "grows at {fig09.rate:.4f} /s (Re lambda {fig09.re:.4f}); leaves the linear regime at "
                   "t = {fig09.exit:.1f} s", "fig9-linear-exit", "run longer, it joins the Fig. 11 limit cycle"),
    "fig10": Claim(_B, "fig10.ok", ("fig10.slowdown", "fig10.slower_pct", "fig10.period_change_pct"),
                   "over 2.5-12 s the envelope decays {fig10.slowdown:.4f} /s slower than Fig. 8's "
                   "({fig10.slower_pct:.1f} % of |Re lambda|); period changed by {fig10.period_change_pct:+.2f} %",
                   "decay-rates",
                   "'somewhat slower' read as 1-25 % of the linear |Re lambda| slower, with the period within 5 %, "
                   "measured while the 10 deg run is still large: the two rates' difference over the same window "
                   "(where the decaying modes mix into both runs alike), not their ratio"),
    "fig11": Claim(_B, "fig11.ok", ("sec4.theta_amplitude_deg", "fig11.cycle_change_pct"),
                   "limit cycle ±{sec4.theta_amplitude_deg:.1f} deg, amplitude steady to {fig11.cycle_change_pct:eng} %",
                   "sensitivity-gaps"),
    "fig12": Claim(_B, "fig12.ok", ("fig12.theta_1deg_at", "fig12.cone_max", "fig12.V_rise_pct"),
                   "theta' reaches 1 deg at {fig12.theta_1deg_at:.1f} s (lateral linear until "
                   "{fig12.lateral_linear_until:.1f} s); cone {fig12.cone_max:.0f} deg; V rises by {fig12.V_rise_pct:.0f} %",
                   "fig12-claims",
                   "the decoupling (theta' below 1 deg) lasts 4.5-10.5 s (the printed 5-10 s) only at some inertias"),
    "fig14": Claim(_M, "fig14.ok", ("mars.with.crossflow_rev", "mars.without.crossflow_rev", "mars.with.path_end"),
                   "the crossflow turns {mars.with.crossflow_rev:.1f} revolutions with and "
                   "{mars.without.crossflow_rev:.1f} without apparent inertia; the path turns from "
                   "{mars.with.path_start:.0f} to {mars.with.path_end:.0f} deg off the vertical", "mars-claims"),
    "fig15": Claim(_M, "fig15.ok", ("mars.with.v_crossings", "fig15.V_diff_pct"),
                   "v crosses its mean {mars.with.v_crossings:.0f} times with, {mars.without.v_crossings:.0f} without; "
                   "V at the ground differs by {fig15.V_diff_pct:.2f} %", "mars-claims"),
    "fig16": Claim(_M, "fig16.ok", ("mars.with.alpha_std", "fig16.mean_diff"),
                   "alpha std {mars.with.alpha_std:.2f} deg with, {mars.without.alpha_std:.2f} deg without; means "
                   "{mars.with.alpha_mean:.1f} and {mars.without.alpha_mean:.1f} deg", "mars-claims"),
    "fig17": Claim(_M, "ens.ok", ("ens.with_p50", "ens.without_p50", "ens.ratio"),
                   "median Omega {ens.with_p50:.1f} deg/s with ({ens.with_lo:.1f}-{ens.with_hi:.1f}), "
                   "{ens.without_p50:.1f} without ({ens.without_lo:.1f}-{ens.without_hi:.1f}) over the start values; "
                   "higher in {ens.paired_pct:.0f} % of paired runs", "mars-ensemble"),
    "text.a33_gt_a11_moment": Claim(
        _B, "couple.w_reduced", ("couple.qdot",),
        "at the White-Wolf glide the couple gives dq/dt = {couple.qdot:.4f} rad/s^2: u falls, |w| grows; alpha "
        "drops by {couple.alpha_drop:.3f} deg", "couple-direction",
        "holds as an equilibrium shift, wrong as a mechanism: Table 2's own glides do have the smaller |w| with "
        "the couple (7.741 to 7.646 m/s), but the couple itself turns the axis toward the velocity, reducing |u| "
        "and alpha; |w| falls only with the speed V, and relative to V it grows"),
    "text.stable_0015": Claim(_B, "sec4.stable_ok", ("sec4.re_0015",), "max Re lambda = {sec4.re_0015:.4f} /s",
                              "longitudinal"),
    "text.unstable_0010": Claim(_B, "sec4.unstable_ok", ("sec4.re_0010",), "max Re lambda = +{sec4.re_0010:.4f} /s",
                                "longitudinal"),
    "text.lateral_rule": Claim(_B, "lateral.rule_ok", ("lateral.re_0015",),
                               "live lateral pair Re = +{lateral.re_0015:.4f} /s at A33 > A11; neutral at A33 = A11",
                               "lateral"),
    "text.lateral_rule_stable": Claim(
        _0, "lateral.stable_side_ok", ("lateral.counter_re", "lateral.in_range_found"),
        "A33 < A11 ({lateral.counter_k33:.3f} < {lateral.counter_k11:.3f}) and yet Re lambda = "
        "+{lateral.counter_re:.3f} /s (theta0 = {lateral.counter_theta0:.0f} deg), outside the Eq. (10) fit; inside "
        "it {lateral.in_range_found:.0f} of {lateral.in_range_n:.0f} seeded sets diverge (smallest c2 "
        "+{lateral.in_range_c2_min:.3f})", "lateral-proof",
        "incomplete algebraically: stability also needs c2 > 0, which the rule does not state; the only "
        "counterexample is a steep glide outside the range of the Eq. (10) fit (C_T far below C_T0), and the "
        "search inside that range finds none", in_range="lateral.in_range_ok"),
    "text.lateral_depends_only": Claim(
        _0, "lateral.stable_side_ok", ("lateral.counter_re", "lateral.in_range_found"),
        "the same A11, A33 signs give opposite verdicts outside the Eq. (10) fit: c2 = {lateral.counter_c2:.3f}; "
        "inside it the sign of A33 - A11 decides in all {lateral.in_range_n:.0f} seeded sets", "lateral-proof",
        "incomplete algebraically: the c2 > 0 condition also involves m g z_CG cos theta0 and w0; over the "
        "model's range it never binds", in_range="lateral.in_range_ok"),
    "text.ringsail_unstable": Claim(
        _M, "mars.lat_ok", ("mars.lat_re",),
        "growing pair {mars.lat_re:.4f} ± {mars.lat_im:.4f}i /s; a run started at {mars.lat_start_deg:eng} deg "
        "follows it within 1 % for three periods ({mars.lat_duration:.0f} s, growing to {mars.lat_end_deg:.2f} deg), "
        "period {mars.sim_period:.2f} s", "mars-lateral"),
    "text.k11_halved": Claim(_0, "table6.ok", ("table6.K11",),
                             "halving gives Table 6; unhalved K11 = {k11.unhalved:.3f}", "ringsail"),
    "text.scaling": Claim(_0, "scaling.ok", ("scaling.change",), "K11, K33 change by {scaling.change:eng} at 10x size",
                          "ringsail"),
    "eq7-8": Claim(_0, "eq78.ok", ("eq78.rows",), "derived minus printed is nonzero in {eq78.rows:.0f} rows "
                   "({eq78.names})", "model-errata",
                   "two sign errors in the u r terms and a missing yaw equation; sympy derivation of Kirchhoff's "
                   "equations"),
    "eq11-13": Claim(_B, "eq1113.ok", ("table2.white_wolf.V",), "Table 2, White-Wolf column", "equilibrium"),
    "eq14-17": Claim(_B, "eq1417.ok", ("eq1417.residual",), "residual {eq1417.residual:eng}; Table 2, Eaton column",
                     "equilibrium"),
    "eq18-22": Claim(_B, "eq1822.ok", ("eq1822.diff",), "Jacobian = corrected Appendix A to {eq1822.diff:eng}",
                     "longitudinal"),
    "eq24-25": Claim(_B, "eq2425.ok", ("eq2425.diff",), "Jacobian = Appendix A to {eq2425.diff:eng}", "lateral"),
    "eq26-30": Claim(_0, "table6.ok", ("table6.K11",), "Table 6 (Eq. 29's beta_0 is Lamb's alpha_0, equal for a = b)",
                     "ringsail"),
    "eq32-40": Claim(_0, "eq3240.ok", ("eq3240.a55_pct",),
                     "Eq. (36) as printed (I_yy + A_15) misses A_55 = {eq3240.a55_pct:.1f} % of the pitch inertia at "
                     "1 kg/m^3; corrected, Appendix A equals the Jacobian", "longitudinal-errata",
                     "C_N,t for C_N,0 in Eqs. (35)-(36), I_yy + A_15 for I_yy + A_55 in Eq. (36), slopes per radian"),
}

