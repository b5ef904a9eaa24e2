"""Parameter validation, presets and TOML files."""

import math

import pytest

from parachute.io import save_toml
from parachute.params import Parachute, load_toml, with_updates
from parachute.presets import BASELINE, MARS_RINGSAIL, PRESETS, get_preset, lumped_inertia


@pytest.mark.parametrize(
    "name,value,match",
    [
        ("mass", 0.0, "mass must be > 0"),
        ("mass", -1.0, "mass must be > 0"),
        ("diameter", 0.0, "diameter must be > 0"),
        ("density", -0.1, "density must be > 0"),
        ("k11", -0.1, "k11 must be >= 0"),
        ("k33", -1.0, "k33 must be >= 0"),
        ("k55", -1.0, "k55 must be >= 0"),
        ("ai_scale", -1.0, "ai_scale must be >= 0"),
        ("alpha_trim_deg", 95.0, "alpha_trim_deg must be in"),
        ("ixx", 0.0, "ixx must be > 0"),
        ("mass", math.nan, "mass must be finite"),
        ("mass", "heavy", "mass must be a real number"),
        ("mass", True, "mass must be a real number"),
    ],
)
def test_bad_values_named(name, value, match):
    with pytest.raises(ValueError, match=match):
        BASELINE.replace(**{name: value})


def test_with_updates_errors():
    with pytest.raises(ValueError, match="unknown parameter 'foo'.*known parameters: ai_scale"):
        with_updates(BASELINE, {"foo": "1"})
    with pytest.raises(ValueError, match="'mass': value 'abc' is not a number"):
        with_updates(BASELINE, {"mass": "abc"})
    assert with_updates(BASELINE, {"mass": "200"}).mass == 200.0
    assert with_updates(MARS_RINGSAIL, {"first_moment": "none"}).first_moment is None


def test_first_moment_default_is_m_zcg():
    assert BASELINE.k1 == pytest.approx(105.8 * 7.587)
    assert MARS_RINGSAIL.k1 == 1.575e5
    assert MARS_RINGSAIL.z_cg == pytest.approx(1.575e5 / 3354)  # Table 4 erratum, see preset


def test_toml_round_trip(tmp_path):
    for preset in PRESETS.values():
        f = tmp_path / f"{preset.name}.toml"
        save_toml(preset.params, f)
        assert load_toml(f) == preset.params


def test_toml_partial_with_base(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("mass = 150.0\n")
    assert load_toml(f, base=BASELINE) == BASELINE.replace(mass=150.0)
    with pytest.raises(ValueError, match="lacks"):
        load_toml(f)


@pytest.mark.parametrize(
    "text,match",
    [("mass = [1", "not valid TOML"), ("mass = 1\nbogus = 2\n", "unknown parameter 'bogus'"),
     ('mass = "x"\n', "bad.toml': mass must be a real number, got 'x'"),
     ('mass = "100"\n', "mass must be a real number, got '100'"),  # a TOML string is not a number
     ("mass = true\n", "mass must be a real number, got True"),
     ("mass = 1" + "0" * 400 + "\n", "mass must be finite, got an integer of 401 digits"),
     ("mass = 150.0\n[parachute]\ndiameter = 1.0\n", "'mass' is outside the \\[parachute\\] table")],
)  # fmt: skip
def test_toml_bad_files(tmp_path, text, match):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(ValueError, match=match):
        load_toml(f, base=BASELINE)


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="cannot be read"):
        load_toml(tmp_path / "nope.toml")


def test_presets_name_their_tables():
    for p in PRESETS.values():
        assert "Table" in p.tables
    with pytest.raises(ValueError, match="unknown preset 'x'; known presets: baseline"):
        get_preset("x")
    import parachute.presets as pr

    assert "Table" in (pr.__doc__ or "")


def test_lumped_inertia_puts_cg_at_zcg():
    it, iz = lumped_inertia(105.8, 7.587, 10.0, 3.25, 0.0)
    length = 105.8 * 7.587 / 95.8
    assert it == pytest.approx(95.8 * length**2 + 2 / 3 * 10 * 3.25**2)
    assert it > 105.8 * 7.587**2  # above the all-mass-at-CG bound
    with pytest.raises(ValueError, match="canopy_mass"):
        lumped_inertia(10.0, 1.0, 10.0, 1.0)


def test_frozen():
    with pytest.raises(AttributeError):
        BASELINE.mass = 1.0  # type: ignore[misc]
    assert isinstance(BASELINE, Parachute)
