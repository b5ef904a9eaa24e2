"""The command line: outputs and every bad input (exit 2), no glide (exit 3)."""

import json
import subprocess
import sys

import pytest

from parachute.cli.app import main
from parachute.repro.paper import matches


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_equilibrium_json_table2(capsys):
    rc, out, _ = run(capsys, "equilibrium", "--json")
    assert rc == 0
    d = json.loads(out)
    assert set(d) == {"u", "w", "V", "alpha_deg", "theta_deg"}
    for k, v in d.items():
        assert matches(f"table2.eaton.{k}", v)
    rc, out, _ = run(capsys, "equilibrium", "--model", "white-wolf", "--json")
    for k, v in json.loads(out).items():
        assert matches(f"table2.white_wolf.{k}", v)


def test_equilibrium_table(capsys):
    """For people: what was run, each quantity with its unit at the paper's 4 digits, a verdict in words."""
    rc, out, err = run(capsys, "equilibrium", "--set", "mass=100.5")
    lines = out.splitlines()
    assert rc == 0 and err == ""
    assert lines[0] == "gliding equilibrium of baseline (Tables 1-2), with mass=100.5, Eaton's model (Eqs. 14-17)"
    assert lines[-1].startswith("verdict: the system glides at ") and lines[-1].endswith(" deg")
    rc, out, _ = run(capsys, "equilibrium")
    # Table 2 prints V = 8.425 m/s and alpha = 24.84 deg (4 digits): the summary gives the same digits
    assert "  V, glide speed             8.425 m/s" in out and "α, angle of attack         24.84 deg" in out
    assert "alpha_deg" not in out and "e-" not in out and "nan" not in out.lower()


def test_number_format_for_people():
    from parachute.cli.common import fmt, percent

    assert [fmt(v) for v in (8.425485, 59.975481, 113.73247, 0.0, -0.41352, 1.0e7, float("nan"), None)] == [
        "8.425", "59.98", "113.7", "0", "-0.4135", "1e+07", "-", "-"]  # fmt: skip
    assert (percent(1.0), percent(0.996), percent(0.0)) == ("100 %", "99.6 %", "0 %")


def test_simulate_summary_for_people(capsys):
    rc, out, err = run(capsys, "simulate", "--duration", "2", "--dt", "0.5", "--disturb", "theta_deg=10")
    lines = out.splitlines()
    assert rc == 0 and err == ""  # no bar: stderr is not a terminal here
    assert lines[0] == ("descent of baseline (Tables 1-2), rigid (6-DoF), for 2 s, output every 0.5 s, DOP853, "
                        "disturbed by theta_deg +10")  # fmt: skip
    assert any(line.startswith("  flight time ") and line.endswith(" 2.000 s") for line in lines)
    assert any(line.startswith("  speed at the end ") and line.endswith(" m/s") for line in lines)
    assert any(line.startswith("  largest cone angle, the start included ") and line.endswith(" deg") for line in lines)
    assert lines[-1].startswith("verdict: still flying at ") and "t_end" not in out and "omega_deg_s" not in out


def test_simulate_json_unchanged(capsys):
    from parachute.integrate.simulate import SUMMARY_COLUMNS

    rc, out, _ = run(capsys, "simulate", "--duration", "2", "--dt", "0.5", "--json")
    assert rc == 0 and list(json.loads(out)) == list(SUMMARY_COLUMNS)


def test_montecarlo_summary_for_people(capsys):
    rc, out, err = run(capsys, "montecarlo", "--preset", "mars-ringsail", "--n", "6", "--seed", "1", "--duration", "5",
                       "--no-defaults", "--vary", "k33=uniform(0.4,0.5)")  # fmt: skip
    lines = out.splitlines()
    assert rc == 0
    assert lines[0] == ("Monte Carlo ensemble of mars-ringsail (Tables 4-7), 6 runs, seed 1, rigid (6-DoF), "
                        "compiled path (RK45), at most 5 s each")  # fmt: skip
    assert lines[1] == "varied: k33 uniform(0.4,0.5)"
    assert "  runs that flew                       6 of 6" in lines and "  reached the ground                 0 %" in lines
    table = lines[lines.index(next(line for line in lines if "percentiles over 6 runs" in line)):]
    assert table[0].split()[-3:] == ["p5", "p50", "p95"]
    assert any(line.startswith("  speed at the end ") and line.endswith(" m/s") for line in table)
    assert lines[-1].startswith("verdict: 0 % of the runs that flew reached the ground")
    rc, out, _ = run(capsys, "montecarlo", "--preset", "mars-ringsail", "--n", "6", "--seed", "1", "--duration", "5",
                     "--no-defaults", "--vary", "k33=uniform(0.4,0.5)", "--json")  # fmt: skip
    assert set(json.loads(out)) >= {"n", "seed", "percentiles", "lateral", "ground_fraction"}


