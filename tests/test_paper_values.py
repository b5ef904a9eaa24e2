"""Acceptance tier: the paper's printed numbers, to their printed digits."""

import math

import pytest

from parachute.model.aero import DEG
from parachute.analysis.equilibrium import eaton_equilibrium, white_wolf_equilibrium
from parachute.model.inertia import ellipsoid_estimate
from parachute.repro.paper import PAPER, matches
from parachute.systems.presets import BASELINE


@pytest.mark.parametrize("var", ["u", "w", "V", "alpha_deg", "theta_deg"])
def test_table2_white_wolf(var):
    ours = white_wolf_equilibrium(BASELINE).to_dict()[var]
    assert matches(f"table2.white_wolf.{var}", ours), ours


@pytest.mark.parametrize("var", ["u", "w", "V", "alpha_deg", "theta_deg"])
def test_table2_eaton(var):
    ours = eaton_equilibrium(BASELINE).to_dict()[var]
    assert matches(f"table2.eaton.{var}", ours), ours


def test_table2_confirms_slopes_per_degree():
    """With C_T_alpha read per radian, Table 2's Eaton speed is missed (8.52 vs 8.425)."""
    per_rad = BASELINE.replace(ct_alpha=BASELINE.ct_alpha * DEG)  # -0.1 /rad expressed per deg
    v = eaton_equilibrium(per_rad).V
    assert not matches("table2.eaton.V", v)
    assert v > 8.425 + 5e-4  # faster than Table 2's 8.425 by more than its last printed digit (8.52 here)
    # and C_N_alpha read per radian (0.4 /rad) misses theta badly: 1.597 deg, printed 5.209
    th = eaton_equilibrium(BASELINE.replace(cn_alpha=0.4 * DEG)).theta_deg
    assert not matches("table2.eaton.theta_deg", th)
    assert th < 5.209 / 2  # a trim far below Table 2's 5.209 deg (1.6 deg here), not a rounding miss


@pytest.mark.parametrize("key", ["K11", "K33"])
def test_table6(key):
    ours = ellipsoid_estimate(12.3, 16.6).to_dict()[key]
    assert matches(f"table6.{key}", ours), ours


def test_section4_minimum_cn_alpha():
    """0.012 /deg at rho = 1: reproduced with the gap values of the baseline preset (not fitted)."""
    from parachute.analysis.stability import min_cn_alpha

    ours = min_cn_alpha(BASELINE.replace(density=1.0))
    assert matches("sec4.cn_alpha_min", ours), ours


def test_section4_runs_straddle_the_boundary():
    """0.010 /deg is unstable and 0.015 /deg stable (Figs. 8-9)."""
    from parachute.analysis.stability import max_real_long

    assert max_real_long(BASELINE.replace(density=1.0, cn_alpha=0.010)) > 0
    assert max_real_long(BASELINE.replace(density=1.0, cn_alpha=0.015)) < 0


@pytest.mark.slow
def test_fig11_limit_cycle_amplitude_is_not_reproduced_with_the_minimum():
    """Printed +-35.7 deg (Section IV.B, 1 decimal); ours +-38.0 deg with the preset.

    The amplitude is a nonlinear outcome of the unprinted inertia, K_55 and K_15; over
    the gap points of :mod:`parachute.repro.gaps` it never rounds to 35.7 where the minimum
    C_N_alpha rounds to the printed 0.012 (issue 22): no single choice of the gaps
    reproduces both.
    """
    from parachute.repro import gaps
    from parachute.integrate.simulate import pitching_amplitude

    amp = pitching_amplitude()
    assert not matches("fig11.theta_amplitude_deg", amp)  # the preset differs; documented
    assert amp == pytest.approx(38.01, abs=0.01)
    df = gaps.load(recompute=False)["cases"]["baseline"]
    both = [matches("sec4.cn_alpha_min", c) and matches("fig11.theta_amplitude_deg", a)
            for c, a in zip(df["sec4.cn_alpha_min"], df["sec4.theta_amplitude_deg"])]
    assert not any(both)
    # the compiled sweep's preset point agrees with the reference path to the printed digit's tenth
    assert abs(df["sec4.theta_amplitude_deg"].iloc[0] - amp) < 0.1 * 0.05


def test_section4_minimum_cn_alpha_over_the_gaps():
    """0.012 /deg (3 decimals) lies inside the range over the gap points, and the preset reproduces it."""
    from parachute.repro import gaps
    from parachute.analysis.stability import min_cn_alpha

    df = gaps.load(recompute=False)["cases"]["baseline"]
    vals = df["sec4.cn_alpha_min"]
    assert vals.min() < PAPER["sec4.cn_alpha_min"][0] < vals.max()
    assert matches("sec4.cn_alpha_min", min_cn_alpha(BASELINE.replace(density=1.0)))
    assert not all(matches("sec4.cn_alpha_min", v) for v in vals)  # it moves past its digit with the gaps


def test_printed_table4_zcg_diverges():
    """Table 4's z_CG = -9.186 m (erratum 12): the glide then diverges both ways."""
    from parachute.systems.presets import MARS_RINGSAIL
    from parachute.analysis.stability import analyze

    rep = analyze(MARS_RINGSAIL.replace(z_cg=-9.186))
    # the paper prints no eigenvalue here; the claim is divergence both ways, by growth rates
    # (0.79 and 2.26 1/s here) far above any rounding of a simple eigenvalue (~1e-13)
    assert max(rep.long_eigenvalues.real) > 0.1
    assert max(rep.lat_eigenvalues.real) > 0.1
    ours = analyze(MARS_RINGSAIL)
    assert max(ours.long_eigenvalues.real) < 0  # with z_CG = K_1/m the pitch motion is stable


