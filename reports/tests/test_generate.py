"""generate.py end to end, on a synthetic results.json (rows of known power laws
and planted verdict sections) and synthetic benchmark runs: the report prints
the harness's verdicts, orders and rankings exactly as results.json states them
(the planted orders differ from the rows' powers, so a refit would show), the
dashboard's exponents are the powers the runs were built from, and bad inputs
-- a results.json without the verdict sections among them -- exit with status 2,
a message naming the problem, and leave old outputs alone.
"""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import synthetic  # noqa: E402

GENERATOR = os.path.join(HERE, "..", "generate.py")
PYTHON = "/usr/bin/python3"   # Debian's, with numpy and matplotlib


def run_generator(*args):
    return subprocess.run([PYTHON, GENERATOR, *args], capture_output=True, text=True, timeout=300)


def series_rows(out_dir):
    """reports/series-orders.csv (every series with its orders) as dicts."""
    with open(os.path.join(out_dir, "series-orders.csv"), newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


class GenerateFromSynthetic(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sphv-reports-test-")
        cls.results = os.path.join(cls.tmp, "results")
        cls.bench = os.path.join(cls.tmp, "bench")
        cls.out = os.path.join(cls.tmp, "out")
        cls.rows = synthetic.rows()
        synthetic.write_results(cls.results, cls.rows)
        synthetic.write_velocity_field(os.path.join(cls.results, "thesis-case-velocity.csv"))
        synthetic.write_benchmarks(cls.bench)
        cls.proc = run_generator("--results", cls.results, "--benchmarks", cls.bench, "--out", cls.out)
        with open(os.path.join(cls.out, "convergence.md"), encoding="utf-8") as f:
            cls.md = f.read()
        with open(os.path.join(cls.out, "dashboard.html"), encoding="utf-8") as f:
            cls.html = f.read()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def page(self, name):
        with open(os.path.join(self.out, "appendix", name + ".md"), encoding="utf-8") as f:
            return f.read()

    def test_reports_where_it_wrote(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertIn(os.path.join(self.out, "convergence.md"), self.proc.stdout)
        self.assertIn(os.path.join(self.out, "dashboard.html"), self.proc.stdout)
        leftovers = [n for d in ("", "figures", "appendix") for n in os.listdir(os.path.join(self.out, d))
                     if n.endswith(".tmp")]
        self.assertEqual(leftovers, [])

    def test_summary_opens_with_figures_and_links_every_appendix_page(self):
        body = self.md.split("\n## ", 1)[0]
        first_figure = body.index("![gradient: error against dx](figures/conv-gradient-dx.png)")
        self.assertLess(first_figure, body.index("**Theory checks"))
        self.assertIn("![laplacian: error against dx](figures/conv-laplacian-dx.png)", body)
        self.assertLess(len(self.md.splitlines()), 60)   # one screen, the rest in the appendix
        for name in ("claims", "checks", "operator-gradient", "operator-laplacian", "projection",
                     "velocity-field", "guide"):
            self.assertIn(f"(appendix/{name}.md)", self.md)
            self.assertTrue(os.path.isfile(os.path.join(self.out, "appendix", name + ".md")), name)
        figures = re.findall(r"!\[[^]]*\]\(\.\./(figures/[^)]+\.png)\)", self.page("operator-gradient"))
        self.assertIn("figures/conv-gradient-h.png", figures)
        figures += re.findall(r"!\[[^]]*\]\(\.\./(figures/[^)]+\.png)\)", self.page("velocity-field"))
        self.assertIn("figures/velocity-thesis-case.png", figures)
        for fig in figures:
            with open(os.path.join(self.out, fig), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", fig)

    def test_provenance_names_the_ranks_of_a_run_on_several(self):
        self.assertIn("Results made by sphv commit synthetic.", self.md)   # one process: no ranks
        results = os.path.join(self.tmp, "results-ranks")
        synthetic.write_results(results, self.rows)
        path = os.path.join(results, "results.json")
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        doc["run"] = {"ranks": 3, "seconds": 1.0}
        with open(path, "w", encoding="utf-8") as f:
            json.dump(doc, f)
        out = os.path.join(self.tmp, "out-ranks")
        proc = run_generator("--results", results, "--benchmarks", self.bench, "--out", out)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        with open(os.path.join(out, "convergence.md"), encoding="utf-8") as f:
            self.assertIn("Results made by sphv commit synthetic, on 3 MPI ranks.", f.read())

    def test_checks_are_rendered_as_results_json_counts_them(self):
        self.assertIn("**Theory checks: all 2 pass** — 22 cases passed, 2 not applicable", self.md)
        self.assertIn("3 excluded", self.md)
        checks = self.page("checks")
        self.assertIn("| `dgaf-exact-on-constants` | 17 | 0 | 2 | 3 | Lin 2005 |", checks)
        self.assertIn("- 3 cases excluded: kernel gaussian does not vanish at r = h", checks)
        self.assertIn("## Failures\n\nNone.", checks)

    def test_claims_and_findings_are_rendered_as_results_json_states_them(self):
        self.assertIn(synthetic.CONDITIONS, self.md)
        self.assertIn("| DGAF is exact for f = C | ✅ holds | holds in 41 of 41 | holds in 7 of 7 | — |", self.md)
        self.assertIn("| SGAF > BGAF > DGAF | ⚠️ kernel-dependent: holds for poly6; not for wendland-c2 | "
                      "holds in 30 of 34, 4 violated | holds in 3 of 22, 19 ties (11 both exact) | "
                      "holds in 5 of 7, 2 violated |", self.md)
        self.assertIn("**Lattice symmetry, not a failure** (`sgaf-worse-than-bgaf-worse-than-dgaf`): "
                      "19 of 22 comparisons are ties (planted).", self.md)
        self.assertIn("**Counter-examples** (`sgaf-worse-than-bgaf-worse-than-dgaf`, other)", self.md)
        claims = self.page("claims")
        self.assertIn("| wendland-c2 | holds in 14 of 18, 4 violated |", claims)
        self.assertIn("quintic, lattice with band, fixed-ratio-4, h/dx 4, field quadratic, levels 0, 1: "
                      "2 comparisons; worst: `gradient/symmetric/quintic/quadratic` level 1 interior l2: "
                      "1.0 vs 2.0 vs 3.0 (×2.35)", claims)

    def test_every_series_order_is_the_harnesss_not_a_refit(self):
        rows = series_rows(self.out)
        self.assertIn("(series-orders.csv)", self.md)
        # 4 gradient formulas x 5 fields + 3 Laplacians x 2 fields, x 2 kernels x 2 layouts x 3 paths x 4
        self.assertEqual(len(rows), (4 * 5 + 3 * 2) * 2 * 2 * 3 * 4)
        fits = {(f["case"], f["region"], f["norm"]): f for f in synthetic.fits(self.rows)}
        for r in rows:
            f = fits[(r["case"], r["region"], r["norm"])]
            self.assertEqual(r["fit_status"], f["status"], r)
            if f["status"] == "exact":
                self.assertEqual(r["order_dx"], "", r)
                continue
            self.assertEqual(r["order_dx"], f"{f['order_dx']:.4f}", r)
            # the rows say the synthetic power; the report says what the harness fitted
            p = synthetic.expected_order(r["operator"], r["formula"], r["path"], r["layout"],
                                         float(r["jitter"]), r["kernel"])
            self.assertAlmostEqual(float(r["order_dx"]) - p, synthetic.PLANTED_OFFSET, places=4)
            self.assertEqual(r["order_h"], "" if f["order_h"] is None else f"{f['order_h']:.4f}", r)

    def test_order_table_cell_is_the_median_of_the_harnesss_orders(self):
        # basic gradient, fixed-ratio, interior l2: the fields on which no series is exact.
        fields = [f for f in synthetic.GRADIENT_FIELDS if not f.startswith("constant")]
        page = self.page("operator-gradient")
        self.assertIn(f"no series is exact ({', '.join(sorted(fields))})", page)
        powers = sorted(synthetic.expected_order("gradient", "basic", "fixed-ratio", layout, jitter, kernel)
                        + synthetic.PLANTED_OFFSET
                        for _ in fields for kernel in synthetic.KERNEL_OFFSET
                        for (layout, jitter) in synthetic.LAYOUT_OFFSET)
        n = len(powers)
        median = 0.5 * (powers[n // 2 - 1] + powers[n // 2])
        section = page.split("By refinement path:", 1)[1].split("By refinement path, against h", 1)[0]
        header = next(l for l in section.splitlines() if l.startswith("| formula |"))
        columns = [c.strip() for c in header.strip("|").split("|")]
        basic = next(l for l in section.splitlines() if l.startswith("| basic |"))
        cell = [c.strip() for c in basic.strip("|").split("|")][columns.index("path = fixed-ratio")]
        self.assertEqual(cell, f"{median:.2f} [{powers[0]:.2f}, {powers[-1]:.2f}] ({n})")

    def test_guide_is_the_harnesss_ranking(self):
        guide = self.page("guide")
        self.assertIn("- **gradient, exact** (every level at roundoff): `difference` on constant C=1, "
                      "trig (1 of 12 series).", guide)
        self.assertIn("- **gradient, lattice**, fields linear, trig (finest level, interior l2): formula "
                      "`corrected` has the smallest error in 9 of 9 comparable cases (geometric-mean error "
                      "relative to the best formula: `basic` 87.6×). With `corrected`, kernel: `poly6` has the "
                      "smallest error in 5 of 9 comparable cases (geometric-mean error relative to the best "
                      "kernel: `wendland-c2` 1.26×). Median observed order against dx: basic 1.01, "
                      "corrected 2.51.", guide)
        self.assertIn("  - gradient `symmetric` on jittered, fixed-h: 3 of 4 series, median order 0.11", guide)

    def test_dashboard_exponents_are_the_synthetic_powers(self):
        for name, (_, k) in synthetic.BENCH_LAWS.items():
            stage, variant = name.split("/")
            self.assertRegex(self.html, rf"<td>{stage}</td><td>{re.escape(variant)}</td><td>{k:.2f}</td>")

    def test_dashboard_peer_ratio_and_bandwidth(self):
        n = max(synthetic.BENCH_SIZES)
        # latest run: cell list slowed down by REGRESSION_FACTOR
        ratio = synthetic.bench_time_ns("NeighborSearch/nanoflann", n) / (
            synthetic.bench_time_ns("NeighborSearch/cell-list", n) * synthetic.REGRESSION_FACTOR)
        self.assertIn(f"<td>NeighborSearch</td><td>cell-list</td><td>nanoflann</td><td>{n:,}</td>"
                      f"<td>{ratio:.3g}×</td>", self.html)
        fraction = synthetic.OPERATOR_GBPS / synthetic.STREAM_GBPS
        n_gradient = len(synthetic.BENCH_SIZES)
        self.assertEqual(len(re.findall(rf"<td>{synthetic.STREAM_GBPS:.3g}</td><td><span class=\"bar\"[^>]*></span> "
                                        rf"{fraction:.0%}</td>", self.html)), n_gradient)

    def test_dashboard_history_flags_the_regression_only(self):
        flagged = re.findall(r'<tr class="bad"><td>([^<]+)</td>', self.html)
        self.assertEqual(sorted(flagged), sorted(f"{synthetic.REGRESSED}/{n}" for n in synthetic.BENCH_SIZES))
        self.assertIn("<p>2 Google Benchmark JSON file(s);", self.html)   # summary.json and complexity/ are not runs

    def test_dashboard_skips_aggregates_and_is_self_contained(self):
        # Repetitions reduce to their median; the aggregate entries (a 1e99 mean) must not join them.
        t_us = synthetic.bench_time_ns(synthetic.REGRESSED, 1000) * synthetic.REGRESSION_FACTOR / 1e3
        self.assertIn(f"<tr><td>{synthetic.REGRESSED}/1000</td><td>{t_us:.3g} µs</td><td>2</td>", self.html)
        self.assertNotIn("_BigO", self.html)
        self.assertNotIn("_RMS", self.html)
        self.assertNotIn("1e+99", self.html)
        self.assertIsNone(re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", self.html))
        data = re.search(r'<script id="dashboard-data" type="application/json">(.*?)</script>', self.html, re.S)
        charts = json.loads(data.group(1))["charts"]
        memory = charts["memory-NeighborSearch"]["series"]
        self.assertEqual(sorted(x["name"] for x in memory), ["brute-force", "cell-list", "nanoflann"])
        for line in memory:
            self.assertEqual(line["points"], [[n, 100.0 * n / 1e6] for n in synthetic.BENCH_SIZES])
        page = self.html.split("<script", 1)[0]
        self.assertEqual(len(re.findall(r'<div class="chart" data-chart=', page)), len(charts))


class BadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sphv-reports-bad-")
        self.results = os.path.join(self.tmp, "results")
        self.bench = os.path.join(self.tmp, "bench")
        self.out = os.path.join(self.tmp, "out")
        self.rows = synthetic.rows()[:400]
        synthetic.write_results(self.results, self.rows)
        synthetic.write_benchmarks(self.bench)
        os.makedirs(self.out)
        for name in ("convergence.md", "dashboard.html"):
            with open(os.path.join(self.out, name), "w") as f:
                f.write("previous report\n")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def assert_refused(self, *needles, args=None):
        proc = run_generator(*(args or ("--results", self.results, "--benchmarks", self.bench,
                                        "--out", self.out)))
        self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
        for needle in needles:
            self.assertIn(needle, proc.stderr)
        for name in ("convergence.md", "dashboard.html"):
            with open(os.path.join(self.out, name)) as f:
                self.assertEqual(f.read(), "previous report\n", f"{name} was overwritten")
        self.assertEqual([n for n in os.listdir(self.out) if n not in
                          ("figures", "appendix", "convergence.md", "dashboard.html")], [])
        for d in ("figures", "appendix"):
            if os.path.isdir(os.path.join(self.out, d)):
                self.assertEqual(os.listdir(os.path.join(self.out, d)), [])

    def rewrite(self, transform):
        path = os.path.join(self.results, "results.json")
        with open(path) as f:
            doc = json.load(f)
        transform(doc)
        with open(path, "w") as f:
            json.dump(doc, f)
        return path

    def test_missing_results_directory(self):
        missing = os.path.join(self.tmp, "nowhere")
        self.assert_refused("does not exist", missing,
                            args=("--results", missing, "--benchmarks", self.bench, "--out", self.out))

    def test_a_table_without_the_harnesss_verdicts_is_refused(self):
        for section in synthetic.verdicts(self.rows):
            synthetic.write_results(self.results, self.rows, drop=(section,))
            self.assert_refused(os.path.join(self.results, "results.json"), f"no '{section}' section",
                                "decides nothing itself")

    def test_a_csv_alone_is_not_enough(self):
        os.remove(os.path.join(self.results, "results.json"))
        with open(os.path.join(self.results, "results.csv"), "w") as f:
            f.write("study,case\n")
        self.assert_refused("no results.json")

    def test_a_series_without_a_fit_is_refused(self):
        self.rewrite(lambda d: d.__setitem__("fits", d["fits"][1:]))
        self.assert_refused("no fit for case")

    def test_missing_column(self):
        path = self.rewrite(lambda d: d["rows"][0].pop("h_over_dx"))
        self.assert_refused(path, "row 1: missing column(s) h_over_dx")

    def test_non_numeric_error(self):
        path = self.rewrite(lambda d: d["rows"][1].__setitem__("error", "oops"))
        self.assert_refused(path, "row 2", "'error' is not a number: 'oops'")

    def test_duplicate_level(self):
        self.rewrite(lambda d: d["rows"].append(d["rows"][0]))
        self.assert_refused("duplicate levels")

    def test_no_rows(self):
        path = self.rewrite(lambda d: d.__setitem__("rows", []))
        self.assert_refused(path, "no rows")

    def test_null_errors_are_nan_not_refused(self):
        # sphv writes a NaN error (a formula undefined for its kernel) as null
        self.rewrite(lambda d: [r.__setitem__("error", None) for r in d["rows"] if r["level"] == 4])
        proc = run_generator("--results", self.results, "--out", self.out, "--only", "convergence")
        self.assertEqual(proc.returncode, 0, proc.stderr)

    def test_malformed_benchmark_json(self):
        with open(os.path.join(self.bench, "broken.json"), "w") as f:
            f.write('{"context": {"date": "2026-12-13"}, "benchmarks": [')
        self.assert_refused("broken.json", "not valid JSON")

    def test_benchmark_without_real_time(self):
        with open(os.path.join(self.bench, "noreal.json"), "w") as f:
            json.dump({"context": {"date": "2026-12-14T00:00:00"},
                       "benchmarks": [{"name": "Stage/x/10", "run_type": "iteration", "time_unit": "ns"}]}, f)
        self.assert_refused("noreal.json", "Stage/x/10", "real_time")

    def test_no_benchmark_runs(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        self.assert_refused("no Google Benchmark JSON files",
                            args=("--results", self.results, "--benchmarks", empty, "--out", self.out))

    def test_help_documents_the_options(self):
        proc = run_generator("--help")
        self.assertEqual(proc.returncode, 0)
        for option in ("--results", "--benchmarks", "--out", "--velocity-field", "--only"):
            self.assertIn(option, proc.stdout)


if __name__ == "__main__":
    unittest.main()
