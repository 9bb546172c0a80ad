#!/usr/bin/env python3
"""Pinocchio (C++) beside pfaff on the same rigid-body trees: values first, then paired timing.

    bash bench/peers/install.sh && bench/peers/.venv/bin/python bench/peers/pinocchio_cpp.py

Trees (the same on both sides: same free joints, same locked joints, same mimic handling):

  mm       TurtleBot3 + OpenMANIPULATOR-X as pfaff's MobileManipulator4 builds it: planar
           root (x, y, yaw) at the wheel-axle midpoint, 2 wheels, 4 arm joints; the gripper
           locked at 0 and its mimic follower locked at multiplier * 0 + offset (pfaff's rule
           for a follower of a locked leader); the wheels averaged about their spin axes
           (pfaff's make_axisymmetric). For Pinocchio the driver writes that tree as a URDF
           (.build/pinocchio_mm.urdf): world -> prismatic x -> prismatic y -> revolute z
           through massless links (pfaff's planar root is exactly that chain, with world-frame
           coordinates), then the base at pfaff's offset; `continuous` -> `revolute` with huge
           limits (one coordinate per joint, nq = nv); locked joints by buildReducedModel.
  arm7     bench/peers/urdf/arm7.urdf, fixed base, 7 revolute joints (make_chains.py)
  chain30  bench/peers/urdf/chain30.urdf, fixed base, 30 revolute joints

Steps:
1. Re-exec under bench/peers/.venv (install.sh first) unless already there.
2. Compile pinocchio_cpp/bench.cpp against the `pin` wheel's libraries and headers
   (cmeel.prefix; Eigen and urdfdom headers from cmeel-eigen, cmeel-urdfdom-headers) with
   the system g++, once, into .build/pinocchio_cpp/<hash of source, flags, compiler>/.
3. `cargo build --release --example pinocchio_peer`, then run that binary.
4. Per tree: both binaries print values at the same seeded states (job file in .build/);
   every quantity must agree to max|pfaff - pinocchio| <= 1e-12 * max|pinocchio| (the
   quantity's scale at that state), else exit 1 without timing.
5. Paired timing in one process (the measurement): `pinocchio_peer paired` loads bench.cpp
   built as a shared library (.build/pinocchio_cpp/<hash>/libpfaff_pin.so) and, per
   algorithm, alternates --pairs pairs of batches of pfaff's calls and Pinocchio's (order
   flipped every pair); the ratio is the median of the per-pair ratios pfaff / Pinocchio.
   Both sides then share every moment of the machine's load, which separate processes do
   not (a process's slow or fast mode moved one side's time by up to 1.6x on this host).
6. Timing in separate processes, as before, kept beside it: --rounds rounds alternating the
   two binaries (order flipped each round), each printing ns/call (median of batches); the
   ratio is the median over rounds of the per-round ratio.
7. Print `ratio_pfaff_over_pinocchio_<alg>[_<tree>]=<x.xx>` lines (no suffix for mm) and
   `ratio_pfaff_mm_lie_over_pinocchio_aba_derivatives=` from step 5, the same keys prefixed
   `separate_processes_` from step 6, and write .build/pinocchio_results.json.

Exit status: 0 on success; 1 on a value mismatch or a failed build/run; 2 on bad usage.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import platform
import random
import shutil
import statistics
import subprocess
import sys
import sysconfig
import xml.etree.ElementTree as ET
from datetime import datetime, timezone
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO_ROOT = HERE.parent.parent
VENV_PY = HERE / ".venv" / "bin" / "python"
BUILD = HERE / ".build"
SOURCE = HERE / "pinocchio_cpp" / "bench.cpp"
SEED = 20261224
N_STATES = 4
TOL = 1e-12
ALGS = ["crba", "rnea", "nle", "gravity", "fk", "aba"]
# The value comparisons that must be within TOL (the others are reported only).
TESTED = {"M", "rnea", "nle", "coriolis_plus_gravity", "gravity", "frames", "aba",
          "aba_pinocchio_in_pfaff"}
# BOOST_MPL_* and BOOST_FUSION_INVOKE_MAX_ARITY: the values of Pinocchio's exported CMake
# target (lib/cmake/pinocchio); without them the joint variant does not compile. No
# -march=native: the prebuilt libpinocchio_* are built without it, and Eigen's alignment
# must match theirs (it segfaulted with it).
CXXFLAGS = [
    "-O3", "-DNDEBUG", "-std=c++17",
    "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
    "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
    "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
    "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
]
LIBS = ["-lpinocchio_parsers", "-lpinocchio_default", "-lurdfdom_model"]


def die(msg: str, code: int = 1) -> None:
    print(f"pinocchio_cpp: error: {msg}", file=sys.stderr)
    sys.exit(code)


def log(msg: str) -> None:
    print(f"pinocchio_cpp: {msg}", file=sys.stderr, flush=True)


def ensure_env() -> None:
    """Re-exec under bench/peers/.venv (running install.sh first) unless this is it."""
    if Path(sys.prefix).resolve() == (HERE / ".venv").resolve():
        try:
            import pinocchio  # noqa: F401
            return
        except ImportError:
            pass
    if os.environ.get("PFAFF_PEERS_REEXEC"):
        die("pinocchio still missing after install.sh; see its output")
    log("running install.sh, then re-running under the venv")
    subprocess.run(["bash", str(HERE / "install.sh")], check=True)
    env = dict(os.environ, PFAFF_PEERS_REEXEC="1")
    os.execve(str(VENV_PY), [str(VENV_PY), str(Path(__file__).resolve())] + sys.argv[1:], env)


def cmeel_prefix() -> Path:
    p = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
    need = [p / "include" / "pinocchio", p / "include" / "eigen3" / "Eigen",
            p / "include" / "urdfdom_headers", p / "lib"]
    missing = [str(x) for x in need if not x.exists()]
    if missing:
        die("the venv lacks Pinocchio's C++ parts (pip install -r bench/peers/requirements.txt): "
            + ", ".join(missing))
    return p


def build_cpp() -> tuple[Path, Path]:
    """Compile bench.cpp once per (source, flags, compiler), as the timing binary and as the
    shared library that `pinocchio_peer paired` loads; return both."""
    cxx = os.environ.get("CXX", "g++")
    if shutil.which(cxx) is None:
        die(f"no C++ compiler '{cxx}' on PATH (set CXX)")
    prefix = cmeel_prefix()
    inc = [f"-I{prefix / 'include'}", f"-I{prefix / 'include' / 'eigen3'}",
           f"-I{prefix / 'include' / 'urdfdom_headers'}"]
    lib = [f"-L{prefix / 'lib'}", *LIBS, f"-Wl,-rpath,{prefix / 'lib'}"]
    version = subprocess.run([cxx, "--version"], capture_output=True, text=True).stdout
    key = hashlib.sha256("\0".join([SOURCE.read_text(), *CXXFLAGS, *inc, *lib, version])
                         .encode()).hexdigest()[:16]
    out_dir = BUILD / "pinocchio_cpp" / key
    out_dir.mkdir(parents=True, exist_ok=True)
    # The library: -fno-semantic-interposition so that calls inside it are direct, not through
    # the PLT (what a -fPIC build of a file's own functions otherwise costs; see wmr_casadi.py).
    outputs = [(out_dir / "bench", [], "command.txt"),
               (out_dir / "libpfaff_pin.so", ["-shared", "-fPIC", "-fno-semantic-interposition"],
                "command_so.txt")]
    for path, extra, record in outputs:
        if path.exists():
            continue
        tmp = path.with_suffix(".tmp")
        cmd = [cxx, *CXXFLAGS, *extra, *inc, str(SOURCE), "-o", str(tmp), *lib]
        log(f"compiling {SOURCE.relative_to(REPO_ROOT)} (about 2-3 minutes): {' '.join(cmd)}")
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            (out_dir / "compile.log").write_text(p.stderr)
            die(f"g++ failed (log: {out_dir / 'compile.log'}):\n{p.stderr[-3000:]}")
        tmp.rename(path)
        (out_dir / record).write_text(" ".join(cmd) + "\n")
    return outputs[0][0], outputs[1][0]


def build_rust() -> Path:
    cmd = ["cargo", "build", "--release", "--example", "pinocchio_peer"]
    log(" ".join(cmd))
    p = subprocess.run(cmd, cwd=REPO_ROOT)
    if p.returncode != 0:
        die("cargo build failed")
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO_ROOT / "target"))
    if not target.is_absolute():
        target = REPO_ROOT / target
    binary = target / "release" / "examples" / "pinocchio_peer"
    if not binary.exists():
        die(f"built, but {binary} is missing")
    return binary


def run_json(cmd: list[str]) -> dict:
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, cwd=REPO_ROOT)
    if p.returncode != 0:
        die(f"{' '.join(map(str, cmd))} exited {p.returncode}:\n{p.stderr[-3000:]}")
    try:
        return json.loads(p.stdout)
    except json.JSONDecodeError as e:
        die(f"{cmd[0]}: output is not JSON ({e}): {p.stdout[:500]}")


def mimic_map(robot: ET.Element) -> dict:
    out = {}
    for j in robot.findall("joint"):
        m = j.find("mimic")
        if m is not None and j.get("type") != "fixed":
            out[j.get("name")] = (m.get("joint"), float(m.get("multiplier", 1.0)),
                                  float(m.get("offset", 0.0)))
    return out


def locked_with_followers(robot: ET.Element, locked: list[tuple[str, float]]):
    """pfaff's rule: a mimic follower of a locked leader is locked at multiplier * value +
    offset (the leader's value wins over a value listed for the follower)."""
    values = dict(locked)
    for f, (leader, mult, off) in mimic_map(robot).items():
        if leader in values:
            values[f] = mult * values[leader] + off
    return list(values.items())


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def floats(s, default):
    return [float(x) for x in s.split()] if s is not None else list(default)


def make_axisymmetric(robot: ET.Element, joint_name: str) -> None:
    """pfaff's MultibodyModel::make_axisymmetric on the URDF: the child link's inertia
    (about the joint origin) averaged over a turn about the joint axis,
    (a^T I a) a a^T + 1/2 (tr I - a^T I a)(E - a a^T), and the centre of mass moved onto the
    axis. The child link must be the whole body (no fixed children) and sit at the joint."""
    joint = next(j for j in robot.findall("joint") if j.get("name") == joint_name)
    child = joint.find("child").get("link")
    if any(j.get("type") == "fixed" and j.find("parent").get("link") == child
           for j in robot.findall("joint")):
        die(f"wheel link {child} has fixed children: the averaging here assumes it does not")
    a = floats(joint.find("axis").get("xyz") if joint.find("axis") is not None else None,
               (1, 0, 0))
    n = math.sqrt(sum(x * x for x in a))
    a = [x / n for x in a]
    link = next(l for l in robot.findall("link") if l.get("name") == child)
    inertial = link.find("inertial")
    m = float(inertial.find("mass").get("value"))
    o = inertial.find("origin")
    c = floats(o.get("xyz") if o is not None else None, (0, 0, 0))
    rpy = floats(o.get("rpy") if o is not None else None, (0, 0, 0))
    t = inertial.find("inertia")
    g = lambda k: float(t.get(k, 0.0))  # noqa: E731
    i_frame = [[g("ixx"), g("ixy"), g("ixz")], [g("ixy"), g("iyy"), g("iyz")],
               [g("ixz"), g("iyz"), g("izz")]]
    r = rpy_matrix(*rpy)
    i_c = matmul(matmul(r, i_frame), transpose(r))

    def steiner(cv):
        cc = sum(x * x for x in cv)
        return [[m * ((cc if i == j else 0.0) - cv[i] * cv[j]) for j in range(3)]
                for i in range(3)]

    st = steiner(c)
    about = [[i_c[i][j] + st[i][j] for j in range(3)] for i in range(3)]
    ia = [sum(about[i][k] * a[k] for k in range(3)) for i in range(3)]
    aia = sum(a[i] * ia[i] for i in range(3))
    tr = about[0][0] + about[1][1] + about[2][2]
    avg = [[a[i] * a[j] * aia + ((1.0 if i == j else 0.0) - a[i] * a[j]) * 0.5 * (tr - aia)
            for j in range(3)] for i in range(3)]
    ac = sum(a[i] * c[i] for i in range(3))
    com = [a[i] * ac for i in range(3)]
    st2 = steiner(com)
    new = [[avg[i][j] - st2[i][j] for j in range(3)] for i in range(3)]
    if o is None:
        o = ET.SubElement(inertial, "origin")
    o.set("xyz", " ".join(repr(x) for x in com))
    o.set("rpy", "0 0 0")
    for k, (i, j) in {"ixx": (0, 0), "ixy": (0, 1), "ixz": (0, 2), "iyy": (1, 1),
                      "iyz": (1, 2), "izz": (2, 2)}.items():
        t.set(k, repr(new[i][j]))


def rpy_of(r):
    """URDF rpy of a rotation matrix (R = Rz(y) Ry(p) Rx(r))."""
    p = math.asin(max(-1.0, min(1.0, -r[2][0])))
    return math.atan2(r[2][1], r[2][2]), p, math.atan2(r[1][0], r[0][0])


def mm_tree(rust: Path) -> dict:
    """The mobile manipulator's tree from pfaff, written as a URDF for Pinocchio."""
    d = run_json([rust, "describe-mm"])
    src = REPO_ROOT / d["urdf"]
    tree = ET.parse(src)
    robot = tree.getroot()
    children = {j.find("child").get("link") for j in robot.findall("joint")}
    roots = [l.get("name") for l in robot.findall("link") if l.get("name") not in children]
    if roots != [d["base_link"]]:
        die(f"pfaff's base link {d['base_link']} is not the URDF's only root {roots}")
    for j in robot.findall("joint"):
        if j.get("type") == "continuous":
            j.set("type", "revolute")
            lim = j.find("limit")
            if lim is None:
                lim = ET.SubElement(j, "limit")
            lim.set("lower", "-1e6")
            lim.set("upper", "1e6")
            lim.set("effort", lim.get("effort", "1e6"))
            lim.set("velocity", lim.get("velocity", "1e6"))
    for w in d["wheel_joints"]:
        make_axisymmetric(robot, w)
    world = "pfaff_planar_world"
    first = list(robot).index(robot.findall("link")[0])
    new = [ET.Element("link", name=world)]
    parent = world
    for name, kind, axis in [("root_x", "prismatic", "1 0 0"), ("root_y", "prismatic", "0 1 0"),
                             ("root_yaw", "revolute", "0 0 1")]:
        link = f"{name}_link"
        j = ET.Element("joint", name=name, type=kind)
        ET.SubElement(j, "parent", link=parent)
        ET.SubElement(j, "child", link=link)
        ET.SubElement(j, "origin", xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(j, "axis", xyz=axis)
        ET.SubElement(j, "limit", lower="-1e6", upper="1e6", effort="1e6", velocity="1e6")
        new += [j, ET.Element("link", name=link)]
        parent = link
    t = d["offset_translation"]
    r = [d["offset_rotation"][3 * i:3 * i + 3] for i in range(3)]
    j = ET.Element("joint", name="pfaff_planar_offset", type="fixed")
    ET.SubElement(j, "parent", link=parent)
    ET.SubElement(j, "child", link=d["base_link"])
    ET.SubElement(j, "origin", xyz=" ".join(repr(x) for x in t),
                  rpy=" ".join(repr(x) for x in rpy_of(r)))
    new.append(j)
    for k, e in enumerate(new):
        robot.insert(first + k, e)
    out = BUILD / "pinocchio_mm.urdf"
    tree.write(out, xml_declaration=True, encoding="utf-8")
    locked = locked_with_followers(ET.parse(src).getroot(), [(n, 0.0) for n in d["locked_at_zero"]])
    return {"name": "mm", "rust_tree": "mm", "urdf": out, "coords": d["coords"],
            "locked": locked, "frames": d["links"], "gravity": d["gravity"]}


def chain_tree(name: str) -> dict:
    path = HERE / "urdf" / f"{name}.urdf"
    robot = ET.parse(path).getroot()
    sys.path.insert(0, str(HERE))
    from pinocchio_dynamics import pfaff_order  # pfaff's coordinate rule, re-derived

    order, mimic = pfaff_order(str(path))
    if mimic:
        die(f"{name}: mimic joints are not expected in the generated chains")
    return {"name": name, "rust_tree": "urdf", "urdf": path, "coords": order, "locked": [],
            "frames": [l.get("name") for l in robot.findall("link")]}


def states(tree: dict) -> list[list[list[float]]]:
    rng = random.Random(f"{SEED}-{tree['name']}")
    out = []
    n = len(tree["coords"])
    for s in range(N_STATES):
        amp = 0.0 if s == 0 else 1.0
        q = [amp * rng.uniform(-1.5, 1.5) for _ in range(n)]
        v = [amp * rng.uniform(-2.0, 2.0) for _ in range(n)]
        a = [amp * rng.uniform(-3.0, 3.0) for _ in range(n)]
        tau = [rng.uniform(-2.0, 2.0) for _ in range(n)]
        out.append([q, v, a, tau])
    return out


def write_job(tree: dict, sts, target_ms: float, batches: int) -> Path:
    lines = [f"urdf {tree['urdf']}",
             f"coords {len(tree['coords'])} " + " ".join(tree["coords"]),
             f"lock {len(tree['locked'])} " + " ".join(f"{n} {v!r}" for n, v in tree["locked"]),
             f"frames {len(tree['frames'])} " + " ".join(tree["frames"]),
             f"timing {target_ms!r} {batches} 1",
             f"states {len(sts)}"]
    for st in sts:
        for vec in st:
            lines.append(" ".join(repr(x) for x in vec))
    path = BUILD / f"pinocchio_job_{tree['name']}.txt"
    path.write_text("\n".join(lines) + "\n")
    return path


def compare(tree: dict, pf: dict, pn: dict) -> dict:
    """max |pfaff - pinocchio| / max |pinocchio| per quantity, over the states."""
    pairs = [("M", "M"), ("rnea", "rnea"), ("nle", "nle"), ("coriolis_plus_gravity", "nle"),
             ("gravity", "gravity"), ("frames", "frames")]
    errs = {}
    for key_pf, key_pn in pairs:
        worst = 0.0
        for sp, sn in zip(pf["states"], pn["states"], strict=True):
            a, b = sp[key_pf], sn[key_pn]
            if len(a) != len(b):
                die(f"{tree['name']} {key_pf}: {len(a)} values from pfaff, {len(b)} from Pinocchio")
            scale = max(abs(x) for x in b)
            diff = max(abs(x - y) for x, y in zip(a, b))
            if scale == 0.0:
                rel = 0.0 if diff == 0.0 else math.inf
            else:
                rel = diff / scale
            worst = max(worst, rel)
        errs[key_pf] = worst
    errs.update(compare_aba(tree, pf, pn))
    return errs


def compare_aba(tree: dict, pf: dict, pn: dict) -> dict:
    """Forward dynamics: pfaff's q̈ = M⁻¹(τ − nle) (Cholesky) against Pinocchio's ABA.

    The two q̈ differ by up to κ(M)·ε (κ reaches 1e5 on these trees: the wheels' 2e-5 kg m²
    beside the base's 2 kg), so the test is on what both compute exactly: pfaff's q̈ must solve
    *Pinocchio's* equations, normwise backward error
    `|M_pin q̈ − (τ − nle_pin)|∞ / (|M_pin|∞ |q̈|∞ + |τ − nle_pin|∞) ≤ TOL` ("aba"); the same
    for Pinocchio's q̈ in pfaff's equations ("aba_pinocchio_in_pfaff"). Also reported, not
    tested: the plain `max|Δq̈| / max|q̈|` ("aba_direct") and each side's distance to a
    50-digit solve of Pinocchio's M q̈ = τ − nle ("aba_pfaff_vs_exact", "aba_pinocchio_vs_exact").
    """
    import mpmath

    mpmath.mp.dps = 50
    n = len(tree["coords"])
    tau_of = {i: st[3] for i, st in enumerate(tree["states"])}
    out = {"aba": 0.0, "aba_pinocchio_in_pfaff": 0.0, "aba_direct": 0.0,
           "aba_pfaff_vs_exact": 0.0, "aba_pinocchio_vs_exact": 0.0}

    def backward(m, nle, tau, qdd):
        r = [sum(m[i * n + j] * qdd[j] for j in range(n)) - (tau[i] - nle[i]) for i in range(n)]
        norm_m = max(sum(abs(m[i * n + j]) for j in range(n)) for i in range(n))
        scale = norm_m * max(abs(x) for x in qdd) + max(abs(tau[i] - nle[i]) for i in range(n))
        return max(abs(x) for x in r) / scale

    for i, (sp, sn) in enumerate(zip(pf["states"], pn["states"], strict=True)):
        tau = tau_of[i]
        out["aba"] = max(out["aba"], backward(sn["M"], sn["nle"], tau, sp["aba"]))
        out["aba_pinocchio_in_pfaff"] = max(out["aba_pinocchio_in_pfaff"],
                                            backward(sp["M"], sp["nle"], tau, sn["aba"]))
        scale = max(abs(x) for x in sn["aba"])
        out["aba_direct"] = max(out["aba_direct"], max(
            abs(x - y) for x, y in zip(sp["aba"], sn["aba"])) / scale)
        m = mpmath.matrix([[mpmath.mpf(sn["M"][r * n + c]) for c in range(n)] for r in range(n)])
        rhs = mpmath.matrix([mpmath.mpf(tau[r]) - mpmath.mpf(sn["nle"][r]) for r in range(n)])
        exact = mpmath.lu_solve(m, rhs)
        for key, qdd in (("aba_pfaff_vs_exact", sp["aba"]), ("aba_pinocchio_vs_exact", sn["aba"])):
            d = max(abs(float(exact[r]) - qdd[r]) for r in range(n)) / scale
            out[key] = max(out[key], d)
    return out


def timing(tree: dict, job: Path, cpp: Path, rust: Path, rounds: int) -> dict:
    per_round = {a: [] for a in ALGS}
    lie = []
    raw = []
    for k in range(rounds):
        runs = [("pin", [cpp, job, "time"]), ("pfaff", [rust, "time", tree["rust_tree"], job])]
        if k % 2:
            runs.reverse()
        got = {who: run_json(cmd)["ns"] for who, cmd in runs}
        raw.append(got)
        for a in ALGS:
            per_round[a].append(got["pfaff"][a] / got["pin"][a])
        if "mm_lie" in got["pfaff"]:
            lie.append(got["pfaff"]["mm_lie"] / got["pin"]["aba_derivatives"])
        log(f"{tree['name']} round {k + 1}/{rounds}: " + ", ".join(
            f"{a} {got['pfaff'][a]:.0f}/{got['pin'][a]:.0f}" for a in ALGS))
    med = lambda xs: statistics.median(xs) if xs else None  # noqa: E731
    res = {
        "ratio": {a: med(per_round[a]) for a in ALGS},
        "pfaff_ns": {a: med([r["pfaff"][a] for r in raw]) for a in raw[0]["pfaff"]},
        "pinocchio_ns": {a: med([r["pin"][a] for r in raw]) for a in raw[0]["pin"]},
        "per_round_ratio": per_round,
        "raw": raw,
    }
    if lie:
        res["ratio_mm_lie_over_aba_derivatives"] = med(lie)
    return res


def paired(tree: dict, job: Path, so: Path, rust: Path, pairs: int) -> dict:
    """Step 5: pfaff's and Pinocchio's batches interleaved in one process."""
    got = run_json([rust, "paired", tree["rust_tree"], job, so, pairs])["paired"]
    res = {"ratio": {a: got[a]["ratio"] for a in ALGS},
           "pfaff_ns": {a: got[a]["pfaff_ns"] for a in got},
           "pinocchio_ns": {a: got[a]["pinocchio_ns"] for a in got}, "pairs": pairs}
    if "mm_lie" in got:
        res["ratio_mm_lie_over_aba_derivatives"] = got["mm_lie"]["ratio"]
        res["pinocchio_ns"]["aba_derivatives"] = res["pinocchio_ns"].pop("mm_lie")
    log(f"{tree['name']} paired ({pairs} pairs): " + ", ".join(
        f"{a} {res['pfaff_ns'][a]:.0f}/{res['pinocchio_ns'][a]:.0f}" for a in ALGS))
    return res


def ratio_lines(t: dict, suffix: str, prefix: str = "") -> list[str]:
    lines = [f"{prefix}ratio_pfaff_over_pinocchio_{alg}{suffix}={t['ratio'][alg]:.2f}"
             for alg in ALGS]
    if "ratio_mm_lie_over_aba_derivatives" in t:
        lines.append(f"{prefix}ratio_pfaff_mm_lie_over_pinocchio_aba_derivatives="
                     f"{t['ratio_mm_lie_over_aba_derivatives']:.2f}")
    return lines


def print_table(title: str, trees, key: str, results: dict) -> None:
    print(f"\n{title}")
    print(f"{'tree':<8} {'algorithm':<16} {'pfaff ns':>10} {'Pinocchio ns':>13} {'ratio':>6}")
    for tree, _ in trees:
        t = results["trees"][tree["name"]][key]
        for alg in ALGS:
            print(f"{tree['name']:<8} {alg:<16} {t['pfaff_ns'][alg]:>10.1f} "
                  f"{t['pinocchio_ns'][alg]:>13.1f} {t['ratio'][alg]:>6.2f}")
        if "mm_lie" in t["pfaff_ns"]:
            print(f"{tree['name']:<8} {'lie vs aba_der':<16} {t['pfaff_ns']['mm_lie']:>10.1f} "
                  f"{t['pinocchio_ns']['aba_derivatives']:>13.1f} "
                  f"{t['ratio_mm_lie_over_aba_derivatives']:>6.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=15,
                    help="pairs of batches per algorithm in one process (default 15)")
    ap.add_argument("--rounds", type=int, default=7,
                    help="rounds of the separate-process timing (default 7)")
    ap.add_argument("--target-ms", type=float, default=20.0, help="ms per timing batch")
    ap.add_argument("--batches", type=int, default=5, help="batches per run (median)")
    ap.add_argument("--trees", default="mm,arm7,chain30", help="comma-separated subset")
    ap.add_argument("--values-only", action="store_true", help="compare values, no timing")
    ap.add_argument("--out", default=str(BUILD / "pinocchio_results.json"))
    a = ap.parse_args()
    if a.rounds < 1 or a.pairs < 1 or a.batches < 1 or a.target_ms <= 0:
        die("--pairs, --rounds, --batches and --target-ms must be positive", 2)
    ensure_env()
    BUILD.mkdir(exist_ok=True)
    cpp, so = build_cpp()
    rust = build_rust()
    builders = {"mm": lambda: mm_tree(rust), "arm7": lambda: chain_tree("arm7"),
                "chain30": lambda: chain_tree("chain30")}
    names = [t for t in a.trees.split(",") if t]
    bad = [t for t in names if t not in builders]
    if bad:
        die(f"unknown tree(s) {bad}; choose from {list(builders)}", 2)

    results = {"started_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
               "machine": {"platform": platform.platform(), "processor": platform.processor(),
                           "cpus": os.cpu_count()},
               "tolerance": TOL, "pairs": a.pairs, "rounds": a.rounds, "trees": {}}
    trees = []
    failed = False
    for name in names:
        tree = builders[name]()
        sts = states(tree)
        tree["states"] = sts
        job = write_job(tree, sts, a.target_ms, a.batches)
        pn = run_json([cpp, job, "values"])
        pf = run_json([rust, "values", tree["rust_tree"], job])
        errs = compare(tree, pf, pn)
        ok = all(e <= TOL for k, e in errs.items() if k in TESTED)
        failed |= not ok
        print(f"values {name} (nv {len(tree['coords'])}): " + ", ".join(
            f"{k} {e:.1e}" for k, e in errs.items()) + ("" if ok else "  MISMATCH"))
        results["trees"][name] = {"nv": len(tree["coords"]), "coords": tree["coords"],
                                  "locked": tree["locked"], "job": str(job.relative_to(REPO_ROOT)),
                                  "value_errors": errs, "values_ok": ok}
        trees.append((tree, job))
    if failed:
        Path(a.out).write_text(json.dumps(results, indent=1) + "\n")
        die(f"values differ by more than {TOL:g} of their scale: no timing (see above; {a.out})")
    if a.values_only:
        Path(a.out).write_text(json.dumps(results, indent=1) + "\n")
        return
    lines, separate = [], []
    for tree, job in trees:
        suffix = "" if tree["name"] == "mm" else f"_{tree['name']}"
        p = paired(tree, job, so, rust, a.pairs)
        results["trees"][tree["name"]]["paired"] = p
        lines += ratio_lines(p, suffix)
        t = timing(tree, job, cpp, rust, a.rounds)
        results["trees"][tree["name"]]["timing"] = t
        separate += ratio_lines(t, suffix, "separate_processes_")
    print_table(f"in one process, {a.pairs} interleaved pairs of batches (the measurement):",
                trees, "paired", results)
    print_table(f"separate processes, {a.rounds} alternating rounds:", trees, "timing", results)
    print()
    for line in lines + separate:
        print(line)
    results["ratio_lines"] = lines
    results["separate_processes_ratio_lines"] = separate
    try:
        results["machine"]["loadavg_end"] = Path("/proc/loadavg").read_text().split()[:3]
    except OSError:
        pass
    Path(a.out).write_text(json.dumps(results, indent=1) + "\n")
    log(f"wrote {a.out}")


if __name__ == "__main__":
    main()