@pytest.mark.parametrize("argv,first", [
    (["stability"], "small-disturbance stability of baseline (Tables 1-2), Jacobian of the equations"),
    (["boundary", "--vary", "density", "--values", "1"], "stability boundary (Figs. 6-7) of baseline (Tables 1-2), "
                                                         "1 values of density"),
    (["apparent-inertia", "--a", "12.3", "--c", "16.6"], "apparent inertia of an ellipsoid (Kidane's estimate, "
                                                         "Table 6), semi-axes a = 12.30 m, c = 16.60 m"),
])  # fmt: skip
def test_analysis_summaries_for_people(capsys, argv, first):
    rc, out, _ = run(capsys, *argv)
    assert rc == 0 and out.splitlines()[0] == first
    assert "nan" not in out.lower() and "inf" not in out.lower()


def test_progress_bar_on_stderr(capsys):
    from parachute.cli.common import ProgressBar

    with ProgressBar("demo", "run", enabled=True) as bar:
        bar(5, 10)
        bar(10, 10)
    out, err = capsys.readouterr()
    assert out == "" and "demo: 100%" in err and "10.0/10.0" in err


def test_apparent_inertia_table6(capsys):
    rc, out, _ = run(capsys, "apparent-inertia", "--a", "12.3", "--c", "16.6", "--json")
    d = json.loads(out)
    assert set(d) == {"beta0", "gamma0", "K11", "K33"}
    assert matches("table6.K11", d["K11"]) and matches("table6.K33", d["K33"])
    rc, out2, _ = run(capsys, "apparent-inertia", "--a", "12.3", "--c", "16.6", "--b", "12.3", "--json")
    assert json.loads(out2) == d


def test_stability_json(capsys):
    rc, out, _ = run(capsys, "stability", "--set", "density=1", "--set", "cn_alpha=0.015", "--json")
    d = json.loads(out)
    assert d["longitudinal"]["stable"] is True
    assert d["lateral"]["stable"] is False
    assert d["lateral"]["criterion"] == "unstable"
    assert all(len(e) == 2 for e in d["longitudinal"]["eigenvalues"])
    assert len(d["lateral"]["eigenvalues"]) == 5


def test_stability_methods_agree(capsys):
    _, a, _ = run(capsys, "stability", "--json")
    _, b, _ = run(capsys, "stability", "--json", "--method", "appendix-a")
    ea = json.loads(a)["longitudinal"]["eigenvalues"]
    eb = json.loads(b)["longitudinal"]["eigenvalues"]
    import numpy as np

    # one root polished to xtol 1e-15 rad on two routes into the same solver (flags against a
    # parameter file): the inputs agree to a few eps, the conditioning is below ~1e5 (test_sweep)
    np.testing.assert_allclose(ea, eb, rtol=1e-9, atol=1e-12)


def test_boundary_json(capsys):
    rc, out, _ = run(capsys, "boundary", "--vary", "density", "--values", "1.0", "--json")
    (row,) = json.loads(out)
    assert set(row) == {"density", "cn_alpha_min"}
    assert matches("sec4.cn_alpha_min", row["cn_alpha_min"])
    rc, out, _ = run(capsys, "boundary", "--vary", "ai_scale", "--values", "0,1", "--set", "density=1", "--json")
    assert [r["ai_scale"] for r in json.loads(out)] == [0.0, 1.0]


