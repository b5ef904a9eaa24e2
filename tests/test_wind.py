"""A steady wind as an environment input: the derivation, Galilean invariance, both paths, the drift."""

import numpy as np
import pytest

from parachute.analysis import linear
from parachute.analysis.symbolic import wind as symbolic_wind
from parachute.core import kernel
from parachute.integrate.simulate import simulate
from parachute.model.dynamics import Model, euler_to_dcm, pack_params
from parachute.model.environment import Environment, Wind
from parachute.systems.presets import get_preset

from _bounds import assert_within_global_error, eval_tol

SHEAR = Wind((0.0, 500.0, 1500.0), (2.0, 6.0, 14.0), (-1.0, 3.0, -4.0))


def _models(wind, name="baseline"):
    pr = get_preset(name)
    env = pr.environment(pr.params)
    return pr, pr.model(pr.params, None, env), pr.model(pr.params, None, env.with_wind(wind))


def _ground_start(x_air, wind):
    """The state whose velocity relative to the air is ``x_air``'s: ν = ν_r + Rᵀ W(h)."""
    wn, we, _, _ = wind.at(x_air[kernel.I_H])
    x = np.array(x_air, dtype=float)
    x[:3] += euler_to_dcm(*x[6:9]).T @ np.array([wn, we, 0.0])
    return x


def _air_relative(traj, wind):
    """The speeds relative to the air, the attitude and rates, and the track less the wind's drift."""
    out = np.array(traj.x[:, :12], dtype=float)
    for i, s in enumerate(traj.x):
        wn, we, _, _ = wind.at(s[kernel.I_H])
        out[i, :3] = kernel.air_velocity(s, wn, we)
    out[:, kernel.I_NORTH] -= wind.north[0] * traj.t
    out[:, kernel.I_EAST] -= wind.east[0] * traj.t
    return out


def test_the_derivation_is_galilean():
    """Symbolically: a uniform wind gives, relative to the air, the still-air equations exactly."""
    assert all(e == 0 for e in symbolic_wind.wind_galilean_residual())


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_kernel_is_the_derivation(seed):
    """kernel.rhs_wind against the accelerations solved from the two impulses' equations (sympy).

    Both solve the 6x6 mass matrix: the bound is :func:`_bounds.eval_tol` with its condition number.
    """
    pr = get_preset("baseline")
    pk = pack_params(pr.params)
    rng = np.random.default_rng(seed)
    x = rng.normal(size=12)
    x[:3] *= 5.0
    x[2] += 20.0
    x[kernel.I_H] = 800.0
    wind = (rng.normal() * 8, rng.normal() * 8, rng.normal() * 0.02, rng.normal() * 0.02)
    out = np.empty(12)
    kernel.rhs_wind(x, pk, 1.1, 9.8, 0.3, 0.7, *wind, out)
    cond = np.linalg.cond(Model(pr.params).mass_matrix(1.1))
    assert symbolic_wind.wind_rhs_gap(x, pk, 1.1, 9.8, 0.3, 0.7, wind) <= eval_tol(out[:6], cond)


def test_calm_wind_is_still_air_bit_for_bit():
    """A calm Wind packs the six numbers alone and flies the still-air equations, to the bit."""
    pr, m0, m1 = _models(Wind.uniform(0.0, 0.0))
    x0 = m0.initial_state(pr.initial, {"q": 0.1})
    assert m1.pack()[2].shape == (kernel.N_ENV,)
    np.testing.assert_array_equal(m0.pack()[2], m1.pack()[2])
    np.testing.assert_array_equal(m0.rhs(0.0, x0), m1.rhs(0.0, x0))
    assert m1.pack()[2].shape == (kernel.N_ENV,)
    windy = Environment.constant(1.2, 9.8).with_wind(SHEAR)
    assert windy.packed().shape == (kernel.N_ENV + 1 + 3 * 3,)
    assert windy.scaled(2.0).wind is SHEAR


