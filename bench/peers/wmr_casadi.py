"""CasADi peer of pfaff's WMR control step (spec S-5/S-6).

The step is built the way a CasADi user would: an SX graph of h, f(x, theta) and
g(x, theta); the Lie derivatives and the decoupling matrix come from
`casadi.jacobian`, the reference derivatives from differentiating yr(t), and the
regressor W from the Jacobian of L_f^2 h + D ua with respect to theta. No closed
form is pasted in.

    python wmr_casadi.py [--json] [--reference PATH] [--quick]

It validates against every case of wmr_reference.json (exit 2 on any miss), then
times (a) the CasADi Function called from Python, (b) the C code CasADi
generates, compiled with `cc -O3` and timed by a C harness (the fair comparison
with compiled Rust; its outputs are validated too), and (c) the same generated C
as a shared library loaded back with `casadi.external` and called from Python.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import timeit
from pathlib import Path

import casadi as ca
import numpy as np

import peers_common as pc

BUILD = pc.HERE / "build"


def build_step():
    """Return (step, diag): CasADi Functions of the control step and its intermediates."""
    x = ca.SX.sym("x", 5)            # [x0, y0, phi, v, omega]
    t = ca.SX.sym("t")
    th = ca.SX.sym("theta_hat", 6)   # P6 parameters (estimate)
    sigma = ca.SX.sym("sigma")
    ua = ca.SX.sym("ua", 2)          # placeholder input, for W
    x0, y0, phi, v, w = x[0], x[1], x[2], x[3], x[4]

    # model in theta-form (S-4): xdot = f(x, theta) + g(x, theta) ua
    f = ca.vertcat(v * ca.cos(phi), v * ca.sin(phi), w,
                   th[1] * w**2 - 2 * pc.k2 * th[3] * v,
                   -2 * pc.k2 * th[4] * w - th[5] * v * w)
    g = ca.vertcat(ca.SX.zeros(3, 2),
                   ca.horzcat(pc.k1 * th[0], pc.k1 * th[0]),
                   ca.horzcat(pc.k1 * th[2], -pc.k1 * th[2]))
    h = ca.vertcat(x0 + pc.L * ca.cos(phi), y0 + pc.L * ca.sin(phi))   # (49)

    # Lie derivatives, by Jacobians
    Lf_h = ca.mtimes(ca.jacobian(h, x), f)
    dLf_h = ca.jacobian(Lf_h, x)
    Lf2_h = ca.mtimes(dLf_h, f)
    D = ca.mtimes(dLf_h, g)

    # reference (51) and its time derivatives
    yr = ca.vertcat(pc.XG + pc.RREF * ca.sin(2 * pc.WR * t), pc.YG + pc.RREF * ca.sin(pc.WR * t))
    yrd = ca.jacobian(yr, t)
    yrdd = ca.jacobian(yrd, t)

    e = h - yr
    ed = Lf_h - yrd
    eta = yrdd + pc.beta1 * (yrd - Lf_h) + pc.beta2 * (yr - h)
    ua_cmd = ca.solve(D, eta - Lf2_h)
    ua_sat = ca.fmin(ca.fmax(ua_cmd, -pc.U_MAX), pc.U_MAX)

    # W(x, ua) = d(L_f^2 h + D ua)/d theta, then evaluated at the applied input
    W_of_ua = ca.jacobian(Lf2_h + ca.mtimes(D, ua), th)
    W = ca.substitute(W_of_ua, ua, ua_sat)

    eps = ed + pc.alpha * e
    Gam = ca.diag(ca.DM(pc.GAMMA))
    th_dot = ca.mtimes(Gam, ca.mtimes(W.T, eps)) - sigma * ca.mtimes(Gam, th)

    step = ca.Function("wmr_step", [x, t, th, sigma], [ua_cmd, ua_sat, W, th_dot],
                       ["x", "t", "theta_hat", "sigma"],
                       ["ua_cmd", "ua_sat", "W_at_ua_sat", "theta_hat_dot"])
    diag = ca.Function("wmr_diag", [x, t, th],
                       [h, Lf_h, yr, yrd, yrdd, e, ed, eta, eps, Lf2_h, D],
                       ["x", "t", "theta_hat"], pc.DIAG_KEYS)
    return step, diag


def outputs_from_casadi(res) -> dict:
    """CasADi DM outputs -> row-major nested lists keyed like the reference."""
    return {name: np.array(res[i]).reshape(shape).tolist()
            for i, (name, shape) in enumerate(pc.STEP_OUTPUTS)}


def validate_function(fun, ref: dict, who: str, diag=None) -> dict:
    val = pc.Validator(who)
    for case in ref["test_cases"]:
        xs, t, th = pc.case_inputs(case)
        for sigma in (pc.SIGMA, 0.0):
            val.check_step(f"{case['name']}(sigma={sigma})",
                           outputs_from_casadi(fun(xs, t, th, sigma)), case, sigma)
        if diag is not None:
            hat = diag(xs, t, th)
            tru = diag(xs, t, ref["theta_true"])
            for i, name in enumerate(pc.DIAG_KEYS):
                got = np.array(hat[i]).tolist()
                want = case[name] if name in case else case["inputs"][name]
                val.check(f"{case['name']}.{name}", got, want)
            val.check(f"{case['name']}.Lf2_h", np.array(tru[9]).tolist(), case["Lf2_h"])
            val.check(f"{case['name']}.D", np.array(tru[10]).tolist(), case["D"])
    return val.finish()


def time_python_call(fun, ref: dict, quick: bool, inputs: str = "DM") -> float:
    """Median ns per call of fun(x, t, theta_hat, sigma) from Python, on case C.

    inputs="DM": arguments converted to casadi.DM once, outside the loop (the cheapest
    way to call from Python); inputs="numpy": numpy arrays and floats, converted by
    CasADi on every call. Outputs stay casadi.DM in both (no conversion timed).
    """
    xs, t, th = pc.case_inputs(pc.timing_case(ref))
    if inputs == "DM":
        args = (ca.DM(xs), ca.DM(t), ca.DM(th), ca.DM(pc.SIGMA))
    else:
        args = (np.array(xs), t, np.array(th), pc.SIGMA)
    timer = timeit.Timer(lambda: fun(*args))
    number, _ = timer.autorange()              # >= 0.2 s per repeat
    if quick:
        number = max(1, number // 4)
    reps = timer.repeat(repeat=3 if quick else 7, number=number)
    return pc.median_ns([r / number * 1e9 for r in reps])


def generate_c() -> Path:
    """Write build/wmr_casadi_gen.{c,h} with CasADi's code generator."""
    BUILD.mkdir(exist_ok=True)
    step, _ = build_step()
    cg = ca.CodeGenerator("wmr_casadi_gen.c", {"main": False, "with_header": True})
    cg.add(step)
    cg.generate(str(BUILD) + "/")
    return BUILD / "wmr_casadi_gen.c"


