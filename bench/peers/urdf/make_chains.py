#!/usr/bin/env python3
"""Write the serial-chain URDFs of the Pinocchio (C++) peer (bench/peers/pinocchio_cpp.py):

  arm7.urdf     a 7-link serial arm
  chain30.urdf  a 30-link chain

Fixed base, revolute joints only, with varied unit axes (x, y, z, their negatives and
oblique ones whose components are exact decimals), joint origins with offsets and rotations
(xyz and rpy), masses, centres of mass off the joint axes, and full (non-diagonal) inertia
tensors (principal moments obeying the triangle inequality, rotated by a random rotation).
Deterministic (seeded); the outputs are committed, so this only needs re-running to change
them. Plain Python 3 (no third-party modules):

  python3 bench/peers/urdf/make_chains.py
"""
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))

# Unit axes whose decimal components give a norm of 1 to the last bit or two.
AXES = [
    (0.0, 0.0, 1.0),
    (0.0, 1.0, 0.0),
    (1.0, 0.0, 0.0),
    (0.0, -1.0, 0.0),
    (0.6, 0.8, 0.0),
    (0.0, 0.6, -0.8),
    (0.48, 0.6, 0.64),
    (0.0, 0.0, -1.0),
    (-0.8, 0.0, 0.6),
]


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]


def full_inertia(rng, mass):
    """R diag(a, b, c) R^T with a, b, c a valid set of principal moments."""
    while True:
        a, b, c = (mass * rng.uniform(0.002, 0.02) for _ in range(3))
        if a + b > c and b + c > a and a + c > b:
            break
    R = rpy_matrix(rng.uniform(-math.pi, math.pi), rng.uniform(-1.2, 1.2), rng.uniform(-math.pi, math.pi))
    d = (a, b, c)
    return [[sum(R[i][k] * d[k] * R[j][k] for k in range(3)) for j in range(3)] for i in range(3)]


def fmt(x):
    return f"{x:.9g}"


def link(name, rng, mass_range):
    m = rng.uniform(*mass_range)
    inertia = full_inertia(rng, m)
    com = [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(0.0, 0.15)]
    # Some inertial frames rotated (the tensor is then given in that frame).
    rpy = [rng.uniform(-0.5, 0.5) for _ in range(3)] if rng.random() < 0.4 else [0.0, 0.0, 0.0]
    i = inertia
    return (
        f'  <link name="{name}">\n'
        f"    <inertial>\n"
        f'      <origin xyz="{" ".join(map(fmt, com))}" rpy="{" ".join(map(fmt, rpy))}"/>\n'
        f'      <mass value="{fmt(m)}"/>\n'
        f'      <inertia ixx="{fmt(i[0][0])}" ixy="{fmt(i[0][1])}" ixz="{fmt(i[0][2])}" '
        f'iyy="{fmt(i[1][1])}" iyz="{fmt(i[1][2])}" izz="{fmt(i[2][2])}"/>\n'
        f"    </inertial>\n"
        f"  </link>\n"
    )


def chain(name, n, seed):
    rng = random.Random(seed)
    out = [f'<?xml version="1.0"?>\n<!-- Written by bench/peers/urdf/make_chains.py (seed {seed}); do not edit. -->\n<robot name="{name}">\n']
    out.append(link("base", rng, (2.0, 4.0)))
    for k in range(1, n + 1):
        parent = "base" if k == 1 else f"link{k - 1}"
        axis = AXES[(k * 5 + seed) % len(AXES)]
        xyz = [rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08), rng.uniform(0.05, 0.3)]
        rpy = [rng.uniform(-0.7, 0.7) for _ in range(3)]
        out.append(
            f'  <joint name="joint{k}" type="revolute">\n'
            f'    <parent link="{parent}"/>\n'
            f'    <child link="link{k}"/>\n'
            f'    <origin xyz="{" ".join(map(fmt, xyz))}" rpy="{" ".join(map(fmt, rpy))}"/>\n'
            f'    <axis xyz="{" ".join(map(fmt, axis))}"/>\n'
            f'    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>\n'
            f"  </joint>\n"
        )
        out.append(link(f"link{k}", rng, (0.2, 3.0)))
    out.append("</robot>\n")
    path = os.path.join(HERE, f"{name}.urdf")
    with open(path, "w") as f:
        f.write("".join(out))
    print(f"wrote {os.path.relpath(path)}: {n} revolute joints")


if __name__ == "__main__":
    chain("arm7", 7, 7)
    chain("chain30", 30, 30)
