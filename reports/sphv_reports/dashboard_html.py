"""Writes reports/dashboard.html: one self-contained page (no network). Tables are
static HTML; charts are drawn as inline SVG by dashboard_chart.js, which is
inlined together with the data as JSON.
"""
import html
import json
import math
import os

from . import benchmark_analysis as ba

CHART_JS = os.path.join(os.path.dirname(__file__), "dashboard_chart.js")
# History charts show at most this many lines per stage (the largest N of each
# variant first), so a chart stays readable.
MAX_HISTORY_LINES = 10

STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1320px; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 1.6em; }
table { border-collapse: collapse; margin: .6em 0; font-size: .92em; }
th, td { border: 1px solid #ccc; padding: .25em .6em; text-align: right; }
th { background: #f2f2f2; } .wrap { overflow-wrap: anywhere; max-width: 40em; } td:first-child, th:first-child { text-align: left; }
.charts { display: flex; flex-wrap: wrap; gap: 1em; }
.chart { border: 1px solid #ddd; padding: .3em; background: #fff; }
.bad { background: #fbdada; } .good { background: #dff3df; }
.bar { display: inline-block; height: .8em; background: #4a7fb5; vertical-align: middle; }
.note { color: #555; font-size: .92em; max-width: 1000px; }
#render-status { color: #777; font-size: .85em; }
"""


# Context entries shown per run, when present (benchmarks/run.sh's --benchmark_context
# keys and Google Benchmark's own).
RUN_CONTEXT_KEYS = ("sphv_commit", "commit", "sphv_dirty", "sphv_build_type", "sphv_compiler",
                    "sphv_cxx_flags", "omp_num_threads", "protocol", "load_average_1_5_15")


def _context_text(value):
    if isinstance(value, list):
        return " / ".join(f"{v:.3g}" if isinstance(v, float) else str(v) for v in value)
    text = str(value)
    return text[:12] if len(text) == 40 and all(c in "0123456789abcdef" for c in text) else text


def _n_label(stage):
    return "N (array elements)" if ba.STREAM_NAME.search(stage) else "N (particles or unknowns)"


def _e(text):
    return html.escape(str(text))


def _seconds(t):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if t >= scale or unit == "ns":
            return f"{t / scale:.3g} {unit}"
    return f"{t:.3g} s"


def _table(header, rows, classes=None):
    out = ["<table><tr>" + "".join(f"<th>{_e(h)}</th>" for h in header) + "</tr>"]
    for i, r in enumerate(rows):
        cls = f' class="{classes[i]}"' if classes and classes[i] else ""
        out.append(f"<tr{cls}>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def _history_series(names, hist):
    """Lines for one stage's history: time relative to the benchmark's first run."""
    series = []
    for name in names[:MAX_HISTORY_LINES]:
        pts = hist[name]
        base = pts[0][2]
        if base > 0:
            series.append({"name": name.split("/", 1)[-1],
                           "points": [[i, t / base, f"{date}: {_seconds(t)}"] for i, date, t in pts]})
    return series


def render(runs, command):
    latest_map = ba.latest(runs)
    stages = ba.by_stage(latest_map)
    hist = ba.history(runs)
    charts, sections, details = {}, [], []
    last = runs[-1]

    shown = [k for k in RUN_CONTEXT_KEYS if any(k in r.context for r in runs)]
    run_rows = [[_e(os.path.basename(r.path)), _e(r.date_text[:19].replace("T", " "))]
                + [_e(_context_text(r.context.get(k, "—"))) for k in shown] for r in runs]
    sections.append(f"<h2>Runs</h2><p>{len(runs)} Google Benchmark JSON file(s); the newest is "
                    f"{_e(os.path.basename(last.path))}.</p>"
                    + _table(["file", "context date"] + shown, run_rows))
    if any(r.errors for r in runs):
        err_rows = [[_e(os.path.basename(r.path)), _e(n), _e(m)] for r in runs for n, m in r.errors]
        sections.append("<h2>Benchmarks that reported an error</h2>" + _table(["run", "benchmark", "error"], err_rows))

    divs = []
    for stage in sorted(stages):
        key = f"time-{stage}"
        charts[key] = {"title": f"{stage}: time against N", "xlabel": _n_label(stage),
                       "ylabel": "real time per iteration (s)", "xlog": True, "ylog": True,
                       "series": [{"name": v, "points": [[n, t] for n, t in pts]}
                                  for v, pts in sorted(stages[stage].items())]}
        divs.append(f'<div class="chart" data-chart="{_e(key)}"></div>')
    details.append("<h2>Time against N, per stage (latest measurement of each benchmark)</h2>"
                    f'<div class="charts">{"".join(divs)}</div>')

    memory = ba.memory_by_stage(latest_map)
    if memory:
        divs = []
        for stage in sorted(memory):
            key = f"memory-{stage}"
            charts[key] = {"title": f"{stage}: peak memory against N", "xlabel": _n_label(stage),
                           "ylabel": "peak heap (MB)", "xlog": True, "ylog": True,
                           "series": [{"name": v, "points": [[n, b / 1e6] for n, b in pts]}
                                      for v, pts in sorted(memory[stage].items())]}
            divs.append(f'<div class="chart" data-chart="{_e(key)}"></div>')
        details.append("<h2>Peak memory against N</h2><p class='note'>The peak heap each benchmark "
                        "reports (counter peak_heap_bytes), latest measurement.</p>"
                        f'<div class="charts">{"".join(divs)}</div>')

    exps = ba.exponents(stages)
    sections.append("<h2>Scaling exponents</h2><p class='note'>Least-squares slope of log(time) against "
                    "log(N) over the latest measurements: 1 is linear scaling, 2 quadratic (brute force).</p>"
                    + _table(["stage", "variant", "exponent", "points", "N range"],
                             [[_e(s), _e(v), f"{x:.2f}", str(k), f"{lo:,} – {hi:,}"] for s, v, x, k, lo, hi in exps]))

    ratios = ba.peer_ratios(stages)
    if ratios:
        divs, rows = [], []
        for stage in sorted({r[0] for r in ratios}):
            key = f"peer-{stage}"
            mine = [r for r in ratios if r[0] == stage]
            charts[key] = {"title": f"{stage}: peer time / our time", "xlabel": "N", "xlog": True,
                           "ylabel": "speed-up over peer (>1: ours faster)", "ylog": True, "hline": 1.0,
                           "series": [{"name": f"{o} vs {p}", "points": [[n, x] for n, x in pts]}
                                      for _, o, p, pts in mine]}
            divs.append(f'<div class="chart" data-chart="{_e(key)}"></div>')
            for _, o, p, pts in mine:
                n, x = pts[-1]
                rows.append([_e(stage), _e(o), _e(p), f"{n:,}", f"{x:.3g}×"])
        sections.append("<h2>Ratios to peers</h2><p class='note'>Peer time divided by ours on the same "
                        "particle sets (peers: nanoflann, brute force, Eigen's SimplicialLDLT and SparseLU); "
                        "the table gives the largest common N.</p>"
                        + f'<div class="charts">{"".join(divs)}</div>'
                        + _table(["stage", "ours", "peer", "N", "speed-up"], rows))
    else:
        sections.append("<h2>Ratios to peers</h2><p>No stage has both a peer variant and one of ours.</p>")

    bw = ba.bandwidth(latest_map)
    if bw:
        rows = []
        for name, g, stream, frac, _ in bw:
            bar = (f'<span class="bar" style="width:{min(frac, 1.5) * 200:.0f}px"></span> {frac:.0%}'
                   if frac is not None else "no STREAM figure in this run")
            rows.append([_e(name), f"{g:.3g}", f"{stream:.3g}" if stream else "—", bar])
        sections.append("<h2>Bandwidth</h2><p class='note'>Achieved GB/s (bytes the benchmark counts as "
                        "moved, per second) against the STREAM-triad figure the same run measured (the "
                        "machine's limit).</p>"
                        + _table(["benchmark", "GB/s", "STREAM triad GB/s", "fraction of STREAM"], rows))
    else:
        sections.append("<h2>Bandwidth</h2><p>No benchmark reports a bytes/s, bytes_per_second or GB/s counter.</p>")

    if len(runs) >= 1:
        divs = []
        ticks = [[i, r.date_text[:16].replace("T", " ")] for i, r in enumerate(runs)]
        for stage in sorted({m.stage for r in runs for m in r.measurements.values()}):
            names = sorted((n for n in hist if n.split("/")[0] == stage),
                           key=lambda n: (-(latest_map[n][0].n or 0), n))
            series = _history_series(names, hist)
            if not series:
                continue
            key = f"history-{stage}"
            charts[key] = {"title": f"{stage}: history", "xlabel": "run (context date)", "xticks": ticks,
                           "ylabel": "time / time in its first run", "xlog": False, "ylog": True,
                           "hline": 1.0, "series": series}
            divs.append(f'<div class="chart" data-chart="{_e(key)}"></div>')
        change_rows = ba.changes(hist)
        table = ""
        if change_rows:
            table = _table(["benchmark", "previous", "latest", "change"],
                           [[_e(n), _seconds(p), _seconds(l), f"{c:+.1%}"] for n, p, l, c, _ in change_rows],
                           ["bad" if f else ("good" if c < -ba.REGRESSION_FRACTION else "") for *_, c, f in change_rows])
        flagged = sum(1 for *_, f in change_rows if f)
        sections.append("<h2>History of runs</h2><p class='note'>One point per run kept in "
                        "reports/benchmarks/, each benchmark relative to its first run (dashed line = "
                        f"unchanged). Rows in red are more than {ba.REGRESSION_FRACTION:.0%} slower than "
                        f"in the previous run ({flagged} flagged).</p>"
                        + f'<div class="charts">{"".join(divs)}</div>' + table)

    table_rows = []
    for name in sorted(latest_map, key=lambda k: ba.natural_key(latest_map[k][0])):
        m, run = latest_map[name]
        counters = ", ".join(f"{k} = {v:.4g}" for k, v in sorted(m.counters.items()))
        table_rows.append([_e(name), _seconds(m.seconds), str(m.repetitions),
                           f'<div class="wrap">{_e(counters)}</div>',
                           _e(os.path.basename(run.path))])
    sections += details
    sections.append("<h2>Every benchmark (latest measurement)</h2>"
                    + _table(["benchmark", "real time", "repetitions", "counters", "run"], table_rows))

    with open(CHART_JS, encoding="utf-8") as f:
        script = f.read()
    data = json.dumps({"charts": charts}, allow_nan=False).replace("</", "<\\/")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>sphv benchmark dashboard</title>"
            f"<style>{STYLE}</style></head><body>"
            "<h1>sphv benchmark dashboard</h1>"
            f"<p class='note'>Generated by <code>{_e(command)}</code> from {len(runs)} Google Benchmark "
            "JSON run(s) in reports/benchmarks/. Self-contained: no network access.</p>"
            '<p id="render-status" data-state="pending">charts not drawn (JavaScript disabled?)</p>'
            + "\n".join(sections)
            + f'<script id="dashboard-data" type="application/json">{data}</script>'
            + f"<script>{script}</script></body></html>\n")


def write(stage_outputs, out_dir, runs, command):
    page = render(runs, command)
    path = os.path.join(out_dir, "dashboard.html")
    stage_outputs.write_text(path, page)
    return path
