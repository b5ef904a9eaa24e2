"""Ensembles: the vectorized set-up equals the one-at-a-time one; failures name their draw."""

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("numba")

from parachute import ensemble, fast  # noqa: E402
from parachute.dynamics import IDX, Model  # noqa: E402
from parachute.presets import get_preset  # noqa: E402
from parachute.simulate import initial_state  # noqa: E402
from parachute.stability import lateral_verdict, max_real_long  # noqa: E402
from parachute.equilibrium import eaton_equilibrium  # noqa: E402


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
        p, ap, ep = fast.pack(m)
        x0 = initial_state(pr, params)
        for s in ("u", "v", "w", "p", "q", "r", "phi_deg", "theta_deg", "psi_deg", "h"):
            if s in row:
                x0[IDX[s.removesuffix("_deg")]] = float(row[s]) * (np.pi / 180 if s.endswith("_deg") else 1)
        np.testing.assert_allclose(ps[i], p, rtol=1e-14)
        np.testing.assert_allclose(aps[i, : len(ap)], ap, rtol=1e-14)
        np.testing.assert_allclose(eps[i], ep, rtol=1e-14)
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
    monkeypatch.setattr(ensemble, "RESERVOIR", 5)
    frames, picked = [], []
    real = ensemble.percentiles

    def spy(df, q=(5, 50, 95)):
        picked.append(df.copy())
        return real(df, q)

    monkeypatch.setattr(ensemble, "percentiles", spy)
    s = ensemble.montecarlo("mars-ringsail", 14, seed=2, batch=3, duration=2.0, dt=0.5,
                            on_batch=frames.append)  # fmt: skip
    assert s.n == 14 and s.sample_size == 5
    runs = pd.concat(frames)[list(picked[-1].columns)].round(12)
    rows = {tuple(r) for r in runs.itertuples(index=False)}
    sample = [tuple(r) for r in picked[-1].round(12).itertuples(index=False)]
    assert len(set(sample)) == 5 and all(r in rows for r in sample)
