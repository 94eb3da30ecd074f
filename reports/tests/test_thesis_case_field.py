"""reports/thesis_case_field.py through the real sphv binary (passed as the first
argument by ctest): the thesis's particle set (method.md §4) and block velocity,
checked from the method's numbers, not from sphv's output.

Usage: test_thesis_case_field.py SPHV_BINARY
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "thesis_case_field.py")
SPHV = None
# method.md §4: 19 x 19 fluid particles, dx = 1/19, h = 0.2, band as wide as h on the same
# lattice: ceil(0.2 / (1/19)) = 4 layers, so (19 + 8)^2 - 19^2 = 368 boundary particles.
FLUID = 19 * 19
BOUNDARY = (19 + 2 * 4) ** 2 - 19 * 19
# Cell centres (i + 0.5)/19 with |x - 0.5| < 0.1: i = 8, 9, 10 (0.447, 0.5, 0.553): 3 x 3 moving.
MOVING = 9


class ThesisCaseField(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if SPHV is None:   # found by `unittest discover`: ctest runs it with the binary
            raise unittest.SkipTest("needs the sphv binary: test_thesis_case_field.py SPHV_BINARY")
        cls.tmp = tempfile.mkdtemp(prefix="sphv-thesis-case-test-")
        cls.out = os.path.join(cls.tmp, "thesis.csv")
        # spqr: a direct solve, fast; the report's figure uses the thesis's CGNR.
        cls.proc = subprocess.run([sys.executable, SCRIPT, "--sphv", SPHV, "--out", cls.out,
                                   "--solver", "spqr"], capture_output=True, text=True, timeout=600)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_particle_set_and_block_velocity(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        with open(self.out, newline="") as f:
            rows = list(csv.DictReader(f))
        kinds = [r["kind"] for r in rows]
        self.assertEqual(kinds.count("fluid"), FLUID)
        self.assertEqual(kinds.count("boundary"), BOUNDARY)
        moving = [r for r in rows if float(r["w_x"]) != 0.0 or float(r["w_y"]) != 0.0]
        self.assertEqual(len(moving), MOVING)
        for r in moving:
            self.assertEqual((r["kind"], float(r["w_x"]), float(r["w_y"])), ("fluid", 0.5, 0.0))
            self.assertLess(abs(float(r["x"]) - 0.5), 0.1)
            self.assertLess(abs(float(r["y"]) - 0.5), 0.1)

    def test_solve_report_is_kept_and_converged(self):
        with open(os.path.splitext(self.out)[0] + ".json") as f:
            report = json.load(f)
        self.assertEqual(report["solver"], "spqr")
        self.assertTrue(report["converged"])
        self.assertEqual(report["particles"]["fluid"], FLUID)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: test_thesis_case_field.py SPHV_BINARY")
    SPHV = sys.argv.pop(1)
    unittest.main()