def test_mars_growing_lateral_pair_against_a_simulation():
    """Section V.B, 'laterally unstable': the growing pair of A_lat, seen in a 0.001 deg run.

    Not the restatement K33 > K11: the pair's real part and frequency are compared with
    a nonlinear run from the 8 km glide, which follows exp(A_lat t) within 1 % for 150 s.
    """
    import numpy as np

    from parachute.analysis import response as R
    from parachute.model.dynamics import IDX, Model
    from parachute.systems.presets import MARS_RINGSAIL
    from parachute.integrate.simulate import simulate
    from parachute.analysis.stability import analyze

    rep = analyze(MARS_RINGSAIL)
    lam = R.dominant_oscillatory(rep.linear.a_lat)
    # the paper prints no eigenvalue, only "laterally unstable": a growing pair; its value is
    # checked against the nonlinear run below (not pinned to digits this code printed once)
    assert lam.real > 0 and lam.imag > 0
    x0 = rep.equilibrium.state(h=8000.0)
    x0[IDX["phi"]] += 1e-3 * DEG
    tr = simulate(Model(MARS_RINGSAIL), x0, 150.0, 0.05, ground=False)
    lin = R.linear_response(rep.linear.a_lat, np.array([0, 0, 0, 1e-3 * DEG, 0]), tr.t)
    # 1 % for 150 s while φ grows e^(0.05 x 150) ~ 1e3-fold: the real part is held to ~1e-4 1/s
    assert R.linear_regime_exit(tr.t, tr["phi"], lin[:, 3], 0.01) == np.inf
    # a growing e^(σt) cos(ωt) crosses zero every π/ω exactly; the run's 1 % departure moves a
    # crossing by at most 0.01/ω, 1.6e-3 of a period, averaged over the ~2.5 periods of 150 s
    # (6e-4), and the samples' linear interpolation adds (ω dt)^2 ~ 3e-5: 1e-3 bounds both
    assert R.zero_crossing_period(tr.t, tr["p"]) == pytest.approx(2 * np.pi / lam.imag, rel=1e-3)


def test_figs_8_to_10_decay_rates_against_the_linear_mode():
    """Fig. 8 decays at Re lambda; Fig. 10 'somewhat slower', by only about half a percent."""
    from parachute.analysis import response as R
    from parachute.repro.runs import pitching_runs
    from parachute.analysis.stability import analyze

    runs = pitching_runs(duration=60.0, dt=0.02)
    rep = analyze(BASELINE.replace(density=1.0, cn_alpha=0.015))
    re = R.dominant_oscillatory(rep.linear.a_long).real
    f8, f10 = (R.envelope_fit(runs[k].t, runs[k]["theta"] - rep.equilibrium.theta, 10, 45) for k in ("fig08", "fig10"))
    # the nonlinear rate departs from Re λ as the amplitude squared: Fig. 10's 10 deg start
    # moves it by half a percent (below), so Fig. 8's 1 deg by ~5e-5; the envelope fit over
    # 35 s of 0.02 s samples adds less: 1e-3 bounds both
    assert f8.rate == pytest.approx(re, rel=1e-3)
    assert f8.rate < f10.rate < 0.99 * f8.rate  # slower, by less than 1 %


def test_paper_table_is_complete():
    for key, (value, decimals, source) in PAPER.items():
        assert isinstance(decimals, int) and decimals >= 0
        assert source
        assert math.isfinite(value)


def test_a_linear_system_shows_no_slowdown_at_any_amplitude():
    # the difference of two fitted rates over one window cancels the modes' mix exactly when
    # the response is linear: ten times the start gives ten times every extremum
    import numpy as np

    from parachute.analysis import response as R
    from parachute.analysis.stability import analyze

    rep = analyze(BASELINE.replace(density=1.0, cn_alpha=0.015))
    t = np.arange(0.0, 30.0, 0.02)
    lam = R.dominant_oscillatory(rep.linear.a_long).real
    fits = []
    for amp in (1.0, 10.0):
        y = R.linear_response(rep.linear.a_long, np.array([0.0, 0.0, 0.0, np.radians(amp)]), t)[:, 3]
        fits.append(R.envelope_fit(t, y, 2.5, 12.0))
    s = R.slowdown(*fits, lam)
    assert abs(s.rate) < 1e-12 and abs(s.period_change) < 1e-12
    with pytest.raises(ValueError, match="different windows"):
        R.slowdown(fits[0], R.envelope_fit(t, y, 12.0, 25.0), lam)
    assert np.isnan(R.slowdown(*fits, 0.01).relative)  # no decay to compare with


def test_fig10_decays_more_slowly_while_large():
    from parachute.analysis import response as R
    from parachute.analysis.stability import analyze
    from parachute.repro.runs import pitching_runs

    runs = pitching_runs(duration=60.0, dt=0.02)
    rep = analyze(BASELINE.replace(density=1.0, cn_alpha=0.015))
    lam = R.dominant_oscillatory(rep.linear.a_long).real
    f8, f10 = (R.envelope_fit(runs[k].t, runs[k]["theta"] - rep.equilibrium.theta, 2.5, 12.0)
               for k in ("fig08", "fig10"))  # fmt: skip
    s = R.slowdown(f8, f10, lam)
    assert s.rate > 0 and 0.01 < s.relative < 0.25
