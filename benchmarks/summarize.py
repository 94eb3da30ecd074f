#!/usr/bin/python3
"""Summary of one benchmarks/run.sh run (targets, README table).

Reads DIR/bench_*.json (Google Benchmark JSON, the median of the
repetitions): one file per binary and thread count, bench_<name>-<T>t.json,
or an older single file per binary, bench_<name>.json. A file's thread count
is the one the dashboard uses (reports/sphv_reports/benchmark_runs.py:
context omp_num_threads, else omp_max_threads, else the -<T>t suffix).
Writes DIR/summary.json and prints the README's performance table as
Markdown, one table per thread count, and the parallel speedups. Every figure
is computed here from the JSON; nothing is typed in.

    /usr/bin/python3 benchmarks/summarize.py reports/benchmarks

Scaling exponent p of t ∝ N^p: reports/sphv_reports/scaling_fit.py, the fit
the dashboard uses too (the rule for which N count is written there).

Clock: --clock auto (default) uses CPU time for 1-thread files and wall time
for the others. On ONE thread CPU time is the work itself and stays right
when other jobs load the machine, which wall time does not; with several
threads only wall time shows what they achieve (Google Benchmark's CPU time
counts the main thread only). --clock real / cpu force one clock. Rate
counters (bytes/s, pairs/s; per wall second) are rescaled to the clock.
Parallel speedups always compare wall times (time at 1 thread / time at T).
"""
import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "reports"))
from sphv_reports.benchmark_runs import run_threads  # noqa: E402
from sphv_reports.scaling_fit import FIT_MIN_N, fit_exponent  # noqa: E402

MILLION = 1_000_000      # "N = 10^6" rows of the targets (2D)
TARGET_KD_RATIO = 3.0    # cell list at least 3x faster than nanoflann, at every thread count
TARGET_CELL_SPEEDUP = 1.7  # cell list from 1 to 2 threads
TARGET_BW_FACTOR = 3.0   # each operator within 3x of the bandwidth bound
TARGET_ASSEMBLY_S = 1.0  # assembly of the 10^6 system under 1 s
TARGET_NL_BYTES = 200e6  # neighbour lists of 10^6 particles under 200 MB
# Operator stages that are yardsticks, not operators (bench_operators.cpp: RowGather, the basic
# gradient's loop without its arithmetic): listed with the operators, left out of their target.
YARDSTICK_STAGES = ("RowGather",)
TIME_UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def load_file(path, runs):
    """Adds {(stage, variant, n): entry} of one file to runs, medians preferred."""
    plain = {}
    for b in json.loads(path.read_text())["benchmarks"]:
        parts = b.get("run_name", b["name"]).split("/")
        if parts[-1] == "real_time":
            parts = parts[:-1]
        if len(parts) != 3 or b.get("error_occurred") or not parts[2].isdigit():
            continue
        key = (parts[0], parts[1], int(parts[2]))
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                runs[key] = b
        else:
            plain.setdefault(key, b)
    for key, b in plain.items():
        runs.setdefault(key, b)


def load(dirpath):
    """({threads: {(stage, variant, n): entry}}, {file stem: context})."""
    by_threads, contexts = {}, {}
    for path in sorted(Path(dirpath).glob("bench_*.json")):
        data = json.loads(path.read_text())
        context = data.get("context", {})
        contexts[path.stem] = context
        load_file(path, by_threads.setdefault(run_threads(context, str(path)), {}))
    return by_threads, contexts


class Clock:
    def __init__(self, field):
        self.field = field  # "real_time" or "cpu_time"

    def seconds(self, b):
        return b[self.field] * TIME_UNIT_SECONDS[b["time_unit"]]

    def rate(self, b, key):
        """A rate counter (per real second, UseRealTime) per second of this clock."""
        return b[key] * b["real_time"] / b[self.field]


def neighbor_rows(runs, clock):
    rows = []
    for dim in ("2D", "3D"):
        stage = "Neighbors" + dim
        for n in sorted({k[2] for k in runs if k[0] == stage}):
            cell, kd = runs.get((stage, "CellList", n)), runs.get((stage, "KdTree", n))
            brute = runs.get((stage, "BruteForce", n))
            if not cell:
                continue
            row = {"stage": stage, "n": n, "cell_list_s": clock.seconds(cell),
                   "nl_bytes": cell["nl_bytes"], "peak_heap_bytes": cell["peak_heap_bytes"],
                   "pairs_per_particle": cell["pairs_per_particle"]}
            if kd:
                row["kdtree_s"] = clock.seconds(kd)
                row["kdtree_over_cell_list"] = clock.seconds(kd) / clock.seconds(cell)
            if brute:
                row["brute_force_over_cell_list"] = clock.seconds(brute) / clock.seconds(cell)
            rows.append(row)
    return rows


