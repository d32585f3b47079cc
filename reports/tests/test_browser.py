"""Optional: the synthetic report renders in headless Chromium (skipped without it).

Install with `apt-get install chromium` (not part of ci/install-deps)."""
import contextlib
import io
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

TESTS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(TESTS))
sys.path.insert(0, TESTS)
import report  # noqa: E402
import synthetic  # noqa: E402

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@unittest.skipUnless(CHROMIUM, "chromium not installed")
class Browser(unittest.TestCase):
    def test_screenshot_shows_red_banner_at_top(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "metrics.jsonl")
            synthetic.write(path)
            with contextlib.redirect_stdout(io.StringIO()) as out:
                report.main([path, "--out", tmp])
            index = out.getvalue().strip()
            shot = os.path.join(tmp, "shot.png")
            profile = os.path.join(tmp, "profile")
            subprocess.run(
                [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", f"--user-data-dir={profile}",
                 "--hide-scrollbars", f"--screenshot={shot}", "--window-size=1400,900",
                 "file://" + index],
                capture_output=True, timeout=120, check=False)
            self.assertTrue(os.path.isfile(shot), "chromium wrote no screenshot")
            import matplotlib.image as mpimg
            img = mpimg.imread(shot)
            self.assertEqual(img.shape[1], 1400)
            # The failed banner (light red) fills the middle of the page under the header.
            band = img[150:260, 300:1100, :3]
            red = ((band[..., 0] > 0.95) & (band[..., 1] < 0.95) & (band[..., 2] < 0.95))
            self.assertGreater(red.mean(), 0.3, "no red verdict banner near the top")


if __name__ == "__main__":
    unittest.main()
