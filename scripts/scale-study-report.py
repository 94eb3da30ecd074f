#!/usr/bin/python3
"""The scale study's tables (scripts/scale-study.sh): reads OUT/runs/ and
writes OUT/scale.json and OUT/scale.md, each to a temporary file renamed
into place. Usage: scale-study-report.py OUT LIMIT_SECONDS [MEMORY_LIMIT_GIB|none]"""
import json
import os
import re
import sys

from gnu_time import peak_rss_kib, wall_seconds

FORMAT = 1


def read(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return None


def peak_rss_mb(text):
    kib = peak_rss_kib(text)
    return kib / 1024.0 if kib is not None else None


# What an allocation failure under the study's `ulimit -v` prints: C++'s
# std::bad_alloc (sphv reports it as the solver's failure, exit 3), PETSc's
# PETSC_ERR_MEM, SuiteSparse's "CHOLMOD error: out of memory" (SPQR then
# crashed in spqr_rconvert, exit 139, with SuiteSparse 5.12 at a 1 GiB limit).
OUT_OF_MEMORY = re.compile(r"bad_alloc|[Oo]ut of memory|CHOLMOD_OUT_OF_MEMORY")


def status_of(rc, log):
    if rc == 0:
        return "converged"
    if rc in (124, 137):
        return "timeout"
    if OUT_OF_MEMORY.search(log or ""):
        return "out-of-memory"
    if rc == 3:
        return "not-converged"
    return f"error (exit {rc})"


# Open MPI's handler prints a crash's signal and backtrace as "[host:pid] ...".
MPI_TRACE = re.compile(r"^\[[^\]]+:\d+\]")


def last_error(log):
    """What a run without a report said: the allocation failure if any, else
    the last line that mentions an error, else the last line; never a line
    of Open MPI's crash backtrace (the C library's message, e.g. "double
    free or corruption", comes before it)."""
    lines = [l.strip() for l in (log or "").splitlines() if l.strip() and not MPI_TRACE.match(l)]
    for pick in (lambda l: OUT_OF_MEMORY.search(l), lambda l: "error" in l.lower(), lambda l: True):
        chosen = [l for l in lines if pick(l)]
        if chosen:
            return chosen[-1]
    return ""


def row(runs, stem, limit):
    dim, n, solver = read(os.path.join(runs, stem + ".case")).split()
    r = {"dim": int(dim), "n": int(n), "solver": solver}
    skipped = read(os.path.join(runs, stem + ".skipped"))
    if skipped is not None:  # the linear-growth rule (scale-study.sh)
        r.update({"status": "skipped", "exit": None, "wall_s": None, "peak_rss_mb": None,
                  "message": "predicted past the limit: " + skipped.strip()})
        return r
    rc = int(read(os.path.join(runs, stem + ".rc")).strip())
    time_text = read(os.path.join(runs, stem + ".time"))
    log = read(os.path.join(runs, stem + ".log"))
    r.update({"status": status_of(rc, log), "exit": rc,
              "wall_s": wall_seconds(time_text), "peak_rss_mb": peak_rss_mb(time_text)})
    if r["status"] == "timeout":
        r["wall_s"] = float(limit)
    rep = read(os.path.join(runs, stem + ".json"))
    if rep is not None:
        rep = json.loads(rep)
        r.update({"ran": rep.get("solver"), "selection": rep.get("selection", ""),
                  "iterations": rep.get("iterations"), "backward_error": rep.get("measured"),
                  "assembly_s": rep.get("assembly_seconds"), "setup_s": rep.get("setup_seconds"),
                  "solve_s": rep.get("solve_seconds")})
    else:
        r["message"] = last_error(log)
    qdiff = read(os.path.join(runs, stem + ".qdiff"))
    q = json.loads(qdiff) if qdiff is not None else None
    r.update({"q_vs_direct": q["difference"]["max_relative"] if q else None,
              "q_vs_direct_l2": q["difference"]["l2_relative"] if q else None,
              "direct_reference": q["reference"] if q else None})
    return r


def fmt(x, spec):
    return "" if x is None else format(x, spec)


def markdown(rows, limit, memory_gib):
    memory = f", {memory_gib} GiB of address space" if memory_gib is not None else ""
    out = [f"# The scale study (scripts/scale-study.sh; limit {limit} s{memory} per run)", "",
           "Mirrored boundary, Brookshaw rows, jitter 0.1, h = 2 dx, Wendland C2. A solver runs at a "
           "size only if it converged within the limit at the size before, and is skipped when its "
           "wall time there, scaled linearly in N, already exceeds the limit. Wall time is the whole "
           "process: start-up, reading the particles, the solve and writing. q - q_direct: the "
           "largest relative difference from the reference run's q (the first of cholmod, spqr and "
           "petsc-mumps to converge at that size), fluid mean removed.", "",
           "| dim | N | solver | status | wall s | assembly s | setup s | solve s | iterations "
           "| backward error | max rel. q - q_direct | reference | peak RSS MB |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        status = r["status"] + (f": {r['message']}" if r.get("message") else "")
        solver = r["solver"] + (f" (ran {r['ran']})" if r.get("ran") and r["ran"] != r["solver"] else "")
        out.append(f"| {r['dim']}D | {r['n']} | {solver} | {status.replace('|', chr(92) + '|')} | {fmt(r['wall_s'], '.2f')} "
                   f"| {fmt(r.get('assembly_s'), '.2f')} | {fmt(r.get('setup_s'), '.2f')} "
                   f"| {fmt(r.get('solve_s'), '.2f')} | {fmt(r.get('iterations'), 'd')} "
                   f"| {fmt(r.get('backward_error'), '.1e')} | {fmt(r.get('q_vs_direct'), '.1e')} "
                   f"| {r.get('direct_reference') or ''} | {fmt(r['peak_rss_mb'], '.0f')} |")
    out += ["", "Largest N each solver reached (converged within the limit):", "",
            "| solver | 2D | 3D |", "|---|---|---|"]
    for s in dict.fromkeys(r["solver"] for r in rows):
        best = {}
        for d in (2, 3):
            ok = [r["n"] for r in rows if r["solver"] == s and r["dim"] == d and r["status"] == "converged"]
            tried = any(r["solver"] == s and r["dim"] == d for r in rows)
            best[d] = str(max(ok)) if ok else ("none" if tried else "")
        out.append(f"| {s} | {best[2]} | {best[3]} |")
    return "\n".join(out) + "\n"


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    out, limit = sys.argv[1], int(sys.argv[2])
    memory_gib = int(sys.argv[3]) if len(sys.argv) == 4 and sys.argv[3] != "none" else None
    runs = os.path.join(out, "runs")
    stems = sorted(f[:-5] for f in os.listdir(runs) if f.endswith(".case"))
    rows = [row(runs, s, limit) for s in stems]
    # Runs in the order they ran: dimension, size, then the solvers' order.
    mtime = {s: os.path.getmtime(os.path.join(runs, s + ".case")) for s in stems}
    rows = [r for _, r in sorted(zip((mtime[s] for s in stems), rows), key=lambda t: t[0])]
    rows.sort(key=lambda r: (r["dim"], r["n"]))
    write_atomically(os.path.join(out, "scale.json"),
                     json.dumps({"format": FORMAT, "limit_s": limit, "memory_limit_gib": memory_gib,
                                 "rows": rows}, indent=2) + "\n")
    table = markdown(rows, limit, memory_gib)
    write_atomically(os.path.join(out, "scale.md"), table)
    print(table, end="")


if __name__ == "__main__":
    main()
