"""parachute.io.flightlog: a CSV flight log in through a TOML description, SI channels out.

Three tiers: bad input (one test each, the message must name the offending column, unit,
sensor or key), unit and geometry checks against exact factors and closed forms, and
acceptance on the shipped Hedy log (TU Wien Space Team, EuRoC 2025).
"""

import math
import pathlib
import textwrap

import numpy as np
import pandas as pd
import pytest

from parachute.io.flightlog import (
    G0,
    R_AIR,
    R_EARTH,
    UNITS,
    WGS84_A,
    WGS84_F,
    barometric_altitude,
    isa_altitude,
    load_description,
    read_log,
    to_si,
)

HEDY = pathlib.Path(__file__).resolve().parents[1] / "data" / "flightlogs" / "hedy" / "hedy.toml"
EPS = np.finfo(float).eps

IMU_CSV = "ts,Ax,Ay,Az,Gx,Gy,Gz\n0.00,1,2,3,10,20,30\n0.01,1,2,3,10,20,30\n0.02,4,5,6,40,50,60\n"
IMU_TOML = """
[files]
imu = "imu.csv"
[time]
column = "ts"
unit = "s"
[sensors.imu]
file = "imu"
ax = { column = "Ax", unit = "m/s^2" }
ay = { column = "Ay", unit = "m/s^2" }
az = { column = "Az", unit = "m/s^2" }
gx = { column = "Gx", unit = "deg/s" }
gy = { column = "Gy", unit = "deg/s" }
gz = { column = "Gz", unit = "deg/s" }
"""


def _log(tmp_path, toml: str, **csvs: str) -> pathlib.Path:
    """Write a description and its CSV files into ``tmp_path``; return the TOML's path."""
    for name, text in csvs.items():
        (tmp_path / f"{name}.csv").write_text(text)
    path = tmp_path / "log.toml"
    path.write_text(textwrap.dedent(toml))
    return path


# ------------------------------------------------------------------ bad input, one test each
def test_column_not_in_csv_is_named(tmp_path):
    path = _log(tmp_path, IMU_TOML.replace('column = "Ay"', 'column = "Ay_g"'), imu=IMU_CSV)
    with pytest.raises(ValueError, match=r"\[sensors.imu\].ay: column 'Ay_g' is not in imu.csv.*its columns are: ts, Ax"):
        read_log(path)


def test_unconvertible_unit_is_named_with_the_accepted_forms(tmp_path):
    path = _log(tmp_path, IMU_TOML.replace('column = "Ax", unit = "m/s^2"', 'column = "Ax", unit = "furlong/s^2"'))
    with pytest.raises(ValueError, match=r"\[sensors.imu\].ax: unit 'furlong/s\^2' cannot be converted.*m/s\^2, ft/s\^2, g"):
        load_description(path)


def test_unit_of_the_wrong_kind_is_named(tmp_path):
    path = _log(tmp_path, IMU_TOML.replace('column = "Gz", unit = "deg/s"', 'column = "Gz", unit = "Pa"'))
    with pytest.raises(ValueError, match=r"\[sensors.imu\].gz: unit 'Pa' is a pressure, not an angular rate.*rad/s, deg/s"):
        load_description(path)


def test_lever_arm_without_an_imu_is_refused(tmp_path):
    toml = """
    [files]
    baro = "baro.csv"
    [time]
    column = "ts"
    [sensors.imu]
    lever_arm = [0.1, 0.0, 0.2]
    """
    with pytest.raises(ValueError, match=r"\[sensors.imu\] gives a lever_arm but no IMU channel"):
        load_description(_log(tmp_path, toml))
    toml = """
    [files]
    baro = "baro.csv"
    [time]
    column = "ts"
    [sensors.baro]
    file = "baro"
    pressure = { column = "P", unit = "Pa" }
    lever_arm = [0.1, 0.0, 0.2]
    """
    with pytest.raises(ValueError, match=r"\[sensors.baro\] has a lever_arm, but a lever arm belongs to the IMU"):
        load_description(_log(tmp_path, toml))


def test_axis_mapping_naming_an_unknown_axis_is_refused(tmp_path):
    path = _log(tmp_path, IMU_TOML + 'axes = { x = "-Aw", y = "Ax", z = "Az" }\n')
    with pytest.raises(ValueError, match=r"axes.x = '-Aw' names an unknown sensor axis 'Aw'; accepted: .*Ax, .*Ay"):
        load_description(path)


