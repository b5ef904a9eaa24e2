"""The CLI and the API under hostile input (issue 10), by class.

Every bad input gets its exit status (see :mod:`parachute.cli.app`), exactly one line on
stderr, no traceback, nothing on stdout, and leaves no file behind; the API raises
``ValueError`` naming the input.  The cases are built from classes of inputs (every
parameter times every kind of bad value, every numeric flag times every bad number,
...), so a new parameter or flag is covered by adding it to its class.
"""

from __future__ import annotations

import math
import textwrap
import os
import sys
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from parachute.cli.app import EXIT, main
from parachute.cli.common import InputError, check_results, parse_sets
from parachute.model.params import FIELD_DOCS, Parachute
from parachute.systems.presets import BASELINE

NAMES = list(FIELD_DOCS)
POSITIVE = {"mass", "diameter", "density", "gravity", "ixx", "iyy", "izz", "ct_trim"}
NON_NEGATIVE = {"k11", "k33", "k55", "ai_scale"}

# --------------------------------------------------------------------------- the cases
# (argv, exit status, a piece of the one stderr line)
CASES: list[tuple[list[str], int, str]] = []


def case(code: int, msg: str, *argv: str) -> None:
    CASES.append((list(argv), code, msg))


# 1. every parameter x every value that is not a finite float (exit 2, the name in the line)
for name in NAMES:
    for value, msg in (("nan", f"{name} must be finite"), ("inf", f"{name} must be finite"),
                       ("-inf", f"{name} must be finite"), ("1e400", f"{name} must be finite"),
                       ("abc", f"'{name}': value 'abc' is not a number"), ("0x10", "'0x10' is not a number"),
                       ("1,5", "'1,5' is not a number"), ("5e-324", f"{name} = 5e-324 is subnormal")):  # fmt: skip
        case(2, msg, "equilibrium", "--set", f"{name}={value}")
# ... and every out-of-range value of the bounded ones
for name in sorted(POSITIVE):
    for value in ("0", "-1", "-1e300"):
        case(2, f"{name} must be > 0", "stability", "--set", f"{name}={value}")
for name in sorted(NON_NEGATIVE):
    case(2, f"{name} must be >= 0", "equilibrium", "--set", f"{name}=-0.5")
for value in ("0", "90", "-5", "1e300"):
    case(2, "alpha_trim_deg must be in (0, 90)", "equilibrium", "--set", f"alpha_trim_deg={value}")

# 2. --set syntax
case(2, "--set expects NAME=VALUE", "equilibrium", "--set", "mass")
case(2, "the name before '=' is empty", "equilibrium", "--set", "=3")
case(2, "unknown parameter 'nope'", "equilibrium", "--set", "nope=1")
case(2, "unknown parameter 'Mass'", "equilibrium", "--set", "Mass=1")
case(2, "--set mass is given twice", "equilibrium", "--set", "mass=100", "--set", "mass=120")
case(2, "'mass': value '' is not a number", "equilibrium", "--set", "mass=")

# 3. results that overflow or leave any physical range (exit 2, naming the input given)
for argv, typed in [
    (["equilibrium", "--set", "mass=1e308"], "--set mass=1e308"),
    (["stability", "--set", "mass=1e308"], "--set mass=1e308"),
    (["stability", "--set", "ct_trim=1e308"], "--set ct_trim=1e308"),
    (["stability", "--set", "diameter=1e308"], "--set diameter=1e308"),
    (["equilibrium", "--set", "diameter=1e300"], "--set diameter=1e300"),
    (["equilibrium", "--set", "gravity=1e300"], "--set gravity=1e300"),
    (["equilibrium", "--set", "gravity=1e20"], "--set gravity=1e20"),
    (["simulate", "--duration", "1", "--set", "mass=1e300"], "--set mass=1e300"),
]:
    case(2, typed, *argv)
for a, c in [("1e200", "1e-200"), ("1e-300", "1e300"), ("1", "1e-7"), ("1e7", "1"), ("1e-200", "1")]:
    case(2, "their ratio", "apparent-inertia", "--a", a, "--c", c)
case(2, "their ratio", "apparent-inertia", "--a", "1", "--c", "1", "--b", "1e300")

# 4. numeric flags: every flag x every bad number
for cmd, flag in [(["simulate"], "--duration"), (["simulate"], "--dt"), (["montecarlo", "--n", "2", "--seed", "1"], "--duration")]:
    for value, msg in (("nan", "must be finite"), ("inf", "must be finite"), ("0", "positive"),
                       ("-5", "positive"), ("abc", "is not a number"), ("", "is not a number")):  # fmt: skip
        case(2, msg, *cmd, flag, value)
case(2, "must not exceed --duration", "simulate", "--duration", "1", "--dt", "2")
case(2, "output samples", "simulate", "--dt", "1e-6", "--duration", "60")
for value, msg in (("0", "--n must be in 1.."), ("-3", "--n must be in 1.."), ("x", "is not an integer"),
                   ("1.5", "is not an integer"), ("1e3", "is not an integer"), ("1000000000", "--n must be in 1..")):  # fmt: skip
    case(2, msg, "montecarlo", "--n", value, "--seed", "1")
for value, msg in (("-1", "non-negative"), ("x", "is not an integer"), ("0.5", "is not an integer")):
    case(2, msg, "montecarlo", "--n", "2", "--seed", value)
