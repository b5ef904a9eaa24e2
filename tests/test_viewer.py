"""The rerun recording: verifies, holds the entities and samples, correct attitude."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

rr = pytest.importorskip("rerun")

from parachute.model.aero import DEG  # noqa: E402
from parachute.viewer.rerun import PLOT_COLUMNS, attitude_quaternions, log_trajectories  # noqa: E402

RERUN = Path(sys.executable).with_name("rerun")


def _rows_per_entity(path):
    out = subprocess.run([str(RERUN), "rrd", "print", str(path)], capture_output=True, text=True, check=True).stdout
    rows = {}
    for m in re.finditer(r"with (\d+) rows .* - (/\S+) - data columns", out):
        rows[m.group(2)] = rows.get(m.group(2), 0) + int(m.group(1))
    return rows


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    from parachute.systems.presets import BASELINE
    from parachute.integrate.simulate import run_preset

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
    # one evaluation of a half-angle sine and cosine: a few ulp, far inside approx's 1e-6
    assert q[3] == pytest.approx(np.cos(15 * DEG))  # scalar last (x, y, z, w), as rerun wants
    assert q[1] == pytest.approx(np.sin(15 * DEG))
    z_ned = Rotation.from_quat(q).apply([0, 0, 1])
    # quaternion -> matrix -> product: about ten operations on numbers of size <= 1, so each
    # component is within 10 ulp of 1 (2.2e-15) on any IEEE machine, FMA or not
    np.testing.assert_allclose(z_ned, [np.sin(30 * DEG), 0, np.cos(30 * DEG)], atol=1e-14)
    # a yaw of 90 deg turns body x (north) to east
    q = attitude_quaternions(np.array([0.0]), np.array([0.0]), np.array([90 * DEG]))[0]
    np.testing.assert_allclose(Rotation.from_quat(q).apply([1, 0, 0]), [0, 1, 0], atol=1e-14)


def test_numerical_core_does_not_import_rerun():
    code = (
        "import sys, parachute, parachute.integrate.simulate, parachute.analysis.stability, parachute.cli.app; "
        "assert 'rerun' not in sys.modules and 'matplotlib' not in sys.modules, sorted(sys.modules)"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_cli_rrd_and_view(tmp_path):
    from parachute.cli.app import main

    rrd, csv = tmp_path / "m.rrd", tmp_path / "m.csv"
    assert main(["simulate", "--duration", "2", "--dt", "0.5", "--out", str(csv), "--rrd", str(rrd)]) == 0
    assert rrd.exists()
    out = tmp_path / "v.rrd"
    assert main(["view", str(csv), "--rrd", str(out)]) == 0
    assert _rows_per_entity(out)["/runs/trajectory/body"] == 5
    assert main(["view", str(tmp_path / "none.csv")]) == 2


def test_show_inline_is_off_in_static_runs(monkeypatch, recording):
    from parachute.viewer.rerun import show_inline

    monkeypatch.setenv("PARACHUTE_STATIC", "1")
    assert show_inline([recording[1]]) is False


# --------------------------------------------------------------------------- two bodies (9-DoF)
def _logged(path, entity, component):
    """The batches of ``entity``'s ``component`` in a recording, one per sample (time order)."""
    from rerun.chunk import RrdReader

    rows = []
    for chunk in RrdReader(path).stream().filter(content=entity).to_chunks():
        rb = chunk.to_record_batch()
        if component in rb.schema.names:
            vals = rb.column(component).to_pylist()
            t = rb.column("time").to_numpy() if "time" in rb.schema.names else [0] * len(vals)  # static
            rows += list(zip(t, vals))
    rows.sort(key=lambda r: r[0])
    return [v for _, v in rows]


def _kernel_riser(traj):
    """Confluence and payload centre in NED (down = -h) from the kernel's own rotations."""
    from parachute.core import kernel9
    from parachute.systems.twobody import split

    lc, hang = traj.params.confluence, split(traj.params).hang
    r1, r2, r12 = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3))
    tops, centres = [], []
    for x in traj.x:
        kernel9.relative_dcm(x, r1, r2, r12)
        c = np.array([x[9], x[10], -x[11]]) + r1 @ [0.0, 0.0, lc]
        tops.append(c)
        centres.append(c + r2 @ [0.0, 0.0, hang])
    return np.array(tops), np.array(centres)


