"""The seepsph command line: exit codes (0 ok, 2 bad input, 3 diverged), one-line error messages
naming file, key and value, and no output folder left behind by bad input.

Run: /usr/bin/python3 test_cli.py SEEPSPH_BINARY SCENES_DIR
"""
import hashlib
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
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


POROUS = """
[[porous]]
lo = [0.0, 0.0]
hi = [0.1, 0.06]
porosity = 0.4
d50 = 0.01
"""

# (class, scene text (None: GOOD), extra arguments, fragments of the one-line message). FILE
# stands for the scene's path: every message starts with the file it is about.
BAD_INPUT = [
    ("syntax_error", GOOD.replace("dx = 0.02", "dx = = 0.02"), [],
     ["FILE:9:6: syntax error"]),
    ("wrong_type", GOOD.replace("dx = 0.02", 'dx = "0.02"'), [],
     ["FILE: discretisation.dx = \"0.02\"", "must be a number"]),
    ("unknown_key", GOOD.replace("[time]", "[time]\nt_ned = 1.0"), [],
     ["FILE: time.t_ned = 1.0: unknown key (allowed in [time]: t_end,"]),
    ("porosity_above_one", GOOD + POROUS.replace("porosity = 0.4", "porosity = 1.5"), [],
     ["FILE: porous[0].porosity = 1.5: must be in (0, 1]"]),
    ("porosity_not_positive", GOOD + POROUS.replace("porosity = 0.4", "porosity = 0"), [],
     ["FILE: porous[0].porosity = 0: must be in (0, 1]"]),
    ("d50_not_positive", GOOD + POROUS.replace("d50 = 0.01", "d50 = -0.01"), [],
     ["FILE: porous[0].d50 = -0.01: must be > 0"]),
    ("dx_not_positive", GOOD.replace("dx = 0.02", "dx = -0.02"), [],
     ["FILE: discretisation.dx = -0.02: must be > 0"]),
    ("dx_zero", GOOD.replace("dx = 0.02", "dx = 0"), [],
     ["FILE: discretisation.dx = 0: must be > 0"]),
    ("overlapping_regions", GOOD + POROUS + POROUS.replace("lo = [0.0, 0.0]", "lo = [0.05, 0.0]"),
     [], ["FILE: porous[1]", "overlaps porous[0]"]),
    ("empty_region", GOOD.replace("hi = [0.2, 0.1]", "hi = [0.2, 0.005]"), [],
     ["FILE: fluid[0]", "no lattice point"]),
    ("probe_outside_domain", GOOD.replace("position = [0.1, 0.05]", "position = [0.3, 0.05]"), [],
     ["FILE: probes[0].position = [0.3, 0.05]: must lie inside the domain"]),
    ("unstable_fixed_dt", GOOD.replace("t_end = 0.02", "t_end = 0.02\ndt = 0.5"), [],
     ["FILE: time.dt = 0.5: unstable dt: above the force limit"]),
    ("dimension", GOOD.replace("dimension = 2", "dimension = 4"), [],
     ["FILE: scene.dimension = 4: must be 2 or 3"]),
    ("bad_override", None, ["--set", "solver.alpha=2"],
     ["FILE: --set solver.alpha = 2: must be in [0, 1]"]),
    ("too_many_particles_scene", GOOD + "[output]\nmax_particles = 50\n", [],
     ["FILE: output.max_particles = 50: scene needs about 194 particles (fluid 50, walls 144)"]),
    ("too_many_particles_cli", None, ["--max-particles", "150"],
     ["FILE: --max-particles = 150: scene needs about 194 particles (fluid 50, walls 144)"]),
    ("missing_file", None, [], ["FILE: cannot read scene file (No such file or directory)"]),
    ("missing_checkpoint", None, [],
     ["FILE: cannot read checkpoint (No such file or directory)"]),
]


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

    def test_bad_input_table(self):
        """One row per class of bad input: exit 2, one line naming the file, the key path, the
        value and what is allowed, and no output folder."""
        good = self.scene(GOOD, "good.toml")
        missing = os.path.join(self.dir, "nope.toml")
        for name, text, extra, fragments in BAD_INPUT:
            with self.subTest(name):
                path = self.scene(text, name + ".toml") if text is not None else good
                if name in ("missing_file", "missing_checkpoint"):
                    path = missing
                if name == "missing_checkpoint":
                    args = ["run", "--restart", missing]
                else:
                    args = ["run", path, *extra]
                self.assert_bad_input(args, *[f.replace("FILE", path) for f in fragments])
                if args[0] == "run" and name != "missing_checkpoint":
                    self.assert_bad_input(["check", path, *extra],
                                          *[f.replace("FILE", path) for f in fragments])

    def start(self, *args):
        return subprocess.Popen([SEEPSPH, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)

    def wait_for(self, condition, what, timeout=60):
        deadline = time.monotonic() + timeout
        while not condition():
            self.assertLess(time.monotonic(), deadline, "timed out waiting for " + what)
            time.sleep(0.02)

    def test_sigint_writes_a_checkpoint_and_the_restart_matches_the_continuous_run(self):
        import h5py
        import numpy as np
        path = self.scene(GOOD.replace("t_end = 0.02", "t_end = 20.0"))
        a = os.path.join(self.dir, "a")
        proc = self.start("run", path, "-o", a, "-q")
        self.wait_for(lambda: os.path.exists(os.path.join(a, "cli_tank.h5.partial")), "the run")
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        self.assertEqual(proc.returncode, 130, err)
        self.assertEqual(len(err.strip().splitlines()), 1, err)
        self.assertIn("interrupted at step", err)
        checkpoint = os.path.join(a, "cli_tank.checkpoint.h5")
        self.assertIn("--restart " + checkpoint, err)
        with h5py.File(os.path.join(a, "cli_tank.h5"), "r") as f:
            self.assertEqual(f["/metadata"].attrs["status"], "interrupted")
        with h5py.File(checkpoint, "r") as f:
            t_stop, step = f.attrs["time"], f.attrs["step"]
        self.assertGreater(step, 0)
        self.assertLess(t_stop, 20.0)

        # Continue past the stop to an output time beyond it, and run the same scene there in
        # one go: the steps up to the stop are those of the 20 s run (they land on the same
        # output times), so both must end in the same state, bit for bit.
        t_end = repr(round((math.floor(t_stop / 0.1) + 2) * 0.1, 12))
        b, c = os.path.join(self.dir, "b"), os.path.join(self.dir, "c")
        r = run("run", "--restart", checkpoint, "-o", b, "-q", "--set", "time.t_end=" + t_end)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run("run", path, "-o", c, "-q", "--set", "time.t_end=" + t_end)
        self.assertEqual(r.returncode, 0, r.stderr)
        with h5py.File(os.path.join(b, "cli_tank.h5"), "r") as fb, \
                h5py.File(os.path.join(c, "cli_tank.h5"), "r") as fc:
            self.assertEqual(fb["/metadata"].attrs["restarted_from"].split(",")[0],
                             "step %d" % step)
            last_b = fb["/snapshots"][sorted(fb["/snapshots"])[-1]]
            last_c = fc["/snapshots"][sorted(fc["/snapshots"])[-1]]
            self.assertEqual(last_b.attrs["step"], last_c.attrs["step"])
            self.assertEqual(last_b.attrs["time"], last_c.attrs["time"])
            for field in ("position", "velocity", "pressure"):
                self.assertTrue(np.array_equal(last_b[field][()], last_c[field][()]), field)
            # The probe series continues the checkpointed one: the same samples throughout.
            self.assertTrue(np.array_equal(fb["/probes/pressure"][()], fc["/probes/pressure"][()]))

    def test_sigkill_during_output_keeps_the_previous_complete_file(self):
        import h5py
        # A snapshot every step of a finer tank: the run spends its time writing.
        path = self.scene(GOOD.replace("dx = 0.02", "dx = 0.005").replace("t_end = 0.02", "t_end = 5.0")
                          + "[output]\ninterval = 1e-5\n")
        out = os.path.join(self.dir, "out")
        r = run("run", path, "-o", out, "-q", "--set", "time.t_end=0.003")
        self.assertEqual(r.returncode, 0, r.stderr)
        h5, xdmf = os.path.join(out, "cli_tank.h5"), os.path.join(out, "cli_tank.xdmf")
        partial = h5 + ".partial"
        checkpoint = os.path.join(out, "cli_tank.checkpoint.h5")

        def digest(p):
            with open(p, "rb") as f:
                return hashlib.sha256(f.read()).hexdigest()
        before = digest(h5), digest(xdmf)
        with h5py.File(h5, "r") as f:
            snapshots = f["/snapshots"].attrs["count"]
        for delay in (0.0, 0.3, 0.7):
            with self.subTest(delay=delay):
                proc = self.start("run", path, "-o", out, "-q", "--checkpoint-every", "2")
                self.wait_for(lambda: os.path.exists(partial) and os.path.getsize(partial) > 200_000,
                              "snapshots being written")
                time.sleep(delay)
                proc.kill()
                proc.communicate()
                self.assertEqual(proc.returncode, -signal.SIGKILL)
                # The complete file of the earlier run is untouched and reads whole.
                self.assertEqual((digest(h5), digest(xdmf)), before)
                with h5py.File(h5, "r") as f:
                    self.assertEqual(f["/metadata"].attrs["status"], "ok")
                    self.assertEqual(f["/snapshots"].attrs["count"], snapshots)
                # Nothing else looks complete: the partial file has no metadata, and the only
                # other file is a checkpoint that a run continues from.
                if os.path.exists(partial):
                    try:
                        with h5py.File(partial, "r") as f:
                            self.assertNotIn("metadata", f)
                    except OSError:
                        pass  # cut off mid-write: not even readable, and named .partial
                left = set(os.listdir(out)) - {"cli_tank.h5", "cli_tank.xdmf", "cli_tank.h5.partial",
                                               "cli_tank.checkpoint.h5", "cli_tank.checkpoint.h5.partial"}
                self.assertEqual(left, set())
                if os.path.exists(checkpoint):
                    with h5py.File(checkpoint, "r") as f:
                        t = f.attrs["time"]
                    r = run("run", "--restart", checkpoint, "-o", os.path.join(self.dir, "again"),
                            "-q", "--set", "time.t_end=%r" % (float(t) + 2e-4))
                    self.assertEqual(r.returncode, 0, r.stderr)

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

    def test_version_names_the_commit_that_was_built(self):
        """The commit is read at every build, not when CMake configured the tree: after a commit
        and a rebuild, --version (and so every record and run file) names the new HEAD."""
        try:
            head = subprocess.run(["git", "-C", SCENES, "rev-parse", "--short=12", "HEAD"],
                                  capture_output=True, text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            self.skipTest("the source tree is not a git checkout")
        r = run("--version")
        self.assertEqual(r.returncode, 0)
        self.assertRegex(r.stdout, r"\(" + head + r"(-dirty)?\)",
                         "a stale build: rebuild after committing")


if __name__ == "__main__":
    SEEPSPH, SCENES = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0], "-v"])
