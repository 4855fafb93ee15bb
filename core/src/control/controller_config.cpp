#include "stiffrt/core/control/controller_config.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "stiffrt/core/control/nullspace.hpp"

namespace stiffrt::core {
namespace {

[[noreturn]] void fail(const RobotModel& model, const std::string& field, const std::string& what) {
  std::ostringstream s;
  s << "controller config for model '" << model.name << "'";
  if (!model.source.empty()) s << " (" << model.source << ")";
  s << ": " << field << ": " << what;
  throw ControllerConfigError(s.str());
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

template <typename Mat>
void require_finite(const RobotModel& model, const std::string& field, const Mat& A) {
  for (int r = 0; r < A.rows(); ++r) {
    for (int c = 0; c < A.cols(); ++c) {
      if (!std::isfinite(A(r, c))) {
        fail(model, field,
             "element (" + std::to_string(r + 1) + ", " + std::to_string(c + 1) + ") is " + num(A(r, c)) +
                 ", expected a finite number");
      }
    }
  }
}

void require_symmetric(const RobotModel& model, const std::string& field, const TaskMatrix& A) {
  const double scale = std::max(1.0, A.cwiseAbs().maxCoeff());
  for (int r = 0; r < A.rows(); ++r) {
    for (int c = r + 1; c < A.cols(); ++c) {
      if (std::abs(A(r, c) - A(c, r)) > 1e-9 * scale) {
        fail(model, field,
             "not symmetric: element (" + std::to_string(r + 1) + ", " + std::to_string(c + 1) + ") = " +
                 num(A(r, c)) + " but (" + std::to_string(c + 1) + ", " + std::to_string(r + 1) +
                 ") = " + num(A(c, r)));
      }
    }
  }
}

void require_matrix_size(const RobotModel& model, const std::string& field, const TaskMatrix& A, int m) {
  if (A.rows() != m || A.cols() != m) {
    fail(model, field,
         "expected a " + std::to_string(m) + " x " + std::to_string(m) + " matrix (task dimension), got " +
             std::to_string(A.rows()) + " x " + std::to_string(A.cols()));
  }
}

// Empty is allowed (means zeros); otherwise n entries, finite, ≥ 0.
void require_joint_gains(const RobotModel& model, const std::string& field, const JointVector& v) {
  if (v.size() == 0) return;
  const int n = model.dof();
  if (v.size() != n) {
    fail(model, field,
         "expected " + std::to_string(n) + " entries (one per joint) or none, got " + std::to_string(v.size()));
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v(i)) || v(i) < 0.0) {
      fail(model, field,
           "joint " + std::to_string(i + 1) + " is " + num(v(i)) + ", expected a finite value >= 0");
    }
  }
}

void require_nonnegative(const RobotModel& model, const std::string& field, double v) {
  if (!std::isfinite(v) || v < 0.0) fail(model, field, "is " + num(v) + ", expected a finite value >= 0");
}

void require_positive(const RobotModel& model, const std::string& field, double v) {
  if (!std::isfinite(v) || v <= 0.0) fail(model, field, "is " + num(v) + ", expected a finite value > 0");
}

}  // namespace

void ControllerConfig::validate(const RobotModel& model) const {
  const int m = model.task_dim();

  require_matrix_size(model, "stiffness", stiffness, m);
  require_finite(model, "stiffness", stiffness);
  require_symmetric(model, "stiffness", stiffness);
  {
    const Eigen::SelfAdjointEigenSolver<TaskMatrix> eig(stiffness, Eigen::EigenvaluesOnly);
    const double min_eig = eig.eigenvalues()(0);
    if (!(min_eig > 0.0)) {
      fail(model, "stiffness",
           "not positive definite (smallest eigenvalue " + num(min_eig) +
               "), expected a symmetric positive definite matrix");
    }
  }

  if (damping.size() != 0) {
    require_matrix_size(model, "damping", damping, m);
    require_finite(model, "damping", damping);
    require_symmetric(model, "damping", damping);
    const Eigen::SelfAdjointEigenSolver<TaskMatrix> eig(damping, Eigen::EigenvaluesOnly);
    const double min_eig = eig.eigenvalues()(0);
    const double scale = std::max(1.0, damping.cwiseAbs().maxCoeff());
    if (min_eig < -1e-12 * scale) {
      fail(model, "damping",
           "not positive semi-definite (smallest eigenvalue " + num(min_eig) +
               "), expected a symmetric positive semi-definite matrix");
    }
  }
  require_nonnegative(model, "damping_ratio", damping_ratio);

  require_nonnegative(model, "nullspace_gain", nullspace_gain);
  require_nonnegative(model, "stiffness_ramp_s", stiffness_ramp_s);
  require_nonnegative(model, "joint_limit_zone_rad", joint_limit_zone_rad);
  if (!(joint_limit_frequency_Hz > 0.0) || !std::isfinite(joint_limit_frequency_Hz)) {
    fail(model, "joint_limit_frequency_Hz", "got " + num(joint_limit_frequency_Hz) + ", expected a finite number > 0");
  }
  require_nonnegative(model, "disturbance_weight", disturbance_weight);
  if (static_cast<int>(fixed_terms.size()) > kMaxCostTerms - 1) {
    fail(model, "fixed_terms",
         "has " + std::to_string(fixed_terms.size()) + " terms, expected at most " +
             std::to_string(kMaxCostTerms - 1) + " (one more is the disturbance direction)");
  }
  for (std::size_t t = 0; t < fixed_terms.size(); ++t) {
    const std::string field = "fixed_terms[" + std::to_string(t + 1) + "]";
    const TaskVector& d = fixed_terms[t].direction;
    if (d.size() != m) {
      fail(model, field + ".direction",
           "expected " + std::to_string(m) + " entries (task dimension), got " + std::to_string(d.size()));
    }
    require_finite(model, field + ".direction", d);
    if (!(d.norm() > 1e-12)) fail(model, field + ".direction", "has zero length, expected a non-zero direction");
    require_nonnegative(model, field + ".weight", fixed_terms[t].weight);
  }
  require_joint_gains(model, "nullspace_damping", nullspace_damping);

  require_joint_gains(model, "torque_gain", torque_gain);
  require_joint_gains(model, "torque_rate_gain_s", torque_rate_gain_s);
  require_positive(model, "torque_rate_cutoff_Hz", torque_rate_cutoff_Hz);

  require_positive(model, "reanchor_bound_Nm", reanchor_bound_Nm);
  require_positive(model, "disturbance_threshold", disturbance_threshold);
  require_positive(model, "disturbance_time_constant_s", disturbance_time_constant_s);
}

ControllerConfig default_controller_config(const RobotModel& model) {
  const int m = model.task_dim();
  const int n = model.dof();
  ControllerConfig c;
  c.stiffness = TaskMatrix::Zero(m, m);
  for (int i = 0; i < m; ++i) c.stiffness(i, i) = i < 3 ? 1000.0 : 100.0;
  c.nullspace_damping = JointVector::Zero(n);
  c.torque_gain = JointVector::Zero(n);
  c.torque_rate_gain_s = JointVector::Zero(n);
  return c;
}

}  // namespace stiffrt::core
