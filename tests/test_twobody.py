"""The 9-DoF two-body model (issue 16): the four checks, the split, the presets, the CLI.

The checks of the issue:

* locked joint = 6-DoF: projected mass matrix to 1e-12, right-hand sides and
  trajectories agree;
* stiff joint: the motion converges to the rigid run like 1/K_j;
* conservation with aerodynamics and gravity off and no damping: energy of bodies,
  fluid and spring, and the linear impulse, to 1e-9;
* free-joint glide: residual about zero, and its linearization predicts the motion.
"""

import json

import numpy as np
import pandas as pd
import pytest
from scipy.linalg import expm

from _bounds import assert_within_global_error, eval_tol
from parachute.core import kernel, kernel9
from parachute.model.dynamics import Model
from parachute.model.environment import Environment
from parachute.model.inertia import mass_matrix
from parachute.analysis.linear import jacobian
from parachute.model.params import to_toml, with_updates
from parachute.systems.registry import load_toml
from parachute.systems.presets import get_preset
from parachute.integrate.simulate import equilibrium_start, run_preset, simulate
from parachute.systems.twobody import (
    TwoBodyModel,
    TwoBodyParachute,
    critical_damping,
    euler_to_quaternion,
    free_joint_equilibrium,
    joint_angles,
    split,
)

MARS9 = get_preset("mars-ringsail-9dof").params
BASE9 = get_preset("baseline-9dof").params


class NoAero:
    """Aerodynamics switched off (zero coefficients, complex-step safe)."""

    def coefficients(self, alpha):
        return 0.0 * alpha, 0.0 * alpha


def _random_state(model, rng, relative=True):
    """A state with random velocities, rates and attitudes (payload turned if ``relative``)."""
    x6 = np.zeros(kernel.N_STATE)
    x6[:3] = rng.normal(0, 20, 3)
    x6[3:6] = rng.normal(0, 0.5, 3)
    x6[6:9] = rng.uniform(-1.0, 1.0, 3)
    x6[kernel.I_H] = 5000.0
    x = model.start(x6)
    if relative:
        q = rng.normal(size=4)
        x[kernel9.I_E0 :] = q / np.linalg.norm(q)
        x[kernel9.I_P2 : kernel9.I_R2 + 1] = rng.normal(0, 0.5, 3)
    return x


# --------------------------------------------------------------------------- the split
@pytest.mark.parametrize("params", [MARS9, BASE9], ids=["mars", "baseline"])
def test_split_reproduces_the_rigid_system(params):
    s = split(params)
    r = params.diameter / 2
    d = s.distance
    # exact identities of the split, each a few operations on the inputs: a few eps, so
    # 1e-14 (45 eps) bounds them; the I_zz sum subtracts terms up to 10x larger (1e-13)
    assert s.canopy_mass + s.payload_mass == pytest.approx(params.mass, rel=1e-14)
    assert s.payload_mass * d == pytest.approx(params.k1, rel=1e-14)
    iyy = s.canopy_inertia + s.payload_inertia + s.payload_mass * d**2
    assert iyy == pytest.approx(params.iyy, rel=1e-14)
    assert s.canopy_inertia + s.payload_inertia == pytest.approx(params.izz, rel=1e-13)
    # the split's own definitions (thin shell, solid sphere, hang below the confluence): the
    # same few operations recomputed, at most a sqrt and a square apart (a few eps): 1e-14
    assert s.canopy_inertia == pytest.approx(2 / 3 * s.canopy_mass * r**2, rel=1e-14)
    assert s.payload_inertia == pytest.approx(0.4 * s.payload_mass * s.payload_radius**2, rel=1e-14)
    assert s.hang == pytest.approx(d - params.confluence, rel=1e-14)


