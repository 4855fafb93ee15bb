# Bad inputs raise ValueError (FileNotFoundError for a missing file) with the
# message stiffrt-analyze prints for the same mistake; the argument's name
# differs (Kc for --kc, q for --q-deg), the rest is the same words.
import math

import numpy as np
import pytest

import stiffrt
from conftest import CONFIG_DIR

TWO = str(CONFIG_DIR / "paper_2link.yaml")
KC = [[1000.0, 200.0], [200.0, 2000.0]]
Q_A = [10 * math.pi / 180, 110 * math.pi / 180]


def cli_message(analyze, *args):
    rc, _, err = analyze(*args)
    assert rc == 2, err
    prefix = err.split(": error: ", 1)
    assert len(prefix) == 2, err
    return prefix[1].strip()


def after_name(message):
    """The message without its leading 'name: ' (the CLI says --kc, the module Kc)."""
    return message.split(": ", 1)[1]


@pytest.fixture(scope="module")
def two():
    return stiffrt.load_model(TWO)


def test_missing_file(analyze, tmp_path):
    missing = str(tmp_path / "no_such_robot.yaml")
    expected = cli_message(analyze, "region", "--config", missing, "--q-deg", "1,2", "--direction", "0,1", "--kc", "1,1")
    with pytest.raises(FileNotFoundError) as e:
        stiffrt.load_model(missing)
    assert str(e.value) == expected