@pytest.mark.parametrize("method", ["DOP853", "compiled"])
def test_a_uniform_wind_is_the_calm_motion_relative_to_the_air(method):
    """Galilean invariance: in a uniform W the air-relative state is the calm run's and the track the
    calm track plus W t, within the global error of the calm run at the same tolerance."""
    wind = Wind.uniform(6.0, -4.0)
    pr, m0, m1 = _models(wind)
    x_air = m0.initial_state(pr.initial, {"p": 0.1, "psi_deg": 30.0})
    kw = dict(ground=False, method=method)
    calm = simulate(m0, x_air, 20.0, 0.5, rtol=1e-8, atol=1e-8, **kw)
    truth = simulate(m0, x_air, 20.0, 0.5, rtol=1e-12, atol=1e-12, **kw)
    windy = simulate(m1, _ground_start(x_air, wind), 20.0, 0.5, rtol=1e-8, atol=1e-8, **kw)
    assert_within_global_error(_air_relative(windy, wind), calm.x, truth.x, f"Galilean, {method}")
    # and the wind does move the ground track, by W t = 120 m north here
    assert windy.x[-1, kernel.I_NORTH] - calm.x[-1, kernel.I_NORTH] > 100.0


def test_compiled_path_matches_the_reference_in_a_shear():
    """The compiled evaluate carries the wind block: both paths within the global error."""
    pr, _, m1 = _models(SHEAR)
    x0 = _ground_start(m1.initial_state(pr.initial, {"q": 0.1}), SHEAR)
    a = simulate(m1, x0, 30.0, 0.5, rtol=1e-8, atol=1e-8, ground=False, method="compiled")
    b = simulate(m1, x0, 30.0, 0.5, rtol=1e-8, atol=1e-8, ground=False, method="DOP853")
    truth = simulate(m1, x0, 30.0, 0.5, rtol=1e-12, atol=1e-12, ground=False, method="DOP853")
    assert_within_global_error(a.x, b.x, truth.x, "compiled against reference, shear")


def test_a_shear_drifts_with_the_wind_at_its_altitude():
    """Under a linear shear W' the system lags the local wind by the relaxation time V/g times the
    wind's rate along the path, (V/g) W' |h'|: for a vertical descent exactly (the apparent mass
    cancels in the steady lag), for Eaton's glide (baseline, which meets the relative wind at
    its trim angle) 0.86 of it; and the lag is linear in the shear."""
    lags = []
    for shear in (0.005, 0.01):
        wind = Wind((0.0, 2000.0), (0.0, 2000.0 * shear), (0.0, 0.0))
        pr, m0, m1 = _models(wind)
        x_air = m0.initial_state(pr.initial)
        calm = simulate(m0, x_air, 40.0, 0.5, rtol=1e-10, atol=1e-10, ground=False, method="compiled")
        windy = simulate(m1, _ground_start(x_air, wind), 40.0, 0.5, rtol=1e-10, atol=1e-10, ground=False,
                         method="compiled")  # fmt: skip
        s_calm, s_wind = calm.x[-1], windy.x[-1]
        v_calm = euler_to_dcm(*s_calm[6:9]) @ s_calm[:3]
        v_wind = euler_to_dcm(*s_wind[6:9]) @ s_wind[:3]
        lag = v_wind[0] - wind.at(s_wind[kernel.I_H])[0] - v_calm[0]
        speed = float(np.linalg.norm(s_calm[:3]))
        bound = speed / pr.params.gravity * shear * abs(v_calm[2])
        assert 0.5 * bound < lag <= bound, (shear, lag, bound)
        lags.append(lag)
    # linear in the shear: the glide's drag is quadratic in the air-relative velocity, so the
    # next term is of relative size lag / V (twice the shear: 2 lag / V on the ratio 2)
    assert abs(lags[1] / lags[0] - 2.0) < 2.0 * 2.0 * lags[1] / speed


