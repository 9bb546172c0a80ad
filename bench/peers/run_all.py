"""Run pfaff's Rust control step and its CasADi / SymPy peers; print one table.

    bash bench/peers/install.sh && bench/peers/.venv/bin/python bench/peers/run_all.py

Steps:
1. If this interpreter lacks casadi/sympy, run install.sh and re-run under the venv.
2. Rust: `cargo run --release --example bench_report -- --json` from the repo root;
   its last stdout line must be a JSON object with "control_step_ad_ns" and
   "control_step_closed_ns" (and "control_step_generated_ns", the generated step's row). If it fails, say so and go on with the peers.
3. Each peer script with --json, in its own process (each validates against
   wmr_reference.json first and exits non-zero on a miss).
4. Print `implementation | ns/step | ratio vs pfaff AD` and write results.json.
5. Unless --no-rust: examples/casadi_pair.rs, pfaff's step and the casadi peer's shared
   library in one process (values compared first, then interleaved batches): prints
   `ratio_pfaff_ad_over_casadi_c_fixed=` (every call at the same x, t, theta_hat: pfaff's
   `evaluate` vs `wmr_step`) and `ratio_pfaff_ad_over_casadi_c_carried=` (theta_hat carried:
   pfaff's `step` vs `wmr_step` plus the same update); results.json key "casadi_paired".
6. With --pinocchio: pinocchio_cpp.py (Pinocchio's C++ beside pfaff on three trees: values
   compared, then paired timing; its ratio lines are printed and its results go into
   results.json under "pinocchio_cpp"). Opt-in: its first run compiles Pinocchio's headers
   (about 3 minutes); later runs take about 15 s.

Exit status: 0 if every peer validated and timed; 1 if a peer failed; the Rust part
failing only prints a message (unless --require-rust).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO_ROOT = HERE.parent.parent
VENV_PY = HERE / ".venv" / "bin" / "python"
RUST_CMD = "cargo run --release --example bench_report -- --json"
PEERS = [("casadi", "wmr_casadi.py"), ("sympy", "wmr_sympy.py")]


def ensure_env() -> None:
    """Re-exec under bench/peers/.venv, running install.sh first (it is idempotent),
    unless this already is that venv with casadi, sympy and numpy importable."""
    if Path(sys.prefix).resolve() == (HERE / ".venv").resolve():
        try:
            import casadi  # noqa: F401
            import numpy  # noqa: F401
            import sympy  # noqa: F401
            return
        except ImportError:
            pass
    if os.environ.get("PFAFF_PEERS_REEXEC"):
        sys.exit("run_all: casadi/sympy still missing after install.sh; see its output")
    print("run_all: running install.sh, then re-running under the venv", file=sys.stderr)
    subprocess.run(["bash", str(HERE / "install.sh")], check=True)
    env = dict(os.environ, PFAFF_PEERS_REEXEC="1")
    os.execve(str(VENV_PY), [str(VENV_PY), str(Path(__file__).resolve())] + sys.argv[1:], env)


def last_json_line(stdout: str):
    for line in reversed(stdout.strip().splitlines()):
        line = line.strip()
        if line:
            return json.loads(line)
    raise ValueError("no output")


def run_rust(cmd: str, timeout: float) -> dict:
    """Run pfaff's bench_report; return its JSON, or {"error": ...}."""
    print(f"run_all: rust: {cmd}  (cwd {REPO_ROOT})", file=sys.stderr)
    t0 = time.perf_counter()
    try:
        p = subprocess.run(shlex.split(cmd), cwd=REPO_ROOT, capture_output=True, text=True,
                           timeout=timeout)
    except FileNotFoundError as exc:
        return {"error": f"could not start: {exc}", "command": cmd}
    except subprocess.TimeoutExpired:
        return {"error": f"timed out after {timeout:.0f} s", "command": cmd}
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        tail = "\n".join(p.stderr.strip().splitlines()[-15:])
        return {"error": f"exit status {p.returncode}", "command": cmd, "stderr_tail": tail}
    try:
        data = last_json_line(p.stdout)
    except ValueError as exc:
        return {"error": f"last stdout line is not JSON ({exc})", "command": cmd,
                "stdout_tail": p.stdout.strip()[-500:]}
    if not isinstance(data, dict):
        return {"error": "last stdout line is JSON but not an object", "command": cmd}
    missing = [k for k in ("control_step_ad_ns", "control_step_closed_ns") if k not in data]
    if missing:
        return {"error": f"JSON lacks {missing}", "command": cmd, "json": data}
    return {"command": cmd, "wall_s": wall, **data}