def test_baseline_split_gives_back_its_stated_canopy():
    """The baseline's inertia came from a 10 kg shell and a 0.3 m payload: the split returns them."""
    s = split(BASE9)
    # a round trip through lumped_inertia and the split: m_c = m - m_p cancels a factor 11
    # (105.8 - 95.8), so m_c carries ~10 eps; I_p = I_zz - I_c cancels a factor 21 more, and
    # the radius is its square root: ~1e2 eps each, far inside 1e-12 and 1e-10
    assert s.canopy_mass == pytest.approx(10.0, rel=1e-12)
    assert s.payload_radius == pytest.approx(0.3, rel=1e-10)


def test_mars_split_values():
    s = split(MARS9)
    assert MARS9.confluence == 35.0
    # Table 4's split to the digits written here (presets.py's comment rounds them further):
    # half a unit in the last written digit
    assert s.canopy_mass == pytest.approx(30.97, abs=0.005)
    assert s.distance == pytest.approx(47.397, abs=5e-4)
    assert s.payload_radius == pytest.approx(1.710, abs=5e-4)


def test_payload_sphere_of_a_rigid_set_is_the_split():
    """The viewer's payload (no confluence needed) is the two-body split's, for both presets."""
    from parachute.systems.twobody import payload_sphere

    for rigid, two in ((BASE9.rigid(), BASE9), (MARS9.rigid(), MARS9)):
        s = split(two)
        # the same three operations on the same doubles, whatever confluence the split used
        assert payload_sphere(rigid) == (s.distance, s.payload_radius)
        assert payload_sphere(two) == (s.distance, s.payload_radius)
    # no sphere: I_zz above I_yy puts no payload below O, and a K_1 of zero none at all
    assert payload_sphere(BASE9.rigid().replace(izz=2 * BASE9.iyy)) is None
    with pytest.raises(TypeError, match="must be a Parachute"):
        payload_sphere({"mass": 1.0})


@pytest.mark.parametrize(
    "changes,match",
    [({"confluence": 50.0}, "confluence must be <"), ({"confluence": -1.0}, "confluence must be > 0"),
     ({"joint_damping": -1.0}, "joint_damping must be >= 0"), ({"ixx": 1.0}, "ixx must equal iyy"),
     ({"izz": 10.0}, "izz = 10.0 is below the canopy shell"), ({"first_moment": -5.0}, "K_1 must be > 0")],
)  # fmt: skip
def test_bad_two_body_parameters(changes, match):
    with pytest.raises(ValueError, match=match):
        MARS9.replace(**changes)


def test_set_names_and_toml_round_trip(tmp_path):
    p = with_updates(MARS9, {"joint_damping": "2.5e4", "confluence": "30"})
    assert isinstance(p, TwoBodyParachute) and p.joint_damping == 2.5e4 and p.confluence == 30.0
    with pytest.raises(ValueError, match="known parameters: .*joint_stiffness"):
        with_updates(MARS9, {"joint_stifness": "1"})
    f = tmp_path / "p.toml"
    f.write_text(to_toml(p))
    assert load_toml(f) == p
    assert p.rigid() == get_preset("mars-ringsail").params


# --------------------------------------------------------------------------- check 1: locked joint
@pytest.mark.parametrize("params", [MARS9, BASE9], ids=["mars", "baseline"])
def test_locked_joint_mass_matrix_is_the_rigid_one(params):
    model = TwoBodyModel(params)
    rng = np.random.default_rng(16)
    for rho in (0.0, params.density, 1.225):
        m = TwoBodyModel(params, environment=Environment.constant(rho if rho > 0 else 1e-300, 1.0))
        rigid = mass_matrix(params.rigid(), rho)
        for _ in range(5):
            x = _random_state(model, rng, relative=False)
            gap = np.max(np.abs(m.projected_mass_matrix(x) - rigid)) / np.max(np.abs(rigid))
            # two formulas for one matrix (issue 16: to 1e-12): each entry a sum of a few dozen
            # products no larger than max|M| (I_yy = m_p d^2 + ... is the largest), each with a
            # few roundings: ~1e2 eps of max|M|; 1e-12 (4500 eps) bounds it with margin
            assert gap < 1e-12