def test_complex_step_jacobian_in_a_wind():
    """The complex step goes through the wind (the altitude column too) and matches central differences."""
    pr, _, m1 = _models(SHEAR)
    x0 = _ground_start(m1.initial_state(pr.initial, {"q": 0.1, "p": 0.05}), SHEAR)
    x0[kernel.I_H] = 700.0
    jac = np.empty((12, 12))
    for j in range(12):
        xc = x0.astype(complex)
        xc[j] += 1e-30j
        jac[:, j] = np.imag(m1.rhs(0.0, xc)) / 1e-30
    h = 1e-6 * np.maximum(np.abs(x0), 1.0)
    fd = np.column_stack([(m1.rhs(0.0, x0 + h[j] * np.eye(12)[j]) - m1.rhs(0.0, x0 - h[j] * np.eye(12)[j]))
                          / (2 * h[j]) for j in range(12)])  # fmt: skip
    # central differences: truncation ~ h^2 f''' and rounding ~ eps |f| / h
    f_scale = np.abs(m1.rhs(0.0, x0)).max()
    np.testing.assert_allclose(jac, fd, atol=1e4 * np.finfo(float).eps * f_scale / 1e-6 + 1e-6)
    assert np.abs(jac[:3, kernel.I_H]).max() > 1e-5  # the shear makes the altitude enter the dynamics
    idx = [m1.state_names.index(n) for n in m1.dynamic_states]
    np.testing.assert_array_equal(linear.jacobian(m1, x0), jac[np.ix_(idx, idx)])


@pytest.mark.parametrize("args,field", [
    (((0.0, 100.0, 50.0), (1.0, 2.0, 3.0), (0.0, 0.0, 0.0)), "altitude"),
    (((0.0, 0.0), (1.0, 2.0), (0.0, 0.0)), "altitude"),
    (((0.0,), (float("nan"),), (0.0,)), "north"),
    (((0.0,), (1.0,), (float("inf"),)), "east"),
    (((0.0, 1.0), (1.0,), (0.0, 0.0)), "north"),
    (((), (), ()), "altitude"),
    ((("a",), (1.0,), (0.0,)), "altitude"),
])  # fmt: skip
def test_bad_wind_is_refused_naming_the_field(args, field):
    """Non-monotonic knots, non-finite values, mismatched lengths and non-numbers name the field."""
    with pytest.raises(ValueError, match=f"wind {field}"):
        Wind(*args)


def test_environment_refuses_a_wind_that_is_not_one():
    """Environment's wind must be a Wind."""
    with pytest.raises(ValueError, match="wind must be"):
        Environment.constant(1.2, 9.8).with_wind((5.0, 0.0))


def test_two_body_model_refuses_a_wind():
    """The two-body kernel carries no wind yet: it says so, naming the field."""
    pr = get_preset("baseline-9dof")
    env = pr.environment(pr.params).with_wind(Wind.uniform(3.0, 0.0))
    with pytest.raises(ValueError, match="environment.wind: the two-body model"):
        pr.model(pr.params, None, env)


def test_the_wind_profile_is_piecewise_linear():
    """wind_at: the knots' values, linear between, constant beyond, the slope of the segment above a knot."""
    np.testing.assert_allclose(SHEAR.at(250.0), (4.0, 1.0, 4.0 / 500.0, 4.0 / 500.0))
    np.testing.assert_allclose(SHEAR.at(500.0), (6.0, 3.0, 8.0 / 1000.0, -7.0 / 1000.0))
    np.testing.assert_allclose(SHEAR.at(-10.0), (2.0, -1.0, 0.0, 0.0))
    np.testing.assert_allclose(SHEAR.at(9000.0), (14.0, -4.0, 0.0, 0.0))
    np.testing.assert_allclose(Wind.uniform(3.0, -2.0).at(123.0), (3.0, -2.0, 0.0, 0.0))