for spec, msg in [
    ("cn_alpha=uniform(1,0)", "negative width"), ("cn_alpha=normal(0,-1)", "negative sigma"),
    ("nope=uniform(0,1)", "unknown name 'nope'"), ("cn_alpha=beta(1,2)", "not a distribution"),
    ("cn_alpha", "expects NAME=uniform"), ("mass=uniform(-10,-5)", "mass"),
]:  # fmt: skip
    case(2, f"--vary {spec.split('=')[0]}" if "unknown" not in msg and "expects" not in msg else "--vary", "montecarlo",
         "--n", "2", "--seed", "1", "--vary", spec)  # fmt: skip
    CASES[-1] = (CASES[-1][0], 2, msg)
case(2, "--scheduler sends the compiled runs", "montecarlo", "--n", "2", "--seed", "1", "--reference",
     "--scheduler", "tcp://127.0.0.1:1")  # fmt: skip
for values, msg in (("nan", "must be finite"), ("inf", "must be finite"), (",", "no values given"),
                    ("a,b", "not a comma-separated list"), ("-1", "density must be > 0"), ("0", "density must be > 0")):  # fmt: skip
    case(2, msg, "boundary", "--vary", "density", "--values", values)
for a, c, msg in (("0", "1", "--a must be > 0"), ("1", "-1", "--c must be > 0"), ("nan", "1", "must be finite"),
                  ("1", "inf", "must be finite"), ("x", "1", "is not a number")):  # fmt: skip
    case(2, msg, "apparent-inertia", "--a", a, "--c", c)

# 5. disturbances
for item, msg in (("h=-2000", "--disturb h=-2000: the start is at or below the ground"),
                  ("h=-1000", "at or below the ground"), ("nope=1", "unknown name 'nope'"),
                  ("phi_deg=1e300", "within +-360 deg"), ("theta_deg=-400", "within +-360 deg"),
                  ("u=nan", "must be finite"), ("q", "expects NAME=VALUE")):  # fmt: skip
    case(2, msg, "simulate", "--duration", "1", "--disturb", item)

# 6. no solution (exit 3)
for cmd in (["equilibrium"], ["stability"], ["simulate", "--duration", "1"], ["montecarlo", "--n", "3", "--seed", "1"]):
    case(3, "no equilibrium", *cmd, "--set", "cn_alpha=0")
case(3, "the nominal case (before any draw)", "montecarlo", "--n", "3", "--seed", "1", "--set", "cn_alpha=0.0001")
case(3, "no boundary: max Re(lambda) of A_long does not change sign", "boundary", "--vary", "ai_scale", "--values", "1000")

# 6b. the two-body presets: the joint's fields, and the split they must allow
NINE = ("--preset", "mars-ringsail-9dof")
for name in ("confluence", "joint_stiffness", "joint_damping"):
    for value, msg in (("nan", f"{name} must be finite"), ("1e400", f"{name} must be finite"),
                       ("abc", f"'{name}': value 'abc' is not a number"), ("-1", f"{name} must be >")):  # fmt: skip
        case(2, msg, "simulate", *NINE, "--duration", "1", "--set", f"{name}={value}")
    case(2, f"unknown parameter '{name}' (a field of the two-body presets", "simulate", "--duration", "1",
         "--set", f"{name}=1")  # fmt: skip
    case(2, f"--vary {name}: {name} is a field of the two-body (9-DoF) presets only", "montecarlo", "--n", "2",
         "--seed", "1", "--vary", f"{name}=uniform(1,2)")  # fmt: skip
case(2, "confluence must be > 0", "simulate", *NINE, "--duration", "1", "--set", "confluence=0")
case(2, "confluence must be < d = (iyy - izz)/K_1", "simulate", *NINE, "--duration", "1", "--set", "confluence=60")
case(2, "--vary confluence: uniform(30,60): confluence must be < d", "montecarlo", *NINE, "--n", "2", "--seed", "1",
     "--vary", "confluence=uniform(30,60)")  # fmt: skip
case(2, "--vary joint_damping: uniform(-5,1): joint_damping must be >= 0", "montecarlo", *NINE, "--n", "2",
     "--seed", "1", "--vary", "joint_damping=uniform(-5,1)")  # fmt: skip
case(2, "ixx must equal iyy for the axisymmetric two-body split", "montecarlo", *NINE, "--n", "2", "--seed", "1",
     "--set", "iyy=1e6")  # fmt: skip

case(2, "unknown preset 'nope'", "view", "missing.csv", "--preset", "nope")

# 6c. two-body inputs no physical system or integrator can fly (issue 26): refused before any work
BASE9 = ("--preset", "baseline-9dof")
for cmd in (["equilibrium"], ["stability"], ["simulate", "--duration", "1"]):
    case(2, "confluence = 1e-06 m puts the riser confluence inside the canopy", *cmd, *BASE9, "--set", "confluence=1e-6")
    # baseline-9dof: d = 8.379 m, r_p = 0.300 m, so a confluence at 8.2 m leaves 0.18 m for a 0.3 m sphere
    case(2, "confluence = 8.2 m leaves no room for the payload", *cmd, *BASE9, "--set", "confluence=8.2")
for name, unit in (("joint_damping", "N m s/rad"), ("joint_stiffness", "N m/rad")):
    for method in ("DOP853", "Radau", "LSODA"):
        case(2, f"{name} = 1e+308 {unit} gives the joint a time scale of", "simulate", *NINE, "--method", method,
             "--set", f"{name}=1e308")  # fmt: skip
    case(2, f"{name} = 1e+308 {unit} gives the joint a time scale", "stability", *BASE9, "--set", f"{name}=1e308")
case(2, "--vary joint_damping: uniform(1e+12,1e+13): at 1e+12, joint_damping = 1e+12 N m s/rad gives the joint",
     "montecarlo", *NINE, "--n", "4", "--seed", "1", "--vary", "joint_damping=uniform(1e12,1e13)")  # fmt: skip
