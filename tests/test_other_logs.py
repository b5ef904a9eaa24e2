"""Flight logs from other avionics: Prometheus's Altus Metrum TeleMega and Juno III's RRC3 and GNSS.

Each vendored file is the original (its SHA-256 against its README), each description
reads its log, the schema's extensions that these logs need do what the schema says
(comment header, padded fields, repeated column names, repeated rows, held rows, flight
states, backwards stamps sorted only when asked), the descent study runs on each and
agrees with the flight computers' own independent velocity, and hostile variants of a
real log are refused naming the column, unit or sensor, with nothing written.
"""

import gzip
import hashlib
import json
import math
import pathlib
import re

import numpy as np
import pytest

from parachute.io.flightlog import read_log

ROOT = pathlib.Path(__file__).resolve().parents[1] / "data" / "flightlogs"
PROMETHEUS = ROOT / "prometheus" / "prometheus.toml"
TELEMETRUM = ROOT / "prometheus" / "prometheus_telemetrum.toml"
JUNO = ROOT / "juno3" / "juno3.toml"
R_GEOPOTENTIAL = 6356766.0  # m, the ICAO's Earth radius for geopotential height


def _readme_hashes(folder: pathlib.Path) -> dict[str, str]:
    rows = re.findall(r"^\| `([^`]+\.gz)` \| `[^`]+` \| `([0-9a-f]{64})` \|$", (folder / "README.md").read_text(), re.MULTILINE)
    return dict(rows)


@pytest.mark.parametrize("folder", ["hedy", "prometheus", "juno3"])
def test_each_vendored_file_is_the_original_and_small(folder):
    d = ROOT / folder
    hashes = _readme_hashes(d)
    assert hashes and set(hashes) == {p.name for p in d.glob("*.gz")}
    for name, digest in hashes.items():
        raw = (d / name).read_bytes()
        assert hashlib.sha256(gzip.decompress(raw)).hexdigest() == digest, name
        assert raw[4:8] == b"\0\0\0\0"  # gzip -n: no time stamp in the header
        assert len(raw) < 1_500_000
    assert (d / "LICENSE").read_text().startswith("MIT License")


@pytest.fixture(scope="module")
def prometheus():
    return read_log(PROMETHEUS)


@pytest.fixture(scope="module")
def juno():
    return read_log(JUNO)


def test_telemega_states_repeated_rows_and_repeated_names(prometheus):
    log = prometheus
    assert list(log.events.states) == ["boost", "coast", "drogue", "main", "landed"]
    assert log.events.states["drogue"] == 28.5 and log.events.states["main"] == 157.97
    assert log.phase_window == (28.5 + 15.0, 157.97)
    # 6234 data rows, 511 of them copies of the row before: every table has the rest
    assert len(log.tables["flight"]) == 6234 - 511
    assert np.all(np.diff(log.tables["flight"].index) > 0)
    assert any("511 rows identical" in n for n in log.notes)
    # the two columns named "altitude": the barometric one and the GNSS's, read apart
    pad = log.tables["flight"]["altitude"].iloc[0], log.tables["gnss_fix"]["altitude"].iloc[0]
    assert pad == (1330.09, 1394.0)


def test_telemega_barometer_keeps_its_own_samples_only(prometheus):
    """The held rows left out, the barometer's stamps under the drogue fall on its 0.1 s grid."""
    baro = prometheus.tables["baro"]
    t = baro.index.to_numpy()
    drogue = t[(t > 30.0) & (t < 157.0)]
    steps = np.round(np.diff(drogue), 6)
    assert set(steps) == {0.1}
    assert len(baro) < len(prometheus.tables["flight"])  # held rows dropped from this table only


def test_isa_inversion_matches_altos_own_pressure_altitude(prometheus):
    """Both turn the same integer pressure into height: ours geometric, AltOS's geopotential.
    After the exact geopotential-to-geometric change, h = R H / (R - H), they agree to a
    fraction of the height of one pressure count (1 Pa is 1 / (rho g), over 0.1 m, here)."""
    baro, flight = prometheus.tables["baro"], prometheus.tables["flight"]
    H = flight["altitude"].reindex(baro.index).to_numpy()
    h = baro["altitude"].to_numpy()
    geometric = R_GEOPOTENTIAL * H / (R_GEOPOTENTIAL - H)
    assert np.max(np.abs(h - geometric)) < 0.5 * 0.1
    assert np.max(h - H) > 3.0  # the change itself is metres at 5 km: the test can tell