def _cli(capsys, *argv):
    from parachute.cli.app import main

    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_cli_simulate_in_a_uniform_wind_drifts_the_track(capsys, tmp_path):
    """``simulate --wind N,E``: the ground track is the calm one plus W t (Galilean), the start drifting with it."""
    import pandas as pd

    calm, windy = tmp_path / "calm.csv", tmp_path / "windy.csv"
    rc, _, _ = _cli(capsys, "simulate", "--duration", "10", "--dt", "0.5", "--out", str(calm))
    assert rc == 0
    rc, out, _ = _cli(capsys, "simulate", "--duration", "10", "--dt", "0.5", "--wind", "5,-2", "--out", str(windy))
    assert rc == 0 and "in a wind of 5 m/s north, -2 m/s east" in out.splitlines()[0]
    a, b = pd.read_csv(calm), pd.read_csv(windy)
    # the air-relative motion is the calm one: each run is within DOP853's global error at rtol 1e-9 of
    # positions of ~100 m (~1e-6 with _bounds' factor 10); 1e-4 m is a hundred times that
    drift_n = (b["north"] - a["north"]).to_numpy()
    drift_e = (b["east"] - a["east"]).to_numpy()
    np.testing.assert_allclose(drift_n, 5.0 * a["t"].to_numpy(), atol=1e-4)
    np.testing.assert_allclose(drift_e, -2.0 * a["t"].to_numpy(), atol=1e-4)
    np.testing.assert_allclose(b["h"], a["h"], atol=1e-4)


def test_cli_wind_profile_files(capsys, tmp_path):
    """A CSV and a TOML profile give the same run; a bad profile is exit 2 naming the field, and nothing is written."""
    csv, toml = tmp_path / "w.csv", tmp_path / "w.toml"
    csv.write_text("altitude,north,east\n0,1,0\n1000,8,-2\n")
    toml.write_text("[wind]\naltitude = [0, 1000]\nnorth = [1, 8]\neast = [0, -2]\n")
    outs = []
    for f in (csv, toml):
        rc, out, _ = _cli(capsys, "simulate", "--duration", "3", "--dt", "0.5", "--wind", str(f), "--json")
        assert rc == 0
        outs.append(out)
    assert outs[0] == outs[1]
    bad = tmp_path / "bad.csv"
    bad.write_text("altitude,north,east\n100,1,0\n0,8,-2\n")
    out_file = tmp_path / "never.csv"
    for wind, words in ((str(bad), "wind altitude knots must be strictly increasing"), ("5,x", "--wind east"),
                        ("5", "--wind expects NORTH,EAST"), (str(tmp_path / "none.csv"), "no file")):  # fmt: skip
        rc, _, err = _cli(capsys, "simulate", "--duration", "3", "--wind", wind, "--out", str(out_file))
        assert rc == 2 and words in err, err
        assert not out_file.exists()
    rc, _, err = _cli(capsys, "simulate", "--preset", "baseline-9dof", "--duration", "3", "--wind", "5,0")
    assert rc == 2 and "--wind: environment.wind: the two-body model carries no wind" in err


# ------------------------------------------------------------------ the descent fit's wind input
def _descent_truth(wind, cds=0.55, mass=17.2, h0=4000.0, duration=60.0, fs=20.0):
    """A point mass flown in ``wind`` by an independent vector integration (rtol 1e-12): its altitude."""
    from scipy.integrate import solve_ivp

    from parachute.model.environment import ExponentialAtmosphere

    atm, g = ExponentialAtmosphere(1.225, 8500.0, "test"), 9.80665
    t = np.arange(int(round(duration * fs)) + 1) / fs
    v0 = np.sqrt(2 * mass * g / (atm.density(h0) * cds))

    def f(_, y):
        wn, we, _, _ = wind.at(y[0])
        rel = np.array([y[2] - wn, y[3] - we, y[1]])  # north, east, down
        drag = 0.5 * atm.density(y[0]) * cds * np.linalg.norm(rel) * rel / mass
        return [-y[1], g - drag[2], -drag[0], -drag[1]]

    wn0, we0, _, _ = wind.at(h0)
    sol = solve_ivp(f, (0.0, t[-1]), [h0, v0, wn0, we0], t_eval=t, rtol=1e-12, atol=1e-9, method="DOP853")
    return atm, t, sol.y[0]


