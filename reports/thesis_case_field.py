#!/usr/bin/python3
"""The thesis's test case (method.md §4, the paper's Fig. 4-5) through sphv's
public command line, as a per-particle CSV for the report's quiver plots:

    /usr/bin/python3 reports/thesis_case_field.py --sphv build/release/verification/sphv \\
        --out DIR/thesis-case-velocity.csv

19 x 19 cell-centred fluid particles on [0,1]^2 (dx = 1/19), the boundary band
of width h = 0.2, poly6; w = (0.5, 0) on the fluid particles inside the
central 0.2 x 0.2 square, 0 elsewhere. It runs `sphv layout`, adds w as the
particle file's u, v columns, runs `sphv project` (the thesis's difference
Laplacian and CGNR unless told otherwise) and writes x, y, kind, w_x, w_y,
v_x, v_y, q, div_before, div_after (atomically). The solve report is kept
next to it (`.json`).
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sphv_reports.atomic_output import StagedOutputs  # noqa: E402

# method.md §4: "361 fluid particles (a 19 x 19 lattice), h = 0.2, ... the central
# 0.2 x 0.2 square, where w = (0.5, 0)"; the unit square with a cell-centred lattice.
CELLS = 19
H = 0.2
KERNEL = "poly6"
BLOCK_HALF_WIDTH = 0.1
BLOCK_CENTRE = (0.5, 0.5)
BLOCK_VELOCITY = (0.5, 0.0)


def run(cmd):
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"thesis_case_field.py: `{' '.join(cmd)}` failed (exit {proc.returncode}):\n{proc.stderr}")
    return proc


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(l for l in f if not l.lstrip().startswith("#")))


def in_block(x, y):
    return abs(x - BLOCK_CENTRE[0]) < BLOCK_HALF_WIDTH and abs(y - BLOCK_CENTRE[1]) < BLOCK_HALF_WIDTH


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sphv", required=True, help="the sphv binary")
    p.add_argument("--out", required=True, help="the CSV to write")
    p.add_argument("--laplacian", default="difference", choices=("difference", "brookshaw"))
    p.add_argument("--solver", default="cgnr")
    args = p.parse_args()
    with tempfile.TemporaryDirectory(prefix="sphv-thesis-case-") as tmp:
        layout = os.path.join(tmp, "layout.csv")
        run([args.sphv, "layout", "--dx", repr(1.0 / CELLS), "--band", repr(H), "--kernel", KERNEL,
             "--h", repr(H), "--out", layout])
        particles = read_csv(layout)
        fluid = [r for r in particles if r.get("kind", "fluid") in ("fluid", "0")]
        if len(fluid) != CELLS * CELLS:
            sys.exit(f"thesis_case_field.py: sphv layout gave {len(fluid)} fluid particles, "
                     f"expected {CELLS * CELLS}")
        with_w = os.path.join(tmp, "particles.csv")
        columns = list(particles[0].keys()) + ["u", "v"]
        w = []
        with open(with_w, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=columns)
            writer.writeheader()
            for r in particles:
                is_fluid = r.get("kind", "fluid") in ("fluid", "0")
                moving = is_fluid and in_block(float(r["x"]), float(r["y"]))
                w.append(BLOCK_VELOCITY if moving else (0.0, 0.0))
                writer.writerow({**r, "u": repr(w[-1][0]), "v": repr(w[-1][1])})
        result = os.path.join(tmp, "result.csv")
        report = os.path.join(tmp, "report.json")
        run([args.sphv, "project", "--particles", with_w, "--kernel", KERNEL, "--h", repr(H),
             "--laplacian", args.laplacian, "--solver", args.solver, "--out", result, "--report", report])
        rows = read_csv(result)
        if len(rows) != len(particles):
            sys.exit(f"thesis_case_field.py: sphv project wrote {len(rows)} rows for {len(particles)} particles")
        out_columns = ("x", "y", "kind", "w_x", "w_y", "v_x", "v_y", "q", "div_before", "div_after")
        lines = [",".join(out_columns)]
        for r, particle, wi in zip(rows, particles, w):
            kind = "fluid" if particle.get("kind", "fluid") in ("fluid", "0") else "boundary"
            lines.append(",".join([r["x"], r["y"], kind, repr(wi[0]), repr(wi[1]), r["v_x"], r["v_y"],
                                   r["q"], r["div_before"], r["div_after"]]))
        stage = StagedOutputs()
        stage.write_text(args.out, "\n".join(lines) + "\n")
        with open(report, encoding="utf-8") as f:
            stage.write_text(os.path.splitext(args.out)[0] + ".json", f.read())
        stage.commit()
    print(f"wrote {os.path.abspath(args.out)}")


if __name__ == "__main__":
    main()
