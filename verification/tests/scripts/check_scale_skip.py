#!/usr/bin/python3
"""Checks the scale study's linear-growth rule (scripts/scale-study.sh) from
a run at 400 and 10^6 particles with a 30 s limit (scale_study.cmake): a
solver whose wall time at 400, scaled by 10^6 / 400 = 2500, exceeds 30 s
(any run above 12 ms) is skipped at 10^6, not run, and no 10^6 layout is
made. usage: check_scale_skip.py OUT"""
import json
import os
import sys

out = sys.argv[1]
rows = {(r["dim"], r["n"]): r for r in json.load(open(os.path.join(out, "scale.json")))["rows"]}
assert set(rows) == {(2, 400), (2, 1000000)}, sorted(rows)
small, big = rows[(2, 400)], rows[(2, 1000000)]
assert small["status"] == "converged" and small["wall_s"] > 0.012, small
assert big["status"] == "skipped" and big["exit"] is None and big["wall_s"] is None, big
predicted = small["wall_s"] * 1000000 / 400
assert f"= {predicted:.0f} s > the 30 s limit" in big["message"], (big["message"], predicted)
assert not os.path.exists(os.path.join(out, "runs", "2d-1000000-cholmod.log")), "it ran"
assert "| 2D | 1000000 | cholmod | skipped: predicted past the limit" in open(os.path.join(out, "scale.md")).read()
print(f"scale study: cholmod skipped at 10^6 (predicted {predicted:.0f} s)")
