"""Opening loads (issue 36): Pflanz's closed form, momentum, the apparent mass, reefing.

Tolerances: the Pflanz comparisons integrate with rtol = 1e-10 (tighter than the default
1e-8) so that the solver's error, O(rtol) in V and so O(2 rtol) in the drag, is far below
the 0.5 % the issue asks; the peak is refined on the solver's dense output, whose error is of
the same order.  Where a bound is looser it says why beside it.
"""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from parachute.analysis.opening import (
    Inflation,
    ReefStage,
    Reefing,
    Riser,
    elastic_opening,
    riser_period,
    ballistic_mass_ratio,
    opening_load,
    pflanz_peak_time,
    pflanz_speed_ratio,
    pflanz_x1,
)

RHO, VS, S0, TF = 1.2, 60.0, 50.0, 1.0  # kg/m^3, m/s, m^2, s: an arbitrary canopy
SWEPT = 0.5 * RHO * S0 * VS * TF  # the air mass swept during the fill [kg]: m = A * SWEPT
TIGHT = 1e-10  # rtol for the closed-form comparisons (see the module docstring)

A_GRID = np.logspace(-2, 2, 9)  # 0.01 ... 100
EXPONENTS = [0.5, 1.0, 2.0, 6.0]


def _run(A, n, rtol=TIGHT, **kw):
    infl = Inflation(drag_area=S0, fill_time=TF, exponent=n,
                     full_apparent_mass=kw.pop("full_apparent_mass", 0.0))
    return opening_load(A * SWEPT, VS, infl, RHO, rtol=rtol, **kw)


# --------------------------------------------------------------------------- Pflanz


@pytest.mark.parametrize("n", EXPONENTS)
def test_pflanz_x1_matches_the_integrated_opening(n):
    """g = 0, no apparent mass: X from the ODE is Pflanz's X_1 (the issue asks 0.5 %)."""
    x_ode = np.array([_run(A, n, apparent_mass=False).load_factor for A in A_GRID])
    rel = np.abs(x_ode / pflanz_x1(A_GRID, n) - 1.0)
    assert rel.max() < 5e-3
    # what the tight tolerance actually gives: ~1e-9; 1e-6 leaves three decades of margin
    assert rel.max() < 1e-6


@pytest.mark.parametrize("n", EXPONENTS)
@pytest.mark.parametrize("A", [0.01, 1.0, 100.0])
def test_pflanz_speed_history_and_peak_time(A, n):
    run = _run(A, n, apparent_mass=False)
    fill = run.time <= TF
    v_closed = VS * pflanz_speed_ratio(run.time[fill] / TF, A, n)
    np.testing.assert_allclose(run.speed[fill], v_closed, rtol=1e-8)
    # the peak's time: the maximum is flat there (f' = 0), so its time is known only to
    # ~sqrt(rtol) relative; 1e-4 of t_f is well above that and well below any other feature
    assert abs(run.peak_time / TF - pflanz_peak_time(A, n)) < 1e-4


@pytest.mark.parametrize("n", [sp.Rational(1, 2), 1, 2, 6, sp.Symbol("n", positive=True)])
def test_pflanz_derivative_vanishes_at_tau_star(n):
    tau, A = sp.symbols("tau A", positive=True)
    n = sp.sympify(n)
    f = tau**n / (1 + tau ** (n + 1) / (A * (n + 1))) ** 2
    tau_star = (n * A * (n + 1) / (n + 2)) ** (1 / (n + 1))
    d = sp.diff(f, tau).subs(tau, tau_star)
    assert sp.simplify(sp.powsimp(sp.powdenest(d, force=True), force=True)) == 0
    # and it is a maximum: f'' < 0 there (checked at a number, A = 0.3, n as given or 3/2)
    subs = {A: sp.Rational(3, 10)}
    if isinstance(n, sp.Symbol):
        subs[n] = sp.Rational(3, 2)
    second = sp.diff(f, tau, 2).subs(tau, tau_star).subs(subs)
    assert float(second) < 0


