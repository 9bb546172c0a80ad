"""The URDF corpus (tests/data/urdf-corpus/, real robots from pybullet and example-robot-data)
against Pinocchio (PyPI ``pin`` 4.1, urdfdom), file by file: every file Pinocchio loads,
``pfaff dynamics FILE --json`` loads (exit 0, warnings allowed), with the same coordinates
(Pinocchio's joints less the mimic followers pfaff reduces to their leaders) and ``M``, ``g``,
``C q̇`` and the total mass equal to Pinocchio's to 1e-9 relative at random states within the
joint limits. The comparison itself is scripts/urdf_corpus/pinocchio_compare.py (it also writes
the table of docs/urdf.md); the Python API's warnings are checked on one file.
"""

import sys
import warnings

import pytest

import pfaff

sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2] / "scripts" / "urdf_corpus"))
import pinocchio_compare as pc  # noqa: E402

FILES = pc.corpus_files()


def test_the_corpus_holds_at_least_20_files_and_every_wheeled_robot():
    assert len(FILES) >= 20
    for wheeled in ("racecar.urdf", "racecar_differential.urdf", "husky.urdf", "r2d2.urdf",
                    "tiago.urdf", "tiago_no_hand.urdf", "pr2.urdf"):
        assert any(f.endswith("/" + wheeled) for f in FILES), wheeled


@pytest.mark.parametrize("rel", FILES)
def test_pfaff_loads_what_pinocchio_loads_with_its_dynamics(rel, pfaff_bin):
    row = pc.compare(str(pfaff_bin), rel)
    if not row["pin_loads"]:
        # Recorded, not required: both refuse the corpus's broken files (bike, Husky, ...).
        return
    assert row["pfaff_loads"], row["pfaff_stderr"]
    assert row["same_coordinates"], rel
    assert "errors" in row, row.get("state_failure")
    for quantity, err in row["errors"].items():
        assert err <= pc.TOLERANCE, f"{rel}: {quantity} relative error {err:.2e}"
    assert row["mass_error"] <= pc.TOLERANCE, row


def test_the_two_broken_files_pinocchio_refuses_pfaff_refuses_naming_the_line(pfaff_bin):
    for rel, needle in (
        ("pybullet_data/bicycle/bike.urdf", "bike.urdf:103: <origin> of joint"),
        ("pybullet_data/husky/husky.urdf", "is a xacro file (line 97: $(optenv HUSKY_IMU_RPY"),
    ):
        row = pc.compare(str(pfaff_bin), rel)
        assert not row["pin_loads"] and not row["pfaff_loads"], row
        assert len(row["pfaff_stderr"]) == 1 and needle in row["pfaff_stderr"][0], row


def test_python_returns_and_emits_the_warnings(root):
    urdf = root / "tests" / "data" / "urdf-corpus" / "pybullet_data" / "racecar" / "racecar_differential.urdf"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = pfaff.dynamics(urdf)
    assert r["warnings"], r["warnings"]
    assert [str(w.message) for w in caught] == r["warnings"]
    assert all(w.category is UserWarning for w in caught)
    assert all(w.startswith(f"{urdf}:") for w in r["warnings"])
    with pytest.raises(ValueError, match=r"strict: every warning is an error"):
        pfaff.dynamics(urdf, strict=True)
    paper = root / "data" / "robots" / "paper_wmr.urdf"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the paper's own file has no warning
        assert pfaff.urdf(paper)["warnings"] == []
        assert pfaff.urdf(paper, strict=True)["m"] == pfaff.urdf(paper)["m"]
