"""The gap engine: every unprinted input once, its points, its identities, and its cache."""

import numpy as np
import pytest

from parachute.repro import gaps as G
from parachute.repro import scorecard as S
from parachute.repro.paper import PAPER, tolerance


def test_every_gap_is_named_once_with_a_range_that_holds_its_preset_and_a_source():
    names = [g.name for g in G.GAPS]
    assert len(names) == len(set(names))
    for g in G.GAPS:
        assert g.case in G.CASES
        assert g.lo < g.hi and g.lo <= g.preset <= g.hi, g
        assert len(g.source) > 20 and g.sets and g.unit


def test_the_issue_s_gaps_are_all_there():
    names = {g.name for g in G.GAPS}
    assert {"baseline.canopy_mass", "baseline.k55", "baseline.k15", "mars.rho0", "mars.scale_height",
            "mars.iyy", "mars.k55", "mars.z_cg"} <= names  # fmt: skip
    # K_55 spans the top of the paper's K_ij range (Section I.A, 0.2-1)
    assert all(g.hi == 1.0 for g in G.GAPS if g.name.endswith(".k55"))


@pytest.mark.parametrize("case", G.CASES)
def test_points_are_preset_corners_and_a_seeded_sobol_sample(case):
    pts = G.gap_points(case)
    gs = G.gaps_of(case)
    d = len(gs)
    assert list(pts.kind).count("preset") == 1 and pts.kind.iloc[0] == "preset"
    assert list(pts.kind).count("corner") == 2**d
    assert list(pts.kind).count("sample") == 2 ** G.SAMPLE["sobol_m"]
    for g in gs:
        col = pts[g.name.split(".", 1)[1]]
        assert col.min() >= g.lo and col.max() <= g.hi
        assert col.iloc[0] == g.preset
    assert G.gap_points(case).equals(pts)  # seeded: the same points every time


def test_unknown_case_raises():
    with pytest.raises(ValueError, match="case must be one of"):
        G.gaps_of("venus")
    with pytest.raises(ValueError, match="case must be one of"):
        G.params_at("venus", {})


@pytest.mark.parametrize("case", G.CASES)
def test_every_point_keeps_the_rigid_body_identities(case):
    """K_1 = m z_CG wherever z_CG moves, and I_xx = I_yy (axisymmetric) at every point."""
    for _, row in G.gap_points(case).iterrows():
        p, env = G.params_at(case, row)
        assert p.k1 == pytest.approx(p.mass * p.z_cg, rel=1e-15)
        assert p.ixx == p.iyy
        assert p.iyy >= p.mass * p.z_cg**2 * (1 - 1e-12)  # never below the all-mass-at-CG bound
        if case == "mars":
            assert env.atmosphere.rho0 == row["rho0"] and env.atmosphere.scale_height == row["scale_height"]


def test_the_study_key_follows_the_gap_definitions(monkeypatch):
    from parachute.io import cache
    from parachute.repro import records as studies

    study = studies.get_study("gap_sweep")
    key = study.key()
    assert key == study.key()
    gaps = G.definitions.define_gaps()
    monkeypatch.setattr(G.study, "define_gaps", lambda: gaps[:-1])  # where study_spec reads it
    assert study.key() != key


def test_a_stale_record_is_not_used(tmp_path, monkeypatch):
    from parachute.io import cache
    from parachute.repro import records as studies

    monkeypatch.setenv("PARACHUTE_CACHE_DIR", str(tmp_path))
    study = studies.get_study("gap_sweep")
    (tmp_path / study.stored).parent.mkdir(parents=True)
    (tmp_path / study.stored).write_text('{"key": "stale", "cost_s": 0, "data": {}}')
    with pytest.raises(cache.StaleStudyError, match="no record of study 'gap_sweep'"):
        cache.load(study, compute=False, root=tmp_path)


def test_the_committed_cache_is_current():
    """The book reads the committed record; a stale one would be recomputed at every build."""
    res = G.load(recompute=False)
    assert set(res["cases"]) == set(G.CASES)
    for case, df in res["cases"].items():
        assert len(df) == len(G.gap_points(case))


def _compare(case, points):
    """Recompute some points and compare with the cache, at bounds from the printed digits."""
    cached = G.load(recompute=False)["cases"][case].loc[points]
    fresh = G.sweep([case], {case: G.gap_points(case).loc[points]})[case]
    for key, claim in S.CLAIMS.items():
        if claim.case != case:
            continue
        # the statement holds at the same points (the status depends on nothing else)
        a = S.measure.holds_where(key, claim, cached[claim.holds])
        b = S.measure.holds_where(key, claim, fresh[claim.holds])
        assert (a == b).all(), key
    for key in PAPER:
        if key in fresh:
            # a tenth of half a unit in the last printed digit: the rounding is decided the same way
            # (integrator and CPU rounding differ by far less: rtol 1e-9 runs)
            np.testing.assert_allclose(fresh[key], cached[key], atol=0.1 * tolerance(key), rtol=0, err_msg=key)
    for key in ("sec4.theta_amplitude_deg", "fig12.theta_1deg_at", "mars.lat_re", "ens.with_p50", "ens.without_p50"):
        if key in fresh:
            # shown to 3-4 significant digits on the scorecard page: 1e-3 relative
            np.testing.assert_allclose(fresh[key].astype(float), cached[key].astype(float), rtol=1e-3, err_msg=key)


