"""Writes reports/convergence.md from the results table: thesis claims, per-operator
figures and order tables, the projection, the thesis case's velocity field, a
usage guide, and every series in an appendix. Every number is computed here
from the table; the prose around it is fixed.
"""
import csv
import io
import json
import math
import os

from . import convergence_plots, thesis_claims, usage_guide, velocity_field
from .convergence_fit import EXACT_ERROR, fit_series, median

OPERATOR_ORDER = ("gradient", "laplacian", "divergence", "projection")
SERIES_CSV = "series-orders.csv"
STATUS_MARK = {"PASS": "✅ PASS", "FAIL": "❌ FAIL", "NOT EVALUATED": "⚪ NOT EVALUATED"}


def _operators(series):
    present = {s.operator for s in series}
    return [o for o in OPERATOR_ORDER if o in present] + sorted(present - set(OPERATOR_ORDER))


def _cell(slopes):
    if not slopes:
        return "—"
    if len(slopes) == 1:
        return f"{slopes[0]:.2f}"
    return f"{median(slopes):.2f} [{min(slopes):.2f}, {max(slopes):.2f}] ({len(slopes)})"


def order_table(series, column, variable="dx"):
    """Markdown table: formula × values of `column`, cells = median least-squares order."""
    order = {"path": convergence_plots.PATH_ORDER}.get(column, ())
    values = sorted({str(getattr(s, column)) for s in series},
                    key=lambda v: (order.index(v) if v in order else len(order), v))
    formulas = sorted({s.formula for s in series})
    lines = ["| formula | " + " | ".join(f"{column} = {v}" for v in values) + " |",
             "|---|" + "---|" * len(values)]
    for f in formulas:
        cells = []
        for v in values:
            fits = [fit_series(s, variable) for s in series if s.formula == f and str(getattr(s, column)) == v]
            slopes = [x.slope for x in fits if x.status == "fit"]
            exact = sum(1 for x in fits if x.status == "exact")
            text = _cell(slopes)
            if exact:
                text = (text + f" + {exact} exact") if slopes else f"exact ({exact})"
            cells.append(text)
        lines.append(f"| {f} | " + " | ".join(cells) + " |")
    return lines


def _claims_section(rows):
    claims = thesis_claims.evaluate(rows)
    out = ["## The thesis's claims, checked against the table", "",
           "Each claim of method.md §3 is tested on every comparable set of rows (same case, "
           "kernel, layout, path, level, region and norm; only the formula — or the constant — differs). "
           f"Ties are errors within {thesis_claims.TIE_RELATIVE:g} relative of each other (round-off), "
           "and count against a claim of strict ordering; \"never reversed?\" says whether the opposite "
           "ordering was ever seen.", "",
           "| claim | source | result | evidence | never reversed? | worst counter-example |",
           "|---|---|---|---|---|---|"]
    for c in claims:
        reversed_text = "—" if c.total == 0 else ("yes" if c.violations == 0 else f"no ({c.violations})")
        out.append(f"| {c.statement} | {c.source} | {STATUS_MARK[c.status]} | {c.evidence} | "
                   f"{reversed_text} | {c.worst or '—'} |")
    breakdown = [c for c in claims if c.by_layout and c.status == "FAIL"]
    if breakdown:
        out += ["", "Where a claim fails, by layout and boundary band (holds / ties / violated):", "",
                "| claim | " + " | ".join(sorted({l for c in breakdown for l in c.by_layout})) + " |",
                "|---|" + "---|" * len({l for c in breakdown for l in c.by_layout})]
        layouts = sorted({l for c in breakdown for l in c.by_layout})
        for c in breakdown:
            cells = ["/".join(str(n) for n in c.by_layout[l]) if l in c.by_layout else "—" for l in layouts]
            out.append(f"| {c.statement} | " + " | ".join(cells) + " |")
        clean = [l for l in layouts if all(c.by_layout.get(l, [0, 0, 0])[1:] == [0, 0] for c in breakdown)]
        if clean:
            out += ["", f"All {len(breakdown)} failing claims hold in every comparison on: "
                        f"{', '.join(clean)}; the ties and violations are all on "
                        f"{', '.join(l for l in layouts if l not in clean)}."]
    passed = sum(c.status == "PASS" for c in claims)
    failed = sum(c.status == "FAIL" for c in claims)
    out += ["", f"Summary: {passed} passed, {failed} failed, "
                f"{len(claims) - passed - failed} not evaluable from this table.", ""]
    return out, claims