def run_peer(name: str, script: str, quick: bool, reference: str | None) -> dict:
    cmd = [sys.executable, str(HERE / script), "--json"]
    if quick:
        cmd.append("--quick")
    if reference:
        cmd += ["--reference", reference]
    print(f"run_all: {name}: {' '.join(cmd)}", file=sys.stderr)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=HERE, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    sys.stderr.write(p.stderr)
    if p.returncode != 0:
        return {"error": f"{script} exited with status {p.returncode}"
                         + (" (VALIDATION FAILED)" if p.returncode == 2 else "")}
    try:
        res = last_json_line(p.stdout)
    except ValueError as exc:
        return {"error": f"{script}: last stdout line is not JSON ({exc})"}
    res["wall_s"] = wall
    return res


def machine_info() -> dict:
    info = {"platform": platform.platform(), "python": platform.python_version(),
            "cpus": os.cpu_count()}
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                info["cpu"] = line.split(":", 1)[1].strip()
                break
        info["loadavg_start"] = Path("/proc/loadavg").read_text().split()[:3]
    except OSError:
        pass
    return info


def table_rows(rust: dict, casadi: dict, sympy: dict) -> list[dict]:
    rows = [
        ("pfaff AD (Rust, release)", rust.get("control_step_ad_ns")),
        ("pfaff closed form (Rust, release)", rust.get("control_step_closed_ns")),
        ("pfaff generated Rust (traced step, release)", rust.get("control_step_generated_ns")),
        ("CasADi SX -> C (cc -O3), C loop", casadi.get("c_codegen_ns")),
        ("CasADi SX Function, Python call (DM args)", casadi.get("python_call_ns")),
        ("CasADi SX Function, Python call (numpy args)", casadi.get("python_call_numpy_ns")),
        ("CasADi generated .so via external, Python call", casadi.get("so_python_call_ns")),
        ("SymPy lambdify[math], Python call", sympy.get("math_call_ns")),
        ("SymPy lambdify[numpy], Python call", sympy.get("numpy_call_ns")),
    ]
    ad = rust.get("control_step_ad_ns")
    out = []
    for label, ns in rows:
        ratio = ns / ad if (ns is not None and ad) else None
        out.append({"implementation": label, "ns_per_step": ns, "ratio_vs_pfaff_ad": ratio})
    return out


def headline_ratios(rust: dict, casadi: dict, sympy: dict) -> list[str]:
    """The issue's ratios: pfaff's fastest step vs CasADi's C and vs SymPy lambdify (goal: SymPy
    at least 50x slower than pfaff's fastest step)."""
    steps = {k: rust.get(k) for k in ("control_step_ad_ns", "control_step_closed_ns",
                                      "control_step_generated_ns")}
    steps = {k: v for k, v in steps.items() if v}
    if not steps:
        return []
    best_key = min(steps, key=steps.get)
    best = steps[best_key]
    lines = [f"\npfaff's fastest step: {best_key} = {best:.1f} ns"]
    c = casadi.get("c_codegen_ns")
    if c:
        lines.append(f"ratio_pfaff_fastest_over_casadi_c={best / c:.2f}")
        if rust.get("control_step_ad_ns"):
            lines.append(f"ratio_pfaff_ad_over_casadi_c={rust['control_step_ad_ns'] / c:.2f}")
            lines.append("  (unpaired: two processes, and pfaff's step carries and projects "
                         "theta_hat while the C loop does not; the paired "
                         "ratio_pfaff_ad_over_casadi_c_fixed/_carried lines below compare the "
                         "same work in one process)")
    fastest_sympy = min((v for k, v in sympy.items()
                         if k in ("math_call_ns", "numpy_call_ns") and v), default=None)
    if fastest_sympy:
        r = fastest_sympy / best
        lines.append(f"ratio_sympy_over_pfaff_fastest={r:.1f} (goal >= 50: "
                     f"{'met' if r >= 50 else 'missed'})")
    return lines


def print_table(rows: list[dict]) -> None:
    w = max(len(r["implementation"]) for r in rows)
    print(f"{'implementation':<{w}} | {'ns/step':>12} | ratio vs pfaff AD")
    print(f"{'-' * w}-+-{'-' * 12}-+-{'-' * 17}")
    for r in rows:
        ns = "n/a" if r["ns_per_step"] is None else f"{r['ns_per_step']:.1f}"
        ratio = "n/a" if r["ratio_vs_pfaff_ad"] is None else f"{r['ratio_vs_pfaff_ad']:.2f}x"
        print(f"{r['implementation']:<{w}} | {ns:>12} | {ratio}")