# ... an overflow is named as one, not quoted as the reason for "no equilibrium" (exit 2, not 3)
case(2, "the arithmetic overflows for these inputs (a value of the model is not finite), so there is no equilibrium",
     "stability", "--set", "k11=1e308")  # fmt: skip

# 6d. sizes checked before any allocation (exit 2, naming the estimate)
case(2, "--n: a Sobol' sample of n = 1,099,511,627,776 (", "sensitivity", "--output", "cn_alpha_min",
     "--n", "1099511627776")  # fmt: skip
case(2, "--x, --y: a grid of 1,000,000,000 x 1,000,000,000 = 1,000,000,000,000,000,000 cells would need about",
     "atlas", "--x", "density=0.2:1.5:1000000000", "--y", "ai_scale=0:1.5:1000000000")  # fmt: skip

case(2, "sensitivity --preset mars-ringsail-9dof: the input ixx cannot vary alone on a two-body model, whose split "
     "needs ixx = iyy (--vary gives it)", "sensitivity", "--output", "t_ground", "--preset", "mars-ringsail-9dof",
     "--n", "4", "--vary", "ixx=uniform(1e6,2e6)")  # fmt: skip

# 6e. view --preset that does not fit the file (exit 2)
case(2, "'good9.csv' is a two-body trajectory (canopy and payload), but mars-ringsail is a rigid preset", "view",
     "good9.csv", "--preset", "mars-ringsail", "--rrd", "out.rrd")  # fmt: skip
case(2, "'full.csv' is a rigid-body trajectory, but mars-ringsail-9dof is a two-body preset", "view", "full.csv",
     "--preset", "mars-ringsail-9dof", "--rrd", "out.rrd")  # fmt: skip
case(2, "the riser confluence in 'good9.csv' is 0 m below the canopy, mars-ringsail-9dof's is 35 m", "view",
     "good9.csv", "--preset", "mars-ringsail-9dof", "--rrd", "out.rrd")  # fmt: skip

# 7. outputs that cannot be written (exit 2, before any work, naming the flag)
for cmd in (["simulate", "--duration", "1"], ["montecarlo", "--n", "3000", "--seed", "1"]):
    suffix = ".csv" if cmd[0] == "simulate" else ".parquet"
    case(2, "--out: output folder 'nodir' does not exist", *cmd, "--out", f"nodir/x{suffix}")
    case(2, f"--out: output file 'adir{suffix}' is a directory", *cmd, "--out", f"adir{suffix}")
    case(2, "suffix must be", *cmd, "--out", "x.txt")
case(2, "--rrd: output folder 'nodir' does not exist", "simulate", "--duration", "1", "--out", "a.csv", "--rrd", "nodir/x.rrd")
case(2, "--rrd: output file 'adir.rrd' is a directory", "simulate", "--duration", "1", "--out", "a.csv", "--rrd", "adir.rrd")
case(2, "suffix must be one of .rrd", "simulate", "--duration", "1", "--out", "a.csv", "--rrd", "a.csv")
case(2, "--rrd: output folder 'nodir' does not exist", "view", "full.csv", "--rrd", "nodir/x.rrd")
# ... and outputs that are not regular files: a FIFO (a device is tested below, where mknod works), a directory
for argv in (["simulate", "--duration", "1", "--out", "fifo.csv"], ["simulate", "--duration", "1", "--rrd", "fifo.rrd"],
             ["montecarlo", "--n", "3", "--seed", "1", "--out", "fifo.parquet"], ["view", "full.csv", "--rrd", "fifo.rrd"],
             ["atlas", "--x", "density=0.5:1:2", "--y", "ai_scale=0:1:2", "--out", "fifo.csv"],
             ["atlas", "--x", "density=0.5:1:2", "--y", "ai_scale=0:1:2", "--plot", "fifo.png"]):  # fmt: skip
    flag, target = argv[-2], argv[-1]
    case(2, f"{flag}: output file '{target}' is a FIFO, not a regular file; not replacing it", *argv)
case(2, "--plot: output file 'adir.png' is a directory", "atlas", "--x", "density=0.5:1:2", "--y", "ai_scale=0:1:2",
     "--plot", "adir.png")  # fmt: skip

# 8. files that cannot be read (exit 2, naming the file)
for name, msg in (("adir.csv", "'adir.csv' is a directory"), ("empty.csv", "'empty.csv' is empty"),
                  ("header.csv", "'header.csv' has a header and no rows"),
                  ("binary.csv", "'binary.csv' is not a readable CSV table"),
                  ("binary.parquet", "'binary.parquet' is not a readable Parquet table"),
                  ("few.csv", "'few.csv' lacks columns"), ("none.csv", "'none.csv' does not exist"),
                  ("full.txt", "'full.txt': suffix must be"), ("nan.csv", "column 't' is not finite in row 1"),
                  ("back.csv", "time goes backwards at row 1")):  # fmt: skip
    case(2, msg, "view", name, "--rrd", "out.rrd")
# ... and two-body files whose payload columns are malformed (exit 2, naming file and column)
for name, msg in (("partial9.csv", "'partial9.csv' has 13 of the 14 payload columns and lacks ['e3']"),
                  ("nan9.csv", "'nan9.csv': column 'e1' is not finite in row 1"),
                  ("text9.csv", "'text9.csv': column 'joint_deg' is not numeric"),
                  ("quat9.csv", "'quat9.csv': columns 'e0'..'e3' are not a unit quaternion in row 0 (norm 2.0;"),
                  ("zero9.csv", "'zero9.csv': columns 'e0'..'e3' are not a unit quaternion in row 1 (norm 0.0;")):  # fmt: skip
    case(2, msg, "view", name, "--rrd", "out.rrd")