def test_axis_mapping_must_be_a_rotation(tmp_path):
    with pytest.raises(ValueError, match=r"axes = .* is a reflection"):
        load_description(_log(tmp_path, IMU_TOML + 'axes = { x = "Ay", y = "Ax", z = "Az" }\n'))
    with pytest.raises(ValueError, match=r"axes = .* uses a sensor axis twice"):
        load_description(_log(tmp_path, IMU_TOML + 'axes = { x = "Ax", y = "x", z = "Az" }\n'))


def test_window_outside_the_record_is_refused(tmp_path):
    path = _log(tmp_path, IMU_TOML + "[phase]\nwindow = [0.0, 5.0]\n", imu=IMU_CSV)
    with pytest.raises(ValueError, match=r"\[phase\] 'phase' window \[0, 5\] s lies outside the record \[0, 0.02\] s"):
        read_log(path)


def test_empty_window_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"\[phase\].window = \[0.02, 0.01\] s is empty"):
        load_description(_log(tmp_path, IMU_TOML + "[phase]\nwindow = [0.02, 0.01]\n"))
    log = read_log(_log(tmp_path, IMU_TOML, imu=IMU_CSV))
    with pytest.raises(ValueError, match=r"window \[0.003, 0.007\] s is empty: no sensor sampled"):
        log.phase((0.003, 0.007))


def test_time_going_backwards_names_the_row(tmp_path):
    csv = IMU_CSV + "0.015,1,2,3,10,20,30\n"
    with pytest.raises(ValueError, match=r"file 'imu' \(imu.csv\): time column 'ts' is not increasing: it goes backwards at data row 3"):
        read_log(_log(tmp_path, IMU_TOML, imu=csv))


def test_missing_file_is_named(tmp_path):
    with pytest.raises(ValueError, match=r"file 'imu': '.*imu.csv' does not exist"):
        read_log(_log(tmp_path, IMU_TOML))
    with pytest.raises(ValueError, match=r"log description '.*nothing.toml' does not exist"):
        load_description(tmp_path / "nothing.toml")


@pytest.mark.parametrize(
    "extra,where",
    [
        ("colour = \"red\"\n", r"'colour' in the log description; the known keys are: name, description, files"),
        ("[vehicle]\nmass_kg = 17.2\n", r"'mass_kg' in \[vehicle\]; the known keys are: mass, payload_mass"),
        ("[phase]\nafter = \"apogee\"\nuntil = \"end\"\nstart = 1.0\n", r"'start' in \[phase\]; the known keys are: name, window, after"),
    ],
)
def test_unknown_keys_are_named_with_the_known_ones(tmp_path, extra, where):
    toml = IMU_TOML.replace("[files]", extra + "[files]") if not extra.startswith("[") else IMU_TOML + extra
    with pytest.raises(ValueError, match=r"unknown key " + where):
        load_description(_log(tmp_path, toml))


def test_unknown_key_in_a_sensor_table(tmp_path):
    with pytest.raises(ValueError, match=r"unknown key 'rate' in \[sensors.imu\]; the known keys are: file, ax"):
        load_description(_log(tmp_path, IMU_TOML + "rate = 100\n"))


# ------------------------------------------------------------------ units and clocks
#: Exact factors to SI, each as its definition gives it (NIST SP 811, 2008, Appendix B).
EXACT = {
    "ft": 0.3048,  # international foot, exact
    "km": 1000.0,
    "ft/s": 0.3048,
    "km/h": 1000.0 / 3600.0,
    "ft/s^2": 0.3048,
    "g": 9.80665,  # standard gravity, exact (3rd CGPM, 1901)
    "deg/s": math.pi / 180.0,
    "deg": math.pi / 180.0,
    "hPa": 100.0,
    "kPa": 1000.0,
    "mbar": 100.0,
    "bar": 1e5,
    "psi": 6894.757293168,  # lbf/in^2 = 0.45359237 kg * 9.80665 m/s^2 / (0.0254 m)^2, to 13 digits
    "ms": 1e-3,
    "us": 1e-6,
}


@pytest.mark.parametrize("unit", sorted(EXACT))
def test_unit_factors_are_the_exact_definitions(unit):
    # one multiplication each way: two roundings; psi's reference carries 13 digits
    tol = 5e-13 if unit == "psi" else 2 * EPS
    assert UNITS[unit][1] == pytest.approx(EXACT[unit], rel=tol)
    assert to_si([2.0], unit)[0] == pytest.approx(2.0 * EXACT[unit], rel=tol)


def test_temperature_offset_and_scale():
    assert to_si([0.0, 100.0], "degC").tolist() == [273.15, 373.15]
    assert to_si([123.0], "m/s^2", scale=0.01)[0] == pytest.approx(1.23, rel=2 * EPS)


