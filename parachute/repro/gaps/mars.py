"""The Mars ringsail's measurements at one gap point: the lateral check, the descents, the inertia margin.

Part of :mod:`parachute.repro.gaps` (its docstring describes the gap engine).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .definitions import SAMPLE, START_SPREAD, gap_points, params_at
from .baseline import fly

__all__ = ["measure_lateral", "LATERAL_CHECK", "measure_mars", "inertia_margin"]


def _start_draws(n: int, seed: int) -> pd.DataFrame:
    from ...studies.ensemble import Distribution

    rng = np.random.default_rng(seed)
    return pd.DataFrame({k: Distribution(*v).sample(rng, n) for k, v in START_SPREAD.items()})


def mars_start(p, row=None):
    from ...systems.presets import get_preset
    from ...integrate.simulate import initial_state

    pr = get_preset("mars-ringsail")
    if row is None:
        return initial_state(pr, p)
    from dataclasses import replace

    init = dict(pr.initial)
    init.update({k: float(v) for k, v in row.items()})
    return initial_state(replace(pr, initial=init), p)


def crossflow_revolutions(tr) -> float:
    """Turns of the crossflow's direction atan2(v, u) in the body frame: the coning precession."""
    az = np.unwrap(np.arctan2(tr["v"], tr["u"]))
    return float(abs(az[-1] - az[0]) / (2 * np.pi))


def path_angle_deg(tr, i: int) -> float:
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
        runs[tag] = tr = fly(q, mars_start(q), 400.0, 0.05, environment, ground=True)
        late = tr.alpha[tr.t > 10] / DEG
        m[f"mars.{tag}.t_end"], m[f"mars.{tag}.V_end"] = float(tr.t[-1]), float(tr.V[-1])
        m[f"mars.{tag}.cone_max"] = float(tr.cone.max() / DEG)
        m[f"mars.{tag}.crossflow_rev"] = crossflow_revolutions(tr)
        m[f"mars.{tag}.path_start"], m[f"mars.{tag}.path_end"] = path_angle_deg(tr, 0), path_angle_deg(tr, -1)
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
        om[tag] = np.array([float(np.median(fly(q, mars_start(q, row), 400.0, 0.05, environment,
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
            tr = fly(q, mars_start(q), 400.0, 0.05, env, ground=True)
            out[f"omega_{tag}"] = float(np.median(tr.omega) / DEG)
        rows.append(out)
    return pd.DataFrame(rows)

