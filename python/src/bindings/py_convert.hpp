#pragma once
// Python values to C++ and back for the bindings of the module `stiffrt`:
// numpy arrays in (real numbers only, finite, each error naming the
// argument and what was expected) and the CLI's JSON reports out as dicts of
// numpy arrays. A bad argument throws std::invalid_argument (ValueError).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace stiffrt::python {

namespace py = pybind11;

// obj as an array of doubles; a bool, complex or non-numeric array throws.
py::array as_float_array(const py::handle& obj, const std::string& name);
// A 1-D array, or a single row/column of a 2-D one (pycapacity's limits are
// often given as column vectors) unless strictly_1d (a pose q).
Eigen::VectorXd to_vector(const py::handle& obj, const std::string& name, bool strictly_1d = false);
Eigen::MatrixXd to_matrix(const py::handle& obj, const std::string& name);
// None: an empty vector.
Eigen::VectorXd optional_vector(const py::handle& obj, const std::string& name);
double number_arg(const py::handle& obj, const std::string& name);
std::string number_text(double v);

// JSON to Python: a list of numbers becomes a 1-D array, a list of
// equal-length lists of numbers a 2-D array, an object a dict.
py::object to_python(const nlohmann::json& j);

// An Eigen matrix as a 2-D array (as_vector: a 1-D array of its entries).
template <typename Derived>
py::array_t<double> to_numpy(const Eigen::MatrixBase<Derived>& m, bool as_vector = false) {
  if (as_vector) {
    py::array_t<double> out(static_cast<py::ssize_t>(m.size()));
    for (Eigen::Index i = 0; i < m.size(); ++i) out.mutable_at(i) = m(i);
    return out;
  }
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.mutable_at(r, c) = m(r, c);
  return out;
}

}  // namespace stiffrt::python
