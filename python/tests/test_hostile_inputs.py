# Hostile inputs to the Python module (issue 21): a pose that is not a plain
# vector of real numbers, a stiffness no analysis can hold, a direction whose
# norm overflows, a URDF deep enough to have overflowed the stack. Each is a
# ValueError with its reason, never an interpreter killed or a silent inf.
import math
import subprocess
import sys

import numpy as np
import pytest

import stiffrt
from conftest import CONFIG_DIR

TWO = str(CONFIG_DIR / "paper_2link.yaml")
KC = [[1000.0, 200.0], [200.0, 2000.0]]
Q_A = [10 * math.pi / 180, 110 * math.pi / 180]


@pytest.fixture(scope="module")
def two():
    return stiffrt.load_model(TWO)


@pytest.mark.parametrize("q,message", [
    (np.array([Q_A]), "q: expected a 1-D array (a vector), got shape (1, 2)"),         # a row
    (np.array([Q_A]).T, "q: expected a 1-D array (a vector), got shape (2, 1)"),       # a column
    (np.array(Q_A) + 0.5j, "q: expected real numbers, got an array of complex numbers"),
    ([True, False], "q: expected real numbers, got an array of booleans"),
    (np.array([1, 0], dtype=bool), "q: expected real numbers, got an array of booleans"),
    (["0.1", "0.2"], "q: expected an array of numbers, got list"),
])
def test_pose_must_be_a_real_vector(two, q, message):
    for call in (lambda: stiffrt.model_terms(two, q), lambda: stiffrt.region(two, q, KC, [0, -1])):
        with pytest.raises(ValueError) as e:
            call()
        assert message in str(e.value)


def test_integer_pose_is_fine(two):
    # The neighbour: integers are real numbers (radians, exactly).
    a = stiffrt.model_terms(two, np.array([0, 1]))
    b = stiffrt.model_terms(two, [0.0, 1.0])
    np.testing.assert_array_equal(a["mass_matrix"], b["mass_matrix"])


@pytest.mark.parametrize("Kc", [
    [[1e300, 0], [0, 1e300]],
    [[1e-300, 0], [0, 1e-300]],
    [1e10, 1000],
    [1000, 1e-4],
])
def test_stiffness_outside_any_robot_is_refused(two, Kc):
    with pytest.raises(ValueError, match=r"Kc: Kc has eigenvalues from .* expected every eigenvalue in \[0.001, 1e\+09\]"):
        stiffrt.region(two, Q_A, Kc, [0, -1])


def test_stiffness_inside_the_bounds_is_finite(two):
    r = stiffrt.region(two, Q_A, [[1e8, 0], [0, 1e8]], [0, -1])
    assert np.all(np.isfinite(r["boundary"]["sfr_points_m"]))


def test_complex_and_bool_stiffness_are_refused(two):
    with pytest.raises(ValueError, match="Kc: expected real numbers, got an array of complex numbers"):
        stiffrt.region(two, Q_A, np.array(KC) + 0j, [0, -1])
    with pytest.raises(ValueError, match="Kc: expected real numbers, got an array of booleans"):
        stiffrt.region(two, Q_A, [[True, False], [False, True]], [0, -1])


def test_direction_whose_norm_overflows_is_a_direction(two):
    # [1e308, 1e308]: its norm is inf and d / inf = 0; it was called "zero length".
    huge = stiffrt.region(two, Q_A, KC, [1e308, 1e308])
    unit = stiffrt.region(two, Q_A, KC, [1.0, 1.0])
    np.testing.assert_allclose(huge["boundary"]["sfr_points_m"], unit["boundary"]["sfr_points_m"], rtol=0, atol=1e-12)
    tiny = stiffrt.region(two, Q_A, KC, [1e-300, 1e-300])
    np.testing.assert_allclose(tiny["boundary"]["sfr_points_m"], unit["boundary"]["sfr_points_m"], rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="zero length"):
        stiffrt.region(two, Q_A, KC, [0.0, 0.0])
    with pytest.raises(ValueError, match="direction: entry 0 is inf"):
        stiffrt.region(two, Q_A, KC, [np.inf, 1.0])


def deep_fixed_urdf(count):
    inertial = ('<inertial><origin xyz="0.1 0 0"/><mass value="0.5"/>'
                '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>')
    limit = '<limit lower="-2" upper="2" effort="5" velocity="3"/>'
    parts = ['<?xml version="1.0"?>\n<robot name="deep">',
             '<link name="base_link"/>', f'<link name="link1">{inertial}</link>', f'<link name="link2">{inertial}</link>',
             f'<joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/><axis xyz="0 0 1"/>{limit}</joint>',
             f'<joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.2 0 0"/>'
             f'<axis xyz="0 0 1"/>{limit}</joint>']
    for i in range(count):
        parent = "link1" if i == 0 else f"f{i - 1:06d}"
        parts.append(f'<link name="f{i:06d}"/><joint name="jf{i:06d}" type="fixed"><parent link="{parent}"/>'
                     f'<child link="f{i:06d}"/></joint>')
    return "\n".join(parts) + "\n</robot>\n"


def test_deep_fixed_subtree_loads(tmp_path):
    # 20 000 fixed links in a row (about 2 MB) killed the interpreter with a
    # stack overflow. In a child interpreter, so that a regression fails this
    # test instead of the whole session.
    path = tmp_path / "deep.urdf"
    path.write_text(deep_fixed_urdf(20000))
    code = f"import stiffrt; m = stiffrt.load_model({str(path)!r}, tip='link2'); print(m.dof)"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "2"


def test_leftover_xacro_is_refused(tmp_path):
    path = tmp_path / "arm.urdf.xacro"
    path.write_text(deep_fixed_urdf(0).replace('<robot name="deep">',
                                               '<robot name="deep" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                                               '<xacro:include filename="parts.xacro"/>'))
    with pytest.raises(ValueError, match="run xacro first"):
        stiffrt.load_model(str(path))
