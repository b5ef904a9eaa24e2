"""The reproduction scorecard: every item of the paper, with a status computed from the evidence.

Nothing here types a status.  Every item names the measurement that says whether the
paper's statement holds (a printed number rounds to its print; a claim in words holds in
its measured form); :mod:`parachute.repro.gaps` takes that measurement at every point of the
unprinted inputs (the preset, the corners, a seeded Sobol' sample); :func:`judge` turns
the points where it holds into a status, by the rules below; and :func:`check` verifies
every computed row against its rule once more, raising :class:`ScorecardError`, so a
status that contradicts its rule fails the build (and ``tests/test_scorecard.py``).

``match``
    The statement holds at every gap point, or it depends on no gap input (its case
    is ``None``) and holds.
``match under gap values``
    It holds at some gap points, and one point reproduces it and every other item of
    its case (the items that share its gap inputs) at once; that point is reported.
    The items of a case are taken in the scorecard's order, each narrowing the common
    set of points; an item that would empty it is not a match.
``holds in the model's range``
    As printed it does not hold everywhere (a counterexample exists), but its claim
    ``Claim.in_range`` holds: the statement holds over the range where the model's
    fits mean anything, and every counterexample lies outside it.  It carries the
    counterexample, the range and the note; it is not counted as a match.
``differs, explained``
    It holds at no gap point (the printed value lies outside our range), or only at
    points incompatible with the items before it.  It carries the measurement (its
    range over the gaps) and the explanation.
``not reproducible``
    Nothing printed to compare with (:data:`parachute.repro.paper.NOTHING_PRINTED`), with the
    reason.
``not checkable``
    A statement about the literature, a definition or our own modelling choice
    (:data:`parachute.repro.paper.NOT_CHECKABLE`): listed, never counted as a match.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..paper import (
    FIGURES, INPUT_ERRATA, INPUTS, ITEMS, NOT_CHECKABLE, NOTHING_PRINTED, PAPER, TABLES, matches,
)

__all__ = [
    "STATUSES", "COUNTED_AS_MATCH", "ScorecardError", "Claim", "CLAIMS", "MARS_ENSEMBLE", "mars_ensemble",
    "gap_free_measurements", "judge", "judge_all", "check", "check_coverage", "scorecard", "status_counts",
    "to_markdown", "book_labels", "inputs_table", "notebook_labels", "result_box",
]  # fmt: skip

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
    "fig05": Claim(_0, "fig05.ok", ("fig05.ptp",), "alpha, theta vary by {fig05.ptp:eng} deg over the sweep", "equilibrium"),
    "fig06": Claim(_B, "fig06.ok", ("fig06.rise",), "rises monotonically, x{fig06.rise:.2f} from rho = 0.05 to 1.5",
                   "fig6-fig7-claims"),
    "fig07": Claim(_B, "fig07.ok", ("fig07.residual_pct", "fig07.at_k0"),
                   "straight-line residual {fig07.residual_pct:.1f} % of the range; {fig07.at_k0:.2e} /deg at k = 0 "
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
                   "({fig10.slower_pct:.1f} % of |Re lambda|); period {fig10.period_change_pct:.2f} % longer",
                   "decay-rates",
                   "'somewhat slower' read as 1-25 % of the linear |Re lambda| slower, with the period within 5 %, "
                   "measured while the 10 deg run is still large: the two rates' difference over the same window "
                   "(where the decaying modes mix into both runs alike), not their ratio"),
    "fig11": Claim(_B, "fig11.ok", ("sec4.theta_amplitude_deg", "fig11.cycle_change_pct"),
                   "limit cycle +-{sec4.theta_amplitude_deg:.1f} deg, amplitude steady to {fig11.cycle_change_pct:eng} %",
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
        "growing pair {mars.lat_re:.4f} +- {mars.lat_im:.4f}i /s; a run started at {mars.lat_start_deg:eng} deg "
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


def _holds(key: str, claim: Claim, values) -> np.ndarray:
    """Whether the statement holds at each point (``values``: the measurement per point)."""
    v = np.asarray(values)
    if key in PAPER:
        return np.array([matches(key, float(x)) for x in v], dtype=bool)
    return np.array([bool(x) for x in v], dtype=bool)


def gap_free_measurements() -> dict:
    """The measurements of the claims that depend on no gap input (``case`` None).

    Returns
    -------
    dict
        Flat ``{"group.name": value}``.
    """
    from ...model.aero import DEG
    from ...analysis.equilibrium import equilibrium_sweep
    from ...model.inertia import apparent_terms, ellipsoid_estimate
    from ...analysis.linear import linearize
    from ...systems.presets import BASELINE, MARS_RINGSAIL
    from ...analysis.stability import (
        analyze, lateral_criterion, lateral_margin, lateral_search, lateral_verdict,
    )
    from ...analysis.symbolic import eq7_8_errata

    m: dict = {}
    est = ellipsoid_estimate(12.3, 16.6)
    m["table6.K11"], m["table6.K33"] = est.k11, est.k33
    m["table6.ok"] = matches("table6.K11", est.k11) and matches("table6.K33", est.k33)
    m["k11.unhalved"] = 2 * est.k11
    big = ellipsoid_estimate(123.0, 166.0)
    m["scaling.change"] = max(abs(big.k11 - est.k11), abs(big.k33 - est.k33))
    m["scaling.ok"] = m["scaling.change"] < 1e-12  # rounding of the closed form; 1e-12 of an O(1) coefficient
    # Table 4: the printed z_CG against K_1/m (printed to 3 decimals: half a unit is 5e-4 m)
    m["table4.zcg_printed"], m["table4.zcg_k1"] = -9.186, MARS_RINGSAIL.k1 / MARS_RINGSAIL.mass
    m["table4.ok"] = abs(m["table4.zcg_printed"] - m["table4.zcg_k1"]) < 5e-4
    zc = analyze(MARS_RINGSAIL.replace(z_cg=-9.186))
    m["table4.long_re"] = float(np.max(zc.long_eigenvalues.real))
    m["table4.lat_re"] = float(np.max(zc.lat_eigenvalues.real))
    # Fig. 1: 3-2-1 kinematics linearize to Eqs. (38)-(40) (rows phi, theta, psi of the Jacobian)
    from ...analysis.equilibrium import eaton_equilibrium

    eq = eaton_equilibrium(BASELINE)
    a9 = linearize(eq).a
    m["fig01.diff"] = float(max(abs(a9[6, 5] - np.tan(eq.theta)), abs(a9[7, 4] - 1), abs(a9[8, 5] - 1 / np.cos(eq.theta))))
    m["fig01.ok"] = m["fig01.diff"] < 1e-12  # a finite-difference-free (complex-step) Jacobian: rounding only
    b = BASELINE
    s3 = equilibrium_sweep(b, "k33", np.linspace(0.25, 0.8, 23))
    m["fig03.theta_span"] = float(np.ptp(s3.theta_deg))
    m["fig03.V_span_pct"] = float(100 * np.ptp(s3.V) / s3.V.max())
    m["fig03.alpha_span_pct"] = float(100 * np.ptp(s3.alpha_deg) / b.alpha_trim_deg)
    m["fig03.theta_at_k11"] = float(abs(s3.theta_deg.iloc[0]))
    # "relies heavily": theta moves by more than its Table 2 value; "do not vary substantially": V and
    # alpha by less than 10 %; "returns as K33 approaches K11": theta = 0 there (to 1e-6 deg)
    m["fig03.ok"] = bool(m["fig03.theta_at_k11"] < 1e-6 and m["fig03.theta_span"] > PAPER["table2.eaton.theta_deg"][0]
                         and m["fig03.V_span_pct"] < 10 and m["fig03.alpha_span_pct"] < 10)  # fmt: skip
    for tag, lo in (("wide", 0.01), ("narrow", 0.1)):
        s4 = equilibrium_sweep(b, "cn_alpha", np.geomspace(lo, 1.0, 30))
        m[f"fig04.V_span_pct_{tag}"] = float(100 * np.ptp(s4.V) / s4.V.max())
        m[f"fig04.theta_span_{tag}"] = float(np.ptp(s4.theta_deg))
    # "vary only slightly" over the range the paper uses (0.01-1 /deg): V within 10 %, theta within 1 deg
    m["fig04.ok"] = bool(m["fig04.V_span_pct_wide"] < 10 and m["fig04.theta_span_wide"] < 1)
    s5 = equilibrium_sweep(b, "density", np.linspace(0.01, 1.4, 15))
    m["fig05.ptp"] = float(max(np.ptp(s5.alpha_deg), np.ptp(s5.theta_deg)))
    vr = s5.V * np.sqrt(s5.density)
    m["fig05.ok"] = bool(m["fig05.ptp"] < 1e-8 and float(np.ptp(vr) / vr.mean()) < 1e-9)  # solver tolerance
    # Section III.C stable side: chapter 04's counterexample (A33 < A11, yet the live pair grows)
    bad = BASELINE.replace(density=1.0, k11=0.8125, k33=0.125, cn_alpha=0.046875, ixx=6200.0, iyy=6200.0)
    rb = analyze(bad)
    m["lateral.counter_k11"], m["lateral.counter_k33"] = bad.k11, bad.k33
    m["lateral.counter_re"] = float(max(md.eigenvalue.real for md in rb.lat_modes if md.kind != "zero"))
    m["lateral.counter_theta0"] = float(rb.equilibrium.theta_deg)
    m["lateral.counter_c2"] = float(lateral_margin(rb.equilibrium))
    m["lateral.stable_side_ok"] = bool(not (lateral_criterion(bad) == "stable" and m["lateral.counter_re"] > 0))
    m["lateral.counter_verdict"] = lateral_verdict(rb.equilibrium)
    # ... and inside the model's range (stability.LATERAL_RANGE): the seeded search of chapter 04
    search = lateral_search(BASELINE)
    m["lateral.in_range_n"], m["lateral.in_range_found"] = float(search["inside"]), float(len(search["found"]))
    m["lateral.in_range_c2_min"] = search["c2_min"]
    # none found, over more than a hundred sets inside the range
    m["lateral.in_range_ok"] = bool(not search["found"] and search["inside"] > 100)
    # Eqs. (7)-(8): rows where the sympy derivation differs from the print
    err = eq7_8_errata()
    m["eq78.rows"], m["eq78.names"] = float(len(err)), ", ".join(err)
    m["eq78.ok"] = len(err) == 0
    # Eq. (36) as printed: I_yy + A_15 in place of I_yy + A_55 (K_15 = 0 in the paper)
    t = apparent_terms(BASELINE.replace(density=1.0))
    m["eq3240.a55_pct"] = float(100 * t.a55 / (BASELINE.iyy + t.a55))
    m["eq3240.ok"] = bool(abs(t.a15 - t.a55) <= 1e-12 * (BASELINE.iyy + t.a55))
    _ = DEG
    return m


def judge(key: str, claim: Claim, holds: np.ndarray, common: np.ndarray,
          in_range: np.ndarray | None = None) -> tuple[str, int | None, np.ndarray]:  # fmt: skip
    """The status of one measured item, by the rules of the module docstring.

    Parameters
    ----------
    key : str
        The item.
    claim : Claim
        How it is measured.
    holds : numpy.ndarray of bool
        Whether it holds at each point of its case (one point when ``claim.case`` is None).
    common : numpy.ndarray of bool
        The points of its case where every earlier item counted as a match holds.
    in_range : numpy.ndarray of bool, optional
        Whether ``Claim.in_range`` holds at each point (for a claim that has one).

    Returns
    -------
    (str, int or None, numpy.ndarray)
        The status, the reported point (``match under gap values``), and the common
        points after this item.
    """
    holds = np.asarray(holds, dtype=bool)
    if holds.all():
        return MATCH, None, common & holds
    if in_range is not None and np.asarray(in_range, dtype=bool).all():
        return IN_RANGE, None, common
    joint = common & holds
    if claim.case is not None and joint.any():
        return GAP, int(np.flatnonzero(joint)[0]), joint
    return DIFFERS, None, common


def _items():
    return list(PAPER) + list(ITEMS)


@functools.lru_cache(maxsize=1)
def _evidence():
    from .. import gaps

    sw = gaps.load()
    return sw, gap_free_measurements()


def judge_all(sweep: dict | None = None, free: dict | None = None) -> pd.DataFrame:
    """Every item's status, reported point and range over the gaps, from the measurements.

    Parameters
    ----------
    sweep : dict, optional
        ``{case: DataFrame}`` of :func:`parachute.repro.gaps.sweep` (default the cached sweep).
    free : dict, optional
        :func:`gap_free_measurements` (default computed).

    Returns
    -------
    pandas.DataFrame
        One row per item: ``item, case, status, point, holds_at, n_points, range,
        ours, note, reason, evidence``.
    """
    if sweep is None or free is None:
        sw, fr = _evidence()
        sweep = sw["cases"] if sweep is None else sweep
        free = fr if free is None else free
    measured = {}
    for key in _items():
        if key in CLAIMS and key not in NOTHING_PRINTED and key not in NOT_CHECKABLE:
            claim = CLAIMS[key]
            data = pd.DataFrame([free]) if claim.case is None else sweep[claim.case]
            measured[key] = (claim, data, _holds(key, claim, data[claim.holds]))
    # the items of a case narrow one common set of points, those that hold at the most points first
    # (ties in the scorecard's order)
    common = {case: np.ones(len(df), dtype=bool) for case, df in sweep.items()}
    judged = {}
    for key in sorted(measured, key=lambda k: -measured[k][2].mean()):
        claim, _, holds = measured[key]
        data = measured[key][1]
        in_range = data[claim.in_range].to_numpy(bool) if claim.in_range else None
        judged[key] = judge(key, claim, holds, common.get(claim.case, np.ones(1, dtype=bool)), in_range)
        if claim.case is not None:
            common[claim.case] = judged[key][2]
    rows = []
    for key in _items():
        row = {"item": key, "case": "", "status": "", "point": None, "holds_at": 0, "n_points": 0, "range": "",
               "ours": "", "ours_at_point": "", "note": "", "reason": "", "evidence": ""}  # fmt: skip
        if key not in measured:
            if key not in NOTHING_PRINTED and key not in NOT_CHECKABLE:
                raise ScorecardError(f"scorecard item {key!r} has no claim")
            reasons = NOTHING_PRINTED if key in NOTHING_PRINTED else NOT_CHECKABLE
            row.update(status=NOT_REPRODUCIBLE if key in NOTHING_PRINTED else NOT_CHECKABLE_STATUS, reason=reasons[key])
            rows.append(row)
            continue
        claim, data, holds = measured[key]
        status, point, _ = judged[key]
        if status == GAP:  # report the point every item of the case shares
            point = int(np.flatnonzero(common[claim.case])[0])
        ns = _nest(data.iloc[0].to_dict())
        ranges = []
        for k in claim.shows:
            col = pd.to_numeric(data[k], errors="coerce")
            if claim.case is None:
                ranges.append(f"{k}: {_fmt(col.iloc[0])} (no gap input)")
            else:
                ranges.append(f"{k}: {_fmt(col.min())} to {_fmt(col.max())}")
        if claim.case is not None:
            ranges.append(f"holds at {int(holds.sum())} of {len(holds)} gap points")
        row.update(case=claim.case or "none", status=status, point=point, holds_at=int(holds.sum()),
                   n_points=len(holds), range="; ".join(ranges), evidence=claim.evidence,
                   ours=claim.ours.format(**ns) if claim.ours else _fmt(data[claim.holds].iloc[0], key),
                   ours_at_point="" if point is None else _ours_at(key, claim, data, point),
                   note=claim.note if status != MATCH else "")  # fmt: skip
        rows.append(row)
    return pd.DataFrame(rows)


def _ours_at(key: str, claim: Claim, data: pd.DataFrame, point: int) -> str:
    """What we find at one gap point (the reported point of a ``match under gap values``)."""
    if claim.ours:
        return claim.ours.format(**_nest(data.iloc[point].to_dict()))
    return _fmt(data[claim.holds].iloc[point], key)


def _fmt(x, key: str | None = None) -> str:
    """A value for the page: printed digits for a paper number, else 4 significant digits, no e-notation."""
    if isinstance(x, (bool, np.bool_)):
        return "holds" if x else "does not hold"
    x = float(x)
    if key in PAPER:
        return f"{x:.{PAPER[key][1] + 2}f}"
    if not np.isfinite(x):
        return "never"
    if x == 0:
        return "0"
    mag = abs(x)
    if 1e-3 <= mag < 1e3:
        return f"{x:.4g}"
    if 1e3 <= mag < 1e6:
        return f"{x:.0f}"
    e = int(np.floor(np.log10(mag)))
    sup = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
    return f"{x / 10**e:.3g} × 10{str(e).translate(sup)}"


class _Value(float):
    """A float whose format spec ``eng`` writes it as :func:`_fmt` does (no e-notation)."""

    def __format__(self, spec):
        return _fmt(float(self)) if spec == "eng" else super().__format__(spec)


class _Namespace(dict):
    """Format-string access ``{a.b:.3f}`` to flat ``"a.b"`` keys."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