def _operator_section(op, series, stage, out_dir):
    mine = [s for s in series if s.operator == op]
    chosen = usage_guide._preferred(mine)
    region, norm = (chosen[0].region, chosen[0].norm) if chosen else ("", "")
    out = [f"## Operator: {op}", ""]
    for variable in ("dx", "h"):
        name = f"conv-{op}-{variable}.png"
        final = os.path.join(out_dir, "figures", name)
        tmp = stage.temp_path_for(final)
        caption, drawn = convergence_plots.convergence_figure(series, op, variable, tmp)
        if not drawn:
            stage.drop(tmp)
        else:
            out += [f"![{op}: error against {variable}](figures/{name})", "",
                    f"*Error against {variable}, one line per formula, reference slopes dotted (1) and "
                    f"dashed (2); {caption}.*", ""]
    fields = usage_guide.order_fields(chosen)
    ordered = [s for s in chosen if s.field in fields]
    out += [f"### Observed orders ({op}, {region} {norm})", "",
            "Least-squares slope of log(error) against log(dx) over each series' levels (positive = "
            "converging); cells give the median [min, max] (number of series) over all other "
            f"columns. \"exact\" = every level at round-off (≤ {EXACT_ERROR:g}); levels at round-off in an "
            "otherwise inexact series are left out of its fit.", "",
            "By field (every field):", ""]
    out += order_table(chosen, "field") + [""]
    out += [f"The tables below use the fields on which no formula is exact ({', '.join(sorted(fields))}): "
            "an exact result has no order.", "", "By refinement path:", ""]
    out += order_table(ordered, "path") + [""]
    out += ["By refinement path, against h (fixed-h paths have no slope against h):", ""]
    out += order_table([s for s in ordered if s.path != "fixed-h"], "path", "h") + [""]
    out += ["By layout:", ""] + order_table(ordered, "layout") + [""]
    out += ["By kernel:", ""] + order_table(ordered, "kernel") + [""]
    for column, title in (("band", "By boundary band (`band` = true: every fluid particle has full support)"),
                          ("dim", "By dimension")):
        if len({getattr(s, column) for s in ordered}) > 1:
            out += [f"{title}:", ""] + order_table(ordered, column) + [""]
    undefined = sorted({(s.formula, s.kernel) for s in mine if fit_series(s).status == "undefined"})
    if undefined:
        out += ["Undefined (NaN errors in the table — the formula gives no number for the kernel): "
                + ", ".join(f"`{f}` with `{k}`" for f, k in undefined) + ".", ""]
    return out


