"""pfaff.sweep / merge_sweeps / write_sweep against `pfaff sweep`, and the Dask example."""

import json
import subprocess
import sys

import numpy as np
import pytest

import pfaff
from conftest import ROOT, read_csv, same_float

STATS = ["mean", "std", "min", "max", "count", "sum", "sum_sq", "m2"]


def cli_sweep(run_cli, out, start, count, *extra):
    run_cli("sweep", "--scenario", "paper-figure", "--controller", "robust-afl",
            "--seed-start", start, "--seed-count", count, "--t-end", "40", *extra,
            "--out", out)  # fmt: skip
    end = start + count - 1
    with open(out / f"aggregate_{start}_{end}.json") as f:
        agg = json.load(f)
    return read_csv(out / f"seeds_{start}_{end}.csv"), agg


def assert_aggregates_close(got, want, rel):
    """`got`: pfaff's {metric: stats} dict; `want`: the JSON list of pfaff sweep."""
    assert list(got) == [a["metric"] for a in want]
    for a in want:
        g = got[a["metric"]]
        assert g["count"] == a["count"]
        for k in ["min", "max"]:
            assert same_float(g[k], a[k]), (a["metric"], k)
        for k in ["mean", "std", "sum", "sum_sq", "m2"]:
            w = np.nan if a[k] is None else a[k]
            gv = np.nan if g[k] is None else g[k]
            np.testing.assert_allclose(gv, w, rtol=rel, atol=1e-300, err_msg=a["metric"] + k)


def test_sweep_equals_the_cli(tmp_path, run_cli):
    csv, agg = cli_sweep(run_cli, tmp_path, 5, 4)
    r = pfaff.sweep("paper-figure", "robust-afl", seed_start=5, seed_count=4, t_end=40.0)
    assert r["seed"].tolist() == [5, 6, 7, 8]
    assert list(csv) == [k for k in r if k not in ("aggregate", "settings")]
    assert r["settings"]["robot"] == "paper-wmr"
    assert r["settings"]["controller"] == "robust-afl"
    assert r["settings"]["scenario_settings"]["t_end"] == 40.0
    with open(tmp_path / "shard_5_8.json") as f:
        assert json.load(f)["settings"] == r["settings"]
    for k, col in csv.items():
        assert np.array_equal(r[k], np.asarray(col), equal_nan=True), k
    assert_aggregates_close(r["aggregate"], agg, 0.0)
    assert list(r["aggregate"]["rms_e_px"]) == STATS


def test_merged_chunks_equal_one_sweep_and_write_the_cli_files(tmp_path, run_cli):
    cli_sweep(run_cli, tmp_path / "cli", 0, 7)
    parts = [
        pfaff.sweep("paper-figure", seed_start=a, seed_count=n, t_end=40.0)
        for a, n in [(4, 3), (0, 2), (2, 2)]
    ]
    merged = pfaff.merge_sweeps(parts)
    csv_path, agg_path = pfaff.write_sweep(merged, tmp_path / "py")
    assert csv_path.name == "seeds_0_6.csv" and agg_path.name == "aggregate_0_6.json"
    assert csv_path.read_bytes() == (tmp_path / "cli" / "seeds_0_6.csv").read_bytes()
    with open(tmp_path / "cli" / "aggregate_0_6.json") as f:
        want = json.load(f)
    assert_aggregates_close(merged["aggregate"], want, 1e-12)


def test_merge_rejects_gaps_and_sweep_rejects_no_noise(tmp_path):
    a = pfaff.sweep("paper-figure", seed_start=0, seed_count=2, t_end=25.0)
    b = pfaff.sweep("paper-figure", seed_start=3, seed_count=2, t_end=25.0)
    with pytest.raises(ValueError, match=r"seeds 2..=2 are missing: no shard holds them between part 0 and part 1"):
        pfaff.merge_sweeps([a, b])
    with pytest.raises(ValueError, match="seed count"):
        pfaff.sweep("paper-figure", seed_count=0)
    path = tmp_path / "quiet.toml"
    path.write_text("[noise]\nenabled = false\n")
    with pytest.raises(ValueError, match="noise"):
        pfaff.sweep(str(path), seed_count=2)


def test_shards_merged_by_the_cli(tmp_path, run_cli):
    cli_sweep(run_cli, tmp_path / "one", 0, 5)
    cli_sweep(run_cli, tmp_path / "a", 0, 2)
    cli_sweep(run_cli, tmp_path / "b", 2, 3)
    run_cli("sweep-merge", tmp_path / "a", tmp_path / "b" / "seeds_2_4.csv",
            "--out", tmp_path / "m")  # fmt: skip
    one = (tmp_path / "one" / "seeds_0_4.csv").read_bytes()
    assert (tmp_path / "m" / "seeds_0_4.csv").read_bytes() == one
    with open(tmp_path / "one" / "aggregate_0_4.json") as f:
        want = json.load(f)
    with open(tmp_path / "m" / "aggregate_0_4.json") as f:
        got = {a.pop("metric"): a for a in json.load(f)}
    assert_aggregates_close(got, want, 1e-12)


def test_dask_example_on_a_two_worker_local_cluster(tmp_path, run_cli):
    pytest.importorskip("distributed")
    n, chunk = 8, 3
    cli_sweep(run_cli, tmp_path / "cli", 0, n)
    ex = ROOT / "python" / "examples" / "sweep_dask.py"
    p = subprocess.run(
        [sys.executable, str(ex), "--workers", "2", "--scenario", "paper-figure",
         "--controller", "robust-afl", "--seed-count", str(n), "--chunk", str(chunk),
         "--t-end", "40", "--out", str(tmp_path / "dask")],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert p.returncode == 0, p.stdout + p.stderr
    assert "3 chunks" in p.stdout
    got_csv = (tmp_path / "dask" / "seeds_0_7.csv").read_bytes()
    assert got_csv == (tmp_path / "cli" / "seeds_0_7.csv").read_bytes()
    with open(tmp_path / "cli" / "aggregate_0_7.json") as f:
        want = json.load(f)
    with open(tmp_path / "dask" / "aggregate_0_7.json") as f:
        got = {a.pop("metric"): a for a in json.load(f)}
    assert_aggregates_close(got, want, 1e-12)