def test_channels_are_converted_with_their_scale(tmp_path):
    toml = IMU_TOML.replace('column = "Ax", unit = "m/s^2"', 'column = "Ax", unit = "g", scale = -0.5')
    log = read_log(_log(tmp_path, toml, imu=IMU_CSV))
    np.testing.assert_allclose(log.tables["imu"]["ax"], [-0.5 * 9.80665, -0.5 * 9.80665, -2 * 9.80665], rtol=2 * EPS)
    np.testing.assert_allclose(log.tables["imu"]["r"], np.radians([30, 30, 60]), rtol=2 * EPS)


def test_unix_epoch_stamps_are_made_relative_and_never_refused_as_non_uniform(tmp_path):
    # microsecond epoch stamps (1.76e15: beyond float64's integer-exact 2^53 once in ns, and a
    # plain float conversion would round them to 0.25 us) at irregular intervals, and a
    # second file stamped in epoch milliseconds that starts 1.5 s later
    steps = np.array([0, 10_000, 10_003, 19_999, 500_000, 1_000_001])  # us, irregular with a gap
    t_us = 1_760_000_000_000_000 + np.cumsum(steps)
    imu = "t," + ",".join(["Ax", "Ay", "Az"]) + "\n" + "".join(f"{t},0,0,-9.8\n" for t in t_us)
    t_ms = 1_760_000_000_000 + 1500 + np.array([0, 250, 500])
    baro = "t,P\n" + "".join(f"{t},101325\n" for t in t_ms)
    toml = """
    [files]
    imu = "imu.csv"
    baro = { path = "baro.csv", time = { column = "t", unit = "ms", epoch = true } }
    [time]
    column = "t"
    unit = "us"
    epoch = true
    [sensors.imu]
    file = "imu"
    ax = { column = "Ax", unit = "m/s^2" }
    ay = { column = "Ay", unit = "m/s^2" }
    az = { column = "Az", unit = "m/s^2" }
    [sensors.baro]
    file = "baro"
    pressure = { column = "P", unit = "Pa" }
    """
    log = read_log(_log(tmp_path, toml, imu=imu, baro=baro))
    t = log.tables["imu"].index.to_numpy()
    assert t.dtype == np.float64
    # the integer differences are exact, then one rounding in the conversion to seconds
    np.testing.assert_allclose(t, np.cumsum(steps) * 1e-6, rtol=2 * EPS, atol=0)
    np.testing.assert_allclose(log.tables["baro"].index, [1.5, 1.75, 2.0], rtol=2 * EPS)
    assert log.epoch_origin == 1_760_000_000.0
    assert log.span == (0.0, 2.0)


def test_epoch_seconds_as_floats_are_accepted(tmp_path):
    t = 1_760_000_000.0 + np.array([0.0, 0.1, 0.35, 2.0])
    csv = "ts,P\n" + "".join(f"{v:.6f},1000\n" for v in t)
    toml = """
    [files]
    b = "b.csv"
    [time]
    column = "ts"
    epoch = true
    [sensors.baro]
    file = "b"
    pressure = { column = "P", unit = "hPa" }
    """
    log = read_log(_log(tmp_path, toml, b=csv))
    # a float64 epoch stamp near 1.76e9 s holds 2^-22 s = 2.4e-7 s; the difference, 2 of them
    np.testing.assert_allclose(log.tables["baro"].index, [0.0, 0.1, 0.35, 2.0], atol=2 * 2.0**-22)


# ------------------------------------------------------------------ atmospheres
#: ICAO layer bases [m geopotential]; a test height stays 1 m clear of them (see below).
_BASES = (0.0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3)


def test_isa_altitude_inverts_ambiance_pressures():
    """ambiance (the backend of EarthStandardAtmosphere) forward, ours inverse.

    Bound: both evaluate the same closed forms with the same constants, so they differ by
    rounding only.  A relative pressure error dp/p moves the altitude by H_s dp/p, with the
    scale height H_s = R T / g0 <= 287.05 * 320.65 / 9.80665 = 9386 m; with the project's
    budget of 1e3 roundings per evaluation (tests/_bounds.py) that is 9386 * 1e3 * eps
    = 2.1e-9 m.  ICAO tabulates the base pressures to 6 digits, so the layer formulas jump by
    up to 3e-6 relative at a base, which is 3e-6 * 9386 m = 0.03 m of height: heights within
    1 m of a base could fall on either side and are left out.
    """
    from ambiance import Atmosphere

    rng = np.random.default_rng(35)
    h = rng.uniform(-4990.0, 80_900.0, 2000)
    big_h = R_EARTH * h / (R_EARTH + h)
    h = h[np.min(np.abs(big_h[:, None] - np.array(_BASES)), axis=1) > 1.0]
    p = Atmosphere(h).pressure
    bound = R_AIR * 320.65 / G0 * 1e3 * EPS
    np.testing.assert_allclose(isa_altitude(p), h, rtol=0, atol=bound)


