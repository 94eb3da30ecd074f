#!/usr/bin/python3
"""Runs' q against the reference run's q, for the scale study
(scripts/scale-study.sh): the measure of sphv project's direct_check,
|q - q_ref| / |q_ref| in the max norm and the 2-norm over the fluid
particles, the fluid mean removed from both (docs/formats.md §11). The
particles and the reference are read once for all the runs of a size.
Usage: scale-study-compare.py PARTICLES.csv REF_SOLVER REF.csv RESULT.csv QDIFF [RESULT.csv QDIFF ...]
Writes each QDIFF (to a temporary file, renamed) as
{"reference": REF_SOLVER, "difference": {"max_relative": ..., "l2_relative": ...}}."""
import csv
import json
import os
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
    if len(sys.argv) < 6 or len(sys.argv) % 2 != 0:
        sys.exit(__doc__)
    particles, ref_solver, ref_csv = sys.argv[1:4]
    fluid = np.array([r["kind"] == "fluid" for r in rows(particles)])
    ref = fluid_q(ref_csv, fluid)
    dmax, dl2 = np.abs(ref).max(), np.linalg.norm(ref)
    for result, qdiff in zip(sys.argv[4::2], sys.argv[5::2]):
        d = fluid_q(result, fluid) - ref
        doc = {"reference": ref_solver,
               "difference": {"max_relative": float(np.abs(d).max() / (dmax if dmax > 0 else 1.0)),
                              "l2_relative": float(np.linalg.norm(d) / (dl2 if dl2 > 0 else 1.0))}}
        with open(qdiff + ".tmp", "w") as f:
            f.write(json.dumps(doc) + "\n")
        os.replace(qdiff + ".tmp", qdiff)


if __name__ == "__main__":
    main()