def operator_rows(runs, clock, dram_bw):
    op_stages = tuple(f"{op}{dim}" for op in ("Density", "DensityGradient", "Gradient",
                                             "Laplacian", "Divergence", "GradientKept",
                                             "LaplacianKept", "DivergenceKept",
                                             "VectorLaplacian") + YARDSTICK_STAGES
                      for dim in ("2D", "3D"))
    rows = []
    for (stage, variant, n), b in sorted(runs.items()):
        if stage not in op_stages or n != max(k[2] for k in runs if k[0] == stage):
            continue
        row = {"operator": f"{stage}/{variant}", "n": n, "time_s": clock.seconds(b),
               "bytes_per_call": b["bytes_per_call"], "bytes_per_s": clock.rate(b, "bytes/s"),
               "pair_model_bytes_per_s": clock.rate(b, "pair_model_bytes/s"),
               "peak_heap_bytes": b["peak_heap_bytes"]}
        if dram_bw:
            row["fraction_of_stream"] = clock.rate(b, "bytes/s") / dram_bw
            row["time_over_bandwidth_bound"] = clock.seconds(b) / (b["bytes_per_call"] / dram_bw)
        rows.append(row)
    return rows


def summarize_threads(runs, clock):
    """Everything summary.json holds for the runs of one thread count."""
    families = {}
    for (stage, variant, n), b in runs.items():
        families.setdefault((stage, variant), []).append((n, clock.seconds(b)))
    out = {"clock": clock.field, "scaling_exponents": {}, "assembly": [], "solvers": []}
    for (stage, variant), pts in sorted(families.items()):
        fit = fit_exponent(pts)
        if fit is not None:
            out["scaling_exponents"][f"{stage}/{variant}"] = round(fit.exponent, 3)
    out["neighbors"] = neighbor_rows(runs, clock)
    streams = sorted((n, b) for (s, v, n), b in runs.items() if s == "Stream")
    out["stream"] = [{"elements": n, "array_bytes": b["array_bytes"],
                      "bytes_per_s": clock.rate(b, "bytes/s")} for n, b in streams]
    out["dram_bytes_per_s"] = clock.rate(streams[-1][1], "bytes/s") if streams else None
    out["operators"] = operator_rows(runs, clock, out["dram_bytes_per_s"])
    for (stage, variant, n), b in sorted(runs.items()):
        if stage.startswith(("Assembly", "Setup")):
            out["assembly"].append({"stage": f"{stage}/{variant}", "n": n,
                                    "time_s": clock.seconds(b), "matrix_bytes": b["matrix_bytes"],
                                    "peak_heap_bytes": b["peak_heap_bytes"]})
        elif stage in ("Solve2D", "Solve3D"):
            out["solvers"].append({"solver": f"{stage}/{variant}", "n": n, "time_s": clock.seconds(b),
                                   "iterations": b["iterations"], "converged": bool(b["converged"]),
                                   "residual": b["residual"], "normal_residual": b["normal_residual"],
                                   "peak_heap_bytes": b["peak_heap_bytes"]})
    return out


def parallel_speedups(by_threads):
    """Wall time at the lowest thread count / at each higher one, per family, at the largest N
    measured at both (the dashboard's rule, reports/sphv_reports/benchmark_analysis.py)."""
    counts = sorted(by_threads)
    wall = Clock("real_time")
    out = []
    for t in counts[1:]:
        base, other = by_threads[counts[0]], by_threads[t]
        for stage, variant in sorted({(s, v) for s, v, _ in base}):
            common = [n for s, v, n in base if (s, v) == (stage, variant) and (s, v, n) in other]
            if not common:
                continue
            n = max(common)
            t0, t1 = wall.seconds(base[(stage, variant, n)]), wall.seconds(other[(stage, variant, n)])
            out.append({"family": f"{stage}/{variant}", "n": n, "base_threads": counts[0],
                        "threads": t, "base_s": t0, "s": t1, "speedup": t0 / t1})
    return out


def targets(summary):
    """The targets the benchmarks track (the README's table), per thread count where timed."""
    out = {}
    for t, s in summary["by_threads"].items():
        nb = [r for r in s["neighbors"] if r["stage"] == "Neighbors2D" and r["n"] == MILLION]
        if nb and "kdtree_over_cell_list" in nb[0]:
            ratio = nb[0]["kdtree_over_cell_list"]
            out.setdefault("cell_list_vs_nanoflann_2d_1e6", {})[f"{t}t"] = {
                "ratio": ratio, "target": TARGET_KD_RATIO, "met": ratio >= TARGET_KD_RATIO}
            out.setdefault("neighbor_list_bytes_2d_1e6", {
                "bytes": nb[0]["nl_bytes"], "target": TARGET_NL_BYTES,
                "met": nb[0]["nl_bytes"] < TARGET_NL_BYTES})
        ops = [r for r in s["operators"] if r["n"] == MILLION and "time_over_bandwidth_bound" in r
               and r["operator"].split("/")[0][:-2] not in YARDSTICK_STAGES]
        if ops:
            out.setdefault("operators_within_3x_of_bandwidth_bound_1e6", {})[f"{t}t"] = {
                r["operator"]: {"time_over_bound": r["time_over_bandwidth_bound"],
                                "met": r["time_over_bandwidth_bound"] <= TARGET_BW_FACTOR} for r in ops}
        asm = [r for r in s["assembly"] if r["stage"] == "Assembly2D/difference" and r["n"] == MILLION]
        if asm:
            out.setdefault("assembly_2d_1e6", {})[f"{t}t"] = {
                "time_s": asm[0]["time_s"], "target_s": TARGET_ASSEMBLY_S,
                "met": asm[0]["time_s"] < TARGET_ASSEMBLY_S}
    for r in summary["parallel_speedup"]:
        if r["family"] == "Neighbors2D/CellList" and r["n"] == MILLION and r["threads"] == 2:
            out["cell_list_speedup_1_to_2_threads_2d_1e6"] = {
                "speedup": r["speedup"], "target": TARGET_CELL_SPEEDUP,
                "met": r["speedup"] >= TARGET_CELL_SPEEDUP}
    return out


