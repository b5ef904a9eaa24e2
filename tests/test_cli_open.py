"""``parachute open``: the opening load of a preset's canopy (an edge over analysis/opening).

The numbers asserted come from the model's own closed form (Pflanz's X_1 with the apparent
mass and gravity off) and from the preset's fields, which the command must use as its help
says; every bad input exits 2 with a message naming the flag, before anything is written.

Tolerance: the command integrates at the module's default rtol of 1e-8; over the ~100 steps
of a fill the error of V accumulates to ~1e-7 relative at most, and the peak's refinement on
a flat maximum adds only its square, so X agrees with the closed form to 1e-6 (measured:
~1e-8 on the baseline).
"""

import json
import math

import numpy as np
import pytest

from parachute.analysis.opening import pflanz_x1
from parachute.cli.app import main
from parachute.cli.common import fmt
from parachute.model.environment import MARS_ATMOSPHERE, MARS_GRAVITY
from parachute.model.inertia import apparent_terms
from parachute.systems.presets import get_preset

RTOL_X = 1e-6  # see the module docstring
BASE = ["open", "--speed", "50", "--fill-constant", "10"]


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def as_json(capsys, *argv):
    rc, out, err = run(capsys, *argv, "--json")
    assert rc == 0 and err == "", err
    return json.loads(out)


def _value(out: str, label: str) -> str:
    """The value printed on the line that starts with ``label``."""
    line = next(ln for ln in out.splitlines() if ln.strip().startswith(label))
    return line.split()[-2]


# --------------------------------------------------------------------------- output


def test_summary_for_people(capsys):
    rc, out, err = run(capsys, *BASE)
    lines = out.splitlines()
    assert rc == 0 and err == ""
    assert lines[0] == "opening load of baseline (Tables 1-2), n_fill = 10, n = 1, apparent mass on, unreefed"
    d = as_json(capsys, *BASE)
    for label, key, unit in (("peak riser load F_max", "peak_force", "N"),
                             ("time of the peak after line stretch", "peak_time", "s"),
                             ("X = F_max / (½ρV_s² CdS_0), load factor", "load_factor", "-"),
                             ("A, ballistic mass ratio", "ballistic_mass_ratio", "-")):  # fmt: skip
        line = next(ln for ln in lines if ln.strip().startswith(label))
        assert line.split()[-2:] == [fmt(d[key]), unit], line
    assert lines[-1] == (f"verdict: the riser pulls at most {fmt(d['peak_force'])} N, X = {fmt(d['load_factor'])}, "
                         f"{fmt(d['peak_time'])} s after line stretch")  # fmt: skip
    assert "e-" not in out and "nan" not in out.lower() and "inf" not in out


@pytest.mark.parametrize("n", [0.5, 1.0, 2.0, 6.0])
def test_without_apparent_mass_and_gravity_x_is_pflanz(capsys, n):
    """g off, m_a off: the X the command reports is Pflanz's X_1 of the A it reports."""
    argv = [*BASE, "--exponent", f"{n:g}", "--apparent-mass", "off", "--gravity", "off"]
    d = as_json(capsys, *argv)
    A = d["ballistic_mass_ratio"]
    assert d["load_factor"] == pytest.approx(pflanz_x1(A, n), rel=RTOL_X)
    assert d["pflanz_x1"] == pflanz_x1(A, n)
    # and the printed X is that number at the printed digits
    _, out, _ = run(capsys, *argv)
    assert _value(out, "X = F_max") == fmt(pflanz_x1(A, n))
    assert _value(out, "A, ballistic mass ratio") == fmt(A)


def test_mars_heavy_payload_is_pflanz_too(capsys):
    d = as_json(capsys, "open", "--preset", "mars-ringsail", "--speed", "407", "--fill-constant", "10",
                "--apparent-mass", "off", "--gravity", "off")  # fmt: skip
    assert d["ballistic_mass_ratio"] > 10  # the heavy-payload end: the peak at full open
    assert d["load_factor"] == pytest.approx(pflanz_x1(d["ballistic_mass_ratio"], 1.0), rel=RTOL_X)
    assert d["peak_time"] == pytest.approx(d["inputs"]["fill_time"], rel=1e-9)


