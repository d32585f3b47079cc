"""Optional: the report in headless Chromium (skipped without it): the synthetic report's
screenshot shows the red verdict banner at the top, and the page opens in under 2 s (load
event and a full layout, measured by the page itself). REPORT_INDEX=path/to/index.html times
that page too (e.g. ci/report's, from real records).

Install with `apt-get install chromium` (not part of ci/install-deps)."""
import contextlib
import io
import os
import re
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
LOAD_LIMIT_MS = 2000
# Set by the page when it has loaded and been laid out (offsetHeight forces the layout):
# the milliseconds since the navigation started.
PROBE = ('<script>window.addEventListener("load",function(){void document.body.offsetHeight;'
         'document.body.setAttribute("data-load-ms",String(Math.round(performance.now())));'
         "});</script>")


def chromium(tmp, *args):
    return subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", f"--user-data-dir={os.path.join(tmp, 'profile')}", *args],
        capture_output=True, text=True, timeout=120, check=False)


def load_ms(index, tmp):
    """How long chromium takes to load and lay out the page: a copy with PROBE, in tmp (the
    page is self-contained, so the copy opens the same)."""
    with open(index, encoding="utf-8") as f:
        page = f.read()
    probe = os.path.join(tmp, "load_probe.html")
    with open(probe, "w", encoding="utf-8") as f:
        f.write(page.replace("</body>", PROBE + "</body>", 1))
    out = chromium(tmp, "--dump-dom", "file://" + probe)
    found = re.search(r'data-load-ms="(\d+)"', out.stdout)
    if not found:
        raise AssertionError(f"chromium did not report a load time: {out.stderr[-500:]}")
    return int(found.group(1))


def build_synthetic(tmp):
    path = os.path.join(tmp, "metrics.jsonl")
    synthetic.write(path)
    with contextlib.redirect_stdout(io.StringIO()) as out:
        report.main([path, "--out", tmp])
    return out.getvalue().strip()


@unittest.skipUnless(CHROMIUM, "chromium not installed")
class Browser(unittest.TestCase):
    def test_screenshot_shows_red_banner_at_top_and_the_page_opens_in_under_2_s(self):
        with tempfile.TemporaryDirectory() as tmp:
            index = build_synthetic(tmp)
            shot = os.path.join(tmp, "shot.png")
            chromium(tmp, "--hide-scrollbars", f"--screenshot={shot}",
                     "--window-size=1400,900", "file://" + index)
            self.assertTrue(os.path.isfile(shot), "chromium wrote no screenshot")
            import matplotlib.image as mpimg
            img = mpimg.imread(shot)
            self.assertEqual(img.shape[1], 1400)
            # The failed banner (light red) fills the middle of the page under the header.
            band = img[150:260, 300:1100, :3]
            red = ((band[..., 0] > 0.95) & (band[..., 1] < 0.95) & (band[..., 2] < 0.95))
            self.assertGreater(red.mean(), 0.3, "no red verdict banner near the top")
            self.assertLess(load_ms(index, tmp), LOAD_LIMIT_MS)

    @unittest.skipUnless(os.environ.get("REPORT_INDEX"), "REPORT_INDEX not set")
    def test_the_given_report_opens_in_under_2_s(self):
        with tempfile.TemporaryDirectory() as tmp:
            ms = load_ms(os.environ["REPORT_INDEX"], tmp)
            self.assertLess(ms, LOAD_LIMIT_MS, f"{os.environ['REPORT_INDEX']}: {ms} ms")


if __name__ == "__main__":
    unittest.main()
