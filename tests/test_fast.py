"""The compiled path: step for step against solve_ivp, summaries against the reference."""

import json

import numpy as np
import pytest

pytest.importorskip("numba")

from parachute import ensemble, fast  # noqa: E402
from parachute.cli import main  # noqa: E402
from parachute.dynamics import Model  # noqa: E402
from parachute.presets import get_preset  # noqa: E402
from parachute.simulate import initial_state, simulate  # noqa: E402


def _vectors(name="mars-ringsail"):
    pr = get_preset(name)
    p = pr.params
    env = pr.environment(p)
    m = Model(p, None, env)
    return (pr, m, initial_state(pr), *fast.pack(m))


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
    from parachute.aero import NoAero
    from parachute.environment import EarthStandardAtmosphere, ConstantGravity, Environment

    p = get_preset("baseline").params
    with pytest.raises(ValueError, match="no form of the aerodynamics NoAero"):
        fast.pack(Model(p, NoAero()))
    with pytest.raises(ValueError, match="no form of the atmosphere EarthStandardAtmosphere"):
        fast.pack(Model(p, None, Environment(EarthStandardAtmosphere(), ConstantGravity(9.8))))


def test_compiled_table_is_the_pchip_table():
    """A tabulated model flies on the compiled path: the same C_N, C_T as scipy's PCHIP."""
    from parachute.presets import eaton_standin_aero
    from parachute.kernel import table_aero

    aero = eaton_standin_aero()
    ap = aero.packed()
    alphas = np.linspace(-0.1, 1.7, 97)  # inside the table and past both ends
    ref = np.array([aero.coefficients(a) for a in alphas])
    py = np.array([table_aero(a, ap) for a in alphas])
    jit = np.array([fast._aero_k(a, ap) for a in alphas])
    np.testing.assert_allclose(py, ref, rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(jit, ref, rtol=1e-13, atol=1e-14)


def test_eaton_comparison_compiled_matches_reference():
    """The Table 3 preset (tabulated stand-in aero) on both paths."""
    pr = get_preset("eaton-comparison")
    m = Model(pr.params, pr.aero(pr.params), pr.environment(pr.params))
    x0 = initial_state(pr)
    p, ap, ep = fast.pack(m)
    t, x, steps, reason, status = fast.solve_one(x0, p, ap, ep, 20.0, 0.05, 1e-8, 1e-8, ground=False)
    ref = simulate(m, x0, 20.0, 0.05, rtol=1e-8, atol=1e-8, method="RK45", ground=False)
    assert status == fast.STATUS_OK and len(steps) == len(ref.solution.t) - 1
    np.testing.assert_allclose(x, ref.x, rtol=1e-7, atol=1e-7)


def test_tableau_is_scipys():
    """The copied Dormand-Prince tables equal those of scipy's public RK45 class."""
    from scipy.integrate import RK45

    for ours, theirs in ((fast._A, RK45.A), (fast._B, RK45.B), (fast._C, RK45.C),
                         (fast._E, RK45.E), (fast._P, RK45.P)):  # fmt: skip
        np.testing.assert_array_equal(ours, theirs)
    assert fast._ERROR_ESTIMATOR_ORDER == RK45.error_estimator_order


def test_dense_trajectories_match_summaries():
    pr = get_preset("mars-ringsail")
    d = ensemble.draw(pr, 3, seed=11)
    s = ensemble.run(d, pr)
    frames = ensemble.trajectories(d, pr, runs=[0, 2])
    assert set(frames) == {0, 2}
    for i, f in frames.items():
        assert f["t"].iloc[-1] == pytest.approx(s.t_end[i], rel=1e-12)
        assert f["cone_deg"].max() == pytest.approx(s.cone_deg_max[i], rel=1e-12)
        assert f["omega_deg_s"].median() == pytest.approx(s.omega_deg_s_median[i], rel=1e-12)


@pytest.mark.slow
def test_warm_fills_the_cache(tmp_path):
    """fast.warm() (run by make venv) leaves nothing to compile in a fresh process."""
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    code = "from parachute import fast; a = fast.cache_ready(); fast.warm(); print(a, fast.cache_ready())"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "True"]
    again = subprocess.run([sys.executable, "-c", "from parachute import fast; print(fast.cache_ready())"],
                           env=env, capture_output=True, text=True, check=True)  # fmt: skip
    assert again.stdout.strip() == "True"