for name, msg in (("adir.toml", "is a directory"), ("binary.toml", "is not UTF-8 text"), ("none.toml", "cannot be read"),
                  ("bad.toml", "is not valid TOML"), ("stray.toml", "outside the [parachute] table"),
                  ("table.toml", "unknown table [other]"), ("string.toml", "mass must be a real number"),
                  ("bool.toml", "mass must be a real number"), ("array.toml", "mass must be a real number"),
                  ("hugeint.toml", "mass must be finite, got an integer of 401 digits"),
                  ("unknown.toml", "unknown parameter 'nope'"),
                  ("partial.toml", "lacks"), ("/dev/zero", "'/dev/zero' is not a regular file"),
                  ("big.toml", "bytes; a parameter file is a few hundred")):  # fmt: skip
    case(2, msg, "equilibrium", "--params", name)
    if name in ("string.toml", "bool.toml", "array.toml", "hugeint.toml", "unknown.toml"):
        case(2, msg, "equilibrium", "--preset", "baseline", "--params", name)

# 9. things that are not there (exit 6, before any work)
case(6, "--spawn: no display", "simulate", "--duration", "1", "--spawn")
case(6, "--spawn: no display", "view", "full.csv", "--spawn")
case(6, "cannot reach a Dask scheduler at ':::'", "montecarlo", "--n", "2", "--seed", "1", "--scheduler", ":::")

# 10. parser errors
case(2, "invalid choice", "nope")
case(2, "required", *[])
case(2, "invalid choice", "equilibrium", "--model", "nope")
case(2, "unrecognized arguments", "equilibrium", "--bogus")
case(2, "unknown preset 'nope'", "stability", "--preset", "nope")
case(2, "expected one argument", "simulate", "--out")


def _files(tmp):
    """Every input file the cases read, written into a fresh folder."""
    from parachute.integrate.simulate import OUTPUT_COLUMNS, PAYLOAD_COLUMNS

    header = ",".join(OUTPUT_COLUMNS) + "\n"
    row = ",".join("1" for _ in OUTPUT_COLUMNS) + "\n"
    for d in ("adir.csv", "adir.parquet", "adir.rrd", "adir.toml", "adir.png"):
        (tmp / d).mkdir()
    for fifo in ("fifo.csv", "fifo.rrd", "fifo.parquet", "fifo.png"):  # opened for writing, these would block
        os.mkfifo(tmp / fifo)
    files = {
        "empty.csv": "", "header.csv": header, "full.csv": header + row + row, "full.txt": header + row,
        "few.csv": "t,u\n0,1\n", "nan.csv": header + row + "nan" + row[1:], "back.csv": header + row + "0" + row[1:], "bad.toml": "mass = [\n", "stray.toml": "mass = 1.0\n[parachute]\ndiameter = 2.0\n",
        "table.toml": "[other]\nmass = 1.0\n", "string.toml": "[parachute]\nmass = 'heavy'\n",
        "bool.toml": "mass = true\n", "array.toml": "mass = [1, 2]\n", "hugeint.toml": "mass = 1" + "0" * 400 + "\n",
        "unknown.toml": "nope = 1.0\n", "partial.toml": "mass = 1.0\n", "big.toml": "# padding\n" * 110_000,
    }  # fmt: skip
    for name, text in files.items():
        (tmp / name).write_text(text)
    for name in ("binary.csv", "binary.parquet", "binary.toml"):
        (tmp / name).write_bytes(b"\x00\xff\xfe\x80 not text \x01\x02")
    # two-body files: the 6-DoF columns, then the payload's; a valid row has e0 = 1, e1 = e2 = e3 = 0
    cols = OUTPUT_COLUMNS + PAYLOAD_COLUMNS

    def table(rows, drop=()):
        keep = [i for i, c in enumerate(cols) if c not in drop]
        lines = [[cols[i] for i in keep]] + [[r[i] for i in keep] for r in rows]
        return "".join(",".join(line) + "\n" for line in lines)

    def row(**values):
        base = {c: "0" if c in ("e1", "e2", "e3") else "1" for c in cols}
        return [{**base, **values}[c] for c in cols]

    two_body = {
        "partial9.csv": table([row(), row()], drop=("e3",)), "nan9.csv": table([row(), row(e1="nan")]),
        "text9.csv": table([row(), row(joint_deg="abc")]), "quat9.csv": table([row(e1="1", e2="1", e3="1")]),
        "zero9.csv": table([row(), row(e0="0")]),
        "good9.csv": table([row(), row(t="2")]),  # every position 1: the confluence sits on O
    }  # fmt: skip
    for name, text in two_body.items():
        (tmp / name).write_text(text)
    return {p.name: p.stat().st_mtime_ns for p in tmp.iterdir()}


