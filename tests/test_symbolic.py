"""The sympy derivation backs the errata, the lateral proof and the two-body kernel."""

from functools import lru_cache

import numpy as np
import pytest
import sympy as sp

from parachute.analysis import symbolic as sy
from parachute.systems.presets import get_preset
from parachute.systems.twobody import pack_params9


def test_corrected_eq7_8_equal_kirchhoff():
    lhs = sy.kirchhoff_lhs()
    fixed = sy.paper_eq7_8(corrected=True)
    for i in range(5):
        assert sp.expand(lhs[i] - fixed[i]) == 0


def test_cn0_from_equilibrium():
    a11, a33 = sy.SYMBOLS["A_11"], sy.SYMBOLS["A_33"]
    u0, w0, zc = sp.symbols("u_0 w_0 z_CG", real=True)
    assert sp.simplify(sy.equilibrium_cn0_qs() + (a33 - a11) * u0 * w0 / zc) == 0


def test_lateral_null_vector():
    assert all(e == 0 for e in sy.lateral_null_residual())


def test_lateral_trace_factor():
    """trace(A_lat) = w0 (A33 - A11)(Ixx + A55) / (z_CG det): the sign of A33 - A11."""
    a, s = sy.lateral_matrix()
    assert sp.simplify(a.trace() - sy.lateral_trace()) == 0
    k = sy.K1 + sy.A15
    det = (sy.m + sy.A11) * (sy.Ixx + sy.A55) - k**2
    expected = s["w_0"] * (sy.A33 - sy.A11) * (sy.Ixx + sy.A55) / (s["z_CG"] * det)
    assert sp.simplify(sy.lateral_trace() - expected) == 0


def test_lateral_minor_sum_closed_form():
    assert sp.simplify(sy.lateral_minor_sum() - sy.lateral_minor_sum_closed_form()) == 0


def test_lateral_block_determinant_vanishes():
    a, _ = sy.lateral_matrix()
    assert sp.simplify(a.extract([0, 1, 3], [0, 1, 3]).det()) == 0


# --------------------------------------------------------------------------- two bodies
# The derivation of the 9-DoF equations against parachute.core.kernel9 (issue 16).

#: Largest accepted relative gap between sympy's lambdified expressions and the kernel.
#: Both evaluate the same quantities in float by different operation orders; each entry is
#: a sum of up to a few hundred products of O(1) factors (the Hessian of T, Hamel's
#: forcing), so their difference is at most ~1e3 eps of the largest term, and the largest
#: term exceeds the entry by at most ~1e2 (cancellation in the 9 x 9 blocks): 1e3 * 1e2 *
#: eps = 2e-11, hence 1e-11 relative to the entry's scale is the bound.
TWO_BODY_RTOL = 1e-11


def _two_body_cases():
    """(name, kernel parameters, rho, g): presets with A_15 and k varied, and random sets."""
    mars = get_preset("mars-ringsail-9dof").params
    base = get_preset("baseline-9dof").params
    cases = [
        ("mars k15=0.3", mars.replace(k15=0.3, joint_stiffness=300.0, joint_damping=40.0)),
        ("mars k15=-0.4 k=0.5",
         mars.replace(k15=-0.4, ai_scale=0.5, joint_stiffness=1e3, joint_damping=5.0)),
        ("baseline k=0", base.replace(ai_scale=0.0, joint_stiffness=50.0, joint_damping=2.0)),
        ("baseline k15=0.2 k=1.7", base.replace(k15=0.2, ai_scale=1.7)),  # a free joint
    ]
    out = [(name, pack_params9(p), p.density, p.gravity) for name, p in cases]
    rng = np.random.default_rng(9)
    for i in range(2):  # any positive masses and lengths, A_15 of either sign
        pv = rng.uniform(0.2, 5.0, len(sy.TWO_BODY_PARAMS))
        pv[sy.TWO_BODY_PARAMS.index("a_15")] *= (-1) ** i
        out.append((f"random {i}", pv, rng.uniform(0.01, 1.3), rng.uniform(1.0, 10.0)))
    return out


def _random_state(rng, unit=True):
    x = np.zeros(19)
    x[0:3] = rng.normal(0, 20, 3)
    x[3:6] = rng.normal(0, 1, 3)
    x[6:9] = rng.uniform(-1.2, 1.2, 3)
    x[9:12] = rng.normal(0, 100, 3)
    x[12:15] = rng.normal(0, 1, 3)
    e = rng.normal(size=4)
    x[15:19] = e / np.linalg.norm(e) if unit else 2.0 * e
    return x


@lru_cache(maxsize=1)
def _two_body_gaps():
    """Largest gap of each kind over the cases, 4 states each (one with a non-unit quaternion)."""
    rng = np.random.default_rng(16)
    worst = {}
    for name, pv, rho, g in _two_body_cases():
        for k in range(4):
            x = _random_state(rng, unit=k > 0)
            cn, ct = rng.uniform(-1, 1), rng.uniform(0, 1)
            for key, val in sy.two_body_gaps(x, pv, rho, g, cn, ct).items():
                worst[key] = max(worst.get(key, 0.0), val)
    return worst


@pytest.mark.parametrize("key", ["mass_matrix", "forcing", "spring", "power", "energy"])
def test_two_body_kernel_matches_derivation(key):
    """M9 is the Hessian of T; f9 is Hamel's; the spring torque is −∂V/∂δθ; dE/dt is the power."""
    assert _two_body_gaps()[key] < TWO_BODY_RTOL


def test_joint_spring_torque_is_variation_of_potential():
    """−∂V/∂δθ with V = (K_j/2)(3 − tr R12) equals [0; T_J; −R21 T_J] of the kernel."""
    assert all(e == 0 for e in sy.joint_spring_residual())