def test_barometric_formula_is_the_isa_troposphere():
    """With the ICAO sea-level reference, the barometric formula is the ISA's first layer.

    The barometric formula gives geopotential height; the ISA converts it to geometric,
    h = r H / (r - H).  Undo that and the two agree to rounding (bound as above).  Below
    sea level the ISA counts from its -5 km base, whose tabulated 6-digit pressure puts
    it 2 mm away from the sea-level formula, so the check stays in 0-11 km.
    """
    h = np.linspace(0.0, 10_900.0, 301)
    p = np.array([_isa_pressure(x) for x in h])
    big_h = barometric_altitude(p, 101325.0, 288.15, 0.0065)
    np.testing.assert_allclose(R_EARTH * big_h / (R_EARTH + 0.0 - big_h), isa_altitude(p), rtol=0,
                               atol=R_AIR * 320.65 / G0 * 1e3 * EPS)  # fmt: skip


def _isa_pressure(h: float) -> float:
    """ICAO first-layer pressure at geometric altitude h [m] (the forward formula)."""
    big_h = R_EARTH * h / (R_EARTH + h)
    return 101325.0 * (1.0 - 0.0065 * big_h / 288.15) ** (G0 / (R_AIR * 0.0065))


def test_baro_table_heights_of_a_synthetic_isa_profile(tmp_path):
    h = np.array([150.0, 150.0, 800.0, 2500.0, 5200.0, 3000.0])
    p = [_isa_pressure(x) for x in h]
    csv = "ts,P\n" + "".join(f"{i * 0.5},{v / 100:.12f}\n" for i, v in enumerate(p))
    toml = """
    [files]
    b = "b.csv"
    [time]
    column = "ts"
    [sensors.baro]
    file = "b"
    pressure = { column = "P", unit = "hPa" }
    ground_duration = 0.6
    """
    log = read_log(_log(tmp_path, toml, b=csv))
    b = log.tables["baro"]
    # the CSV holds p / 100 to 12 decimals: 5e-13 hPa = 5e-11 Pa, 5e-11 / p * 9386 m < 1e-11 m
    np.testing.assert_allclose(b["altitude"], h, rtol=0, atol=1e-8)
    np.testing.assert_allclose(b["height"], h - 150.0, rtol=0, atol=1e-8)
    assert "ICAO 1993" in b.attrs["altitude"]
    assert log.events.apogee_time == 2.0 and log.events.altitude_channel == "baro.height"


def test_isa_altitude_is_the_model_of_earth_standard_atmosphere():
    """The altitude of a pressure, put back into the package's EarthStandardAtmosphere,
    gives that pressure again through the gas law, p = rho R T (ambiance's temperature).

    Bound: the altitude carries 2.1e-9 m (above), 2.1e-9 / 9386 m = 2e-13 of pressure, and
    the gas law and density a few roundings: rtol 1e3 eps.
    """
    from ambiance import Atmosphere

    from parachute.environment import EarthStandardAtmosphere

    atm = EarthStandardAtmosphere()
    for p in (101325.0, 99604.68, 51343.0, 20000.0, 1000.0):
        h = float(isa_altitude(p))
        rho = atm.density(h)
        assert rho * R_AIR * float(Atmosphere(h).temperature[0]) == pytest.approx(p, rel=1e3 * EPS)


