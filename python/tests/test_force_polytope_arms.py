# The force polytope on the shipped 7-DOF arms' own translational Jacobians,
# where the last joint's axis passes through the tool point (its column of
# J[0:3] is ~1e-17) or nearly so. Three references, none of them stiffrt:
#   - a brute-force enumeration written here (every 3 joints at a limit, every
#     sign, kept if all 7 limits hold), in plain numpy;
#   - scipy's qhull (HalfspaceIntersection) on the torque half-spaces;
#   - pycapacity itself, when a copy of its source is given (PYCAPACITY_SRC:
#     a directory holding the `pycapacity` package, or a git directory of its
#     repository); it is put on sys.path inside this test only.
# Every vertex stiffrt returns must keep every joint inside its limits.
import itertools
import os
import pathlib
import subprocess
import sys
import tarfile
import io
import warnings

import numpy as np
import pytest

import stiffrt

from conftest import CONFIG_DIR

ARMS = ["kuka_lwr4", "kuka_iiwa14", "franka_panda", "kinova_gen3"]
POSES_DEG = [
    [0, 30, 0, -60, 0, 45, 0],
    [10, -40, 20, -90, 30, 60, -20],
    [-35, 50, -15, -45, 80, -30, 70],
]
# The cases: the wrist column as the model gives it, set exactly to
# zero, and nudged to 1e-12 and 1e-9 (where a global tolerance let vertices
# break joint 3 by 12.7 N m), 1e-6.
NUDGES = [None, 0.0, 1e-12, 1e-9, 1e-6]


def jacobian(arm, q_deg):
    model = stiffrt.load_model(str(CONFIG_DIR / "robots" / f"{arm}.yaml"))
    J = np.array(stiffrt.model_terms(model, np.radians(q_deg))["jacobian"])[:3]
    return J, np.array(model.torque_limits_Nm)


def nudged(J, nudge):
    J = J.copy()
    if nudge is not None:
        J[:, 6] = 0.0
        J[0, 6] = nudge
    return J


def brute_force_vertices(J, t_max, t_min, t_bias):
    """Every vertex of {f : t_min <= J^T f + t_bias <= t_max}: 3 joints with
    independent columns at a limit each, all other limits holding."""
    lo, hi = t_min - t_bias, t_max - t_bias
    n = J.shape[1]
    out = []
    for joints in itertools.combinations(range(n), 3):
        A = J[:, joints].T
        if abs(np.linalg.det(A)) < 1e-12 * np.prod(np.linalg.norm(A, axis=1)) or np.any(np.linalg.norm(A, axis=1) == 0):
            continue
        for signs in itertools.product((0, 1), repeat=3):
            b = np.array([hi[j] if s else lo[j] for j, s in zip(joints, signs)])
            f = np.linalg.solve(A, b)
            tau = J.T @ f
            if np.all(tau <= hi + 1e-9 * np.abs(hi).max()) and np.all(tau >= lo - 1e-9 * np.abs(lo).max()):
                if not any(np.linalg.norm(f - g) <= 1e-7 * max(1.0, np.linalg.norm(f)) for g in out):
                    out.append(f)
    return np.array(out).T


def same_vertex_sets(a, b, rel):
    """Every column of a has one of b within rel * (size of the polytope) and back."""
    scale = max(np.abs(a).max(), np.abs(b).max())
    def covered(x, y):
        return all(np.min(np.max(np.abs(y - v[:, None]), axis=0)) <= rel * scale for v in x.T)
    return a.shape == b.shape and covered(a, b) and covered(b, a)


def check_limits(J, V, t_max, t_min, t_bias):
    tau = J.T @ V + t_bias[:, None]
    slack = 1e-9 * np.maximum(np.abs(t_max), np.abs(t_min))[:, None]
    assert np.all(tau <= t_max[:, None] + slack), np.max(tau - t_max[:, None])
    assert np.all(tau >= t_min[:, None] - slack), np.max(t_min[:, None] - tau)


CASES = [(arm, q, nudge) for arm in ARMS for q in POSES_DEG for nudge in NUDGES]


@pytest.mark.parametrize("arm,q_deg,nudge", CASES)
def test_vertices_keep_every_limit_and_match_the_brute_force(arm, q_deg, nudge):
    J0, t_max = jacobian(arm, q_deg)
    J = nudged(J0, nudge)
    t_min = -t_max
    zero = np.zeros(len(t_max))
    p = stiffrt.force_polytope(J, t_max, t_min)
    check_limits(J, p.vertices, t_max, t_min, zero)
    ref = brute_force_vertices(J, t_max, t_min, zero)
    assert same_vertex_sets(p.vertices, ref, 1e-9), (p.vertices.shape, ref.shape)
    # Every vertex is one: >= 3 joints at a limit with independent columns.
    tau = J.T @ p.vertices
    for k in range(p.vertices.shape[1]):
        at_limit = np.isclose(np.abs(tau[:, k]), t_max, rtol=1e-9, atol=0)
        assert np.linalg.matrix_rank(J[:, at_limit]) == 3


