"""Issue 21 from Python: merge_sweeps (and so the Dask example) refuses sweeps that do not
belong together, naming the parts; empty metric windows warn; an absurd seed_count is refused
with the limit."""

import json

import numpy as np
import pytest

import pfaff


def part(start, count, t_end=21.0):
    return pfaff.sweep("paper-figure", seed_start=start, seed_count=count, t_end=t_end)


def test_merge_refuses_different_settings_naming_the_field():
    a, b = part(0, 2, 21.0), part(2, 2, 22.0)
    with pytest.raises(ValueError, match=r"part 0 and part 1 were run with different settings: scenario.t_end: 21.0 vs 22.0"):
        pfaff.merge_sweeps([a, b])
    c = pfaff.sweep("paper-figure", "afl", seed_start=2, seed_count=2, t_end=21.0)
    with pytest.raises(ValueError, match=r"controller: robust-afl vs afl"):
        pfaff.merge_sweeps([a, c])


def test_merge_refuses_overlapping_and_missing_seeds():
    a = part(0, 2)
    with pytest.raises(ValueError, match=r"part 0 and part 1 both hold seeds 1..=1"):
        pfaff.merge_sweeps([a, part(1, 2)])
    with pytest.raises(ValueError, match=r"seeds 2..=2 are missing"):
        pfaff.merge_sweeps([a, part(3, 1)])
    merged = pfaff.merge_sweeps([part(2, 2), a])
    assert merged["seed"].tolist() == [0, 1, 2, 3]
    assert merged["settings"] == a["settings"]


def test_merge_and_write_refuse_a_column_edited_against_its_aggregate(tmp_path):
    a, b = part(0, 2), part(2, 2)
    b["rms_e_px"] = np.asarray(b["rms_e_px"]) * 1.5
    with pytest.raises(ValueError, match=r"part 1: metric `rms_e_px`: the rows give"):
        pfaff.merge_sweeps([a, b])
    with pytest.raises(ValueError, match=r"metric `rms_e_px`"):
        pfaff.write_sweep(b, tmp_path / "w")
    assert not (tmp_path / "w").exists()


def test_written_shards_carry_a_manifest(tmp_path):
    r = part(0, 2)
    pfaff.write_sweep(r, tmp_path)
    with open(tmp_path / "shard_0_1.json") as f:
        m = json.load(f)
    assert (m["seed_start"], m["seed_end"], m["seed_count"]) == (0, 1, 2)
    assert m["seeds_file"] == "seeds_0_1.csv" and m["aggregate_file"] == "aggregate_0_1.json"
    assert m["settings"]["pfaff_version"] == pfaff.__version__


def test_an_empty_window_warns_and_an_absurd_seed_count_is_refused():
    with pytest.warns(UserWarning, match=r"no seed has a value for rms_e_px"):
        r = pfaff.sweep("paper-figure", seed_count=2, t_end=5.0)
    assert r["aggregate"]["rms_e_px"]["count"] == 0
    assert np.isnan(r["aggregate"]["rms_e_px"]["min"])
    with pytest.raises(ValueError, match=r"more than 1000000"):
        pfaff.sweep("paper-figure", seed_count=18446744073709551615)
