// Python values to C++ and back (py_convert.hpp).
#include "bindings/py_convert.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace stiffrt::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

void check_finite(const Eigen::MatrixXd& A, const std::string& name) {
  for (Eigen::Index r = 0; r < A.rows(); ++r) {
    for (Eigen::Index c = 0; c < A.cols(); ++c) {
      if (!std::isfinite(A(r, c))) {
        std::ostringstream os;
        os << name << ": entry " << (A.cols() == 1 ? std::to_string(r) : "(" + std::to_string(r) + ", " +
                                                                             std::to_string(c) + ")")
           << " is " << A(r, c) << " (expected a finite number)";
        throw std::invalid_argument(os.str());
      }
    }
  }
}

// A list of numbers becomes a 1-D array, a list of equal-length lists of
// numbers a 2-D array; anything else a list.
py::object array_to_python(const nlohmann::json& j) {
  const auto numeric = [](const nlohmann::json& a) {
    return a.is_array() && !a.empty() &&
           std::all_of(a.begin(), a.end(), [](const nlohmann::json& x) { return x.is_number_float(); });
  };
  if (numeric(j)) {
    py::array_t<double> out(static_cast<py::ssize_t>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) out.mutable_at(i) = j[i].get<double>();
    return out;
  }
  if (!j.empty() && std::all_of(j.begin(), j.end(), numeric) &&
      std::all_of(j.begin(), j.end(), [&](const nlohmann::json& r) { return r.size() == j[0].size(); })) {
    py::array_t<double> out({static_cast<py::ssize_t>(j.size()), static_cast<py::ssize_t>(j[0].size())});
    for (std::size_t r = 0; r < j.size(); ++r)
      for (std::size_t c = 0; c < j[r].size(); ++c) out.mutable_at(r, c) = j[r][c].get<double>();
    return out;
  }
  py::list out;
  for (const auto& x : j) out.append(to_python(x));
  return out;
}

}  // namespace

// Real numbers only: numpy would turn True into 1.0 and 1+2j into 1.0 (with
// a warning at most), so a bool or complex q or Kc silently became another
// input. Integer arrays are fine (exactly representable angles are).
py::array as_float_array(const py::handle& obj, const std::string& name) {
  py::array a;
  try {
    if (py::isinstance<py::array_t<double>>(obj)) return py::reinterpret_borrow<py::array>(obj);
    // Looked up once; kept for the life of the interpreter.
    static const py::handle asarray = py::object(py::module_::import("numpy").attr("asarray")).release();
    a = asarray(obj);
  } catch (const py::error_already_set&) {
    throw std::invalid_argument(name + ": expected an array of numbers, got " +
                                std::string(py::str(py::type::of(obj).attr("__name__"))));
  }
  const char kind = a.dtype().kind();
  if (kind == 'b' || kind == 'c') {
    throw std::invalid_argument(name + ": expected real numbers, got an array of " +
                                (kind == 'b' ? "booleans" : "complex numbers") + " (dtype " +
                                std::string(py::str(a.dtype())) + ")");
  }
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw std::invalid_argument(name + ": expected an array of numbers, got " +
                                std::string(py::str(py::type::of(obj).attr("__name__"))) + " (dtype " +
                                std::string(py::str(a.dtype())) + ")");
  }
  return py::array_t<double, py::array::forcecast>::ensure(a);
}

// A 1-D array, or a single row/column of a 2-D one (pycapacity's limits are
// often given as column vectors) unless strictly_1d (a pose q).
Eigen::VectorXd to_vector(const py::handle& obj, const std::string& name, bool strictly_1d) {
  const py::array a = as_float_array(obj, name);
  const bool column_or_row = !strictly_1d && a.ndim() == 2 && (a.shape(0) == 1 || a.shape(1) == 1);
  if (a.ndim() != 1 && !column_or_row) {
    throw std::invalid_argument(name + ": expected a 1-D array (a vector), got shape " + shape_text(a));
  }
  const auto flat = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a.attr("ravel")());
  Eigen::VectorXd v(flat.size());
  for (py::ssize_t i = 0; i < flat.size(); ++i) v[i] = flat.at(i);
  check_finite(v, name);
  return v;
}

Eigen::MatrixXd to_matrix(const py::handle& obj, const std::string& name) {
  const py::array a = as_float_array(obj, name);
  if (a.ndim() != 2) throw std::invalid_argument(name + ": expected a 2-D array (a matrix), got shape " + shape_text(a));
  const auto c = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  Eigen::MatrixXd M(a.shape(0), a.shape(1));
  for (py::ssize_t r = 0; r < M.rows(); ++r)
    for (py::ssize_t k = 0; k < M.cols(); ++k) M(r, k) = c.at(r, k);
  check_finite(M, name);
  return M;
}

Eigen::VectorXd optional_vector(const py::handle& obj, const std::string& name) {
  return obj.is_none() ? Eigen::VectorXd() : to_vector(obj, name);
}

double number_arg(const py::handle& obj, const std::string& name) {
  try {
    return py::cast<double>(obj);
  } catch (const py::cast_error&) {
    throw std::invalid_argument(name + ": expected a number, got " +
                                std::string(py::str(py::type::of(obj).attr("__name__"))));
  }
}

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array:
      return array_to_python(j);
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    default:
      return py::none();
  }
}

}  // namespace stiffrt::python
