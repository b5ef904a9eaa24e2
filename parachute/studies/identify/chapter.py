"""The chapter's study (chapter 13): the stored record's specification, computation and result.

Part of :mod:`parachute.studies.identify` (its docstring describes the method).
"""

from __future__ import annotations

import numpy as np
from typing import Callable

from ...model.params import Parachute, with_updates
from ...systems.presets import get_preset
from .bayes import posterior, profile
from .fit import Objective, identify, information, neg_log_likelihood
from .problems import param_value, problem
from .shooting import identify_shooting
from .twins import IMU_NOISE, twin

__all__ = ["RELEASE", "SHORT_CASE", "SENSOR_SETS", "study", "design", "mass_ratio", "with_mass_ratio", "mass_ratio_design", "CONING_START", "CONING_OFF", "STUDY_SETTINGS", "study_spec", "study_compute", "study_result"]


# ------------------------------------------------------------------ the chapter's study
#: The chapter's drop test: Table 1 baseline flown from Table 3's release (u = -3,
#: w = 5 m/s, θ = 30°, at rest), on Eqs. (9)-(10).
RELEASE = {"u": -3.0, "v": 0.0, "w": 5.0, "p": 0.0, "q": 0.0, "r": 0.0, "phi_deg": 0.0, "theta_deg": 30.0, "psi_deg": 0.0}
#: The chapter's short case: 8 s at 10 Hz, longitudinal channels, start known.
SHORT_CASE = dict(duration=8.0, dt=0.1, channels=("q", "theta_deg", "ax", "az"))
#: The chapter's unstable case: the Mars coning twin (20 s at 10 Hz, gyros and
#: attitude) fitted with its start known (Table 7's release) and K₁₁ started at
#: ``CONING_OFF`` times the truth.
CONING_START = {"phi_deg": 0.5, "theta_deg": 50.0, "p": 0.0, "q": 0.0, "r": 0.0}
CONING_OFF = 0.8
#: Channel sets compared by the experiment design.
SENSOR_SETS = {
    "gyros": ("p", "q", "r"), "attitude": ("phi_deg", "theta_deg", "psi_deg"), "accelerometers": ("ax", "ay", "az"),
    "gyros + attitude": ("p", "q", "r", "phi_deg", "theta_deg", "psi_deg"),
    "IMU + attitude": ("p", "q", "r", "phi_deg", "theta_deg", "psi_deg", "ax", "ay", "az"),
}  # fmt: skip


def design(free=("k11", "k33", "cn_alpha"), *, channels=SENSOR_SETS["IMU + attitude"], theta_deg: float = 30.0,
           densities=(1.225,), duration: float = 20.0, dt: float = 0.05, params: Parachute | None = None) -> dict:  # fmt: skip
    """Cramér-Rao bounds of one drop (or one per density, pooled) at the truth.

    The baseline (or ``params``) is released as :data:`~parachute.studies.identify.RELEASE` but at
    pitch ``theta_deg``; each density gives one flight (the atmosphere constant at it) and their
    informations add.  The start is known and the noise is :data:`~parachute.studies.identify.IMU_NOISE`.

    Parameters
    ----------
    free : sequence of str
        The parameters.
    channels : sequence of str
        The channels measured.
    theta_deg : float
        Release pitch [deg].
    densities : sequence of float
        Air density of each flight [kg/m³].
    duration, dt : float
        Length and sample interval of each flight [s].
    params : Parachute, optional
        The system dropped (default the Table 1 baseline); flown with the baseline's
        aerodynamics, Eqs. (9)-(10) at its own coefficients.

    Returns
    -------
    dict
        ``sd_rel`` (relative sd of each parameter), ``corr`` (correlation matrix) and
        ``eig`` (eigenvalues and eigenvectors of the relative information).
    """
    from dataclasses import replace

    base = get_preset("baseline").params if params is None else params
    total = 0.0
    for rho in densities:
        params = replace(base, density=float(rho))
        start = dict(RELEASE, theta_deg=theta_deg)
        df = twin("baseline", params, duration=duration, dt=dt, channels=channels, noise={}, start=start)
        prob = problem(df, "baseline", free, params=params, start=start, noise={c: IMU_NOISE[c] for c in channels})
        total = total + information(prob, prob.start, [IMU_NOISE[c] for c in channels])
    v = np.array([param_value(base, n) for n in free])
    cov = np.linalg.inv(total)
    sd = np.sqrt(np.diag(cov))
    lam, vec = np.linalg.eigh(total * np.outer(v, v))
    return {"sd_rel": dict(zip(free, sd / np.abs(v))), "corr": cov / np.outer(sd, sd),
            "eig": (lam[::-1], vec[:, ::-1])}  # fmt: skip


