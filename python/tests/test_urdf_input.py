"""Issue 21, the URDF rows, from Python: bad URDF paths and contents raise
``FileNotFoundError`` / ``OSError`` / ``ValueError`` with the command line's message (never a
crash of the interpreter); a non-finite result, a duplicated joint's effect, the tricycle and
the ``xmlns:xacro`` declaration behave as ``pfaff urdf`` and ``pfaff dynamics`` do.
"""

import json
import os
import subprocess
import sys
import warnings

import pytest

import pfaff


def cli_error(pfaff_bin, *args):
    """The one ``pfaff: error: …`` line of a failing command, without the prefix."""
    p = subprocess.run([str(pfaff_bin), *args], capture_output=True, text=True)
    assert p.returncode == 1, p.stderr
    lines = p.stderr.splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("pfaff: error: "), p.stderr
    return lines[0][len("pfaff: error: "):]


def test_a_missing_file_is_file_not_found_with_the_cli_message(tmp_path, pfaff_bin):
    missing = str(tmp_path / "missing.urdf")
    for fn in (pfaff.urdf, pfaff.dynamics):
        with pytest.raises(FileNotFoundError) as e:
            fn(missing)
        assert str(e.value) == cli_error(pfaff_bin, "urdf", missing)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_a_device_is_refused_before_reading(pfaff_bin):
    for fn, cmd in ((pfaff.urdf, "urdf"), (pfaff.dynamics, "dynamics")):
        with pytest.raises(OSError) as e:
            fn("/dev/zero")
        assert str(e.value) == cli_error(pfaff_bin, cmd, "/dev/zero")
        assert "is not a regular file" in str(e.value)


def test_bad_content_is_value_error_naming_file_and_line(tmp_path, pfaff_bin):
    dup = tmp_path / "dup.urdf"
    dup.write_text('<robot name="r">\n  <link name="a"/>\n  <link name="a"/>\n</robot>\n')
    for fn, cmd in ((pfaff.urdf, "urdf"), (pfaff.dynamics, "dynamics")):
        with pytest.raises(ValueError) as e:
            fn(str(dup))
        assert str(e.value) == f"{dup}:3: duplicate link name 'a'"
        assert str(e.value) == cli_error(pfaff_bin, cmd, str(dup))
    cut = tmp_path / "cut.urdf"
    cut.write_text('<robot name="r">\n  <link name="a">\n')
    with pytest.raises(ValueError) as e:
        pfaff.dynamics(str(cut))
    assert str(e.value) == f"{cut}:2: not well-formed XML: <link> is never closed"


def test_a_non_finite_result_is_value_error_not_nan(root, pfaff_bin):
    mm = str(root / "data" / "urdf" / "turtlebot3_manipulation.urdf")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(ValueError) as e:
            pfaff.dynamics(mm, v={"joint2": 1e308})
    assert "not a finite number" in str(e.value)
    assert str(e.value) == cli_error(pfaff_bin, "dynamics", mm, "--v", "joint2=1e308", "--json")


def test_the_tricycle_is_refused_and_taken_with_fixed_joints(root, pfaff_bin):
    tri = str(root / "tests" / "data" / "tricycle.urdf")
    # Not a differential drive: read as a wheeled robot, with the reason (as the CLI).
    r = pfaff.urdf(tri)
    why = r["not_a_differential_drive"]
    assert "more than a differential drive" in why
    assert "(1.900 kg of 20.300 kg)" in why
    assert (r["N"], r["M"], r["K"]) == (7, 5, 2)
    out = subprocess.run([str(pfaff_bin), "urdf", tri, "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == r
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = pfaff.urdf(tri, fixed_joints=["steering_joint", "front_wheel_joint"])
    assert abs(r["m"] - 20.3) < 1e-12
    assert sum("taken as fixed" in str(w.message) for w in caught) == 2


def test_the_xacro_namespace_alone_is_urdf(root, tmp_path):
    src = (root / "data" / "urdf" / "turtlebot3_burger.urdf").read_text()
    ns = src.replace('<robot name="turtlebot3_burger">',
                     '<robot name="turtlebot3_burger" xmlns:xacro="http://ros.org/wiki/xacro">', 1)
    assert ns != src
    f = tmp_path / "ns.urdf"
    f.write_text(ns)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = pfaff.urdf(str(root / "data" / "urdf" / "turtlebot3_burger.urdf"))
        b = pfaff.urdf(str(f))
    assert a["r"] == b["r"] and a["i_c"] == b["i_c"]


def test_bad_arguments_never_crash_the_interpreter(root, tmp_path):
    # Each in a fresh interpreter: a crash (abort, segfault) would be a non-zero, non-1 code.
    mm = str(root / "data" / "urdf" / "turtlebot3_manipulation.urdf")
    cases = [
        f"pfaff.urdf({str(tmp_path)!r})",
        f"pfaff.dynamics({mm!r}, q={{'nope': 1.0}})",
        f"pfaff.dynamics({mm!r}, q=[float('nan')] * 6)",
        f"pfaff.dynamics({mm!r}, v=[1.0])",
        f"pfaff.dynamics({mm!r}, q='joint1=1')",
        "pfaff.urdf('')",
    ]
    for expr in cases:
        code = f"import pfaff, warnings\nwarnings.simplefilter('ignore')\ntry:\n    {expr}\n" \
               "except (OSError, ValueError, TypeError) as e:\n    print(type(e).__name__)\n"
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        assert p.returncode == 0, (expr, p.stderr)
        assert p.stdout.strip() in ("OSError", "ValueError", "TypeError", "FileNotFoundError",
                                    "IsADirectoryError"), (expr, p.stdout, p.stderr)