def test_full_mass_matrix_is_symmetric_positive_definite():
    model = TwoBodyModel(MARS9)
    x = _random_state(model, np.random.default_rng(1))
    mm, _ = model.system(x)
    # symmetric in exact arithmetic; whatever order the assembly sums its terms in, each
    # entry is off by at most eval_tol (1e3 roundings of max|mm|)
    assert np.allclose(mm, mm.T, rtol=0, atol=eval_tol(mm))
    assert np.linalg.eigvalsh(mm).min() > 0


def test_locked_joint_rhs_is_the_6dof_rhs():
    rng = np.random.default_rng(3)
    for params in (MARS9, BASE9):
        six, nine = Model(params.rigid()), TwoBodyModel(params, locked=True)
        for _ in range(5):
            x = _random_state(nine, rng, relative=False)
            d6, d9 = six.rhs(0.0, x[: kernel.N_STATE]), nine.rhs(0.0, x)
            # one evaluation of the same mechanics by two formulas, each through a linear solve:
            # eval_tol with the condition number of the 9-DoF mass matrix (the larger system;
            # ~1e5 on Mars, where the payload's m_p d^2 dwarfs the canopy's inertia)
            cond = np.linalg.cond(nine.system(x)[0])
            assert np.max(np.abs(d9[: kernel.N_STATE] - d6)) <= eval_tol(np.r_[d6, 1.0], cond)
            # the payload turns with the canopy (the rates' scale, not 1: an absolute 1e-11 was
            # 3 eps of the baseline's 1.4e4 rad/s^2)
            assert np.allclose(d9[kernel9.I_P2 : kernel9.I_R2 + 1], d6[3:6], rtol=0, atol=eval_tol(d6[3:6], cond))


@pytest.mark.slow
def test_locked_joint_trajectory_is_the_6dof_trajectory():
    p = BASE9.rigid()
    x6 = equilibrium_start(p, h=1000.0, disturb={"phi_deg": 5.0, "theta_deg": 10.0})
    tol = dict(rtol=1e-11, atol=1e-11, ground=False)
    r6 = simulate(Model(p), x6, 10.0, 0.1, **tol)
    nine = TwoBodyModel(BASE9, locked=True)
    r9 = simulate(nine, nine.start(x6), 10.0, 0.1, **tol)
    # two integrations of one ODE at rtol 1e-11: 10x the global error (tests/_bounds.py) of
    # the 19-state run, the larger one (its RMS error norm spreads the tolerance over 7 more
    # states with little error, so the shared states may carry more: measured, not assumed)
    truth = simulate(nine, nine.start(x6), 10.0, 0.1, rtol=1e-13, atol=1e-13, ground=False)
    n6 = kernel.N_STATE
    assert_within_global_error(r6.x, r9.x[:, :n6], truth.x[:, :n6], what="locked joint", rtol=1e-11)
    # a locked joint integrates the payload's quaternion with the canopy's rates: the angle
    # between the two attitudes is at most the sum of their global errors, ~1e-10 rad at
    # rtol 1e-11 (the bound above, on the Euler angles); 1e-7 is loose but still 1e-6 of
    # the 0.1 rad swing a joint that moved at all would show
    assert np.max(joint_angles(r9.x)) < 1e-7