def _projection_numbers(series):
    mine = [s for s in series if s.operator == "projection"]
    if not mine:
        return ["## The projection", "", "The table has no `projection` rows.", ""]
    out = ["## The projection", "",
           "Every projection series of the table: the quantity (`field`), the Laplacian (`formula`), "
           "the error at the coarsest and finest level and the least-squares order against dx.", "",
           "| case | field | formula | kernel | layout | path | region | norm | levels | "
           "coarsest error | finest error | order (dx) |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in mine:
        fit = fit_series(s, "dx")
        out.append(f"| {s.case} | {s.field} | {s.formula} | {s.kernel} | {s.layout} | {s.path} | "
                   f"{s.region} | {s.norm} | {len(s.levels)} | {s.levels[0]['error']:.3g} | "
                   f"{s.levels[-1]['error']:.3g} | {fit.text()} |")
    pairs = _before_after(mine)
    if pairs:
        out += ["", "Divergence before and after the projection (same case, level, region and norm):", "",
                "| field | formula | kernel | layout | band | path | level | n_particles | region | norm | before | "
                "after | after / before |",
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for b, a in pairs:
            ratio = a["error"] / b["error"] if b["error"] > 0 else math.nan
            out.append(f"| {b['field'].replace('before', '*')} | {b['formula']} | {b['kernel']} | "
                       f"{b['layout']} | {b.get('band', '')} | {b['path']} | {b['level']} | {b['n_particles']} | "
                       f"{b['region']} | {b['norm']} | "
                       f"{b['error']:.3g} | {a['error']:.3g} | {ratio:.3g} |")
    return out + [""]


def _before_after(series):
    """(before row, after row) pairs: rows whose field (or case) says div_before / div_after."""
    def tag(row):
        text = f"{row['field']} {row['case']}"
        if "before" in text:
            return "before"
        if "after" in text:
            return "after"
        return None
    index = {}
    for s in series:
        for r in s.levels:
            t = tag(r)
            if t:
                key = (r["case"].replace("before", "*").replace("after", "*"),
                       r["field"].replace("before", "*").replace("after", "*"),
                       r["formula"], r["kernel"], r["layout"], r["jitter"], r["path"], r["level"],
                       r["region"], r["norm"])
                index.setdefault(key, {})[t] = r
    return [(d["before"], d["after"]) for _, d in sorted(index.items(), key=lambda kv: str(kv[0]))
            if "before" in d and "after" in d]


def _solve_report_text(csv_path):
    """One sentence from the `sphv project --report` JSON kept next to the CSV, if there is one."""
    try:
        with open(os.path.splitext(csv_path)[0] + ".json", encoding="utf-8") as f:
            rep = json.load(f)
    except (OSError, ValueError):
        return ""
    if not isinstance(rep, dict) or "solver" not in rep:
        return ""
    parts = [f"solver `{rep['solver']}`"]
    if "laplacian" in rep:
        parts.append(f"{rep['laplacian']} Laplacian")
    if "converged" in rep:
        parts.append("converged" if rep["converged"] else "NOT converged")
    if isinstance(rep.get("iterations"), (int, float)):
        parts.append(f"{rep['iterations']} iterations")
    if isinstance(rep.get("final_residual"), (int, float)):
        parts.append(f"‖Aq − b‖/‖b‖ = {rep['final_residual']:.3g}")
    return " Solve (from the `sphv project` report): " + ", ".join(parts) + "."


def _velocity_section(path, stage, out_dir):
    out = ["## The thesis's case: velocity field before and after", ""]
    if path is None:
        return out + ["No velocity-field CSV was found, so there are no quiver plots "
                      "(pass `--velocity-field CSV`).", ""]
    names = velocity_field.variants(path)
    for variant in names:
        out += _velocity_variant(path, variant, stage, out_dir, len(names) > 1)
    return out


def _velocity_variant(path, variant, stage, out_dir, several):
    data = velocity_field.load(path, variant)
    suffix = f"-{variant}" if variant else ""
    out = [f"### With the {variant} Laplacian", ""] if several else []
    quiver = os.path.join(out_dir, "figures", f"velocity-thesis-case{suffix}.png")
    velocity_field.quiver_figure(data, stage.temp_path_for(quiver))
    origin = (" The velocity before is reconstructed as w = v + ∇q (exact: v = w − ∇q on every "
              "particle)." if data["before_from_gradq"] else "")
    counts = (f"{sum(data['fluid'])} fluid particles, {len(data['x']) - sum(data['fluid'])} boundary "
              "particles" if data["has_kind"] else f"{len(data['x'])} particles")
    out += [f"From `{os.path.basename(path)}`{f' ({variant} Laplacian columns)' if variant else ''} "
            f"({counts}).{origin}{'' if variant else _solve_report_text(path)}", "",
            f"![velocity before and after](figures/velocity-thesis-case{suffix}.png)", ""]
    divergence = os.path.join(out_dir, "figures", f"divergence-thesis-case{suffix}.png")
    tmp = stage.temp_path_for(divergence)
    if velocity_field.divergence_figure(data, tmp):
        numbers = velocity_field.summary(data)
        out += [f"![divergence before and after](figures/divergence-thesis-case{suffix}.png)", "",
                f"| over {'fluid particles' if data['has_kind'] else 'all particles (no kind column)'} "
                "| max \\|∇·\\| | rms ∇· |", "|---|---|---|"]
        for key, label in (("div_before", "before (w)"), ("div_after", "after (v)")):
            if key in numbers:
                out.append(f"| {label} | {numbers[key][0]:.3g} | {numbers[key][1]:.3g} |")
        if "div_before" in numbers and "div_after" in numbers and numbers["div_before"][1] > 0:
            out += ["", f"The rms divergence falls by a factor "
                        f"{numbers['div_before'][1] / max(numbers['div_after'][1], 1e-300):.3g}."]
        out.append("")
    else:
        stage.drop(tmp)
    return out


SERIES_CSV_COLUMNS = ("operator", "formula", "kernel", "field", "layout", "jitter", "path", "h_over_dx",
                      "dim", "band", "region", "norm", "levels", "dx_coarsest", "dx_finest",
                      "error_coarsest", "error_finest", "order_dx", "order_h", "fit_status", "case")


def _series_csv(series):
    """Every series with its least-squares orders, as CSV text (too long for the Markdown)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(SERIES_CSV_COLUMNS)
    for s in series:
        fd, fh = fit_series(s, "dx"), fit_series(s, "h")
        w.writerow([s.operator, s.formula, s.kernel, s.field, s.layout, f"{s.jitter:g}", s.path,
                    f"{s.ratio:g}" if s.ratio is not None else "varies", s.dim, s.band, s.region, s.norm,
                    len(s.levels), f"{s.levels[0]['dx']:.6g}", f"{s.levels[-1]['dx']:.6g}",
                    f"{s.levels[0]['error']:.6g}", f"{s.levels[-1]['error']:.6g}",
                    f"{fd.slope:.4f}" if fd.status == "fit" else "",
                    f"{fh.slope:.4f}" if fh.status == "fit" else "", fd.status, s.case])
    return buf.getvalue()


def _appendix(series, stage, out_dir):
    stage.write_text(os.path.join(out_dir, SERIES_CSV), _series_csv(series))
    return ["## Appendix: every series", "",
            f"[`{SERIES_CSV}`]({SERIES_CSV}) lists all {len(series)} series (one case, region and norm "
            "each) with their least-squares orders against dx and h; `fit_status` is `fit`, `exact` (every "
            "level at round-off), `undefined` (NaN errors), `too-few` or `constant-variable`.", ""]


def write(stage, out_dir, source_path, rows, series, velocity_csv, command, build=None):
    """Renders every figure into the stage and the Markdown text; returns the claims."""
    claims_md, claims = _claims_section(rows)
    studies = sorted({r["study"] for r in rows})
    body = ["# sphv convergence report", "",
            f"Generated by `{command}` from `{source_path}` "
            f"({len(rows)} rows, {len(series)} series, study {', '.join(studies)}). "
            "Do not edit: regenerate.", ""]
    if build:
        body += ["Results made by sphv " + ", ".join(f"{k} {v}" for k, v in sorted(build.items())) + ".", ""]
    body += [
            "Contents: [claims](#the-thesiss-claims-checked-against-the-table) · "
            + " · ".join(f"[{op}](#operator-{op})" for op in _operators(series))
            + " · [projection](#the-projection) · [velocity field](#the-thesiss-case-velocity-field-"
              "before-and-after) · [guide](#which-formula-and-kernel-to-use-when) · "
              "[all series](#appendix-every-series)", ""]
    body += claims_md
    for op in _operators(series):
        body += _operator_section(op, series, stage, out_dir)
    body += _projection_numbers(series)
    body += _velocity_section(velocity_csv, stage, out_dir)
    body += ["## Which formula and kernel to use when", "",
             "Generated from the table (not hand-written): for each operator, where a formula is exact; "
             "then for each layout, on the fields no formula is exact on, the formula with the smallest "
             "finest-level error among comparable cases, the best kernel for it, and the median observed "
             "orders; last, the combinations that do not converge.", ""]
    body += usage_guide.guide_lines(series) or ["- The table has too few comparable cases to rank."]
    body += [""] + _appendix(series, stage, out_dir)
    stage.write_text(os.path.join(out_dir, "convergence.md"), "\n".join(body))
    return claims
