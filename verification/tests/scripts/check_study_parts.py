#!/usr/bin/env python3
"""A study run in parts gives one run's tables (docs/formats.md §4.3).

Usage: check_study_parts.py SPHV WORKDIR shards|ranks [MPIEXEC]

  shards: `--shard 1/2`, `--shard 2/2`, then `--merge`, against one run;
  ranks:  `MPIEXEC -n 2 sphv verify`, against one run.
Both on the quick study. results.csv must be byte-identical (cmp), and
results.json equal once the provenance that records how it ran (build.time,
run.seconds, run.geometry_seconds, run.case_seconds, run.shards, run.ranks) is
removed.
"""
import filecmp
import json
import os
import re
import shutil
import subprocess
import sys


def fail(msg):
    print("check_study_parts: " + msg, file=sys.stderr)
    sys.exit(1)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr[-2000:]}")
    return p


def expect_parts_profile(out, where):
    # --profile on a merged run shows each part's time and the merge's.
    line = re.search(r"parts \(ranks or shards\): ([0-9.]+) s, ([0-9.]+) s each, .* rank 0: ([0-9.]+) s", out)
    if not line:
        fail(f"{where} --profile shows no line of the two parts' times:\n{out[-2000:]}")


def without_provenance(path):
    j = json.load(open(path))
    j["build"].pop("time", None)
    for k in ("seconds", "shards", "ranks", "geometry_seconds", "case_seconds"):
        j["run"].pop(k, None)
    return j


def main():
    sphv, work, mode = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    os.chdir(work)
    quick = [sphv, "verify", "--study", "quick", "--quiet"]
    run(quick + ["--out", "one"])
    if mode == "shards":
        run(quick + ["--shard", "1/2", "--out", "part1"])
        run(quick + ["--shard", "2/2", "--out", "part2"])
        # The parts are real parts: neither holds every case.
        for p in ("part1", "part2"):
            n = len(json.load(open(f"{p}/shard.json"))["cases"])
            if not 0 < n < json.load(open(f"{p}/shard.json"))["study_cases"]:
                fail(f"{p} holds {n} cases")
        p = run(quick + ["--merge", "part2", "part1", "--check", "--profile", "--out", "whole"])
        expect_parts_profile(p.stdout, "--merge")
    elif mode == "ranks":
        p = run([sys.argv[4], "-n", "2"] + quick + ["--check", "--profile", "--out", "whole"])
        expect_parts_profile(p.stdout, "mpirun -n 2")
        if json.load(open("whole/results.json"))["run"].get("ranks") != 2:
            fail("results.json's run does not record 2 ranks")
    else:
        fail("mode must be shards or ranks")
    if not filecmp.cmp("one/results.csv", "whole/results.csv", shallow=False):
        fail("results.csv differs from the one-process run's")
    if without_provenance("one/results.json") != without_provenance("whole/results.json"):
        fail("results.json differs from the one-process run's beyond the provenance")
    print(f"check_study_parts: {mode}: results.csv byte-identical, results.json equal but for provenance")


if __name__ == "__main__":
    main()
