# pycapacity-compatible functions against closed forms: the box J = I, the
# torque-limit definition of the force polytope (H x <= d holds exactly where
# t_min <= J^T f <= t_max), facets and watertight faces, the SVD relations
# of the ellipsoids.
import itertools

import numpy as np
import pytest

import stiffrt


def as_set(vertices):
    return sorted(tuple(np.round(v, 9)) for v in np.asarray(vertices).T)


def test_identity_force_polytope_is_the_torque_box():
    p = stiffrt.force_polytope(np.eye(2), [5, 10], [-5, -10])
    assert as_set(p.vertices) == as_set(np.array([[5, 5, -5, -5], [10, -10, 10, -10]]))
    assert p.vertices.shape == (2, 4)
    assert p.d.shape == (4, 1)
    # The four edges: unit normals +-x, +-y at offsets 5 and 10.
    rows = sorted((tuple(np.round(h, 12)), round(float(d), 12)) for h, d in zip(p.H, p.d[:, 0]))
    assert rows == sorted([((1.0, 0.0), 5.0), ((-1.0, 0.0), 5.0), ((0.0, 1.0), 10.0), ((0.0, -1.0), 10.0)])
    # m = 2: faces are the vertices in counter-clockwise order, face_indices the edges.
    angles = np.arctan2(p.faces[1], p.faces[0])
    assert np.all(np.diff(angles) > 0)
    assert p.face_indices.shape == (4, 2)
    np.testing.assert_allclose(p.torque_vertices, p.vertices)


def test_bias_shifts_the_box():
    p = stiffrt.force_polytope(np.eye(2), [5, 10], [-5, -10], t_bias=[1, 2])
    # J^T f = tau - t_bias: f in [-5-1, 5-1] x [-10-2, 10-2].
    assert as_set(p.vertices) == as_set(np.array([[4, 4, -6, -6], [8, -12, 8, -12]]))


def random_arm(seed=3):
    rng = np.random.default_rng(seed)
    J = rng.normal(size=(3, 7)) * 0.4
    t_max = np.array([176, 176, 100, 100, 100, 38, 38], dtype=float)
    return rng, J, t_max


def check_watertight(faces, vertices):
    """Every edge of the triangulation is shared by exactly two triangles, in
    opposite directions (a closed, consistently oriented surface), and the
    signed volume by the divergence theorem is positive (outward normals)."""
    edges = {}
    volume = 0.0
    for a, b, c in faces:
        for e in ((a, b), (b, c), (c, a)):
            edges[e] = edges.get(e, 0) + 1
        volume += np.dot(vertices[:, a], np.cross(vertices[:, b], vertices[:, c])) / 6.0
    for (a, b), count in edges.items():
        assert count == 1 and edges.get((b, a)) == 1, (a, b)
    assert volume > 0
    return volume


def test_redundant_force_polytope_matches_its_definition():
    rng, J, t_max = random_arm()
    t_min = -t_max
    p = stiffrt.force_polytope(J, t_max, t_min)
    V, H, d = p.vertices, p.H, p.d[:, 0]
    assert V.shape[0] == 3 and H.shape[1] == 3
    np.testing.assert_allclose(np.linalg.norm(H, axis=1), 1.0, rtol=1e-12)
    tol = 1e-9 * np.max(np.abs(d))
    # Vertices: inside the torque box, with >= 3 joints at a limit of rank 3.
    tau = J.T @ V
    assert np.all(tau <= t_max[:, None] + 1e-7) and np.all(tau >= t_min[:, None] - 1e-7)
    for k in range(V.shape[1]):
        at_limit = np.isclose(np.abs(tau[:, k]), t_max, rtol=1e-9)
        assert np.linalg.matrix_rank(J[:, at_limit]) == 3
    # H x <= d at every vertex, equality on >= 3 vertices of every facet.
    slack = H @ V - d[:, None]
    assert np.all(slack <= tol)
    assert np.all(np.sum(np.abs(slack) <= tol, axis=0) >= 3)
    assert np.all(np.sum(np.abs(slack) <= tol, axis=1) >= 3)
    # H describes exactly the torque-limit set: membership agrees on random forces.
    scale = np.max(np.abs(V))
    f = rng.uniform(-scale, scale, size=(3, 4000))
    in_h = np.all(H @ f <= d[:, None], axis=0)
    in_box = np.all(np.abs(J.T @ f) <= t_max[:, None], axis=0)
    assert np.array_equal(in_h, in_box)
    assert 100 < in_box.sum() < 3900  # the sample straddles the boundary
    # Faces: triangles of vertex columns, closed and outward.
    assert p.face_indices.shape[1] == 3
    check_watertight(p.face_indices, V)
    assert len(p.faces) == len(p.face_indices)
    np.testing.assert_array_equal(p.faces[0], V[:, p.face_indices[0]])


