# pycapacity's Polytope methods and operators on stiffrt.Polytope, and
# force_polytope_sum / _intersection: closed forms on boxes (a box's hull,
# Minkowski sum, intersection and inscribed ball are known exactly), and
# pycapacity itself when its source is given (PYCAPACITY_SRC, as in
# test_force_polytope_arms.py).
import itertools

import numpy as np
import pytest

import stiffrt
from test_force_polytope_arms import jacobian, pycap, same_vertex_sets  # noqa: F401  (pycap: the fixture)


def box_vertices(h):
    return np.array(list(itertools.product(*[(-x, x) for x in h]))).T


def as_set(V, digits=9):
    return sorted(tuple(np.round(v, digits)) for v in np.asarray(V).T)


def test_halfplanes_of_a_box_and_back():
    p = stiffrt.Polytope(vertices=box_vertices([1.0, 2.0, 3.0]))
    p.find_halfplanes()
    rows = sorted((tuple(np.round(h, 12)), round(float(d), 12)) for h, d in zip(p.H, p.d[:, 0]))
    assert rows == sorted([((1.0, 0, 0), 1.0), ((-1.0, 0, 0), 1.0), ((0, 1.0, 0), 2.0), ((0, -1.0, 0), 2.0),
                           ((0, 0, 1.0), 3.0), ((0, 0, -1.0), 3.0)])
    q = stiffrt.Polytope(H=p.H, d=p.d)
    q.find_vertices()
    assert as_set(q.vertices) == as_set(box_vertices([1.0, 2.0, 3.0]))
    assert q.face_indices.shape == (12, 3)  # 6 squares, 2 triangles each


def test_hull_drops_interior_points():
    rng = np.random.default_rng(1)
    inner = rng.uniform(-0.5, 0.5, size=(3, 20))
    p = stiffrt.Polytope()
    p.find_from_point_cloud(np.hstack((box_vertices([1, 1, 1]), inner)))
    assert as_set(p.vertices) == as_set(box_vertices([1, 1, 1]))


def test_sum_and_intersection_of_boxes():
    a = stiffrt.Polytope(vertices=box_vertices([1.0, 2.0]))
    b = stiffrt.Polytope(vertices=box_vertices([3.0, 0.5]))
    s = a + b  # boxes add their half-widths
    assert as_set(s.vertices) == as_set(box_vertices([4.0, 2.5]))
    i = a & b  # and intersect to the smaller half-widths
    assert i.vertices is None
    i.find_vertices()
    assert as_set(i.vertices) == as_set(box_vertices([1.0, 0.5]))


def test_chebyshev_ball_of_a_box_is_its_smallest_half_width():
    p = stiffrt.Polytope(vertices=box_vertices([1.0, 2.0, 3.0]) + np.array([[5.0], [0.0], [0.0]]))
    ball = p.chebyshev_ball()
    assert ball.radii == pytest.approx([1.0, 1.0, 1.0], abs=1e-12)
    assert ball.center[0] == pytest.approx(5.0, abs=1e-12) and np.allclose(ball.rotation, np.eye(3))


def test_sum_and_intersection_of_two_arms_keep_their_definitions():
    J1, t1 = jacobian("kuka_lwr4", [0, 30, 0, -60, 0, 45, 0])
    J2, t2 = jacobian("franka_panda", [10, -40, 20, -90, 30, 60, -20])
    inter = stiffrt.force_polytope_intersection(J1, J2, t1, -t1, t2, -t2)
    # Intersection: every vertex within both arms' limits, and it is the force
    # polytope of the stacked Jacobian.
    for J, t in ((J1, t1), (J2, t2)):
        tau = J.T @ inter.vertices
        assert np.all(np.abs(tau) <= t[:, None] * (1 + 1e-9))
    ref = stiffrt.force_polytope(np.hstack((J1, J2)), np.concatenate((t1, t2)), -np.concatenate((t1, t2)))
    assert same_vertex_sets(inter.vertices, ref.vertices, 1e-12)
    # Sum: its support along u is the sum of the two supports.
    total = stiffrt.force_polytope_sum(J1, J2, t1, -t1, t2, -t2)
    p1, p2 = stiffrt.force_polytope(J1, t1, -t1), stiffrt.force_polytope(J2, t2, -t2)
    for u in np.random.default_rng(2).normal(size=(20, 3)):
        assert np.max(u @ total.vertices) == pytest.approx(np.max(u @ p1.vertices) + np.max(u @ p2.vertices), rel=1e-9)


def test_pycapacity_agrees_and_plots_ours(pycap):  # noqa: F811
    import pycapacity.objects as objects
    J1, t1 = jacobian("kuka_iiwa14", [0, 30, 0, -60, 0, 45, 0])
    J2, t2 = jacobian("kinova_gen3", [10, -40, 20, -90, 30, 60, -20])
    ours, theirs = stiffrt.force_polytope_sum(J1, J2, t1, -t1, t2, -t2), pycap.force_polytope_sum(J1, J2, t1, -t1, t2, -t2)
    assert same_vertex_sets(ours.vertices, theirs.vertices, 1e-6)
    ours = stiffrt.force_polytope_intersection(J1, J2, t1, -t1, t2, -t2)
    theirs = pycap.force_polytope_intersection(J1, J2, t1, -t1, t2, -t2)
    assert same_vertex_sets(ours.vertices, theirs.vertices, 1e-6)
    p = stiffrt.force_polytope(J1, t1, -t1)
    q = objects.Polytope(vertices=p.vertices.copy())
    assert p.chebyshev_ball().radii[0] == pytest.approx(q.chebyshev_ball().radii[0], rel=1e-6)
    converted = p.to_pycapacity()
    assert isinstance(converted, objects.Polytope) and converted.faces is not None
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pycapacity.visual as visual
    ax = plt.figure().add_subplot(projection="3d")
    visual.plot_polytope(converted, plot=ax)
    assert ax.collections  # something was drawn
