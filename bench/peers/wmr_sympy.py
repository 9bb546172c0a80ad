"""SymPy peer of pfaff's WMR control step (spec S-5/S-6).

The step is derived the way a SymPy user would: symbols, Matrix h, f(x, theta),
g(x, theta); L_f h, L_f^2 h and D from `Matrix.jacobian`; yrd, yrdd by `diff`
of yr(t); the regressor W as the Jacobian of L_f^2 h + D ua with respect to
theta; then one `lambdify(..., cse=True)` of the flattened outputs. No closed form
is pasted in, and nothing is simplified by hand.

    python wmr_sympy.py [--json] [--reference PATH] [--quick]

Both lambdify back ends that make sense for scalar calls, modules="math" and
modules="numpy", are validated against every case of wmr_reference.json (exit 2
on any miss) and timed per call; the faster one is reported as `call_ns`.
"""

from __future__ import annotations

import argparse
import time
import timeit

import sympy as sp

import peers_common as pc


def derive():
    """Symbolic step. Returns (args, step_exprs, diag_exprs) as flat lists of scalars."""
    x = sp.Matrix(sp.symbols("x0 y0 phi v omega", real=True))
    t, sigma = sp.symbols("t sigma", real=True)
    th = sp.Matrix(sp.symbols("th1:7", real=True))          # theta_hat, P6
    ua = sp.Matrix(sp.symbols("uR uL", real=True))          # placeholder input, for W
    x0, y0, phi, v, w = x
    L, k1, k2 = sp.Float(pc.L), sp.Float(pc.k1), sp.Float(pc.k2)

    # model in theta-form (S-4): xdot = f(x, theta) + g(x, theta) ua
    f = sp.Matrix([v * sp.cos(phi), v * sp.sin(phi), w,
                   th[1] * w**2 - 2 * k2 * th[3] * v,
                   -2 * k2 * th[4] * w - th[5] * v * w])
    g = sp.Matrix([[0, 0], [0, 0], [0, 0],
                   [k1 * th[0], k1 * th[0]],
                   [k1 * th[2], -k1 * th[2]]])
    h = sp.Matrix([x0 + L * sp.cos(phi), y0 + L * sp.sin(phi)])       # (49)

    # Lie derivatives, by Jacobians
    Lf_h = h.jacobian(x) * f
    dLf_h = Lf_h.jacobian(x)
    Lf2_h = dLf_h * f
    D = dLf_h * g

    # reference (51) and its time derivatives
    yr = sp.Matrix([pc.XG + pc.RREF * sp.sin(2 * pc.WR * t), pc.YG + pc.RREF * sp.sin(pc.WR * t)])
    yrd = yr.diff(t)
    yrdd = yrd.diff(t)

    e = h - yr
    ed = Lf_h - yrd
    eta = yrdd + pc.beta1 * (yrd - Lf_h) + pc.beta2 * (yr - h)
    ua_cmd = D.LUsolve(eta - Lf2_h)
    ua_sat = ua_cmd.applyfunc(lambda u: sp.Min(sp.Max(u, -pc.U_MAX), pc.U_MAX))

    # W(x, ua) = d(L_f^2 h + D ua)/d theta, then evaluated at the applied input
    W = (Lf2_h + D * ua).jacobian(th).subs(dict(zip(ua, ua_sat)))

    eps = ed + pc.alpha * e
    Gam = sp.diag(*pc.GAMMA)
    th_dot = Gam * W.T * eps - sigma * Gam * th

    args = [list(x), t, list(th), sigma]
    step = list(ua_cmd) + list(ua_sat) + list(W) + list(th_dot)   # W row-major: 12
    diag = [list(m) for m in (h, Lf_h, yr, yrd, yrdd, e, ed, eta, eps, Lf2_h, D)]
    return args, step, diag


def unpack(vals) -> dict:
    v = [float(z) for z in vals]
    return {"ua_cmd": v[0:2], "ua_sat": v[2:4],
            "W_at_ua_sat": [v[4:10], v[10:16]], "theta_hat_dot": v[16:22]}


def validate(fun, diag_fun, ref: dict, who: str) -> dict:
    val = pc.Validator(who)
    for case in ref["test_cases"]:
        xs, t, th = pc.case_inputs(case)
        for sigma in (pc.SIGMA, 0.0):
            val.check_step(f"{case['name']}(sigma={sigma})", unpack(fun(xs, t, th, sigma)),
                           case, sigma)
        hat = diag_fun(xs, t, th)
        tru = diag_fun(xs, t, ref["theta_true"])
        for name, got in zip(pc.DIAG_KEYS, hat):
            got = [float(z) for z in got]
            want = case[name] if name in case else case["inputs"][name]
            val.check(f"{case['name']}.{name}", got, want)
        val.check(f"{case['name']}.Lf2_h", [float(z) for z in tru[9]], case["Lf2_h"])
        val.check(f"{case['name']}.D", [float(z) for z in tru[10]], case["D"])
    return val.finish()


def time_call(fun, ref: dict, quick: bool) -> float:
    """Median ns per call of fun(x, t, theta_hat, sigma) on case C (Python lists in)."""
    xs, t, th = pc.case_inputs(pc.timing_case(ref))
    timer = timeit.Timer(lambda: fun(xs, t, th, pc.SIGMA))
    number, _ = timer.autorange()
    if quick:
        number = max(1, number // 4)
    reps = timer.repeat(repeat=3 if quick else 7, number=number)
    return pc.median_ns([r / number * 1e9 for r in reps])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print the result as one JSON line")
    ap.add_argument("--reference", help="path to wmr_reference.json")
    ap.add_argument("--quick", action="store_true", help="fewer timing repeats (smoke test)")
    a = ap.parse_args()
    ref = pc.load_reference(a.reference)

    t0 = time.perf_counter()
    args, step, diag = derive()
    t_derive = time.perf_counter() - t0
    result = {"peer": "sympy", "sympy_version": sp.__version__, "reference": ref["_path"],
              "derive_s": t_derive, "step_count_ops": int(sp.count_ops(step))}

    backends = {}
    for mod in ("math", "numpy"):
        t0 = time.perf_counter()
        fun = sp.lambdify(args, step, modules=mod, cse=True)
        diag_fun = sp.lambdify(args[:3], diag, modules=mod, cse=True)  # no sigma
        t_lamb = time.perf_counter() - t0
        backends[mod] = {
            "validation": validate(fun, diag_fun, ref, f"sympy lambdify[{mod}]"),
            "lambdify_s": t_lamb,
            "call_ns": time_call(fun, ref, a.quick)}
    best = min(backends, key=lambda k: backends[k]["call_ns"])
    result.update({"backends": backends, "best_backend": best,
                   "call_ns": backends[best]["call_ns"],
                   "math_call_ns": backends["math"]["call_ns"],
                   "numpy_call_ns": backends["numpy"]["call_ns"],
                   "validation": backends[best]["validation"],
                   "timed_case": pc.timing_case(ref)["name"],
                   "notes": "lambdify(cse=True) of the symbolically derived step, called from "
                            "Python with lists/floats; call_ns is the faster back end "
                            f"(modules={best!r}); median of repeats"})
    pc.emit(result, a.json)


if __name__ == "__main__":
    main()
