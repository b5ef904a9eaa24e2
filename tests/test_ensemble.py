"""Ensembles: the vectorized set-up equals the one-at-a-time one; failures name their draw."""

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("numba")

from _bounds import assert_within_global_error  # noqa: E402
from parachute.studies import ensemble
from parachute.integrate import fast  # noqa: E402
from parachute.model.dynamics import IDX, Model  # noqa: E402
from parachute.systems.presets import get_preset  # noqa: E402
from parachute.integrate.simulate import initial_state  # noqa: E402
from parachute.analysis.stability import lateral_verdict, max_real_long  # noqa: E402
from parachute.analysis.equilibrium import eaton_equilibrium  # noqa: E402


@pytest.mark.parametrize("name", ["mars-ringsail", "baseline", "eaton-comparison"])
def test_vectorized_pack_equals_one_at_a_time(name):
    pr = get_preset(name)
    d = ensemble.draw(pr, 12, seed=5)
    y0s, ps, aps, eps, stab = ensemble.pack_runs(d, pr)
    for i, (_, row) in enumerate(d.iterrows()):
        params = pr.params.replace(**{k: float(v) for k, v in row.items() if k in pr.params.to_dict()})
        scale = float(row["density_scale"])
        aero = pr.aero(params) if pr.aero else None
        m = Model(params, aero, pr.environment(params).scaled(scale))
        p, ap, ep = m.pack()
        x0 = initial_state(pr, params)
        for s in ("u", "v", "w", "p", "q", "r", "phi_deg", "theta_deg", "psi_deg", "h"):
            if s in row:
                x0[IDX[s.removesuffix("_deg")]] = float(row[s]) * (np.pi / 180 if s.endswith("_deg") else 1)
        # packing copies or forms each entry with a few operations (K1 = m z_CG, A_ij from
        # K_ij rho D^n): a few eps, so 1e-14 (45 eps) bounds it
        np.testing.assert_allclose(ps[i], p, rtol=1e-14)
        np.testing.assert_allclose(aps[i, : len(ap)], ap, rtol=1e-14)
        np.testing.assert_allclose(eps[i], ep, rtol=1e-14)
        # a glide start comes from each path's equilibrium root (brentq to xtol 1e-15 against
        # the batched Newton), conditioned up to ~1e5 on these draws: 1e-9 relative
        np.testing.assert_allclose(y0s[i], x0, rtol=1e-9, atol=1e-12)
        ps_ = params.replace(density=params.density * scale)
        eq = eaton_equilibrium(ps_)
        assert stab[i] == (max_real_long(ps_) < 0, lateral_verdict(eq))


def _no_glide_draws():
    """Baseline draws whose third has C_Nα = 0.001 /deg: the couple exceeds it, no glide to start on."""
    pr = get_preset("baseline")
    d = ensemble.draw(pr, 4, seed=2, defaults=False,
                      vary={"cn_alpha": ensemble.Distribution("uniform", 0.3, 0.5)})
    d.loc[2, "cn_alpha"] = 0.001
    return pr, d


@pytest.mark.parametrize("method", ["fast", "reference"])
def test_a_failed_draw_is_named(method):
    pr, d = _no_glide_draws()
    with pytest.raises(ensemble.DrawError, match="draw 2: ") as exc:
        ensemble.run(d, pr, duration=2.0, dt=0.5, method=method)
    assert exc.value.run == 2


@pytest.mark.parametrize("method", ["fast", "reference"])
def test_a_failed_draw_can_be_recorded(method):
    pr, d = _no_glide_draws()
    out = ensemble.run(d, pr, duration=2.0, dt=0.5, method=method, on_error="record")
    assert list(out["failed"] != "") == [False, False, True, False]
    assert np.isnan(out.loc[2, "t_end"]) and out.loc[2, "lat_verdict"] == "failed"
    assert np.all(np.isfinite(out.drop(index=2)["t_end"]))


def test_progress_callback_counts_every_run():
    pr = get_preset("mars-ringsail")
    d = ensemble.draw(pr, 7, seed=1)
    calls = []
    ensemble.run(d, pr, duration=1.0, dt=0.5, chunk=3, progress=lambda a, b: calls.append((a, b)))
    assert calls == [(3, 7), (6, 7), (7, 7)]


