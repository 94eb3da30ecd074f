"""The least-squares order of convergence, on sequences of known order."""
import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import synthetic  # noqa: E402
from sphv_reports.convergence_fit import EXACT_ERROR, fit_series, least_squares_slope  # noqa: E402
from sphv_reports.results_table import Series  # noqa: E402


def series_of(dx, h, errors):
    return Series(key={}, levels=[{"dx": a, "h": b, "error": e} for a, b, e in zip(dx, h, errors)])


class LeastSquaresSlope(unittest.TestCase):
    def test_exact_power_law_gives_its_power(self):
        dx = [0.1, 0.07, 0.05, 0.033, 0.021]
        for p in (0.5, 1.0, 2.0, 3.7, -0.4):
            self.assertAlmostEqual(least_squares_slope(dx, [3.0 * x ** p for x in dx]), p, places=12)

    def test_noise_orthogonal_to_the_fit_leaves_the_slope_unchanged(self):
        # exp(eps) with eps orthogonal to (1, log dx) cannot move a least-squares
        # slope, but it does move every pairwise order: the fit uses all levels.
        dx = synthetic.from_dx
        eps = synthetic.orthogonal_noise()
        errors = [2e-3 * x ** 1.5 * math.exp(e) for x, e in zip(dx, eps)]
        self.assertAlmostEqual(least_squares_slope(dx, errors), 1.5, places=12)
        pairwise = [math.log(errors[i - 1] / errors[i]) / math.log(dx[i - 1] / dx[i]) for i in range(1, 5)]
        self.assertGreater(max(abs(p - 1.5) for p in pairwise), 0.2)

    def test_agrees_with_an_independent_polynomial_fit(self):
        rng = np.random.default_rng(7)
        dx = np.sort(rng.uniform(0.01, 0.2, 6))
        errors = np.exp(rng.normal(size=6)) * dx ** 1.3
        expected = np.polyfit(np.log(dx), np.log(errors), 1)[0]
        self.assertAlmostEqual(least_squares_slope(dx, errors), expected, places=10)


class FitSeries(unittest.TestCase):
    def test_fits_against_dx_and_h(self):
        dx = [0.1, 0.05, 0.025]
        h = [2 * x for x in dx]
        fit = fit_series(series_of(dx, h, [x ** 2 for x in dx]), "dx")
        self.assertEqual(fit.status, "fit")
        self.assertAlmostEqual(fit.slope, 2.0, places=12)
        # h proportional to sqrt(dx): the order against h is twice the order against dx.
        h = [math.sqrt(x) for x in dx]
        self.assertAlmostEqual(fit_series(series_of(dx, h, [x ** 2 for x in dx]), "h").slope, 4.0, places=12)

    def test_round_off_errors_are_exact_not_fitted(self):
        fit = fit_series(series_of([0.1, 0.05], [0.2, 0.1], [3e-16, EXACT_ERROR]))
        self.assertEqual(fit.status, "exact")
        self.assertEqual(fit.text(), "exact")
        fit = fit_series(series_of([0.1, 0.05], [0.2, 0.1], [3e-16, 10 * EXACT_ERROR]))
        self.assertNotEqual(fit.status, "exact")

    def test_nan_errors_are_undefined(self):
        self.assertEqual(fit_series(series_of([0.1, 0.05], [0.2, 0.1], [math.nan, math.nan])).status,
                         "undefined")

    def test_no_slope_against_a_constant_h(self):
        fit = fit_series(series_of([0.1, 0.05, 0.025], [0.2, 0.2, 0.2], [1e-2, 5e-3, 4e-3]), "h")
        self.assertEqual(fit.status, "constant-variable")

    def test_one_level_is_too_few(self):
        self.assertEqual(fit_series(series_of([0.1], [0.2], [1e-3])).status, "too-few")


if __name__ == "__main__":
    unittest.main()