@pytest.mark.parametrize("n", EXPONENTS)
def test_pflanz_infinite_mass_limit(n):
    """A → ∞: the payload keeps V_s, X_1 = (1 + 1/(A(n+1)))^-2 → 1."""
    A = np.array([1e2, 1e4, 1e6, 1e8])
    x1 = pflanz_x1(A, n)
    assert np.all(np.diff(x1) > 0) and np.all(x1 < 1.0)
    np.testing.assert_allclose(1.0 - x1, 2.0 / (A * (n + 1)), rtol=2.0 / (A[0] * (n + 1)) * 2)
    assert pflanz_peak_time(1e8, n) == 1.0


@pytest.mark.parametrize("n", EXPONENTS)
def test_pflanz_small_mass_behaviour(n):
    """Small A (τ* <= 1): X_1 = ((n+2)/(2(n+1)))² (n(n+1)A/(n+2))^(n/(n+1)), exactly."""
    A = np.logspace(-12, math.log10(0.99 * (n + 2) / (n * (n + 1))), 12)
    expected = ((n + 2) / (2 * (n + 1))) ** 2 * (n * (n + 1) * A / (n + 2)) ** (n / (n + 1))
    np.testing.assert_allclose(pflanz_x1(A, n), expected, rtol=1e-13)
    assert np.all(np.diff(pflanz_x1(A, n)) > 0) and pflanz_x1(1e-12, n) < 1e-3  # → 0
    if n == 1.0:
        assert pflanz_x1(1e-4, 1.0) / 1e-2 == pytest.approx(0.4593, abs=1e-4)  # 0.459 √A


def test_pflanz_x1_is_vectorized_and_validates():
    x = pflanz_x1(np.array([[0.1, 1.0], [10.0, 100.0]]), 2.0)
    assert x.shape == (2, 2)
    assert isinstance(pflanz_x1(1.0, 1.0), float)
    for bad in (0.0, -1.0, np.nan, [1.0, -2.0]):
        with pytest.raises(ValueError, match="ballistic mass ratio"):
            pflanz_x1(bad, 1.0)
    with pytest.raises(ValueError, match="growth exponent"):
        pflanz_x1(1.0, 0.0)


# --------------------------------------------------------------------------- invariants


@pytest.mark.parametrize("n", [2 / 3, 1.0, 2.0])
def test_momentum_is_conserved_without_drag(n):
    """Drag off, g = 0: (m + m_a) V stays m V_s; V falls as the apparent mass grows."""
    m, ma0 = 0.5 * SWEPT, 2.0 * SWEPT
    infl = Inflation(drag_area=S0, fill_time=TF, exponent=n, full_apparent_mass=ma0)
    run = opening_load(m, VS, infl, RHO, drag=False, duration=2 * TF, rtol=TIGHT)
    p = run.momentum
    # rtol 1e-10 per step, ~100 steps: 1e-8 bounds the accumulated drift
    np.testing.assert_allclose(p, m * VS, rtol=1e-8)
    assert np.all(np.diff(run.speed) <= 1e-12 * VS)
    assert run.speed[-1] == pytest.approx(m * VS / (m + ma0), rel=1e-8)
    assert np.all(np.diff(run.apparent_mass) >= 0)


def test_terminal_descent_carries_the_weight():
    """Long after the fill, V → √(2mg/(ρCdS_0)) and the riser carries the weight, m g."""
    g, m = 9.81, 400.0
    infl = Inflation(drag_area=S0, fill_time=TF, exponent=1.0, full_apparent_mass=200.0)
    run = opening_load(m, VS, infl, RHO, gravity=g, duration=60.0)
    assert run.speed[-1] == pytest.approx(math.sqrt(2 * m * g / (RHO * S0)), rel=1e-6)
    assert run.force[-1] == pytest.approx(m * g, rel=1e-6)


