"""Is the rigid body safe?  The Mars descent, rigid against a free joint (issue 16).

The analyses behind the chapter ``notebooks/12_two_body``: the descent of Section V
flown as one rigid body (the 6-DoF preset ``mars-ringsail``) and as canopy and
payload on a free joint (``mars-ringsail-9dof``, undamped and damped), with and
without apparent inertia; a sweep of the confluence; and the glide's modes of both
models.  No printing, no files: the notebook shows the results.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .aero import DEG
from .dynamics import Model
from .equilibrium import eaton_equilibrium
from .linear import jacobian
from .params import Parachute
from .presets import get_preset
from .simulate import Trajectory, run_preset
from .twobody import TwoBodyModel, TwoBodyParachute, critical_damping, free_joint_equilibrium

__all__ = [
    "DAMPING_FRACTION", "CONFLUENCES", "descent_summary", "mars_runs", "compare", "glide_modes",
    "confluence_sweep", "PAIRED_ENSEMBLE", "paired_ensemble", "free_joint_report", "DAMPINGS",
    "STIFF_SPRING", "damping_sweep",
]  # fmt: skip

#: The damped joint of the comparison: 5 % of the payload pendulum's critical damping.
DAMPING_FRACTION = 0.05
#: The confluence sweep of issue 16 [m].
CONFLUENCES = (25.0, 29.0, 33.0, 35.0, 38.0, 42.0)


def descent_summary(traj: Trajectory) -> dict:
    """Time to ground, ground speed, the canopy's median Ω and the joint angle of a run.

    Parameters
    ----------
    traj : Trajectory
        A 6-DoF (12 states) or 9-DoF (19 states) run.

    Returns
    -------
    dict
        ``t_end`` [s], ``ground`` (bool), ``V_end`` [m/s] (speed of O),
        ``omega_deg_s_median`` [deg/s] (canopy, Eq. 31), ``cone_deg_max`` [deg] and
        ``joint_deg_max``, ``joint_deg_median`` [deg] (0 for the rigid body).
    """
    s = traj.summary()
    return {
        "t_end": s["t_end"], "ground": s["ground"], "V_end": s["V_end"],
        "omega_deg_s_median": s["omega_deg_s_median"], "cone_deg_max": s["cone_deg_max"],
        "joint_deg_max": s.get("joint_deg_max", 0.0), "joint_deg_median": s.get("joint_deg_median", 0.0),
    }  # fmt: skip


def mars_runs(damping_fraction: float = DAMPING_FRACTION, dt: float = 0.1,
              params: TwoBodyParachute | None = None) -> dict[tuple[str, bool], Trajectory]:  # fmt: skip
    """The Table 7 descent: rigid, on a free joint and on a damped one, with and without k.

    The six runs: apparent inertia on (k = 1) and off (k = 0), each rigid, undamped
    and damped.

    Parameters
    ----------
    damping_fraction : float
        Joint damping of the damped case, as a fraction of :func:`~parachute.twobody.critical_damping`.
    dt : float
        Output interval [s].
    params : TwoBodyParachute, optional
        Default the ``mars-ringsail-9dof`` preset's (its rigid part flies the 6-DoF).

    Returns
    -------
    dict
        ``{(case, apparent_inertia): Trajectory}`` with the cases ``"rigid"``,
        ``"free"`` and ``"damped"``.
    """
    p9 = get_preset("mars-ringsail-9dof").params if params is None else params
    damped = damping_fraction * critical_damping(p9)
    out = {}
    for ai in (True, False):
        k = 1.0 if ai else 0.0
        out[("rigid", ai)] = run_preset("mars-ringsail", params=p9.rigid().replace(ai_scale=k), dt=dt)
        out[("free", ai)] = run_preset("mars-ringsail-9dof", params=p9.replace(ai_scale=k, joint_damping=0.0), dt=dt)
        out[("damped", ai)] = run_preset("mars-ringsail-9dof", params=p9.replace(ai_scale=k, joint_damping=damped),
                                         dt=dt)  # fmt: skip
    return out


def compare(runs: dict[tuple[str, bool], Trajectory]) -> pd.DataFrame:
    """One :func:`descent_summary` row per run of :func:`mars_runs`.

    Parameters
    ----------
    runs : dict
        ``{(case, apparent_inertia): Trajectory}``.

    Returns
    -------
    pandas.DataFrame
        Indexed by (case, apparent_inertia).
    """
    rows = {key: descent_summary(tr) for key, tr in runs.items()}
    frame = pd.DataFrame.from_dict(rows, orient="index")
    frame.index = pd.MultiIndex.from_tuples(frame.index, names=["joint", "apparent_inertia"])
    return frame


def glide_modes(params: Parachute) -> dict:
    """The coning pair and the fastest-growing faster pair at the glide of ``params``.

    Parameters
    ----------
    params : Parachute or TwoBodyParachute
        A rigid set flies the 6-DoF model about :func:`~parachute.equilibrium.eaton_equilibrium`;
        a two-body set the 9-DoF one about :func:`~parachute.twobody.free_joint_equilibrium`.

    Returns
    -------
    dict
        ``coning`` and ``fast`` (complex eigenvalues [1/s]), ``theta_deg`` (canopy
        pitch at the glide) and ``eigenvalues``.

    Notes
    -----
    The coning pair is the eigenvalue nearest the rigid system's live lateral pair
    (:func:`parachute.stability.analyze` of the rigid counterpart, the eigenvalue of
    A_lat of largest real part; without apparent inertia a neutral one): the same
    mode, continued onto the joint.  Where the pair has split into two real roots (a
    short confluence, a heavy damper) the largest real eigenvalue is taken: the
    faster-growing of the two.  ``fast`` is the eigenvalue that oscillates faster than the coning pair with
    the largest real part: the pitching pair of the rigid body, and with a joint also
    the canopy rocking about the confluence (after a split: every oscillating mode).
    """
    if isinstance(params, TwoBodyParachute):
        eq = free_joint_equilibrium(params)
        model, x0 = TwoBodyModel(params), eq.state(h=0.0)
    else:
        eq = eaton_equilibrium(params)
        model, x0 = Model(params), eq.state(h=0.0)
    ev = np.linalg.eigvals(jacobian(model, x0))
    return {**_pairs(ev, params), "theta_deg": float(eq.theta / DEG), "eigenvalues": ev[np.abs(ev) > 1e-9]}


def _pairs(ev: np.ndarray, params: Parachute) -> dict:
    """The coning and fast pairs among the eigenvalues ``ev`` (see :func:`glide_modes`)."""
    from .stability import analyze

    rigid = params.rigid() if isinstance(params, TwoBodyParachute) else params
    live = max(analyze(rigid).lat_eigenvalues, key=lambda z: z.real)  # without k: a neutral one
    live = complex(live.real, abs(live.imag))
    ev = ev[(np.abs(ev) > 1e-9) & (ev.imag >= 0)]
    coning = complex(ev[np.argmin(np.abs(ev - live))])
    if coning.imag == 0 and live.imag != 0:  # the pair has split into real roots: the fastest-growing
        coning = complex(np.max(ev[ev.imag == 0].real))
    faster = ev[(np.abs(ev.imag) > abs(coning.imag)) & (ev != coning)]
    quick = complex(faster[np.argmax(faster.real)]) if len(faster) else None
    return {"coning": coning, "fast": quick}


def free_joint_report(params: TwoBodyParachute) -> dict:
    """The free-joint glide and the modes about it (``parachute stability`` of a two-body set).

    Parameters
    ----------
    params : TwoBodyParachute
        At its ``density`` and ``gravity``.

    Returns
    -------
    dict
        ``equilibrium`` (:meth:`~parachute.twobody.FreeJointEquilibrium.to_dict`),
        ``modes`` (:meth:`~parachute.linear.Mode.to_dict` of every mode of the
        complex-step Jacobian over the 16 dynamic states), ``stable`` (every non-zero
        mode decays), and ``coning`` and ``fast`` as ``[re, im]`` (:func:`glide_modes`).

    Raises
    ------
    NoFreeJointEquilibriumError
        When the free-joint glide is not found.
    """
    from .linear import modes

    eq = free_joint_equilibrium(params)
    a = jacobian(TwoBodyModel(params), eq.state(h=0.0))
    ms = modes(a)
    pairs = _pairs(np.linalg.eigvals(a), params)
    return {
        "equilibrium": eq.to_dict(),
        "modes": [m.to_dict() for m in ms],
        "stable": all(m.stable for m in ms if m.kind != "zero"),
        **{k: None if z is None else [z.real, abs(z.imag)] for k, z in pairs.items()},
    }


def confluence_sweep(confluences=CONFLUENCES, damping_fraction: float = DAMPING_FRACTION,
                     dt: float = 0.1, fly: bool = True) -> pd.DataFrame:  # fmt: skip
    """The 9-DoF Mars case over the confluence distance: descents and glide modes.

    Parameters
    ----------
    confluences : sequence of float
        l_c [m]; each must stay above the payload's centre (47.4 m).
    damping_fraction : float
        Joint damping as a fraction of the critical damping at each l_c.
    dt : float
        Output interval of the descents [s].
    fly : bool
        Fly the descents (False: modes only).

    Returns
    -------
    pandas.DataFrame
        One row per l_c: ``hang`` L2 [m], the coning and fast pairs' growth rates
        [1/s] and frequencies [rad/s] (:func:`glide_modes`) at the 8 km glide,
        ``coning_re_free`` (the same without the damper), ``joint_damping`` [N m s/rad]
        (``damping_fraction`` of each l_c's own critical damping), and (with ``fly``)
        the damped descent's :func:`descent_summary`.
    """
    from .twobody import split

    base = get_preset("mars-ringsail-9dof").params
    rows = []
    for lc in confluences:
        p = base.replace(confluence=float(lc))
        p = p.replace(joint_damping=damping_fraction * critical_damping(p))
        modes = glide_modes(p)
        row = {
            "confluence": float(lc), "hang": split(p).hang,
            "coning_re": modes["coning"].real, "coning_im": abs(modes["coning"].imag),
            "fast_re": modes["fast"].real, "fast_im": abs(modes["fast"].imag),
            "coning_re_free": glide_modes(p.replace(joint_damping=0.0))["coning"].real,
            "joint_damping": p.joint_damping,
        }  # fmt: skip
        if fly:
            row.update(descent_summary(run_preset("mars-ringsail-9dof", params=p, dt=dt)))
        rows.append(row)
    return pd.DataFrame(rows).set_index("confluence")


#: The seeded ensemble of :func:`paired_ensemble`.
PAIRED_ENSEMBLE = {"n": 40, "seed": 16, "confluence": (30.0, 40.0)}


def paired_ensemble(n: int | None = None, seed: int | None = None,
                    damping_fraction: float = DAMPING_FRACTION) -> pd.DataFrame:  # fmt: skip
    """Median canopy Ω of seeded Mars descents, rigid and on the joint, with and without k.

    One set of draws flies six ways (paired runs): rigid (6-DoF), on the free joint and
    on the damped joint, each with apparent inertia (k = 1) and without (k = 0).  The
    draws: the start as :func:`parachute.scorecard.mars_ensemble` draws it (φ
    normal(0.5°, 0.1°), θ normal(50°, 0.5°), p, q, r normal(0, 0.002 rad/s)) and the
    confluence uniform over ``PAIRED_ENSEMBLE["confluence"]`` (the rigging is not
    printed; the rigid runs do not see it).  The damped joint has ``damping_fraction``
    of each draw's own :func:`~parachute.twobody.critical_damping`.  Compiled path.

    Parameters
    ----------
    n : int, optional
        Draws (default ``PAIRED_ENSEMBLE["n"]``).
    seed : int, optional
        Seed (default ``PAIRED_ENSEMBLE["seed"]``).
    damping_fraction : float
        Damping of the damped joint as a fraction of the critical damping.

    Returns
    -------
    pandas.DataFrame
        One row per draw; the drawn values, then ``omega_{case}_{ai}`` [deg/s] (median
        canopy Ω), ``t_end_{case}_{ai}`` [s] and ``V_end_{case}_{ai}`` [m/s] for case in
        rigid, free, damped and ai in ``ai`` / ``k0``.
    """
    from . import ensemble
    from .ensemble import Distribution as D

    n = PAIRED_ENSEMBLE["n"] if n is None else n
    seed = PAIRED_ENSEMBLE["seed"] if seed is None else seed
    pr9, pr6 = get_preset("mars-ringsail-9dof"), get_preset("mars-ringsail")
    lo, hi = PAIRED_ENSEMBLE["confluence"]
    vary = {"phi_deg": D("normal", 0.5, 0.1), "theta_deg": D("normal", 50.0, 0.5),
            "p": D("normal", 0.0, 0.002), "q": D("normal", 0.0, 0.002), "r": D("normal", 0.0, 0.002),
            "confluence": D("uniform", lo, hi)}  # fmt: skip
    draws = ensemble.draw(pr9, n, seed, vary, defaults=False)
    base = pr9.params
    crit = np.array([critical_damping(base.replace(confluence=float(c))) for c in draws["confluence"]])
    out = draws.copy()
    for ai, k in (("ai", 1.0), ("k0", 0.0)):
        p9 = base.replace(ai_scale=k)
        cases = {
            "rigid": (pr6, p9.rigid(), draws.drop(columns="confluence")),
            "free": (pr9, p9, draws.assign(joint_damping=0.0)),
            "damped": (pr9, p9, draws.assign(joint_damping=damping_fraction * crit)),
        }
        for case, (pr, p, d) in cases.items():
            r = ensemble.run(d, pr, params=p, progress=False)
            out[f"omega_{case}_{ai}"] = r["omega_deg_s_median"]
            out[f"t_end_{case}_{ai}"] = r["t_end"]
            out[f"V_end_{case}_{ai}"] = r["V_end"]
    return out


#: The joint dampings of :func:`damping_sweep`, as fractions of the critical damping.
DAMPINGS = (0.0, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 10.0, 100.0)
#: A spring stiff enough to hold the joint straight [N m/rad] (:func:`damping_sweep`).
STIFF_SPRING = 1e8


def damping_sweep(fractions=DAMPINGS, params: TwoBodyParachute | None = None) -> pd.DataFrame:
    """The glide's growth rates over the joint damping, against a stiff spring and the rigid body.

    Parameters
    ----------
    fractions : sequence of float
        Joint damping as fractions of :func:`~parachute.twobody.critical_damping`.
    params : TwoBodyParachute, optional
        Default the ``mars-ringsail-9dof`` preset's (undamped, no spring).

    Returns
    -------
    pandas.DataFrame
        Index ``fraction``; columns ``joint_damping`` [N m s/rad], ``growth`` (the
        largest real part of any mode [1/s]), ``growth_im`` (abs(Im λ) of that mode
        [rad/s]; 0 for a real divergence) and ``rocking_zeta`` (the smallest damping
        ratio of the joint's modes, those faster than twice the rigid body's fastest; 1
        once none of them oscillates).  ``attrs`` holds ``rigid`` and ``stiff_spring``
        (the growth of the rigid body and of the joint held by :data:`STIFF_SPRING`,
        undamped), ``bend_deg`` (canopy pitch minus payload pitch at the free-joint
        glide) and ``locked_bent`` (the growth of the joint locked at that bend: one
        rigid body, but bent).
    """
    p = get_preset("mars-ringsail-9dof").params if params is None else params
    p = p.replace(joint_stiffness=0.0, joint_damping=0.0)
    dc = critical_damping(p)
    rigid = glide_modes(p.rigid())
    fastest = float(np.max(np.abs(rigid["eigenvalues"])))
    rows = {}
    for f in fractions:
        g = glide_modes(p.replace(joint_damping=float(f) * dc))
        ev = g["eigenvalues"]
        top = complex(ev[np.argmax(ev.real)])
        joint = ev[np.abs(ev) > 2 * fastest]
        osc = joint[np.abs(joint.imag) > 0]
        zeta = float(np.min(-osc.real / np.abs(osc))) if len(osc) else 1.0
        rows[float(f)] = {"joint_damping": float(f) * dc, "growth": top.real, "growth_im": abs(top.imag),
                          "rocking_zeta": zeta}  # fmt: skip
    out = pd.DataFrame.from_dict(rows, orient="index")
    out.index.name = "fraction"
    stiff = glide_modes(p.replace(joint_stiffness=STIFF_SPRING))["eigenvalues"]
    eq = free_joint_equilibrium(p)
    bent = np.linalg.eigvals(jacobian(TwoBodyModel(p, locked=True), eq.state(h=0.0)))
    out.attrs.update(rigid=float(np.max(rigid["eigenvalues"].real)), stiff_spring=float(np.max(stiff.real)),
                     bend_deg=float((eq.theta - eq.theta_payload) / DEG),
                     locked_bent=float(np.max(bent.real)))  # fmt: skip
    return out
