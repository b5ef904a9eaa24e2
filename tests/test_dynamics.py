"""Kirchhoff's equations: invariants, the reduction to Eqs. (7)-(8), kinematics."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from parachute.model.aero import NoAero
from parachute.core import kernel
from parachute.model.dynamics import DYNAMIC_STATES, IDX, Model, euler_to_dcm, pack_params
from parachute.model.environment import ConstantDensity, ConstantGravity, Environment
from parachute.model.inertia import apparent_terms
from parachute.systems.presets import BASELINE, MARS_RINGSAIL
from parachute.integrate.simulate import simulate
from parachute.analysis.symbolic import SYMBOLS, paper_eq7_8

angles = st.floats(-1.2, 1.2)


def test_the_state_is_speeds_then_coordinates():
    """pydy's words for the layout: N_U speeds u, then N_Q coordinates q, whose rates are linear in u."""
    assert kernel.N_U + kernel.N_Q == kernel.N_STATE == 12
    assert kernel.SPEEDS + kernel.COORDINATES == kernel.STATE
    assert kernel.N_DYNAMIC == len(DYNAMIC_STATES) == kernel.N_U + 3  # the old name, kept for one release
    rng = np.random.default_rng(3)
    params = pack_params(BASELINE)
    for _ in range(5):
        x = np.zeros(kernel.N_STATE)
        x[kernel.N_U :] = rng.uniform(-1.2, 1.2, kernel.N_Q)  # attitude within |theta| < 90 deg
        x[kernel.I_H] = 100.0
        at_rest = np.empty(kernel.N_STATE)
        kernel.rhs(x, params, 1.0, 0.0, 0.0, 0.0, at_rest)
        np.testing.assert_array_equal(at_rest[kernel.N_U :], 0.0)  # no speed, no coordinate moves
        x[: kernel.N_U] = rng.uniform(-2.0, 2.0, kernel.N_U)
        once, twice = np.empty(kernel.N_STATE), np.empty(kernel.N_STATE)
        kernel.rhs(x, params, 1.0, 0.0, 0.0, 0.0, once)
        x[: kernel.N_U] *= 2.0
        kernel.rhs(x, params, 1.0, 0.0, 0.0, 0.0, twice)
        np.testing.assert_allclose(twice[kernel.N_U :], 2.0 * once[kernel.N_U :], rtol=1e-13, atol=0.0)


def euler_rates(p, q, r, phi, theta):
    """Euler-angle rates from the shared kernel (no loads needed for rows 6-8)."""
    x = np.zeros(12)
    x[3:8] = [p, q, r, phi, theta]
    x[2] = 1.0
    out = np.empty(12)
    kernel.rhs(x, pack_params(BASELINE), 1.0, 0.0, 0.0, 0.0, out)
    return out[6:9]


def _free_model(params):
    env = Environment(ConstantDensity(params.density), ConstantGravity(0.0))
    return Model(params, NoAero(), env)


@pytest.mark.parametrize("params", [BASELINE, MARS_RINGSAIL], ids=["baseline", "mars"])
def test_energy_and_impulse_conserved_without_loads(params):
    """Aerodynamics and gravity off: T = ½ νᵀMν and the NED impulse stay constant."""
    model = _free_model(params.replace(density=1.0))
    x0 = np.zeros(12)
    x0[:6] = [3.0, -1.0, 8.0, 0.3, -0.2, 0.5]
    x0[6:9] = [0.2, 0.1, -0.3]
    x0[11] = 1000.0
    tr = simulate(model, x0, duration=200.0, dt=1.0, rtol=1e-11, atol=1e-11, ground=False)
    e = np.array([model.energy(x) for x in tr.x])
    p = np.array([model.impulse_ned(x) for x in tr.x])
    # DOP853 is not symplectic: invariants drift by its global error, up to rtol = 1e-11 of
    # the state per step over the few hundred steps of 200 s: ~1e-9, 1e-8 with margin; the
    # NED impulse also carries the attitude's error (the impulse rotated by the integrated
    # Euler angles, whose error grows with the rates over the run): 1e-7
    assert np.ptp(e) / e[0] < 1e-8
    assert np.max(np.ptp(p, axis=0)) / np.linalg.norm(p[0]) < 1e-7