def test_load_factor_depends_only_on_dimensionless_groups():
    """X is a function of A, n and M = m_a0/SWEPT: scaling the dimensional inputs keeps it."""
    def x(rho, vs, s0, tf, A=0.7, n=1.5, M=0.3):
        swept = 0.5 * rho * s0 * vs * tf
        infl = Inflation(drag_area=s0, fill_time=tf, exponent=n, full_apparent_mass=M * swept)
        return opening_load(A * swept, vs, infl, rho, rtol=TIGHT).load_factor

    base = x(RHO, VS, S0, TF)
    assert x(0.02, 400.0, 300.0, 0.2) == pytest.approx(base, rel=1e-7)
    assert x(1.225, 8.0, 0.5, 3.0) == pytest.approx(base, rel=1e-7)


# --------------------------------------------------------------------------- apparent mass


M_A = 0.1  # m_a0 / SWEPT, fixed: one canopy, the payload mass varied (so m_a0/m = M_A / A)


@pytest.mark.parametrize("n", [1.0, 2.0])
def test_apparent_mass_raises_the_peak(n):
    """The apparent mass raises X at every A; the raise grows with A, towards n k M_A.

    ERRATA to the issue, which expected the raise to shrink as A grows: the riser carries the
    momentum the canopy gives the air it entrains, ṁ_a V, whatever the payload's mass, so in
    the infinite-mass limit X → 1 + n k M_A (V = V_s, F = D + ṁ_a V_s, peak at τ = 1), while at
    small A the peak comes early, when little air is entrained yet.  (Nor does the apparent
    mass's effect on V(t_f) shrink monotonically: at small A, where m_a0 >> m, the entrained air
    carries momentum and V(t_f) is *above* Pflanz's.)
    """
    with_ma = np.array([_run(A, n, rtol=1e-9, full_apparent_mass=M_A * SWEPT).load_factor
                        for A in A_GRID])
    without = pflanz_x1(A_GRID, n)
    raise_ = with_ma - without
    assert np.all(raise_ > 0)
    assert np.all(np.diff(raise_) > 0)
    limit = _run(1e6, n, rtol=1e-9, full_apparent_mass=M_A * SWEPT).load_factor
    assert limit == pytest.approx(1.0 + n * 1.5 * M_A, abs=1e-5)  # O(1/A) off the limit


# --------------------------------------------------------------------------- reefing


@pytest.mark.parametrize("g,ratio", [(0.0, 0.2), (9.81, 0.3)])
def test_reefing_lowers_the_peak(g, ratio):
    # the reefed stage's terminal speed must be below V_s for reefing to help; with
    # g = 9.81 and ratio 0.1 here it is not (the canopy speeds up while reefed)
    infl = Inflation(drag_area=S0, fill_time=TF, exponent=1.0, full_apparent_mass=M_A * SWEPT)
    unreefed = opening_load(SWEPT, VS, infl, RHO, gravity=g)
    reefing = Reefing((ReefStage(ratio, 0.3, 3.0),), final_fill_time=0.7)
    reefed = opening_load(SWEPT, VS, infl, RHO, gravity=g, reefing=reefing)
    assert reefed.peak_force < 0.8 * unreefed.peak_force
    assert len(reefed.stage_peaks) == 2
    first, full = reefed.stage_peaks
    assert (first.reefing_index, first.ratio, first.start, first.end) == (0, ratio, 0.0, 3.0)
    assert (full.reefing_index, full.ratio, full.start) == (None, 1.0, 3.0)
    assert reefed.peak_force == max(first.peak_force, full.peak_force)
    # the drag area: reefed ratio held until disreef, full open after the final fill
    at = np.interp([0.3, 2.9, 3.7], reefed.time, reefed.drag_area)
    np.testing.assert_allclose(at, [ratio * S0, ratio * S0, S0], rtol=1e-12)


