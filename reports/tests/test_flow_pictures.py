"""Tests for reports/run_files.py, flow_pictures.py, snapshot.py and flow_section.py: on a run
file the solver writes (seepsph run on a coarse hydrostatic tank, 0.1 s, 3 snapshots; skipped
when the seepsph binary is not built: $SEEPSPH, else build/release/solver/seepsph) and on a
small synthetic one in the solver's layout with mound markers.

Run from the repo root: /usr/bin/python3 -m unittest discover -s reports/tests -v
"""
import contextlib
import io
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np
import pandas as pd

REPORTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(REPORTS)
sys.path.insert(0, REPORTS)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flow_pictures  # noqa: E402
import flow_section  # noqa: E402
import run_files  # noqa: E402
import snapshot  # noqa: E402
from test_summary_table import record  # noqa: E402

SEEPSPH = os.environ.get("SEEPSPH") or os.path.join(REPO, "build", "release", "solver",
                                                      "seepsph")
PNG = b"\x89PNG\r\n\x1a\n"
SCENE = """[scene]
name = "toy"
[physics]
rho = 1000.0
gravity = [0.0, -10.0]
[[porous]]
shape = "polygon"
vertices = [[0.2, 0.0], [0.8, 0.0], [0.5, 0.3]]
[[solids]]
shape = "box"
lo = [0.45, 0.3]
hi = [0.55, 0.5]
"""


def write_synthetic(path, times=(0.0, 1.0, 2.0), markers=True):
    """A run file laid out as seep::RunFile writes one: a 10 x 5 block of water above a row
    of wall particles, hydrostatic pressure, and (with markers) 4 markers, one a gauge, the
    second movable from t = 1."""
    x, z = np.meshgrid(np.arange(10) * 0.1 + 0.05, np.arange(-1, 5) * 0.1 + 0.05)
    pos = np.column_stack([x.ravel(), z.ravel()])
    kind = np.where(pos[:, 1] < 0, 1, 0).astype(np.int8)
    with h5py.File(path, "w") as f:
        f.attrs["dim"] = 2
        snaps = f.create_group("snapshots")
        snaps.attrs["count"] = len(times)
        for k, t in enumerate(times):
            g = snaps.create_group(f"{k:06d}")
            g.attrs["step"], g.attrs["time"] = 10 * k, t
            g["position"] = pos
            g["velocity"] = np.zeros_like(pos)
            g["pressure"] = 1000.0 * 10.0 * np.clip(0.5 - pos[:, 1], 0, None)
            g["density"] = np.full(len(pos), 1000.0)
            g["type"] = kind
        meta = f.create_group("metadata")
        meta.attrs["status"], meta.attrs["message"] = "ok", ""
        meta["scene"] = SCENE
        if markers:
            m = f.create_group("markers")
            m.attrs["interpolation"], m.attrs["head_datum"] = "shepard", 0.1
            m["names"] = ["G1", "M1", "M2", "M3"]
            m["position"] = [[0.3, 0.1], [0.4, 0.1], [0.5, 0.1], [0.6, 0.1]]
            m["is_gauge"] = np.array([1, 0, 0, 0], dtype=np.int8)
            m["time"] = [0.5, 1.0, 1.5, 2.0]
            s = m.create_group("shepard")
            s["movable"] = np.array([[0, 0, 0, 0], [0, 1, 0, 0], [0, 1, 0, 0], [0, 1, 0, 0]],
                                    dtype=np.int8)
            s["onset"] = [np.nan, 1.0, np.nan, np.nan]


