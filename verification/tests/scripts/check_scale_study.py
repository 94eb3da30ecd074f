#!/usr/bin/python3
"""Checks scripts/scale-study.sh's output from the smoke run (scale_study.cmake):
usage: check_scale_study.py OUT. Every expectation comes from the study's rules
(a solver is tried at a size only after it converged at the one before) and
from independent solves (an iterative q against cholmod's, to 1e-6)."""
import json
import os
import sys

out = sys.argv[1]
doc = json.load(open(os.path.join(out, "scale.json")))
assert doc["format"] == 1, doc["format"]
rows = {(r["dim"], r["n"], r["solver"]): r for r in doc["rows"]}
expected = {(2, 400, "cholmod"), (2, 400, "cgnr"), (2, 400, "cg"),
            (2, 900, "cholmod"), (2, 900, "cgnr"), (3, 512, "cholmod"), (3, 512, "cgnr"), (3, 512, "cg")}
assert set(rows) == expected, f"runs {sorted(rows)} != {sorted(expected)}"
for key, r in rows.items():
    if key[2] == "cg":
        # cg refuses the mirror's non-symmetric rows, so it is not tried at 900.
        assert r["status"] != "converged" and r["exit"] == 3, r
        assert "symmetric" in r["message"], r["message"]
        continue
    assert r["status"] == "converged", r
    assert r["backward_error"] <= 1e-12, r
    assert r["wall_s"] > 0 and r["peak_rss_mb"] > 0, r
    if key[2] == "cgnr":
        assert r["direct_reference"] == "cholmod", r
        assert r["q_vs_direct"] < 1e-6 and r["q_vs_direct_l2"] < 1e-6, r
    else:
        assert r["q_vs_direct"] is None, r  # cholmod is the reference
md = open(os.path.join(out, "scale.md")).read()
assert "| cg | none | none |" in md, md
assert "| cgnr | 900 | 512 |" in md, md
assert not any(f.endswith(".tmp") for f in os.listdir(out)), os.listdir(out)
print(f"scale study: {len(rows)} runs as expected")