def test_bad_model_file(analyze, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nkinematics: planar\nlinks: [{length_m: -1}]\n")
    expected = cli_message(analyze, "region", "--config", str(bad), "--q-deg", "1", "--direction", "0,1", "--kc", "1,1")
    with pytest.raises(ValueError) as e:
        stiffrt.load_model(str(bad))
    assert str(e.value) == expected


def test_not_spd_stiffness(analyze, two):
    expected = cli_message(analyze, "region", "--config", TWO, "--pose", "A", "--kc", "1000,0,0,-5")
    with pytest.raises(ValueError) as e:
        stiffrt.region(two, Q_A, [[1000, 0], [0, -5]], [0, -1])
    assert after_name(str(e.value)) == after_name(expected)
    with pytest.raises(ValueError, match="symmetric positive definite"):
        stiffrt.region(two, Q_A, [[1000, 300], [200, 2000]], [0, -1])


def test_wrong_joint_count(analyze, two):
    expected = cli_message(analyze, "region", "--config", TWO, "--q-deg", "1,2,3")
    with pytest.raises(ValueError) as e:
        stiffrt.region(two, [0.1, 0.2, 0.3], KC, [0, -1])
    assert after_name(str(e.value)) == after_name(expected)
    with pytest.raises(ValueError, match="got 1 angles"):
        stiffrt.model_terms(two, [0.1])


def test_zero_direction(analyze, two):
    expected = cli_message(analyze, "region", "--config", TWO, "--pose", "A", "--direction", "0,0")
    with pytest.raises(ValueError) as e:
        stiffrt.region(two, Q_A, KC, [0, 0])
    assert after_name(str(e.value)) == after_name(expected)
    with pytest.raises(ValueError, match="got 3 components"):
        stiffrt.region(two, Q_A, KC, [0, 0, 1])


def test_singular_pose(analyze, two):
    expected = cli_message(analyze, "region", "--config", TWO, "--q-deg", "0,0")
    with pytest.raises(ValueError) as e:
        stiffrt.region(two, [0.0, 0.0], KC, [0, -1])
    assert str(e.value) == expected


def test_not_redundant(analyze, two):
    expected = cli_message(analyze, "optimize", "--config", TWO, "--pose", "A")
    with pytest.raises(ValueError) as e:
        stiffrt.optimize(two, Q_A, KC, [0, -1])
    assert str(e.value) == expected


@pytest.mark.parametrize("kwargs,message", [
    ({"directions": 3}, "directions: expected one whole number from 8 to 100000, got '3'"),
    ({"directions": 10.5}, "directions: expected one whole number"),
    ({"step_m": 0.0}, "step_m: expected one step in metres"),
    # Bug 6 (issue 21): a step that would never end is refused, not marched.
    ({"step_m": 1e-300}, "step_m: expected one step in metres, 2e-06 <= step <= 0.1, got '1e-300'"),
    ({"step_m": 2e-6, "directions": 100000}, "at most 2.5e+08 a call"),
    ({"step_m": "x"}, "step_m: expected a number"),
    ({"resolution": "fast"}, "resolution: expected 'pinv'"),
])
def test_bad_options(two, kwargs, message):
    with pytest.raises(ValueError) as e:
        stiffrt.region(two, Q_A, KC, [0, -1], **kwargs)
    assert message in str(e.value)


@pytest.mark.parametrize("q,Kc,message", [
    ([np.nan, 1.0], KC, "q: entry 0 is nan"),
    (Q_A, [[1000, np.nan], [200, 2000]], "Kc: entry (0, 1) is nan"),
    (Q_A, np.eye(7), "Kc: Kc is 7x7, the task space needs 2x2"),
    (Q_A, [1, 2, 3], "Kc: got 3 values"),
    ([[0.1, 0.2], [0.3, 0.4]], KC, "q: expected a 1-D array"),
    ("ab", KC, "q: expected an array of numbers"),
])
def test_bad_arrays(two, q, Kc, message):
    with pytest.raises(ValueError) as e:
        stiffrt.region(two, q, Kc, [0, -1])
    assert message in str(e.value)


def test_base_tip():
    urdf = str(CONFIG_DIR / "robots" / "kuka_lwr4.urdf")
    full = stiffrt.load_model(urdf)
    same = stiffrt.load_model(urdf, base="lwr_base", tip="lwr_flange")
    assert same.dof == full.dof == 7
    np.testing.assert_array_equal(same.torque_limits_Nm, full.torque_limits_Nm)
    with pytest.raises(ValueError, match="no_such_link"):
        stiffrt.load_model(urdf, tip="no_such_link")
    # A model YAML naming a URDF takes the same choice; a planar chain has no links.
    yaml_model = stiffrt.load_model(str(CONFIG_DIR / "robots" / "kuka_lwr4.yaml"), tip="lwr_flange")
    assert yaml_model.dof == 7
    with pytest.raises(ValueError, match="tip"):
        stiffrt.load_model(str(CONFIG_DIR / "robots" / "paper_2link.yaml"), tip="lwr_flange")


def test_model_attributes(two):
    assert two.dof == 2 and two.task == "planar_xy"
    assert two.analysis["configurations_deg"]["A"].tolist() == [10.0, 110.0]
    np.testing.assert_array_equal(two.analysis["stiffness_N_per_m"], KC)


def test_optimize_bad_arguments():
    four = stiffrt.load_model(str(CONFIG_DIR / "paper_4link.yaml"))
    q = np.radians([60.0, -30.0, -40.0, -50.0])
    with pytest.raises(ValueError, match="iterations: expected one whole number from 1 to 100000, got '0'"):
        stiffrt.optimize(four, q, KC, [1, 0], iterations=0)
    with pytest.raises(ValueError, match="direction: entry 1 is nan"):
        stiffrt.optimize(four, q, KC, [1, np.nan])
    with pytest.raises(ValueError, match="q0: got 2 angles, the model has 4 joints"):
        stiffrt.optimize(four, q[:2], KC, [1, 0])


def test_oversized_arrays_are_refused():
    with pytest.raises(ValueError, match="1 <= m <= 6"):
        stiffrt.force_polytope(np.eye(7), np.ones(7), -np.ones(7))
    with pytest.raises(ValueError, match="the model has 2 joints"):
        stiffrt.model_terms(stiffrt.load_model(TWO), np.zeros(100))


def test_branching_urdf_names_the_python_argument(tmp_path):
    # Issue 24 item 11: a URDF whose tree branches below the base leaves the tip
    # to choose; the error names how to choose it from Python, not only --tip.
    links = "".join(f'<link name="{n}"/>' for n in ("base", "left", "right"))
    joints = "".join(
        f'<joint name="j_{c}" type="revolute"><parent link="base"/><child link="{c}"/>'
        f'<axis xyz="0 0 1"/><limit effort="10" velocity="1" lower="-1" upper="1"/></joint>'
        for c in ("left", "right"))
    urdf = tmp_path / "branching.urdf"
    urdf.write_text(f'<robot name="branching">{links}{joints}</robot>')
    with pytest.raises(ValueError) as e:
        stiffrt.load_model(str(urdf))
    assert "left" in str(e.value) and "right" in str(e.value)
    assert "load_model(path, tip=LINK)" in str(e.value)
