"""Shared pieces of the WMR control-step peers (CasADi, SymPy).

Constants and conventions are those of the spec, docs/model.md S-4..S-6 (its
sections 5-8), and of tests/data/wmr_reference.json (S-8, section 10). Nothing here
is tool-specific: each peer builds the control step in its own tool, then uses
`Validator` and `emit` from here.

Control step (inputs x = [x0, y0, phi, v, omega], t, theta_hat (P6), sigma):

    y = h(q) = [x0 + L cos phi, y0 + L sin phi]                      (49)
    yr, yrd, yrdd at t                                               (51)
    e = y - yr,  ed = yd - yrd
    eta = yrdd + beta1 (yrd - yd) + beta2 (yr - y),  yd = L_f h = J S v
    ua_cmd = D_hat^-1 (eta - L_f^2 h_hat),  ua_sat = clip(ua_cmd, +-u_max)
    W = W(x, ua_sat)  (2x6),  eps = ed + alpha e
    theta_hat_dot = Gamma W^T eps - sigma Gamma theta_hat
"""

from __future__ import annotations

import json
import math
import os
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO_ROOT = HERE.parent.parent

# --- constants, spec S-6 eq. (52) (text set-up) -----------------------------
r, b, d, L = 0.15, 0.75, 0.3, 0.1
m_w, m_C, I_w, I_m, I_C = 1.0, 36.0, 0.005, 0.0025, 15.625
k1, k2 = 7.2, 2.6
m = m_C + 2.0 * m_w
I = I_C + m_C * d**2 + 2.0 * m_w * b**2 + 2.0 * I_m   # kappa = 0
beta1, beta2, alpha = 6.0, 9.0, 3.0
GAMMA = [0.0002, 0.05, 0.01, 0.02, 0.05, 0.05]
SIGMA = 0.1
U_MAX = 24.0
XG, YG, RREF, WR = 10.0, 25.0, 7.5, 0.05

#: theta (P6) = [1/(m r), mC d/m, b/(I r), 1/(m r^2), b^2/(I r^2), mC d/I]
THETA_TRUE = [1.0 / (m * r), m_C * d / m, b / (I * r), 1.0 / (m * r**2),
              b**2 / (I * r**2), m_C * d / I]

#: Outputs of the timed step, in order, with their shapes (rows, cols).
STEP_OUTPUTS = [("ua_cmd", (2, 1)), ("ua_sat", (2, 1)), ("W_at_ua_sat", (2, 6)),
                ("theta_hat_dot", (6, 1))]

#: Intermediate values a peer may also expose for validation (at theta_hat,
#: except Lf2_h and D which the reference gives at the true theta).
DIAG_KEYS = ["h", "Lf_h", "yr", "yr_dot", "yr_ddot", "e", "e_dot", "eta", "eps",
             "Lf2_h_hat", "D_hat"]

RTOL = 1e-10


def reference_path(cli_path: str | None = None) -> Path:
    """Locate wmr_reference.json: --reference, $WMR_REFERENCE, else the repo's tests/data/ copy."""
    cands = []
    if cli_path:
        cands.append(Path(cli_path))
    if os.environ.get("WMR_REFERENCE"):
        cands.append(Path(os.environ["WMR_REFERENCE"]))
    cands.append(REPO_ROOT / "tests" / "data" / "wmr_reference.json")
    for c in cands:
        if c.is_file():
            return c
    sys.exit("peers: wmr_reference.json not found; pass --reference PATH or set "
             "WMR_REFERENCE. Looked in: " + ", ".join(map(str, cands)))