def test_a_skipped_stage_goes_straight_to_the_next():
    infl = Inflation(drag_area=S0, fill_time=TF, exponent=1.0, full_apparent_mass=M_A * SWEPT)
    three = Reefing((ReefStage(0.05, 0.2, 2.0), ReefStage(0.2, 0.3, 4.0, skipped=True),
                     ReefStage(0.4, 0.4, 6.0)), final_fill_time=0.7)
    two = Reefing((ReefStage(0.05, 0.2, 2.0), ReefStage(0.4, 0.4, 6.0)), final_fill_time=0.7)
    a = opening_load(SWEPT, VS, infl, RHO, reefing=three)
    b = opening_load(SWEPT, VS, infl, RHO, reefing=two)
    np.testing.assert_array_equal(a.force, b.force)
    assert [s.reefing_index for s in a.stage_peaks] == [0, 2, None]
    assert a.stage_peaks[1].start == 2.0  # the skipped stage's own disreef time is unused


def test_tabulated_curve_reproduces_the_power_law():
    n = 2.0
    t = np.linspace(0.0, TF, 81)
    tab = Inflation.tabulated(t, S0 * (t / TF) ** n, full_apparent_mass=M_A * SWEPT)
    law = Inflation(drag_area=S0, fill_time=TF, exponent=n, full_apparent_mass=M_A * SWEPT)
    x_tab = opening_load(SWEPT, VS, tab, RHO).load_factor
    x_law = opening_load(SWEPT, VS, law, RHO).load_factor
    # PCHIP's error on a smooth curve with 80 intervals, O(h^3) ~ 2e-6, and the rate's O(h^2)
    assert x_tab == pytest.approx(x_law, rel=1e-3)


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("make,field", [
    (lambda: Reefing((ReefStage(0.1, 0.2, 3.0), ReefStage(0.3, 0.2, 2.0)), 0.5), "time order"),
    (lambda: Reefing((ReefStage(0.3, 0.2, 2.0), ReefStage(0.1, 0.2, 3.0)), 0.5), "ratio"),
    (lambda: ReefStage(0.0, 0.2, 2.0), "ratio"),
    (lambda: ReefStage(1.2, 0.2, 2.0), "ratio"),
    (lambda: ReefStage(-0.1, 0.2, 2.0), "ratio"),
    (lambda: ReefStage(0.3, 0.0, 2.0), "fill_time"),
    (lambda: ReefStage(0.3, -0.2, 2.0), "fill_time"),
    (lambda: ReefStage(0.3, 0.2, 0.0), "disreef_time"),
    (lambda: Reefing((ReefStage(0.3, 2.5, 2.0),), 0.5), r"stages\[0\]\.fill_time"),
    (lambda: Reefing((ReefStage(0.3, 0.2, 2.0),), 0.0), "final_fill_time"),
    (lambda: Reefing((), 0.5), "stages"),
    (lambda: Inflation(drag_area=S0, fill_time=0.0), "fill_time"),
    (lambda: Inflation(drag_area=S0, fill_time=-1.0), "fill_time"),
    (lambda: Inflation(drag_area=0.0, fill_time=1.0), "drag_area"),
    (lambda: Inflation(drag_area=S0, fill_time=1.0, exponent=0.0), "exponent"),
    (lambda: Inflation(drag_area=S0, fill_time=1.0, full_apparent_mass=-1.0),
     "full_apparent_mass"),
    (lambda: Inflation(drag_area=S0, fill_time=1.0, mass_exponent=0.5), "mass_exponent"),
    (lambda: Inflation.from_fill_constant(S0, 0.0, 8.0, VS), "fill_constant"),
    (lambda: Inflation.from_fill_constant(S0, -3.0, 8.0, VS), "fill_constant"),
    (lambda: Inflation.from_fill_constant(S0, 8.0, 0.0, VS), "diameter"),
    (lambda: Inflation.from_fill_constant(S0, 8.0, -2.0, VS), "diameter"),
    (lambda: Inflation.from_fill_constant(S0, 8.0, 8.0, 0.0), "line_stretch_speed"),
    (lambda: Inflation.tabulated([0.0, 0.5, 0.4], [0.0, 1.0, 2.0]), "curve_time"),
    (lambda: Inflation.tabulated([0.1, 0.5], [0.0, 1.0]), "curve_time"),
    (lambda: Inflation.tabulated([0.0, 0.5], [0.0, -1.0]), "curve_drag_area"),
], ids=lambda v: v if isinstance(v, str) else "")
def test_bad_schedule_and_inflation_raise(make, field):
    with pytest.raises(ValueError, match=field):
        make()


