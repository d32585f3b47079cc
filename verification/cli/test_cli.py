"""The seepsph command line: exit codes (0 ok, 2 bad input, 3 diverged), one-line error messages
naming file, key and value, and no output folder left behind by bad input.

Run: /usr/bin/python3 test_cli.py SEEPSPH_BINARY SCENES_DIR
"""
import os
import subprocess
import sys
import tempfile
import unittest

SEEPSPH = None
SCENES = None

GOOD = """
[scene]
name = "cli_tank"
dimension = 2
[domain]
lo = [0.0, 0.0]
hi = [0.2, 0.2]
[discretisation]
dx = 0.02
[[fluid]]
shape = "box"
lo = [0.0, 0.0]
hi = [0.2, 0.1]
[walls]
faces = ["x-", "x+", "y-"]
[time]
t_end = 0.02
[[probes]]
name = "p"
position = [0.1, 0.05]
"""


FLUME = """
[scene]
name = "cli_flume"
dimension = 2
[domain]
lo = [0.0, 0.0]
hi = [1.0, 0.4]
[discretisation]
dx = 0.02
[[fluid]]
lo = [0.0, 0.0]
hi = [1.0, 0.2]
[[porous]]
shape = "polygon"
vertices = [[0.3, 0.0], [0.7, 0.0], [0.6, 0.1], [0.4, 0.1]]
porosity = 0.45
d50 = 0.01
[[solids]]
lo = [0.44, 0.1]
hi = [0.56, 0.3]
[walls]
faces = ["x-", "x+", "y-"]
[time]
t_end = 0.05
[output]
head_datum = 0.2
[[level_zones]]
name = "sea"
lo = [0.0, 0.0]
hi = [0.2, 0.4]
level = 0.24
[[level_gauges]]
name = "mid"
x = 0.25
[markers]
spacing = 0.02
specific_gravity = 2.03
interval = 0.02
[[gauges]]
name = "G1"
position = [0.5, 0.05]
"""


def run(*args):
    return subprocess.run([SEEPSPH, *args], capture_output=True, text=True, timeout=120)


