"""The compiled path: step for step against solve_ivp, summaries against the reference."""

import json

import numpy as np
import pytest

pytest.importorskip("numba")

from parachute.studies import ensemble
from parachute.integrate import fast
from parachute.integrate.fast import _kernels, _rk45, _ros34pw2  # noqa: E402
from parachute.core import kernel  # noqa: E402
from parachute.cli.app import main  # noqa: E402
from parachute.model.dynamics import Model  # noqa: E402
from parachute.systems.presets import get_preset  # noqa: E402
from parachute.integrate.simulate import initial_state, simulate  # noqa: E402

from _bounds import assert_within_global_error, eval_tol  # noqa: E402


def _vectors(name="mars-ringsail"):
    pr = get_preset(name)
    p = pr.params
    env = pr.environment(p)
    m = Model(p, None, env)
    return (pr, m, initial_state(pr), *fast.pack(m))


@pytest.mark.parametrize("name", ["mars-ringsail", "baseline"])
def test_step_for_step_against_solve_ivp_rk45(name):
    """The compiled integrator is scipy's RK45: the same accepted steps, one for one.

    At ``rtol = 1e-4`` the error norm is a difference of stages ~1e-4 times their size, so
    rounding (FMA, reassociation) perturbs it by at most ~1e3 eps / rtol ~ 2e-9 relative,
    the next step by a fifth of that (the controller's exponent -1/5), and 100 steps by at
    most ~5e-8 (400 steps: 2e-7).  An accept/reject decision flips only if the norm lies within that margin of
    1, which the assertion on the count would show.  So the step times agree within 1e-6
    relative, 20x the bound, and the count is equal.  (At rtol 1e-8 the same argument allows
    1e-6 per step: step-for-step identity is no longer a property of the method there.)
    """
    pr, m, x0, p, ap, ep = _vectors(name)
    if name == "baseline":
        x0[7] += 0.1
    # the first 20-400 accepted steps of each preset's start
    duration = {"mars-ringsail": 40.0, "baseline": 5.0}[name]
    t, x, steps, reason, status = fast.solve_one(x0, p, ap, ep, duration, 0.05, 1e-4, 1e-4, ground=False)
    ref = simulate(m, x0, duration, 0.05, rtol=1e-4, atol=1e-4, method="RK45", ground=False)
    assert status == 0
    assert 20 <= len(steps) <= 400
    assert len(steps) == len(ref.solution.t) - 1
    # bound (docstring): rounding moves 400 steps by at most 2e-7 relative; 1e-6 is 5x that
    np.testing.assert_allclose(steps, ref.solution.t[1:], rtol=1e-6)
    np.testing.assert_array_equal(t, ref.t)  # the output grid is arithmetic, no rounding path


@pytest.mark.parametrize("name,duration", [("mars-ringsail", 400.0), ("baseline", 30.0)])
def test_long_run_against_solve_ivp_rk45(name, duration):
    """What a user sees: states at the output times agree within the global error.

    Bound: ``_bounds.assert_within_global_error`` (10x the reference path's own global
    error at rtol 1e-8, measured against rtol 1e-12).  The accepted step times are not
    compared (rounding moves them); their count is the integral of dt/h, which a
    rounding-level perturbation of h changes by far less than 1 % (asserted).
    """
    pr, m, x0, p, ap, ep = _vectors(name)
    if name == "baseline":
        x0[7] += 0.1
    ground = name != "baseline"
    t, x, steps, reason, status = fast.solve_one(x0, p, ap, ep, duration, 0.05, 1e-8, 1e-8, ground=ground)
    ref = simulate(m, x0, duration, 0.05, rtol=1e-8, atol=1e-8, method="RK45", ground=ground)
    t12, x12, *_ = fast.solve_one(x0, p, ap, ep, duration, 0.05, 1e-12, 1e-12, ground=ground)
    assert status == 0
    assert abs(len(steps) - (len(ref.solution.t) - 1)) <= 0.01 * len(steps)
    n = min(len(t), len(ref.t), len(t12))  # a ground event may end one output sample apart
    assert max(len(t), len(ref.t), len(t12)) - n <= 1
    np.testing.assert_array_equal(t[: n - 1], ref.t[: n - 1])
    assert_within_global_error(x[: n - 1], ref.x[: n - 1], x12[: n - 1], what=name)


