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
