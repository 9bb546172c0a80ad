"""pfaff.simulate / pfaff.sweep with robot "urdf"'s wheel options (``wheels``,
``wheel_radius``, ``locked``, ``actuated``): they reach the robot as ``--wheels``,
``--wheel-radius``, ``--locked``, ``--actuated`` do on ``pfaff simulate`` / ``pfaff sweep``
(same columns, values, summary and sweep settings), and none is ever dropped: a joint the file
does not have, or an option given to a robot that has none, is the CLI's error.
"""

import json
import subprocess
import warnings

import numpy as np
import pytest

import pfaff
from conftest import ROOT, read_csv, same_float

TRI = str(ROOT / "tests" / "data" / "tricycle.urdf")
INPUTS = ["rear_left_wheel_joint", "steering_joint"]
WHEELS = ["rear_left_wheel_joint", "rear_right_wheel_joint", "front_wheel_joint"]
# The file's wheels are cylinders of radius 0.1 m with their centres on one plane: other radii,
# the same for each, keep the contact points on one plane.
RADII = {w: 0.15 for w in WHEELS}
T_END = 1.0


def flags(wheels=None, wheel_radius=None, locked=None, actuated=None):
    """The CLI flags of the Python keyword arguments."""
    out = []
    if wheels is not None:
        out += ["--wheels", ",".join(wheels)]
    if wheel_radius is not None:
        out += ["--wheel-radius", ",".join(f"{k}={v!r}" for k, v in wheel_radius.items())]
    if locked is not None:
        out += ["--locked", ",".join(locked)]
    if actuated is not None:
        out += ["--actuated", ",".join(actuated)]
    return out


@pytest.fixture(scope="session")
def cli_error(pfaff_bin):
    """The one ``pfaff: error: …`` line of a failing command, without the prefix."""

    def run(*args):
        p = subprocess.run([str(pfaff_bin), *map(str, args)], capture_output=True, text=True)
        assert p.returncode == 1, (p.returncode, p.stderr)
        lines = [l for l in p.stderr.splitlines() if not l.startswith("pfaff: warning: ")]
        assert len(lines) == 1, p.stderr
        assert lines[0].startswith("pfaff: error: "), p.stderr
        return lines[0][len("pfaff: error: "):]

    return run


def assert_run_equals_the_cli(r, out):
    """Every ``trajectory.csv`` column and ``summary.json`` key of `out` in the dict `r`."""
    csv = read_csv(out / "trajectory.csv")
    assert [k for k in r if k not in ("summary", "failure")] == list(csv)
    for c, col in csv.items():
        assert np.array_equal(r[c], np.asarray(col), equal_nan=True), c
    with open(out / "summary.json") as f:
        summary = json.load(f)
    assert list(r["summary"]) == list(summary)
    for k, v in summary.items():
        got = r["summary"][k]
        if isinstance(v, list) and v and isinstance(v[0], str):
            assert got == v, k
        elif isinstance(v, list):
            assert np.array_equal(got, np.asarray(v, dtype=float), equal_nan=True), k
        elif v is None and got is None:
            pass
        elif isinstance(v, (str, bool)):
            assert got == v, k
        else:
            assert same_float(got, v), k


def test_the_tricycle_needs_actuated_and_runs_with_it(cli_error):
    # Without naming the inputs: the CLI's error (4 actuated joints for K = 2).
    want = cli_error("simulate", "--robot", "urdf", "--urdf", TRI, "--t-end", T_END)
    assert "inputs: 4 actuated joints for K = 2" in want
    with pytest.raises(ValueError) as e:
        pfaff.simulate(robot="urdf", urdf=TRI, t_end=T_END)
    assert str(e.value) == want
    # With them: a run whose inputs are those joints' torques.
    r = pfaff.simulate(robot="urdf", urdf=TRI, actuated=INPUTS, t_end=T_END)
    assert r["failure"] is None
    assert r["t"][-1] == T_END
    assert r["summary"]["robot"] == "urdf"
    assert len(r["summary"]["theta_hat_final"]) == 2
    assert [k for k in r if k.startswith("tau_")] == [f"tau_{j}" for j in INPUTS]
    assert np.all(np.isfinite(r["root_x"]))


@pytest.mark.parametrize(
    "opts",
    [
        {"actuated": INPUTS},
        {"actuated": ["steering_joint", "rear_left_wheel_joint"]},
        {"locked": ["steering_joint", "front_wheel_joint"]},
        {"actuated": INPUTS, "wheel_radius": RADII, "wheels": WHEELS},
    ],
)  # fmt: skip
def test_simulate_equals_the_cli_with_the_same_flags(tmp_path, run_cli, opts):
    run_cli("simulate", "--robot", "urdf", "--urdf", TRI, *flags(**opts), "--t-end", T_END,
            "--out", tmp_path)  # fmt: skip
    r = pfaff.simulate(robot="urdf", urdf=TRI, t_end=T_END, **opts)
    assert_run_equals_the_cli(r, tmp_path)