def _nest(flat: dict) -> dict:
    out: dict = {}
    for key, val in flat.items():
        if isinstance(val, (float, np.floating)) and not isinstance(val, (bool, np.bool_)):
            val = _Value(val)
        head, _, tail = str(key).partition(".")
        if tail:
            node = out.setdefault(head, _Namespace())
            while "." in tail:
                h, _, tail = tail.partition(".")
                node = node.setdefault(h, _Namespace())
            node[tail] = val
        else:
            out[head] = val
    return out


def check(row: dict, card: pd.DataFrame | None = None, sweep: dict | None = None) -> None:
    """Raise :class:`ScorecardError` when a computed row contradicts the rule of its status.

    Parameters
    ----------
    row : dict or pandas.Series
        A row of :func:`judge_all`.
    card : pandas.DataFrame, optional
        All rows (for ``match under gap values``: the other items of its case must
        hold at its point).
    sweep : dict, optional
        ``{case: DataFrame}`` the rows were judged from (with ``card``).

    Raises
    ------
    ScorecardError
        With the item, its status and the rule it breaks.
    """
    r = dict(row)
    key, status = r["item"], r["status"]

    def fail(why):
        raise ScorecardError(f"scorecard item {key!r} ({status!r}): {why}")

    if status not in STATUSES:
        fail(f"unknown status; use one of {STATUSES}")
    if status in (NOT_REPRODUCIBLE, NOT_CHECKABLE_STATUS):
        if not r.get("reason"):
            fail("needs the reason")
        return
    if not r.get("evidence"):
        fail("needs an evidence label")
    if not r.get("range"):
        fail("needs its range over the gaps")
    n, k = int(r["n_points"]), int(r["holds_at"])
    if status == MATCH and k != n:
        fail(f"holds at {k} of {n} gap points: not a match")
    if status == GAP:
        if r.get("point") is None or not 0 < k < n:
            fail("needs the gap point that reproduces it (and must not hold everywhere)")
        if card is not None and sweep is not None:
            pt = int(r["point"])
            mates = card[(card.case == r["case"]) & card.status.isin(COUNTED_AS_MATCH)]
            for _, other in mates.iterrows():
                c = CLAIMS[other["item"]]
                if not _holds(other["item"], c, sweep[r["case"]][c.holds].iloc[[pt]])[0]:
                    fail(f"{other['item']!r} does not hold at its point {pt}: the items of a case need one point")
    if status == IN_RANGE:
        claim = CLAIMS[key]
        if not claim.in_range:
            fail("needs a claim that says where it holds (Claim.in_range)")
        if not r.get("note") or not any(ch.isdigit() for ch in str(r.get("ours", ""))):
            fail("needs the explanation and the measured counterexample and search")
    if status in (DIFFERS, IN_RANGE):
        if not r.get("note"):
            fail("needs the explanation")
        if not any(ch.isdigit() for ch in str(r.get("ours", ""))):
            fail("needs computed evidence (a measurement), not just a label")