@pytest.mark.parametrize(
    "kwargs,msg",
    [
        ({"duration": 0}, "duration must be finite and > 0"),
        ({"duration": float("nan")}, "duration must be finite"),
        ({"dt": -1}, "dt must be finite and > 0"),
        ({"rtol": 0}, "rtol must be finite and > 0"),
        ({"chunk": 0}, "chunk must be a positive integer"),
        ({"chunk": True}, "chunk must be a positive integer"),
        ({"method": "rk4"}, "method must be"),
        ({"on_error": "ignore"}, "on_error must be"),
        ({"progress": True}, "progress must be a callable"),
    ],
)
def test_bad_run_arguments(kwargs, msg):
    pr = get_preset("mars-ringsail")
    d = ensemble.draw(pr, 2, seed=1)
    with pytest.raises(ValueError, match=msg):
        ensemble.run(d, pr, **{"duration": 2.0, "dt": 0.5, **kwargs})


@pytest.mark.parametrize("n,seed", [(True, 1), (0, 1), (2.0, 1), (3, -1), (3, 1.5), (3, "x")])
def test_bad_draw_arguments(n, seed):
    with pytest.raises(ValueError):
        ensemble.draw("mars-ringsail", n, seed)


def test_draws_centre_on_the_given_parameters():
    """--set values move the default distributions (issue 10): k33 = 2 centres k33 on 2."""
    pr = get_preset("mars-ringsail")
    p = pr.params.replace(k33=2.0, cn_alpha=0.2)
    d = ensemble.draw(pr, 4000, seed=3, params=p)
    # both defaults spread 10 % (sd 0.2 and 0.02): the mean of 4000 draws has a standard error
    # of 0.16 %, so 1 % is 6 standard errors (a centre left at the preset's value misses by far more)
    assert d["k33"].mean() == pytest.approx(2.0, rel=0.01)
    assert d["cn_alpha"].mean() == pytest.approx(0.2, rel=0.01)


def test_invalid_draw_is_a_vary_error():
    with pytest.raises(ensemble.VaryError, match="k11: normal") as exc:
        ensemble.draw("mars-ringsail", 50, 1, {"k11": ensemble.Distribution("normal", 0.0, 1.0)})
    assert exc.value.name == "k11"
    with pytest.raises(ensemble.VaryError, match="at or below the ground"):
        ensemble.draw("mars-ringsail", 5, 1, {"h": ensemble.Distribution("uniform", -10.0, 5.0)})


def test_montecarlo_streams_exact_counts_and_percentiles():
    frames = []
    s = ensemble.montecarlo("mars-ringsail", 9, seed=4, batch=4, duration=3.0, dt=0.5,
                            on_batch=frames.append)  # fmt: skip
    allruns = pd.concat(frames)
    assert list(allruns.index) == list(range(9)) and [len(f) for f in frames] == [4, 4, 1]
    assert s.sample_size == 9 and s.failed == 0
    assert s.ground_fraction == allruns["ground"].mean()
    assert s.lateral == allruns["lat_verdict"].value_counts().to_dict()
    pd.testing.assert_frame_equal(s.percentiles, ensemble.percentiles(allruns)[s.percentiles.columns])
    again = ensemble.montecarlo("mars-ringsail", 9, seed=4, batch=4, duration=3.0, dt=0.5)
    pd.testing.assert_frame_equal(again.percentiles, s.percentiles)


def test_montecarlo_reservoir_is_a_sample_of_the_runs(monkeypatch):
    monkeypatch.setattr(ensemble.streaming, "RESERVOIR", 5)  # the part that reads it
    frames, picked = [], []
    real = ensemble.summaries.quantiles  # the one percentile formula; the spy sees the sampled rows

    def spy(values, q):
        picked.append(values.copy())
        return real(values, q)

    monkeypatch.setattr(ensemble.streaming, "quantiles", spy)
    s = ensemble.montecarlo("mars-ringsail", 14, seed=2, batch=3, duration=2.0, dt=0.5,
                            on_batch=frames.append)  # fmt: skip
    assert s.n == 14 and s.sample_size == 5 and picked[-1].shape[0] == 5
    numeric = list(s.percentiles.columns)  # the summaries, in the sample's column order
    # rounding to 12 digits: the sample holds the same floats, rounded alike on both sides
    runs = pd.concat(frames)[numeric].round(12)
    rows = {tuple(r) for r in runs.itertuples(index=False)}
    sample = [tuple(r) for r in np.round(picked[-1], 12)]
    assert len(set(sample)) == 5 and all(r in rows for r in sample)