# ------------------------------------------------------------------ GNSS
def test_gnss_north_east_of_a_track_of_known_displacement(tmp_path):
    """A leg north along the meridian, then a leg east along the parallel.

    North leg: an arc of length d along a meridian of curvature radius M appears in the
    tangent plane at its start shortened to M sin(d / M) = d - d^3 / (6 M^2); the radius
    varies along the arc (the arc is found with the midpoint radius) and tilts the chord by
    terms of order e^2 d^3 / M^2, so the bound is d^3 / (3 M_min^2), M_min = a (1 - e^2).  East leg, exactly: a point an arc s along the
    parallel of radius N cos(lat) lies at east = N cos(lat) sin(dlon) and
    north = N sin(lat) cos(lat) (1 - cos(dlon)) from the start (ECEF geometry); rounding of
    the Earth-centred coordinates (6.4e6 m) is 1e3 eps of that, 1.4e-9 m.
    """
    lat0, lon0 = math.radians(39.39046096801758), math.radians(-8.288534164428711)
    e2 = WGS84_F * (2 - WGS84_F)
    m = WGS84_A * (1 - e2) / (1 - e2 * math.sin(lat0) ** 2) ** 1.5
    n = WGS84_A / math.sqrt(1 - e2 * math.sin(lat0) ** 2)
    d = np.array([0.0, 250.0, 1000.0, 2000.0])  # m north, along the meridian

    def radius(lat):  # meridional radius of curvature
        return WGS84_A * (1 - e2) / (1 - e2 * math.sin(lat) ** 2) ** 1.5

    # the arc to lat0 + dlat is d = M(mid) dlat to third order (midpoint rule; its error,
    # M'' dlat^3 / 24, is e^2 d^3 / M^2 = 1e-7 m at 2 km): solve by fixed point
    dlat = d / m
    for _ in range(5):
        dlat = d / np.array([radius(lat0 + x / 2) for x in dlat])
    lat_n = lat0 + dlat
    s = np.array([300.0, 1500.0])  # m east along the parallel through the first fix
    dlon = s / (n * math.cos(lat0))
    lat = np.r_[lat_n, [lat0, lat0]]
    lon = np.r_[np.full(4, lon0), lon0 + dlon]
    csv = "ts,lat,lon\n" + "".join(f"{i * 0.2:.1f},{math.degrees(a)!r},{math.degrees(b)!r}\n"
                                   for i, (a, b) in enumerate(zip(lat, lon)))  # fmt: skip
    toml = """
    [files]
    g = "g.csv"
    [time]
    column = "ts"
    [sensors.gnss]
    file = "g"
    latitude = { column = "lat", unit = "deg" }
    longitude = { column = "lon", unit = "deg" }
    """
    g = read_log(_log(tmp_path, toml, g=csv)).tables["gnss"]
    rounding = 1e3 * EPS * WGS84_A
    m_min = WGS84_A * (1 - e2)
    # the degrees written with repr() round-trip; the deg -> rad conversion adds 1 ulp of lat
    deg_round = 2 * EPS * lat0 * m
    np.testing.assert_allclose(g["north"].iloc[:4], d, rtol=0, atol=d.max() ** 3 / (3 * m_min**2) + rounding + deg_round)
    np.testing.assert_allclose(g["east"].iloc[:4], 0.0, atol=rounding + 2 * EPS * abs(lon0) * n)
    east = n * math.cos(lat0) * np.sin(dlon)
    north = n * math.sin(lat0) * math.cos(lat0) * (1 - np.cos(dlon))
    np.testing.assert_allclose(g["east"].iloc[4:], east, rtol=0, atol=rounding + 2 * EPS * abs(lon0) * n)
    np.testing.assert_allclose(g["north"].iloc[4:], north, rtol=0, atol=rounding + deg_round)
    assert g["latitude"].iloc[0] == pytest.approx(lat0, rel=2 * EPS)  # radians inside


# ------------------------------------------------------------------ IMU axes
def test_imu_axis_mapping_turns_both_triads(tmp_path):
    # body x = -sensor y, body y = sensor x, body z = sensor z: a quarter turn about z
    toml = IMU_TOML + 'axes = { x = "-Ay", y = "x", z = "gz" }\nlever_arm = [0.1, -0.2, 0.3]\n'
    log = read_log(_log(tmp_path, toml, imu=IMU_CSV))
    imu = log.tables["imu"]
    np.testing.assert_array_equal(imu[["ax", "ay", "az"]].to_numpy(), [[-2, 1, 3], [-2, 1, 3], [-5, 4, 6]])
    np.testing.assert_allclose(imu[["p", "q", "r"]].to_numpy(), np.radians([[-20, 10, 30], [-20, 10, 30], [-50, 40, 60]]), rtol=2 * EPS)
    np.testing.assert_allclose(imu["specific_force"], np.sqrt([14, 14, 77]), rtol=2 * EPS)
    np.testing.assert_array_equal(log.description.imu.lever_arm, [0.1, -0.2, 0.3])


def test_an_incomplete_triad_is_refused(tmp_path):
    toml = IMU_TOML.replace('az = { column = "Az", unit = "m/s^2" }\n', "")
    with pytest.raises(ValueError, match=r"\[sensors.imu\] gives ax, ay but not az"):
        load_description(_log(tmp_path, toml))


