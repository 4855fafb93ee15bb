// pycapacity-compatible capacity functions in the module `stiffrt`
// (pycapacity.robot's names, argument names and defaults): force and
// velocity polytopes and ellipsoids, and the two-arm force polytopes.
// `options` is accepted and ignored (faces are always computed).
#include <string>

#include "bindings/bindings.hpp"
#include "bindings/polytope_class.hpp"
#include "bindings/py_convert.hpp"
#include "capacity.hpp"

namespace stiffrt::python {
namespace {

using namespace pybind11::literals;

// x1 then x2: the joint vector of both arms.
Eigen::VectorXd stacked(const py::handle& a, const py::handle& b, const std::string& name) {
  const Eigen::VectorXd x = to_vector(a, name + "1"), y = to_vector(b, name + "2");
  Eigen::VectorXd z(x.size() + y.size());
  z << x, y;
  return z;
}

Polytope py_force_polytope(const py::handle& J, const py::handle& t_max, const py::handle& t_min,
                           const py::handle& t_bias, const py::handle& /*options*/) {
  const Eigen::MatrixXd Jm = to_matrix(J, "J");
  const CapacityPolytope cp =
      force_polytope(Jm, to_vector(t_max, "t_max"), to_vector(t_min, "t_min"), optional_vector(t_bias, "t_bias"));
  Polytope p = wrap(cp);
  p.torque_vertices = to_numpy(Eigen::MatrixXd(Jm.transpose() * cp.vertices));  // Jᵀ f, as pycapacity's
  return p;
}

// One f through both arms: J = [J1 J2] over the stacked torques.
Polytope py_force_polytope_intersection(const py::handle& J1, const py::handle& J2, const py::handle& t1_max,
                                        const py::handle& t1_min, const py::handle& t2_max, const py::handle& t2_min,
                                        const py::handle& t1_bias, const py::handle& t2_bias,
                                        const py::handle& /*options*/) {
  const Eigen::MatrixXd A = to_matrix(J1, "Jacobian1"), B = to_matrix(J2, "Jacobian2");
  if (A.rows() != B.rows()) throw std::invalid_argument("Jacobian1, Jacobian2: task dimensions differ");
  Eigen::MatrixXd J(A.rows(), A.cols() + B.cols());
  J << A, B;
  Eigen::VectorXd bias;
  if (!t1_bias.is_none()) bias = stacked(t1_bias, t2_bias, "t_bias");
  const CapacityPolytope cp = force_polytope(J, stacked(t1_max, t2_max, "t_max"), stacked(t1_min, t2_min, "t_min"), bias);
  Polytope p = wrap(cp);
  p.torque_vertices = to_numpy(Eigen::MatrixXd(J.transpose() * cp.vertices));
  return p;
}

Polytope py_force_polytope_sum(const py::handle& J1, const py::handle& J2, const py::handle& t1_max,
                               const py::handle& t1_min, const py::handle& t2_max, const py::handle& t2_min,
                               const py::handle& t1_bias, const py::handle& t2_bias, const py::handle& /*options*/) {
  Polytope a = wrap(force_polytope(to_matrix(J1, "Jacobian1"), to_vector(t1_max, "t1_max"), to_vector(t1_min, "t1_min"),
                                   optional_vector(t1_bias, "t1_bias")));
  Polytope b = wrap(force_polytope(to_matrix(J2, "Jacobian2"), to_vector(t2_max, "t2_max"), to_vector(t2_min, "t2_min"),
                                   optional_vector(t2_bias, "t2_bias")));
  return minkowski_sum(a, b);
}

Polytope py_velocity_polytope(const py::handle& J, const py::handle& dq_max, const py::handle& dq_min,
                              const py::handle& /*options*/) {
  return wrap(velocity_polytope(to_matrix(J, "J"), to_vector(dq_max, "dq_max"), to_vector(dq_min, "dq_min")));
}

Ellipsoid py_force_ellipsoid(const py::handle& J, const py::handle& t_max) {
  return wrap(force_ellipsoid(to_matrix(J, "J"), to_vector(t_max, "t_max")));
}

Ellipsoid py_velocity_ellipsoid(const py::handle& J, const py::handle& dq_max) {
  return wrap(velocity_ellipsoid(to_matrix(J, "J"), to_vector(dq_max, "dq_max")));
}

}  // namespace

void bind_capacity_functions(py::module_& m) {
  m.def("force_polytope", &py_force_polytope, "Jacobian"_a, "t_max"_a, "t_min"_a, "t_bias"_a = py::none(),
        "options"_a = py::none(),
        "{f : t_min <= J^T f + t_bias <= t_max}, as pycapacity.robot.force_polytope (faces always computed)");
  m.def("force_polytope_intersection", &py_force_polytope_intersection, "Jacobian1"_a, "Jacobian2"_a, "t1_max"_a,
        "t1_min"_a, "t2_max"_a, "t2_min"_a, "t1_bias"_a = py::none(), "t2_bias"_a = py::none(), "options"_a = py::none(),
        "forces both arms can apply together (one f through both), as pycapacity.robot.force_polytope_intersection");
  m.def("force_polytope_sum", &py_force_polytope_sum, "Jacobian1"_a, "Jacobian2"_a, "t1_max"_a, "t1_min"_a, "t2_max"_a,
        "t2_min"_a, "t1_bias"_a = py::none(), "t2_bias"_a = py::none(), "options"_a = py::none(),
        "Minkowski sum of the two arms' force polytopes, as pycapacity.robot.force_polytope_sum");
  m.def("velocity_polytope", &py_velocity_polytope, "Jacobian"_a, "dq_max"_a, "dq_min"_a, "options"_a = py::none(),
        "{J dq : dq_min <= dq <= dq_max}, as pycapacity.robot.velocity_polytope");
  m.def("force_ellipsoid", &py_force_ellipsoid, "J"_a, "t_max"_a,
        "as pycapacity.robot.force_ellipsoid: radii = 1/singular values of J diag(1/t_max)");
  m.def("velocity_ellipsoid", &py_velocity_ellipsoid, "J"_a, "dq_max"_a,
        "as pycapacity.robot.velocity_ellipsoid: radii = singular values of J diag(dq_max)");
}

}  // namespace stiffrt::python