def check_coverage() -> None:
    """Raise :class:`ScorecardError` unless every table, figure and item is measured or classed once.

    Raises
    ------
    ScorecardError
        Naming the table, figure or item without a claim, or a claim for nothing the
        paper prints.
    """
    classed = set(CLAIMS) | set(NOTHING_PRINTED) | set(NOT_CHECKABLE)
    missing = [k for k in _items() if k not in classed]
    twice = [k for k in classed if sum(k in d for d in (CLAIMS, NOTHING_PRINTED, NOT_CHECKABLE)) > 1]
    extra = [k for k in classed if k not in ITEMS and k not in PAPER]
    sources = {src for _, src, _ in ITEMS.values()} | {src for *_, src in PAPER.values()}
    text = " ".join(sources)
    missing += [f"Table {n}" for n in TABLES if f"Table {n}" not in text]
    missing += [f"Fig. {n}" for n in FIGURES if not any(s == f"Fig. {n}" for s in sources)]
    if missing or extra or twice:
        raise ScorecardError(f"scorecard coverage: without a claim {missing}; claim for nothing {extra}; "
                             f"classed twice {twice}")  # fmt: skip


def _check_gap_free(sweep: dict) -> None:
    """The equilibrium claims (case None) rest on Table 2's glide not moving with the gaps."""
    df = sweep["baseline"]
    for k in PAPER:
        if k.startswith("table2."):
            if np.ptp(df[k].astype(float)) > 1e-9 * max(1.0, abs(float(df[k].iloc[0]))):
                raise ScorecardError(f"{k} moves with the gap inputs: the equilibrium claims are not gap-free")


