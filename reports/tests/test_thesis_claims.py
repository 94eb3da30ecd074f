"""The thesis's claims (method.md §3) evaluated from a table: they pass when the
table shows them, and fail, naming the case, when it does not."""
import copy
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import synthetic  # noqa: E402
from sphv_reports import thesis_claims  # noqa: E402


def claims_by_statement(rows):
    return {c.statement: c for c in thesis_claims.evaluate(rows)}


class ThesisClaims(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rows = synthetic.rows()

    def test_all_claims_pass_on_a_table_that_shows_them(self):
        claims = thesis_claims.evaluate(self.rows)
        self.assertEqual(len(claims), 11)
        for c in claims:
            self.assertEqual(c.status, "PASS", f"{c.statement}: {c.evidence}")
            self.assertGreater(c.holds, 0)

    def test_reversed_bgaf_and_sgaf_fail_every_comparison(self):
        claims = claims_by_statement(synthetic.rows(reverse_sgaf=True))
        c = claims["SGAF's error is larger than BGAF's for f = C"]
        self.assertEqual(c.status, "FAIL")
        self.assertEqual(c.holds, 0)
        # 2 kernels x 2 layouts x 3 paths x 5 levels x 2 regions x 2 norms x 2 constants
        self.assertEqual(c.violations, 2 * 2 * 3 * 5 * 2 * 2 * 2)
        self.assertEqual(claims["BGAF is more accurate than SGAF for f = x + 2y + 1"].status, "FAIL")
        self.assertEqual(claims["DGAF is exact for f = C"].status, "PASS")

    def test_one_inexact_dgaf_row_fails_exactness_and_is_named(self):
        rows = copy.deepcopy(self.rows)
        target = next(r for r in rows if r["formula"] == "difference" and r["field"] == "constant C=10"
                      and r["layout"] == "jittered" and r["level"] == 3)
        target["error"] = 1e-4
        c = claims_by_statement(rows)["DGAF is exact for f = C"]
        self.assertEqual(c.status, "FAIL")
        self.assertEqual(c.violations, 1)
        self.assertIn("level 3", c.worst)
        self.assertIn("jittered", c.worst)
        self.assertEqual(c.by_layout["jittered"][2], 1)

    def test_equal_errors_are_ties_not_passes(self):
        rows = copy.deepcopy(self.rows)
        basic = {(r["case"].replace("/basic/", "/*/"), r["level"], r["region"], r["norm"]): r["error"]
                 for r in rows if r["formula"] == "basic" and r["field"] == "linear"}
        for r in rows:
            if r["formula"] == "difference" and r["field"] == "linear":
                r["error"] = basic[(r["case"].replace("/difference/", "/*/"), r["level"], r["region"],
                                    r["norm"])] * (1 + 1e-9)
        c = claims_by_statement(rows)["DGAF is more accurate than BGAF for f = x + 2y + 1"]
        self.assertEqual(c.status, "FAIL")
        self.assertEqual(c.holds, 0)
        self.assertEqual(c.ties, c.total)

    def test_growth_with_c_needs_two_constants(self):
        rows = [r for r in self.rows if r["field"] != "constant C=10"]  # only C = 1 left
        c = claims_by_statement(rows)["BGAF's error on f = C grows with C (C > 0)"]
        self.assertEqual(c.status, "NOT EVALUATED")
        self.assertIn("not evaluable", c.evidence)

    def test_constant_value_is_read_from_field_or_case(self):
        row = {"field": "constant", "case": "gradient/basic/poly6/constant/C=2.5/lattice"}
        self.assertEqual(thesis_claims.constant_value(row), 2.5)
        self.assertEqual(thesis_claims.constant_value({"field": "constant-100", "case": "x"}), 100.0)
        self.assertIsNone(thesis_claims.constant_value({"field": "constant", "case": "gradient/basic"}))


if __name__ == "__main__":
    unittest.main()