def _id(c):
    return " ".join(c[0])[:90] or "empty"


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="FIFOs")
@pytest.mark.parametrize("argv,code,msg", CASES, ids=[_id(c) for c in CASES])
def test_hostile_cli(argv, code, msg, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    before = _files(tmp_path)
    rc = main(argv)
    out, err = capsys.readouterr()
    assert rc == code, err
    assert err.count("\n") == 1 and err.endswith("\n"), err  # exactly one line
    assert err.startswith("parachute: ") and "Traceback" not in err
    assert msg in err, err
    assert out == ""
    after = {p.name: p.stat().st_mtime_ns for p in tmp_path.iterdir()}
    assert after == before, "a failed command left or changed a file"


def test_there_are_a_few_hundred_cases():
    assert len(CASES) >= 250
    assert {c for _, c, _ in CASES} == {2, 3, 6}


@pytest.mark.slow
def test_unreachable_scheduler_exit_6(capsys):
    """A closed port: dask retries for its 10 s timeout, then one line and exit 6."""
    rc = main(["montecarlo", "--n", "2", "--seed", "1", "--scheduler", "tcp://127.0.0.1:1"])
    _, err = capsys.readouterr()
    assert rc == EXIT["unavailable"] == 6
    assert err.count("\n") == 1 and "cannot reach a Dask scheduler at 'tcp://127.0.0.1:1' within 10 s" in err


def test_viewer_not_installed(monkeypatch, tmp_path):
    import shutil

    from parachute.viewer import rerun as viewer

    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.setattr(sys, "executable", str(tmp_path / "python"))
    with pytest.raises(viewer.ViewerUnavailable, match="rerun viewer is not installed"):
        viewer.check_spawn({"DISPLAY": ":0"}, "linux")
    with pytest.raises(viewer.ViewerUnavailable, match="no display"):
        viewer.check_spawn({}, "linux")
    monkeypatch.setattr(shutil, "which", lambda name: "/usr/bin/rerun")
    assert viewer.check_spawn({"WAYLAND_DISPLAY": "wayland-0"}, "linux") == "/usr/bin/rerun"
    assert viewer.check_spawn({}, "darwin") == "/usr/bin/rerun"  # no DISPLAY needed off Linux


def test_keep_going_counts_failed_draws(capsys, tmp_path):
    out = tmp_path / "mc.parquet"
    argv = ["montecarlo", "--n", "20", "--seed", "1", "--vary", "cn_alpha=uniform(0.0,0.004)",
            "--duration", "20", "--json"]  # fmt: skip
    rc = main(argv)
    _, err = capsys.readouterr()
    assert rc == 3 and "draw " in err and err.count("\n") == 1
    rc = main(argv + ["--keep-going", "--out", str(out)])
    stdout, err = capsys.readouterr()
    import json

    import pandas as pd

    data = json.loads(stdout)
    df = pd.read_parquet(out)
    failed = int((df["failed"] != "").sum())
    assert rc == 0 and 0 < failed < 20 and data["failed"] == failed
    assert err == f"parachute: warning: {failed} of 20 draws failed and are left out of the summary " \
                  f"(each reason is in the 'failed' column of {out})\n"  # fmt: skip
    assert df.loc[df["failed"] != "", "V_end"].isna().all()


def test_keep_going_all_failed_names_the_draw(capsys):
    rc = main(["montecarlo", "--n", "4", "--seed", "1", "--vary", "cn_alpha=uniform(0.0,0.0005)",
               "--duration", "20", "--keep-going"])  # fmt: skip
    _, err = capsys.readouterr()
    assert rc == 3 and err.startswith("parachute: draw 0: no equilibrium") and err.count("\n") == 1


def test_later_output_failure_leaves_no_earlier_output(tmp_path, monkeypatch, capsys):
    """The rrd fails while being written: the finished CSV must not appear either."""
    from parachute.viewer import rerun as viewer

    def boom(*a, **k):
        raise OSError(28, "No space left on device", "x.rrd")

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(viewer, "log_trajectories", boom)
    rc = main(["simulate", "--duration", "1", "--out", "a.csv", "--rrd", "x.rrd"])
    _, err = capsys.readouterr()
    assert rc == EXIT["io"] == 5 and "No space left on device" in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_outputs_written_together(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    rc = main(["simulate", "--duration", "1", "--out", "a.csv", "--rrd", "a.rrd"])
    capsys.readouterr()
    assert rc == 0 and sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "a.rrd"]


def test_warnings_only_with_debug(capsys):
    """Overflow warnings from numpy are not a second stderr line (the solver refuses the overflow and
    the CLI names the flag)."""
    rc = main(["equilibrium", "--set", "mass=1e308"])
    _, err = capsys.readouterr()
    assert rc == 2 and err.count("\n") == 1 and "RuntimeWarning" not in err
    assert "overflows" in err and "--set mass=1e308" in err
    rc = main(["--debug", "equilibrium", "--set", "mass=-1"])
    _, err = capsys.readouterr()
    assert rc == 2 and "Traceback" in err and err.endswith("parachute: error: mass must be > 0, got -1.0\n")


# --------------------------------------------------------------------------- the result check
@pytest.mark.parametrize(
    "data,bad",
    [
        ({"V": math.inf}, "V = inf is not finite"),
        ({"a": [{"re": math.nan}]}, "a[0].re = nan is not finite"),
        ({"eig": [[1.0, 2e40]]}, "eig[0][1] = 2e+40 is past any physical range"),
        ({"equilibrium": {"w": 4e8}}, "equilibrium.w = 400000000.0 m/s exceeds the speed of light"),
        ([{"cn_alpha_min": -math.inf}], "[0].cn_alpha_min = -inf"),
    ],
)
def test_check_results_refuses(data, bad):
    import argparse

    args = argparse.Namespace(set=["mass=1e308", "k33=0.5"], params=None)
    with pytest.raises(InputError, match="check --set mass=1e308$") as info:
        check_results(args, data)
    assert bad in str(info.value)


def test_check_results_accepts_what_is_legitimately_infinite():
    import argparse

    args = argparse.Namespace(set=[], params=None)
    check_results(args, {"modes": [{"re": -1.0, "im": 0.0, "period": math.inf, "zeta": math.nan,
                                    "time_to_double_or_half": math.inf, "kind": "real", "stable": True}]})  # fmt: skip
    with pytest.raises(InputError, match="period = nan is not a number"):
        check_results(args, {"period": math.nan})


# --------------------------------------------------------------------------- the Python API
@pytest.mark.parametrize("value", [np.float32(120.0), np.float64(120.0), np.int64(120), np.int32(120), Fraction(240, 2), 120])
def test_numpy_and_other_reals_accepted(value):
    p = BASELINE.replace(mass=value)
    assert p.mass == 120.0 and type(p.mass) is float


@pytest.mark.parametrize(
    "value,match",
    [
        (10**400, "mass must be finite, got an integer of 401 digits"),
        (np.bool_(True), "mass must be a real number"),
        (True, "mass must be a real number"),
        ("100", "mass must be a real number"),
        (None, "mass must be a real number"),
        (complex(1, 0), "mass must be a real number"),
        ([100.0], "mass must be a real number"),
        (np.array([100.0]), "mass must be a real number"),
        (np.float32("nan"), "mass must be finite"),
    ],
)
def test_bad_reals_named(value, match):
    with pytest.raises(ValueError, match=match):
        BASELINE.replace(mass=value)


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: __import__("parachute.model.inertia").model.inertia.ellipsoid_estimate(1e200, 1e-200), "their ratio"),
        (lambda: __import__("parachute.model.inertia").model.inertia.lamb_coefficients(1e-200, 1), "their ratio"),
        (lambda: __import__("parachute.model.inertia").model.inertia.ellipsoid_estimate(0, 1), "semi-axis a must be a positive"),
        (lambda: __import__("parachute.model.inertia").model.inertia.ellipsoid_estimate(1, True), "semi-axis c must be a positive"),
        (lambda: __import__("parachute.model.inertia").model.inertia.ellipsoid_estimate(10**400, 1), "beyond the float range"),
        (lambda: __import__("parachute.model.inertia").model.inertia.ellipsoid_integrals(1, 1, math.nan), "semi-axis c"),
    ],
)
def test_inertia_bad_axes(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_ellipsoid_estimate_any_scale():
    """Only ratios enter (Eqs. 27-28): 1e300 m and 1e-300 m give the sphere's K11 = 1/4, K33 = 1/2."""
    from parachute.model.inertia import ellipsoid_estimate, lamb_coefficients

    for s in (1e-300, 1.0, 1e300):
        e = ellipsoid_estimate(s, s)
        assert e.k11 == pytest.approx(0.25) and e.k33 == pytest.approx(0.5)
        assert lamb_coefficients(s, 1.3 * s).k55 == pytest.approx(lamb_coefficients(1.0, 1.3).k55)


@settings(max_examples=150, deadline=None)
@given(
    a=st.floats(min_value=1e-300, max_value=1e300),
    c=st.floats(min_value=1e-300, max_value=1e300),
)
def test_ellipsoid_estimate_finite_or_named(a, c):
    from parachute.model.inertia import ASPECT_LIMIT, ellipsoid_estimate

    try:
        e = ellipsoid_estimate(a, c)
    except ValueError as exc:
        assert max(a, c) / min(a, c) > ASPECT_LIMIT and "their ratio" in str(exc)
        return
    assert all(math.isfinite(v) and v > 0 for v in e.to_dict().values())
    assert 0 < e.beta0 < 2 and 0 < e.gamma0 < 2


# --------------------------------------------------------------------------- properties
_ANY_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**500), max_value=10**500),
    st.booleans(),
    st.text(max_size=5),
    st.none(),
    st.floats(width=32).map(np.float32),
    st.integers(min_value=-(2**62), max_value=2**62).map(np.int64),
)