# --------------------------------------------------------------------------- check 2: stiff joint
@pytest.mark.slow
def test_stiff_joint_converges_like_inverse_stiffness():
    """max |canopy attitude - rigid| and the largest joint angle fall like 1/K_j.

    The body rates also carry the joint's fast mode (frequency √(K_j/I)), whose
    rate amplitude falls like K_j^-1/2; the attitude and the swing fall like 1/K_j.
    """
    p = BASE9.rigid()
    x6 = equilibrium_start(p, h=1000.0, disturb={"phi_deg": 5.0, "theta_deg": 5.0})
    tol = dict(rtol=1e-11, atol=1e-11, ground=False)
    rigid = simulate(Model(p), x6, 2.0, 0.05, **tol)
    stiff = np.array([1e4, 2e4, 4e4])
    err, swing = [], []
    for k in stiff:
        m = TwoBodyModel(BASE9.replace(joint_stiffness=float(k)))
        tr = simulate(m, m.start(x6), 2.0, 0.05, **tol)
        err.append(np.max(np.abs(tr.x[:, kernel.I_PHI : kernel.I_PSI + 1] - rigid.x[:, kernel.I_PHI : kernel.I_PSI + 1])))
        swing.append(np.max(joint_angles(tr.x)))
    slope_err = np.polyfit(np.log(stiff), np.log(err), 1)[0]
    slope_swing = np.polyfit(np.log(stiff), np.log(swing), 1)[0]
    assert -1.15 < slope_err < -0.85
    assert -1.1 < slope_swing < -0.9


# --------------------------------------------------------------------------- check 3: conservation
@pytest.mark.parametrize(
    "stiffness", [0.0, pytest.param(2e5, marks=pytest.mark.slow)], ids=["free", "spring"]
)
def test_energy_and_impulse_conserved_without_aero_gravity_damping(stiffness):
    params = MARS9.replace(joint_stiffness=stiffness, joint_damping=0.0)
    m = TwoBodyModel(params, NoAero(), Environment.constant(0.01, 0.0))
    x = _random_state(m, np.random.default_rng(7))
    tr = simulate(m, x, 10.0, 0.5, ground=False, rtol=1e-12, atol=1e-12)
    e = np.array([m.energy(s) for s in tr.x])
    p = np.array([m.impulse_ned(s) for s in tr.x])
    # the 1e-9: RK45 (not symplectic) conserves to its global error only, each step
    # adding up to rtol = 1e-12 relative to the state (energy and impulse are quadratic and
    # linear in it); a few hundred steps in 10 s drift at most a few 1e-10
    assert np.max(np.abs(e / e[0] - 1)) < 1e-9
    assert np.max(np.abs(p - p[0])) / np.linalg.norm(p[0]) < 1e-9
    assert np.max(joint_angles(tr.x)) > 0.05  # the joint did move


@pytest.mark.slow
def test_damping_dissipates():
    params = MARS9.replace(joint_stiffness=2e5, joint_damping=5e4)
    m = TwoBodyModel(params, NoAero(), Environment.constant(0.01, 0.0))
    x = _random_state(m, np.random.default_rng(8))
    tr = simulate(m, x, 5.0, 0.25, ground=False, rtol=1e-12, atol=1e-12)
    e = np.array([m.energy(s) for s in tr.x])
    # non-increasing up to the conservation test's integration drift (1e-9 of e[0], above);
    # and a real loss, 1e5 times that drift
    assert np.all(np.diff(e) < 1e-9 * e[0]) and e[-1] < e[0] * (1 - 1e-4)


# --------------------------------------------------------------------------- check 4: equilibrium
@pytest.mark.parametrize("params", [BASE9, MARS9], ids=["baseline", "mars"])
def test_free_joint_glide(params):
    eq = free_joint_equilibrium(params)
    m = TwoBodyModel(params)
    d = m.rhs(0.0, eq.state(h=100.0))
    dyn = [m.state_names.index(n) for n in m.dynamic_states]
    # free_joint_equilibrium's own acceptance (tol = 1e-10 of g on the residual; hybr's
    # xtol 1e-14 on the angles); the payload's pitch is then 0 to the same 1e-10
    assert np.max(np.abs(d[dyn])) < 1e-10 * params.gravity
    assert abs(eq.theta_payload) < 1e-10  # a free joint: the payload hangs vertically
    rigid = Model(params.rigid())
    from parachute.analysis.equilibrium import eaton_equilibrium

    r = eaton_equilibrium(params.rigid())
    # the rigid glide's residual: α is refined to adjacent floats (eaton_glides, xtol 0),
    # so the residual is the rounding of the rhs at speeds ~10-100 m/s and forces ~g
    # (eval_tol ~1e-11) plus that last float of α times ∂f/∂α; 1e-8 bounds both
    assert np.max(np.abs(rigid.rhs(0.0, r.state(h=100.0))[:9])) < 1e-8
    # and the two glides differ by far more than either solver's 1e-10
    assert eq.theta != pytest.approx(r.theta, rel=1e-3)  # the canopy tilts differently