def test_one_step_is_scipys_step():
    """One Dormand-Prince step from the same state and step size gives the same state.

    One step is a fixed sum of 7 stages: no controller, so the bound is that of one
    evaluation chain, ``_bounds.eval_tol`` with the mass matrix's condition number.
    """
    from scipy.integrate import RK45

    from parachute.model.inertia import mass_matrix

    pr, m, x0, p, ap, ep = _vectors()
    solver = RK45(m.rhs, 0.0, x0, 1.0, rtol=1e-6, atol=1e-6)
    solver.step()
    t1, y1 = solver.t, solver.y.copy()
    t, x, steps, reason, status = fast.solve_one(x0, p, ap, ep, t1, t1, 1e-6, 1e-6, ground=False)
    # the first step comes from scipy's initial-step rule (norms of one evaluation):
    # rounding moves it by ~1e3 eps relative; 1e-9 leaves a factor 1e3
    assert status == 0 and len(steps) == 1 and steps[0] == pytest.approx(t1, rel=1e-9)
    cond = np.linalg.cond(mass_matrix(pr.params))
    np.testing.assert_allclose(x[-1], y1, rtol=0, atol=eval_tol(y1, cond))


def test_compiled_rhs_is_the_kernel():
    """Same numbers from the compiled kernel and the Python kernel (one source).

    Bound: one evaluation including the 6x6 mass-matrix solve (``_bounds.eval_tol``).
    """
    from parachute.model.inertia import mass_matrix

    pr, m, x0, p, ap, ep = _vectors()
    ref = m.rhs(0.0, x0)
    tol = eval_tol(ref, np.linalg.cond(mass_matrix(pr.params)))
    # the built-in kernel inlined (None), and the same kernel through the registry's function pointer
    for rhs in (None, fast.compiled_rhs(p[0])):
        out = np.empty(12)
        _kernels.fun(rhs, x0, p, ap, ep, out)
        np.testing.assert_allclose(out, ref, rtol=0, atol=tol)


def test_ensemble_agrees_with_reference_path():
    pr = get_preset("mars-ringsail")
    d = ensemble.draw(pr, 6, seed=3)
    a = ensemble.run(d, pr, method="fast")
    b = ensemble.run(d, pr, method="reference")
    # bound: 10x the reference path's global error at rtol 1e-8 (tests/_bounds.py); the
    # summaries are functions of the states at the output times and of the ground event
    truth = ensemble.run(d, pr, method="fast", rtol=1e-12, atol=1e-12)
    for col in ensemble.SUMMARY_COLUMNS[:9]:
        assert_within_global_error(a[col].astype(float), b[col].astype(float), truth[col].astype(float), what=col)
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
    from parachute.model.aero import NoAero
    from parachute.model.environment import EarthStandardAtmosphere, ConstantGravity, Environment

    p = get_preset("baseline").params
    with pytest.raises(ValueError, match="no form of the aerodynamics NoAero"):
        fast.pack(Model(p, NoAero()))
    with pytest.raises(ValueError, match="no form of the atmosphere EarthStandardAtmosphere"):
        fast.pack(Model(p, None, Environment(EarthStandardAtmosphere(), ConstantGravity(9.8))))


def test_compiled_table_is_the_pchip_table():
    """A tabulated model flies on the compiled path: the same C_N, C_T as scipy's PCHIP."""
    from parachute.systems.presets import eaton_standin_aero
    from parachute.core.kernel import table_aero

    aero = eaton_standin_aero()
    ap = aero.packed()
    alphas = np.linspace(-0.1, 1.7, 97)  # inside the table and past both ends
    ref = np.array([aero.coefficients(a) for a in alphas])
    py = np.array([table_aero(a, ap) for a in alphas])
    jit = np.array([_kernels.aero_k(a, ap) for a in alphas])
    # bound: one evaluation of the same cubic on each path (tests/_bounds.py eval_tol)
    np.testing.assert_allclose(py, ref, rtol=0, atol=eval_tol(ref))
    np.testing.assert_allclose(jit, ref, rtol=0, atol=eval_tol(ref))