@settings(max_examples=400, deadline=None)
@given(name=st.sampled_from(NAMES), value=_ANY_VALUE)
def test_parachute_validation_property(name, value):
    """Any value: a valid set of plain finite floats, or a ValueError that starts with the name."""
    try:
        p = BASELINE.replace(**{name: value})
    except ValueError as exc:
        assert str(exc).startswith(name), exc
        return
    for field, v in p.to_dict().items():
        assert v is None or (type(v) is float and math.isfinite(v)), (field, v)
    got = getattr(p, name)
    if name == "first_moment" and value is None:
        assert got is None
    else:
        assert got == float(value)
    if name in POSITIVE:
        assert got > 0
    if name in NON_NEGATIVE:
        assert got >= 0
    if name == "alpha_trim_deg":
        assert 0 < got < 90


_SET_ITEM = st.one_of(
    st.text(max_size=20),
    st.builds(lambda n, v: f"{n}={v}", st.sampled_from(NAMES + ["nope", "", " mass "]),
              st.one_of(st.text(max_size=8), st.floats().map(repr), st.integers().map(str))),  # fmt: skip
)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(items=st.lists(_SET_ITEM, min_size=1, max_size=3))
def test_set_parser_property(items, capsys):
    """Any --set items: a dict of parsed names, or InputError; and the CLI gives 0, 2 or 3 with one line."""
    try:
        parsed = parse_sets(items)
    except InputError:
        parsed = None
    else:
        assert len(parsed) == len(items) and all(name and name == name.strip() for name in parsed)
    argv = ["equilibrium"]
    for item in items:
        argv += ["--set", item]
    rc = main(argv)
    out, err = capsys.readouterr()
    assert rc in (0, 2, 3), err
    if rc == 0:
        assert parsed is not None and err == "" and out
    else:
        assert err.count("\n") == 1 and "Traceback" not in err and out == ""


@pytest.mark.skipif(os.name != "posix", reason="pipes")
def test_broken_pipe_one_line():
    import subprocess

    code = ("import sys, os; r, w = os.pipe(); os.close(r); os.dup2(w, 1); "
            "from parachute.cli.app import main; rc = main(['presets']); sys.stderr.write(f'RC={rc}\\n')")  # fmt: skip
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    lines = r.stderr.strip().splitlines()
    assert lines == ["parachute: stdout was closed before the output was written (broken pipe)", "RC=5"]