@pytest.mark.parametrize("arm", ARMS)
def test_gravity_bias_keeps_every_limit(arm):
    J0, t_max = jacobian(arm, POSES_DEG[1])
    rng = np.random.default_rng(7)
    t_bias = rng.uniform(-0.3, 0.3, size=len(t_max)) * t_max
    t_bias[6] = 0.1 * t_max[6]  # the wrist joint carries torque, inside its limits
    for nudge in NUDGES:
        J = nudged(J0, nudge)
        p = stiffrt.force_polytope(J, t_max, -t_max, t_bias=t_bias)
        check_limits(J, p.vertices, t_max, -t_max, t_bias)
        ref = brute_force_vertices(J, t_max, -t_max, t_bias)
        assert same_vertex_sets(p.vertices, ref, 1e-9)


def test_a_wrist_whose_bias_breaks_its_limit_leaves_no_force():
    J0, t_max = jacobian("kuka_lwr4", POSES_DEG[0])
    J = nudged(J0, 0.0)
    t_bias = np.zeros(7)
    t_bias[6] = 2 * t_max[6]  # gravity alone exceeds the wrist limit: no force is feasible
    with pytest.raises(ValueError, match="joint 6 .*zero Jacobian column.*empty"):
        stiffrt.force_polytope(J, t_max, -t_max, t_bias=t_bias)


@pytest.mark.parametrize("arm", ARMS)
def test_qhull_gives_the_same_polytope(arm):
    scipy_spatial = pytest.importorskip("scipy.spatial")
    for q_deg in POSES_DEG:
        J0, t_max = jacobian(arm, q_deg)
        for nudge in NUDGES:
            J = nudged(J0, nudge)
            keep = np.linalg.norm(J, axis=0) > 0
            A = np.vstack((J[:, keep].T, -J[:, keep].T))
            b = np.concatenate((t_max[keep], t_max[keep]))
            hs = scipy_spatial.HalfspaceIntersection(np.hstack((A, -b[:, None])), np.zeros(3))
            hull = scipy_spatial.ConvexHull(hs.intersections)
            p = stiffrt.force_polytope(J, t_max, -t_max)
            # qhull repeats a degenerate vertex; its hull's vertices are the distinct ones.
            ref = hs.intersections[hull.vertices].T
            assert same_vertex_sets(p.vertices, ref, 1e-7)


def pycapacity_source(tmp_path_factory):
    src = os.environ.get("PYCAPACITY_SRC")
    if not src:
        pytest.skip("PYCAPACITY_SRC is not set: no copy of pycapacity's source to compare with "
                    "(the brute-force and qhull comparisons above still run)")
    path = pathlib.Path(src)
    if (path / "pycapacity" / "__init__.py").is_file():
        return path
    if (path / "HEAD").is_file() or (path / ".git").exists():
        out = tmp_path_factory.mktemp("pycapacity")
        blob = subprocess.run(["git", "--git-dir", str(path if (path / "HEAD").is_file() else path / ".git"),
                               "archive", "HEAD", "pycapacity"], capture_output=True, check=True).stdout
        tarfile.open(fileobj=io.BytesIO(blob)).extractall(out)
        return out
    pytest.skip(f"PYCAPACITY_SRC={src} holds neither a pycapacity package nor a git directory")


@pytest.fixture(scope="module")
def pycap(tmp_path_factory):
    root = pycapacity_source(tmp_path_factory)
    pytest.importorskip("scipy")
    pytest.importorskip("cvxopt")
    sys.path.insert(0, str(root))
    try:
        with warnings.catch_warnings():  # its docstrings' escapes, numpy.matlib: not ours to fix
            warnings.simplefilter("ignore")
            import pycapacity.robot
        yield pycapacity.robot
    finally:
        sys.path.remove(str(root))


@pytest.mark.parametrize("arm", ARMS)
def test_pycapacity_gives_the_same_vertices(pycap, arm):
    for q_deg in POSES_DEG:
        J0, t_max = jacobian(arm, q_deg)
        for nudge in [None, 0.0, 1e-6]:  # pycapacity's own 1e-7 rounding: nudges below it are noise to it
            J = nudged(J0, nudge)
            ours = stiffrt.force_polytope(J, t_max, -t_max).vertices
            theirs = pycap.force_polytope(J, t_max, -t_max).vertices
            # pycapacity rounds its torque vertices to 1e-7 N m before mapping back.
            assert same_vertex_sets(ours, theirs, 1e-6), (arm, q_deg, nudge, ours.shape, theirs.shape)