def test_inputs_come_from_the_preset_fields(capsys):
    """m, D_0, CdS_0, rho, g, the path angle and m_a0 = A_33, as the help says."""
    p = get_preset("baseline").params
    d = as_json(capsys, *BASE)
    i = d["inputs"]
    assert (i["mass"], i["diameter"], i["density"], i["gravity"]) == (p.mass, p.diameter, p.density, p.gravity)
    assert i["drag_area"] == p.ct_trim * math.pi * p.diameter**2 / 4
    assert i["full_apparent_mass"] == i["axial_apparent_mass"] == apparent_terms(p, p.density).a33
    assert i["fill_time"] == 10 * p.diameter / 50
    assert d["ballistic_mass_ratio"] == pytest.approx(2 * p.mass / (p.density * i["drag_area"] * 50 * i["fill_time"]))
    # the baseline's glide: V = 8.425 m/s down a path of 59.96 deg (Table 2's u, w at theta)
    assert i["flight_path_angle_deg"] == pytest.approx(59.955, abs=1e-3)
    off = as_json(capsys, *BASE, "--apparent-mass", "off")
    assert off["inputs"]["full_apparent_mass"] == 0.0 and off["inputs"]["axial_apparent_mass"] > 0
    assert d["load_factor"] > off["load_factor"]  # the apparent mass raises the peak
    # --set reaches the inputs (K_33 doubles A_33), --path-angle and --gravity override the preset
    k = as_json(capsys, *BASE, "--set", "k33=0.8", "--path-angle", "90", "--gravity", "9")
    assert k["inputs"]["axial_apparent_mass"] == pytest.approx(2 * i["axial_apparent_mass"], rel=1e-15)
    assert (k["inputs"]["flight_path_angle_deg"], k["inputs"]["gravity"]) == (90.0, 9.0)


def test_altitude_takes_the_preset_atmosphere(capsys):
    d = as_json(capsys, "open", "--preset", "mars-ringsail", "--speed", "300", "--fill-constant", "8",
                "--altitude", "5000")  # fmt: skip
    assert d["inputs"]["density"] == MARS_ATMOSPHERE.density(5000.0)
    assert d["inputs"]["gravity"] == MARS_GRAVITY.acceleration(5000.0)
    assert d["inputs"]["altitude"] == 5000.0
    # the apparent mass scales with the density at that altitude
    p = get_preset("mars-ringsail").params
    assert d["inputs"]["axial_apparent_mass"] == pytest.approx(apparent_terms(p, d["inputs"]["density"]).a33)
    # without --altitude: params.density, the Table 7 altitude's
    assert as_json(capsys, "open", "--preset", "mars-ringsail", "--speed", "300", "--fill-constant", "8")[
        "inputs"]["density"] == p.density


def test_reefing_stages(capsys):
    argv = [*BASE, "--reef", "0.1@1,0.3@2"]
    d = as_json(capsys, *argv)
    un = as_json(capsys, *BASE)
    st = d["stages"]
    assert [(s["stage"], s["reefed"], s["ratio"]) for s in st] == [(1, True, 0.1), (2, True, 0.3), (3, False, 1.0)]
    assert [s["start"] for s in st] == [0.0, 1.0, 2.0] and st[0]["end"] == 1.0 and st[1]["end"] == 2.0
    assert d["peak_force"] == max(s["peak_force"] for s in st)
    assert d["peak_force"] < 0.8 * un["peak_force"]  # this schedule cuts the light baseline's peak by a third
    # the default fill times: the power law's share of t_f (n = 1: 0.1 t_f, then 0.2 t_f, the rest 0.7 t_f)
    tf = d["inputs"]["fill_time"]
    sched = d["inputs"]["reefing"]
    assert [s["fill_time"] for s in sched["stages"]] == pytest.approx([0.1 * tf, 0.2 * tf])
    assert sched["final_fill_time"] == pytest.approx(0.7 * tf)
    _, out, _ = run(capsys, *argv)
    assert "1 reefed stage" not in out and "2 reefed stages" in out.splitlines()[0]
    table = out.splitlines()[out.splitlines().index(next(ln for ln in out.splitlines() if "CdS/CdS_0" in ln)) + 1:]
    assert table[0].split()[:2] == ["1", fmt(0.1)] and table[2].split()[5] == fmt(st[2]["peak_time"])
    # an explicit fill time and a final fill
    e = as_json(capsys, *BASE, "--reef", "0.2@1.5:0.4", "--final-fill", "0.9")
    assert e["inputs"]["reefing"]["stages"][0]["fill_time"] == 0.4
    assert e["inputs"]["reefing"]["final_fill_time"] == 0.9
    assert e["stages"][1]["start"] == 1.5