def test_eaton_comparison_compiled_matches_reference():
    """The Table 3 preset (tabulated stand-in aero) on both paths."""
    pr = get_preset("eaton-comparison")
    m = Model(pr.params, pr.aero(pr.params), pr.environment(pr.params))
    x0 = initial_state(pr)
    p, ap, ep = fast.pack(m)
    t, x, steps, reason, status = fast.solve_one(x0, p, ap, ep, 20.0, 0.05, 1e-8, 1e-8, ground=False)
    ref = simulate(m, x0, 20.0, 0.05, rtol=1e-8, atol=1e-8, method="RK45", ground=False)
    _, x12, *_ = fast.solve_one(x0, p, ap, ep, 20.0, 0.05, 1e-12, 1e-12, ground=False)
    assert status == fast.STATUS_OK
    # the step count may differ by rounding (see test_long_run_against_solve_ivp_rk45)
    assert abs(len(steps) - (len(ref.solution.t) - 1)) <= 0.01 * len(steps)
    assert_within_global_error(x, ref.x, x12, what="eaton-comparison")


def test_tableau_is_scipys():
    """The copied Dormand-Prince tables equal those of scipy's public RK45 class."""
    from scipy.integrate import RK45

    for ours, theirs in ((_rk45.A, RK45.A), (_rk45.B, RK45.B), (_rk45.C, RK45.C),
                         (_rk45.E, RK45.E), (_rk45.P, RK45.P)):  # fmt: skip
        np.testing.assert_array_equal(ours, theirs)
    assert _rk45.ERROR_ESTIMATOR_ORDER == RK45.error_estimator_order


def test_dense_trajectories_match_summaries():
    pr = get_preset("mars-ringsail")
    d = ensemble.draw(pr, 3, seed=11)
    s = ensemble.run(d, pr)
    truth = ensemble.run(d, pr, rtol=1e-12, atol=1e-12)
    frames = ensemble.trajectories(d, pr, runs=[0, 2])
    assert set(frames) == {0, 2}
    for i, f in frames.items():
        # one draw flown by solve_one (dense samples, summarized in pandas) and by solve_many
        # (summarized in numba): two compiled functions, which fastmath contracts and
        # reassociates each its own way (under PARACHUTE_NUMBA_FASTMATH=1 the Ω medians came
        # 9e-12, 4e4 eps, apart), so not one set of samples and no few-eps bound; what holds
        # is 10x the global error at the ensemble's rtol 1e-8 (tests/_bounds.py)
        for got, col in ((f["t"].iloc[-1], "t_end"), (f["cone_deg"].max(), "cone_deg_max"),
                         (f["omega_deg_s"].median(), "omega_deg_s_median")):  # fmt: skip
            assert_within_global_error(got, s.loc[i, col], truth.loc[i, col], what=col, rtol=1e-8)


@pytest.mark.slow
def test_warm_fills_the_cache(tmp_path):
    """fast.warm() (run by make venv) leaves nothing to compile in a fresh process."""
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    code = "from parachute.integrate import fast; a = fast.cache_ready(); fast.warm(); print(a, fast.cache_ready())"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "True"]
    again = subprocess.run([sys.executable, "-c", "from parachute.integrate import fast; print(fast.cache_ready())"],
                           env=env, capture_output=True, text=True, check=True)  # fmt: skip
    assert again.stdout.strip() == "True"


# ------------------------------------------------------------------ the kernel registry
_TOY_ID = 41  # far from the built-in ids (0, 1) and from any other test's


def _toy_rhs(x, p, rho, g, cn, ct, out):
    """A third kernel: the 6-DoF kernel (``p[:11]``) plus a point-mass drag ``p[11]`` [kg/m] along w."""
    kernel.rhs(x, p, rho, g, cn, ct, out)
    out[kernel.I_W] -= p[11] * x[kernel.I_W] * abs(x[kernel.I_W]) / p[0]


def _register_toy():
    """A third model, registered once: its parameter class, its model class and its kernel."""
    import dataclasses
    import types

    from parachute.model.params import Parachute
    from parachute.systems.registry import MODELS, ModelEntry, register
    from parachute.systems.rigid import RigidModel

    if "toy" in MODELS:
        return MODELS["toy"]

    @dataclasses.dataclass(frozen=True)
    class ToyParachute(Parachute):
        pass

    class ToyModel(RigidModel):
        kernel_id = _TOY_ID

    return register(ModelEntry("toy", ToyParachute, ToyModel, types.SimpleNamespace(KERNEL_ID=_TOY_ID, rhs=_toy_rhs)))