@pytest.fixture(scope="module")
def two_body(tmp_path_factory):
    """A 9-DoF run, its CSV, the recording of the file (``parachute view``) and of the live run."""
    from parachute.cli.app import main
    from parachute.integrate.simulate import run_preset

    folder = tmp_path_factory.mktemp("rrd9")
    csv, live = folder / "r9.csv", folder / "live.rrd"
    assert main(["simulate", "--preset", "mars-ringsail-9dof", "--duration", "4", "--dt", "0.25",
                 "--out", str(csv), "--rrd", str(live)]) == 0  # fmt: skip
    viewed = folder / "viewed.rrd"
    assert main(["view", str(csv), "--rrd", str(viewed), "--label", "mars-ringsail-9dof"]) == 0
    traj = run_preset("mars-ringsail-9dof", duration=4.0, dt=0.25)
    return traj, csv, live, viewed


def test_two_body_file_poses_payload_where_the_kernel_has_it(two_body, capsys):
    traj, _, _, viewed = two_body
    capsys.readouterr()
    ent = "/runs/mars-ringsail-9dof"
    shift = np.array([0.0, 0.0, traj["h"][0]])  # the run's world starts at the first altitude
    top, centre = _kernel_riser(traj)
    got = np.array([v[0] for v in _logged(viewed, f"{ent}/payload", "Transform3D:translation")], dtype=float)
    assert got.shape == (len(traj.t), 3)
    # rerun stores float32: equal to a few units in its last place
    np.testing.assert_allclose(got, centre + shift, rtol=4 * 2.0**-24, atol=1e-9)
    strips = _logged(viewed, f"{ent}/riser", "LineStrips3D:strips")
    riser = np.array([s[0] for s in strips], dtype=float)  # one strip of two points per sample
    assert riser.shape == (len(traj.t), 2, 3)
    np.testing.assert_allclose(riser[:, 0], top + shift, rtol=4 * 2.0**-24, atol=1e-9)
    np.testing.assert_allclose(riser[:, 1], centre + shift, rtol=4 * 2.0**-24, atol=1e-9)
    # the payload's attitude: its own quaternion, xyzw, not the canopy's
    q = np.array([v[0] for v in _logged(viewed, f"{ent}/payload", "Transform3D:quaternion")], dtype=float)
    want = traj.x[:, [16, 17, 18, 15]] / np.linalg.norm(traj.x[:, 15:19], axis=1, keepdims=True)
    # float32 storage of components <= 1: half an ulp is <= 2**-25 = 3e-8, so 1e-7 bounds it
    np.testing.assert_allclose(q, want, atol=1e-7)
    rows = _rows_per_entity(viewed)
    assert rows[f"{ent}/body"] == rows[f"{ent}/payload"] == rows[f"{ent}/riser"] == len(traj.t)
    assert f"{ent}/payload/box" in rows and f"{ent}/body/payload" not in rows  # not on the canopy


def test_live_run_and_file_log_the_same_payload(two_body):
    """One code path: simulate --rrd (from the Trajectory) and view FILE log the same values."""
    _, _, live, viewed = two_body
    ent = "/runs/mars-ringsail-9dof"
    for entity, comp in ((f"{ent}/payload", "Transform3D:translation"), (f"{ent}/payload", "Transform3D:quaternion"),
                         (f"{ent}/riser", "LineStrips3D:strips")):  # fmt: skip
        a, b = _logged(live, entity, comp), _logged(viewed, entity, comp)
        assert a and a == b, entity
    # the suspension lines meet at the confluence in both (the file has no D_P: a generic canopy rim)
    (a,), (b,) = (_logged(f, f"{ent}/body/lines", "LineStrips3D:strips") for f in (live, viewed))
    assert len(a) == len(b) == 16 and {tuple(s[1]) for s in a} == {tuple(s[1]) for s in b}
    np.testing.assert_allclose(a[0][1], [0.0, 0.0, 35.0], atol=1e-9)  # l_c of the preset (35 is exact in float32)