def test_json_round_trips(capsys):
    rc, out, _ = run(capsys, *BASE, "--reef", "0.1@1", "--json")
    d = json.loads(out)
    assert rc == 0 and json.loads(json.dumps(d)) == d
    assert {"preset", "inputs", "sources", "peak_force", "peak_time", "load_factor", "ballistic_mass_ratio",
            "pflanz_x1", "stages"} <= set(d)  # fmt: skip
    # the inputs it reports give the same opening when passed back as flags
    i = d["inputs"]
    again = as_json(capsys, "open", "--speed", repr(i["line_stretch_speed"]), "--fill-constant",
                    repr(i["fill_constant"]), "--exponent", repr(i["exponent"]), "--gravity", repr(i["gravity"]),
                    "--path-angle", repr(i["flight_path_angle_deg"]), "--duration", repr(i["duration"]),
                    "--reef", ",".join(f"{s['ratio']!r}@{s['disreef_time']!r}:{s['fill_time']!r}"
                                       for s in i["reefing"]["stages"]),
                    "--final-fill", repr(i["reefing"]["final_fill_time"]))  # fmt: skip
    assert again["peak_force"] == pytest.approx(d["peak_force"], rel=1e-12)
    assert [s["peak_force"] for s in again["stages"]] == pytest.approx([s["peak_force"] for s in d["stages"]],
                                                                       rel=1e-12)


def test_plot_and_out_write_files(capsys, tmp_path):
    png, csv = tmp_path / "load.png", tmp_path / "load.csv"
    rc, out, err = run(capsys, *BASE, "--reef", "0.1@1", "--plot", str(png), "--out", str(csv))
    assert rc == 0 and err == ""
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    import pandas as pd

    df = pd.read_csv(csv)
    assert list(df.columns) == ["t", "V", "F", "CdS", "m_a"]
    assert df["F"].max() <= json.loads(run(capsys, *BASE, "--reef", "0.1@1", "--json")[1])["peak_force"] * (1 + 1e-12)
    assert out.splitlines()[-1] == f"wrote {png} and {csv}"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["load.csv", "load.png"]  # no temporary left


