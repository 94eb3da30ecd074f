#!/usr/bin/python3
"""The scale study's run statuses (scripts/scale-study-report.py), on runs
written here: an exit status and a log per run, as scale-study.sh leaves
them. The expected statuses are the rules of docs/formats.md §11 (a timeout
by timeout's exit status; out of memory when the log names an allocation
failure, whatever the exit status; exit 3 otherwise not converged).
usage: check_scale_statuses.py REPORT_SCRIPT WORK_DIR"""
import json
import os
import shutil
import subprocess
import sys

report, work = sys.argv[1], sys.argv[2]
runs = os.path.join(work, "runs")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(runs)
cases = {  # solver: (exit status, log, expected status)
    "a": (0, "", "converged"),
    "b": (3, "sphv: error: solver gmres did not converge (max-iterations)", "not-converged"),
    "c": (3, "sphv: error: solver spqr did not converge (numerical-issue): std::bad_alloc", "out-of-memory"),
    "d": (139, "CHOLMOD error: out of memory. file: ../Core/cholmod_memory.c line: 360", "out-of-memory"),
    "e": (1, "[0]PETSC ERROR: Out of memory. This could be due to allocating", "out-of-memory"),
    "f": (124, "", "timeout"),
    "g": (137, "", "timeout"),
    "h": (1, "sphv: error: cannot read P.csv", "error (exit 1)"),
    "i": (134, "double free or corruption (!prev)\n[vm:13937] *** Process received signal ***\n"
               "[vm:13937] Signal: Aborted (6)\n[vm:13937] *** End of error message ***", "error (exit 134)"),
}
messages = {  # what a run without a report is summed up by
    "c": "sphv: error: solver spqr did not converge (numerical-issue): std::bad_alloc",
    "d": "CHOLMOD error: out of memory. file: ../Core/cholmod_memory.c line: 360",
    "h": "sphv: error: cannot read P.csv",
    "i": "double free or corruption (!prev)",
}
for s, (rc, log, _) in cases.items():
    stem = os.path.join(runs, f"2d-100-{s}")
    for ext, text in (("case", f"2 100 {s}\n"), ("rc", f"{rc}\n"), ("log", log + "\n"),
                      ("time", "Elapsed (wall clock) time (h:mm:ss or m:ss): 0:01.50\n")):
        with open(f"{stem}.{ext}", "w") as f:
            f.write(text)
subprocess.run([sys.executable, report, work, "60", "8"], check=True, stdout=subprocess.DEVNULL)
doc = json.load(open(os.path.join(work, "scale.json")))
assert doc["memory_limit_gib"] == 8 and doc["limit_s"] == 60, doc
got = {r["solver"]: r["status"] for r in doc["rows"]}
want = {s: c[2] for s, c in cases.items()}
assert got == want, f"{got} != {want}"
said = {r["solver"]: r.get("message") for r in doc["rows"]}
assert all(said[s] == m for s, m in messages.items()), said
timeouts = [r for r in doc["rows"] if r["status"] == "timeout"]
assert all(r["wall_s"] == 60.0 for r in timeouts), timeouts  # the limit, not time's 1.5 s
others = [r for r in doc["rows"] if r["status"] != "timeout"]
assert all(r["wall_s"] == 1.5 for r in others), others  # GNU time's 0:01.50 (scripts/gnu_time.py)
assert "8 GiB of address space" in open(os.path.join(work, "scale.md")).read()
print(f"scale study statuses: {len(cases)} as expected")
