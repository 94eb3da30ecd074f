"""Renders the dashboard in headless Chromium (Debian's `chromium`) and checks
its inline script drew every chart without a JavaScript error. Exits 77
(ctest SKIP_RETURN_CODE) when /usr/bin/chromium is not installed: Chromium is
optional, not a dependency of sphv.

The page marks <p id="render-status"> with data-state="ok" and the number of
charts drawn when its script finished, or data-state="error" from a window
error handler. A deliberately broken page must fail this check, which shows
the check can fail.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, ".."))
import synthetic  # noqa: E402
from sphv_reports import benchmark_runs, dashboard_html  # noqa: E402

# SPHV_CHROMIUM overrides the path (to exercise the skip, point it at nothing).
CHROMIUM = os.environ.get("SPHV_CHROMIUM", "/usr/bin/chromium")
SKIP_RETURN_CODE = 77
# Generous for a cold start of Chromium on a loaded 2-core machine.
CHROMIUM_TIMEOUT_S = 120
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync")
# Chromium's own stderr chatter (D-Bus absent in containers, etc.) is not the page's.
JS_ERROR = re.compile(r"Uncaught|SyntaxError|TypeError|ReferenceError|CONSOLE\(\d+\)\].*error",
                      re.IGNORECASE)


def render(page_path, profile_dir):
    """(dumped DOM, stderr) of Chromium loading the page with a fresh profile."""
    proc = subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile_dir}", "--enable-logging=stderr",
                           "--v=0", "--dump-dom", "file://" + os.path.abspath(page_path)],
                          capture_output=True, text=True, timeout=CHROMIUM_TIMEOUT_S)
    return proc.stdout, proc.stderr


def status_of(dom):
    m = re.search(r'<p id="render-status"([^>]*)>([^<]*)</p>', dom)
    if not m:
        return None, None, ""
    attrs = dict(re.findall(r'data-([a-z]+)="([^"]*)"', m.group(1)))
    return attrs.get("state"), attrs.get("charts"), m.group(2)


class DashboardInChromium(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sphv-dashboard-chromium-")
        bench = os.path.join(cls.tmp, "bench")
        synthetic.write_benchmarks(bench)
        cls.page = dashboard_html.render(benchmark_runs.load_runs(bench), "test")
        cls.n_charts = len(re.findall(r'<div class="chart" data-chart=', cls.page.split("<script", 1)[0]))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def load(self, page, name):
        path = os.path.join(self.tmp, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(page)
        profile = tempfile.mkdtemp(prefix="profile-", dir=self.tmp)   # a new, empty profile each time
        return render(path, profile)

    def test_every_chart_is_drawn_without_errors(self):
        dom, stderr = self.load(self.page, "dashboard.html")
        state, charts, text = status_of(dom)
        self.assertEqual(state, "ok", f"status {text!r}; stderr:\n{stderr[-3000:]}")
        self.assertGreater(self.n_charts, 0)
        self.assertEqual(charts, str(self.n_charts))
        self.assertEqual(dom.count("<svg"), self.n_charts)
        self.assertEqual([l for l in stderr.splitlines() if JS_ERROR.search(l)], [])

    def test_a_broken_script_is_detected(self):
        broken = self.page.replace('"charts": {', '"charts": {"oops": 1, ', 1).replace(
            'data-chart="time-', 'data-chart="oops" data-was="time-', 1)
        dom, stderr = self.load(broken, "broken.html")
        state, _, text = status_of(dom)
        self.assertEqual(state, "error", text)
        self.assertTrue(any(JS_ERROR.search(l) for l in stderr.splitlines()), stderr[-3000:])


if __name__ == "__main__":
    if not os.access(CHROMIUM, os.X_OK):
        print(f"SKIPPED: {CHROMIUM} is not installed (apt-get install chromium to run this test)")
        sys.exit(SKIP_RETURN_CODE)
    unittest.main()