def test_ctrl_c_while_loading_exits_130(monkeypatch, capsys):
    """The console script: a KeyboardInterrupt while importing the CLI is one line and 130."""
    import builtins

    from parachute import _entry

    real = builtins.__import__

    def interrupted(name, globals=None, locals=None, fromlist=(), level=0):
        if name == "cli.app" and level == 1:
            raise KeyboardInterrupt
        return real(name, globals, locals, fromlist, level)

    monkeypatch.setattr(builtins, "__import__", interrupted)
    with pytest.raises(SystemExit) as info:
        _entry.run()
    assert info.value.code == 130
    assert capsys.readouterr().err == "parachute: interrupted\n"


# --------------------------------------------------------------------------- issue 26: the newer surfaces
def test_character_device_output_is_not_replaced(tmp_path, monkeypatch, capsys):
    """``mknod full.csv c 1 7; parachute simulate --out full.csv`` must not turn the node into a file."""
    import stat

    node = tmp_path / "full.csv"
    try:
        os.mknod(node, stat.S_IFCHR | 0o666, os.makedev(1, 7))  # /dev/full's numbers
    except (OSError, AttributeError):
        pytest.skip("mknod needs root (or is not available here)")
    monkeypatch.chdir(tmp_path)
    rc = main(["simulate", "--duration", "1", "--out", "full.csv"])
    _, err = capsys.readouterr()
    assert rc == 2 and err == ("parachute: error: --out: output file 'full.csv' is a character device, "
                               "not a regular file; not replacing it\n")  # fmt: skip
    assert stat.S_ISCHR(os.stat(node).st_mode) and sorted(p.name for p in tmp_path.iterdir()) == ["full.csv"]


def test_disk_full_names_the_file(tmp_path, monkeypatch, capsys):
    """A full disk while writing (an OSError without a file name): the line names the output, exit 5."""
    from parachute.io import files as io

    def full(*a, **k):
        raise OSError(28, "No space left on device")

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(io, "write_frame", full)
    rc = main(["simulate", "--duration", "1", "--out", "a.csv"])
    _, err = capsys.readouterr()
    assert rc == EXIT["io"] == 5 and err == "parachute: I/O error 'a.csv': No space left on device\n"
    assert list(tmp_path.iterdir()) == []


def test_library_newline_is_flattened(monkeypatch, capsys):
    """A library's message with a newline (scipy's "...measured by the \\n improvement") stays one line."""
    from parachute.studies import rigidity
    from parachute.systems import twobody  # noqa: F401 - imported before the patch: its own binding stays real

    def stuck(*a, **k):
        raise twobody.NoFreeJointEquilibriumError(
            "no free-joint glide found: The iteration is not making good progress, as measured by the \n"
            "  improvement from the last ten iterations.", 16.7)  # fmt: skip

    monkeypatch.setattr(twobody.model, "free_joint_equilibrium", stuck)
    rc = main(["equilibrium", "--preset", "baseline-9dof"])
    _, err = capsys.readouterr()
    assert rc == 3 and err.count("\n") == 1
    assert "as measured by the improvement from the last ten iterations. (residual 16.7)" in err


@pytest.mark.parametrize("argv", [["stability", "--set", "k11=1e308"], ["equilibrium", "--set", "k11=1e308"],
                                  ["stability", "--set", "k33=1e308"]])  # fmt: skip
def test_no_nan_or_inf_quoted_as_a_reason(argv, capsys):
    import re

    rc = main(argv)
    _, err = capsys.readouterr()
    assert rc == 2 and err.count("\n") == 1, err
    assert not re.search(r"(?<![\w.])[-+]?(nan|inf)(?!\w)", err, re.IGNORECASE), err


def test_free_joint_solution_that_is_not_a_glide_exit_3(monkeypatch, capsys):
    """A solver root head down at 0.73 m/s (the issue's confluence=1e-6 case, now refused earlier) is exit 3."""
    from parachute.studies import rigidity
    from parachute.systems import twobody  # noqa: F401 - imported before the patch: its own binding stays real

    real = twobody.free_joint_equilibrium

    class Fake:
        def __init__(self, d):
            self.d = d

        def to_dict(self):
            return self.d

    bogus = {"u": -0.734, "w": -4.8e-5, "V": 0.734, "alpha_deg": -90.004, "theta_deg": 1538.66,
             "theta_payload_deg": 1080.0, "residual": 8.6e-16}  # fmt: skip
    monkeypatch.setattr(twobody.model, "free_joint_equilibrium", lambda p, *a, **k: Fake(bogus))
    for cmd in ("equilibrium", "stability"):
        rc = main([cmd, "--preset", "baseline-9dof", "--json"])
        out, err = capsys.readouterr()
        assert rc == 3 and out == "" and err.count("\n") == 1
        assert "the free-joint solution is not a glide (alpha -90.0 deg, theta 1538.7 deg, the payload's theta " \
               "1080.0 deg, V 0.734 m/s against the rigid glide's 8.43 m/s)" in err  # fmt: skip
    monkeypatch.setattr(twobody.model, "free_joint_equilibrium", real)
    assert main(["equilibrium", "--preset", "baseline-9dof"]) == 0  # the real glide passes the same check


def test_spawn_without_an_x_server(monkeypatch):
    """DISPLAY names a display where no X server listens: exit 6 before any work (it exited 0 after 18 s)."""
    from parachute.viewer import rerun as viewer

    monkeypatch.setattr(viewer, "_viewer_executable", lambda: "/usr/bin/rerun")
    free = next(n for n in range(900, 1000) if not os.path.exists(f"/tmp/.X11-unix/X{n}"))
    with pytest.raises(viewer.ViewerUnavailable, match=f"DISPLAY=':{free}' has no X server listening"):
        viewer.check_spawn({"DISPLAY": f":{free}"}, "linux")
    with pytest.raises(viewer.ViewerUnavailable, match="is not of the form"):
        viewer.check_spawn({"DISPLAY": "nonsense"}, "linux")
    with pytest.raises(viewer.ViewerUnavailable, match="no X server answering on 127.0.0.1:6"):
        viewer.check_spawn({"DISPLAY": f"127.0.0.1:{free}"}, "linux")


