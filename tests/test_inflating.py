"""The inflating canopy (issue 36, point 1): the 6-DoF model whose apparent inertia grows, dM/dt nu included.

parachute.core.kernel_open and parachute.systems.inflating: momentum and impulse conserved
with the forces off (and not without the dM/dt nu term), the axial model reproduced by a
straight vertical opening, the rigid kernel recovered once open, the compiled path, and the
refused inputs.  The derivation's check is in tests/test_symbolic.py.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from parachute.analysis.opening import Reefing, ReefStage, opening_load
from parachute.core import kernel, kernel_open
from parachute.model.dynamics import euler_to_dcm
from parachute.systems.inflating import InflatingModel, InflatingParachute, pack_inflating
from parachute.systems.presets import get_preset
from parachute.systems.registry import entry_of, params_class
from parachute.systems.rigid import RigidModel
from parachute.integrate.simulate import simulate

BASE = get_preset("baseline").params


def _params(**kw):
    """The baseline inflating over 0.5 s with n = 2, and ``kw`` changed (any field)."""
    return InflatingParachute.from_rigid(BASE, fill_time=0.5, fill_exponent=2.0).replace(**kw)


def _momenta(pk, rho, x):
    """Inertial linear impulse R P and angular impulse about the NED origin, R H + r_O x R P."""
    _, s, _ = kernel_open.growth(x[kernel_open.I_CLOCK], pk)
    model = InflatingModel(_params())
    mm = model.rigid + s * rho * model.apparent_per_density
    imp = mm @ x[:6]
    r = euler_to_dcm(x[6], x[7], x[8])
    lin = r @ imp[:3]
    pos = np.array([x[9], x[10], -x[11]])  # NED, z down
    return lin, r @ imp[3:] + np.cross(pos, lin)


def _force_free_run(term, rtol):
    """A tumbling start flown through the fill with gravity and the aerodynamic forces off."""
    p = _params(mass_rate_term=term, fill_exponent=1.0)
    pk = pack_inflating(p)
    rho = p.density
    x0 = np.array([4.0, -3.0, 25.0, 0.4, -0.3, 0.2, 0.1, -0.2, 0.3, 0.0, 0.0, 500.0, 0.0])
    out = np.empty(kernel_open.N_STATE_OPEN)

    def f(t, x):
        kernel_open.rhs(x, pk, rho, 0.0, 0.0, 0.0, out)  # g = 0, C_N = C_T = 0
        return out.copy()

    sol = solve_ivp(f, (0.0, 3.0 * p.fill_time), x0, method="DOP853", rtol=rtol, atol=rtol * 1e-3, dense_output=True)
    assert sol.success
    return pk, rho, x0, sol


def test_momentum_and_impulse_conserved_with_the_forces_off():
    """d/dt(R P) = R F = 0: body plus air keep their momentum while A grows; without dM/dt nu they do not.

    The bound: DOP853's global error is at most about the number of steps times the local
    tolerance rtol (each step's error is held below rtol relative), and the impulses are
    linear in the state with the mass matrix's scale; 10 n_steps rtol of the momenta's scale
    bounds the drift.  Leaving out dM/dt nu changes the momentum by about the air's, A nu,
    a fraction s A/M of it: orders above the bound.
    """
    rtol = 1e-11
    for term, conserved in ((1.0, True), (0.0, False)):
        pk, rho, x0, sol = _force_free_run(term, rtol)
        lin0, ang0 = _momenta(pk, rho, x0)
        n_steps = len(sol.t)
        scale_lin = np.linalg.norm(lin0)
        scale_ang = np.linalg.norm(ang0) + np.linalg.norm(np.array([x0[9], x0[10], x0[11]])) * scale_lin
        bound = 10 * n_steps * rtol
        drift_lin = drift_ang = 0.0
        for t in np.linspace(0.0, sol.t[-1], 61):
            lin, ang = _momenta(pk, rho, sol.sol(t))
            drift_lin = max(drift_lin, np.linalg.norm(lin - lin0) / scale_lin)
            drift_ang = max(drift_ang, np.linalg.norm(ang - ang0) / scale_ang)
        if conserved:
            assert drift_lin < bound and drift_ang < bound, (drift_lin, drift_ang, bound)
        else:  # the check can fail: the paper's equations lose the momentum given to the air
            assert drift_lin > 1e4 * bound, (drift_lin, bound)


def _vertical(params, model, v_s=30.0, rtol=1e-11, duration=1.5):
    """The 6-DoF opening straight down at zero incidence, and the axial model's with the same growth."""
    x0 = model.initial_state({"w": v_s, "h": 2000.0})
    tr = simulate(model, x0, duration=duration, dt=0.01, rtol=rtol, atol=rtol * 1e-3)
    _, ct = model.aero.coefficients(0.0)
    infl = params.axial_inflation(ct * params.area)
    return tr, infl


@pytest.mark.parametrize("case", ["unreefed", "reefed", "two stages", "no apparent mass"])
def test_vertical_opening_reproduces_the_axial_model(case):
    """Along a straight vertical path at zero incidence the 6-DoF equations reduce to the axial Eq. (1).

    (m + s rho A33) w' = m g - C_T sigma q S - s' rho A33 w: the axial model with CdS = C_T S sigma
    and m_a = rho A33 s.  Both are integrated to rtol = 1e-11 by DOP853 on their own grids; the
    force m (g - w') is a smooth function of w, so its difference is bounded by the two global
    errors, each below 10^3 rtol relative (at most ~10^2 steps, an error of ~10 rtol each);
    1e-7 of the peak is that bound with a margin of 10^1.
    """
    reefing = None
    if case == "reefed":
        params = _params(fill_exponent=1.5, reef_ratio=0.3, reef_fill_time=0.2, disreef_time=0.6)
        reefing = params.reefing()
    elif case == "two stages":
        params = _params(fill_exponent=1.0)
        reefing = Reefing((ReefStage(0.1, 0.15, 0.3), ReefStage(0.4, 0.2, 0.7)), final_fill_time=0.4)
    elif case == "no apparent mass":
        params = _params(ai_scale=0.0, fill_exponent=0.5)
    else:
        params = _params()
    model = InflatingModel(params, reefing=reefing)
    tr, infl = _vertical(params, model, duration=2.0)
    ax = opening_load(params.mass, 30.0, infl, params.density, gravity=params.gravity, reefing=reefing,
                      apparent_mass=params.ai_scale > 0, duration=2.0, rtol=1e-11)

    def force(t):
        return model.opening_load(tr.solution.sol(t))[2]

    times, first = np.unique(ax.time, return_index=True)
    kinks = np.isin(times, ax.time[np.flatnonzero(np.diff(ax.time) == 0)])
    ours = model.opening_load(tr.solution.sol(times).T)[:, 2]
    theirs = ax.force[first]
    bound = 1e-7 * ax.peak_force
    gap = np.abs(ours - theirs)[~kinks]
    assert gap.max() < bound, (gap.max(), bound)
    # the peak, refined on the dense output as the axial model refines its own
    i = int(np.argmax(np.where(kinks, -np.inf, ours)))
    res = minimize_scalar(lambda t: -force(t), bounds=(times[max(i - 1, 0)], times[min(i + 1, len(times) - 1)]),
                          method="bounded", options={"xatol": 1e-12})
    assert abs(-res.fun - ax.peak_force) < bound
    # the sideways state stays zero: no pitch, no cross-flow
    assert np.all(tr.x[:, [0, 1, 3, 4, 5, 6, 7, 8]] == 0.0)


def test_open_canopy_is_the_rigid_kernel():
    """With the growth over (sigma = s = 1, s' = 0) the kernel does the rigid kernel's operations exactly."""
    rng = np.random.default_rng(36)
    for reef in ({}, {"reef_ratio": 0.3, "reef_fill_time": 0.2, "disreef_time": 0.6}):
        params = _params(fill_exponent=1.5, **reef)
        model = InflatingModel(params)
        rigid = RigidModel(params.rigid())
        pk = pack_inflating(params)
        for _ in range(20):
            x = rng.normal(0, 1, 12) * [3, 3, 10, 0.5, 0.5, 0.5, 0.3, 0.3, 1, 10, 10, 100]
            x = np.append(x + np.eye(12)[2] * 20.0, model.fill_end + rng.uniform(0.0, 5.0))
            cn, ct = model.aero.coefficients(kernel.total_alpha(x[0], x[1], x[2]))
            out, ref = np.empty(13), np.empty(12)
            kernel_open.rhs(x, pk, 1.1, 9.7, cn, ct, out)
            kernel.rhs(x[:12], pk[: kernel.N_PARAMS], 1.1, 9.7, cn, ct, ref)
            np.testing.assert_array_equal(out[:12], ref)
            assert out[12] == 1.0
            np.testing.assert_array_equal(model.rhs(0.0, x)[:12], rigid.rhs(0.0, x[:12]))
        # and the contract's analyses are the open canopy's
        np.testing.assert_allclose(np.sort_complex(model.modes()), np.sort_complex(rigid.modes()), rtol=1e-12, atol=1e-12)


def test_growth_follows_the_inflation_law():
    """sigma and s of the kernel are Inflation's CdS/CdS_0 and m_a/m_a0, reefed or not; s' is their rate."""
    params = _params(fill_exponent=1.5, reef_ratio=0.3, reef_fill_time=0.2, disreef_time=0.6)
    model = InflatingModel(params)
    from parachute.analysis.opening.inflation import pieces_of

    infl = params.axial_inflation(10.0)
    pieces, _ = pieces_of(infl, params.reefing(), 2.0)
    t = np.linspace(0.0, 2.0, 401)
    sigma, s, sd = model.growth(t)
    for piece in pieces:
        inside = (t > piece.t0) & (t < piece.t1)
        np.testing.assert_allclose(sigma[inside], piece.area(t[inside]) / 10.0, rtol=1e-13)
        np.testing.assert_allclose(s[inside] * infl.full_apparent_mass, piece.mass(t[inside]), rtol=1e-13)
        np.testing.assert_allclose(sd[inside] * infl.full_apparent_mass, piece.mass_rate(t[inside]), rtol=1e-12)


def test_compiled_path_agrees_with_the_reference_path():
    """An opening at 20 deg of incidence flown both ways; RK45 and DOP853 at rtol 1e-10 agree to their errors."""
    pytest.importorskip("numba")
    from parachute.integrate import fast
    from parachute.integrate.fast import _kernels

    params = _params()
    model = InflatingModel(params)
    x0 = model.initial_state({"u": 10.0, "w": 27.0, "theta_deg": 20.0, "h": 2000.0})
    p, ap, ep = model.pack()
    assert p[0] == kernel_open.KERNEL_ID and entry_of(params).name == "inflating"
    # one evaluation: the compiled kernel is the reference one (no fastmath: the same operations)
    out = np.empty(13)
    x = x0.copy()
    x[kernel_open.I_CLOCK] = 0.3
    _kernels.fun(_kernels.rhs_arg(p[0]), x, p, ap, ep, out)
    np.testing.assert_allclose(out, model.rhs(0.0, x), rtol=1e-14, atol=1e-14)
    ref = simulate(model, x0, duration=2.0, dt=0.05, rtol=1e-10, atol=1e-10)
    com = simulate(model, x0, duration=2.0, dt=0.05, rtol=1e-10, atol=1e-10, method="compiled")
    assert fast.available()
    scale = np.maximum(np.abs(ref.x).max(axis=0), 1.0)
    # each path's global error is below ~10^3 rtol of the state's scale (~10^2 steps, the kink at
    # the fill's end taken by step rejection): 1e-6 bounds their difference
    assert np.all(np.abs(com.x - ref.x) / scale < 1e-6)
    assert ref.x[-1, 7] != 0.0  # it pitched: a 3-D opening, not the axial one


def test_trajectory_table_and_parameter_files(tmp_path):
    params = _params(reef_ratio=0.3, reef_fill_time=0.2, disreef_time=0.6, fill_exponent=1.5)
    model = InflatingModel(params)
    tr = simulate(model, model.initial_state({"w": 30.0, "h": 2000.0}), duration=1.5, dt=0.05)
    frame = tr.to_frame()
    assert list(frame.columns[-3:]) == ["t_open", "drag_area_ratio", "apparent_mass_ratio"]
    np.testing.assert_allclose(frame["t_open"], tr.t, atol=1e-9)
    assert frame["drag_area_ratio"].iloc[0] == 0.0 and frame["drag_area_ratio"].iloc[-1] == 1.0
    assert params_class(["fill_time", "mass"]) is InflatingParachute
    assert tr.summary()["t_end"] == pytest.approx(1.5)


@pytest.mark.parametrize(
    "change, field",
    [
        ({"fill_time": 0.0}, "fill_time must be > 0"),
        ({"fill_time": -1.0}, "fill_time must be > 0"),
        ({"fill_exponent": 0.0}, "fill_exponent must be > 0"),
        ({"mass_exponent": 0.5}, "mass_exponent must be >= 1"),
        ({"fill_exponent": 0.5}, "fill_exponent must be >= 1/mass_exponent"),
        ({"mass_rate_term": 0.5}, "mass_rate_term must be 0 or 1"),
        ({"reef_ratio": 1.2, "reef_fill_time": 0.1, "disreef_time": 0.5}, "reef_ratio must be in"),
        ({"reef_ratio": 0.3, "reef_fill_time": 0.0, "disreef_time": 0.5}, "reef_fill_time must be > 0"),
        ({"reef_ratio": 0.3, "reef_fill_time": 0.4, "disreef_time": 0.2}, "disreef_time must be >= reef_fill_time"),
        ({"reef_fill_time": 0.4, "disreef_time": 0.6}, "need a reef_ratio"),
        ({"reef_ratio": 0.3, "reef_fill_time": 0.2, "disreef_time": 0.6, "fill_exponent": 0.8},
         "fill_exponent must be >= 1 with a reefed stage"),
        ({"iyy": 1.0, "ixx": 1.0}, "ixx must exceed K_1"),
        ({"fill_time": True}, "fill_time must be a real number"),
    ],
)  # fmt: skip
def test_bad_inputs_name_the_field(change, field):
    with pytest.raises(ValueError, match=field):
        _params(**change)


def test_a_wind_is_refused_naming_the_field():
    """The inflating kernel flies still air: a windy environment is refused, not ignored."""
    from parachute.model.environment import Environment, Wind

    env = Environment.constant(BASE.density, BASE.gravity).with_wind(Wind.uniform(5.0, 0.0))
    with pytest.raises(ValueError, match="environment.wind: the inflating model carries no wind"):
        InflatingModel(_params(), environment=env)


def test_reefing_out_of_order_is_refused():
    """A schedule of several stages is validated by Reefing before the model packs it."""
    with pytest.raises(ValueError, match=r"stages\[1\].disreef_time"):
        Reefing((ReefStage(0.1, 0.15, 0.5), ReefStage(0.4, 0.2, 0.3)), final_fill_time=0.4)
    with pytest.raises(TypeError, match="needs an InflatingParachute"):
        InflatingModel(BASE)


# --------------------------------------------------------------------------- the two-body model
from parachute.core import kernel9, kernel9_open  # noqa: E402
from parachute.systems.inflating import TwoBodyInflatingModel, TwoBodyInflatingParachute  # noqa: E402
from parachute.systems.twobody import TwoBodyModel  # noqa: E402

BASE9 = get_preset("baseline-9dof").params.replace(joint_stiffness=300.0, joint_damping=20.0)


def _params9(**kw):
    """The two-body baseline with a stiff-ish joint inflating over 0.5 s with n = 2, ``kw`` changed."""
    return TwoBodyInflatingParachute.from_two_body(BASE9, fill_time=0.5, fill_exponent=2.0).replace(**kw)


def _swinging_start(model):
    x = model.initial_state({"u": 5.0, "v": -2.0, "w": 30.0, "p": 0.3, "q": -0.2, "r": 0.1, "theta_deg": 10.0,
                             "h": 1000.0})  # fmt: skip
    x[kernel9.I_P2 : kernel9.I_R2 + 1] = [0.2, -0.4, 0.3]  # the payload turning against the canopy
    return x


def test_two_body_momentum_conserved_with_the_forces_off():
    """Joint spring and damper are internal: with gravity and aerodynamics off the two bodies and the
    canopy's air keep their linear impulse while the tensor grows, and lose it without dM/dt nu.

    The bound as in the 6-DoF test: 10 n_steps rtol of the impulse.
    """
    rtol = 1e-11
    for term, conserved in ((1.0, True), (0.0, False)):
        model = TwoBodyInflatingModel(_params9(mass_rate_term=term, fill_exponent=1.0))
        x0 = _swinging_start(model)
        out = np.empty(kernel9_open.N_STATE9_OPEN)

        def f(t, x):
            kernel9_open.rhs(x, model._p, model.params.density, 0.0, 0.0, 0.0, out)
            return out.copy()

        sol = solve_ivp(f, (0.0, 1.5), x0, method="DOP853", rtol=rtol, atol=rtol * 1e-3, dense_output=True)
        assert sol.success
        p0 = model.impulse_ned(x0)
        drift = max(np.linalg.norm(model.impulse_ned(sol.sol(t)) - p0) for t in np.linspace(0, 1.5, 61))
        bound = 10 * len(sol.t) * rtol * np.linalg.norm(p0)
        if conserved:
            assert drift < bound, (drift, bound)
        else:
            assert drift > 1e4 * bound, (drift, bound)


def test_two_body_open_canopy_is_kernel9():
    """Past the fill the kernel does kernel9's floating-point operations exactly."""
    rng = np.random.default_rng(9)
    model = TwoBodyInflatingModel(_params9())
    free = TwoBodyModel(BASE9)
    for _ in range(10):
        x = _swinging_start(model)
        x[: kernel9.N_STATE9] += rng.normal(0.0, 0.2, kernel9.N_STATE9)
        x[kernel9_open.I_CLOCK9] = model.fill_end + rng.uniform(0.0, 3.0)
        np.testing.assert_array_equal(model.rhs(0.0, x)[: kernel9.N_STATE9], free.rhs(0.0, x[: kernel9.N_STATE9]))
    np.testing.assert_allclose(np.sort_complex(model.modes()), np.sort_complex(free.modes()), rtol=1e-9, atol=1e-9)


def test_two_body_vertical_opening_is_the_axial_one():
    """Straight down at zero incidence with the joint straight, both bodies move as one: the axial Eq. (1),
    for the speed, to the two integrations' errors (1e-8 of V_s; see the 6-DoF test's bound)."""
    params = _params9()
    model = TwoBodyInflatingModel(params)
    x0 = model.initial_state({"w": 30.0, "h": 2000.0})
    tr = simulate(model, x0, duration=1.5, dt=0.01, rtol=1e-11, atol=1e-11)
    _, ct = model.aero.coefficients(0.0)
    infl = InflatingParachute.from_rigid(params.rigid(), fill_time=0.5, fill_exponent=2.0).axial_inflation(ct * params.area)
    ax = opening_load(params.mass, 30.0, infl, params.density, gravity=params.gravity, duration=1.5, rtol=1e-11)
    w = tr.solution.sol(ax.time)[2]
    assert np.max(np.abs(w - ax.speed)) < 1e-8 * 30.0


def test_two_body_compiled_path_agrees_with_the_reference_path():
    pytest.importorskip("numba")
    model = TwoBodyInflatingModel(_params9())
    x0 = _swinging_start(model)
    p, _, _ = model.pack()
    assert p[0] == kernel9_open.KERNEL_ID and entry_of(model.params).name == "two-body-inflating"
    assert params_class(["fill_time", "confluence"]) is TwoBodyInflatingParachute
    ref = simulate(model, x0, duration=1.0, dt=0.05, rtol=1e-10, atol=1e-10)
    com = simulate(model, x0, duration=1.0, dt=0.05, rtol=1e-10, atol=1e-10, method="compiled")
    scale = np.maximum(np.abs(ref.x).max(axis=0), 1.0)
    assert np.all(np.abs(com.x - ref.x) / scale < 1e-6)
    frame = com.to_frame()
    assert list(frame.columns[-3:]) == ["t_open", "drag_area_ratio", "apparent_mass_ratio"]


def test_two_body_bad_inputs_name_the_field():
    with pytest.raises(ValueError, match="fill_time must be > 0"):
        _params9(fill_time=0.0)
    with pytest.raises(ValueError, match="disreef_time must be >= reef_fill_time"):
        _params9(reef_ratio=0.3, reef_fill_time=0.4, disreef_time=0.2, fill_exponent=1.5)
    with pytest.raises(TypeError, match="needs a TwoBodyInflatingParachute"):
        TwoBodyInflatingModel(BASE9)


def test_energy_and_loads_follow_the_growth():
    """The model's energy and loads use the tensor and drag area grown to the state's clock."""
    model = InflatingModel(_params())
    rigid = RigidModel(BASE)
    x = np.append(model.initial_state({"u": 3.0, "w": 30.0, "q": 0.2, "h": 100.0})[:12], 0.0)
    nu = x[:6]
    assert model.energy(x) == pytest.approx(0.5 * nu @ model.rigid @ nu, rel=1e-14)  # closed: no air
    x[12] = 10.0
    assert model.energy(x) == pytest.approx(rigid.energy(x[:12]), rel=1e-14)
    f_closed = model.loads(np.append(x[:12], 0.0), 1.2, 9.8)[0]
    np.testing.assert_allclose(f_closed, [-BASE.mass * 9.8 * np.sin(x[7]), 0.0, BASE.mass * 9.8 * np.cos(x[7])], atol=1e-9)
    for a, b in zip(model.loads(x, 1.2, 9.8), rigid.loads(x[:12], 1.2, 9.8)):
        np.testing.assert_array_equal(a, b)