def load_reference(cli_path: str | None = None) -> dict:
    """Load the reference and check that its constants are the ones built in here."""
    path = reference_path(cli_path)
    ref = json.loads(path.read_text())
    ref["_path"] = str(path)
    p, g, rp = ref["parameters"], ref["gains"], ref["reference_params"]
    mine = {"r": r, "b": b, "d": d, "L": L, "m_w": m_w, "m_C": m_C, "I_w": I_w,
            "I_m": I_m, "I_C": I_C, "k_1": k1, "k_2": k2, "kappa": 0}
    mine_g = {"beta1": beta1, "beta2": beta2, "alpha": alpha, "Gamma_diag": GAMMA,
              "sigma": SIGMA, "u_max": U_MAX}
    mine_r = {"xg": XG, "yg": YG, "R": RREF, "wr": WR}
    bad = [f"parameters.{k}" for k, v in mine.items() if p[k] != v]
    bad += [f"gains.{k}" for k, v in mine_g.items() if g[k] != v]
    bad += [f"reference_params.{k}" for k, v in mine_r.items() if rp[k] != v]
    bad += [f"theta_true[{i}]" for i, (a, b_) in enumerate(zip(THETA_TRUE, ref["theta_true"]))
            if not close(a, b_, 1e-14)]
    if bad:
        sys.exit(f"peers: constants differ from {path}: {', '.join(bad)}")
    return ref


def close(a: float, b_: float, rtol: float = RTOL) -> bool:
    """The validation policy: |a - b| <= rtol * max(1, |b|)."""
    return abs(a - b_) <= rtol * max(1.0, abs(b_))


def flat(v) -> list[float]:
    """Row-major flattening of a nested list / array-like into floats."""
    if isinstance(v, (int, float)):
        return [float(v)]
    out = []
    for item in v:
        out += flat(item)
    return out


class Validator:
    """Collects comparisons with the reference; `finish` exits non-zero on any miss."""

    def __init__(self, who: str, rtol: float = RTOL):
        self.who, self.rtol = who, rtol
        self.n, self.fails, self.max_err = 0, [], 0.0

    def check(self, label: str, got, want) -> None:
        g, w = flat(got), flat(want)
        if len(g) != len(w):
            self.fails.append(f"{label}: {len(g)} values, reference has {len(w)}")
            return
        for i, (a, b_) in enumerate(zip(g, w)):
            self.n += 1
            err = abs(a - b_) / max(1.0, abs(b_))
            if not math.isfinite(a) or not close(a, b_, self.rtol):
                self.fails.append(f"{label}[{i}]: got {a!r}, reference {b_!r}")
            if math.isfinite(err):
                self.max_err = max(self.max_err, err)

    def check_step(self, case_label: str, out: dict, case: dict, sigma: float) -> None:
        """Compare the four step outputs (one sigma) with the reference case."""
        self.check(f"{case_label}.ua_cmd", out["ua_cmd"], case["ua_cmd"])
        self.check(f"{case_label}.ua_sat", out["ua_sat"], case["ua_sat"])
        self.check(f"{case_label}.W_at_ua_sat", out["W_at_ua_sat"], case["W_at_ua_sat"])
        key = "theta_hat_dot_sigma0" if sigma == 0.0 else "theta_hat_dot_sigma"
        self.check(f"{case_label}.{key}", out["theta_hat_dot"], case[key])

    def finish(self) -> dict:
        if self.fails:
            print(f"{self.who}: VALIDATION FAILED ({len(self.fails)} of {self.n} values "
                  f"outside |a-b| <= {self.rtol:g} max(1,|b|)):", file=sys.stderr)
            for f in self.fails[:40]:
                print("  " + f, file=sys.stderr)
            sys.exit(2)
        print(f"{self.who}: validation passed: {self.n} values, max mixed rel/abs error "
              f"{self.max_err:.2e} (tolerance {self.rtol:g})", file=sys.stderr)
        return {"values_checked": self.n, "max_err": self.max_err, "tolerance": self.rtol,
                "passed": True}


def case_inputs(case: dict):
    inp = case["inputs"]
    return list(map(float, inp["x"])), float(inp["t"]), list(map(float, inp["theta_hat"]))


def timing_case(ref: dict) -> dict:
    """The case timed by every peer (and, by agreement, by pfaff): C, unsaturated."""
    return ref["test_cases"][2]


def median_ns(samples_ns: list[float]) -> float:
    return statistics.median(samples_ns)


def emit(result: dict, as_json: bool) -> None:
    """Print a peer's result: one JSON line with --json, else a short human summary."""
    if as_json:
        print(json.dumps(result, sort_keys=True))
        return
    print(f"{result['peer']}:")
    for k, v in result.items():
        if k.endswith("_ns") and v is not None:
            print(f"  {k:32s} {v:12.1f} ns/call")
    for k in ("validation", "notes"):
        if k in result:
            print(f"  {k}: {result[k]}")
