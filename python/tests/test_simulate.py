"""pfaff.simulate against `pfaff simulate`'s trajectory.csv and summary.json."""

import json

import numpy as np
import pytest

import pfaff
from conftest import read_csv, same_float

COLUMNS = (
    ["t", "x0", "y0", "phi", "v", "omega", "yr_px", "yr_py", "e_px", "e_py", "uR", "uL"]
    + [f"theta_hat{i}" for i in range(1, 7)]
    + ["lambda1"]
)


@pytest.mark.parametrize(
    "scenario, controller, extra",
    [
        ("paper-figure", "robust-afl", {}),
        ("paper-figure", "afl", {"seed": 7}),
        ("paper-text", "robust-afl", {"error": "paper", "t_end": 40.0, "dt": 0.01}),
    ],
)
def test_every_column_equals_the_cli_csv(tmp_path, run_cli, scenario, controller, extra):
    args = ["simulate", "--scenario", scenario, "--controller", controller, "--out", tmp_path]
    flags = {"seed": "--seed", "error": "--error", "t_end": "--t-end", "dt": "--dt"}
    for k, v in extra.items():
        args += [flags[k], v]
    run_cli(*args)
    r = pfaff.simulate(scenario, controller, **extra)
    csv = read_csv(tmp_path / "trajectory.csv")
    assert list(csv) == COLUMNS
    assert [k for k in r if k not in ("summary", "failure")] == COLUMNS
    for c in COLUMNS:
        assert r[c].dtype == np.float64
        assert np.array_equal(r[c], np.asarray(csv[c]), equal_nan=True), c
    with open(tmp_path / "summary.json") as f:
        summary = json.load(f)
    assert list(r["summary"]) == list(summary)
    for k, v in summary.items():
        got = r["summary"][k]
        if isinstance(v, list) and v and isinstance(v[0], str):
            assert got == v, k
        elif isinstance(v, list):
            assert np.array_equal(got, np.asarray(v, dtype=float), equal_nan=True), k
        elif isinstance(v, (str, bool)):
            assert got == v, k
        else:
            assert same_float(got, v), k
    assert r["failure"] is None


def test_no_noise_and_no_projection(tmp_path, run_cli):
    run_cli("simulate", "--scenario", "paper-figure", "--no-noise", "--no-projection",
            "--t-end", "30", "--out", tmp_path)  # fmt: skip
    r = pfaff.simulate("paper-figure", noise=False, projection=False, t_end=30.0)
    csv = read_csv(tmp_path / "trajectory.csv")
    assert np.array_equal(r["theta_hat1"], csv["theta_hat1"])
    assert np.array_equal(r["x0"], csv["x0"])


def test_toml_scenario(tmp_path, run_cli):
    path = tmp_path / "slow.toml"
    path.write_text('t_end = 25.0\n[reference]\nwr = 0.03\n[noise]\nseed = 4\n')
    run_cli("simulate", "--scenario", path, "--out", tmp_path / "out")
    r = pfaff.simulate(str(path))
    csv = read_csv(tmp_path / "out" / "trajectory.csv")
    assert r["t"][-1] == 25.0
    assert np.array_equal(r["e_px"], csv["e_px"])


def test_unknown_key_in_toml_is_value_error_naming_it(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("t_end = 10.0\n[controller]\nbeta3 = 1.0\n")
    with pytest.raises(ValueError, match="beta3"):
        pfaff.simulate(str(path))


def test_out_of_range_value_in_toml_is_value_error(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("dt = -1.0\n")
    with pytest.raises(ValueError, match="dt"):
        pfaff.simulate(str(path))


def test_missing_toml_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        pfaff.simulate(str(tmp_path / "nope.toml"))


@pytest.mark.parametrize(
    "kwargs, exc, needle",
    [
        (dict(robot="tank"), ValueError, "paper-wmr"),
        (dict(robot="trailers-N"), ValueError, "trailers-10"),
        (dict(controller="pid"), ValueError, "robust-afl"),
        (dict(scenario="paper-moon"), ValueError, "built-in scenarios"),
        (dict(error="huge"), ValueError, "sat-aware"),
        (dict(integrator="rk5"), ValueError, "rk4"),
        (dict(t_end=float("nan")), ValueError, "t_end"),
        (dict(dt=0.0), ValueError, "dt"),
        (dict(seed=-1), OverflowError, None),
    ],
)
def test_bad_arguments(kwargs, exc, needle):
    with pytest.raises(exc, match=needle):
        pfaff.simulate(**kwargs)
