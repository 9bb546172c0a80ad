#!/usr/bin/env python3
"""Cross-check of `pfaff export --format sympy` (issue 10, part 6).

For every robot: run `pfaff export`, exec the Python source after `import sympy`, evaluate
`exprs` at seeded random states (the source re-run by SymPy with each state's values as
30-digit sympy.Float in place of the symbols) and write the states and values to
tests/data/export_sympy_values.json with provenance. The Rust test tests/export.rs compares that
file with pfaff's own f64 evaluation to 1e-12, so `cargo test` needs no Python.

Also: for paper-wmr, `sympy.simplify(exprs["D"].det())` must be the constant
-2 k1^2 L theta1 theta3 of spec S-5 (printed), and the values must equal `pfaff eval`'s at the
same states to 1e-12.

--check: regenerate everything in memory and exit non-zero on any mismatch with the committed
JSON (1e-12 relative), with `pfaff eval`, or in the determinant; writes nothing.

Usage: python3 scripts/check_export.py [--pfaff target/release/pfaff] [--check]
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import time

import sympy

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OUT = os.path.join(ROOT, "tests", "data", "export_sympy_values.json")
THETA_HAT = "0.5,0.01,0.2,0.9,0.3,0.02"
SEED = 20261215
N_STATES = 20
TOL = 1e-12

# (name in the JSON, extra pfaff export arguments)
ROBOTS = [("paper-wmr", ["--robot", "paper-wmr", "--theta-hat", THETA_HAT]), ("car", ["--robot", "car"])]
ROBOTS += [(f"trailers-{n}", ["--robot", f"trailers-{n}"]) for n in range(1, 11)]
ROBOTS += [("mobile-manipulator", ["--robot", "mobile-manipulator"])]
# The paper WMR's whole control step (`--what control`): its inputs are the state, theta_hat,
# zeta, zeta_dot, the reference sample and dt. Last, so the states drawn for the robots above
# do not change.
ROBOTS += [("paper-wmr-control", ["--robot", "paper-wmr", "--what", "control"])]


def state_range(name, robot):
    """Sampling interval of one state entry: angles and positions in [-pi, pi], speeds in
    [-2, 2], the car's steering angle in [-1, 1] (the chart |phi| < pi/2 of S(q)). For the
    control step: theta_hat in [0.01, 2] (theta_hat1, theta_hat3 > 0 keep D_hat invertible, as
    the projection does), zeta in [-0.2, 0.2], reference rates in [-2, 2], dt in [0.001, 0.05]."""
    if robot == "car" and name == "phi":
        return (-1.0, 1.0)
    if robot == "paper-wmr-control":
        if name.startswith("theta_hat"):
            return (0.01, 2.0)
        if name.startswith("zeta"):
            return (-0.2, 0.2)
        if name.startswith("y_r_d"):
            return (-2.0, 2.0)
        if name == "dt":
            return (0.001, 0.05)
    return (-math.pi, math.pi) if not (name in ("v", "omega", "v_r") or name.endswith("_dot")) else (-2.0, 2.0)


def run_export(pfaff, args):
    t0 = time.time()
    src = subprocess.run([pfaff, "export", "--format", "sympy", *args], check=True,
                         capture_output=True, text=True).stdout
    return src, time.time() - t0


class _AtState:
    """The `sympy` the exported source sees when it is evaluated at one state: real SymPy,
    except that `sympy.Symbol(name)` is the state's value as a 30-digit `sympy.Float`. Every
    temporary and every entry is then computed by SymPy itself (its Rationals, functions and
    Matrix), in exact-enough arithmetic, without building the (large) symbolic trees."""

    def __init__(self, values):
        self._values = values

    def __getattr__(self, name):
        return getattr(sympy, name)

    def Symbol(self, name):  # noqa: N802 (sympy's name)
        return sympy.Float(self._values[name], 30)


def _importing(fake):
    """Builtins under which the export's own `import sympy` binds `fake`."""
    import builtins
    real = builtins.__import__

    def imp(name, *args, **kwargs):
        return fake if name == "sympy" else real(name, *args, **kwargs)

    b = dict(builtins.__dict__)
    b["__import__"] = imp
    return b


def evaluate(src, robot, rng):
    ns = {"sympy": sympy}
    exec(src, ns)  # symbolically once: defines state, exprs, conditions
    names = [str(s) for s in ns["state"]]
    states = [[rng.uniform(*state_range(n, robot)) for n in names] for _ in range(N_STATES)]
    values = {key: [] for key in ns["exprs"]}
    code = compile(src, f"<pfaff export {robot}>", "exec")
    for x in states:
        at = {"__builtins__": _importing(_AtState(dict(zip(names, x))))}
        exec(code, at)
        for key, m in at["exprs"].items():
            values[key].append([float(v) for v in m])
    return ns, names, states, values