def test_payload_pose_from_the_frame_is_the_kernels(two_body):
    """The function the viewer draws with, in double precision: centre, confluence, lines' apex."""
    from parachute.io.files import read_trajectory
    from parachute.viewer.rerun import _payload_pose

    traj, csv, _, _ = two_body
    top, centre = _kernel_riser(traj)
    # positions of tens of metres from a few products of the same doubles (the CSV keeps
    # 17 digits): rounding is ~1e-14 m; 1e-9 m bounds it with room for another summation order
    for source in (traj, read_trajectory(csv)):
        pose = _payload_pose(source)
        np.testing.assert_allclose(pose["center"], centre, rtol=0, atol=1e-9)
        np.testing.assert_allclose(pose["top"], top, rtol=0, atol=1e-9)
        np.testing.assert_allclose(pose["apex"], [0.0, 0.0, traj.params.confluence], rtol=0, atol=1e-9)
    # a normalized quaternion's norm: division, four squares and a square root, <= 10 ulp of 1
    np.testing.assert_allclose(np.linalg.norm(pose["quaternion"], axis=1), 1.0, atol=1e-14)


def test_payload_is_drawn_to_scale(recording):
    """A run with its parameters draws the payload as the sphere of its split, at its centre."""
    from parachute.systems.twobody import payload_sphere

    path, run = recording
    d, r = payload_sphere(run.params)
    (sizes,) = _logged(path, "/runs/stable/body/payload", "Ellipsoids3D:half_sizes")
    (centres,) = _logged(path, "/runs/stable/body/payload", "Ellipsoids3D:centers")
    # float32 storage: half an ulp of numbers below 16 is under 1e-6
    np.testing.assert_allclose(sizes, [[r, r, r]], rtol=0, atol=1e-6)
    np.testing.assert_allclose(centres, [[0.0, 0.0, d]], rtol=0, atol=1e-6)


def test_rigid_file_has_no_payload_pose(tmp_path):
    """A 6-DoF file is drawn as before: one body, the payload box on it, no riser."""
    from parachute.cli.app import main
    from parachute.io.files import read_trajectory
    from parachute.viewer.rerun import _payload_pose

    csv, out = tmp_path / "r6.csv", tmp_path / "r6.rrd"
    assert main(["simulate", "--duration", "1", "--dt", "0.5", "--out", str(csv)]) == 0
    assert _payload_pose(read_trajectory(csv)) is None
    assert main(["view", str(csv), "--rrd", str(out)]) == 0
    rows = _rows_per_entity(out)
    assert "/runs/trajectory/body/payload" in rows
    assert not any(e.startswith(("/runs/trajectory/payload", "/runs/trajectory/riser")) for e in rows)


def test_frame_with_part_of_the_payload_is_refused(two_body):
    from parachute.viewer.rerun import _payload_pose, log_frames

    frame = two_body[0].to_frame().drop(columns=["e2"])
    with pytest.raises(ValueError, match=r"all of the payload columns or none; this one lacks \['e2'\]"):
        _payload_pose(frame)
    with pytest.raises(ValueError, match="lacks"):
        log_frames({"x": frame})


def test_view_with_a_preset_draws_its_canopy(two_body, tmp_path):
    """view --preset: the file's canopy at the preset's D_P (the live recording's rim), not the
    generic one."""
    from parachute.cli.app import main

    _, csv, live, viewed = two_body
    sized = tmp_path / "sized.rrd"
    assert main(["view", str(csv), "--rrd", str(sized), "--label", "mars-ringsail-9dof",
                 "--preset", "mars-ringsail-9dof"]) == 0  # fmt: skip
    ent = "/runs/mars-ringsail-9dof"
    lines = {f: _logged(f, f"{ent}/body/lines", "LineStrips3D:strips")[0] for f in (live, viewed, sized)}
    assert lines[sized] == lines[live] != lines[viewed]
    rim = np.array([s[0] for s in lines[sized]], dtype=float)
    from parachute.systems.presets import get_preset

    d = get_preset("mars-ringsail-9dof").params.diameter
    # float32 storage: relative rounding <= 2**-24 = 6e-8 per coordinate, inside rel 1e-6
    assert np.max(np.hypot(rim[:, 0], rim[:, 1])) == pytest.approx(d / 2, rel=1e-6)
