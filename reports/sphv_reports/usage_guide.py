"""Which formula and kernel to use when, ranked from the numbers in the table.

Rankings compare like with like: rows at each series' finest level that agree
on every column but the one ranked (formula, or kernel). In each such group the
row with the smallest error wins; a candidate's score is its number of wins and
the geometric mean of its error relative to the group's best. Nothing here is a
hand-written opinion: every sentence is generated from these counts.
"""
import math

from .convergence_fit import EXACT_ERROR, fit_series, median
from .thesis_claims import _case_without

# Preferred region and norm for rankings: the interior (full support) l2 error
# measures the formula, not the truncation at an edge without boundary band.
PREFERRED_REGION = "interior"
PREFERRED_NORM = "l2"
# An observed order below this over a whole refinement is a plateau or a
# divergence, not convergence (a first-order method shows ~1).
NON_CONVERGING_ORDER = 0.25
RANK_COLUMNS = ("study", "operator", "formula", "kernel", "field", "layout", "jitter", "path",
                "region", "norm", "h_over_dx", "dim", "band")


def _preferred(series):
    """The series in the preferred region and norm (falling back to what exists)."""
    for region, norm in ((PREFERRED_REGION, PREFERRED_NORM), (None, PREFERRED_NORM), (None, None)):
        chosen = [s for s in series if (region is None or s.region == region)
                  and (norm is None or s.norm == norm)]
        if chosen:
            return chosen
    return []


def order_fields(series):
    """The fields on which no series of these is exact: only there does an order say how fast a
    formula converges (an exact result has no order). All fields when every field has one."""
    fields = {s.field for s in series}
    exact = {s.field for s in series if fit_series(s, "dx").status == "exact"}
    return (fields - exact) or fields


def _finest_rows(series):
    return [s.levels[-1] for s in series if s.levels and math.isfinite(s.levels[-1]["error"])]


def rank(rows, by):
    """{candidate: (wins, comparisons, geometric-mean error ratio to the best, exact ties)} over
    comparable groups; a group where several candidates are exact is a tie, not a win."""
    groups = {}
    for r in rows:
        case = _case_without(r["case"], r[by]) if by in ("formula", "kernel") else r["case"]
        key = (case,) + tuple(r.get(c, "") for c in RANK_COLUMNS if c != by)
        groups.setdefault(key, []).append(r)
    wins, seen, log_ratio, ties = {}, {}, {}, {}
    for members in groups.values():
        if len({m[by] for m in members}) < 2:
            continue
        # Errors at round-off all count as EXACT_ERROR: exact is exact, and ratios
        # of round-off noise would mean nothing.
        best = max(min(m["error"] for m in members), EXACT_ERROR)
        winner = min(members, key=lambda m: m["error"])[by]
        if min(m["error"] for m in members if m[by] != winner) > EXACT_ERROR:
            wins[winner] = wins.get(winner, 0) + 1
        else:                                         # several exact: a tie, no win
            for m in members:
                if m["error"] <= EXACT_ERROR:
                    ties[m[by]] = ties.get(m[by], 0) + 1
        for m in members:
            seen[m[by]] = seen.get(m[by], 0) + 1
            log_ratio.setdefault(m[by], []).append(math.log(max(m["error"], EXACT_ERROR) / best))
    return {c: (wins.get(c, 0), seen[c], math.exp(sum(v) / len(v)), ties.get(c, 0))
            for c, v in log_ratio.items()}


def _ranking_text(ranking, noun):
    ordered = sorted(ranking.items(), key=lambda kv: (-kv[1][0], kv[1][2]))
    best, (w, n, _, t) = ordered[0]
    others = ", ".join(f"`{c}` {g:.3g}×" for c, (_, _, g, _) in ordered[1:])
    tie_text = f", exact together with another in {t}" if t else ""
    return (f"`{best}` has the smallest error in {w} of {n} comparable cases{tie_text}"
            + (f" (geometric-mean error relative to the best {noun}: {others})" if others else "")), best


def _exactness_line(op, op_series):
    """Which formulas are exact (every level at round-off) on which fields, in how many series."""
    parts = []
    for formula in sorted({s.formula for s in op_series}):
        fields = []
        for field_name in sorted({s.field for s in op_series if s.formula == formula}):
            mine = [s for s in op_series if s.formula == formula and s.field == field_name]
            exact = sum(1 for s in mine if fit_series(s, "dx").status == "exact")
            if exact == len(mine):
                fields.append(f"{field_name}")
            elif exact:
                fields.append(f"{field_name} ({exact} of {len(mine)} series)")
        if fields:
            parts.append(f"`{formula}` on {', '.join(fields)}")
    if not parts:
        return None
    return (f"- **{op}, exact** (every level at round-off ≤ {EXACT_ERROR:g}): " + "; ".join(parts) + ".")


def guide_lines(series):
    """Markdown bullet lines: per operator, where formulas are exact; per operator and layout,
    the most accurate formula and kernel on the fields no formula is exact on; and the
    combinations that do not converge there."""
    lines = []
    chosen = _preferred(series)
    operators = sorted({s.operator for s in chosen})
    bad, fields_of = {}, {}
    for op in operators:
        op_series = [s for s in chosen if s.operator == op]
        exact_line = _exactness_line(op, op_series)
        if exact_line:
            lines.append(exact_line)
        for layout in sorted({s.layout for s in op_series}):
            subset = [s for s in op_series if s.layout == layout]
            fields = fields_of[(op, layout)] = order_fields(subset)
            subset = [s for s in subset if s.field in fields]
            rows = _finest_rows(subset)
            formulas = rank(rows, "formula")
            if len(formulas) < 2:
                continue
            text, best_formula = _ranking_text(formulas, "formula")
            orders = {}
            for s in subset:
                fit = fit_series(s, "dx")
                if fit.status == "fit":
                    orders.setdefault(s.formula, []).append(fit.slope)
                    if fit.slope < NON_CONVERGING_ORDER:
                        bad.setdefault((s.operator, s.formula, s.layout, s.path), []).append(fit.slope)
            order_text = ", ".join(f"{f} {median(v):.2f}" for f, v in sorted(orders.items()))
            kernel_rows = [r for r in rows if r["formula"] == best_formula]
            kernels = rank(kernel_rows, "kernel")
            kernel_text = ""
            if len(kernels) >= 2:
                ktext, _ = _ranking_text(kernels, "kernel")
                kernel_text = f" With `{best_formula}`, kernel: {ktext}."
            lines.append(f"- **{op}, {layout}**, fields {', '.join(sorted(fields))} (finest level, "
                         f"{chosen[0].region} {chosen[0].norm}): formula {text}.{kernel_text}"
                         + (f" Median observed order against dx: {order_text}." if order_text else ""))
    if bad:
        lines.append(f"- **Does not converge** on those fields (least-squares order against dx below "
                     f"{NON_CONVERGING_ORDER}, i.e. a plateau or growth), by operator, formula, layout, "
                     f"path — number of series and their median order:")
        for (op, f, layout, path), slopes in sorted(bad.items()):
            total = sum(1 for s in chosen if (s.operator, s.formula, s.layout, s.path) == (op, f, layout, path)
                        and s.field in fields_of[(op, layout)])
            lines.append(f"  - {op} `{f}` on {layout}, {path}: {len(slopes)} of {total} series, "
                         f"median order {median(slopes):.2f}")
    return lines
