"""The baseline's measurements at one gap point: Table 2, Figs. 6-12, the rules and the equations.

Part of :mod:`parachute.repro.gaps` (its docstring describes the gap engine).
"""

from __future__ import annotations

import numpy as np

from ...integrate.simulate import LIMIT_CYCLE_DURATION, PITCHING_CASES, limit_cycle_amplitude, section4_start

__all__ = ["fly", "measure_baseline", "FIG10_WINDOW", "fig10_holds", "VANISHING_CN_ALPHA", "fig07_small_but_nonzero"]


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
    1-25 % of abs(Re λ) ("somewhat"), with the period within 5 % ("very similar").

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