def test_recomputed_baseline_points_match_the_cache():
    _compare("baseline", [0, 1])


@pytest.mark.slow
def test_recomputed_mars_points_match_the_cache():
    _compare("mars", [0, 32])


def test_the_ensemble_s_default_draws_use_the_gap_ranges():
    """Chapter 09's draws (ensemble.default_vary) span the gap engine's ranges (issue 23)."""
    from parachute.studies.ensemble import default_vary
    from parachute.systems.presets import get_preset

    pr = get_preset("mars-ringsail")
    v = default_vary(pr)
    g = {x.name: x for x in G.GAPS}
    assert v["k55"].bounds() == (g["mars.k55"].lo, g["mars.k55"].hi)
    assert v["k15"].bounds() == (g["baseline.k15"].lo, g["baseline.k15"].hi)
    rho = g["mars.rho0"]
    # one division each, possibly done in another order: a few ulp, inside rel 1e-12
    assert v["density_scale"].bounds() == pytest.approx((rho.lo / rho.preset, rho.hi / rho.preset), rel=1e-12)
    for name, (kind, mu, sigma) in G.START_SPREAD.items():
        assert (v[name].kind, v[name].a, v[name].b) == (kind, pr.initial.get(name, 0.0), sigma), name
    # nothing that moves an inertia or z_CG without its identity
    assert not {"ixx", "iyy", "izz", "z_cg", "first_moment"} & set(v)


def _half_unit(printed: str) -> float:
    """Half a unit in the last digit of a number as printed ("7.470e6" -> 500)."""
    mant, _, exp = printed.lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return 0.5 * 10.0 ** (int(exp or 0) - decimals)


#: Table 4 as printed (the strings keep the printed digits; z_CG is the documented departure,
#: held through K_1 = m z_CG instead).
TABLE4_PRINTED = {"mass": "3354", "iyy": "7.470e6", "izz": "5040.5", "first_moment": "1.575e5", "diameter": "14.944"}


@pytest.mark.parametrize("case", G.CASES)
def test_every_gap_point_keeps_every_printed_input_within_its_printed_digits(case):
    """A gap is an input the paper does not print; no gap point may move one it does (issue 33:
    the old I_xx/I_yy ratio moved Table 4's 4-digit I_yy by -0.5 % to +10 %)."""
    from parachute.repro.paper import INPUT_ERRATA, INPUTS

    preset = {"baseline": "baseline", "mars": "mars-ringsail"}[case]
    for _, row in G.gap_points(case).iterrows():
        p, _ = G.params_at(case, row)
        for key, (value, _, name, fld) in INPUTS.items():
            if name != preset or fld.startswith("initial.") or key in INPUT_ERRATA:
                continue
            ours = getattr(p, fld)
            printed = TABLE4_PRINTED.get(fld, repr(value)) if case == "mars" else repr(value)
            assert abs(ours - value) <= _half_unit(printed) * (1 + 1e-12), f"{case} point {row.name}: {key} = {ours}"
        if case == "mars":
            assert p.ixx == p.iyy  # axisymmetric


def test_the_k0_requirement_is_nonzero_below_the_old_search_floor():
    # Fig. 7's "nonzero" is an eigenvalue at a vanishing slope, not a search floor: with no
    # canopy mass the k = 0 requirement is ~1e-5 /deg, below the boundary search's default
    # 1e-4 floor, and it is a true boundary (unstable just below, stable just above)
    from parachute.analysis.stability import max_real_long, min_cn_alpha

    pts = G.gap_points("baseline")
    row = pts[(pts.kind == "corner") & (pts.canopy_mass == pts.canopy_mass.min())].iloc[0]
    p0 = G.params_at("baseline", row)[0].replace(density=1.0, ai_scale=0.0)
    assert max_real_long(p0.replace(cn_alpha=G.VANISHING_CN_ALPHA)) > 0
    c0 = min_cn_alpha(p0, lo=G.VANISHING_CN_ALPHA)
    assert 1e-6 < c0 < 1e-4
    assert max_real_long(p0.replace(cn_alpha=0.99 * c0)) > 0 > max_real_long(p0.replace(cn_alpha=1.01 * c0))
    assert G.fig07_small_but_nonzero(max_real_long(p0.replace(cn_alpha=G.VANISHING_CN_ALPHA)), c0, 0.012)
    assert not G.fig07_small_but_nonzero(-1e-3, c0, 0.012)  # stable at a vanishing slope: zero requirement
    assert not G.fig07_small_but_nonzero(1e-3, 0.007, 0.012)  # more than half: not small


def test_fig10_holds_needs_a_stable_case_that_still_decays():
    assert G.fig10_holds(-0.08, -0.07, 6.5, 0.1)
    assert not G.fig10_holds(0.01, -0.07, 6.5, 0.1)  # not the stable case
    assert not G.fig10_holds(-0.08, 0.01, 6.5, 0.1)  # the 10 deg run grows
    assert not G.fig10_holds(-0.08, -0.07, 0.5, 0.1)  # not slower
    assert not G.fig10_holds(-0.08, -0.07, 30.0, 0.1)  # more than 'somewhat'
    assert not G.fig10_holds(-0.08, -0.07, 6.5, 6.0)  # period not 'very similar'