def test_free_joint_glide_with_a_spring_bends_the_payload():
    p = BASE9.replace(joint_stiffness=100.0)
    eq = free_joint_equilibrium(p)
    assert 0 < eq.theta_payload < eq.theta  # the spring pulls the payload towards the canopy axis


def test_linearized_modes_predict_a_small_disturbance():
    """The Jacobian at the free-joint glide predicts the nonlinear motion from it."""
    p = BASE9.replace(joint_damping=0.05 * critical_damping(BASE9))
    m = TwoBodyModel(p)
    eq = free_joint_equilibrium(p)
    x0 = eq.state(h=1000.0)
    jac = jacobian(m, x0)
    dyn = [m.state_names.index(n) for n in m.dynamic_states]
    dx = np.zeros(len(dyn))
    dx[m.dynamic_states.index("phi")] = 1e-6
    dx[m.dynamic_states.index("q2")] = 1e-6
    t = 4.0
    lin = expm(jac * t) @ dx
    x = x0.copy()
    x[dyn] += dx
    tr = simulate(m, x, t, t, ground=False, rtol=1e-12, atol=1e-14)
    nonlin = tr.x[-1, dyn] - x0[dyn]
    # linear vs nonlinear: the neglected second-order term is |dx| e^(λt) (a few 1e-6 here)
    # times the motion's own scale, so ~1e-5 relative; the integration error (atol 1e-14)
    # is 1e-8 of |dx|: 1e-3 bounds both, while a wrong Jacobian entry misses by order 1
    assert np.max(np.abs(nonlin - lin)) < 1e-3 * np.max(np.abs(lin))
    ev = np.linalg.eigvals(jac)
    assert np.any(ev.real > 1e-3)  # A33 > A11: the coning instability survives the free joint


# --------------------------------------------------------------------------- presets and CLI
@pytest.mark.slow
def test_run_preset_mars_9dof_reaches_the_ground():
    tr = run_preset("mars-ringsail-9dof", params=MARS9.replace(joint_damping=0.05 * critical_damping(MARS9)),
                    dt=0.5)  # fmt: skip
    assert tr.reason == "ground" and tr.x.shape[1] == kernel9.N_STATE9
    assert 50.0 < tr.t[-1] < 80.0


def test_unknown_disturbance_name():
    with pytest.raises(ValueError, match="unknown start or disturbance 'x'"):
        TwoBodyModel(MARS9).initial_state({}, {"x": 1.0})


@pytest.mark.slow
def test_cli_simulate_9dof_json(capsys):
    from parachute.cli.app import main

    rc = main(["simulate", "--preset", "mars-ringsail-9dof", "--set", "joint_damping=28000",
               "--duration", "3600", "--dt", "0.5", "--json"])  # fmt: skip
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ground"] is True and out["t_end"] > 50.0


