#pragma once
// Validation of a Cartesian stiffness matrix Kc, shared by the config loader
// and the command receiver: finite, symmetric, positive definite (eq. (2)
// needs an SPD Kc) and every diagonal entry within the configured bounds.
#include <Eigen/Core>
#include <optional>
#include <string>

namespace stiffrt::firmware_rt {

inline constexpr int kMaxTaskDim = 6;
// Runtime task dimension m (1..6) without heap: rows/cols 1-3 translation
// [N/m], 4-6 rotation [N·m/rad].
using StiffnessMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskDim, kMaxTaskDim>;
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTaskDim, 1>;

struct StiffnessBounds {
  double translational_max_N_m = 1.0e4;
  double rotational_max_Nm_rad = 1.0e3;
  // Lower bounds on the smallest eigenvalue of the translational (rows 1-3)
  // and rotational (rows 4-6) blocks: a Kc of 1e-300 makes σ infinite and
  // the nullspace term (∝ Kc⁻²) unbounded.
  double translational_min_N_m = 10.0;
  double rotational_min_Nm_rad = 1.0;
};

// nullopt when Kc is acceptable, else what is wrong (for an error message).
std::optional<std::string> stiffness_problem(const StiffnessMatrix& kc, const StiffnessBounds& bounds);

}  // namespace stiffrt::firmware_rt