def scorecard(labels: set[str] | None = None) -> pd.DataFrame:
    """One row per item: kind, source, claim, paper, ours, range, status, point, evidence, note.

    Parameters
    ----------
    labels : set of str, optional
        MyST labels of the book; evidence must be one of them.

    Returns
    -------
    pandas.DataFrame

    Raises
    ------
    ScorecardError
        For a status that breaks its rule, an item without a claim or an evidence
        label that is not in the book.
    """
    from .. import gaps

    check_coverage()
    sw, _ = _evidence()
    _check_gap_free(sw["cases"])
    card = judge_all()
    for _, r in card.iterrows():
        check(r, card, sw["cases"])
        if labels is not None and r["evidence"] and r["evidence"] not in labels:
            raise ScorecardError(f"scorecard item {r['item']!r}: evidence label {r['evidence']!r} is not in the book")
    kinds, sources, claims, papers, points = [], [], [], [], []
    for _, r in card.iterrows():
        key = r["item"]
        if key in PAPER:
            value, decimals, source = PAPER[key]
            kinds.append("number"), sources.append(source), claims.append(key), papers.append(f"{value:.{decimals}f}")
        else:
            kind, source, claim = ITEMS[key]
            kinds.append(kind), sources.append(source), claims.append(claim), papers.append(claim)
        if r["point"] is None or (isinstance(r["point"], float) and np.isnan(r["point"])):
            points.append("")
        else:
            row = gaps.gap_points(r["case"]).iloc[int(r["point"])]
            points.append(", ".join(f"{g.symbol} = {_fmt(row[g.name.split('.', 1)[1]])} {g.unit}".replace(" -", "")
                                    for g in gaps.gaps_of(r["case"])))  # fmt: skip
    card.insert(1, "kind", kinds)
    card.insert(2, "source", sources)
    card.insert(3, "paper", papers)
    card["point_values"] = points
    card["note"] = [n or rs for n, rs in zip(card.note, card.reason)]
    return card