def _numeric_eq7_8(params, x, nudot):
    """Eqs. (7)-(8) with the errata corrected, evaluated numerically."""
    t = apparent_terms(params)
    subs = {
        SYMBOLS["m"]: params.mass, SYMBOLS["A_11"]: t.a11, SYMBOLS["A_33"]: t.a33,
        SYMBOLS["A_55"]: t.a55, SYMBOLS["A_15"]: t.a15, SYMBOLS["K_1"]: params.k1,
        SYMBOLS["I_xx"]: params.ixx, SYMBOLS["I_yy"]: params.iyy, SYMBOLS["I_zz"]: params.izz,
    }  # fmt: skip
    for name, val in zip("uvwpqr", x[:6]):
        subs[SYMBOLS[name]] = val
    for name, val in zip(["\\dot{u}", "\\dot{v}", "\\dot{w}", "\\dot{p}", "\\dot{q}", "\\dot{r}"], nudot):
        subs[SYMBOLS[name]] = val
    return np.array([float(e.subs(subs)) for e in paper_eq7_8(corrected=True)])


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(-5, 5), min_size=6, max_size=6), angles, angles)
def test_model_satisfies_corrected_eq7_8(nu, phi, theta):
    """The 6x6 Kirchhoff model reproduces Eqs. (7)-(8) (errata corrected) with the loads."""
    params = BASELINE.replace(k15=0.02)
    model = Model(params)
    x = np.zeros(12)
    x[:6] = nu
    x[2] += 8.0
    x[6], x[7] = phi, theta
    xdot = model.rhs(0.0, x)
    force, moment = model.loads(x, params.density, params.gravity)
    lhs = _numeric_eq7_8(params, x, xdot[:6])
    # Eqs. (7)-(8) evaluated term by term against the kernel's mass-matrix solve: the solve
    # loses cond(M) eps (about 1e5 eps for these inertias), the terms are up to ~1e4 N:
    # 1e-9 relative and 1e-8 N absolute bound both
    np.testing.assert_allclose(lhs, np.r_[force, moment[:2]], rtol=1e-9, atol=1e-8)
    # and the yaw equation the paper omits: I_zz r_dot = 0 for an axisymmetric system
    assert xdot[IDX["r"]] == pytest.approx(0.0, abs=1e-12)


def test_printed_eq7_8_are_wrong_in_the_ur_terms():
    """As printed, Eq. (7) row 2 and Eq. (8) row 1 differ from Kirchhoff by the u r terms."""
    from parachute.analysis.symbolic import eq7_8_errata

    err = eq7_8_errata()
    m, a11, k1, a15 = (SYMBOLS[n] for n in ("m", "A_11", "K_1", "A_15"))
    u, r = SYMBOLS["u"], SYMBOLS["r"]
    assert set(err) == {"F_y", "M_x", "N"}
    assert sp.simplify(err["F_y"] - 2 * (m + a11) * u * r) == 0
    assert sp.simplify(err["M_x"] + 2 * (k1 + a15) * u * r) == 0


@settings(max_examples=50, deadline=None)
@given(angles, angles, st.floats(-3.1, 3.1))
def test_dcm_matches_scipy_zyx(phi, theta, psi):
    r = Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix()
    # unit-sized entries, products of three sines/cosines each: ~10 eps; 1e-14 is 45 eps
    np.testing.assert_allclose(euler_to_dcm(phi, theta, psi), r, atol=1e-14)