def close(a, b):
    return abs(a - b) <= TOL * max(1.0, abs(b))


def det_check(ns):
    """simplify(det D) for paper-wmr vs -2 k1^2 L theta1 theta3 (spec S-5), eq. 52 values."""
    R = sympy.Rational
    r, b, d, m_w, m_c, i_w, i_m, i_c, k1 = (R(s) for s in
        ("0.15", "0.75", "0.3", "1", "36", "0.005", "0.0025", "15.625", "7.2"))
    L = R("0.1")
    m = m_c + 2 * m_w
    inertia = i_c + m_c * d**2 + 2 * m_w * b**2 + 2 * i_m
    theta1, theta3 = 1 / (m * r), b / (inertia * r)
    want = -2 * k1**2 * L * theta1 * theta3
    t0 = time.time()
    got = sympy.simplify(ns["exprs"]["D"].det())
    dt = time.time() - t0
    ok = got.is_number and close(float(got), float(want))
    print(f"paper-wmr: simplify(det D) = {got} = {float(got) if got.is_number else got!r} "
          f"(spec S-5: -2 k1^2 L theta1 theta3 = {float(want)!r}; {dt:.2f} s) -> {'ok' if ok else 'MISMATCH'}")
    return ok


def pfaff_eval_check(pfaff, states, values):
    """paper-wmr: the SymPy values equal `pfaff eval`'s M2 … D at the same states."""
    bad = 0
    for i, x in enumerate(states):
        out = subprocess.run([pfaff, "eval", "--state", ",".join(repr(v) for v in x)],
                             check=True, capture_output=True, text=True).stdout
        ev = json.loads(out)
        for key in ("M2", "C2", "B2", "f_x", "g_x", "h", "Lf_h", "Lf2_h", "D"):
            flat = ev[key]
            flat = [v for row in flat for v in row] if flat and isinstance(flat[0], list) else flat
            for a, b in zip(values[key][i], flat):
                if not close(a, b):
                    bad += 1
                    print(f"  paper-wmr {key} state {i}: sympy {a!r} vs pfaff eval {b!r}")
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pfaff", default=None, help="pfaff binary (default target/release/pfaff, else target/debug/pfaff)")
    ap.add_argument("--check", action="store_true", help="compare with the committed JSON, write nothing")
    a = ap.parse_args()
    pfaff = a.pfaff
    if pfaff is None:
        for c in ("release", "debug"):
            p = os.path.join(ROOT, "target", c, "pfaff")
            if os.path.exists(p):
                pfaff = p
                break
    if pfaff is None:
        sys.exit("check_export.py: build pfaff first (cargo build --release) or pass --pfaff")
    rng = random.Random(SEED)
    t_start = time.time()
    doc = {
        "provenance": {
            "script": "scripts/check_export.py",
            "sympy": sympy.__version__,
            "python": sys.version.split()[0],
            "seed": SEED,
            "states_per_robot": N_STATES,
            "theta_hat": THETA_HAT,
            "evaluation": "the exported source executed by SymPy with each symbol replaced by sympy.Float(value, 30)",
            "layout": "values[key][state] = entries row-major",
        },
        "robots": {},
    }
    failures = 0
    for name, args in ROBOTS:
        src, t_export = run_export(pfaff, args)
        t0 = time.time()
        ns, names, states, values = evaluate(src, name, rng)
        print(f"{name}: export {t_export:.2f} s, {len(src)} bytes, exec + {N_STATES} states {time.time() - t0:.2f} s, "
              f"{len(ns['conditions'])} conditions; {src.splitlines()[1].lstrip('# ')}")
        doc["robots"][name] = {"args": args, "state_names": names, "states": states, "values": values}
        if name == "paper-wmr":
            failures += 0 if det_check(ns) else 1
            failures += pfaff_eval_check(pfaff, states, values)
    if a.check:
        with open(OUT) as fh:
            old = json.load(fh)
        for name, r in doc["robots"].items():
            o = old["robots"].get(name)
            if o is None or o["states"] != r["states"] or set(o["values"]) != set(r["values"]):
                print(f"{name}: states or keys differ from {OUT}")
                failures += 1
                continue
            for key, vals in r["values"].items():
                for i, (row, orow) in enumerate(zip(vals, o["values"][key])):
                    for a_, b_ in zip(row, orow):
                        if not close(a_, b_):
                            failures += 1
                            print(f"  {name} {key} state {i}: now {a_!r}, committed {b_!r}")
        print(f"check: {failures} mismatch(es), {time.time() - t_start:.1f} s")
        sys.exit(1 if failures else 0)
    with open(OUT, "w") as fh:
        json.dump(doc, fh, separators=(",", ":"))
        fh.write("\n")
    print(f"wrote {os.path.relpath(OUT, ROOT)} ({failures} mismatch(es), {time.time() - t_start:.1f} s)")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