def _baro(t, z):
    import pandas as pd
    from types import SimpleNamespace

    return SimpleNamespace(tables={"baro": pd.DataFrame({"altitude": z}, index=pd.Index(t, name="t"))})


def test_descent_sensitivities_in_a_wind_match_finite_differences(monkeypatch):
    """fly_wind's hand-written Jacobian: its dh/dtheta and dV/dtheta against central differences.

    Steps of 1e-5 of each parameter err by O(1e-10) of the curvature.  The sensitivities are
    integrated beside the state, to the fit's atol 1e-9 each: at 800 samples that alone leaves
    ~1e-5 of the small mass column, so the check runs at rtol 1e-13, atol 1e-12 (a wrong
    Jacobian term is off by its own size, not by the tolerance): agreement to 1e-6 of the largest.
    """
    from parachute.model.environment import EARTH_GRAVITY, ExponentialAtmosphere
    from parachute.studies.descent import fit as dfit

    monkeypatch.setattr(dfit, "_RTOL", 1e-13)
    monkeypatch.setattr(dfit, "_ATOL", 1e-12)

    wind = Wind((0.0, 2000.0, 4500.0), (0.0, 60.0, 20.0), (0.0, -45.0, 10.0))  # no knot in 2.9-4 km
    env = dfit.DescentEnvironment(ExponentialAtmosphere(1.225, 8500.0, "test"), EARTH_GRAVITY, 3000.0, 4200.0)
    t = np.arange(801) / 20.0
    theta = np.array([0.55, 4000.0, 27.0])
    _, _, s_h, s_v = dfit.fly_wind(t, theta, 17.2, 17.3, env, wind, mass_column=True)
    for j in range(4):
        step = 1e-5 * (abs(theta[j]) if j < 3 else 17.3)
        args = []
        for sign in (1, -1):
            th, inertial = theta.copy(), 17.3
            if j < 3:
                th[j] += sign * step
            else:
                inertial += sign * step
            args.append(dfit.fly_wind(t, th, 17.2, inertial, env, wind))
        for k, sens in ((0, s_h), (1, s_v)):
            fd = (args[0][k] - args[1][k]) / (2 * step)
            np.testing.assert_allclose(sens[:, j], fd, rtol=0, atol=1e-6 * np.abs(fd).max() + 1e-9)


def test_a_uniform_wind_leaves_the_drag_area_alone():
    """Galilean again: in a uniform wind the point mass drifts with the air and the fit is the still-air one."""
    atm, t, z = _descent_truth(Wind.uniform(0.0, 0.0))
    calm = descent_fit(_baro(t, z), atm)
    windy = descent_fit(_baro(t, z), atm, wind=Wind.uniform(12.0, -7.0))
    assert windy.wind is not None and calm.wind is None
    # the same residuals to the integrations' 1e-10 of 4 km: the optimum moves by far less than 1e-8
    assert windy.drag_area == pytest.approx(calm.drag_area, rel=1e-8)