def test_peak_acceleration_after_apogee_finds_the_opening_shock(tmp_path):
    # a boost of 60 m/s^2 before apogee, an opening shock of 30 m/s^2 after it
    t = np.arange(0.0, 10.0, 0.5)
    height = 100 * t * (8 - t)  # apogee at t = 4 s
    acc = np.where(t == 1.0, 60.0, np.where(t == 6.0, 30.0, 9.8))
    csv = "ts,h,a\n" + "".join(f"{a},{b},{c}\n" for a, b, c in zip(t, height, acc))
    toml = """
    [files]
    f = "f.csv"
    [time]
    column = "ts"
    [channels.fc]
    file = "f"
    height = { column = "h", unit = "m" }
    acc = { column = "a", unit = "m/s^2" }
    [events]
    altitude = "fc.height"
    acceleration = "fc.acc"
    acceleration_after = "apogee"
    [phase]
    after = "peak_acceleration"
    duration = 2.0
    """
    log = read_log(_log(tmp_path, toml, f=csv))
    assert (log.events.apogee_time, log.events.peak_acceleration_time, log.events.peak_acceleration) == (4.0, 6.0, 30.0)
    assert log.phase_window == (6.0, 8.0)
    everywhere = read_log(_log(tmp_path, toml.replace('acceleration_after = "apogee"', ""), f=csv))
    assert everywhere.events.peak_acceleration_time == 1.0


def test_epoch_and_relative_stamps_cannot_be_mixed(tmp_path):
    toml = """
    [files]
    a = { path = "a.csv", time = { column = "t", unit = "us", epoch = true } }
    b = "b.csv"
    [time]
    column = "t"
    [channels.a]
    file = "a"
    x = { column = "x", unit = "m" }
    [channels.b]
    file = "b"
    x = { column = "x", unit = "m" }
    """
    with pytest.raises(ValueError, match=r"files a have epoch stamps but b do not"):
        read_log(_log(tmp_path, toml, a="t,x\n1760000000000000,1\n", b="t,x\n0.0,1\n"))


# ------------------------------------------------------------------ reading
def test_each_file_is_read_once_and_each_sensor_keeps_its_stamps(tmp_path, monkeypatch):
    calls = []
    real = pd.read_csv

    def counting(path, *args, **kwargs):
        calls.append(pathlib.Path(path).name)
        return real(path, *args, **kwargs)

    monkeypatch.setattr(pd, "read_csv", counting)
    csv = "ts,P,height\n0.0,100000,0\n0.3,99990,1\n1.7,99980,2\n"
    toml = IMU_TOML.replace('imu = "imu.csv"', 'imu = "imu.csv"\nb = "b.csv"') + """
[sensors.baro]
file = "b"
pressure = { column = "P", unit = "Pa" }
[channels.filter]
file = "b"
height = { column = "height", unit = "ft" }
"""
    log = read_log(_log(tmp_path, toml, imu=IMU_CSV, b=csv))
    assert sorted(calls) == ["b.csv", "imu.csv"]  # b.csv feeds two tables, read once
    np.testing.assert_array_equal(log.tables["baro"].index, [0.0, 0.3, 1.7])  # gapped: kept as stamped
    np.testing.assert_array_equal(log.tables["imu"].index, [0.0, 0.01, 0.02])
    np.testing.assert_allclose(log.tables["filter"]["height"], [0.0, 0.3048, 0.6096], rtol=2 * EPS)
    both = log.to_dataframe()
    assert len(both) == 5 and both["baro.pressure"].isna().sum() == 2  # a union, not a resampling


def test_reading_writes_nothing(tmp_path):
    path = _log(tmp_path, IMU_TOML, imu=IMU_CSV)
    before = {p: p.stat().st_mtime_ns for p in tmp_path.iterdir()}
    read_log(path).phase((0.0, 0.02))
    assert {p: p.stat().st_mtime_ns for p in tmp_path.iterdir()} == before


# ------------------------------------------------------------------ acceptance: Hedy
#: Reference values (the task's issue 35, from RocketPy's Hedy example and its log), each
#: with the tolerance of half a unit in its last quoted digit.
HEDY_REF = {
    "apogee_altitude": (5230.0, 0.5),  # m, "5230 m"
    "apogee_time": (33.3, 0.05),  # s, "about 33.3 s"
    "peak_acceleration": (88.0, 0.5),  # m/s^2, "about 88 m/s^2"
    "peak_acceleration_time": (38.56, 0.005),  # s, "near 38.56 s"
    "drogue_duration": (210.0, 5.0),  # s, "about 210 s" (two significant digits)
}


def test_hedy_files_are_the_originals():
    """The vendored files decompress to the bytes RocketPy holds (hashes in the data README)."""
    import gzip
    import hashlib
    import re

    readme = (HEDY.parent / "README.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| `(\w+\.csv\.gz)` \| `[^`]+` \| `([0-9a-f]{64})` \|$", readme, flags=re.M)
    assert len(rows) == 4
    for name, digest in rows:
        assert hashlib.sha256(gzip.decompress((HEDY.parent / name).read_bytes())).hexdigest() == digest


@pytest.fixture(scope="module")
def hedy():
    return read_log(HEDY)