def ns_rows(stdout: str) -> dict:
    """`<label> <ns> ns/call ...` lines as {label: ns}."""
    out = {}
    for line in stdout.splitlines():
        parts = line.split(" ns/call")[0].rsplit(None, 1)
        if " ns/call" in line and len(parts) == 2:
            try:
                out[parts[0].strip()] = float(parts[1])
            except ValueError:
                pass
    return out


def multibody_rows(skip_rust: bool) -> list[dict]:
    """The mass matrix M(q) of the TurtleBot3 + OpenMANIPULATOR-X: Pinocchio's crba (called
    from Python: its only Python path, call overhead included) beside pfaff's CRBA (Rust,
    `examples/multibody_timing.rs`). The Pinocchio script writes its reference JSON to a
    scratch file here, never over the committed one."""
    rows = []
    scratch = HERE / "build" / "pinocchio_scratch.json"
    scratch.parent.mkdir(exist_ok=True)
    cmd = [sys.executable, str(HERE / "pinocchio_dynamics.py"), "--time", "--out", str(scratch)]
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO_ROOT)
    pin = ns_rows(p.stdout) if p.returncode == 0 else {}
    if p.returncode != 0:
        print(f"ERROR: pinocchio_dynamics.py: {p.stderr.strip()[-400:]}")
    rs = {}
    if not skip_rust:
        cmd = ["cargo", "run", "--release", "--quiet", "--example", "multibody_timing"]
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO_ROOT)
        rs = ns_rows(p.stdout) if p.returncode == 0 else {}
        if p.returncode != 0:
            print(f"ERROR: multibody_timing: {p.stderr.strip()[-400:]}")
    for label, ns in list(pin.items()) + list(rs.items()):
        rows.append({"implementation": label, "ns_per_call": ns})
    return rows


