#!/usr/bin/env python3
"""The URDF corpus (tests/data/urdf-corpus/) against Pinocchio (PyPI `pin`, urdfdom).

For each vendored file: does Pinocchio load it (buildModelFromUrdf), does pfaff
(`pfaff dynamics FILE --json`), and where both do, M, g and C q̇ of pfaff against Pinocchio's at
random states within the joint limits:

  M         crba (upper triangle filled), projected M_pfaff = J^T M J
  g         computeGeneralizedGravity, projected J^T g
  C q̇       nonLinearEffects(q, J v) - g, projected J^T (nle - g)

Pinocchio loads mimic joints as independent ones; pfaff reduces them to their leaders
(q_f = multiplier q_leader + offset), hence J = d q_pin / d q_pfaff (as
bench/peers/pinocchio_dynamics.py does). Continuous joints are (cos, sin) in Pinocchio's q.
Errors are relative, per quantity and state: max |pfaff - pin| / max |pin|, except that the
denominator is at least the quantity's natural scale, 9.81 max|M| for g and max|M| max|v|^2 for
C q̇: where Pinocchio's value is zero up to rounding (a robot whose moving parts are symmetric
about their axes has C q̇ = 0), a ratio to it would measure nothing.

  python scripts/urdf_corpus/pinocchio_compare.py --pfaff target/release/pfaff          # table
  python scripts/urdf_corpus/pinocchio_compare.py --pfaff target/release/pfaff --check-doc
      # fails unless docs/urdf.md holds the table this run prints (statuses, sizes, warnings)

The test python/tests/test_urdf_corpus.py asserts the 1e-9 agreement file by file.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CORPUS = os.path.join(ROOT, "tests", "data", "urdf-corpus")
DOC = os.path.join(ROOT, "docs", "urdf.md")
SEED = 20261221
N_STATES = 4
TOLERANCE = 1e-9


def corpus_files():
    """The vendored URDF files (relative to CORPUS), in SOURCES.txt order."""
    out = []
    with open(os.path.join(CORPUS, "SOURCES.txt")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rel = line.split()[1]
            if rel.endswith(".urdf"):
                out.append(rel)
    return out


def mimic_map(path):
    """{follower: (leader, multiplier, offset)} of the movable joints, from the XML."""
    with open(path, encoding="utf-8") as f:
        root = ET.fromstring(f.read().lstrip())
    out = {}
    for j in root.findall("joint"):
        m = j.find("mimic")
        if m is not None and j.get("type") != "fixed":
            out[j.get("name")] = (m.get("joint"), float(m.get("multiplier", 1.0)),
                                  float(m.get("offset", 0.0)))
    return out


def load_pin(path):
    """(model, None) or (None, error message)."""
    import pinocchio as pin
    try:
        return pin.buildModelFromUrdf(path), None
    except Exception as e:  # Pinocchio raises ValueError/RuntimeError with urdfdom's log
        return None, str(e).splitlines()[0]


def run_pfaff(pfaff, path, q=None, v=None):
    """(exit code, parsed JSON or None, stderr lines)."""
    cmd = [pfaff, "dynamics", path, "--json"]
    for flag, vals in (("--q", q), ("--v", v)):
        if vals:
            cmd += [flag, ",".join(f"{k}={x!r}" for k, x in vals.items())]
    p = subprocess.run(cmd, capture_output=True, text=True)
    out = json.loads(p.stdout) if p.returncode == 0 else None
    return p.returncode, out, [l for l in p.stderr.splitlines() if l]


def joint_value(mimic, name, qd):
    if name in mimic:
        leader, mult, off = mimic[name]
        return mult * qd[leader] + off
    return qd[name]


def pin_q(pin, model, mimic, qd):
    q = pin.neutral(model)
    for jid in range(1, model.njoints):
        name, jm = model.names[jid], model.joints[jid]
        x = joint_value(mimic, name, qd)
        if jm.nq == 2:
            q[jm.idx_q], q[jm.idx_q + 1] = math.cos(x), math.sin(x)
        else:
            q[jm.idx_q] = x
    return q


def projection(model, order, mimic):
    J = np.zeros((model.nv, len(order)))
    for jid in range(1, model.njoints):
        name, jm = model.names[jid], model.joints[jid]
        if name in mimic:
            leader, mult, _ = mimic[name]
            J[jm.idx_v, order.index(leader)] = mult
        else:
            J[jm.idx_v, order.index(name)] = 1.0
    return J


def random_states(model, order, n, seed):
    """n states (q, v) as {name: value}: q uniform within each joint's limits ([-pi, pi] for a
    continuous joint or one without a usable range), v uniform in [-2, 2]."""
    rng = np.random.default_rng(seed)
    bounds = {}
    for jid in range(1, model.njoints):
        name, jm = model.names[jid], model.joints[jid]
        lo, hi = -math.pi, math.pi
        if jm.nq == 1:
            a, b = model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]
            if np.isfinite(a) and np.isfinite(b) and a < b:
                lo, hi = float(a), float(b)
        bounds[name] = (lo, hi)
    states = []
    for _ in range(n):
        q = {k: float(rng.uniform(*bounds[k])) for k in order}
        v = {k: float(rng.uniform(-2.0, 2.0)) for k in order}
        states.append((q, v))
    return states


def rel(a, b, floor=0.0):
    """max |a - b| / max(max |b|, floor); absolute if both are 0."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(float(np.max(np.abs(b))) if b.size else 0.0, floor)
    err = float(np.max(np.abs(a - b))) if b.size else 0.0
    return err / scale if scale > 0 else err


