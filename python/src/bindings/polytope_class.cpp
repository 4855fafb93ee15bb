// pycapacity's Polytope and Ellipsoid objects (polytope_class.hpp).
#include "bindings/polytope_class.hpp"

#include <string>

namespace stiffrt::python {

using namespace pybind11::literals;

Polytope wrap(const CapacityPolytope& p) {
  Polytope out;
  out.vertices = to_numpy(p.vertices);
  out.H = to_numpy(p.H);
  out.d = to_numpy(Eigen::MatrixXd(p.d));  // f x 1, as pycapacity reshapes it
  const int m = static_cast<int>(p.vertices.rows());
  if (m == 2 || m == 3) {
    py::array_t<long> idx({static_cast<py::ssize_t>(p.face_indices.rows()), static_cast<py::ssize_t>(p.face_indices.cols())});
    for (Eigen::Index r = 0; r < p.face_indices.rows(); ++r)
      for (Eigen::Index c = 0; c < p.face_indices.cols(); ++c) idx.mutable_at(r, c) = p.face_indices(r, c);
    out.face_indices = idx;
  }
  if (m == 3) {
    py::list faces;  // one m x 3 array of vertex columns a triangle
    for (Eigen::Index t = 0; t < p.face_indices.rows(); ++t) {
      Eigen::MatrixXd tri(3, 3);
      for (int k = 0; k < 3; ++k) tri.col(k) = p.vertices.col(p.face_indices(t, k));
      faces.append(to_numpy(tri));
    }
    out.faces = faces;
  } else if (m == 2) {  // the polygon's vertices in order (2 x k)
    Eigen::MatrixXd ordered(2, static_cast<Eigen::Index>(p.polygon_order.size()));
    for (std::size_t i = 0; i < p.polygon_order.size(); ++i) ordered.col(i) = p.vertices.col(p.polygon_order[i]);
    out.faces = to_numpy(ordered);
  }
  return out;
}

Ellipsoid wrap(const CapacityEllipsoid& e) {
  Ellipsoid out;
  out.radii = to_numpy(e.radii, true);
  out.rotation = to_numpy(e.rotation);
  return out;
}

namespace {

// Copies the representations of a computed polytope into p (keeps what it had
// that the computation does not give, as pycapacity does).
void take(Polytope& p, const Polytope& q, bool vertices, bool halfplanes, bool faces) {
  if (vertices) p.vertices = q.vertices;
  if (halfplanes) {
    p.H = q.H;
    p.d = q.d;
  }
  if (faces) {
    p.face_indices = q.face_indices;
    p.faces = q.faces;
  }
}

void find_vertices(Polytope& p) {
  if (p.H.is_none() || p.d.is_none()) throw std::invalid_argument("find_vertices: the polytope has no H and d");
  const Eigen::MatrixXd d = to_matrix(p.d, "d");
  take(p, wrap(polytope_from_halfspaces(to_matrix(p.H, "H"), Eigen::Map<const Eigen::VectorXd>(d.data(), d.size()))),
       true, false, true);
}

void find_halfplanes(Polytope& p) {
  if (p.vertices.is_none()) throw std::invalid_argument("find_halfplanes: the polytope has no vertices");
  take(p, wrap(polytope_from_points(to_matrix(p.vertices, "vertices"))), false, true, false);
}

void find_faces(Polytope& p) {
  if (p.vertices.is_none()) find_vertices(p);
  const Polytope q = wrap(polytope_from_points(to_matrix(p.vertices, "vertices")));
  // Faces index the polytope's own vertex columns: keep the hull's vertices
  // (the same set, perhaps in another order, without interior points).
  take(p, q, true, false, true);
}

Polytope intersection(Polytope& a, Polytope& b) {
  if (a.H.is_none() || a.d.is_none()) find_halfplanes(a);
  if (b.H.is_none() || b.d.is_none()) find_halfplanes(b);
  const Eigen::MatrixXd Ha = to_matrix(a.H, "H"), Hb = to_matrix(b.H, "H");
  const Eigen::MatrixXd da = to_matrix(a.d, "d"), db = to_matrix(b.d, "d");
  if (Ha.cols() != Hb.cols()) throw std::invalid_argument("&: polytopes of dimensions " + std::to_string(Ha.cols()) + " and " + std::to_string(Hb.cols()));
  Eigen::MatrixXd H(Ha.rows() + Hb.rows(), Ha.cols());
  H << Ha, Hb;
  Eigen::MatrixXd d(da.size() + db.size(), 1);
  d << Eigen::Map<const Eigen::VectorXd>(da.data(), da.size()), Eigen::Map<const Eigen::VectorXd>(db.data(), db.size());
  Polytope out;  // as pycapacity: H and d only (find_vertices gives the rest)
  out.H = to_numpy(H);
  out.d = to_numpy(d);
  return out;
}

Ellipsoid chebyshev_ball_of(Polytope& p) {
  if (p.H.is_none() || p.d.is_none()) find_halfplanes(p);
  const Eigen::MatrixXd H = to_matrix(p.H, "H"), d = to_matrix(p.d, "d");
  const ChebyshevBall ball = chebyshev_ball(H, Eigen::Map<const Eigen::VectorXd>(d.data(), d.size()));
  Ellipsoid e;
  e.radii = to_numpy(Eigen::VectorXd(Eigen::VectorXd::Constant(H.cols(), ball.radius)), true);
  e.rotation = to_numpy(Eigen::MatrixXd(Eigen::MatrixXd::Identity(H.cols(), H.cols())));
  e.center = to_numpy(ball.center, true);
  return e;
}

}  // namespace

Polytope minkowski_sum(Polytope& a, Polytope& b) {
  if (a.vertices.is_none()) find_vertices(a);
  if (b.vertices.is_none()) find_vertices(b);
  const Eigen::MatrixXd va = to_matrix(a.vertices, "vertices"), vb = to_matrix(b.vertices, "vertices");
  if (va.rows() != vb.rows()) throw std::invalid_argument("+: polytopes of dimensions " + std::to_string(va.rows()) + " and " + std::to_string(vb.rows()));
  Eigen::MatrixXd sums(va.rows(), va.cols() * vb.cols());
  for (Eigen::Index i = 0; i < va.cols(); ++i)
    for (Eigen::Index j = 0; j < vb.cols(); ++j) sums.col(i * vb.cols() + j) = va.col(i) + vb.col(j);
  return wrap(polytope_from_points(sums));
}

namespace {

Polytope make_polytope(py::object vertices, py::object faces, py::object face_indices, py::object H, py::object d) {
  Polytope p;
  p.vertices = vertices;
  p.faces = faces;
  p.face_indices = face_indices;
  if (!H.is_none() && !d.is_none()) {
    p.H = H;
    p.d = py::module_::import("numpy").attr("asarray")(d).attr("reshape")(-1, 1);
  }
  return p;
}

void find_from_point_cloud(Polytope& p, const py::handle& points) {
  take(p, wrap(polytope_from_points(to_matrix(points, "points"))), true, true, true);
}

py::object to_pycapacity(const Polytope& p) {
  // pycapacity.visual.plot_polytope draws only its own class.
  py::object cls = py::module_::import("pycapacity.objects").attr("Polytope");
  py::object q = cls("vertices"_a = p.vertices, "faces"_a = p.faces, "face_indices"_a = p.face_indices, "H"_a = p.H,
                     "d"_a = p.d);
  if (!p.torque_vertices.is_none()) q.attr("torque_vertices") = p.torque_vertices;
  return q;
}

}  // namespace

void bind_polytope_classes(py::module_& m) {
  py::class_<Polytope>(m, "Polytope", py::dynamic_attr(), "pycapacity-style polytope")
      .def(py::init(&make_polytope), "vertices"_a = py::none(), "faces"_a = py::none(), "face_indices"_a = py::none(),
           "H"_a = py::none(), "d"_a = py::none())
      .def("find_vertices", &find_vertices, "vertices (and faces) from H x <= d")
      .def("find_halfplanes", &find_halfplanes, "H, d from the vertices (their convex hull)")
      .def("find_faces", &find_faces, "triangulated faces (3-D) / ordered polygon (2-D) from the vertices")
      .def("find_from_point_cloud", &find_from_point_cloud, "points"_a,
           "the convex hull of the points (columns): vertices, H, d, faces")
      .def("chebyshev_ball", &chebyshev_ball_of, "the largest inscribed ball, as an Ellipsoid with its center")
      .def("__add__", &minkowski_sum, "Minkowski sum")
      .def("__and__", &intersection, "intersection (H and d stacked)")
      .def("to_pycapacity", &to_pycapacity,
           "the same polytope as a pycapacity.objects.Polytope (for pycapacity.visual.plot_polytope)")
      .def_readwrite("vertices", &Polytope::vertices)
      .def_readwrite("H", &Polytope::H)
      .def_readwrite("d", &Polytope::d)
      .def_readwrite("faces", &Polytope::faces)
      .def_readwrite("face_indices", &Polytope::face_indices)
      .def_readwrite("torque_vertices", &Polytope::torque_vertices);
  py::class_<Ellipsoid>(m, "Ellipsoid", py::dynamic_attr(), "pycapacity-style ellipsoid")
      .def_readwrite("radii", &Ellipsoid::radii)
      .def_readwrite("rotation", &Ellipsoid::rotation)
      .def_readwrite("center", &Ellipsoid::center);
}

}  // namespace stiffrt::python