# --------------------------------------------------------------------------- the compiled path
@pytest.mark.slow
def test_compiled_9dof_run_is_the_reference_run():
    """fast.solve_one on a 19-state start (kernel9 compiled from its own file) = solve_ivp RK45."""
    from parachute.integrate import fast
    from parachute.integrate.simulate import summarize

    if not fast.available():
        pytest.skip("numba not installed")
    p = MARS9.replace(joint_damping=0.05 * critical_damping(MARS9))
    m = TwoBodyModel(p, environment=Environment.mars())
    x0 = m.initial_state(get_preset("mars-ringsail-9dof").initial)
    packed = m.pack()
    assert packed[0].shape == (1 + kernel9.N_PARAMS9,) and packed[0][0] == kernel9.KERNEL_ID
    t, x, _, reason, status = fast.solve_one(x0, *packed, 3600.0, 0.1, rtol=1e-10, atol=1e-10)
    ref = run_preset("mars-ringsail-9dof", params=p, dt=0.1, rtol=1e-10, atol=1e-10, method="RK45")
    t12, x12, *_ = fast.solve_one(x0, *packed, 3600.0, 0.1, rtol=1e-12, atol=1e-12)
    assert status == 0 and reason == 1 and ref.reason == "ground"
    # bound: 10x the reference path's global error at rtol 1e-10 (tests/_bounds.py); the
    # ground event may fall one output sample apart when it lands near a sample time
    n = min(len(t), len(ref.t), len(t12))
    assert max(len(t), len(ref.t), len(t12)) - n <= 1
    assert_within_global_error(t[-1], ref.t[-1], t12[-1], what="time to ground", rtol=1e-10)
    assert_within_global_error(x[: n - 1], ref.x[: n - 1], x12[: n - 1], what="states", rtol=1e-10)
    # the batched path flies 19-state rows too, and summarizes the canopy as the reference does
    rows = fast.solve_many(np.tile(x0, (3, 1)), *(np.tile(a, (3, 1)) for a in packed), 3600.0, 0.1,
                           rtol=1e-10, atol=1e-10)  # fmt: skip
    truth = fast.solve_many(x0[None, :], *(a[None, :] for a in packed), 3600.0, 0.1, rtol=1e-12, atol=1e-12)[0]
    want = summarize(ref)
    for col in ("t_end", "V_end", "cone_deg_max", "omega_deg_s_median", "omega_deg_s_max"):
        k = fast.SUMMARY_FIELDS.index(col)
        # batched vs reference summaries: 10x the batched path's global error (tests/_bounds.py)
        assert_within_global_error(rows[:, k], np.full(3, want[col]), np.full(3, truth[k]), what=col, rtol=1e-10)
    with pytest.raises(ValueError, match="free joint only"):
        fast.pack(TwoBodyModel(p, locked=True))


def test_viewer_poses_the_payload_on_its_riser(tmp_path):
    pytest.importorskip("rerun")
    from parachute.viewer.rerun import _payload_pose, log_trajectories

    tr = run_preset("mars-ringsail-9dof", duration=4.0, dt=0.5)
    pose = _payload_pose(tr)
    o = np.column_stack([tr["north"], tr["east"], -tr["h"]])
    conf = pose["center"] - o
    s = split(MARS9)
    # the payload's centre is L2 from the confluence, which is l_c down the canopy axis
    from parachute.model.dynamics import euler_to_dcm

    for i in range(len(tr.t)):
        c = euler_to_dcm(*tr.x[i, 6:9]) @ np.array([0.0, 0.0, MARS9.confluence])
        # the payload's centre comes from its integrated quaternion, which the integrator
        # keeps unit only to its global error (rtol 1e-9 of run_preset): a lever arm L2
        # rotated by it keeps its length to that, 1e-9 relative
        assert np.linalg.norm(conf[i] - c) == pytest.approx(s.hang, rel=1e-9)
    # _payload_pose normalizes the quaternion: unit to a few eps
    assert np.allclose(np.linalg.norm(pose["quaternion"], axis=1), 1.0, rtol=0, atol=1e-14)
    path = tmp_path / "two.rrd"
    log_trajectories([tr], path=path)
    assert path.stat().st_size > 0