def status_counts(card: pd.DataFrame) -> pd.Series:
    """Items per status, in the order of ``STATUSES`` (zeros included).

    Parameters
    ----------
    card : pandas.DataFrame
        From :func:`scorecard`.

    Returns
    -------
    pandas.Series
    """
    return card.status.value_counts().reindex(list(STATUSES), fill_value=0)


def to_markdown(card: pd.DataFrame) -> str:
    """The scorecard as MyST: one boxed entry per item, the non-matches first.

    Each entry is a ``{container}`` with the classes ``sc-item`` and the status's
    class (``sc-match``, ``sc-gap``, ``sc-range``, ``sc-differs``, ``sc-nr``, ``sc-nc``), a badge,
    what the paper says, what we find, the range over the gaps, the reported gap
    point, and the note in a ``sc-note`` container, so it wraps at any width.

    Parameters
    ----------
    card : pandas.DataFrame
        From :func:`scorecard`.

    Returns
    -------
    str
        MyST markdown; the evidence becomes a ``{ref}`` role, so a broken link fails a
        ``-n -W`` build.
    """
    cls = dict(zip(STATUSES, ("sc-match", "sc-gap", "sc-range", "sc-differs", "sc-nr", "sc-nc")))
    order = {s: i for i, s in enumerate((DIFFERS, IN_RANGE, GAP, NOT_REPRODUCIBLE, NOT_CHECKABLE_STATUS, MATCH))}
    card = card.assign(_o=card.status.map(order)).sort_values("_o", kind="stable")
    out = []
    for _, r in card.iterrows():
        lines = [f"````{{container}} sc-item {cls[r['status']]}",
                 f"**{r['status']}** `{r['item']}` · {r['source']}", ""]  # fmt: skip
        paper = r["paper"] if r["kind"] == "number" else r["paper"]
        lines += [f"*Paper:* {_md(paper)}", ""]
        if r["ours"] and r.get("ours_at_point"):
            lines += [f"*Ours at the preset:* {_md(r['ours'])}", "",
                      f"*Ours at gap point {int(r['point'])}, which reproduces the case:* {_md(r['ours_at_point'])}", ""]
        elif r["ours"]:
            lines += [f"*Ours:* {_md(r['ours'])}", ""]
        if r["range"]:
            lines += [f"*Over the gaps:* {_md(r['range'])}", ""]
        if r["point_values"]:
            lines += [f"*Reproduced at the gap point:* {_md(r['point_values'])}", ""]
        if r["evidence"]:
            # an explicit title: some evidence labels mark a paragraph, which has no title
            # of its own for Sphinx to use (a bare {ref} to one fails the -W build)
            lines += [f"*Evidence:* {{ref}}`{r['evidence']} <{r['evidence']}>`", ""]
        if r["note"]:
            lines += ["```{container} sc-note", _md(r["note"]), "```"]
        lines += ["````", ""]
        out += lines
    return "\n".join(out)


