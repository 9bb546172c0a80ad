"""The paper's Fig. 2 from Python: both controllers on the figure-consistent set-up.

Runs ``pfaff.simulate("paper-figure", "afl")`` (sigma = 0) and ``"robust-afl"``
(sigma-modification, eq. 13), prints their steady-state errors and, when matplotlib is
installed, draws the x-y plane (reference and each run's output y = yr + e) to
``fig2_paper-figure_python.png`` (or ``--out FILE``). Without matplotlib it says so and exits 0.
"""

import argparse

import pfaff


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="fig2_paper-figure_python.png")
    ap.add_argument("--t-end", type=float, default=None)
    args = ap.parse_args(argv)
    runs = {c: pfaff.simulate("paper-figure", c, t_end=args.t_end) for c in ["afl", "robust-afl"]}
    for c, r in runs.items():
        s = r["summary"]
        print(f"{c:>10}: rms_e = ({s['rms_e'][0]:.4f}, {s['rms_e'][1]:.4f}) m (t >= 20 s), "
              f"|theta_hat| = {s['theta_hat_norm_final']:.4f}, "
              f"saturated {100 * s['saturation_fraction']:.1f} %")  # fmt: skip
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure drawn (pip install matplotlib)")
        return
    fig, ax = plt.subplots(figsize=(6, 6))
    ref = runs["robust-afl"]
    ax.plot(ref["yr_px"], ref["yr_py"], "k--", lw=1, zorder=3, label="reference $y_r$")
    for c, style in [("afl", "tab:red"), ("robust-afl", "tab:blue")]:
        r = runs[c]
        ax.plot(r["yr_px"] + r["e_px"], r["yr_py"] + r["e_py"], color=style, lw=1, label=c)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Fig. 2: paper-figure, output y = h(q)")
    ax.legend()
    fig.savefig(args.out, dpi=120, bbox_inches="tight")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