def mass_ratio(params: Parachute) -> float:
    """The system's mass over the air a sphere of the canopy's diameter holds, m / (ρ π D_P³ / 6).

    Parameters
    ----------
    params : Parachute

    Returns
    -------
    float
        [-]; the Table 1 baseline's is about 0.6.  The apparent mass's share of the inertia
        falls as it grows (Kidane's K₃₃ ρ π D_P³ / 6 against m).
    """
    return params.mass / (params.density * np.pi * params.diameter**3 / 6)


def with_mass_ratio(params: Parachute, ratio: float) -> Parachute:
    """``params`` with its mass, first moment and moments of inertia scaled to a mass ratio.

    One factor on all five keeps the centre of mass and the radii of gyration where they are
    (the same system, denser), so only the ratio of body to air changes.

    Parameters
    ----------
    params : Parachute
    ratio : float
        The :func:`mass_ratio` wanted, > 0.

    Returns
    -------
    Parachute
    """
    if not (isinstance(ratio, (int, float)) and np.isfinite(ratio) and ratio > 0):
        raise ValueError(f"ratio must be a finite number > 0, got {ratio!r}")
    f = float(ratio) / mass_ratio(params)
    scaled = {name: f * getattr(params, name) for name in ("mass", "ixx", "iyy", "izz")}
    if params.first_moment is not None:  # else K_1 = m z_CG follows the mass
        scaled["first_moment"] = f * params.first_moment
    return with_updates(params, scaled)


def mass_ratio_design(ratios, sensor_sets=("accelerometers", "gyros + attitude", "IMU + attitude"),
                      free=("k11", "k33", "cn_alpha"), *, duration: float = 20.0, dt: float = 0.05,
                      params: Parachute | None = None):  # fmt: skip
    """The Cramér-Rao bounds of one drop (:func:`design`) against the mass ratio and the sensors.

    The design question of chapter 14: how light must a system be, for its canopy, and what
    must it carry, for one drop to measure K₁₁ and K₃₃?  Each row is the baseline (or
    ``params``) scaled by :func:`with_mass_ratio` and dropped from the Table 3 release.

    Parameters
    ----------
    ratios : sequence of float
        Mass ratios (:func:`mass_ratio`), each > 0.
    sensor_sets : sequence of str
        Keys of :data:`SENSOR_SETS`.
    free : sequence of str
        The parameters fitted.
    duration, dt : float
        Length and sample interval of the drop [s].
    params : Parachute, optional
        The system scaled (default the Table 1 baseline).

    Returns
    -------
    pandas.DataFrame
        One row per ratio and sensor set: ``ratio``, ``sensors``, ``mass`` [kg] and ``sd_<name>``,
        the relative standard deviation of each free parameter.
    """
    import pandas as pd

    unknown = [s for s in sensor_sets if s not in SENSOR_SETS]
    if unknown:
        raise ValueError(f"sensor_sets: {unknown} are not among {sorted(SENSOR_SETS)}")
    base = get_preset("baseline").params if params is None else params
    rows = []
    for ratio in ratios:
        p = with_mass_ratio(base, ratio)
        for name in sensor_sets:
            d = design(free, channels=SENSOR_SETS[name], densities=(p.density,), duration=duration, dt=dt, params=p)
            rows.append({"ratio": float(ratio), "sensors": name, "mass": p.mass,
                         **{f"sd_{k}": float(v) for k, v in d["sd_rel"].items()}})  # fmt: skip
    return pd.DataFrame(rows)


