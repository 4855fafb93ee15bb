// The capability maps of core/maps in the module: the rows of
// stiffrt.capability_map (python/stiffrt/maps.py builds the DataFrame, the
// chunks and the Dask calls from them). One call computes the rows of a
// contiguous range of task points on C++ threads with the GIL released; the
// calling thread checks for Ctrl-C (and reports progress) every 0.1 s and
// stops the threads through the map's stop flag.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Geometry>

#include "bindings/bindings.hpp"
#include "analysis/map_box.hpp"
#include "bindings/model_object.hpp"
#include "stiffrt/core/maps/capability_map.hpp"
#include "stiffrt/core/maps/capability_table.hpp"

namespace stiffrt::python {
namespace {

using namespace pybind11::literals;
namespace cli = core::cli;

// The seeds and defaults follow stiffrt-analyze map, so that the same
// points give the same rows: the start pose (the analysis config's
// configuration "initial", else its first one by name; none: no start pose)
// is the first seed, then this many Halton postures (spread_seeds).
constexpr int kDefaultSeedCount = 8;

std::optional<core::JointVector> start_pose(const Model& model) { return cli::map_start_pose(model.config, std::nullopt); }

std::vector<core::JointVector> seeds_arg(const Model& model, const py::handle& obj) {
  long count = kDefaultSeedCount;
  if (!obj.is_none() && !(py::isinstance<py::int_>(obj) && !py::isinstance<py::bool_>(obj))) {
    const Eigen::MatrixXd S = to_matrix(obj, "seeds");
    if (S.rows() == 0 || S.cols() != model.robot.dof()) {
      throw std::invalid_argument("seeds: got a " + std::to_string(S.rows()) + " x " + std::to_string(S.cols()) +
                                  " array; expected a seed count or an (S, " + std::to_string(model.robot.dof()) +
                                  ") array of postures (rad), S >= 1");
    }
    std::vector<core::JointVector> seeds;
    for (Eigen::Index r = 0; r < S.rows(); ++r) seeds.emplace_back(S.row(r).transpose());
    return seeds;
  }
  if (!obj.is_none()) count = obj.cast<long>();
  if (count < 0 || count > 1000) {
    throw std::invalid_argument("seeds: " + std::to_string(count) + " is not a seed count in 0..1000");
  }
  return cli::map_seeds(model.robot, start_pose(model), static_cast<int>(count));
}

// A 6-D task without orientations: the tool orientation at the start pose
// (else at the middle of the joint ranges), as stiffrt-analyze map.
Eigen::Matrix3d default_rotation(const Model& model) {
  return cli::map_default_orientation(model.robot, start_pose(model));
}

core::CapabilitySettings settings_arg(const Model& model, const py::handle& stiffness, const py::handle& push,
                                      const py::handle& seeds, bool optimize, int iterations,
                                      const std::optional<std::string>& resolution) {
  core::CapabilitySettings s;
  s.Kc = stiffness_or_config(model, stiffness, "stiffness");
  const std::optional<core::TaskVector> dir = direction_or_config(model, push, "push");
  if (!dir) throw cli::UsageError("push: required (the config " + model.config.source + " gives no default direction)");
  s.push = *dir;
  s.seeds = seeds_arg(model, seeds);
  s.sfr.resolution = resolution_arg(model, resolution);
  if (iterations < 1 || iterations > 100000) {
    throw std::invalid_argument("iterations: " + std::to_string(iterations) + " is not in 1..100000");
  }
  s.optimizer.max_iterations = iterations;
  s.optimize = optimize;
  core::check_capability_settings(model.robot, s);
  return s;
}

// positions (R, 2 or 3); quaternions (R, 4) w, x, y, z for a 6-D task
// (None: default_rotation for every row).
std::vector<core::TaskTarget> targets_arg(const Model& model, const py::handle& positions_obj,
                                          const py::handle& quaternions_obj) {
  const Eigen::MatrixXd P = to_matrix(positions_obj, "points");
  const int d = model.robot.task == core::TaskSpace::kPlanarXY ? 2 : 3;
  if (P.cols() != d) throw std::invalid_argument("points: expected an (N, " + std::to_string(d) + ") array");
  const bool oriented = model.robot.task == core::TaskSpace::kPose6D;
  const bool given = oriented && !quaternions_obj.is_none();
  Eigen::MatrixXd Q;
  if (given) Q = to_matrix(quaternions_obj, "orientations");
  if (given && (Q.cols() != 4 || Q.rows() != P.rows())) {
    throw std::invalid_argument("orientations: expected one (w, x, y, z) quaternion per point");
  }
  const Eigen::Matrix3d fallback = oriented && !given ? default_rotation(model) : Eigen::Matrix3d::Identity();
  std::vector<core::TaskTarget> targets(static_cast<std::size_t>(P.rows()));
  for (Eigen::Index r = 0; r < P.rows(); ++r) {
    targets[r].position_m.head(d) = P.row(r).transpose();
    if (oriented) {
      targets[r].rotation =
          given ? cli::rotation_from_wxyz(Q.row(r).transpose(), "orientations row " + std::to_string(r)) : fallback;
    }
  }
  return targets;
}

// capability_map on `threads` threads while this thread, holding the GIL
// for a moment every 0.1 s, checks for signals and calls progress(done,
// total). A Python error there (KeyboardInterrupt) stops the threads.
std::vector<core::CapabilityResult> run_map(const Model& model, const core::CapabilitySettings& settings,
                                            const std::vector<core::TaskTarget>& targets, int threads,
                                            const py::object& progress) {
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> done{0};
  core::CapabilityRun run;
  run.threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run.stop = &stop;
  run.progress = [&done](std::size_t n) { done.store(n, std::memory_order_relaxed); };
  std::vector<core::CapabilityResult> results;
  std::exception_ptr failure;
  std::unique_ptr<py::error_already_set> python_error;
  std::size_t finished = 0;
  {
    py::gil_scoped_release free_python;
    std::mutex lock;
    std::condition_variable cv;
    bool over = false;
    std::thread runner([&] {
      try {
        finished = core::capability_map(model.robot, settings, targets, results, run);
      } catch (...) {
        failure = std::current_exception();
      }
      const std::lock_guard<std::mutex> guard(lock);
      over = true;
      cv.notify_all();
    });
    for (bool first = true;; first = false) {
      {
        std::unique_lock<std::mutex> guard(lock);
        if (!first && cv.wait_for(guard, std::chrono::milliseconds(100), [&] { return over; })) break;
      }
      if (python_error) continue;  // stopping: wait for the threads
      py::gil_scoped_acquire python;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (!progress.is_none()) progress(done.load(), targets.size());
      } catch (py::error_already_set& e) {
        python_error = std::make_unique<py::error_already_set>(std::move(e));
        stop = true;
      }
    }
    runner.join();
  }
  if (python_error) {
    if (python_error->matches(PyExc_KeyboardInterrupt)) {
      PyErr_SetString(PyExc_KeyboardInterrupt, ("capability map: interrupted after " + std::to_string(finished) +
                                                " of " + std::to_string(targets.size()) + " points")
                                                   .c_str());
      python_error.reset();
      throw py::error_already_set();
    }
    throw std::move(*python_error);
  }
  if (failure) std::rethrow_exception(failure);
  return results;
}

py::array_t<double> capability_rows(const Model& model, const py::handle& positions, const py::handle& quaternions,
                                    const std::vector<int>& orientation_index, const py::handle& stiffness,
                                    const py::handle& push, const py::handle& seeds, bool optimize, int iterations,
                                    const std::optional<std::string>& resolution, int threads,
                                    const py::object& progress) {
  const core::CapabilitySettings settings =
      settings_arg(model, stiffness, push, seeds, optimize, iterations, resolution);
  const std::vector<core::TaskTarget> targets = targets_arg(model, positions, quaternions);
  if (orientation_index.size() != targets.size()) {
    throw std::invalid_argument("orientation_index: expected one index per point");
  }
  const std::vector<core::CapabilityResult> results = run_map(model, settings, targets, threads, progress);
  const auto columns = static_cast<py::ssize_t>(core::capability_columns(model.robot).size());
  py::array_t<double> out({static_cast<py::ssize_t>(targets.size()), columns});
  double* data = out.mutable_data();
  std::vector<double> row;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    core::capability_row(model.robot, targets[i], orientation_index[i], results[i], row);
    std::copy(row.begin(), row.end(), data + i * static_cast<std::size_t>(columns));
  }
  return out;
}

}  // namespace

void bind_capability_maps(py::module_& m) {
  m.def("_capability_columns", [](const Model& model) { return core::capability_columns(model.robot); }, "model"_a,
        "The columns of a capability map of this model (core/maps/capability_table.hpp).");
  m.def("_capability_status_names", [] {
    std::vector<std::string> names;
    for (auto s : {core::CapabilityStatus::kOk, core::CapabilityStatus::kUnreachable, core::CapabilityStatus::kSingular})
      names.emplace_back(core::to_string(s));
    return names;
  });
  m.attr("_capability_default_seed_count") = kDefaultSeedCount;
  m.def("_capability_rows", &capability_rows, "model"_a, "positions"_a, "quaternions"_a, "orientation_index"_a,
        "stiffness"_a, "push"_a, "seeds"_a, "optimize"_a, "iterations"_a, "resolution"_a, "threads"_a, "progress"_a,
        "The rows of stiffrt.capability_map for these points as an (N, columns) float array (status as its "
        "number); the public function is stiffrt.capability_map.");
}

}  // namespace stiffrt::python
