#include "stiffrt/firmware_rt/safety/stiffness_check.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace stiffrt::firmware_rt {

std::optional<std::string> stiffness_problem(const StiffnessMatrix& kc, const StiffnessBounds& bounds) {
  const auto m = kc.rows();
  std::ostringstream why;
  if (m < 1 || m > kMaxTaskDim || kc.cols() != m) {
    why << "must be square with 1 to " << kMaxTaskDim << " rows, got " << kc.rows() << "x" << kc.cols();
    return why.str();
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      if (!std::isfinite(kc(i, j))) {
        why << "entry (" << i + 1 << "," << j + 1 << ") is not finite";
        return why.str();
      }
    }
  }
  const double scale = kc.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = i + 1; j < m; ++j) {
      if (std::abs(kc(i, j) - kc(j, i)) > 1e-9 * scale) {
        why << "not symmetric: entry (" << i + 1 << "," << j + 1 << ") = " << kc(i, j) << " but (" << j + 1 << ","
            << i + 1 << ") = " << kc(j, i);
        return why.str();
      }
    }
  }
  Eigen::SelfAdjointEigenSolver<StiffnessMatrix> eig(kc, Eigen::EigenvaluesOnly);
  const double min_eigenvalue = eig.eigenvalues().minCoeff();
  if (!(min_eigenvalue > 0.0)) {
    why << "not positive definite: smallest eigenvalue is " << min_eigenvalue;
    return why.str();
  }
  // Softest direction of each block (translation N/m, rotation N·m/rad).
  const Eigen::Index nt = std::min<Eigen::Index>(m, 3);
  const auto block_min = [&](Eigen::Index first, Eigen::Index size) {
    Eigen::SelfAdjointEigenSolver<StiffnessMatrix> e(kc.block(first, first, size, size), Eigen::EigenvaluesOnly);
    return e.eigenvalues().minCoeff();
  };
  if (const double t = block_min(0, nt); t < bounds.translational_min_N_m) {
    why << "translational stiffness too soft: smallest eigenvalue " << t << " N/m is below the bound "
        << bounds.translational_min_N_m << " (limits.translational_stiffness_min_N_m)";
    return why.str();
  }
  if (m > 3) {
    if (const double r = block_min(3, m - 3); r < bounds.rotational_min_Nm_rad) {
      why << "rotational stiffness too soft: smallest eigenvalue " << r << " N·m/rad is below the bound "
          << bounds.rotational_min_Nm_rad << " (limits.rotational_stiffness_min_Nm_rad)";
      return why.str();
    }
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    const bool translational = i < 3;
    const double bound = translational ? bounds.translational_max_N_m : bounds.rotational_max_Nm_rad;
    if (kc(i, i) > bound) {
      why << "diagonal entry (" << i + 1 << "," << i + 1 << ") = " << kc(i, i) << (translational ? " N/m" : " N·m/rad")
          << " exceeds the bound " << bound
          << (translational ? " (limits.translational_stiffness_max_N_m)" : " (limits.rotational_stiffness_max_Nm_rad)");
      return why.str();
    }
  }
  return std::nullopt;
}

}  // namespace stiffrt::firmware_rt