def _toy_vectors(drag):
    pr, m, x0, p, ap, ep = _vectors()
    _register_toy()
    return pr, m, x0, np.concatenate([[_TOY_ID], p[1:], [drag]]), ap, ep


def test_a_registered_kernel_flies_without_an_edit_of_fast():
    """A third kernel reaches solve_one and solve_many by its model's one registration.

    With no drag it is the 6-DoF kernel through a function pointer, so its run agrees with the
    built-in kernel's within the global-error bound (``_bounds``: rounding may move the steps,
    fastmath may contract differently across the call); with drag it is slower to the ground
    by the drag's work, and its one evaluation is the Python kernel's within ``eval_tol``.
    """
    from parachute.model.inertia import mass_matrix

    pr, m, x0, p, ap, ep = _toy_vectors(0.0)
    _, x, _, _, status = fast.solve_one(x0, p, ap, ep, 400.0, 0.05)
    _, x6, _, _, _ = fast.solve_one(x0, np.concatenate([[0.0], p[1:12]]), ap, ep, 400.0, 0.05)
    _, x12, *_ = fast.solve_one(x0, np.concatenate([[0.0], p[1:12]]), ap, ep, 400.0, 0.05, 1e-12, 1e-12)
    assert status == fast.STATUS_OK and len(x) == len(x6)
    # two integrations of one ODE through two call paths: 10x the global error (_bounds)
    assert_within_global_error(x, x6, x12, what="toy kernel, no drag")
    p_drag = p.copy()
    p_drag[-1] = 5.0
    out = np.empty(12)
    _kernels.fun(fast.compiled_rhs(_TOY_ID), x0, p_drag, ap, ep, out)
    py = np.empty(12)
    h = x0[kernel.I_H]
    cn, ct = kernel.aero_coefficients(kernel.total_alpha(x0[0], x0[1], x0[2]), ap)
    _toy_rhs(x0, p_drag[1:], kernel.density(ep, h), kernel.gravity(ep, h), cn, ct, py)
    # one evaluation, compiled vs Python, through the mass matrix's solve: eval_tol with its cond
    np.testing.assert_allclose(out, py, rtol=0, atol=eval_tol(py, np.linalg.cond(mass_matrix(pr.params))))
    rows = fast.solve_many(np.tile(x0, (2, 1)), np.vstack([p, p_drag]), np.tile(ap, (2, 1)), np.tile(ep, (2, 1)), 400.0, 0.05)
    t_end = fast.SUMMARY_FIELDS.index("t_end")
    assert (rows[:, fast.SUMMARY_FIELDS.index("status")] == fast.STATUS_OK).all()
    assert rows[1, t_end] > rows[0, t_end]  # the drag slows the descent


def test_the_stiff_step_belongs_to_the_model_that_declares_it():
    """The stiff part comes from the registration: the one model declaring STIFF_DAMPER, kernel9's."""
    from parachute.core import kernel9
    from parachute.systems.contract import Capability
    from parachute.systems.registry import MODELS

    assert fast.stiff_kernel_id() == kernel9.KERNEL_ID
    assert [n for n, e in MODELS.items() if e.capabilities & Capability.STIFF_DAMPER] == ["two-body"]
    part = MODELS["two-body"].stiff
    assert part.coupling is kernel9.damper_coupling and _kernels.stiff_coupling is kernel9.damper_coupling
    # what the integrator reads: D's index in p[1:], and the generalized speeds v, omega1, omega2
    np.testing.assert_array_equal(_kernels.stiff_part(float(kernel9.KERNEL_ID)), [kernel9.I_JOINT_DAMPING])
    np.testing.assert_array_equal(_kernels.STIFF_SPEEDS, part.speeds)
    assert part.speeds == (0, 1, 2, 3, 4, 5, kernel9.I_P2, kernel9.I_Q2, kernel9.I_R2)
    assert MODELS["rigid"].stiff is None and _kernels.stiff_part(float(kernel.KERNEL_ID)).size == 0


