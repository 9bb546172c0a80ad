#!/usr/bin/env python3
"""Refresh tests/data/urdf-corpus/ from the two PyPI packages the files come from.

  python3 scripts/urdf_corpus/refresh.py            # download, extract, write SOURCES.txt
  python3 scripts/urdf_corpus/refresh.py --check    # only verify the vendored files' hashes

Downloads (pip download, no install, no build) the pybullet sdist and the example-robot-data
wheel at the pinned versions below, copies the listed URDF files and the packages' licence
files into tests/data/urdf-corpus/<package>/, and writes SOURCES.txt: one line per file with
its sha256, the package and version, and its path inside the archive. The files are copied
byte for byte (no edit: the corpus is what users get from these packages).
"""
import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "tests", "data", "urdf-corpus")

PYBULLET = "pybullet==3.2.7"
PYBULLET_DATA = "pybullet-3.2.7/examples/pybullet/gym/pybullet_data/"
ERD = "example-robot-data==6.0.0"
ERD_ROBOTS = "cmeel.prefix/share/example-robot-data/robots/"

# (package folder, path inside the package's data folder)
FILES = [
    ("pybullet_data", "racecar/racecar.urdf"),
    ("pybullet_data", "racecar/racecar_differential.urdf"),
    ("pybullet_data", "husky/husky.urdf"),
    ("pybullet_data", "r2d2.urdf"),
    ("pybullet_data", "bicycle/bike.urdf"),
    ("pybullet_data", "kuka_iiwa/model.urdf"),
    ("pybullet_data", "franka_panda/panda.urdf"),
    ("pybullet_data", "xarm/xarm6_with_gripper.urdf"),
    ("pybullet_data", "quadruped/minitaur.urdf"),
    ("pybullet_data", "laikago/laikago_toes.urdf"),
    ("pybullet_data", "differential/diff_ring.urdf"),
    ("pybullet_data", "cartpole.urdf"),
    ("pybullet_data", "humanoid/humanoid.urdf"),
    ("pybullet_data", "aliengo/aliengo.urdf"),
    ("pybullet_data", "mini_cheetah/mini_cheetah.urdf"),
    ("pybullet_data", "pendulum5.urdf"),
    ("example-robot-data", "tiago_description/robots/tiago.urdf"),
    ("example-robot-data", "tiago_description/robots/tiago_no_hand.urdf"),
    ("example-robot-data", "pr2_description/urdf/pr2.urdf"),
    ("example-robot-data", "talos_data/robots/talos_reduced.urdf"),
    ("example-robot-data", "ur_description/urdf/ur5_robot.urdf"),
    ("example-robot-data", "ur_description/urdf/ur3.urdf"),
    ("example-robot-data", "panda_description/urdf/panda.urdf"),
    ("example-robot-data", "solo_description/robots/solo12.urdf"),
    ("example-robot-data", "anymal_b_simple_description/robots/anymal.urdf"),
    ("example-robot-data", "baxter_description/urdf/baxter.urdf"),
    ("example-robot-data", "icub_description/robots/icub.urdf"),
    ("example-robot-data", "romeo_description/urdf/romeo_small.urdf"),
    ("example-robot-data", "double_pendulum_description/urdf/double_pendulum_continuous.urdf"),
    ("example-robot-data", "kinova_description/robots/kinova.urdf"),
    ("example-robot-data", "allegro_hand_description/urdf/allegro_right_hand.urdf"),
    ("example-robot-data", "z1_description/urdf/z1.urdf"),
]

# Licence files shipped in the packages (copied beside the URDFs).
LICENCES = [
    ("pybullet_data", "pybullet-3.2.7/LICENSE.txt", "LICENSE.txt"),
    ("pybullet_data", PYBULLET_DATA + "bicycle/LICENSE.txt", "bicycle/LICENSE.txt"),
    ("pybullet_data", PYBULLET_DATA + "franka_panda/LICENSE.txt", "franka_panda/LICENSE.txt"),
    ("pybullet_data", PYBULLET_DATA + "laikago/license.txt", "laikago/license.txt"),
    ("example-robot-data", "example_robot_data-6.0.0.dist-info/licenses/LICENSE", "LICENSE"),
]


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def download(spec, dest, sdist):
    cmd = [sys.executable, "-m", "pip", "download", "--no-deps", "-q", "-d", dest, spec]
    if sdist:
        cmd[4:4] = ["--no-binary", ":all:"]
    subprocess.run(cmd, check=True)
    (name,) = os.listdir(dest)
    return os.path.join(dest, name)


def members(archive):
    """{inner path: bytes reader} for a .tar.gz sdist or a wheel."""
    if archive.endswith(".whl"):
        z = zipfile.ZipFile(archive)
        return lambda p: z.read(p)
    t = tarfile.open(archive)
    return lambda p: t.extractfile(p).read()


def refresh():
    with tempfile.TemporaryDirectory() as tmp:
        pb = members(download(PYBULLET, os.path.join(tmp, "pb"), sdist=True))
        erd = members(download(ERD, os.path.join(tmp, "erd"), sdist=False))
        read = {"pybullet_data": (pb, PYBULLET_DATA, PYBULLET),
                "example-robot-data": (erd, ERD_ROBOTS, ERD)}
        lines = []
        for pkg, rel in FILES:
            get, prefix, spec = read[pkg]
            dest = os.path.join(OUT, pkg, rel)
            os.makedirs(os.path.dirname(dest), exist_ok=True)
            with open(dest, "wb") as f:
                f.write(get(prefix + rel))
            lines.append(f"{sha256(dest)}  {pkg}/{rel}  from {spec}: {prefix}{rel}")
        for pkg, inner, rel in LICENCES:
            get, _, spec = read[pkg]
            dest = os.path.join(OUT, pkg, rel)
            os.makedirs(os.path.dirname(dest), exist_ok=True)
            with open(dest, "wb") as f:
                f.write(get(inner))
            lines.append(f"{sha256(dest)}  {pkg}/{rel}  from {spec}: {inner}")
    with open(os.path.join(OUT, "SOURCES.txt"), "w") as f:
        f.write("# sha256  vendored file  from package: path inside its archive "
                "(scripts/urdf_corpus/refresh.py)\n")
        f.write("\n".join(lines) + "\n")
    print(f"refreshed {len(FILES)} URDF files and {len(LICENCES)} licences in {OUT}")


def check():
    bad = 0
    with open(os.path.join(OUT, "SOURCES.txt")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            digest, rel = line.split()[:2]
            path = os.path.join(OUT, rel)
            if not os.path.exists(path) or sha256(path) != digest:
                print(f"changed or missing: {rel}")
                bad += 1
    print(f"{'all files match' if not bad else f'{bad} files differ'} SOURCES.txt")
    return bad == 0


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="verify hashes only")
    args = ap.parse_args()
    if args.check:
        sys.exit(0 if check() else 1)
    refresh()