def _coning(free, mp: Parachute, mtruth: np.ndarray) -> dict:
    """The chapter's unstable case: one coning twin fitted from ``CONING_OFF`` by
    output error (whole record; growing horizons) and by multiple shooting."""
    cch = ("p", "q", "r", "phi_deg", "theta_deg")
    cdf = twin("mars-ringsail", duration=20.0, dt=0.1, rng=3, channels=cch)
    cnoise = {c: IMU_NOISE[c] for c in cch}
    cprob = problem(cdf, "mars-ringsail", free, params=with_updates(mp, {"k11": CONING_OFF * mp.k11}),
                    start=CONING_START, noise=cnoise)  # fmt: skip
    csig = np.array([cnoise[c] for c in cch])
    at_truth = neg_log_likelihood(Objective(cprob, csig)(mtruth), csig, len(cdf))
    fits = {"oe": identify(cprob, restarts=0, grow=False), "grow": identify(cprob, restarts=0),
            "ms": identify_shooting(cprob)}  # fmt: skip
    res = {"t": cdf.t.to_numpy(), "cost_truth": at_truth, "start": cprob.start[:3],
           "segments": fits["ms"].segments, "defect": fits["ms"].defect,
           "converged": np.array([f.converged for f in fits.values()]),
           # how least_squares stopped each fit: its status (1 gtol, 2 ftol, 3 xtol, 4 both) and its
           # first-order optimality (the scaled gradient's infinity norm) where it stopped
           "stop_status": np.array([f.solution.status for f in fits.values()]),
           "optimality": np.array([f.solution.optimality for f in fits.values()])}  # fmt: skip
    for c in ("phi_deg", "theta_deg"):
        res[f"{c}_meas"] = cdf[c].to_numpy()
    for key, f in fits.items():
        y, _ = cprob.predict(f.values[None])
        res.update({f"{key}_values": f.values[:3], f"{key}_sd": f.sd[:3], f"{key}_cost": f.cost,
                    f"{key}_evaluations": f.evaluations})  # fmt: skip
        for c in ("phi_deg", "theta_deg"):
            res[f"{key}_{c}"] = y[0, :, cch.index(c)]
    return res


