"""Where a claim holds, and the measurements of the claims that depend on no gap input.

Part of :mod:`parachute.repro.scorecard` (its docstring gives the rule of each status).
"""

from __future__ import annotations

import numpy as np

from ..paper import PAPER, matches

from .claims import Claim

__all__ = ["gap_free_measurements"]


def holds_where(key: str, claim: Claim, values) -> np.ndarray:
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