def test_presets(capsys):
    rc, out, _ = run(capsys, "presets", "--json")
    names = [p["name"] for p in json.loads(out)]
    from parachute.systems.presets import PRESETS

    assert names[:3] == ["baseline", "mars-ringsail", "eaton-comparison"]  # the paper's cases first
    assert names == list(PRESETS)


def test_params_file(capsys, tmp_path):
    from parachute.io.files import save_toml
    from parachute.systems.presets import BASELINE

    f = tmp_path / "p.toml"
    save_toml(BASELINE, f)
    rc, out, _ = run(capsys, "equilibrium", "--params", str(f), "--json")
    assert rc == 0 and matches("table2.eaton.u", json.loads(out)["u"])
    part = tmp_path / "part.toml"
    part.write_text("mass = 120\n")
    rc, out, _ = run(capsys, "equilibrium", "--preset", "baseline", "--params", str(part), "--json")
    assert rc == 0 and json.loads(out)["V"] > 8.5


BAD = [
    (["equilibrium", "--set", "foo=1"], "unknown parameter 'foo'; known parameters"),
    (["equilibrium", "--set", "mass=abc"], "'mass': value 'abc' is not a number"),
    (["equilibrium", "--set", "mass"], "--set expects NAME=VALUE"),
    (["equilibrium", "--set", "mass=0"], "mass must be > 0, got 0.0"),
    (["equilibrium", "--set", "mass=-5"], "mass must be > 0"),
    (["equilibrium", "--set", "diameter=0"], "diameter must be > 0"),
    (["equilibrium", "--set", "density=-1"], "density must be > 0"),
    (["equilibrium", "--set", "k33=-0.2"], "k33 must be >= 0"),
    (["equilibrium", "--set", "k11=-0.2"], "k11 must be >= 0"),
    (["equilibrium", "--preset", "nope"], "unknown preset 'nope'; known presets"),
    (["equilibrium", "--params", "/no/such/file.toml"], "cannot be read"),
    (["equilibrium", "--model", "nope"], "invalid choice"),
    (["boundary", "--vary", "density", "--values", "a,b"], "not a comma-separated list"),
    (["boundary", "--vary", "density", "--values", "-1"], "density must be > 0"),
    (["boundary", "--vary", "mass", "--values", "1"], "invalid choice"),
    (["apparent-inertia", "--a", "-1", "--c", "2"], "--a must be > 0"),
    (["apparent-inertia", "--a", "x", "--c", "2"], "--a: 'x' is not a number"),
    (["nope"], "invalid choice"),
    ([], "required"),
]


@pytest.mark.parametrize("argv,msg", BAD, ids=[" ".join(a) or "empty" for a, _ in BAD])
def test_bad_input_exit_2(capsys, argv, msg):
    rc, out, err = run(capsys, *argv)
    assert rc == 2
    assert msg in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert out == ""