@settings(max_examples=30, deadline=None)
@given(angles, angles, st.floats(-3.1, 3.1), st.lists(st.floats(-1, 1), min_size=3, max_size=3))
def test_euler_rates_match_rotation_derivative(phi, theta, psi, w):
    """d/dt of the DCM equals R [ω]x for the Euler rates of euler_rates."""
    rates = euler_rates(*w, phi, theta)
    h = 1e-6
    r0 = euler_to_dcm(phi, theta, psi)
    r1 = euler_to_dcm(phi + h * rates[0], theta + h * rates[1], psi + h * rates[2])
    r_m = euler_to_dcm(phi - h * rates[0], theta - h * rates[1], psi - h * rates[2])
    rdot = (r1 - r_m) / (2 * h)
    wx = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    # central difference: truncation h^2 |R'''| / 6 and rounding eps / h, for unit-sized R
    np.testing.assert_allclose(rdot, r0 @ wx, atol=1e-7)


def test_euler_rates_linearize_to_eqs38_40():
    th0 = 0.3
    p, r = 1e-3, 2e-3
    rates = euler_rates(p, 0.0, r, 0.0, th0)
    # at φ = q = 0 the kinematics reduce exactly to Eqs. (38)-(40): the same few
    # operations, a few eps apart (1e-14)
    assert rates[0] == pytest.approx(p + r * np.tan(th0), rel=1e-14)
    assert rates[2] == pytest.approx(r / np.cos(th0), rel=1e-14)


def test_gravity_moment_and_altitude_rate(baseline):
    model = Model(baseline)
    x = np.zeros(12)
    x[IDX["theta"]] = 0.2
    x[IDX["w"]] = 5.0
    f, m = model.loads(x, baseline.density, baseline.gravity)
    # closed forms of one product each, against the kernel's few operations: a few eps (1e-14)
    assert m[1] == pytest.approx(-baseline.z_cg * baseline.mass * baseline.gravity * np.sin(0.2), rel=1e-14)
    # w along a pitched-forward body axis: h falls at w cos(theta)
    assert model.rhs(0, x)[IDX["h"]] == pytest.approx(-5.0 * np.cos(0.2), rel=1e-14)


def test_model_rejects_non_positive_definite(baseline):
    with pytest.raises(ValueError, match="positive definite"):
        Model(baseline.replace(ixx=10.0, iyy=10.0))


def test_environment_models():
    """ISA (ICAO 1993): 1.225 kg/m^3 at sea level, 0.3639 at 11 km geopotential; Mars fact sheet."""
    from parachute.model.environment import (
        MARS_ATMOSPHERE, MARS_GRAVITY, EarthStandardAtmosphere, ExponentialAtmosphere,
    )  # fmt: skip

    isa = EarthStandardAtmosphere()
    assert isa.density(0.0) == pytest.approx(1.225, abs=5e-4)
    r0 = 6_356_766.0  # ISA Earth radius for geopotential altitude
    assert isa.density(11_000.0 * r0 / (r0 - 11_000.0)) == pytest.approx(0.3639, abs=5e-5)
    with pytest.raises(ValueError, match="outside the ISA range"):
        isa.density(1e6)
    assert MARS_ATMOSPHERE.density(0.0) == 0.020
    # one scale height down: exp(-1), a few eps (1e-14)
    assert MARS_ATMOSPHERE.density(11_100.0) == pytest.approx(0.020 / np.e, rel=1e-14)
    assert MARS_GRAVITY.acceleration(0.0) == pytest.approx(3.728, abs=1e-3)  # fact sheet: 3.71-3.73
    with pytest.raises(ValueError, match="scale_height must be > 0"):
        ExponentialAtmosphere(1.0, 0.0)
    with pytest.raises(ValueError, match="rho must be > 0"):
        ConstantDensity(0.0)


# ---------------------------------------------------------------- the model protocol (issue 21)
from parachute.systems.contract import CONTRACT as _PROTOCOL  # noqa: E402


@pytest.mark.parametrize("name", ["baseline", "mars-ringsail", "eaton-comparison", "baseline-9dof",
                                  "mars-ringsail-9dof"])  # fmt: skip
