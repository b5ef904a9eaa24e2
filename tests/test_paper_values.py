"""Acceptance tier: the paper's printed numbers, to their printed digits."""

import math

import pytest

from parachute.aero import DEG
from parachute.equilibrium import eaton_equilibrium, white_wolf_equilibrium
from parachute.inertia import ellipsoid_estimate
from parachute.paper import PAPER, matches
from parachute.presets import BASELINE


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
    assert v == pytest.approx(8.521, abs=1e-3)
    # and C_N_alpha read per radian (0.4 /rad) misses theta badly
    th = eaton_equilibrium(BASELINE.replace(cn_alpha=0.4 * DEG)).theta_deg
    assert not matches("table2.eaton.theta_deg", th)


@pytest.mark.parametrize("key", ["K11", "K33"])
def test_table6(key):
    ours = ellipsoid_estimate(12.3, 16.6).to_dict()[key]
    assert matches(f"table6.{key}", ours), ours


def test_section4_minimum_cn_alpha():
    """0.012 /deg at rho = 1: reproduced with the gap values of the baseline preset (not fitted)."""
    from parachute.stability import min_cn_alpha

    ours = min_cn_alpha(BASELINE.replace(density=1.0))
    assert matches("sec4.cn_alpha_min", ours), ours


def test_section4_runs_straddle_the_boundary():
    """0.010 /deg is unstable and 0.015 /deg stable (Figs. 8-9)."""
    from parachute.stability import max_real_long

    assert max_real_long(BASELINE.replace(density=1.0, cn_alpha=0.010)) > 0
    assert max_real_long(BASELINE.replace(density=1.0, cn_alpha=0.015)) < 0


@pytest.mark.slow
def test_fig11_limit_cycle_amplitude():
    """Printed +-35.7 deg; ours +-38.0 deg with the gap values (6 % above).

    The amplitude is a nonlinear outcome of the unprinted I_yy: the printed value
    lies between the all-mass-at-CG bound (32.9 deg) and the preset (38.0 deg), so it
    is within the gap, and we did not tune I_yy to hit it (book/assumptions.md).
    """
    from parachute.simulate import pitching_amplitude

    amp = pitching_amplitude()
    assert not matches("fig11.theta_amplitude_deg", amp)  # the difference is documented
    assert amp == pytest.approx(38.0, abs=0.2)
    i0 = BASELINE.mass * BASELINE.z_cg**2
    low = pitching_amplitude(BASELINE.replace(ixx=i0, iyy=i0))
    assert low < PAPER["fig11.theta_amplitude_deg"][0] < amp


def test_paper_table_is_complete():
    for key, (value, decimals, source) in PAPER.items():
        assert isinstance(decimals, int) and decimals >= 0
        assert source
        assert math.isfinite(value)
