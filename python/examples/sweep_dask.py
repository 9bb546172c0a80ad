"""A `pfaff sweep` over seeds 0..N-1 mapped in chunks over a Dask distributed cluster.

Each task runs ``pfaff.sweep`` for one chunk of K seeds (in Rust, in parallel, GIL released);
the chunks are merged with ``pfaff.merge_sweeps`` (rows by seed, statistics from the
per-chunk count / sum / sum of squares / m2 / min / max) and written with
``pfaff.write_sweep`` as ``DIR/seeds_0_<N-1>.csv`` and ``DIR/aggregate_0_<N-1>.json``: the
same rows as one ``pfaff sweep --seed-count N`` and the same statistics up to rounding.

    python sweep_dask.py --workers 2 --scenario paper-figure --controller robust-afl \
        --seed-count 1000 --chunk 50 --out out/sweep-dask
    python sweep_dask.py --scheduler tcp://HOST:8786 ...   # an existing cluster

Without ``--scheduler`` a ``LocalCluster`` with ``--workers`` workers is started (threads in
this process unless ``--processes``). Every worker needs the ``pfaff`` module installed.
"""

import argparse
import time


def run_chunk(scenario, controller, start, count, t_end):
    import pfaff

    return pfaff.sweep(scenario, controller, seed_start=start, seed_count=count, t_end=t_end)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", help="address of a running scheduler (default: local)")
    ap.add_argument("--workers", type=int, default=2, help="local cluster size")
    ap.add_argument("--processes", action="store_true", help="local workers as processes")
    ap.add_argument("--scenario", default="paper-figure")
    ap.add_argument("--controller", default="robust-afl")
    ap.add_argument("--seed-start", type=int, default=0)
    ap.add_argument("--seed-count", type=int, required=True)
    ap.add_argument("--chunk", type=int, required=True, help="seeds per task")
    ap.add_argument("--t-end", type=float, default=None)
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    if args.seed_count < 1 or args.chunk < 1:
        ap.error("--seed-count and --chunk must be >= 1")

    from dask.distributed import Client, LocalCluster

    import pfaff

    if args.scheduler:
        client, cluster = Client(args.scheduler), None
    else:
        cluster = LocalCluster(
            n_workers=args.workers,
            threads_per_worker=1,
            processes=args.processes,
            dashboard_address=None,
        )
        client = Client(cluster)
    try:
        end = args.seed_start + args.seed_count
        starts = list(range(args.seed_start, end, args.chunk))
        counts = [min(args.chunk, end - a) for a in starts]
        t0 = time.perf_counter()
        futures = client.map(
            run_chunk,
            [args.scenario] * len(starts),
            [args.controller] * len(starts),
            starts,
            counts,
            [args.t_end] * len(starts),
            pure=False,
        )
        parts = client.gather(futures)
        merged = pfaff.merge_sweeps(parts)
        csv_path, agg_path = pfaff.write_sweep(merged, args.out)
        wall = time.perf_counter() - t0
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    rms = merged["aggregate"]["rms_e_px"]
    print(
        f"{args.seed_count} seeds in {len(starts)} chunks of <= {args.chunk} "
        f"in {wall:.2f} s; rms_e_px mean {rms['mean']:.6f} std {rms['std']:.6f}"
    )
    print(f"wrote {csv_path} and {agg_path}")


if __name__ == "__main__":
    main()
