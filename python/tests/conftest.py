"""Shared fixtures: the repository root, the reference file and the `pfaff` CLI binary.

The CLI is the built binary (`PFAFF_BIN`, or `target/release/pfaff`, built with
`cargo build --release --bin pfaff` when missing) so the Python results can be compared with
what the command line writes for the same arguments.
"""

import json
import math
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def reference():
    with open(ROOT / "tests" / "data" / "wmr_reference.json") as f:
        return json.load(f)


@pytest.fixture(scope="session")
def pfaff_bin():
    env = os.environ.get("PFAFF_BIN")
    if env:
        return Path(env)
    exe = ROOT / "target" / "release" / "pfaff"
    if not exe.exists():
        subprocess.run(
            ["cargo", "build", "--release", "--quiet", "--bin", "pfaff"],
            cwd=ROOT,
            check=True,
        )
    return exe


@pytest.fixture(scope="session")
def run_cli(pfaff_bin):
    def run(*args):
        p = subprocess.run(
            [str(pfaff_bin), *map(str, args)], capture_output=True, text=True
        )
        assert p.returncode == 0, p.stderr
        return p.stdout

    return run


def same_float(a, b):
    """Bit-equal, NaN equal to NaN (JSON writes NaN as null)."""
    if a is None:
        a = math.nan
    if b is None:
        b = math.nan
    a, b = float(a), float(b)
    return (math.isnan(a) and math.isnan(b)) or a == b


def read_csv(path):
    """Columns of a CSV as lists of floats (Rust's shortest round-trip text parses exactly)."""
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {h: [float(r[i]) for r in body] for i, h in enumerate(header)}
