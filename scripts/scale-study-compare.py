#!/usr/bin/python3
"""One run's q against the reference run's q, for the scale study
(scripts/scale-study.sh): the measure of sphv project's direct_check,
|q - q_ref| / |q_ref| in the max norm and the 2-norm over the fluid
particles, the fluid mean removed from both (docs/formats.md §11).
Usage: scale-study-compare.py PARTICLES.csv REFERENCE.csv RUN.csv
Prints {"max_relative": ..., "l2_relative": ...} as JSON."""
import csv
import json
import sys

import numpy as np


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def fluid_q(result, fluid):
    q = np.array([float(r["q"]) for r in rows(result)])
    if q.size != fluid.size:
        sys.exit(f"scale-study-compare.py: {result} has {q.size} rows for {fluid.size} particles")
    q = q[fluid]
    return q - q.mean()


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    fluid = np.array([r["kind"] == "fluid" for r in rows(sys.argv[1])])
    ref, run = fluid_q(sys.argv[2], fluid), fluid_q(sys.argv[3], fluid)
    d = run - ref
    dmax, dl2 = np.abs(ref).max(), np.linalg.norm(ref)
    print(json.dumps({"max_relative": float(np.abs(d).max() / (dmax if dmax > 0 else 1.0)),
                      "l2_relative": float(np.linalg.norm(d) / (dl2 if dl2 > 0 else 1.0))}))


if __name__ == "__main__":
    main()
