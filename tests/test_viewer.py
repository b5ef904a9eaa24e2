"""The rerun recording: verifies, holds the entities and samples, correct attitude."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

rr = pytest.importorskip("rerun")

from parachute.aero import DEG  # noqa: E402
from parachute.viewer import PLOT_COLUMNS, attitude_quaternions, log_trajectories  # noqa: E402

RERUN = Path(sys.executable).with_name("rerun")


def _rows_per_entity(path):
    out = subprocess.run([str(RERUN), "rrd", "print", str(path)], capture_output=True, text=True, check=True).stdout
    rows = {}
    for m in re.finditer(r"with (\d+) rows .* - (/\S+) - data columns", out):
        rows[m.group(2)] = rows.get(m.group(2), 0) + int(m.group(1))
    return rows


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    from parachute.presets import BASELINE
    from parachute.simulate import run_preset

    p = BASELINE.replace(density=1.0, cn_alpha=0.015)
    a = run_preset("baseline", params=p, disturb={"theta_deg": 5}, duration=4.0, dt=0.1, label="stable")
    b = run_preset("baseline", params=p.replace(cn_alpha=0.010), disturb={"theta_deg": 5}, duration=4.0, dt=0.1, label="unstable")
    path = tmp_path_factory.mktemp("rrd") / "two.rrd"
    log_trajectories([a, b], path)
    return path, a


def test_rrd_verifies(recording):
    path, _ = recording
    r = subprocess.run([str(RERUN), "rrd", "verify", str(path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_entities_and_samples(recording):
    path, traj = recording
    rows = _rows_per_entity(path)
    n = len(traj.t)
    for run in ("stable", "unstable"):
        assert rows[f"/runs/{run}/body"] == n
        assert rows[f"/runs/{run}/velocity"] == n
        for col in PLOT_COLUMNS:
            assert rows[f"/plots/{run}/{col}"] == n
        for part in ("canopy", "lines", "payload", "axes"):
            assert f"/runs/{run}/body/{part}" in rows
        assert f"/runs/{run}/trail" in rows


def test_quaternion_order_and_canopy_axis():
    """theta = 30 deg pitches the body z axis (canopy to payload) forward: (sin 30, 0, cos 30) in NED."""
    q = attitude_quaternions(np.array([0.0]), np.array([30 * DEG]), np.array([0.0]))[0]
    assert q[3] == pytest.approx(np.cos(15 * DEG))  # scalar last (x, y, z, w), as rerun wants
    assert q[1] == pytest.approx(np.sin(15 * DEG))
    z_ned = Rotation.from_quat(q).apply([0, 0, 1])
    np.testing.assert_allclose(z_ned, [np.sin(30 * DEG), 0, np.cos(30 * DEG)], atol=1e-15)
    # a yaw of 90 deg turns body x (north) to east
    q = attitude_quaternions(np.array([0.0]), np.array([0.0]), np.array([90 * DEG]))[0]
    np.testing.assert_allclose(Rotation.from_quat(q).apply([1, 0, 0]), [0, 1, 0], atol=1e-15)


def test_numerical_core_does_not_import_rerun():
    code = (
        "import sys, parachute, parachute.simulate, parachute.stability, parachute.cli; "
        "assert 'rerun' not in sys.modules and 'matplotlib' not in sys.modules, sorted(sys.modules)"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_cli_rrd_and_view(tmp_path):
    from parachute.cli import main

    rrd, csv = tmp_path / "m.rrd", tmp_path / "m.csv"
    assert main(["simulate", "--duration", "2", "--dt", "0.5", "--out", str(csv), "--rrd", str(rrd)]) == 0
    assert rrd.exists()
    out = tmp_path / "v.rrd"
    assert main(["view", str(csv), "--rrd", str(out)]) == 0
    assert _rows_per_entity(out)["/runs/trajectory/body"] == 5
    assert main(["view", str(tmp_path / "none.csv")]) == 2


def test_show_inline_is_off_in_static_runs(monkeypatch, recording):
    from parachute.viewer import show_inline

    monkeypatch.setenv("PARACHUTE_STATIC", "1")
    assert show_inline([recording[1]]) is False