@pytest.mark.parametrize("kw,field", [
    ({"mass": 0.0}, "mass"),
    ({"mass": -5.0}, "mass"),
    ({"line_stretch_speed": 0.0}, "line_stretch_speed"),
    ({"density": 0.0}, "density"),
    ({"gravity": -9.81}, "gravity"),
    ({"flight_path_angle": 2.0}, "flight_path_angle"),
    ({"duration": 0.0}, "duration"),
    ({"rtol": 0.0}, "rtol"),
    ({"samples": 3}, "samples"),
    ({"exponent": 0.5}, "exponent"),  # n k < 1 with the apparent mass on: ṁ_a unbounded
])
def test_bad_run_inputs_raise(kw, field):
    args = {"mass": SWEPT, "line_stretch_speed": VS, "density": RHO}
    n = kw.pop("exponent", 1.0)
    args.update(kw)
    infl = Inflation(drag_area=S0, fill_time=TF, exponent=n, full_apparent_mass=100.0)
    with pytest.raises(ValueError, match=field):
        opening_load(args.pop("mass"), args.pop("line_stretch_speed"), infl,
                     args.pop("density"), **args)


def test_reefing_needs_a_power_law_and_n_ge_1():
    tab = Inflation.tabulated([0.0, 1.0], [0.0, S0])
    reef = Reefing((ReefStage(0.2, 0.3, 2.0),), 0.5)
    with pytest.raises(ValueError, match="power-law"):
        opening_load(SWEPT, VS, tab, RHO, reefing=reef)
    infl = Inflation(drag_area=S0, fill_time=TF, exponent=0.8, full_apparent_mass=100.0)
    with pytest.raises(ValueError, match="exponent"):
        opening_load(SWEPT, VS, infl, RHO, reefing=reef)
    opening_load(SWEPT, VS, infl, RHO, reefing=reef, apparent_mass=False)  # fine without m_a


def test_fill_constant_gives_knackes_fill_time():
    infl = Inflation.from_fill_constant(S0, 10.0, 8.0, 40.0, exponent=2.0)
    assert infl.fill_time == 10.0 * 8.0 / 40.0
    assert infl.ballistic_mass_ratio(1000.0, RHO, 40.0) == pytest.approx(
        ballistic_mass_ratio(1000.0, RHO, S0, 40.0, 2.0))


# --------------------------------------------------------------------------- properties


@settings(max_examples=40, deadline=None)
@given(
    m=st.floats(1.0, 1e4),
    vs=st.floats(5.0, 300.0),
    s0=st.floats(0.1, 500.0),
    n=st.floats(0.7, 6.0),  # n k >= 1 with k = 3/2, so that ṁ_a is bounded
    n_fill=st.floats(1.0, 30.0),
    d0=st.floats(0.3, 40.0),
    ma_over_m=st.floats(0.0, 5.0),
    rho=st.floats(0.01, 1.3),
)
def test_fill_without_gravity_decelerates_and_pulls(m, vs, s0, n, n_fill, d0, ma_over_m, rho):
    infl = Inflation.from_fill_constant(s0, n_fill, d0, vs, exponent=n,
                                        full_apparent_mass=ma_over_m * m)
    run = opening_load(m, vs, infl, rho)
    q0 = 0.5 * rho * vs**2 * s0
    # the solver's rtol is 1e-8: a rise of V by more than 1e-7 V_s would be real
    assert np.all(np.diff(run.speed) <= 1e-7 * vs)
    assert np.all(run.force >= -1e-9 * q0)
    assert run.peak_force >= run.force.max()  # the refined peak is at least the grid's


# --------------------------------------------------------------------------- the elastic riser


M_P, M_C = 100.0, 2.0  # payload and canopy mass [kg] of the riser tests
RIGID_INFL = Inflation(drag_area=S0, fill_time=TF, full_apparent_mass=30.0)