def test_the_options_change_the_run():
    """Each option reaches the robot: other inputs, locked joints, other radii, fewer wheels
    give another run or robot (not the same one with the option dropped)."""
    base = pfaff.simulate(robot="urdf", urdf=TRI, actuated=INPUTS, t_end=T_END)
    swapped = pfaff.simulate(robot="urdf", urdf=TRI, actuated=INPUTS[::-1], t_end=T_END)
    assert [k for k in swapped if k.startswith("tau_")] == [f"tau_{j}" for j in INPUTS[::-1]]
    locked = pfaff.simulate(robot="urdf", urdf=TRI, locked=["steering_joint", "front_wheel_joint"],
                            t_end=T_END)  # fmt: skip
    assert "steering_joint" not in locked and "steering_joint" in base
    radius = pfaff.simulate(robot="urdf", urdf=TRI, actuated=INPUTS, wheel_radius=RADII,
                            t_end=T_END)  # fmt: skip
    assert not np.array_equal(radius["root_x"], base["root_x"])
    same = pfaff.simulate(robot="urdf", urdf=TRI, actuated=INPUTS, wheels=WHEELS, t_end=T_END)
    assert np.array_equal(same["root_x"], base["root_x"])  # the wheels found in the tree
    with pytest.raises(ValueError, match="2 actuated joints for K = 4 pseudo-velocities"):
        pfaff.simulate(robot="urdf", urdf=TRI, actuated=INPUTS, wheels=WHEELS[:2], t_end=T_END)


@pytest.mark.parametrize(
    "opts, joint",
    [
        ({"locked": ["no_such_joint"]}, "no_such_joint"),
        ({"wheels": ["no_such_wheel"]}, "no_such_wheel"),
        ({"actuated": ["nope", "steering_joint"]}, "nope"),
        ({"wheel_radius": {"no_such_radius": 0.1}}, "no_such_radius"),
    ],
)
@pytest.mark.parametrize("command", ["simulate", "sweep"])
def test_a_missing_joint_is_the_clis_error_naming_it(cli_error, command, opts, joint):
    extra = {"actuated": INPUTS, **opts}
    seeds = ["--seed-count", 2] if command == "sweep" else []
    want = cli_error(command, "--robot", "urdf", "--urdf", TRI, *flags(**extra),
                     "--t-end", T_END, *seeds)  # fmt: skip
    assert f"'{joint}'" in want
    fn = pfaff.sweep if command == "sweep" else pfaff.simulate
    kw = {"seed_count": 2} if command == "sweep" else {}
    with pytest.raises(ValueError) as e:
        fn(robot="urdf", urdf=TRI, t_end=T_END, **kw, **extra)
    assert str(e.value) == want
    assert joint in str(e.value)


def test_a_bad_radius_is_the_clis_error(cli_error):
    want = cli_error("simulate", "--robot", "urdf", "--urdf", TRI, *flags(actuated=INPUTS),
                     "--wheel-radius", "front_wheel_joint=-1", "--t-end", T_END)  # fmt: skip
    assert "radius -1 is not a positive finite number" in want
    with pytest.raises(ValueError) as e:
        pfaff.simulate(robot="urdf", urdf=TRI, actuated=INPUTS,
                       wheel_radius={"front_wheel_joint": -1.0}, t_end=T_END)  # fmt: skip
    assert str(e.value) == want


@pytest.mark.parametrize(
    "target",
    [
        {"robot": "car"},
        {"scenario": "car"},
        {},  # the default robot, paper-wmr
        {"robot": "trailers-2"},
    ],
)
@pytest.mark.parametrize(
    "opts",
    [
        {"wheels": ["a"]},
        {"wheel_radius": {"a": 0.1}},
        {"locked": ["a"]},
        {"actuated": ["a"]},
    ],
)
@pytest.mark.parametrize("command", ["simulate", "sweep"])
def test_an_option_for_another_robot_is_the_clis_error(cli_error, command, target, opts):
    name = next(iter(opts))
    args = [x for k, v in target.items() for x in (f"--{k}", v)]
    seeds = ["--seed-count", 2] if command == "sweep" else []
    want = cli_error(command, *args, *flags(**opts), "--t-end", T_END, *seeds)
    assert f'has no option "{name}"' in want
    fn = pfaff.sweep if command == "sweep" else pfaff.simulate
    kw = {"seed_count": 2} if command == "sweep" else {}
    with pytest.raises(ValueError) as e:
        fn(t_end=T_END, **kw, **target, **opts)
    assert str(e.value) == want


@pytest.mark.parametrize("name, empty", [("wheels", []), ("wheel_radius", {}), ("locked", []),
                                         ("actuated", [])])  # fmt: skip
def test_an_empty_option_is_given_not_dropped(name, empty):
    # A robot without the option refuses it even empty (the CLI cannot give an empty list) ...
    with pytest.raises(ValueError, match=f'robot car has no option "{name}"'):
        pfaff.simulate(robot="car", t_end=T_END, **{name: empty})
    # ... and robot urdf reads it as its default (as `[robot] {name} = []` in a scenario file).
    opts = {"actuated": INPUTS, name: empty} if name != "actuated" else {name: empty}
    if name == "actuated":
        with pytest.raises(ValueError, match="inputs: 4 actuated joints for K = 2"):
            pfaff.simulate(robot="urdf", urdf=TRI, t_end=T_END, **opts)
    else:
        a = pfaff.simulate(robot="urdf", urdf=TRI, t_end=T_END, **opts)
        b = pfaff.simulate(robot="urdf", urdf=TRI, t_end=T_END, actuated=INPUTS)
        assert np.array_equal(a["root_x"], b["root_x"])