def test_juno_gnss_is_sorted_only_because_the_description_says_so(juno):
    gnss = juno.tables["gnss"]
    assert np.all(np.diff(gnss.index) > 0)
    assert gnss.index[0] == -0.7 and gnss.index[-1] == 148.401
    assert any('order = "sort"' in n for n in juno.notes) and any("46 rows identical" in n for n in juno.notes)
    # pressure in hPa: 861.70 hPa on the pad is 86170 Pa
    assert juno.tables["baro"]["pressure"].iloc[0] == pytest.approx(86170.0, rel=1e-15)
    # the receiver's altitude in ft: 4583 ft = 1396.8984 m exactly
    assert juno.tables["gnss_alt"]["altitude"].iloc[0] == pytest.approx(4583 * 0.3048, rel=1e-15)
    assert juno.events.apogee_time == 28.0 and juno.events.peak_acceleration is None


@pytest.fixture(scope="module")
def studies(prometheus, juno):
    from parachute.studies.descent import study_descent

    return {"prometheus": (prometheus, study_descent(prometheus)), "juno": (juno, study_descent(juno))}


@pytest.mark.parametrize("name, speed", [("prometheus", ("flight", "speed")), ("juno", ("gnss_alt", "vertical_speed"))])
def test_descent_study_agrees_with_the_flight_computers_own_velocity(studies, name, speed):
    """The fitted descent rate against an independent estimate (AltOS's filter; the GNSS's
    Doppler vertical speed): their mean difference stays within what the record's own split
    allows, half the windows' relative range in drag area (V goes as (C_D S)^-1/2)."""
    log, s = studies[name]
    f, w = s.fit, s.windows
    assert f.channel == log.description.phase.altitude and f.solver.success
    lo, hi = float(w.table.drag_area.min()), float(w.table.drag_area.max())
    assert lo <= f.drag_area <= hi and f.interval[0] < f.drag_area < f.interval[1]
    table, column = speed
    independent = -log.tables[table][column].reindex(f.t).to_numpy()
    ok = np.isfinite(independent)
    assert ok.sum() > 0.9 * f.t.size
    bias = abs(float(np.mean(f.rate[ok] - independent[ok]))) / float(np.mean(f.rate[ok]))
    assert bias < 0.5 * (hi - lo) / f.drag_area
    # the verdict: an interval that the split does not contradict, or none and the drift
    c = w.consistency
    assert (c.interval is not None) == w.consistent
    if not w.consistent:
        assert math.isfinite(w.drift_per_km) and w.drift_sd_per_km > 0


def test_two_flight_computers_on_one_descent_give_one_drag_area(studies):
    """Prometheus carried a TeleMega and a TeleMetrum, each with its own barometer: the same
    descent measured twice. What the model leaves out (wind, the atmosphere's temperature,
    the drag area's drift) is common to both, so their drag areas differ by far less than
    either interval: here the difference is held to the combined coloured 95 % bound."""
    from parachute.studies.descent import study_descent

    log = read_log(TELEMETRUM)
    assert log.events.states["drogue"] == 29.93 and len(log.tables["flight"]) == 7081 - 1369
    a, b = studies["prometheus"][1].fit, study_descent(log).fit
    assert abs(a.drag_area - b.drag_area) < 1.96 * math.hypot(a.sd, b.sd)


def test_descent_command_on_both_logs(capsys):
    from parachute.cli.app import main

    for path, channel in ((PROMETHEUS, "baro.altitude"), (JUNO, "gnss_alt.altitude")):
        rc = main(["descent", str(path), "--json"])
        out, err = capsys.readouterr()
        assert rc == 0, err
        data = json.loads(out)
        assert data["drag_area"]["value"] > 0 and len(data["drag_area"]["interval_coloured"]) == 2
        assert data["reading"] and data["swing"] is None and "imu" in data["swing_missing"]
        rc = main(["descent", str(path)])
        text, _ = capsys.readouterr()
        assert "as read (the description's choices)" in text
        assert channel == "baro.altitude" or channel in text


# ------------------------------------------------------------------ hostile variants of a real log
def _slice(tmp_path, rows: int = 1600, edit_csv=lambda lines: lines, edit_toml=lambda s: s) -> pathlib.Path:
    """The TeleMega log's header and first rows (into the drogue phase), edited, with its description."""
    lines = gzip.decompress((ROOT / "prometheus" / "telemega.csv.gz").read_bytes()).decode().splitlines()
    lines = [lines[0]] + [ln for ln in lines[1:] if float(ln.split(",")[4]) <= 60.0]
    (tmp_path / "telemega.csv").write_text("\n".join(edit_csv(lines)) + "\n")
    text = PROMETHEUS.read_text().replace('"telemega.csv.gz"', '"telemega.csv"')
    text = text.replace('until = { state = "main" }', "duration = 15.0")
    (tmp_path / "log.toml").write_text(edit_toml(text))
    return tmp_path / "log.toml"


def _field(i, k, value):
    def edit(lines):
        lines = list(lines)
        parts = lines[i].split(",")
        parts[k] = value
        lines[i] = ",".join(parts)
        return lines

    return edit