@pytest.mark.parametrize("apparent", [False, True])
def test_a_stiff_riser_tends_to_the_rigid_one_like_1_over_k(apparent):
    """T_max(k) → m/(m+m_c) F_max of the rigid model for m + m_c, the error ∝ 1/k.

    Measured (this canopy, undamped): errors 7.7e-3, 7.9e-4, 7.9e-5 for k = 1e5, 1e6, 1e7 N/m,
    a slope of -1.00 on log axes.  Not a law for every canopy: undamped, the baseline preset's
    opening converges more slowly (tests/test_cli_open.py; the ringing left at the peak depends
    on its phase there), while with damping it too falls like 1/k.
    """
    rigid = opening_load(M_P + M_C, VS, RIGID_INFL, RHO, apparent_mass=apparent, duration=1.5)
    ref = rigid.peak_force * M_P / (M_P + M_C)
    ks = np.array([1e5, 1e6, 1e7])
    err = np.array([elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(k, M_C), apparent_mass=apparent,
                                    duration=1.5).peak_force / ref - 1.0 for k in ks])
    assert np.all(err > 0)  # the elastic riser overshoots the rigid load
    slope = np.polyfit(np.log(ks), np.log(err), 1)[0]
    assert slope == pytest.approx(-1.0, abs=0.05)
    assert err[-1] < 2e-4


@pytest.mark.parametrize("drag,apparent,gravity", [(False, False, 0.0), (True, False, 0.0),
                                                   (True, True, 9.81)])
def test_riser_energy_bookkeeping(drag, apparent, gravity):
    """K + U = K_0 − W_drag − W_riser − W_entrain + W_gravity (Eq. 5), to the solver's tolerance.

    A canopy at half the payload's speed at line stretch: the snatch stretches the riser at
    once.  The works are integrated beside the motion; rtol 1e-8 over a few hundred steps
    bounds the drift by ~1e-7 of K_0.
    """
    run = elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(2e4, M_C, 0.2), drag=drag,
                          apparent_mass=apparent, gravity=gravity, canopy_speed=0.5 * VS, duration=1.5)
    assert np.abs(run.energy_residual).max() < 1e-7 * run.initial_energy
    assert run.work["riser"][-1] > 1e-3 * run.initial_energy  # the damper did take energy
    assert np.all(np.diff(run.work["riser"]) >= -1e-9 * run.initial_energy)  # and never gave any
    if not drag:
        np.testing.assert_array_equal(run.work["drag"], 0.0)
        # no drag, no gravity, no entrainment: the momentum m V_p + m_c V_c is conserved
        p = M_P * run.payload_speed + M_C * run.canopy_speed
        np.testing.assert_allclose(p, M_P * VS + M_C * 0.5 * VS, rtol=1e-7)


def test_a_slack_riser_carries_nothing():
    """Tension only: a canopy faster than the payload leaves the riser slack (e < 0), T = 0,
    and the payload coasts (g = 0) until the canopy's drag brings the riser taut again."""
    run = elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(1e5, M_C, 0.1), canopy_speed=1.2 * VS,
                          apparent_mass=False, duration=1.0)
    slack = run.extension < 0.0
    assert slack[1:5].all() and slack.sum() >= 5 and not slack[-1]
    np.testing.assert_array_equal(run.tension[slack], 0.0)
    np.testing.assert_allclose(run.payload_speed[slack], VS, rtol=1e-9)
    assert run.tension.min() == 0.0 and run.peak_force > 0.0
    taut = run.extension > 0.0
    # where taut and closing, k e + c ė may fall below 0: the tension is clipped there, never < 0
    assert np.all(run.tension[taut] >= 0.0)


def test_radau_and_bdf_agree_and_a_damped_riser_rings_less():
    k = 3e4
    radau = elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(k, M_C), duration=1.5)
    bdf = elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(k, M_C), duration=1.5, method="BDF")
    assert bdf.peak_force == pytest.approx(radau.peak_force, rel=1e-5)
    damped = elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(k, M_C, 0.3), duration=1.5)
    assert damped.peak_force < radau.peak_force
    # ringing: the tension's spread about its running trend after the peak
    def ring(run):
        late = run.time > 1.1
        return np.ptp(run.tension[late] - np.polyval(np.polyfit(run.time[late], run.tension[late], 2),
                                                     run.time[late]))
    assert ring(damped) < 0.5 * ring(radau)