@pytest.mark.parametrize("name", ["apogee_altitude", "apogee_time", "peak_acceleration", "peak_acceleration_time"])
def test_hedy_events(hedy, name):
    # each event is one logged sample (a maximum, or the norm of three logged components:
    # rounding 1e-14 m/s^2), so the tolerance is the reference's own digits
    ref, tol = HEDY_REF[name]
    assert getattr(hedy.events, name) == pytest.approx(ref, abs=tol)


def test_hedy_drogue_phase(hedy):
    t0, t1 = hedy.phase_window
    ref, tol = HEDY_REF["drogue_duration"]
    assert t1 - t0 == pytest.approx(ref, abs=tol)
    drogue = hedy.phase()
    assert drogue.window == (t0, t1) and drogue.tables["imu"].index[0] == t0
    assert drogue.events == hedy.events  # the whole record's
    # under the drogue the airframe hangs tail down: the specific force points up the body z
    assert drogue.tables["imu"]["az"].median() < -5.0


def test_hedy_sampling(hedy):
    s = hedy.sampling()
    for k in ("imu", "baro", "flight"):
        assert s.loc[k, "median_dt"] == pytest.approx(0.01, abs=1e-9) and s.loc[k, "gaps"] == 0
    assert s.loc["gnss", "median_dt"] == pytest.approx(0.2, abs=1e-9) and s.loc["gnss", "max_dt"] == pytest.approx(4.0, abs=1e-9)
    assert hedy.description.vehicle.mass == 17.2 and hedy.description.vehicle.drag_area_sd is None


# ------------------------------------------------------------------ the layout options other loggers need
LAYOUT_CSV = """exported by some logger
#  ts , P ,  alt, state , alt
0.0,  100000, 1.0,  pad , 10.0
0.1,  100000, 1.0,  pad , 10.0
0.1,  100000, 1.0,  pad , 10.0
0.2,   99990, 2.0, boost, 11.0
0.3,   99990, 2.0, boost, 12.0  # GNSS row: the barometer's values held
0.4,   99980, 3.0, drogue, 13.0
0.5,   99970, 4.0, drogue, 14.0
"""
LAYOUT_TOML = """
[files]
log = { path = "log.csv", skip_lines = 1, comment = "#", repeated_rows = "drop" }
[time]
column = "ts"
[sensors.baro]
file = "log"
pressure = { column = "P", unit = "hPa", scale = 0.01 }
drop_held = true
[channels.alts]
file = "log"
first = { column = "alt", occurrence = 1, unit = "m" }
second = { column = "alt", occurrence = 2, unit = "ft" }
[events]
states = { file = "log", column = "state" }
[phase]
after = { state = "boost" }
until = { state = "drogue" }
"""