def main(dirpath, clock_choice):
    by_threads, contexts = load(dirpath)
    if not by_threads:
        sys.exit(f"summarize.py: no bench_*.json in {dirpath}")
    summary = {"context": contexts, "fit_min_n": FIT_MIN_N, "threads": sorted(by_threads),
               "by_threads": {}, "parallel_speedup": parallel_speedups(by_threads)}
    for t in sorted(by_threads):
        field = {"real": "real_time", "cpu": "cpu_time"}.get(clock_choice) or (
            "cpu_time" if t == 1 else "real_time")
        summary["by_threads"][str(t)] = summarize_threads(by_threads[t], Clock(field))
    summary["targets"] = targets(summary)
    out = Path(dirpath) / "summary.json"
    tmp = out.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
    tmp.replace(out)
    for t, s in summary["by_threads"].items():
        print_markdown(t, s)
    print_speedups(summary["parallel_speedup"])
    print("\nTargets: " + json.dumps(summary["targets"], indent=1))


def mb(x):
    return f"{x / 1e6:.1f} MB"


def print_markdown(threads, s):
    exps = s["scaling_exponents"]
    print(f"\n{threads} thread(s); times: {s['clock']} (median of the repetitions)")
    print("\n| stage | N | time | vs peer / bound | memory | exponent p (t ~ N^p) |")
    print("|---|---|---|---|---|---|")
    for r in s["neighbors"]:
        if r["n"] == max(x["n"] for x in s["neighbors"] if x["stage"] == r["stage"]):
            ratio = r.get("kdtree_over_cell_list", float("nan"))
            print(f"| {r['stage']} cell list | {r['n']:,} | {r['cell_list_s'] * 1e3:.0f} ms | "
                  f"nanoflann {ratio:.2f}x slower | list {mb(r['nl_bytes'])}, "
                  f"peak {mb(r['peak_heap_bytes'])} | {exps.get(r['stage'] + '/CellList', 'n/a')} "
                  f"(k-d tree {exps.get(r['stage'] + '/KdTree', 'n/a')}) |")
    for r in s["operators"]:
        frac = r.get("fraction_of_stream", float("nan"))
        print(f"| {r['operator']} | {r['n']:,} | {r['time_s'] * 1e3:.1f} ms | "
              f"{r['bytes_per_s'] / 1e9:.1f} GB/s = {frac:.2f} of STREAM; "
              f"{r.get('time_over_bandwidth_bound', float('nan')):.1f}x the bound | "
              f"peak {mb(r['peak_heap_bytes'])} | {exps.get(r['operator'], 'n/a')} |")
    for r in s["assembly"]:
        if r["n"] == max(x["n"] for x in s["assembly"] if x["stage"] == r["stage"]):
            print(f"| {r['stage']} | {r['n']:,} | {r['time_s'] * 1e3:.0f} ms | | "
                  f"matrix {mb(r['matrix_bytes'])}, peak {mb(r['peak_heap_bytes'])} | "
                  f"{exps.get(r['stage'], 'n/a')} |")
    for r in s["solvers"]:
        if r["n"] == max(x["n"] for x in s["solvers"] if x["solver"] == r["solver"]):
            print(f"| {r['solver']} | {r['n']:,} | {r['time_s']:.2f} s | "
                  f"{r['iterations']:.0f} it, converged {r['converged']}, "
                  f"res {r['residual']:.2e}, normal res {r['normal_residual']:.1e} | "
                  f"peak {mb(r['peak_heap_bytes'])} | {exps.get(r['solver'], 'n/a')} |")
    if s["stream"]:
        print("\nSTREAM triad: " + ", ".join(
            f"{x['array_bytes'] / 2**20:.0f} MiB/array {x['bytes_per_s'] / 1e9:.1f} GB/s"
            for x in s["stream"]))


def print_speedups(rows):
    if not rows:
        return
    print("\nParallel speedup (wall time, largest N measured at both thread counts)")
    print("\n| family | N | threads | time | time | speedup |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['family']} | {r['n']:,} | {r['base_threads']} → {r['threads']} | "
              f"{r['base_s'] * 1e3:.1f} ms | {r['s'] * 1e3:.1f} ms | {r['speedup']:.2f}x |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="directory of bench_*.json (reports/benchmarks)")
    ap.add_argument("--clock", choices=("auto", "real", "cpu"), default="auto")
    args = ap.parse_args()
    main(args.dir, args.clock)