def test_riser_period_and_the_resolution_refusal():
    r = Riser(1e6, M_C)
    mu = M_P * M_C / (M_P + M_C)
    assert riser_period(r, M_P) == pytest.approx(2 * math.pi * math.sqrt(mu / 1e6), rel=1e-15)
    assert Riser.from_axial_rigidity(2e5, 4.0, M_C).stiffness == 5e4
    # an output step longer than period/8 is refused before any work, naming the stiffness
    with pytest.raises(ValueError, match=r"stiffness = 1e\+06 N/m .* cannot resolve"):
        elastic_opening(M_P, VS, RIGID_INFL, RHO, r, output_step=riser_period(r, M_P) / 7.9)
    elastic_opening(M_P, VS, RIGID_INFL, RHO, r, output_step=riser_period(r, M_P) / 8.0, duration=0.05)
    with pytest.raises(ValueError, match="stiffness .* more than"):
        elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(1e13, M_C))


@pytest.mark.parametrize("make,field", [
    (lambda: Riser(0.0, M_C), "stiffness"),
    (lambda: Riser(-1.0, M_C), "stiffness"),
    (lambda: Riser(1e4, 0.0), "canopy_mass"),
    (lambda: Riser(1e4, M_C, -0.1), "damping_ratio"),
    (lambda: Riser(1e4, M_C, 1e300), "damping_ratio"),
    (lambda: elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(1e4, M_C), output_step=1e-300), "output_step"),
    (lambda: Riser.from_axial_rigidity(0.0, 3.0, M_C), "axial_rigidity"),
    (lambda: Riser.from_axial_rigidity(1e5, 0.0, M_C), "length"),
    (lambda: elastic_opening(M_P, VS, RIGID_INFL, RHO, 1e4), "riser"),
    (lambda: elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(1e4, M_C), method="RK45"), "method"),
    (lambda: elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(1e4, M_C), canopy_speed=-1.0),
     "canopy_speed"),
    (lambda: elastic_opening(0.0, VS, RIGID_INFL, RHO, Riser(1e4, M_C)), "payload_mass"),
], ids=lambda v: v if isinstance(v, str) else "")
def test_bad_riser_inputs_raise(make, field):
    with pytest.raises(ValueError, match=field):
        make()


# --------------------------------------------------------------------------- studies: Hedy's log, the distribution

HEDY = __import__("pathlib").Path(__file__).resolve().parents[1] / "data" / "flightlogs" / "hedy" / "hedy.toml"
#: Issue 36's numbers for Hedy's drogue opening (RocketPy's data/rockets/hedy/cats_tust/imu.csv): the peak
#: specific force [m/s^2] to 2 significant digits, its time [s] to 4, the mass [kg] and drag area [m^2] as given.
HEDY_PEAK, HEDY_PEAK_TIME, HEDY_MASS, HEDY_CDS = 88.0, 38.56, 17.2, 0.534


@pytest.fixture(scope="module")
def hedy_log():
    from parachute.io.flightlog import read_log

    return read_log(HEDY)


def test_the_log_shows_the_issues_peak_mostly_across_the_axis(hedy_log):
    from parachute.studies.opening import log_opening

    lo = log_opening(hedy_log, 37.4)
    assert lo.peak == pytest.approx(HEDY_PEAK, abs=0.5)  # 2 significant digits
    assert lo.peak_time == pytest.approx(HEDY_PEAK_TIME, abs=0.005)
    assert lo.peak == pytest.approx(math.hypot(lo.axial_at_peak, lo.transverse_at_peak), rel=1e-12)
    assert lo.transverse_at_peak > 5 * lo.axial_at_peak  # the 88 m/s^2 is across the riser, not along it
    assert lo.roll_offset == pytest.approx(lo.transverse_at_peak / lo.roll_rate_at_peak**2, rel=1e-12)
    assert lo.axial_peak >= lo.axial_at_peak and lo.axial_peak_time < lo.peak_time
    assert lo.smoothed_peak < lo.peak  # the moving mean lowers a one-sample peak
    assert 30.0 < lo.speed < 35.0  # the filter's descent rate at 37.4 s: 32.7 m/s


