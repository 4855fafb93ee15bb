// The Python module `stiffrt`: the offline analysis of stiffrt-analyze
// (model terms, SFR/SFP/SFE regions, nullspace optimisation) through the same
// functions the CLI calls (core/apps/analysis_report.hpp), and
// pycapacity-compatible force/velocity polytopes and ellipsoids (capacity.hpp).
// Every bad argument raises ValueError (FileNotFoundError for a missing
// file) with the CLI's message; nothing here aborts the interpreter.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/error.hpp"
#include "analysis/analysis_report.hpp"
#include "analysis/analysis_setup.hpp"
#include "capacity.hpp"
#include "cli.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace stiffrt::python {
namespace {

namespace cli = core::cli;

// A missing or unreadable file: FileNotFoundError in Python.
class FileNotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Model {
  core::RobotModel robot;
  std::string source;  // the path given to load_model
  py::object analysis = py::none();  // the analysis config's extras (dict) or None
  // What the CLI's --config reads from the same file (Kc, direction,
  // resolution: defaults of region/optimize through the same functions).
  cli::AnalysisConfig config;
};

// ---- numpy in -------------------------------------------------------------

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

// A 1-D array, or a single row/column of a 2-D one (pycapacity's limits are
// often given as column vectors) unless strictly_1d (a pose q).
Eigen::VectorXd to_vector(const py::handle& obj, const std::string& name, bool strictly_1d = false) {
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

core::JointVector joint_vector(const Model& model, const py::handle& q, const std::string& name) {
  const Eigen::VectorXd v = to_vector(q, name, true);
  if (v.size() != model.robot.dof()) {
    throw cli::UsageError(name + ": got " + std::to_string(v.size()) + " angles, the model has " +
                          std::to_string(model.robot.dof()) + " joints");
  }
  return v;
}

// Kc as an m x m matrix, or m values (the diagonal) as --kc takes them.
core::TaskMatrix stiffness(const Model& model, const py::handle& obj) {
  const int m = model.robot.task_dim();
  const py::array a = as_float_array(obj, "Kc");
  Eigen::MatrixXd K;
  if (a.ndim() == 1) {
    const Eigen::VectorXd v = to_vector(a, "Kc");
    if (v.size() != m) {
      throw cli::UsageError("Kc: got " + std::to_string(v.size()) + " values, the task space (m = " +
                            std::to_string(m) + ") needs an " + std::to_string(m) + " x " + std::to_string(m) +
                            " matrix or " + std::to_string(m) + " values (diagonal)");
    }
    K = v.asDiagonal();
  } else {
    K = to_matrix(a, "Kc");
  }
  if (K.rows() != m || K.cols() != m) {
    throw cli::UsageError("Kc: Kc is " + std::to_string(K.rows()) + "x" + std::to_string(K.cols()) +
                          ", the task space needs " + std::to_string(m) + "x" + std::to_string(m));
  }
  const core::TaskMatrix Kc = K;
  cli::check_stiffness_input(Kc, m, "Kc");
  return Kc;
}

// None: the analysis config's resolution, else Moore-Penrose (as the CLI).
core::RedundancyResolution resolution_arg(const Model& model, const std::optional<std::string>& text) {
  return cli::resolution_or_config(text, model.config, "resolution");
}

// None: the analysis config's stiffness_N_per_m, else an error (as --kc).
core::TaskMatrix stiffness_or_config(const Model& model, const py::handle& Kc_obj) {
  if (Kc_obj.is_none()) return cli::stiffness_or_config(std::nullopt, model.config, "Kc");
  return stiffness(model, Kc_obj);
}

// None: the analysis config's direction (or nullopt).
std::optional<core::TaskVector> direction_or_config(const Model& model, const py::handle& dir_obj) {
  std::optional<std::vector<double>> given;
  if (!dir_obj.is_none()) {
    const Eigen::VectorXd d = to_vector(dir_obj, "direction");
    given = std::vector<double>(d.data(), d.data() + d.size());
  }
  return cli::direction_or_config(given, model.config, "direction");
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

// ---- JSON out ---------------------------------------------------------------

py::object to_python(const nlohmann::json& j);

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

// ---- the analysis -------------------------------------------------------------

std::shared_ptr<Model> load_model(const std::string& path, const std::optional<std::string>& base,
                                  const std::optional<std::string>& tip) {
  // The CLI's words (analysis_setup.cpp): the shared check names the real
  // problem (file not found, a directory, a FIFO ...).
  if (const std::string problem = common::regular_file_problem(path); !problem.empty()) {
    const std::string message = path + ": cannot open the config file: " + problem + "; expected a readable regular file";
    if (problem == "file not found") throw FileNotFound(message);
    throw std::invalid_argument(message);
  }
  auto model = std::make_shared<Model>();
  model->source = path;
  // base/tip choose the chain of a URDF-based model (a .urdf, or a model YAML
  // naming one), as --base/--tip do for stiffrt-analyze.
  core::ChainChoice choice;
  if (base) choice.base_link = *base;
  if (tip) choice.tip_link = *tip;
  choice.base_origin = "base";
  choice.tip_origin = "tip";
  cli::AnalysisConfig cfg = cli::load_analysis_config(path, choice);
  model->robot = cfg.model;
  model->config = cfg;
  if (cfg.robot_path != path) {  // an analysis config: keep what it chose
    py::dict extra;
    extra["robot"] = cfg.robot_path;
    extra["stiffness_N_per_m"] = cfg.Kc ? py::object(to_numpy(*cfg.Kc)) : py::none();
    extra["direction"] = cfg.direction ? py::object(to_numpy(Eigen::Map<const Eigen::VectorXd>(
                                                                  cfg.direction->data(), cfg.direction->size()),
                                                              true))
                                       : py::none();
    extra["resolution"] = cfg.resolution ? py::object(py::str(core::to_string(*cfg.resolution))) : py::none();
    py::dict poses;
    for (const auto& [name, q] : cfg.configurations_deg) poses[py::str(name)] = py::array_t<double>(q.size(), q.data());
    extra["configurations_deg"] = poses;
    model->analysis = extra;
  }
  return model;
}

py::dict model_terms(const Model& model, const py::handle& q_obj) {
  const core::JointVector q = joint_vector(model, q_obj, "q");
  const cli::ModelTerms t = cli::compute_model_terms(model.robot, q);
  return to_python(cli::model_json(model.robot, q, t, model.source));
}

// No direction given: the SFE's minor axis, the direction the linearised
// analysis finds weakest (eq. 8 is smallest there); sign: largest entry > 0.
core::TaskVector weakest_direction(const Model& model, const core::JointVector& q, const core::TaskMatrix& Kc) {
  const cli::ModelTerms t = cli::compute_model_terms(model.robot, q);
  const int m = model.robot.task_dim();
  core::SfeWorkspace ws(model.robot.dof(), m);
  core::SfeAxes axes;
  core::sfe_axes(t.J, Kc, core::torque_scaling(model.robot.torque_limits()), ws, axes);
  core::TaskVector d = axes.axes.col(m - 1);
  Eigen::Index big = 0;
  d.cwiseAbs().maxCoeff(&big);
  return d[big] < 0 ? core::TaskVector(-d) : d;
}

py::dict region(const Model& model, const py::handle& q_obj, const py::handle& Kc_obj, const py::handle& dir_obj,
                const py::handle& directions_obj, const py::handle& step_obj,
                const std::optional<std::string>& resolution) {
  cli::RegionRequest req;
  req.q0 = joint_vector(model, q_obj, "q");
  req.Kc = stiffness_or_config(model, Kc_obj);
  const std::optional<core::TaskVector> dir = direction_or_config(model, dir_obj);
  req.direction = dir ? *dir : weakest_direction(model, req.q0, req.Kc);
  req.resolution = resolution_arg(model, resolution);
  const double directions = number_arg(directions_obj, "directions");
  cli::check_direction_count(directions, "directions", number_text(directions));
  req.directions = static_cast<int>(directions);
  if (!step_obj.is_none()) {  // None: the default (bracketed) march
    req.step_m = number_arg(step_obj, "step_m");
    cli::check_step(req.step_m, "step_m", number_text(req.step_m));
    cli::check_march_work(req.step_m, req.directions, "step_m");
  }
  cli::check_not_singular(model.robot, req.q0);

  cli::RegionReport rep;
  {
    py::gil_scoped_release free_python;  // pure C++ from here on: other Python threads may run
    rep = cli::compute_region(model.robot, req);
  }
  py::dict out = to_python(cli::region_json(model.robot, req, rep, model.source, ""));

  // Beyond the CLI: the region boundaries, to plot. SFR: boundary points
  // x0 + extent·direction (rows); SFP: vertices and (3-D) faces.
  const int dim = rep.planar ? 2 : 3;
  Eigen::MatrixXd sfr_points(static_cast<Eigen::Index>(rep.region.rays.size()), dim);
  for (std::size_t i = 0; i < rep.region.rays.size(); ++i) {
    const auto& ray = rep.region.rays[i];
    for (int k = 0; k < dim; ++k) sfr_points(i, k) = rep.x0_m[k] + ray.extent_m * ray.direction[rep.region.axes[k]];
  }
  Eigen::MatrixXd sfp_vertices(static_cast<Eigen::Index>(rep.sfp.vertices.size()), dim);
  for (std::size_t i = 0; i < rep.sfp.vertices.size(); ++i)
    for (int k = 0; k < dim; ++k) sfp_vertices(i, k) = rep.x0_m[k] + rep.sfp.vertices[i][k];
  py::list faces;
  for (const auto& f : rep.sfp.faces) faces.append(py::cast(f));
  py::dict boundary;
  boundary["sfr_points_m"] = to_numpy(sfr_points);
  boundary["sfp_vertices_m"] = to_numpy(sfp_vertices);
  boundary["sfp_faces"] = faces;
  out["boundary"] = boundary;
  return out;
}

py::dict optimize(const Model& model, const py::handle& q_obj, const py::handle& Kc_obj, const py::handle& dir_obj,
                  const py::handle& iterations_obj, const std::optional<std::string>& resolution) {
  cli::check_redundant(model.robot);
  cli::OptimizeRequest req;
  req.q0 = joint_vector(model, q_obj, "q0");
  req.Kc = stiffness_or_config(model, Kc_obj);
  const std::optional<core::TaskVector> dir = direction_or_config(model, dir_obj);
  if (!dir) throw cli::UsageError("direction: required (the config " + model.config.source + " gives no default direction)");
  req.direction = *dir;
  req.resolution = resolution_arg(model, resolution);
  const double iterations = number_arg(iterations_obj, "iterations");
  cli::check_iterations(iterations, "iterations", number_text(iterations));
  req.max_iterations = static_cast<int>(iterations);
  cli::check_not_singular(model.robot, req.q0);
  cli::OptimizeReport rep;
  {
    py::gil_scoped_release free_python;
    rep = cli::compute_optimize(model.robot, req);
  }
  return to_python(cli::optimize_json(model.robot, req, rep, model.source, ""));
}

// ---- pycapacity-compatible objects ----------------------------------------------

struct Polytope {
  py::object vertices = py::none(), H = py::none(), d = py::none(), faces = py::none(),
             face_indices = py::none(), torque_vertices = py::none();
};

struct Ellipsoid {
  py::object radii = py::none(), rotation = py::none(), center = py::none();
};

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

Eigen::VectorXd optional_vector(const py::handle& obj, const std::string& name) {
  return obj.is_none() ? Eigen::VectorXd() : to_vector(obj, name);
}

Ellipsoid wrap(const CapacityEllipsoid& e) {
  Ellipsoid out;
  out.radii = to_numpy(e.radii, true);
  out.rotation = to_numpy(e.rotation);
  return out;
}

// ---- pycapacity's Polytope methods and operators ---------------------------------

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
}  // namespace stiffrt::python

PYBIND11_MODULE(stiffrt, m) {
  using namespace stiffrt::python;
  namespace core = stiffrt::core;
  m.doc() = "stiffrt: stiffness feasibility analysis (SFR, SFP, SFE) and pycapacity-compatible capacity polytopes";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FileNotFound& e) {
      PyErr_SetString(PyExc_FileNotFoundError, e.what());
    } catch (const core::cli::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const core::ModelError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const stiffrt::Error& e) {  // every start-up error: config, model, file
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::domain_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Model, std::shared_ptr<Model>>(m, "Model", "A robot model loaded by load_model()")
      .def_property_readonly("dof", [](const Model& s) { return s.robot.dof(); })
      .def_property_readonly("task", [](const Model& s) { return core::cli::task_name(s.robot.task); })
      .def_property_readonly("task_dim", [](const Model& s) { return s.robot.task_dim(); })
      .def_property_readonly("torque_limits_Nm",
                             [](const Model& s) { return to_numpy(Eigen::VectorXd(s.robot.torque_limits()), true); })
      .def_property_readonly("name", [](const Model& s) { return s.robot.name; })
      .def_property_readonly("source", [](const Model& s) { return s.source; })
      .def_property_readonly("joint_names",
                             [](const Model& s) {
                               std::vector<std::string> out;
                               for (const auto& j : s.robot.joints) out.push_back(j.name);
                               return out;
                             })
      .def_property_readonly("analysis", [](const Model& s) { return s.analysis; },
                             "For an analysis config: dict(robot, stiffness_N_per_m, direction, resolution, "
                             "configurations_deg); else None")
      .def("__repr__", [](const Model& s) {
        return "<stiffrt.Model '" + s.robot.name + "': " + std::to_string(s.robot.dof()) + " joints, task " +
               core::cli::task_name(s.robot.task) + ">";
      });

  m.def("load_model", &load_model, "path"_a, "base"_a = py::none(), "tip"_a = py::none(),
        "Load a URDF, a model YAML or an analysis config (robot: ...). base/tip choose the chain of a URDF.");
  m.def("model_terms", &model_terms, "model"_a, "q"_a,
        "The model at q (rad): the keys and values of `stiffrt-analyze model --json`.");
  m.def("region", &region, "model"_a, "q"_a, "Kc"_a = py::none(), "direction"_a = py::none(), "directions"_a = 720,
        "step_m"_a = py::none(), "resolution"_a = py::none(),
        "SFR, SFP and SFE at q: the keys and values of `stiffrt-analyze region --json`, plus 'boundary'. "
        "Kc, direction, resolution None: the analysis config's, as the CLI's --config. step_m None: the bracketed march (the CLI's default).");
  m.def("optimize", &optimize, "model"_a, "q0"_a, "Kc"_a = py::none(), "direction"_a = py::none(),
        "iterations"_a = 200, "resolution"_a = py::none(),
        "Nullspace climb of sigma (eq. 9-11): the keys and values of `stiffrt-analyze optimize --json`.");

  py::class_<Polytope>(m, "Polytope", py::dynamic_attr(), "pycapacity-style polytope")
      .def(py::init([](py::object vertices, py::object faces, py::object face_indices, py::object H, py::object d) {
             Polytope p;
             p.vertices = vertices;
             p.faces = faces;
             p.face_indices = face_indices;
             if (!H.is_none() && !d.is_none()) {
               p.H = H;
               p.d = py::module_::import("numpy").attr("asarray")(d).attr("reshape")(-1, 1);
             }
             return p;
           }),
           "vertices"_a = py::none(), "faces"_a = py::none(), "face_indices"_a = py::none(), "H"_a = py::none(),
           "d"_a = py::none())
      .def("find_vertices", &find_vertices, "vertices (and faces) from H x <= d")
      .def("find_halfplanes", &find_halfplanes, "H, d from the vertices (their convex hull)")
      .def("find_faces", &find_faces, "triangulated faces (3-D) / ordered polygon (2-D) from the vertices")
      .def("find_from_point_cloud",
           [](Polytope& p, const py::handle& points) {
             take(p, wrap(polytope_from_points(to_matrix(points, "points"))), true, true, true);
           },
           "points"_a, "the convex hull of the points (columns): vertices, H, d, faces")
      .def("chebyshev_ball", &chebyshev_ball_of, "the largest inscribed ball, as an Ellipsoid with its center")
      .def("__add__", &minkowski_sum, "Minkowski sum")
      .def("__and__", &intersection, "intersection (H and d stacked)")
      .def(
          "to_pycapacity",
          [](const Polytope& p) {
            // pycapacity.visual.plot_polytope draws only its own class.
            py::object cls = py::module_::import("pycapacity.objects").attr("Polytope");
            py::object q = cls("vertices"_a = p.vertices, "faces"_a = p.faces, "face_indices"_a = p.face_indices,
                               "H"_a = p.H, "d"_a = p.d);
            if (!p.torque_vertices.is_none()) q.attr("torque_vertices") = p.torque_vertices;
            return q;
          },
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

  m.def(
      "force_polytope",
      [](const py::handle& J, const py::handle& t_max, const py::handle& t_min, const py::handle& t_bias,
         const py::handle& /*options*/) {
        const Eigen::MatrixXd Jm = to_matrix(J, "J");
        const CapacityPolytope cp = stiffrt::python::force_polytope(
            Jm, to_vector(t_max, "t_max"), to_vector(t_min, "t_min"), optional_vector(t_bias, "t_bias"));
        Polytope p = wrap(cp);
        p.torque_vertices = to_numpy(Eigen::MatrixXd(Jm.transpose() * cp.vertices));  // Jᵀ f, as pycapacity's
        return p;
      },
      "Jacobian"_a, "t_max"_a, "t_min"_a, "t_bias"_a = py::none(), "options"_a = py::none(),
      "{f : t_min <= J^T f + t_bias <= t_max}, as pycapacity.robot.force_polytope (faces always computed)");
  const auto stacked = [](const py::handle& a, const py::handle& b, const std::string& name) {
    const Eigen::VectorXd x = to_vector(a, name + "1"), y = to_vector(b, name + "2");
    Eigen::VectorXd z(x.size() + y.size());
    z << x, y;
    return z;
  };
  m.def(
      "force_polytope_intersection",
      [stacked](const py::handle& J1, const py::handle& J2, const py::handle& t1_max, const py::handle& t1_min,
                const py::handle& t2_max, const py::handle& t2_min, const py::handle& t1_bias,
                const py::handle& t2_bias, const py::handle& /*options*/) {
        const Eigen::MatrixXd A = to_matrix(J1, "Jacobian1"), B = to_matrix(J2, "Jacobian2");
        if (A.rows() != B.rows()) throw std::invalid_argument("Jacobian1, Jacobian2: task dimensions differ");
        Eigen::MatrixXd J(A.rows(), A.cols() + B.cols());
        J << A, B;
        Eigen::VectorXd bias;
        if (!t1_bias.is_none()) bias = stacked(t1_bias, t2_bias, "t_bias");
        const CapacityPolytope cp = stiffrt::python::force_polytope(J, stacked(t1_max, t2_max, "t_max"),
                                                                    stacked(t1_min, t2_min, "t_min"), bias);
        Polytope p = wrap(cp);
        p.torque_vertices = to_numpy(Eigen::MatrixXd(J.transpose() * cp.vertices));
        return p;
      },
      "Jacobian1"_a, "Jacobian2"_a, "t1_max"_a, "t1_min"_a, "t2_max"_a, "t2_min"_a, "t1_bias"_a = py::none(),
      "t2_bias"_a = py::none(), "options"_a = py::none(),
      "forces both arms can apply together (one f through both), as pycapacity.robot.force_polytope_intersection");
  m.def(
      "force_polytope_sum",
      [](const py::handle& J1, const py::handle& J2, const py::handle& t1_max, const py::handle& t1_min,
         const py::handle& t2_max, const py::handle& t2_min, const py::handle& t1_bias, const py::handle& t2_bias,
         const py::handle& /*options*/) {
        Polytope a = wrap(stiffrt::python::force_polytope(to_matrix(J1, "Jacobian1"), to_vector(t1_max, "t1_max"),
                                                          to_vector(t1_min, "t1_min"), optional_vector(t1_bias, "t1_bias")));
        Polytope b = wrap(stiffrt::python::force_polytope(to_matrix(J2, "Jacobian2"), to_vector(t2_max, "t2_max"),
                                                          to_vector(t2_min, "t2_min"), optional_vector(t2_bias, "t2_bias")));
        return minkowski_sum(a, b);
      },
      "Jacobian1"_a, "Jacobian2"_a, "t1_max"_a, "t1_min"_a, "t2_max"_a, "t2_min"_a, "t1_bias"_a = py::none(),
      "t2_bias"_a = py::none(), "options"_a = py::none(),
      "Minkowski sum of the two arms' force polytopes, as pycapacity.robot.force_polytope_sum");
  m.def(
      "velocity_polytope",
      [](const py::handle& J, const py::handle& dq_max, const py::handle& dq_min, const py::handle& /*options*/) {
        return wrap(stiffrt::python::velocity_polytope(to_matrix(J, "J"), to_vector(dq_max, "dq_max"),
                                                       to_vector(dq_min, "dq_min")));
      },
      "Jacobian"_a, "dq_max"_a, "dq_min"_a, "options"_a = py::none(),
      "{J dq : dq_min <= dq <= dq_max}, as pycapacity.robot.velocity_polytope");
  m.def(
      "force_ellipsoid",
      [](const py::handle& J, const py::handle& t_max) {
        return wrap(stiffrt::python::force_ellipsoid(to_matrix(J, "J"), to_vector(t_max, "t_max")));
      },
      "J"_a, "t_max"_a, "as pycapacity.robot.force_ellipsoid: radii = 1/singular values of J diag(1/t_max)");
  m.def(
      "velocity_ellipsoid",
      [](const py::handle& J, const py::handle& dq_max) {
        return wrap(stiffrt::python::velocity_ellipsoid(to_matrix(J, "J"), to_vector(dq_max, "dq_max")));
      },
      "J"_a, "dq_max"_a, "as pycapacity.robot.velocity_ellipsoid: radii = singular values of J diag(dq_max)");
}