def _swap(i, j):
    def edit(lines):
        lines = list(lines)
        lines[i], lines[j] = lines[j], lines[i]
        return lines

    return edit


@pytest.mark.parametrize("edit_csv, edit_toml, words", [
    (None, lambda s: s.replace('unit = "Pa"', 'unit = "inHg"'), r"\[sensors\.baro\]\.pressure: unit 'inHg' cannot be converted"),
    (None, lambda s: s.replace('unit = "Pa"', 'unit = "m"'), r"\[sensors\.baro\]\.pressure: unit 'm' is a length, not a pressure"),
    (lambda ls: [ls[0].replace(",pressure,", ",press,")] + ls[1:], None,
     r"\[sensors\.baro\]\.pressure: column 'pressure' is not in telemega\.csv"),
    (_swap(3000, 3001), None, r"time column 'time' is not increasing: it goes backwards at data row 3000 .*order = \"sort\""),
    (None, lambda s: s.replace(', repeated_rows = "drop"', ""), r"repeats its stamp at data row 31 .*repeated_rows = \"drop\""),
    (None, lambda s: s.replace("occurrence = 2, ", ""), r"\[channels\.gnss_fix\]\.altitude: column 'altitude' appears 2 times .*positions 10, 37"),
    (None, lambda s: s.replace('after = { state = "drogue" }', 'after = { state = "apogee" }'),
     r"no such state; its states are: 'boost', 'coast', 'drogue'"),
    (None, lambda s: s.replace("offset = 15.0", "offset = 40.0"), r"\[phase\] 'drogue' window \[68.5, 83.5\] s lies outside the record \[-0.3, 59.91\] s"),
    (_field(2000, 8, " 55x00.00"), None, r"column 'pressure' of telemega\.csv is not numeric \(data row 1999"),
    (None, lambda s: s.replace('"baro.altitude"\n', '"baro.elevation"\n'), r"no channel 'baro\.elevation' \(\[phase\] altitude\)"),
    (None, lambda s: s.replace("mass = 16.911\n", ""), r"--mass: the log description's \[vehicle\] gives no mass"),
    (None, lambda s: s[: s.index("[phase]")], r"the log description has no \[phase\] table: give one"),
])  # fmt: skip
def test_a_hostile_variant_exits_2_naming_it_and_writes_nothing(tmp_path, capsys, edit_csv, edit_toml, words):
    from parachute.cli.app import main

    path = _slice(tmp_path, edit_csv=edit_csv or (lambda ls: ls), edit_toml=edit_toml or (lambda s: s))
    before = sorted(p.name for p in tmp_path.iterdir())
    rc = main(["descent", str(path), "--json"])
    out, err = capsys.readouterr()
    assert rc == 2 and out == "", err
    assert re.search(words, err), err
    assert len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_the_swapped_rows_read_once_the_description_asks_for_a_sort(tmp_path):
    path = _slice(tmp_path, edit_csv=_swap(3000, 3001),
                  edit_toml=lambda s: s.replace('repeated_rows = "drop" }', 'repeated_rows = "drop", order = "sort" }'))
    log = read_log(path)
    assert np.all(np.diff(log.tables["flight"].index) > 0)
    assert any("2 of" in n and "rows moved" in n for n in log.notes)


def test_a_phase_that_runs_on_after_touchdown_ends_its_stretch_at_the_ground(tmp_path):
    """The TeleMega's main phase up to AltOS's "landed" state (237.94 s) holds 15 s on the
    ground; a window there has no descent to fit. The stretch ends where the altitude comes
    within 5 m of the ground's for good, and a record that ends in the air keeps its end."""
    from parachute.studies.descent import study_descent
    from parachute.studies.descent.study import _touchdown

    text = PROMETHEUS.read_text().replace('"telemega.csv.gz"', f'"{(PROMETHEUS.parent / "telemega.csv.gz").as_posix()}"')
    text = text.replace('after = { state = "drogue" }', 'after = { state = "main" }').replace("offset = 15.0", "offset = 5.0")
    text = text.replace('until = { state = "main" }', 'until = { state = "landed" }')
    (tmp_path / "main.toml").write_text(text)
    log = read_log(tmp_path / "main.toml")
    s = study_descent(log)
    alt = log.tables["baro"]["altitude"]
    ground = float(alt.loc[s.stretch[1] :].median())
    assert s.stretch[1] < log.events.states["landed"] - 10.0
    assert abs(float(alt.loc[s.stretch[1]]) - ground) <= 5.0 < float(alt.loc[: s.stretch[1]].iloc[-2]) - ground
    assert s.fit.solver.success and s.fit.drag_area > 0
    airborne = alt.loc[100.0:150.0]  # under the drogue: falls 25 m/s, never on the ground
    assert _touchdown(airborne, float(airborne.index[-1])) == float(airborne.index[-1])