def test_percentiles_match_pandas_quantile():
    """The numpy formula of percentiles() and montecarlo() is pandas' linear quantile, NaN left
    out: the same order statistics and the same interpolation (a few ulp apart at most)."""
    rng = np.random.default_rng(7)
    df = pd.DataFrame(rng.normal(size=(57, 3)), columns=["t_end", "V_end", "cone_deg_max"])
    df.loc[[3, 9, 20], "V_end"] = np.nan
    df["cone_deg_max"] = np.nan  # a column with no value is NaN
    got = ensemble.percentiles(df)
    want = df.quantile([0.05, 0.5, 0.95]).rename(index=lambda v: f"p{round(v * 100)}")
    assert list(got.index) == ["p5", "p50", "p95"] and list(got.columns) == list(df.columns)
    # 4 eps relative: a weighted sum of two order statistics, weights from q * (n - 1)
    np.testing.assert_allclose(got.to_numpy(), want.to_numpy(), rtol=4 * np.finfo(float).eps, atol=0)
    assert got["cone_deg_max"].isna().all()


# --------------------------------------------------------------------------- two-body presets
def test_two_body_fast_equals_reference_and_carries_the_joint():
    """A 9-DoF ensemble: compiled = solve_ivp run for run, and a drawn joint_damping
    reaches the kernel (the runs equal run_preset with that damping)."""
    from parachute.integrate.simulate import run_preset, summarize

    vary = ensemble.parse_vary(["joint_damping=uniform(0,3000)"])
    d = ensemble.draw("mars-ringsail-9dof", 3, seed=4, vary=vary, defaults=False)
    fast_runs = ensemble.run(d, "mars-ringsail-9dof", duration=120.0, dt=0.1)
    ref_runs = ensemble.run(d, "mars-ringsail-9dof", duration=120.0, dt=0.1, method="reference")
    cols = ["t_end", "V_end", "cone_deg_max", "omega_deg_s_median", "omega_deg_s_max"]
    # bound: 10x the reference path's global error at rtol 1e-8 (tests/_bounds.py)
    truth = ensemble.run(d, "mars-ringsail-9dof", duration=120.0, dt=0.1, rtol=1e-12, atol=1e-12)
    assert_within_global_error(fast_runs[cols].to_numpy(float), ref_runs[cols].to_numpy(float),
                               truth[cols].to_numpy(float), what="9-DoF summaries")  # fmt: skip
    assert fast_runs["ground"].all()
    base = get_preset("mars-ringsail-9dof").params
    for run_id, dj in d["joint_damping"].items():
        want = summarize(run_preset("mars-ringsail-9dof", params=base.replace(joint_damping=float(dj)), dt=0.1))
        # the same bound, for the one-run API against the ensemble's row
        assert_within_global_error(fast_runs.loc[run_id, "t_end"], want["t_end"], truth.loc[run_id, "t_end"],
                                   what="t_end")  # fmt: skip
    # different dampings give different descents: the column is not ignored
    assert fast_runs["omega_deg_s_median"].nunique() == len(d)