def _md(x) -> str:
    return str(x).replace("*", "\\*").replace("_", "\\_").replace("\n", " ")


#: The seeded start-value ensemble of chapter 08 (:func:`mars_ensemble`).
MARS_ENSEMBLE = {"n": 40, "seed": 7}


def mars_ensemble(n: int | None = None, seed: int | None = None, params=None) -> pd.DataFrame:
    """Median Ω [deg/s] per run of a seeded start-value ensemble, with and without apparent inertia.

    The two ensembles share their draws (paired runs) of the start values of
    :data:`parachute.repro.gaps.START_SPREAD` (φ0, θ0 within their printed digits, the
    unprinted p, q, r about 0); no parameter moves, so K_1 = m z_CG holds throughout.

    Parameters
    ----------
    n : int, optional
        Runs per ensemble (default ``MARS_ENSEMBLE["n"]``).
    seed : int, optional
        Seed of the draws (default ``MARS_ENSEMBLE["seed"]``).
    params : Parachute, optional
        The ringsail's parameters (default the preset's).

    Returns
    -------
    pandas.DataFrame
        Columns ``with`` and ``without`` (median Ω over all output samples of each
        run [deg/s]) and the drawn values.
    """
    from ...studies import ensemble
    from ...studies.ensemble import Distribution as D
    from ..gaps import START_SPREAD
    from ...systems.presets import MARS_RINGSAIL, get_preset

    n = MARS_ENSEMBLE["n"] if n is None else n
    seed = MARS_ENSEMBLE["seed"] if seed is None else seed
    base = MARS_RINGSAIL if params is None else params
    pr = get_preset("mars-ringsail")
    vary = {k: D(*v) for k, v in START_SPREAD.items()}
    out = None
    for tag, k in (("with", 1.0), ("without", 0.0)):
        p = base.replace(ai_scale=k)
        d = ensemble.draw(pr, n, seed, vary, params=p, defaults=False)
        r = ensemble.run(d, pr, params=p, progress=False)
        if out is None:
            out = d.copy()
        out[tag] = r.omega_deg_s_median
    return out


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


