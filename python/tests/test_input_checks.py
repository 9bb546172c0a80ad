"""Issue 21 from Python: bad input raises ValueError (or TypeError for a wrong type) with the
message the CLI prints, never crashes the interpreter; the SymPy export runs on its own."""

import subprocess
import sys

import pytest

import pfaff

STATE = [2.5, 6.0, -0.5236, 0.1, 0.0]


def cli_error(run_fail, *args):
    """The CLI's one-line message without its `pfaff: error: ` prefix."""
    line = run_fail(*args)
    assert line.startswith("pfaff: error: ")
    return line[len("pfaff: error: "):]


@pytest.fixture(scope="session")
def run_fail(pfaff_bin):
    def run(*args):
        p = subprocess.run([str(pfaff_bin), *map(str, args)], capture_output=True, text=True)
        assert p.returncode == 1, (p.returncode, p.stderr)
        assert p.stdout == ""
        lines = p.stderr.splitlines()
        assert len(lines) == 1, p.stderr
        return lines[0]

    return run


@pytest.mark.parametrize("theta", [[-1, 1, 1, 1, 1, 1], [1, 0.3, 1, 1, 1, -0.5], [1, 1, 0, 1, 1, 1]])
def test_unphysical_theta_hat_is_the_clis_error(run_fail, theta):
    want = cli_error(run_fail, "eval", "--state", ",".join(map(str, STATE)),
                     "--theta-hat", ",".join(map(str, theta)))
    with pytest.raises(ValueError) as e:
        pfaff.eval_wmr(STATE, theta_hat=theta)
    assert str(e.value) == want
    with pytest.raises(ValueError) as e:
        pfaff.eval_robot("paper-wmr", STATE, theta_hat=theta)
    assert str(e.value) == want


def test_singular_car_state_names_its_singular_set(run_fail):
    state = [0, 0, 0, 1.5707963267948966, 1, 0]
    want = cli_error(run_fail, "eval", "--robot", "car", "--state", ",".join(map(str, state)))
    assert "|φ| → π/2" in want
    with pytest.raises(ValueError) as e:
        pfaff.eval_robot("car", state)
    assert str(e.value) == want


@pytest.mark.parametrize("kw,flag", [({"dt": 0.0}, "--dt"), ({"t_end": -1.0}, "--t-end"),
                                     ({"dt": 1e300}, "--dt")])
def test_bad_overrides_are_named(run_fail, kw, flag):
    (key, value), = kw.items()
    want = cli_error(run_fail, "simulate", flag, value)
    with pytest.raises(ValueError) as e:
        pfaff.simulate(**kw)
    assert str(e.value) == want
    assert len(str(e.value)) < 200


@pytest.mark.parametrize("bad", [
    [1.0, 2.0, 3.0],                      # too short
    [1.0] * 6,                            # too long
    [float("nan"), 6.0, -0.5, 0.1, 0.0],  # not finite
])
def test_wrong_states_raise_value_error(bad):
    with pytest.raises(ValueError):
        pfaff.eval_robot("paper-wmr", bad)
    with pytest.raises(ValueError):
        pfaff.eval_wmr(bad)


def test_wrong_types_and_unknown_names_raise():
    with pytest.raises(TypeError):
        pfaff.eval_robot("paper-wmr", "2.5,6,0,0,0")
    with pytest.raises(ValueError, match="frobnicator"):
        pfaff.eval_robot("frobnicator", STATE)
    with pytest.raises(ValueError, match="controller"):
        pfaff.simulate(controller="nope", t_end=1.0)


def test_sympy_export_runs_on_its_own(pfaff_bin, tmp_path):
    src = subprocess.run([str(pfaff_bin), "export", "--robot", "paper-wmr", "--format", "sympy"],
                         capture_output=True, text=True, check=True).stdout
    path = tmp_path / "wmr_export.py"
    path.write_text(src)
    p = subprocess.run([sys.executable, str(path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "D: 2 x 2" in p.stdout and "conditions" in p.stdout
    # And as a module: `import` it and use its expressions.
    code = ("import sys; sys.path.insert(0, sys.argv[1]); import wmr_export as m; "
            "print(m.exprs['D'].shape, len(m.state))")
    p = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "(2, 2) 5"


def test_scenario_files_unknown_keys_and_missing_files(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("tend = 5\n")
    with pytest.raises(ValueError, match=r"tend.*bad.toml:1: unknown key"):
        pfaff.simulate(scenario=str(bad))
    long = tmp_path / "long.toml"
    long.write_text("initial_state = [1, 2, 0.3, 0, 0, 99]\n")
    with pytest.raises(ValueError, match="has 6 entries, the robot needs 5"):
        pfaff.simulate(scenario=str(long))
    with pytest.raises(FileNotFoundError):
        pfaff.simulate(scenario=str(tmp_path / "missing.toml"))
