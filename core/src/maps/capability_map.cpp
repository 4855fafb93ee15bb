// Stiffness capability of task points (see capability_map.hpp): IK, then σ,
// the SFR extent and the resistible force along the push before and after
// the nullspace optimisation; many points on a few threads.
#include "stiffrt/core/maps/capability_map.hpp"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <Eigen/Eigenvalues>

#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/control/nullspace.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {

const char* to_string(CapabilityStatus s) {
  switch (s) {
    case CapabilityStatus::kOk:
      return "ok";
    case CapabilityStatus::kUnreachable:
      return "unreachable";
    case CapabilityStatus::kSingular:
      return "singular";
  }
  return "unknown";
}

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("capability map: " + what); }

// Below this smallest singular value of J the pose counts as singular (the
// CLI's check_not_singular uses the same bound).
constexpr double kSingularSigma = 1e-6;

bool singular_at(const RobotModel& model, const JointVector& q) {
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  const TaskMatrix JJt = ws.J * ws.J.transpose();
  const double lambda_min = Eigen::SelfAdjointEigenSolver<TaskMatrix>(JJt, Eigen::EigenvaluesOnly).eigenvalues()[0];
  return !(std::sqrt(std::max(lambda_min, 0.0)) > kSingularSigma);
}

double sigma_at(const RobotModel& model, const JointVector& q, const CapabilitySettings& s) {
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  TaskMatrix A;
  sfe_matrix(ws.J, s.Kc, torque_scaling(model.torque_limits()), A);
  double sigma = 0.0;
  sfe_sigma(A, s.push, sigma);  // eq. (8)
  return sigma;
}

}  // namespace

void check_capability_settings(const RobotModel& model, CapabilitySettings& s) {
  const int m = model.task_dim();
  if (s.Kc.rows() != m || s.Kc.cols() != m) {
    bad("stiffness is " + std::to_string(s.Kc.rows()) + "x" + std::to_string(s.Kc.cols()) + "; the task needs " +
        std::to_string(m) + "x" + std::to_string(m));
  }
  const FeasibilityStatus ks = check_stiffness(s.Kc);
  if (ks != FeasibilityStatus::kOk) bad(std::string("stiffness must be symmetric positive definite (") + to_string(ks) + ")");
  if (s.push.size() != m) bad("push has " + std::to_string(s.push.size()) + " entries; the task needs " + std::to_string(m));
  const double norm = s.push.norm();
  if (!std::isfinite(norm)) bad("push has NaN or inf entries, or its length overflows");
  if (!(norm > 1e-12)) bad("push has zero length (expected a non-zero direction)");
  s.push /= norm;
  if (s.seeds.empty()) bad("no seed posture for the inverse kinematics");
  for (std::size_t i = 0; i < s.seeds.size(); ++i) {
    if (s.seeds[i].size() != model.dof() || !s.seeds[i].allFinite()) {
      bad("seed " + std::to_string(i + 1) + " must have " + std::to_string(model.dof()) + " finite joint values");
    }
  }
  s.optimizer.respect_joint_limits = true;
}

CapabilityResult capability_at(const RobotModel& model, const CapabilitySettings& s, const TaskTarget& point) {
  CapabilityResult r;
  const InverseKinematicsResult ik = inverse_kinematics(model, point, s.seeds, s.ik);
  r.seed = ik.seed;
  r.ik_error = ik.error;
  r.q_initial = ik.q;
  r.q_final = ik.q;
  r.joint_margin_initial = r.joint_margin_final = joint_limit_margin(model, ik.q);
  if (!ik.converged) return r;  // kUnreachable
  if (singular_at(model, ik.q)) {
    r.status = CapabilityStatus::kSingular;
    return r;
  }
  r.status = CapabilityStatus::kOk;
  const double stiffness_along_push = s.push.dot(s.Kc * s.push);  // pᵀ Kc p (N/m)

  r.sigma_initial_m = sigma_at(model, ik.q, s);
  const SfrRay before = sfr_march(model, ik.q, s.Kc, s.push, s.sfr);
  r.sfr_extent_initial_m = before.extent_m;
  r.saturating_joint_initial = before.saturating_joint;
  r.sfr_status_initial = before.status;
  r.force_max_initial_N = before.extent_m * stiffness_along_push;

  r.sigma_final_m = r.sigma_initial_m;
  r.sfr_extent_final_m = r.sfr_extent_initial_m;
  r.saturating_joint_final = r.saturating_joint_initial;
  r.sfr_status_final = r.sfr_status_initial;
  r.force_max_final_N = r.force_max_initial_N;
  if (!s.optimize || model.dof() <= model.task_dim()) return r;

  SigmaCost cost;
  cost.count = 1;
  cost.directions[0] = s.push;
  cost.weights[0] = 1.0;
  NullspaceOptimizerResult opt;
  try {
    opt = optimize_nullspace(model, ik.q, s.Kc, cost, s.optimizer);  // eq. (9)-(11)
  } catch (const std::invalid_argument&) {
    return r;  // σ undefined at the start: nothing to climb, final = initial
  }
  r.q_final = opt.q_final;
  r.optimizer_iterations = opt.iterations;
  r.joint_margin_final = joint_limit_margin(model, opt.q_final);
  r.sigma_final_m = opt.sigma_final_m;
  const SfrRay after = sfr_march(model, opt.q_final, s.Kc, s.push, s.sfr);
  r.sfr_extent_final_m = after.extent_m;
  r.saturating_joint_final = after.saturating_joint;
  r.sfr_status_final = after.status;
  r.force_max_final_N = after.extent_m * stiffness_along_push;
  return r;
}

std::size_t capability_map(const RobotModel& model, const CapabilitySettings& settings,
                           const std::vector<TaskTarget>& points, std::vector<CapabilityResult>& results,
                           const CapabilityRun& run) {
  if (run.threads < 1) bad("threads must be >= 1, got " + std::to_string(run.threads));
  results.assign(points.size(), CapabilityResult{});
  std::atomic<std::size_t> next{0};
  std::mutex progress_lock;
  std::size_t done = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    while (!(run.stop && run.stop->load(std::memory_order_relaxed))) {
      const std::size_t i = next.fetch_add(1);
      if (i >= points.size()) return;
      try {
        results[i] = capability_at(model, settings, points[i]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(progress_lock);
        if (!failure) failure = std::current_exception();
        next.store(points.size());
        return;
      }
      const std::lock_guard<std::mutex> lock(progress_lock);
      ++done;
      if (run.progress) run.progress(done);
    }
  };
  const int extra = std::min<int>(run.threads, static_cast<int>(std::max<std::size_t>(points.size(), 1))) - 1;
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(extra));
  for (int t = 0; t < extra; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  // Indices are handed out in order and every one handed out is finished,
  // so what is done is the prefix [0, min(next, size)).
  return std::min(next.load(), points.size());
}

}  // namespace stiffrt::core