def notebook_labels(path) -> set[str]:
    """MyST labels ``(name)=`` defined in one notebook's markdown cells.

    Parameters
    ----------
    path : str or pathlib.Path
        The notebook.

    Returns
    -------
    set of str
    """
    import json
    import re
    from pathlib import Path

    label = re.compile(r"^\(([\w-]+)\)=\s*$", re.M)
    cells = json.loads(Path(path).read_text(encoding="utf-8"))["cells"]
    return {m for c in cells if c["cell_type"] == "markdown" for m in label.findall("".join(c["source"]))}


def result_box(card: pd.DataFrame, labels) -> str:
    """A chapter's verdict box: the scorecard's items whose evidence the chapter holds.

    Parameters
    ----------
    card : pandas.DataFrame
        From :func:`scorecard`.
    labels : set of str
        The chapter's labels (:func:`notebook_labels`).

    Returns
    -------
    str
        MyST markdown: an admonition with the counts per status and one line per printed
        source (table, figure, text), its items' statuses and what we find.

    Raises
    ------
    ValueError
        When no item of the scorecard has its evidence in ``labels``.
    """
    rows = card[card.evidence.isin(set(labels))]
    if rows.empty:
        raise ValueError("no scorecard item has its evidence in these labels")
    counts = rows.status.value_counts().reindex(list(STATUSES)).dropna().astype(int)
    head = ", ".join(f"{n} {s}" for s, n in counts.items())
    lines = [":::{admonition} The verdict, from the scorecard", ":class: tip result-box", "",
             f"**{len(rows)} items of the paper are measured in this chapter:** {head}.", ""]  # fmt: skip
    for source, g in rows.groupby("source", sort=False):
        st = g.status.value_counts()
        verdict = (f"all {st.index[0]}" if len(st) == 1 and len(g) > 1 else
                   " · ".join(f"{n} {s}" if len(g) > 1 else s for s, n in st.items()))  # fmt: skip
        one = g.iloc[0]
        at = one.get("ours_at_point", "")
        what = "" if len(g) > 1 else (f"at gap point {int(one.point)}: {_md(at)}" if at else _md(one.ours or ""))
        lines.append(f"* **{source}**{f' ({len(g)} items)' if len(g) > 1 else ''}: {verdict}"
                     + (f"; {what}" if what else ""))
    lines += ["", "Every item, its range over the unprinted inputs and its note: {ref}`scorecard`.", ":::"]
    return "\n".join(lines)


def inputs_table() -> pd.DataFrame:
    """The printed inputs beside what the presets use (Tables 1, 3-7)."""
    from ...systems.presets import get_preset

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