def test_help_states_where_each_input_comes_from(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["open", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert exc.value.code == 0
    for words in ("m = params.mass", "D_0 = params.diameter", "CdS_0 = params.ct_trim", "A_33",
                  "--fill-constant", "no default"):  # fmt: skip
        assert words in out, words


# --------------------------------------------------------------------------- bad input


BAD = [
    (["--fill-constant", "0"], "--fill-constant must be a positive number, got '0'"),
    (["--fill-constant", "-3"], "--fill-constant must be a positive number, got '-3'"),
    (["--speed", "0"], "--speed must be a positive number, got '0'"),
    (["--speed", "-40"], "--speed must be a positive number, got '-40'"),
    (["--speed", "fast"], "--speed: 'fast' is not a number"),
    (["--speed", "1e300"], "--speed 1e+300: the full drag at line stretch"),
    (["--exponent", "0"], "--exponent must be a positive number"),
    (["--exponent", "0.5"], "--exponent: exponent must be >= 1/mass_exponent"),
    (["--reef", "0.3@2,0.1@3"], "--reef: stages' ratios must increase: stage 2 ('0.1@3')"),
    (["--reef", "0.1@3,0.3@2"], "--reef: stages must be in time order: stage 2 ('0.3@2').disreef_time"),
    (["--reef", "1.2@2"], "--reef stage 1 ('1.2@2'): the ratio CdS/CdS_0 must be in (0, 1], got '1.2'"),
    (["--reef", "0@2"], "--reef stage 1 ('0@2'): the ratio CdS/CdS_0 must be in (0, 1], got '0'"),
    (["--reef=-0.2@2"], "--reef stage 1 ('-0.2@2'): the ratio CdS/CdS_0 must be in (0, 1]"),
    (["--reef", "0.2"], "--reef stage 1: expected RATIO@TIME[:FILL]"),
    (["--reef", "0.2@0"], "--reef stage 1 ('0.2@0') disreef time [s] must be a positive number"),
    (["--reef", "0.5@0.1"], "--reef: stage 1 ('0.5@0.1').fill_time = 0.65 s"),
    (["--reef", "0.2@2", "--exponent", "0.8"], "--exponent: exponent must be >= 1 for a reefed opening"),
    (["--preset", "no-such-canopy"], "--preset: unknown preset 'no-such-canopy'"),
    (["--gravity", "-9.81"], "--gravity must be >= 0"),
    (["--path-angle", "120"], "--path-angle must be in [-90, 90] deg"),
    (["--altitude", "nan"], "--altitude: 'nan' must be finite"),
    (["--final-fill", "1"], "--final-fill 1: it is the last fill of a reefed opening; give --reef"),
    (["--duration", "0.5"], "--duration 0.5: the run must reach full open"),
    (["--apparent-mass", "maybe"], "argument --apparent-mass: invalid choice: 'maybe'"),
    (["--set", "mass=-1"], "mass must be > 0, got -1.0"),
    (["--riser-stiffness", "2e5"], "--canopy-mass: the elastic riser needs the canopy's own mass"),
    (["--canopy-mass", "3"], "--canopy-mass 3: it belongs to the elastic riser; give --riser-stiffness"),
    (["--riser-damping-ratio", "0.1"], "--riser-damping-ratio 0.1: it belongs to the elastic riser"),
    (["--riser-stiffness", "0", "--canopy-mass", "5"], "--riser-stiffness must be a positive number, got '0'"),
    (["--riser-stiffness", "2e5", "--canopy-mass", "200"], "--canopy-mass must be in (0, 105.8) kg"),
    (["--riser-stiffness", "2e5", "--canopy-mass", "5", "--riser-damping-ratio", "-1"],
     "--riser-damping-ratio must be >= 0, got '-1'"),
    (["--riser-stiffness", "2e5", "--canopy-mass", "5", "--output-step", "0.01"],
     "--riser-stiffness: stiffness = 200000 N/m gives a riser period of 0.0307 s, shorter than 8 output steps"),
    (["--riser-stiffness", "1e14", "--canopy-mass", "5"], "--riser-stiffness: stiffness = 1e+14 N/m: its period"),
    (["--riser-stiffness", "2e5", "--canopy-mass", "5", "--output-step", "1e-300"],
     "--output-step: output_step = 1e-300 s needs 1.95e+300 output samples"),
    (["--riser-stiffness", "2e5", "--canopy-mass", "5", "--riser-damping-ratio", "1e300"],
     "--riser-damping-ratio: damping_ratio must be in [0, 10]"),
    (["--draws", "0"], "--draws must be a positive number, got '0'"),
    (["--draws", "2.5"], "--draws must be a whole number from 1 to 100000, got '2.5'"),
    (["--draws", "5", "--seed", "-1"], "--seed must be a whole number >= 0, got '-1'"),
    (["--seed", "4"], "--seed: it belongs to --draws; give --draws N"),
    (["--spread", "speed=1:2"], "--spread: it belongs to --draws; give --draws N"),
    (["--draws", "5", "--spread", "speed=50"], "--spread: expected NAME=LOW:HIGH (fill_constant=5:20), got 'speed=50'"),
    (["--draws", "5", "--spread", "colour=1:2"], "--spread 'colour=1:2': 'colour' cannot be drawn"),
    (["--draws", "5", "--spread", "speed=60:40"], "--spread 'speed=60:40': need 0 <= LOW <= HIGH, got 60:40"),
    (["--draws", "5", "--spread", "speed=0:40"], "--spread: speed low must be > 0, got 0.0"),
    (["--draws", "5", "--spread", "riser_stiffness=1e4:2e4"],
     "--spread: a riser's input can be drawn only with --riser-stiffness"),
]


@pytest.mark.parametrize("extra,message", BAD, ids=[" ".join(b[0]) for b in BAD])
def test_bad_input_exits_2_and_writes_nothing(capsys, tmp_path, extra, message):
    png, csv = tmp_path / "load.png", tmp_path / "load.csv"
    given = {a.split("=", 1)[0] for a in extra if a.startswith("--")}
    kept = [x for flag, value in zip(BASE[1::2], BASE[2::2]) if flag not in given for x in (flag, value)]
    argv = ["open", *kept, *extra, "--plot", str(png), "--out", str(csv)]
    rc, out, err = run(capsys, *argv)
    assert rc == 2, err
    assert out == "" and message in err, err
    assert len(err.splitlines()) == 1 and err.startswith("parachute: error: ")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("missing", ["--speed", "--fill-constant"])
def test_speed_and_fill_constant_are_required(capsys, missing):
    argv = [a for i, a in enumerate(BASE) if a != missing and (i == 0 or BASE[i - 1] != missing)]
    rc, _, err = run(capsys, *argv)
    assert rc == 2 and f"the following arguments are required: {missing}" in err


def test_bad_output_file_is_refused_before_any_work(capsys, tmp_path):
    rc, out, err = run(capsys, *BASE, "--plot", str(tmp_path / "load.jpg"))
    assert rc == 2 and out == "" and "suffix must be one of .png" in err
    rc, _, err = run(capsys, *BASE, "--plot", str(tmp_path / "nowhere" / "load.png"))
    assert rc == 2 and "--plot" in err
    assert list(tmp_path.iterdir()) == []


def test_a_fill_too_short_to_integrate_exits_4(capsys, tmp_path):
    png = tmp_path / "load.png"
    rc, out, err = run(capsys, "open", "--speed", "50", "--fill-constant", "1e-300", "--plot", str(png))
    assert rc == 4 and out == "" and err.startswith("parachute: integration failed: ") and "--fill-constant" in err
    assert not png.exists()


def test_stage_peaks_of_the_library_match(capsys):
    """The command prints the library's numbers: preset_opening is the one code path."""
    from parachute.cli.opening import preset_opening

    d, run_ = preset_opening("baseline", 50.0, 10.0, reef="0.1@1,0.3@2")
    c = as_json(capsys, *BASE, "--reef", "0.1@1,0.3@2")
    assert c["peak_force"] == d["peak_force"] == run_.peak_force
    assert [s["peak_force"] for s in c["stages"]] == [s.peak_force for s in run_.stage_peaks]
    assert np.all(np.diff(run_.time) >= 0)


# --------------------------------------------------------------------------- the elastic riser


RISER = ["--riser-stiffness", "2e5", "--canopy-mass", "5", "--riser-damping-ratio", "0.05"]


def test_an_elastic_riser_reports_its_snatch_beside_the_rigid_riser(capsys, tmp_path):
    """The payload is params.mass less the canopy; a stiff riser's peak tends to the rigid riser's pull
    on the payload, m_p/m F_rigid (the library's 1/k convergence, tests/test_opening.py)."""
    d = as_json(capsys, *BASE, *RISER)
    rigid = as_json(capsys, *BASE)
    r = d["riser"]
    assert rigid["riser"] is None
    assert r["payload_mass"] == pytest.approx(105.8 - 5.0, rel=1e-15)
    assert r["rigid_peak_force"] == pytest.approx(rigid["peak_force"] * r["payload_mass"] / 105.8, rel=1e-12)
    assert r["snatch_factor"] == d["peak_force"] / r["rigid_peak_force"] and r["snatch_factor"] > 1.0
    assert r["period"] == pytest.approx(2 * math.pi * math.sqrt(100.8 * 5 / 105.8 / 2e5), rel=1e-12)
    # damped, the excess over the rigid riser falls like 1/k (measured: 1.55e-3, 1.54e-4, 1.54e-5 for
    # k = 2e5, 2e6, 2e7 N/m); undamped it falls more slowly here (4.4e-3, 1.5e-3, 7.8e-4, 4.1e-4 up to
    # 2e8), the undamped ringing adding to the peak by its phase there
    stiff = as_json(capsys, *BASE, "--riser-stiffness", "2e7", "--canopy-mass", "5", "--riser-damping-ratio", "0.05")
    assert 1.0 < stiff["riser"]["snatch_factor"] < 1.0 + (r["snatch_factor"] - 1.0) / 50  # 1/100 of the excess
    csv = tmp_path / "riser.csv"
    rc, out, _ = run(capsys, *BASE, *RISER, "--out", str(csv))
    import pandas as pd

    df = pd.read_csv(csv)
    assert rc == 0 and list(df.columns) == ["t", "V", "V_c", "e", "F", "CdS", "m_a"]
    assert df["F"].min() >= 0.0 and df["F"].max() <= d["peak_force"] * (1 + 1e-12)
    assert np.diff(df["t"]).max() <= r["period"] / 8 * (1 + 1e-9)
    assert "elastic riser k = 200000 N/m" in out.splitlines()[0]
    assert _value(out, "snatch factor") == fmt(r["snatch_factor"])


# --------------------------------------------------------------------------- the peak-load distribution


def test_draws_give_seeded_percentiles_of_the_peak_load(capsys):
    """--draws N --seed S: the same seed gives the same numbers; the percentiles are ordered and
    bracket the nominal run when the ranges are centred on it; a range of one value is the run itself."""
    argv = [*BASE, "--draws", "24", "--seed", "7", "--spread", "fill_constant=5:20,speed=45:55"]
    d = as_json(capsys, *argv)
    again = as_json(capsys, *argv)
    dist = d["distribution"]
    assert dist == again["distribution"]
    other = as_json(capsys, *BASE, "--draws", "24", "--seed", "8", "--spread", "fill_constant=5:20,speed=45:55")
    assert other["distribution"]["percentiles"] != dist["percentiles"]
    pct = dist["percentiles"]
    assert pct["p5"] <= pct["p50"] <= pct["p95"] <= pct["p99"] <= pct["max"]
    assert pct["p5"] < d["peak_force"] < pct["max"]
    assert dist["ranges"] == {"fill_constant": [5.0, 20.0], "speed": [45.0, 55.0]}
    assert dist["sources"] == {"fill_constant": "--spread", "speed": "--spread"}
    # a degenerate range draws the nominal opening every time (to the draws' rtol of 1e-6)
    one = as_json(capsys, *BASE, "--draws", "3", "--spread", "fill_constant=10:10")["distribution"]
    assert one["percentiles"]["p5"] == pytest.approx(d["peak_force"], rel=1e-5)
    assert one["percentiles"]["max"] == pytest.approx(d["peak_force"], rel=1e-5)
    # the library's numbers: the command is a thin edge over studies.opening.peak_load_distribution
    from parachute.studies.opening import peak_load_distribution

    i = d["inputs"]
    base = {"mass": i["mass"], "drag_area": i["drag_area"], "diameter": i["diameter"], "speed": 50.0,
            "density": i["density"], "fill_constant": 10.0, "gravity": i["gravity"],
            "flight_path_angle": math.radians(i["flight_path_angle_deg"]), "full_apparent_mass": i["full_apparent_mass"]}
    lib = peak_load_distribution(base, {"fill_constant": (5, 20), "speed": (45, 55)}, 24, 7)
    assert lib.percentiles == pytest.approx(pct, rel=1e-12)


def test_draws_default_ranges_and_the_text(capsys):
    d = as_json(capsys, *BASE, "--draws", "6")
    dist = d["distribution"]
    assert dist["seed"] == 0
    assert dist["ranges"]["fill_constant"] == pytest.approx([5.0, 20.0])
    assert dist["ranges"]["speed"] == pytest.approx([45.0, 55.0])
    assert set(dist["ranges"]) == {"fill_constant", "drag_area", "speed"}  # no riser: no stiffness drawn
    assert all("an assumption" in v for v in dist["sources"].values())
    _, out, err = run(capsys, *BASE, "--draws", "6")
    assert err == ""  # no bar when stderr is not a terminal
    assert _value(out, "99th percentile") == fmt(dist["percentiles"]["p99"])
    assert out.splitlines()[-1].endswith(f"{fmt(dist['percentiles']['p99'])} N at the 99th percentile of 6 draws")
    r = as_json(capsys, *BASE, *RISER, "--draws", "2")["distribution"]
    assert r["ranges"]["riser_stiffness"] == pytest.approx([1e5, 4e5])