def test_a_stiff_part_is_registered_with_its_capability_and_checked():
    """STIFF_DAMPER and a StiffPart come together; a malformed StiffPart is refused by field."""
    import dataclasses

    from parachute.core import kernel9
    from parachute.systems.registry import ModelEntry, StiffPart, register
    from parachute.systems.twobody import TwoBodyModel, TwoBodyParachute

    @dataclasses.dataclass(frozen=True)
    class Other(TwoBodyParachute):
        pass

    with pytest.raises(ValueError, match="a model declaring STIFF_DAMPER registers its kernel's StiffPart"):
        register(ModelEntry("stiff-without-part", Other, TwoBodyModel, kernel9))
    with pytest.raises(ValueError, match="StiffPart.speeds must be distinct state indices"):
        StiffPart(kernel9.damper_coupling, kernel9.I_JOINT_DAMPING, (0, 1, 1))
    with pytest.raises(ValueError, match="StiffPart.damping must be an index >= 0"):
        StiffPart(kernel9.damper_coupling, -1, (0, 1, 2))
    with pytest.raises(TypeError, match="StiffPart.coupling must be a function"):
        StiffPart(None, 0, (0, 1, 2))


def test_the_stiff_step_is_the_stiff_part_the_integrator_receives():
    """The compiled loop takes ROS34PW2 from the stiff-part vector it is given, not from the
    kernel id: the same two-body row at a 1e8 damper with the registration's vector is
    ``method="ROS34PW2"`` bit for bit, and with an empty one it is ``method="RK45"``."""
    from parachute.core import kernel9
    from parachute.integrate.fast import _driver, _options

    d = ensemble.draw("mars-ringsail-9dof", 1, seed=3)
    y0s, ps, aps, eps, _ = ensemble.pack_runs(d, "mars-ringsail-9dof", stability=False)
    p = ps[0].copy()
    p[1 + kernel9.I_JOINT_DAMPING] = 1e8
    args = (y0s[0], p, np.ascontiguousarray(aps[0]), np.ascontiguousarray(eps[0]))

    def fly(sp, method):
        samples, steps = np.empty((int(5.0 / 0.05) + 3, y0s.shape[1])), np.empty(5000)
        ns, nst, *_ = _driver.integrate(None, *args, sp, 5.0, 0.05, 1e-8, 1e-8, True, samples, steps,
                                        _options.control_vector(fast.MAX_STEPS, method))  # fmt: skip
        return samples[:ns], steps[: min(nst, steps.size)], nst

    registered = _kernels.stiff_part(float(kernel9.KERNEL_ID))
    for method in ("auto", "ROS34PW2"):
        x, steps, _ = fly(registered, method)
        _, x_ref, steps_ref, _, _ = fast.solve_one(*args, 5.0, 0.05, method="ROS34PW2")
        np.testing.assert_array_equal(x, x_ref)
        np.testing.assert_array_equal(steps, steps_ref)
    x, steps, n_rk = fly(np.zeros(0, dtype=np.int64), "ROS34PW2")
    _, x_ref, steps_ref, _, _ = fast.solve_one(*args, 5.0, 0.05, method="RK45", max_steps=5000)
    np.testing.assert_array_equal(x, x_ref)
    np.testing.assert_array_equal(steps, steps_ref)
    assert n_rk > 10 * fly(registered, "ROS34PW2")[2]  # RK45 crawls at the damper's rate


def test_the_compiled_path_is_split_into_small_parts():
    """Issue 32: no part of the compiled path over 600 lines, no function over 80 lines of code
    (its docstring aside) but the step functions."""
    import ast
    import pathlib

    parts = sorted(pathlib.Path(fast.__file__).parent.glob("*.py"))
    assert {p.stem for p in parts} >= {"__init__", "_rk45", "_ros34pw2", "_controller", "_dense", "_driver"}
    long = []
    for path in parts:
        text = path.read_text(encoding="utf-8")
        assert len(text.splitlines()) <= 600, f"{path.name}: {len(text.splitlines())} lines"
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef) and node.name not in ("rk45_step", "ros34pw2_step"):
                doc = node.body[0] if isinstance(node.body[0], ast.Expr) and isinstance(node.body[0].value, ast.Constant) else None
                lines = node.end_lineno - node.lineno + 1 - (doc.end_lineno - doc.lineno + 1 if doc else 0)
                if lines > 80:
                    long.append(f"{path.name}:{node.name} {lines}")
    assert not long, long
    assert "ROS34PW2 (Rang & Angermann 2005" in fast.__doc__ and "RK45" in fast.__doc__ and "Dormand" in fast.__doc__