def study(seeds: int = 40, n_posterior: int = 10_000, progress: Callable[[str], None] | None = None,
          headline_seeds: int = 0) -> dict:  # fmt: skip
    """Everything the chapter "Can the apparent inertia be measured?" shows.

    Parameters
    ----------
    seeds : int
        Twins of the coverage study.
    n_posterior : int
        Posterior samples after burn-in.
    progress : callable, optional
        Called with the name of each part as it starts.
    headline_seeds : int
        Twins of the coverage study of the headline case (the 20 s Earth drop, start
        velocities known, the rest estimated), on seeds none of the other parts uses; 0
        leaves it out.

    Returns
    -------
    dict
        Plain arrays and numbers (see the chapter for what each is).
    """
    say = progress or (lambda _: None)
    free = ("k11", "k33", "cn_alpha")
    base = get_preset("baseline").params
    truth = np.array([param_value(base, n) for n in free])
    out: dict = {"free": list(free), "truth": truth}
    say("earth drop")
    df = twin("baseline", start=RELEASE, rng=1)
    fit = identify(df, "baseline", free, start={k: RELEASE[k] for k in ("u", "v", "w")})
    out["earth"] = {"values": fit.values[:3], "sd": fit.sd[:3], "corr": fit.correlation.to_numpy(),
                    "eig_sd": fit.eigen().sd_rel.to_numpy(), "eig_vec": fit.eigen()[list(free)].to_numpy(),
                    "noise": np.array(list(fit.noise.values())), "channels": list(fit.noise),
                    "evaluations": fit.evaluations, "t": df.t.to_numpy(), "theta_meas": df.theta_deg.to_numpy(),
                    "q_meas": df.q.to_numpy()}  # fmt: skip
    y, _ = fit.problem.predict(fit.values[None])
    out["earth"]["theta_fit"] = y[0, :, fit.problem.meas.channels.index("theta_deg")]
    out["earth"]["q_fit"] = y[0, :, fit.problem.meas.channels.index("q")]
    say("short case, profile and posterior")
    short = twin("baseline", start=RELEASE, rng=11, **SHORT_CASE)
    sfit = identify(short, "baseline", free, start=RELEASE)
    out["short"] = {"values": sfit.values, "cov": sfit.cov, "corr": sfit.correlation.to_numpy()}
    a, b, r = sfit.most_correlated()
    i = sfit.free.index(a)
    grid = sfit.values[i] + sfit.sd[i] * np.linspace(-3, 3, 9)
    prof = profile(sfit, a, grid)
    out["profile"] = {"name": a, "other": b, "corr": r, "grid": grid, "delta": prof.delta.to_numpy(),
                      "other_values": prof[b].to_numpy()}  # fmt: skip
    post = posterior(sfit, n_samples=n_posterior, seed=1)
    out["posterior"] = {"samples": post.samples[list(free)].to_numpy(np.float32), "acceptance": post.acceptance,
                        "autocorr": np.array([post.autocorr[n] for n in free]), "burn": post.burn,
                        "walkers": post.walkers}  # fmt: skip
    say("coverage")
    zs, hits = [], np.zeros(3, int)
    for s in range(seeds):
        d = twin("baseline", start=RELEASE, rng=1000 + s, **SHORT_CASE)
        f = identify(d, "baseline", free, start=RELEASE, restarts=0)
        zs.append((f.values - truth) / f.sd)
        hits += np.abs(zs[-1]) <= 1.959964
    out["coverage"] = {"seeds": seeds, "hits": hits, "z": np.array(zs)}
    if headline_seeds:
        say("coverage of the headline case")
        zs, hits = [], np.zeros(3, int)
        for s in range(headline_seeds):
            d = twin("baseline", start=RELEASE, rng=20_000 + s)
            f = identify(d, "baseline", free, start={k: RELEASE[k] for k in ("u", "v", "w")}, restarts=0)
            zs.append((f.values[:3] - truth) / f.sd[:3])
            hits += np.abs(zs[-1]) <= 1.959964
        out["coverage_headline"] = {"seeds": headline_seeds, "hits": hits, "z": np.array(zs)}
    say("mars")
    mp = get_preset("mars-ringsail").params
    mtruth = np.array([param_value(mp, n) for n in free])
    mdf = twin("mars-ringsail", duration=20.0, dt=0.1, rng=2)
    mfit = identify(mdf, "mars-ringsail", free)
    out["mars"] = {"truth": mtruth, "values": mfit.values[:3], "sd": mfit.sd[:3], "corr": mfit.correlation.to_numpy(),
                   "eig_sd": mfit.eigen().sd_rel.to_numpy(), "eig_vec": mfit.eigen()[list(free)].to_numpy()}  # fmt: skip
    say("multimodality")
    long = twin("mars-ringsail", duration=60.0, dt=0.1, rng=3, channels=("p", "q", "r", "phi_deg", "theta_deg"))
    lprob = problem(long, "mars-ringsail", free, start={"phi_deg": 0.5, "theta_deg": 50.0, "p": 0.0, "q": 0.0, "r": 0.0},
                    noise={c: IMU_NOISE[c] for c in ("p", "q", "r", "phi_deg", "theta_deg")})  # fmt: skip
    scale = np.linspace(0.5, 1.5, 101)
    th = np.tile(lprob.start, (len(scale), 1))
    th[:, 0] = mtruth[0] * scale
    yl, st = lprob.predict(th)
    sig = np.array([IMU_NOISE[c] for c in lprob.meas.channels])
    cost = 0.5 * np.nansum(((lprob.observed[None] - yl) / sig) ** 2, axis=(1, 2))
    cost[st != 0] = np.nan
    short_k = int(round(20.0 / 0.1)) + 1
    cost20 = 0.5 * np.nansum(((lprob.observed[None, :short_k] - yl[:, :short_k]) / sig) ** 2, axis=(1, 2))
    out["line"] = {"scale": scale, "cost60": cost, "cost20": cost20}
    say("unstable case: output error against multiple shooting")
    out["coning"] = _coning(free, mp, mtruth)
    say("experiment design")
    rows = []
    for name, chans in SENSOR_SETS.items():
        d = design(free, channels=chans)
        rows.append(("sensors", name, *[d["sd_rel"][n] for n in free], d["corr"][0, 1]))
    for th0 in (10.0, 30.0, 60.0):
        d = design(free, theta_deg=th0)
        rows.append(("release", f"theta0 = {th0:g} deg", *[d["sd_rel"][n] for n in free], d["corr"][0, 1]))
    for dens in ((1.225,), (0.6,), (1.225, 1.225), (1.225, 0.6)):
        d = design(free, densities=dens)
        rows.append(("density", " + ".join(f"{x:g}" for x in dens), *[d["sd_rel"][n] for n in free], d["corr"][0, 1]))
    out["design"] = rows
    return out