def test_two_body_mass_matrix_symmetric_and_quadratic():
    mm = sy.two_body_mass_matrix()
    assert mm.is_symmetric()
    nu = [sy.two_body_symbols()[n] for n in "u v w p q r p_2 q_2 r_2".split()]
    assert all(sp.diff(mm, s) == sp.zeros(9, 9) for s in nu)



# --------------------------------------------------------------------------- the inflating canopy
# Kirchhoff's equations with A(t) = s(t) A against parachute.core.kernel_open (issue 36).

#: Largest accepted relative gap between the lambdified derivation and the inflating kernel:
#: each row is a sum of a few dozen products of O(1) factors evaluated in two operation orders,
#: so their difference is at most ~1e2 eps of the largest term (2e-14); 1e-12 leaves a margin.
INFLATING_RTOL = 1e-12


def test_inflating_omitted_term_is_sdot_a_nu():
    """The time-varying tensor adds exactly Mdot nu = sdot A nu to the paper's equations (at the grown tensor)."""
    from parachute.analysis.symbolic import inflating as si

    nu = sp.Matrix([sy.u, sy.v, sy.w, sy.p, sy.q, sy.r])
    a = si.inflating_mass_matrix().diff(si.s)  # dM/ds = A
    assert (sy.omitted_term() - si.s_dot * a * nu).applyfunc(sp.expand) == sp.zeros(6, 1)
    assert sy.omitted_term() != sp.zeros(6, 1)  # it is not zero: the paper does leave it out
    # at s = 1 the mass matrix is the open canopy's
    assert (si.inflating_mass_matrix().subs(si.s, 1) - sy.generalized_mass_matrix()).applyfunc(sp.expand) == sp.zeros(6, 6)


def test_inflating_kernel_matches_the_derivation():
    """The kernel's nu_dot satisfies the derived equations at states inside the fill; without its
    dM/dt nu term it misses them by about sdot A nu (the check can fail)."""
    from parachute.core import kernel, kernel_open
    from parachute.systems.inflating import InflatingModel, InflatingParachute, pack_inflating

    rng = np.random.default_rng(36)
    missed = 0
    base = get_preset("baseline").params.replace(k15=-0.02)  # a coupling A_15 too
    for params in (InflatingParachute.from_rigid(base, fill_time=0.6, fill_exponent=2.0),
                   InflatingParachute.from_rigid(base, fill_time=0.4, fill_exponent=1.5, reef_ratio=0.25,
                                                 reef_fill_time=0.2, disreef_time=0.5)):  # fmt: skip
        pk = pack_inflating(params)
        aero = InflatingModel(params).aero
        for _ in range(5):
            x = np.append(rng.uniform(-1, 1, 12) * [5, 5, 30, 1, 1, 1, 0.5, 0.5, 3, 10, 10, 100],
                          rng.uniform(0.05, 0.85))  # fmt: skip
            cn, ct = aero.coefficients(kernel.total_alpha(x[0], x[1], x[2]))
            rho, g = rng.uniform(0.1, 1.3), rng.uniform(1.0, 10.0)
            assert sy.inflating_gaps(pk, rho, g, cn, ct, x) < INFLATING_RTOL
            off = pk.copy()
            off[kernel_open.I_MASS_RATE_TERM] = 0.0
            _, s, sdot = kernel_open.growth(x[kernel_open.I_CLOCK], pk)
            if sdot > 0.1:
                assert sy.inflating_gaps(off, rho, g, cn, ct, x, rate=sdot) > 1e3 * INFLATING_RTOL
                missed += 1
    assert missed >= 3


def test_two_body_inflating_term_is_the_canopys():
    """In the two-body equations the growing tensor adds sdot rho A nu1 to the canopy's rows, nothing to the
    payload's, and parachute.core.kernel9_open carries exactly that term."""
    from parachute.analysis.symbolic import inflating as si
    from parachute.core import kernel9, kernel9_open
    from parachute.systems.inflating import TwoBodyInflatingModel, TwoBodyInflatingParachute

    term = sy.two_body_omitted_term()
    syms = sy.two_body_symbols()
    assert term[6:, 0] == sp.zeros(3, 1)
    per_rho = {sy.A11: syms["rho"] * syms["a_11"], sy.A33: syms["rho"] * syms["a_33"],
               sy.A55: syms["rho"] * syms["a_55"], sy.A15: syms["rho"] * syms["a_15"]}  # fmt: skip
    six = sy.omitted_term().subs(per_rho, simultaneous=True)
    assert (term[:6, 0] - six).applyfunc(sp.expand) == sp.zeros(6, 1)
    base = get_preset("baseline-9dof").params.replace(joint_stiffness=300.0, joint_damping=20.0)
    model = TwoBodyInflatingModel(TwoBodyInflatingParachute.from_two_body(base, fill_time=0.5, fill_exponent=2.0))
    rng = np.random.default_rng(5)
    for _ in range(4):
        x = model.initial_state({"u": 5.0, "w": 30.0, "q": -0.2, "theta_deg": 10.0, "h": 1000.0})
        x[: kernel9.N_STATE9] += rng.normal(0.0, 0.2, kernel9.N_STATE9)
        x[kernel9_open.I_CLOCK9] = rng.uniform(0.05, 0.45)
        cn, ct = model._coefficients(x)
        # the 9 x 9 solve's rounding: ~1e2 eps of the largest entry relative to the term's; 1e-11 bounds it
        assert sy.two_body_inflating_gaps(model._p, 1.1, 9.8, cn, ct, x) < 1e-11
    assert si.s_dot in term[0].free_symbols