@pytest.mark.slow
def test_paired_ensemble_flies_each_draw_six_ways():
    """rigidity.paired_ensemble: each column is the run it names (checked against
    run_preset on the reference path for one draw), and the pairs share their draws."""
    from parachute.studies import rigidity
    from parachute.integrate.simulate import summarize

    d = rigidity.paired_ensemble(n=2, seed=3)
    row = d.iloc[0]
    init = get_preset("mars-ringsail-9dof").initial
    disturb = {k: float(row[k]) - init.get(k, 0.0) for k in ("phi_deg", "theta_deg", "p", "q", "r")}
    p9 = MARS9.replace(confluence=float(row["confluence"]))
    # the ensemble flies the compiled RK45 at rtol 1e-8, run_preset DOP853 at 1e-9: they
    # differ by both global errors, bounded by 10x the ensemble's (tests/_bounds.py), which
    # its own problem at rtol 1e-12 measures (one draw, on the compiled path)
    from parachute.studies import ensemble

    one = pd.DataFrame([{k: float(row[k]) for k in ("phi_deg", "theta_deg", "p", "q", "r")}])
    pr9, pr6 = get_preset("mars-ringsail-9dof"), get_preset("mars-ringsail")

    def truth(preset, params, col, **extra):
        r = ensemble.run(one.assign(**extra), preset, params=params, rtol=1e-12, atol=1e-12, progress=False)
        return float(r[col].iloc[0])

    free = summarize(run_preset("mars-ringsail-9dof", params=p9, disturb=disturb, dt=0.05))
    t_free = truth(pr9, MARS9, "omega_deg_s_median", confluence=p9.confluence, joint_damping=0.0)
    assert_within_global_error(free["omega_deg_s_median"], row["omega_free_ai"], t_free, what="free Ω", rtol=1e-8)
    damped = p9.replace(joint_damping=rigidity.DAMPING_FRACTION * critical_damping(p9), ai_scale=0.0)
    ref = summarize(run_preset("mars-ringsail-9dof", params=damped, disturb=disturb, dt=0.05))
    t_damped = truth(pr9, MARS9.replace(ai_scale=0.0), "t_end", confluence=p9.confluence,
                     joint_damping=damped.joint_damping)  # fmt: skip
    assert_within_global_error(ref["t_end"], row["t_end_damped_k0"], t_damped, what="damped t_end", rtol=1e-8)
    rigid = summarize(run_preset("mars-ringsail", params=MARS9.rigid(), disturb=disturb, dt=0.05))
    t_rigid = truth(pr6, MARS9.rigid(), "V_end")
    assert_within_global_error(rigid["V_end"], row["V_end_rigid_ai"], t_rigid, what="rigid V_end", rtol=1e-8)


@pytest.mark.parametrize("angle", [1e-9, 1e-4, 0.3, 2.5, np.pi - 1e-6])
def test_joint_angle_of_a_known_swing(angle):
    """A payload pitched by a known angle off a tilted canopy: both joint-angle paths give
    it to ~1e-15 absolute, also near a straight joint (where acos would lose half the digits)."""
    x6 = np.zeros(kernel.N_STATE)
    x6[[kernel.I_PHI, kernel.I_THETA, kernel.I_PSI]] = 0.2, 0.4, -1.0
    x = TwoBodyModel(MARS9).start(x6)
    r1 = euler_to_quaternion(0.2, 0.4, -1.0)
    swing = np.array([np.cos(angle / 2), 0.0, np.sin(angle / 2), 0.0])  # about the canopy's y axis
    w0, w = r1[0], r1[1:]
    s0, s = swing[0], swing[1:]
    x[kernel9.I_E0] = w0 * s0 - w @ s
    x[kernel9.I_E1 :] = w0 * s + s0 * w + np.cross(w, s)  # payload = canopy ⊗ swing
    # atan2 of the swing quaternion built from the angle: exact to a few eps of the angle;
    # the quaternion's own rounding (unit norm to eps) moves it by at most sqrt(eps) only
    # where the angle is near pi, which the cases avoid: 1e-9 relative
    assert kernel9.joint_angle(x) == pytest.approx(angle, rel=1e-9, abs=1e-15)
    assert joint_angles(x[None, :])[0] == pytest.approx(angle, rel=1e-9, abs=1e-15)