def test_every_preset_names_a_model_class_with_the_protocol(name):
    from parachute.systems.contract import Capability
    from parachute.systems.presets import get_preset
    from parachute.systems.registry import entry_of, model_class

    pr = get_preset(name)
    assert pr.model is model_class(pr.params)  # the preset's class is the one its parameters register
    missing = [a for a in _PROTOCOL if not hasattr(pr.model, a)]
    assert not missing, missing
    assert entry_of(pr.params).kernel_id == pr.model.kernel_id
    # the capabilities are data, and they say what the model is: a joint has payload columns
    jointed = bool(pr.model.capabilities & Capability.JOINTED)
    assert jointed == name.endswith("-9dof") == bool(pr.model.extra_columns)
    m = pr.model(pr.params)
    p, ap, ep = m.pack()
    assert p[0] == m.kernel_id and np.array_equal(p[1:], m._p)  # the kernel id, then the kernel's own vector
    x0 = m.initial_state(pr.initial)
    assert x0.shape == (len(m.state_names),) and x0[m.state_names.index("h")] == pr.initial["h"]


@pytest.mark.parametrize("name", ["baseline", "baseline-9dof"])
def test_a_glide_start_is_the_models_equilibrium(name):
    """The rates of the dynamic states vanish at the start; the modes are of those states."""
    from parachute.systems.presets import get_preset

    pr = get_preset(name)
    m = pr.model(pr.params)
    x0 = m.initial_state(pr.initial)
    d = m.rhs(0.0, x0)
    dyn = [m.state_names.index(s) for s in m.dynamic_states]
    # bound: the looser of the two glide solvers' acceptance, the free joint's 1e-10 g on every
    # dynamic rate (Eaton's root is refined to adjacent floats, far inside it)
    assert np.max(np.abs(d[dyn])) <= 1e-10 * pr.params.gravity
    np.testing.assert_array_equal(x0[dyn], m.equilibrium().state(h=pr.initial["h"])[dyn])
    assert m.modes().shape == (len(m.dynamic_states),)


def test_the_rigid_start_is_eatons_glide_bit_for_bit():
    from parachute.analysis.equilibrium import eaton_equilibrium
    from parachute.systems.rigid import RigidModel

    x = RigidModel(BASELINE).initial_state({"equilibrium": True, "h": 50.0}, {"theta_deg": 2.0})
    want = eaton_equilibrium(BASELINE).state(h=50.0)
    want[IDX["theta"]] += 2.0 * np.pi / 180
    np.testing.assert_array_equal(x, want)


def test_protocol_refuses_bad_input():
    from parachute.systems.registry import model_class
    from parachute.systems.rigid import RigidModel
    from parachute.systems.presets import get_preset
    from parachute.systems.twobody import TwoBodyModel

    with pytest.raises(ValueError, match="unknown disturbance 'bogus'; known: u, v, w"):
        RigidModel(BASELINE).initial_state({}, {"bogus": 1.0})
    with pytest.raises(ValueError, match="no form of the aerodynamics NoAero"):
        Model(BASELINE, aero=NoAero(BASELINE.alpha_trim_deg * np.pi / 180)).pack()
    with pytest.raises(ValueError, match="the compiled path flies the free joint only"):
        TwoBodyModel(get_preset("baseline-9dof").params, locked=True).pack()
    with pytest.raises(TypeError, match="params must be a Parachute, got str"):
        model_class("baseline")


def test_an_integration_error_names_the_states_it_is_given():
    from parachute.integrate.simulate import IntegrationError

    nine = get_preset_model("baseline-9dof")
    err = IntegrationError("failed", 1.0, np.zeros(len(nine.state_names)), names=nine.state_names)
    assert "e3=0" in str(err) and err.names == nine.state_names
    assert IntegrationError("failed", 1.0, np.zeros(13)).names[-1] == "x12"  # beyond the 12 named states


def get_preset_model(name):
    from parachute.systems.presets import get_preset

    pr = get_preset(name)
    return pr.model(pr.params)