#: The chapter's study as written in code: the arguments of :func:`parachute.studies.identify.study`.
STUDY_SETTINGS = {"seeds": 40, "n_posterior": 10_000, "headline_seeds": 200}


def study_spec() -> dict:
    """The specification of the chapter's study (:data:`~parachute.studies.identify.STUDY_SETTINGS`).

    Returns
    -------
    dict
        A copy of :data:`~parachute.studies.identify.STUDY_SETTINGS`; :mod:`parachute.io.cache` keys the record on it and
        on the code this module imports.
    """
    return dict(STUDY_SETTINGS)


def study_compute(spec: dict, progress=None) -> tuple[dict, dict]:
    """Compute the study a specification names, as a record's ``(meta, arrays)``.

    Parameters
    ----------
    spec : dict
        From :func:`~parachute.studies.identify.study_spec` (``seeds``, ``n_posterior``).
    progress : callable, optional
        Passed to :func:`parachute.studies.identify.study`.

    Returns
    -------
    tuple
        ``(meta, arrays)``: JSON-ready labels and ``{"<part>.<name>": array}``.
    """
    import numpy as np

    res = study(seeds=int(spec["seeds"]), n_posterior=int(spec["n_posterior"]), progress=progress,
                headline_seeds=int(spec.get("headline_seeds", 0)))  # fmt: skip
    arrays, meta = {"truth": np.asarray(res["truth"])}, {"free": res["free"], "design": [
        [r[0], r[1], *(float(x) for x in r[2:])] for r in res["design"]]}  # fmt: skip
    meta["channels"] = res["earth"].pop("channels")
    meta["profile"] = {k: res["profile"].pop(k) for k in ("name", "other")}
    meta["profile"]["corr"] = float(res["profile"].pop("corr"))
    for sec in ("earth", "short", "profile", "posterior", "coverage", "coverage_headline", "mars", "line", "coning"):
        if sec not in res:
            continue
        for name, v in res[sec].items():
            arrays[f"{sec}.{name}"] = np.asarray(v)
    return meta, arrays


def study_result(data) -> dict:
    """The study as :func:`parachute.studies.identify.study` returns it, from a record's payload.

    Parameters
    ----------
    data : tuple
        ``(meta, arrays)`` (:func:`~parachute.studies.identify.study_compute`).

    Returns
    -------
    dict
    """
    meta, arrays = data
    out: dict = {"free": meta["free"], "design": [tuple(r) for r in meta["design"]], "profile": {}}
    for k, v in arrays.items():
        if "." in k:
            sec, name = k.split(".", 1)
            out.setdefault(sec, {})[name] = v
    out["truth"] = arrays["truth"]
    out["earth"]["channels"] = meta["channels"]
    out["profile"].update(meta["profile"])
    return out
