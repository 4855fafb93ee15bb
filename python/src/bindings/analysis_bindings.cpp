// The analysis of stiffrt-analyze in the module `stiffrt`: load_model and
// the Model it returns, model_terms, region and optimize, through the same
// functions the CLI calls (core/apps/analysis/analysis_report.hpp) and with
// the CLI's messages for bad arguments.
#include <memory>
#include <optional>
#include <string>

#include "analysis/analysis_report.hpp"
#include "analysis/analysis_setup.hpp"
#include "bindings/bindings.hpp"
#include "bindings/model_object.hpp"
#include "bindings/py_convert.hpp"
#include "cli.hpp"
#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace stiffrt::python {
namespace {

using namespace pybind11::literals;
namespace cli = core::cli;

core::JointVector joint_vector(const Model& model, const py::handle& q, const std::string& name) {
  const Eigen::VectorXd v = to_vector(q, name, true);
  if (v.size() != model.robot.dof()) {
    throw cli::UsageError(name + ": got " + std::to_string(v.size()) + " angles, the model has " +
                          std::to_string(model.robot.dof()) + " joints");
  }
  return v;
}

// Kc as an m x m matrix, or m values (the diagonal) as --kc takes them.
core::TaskMatrix stiffness(const Model& model, const py::handle& obj, const std::string& name) {
  const int m = model.robot.task_dim();
  const py::array a = as_float_array(obj, name);
  Eigen::MatrixXd K;
  if (a.ndim() == 1) {
    const Eigen::VectorXd v = to_vector(a, name);
    if (v.size() != m) {
      throw cli::UsageError(name + ": got " + std::to_string(v.size()) + " values, the task space (m = " +
                            std::to_string(m) + ") needs an " + std::to_string(m) + " x " + std::to_string(m) +
                            " matrix or " + std::to_string(m) + " values (diagonal)");
    }
    K = v.asDiagonal();
  } else {
    K = to_matrix(a, name);
  }
  if (K.rows() != m || K.cols() != m) {
    throw cli::UsageError(name + ": Kc is " + std::to_string(K.rows()) + "x" + std::to_string(K.cols()) +
                          ", the task space needs " + std::to_string(m) + "x" + std::to_string(m));
  }
  const core::TaskMatrix Kc = K;
  cli::check_stiffness_input(Kc, m, name);
  return Kc;
}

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

}  // namespace

core::RedundancyResolution resolution_arg(const Model& model, const std::optional<std::string>& text,
                                          const std::string& name) {
  return cli::resolution_or_config(text, model.config, name);
}

core::TaskMatrix stiffness_or_config(const Model& model, const py::handle& Kc_obj, const std::string& name) {
  if (Kc_obj.is_none()) return cli::stiffness_or_config(std::nullopt, model.config, name);
  return stiffness(model, Kc_obj, name);
}

std::optional<core::TaskVector> direction_or_config(const Model& model, const py::handle& dir_obj,
                                                    const std::string& name) {
  std::optional<std::vector<double>> given;
  if (!dir_obj.is_none()) {
    const Eigen::VectorXd d = to_vector(dir_obj, name);
    given = std::vector<double>(d.data(), d.data() + d.size());
  }
  return cli::direction_or_config(given, model.config, name);
}

void bind_analysis(py::module_& m) {
  py::class_<Model, std::shared_ptr<Model>>(m, "Model", "A robot model loaded by load_model()")
      .def_property_readonly("dof", [](const Model& s) { return s.robot.dof(); })
      .def_property_readonly("task", [](const Model& s) { return cli::task_name(s.robot.task); })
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
      .def(py::pickle([](const Model& s) { return model_state(s); },
                      [](const py::tuple& t) { return std::make_shared<Model>(model_from_state(t)); }))
      .def("__repr__", [](const Model& s) {
        return "<stiffrt.Model '" + s.robot.name + "': " + std::to_string(s.robot.dof()) + " joints, task " +
               cli::task_name(s.robot.task) + ">";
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
}

}  // namespace stiffrt::python