def test_coning_pair_is_the_rigid_live_pair_continued():
    """glide_modes names as coning the mode nearest the rigid body's live lateral pair:
    on the baseline (whose live pair oscillates faster than 1 rad/s) too."""
    from parachute.studies import rigidity
    from parachute.analysis.stability import analyze

    for p in (BASE9, MARS9):
        live = max(analyze(p.rigid()).lat_eigenvalues, key=lambda z: z.real)
        rigid = rigidity.glide_modes(p.rigid())["coning"]
        # the same simple eigenvalue of two linearizations of one equilibrium (complex step
        # and Appendix A agree to 4500 eps of the largest entry, test_linear); κ of order 1
        assert rigid == pytest.approx(complex(live.real, abs(live.imag)), rel=1e-9)
        free = rigidity.glide_modes(p)["coning"]
        assert free.real > 0 and abs(free - rigid) < 0.2 * abs(rigid)  # the same mode, moved a little


@pytest.mark.slow
def test_damping_sweep_limits():
    """No damper is the free joint; a stiff spring is the rigid body; the growth rate rises
    with the damping (the damper holds the glide's bend: it is not a stiff spring)."""
    from parachute.studies import rigidity

    d = rigidity.damping_sweep(fractions=(0.0, 0.05, 1.0))
    free = rigidity.glide_modes(MARS9)["eigenvalues"]
    assert d.loc[0.0, "growth"] == pytest.approx(free.real.max(), rel=1e-9)
    assert d.attrs["stiff_spring"] == pytest.approx(d.attrs["rigid"], rel=1e-3)
    assert d["growth"].is_monotonic_increasing and d.loc[1.0, "growth"] > 5 * d.attrs["rigid"]
    eq = free_joint_equilibrium(MARS9)
    # the same solver on the same inputs in this process: the same bend, to a few eps of
    # the difference (the degrees conversion rounds once more)
    assert d.attrs["bend_deg"] == pytest.approx(np.degrees(eq.theta - eq.theta_payload), rel=1e-12)
    assert d.loc[0.0, "rocking_zeta"] < 0.01 < 0.5 < d.loc[0.05, "rocking_zeta"]


def test_cli_simulate_stiff_joint(capsys):
    """A heavily damped joint: the explicit default fails with a hint; LSODA and the compiled path
    fly it to the ground."""
    from parachute.cli.app import main

    argv = ["simulate", "--preset", "mars-ringsail-9dof", "--set", "joint_damping=1e8", "--json"]
    assert main(argv) == 4
    err = capsys.readouterr().err
    assert "--method LSODA" in err and "e3=" in err and err.count("\n") == 1  # the 19 states, named
    assert main(argv + ["--method", "LSODA"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ground"] and out["joint_deg_max"] < 0.1  # the damper holds the joint where it starts
    # the compiled path flies it too (its damper implicit, ROS34PW2), to the same ground: both at
    # rtol 1e-9, so within the sum of their local allowances (fewer than 5e4 steps together)
    assert main(argv + ["--method", "compiled"]) == 0
    comp = json.loads(capsys.readouterr().out)
    assert comp["ground"] and comp["joint_deg_max"] < 0.1
    assert comp["t_end"] == pytest.approx(out["t_end"], rel=5e4 * 1e-9)


def test_the_two_body_state_vocabulary_names_every_state_once():
    from parachute.core import kernel9

    assert len(kernel9.SPEEDS9) == kernel9.N_U9 and len(kernel9.COORDINATES9) == kernel9.N_Q9
    assert sorted(kernel9.SPEEDS9 + kernel9.COORDINATES9) == sorted(kernel9.STATE9)
    assert kernel9.N_U9 + kernel9.N_Q9 == kernel9.N_STATE9 and kernel9.N_DYNAMIC9 == kernel9.N_U9
