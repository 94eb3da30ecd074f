"""Observed orders of convergence: the least-squares slope of log(error) against
log(dx) (or log(h)) over a series' levels, using each level's actual dx and h
(style.md: never an assumed refinement ratio).

A series whose errors are all at round-off is "exact", not fitted: its slope
would only measure round-off noise; levels at round-off in an otherwise inexact
series are left out of its fit.
"""
import math
from dataclasses import dataclass

import numpy as np

# An absolute error at or below this is round-off, i.e. the formula is exact.
# The SPH sums here add ~10-100 terms of size |f| |gradW| V ~ |f|/h with h >= 1e-3
# and |f| <= 1e2 in the studies, so round-off stays below ~1e-10; the inexact
# formulas' errors on the same sets are many orders larger (>= 1e-6).
EXACT_ERROR = 1e-9
# A fit needs this many levels with positive finite errors.
MIN_LEVELS_FOR_FIT = 2
# Relative spread of a variable below which it "does not change" over a series
# (h on a fixed-h path): no slope against it exists.
CONSTANT_SPREAD = 1e-9


@dataclass
class Fit:
    status: str            # "fit", "exact", "undefined" (NaN errors), "too-few", "constant-variable"
    slope: float = math.nan
    n_levels: int = 0
    finest_error: float = math.nan

    def text(self, digits=2):
        if self.status == "fit":
            return f"{self.slope:.{digits}f}"
        return {"exact": "exact", "undefined": "n/a", "too-few": "—",
                "constant-variable": "—"}[self.status]


def least_squares_slope(x, y):
    """Slope of the least-squares line through (log x, log y). x, y positive."""
    lx = np.log(np.asarray(x, dtype=float))
    ly = np.log(np.asarray(y, dtype=float))
    lx_c = lx - lx.mean()
    return float(np.dot(lx_c, ly - ly.mean()) / np.dot(lx_c, lx_c))


def fit_series(series, variable="dx"):
    """The observed order of a series against dx or h (error ~ variable^slope), computed once
    per series and variable (the report asks for the same fit from many tables)."""
    cache = series.__dict__.setdefault("_fit_cache", {})
    if variable not in cache:
        cache[variable] = _fit(series, variable)
    return cache[variable]


def _fit(series, variable):
    errors = series.column("error")
    xs = series.column(variable)
    finest = errors[-1] if errors else math.nan
    finite = [(x, e) for x, e in zip(xs, errors) if math.isfinite(e)]
    if not finite:
        return Fit("undefined", n_levels=len(errors), finest_error=finest)
    if all(e <= EXACT_ERROR for _, e in finite):
        return Fit("exact", n_levels=len(finite), finest_error=finest)
    # Levels at round-off are left out: the logarithm of round-off is noise, and
    # one such level (an exact coarse level) would dominate the slope.
    usable = [(x, e) for x, e in finite if e > EXACT_ERROR]
    if len(usable) < MIN_LEVELS_FOR_FIT:
        return Fit("too-few", n_levels=len(usable), finest_error=finest)
    x = [u[0] for u in usable]
    if max(x) - min(x) <= CONSTANT_SPREAD * max(x):
        return Fit("constant-variable", n_levels=len(usable), finest_error=finest)
    return Fit("fit", least_squares_slope(x, [u[1] for u in usable]), len(usable), finest)


def median(values):
    values = sorted(v for v in values if math.isfinite(v))
    if not values:
        return math.nan
    mid = len(values) // 2
    return values[mid] if len(values) % 2 else 0.5 * (values[mid - 1] + values[mid])