def test_unknown_and_mixed_kernel_ids_are_refused():
    pr, m, x0, p, ap, ep = _vectors()
    with pytest.raises(ValueError, match=r"no compiled kernel has id 99: no registered model has kernel id 99"):
        fast.solve_one(x0, np.concatenate([[99.0], p[1:]]), ap, ep, 1.0, 0.5)
    with pytest.raises(ValueError, match=r"no compiled kernel has id 0\.5: "):
        fast.compiled_rhs(0.5)
    ps = np.vstack([p, np.concatenate([[1.0], p[1:]])])
    with pytest.raises(ValueError, match=r"the packed rows mix kernels \[0\.0, 1\.0\]"):
        fast.solve_many(np.tile(x0, (2, 1)), ps, np.tile(ap, (2, 1)), np.tile(ep, (2, 1)), 1.0, 0.5)


def test_no_exec_in_the_compiled_path():
    """The kernels are compiled as they are (numba's register_jitable), not executed again."""
    import ast
    import inspect

    from parachute.core import kernel9

    tree = ast.parse(inspect.getsource(fast))
    calls = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
    assert not {"exec", "eval", "compile"} & calls
    assert "parachute._kernel_jit" not in __import__("sys").modules
    # the reference path's functions are the plain Python functions
    assert inspect.isfunction(kernel.rhs) and inspect.isfunction(kernel9.rhs)


@pytest.mark.slow
def test_two_body_compiled_against_radau():
    """The two-body Mars preset at a 5 % damper, compiled, against solve_ivp's Radau (issue 27).

    What a user reads of a run: time to ground, speed at the end, median Ω and the median
    joint angle.  The two methods differ in their own global errors, so the bound is 10x the
    larger of the two, each measured against a compiled run at rtol 1e-12 (``_bounds``:
    ``global_error``, ``GLOBAL_FACTOR``), never below the local tolerance.
    """
    from _bounds import GLOBAL_FACTOR, global_error

    from parachute.systems import twobody
    from parachute.systems.presets import get_preset
    from parachute.integrate.simulate import initial_state, simulate

    pr = get_preset("mars-ringsail-9dof")
    params = pr.params.replace(joint_damping=0.05 * twobody.critical_damping(pr.params))
    m = twobody.TwoBodyModel(params, None, pr.environment(params))
    x0 = initial_state(pr, params)
    packed = m.pack()

    def compiled(rtol):
        # the run at the tolerance under test (1e-10) or the truth (1e-12)
        t, x, _, reason, status = fast.solve_one(x0, *packed, 400.0, 0.05, rtol, rtol)
        assert status == fast.STATUS_OK and reason == fast.REASON_GROUND
        om = np.degrees(np.linalg.norm(x[:, 3:6], axis=1))
        return np.array([t[-1], np.linalg.norm(x[-1, :3]), np.median(om), np.median(np.degrees(twobody.joint_angles(x)))])

    # the reference path at the same tolerance (the bound: the docstring, below)
    ref = simulate(m, x0, 400.0, 0.05, rtol=1e-10, atol=1e-10, method="Radau")
    row = twobody.TwoBodyModel.summary(ref)
    radau = np.array([row["t_end"], row["V_end"], row["omega_deg_s_median"], row["joint_deg_median"]])
    fast10, truth = compiled(1e-10), compiled(1e-12)
    floor = 1e-10 * np.maximum(np.abs(truth), 1.0)
    tol = GLOBAL_FACTOR * np.maximum(np.maximum(global_error(fast10[None], truth[None]),
                                                global_error(radau[None], truth[None])), floor)  # fmt: skip
    assert (np.abs(fast10 - radau) <= tol).all(), (fast10, radau, tol)