def test_layout_options_comment_header_padding_repeats_held_rows_and_states(tmp_path):
    log = read_log(_log(tmp_path, LAYOUT_TOML, log=LAYOUT_CSV))
    alts = log.tables["alts"]
    np.testing.assert_array_equal(alts.index, [0.0, 0.1, 0.2, 0.3, 0.4, 0.5])  # one 0.1 row dropped
    np.testing.assert_array_equal(alts["first"], [1.0, 1.0, 2.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(alts["second"], np.array([10, 10, 11, 12, 13, 14]) * 0.3048)
    baro = log.tables["baro"]  # the rows that hold the last pressure are left out of its table only
    np.testing.assert_array_equal(baro.index, [0.0, 0.2, 0.4, 0.5])
    np.testing.assert_array_equal(baro["pressure"], [100000.0, 99990.0, 99980.0, 99970.0])
    assert log.events.states == {"pad": 0.0, "boost": 0.2, "drogue": 0.4}
    assert log.phase_window == (0.2, 0.4)
    assert len(log.notes) == 2 and "1 rows identical" in log.notes[0] and "2 of 6 rows" in log.notes[1]


@pytest.mark.parametrize("edit, words", [
    (lambda s: s.replace("occurrence = 2, ", ""), r"\[channels.alts\].second: column 'alt' appears 2 times in log.csv's header \(at positions 3, 5\); say which with occurrence = 1 to 2"),
    (lambda s: s.replace("occurrence = 2", "occurrence = 3"), r"occurrence = 3, but column 'alt' appears 2 times"),
    (lambda s: s.replace('repeated_rows = "drop"', 'repeated_rows = "keep"'), r"\[files\].log.repeated_rows = 'keep'; accepted: \"refuse\", \"drop\""),
    (lambda s: s.replace(', repeated_rows = "drop"', ""), r"repeats its stamp at data row 2 .*identical in every field.*repeated_rows = \"drop\" in \[files\].log"),
    (lambda s: s.replace('skip_lines = 1, ', ""), r"log.csv\) is not a readable CSV: its header line \(1: exported by some logger\) has 1 names, and a data row has more fields"),
    (lambda s: s.replace('comment = "#"', 'comment = "##"'), r"\[files\].log.comment must be one character"),
    (lambda s: s.replace('{ state = "boost" }', '{ state = "coast" }'), r"\[phase\] after = \{ state = 'coast' \}: the log's states column holds no such state; its states are: 'pad', 'boost', 'drogue'"),
    (lambda s: s.replace('after = { state = "boost" }\nuntil = { state = "drogue" }', 'after = { state = "drogue" }\nuntil = { state = "boost" }'),
     r"its end, state 'boost' at 0.2 s, does not follow its start at 0.4 s"),
    (lambda s: s.replace('states = { file = "log", column = "state" }', ""), r"\[phase\] names a state, but \[events\] has no states column"),
    (lambda s: s.replace("drop_held = true", 'drop_held = "yes"'), r"\[sensors.baro\].drop_held must be true, false or a list of CSV column names"),
    (lambda s: s.replace("drop_held = true", 'drop_held = ["P", "Q"]'), r"\[sensors.baro\].drop_held: column 'Q' is not in log.csv"),
    (lambda s: s + 'altitude = "baro"\n', r"\[phase\].altitude must be a channel \"table.column\""),
])  # fmt: skip
def test_layout_options_bad_input_is_named(tmp_path, edit, words):
    with pytest.raises(ValueError, match=words):
        read_log(_log(tmp_path, edit(LAYOUT_TOML), log=LAYOUT_CSV))


def test_backwards_stamps_are_refused_unless_the_description_sorts(tmp_path):
    csv = "ts,P\n0.2,99990\n0.0,100000\n0.1,99995\n0.3,99985\n"
    toml = '[files]\nb = "b.csv"\n[time]\ncolumn = "ts"\n[sensors.baro]\nfile = "b"\npressure = { column = "P", unit = "Pa" }\n'
    with pytest.raises(ValueError, match=r"goes backwards at data row 1 .*data row 0\): 0.2 then 0.0 s; .*order = \"sort\" in \[files\].b"):
        read_log(_log(tmp_path, toml, b=csv))
    log = read_log(_log(tmp_path, toml.replace('b = "b.csv"', 'b = { path = "b.csv", order = "sort" }'), b=csv))
    np.testing.assert_array_equal(log.tables["baro"].index, [0.0, 0.1, 0.2, 0.3])
    np.testing.assert_array_equal(log.tables["baro"]["pressure"], [100000, 99995, 99990, 99985])  # rows moved whole
    assert "2 of 4 rows moved" in log.notes[0] or "3 of 4 rows moved" in log.notes[0]


def test_text_in_a_numeric_column_names_the_row(tmp_path):
    csv = "ts,P\n0.0,100000\n0.1,99x95\n"
    toml = '[files]\nb = "b.csv"\n[time]\ncolumn = "ts"\n[sensors.baro]\nfile = "b"\npressure = { column = "P", unit = "Pa" }\n'
    with pytest.raises(ValueError, match=r"\[sensors.baro\].pressure: column 'P' of b.csv is not numeric \(data row 1 holds '99x95'\)"):
        read_log(_log(tmp_path, toml, b=csv))


def test_semicolons_decimal_commas_and_an_offset(tmp_path):
    """A European export (";" between fields, "," as the decimal mark) and a height above a
    pad at 1401 m read as an altitude above sea level: 1401 + 0.3048 * 12.5 m."""
    csv = "t;h_agl;P\n0,0;12,5;850,25\n0,1;13,0;850,20\n"
    toml = """
    [files]
    x = { path = "x.csv", delimiter = ";", decimal = "," }
    [time]
    column = "t"
    [channels.flight]
    file = "x"
    altitude = { column = "h_agl", unit = "feet", offset = 1401.0 }
    pressure = { column = "P", unit = "mb" }
    """
    log = read_log(_log(tmp_path, toml, x=csv))
    flight = log.tables["flight"]
    np.testing.assert_array_equal(flight.index, [0.0, 0.1])
    assert flight["altitude"].iloc[0] == 12.5 * 0.3048 + 1401.0
    assert flight["pressure"].iloc[0] == 850.25 * 100.0
    with pytest.raises(ValueError, match=r"\[files\].x: delimiter ';', decimal ';' and comment None must differ"):
        load_description(_log(tmp_path, toml.replace('decimal = ","', 'decimal = ";"')))
    with pytest.raises(ValueError, match=r"\[channels.flight\].altitude.offset must be a finite number"):
        load_description(_log(tmp_path, toml.replace("offset = 1401.0", 'offset = "1401 m"')))