def compare(pfaff, rel_path, n_states=N_STATES, seed=SEED):
    """One file's row: what Pinocchio and pfaff do, sizes, masses, warnings, worst errors."""
    import pinocchio as pin
    path = os.path.join(CORPUS, rel_path)
    row = {"file": rel_path}
    model, pin_error = load_pin(path)
    code, out, stderr = run_pfaff(pfaff, path)
    row["pfaff_loads"] = code == 0
    row["pfaff_stderr"] = stderr
    row["warnings"] = len(out["warnings"]) if out else None
    row["pin_loads"] = model is not None
    row["pin_error"] = pin_error
    if model is not None:
        ff = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
        row["pin_nv"] = model.nv
        row["pin_mass"] = float(pin.computeTotalMass(ff))
    if out is None:
        return row
    order = out["joints"]
    row["pfaff_nv"] = len(order)
    row["pfaff_mass"] = out["total_mass"]
    if model is None:
        return row
    mimic = mimic_map(path)
    independent = [model.names[j] for j in range(1, model.njoints) if model.names[j] not in mimic]
    row["same_coordinates"] = sorted(independent) == sorted(order)
    if not row["same_coordinates"]:
        return row
    data = model.createData()
    J = projection(model, order, mimic)
    worst = {"M": 0.0, "g": 0.0, "Cv": 0.0}
    for qd, vd in random_states(model, order, n_states, seed):
        code, got, _ = run_pfaff(pfaff, path, qd, vd)
        if code != 0:
            row["state_failure"] = got
            return row
        q = pin_q(pin, model, mimic, qd)
        v = J @ np.array([vd[k] for k in order])
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        nle = pin.nonLinearEffects(model, data, q, v).copy()
        m_ref = J.T @ M @ J
        m_scale = float(np.max(np.abs(m_ref)))
        v_max = max(abs(x) for x in vd.values())
        worst["M"] = max(worst["M"], rel(got["M"], m_ref))
        worst["g"] = max(worst["g"], rel(got["g"], J.T @ g, 9.81 * m_scale))
        worst["Cv"] = max(worst["Cv"], rel(got["coriolis"], J.T @ (nle - g),
                                            m_scale * v_max ** 2))
    row["errors"] = worst
    row["mass_error"] = abs(row["pfaff_mass"] - row["pin_mass"]) / max(row["pin_mass"], 1e-300)
    return row


def status(row, who):
    if who == "pin":
        return "loads" if row["pin_loads"] else "refuses"
    if row["pfaff_loads"]:
        return "loads"
    return "refuses"


def table(rows):
    """The corpus table of docs/urdf.md (markdown)."""
    head = ("| file | Pinocchio | pfaff | coordinates pfaff (Pinocchio nv) | mass kg | "
            "warnings | M | g | C q̇ |\n|---|---|---|---|---|---|---|---|---|")
    lines = [head]
    for r in rows:
        nv = f"{r.get('pfaff_nv', '–')} ({r.get('pin_nv', '–')})"
        mass = r.get("pfaff_mass", r.get("pin_mass"))
        mass = f"{mass:.3f}" if mass is not None else "–"
        warn = "–" if r["warnings"] is None else str(r["warnings"])
        errs = r.get("errors")
        e = [f"{errs[k]:.0e}" if errs else "–" for k in ("M", "g", "Cv")]
        lines.append(f"| `{r['file']}` | {status(r, 'pin')} | {status(r, 'pfaff')} | {nv} | "
                     f"{mass} | {warn} | {e[0]} | {e[1]} | {e[2]} |")
    return "\n".join(lines)


def doc_table():
    """The table between the markers in docs/urdf.md, without the error columns (they vary in
    the last digit with the platform's rounding)."""
    with open(DOC, encoding="utf-8") as f:
        text = f.read()
    m = re.search(r"<!-- corpus-table -->\n(.*?)\n<!-- /corpus-table -->", text, re.S)
    return m.group(1) if m else None


def strip_errors(t):
    return "\n".join("|".join(l.split("|")[:7]) for l in t.splitlines())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pfaff", default=os.path.join(ROOT, "target", "release", "pfaff"))
    ap.add_argument("--check-doc", action="store_true",
                    help="fail unless docs/urdf.md holds this table (errors aside)")
    ap.add_argument("--json", help="also write the rows to this file")
    args = ap.parse_args()
    rows = [compare(args.pfaff, f) for f in corpus_files()]
    t = table(rows)
    print(t)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    bad = [r["file"] for r in rows if r["pin_loads"] and not (
        r["pfaff_loads"] and r.get("same_coordinates") and "errors" in r
        and max(r["errors"].values()) <= TOLERANCE and r["mass_error"] <= TOLERANCE)]
    worst = max((max(r["errors"].values()) for r in rows if "errors" in r), default=0.0)
    print(f"\n{sum(r['pin_loads'] for r in rows)} of {len(rows)} files load in Pinocchio; "
          f"{sum(r['pfaff_loads'] for r in rows)} in pfaff; worst relative error {worst:.1e}; "
          f"disagreeing: {bad or 'none'}")
    if args.check_doc:
        recorded = doc_table()
        if recorded is None or strip_errors(recorded) != strip_errors(t):
            print("docs/urdf.md's corpus table differs from this run (statuses, sizes, masses, "
                  "warnings); paste the table above between its markers")
            return 1
        print("docs/urdf.md's corpus table is current")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