# --------------------------------------------------------------------------- the stiff step
def _ros34pw2_orders(t_of):
    """Observed orders of the compiled path's ROS34PW2 tableau (solution, embedded) on a smooth
    nonlinear problem, with the W-matrix T = t_of(y): halving h four times from 0.1."""
    def f(y):
        return np.array([y[0] * (1 - y[1]) + 0.3 * np.sin(y[2]), y[1] * (y[0] - 1) - 0.2 * y[2],
                         np.cos(y[0]) - y[2] * y[1]])  # fmt: skip

    def step(y, h, tm):
        k = np.zeros((4, 3))
        w = np.eye(3) - h * _ros34pw2.W_GAMMA * tm
        for i in range(4):
            rhs = h * f(y + k[:i].T @ _ros34pw2.WA[i, :i]) + h * tm @ (k[:i].T @ _ros34pw2.WC[i, :i])
            k[i] = np.linalg.solve(w, rhs)
        return y + k.T @ _ros34pw2.WB, y + k.T @ (_ros34pw2.WB - _ros34pw2.WE)

    def run(h, which):
        y = np.array([1.2, 0.7, 0.1])
        for _ in range(round(2.0 / h)):
            y = step(y, h, t_of(y))[which]
        return y

    truth = [run(0.1 / 64, w) for w in (0, 1)]
    errs = np.array([[np.abs(run(0.1 / 2**j, w) - truth[w]).max() for w in (0, 1)] for j in range(4)])
    return np.log2(errs[:-1] / errs[1:])


@pytest.mark.parametrize("which", ["exact", "zero", "random"])
def test_ros34pw2_is_a_w_method_of_order_3(which):
    """The tableau is ROS34PW2's: order 3 and an embedded order 2 whatever matrix stands in
    for the Jacobian (that is what lets the two-body step use the damper's share alone).
    An observed order within 0.3 of the theory: a wrong coefficient drops it by one or more."""
    rng = np.random.default_rng(0)
    r = rng.normal(size=(3, 3))

    def jac(y, e=1e-6):
        return np.array([[(y[0] + e) * (1 - y[1]) - y[0] * (1 - y[1]), -y[0], 0.3 * np.cos(y[2])],
                         [y[1], y[0] - 1, -0.2], [-np.sin(y[0]), -y[2], -y[1]]])  # fmt: skip

    t_of = {"exact": lambda y: jac(y), "zero": lambda y: np.zeros((3, 3)), "random": lambda y: r}[which]
    orders = _ros34pw2_orders(t_of)
    assert np.all(np.abs(orders[1:, 0] - 3.0) < 0.3), orders
    assert np.all(np.abs(orders[1:, 1] - 2.0) < 0.3), orders
    # stiffly accurate: the last stage's state is the solution (b = the last row of a + c, b_4 = gamma)
    # the published coefficients carry 17 digits: the identity holds to their last one (2 eps)
    np.testing.assert_allclose(_ros34pw2.WB[:3], _ros34pw2.WA[3] + _ros34pw2.WC[3], rtol=2 * np.finfo(float).eps, atol=0)
    assert _ros34pw2.WB[3] == _ros34pw2.W_GAMMA


def _two_body_row(**changes):
    from parachute.systems.presets import get_preset
    from parachute.integrate.simulate import preset_model

    pr = get_preset("mars-ringsail-9dof")
    params = pr.params.replace(**changes)
    m = preset_model(pr, params)
    return m.initial_state(pr.initial), *m.pack()


def test_stiff_step_is_chosen_by_the_dampers_time_scale():
    """``auto`` takes ROS34PW2 exactly when RK45's stability bound for the damper's fastest
    mode, 3.3 / (D_j tr C), falls below STIFF_STEP_BELOW; never for a rigid run."""
    from parachute.core import kernel9

    x0, p, ap, ep = _two_body_row(joint_damping=1.0)
    g, q, c = np.zeros((3, 9)), np.zeros((9, 3)), np.zeros((3, 3))
    kernel9.damper_coupling(x0, p[1:], kernel.density(ep, x0[kernel.I_H]), g, q, c)
    per_damping = np.trace(c)  # the mode rates per unit D_j [1/(kg m^2)]
    switch = 3.3 / (fast.STIFF_STEP_BELOW * per_damping)  # the damping where auto switches
    for d, stiff in ((0.5 * switch, False), (2.0 * switch, True)):
        x0, p, ap, ep = _two_body_row(joint_damping=d)
        assert fast.stiff_step(x0, p, ep) is stiff
        assert fast.stiff_step(x0, p, ep, "RK45") is False and fast.stiff_step(x0, p, ep, "ROS34PW2") is True
    _, _, y0, p6, ap6, ep6 = _vectors()
    assert not fast.stiff_step(y0, p6, ep6, "ROS34PW2")  # the rigid kernel has no joint to treat
    with pytest.raises(ValueError, match="method must be one of auto, RK45, ROS34PW2"):
        fast.solve_one(y0, p6, ap6, ep6, 1.0, 0.5, method="BDF")