class Cli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def scene(self, text, name="scene.toml"):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def assert_bad_input(self, args, *fragments):
        out = os.path.join(self.dir, "out")
        r = run(*args, "-o", out) if args[0] == "run" else run(*args)
        self.assertEqual(r.returncode, 2, r.stderr)
        lines = r.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, r.stderr)
        for frag in fragments:
            self.assertIn(frag, lines[0])
        self.assertFalse(os.path.exists(out), "bad input left an output folder")

    def test_good_scene_runs_and_writes_run_file(self):
        path = self.scene(GOOD)
        out = os.path.join(self.dir, "out")
        r = run("run", path, "-o", out, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "cli_tank.h5")))
        self.assertTrue(os.path.exists(os.path.join(out, "cli_tank.xdmf")))
        self.assertFalse(os.path.exists(os.path.join(out, "cli_tank.h5.partial")))
        self.assertIn("ok after", r.stdout)

    def test_flume_run_file_has_levels_markers_and_their_xdmf(self):
        import xml.etree.ElementTree as ET

        import h5py
        path = self.scene(FLUME)
        out = os.path.join(self.dir, "out")
        r = run("run", path, "-o", out, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        h5 = os.path.join(out, "cli_flume.h5")
        with h5py.File(h5, "r") as f:
            names = [n.decode() for n in f["/levels/names"][()]]
            self.assertEqual(names, ["mid", "zone:sea"])
            nt = f["/probes/time"].shape[0]
            self.assertEqual(f["/levels/level"].shape, (2, nt))
            self.assertEqual(f["/levels/fluid_particles"].shape, (nt,))
            m = f["/markers"]
            self.assertEqual(m.attrs["interpolation"], "shepard")
            nm = m["position"].shape[0]
            times = m["time"][()]
            self.assertGreater(len(times), 1)
            self.assertGreater(times[0], 0.0)  # no sample before the first pressure solve
            self.assertEqual(m["names"][0].decode(), "G1")
            for interp in ("eq14", "shepard"):
                g = m[interp]
                self.assertEqual(g["head"].shape, (len(times), nm))
                self.assertEqual(g["gradient"].shape, (len(times), nm, 2))
                self.assertEqual(g["onset"].shape, (nm,))
            # Every heavy-data reference of the XDMF exists with its declared dimensions; each
            # hyperslab selects one time's row, inside the array.
            root = ET.parse(os.path.join(out, "cli_flume.xdmf")).getroot()
            grids = root.findall("./Domain/Grid")
            self.assertEqual([g.get("Name") for g in grids], ["particles", "markers"])
            self.assertEqual(len(grids[1].findall("./Grid")), len(times))
            for item in root.iter("DataItem"):
                if item.get("Format") == "HDF":
                    dataset = item.text.strip().partition(":")[2]
                    dims = tuple(int(x) for x in item.get("Dimensions").split())
                    self.assertEqual(dims, f[dataset].shape, dataset)
                if item.get("ItemType") == "HyperSlab":
                    sel = [int(x) for x in item.find("./DataItem[@Format='XML']").text.split()]
                    start, stride, count = sel[0:2], sel[2:4], sel[4:6]
                    self.assertEqual(count, [1, nm])
                    self.assertTrue(0 <= start[0] < len(times))
                    self.assertEqual(stride, [1, 1])

    def test_check_accepts_shipped_scenes(self):
        for name in sorted(os.listdir(SCENES)):
            if name.endswith(".toml"):
                r = run("check", os.path.join(SCENES, name))
                self.assertEqual(r.returncode, 0, name + ": " + r.stderr)

    def test_negative_dx(self):
        path = self.scene(GOOD.replace("dx = 0.02", "dx = -0.02"))
        self.assert_bad_input(["run", path], path, "discretisation.dx", "-0.02")

    def test_unknown_key(self):
        path = self.scene(GOOD.replace("[time]", "[time]\nt_ned = 1.0"))
        self.assert_bad_input(["run", path], path, "time.t_ned", "unknown key")

    def test_syntax_error(self):
        path = self.scene(GOOD.replace("dx = 0.02", "dx = = 0.02"))
        self.assert_bad_input(["run", path], path, "syntax error")

    def test_missing_file(self):
        path = os.path.join(self.dir, "nope.toml")
        self.assert_bad_input(["run", path], path)

    def test_bad_override(self):
        path = self.scene(GOOD)
        self.assert_bad_input(["run", path, "--set", "solver.alpha=2"], "solver.alpha", "2")

    def test_unstable_fixed_dt(self):
        path = self.scene(GOOD.replace("t_end = 0.02", "t_end = 0.02\ndt = 0.5"))
        self.assert_bad_input(["run", path], "time.dt", "0.5")

    def test_check_reports_bad_scene(self):
        path = self.scene(GOOD.replace("dimension = 2", "dimension = 4"))
        self.assert_bad_input(["check", path], "scene.dimension", "4")

    def test_bad_arguments_are_bad_input(self):
        r = run("run")
        self.assertEqual(r.returncode, 2)

    def test_diverged_run_exits_3_with_reason(self):
        path = self.scene(GOOD.replace("[time]", "[ppe]\nbackend = \"cg_jacobi\"\nmax_iterations = 1\n[time]"))
        out = os.path.join(self.dir, "out")
        r = run("run", path, "-o", out, "-q")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("diverged", r.stderr)
        self.assertIn("missed its tolerance", r.stderr)

    def test_version_and_help(self):
        r = run("--version")
        self.assertEqual(r.returncode, 0)
        self.assertIn("seepsph", r.stdout)
        r = run("--help")
        self.assertEqual(r.returncode, 0)
        self.assertIn("3 run diverged", r.stdout)


if __name__ == "__main__":
    SEEPSPH, SCENES = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0], "-v"])
