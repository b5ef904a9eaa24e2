"""The compiled path: step for step against solve_ivp, summaries against the reference."""

import json

import numpy as np
import pytest

pytest.importorskip("numba")

from parachute import ensemble, fast, kernel  # noqa: E402
from parachute.cli import main  # noqa: E402
from parachute.dynamics import Model  # noqa: E402
from parachute.presets import get_preset  # noqa: E402
from parachute.simulate import initial_state, simulate  # noqa: E402


def _vectors(name="mars-ringsail"):
    pr = get_preset(name)
    p = pr.params
    env = pr.environment(p)
    m = Model(p, None, env)
    return pr, m, initial_state(pr), kernel.pack(p), fast.aero_vector(m.aero), fast.env_vector(env)


@pytest.mark.parametrize("name,duration", [("mars-ringsail", 400.0), ("baseline", 30.0)])
def test_step_for_step_against_solve_ivp_rk45(name, duration):
    pr, m, x0, p, ap, ep = _vectors(name)
    if name == "baseline":
        x0[7] += 0.1
    t, x, steps, reason, status = fast.solve_one(x0, p, ap, ep, duration, 0.05, 1e-8, 1e-8, ground=name != "baseline")
    ref = simulate(m, x0, duration, 0.05, rtol=1e-8, atol=1e-8, method="RK45", ground=name != "baseline")
    assert status == 0
    assert len(steps) == len(ref.solution.t) - 1
    # same number of steps at the same times: the error estimate is a difference of
    # stages ~rtol times smaller than them, so rounding (numba may fuse multiply-adds)
    # reaches the step size at ~1e-16/rtol relative and accumulates to ~1e-6 (baseline)
    np.testing.assert_allclose(steps[:5], ref.solution.t[1:6], rtol=1e-8)
    np.testing.assert_allclose(steps, ref.solution.t[1:], rtol=1e-5)
    np.testing.assert_allclose(t, ref.t, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(x, ref.x, rtol=1e-7, atol=1e-7)


def test_compiled_rhs_is_the_kernel():
    """Same numbers from the compiled kernel and the Python kernel (one source)."""
    pr, m, x0, p, ap, ep = _vectors()
    out = np.empty(12)
    fast._fun(x0, p, ap, ep, out)
    np.testing.assert_allclose(out, m.rhs(0.0, x0), rtol=1e-13, atol=1e-12)


def test_ensemble_agrees_with_reference_path():
    pr = get_preset("mars-ringsail")
    d = ensemble.draw(pr, 6, seed=3)
    a = ensemble.run(d, pr, method="fast")
    b = ensemble.run(d, pr, method="reference")
    for col in ensemble.SUMMARY_COLUMNS[:9]:
        np.testing.assert_allclose(a[col].astype(float), b[col].astype(float), rtol=1e-6, atol=1e-9, err_msg=col)
    assert (a.lat_verdict == b.lat_verdict).all()


def test_same_seed_same_bits():
    pr = get_preset("mars-ringsail")
    r1 = ensemble.run(ensemble.draw(pr, 20, seed=7), pr)
    r2 = ensemble.run(ensemble.draw(pr, 20, seed=7), pr)
    assert r1.equals(r2)
    r3 = ensemble.run(ensemble.draw(pr, 20, seed=8), pr)
    assert not r1.equals(r3)


def test_cli_montecarlo(capsys, tmp_path):
    out = tmp_path / "mc.parquet"
    rc = main(["montecarlo", "--preset", "mars-ringsail", "--n", "20", "--seed", "1", "--json", "--out", str(out)])
    o, _ = capsys.readouterr()
    assert rc == 0
    d = json.loads(o)
    assert d["n"] == 20 and d["ground_fraction"] == 1.0
    assert set(d["percentiles"]["omega_deg_s_median"]) == {"p5", "p50", "p95"}
    import pandas as pd

    assert len(pd.read_parquet(out)) == 20


@pytest.mark.parametrize(
    "vary,msg",
    [
        ("foo=uniform(0,1)", "unknown name 'foo'"),
        ("k11=gamma(1,2)", "is not a distribution"),
        ("k11=uniform(0.5,0.2)", "negative width"),
        ("k11=normal(0.4,-0.1)", "negative sigma"),
        ("k11=uniform(-1,0.2)", "k11 must be >= 0"),
        ("mass=normal(0,1)", "is not a valid mass"),
        ("k11=uniform(a,b)", "not a number"),
        ("k11", "expects NAME=uniform"),
    ],
)
def test_bad_vary_exit_2(capsys, vary, msg):
    rc = main(["montecarlo", "--preset", "mars-ringsail", "--n", "5", "--seed", "1", "--vary", vary])
    _, err = capsys.readouterr()
    assert rc == 2 and msg in err and err.count("\n") == 1


def test_bad_n_and_seed(capsys):
    assert main(["montecarlo", "--n", "0", "--seed", "1"]) == 2
    assert main(["montecarlo", "--n", "x", "--seed", "1"]) == 2
    assert main(["montecarlo", "--n", "3", "--seed", "y"]) == 2


@pytest.mark.slow
def test_dask_local_cluster():
    distributed = pytest.importorskip("distributed")
    pr = get_preset("mars-ringsail")
    d = ensemble.draw(pr, 8, seed=5)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        a = ensemble.run(d, pr, scheduler=cl.scheduler_address, chunk=3)
    b = ensemble.run(d, pr)
    assert a.equals(b)


def test_fast_rejects_uncompiled_models():
    from parachute.aero import TabulatedAero
    from parachute.environment import EarthStandardAtmosphere, ConstantGravity, Environment

    with pytest.raises(ValueError, match="polynomial"):
        fast.aero_vector(TabulatedAero([0, 10, 20], [-1, 0, 1], [1, 1, 1]))
    with pytest.raises(ValueError, match="no compiled atmosphere"):
        fast.env_vector(Environment(EarthStandardAtmosphere(), ConstantGravity(9.8)))


def test_dense_trajectories_match_summaries():
    pr = get_preset("mars-ringsail")
    d = ensemble.draw(pr, 3, seed=11)
    s = ensemble.run(d, pr)
    frames = ensemble.trajectories(d, pr, runs=[0, 2])
    assert set(frames) == {0, 2}
    for i, f in frames.items():
        assert f["t"].iloc[-1] == pytest.approx(s.t_ground[i], rel=1e-12)
        assert f["cone_deg"].max() == pytest.approx(s.cone_deg_max[i], rel=1e-12)
        assert f["omega_deg_s"].median() == pytest.approx(s.omega_deg_s_median[i], rel=1e-12)