def test_malformed_params_file(capsys, tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("mass = [\n")
    rc, _, err = run(capsys, "equilibrium", "--params", str(f))
    assert rc == 2 and "not valid TOML" in err and err.count("\n") == 1


def test_no_equilibrium_exit_3(capsys):
    rc, out, err = run(capsys, "equilibrium", "--set", "cn_alpha=0.0001")
    assert rc == 3 and "too small for the couple" in err and out == ""


def test_console_script_and_module():
    r = subprocess.run([sys.executable, "-m", "parachute", "equilibrium", "--json"], capture_output=True, text=True)
    # Table 2 prints α = 24.836 deg: half a unit in its last digit is 5e-4
    assert r.returncode == 0 and json.loads(r.stdout)["alpha_deg"] == pytest.approx(24.836, abs=5e-4)
    r = subprocess.run([sys.executable, "-m", "parachute", "equilibrium", "--set", "mass=-1"], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.strip().startswith("parachute: error: mass must be > 0")


# --------------------------------------------------------------------------- two-body presets
@pytest.mark.parametrize("preset", ["mars-ringsail-9dof", "baseline-9dof"])
def test_equilibrium_of_a_two_body_preset_is_the_free_joint_glide(capsys, preset):
    """Both glides are reported, each the one its own solver finds, and the free one is a
    root of the 9-DoF right-hand side."""
    import numpy as np

    from parachute.analysis.equilibrium import eaton_equilibrium
    from parachute.systems.presets import get_preset
    from parachute.systems.twobody import TwoBodyModel, free_joint_equilibrium

    p = get_preset(preset).params
    rc, out, _ = run(capsys, "equilibrium", "--preset", preset, "--json")
    d = json.loads(out)
    assert rc == 0 and set(d) == {"free_joint", "rigid"}
    free = free_joint_equilibrium(p)
    # the same solvers on the same inputs in this process, through JSON (repr round-trips
    # floats): equal in practice; 1e-12 only allows the degrees conversions a rounding each
    assert d["free_joint"] == pytest.approx(free.to_dict(), rel=1e-12, abs=1e-12)
    assert d["rigid"] == pytest.approx(eaton_equilibrium(p.rigid()).to_dict(), rel=1e-12)
    x = free.state(h=0.0)
    x[0], x[2], x[7] = d["free_joint"]["u"], d["free_joint"]["w"], np.radians(d["free_joint"]["theta_deg"])
    model = TwoBodyModel(p)
    dyn = [model.state_names.index(n) for n in model.dynamic_states]
    # free_joint_equilibrium accepts a residual of 1e-10 g; θ back from degrees moves by an
    # eps or so, the rhs by ∂f/∂θ (~g) times that: 1e-9 g bounds both
    assert np.max(np.abs(model.rhs(0.0, x)[dyn])) < 1e-9 * p.gravity


def test_stability_of_a_two_body_preset_gives_the_two_body_modes(capsys):
    from parachute.studies import rigidity
    from parachute.systems.presets import get_preset
    from parachute.analysis.stability import analyze

    p = get_preset("mars-ringsail-9dof").params
    rc, out, _ = run(capsys, "stability", "--preset", "mars-ringsail-9dof", "--json")
    d = json.loads(out)
    g = rigidity.glide_modes(p)
    assert rc == 0 and d["model"].startswith("two-body")
    # the CLI prints the same computation's result through JSON (17 significant digits)
    assert d["coning"] == pytest.approx([g["coning"].real, abs(g["coning"].imag)], rel=1e-9)
    assert d["stable"] is False and d["coning"][0] > 0  # coning with apparent inertia
    assert len([m for m in d["modes"] if m["kind"] != "zero"]) >= 6
    assert d["rigid"]["lateral"]["verdict"] == analyze(p.rigid()).to_dict()["lateral"]["verdict"]
    rc, out, _ = run(capsys, "stability", "--preset", "mars-ringsail-9dof")
    assert rc == 0 and "coning pair:" in out and "as one rigid body" in out


def test_no_free_joint_glide_is_exit_3():
    from parachute.cli.app import EXIT, _exit_status
    from parachute.systems.twobody import NoFreeJointEquilibriumError

    code, line = _exit_status(NoFreeJointEquilibriumError("no free-joint glide found: test", 0.5))
    assert code == EXIT["no_equilibrium"] == 3 and line.startswith("parachute: no equilibrium:")


def test_a_preset_added_at_run_time_is_in_the_preset_help(capsys):
    """--preset's help lists PRESETS as it is when the help is shown (issue 21)."""
    import dataclasses

    from parachute.systems.presets import PRESETS, get_preset

    PRESETS["added-at-run-time"] = dataclasses.replace(get_preset("baseline"), name="added-at-run-time")
    try:
        with pytest.raises(SystemExit) as exc:
            main(["simulate", "--help"])
        assert exc.value.code == 0
        assert "added-at-run-time" in " ".join(capsys.readouterr().out.split())
    finally:
        del PRESETS["added-at-run-time"]


@pytest.mark.parametrize("argv,status,words", [
    (["stability", "--set", "cn_alpha=0"], 3, "no equilibrium"),
    (["montecarlo", "--n", "0", "--seed", "1"], 2, "error"),
])  # fmt: skip
def test_each_error_carries_its_exit_status(argv, status, words, capsys):
    assert main(argv) == status
    assert capsys.readouterr().err.startswith(f"parachute: {words}: ")