def run_pinocchio_cpp(quick: bool) -> dict:
    """pinocchio_cpp.py in its own process: its output is shown as it runs; returns its
    results JSON, or {"error": ...} if it failed (a value mismatch included)."""
    out = HERE / ".build" / "pinocchio_results.json"
    cmd = [sys.executable, str(HERE / "pinocchio_cpp.py"), "--out", str(out)]
    if quick:
        cmd += ["--rounds", "3", "--pairs", "7"]
    print("\nPinocchio (C++) vs pfaff, paired (pinocchio_cpp.py):", flush=True)
    p = subprocess.run(cmd, cwd=REPO_ROOT)
    if p.returncode != 0:
        print(f"ERROR: pinocchio_cpp.py exited {p.returncode}")
        return {"error": f"pinocchio_cpp.py exited {p.returncode}"}
    try:
        return json.loads(out.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        return {"error": f"pinocchio_cpp.py wrote no readable {out}: {exc}"}


def run_casadi_pair(so: str, quick: bool) -> dict:
    """examples/casadi_pair.rs: pfaff's step and CasADi's generated C (the casadi peer's
    shared library) in one process, values compared, then interleaved batches. Returns its
    JSON, or {"error": ...}."""
    cmd = ["cargo", "run", "--release", "--quiet", "--example", "casadi_pair", "--",
           "--so", so, "--json"] + (["--quick"] if quick else [])
    print(f"run_all: paired: {' '.join(cmd)}", file=sys.stderr)
    p = subprocess.run(cmd, cwd=REPO_ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        return {"error": f"casadi_pair exited {p.returncode}: {p.stderr.strip()[-400:]}"}
    try:
        res = last_json_line(p.stdout)
    except ValueError as exc:
        return {"error": f"casadi_pair: last stdout line is not JSON ({exc})"}
    return {"command": " ".join(cmd), **res}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer timing repeats in the peers")
    ap.add_argument("--no-rust", action="store_true", help="skip the cargo command")
    ap.add_argument("--require-rust", action="store_true",
                    help="exit non-zero if the Rust command fails")
    ap.add_argument("--rust-cmd", default=RUST_CMD,
                    help=f"command for pfaff's numbers (default: {RUST_CMD!r})")
    ap.add_argument("--rust-timeout", type=float, default=1800.0,
                    help="seconds allowed for the Rust command, build included")
    ap.add_argument("--reference", help="path to wmr_reference.json (passed to the peers)")
    ap.add_argument("--out", default=str(HERE / "results.json"))
    ap.add_argument("--pinocchio", action="store_true",
                    help="also run pinocchio_cpp.py (Pinocchio C++ vs pfaff, paired ratios)")
    a = ap.parse_args()
    ensure_env()

    started = datetime.now(timezone.utc).isoformat(timespec="seconds")
    machine = machine_info()
    if a.no_rust:
        rust = {"error": "skipped (--no-rust)"}
    else:
        rust = run_rust(a.rust_cmd, a.rust_timeout)   # first: its build must not overlap peers
    peers = {name: run_peer(name, script, a.quick, a.reference) for name, script in PEERS}
    try:
        machine["loadavg_end"] = Path("/proc/loadavg").read_text().split()[:3]
    except OSError:
        pass

    print()
    if "error" in rust:
        print(f"NOTE: pfaff's Rust numbers are missing: {rust['error']}")
        for k in ("stderr_tail", "stdout_tail"):
            if rust.get(k):
                print("  " + rust[k].replace("\n", "\n  "))
        print("  (ratios vs pfaff AD are n/a; the peers' results follow)\n")
    for name, res in peers.items():
        if "error" in res:
            print(f"ERROR: peer {name}: {res['error']}")
    rows = table_rows(rust, peers["casadi"], peers["sympy"])
    print_table(rows)
    speed = headline_ratios(rust, peers["casadi"], peers["sympy"])
    for line in speed:
        print(line)
    if "sympy" in peers and "best_backend" in peers["sympy"]:
        print(f"\nSymPy: faster lambdify back end per scalar call: "
              f"modules={peers['sympy']['best_backend']!r}")

    paired = None
    if not a.no_rust and "error" not in peers["casadi"] and not peers["casadi"].get("so_path"):
        # no `cc`: the casadi peer skipped its C build (its rows say so), so there is nothing
        # to pair with; a skip, as for the C-loop row, not a failure
        print("\nNOTE: paired CasADi timing skipped: the casadi peer built no shared library "
              f"({peers['casadi'].get('c_validation', 'no C build')})")
    elif not a.no_rust and "error" not in peers["casadi"]:
        paired = run_casadi_pair(peers["casadi"].get("so_path"), a.quick)
        if "error" in paired:
            print(f"\nERROR: paired CasADi timing: {paired['error']}")
        else:
            print("\npfaff AD step and CasADi SX -> C in one process (examples/casadi_pair.rs, "
                  f"median of {paired['pairs']} interleaved pairs; values agree to "
                  f"{paired['values_max_rel_diff']:.1e}):")
            print(f"  fixed x, t, theta_hat: pfaff evaluate {paired['pfaff_fixed_ns']:.1f} ns, "
                  f"CasADi {paired['casadi_c_fixed_ns']:.1f} ns")
            print(f"  theta_hat carried:     pfaff step {paired['pfaff_carried_ns']:.1f} ns, "
                  f"CasADi + update {paired['casadi_c_carried_ns']:.1f} ns")
            print(f"ratio_pfaff_ad_over_casadi_c_fixed={paired['ratio_fixed']:.2f}")
            print(f"ratio_pfaff_ad_over_casadi_c_carried={paired['ratio_carried']:.2f}")

    mb_rows = multibody_rows(a.no_rust)
    if mb_rows:
        print("\nMass matrix M(q), TurtleBot3 Waffle Pi + OpenMANIPULATOR-X (CRBA):")
        w = max(len(r["implementation"]) for r in mb_rows)
        for r in mb_rows:
            print(f"  {r['implementation']:<{w}} | {r['ns_per_call']:>10.1f} ns/call")

    pin_cpp = None
    if a.pinocchio:
        pin_cpp = run_pinocchio_cpp(a.quick)
    results = {"started_utc": started, "machine": machine, "timed_case":
               "C_near_reference_unsaturated", "rust": rust, **peers, "table": rows,
               "multibody_table": mb_rows}
    if paired is not None:
        results["casadi_paired"] = paired
    if pin_cpp is not None:
        results["pinocchio_cpp"] = pin_cpp
    Path(a.out).write_text(json.dumps(results, indent=1, sort_keys=True) + "\n")
    print(f"\nrun_all: wrote {a.out}")

    if paired is not None and "error" in paired:
        peers["casadi_paired"] = paired
    if pin_cpp is not None and "error" in pin_cpp:
        peers["pinocchio_cpp"] = pin_cpp
    failed = [n for n, r in peers.items() if "error" in r]
    if failed or (a.require_rust and "error" in rust):
        sys.exit(1)


if __name__ == "__main__":
    main()