def test_two_body_drawn_start_keeps_the_joint_straight_or_the_payload_hanging():
    from parachute.core import kernel, kernel9
    from parachute.systems.twobody import euler_to_quaternion

    mars = get_preset("mars-ringsail-9dof")
    d = ensemble.draw(mars, 4, seed=9)
    y0s, ps, *_ = ensemble.pack_runs(d, mars, stability=False)
    assert y0s.shape == (4, kernel9.N_STATE9) and ps.shape == (4, 1 + kernel9.N_PARAMS9)
    assert (ps[:, 0] == kernel9.KERNEL_ID).all()  # the model's pack(): its kernel's id, then its vector
    # degrees to radians is one conversion (a few eps: 1e-14); the payload's quaternion is the
    # canopy's, from the same three angles: components <= 1, a few roundings (1e-15 = 4.5 eps)
    for i, (_, row) in enumerate(d.iterrows()):
        assert y0s[i, kernel.I_THETA] == pytest.approx(row["theta_deg"] * np.pi / 180, rel=1e-14)
        want = euler_to_quaternion(*y0s[i, [kernel.I_PHI, kernel.I_THETA, kernel.I_PSI]])
        np.testing.assert_allclose(y0s[i, kernel9.I_E0 :], want, atol=1e-15)  # joint straight
    base9 = get_preset("baseline-9dof")
    d = ensemble.draw(base9, 3, seed=9, vary=ensemble.parse_vary(["theta_deg=normal(20,1)"]), defaults=False)
    y0s, *_ = ensemble.pack_runs(d, base9, stability=False)
    glide = base9.model(base9.params, None, base9.environment(base9.params)).initial_state(base9.initial)
    for i, (_, row) in enumerate(d.iterrows()):
        assert y0s[i, kernel.I_THETA] == pytest.approx(row["theta_deg"] * np.pi / 180, rel=1e-14)
        # the payload hangs however the canopy is drawn: unit-quaternion components (<= 1) of
        # one attitude, a few roundings apart at most (1e-15 is 4.5 eps)
        np.testing.assert_allclose(y0s[i, kernel9.I_E0 :], glide[kernel9.I_E0 :], atol=1e-15)  # hanging


def test_two_body_stability_columns_are_the_rigid_systems():
    mars = get_preset("mars-ringsail-9dof")
    d = ensemble.draw(mars, 3, seed=2)
    *_, stab = ensemble.pack_runs(d, mars)
    for i, (_, row) in enumerate(d.iterrows()):
        rigid = mars.params.rigid().replace(**{k: float(v) for k, v in row.items() if k in mars.params.to_dict()})
        p = rigid.replace(density=rigid.density * float(row["density_scale"]))
        assert stab[i] == (max_real_long(p) < 0, lateral_verdict(eaton_equilibrium(p)))


def test_joint_names_only_on_two_body_presets_and_checked():
    with pytest.raises(ensemble.VaryError, match="two-body .*mars-ringsail is one rigid body"):
        ensemble.draw("mars-ringsail", 2, seed=1, vary=ensemble.parse_vary(["confluence=uniform(30,40)"]))
    with pytest.raises(ensemble.VaryError, match="confluence must be < d"):
        ensemble.draw("mars-ringsail-9dof", 2, seed=1, vary=ensemble.parse_vary(["confluence=uniform(30,60)"]))
    with pytest.raises(ensemble.VaryError, match="joint_damping: .*a draw is not a valid joint_damping"):
        ensemble.draw("mars-ringsail-9dof", 50, seed=1,
                      vary=ensemble.parse_vary(["joint_damping=normal(0,100)"]))  # fmt: skip


def test_two_body_trajectories_have_the_payload():
    from parachute.core import kernel9
    from parachute.systems.twobody import TwoBodyModel

    mars = get_preset("mars-ringsail-9dof")
    d = ensemble.draw(mars, 1, seed=3)
    frames = ensemble.trajectories(d, mars, duration=3.0, dt=0.5)
    y0s, ps, aps, eps, _ = ensemble.pack_runs(d, mars, stability=False)
    t, x, *_ = fast.solve_one(y0s[0], ps[0], aps[0], eps[0], 3.0, 0.5)
    assert x.shape[1] == kernel9.N_STATE9 and len(frames[0]) == len(t)
    # trajectories calls the same compiled solve_one on the same packed inputs in this
    # process: identical, bit for bit
    np.testing.assert_array_equal(frames[0]["h"], x[:, kernel9.kernel.I_H])
    assert isinstance(mars.model(mars.params, None, mars.environment(mars.params)), TwoBodyModel)