def test_velocity_polytope_is_the_image_of_the_box():
    p = stiffrt.velocity_polytope(np.eye(2), [1, 2], [-1, -2])
    assert as_set(p.vertices) == as_set(np.array([[1, 1, -1, -1], [2, -2, 2, -2]]))
    rng, J, _ = random_arm(5)
    dq_max = np.array([1.9, 1.9, 2.2, 2.2, 2.2, 3.1, 3.1])
    q = stiffrt.velocity_polytope(J, dq_max, -dq_max)
    corners = np.array(list(itertools.product(*zip(-dq_max, dq_max)))).T  # 7 x 128
    images = J @ corners
    # Every vertex is the image of a box corner; every corner image lies inside.
    for v in q.vertices.T:
        assert np.min(np.max(np.abs(images - v[:, None]), axis=0)) < 1e-9
    assert np.all(q.H @ images <= q.d + 1e-9)
    # The support along any direction is attained at a vertex (the box's support).
    for _ in range(50):
        u = rng.normal(size=3)
        assert np.max(u @ q.vertices) == pytest.approx(np.sum(np.abs(u @ J) * dq_max), rel=1e-9)
    check_watertight(q.face_indices, q.vertices)


def test_velocity_polytope_many_joints():
    # n > 16 takes the half-space enumeration instead of the box corners:
    # the support along u is still sum_i |u . J_i| dq_i.
    rng = np.random.default_rng(13)
    J = rng.normal(size=(2, 17))
    dq = rng.uniform(0.5, 2.0, size=17)
    p = stiffrt.velocity_polytope(J, dq, -dq)
    for _ in range(50):
        u = rng.normal(size=2)
        assert np.max(u @ p.vertices) == pytest.approx(np.sum(np.abs(u @ J) * dq), rel=1e-9)
    assert np.all(p.H @ p.vertices <= p.d + 1e-9)


def test_force_polytope_support_equals_the_dual_bound():
    # For the square J (n = m) the polytope is a parallelepiped: its support
    # along u is sum_i |(J^-1 u)_i| t_max,i.
    rng = np.random.default_rng(11)
    J = rng.normal(size=(3, 3))
    t = np.array([3.0, 4.0, 5.0])
    p = stiffrt.force_polytope(J, t, -t)
    assert p.vertices.shape[1] == 8
    for _ in range(50):
        u = rng.normal(size=3)
        assert np.max(u @ p.vertices) == pytest.approx(np.sum(np.abs(np.linalg.solve(J, u)) * t), rel=1e-9)


def test_force_ellipsoid_closed_forms():
    e = stiffrt.force_ellipsoid(np.diag([2.0, 0.5]), [10.0, 4.0])
    # {f : (2 f1/10)^2 + (0.5 f2/4)^2 <= 1}: semi-axes 5 (x) and 8 (y), ascending as pycapacity.
    np.testing.assert_allclose(e.radii, [5.0, 8.0])
    np.testing.assert_allclose(np.abs(e.rotation), np.eye(2))
    _, J, t_max = random_arm()
    e = stiffrt.force_ellipsoid(J, t_max)
    s = np.linalg.svd(J @ np.diag(1 / t_max), compute_uv=False)
    np.testing.assert_allclose(e.radii, 1 / s, rtol=1e-12)
    np.testing.assert_allclose(e.rotation.T @ e.rotation, np.eye(3), atol=1e-12)
    # Each axis end r_i u_i is on the boundary ||diag(1/t) J^T f|| = 1.
    for r, u in zip(e.radii, e.rotation.T):
        assert np.linalg.norm((J.T @ (r * u)) / t_max) == pytest.approx(1.0, rel=1e-12)


def test_velocity_ellipsoid_closed_forms():
    _, J, _ = random_arm(7)
    dq = np.linspace(1.0, 2.5, 7)
    e = stiffrt.velocity_ellipsoid(J, dq)
    s = np.linalg.svd(J @ np.diag(dq), compute_uv=False)
    np.testing.assert_allclose(e.radii, s, rtol=1e-12)
    # r_i u_i = J diag(dq) v_i for a unit v_i: the minimum-norm preimage has norm 1.
    JW = J @ np.diag(dq)
    for r, u in zip(e.radii, e.rotation.T):
        assert np.linalg.norm(np.linalg.pinv(JW) @ (r * u)) == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("call,message", [
    (lambda: stiffrt.force_polytope(np.ones((3, 2)), [1, 1], [-1, -1]), "n >= m"),
    (lambda: stiffrt.force_polytope(np.eye(2), [1, 1], [2, -1]), "expected min <= max"),
    (lambda: stiffrt.force_polytope(np.eye(2), [1, 1, 1], [-1, -1, -1]), "t_max: 3 entries"),
    (lambda: stiffrt.force_polytope(np.array([1.0, 2.0]), [1, 1], [-1, -1]), "J: expected a 2-D array"),
    (lambda: stiffrt.force_polytope([[1, 0], [0, np.nan]], [1, 1], [-1, -1]), "J: entry (1, 1) is nan"),
    (lambda: stiffrt.force_polytope([[1, 0, 0], [2, 0, 0]], [1, 1, 1], [-1, -1, -1]), "rank 1 < 2"),
    (lambda: stiffrt.force_polytope("abc", [1], [-1]), "J: expected an array of numbers"),
    (lambda: stiffrt.force_ellipsoid(np.eye(2), [1, 0]), "t_max: every limit must be > 0"),
    (lambda: stiffrt.velocity_ellipsoid(np.eye(2), [1, np.inf]), "dq_max: entry 1 is inf"),
    (lambda: stiffrt.velocity_polytope(np.zeros((2, 3)), [1, 1, 1], [-1, -1, -1]), "rank 0 < 2"),
])
def test_bad_inputs_raise_value_error(call, message):
    with pytest.raises(ValueError) as e:
        call()
    assert message in str(e.value)