def run_harness(ref: dict, quick: bool) -> dict:
    """Compile the generated C with the harness at -O3, validate its output, time it."""
    cc = shutil.which("cc")
    if cc is None:
        print("casadi: no 'cc' on PATH: skipping the C code-generation timing", file=sys.stderr)
        return {"c_codegen_ns": None, "c_validation": "skipped (no cc)"}
    src = generate_c()
    exe = BUILD / "wmr_casadi_harness"
    cmd = [cc, "-O3", "-o", str(exe), str(pc.HERE / "wmr_casadi_harness.c"), str(src),
           "-I", str(BUILD), "-lm"]
    subprocess.run(cmd, check=True)
    lines = [str(len(ref["test_cases"]))]
    # the harness times the last case it reads, which must be the agreed timing case
    assert ref["test_cases"][-1] is pc.timing_case(ref)
    for case in ref["test_cases"]:
        xs, t, th = pc.case_inputs(case)
        lines.append(" ".join(repr(float(v)) for v in xs + [t] + th + [pc.SIGMA]))
    iters, reps = (200_000, 3) if quick else (2_000_000, 7)
    out = subprocess.run([str(exe), str(iters), str(reps)], input="\n".join(lines) + "\n",
                         capture_output=True, text=True, check=True).stdout.splitlines()
    val = pc.Validator("casadi C codegen")
    ns = []
    for line in out:
        tok = line.split()
        if tok[0] == "OUT":
            k, v = int(tok[1]), [float(s) for s in tok[2:]]
            case = ref["test_cases"][k]
            res = {"ua_cmd": v[0:2], "ua_sat": v[2:4],
                   "W_at_ua_sat": np.array(v[4:16]).reshape(6, 2).T.tolist(),  # column-major
                   "theta_hat_dot": v[16:22]}
            val.check_step(f"C:{case['name']}", res, case, pc.SIGMA)
        elif tok[0] == "NS":
            ns.append(float(tok[2]))
    if val.n != 22 * len(ref["test_cases"]):
        sys.exit(f"casadi: harness printed {val.n} output values, expected "
                 f"{22 * len(ref['test_cases'])}")
    res = {"c_validation": val.finish(), "c_codegen_ns": pc.median_ns(ns),
           "c_codegen_ns_all_repeats": ns, "c_compiler": subprocess.run(
               [cc, "--version"], capture_output=True, text=True).stdout.splitlines()[0],
           "c_flags": "-O3", "c_iters_per_repeat": iters}

    # the same generated C as a shared library, called back from Python and timed in one
    # process beside pfaff's step by examples/casadi_pair.rs (run_all.py). Without
    # -fno-semantic-interposition GCC may not inline the generated file's global helpers
    # (casadi_sq, casadi_fmin, casadi_fmax) in a -fPIC build, and each becomes a PLT call:
    # 75.5 ns per call against 68 ns for the harness's static build (2026-12-24); with the
    # flag the library is as fast as the static build.
    so = BUILD / "wmr_casadi_gen.so"
    subprocess.run([cc, "-O3", "-shared", "-fPIC", "-fno-semantic-interposition", "-o", str(so),
                    str(src), "-lm"], check=True)
    res["so_path"] = str(so)
    res["so_flags"] = "-O3 -shared -fPIC -fno-semantic-interposition"
    ext = ca.external("wmr_step", str(so))
    res["so_validation"] = validate_function(ext, ref, "casadi external .so")
    res["so_python_call_ns"] = time_python_call(ext, ref, quick, "DM")
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print the result as one JSON line")
    ap.add_argument("--reference", help="path to wmr_reference.json")
    ap.add_argument("--quick", action="store_true", help="fewer timing repeats (smoke test)")
    a = ap.parse_args()
    ref = pc.load_reference(a.reference)

    step, diag = build_step()
    result = {"peer": "casadi", "casadi_version": ca.__version__,
              "reference": ref["_path"], "graph": "SX",
              "step_n_nodes": step.n_nodes(), "step_n_instructions": step.n_instructions()}
    result["validation"] = validate_function(step, ref, "casadi SX Function", diag)
    result["python_call_ns"] = time_python_call(step, ref, a.quick, "DM")
    result["python_call_numpy_ns"] = time_python_call(step, ref, a.quick, "numpy")
    result.update(run_harness(ref, a.quick))
    result["timed_case"] = pc.timing_case(ref)["name"]
    result["notes"] = ("python_call_ns: casadi.Function called from Python with casadi.DM "
                       "inputs (python_call_numpy_ns: numpy inputs), both including CasADi's "
                       "Python call overhead; c_codegen_ns: CasADi-generated C, "
                       "cc -O3, timed in a C loop (clock_gettime), median of repeats; "
                       "so_python_call_ns: the same C as a .so via casadi.external, from Python")
    pc.emit(result, a.json)


if __name__ == "__main__":
    main()