def test_a_strong_shear_biases_the_still_air_fit_and_the_wind_input_removes_it():
    """A descent flown in a strong shear (50 m/s per km): fitted with the wind as input it gives back the
    drag area; without it the drag area is off by about (V W' / g)^2 of itself, which the wind input removes."""
    wind = Wind((0.0, 4500.0), (0.0, 225.0), (0.0, 0.0))
    atm, t, z = _descent_truth(wind)
    windy = descent_fit(_baro(t, z), atm, wind=wind)
    calm = descent_fit(_baro(t, z), atm)
    # noise-free, as test_descent's still-air check: the integrations hold 1e-10 of 4 km
    assert windy.drag_area == pytest.approx(0.55, rel=1e-7)
    v = float(np.mean(calm.rate))
    expected = (v * 0.05 / 9.80665) ** 2  # the lag (V/g) W' V over V, squared
    bias = abs(calm.drag_area / 0.55 - 1)
    assert 0.2 * expected < bias < 5 * expected, (bias, expected)


def descent_fit(phase, atm, **kw):
    from parachute.studies.descent import drag_area_fit

    return drag_area_fit(phase, 17.2, atmosphere=atm, **kw)


def test_the_fit_refuses_a_wind_that_is_not_one():
    """drag_area_fit's wind must be a Wind or a WindProfile: the error names it."""
    atm, t, z = _descent_truth(Wind.uniform(0.0, 0.0), duration=5.0)
    with pytest.raises(ValueError, match="wind must be"):
        descent_fit(_baro(t, z), atm, wind=(3.0, 0.0))


def test_compiled_path_refuses_a_wind_for_another_kernel():
    """A packed wind block reaches the compiled evaluate: any kernel but the 6-DoF's refuses it."""
    from parachute.integrate import fast
    from parachute.integrate.simulate import preset_model

    pr = get_preset("baseline-9dof")
    m = preset_model(pr)
    p, ap, ep = m.pack()
    ep = np.concatenate([ep, Wind.uniform(5.0, 0.0).packed()])
    with pytest.raises(ValueError, match="a wind is carried by the 6-DoF kernel only"):
        fast.solve_one(m.initial_state(pr.initial), p, ap, ep, 1.0, 0.5)


def test_a_zero_padded_environment_row_is_calm():
    """Rows of one batch padded to the longest (a windy row beside calm ones): a calm row's zeros
    after the six (n = 0 knots) fly still air, to the bit."""
    from parachute.integrate import fast

    pr, m0, _ = _models(SHEAR)
    p, ap, ep = m0.pack()
    x0 = m0.initial_state(pr.initial, {"q": 0.1})
    a = fast.solve_one(x0, p, ap, ep, 5.0, 0.5)
    b = fast.solve_one(x0, p, ap, np.concatenate([ep, np.zeros(10)]), 5.0, 0.5)
    np.testing.assert_array_equal(a[1], b[1])


def test_impulse_and_energy_take_the_fluid_relative_to_the_air():
    """In a uniform W the fluid's impulse is of ν_r, the body's of ν = ν_r + Rᵀ W: the total is the
    calm one at ν_r plus m W (B's upper-left block is m I), and the energy's fluid share is unchanged."""
    wind = Wind.uniform(6.0, -4.0)
    pr, m0, m1 = _models(wind)
    x_air = m0.initial_state(pr.initial, {"p": 0.1, "psi_deg": 30.0, "theta_deg": 10.0})
    x = _ground_start(x_air, wind)
    mass = pr.params.mass
    # a few products of numbers below 1e4 kg m/s: 1e-9 relative bounds their rounding
    np.testing.assert_allclose(m1.impulse_ned(x), m0.impulse_ned(x_air) + mass * np.array([6.0, -4.0, 0.0]),
                               rtol=1e-9, atol=1e-9)  # fmt: skip
    rho, _ = m0.environment.at(x[kernel.I_H])
    fluid = 0.5 * x_air[:6] @ (rho * m0.apparent_per_density) @ x_air[:6]
    body = 0.5 * x[:6] @ m0.rigid @ x[:6]
    assert m1.energy(x) == pytest.approx(body + fluid, rel=1e-12)
    # calm air: ½ νᵀ M ν as before, to the bit
    assert m0.energy(x_air) == 0.5 * x_air[:6] @ m0.mass_matrix(rho) @ x_air[:6]
