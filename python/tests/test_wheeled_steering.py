"""Robot "urdf"'s steering linkages and output spec in Python (``ackermann``, ``parallel``,
``output``): the same robot, values, runs and errors as ``--ackermann``, ``--parallel`` and
``--output`` on the CLI.
"""

import json
import subprocess

import numpy as np
import pytest

import pfaff
from conftest import ROOT
from test_wheeled_simulate import assert_run_equals_the_cli

RACECAR = str(ROOT / "tests" / "data" / "urdf-corpus" / "pybullet_data" / "racecar" / "racecar.urdf")
HINGES = ["left_steering_hinge_joint", "right_steering_hinge_joint"]
INPUTS = ["left_rear_wheel_joint", "left_steering_hinge_joint"]


def cli_json(pfaff_bin, *args):
    p = subprocess.run([str(pfaff_bin), *map(str, args)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def test_urdf_reports_the_ackermann_linkage_as_the_cli(pfaff_bin):
    want = cli_json(pfaff_bin, "urdf", RACECAR, "--json", "--ackermann", ",".join(HINGES))
    with pytest.warns(UserWarning):
        got = pfaff.urdf(RACECAR, ackermann=HINGES)
    assert (got["N"], got["M"], got["K"]) == (want["N"], want["M"], want["K"]) == (8, 6, 2)
    assert got["notes"] == want["notes"]
    assert got["state_names"] == want["state_names"]
    with pytest.warns(UserWarning):
        par = pfaff.urdf(RACECAR, parallel=HINGES)
    assert par["base_mobility"] == 0
    assert any("only straight motion" in n for n in par["notes"])
    with pytest.raises(ValueError, match="it takes two, LEADER,FOLLOWER"):
        pfaff.urdf(RACECAR, ackermann=HINGES[:1])


def test_eval_robot_with_the_linkage_and_an_output_equals_the_cli(pfaff_bin):
    state = [0.1, -0.2, 0.3, 0.0, 0.0, 0.2, 0.0, 0.0, 1.5, 0.1]
    # A point 0.2 m ahead of the left hinge: the hinge link's frame is the joint's
    # rpy = (0, pi/2, 0), so its z axis points forward.
    spec = "left_steering_hinge@0:0:0.2"
    args = ["eval", "--robot", "urdf", "--urdf", RACECAR, "--ackermann", ",".join(HINGES),
            "--actuated", ",".join(INPUTS), "--output", spec,
            "--state", ",".join(map(repr, state))]  # fmt: skip
    want = cli_json(pfaff_bin, *args)
    with pytest.warns(UserWarning):
        got = pfaff.eval_robot("urdf", state, urdf=RACECAR, ackermann=HINGES, actuated=INPUTS,
                               output=spec)  # fmt: skip
    assert got["state_names"] == want["state_names"]
    assert got["output_names"] == want["output_names"]
    assert got["output_names"] == ["left_steering_hinge_x", "left_steering_hinge_y"]
    for k in ("h", "Lf_h", "Lf2_h", "D", "A", "S"):
        assert np.array_equal(np.asarray(got[k]), np.asarray(want[k])), k
    # By hand: the hinge at (0.325, 0.1) in the root frame, the point 0.2 m along the
    # steering direction beta, the root at (x, y), heading psi (the file writes pi/2 as
    # 1.5708, hence 1e-6).
    x, y, psi = state[:3]
    beta = state[got["state_names"].index("left_steering_hinge_joint")]
    px, py = 0.325 + 0.2 * np.cos(beta), 0.1 + 0.2 * np.sin(beta)
    hand = [x + np.cos(psi) * px - np.sin(psi) * py, y + np.sin(psi) * px + np.cos(psi) * py]
    assert np.allclose(got["h"], hand, atol=1e-6), (got["h"], hand)
    # A point fixed to the root of a car-like robot: the steering rate does not move it, D is
    # singular, and the error says to pick another output.
    with pytest.warns(UserWarning), pytest.raises(ValueError, match="pick another output with --output"):
        pfaff.eval_robot("urdf", state, urdf=RACECAR, ackermann=HINGES, actuated=INPUTS,
                         output="base_link@0.5:0:0")  # fmt: skip
    with pytest.raises(ValueError, match="no link 'nowhere'"):
        pfaff.eval_robot("urdf", state, urdf=RACECAR, ackermann=HINGES, actuated=INPUTS,
                         output="nowhere@0:0:0")  # fmt: skip


def test_simulate_with_the_linkage_equals_the_cli(tmp_path, run_cli):
    run_cli("simulate", "--robot", "urdf", "--urdf", RACECAR, "--ackermann", ",".join(HINGES),
            "--actuated", ",".join(INPUTS), "--t-end", 1.0, "--out", tmp_path)  # fmt: skip
    with pytest.warns(UserWarning):
        r = pfaff.simulate(robot="urdf", urdf=RACECAR, ackermann=HINGES, actuated=INPUTS,
                           t_end=1.0)  # fmt: skip
    assert_run_equals_the_cli(r, tmp_path)
    assert "right_steering_hinge_joint" not in r


def test_steering_options_for_another_robot_are_refused():
    for key, value in (("ackermann", HINGES), ("parallel", HINGES), ("output", "a@0:0")):
        with pytest.raises(ValueError, match=f'has no option "{key}"'):
            pfaff.simulate(robot="car", t_end=0.1, **{key: value})