def test_cli_montecarlo_two_body(capsys):
    import json

    from parachute.cli.app import main

    rc = main(["montecarlo", "--preset", "mars-ringsail-9dof", "--n", "3", "--seed", "1", "--json",
               "--set", "joint_damping=400", "--vary", "confluence=uniform(30,40)"])  # fmt: skip
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["failed"] == 0 and out["ground_fraction"] == 1.0
    assert out["model"] == "two-body (9-DoF)" and out["stability_of"] == "the same system as one rigid body"


@pytest.mark.parametrize("name", ["mars-ringsail", "baseline", "eaton-comparison", "mars-ringsail-9dof"])
def test_an_ensemble_of_start_values_only(name):
    """Drawing nothing but start values (every run has the nominal parameters) packs one
    row per run (it used to pack one parameter row for all and fail with an IndexError)."""
    vary = ensemble.parse_vary(["phi_deg=normal(3,0.5)"])
    d = ensemble.draw(name, 4, seed=1, vary=vary, defaults=False)
    r = ensemble.run(d, name, duration=5.0, dt=0.5)
    assert len(r) == 4 and (r["failed"] == "").all()
    assert r["omega_deg_s_median"].nunique() == 4  # each run flew its own start


def test_two_body_trajectories_use_each_draws_geometry():
    """The payload columns of a drawn run follow its own confluence, not the preset's."""
    vary = ensemble.parse_vary(["confluence=uniform(28,40)"])
    d = ensemble.draw("mars-ringsail-9dof", 2, seed=5, vary=vary, defaults=False)
    frames = ensemble.trajectories(d, "mars-ringsail-9dof", duration=1.0, dt=0.5)
    for run_id, frame in frames.items():
        first = frame.iloc[0]  # joint straight: the confluence lies l_c below O
        drop = first["h"] - first["confluence_h"]
        reach = np.hypot(np.hypot(first["confluence_north"] - first["north"],
                                  first["confluence_east"] - first["east"]), drop)  # fmt: skip
        # differences of positions up to ~8e3 m for a 28-40 m lever arm: each rounds to eps of
        # the position, 2e-16 x 8e3 / 28 ~ 6e-14 of the reach: 1e-12 bounds it
        assert reach == pytest.approx(d.loc[run_id, "confluence"], rel=1e-12)


def test_a_1e8_damper_flies_in_a_compiled_ensemble():
    """Issue 27: joint_damping 1e8 (RK45's stability bound 3e-5 s a step, more than MAX_STEPS to
    the ground) flies in a compiled ensemble: every draw takes the stiff ROS34PW2 step and lands,
    its joint held within a tenth of a degree of its start (the damper locks it)."""
    from parachute.systems import twobody

    d = ensemble.draw("mars-ringsail-9dof", 4, seed=1)
    d["joint_damping"] = 1e8
    y0s, ps, aps, eps, _ = ensemble.pack_runs(d, "mars-ringsail-9dof")
    assert all(fast.stiff_step(y0, p, ep) for y0, p, ep in zip(y0s, ps, eps))
    runs = ensemble.run(d, "mars-ringsail-9dof")
    assert (runs["failed"] == "").all() and runs["ground"].all()
    frame = ensemble.trajectories(d, "mars-ringsail-9dof", [0])[0]
    assert frame["joint_deg"].max() - frame["joint_deg"].iloc[0] < 0.1


def test_a_failed_trajectory_is_an_error_not_a_short_frame(monkeypatch):
    """Issue 32: trajectories() used to drop the status, so a failed run came back short."""
    draws = ensemble.draw("baseline", 2, seed=3)
    real = fast.solve_one

    def failing(*args, **kwargs):
        t, x, steps, reason, _ = real(*args, **kwargs)
        k = max(2, len(t) // 3)  # what the integrator returns when it gives up part way
        return t[:k], x[:k], steps, reason, fast.STATUS_STEP_COLLAPSE

    monkeypatch.setattr(fast, "solve_one", failing)
    with pytest.raises(ensemble.DrawError, match="compiled integration failed") as info:
        ensemble.trajectories(draws, "baseline", duration=2.0, dt=0.5)
    assert info.value.run == int(draws.index[0])