def test_stiff_step_converges_to_rk45s_truth_where_both_fly():
    """At a 5 % damper both steps fly.  ROS34PW2 converges to the truth (an RK45 run at rtol
    1e-12): 100x tighter tolerance gives at least a 10x smaller error (an order-3 method
    controlled by an order-2 estimate: about 100x expected; a wrong coefficient drops the
    order and the estimate with it), and at rtol 1e-10 its error stays within the sum of the
    local allowances, steps x rtol x scale (a stable descent does not amplify them over 20 s)."""
    from parachute.systems import twobody

    from parachute.systems.presets import get_preset

    cd = twobody.critical_damping(get_preset("mars-ringsail-9dof").params)
    x0, p, ap, ep = _two_body_row(joint_damping=0.05 * cd)
    truth = fast.solve_one(x0, p, ap, ep, 20.0, 0.05, rtol=1e-12, atol=1e-12, method="RK45")[1]
    scale = np.maximum(np.abs(truth).max(axis=0), 1.0)
    err, steps = {}, {}
    for rtol in (1e-8, 1e-10):
        _, x, st, _, status = fast.solve_one(x0, p, ap, ep, 20.0, 0.05, rtol, rtol, method="ROS34PW2")
        assert status == fast.STATUS_OK and x.shape == truth.shape
        err[rtol], steps[rtol] = np.abs(x - truth).max(axis=0), len(st)
    above = err[1e-8] > 1e3 * 1e-12 * scale  # columns whose error stands clear of the truth's own
    assert above.sum() >= 10, err[1e-8] / scale
    assert (err[1e-10][above] <= 0.1 * err[1e-8][above]).all(), err[1e-10][above] / err[1e-8][above]
    assert (err[1e-10] <= steps[1e-10] * 1e-10 * scale).all(), err[1e-10] / (steps[1e-10] * 1e-10 * scale)


@pytest.mark.slow
def test_a_1e8_damper_flies_compiled_against_radau():
    """joint_damping 1e8 on the Mars two-body preset: RK45 would need more than MAX_STEPS (its
    stability bound for the damper is 3e-5 s a step), ``auto`` takes ROS34PW2 and lands.  What a
    user reads (time to ground, end speed, median Ω, largest joint angle) agrees with solve_ivp's
    Radau at the same rtol 1e-10 within the two runs' summed local allowances, (steps of both)
    x rtol x scale: a median and a maximum move by no more than the samples do."""
    from parachute.systems import twobody
    from parachute.integrate.simulate import simulate, summarize

    x0, p, ap, ep = _two_body_row(joint_damping=1e8)
    assert fast.stiff_step(x0, p, ep)
    t, x, st, reason, status = fast.solve_one(x0, p, ap, ep, 400.0, 0.05, 1e-10, 1e-10)
    assert status == fast.STATUS_OK and reason == fast.REASON_GROUND
    om = np.degrees(np.linalg.norm(x[:, 3:6], axis=1))
    mine = np.array([t[-1], np.linalg.norm(x[-1, :3]), np.median(om), np.degrees(twobody.joint_angles(x)).max()])
    from parachute.systems.presets import get_preset
    from parachute.integrate.simulate import preset_model

    pr = get_preset("mars-ringsail-9dof")
    m = preset_model(pr, pr.params.replace(joint_damping=1e8))
    ref = simulate(m, x0, 400.0, 0.05, rtol=1e-10, atol=1e-10, method="Radau")
    row = summarize(ref)
    radau = np.array([row["t_end"], row["V_end"], row["omega_deg_s_median"],
                      np.degrees(twobody.joint_angles(ref.x)).max()])  # fmt: skip
    allowance = (len(st) + len(ref.solution.t)) * 1e-10 * np.maximum(np.abs(radau), 1.0)
    assert (np.abs(mine - radau) <= allowance).all(), (mine, radau, np.abs(mine - radau) / allowance)