def test_the_options_override_a_scenario_files_robot_table(tmp_path, run_cli):
    path = tmp_path / "tri.toml"
    path.write_text(f'[robot]\nname = "urdf"\nurdf = {json.dumps(TRI)}\n'
                    f'actuated = {json.dumps(INPUTS)}\n')  # fmt: skip
    swapped = INPUTS[::-1]
    run_cli("simulate", "--scenario", path, *flags(actuated=swapped), "--t-end", T_END,
            "--out", tmp_path / "out")  # fmt: skip
    r = pfaff.simulate(str(path), actuated=swapped, t_end=T_END)
    assert [k for k in r if k.startswith("tau_")] == [f"tau_{j}" for j in swapped]
    assert_run_equals_the_cli(r, tmp_path / "out")


def quiet_sweep(**kw):
    """A sweep with t_end < 20 s warns that rms_e has no samples; that is expected here."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return pfaff.sweep(**kw)


def test_sweep_equals_the_cli_and_records_the_same_settings(tmp_path, run_cli):
    opts = {"actuated": INPUTS, "wheel_radius": RADII}
    run_cli("sweep", "--robot", "urdf", "--urdf", TRI, *flags(**opts), "--t-end", T_END,
            "--seed-start", 3, "--seed-count", 2, "--out", tmp_path)  # fmt: skip
    r = quiet_sweep(robot="urdf", urdf=TRI, t_end=T_END, seed_start=3, seed_count=2, **opts)
    assert r["seed"].tolist() == [3, 4]
    csv = read_csv(tmp_path / "seeds_3_4.csv")
    assert list(csv) == [k for k in r if k not in ("aggregate", "settings")]
    for k, col in csv.items():
        assert np.array_equal(r[k], np.asarray(col), equal_nan=True), k
    with open(tmp_path / "shard_3_4.json") as f:
        shard = json.load(f)
    # The settings exactly as `pfaff sweep` records them: the URDF's digest and each wheel
    # option given, as its TOML text.
    assert shard["settings"] == r["settings"]
    assert r["settings"]["robot"] == "urdf"
    assert sorted(r["settings"]["robot_options"]) == ["actuated", "urdf", "wheel_radius"]
    csv_path, _ = pfaff.write_sweep(r, tmp_path / "py")
    assert csv_path.read_bytes() == (tmp_path / "seeds_3_4.csv").read_bytes()


def test_sweep_without_actuated_is_the_clis_error(cli_error):
    want = cli_error("sweep", "--robot", "urdf", "--urdf", TRI, "--t-end", T_END,
                     "--seed-count", 2)  # fmt: skip
    with pytest.raises(ValueError) as e:
        quiet_sweep(robot="urdf", urdf=TRI, t_end=T_END, seed_count=2)
    assert str(e.value) == want
    r = quiet_sweep(robot="urdf", urdf=TRI, t_end=T_END, seed_count=2, actuated=INPUTS)
    assert r["seed"].tolist() == [0, 1]
    assert np.all(np.isfinite(r["theta_hat_norm_final"]))


def test_shards_with_different_wheel_options_do_not_merge(tmp_path, run_cli, cli_error):
    common = ["sweep", "--robot", "urdf", "--urdf", TRI, "--t-end", T_END, "--seed-count", 1]
    run_cli(*common, *flags(actuated=INPUTS), "--seed-start", 0, "--out", tmp_path / "a")
    run_cli(*common, *flags(actuated=INPUTS, wheel_radius=RADII), "--seed-start", 1,
            "--out", tmp_path / "b")  # fmt: skip
    want = cli_error("sweep-merge", tmp_path / "a", tmp_path / "b", "--out", tmp_path / "m")
    assert "wheel_radius" in want
    a = quiet_sweep(robot="urdf", urdf=TRI, t_end=T_END, seed_start=0, seed_count=1,
                    actuated=INPUTS)  # fmt: skip
    b = quiet_sweep(robot="urdf", urdf=TRI, t_end=T_END, seed_start=1, seed_count=1,
                    actuated=INPUTS, wheel_radius=RADII)  # fmt: skip
    with pytest.raises(ValueError, match="robot option `wheel_radius`"):
        pfaff.merge_sweeps([a, b])
    # The same options merge, here and with the CLI's shards.
    c = quiet_sweep(robot="urdf", urdf=TRI, t_end=T_END, seed_start=1, seed_count=1,
                    actuated=INPUTS)  # fmt: skip
    merged = pfaff.merge_sweeps([a, c])
    assert merged["seed"].tolist() == [0, 1]
    with open(tmp_path / "a" / "shard_0_0.json") as f:
        assert json.load(f)["settings"] == merged["settings"]
