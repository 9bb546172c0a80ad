#!/usr/bin/env python3
"""Pinocchio reference for pfaff's multibody dynamics on the real TurtleBot3 manipulator.

Writes tests/data/pinocchio_turtlebot3_manipulation.json: at several states (zero, and seeded
random q, v for every movable joint), the fixed-root joint-space dynamics in pfaff's
coordinate order and conventions:

  M         crba (upper triangle filled into the lower), projected M_pfaff = J^T M J
  g         computeGeneralizedGravity, projected J^T g
  coriolis  nonLinearEffects(q, J v) - g, projected J^T c
  frames    framesForwardKinematics: every link frame origin in the root frame
  total_mass, com   from a free-flyer model at the identity (the fixed-root model folds the
            links rigid with the root into the world body, see shared DEPS.md)

Pinocchio loads the mimic follower gripper_right_joint as an independent joint; pfaff has no
coordinate for it (q_f = multiplier q_leader + offset), hence the projection J (d q_pin / d q_pfaff).
Continuous joints take (cos, sin) in Pinocchio's q.

  bench/peers/.venv/bin/python bench/peers/pinocchio_dynamics.py            # write the JSON
  bench/peers/.venv/bin/python bench/peers/pinocchio_dynamics.py --time     # + CRBA ns/call
"""
import argparse
import json
import os
import sys
import time
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
URDF_REL = "data/urdf/turtlebot3_manipulation.urdf"
OUT_REL = "tests/data/pinocchio_turtlebot3_manipulation.json"
SEED = 20261215
N_RANDOM = 4


def pfaff_order(path):
    """pfaff's coordinate rule, re-derived from the XML: movable joints that are not mimic
    followers, depth-first from the root link, children in file order. Also the mimic map."""
    robot = ET.parse(path).getroot()
    joints = robot.findall("joint")
    children = {}
    has_parent = set()
    for j in joints:
        p, c = j.find("parent").get("link"), j.find("child").get("link")
        children.setdefault(p, []).append(j)
        has_parent.add(c)
    roots = [l.get("name") for l in robot.findall("link") if l.get("name") not in has_parent]
    assert len(roots) == 1, roots
    order, mimic = [], {}
    stack = list(reversed(children.get(roots[0], [])))
    while stack:
        j = stack.pop()
        m = j.find("mimic")
        if j.get("type") != "fixed":
            if m is not None:
                mimic[j.get("name")] = (m.get("joint"), float(m.get("multiplier", 1.0)),
                                        float(m.get("offset", 0.0)))
            else:
                order.append(j.get("name"))
        stack.extend(reversed(children.get(j.find("child").get("link"), [])))
    return order, mimic


def joint_value(mimic, name, qd):
    if name in mimic:
        leader, mult, off = mimic[name]
        return mult * qd[leader] + off
    return qd[name]


def pin_q(model, mimic, qd, offset=0):
    """Pinocchio configuration from pfaff's {name: value}; `offset` skips a free-flyer."""
    q = pin.neutral(model)
    for jid in range(1 + offset, model.njoints):
        name, jm = model.names[jid], model.joints[jid]
        x = joint_value(mimic, name, qd)
        if jm.nq == 2:  # continuous: (cos, sin)
            q[jm.idx_q], q[jm.idx_q + 1] = np.cos(x), np.sin(x)
        else:
            q[jm.idx_q] = x
    return q


def projection(model, order, mimic):
    """J = d v_pin / d v_pfaff (nv_pin x nv_pfaff)."""
    J = np.zeros((model.nv, len(order)))
    for jid in range(1, model.njoints):
        name, jm = model.names[jid], model.joints[jid]
        if name in mimic:
            leader, mult, _ = mimic[name]
            J[jm.idx_v, order.index(leader)] = mult
        else:
            J[jm.idx_v, order.index(name)] = 1.0
    return J


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--time", action="store_true", help="also time pinocchio.crba (ns/call)")
    ap.add_argument("--out", default=os.path.join(ROOT, OUT_REL))
    args = ap.parse_args()
    path = os.path.join(ROOT, URDF_REL)
    order, mimic = pfaff_order(path)
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    ff = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    ffdata = ff.createData()
    J = projection(model, order, mimic)
    links = [l.get("name") for l in ET.parse(path).getroot().findall("link")]

    rng = np.random.default_rng(SEED)
    states = [({n: 0.0 for n in order}, {n: 0.0 for n in order})]
    for _ in range(N_RANDOM):
        states.append(({n: float(rng.uniform(-1.5, 1.5)) for n in order},
                       {n: float(rng.uniform(-2.0, 2.0)) for n in order}))
    out_states = []
    for qd, vd in states:
        q = pin_q(model, mimic, qd)
        v = J @ np.array([vd[n] for n in order])
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        nle = pin.nonLinearEffects(model, data, q, v).copy()
        pin.framesForwardKinematics(model, data, q)
        frames = {}
        for l in links:
            fid = model.getFrameId(l, pin.FrameType.BODY)
            assert fid < model.nframes, f"no BODY frame for link {l}"
            frames[l] = [float(x) for x in data.oMf[fid].translation]
        qff = pin_q(ff, mimic, qd, offset=1)
        com = pin.centerOfMass(ff, ffdata, qff)
        out_states.append({
            "q": qd,
            "v": vd,
            "M": (J.T @ M @ J).tolist(),
            "g": (J.T @ g).tolist(),
            "coriolis": (J.T @ (nle - g)).tolist(),
            "frames": frames,
            "total_mass": float(pin.computeTotalMass(ff)),
            "com": [float(x) for x in com],
        })
    doc = {
        "source": "bench/peers/pinocchio_dynamics.py",
        "pin_version": pin.__version__,
        "urdf": URDF_REL,
        "gravity": 9.81,
        "joints": order,
        "mimic": {k: {"leader": a, "multiplier": m, "offset": o} for k, (a, m, o) in mimic.items()},
        "seed": SEED,
        "states": out_states,
    }
    with open(args.out, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print(f"wrote {os.path.relpath(args.out, ROOT)}: {len(out_states)} states, joints {order}, "
          f"pin {pin.__version__}")
    if args.time:
        q = pin_q(model, mimic, states[1][0])
        n = 200000
        for _ in range(1000):
            pin.crba(model, data, q)
        t0 = time.perf_counter_ns()
        for _ in range(n):
            pin.crba(model, data, q)
        dt = (time.perf_counter_ns() - t0) / n
        print(f"{'pinocchio crba (python call)':<32} {dt:10.1f} ns/call  nv_pin={model.nv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
