#!/usr/bin/env python3
"""Record the outputs of a pfaff binary as test fixtures (tests/data/recorded/).

Written for issue 17 ("one robot interface"): before the three simulation stacks were replaced by
one runner, this script recorded what the old binary wrote, so that tests/it/recorded.rs can show
the new code reproduces it to 1e-12 relative. The fixtures in the repository were made by the
binary of commit 709cd5f (`cargo build --release`, then
`python3 scripts/record_outputs.py --pfaff target/release/pfaff`).

What is recorded, each with its default seed (noise seed 1) unless a sweep:
  * `pfaff paper`: paper-text and paper-figure x afl and robust-afl (four 140-s runs);
  * `pfaff simulate --robot car | trailers-3 | mobile-manipulator`;
  * `pfaff sweep --robot R --seed-count 3 --t-end 25` for paper-wmr, car, trailers-3 and the
    mobile manipulator (seeds 0, 1, 2).

Each run's `summary.json` is kept whole; its `trajectory.csv` keeps the header, every
`--every`-th row (default 20) and the last row — every row depends on the rows before it through
the closed loop, so a change anywhere shows in the rows kept. Sweeps are kept whole.
"""

import argparse
import csv
import pathlib
import shutil
import subprocess
import sys
import tempfile


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def thin(src, dst, every):
    with open(src, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    keep = [r for i, r in enumerate(body) if i % every == 0 or i == len(body) - 1]
    dst.parent.mkdir(parents=True, exist_ok=True)
    with open(dst, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["row"] + header)
        for i, r in enumerate(body):
            if i % every == 0 or i == len(body) - 1:
                w.writerow([i] + r)
    return len(body), len(keep)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pfaff", required=True, help="the pfaff binary to record")
    ap.add_argument("--out", default="tests/data/recorded")
    ap.add_argument("--every", type=int, default=20)
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="pfaff-record-"))
    b = a.pfaff
    run([b, "paper", "--out", str(tmp / "paper")])
    runs = {}
    for s in ["paper-text", "paper-figure"]:
        for c in ["afl", "robust-afl"]:
            runs[f"{s}_{c}"] = tmp / "paper" / s / c
    for r in ["car", "trailers-3", "mobile-manipulator"]:
        run([b, "simulate", "--robot", r, "--out", str(tmp / r)])
        runs[r] = tmp / r
    for name, d in runs.items():
        n, k = thin(d / "trajectory.csv", out / name / "trajectory.csv", a.every)
        shutil.copy(d / "summary.json", out / name / "summary.json")
        print(f"{name}: {k} of {n} rows", file=sys.stderr)
    for r in ["paper-wmr", "car", "trailers-3", "mobile-manipulator"]:
        d = out / f"sweep_{r}"
        d.mkdir(parents=True, exist_ok=True)
        run([b, "sweep", "--robot", r, "--seed-count", "3", "--t-end", "25", "--out", str(tmp / "sweep" / r)])
        for f in (tmp / "sweep" / r).iterdir():
            shutil.copy(f, d / f.name)
    shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
