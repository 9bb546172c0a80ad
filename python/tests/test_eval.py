"""pfaff.eval_wmr against the spec's reference values and the `pfaff eval` CLI."""

import json

import numpy as np
import pytest

import pfaff

REFERENCE_KEYS = [
    "M2", "C2", "B2", "f_x", "g_x", "h", "Lf_h", "Lf2_h", "D", "det_D", "Lf2_h_hat", "D_hat",
    "det_D_hat", "e", "e_dot", "eta", "eps", "ua_cmd", "ua_sat", "W_at_ua_sat", "W_at_ua_cmd",
    "theta_hat_dot_sigma0", "theta_hat_dot_sigma", "ua_cmd_with_exact_theta",
    "ua_cmd_variant_P5_theta6_known",
]  # fmt: skip


def test_keys_are_the_reference_keys(reference):
    case = reference["test_cases"][0]
    r = pfaff.eval_wmr(case["inputs"]["x"])
    assert list(r) == REFERENCE_KEYS
    assert set(r) <= set(case)


@pytest.mark.parametrize("i", [0, 1, 2])
def test_values_match_reference_to_1e_12(reference, i):
    case = reference["test_cases"][i]
    inp = case["inputs"]
    r = pfaff.eval_wmr(inp["x"], theta_hat=inp["theta_hat"], t=inp["t"], reference="text")
    for k in REFERENCE_KEYS:
        want = np.asarray(case[k], dtype=float)
        got = np.asarray(r[k])
        assert got.shape == want.shape, k
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-13, err_msg=k)


def test_types_vectors_matrices_scalars(reference):
    r = pfaff.eval_wmr(reference["test_cases"][0]["inputs"]["x"])
    assert isinstance(r["det_D"], float)
    assert r["D"].shape == (2, 2) and r["D"].dtype == np.float64
    assert r["g_x"].shape == (5, 2) and r["W_at_ua_sat"].shape == (2, 6)
    assert r["f_x"].shape == (5,)


def test_equals_the_cli_exactly(reference, run_cli):
    inp = reference["test_cases"][2]["inputs"]
    args = ["eval", "--state", ",".join(map(repr, inp["x"])),
            "--theta-hat", ",".join(map(repr, inp["theta_hat"])), "--t", repr(inp["t"]),
            "--reference", "figure"]  # fmt: skip
    cli = json.loads(run_cli(*args))
    r = pfaff.eval_wmr(inp["x"], inp["theta_hat"], inp["t"], "figure")
    assert list(cli) == list(r)
    for k, v in cli.items():
        assert np.array_equal(np.asarray(v, dtype=float), np.asarray(r[k])), k


def test_default_theta_hat_and_numpy_views(reference):
    inp = reference["test_cases"][0]["inputs"]  # theta_hat(0) of spec S-6
    a = pfaff.eval_wmr(inp["x"], inp["theta_hat"], inp["t"])
    x = np.zeros(10)
    x[::2] = inp["x"]
    b = pfaff.eval_wmr(x[::2], t=inp["t"])
    for k in REFERENCE_KEYS:  # the file's theta_hat is theta(0) rounded once more
        np.testing.assert_allclose(np.asarray(b[k]), np.asarray(a[k]), rtol=1e-13, err_msg=k)


def test_urdf_of_the_paper_robot_gives_the_same(reference, root):
    inp = reference["test_cases"][0]["inputs"]
    a = pfaff.eval_wmr(inp["x"], inp["theta_hat"], inp["t"])
    b = pfaff.eval_wmr(inp["x"], inp["theta_hat"], inp["t"],
                       urdf=root / "data" / "robots" / "paper_wmr.urdf")  # fmt: skip
    np.testing.assert_allclose(b["D"], a["D"], rtol=1e-12)


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        (dict(state=[1.0, 2.0, 0.3, 0.5]), "state: expected 5 numbers, got 4"),
        (dict(state=[1.0, 2.0, 0.3, 0.5, 0.1, 0.0]), "state: expected 5 numbers, got 6"),
        (dict(state=[1.0, float("nan"), 0.3, 0.5, 0.1]), "state[1] = NaN is not finite"),
        (dict(state=[1.0, 2.0, 0.3, 0.5, 0.1], theta_hat=[1.0] * 5), "theta_hat: expected 6"),
        (dict(state=[1.0, 2.0, 0.3, 0.5, 0.1], theta_hat=[1.0] * 5 + [float("inf")]),
         "not finite"),
        (dict(state=[1.0, 2.0, 0.3, 0.5, 0.1], t=float("nan")), "t"),
        (dict(state=[1.0, 2.0, 0.3, 0.5, 0.1], reference="moon"), "unknown reference"),
    ],
)
def test_bad_input_is_value_error(kwargs, needle):
    with pytest.raises(ValueError) as e:
        pfaff.eval_wmr(**kwargs)
    assert needle in str(e.value)


def test_missing_urdf_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        pfaff.eval_wmr([1.0, 2.0, 0.3, 0.5, 0.1], urdf=tmp_path / "nope.urdf")


def test_urdf_matches_cli_json(root, run_cli):
    path = root / "data" / "urdf" / "turtlebot3_burger.urdf"
    assert pfaff.urdf(path) == json.loads(run_cli("urdf", path, "--json"))
    with pytest.raises(FileNotFoundError):
        pfaff.urdf(root / "nope.urdf")
    bad = root / "README.md"
    with pytest.raises(ValueError):
        pfaff.urdf(bad)