def test_api_types_named():
    """``split`` of a rigid set and ``trajectories(runs=[5])`` name the argument (issue 26, class 6)."""
    from parachute.studies import ensemble
    from parachute.systems.twobody import split

    with pytest.raises(TypeError, match=r"split\(params\): params must be a TwoBodyParachute, got Parachute"):
        split(BASELINE)
    draws = ensemble.draw("baseline", 3, 1)
    with pytest.raises(ValueError, match=r"runs: 5 is not a run label of draws \(labels 0..2, 3 runs\)"):
        ensemble.trajectories(draws, "baseline", runs=[5], duration=1.0)
    with pytest.raises(TypeError, match="runs must be a sequence of run labels"):
        ensemble.trajectories(draws, "baseline", runs=5, duration=1.0)


# Signals while compiled runs fly: the child prints STARTED on stderr when the compiled work begins
# (deterministic: the signal goes after that line, never after a sleep).
_SIGNALLED = textwrap.dedent(
    """
    import sys
    from parachute.integrate import fast
    from parachute.cli.app import main

    fast.warm()  # compiled (or loaded from the cache) before the clock starts: a compile is not a run
    real = fast.solve_many

    def announced(*a, **k):
        print("STARTED", file=sys.stderr, flush=True)
        return real(*a, **k)

    fast.solve_many = announced
    sys.exit(main(sys.argv[1:]))
    """
)

#: Seconds from the signal to the exit: the requirement is one second; the rest is the margin for a
#: loaded 2-core machine (threads joining, the interpreter's teardown).  Before the stop flag a
#: SIGTERM waited for the run itself: 908 s for the issue's example.
_STOP_BOUND_S = 5.0


@pytest.mark.skipif(os.name != "posix", reason="signals")
@pytest.mark.parametrize(
    "sig,code,line",
    [("SIGTERM", 143, "parachute: terminated"), ("SIGINT", 130, "parachute: interrupted"),
     ("SIGHUP", 129, "parachute: hung up (SIGHUP)")],
)  # fmt: skip
def test_signal_stops_compiled_ensemble(tmp_path, sig, code, line):
    """The issue's example: 4 stiff two-body runs, each of which would take its whole step budget
    (a stiff joint spring: the compiled path steps it explicitly; a stiff damper it now flies
    implicitly, test_fast)."""
    import signal
    import subprocess
    import time

    argv = ["montecarlo", "--preset", "mars-ringsail-9dof", "--n", "4", "--seed", "1", "--vary",
            "joint_stiffness=uniform(1e12,1e13)", "--keep-going", "--out", "mc.parquet"]  # fmt: skip
    from _procs import default_sigint

    proc = subprocess.Popen([sys.executable, "-c", _SIGNALLED, *argv], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint)  # fmt: skip
    try:
        lines = []
        while True:  # the compile notice may come first
            got = proc.stderr.readline()
            assert got, "".join(lines)
            if got.strip() == "STARTED":
                break
            lines.append(got)
        sent = time.monotonic()
        proc.send_signal(getattr(signal, sig))
        out, err = proc.communicate(timeout=120)
        took = time.monotonic() - sent
    finally:
        if proc.poll() is None:  # pragma: no cover
            proc.kill()
    assert proc.returncode == code and err.strip().splitlines() == [line] and out == ""
    assert took < _STOP_BOUND_S, f"{sig} took {took:.1f} s to stop the compiled runs"
    assert list(tmp_path.iterdir()) == []  # no partial --out, no temporary


@pytest.mark.slow
def test_stiff_compiled_run_ends_on_its_step_budget(capsys):
    """A joint spring that passes the time-scale floor but is stiff for RK45 (the compiled path's
    step for a spring): exit 4, naming the joint's values."""
    from parachute.integrate.fast import MAX_STEPS

    rc = main(["montecarlo", "--preset", "mars-ringsail-9dof", "--n", "2", "--seed", "1", "--no-defaults",
               "--vary", "joint_stiffness=uniform(1e12,1e13)"])  # fmt: skip
    out, err = capsys.readouterr()
    assert rc == EXIT["integration"] == 4 and out == "" and err.count("\n") == 1
    assert err.startswith("parachute: draw 0: integration failed: compiled integration failed: ")
    assert f"more than {MAX_STEPS:,} steps" in err and "stiff: joint_stiffness " in err and "joint_damping 0 N m s/rad" in err


def test_undamped_stiff_joint_suggests_only_what_flies(capsys):
    """Issue 35 (e): a compiled run of an undamped joint at 1e12 N m/rad ends on its step budget
    (about 6 s in); LSODA fails too (0.87 s in, after 49 s), so it is not suggested.  What
    flies is named: a --duration below where the run stopped (the same steps up to there),
    a softer joint, or the rigid preset; the first is checked here."""
    import re

    argv = ["simulate", "--preset", "mars-ringsail-9dof", "--set", "joint_stiffness=1e12", "--method", "compiled"]
    rc = main(argv)
    out, err = capsys.readouterr()
    assert rc == 4 and out == "" and err.count("\n") == 1
    assert "--method LSODA" not in err and "an implicit one (LSODA, Radau, BDF) too" in err
    assert "(--preset mars-ringsail)" in err
    below = float(re.search(r"--duration below ([0-9.e+-]+) s", err).group(1))
    assert main([*argv, "--duration", f"{0.9 * below:.3g}"]) == 0