def run_cli(*args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = snapshot.main([str(a) for a in args])
    return rc, out.getvalue(), err.getvalue()


class Folder(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()


@unittest.skipUnless(os.access(SEEPSPH, os.X_OK), f"seepsph not built ({SEEPSPH})")
class SolverRunFile(Folder):
    def setUp(self):
        super().setUp()
        p = subprocess.run([SEEPSPH, "run", os.path.join(REPO, "scenes", "hydrostatic_2d.toml"),
                            "-q", "-o", self.dir, "--set", "discretisation.dx=0.05",
                            "--set", "time.t_end=0.1", "--set", "output.interval=0.05"],
                           capture_output=True, text=True, timeout=120,
                           env={**os.environ, "OMP_NUM_THREADS": "1"})
        self.assertEqual(p.returncode, 0, p.stderr)
        self.path = os.path.join(self.dir, "hydrostatic_2d.h5")

    def test_reads_the_solvers_layout(self):
        with run_files.open_run(self.path) as run:
            np.testing.assert_allclose(run.times, [0.0, 0.05, 0.1])
            self.assertEqual(run.status, "ok")
            self.assertIsNone(run.markers)
            snap = run.snapshot(2)
            self.assertEqual(snap.position.shape[1], 2)
            fluid = snap.type == run_files.FLUID
            self.assertEqual(int(fluid.sum()), 200)
            # Still water: the head is the water's level everywhere, within the surface's
            # dx/2 offset.
            head = run.field(snap, "head")[fluid]
            self.assertLess(np.ptp(head), 0.05)
            self.assertAlmostEqual(flow_pictures.spacing(snap.position[fluid]), 0.05, places=3)

    def test_snapshot_nearest_stored_time(self):
        out = os.path.join(self.dir, "out.png")
        rc, text, err = run_cli(self.path, "--time", "0.06", "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("pressure at t = 0.05 s (step", text)
        with open(out, "rb") as f:
            self.assertEqual(f.read(8), PNG)

    def test_command_line(self):
        out = os.path.join(self.dir, "head.png")
        p = subprocess.run([sys.executable, os.path.join(REPORTS, "snapshot.py"), self.path,
                            "--time", "0.1", "--field", "head", "-o", out],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.getsize(out) > 1000)


class SnapshotErrors(Folder):
    def test_missing_file(self):
        rc, _, err = run_cli(os.path.join(self.dir, "gone.h5"), "--time", "1", "-o",
                             os.path.join(self.dir, "x.png"))
        self.assertEqual(rc, 2)
        self.assertIn("gone.h5: no such file", err)

    def test_not_hdf5(self):
        path = os.path.join(self.dir, "text.h5")
        with open(path, "w") as f:
            f.write("not hdf5")
        rc, _, err = run_cli(path, "--time", "1", "-o", os.path.join(self.dir, "x.png"))
        self.assertEqual(rc, 2)
        self.assertIn("text.h5: not an HDF5 file", err)

    def test_no_snapshots(self):
        path = os.path.join(self.dir, "empty.h5")
        with h5py.File(path, "w") as f:
            f.attrs["dim"] = 2
        rc, _, err = run_cli(path, "--time", "1", "-o", os.path.join(self.dir, "x.png"))
        self.assertEqual(rc, 2)
        self.assertIn("no particle snapshots", err)

    def test_time_outside_the_run_names_the_stored_times(self):
        path = os.path.join(self.dir, "run.h5")
        write_synthetic(path)
        rc, _, err = run_cli(path, "--time", "7", "-o", os.path.join(self.dir, "x.png"))
        self.assertEqual(rc, 2)
        self.assertIn("no snapshot near t = 7 s (stored: 0, 1, 2 s)", err)

    def test_unknown_field(self):
        path = os.path.join(self.dir, "run.h5")
        write_synthetic(path)
        rc, _, err = run_cli(path, "--time", "1", "--field", "vorticity", "-o",
                             os.path.join(self.dir, "x.png"))
        self.assertEqual(rc, 2)
        self.assertIn("--field vorticity: not a field", err)

    def test_missing_dataset(self):
        path = os.path.join(self.dir, "run.h5")
        write_synthetic(path)
        with h5py.File(path, "a") as f:
            del f["snapshots/000001/pressure"]
        rc, _, err = run_cli(path, "--time", "1", "-o", os.path.join(self.dir, "x.png"))
        self.assertEqual(rc, 2)
        self.assertIn("snapshot 000001 lacks a dataset", err)


class Markers(Folder):
    def test_head_by_default_with_markers_and_movable_counted(self):
        path = os.path.join(self.dir, "run.h5")
        write_synthetic(path)
        with run_files.open_run(path) as run:
            self.assertEqual(run.head_datum, 0.1)
            self.assertEqual(run.g, 10.0)
            snap = run.snapshot(0)
            water = snap.type == run_files.FLUID
            np.testing.assert_allclose(run.field(snap, "head")[water], 0.4)  # 0.5 - datum
            png, movable = flow_pictures.panel(run, [0, 1, 2], "head")
        self.assertEqual(png[:8], PNG)
        self.assertEqual(movable, [0, 1, 1])   # the marker time nearest 0 is 0.5: none yet
        rc, text, _ = run_cli(path, "--time", "2", "-o", os.path.join(self.dir, "x.png"))
        self.assertEqual(rc, 0)
        self.assertIn("head at t = 2 s", text)
        self.assertIn("up to 1 markers movable", text)

    def test_spread(self):
        self.assertEqual(flow_pictures.spread(3), [0, 1, 2])
        self.assertEqual(flow_pictures.spread(9), [0, 3, 5, 8])
        self.assertEqual(flow_pictures.spread(6), [0, 2, 3, 5])


class Section(Folder):
    def records(self):
        rows = [record(suite="validation", case="flume", variant="measured",
                       metric=f"reference_eta_t1:P{k}", value=0.5, tolerance=None,
                       message=f"x={0.1 * k} unit=m") for k in range(5)]
        rows.append(record(suite="validation", case="flume", metric="rms_eta_t1",
                           tolerance=None))
        rows.append(record(suite="validation", case="no_runs"))
        return pd.DataFrame(rows)

    def test_measured_profiles_from_records(self):
        profiles = flow_section.measured_profiles(self.records(), "validation", "flume")
        self.assertEqual(list(profiles), [1.0])
        np.testing.assert_allclose(profiles[1.0][0], [0.0, 0.1, 0.2, 0.3, 0.4])

    def test_one_picture_per_run_file_at_the_measured_times(self):
        os.makedirs(os.path.join(self.dir, "flume"))
        write_synthetic(os.path.join(self.dir, "flume", "a.h5"), markers=False)
        with open(os.path.join(self.dir, "flume", "b.h5"), "w") as f:
            f.write("broken")
        s = flow_section.section(self.records(), self.dir)
        images = [p for p in s.parts if hasattr(p, "png")]
        self.assertEqual(len(images), 1)
        self.assertIn("measured surface", images[0].caption)
        self.assertIn("pressure", images[0].caption)
        notes = [p.text for p in s.parts if hasattr(p, "text") and "Not drawn" in p.text]
        self.assertEqual(len(notes), 1)
        self.assertIn("b.h5: not an HDF5 file", notes[0])

    def test_no_section_without_run_files(self):
        self.assertIsNone(flow_section.section(self.records(), self.dir))
        self.assertIsNone(flow_section.section(self.records(), os.path.join(self.dir, "no")))


if __name__ == "__main__":
    unittest.main()