def test_the_model_from_hedys_deployment_state(hedy_log):
    """A heavy payload (A >> 1): the peak comes at full open, X -> 1, t_peak = t_f = n_fill D / V_s."""
    from parachute.studies.opening import log_opening, predict_opening

    lo = log_opening(hedy_log, 37.4)
    rho = 0.714  # ISA at the 5,280 m pressure altitude
    pred = predict_opening(HEDY_MASS, HEDY_CDS, 0.8, lo.speed, rho, [4.0, 10.0, 20.0], line_stretch_time=37.4)
    f = pred.frame
    np.testing.assert_allclose(f["fill_time"], f["fill_constant"] * 0.8 / lo.speed, rtol=1e-15)
    np.testing.assert_allclose(f["peak_time"], f["fill_time"], rtol=1e-9)
    np.testing.assert_allclose(f["peak_clock"], 37.4 + f["peak_time"], rtol=1e-15)
    q0 = 0.5 * rho * lo.speed**2 * HEDY_CDS
    np.testing.assert_allclose(f["peak_force"] / q0, pflanz_x1(f["ballistic_mass_ratio"].to_numpy(), 1.0), rtol=1e-6)
    assert np.all(f["peak_specific_force"] < 0.25 * HEDY_PEAK)


def test_peak_load_distribution_is_seeded_and_validates():
    from parachute.studies.opening import peak_load_distribution

    base = {"mass": 100.0, "drag_area": S0, "diameter": 8.0, "speed": VS, "density": RHO, "fill_constant": 8.0}
    a = peak_load_distribution(base, {"fill_constant": (4, 16)}, 12, 1)
    b = peak_load_distribution(base, {"fill_constant": (4, 16)}, 12, 1)
    pd_ = __import__("pandas")
    pd_.testing.assert_frame_equal(a.samples, b.samples)
    assert a.samples["fill_constant"].between(4, 16).all()
    # a slower fill gives a lower peak for this light payload (A << 1): the load is monotone in n_fill
    s = a.samples.sort_values("fill_constant")
    assert np.all(np.diff(s["peak_force"].to_numpy()) < 0)
    calls = []
    peak_load_distribution(base, {}, 3, 0, progress=lambda d, t: calls.append((d, t)))
    assert calls == [(1, 3), (2, 3), (3, 3)]
    for ranges, draws, msg in [({"colour": (1, 2)}, 3, "colour"), ({"speed": (50, 40)}, 3, "speed"),
                               ({"speed": (0, 40)}, 3, "speed low"), ({}, 0, "draws"),
                               ({"riser_stiffness": (1e4, 2e4)}, 3, "riser_stiffness")]:
        with pytest.raises(ValueError, match=msg):
            peak_load_distribution(base, ranges, draws, 0)


@settings(max_examples=10, deadline=None)
@given(
    k=st.floats(1e3, 1e5),
    mc=st.floats(0.5, 10.0),
    zeta=st.floats(0.0, 0.5),
    slow=st.floats(0.5, 1.2),
    drag=st.booleans(),
)
def test_riser_energy_and_tension_over_random_risers(k, mc, zeta, slow, drag):
    run = elastic_opening(M_P, VS, RIGID_INFL, RHO, Riser(k, mc, zeta), canopy_speed=slow * VS, drag=drag,
                          duration=0.6)
    assert np.abs(run.energy_residual).max() < 1e-6 * run.initial_energy
    assert run.tension.min() >= 0.0
    assert np.all(run.extension[run.tension > 0] > 0)  # it pulls only when stretched
    assert run.peak_force >= run.tension.max()
