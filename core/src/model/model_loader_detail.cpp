#include "model/model_loader_detail.hpp"

#include "stiffrt/common/bounded_file.hpp"

namespace stiffrt::core::detail {

void model_fail(const std::string& source, const std::string& element, const std::string& what) {
  throw ModelError((source.empty() ? std::string("<model>") : source) + ": " + element + ": " + what);
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

std::string read_text_file(const std::string& path) {
  try {
    return common::read_bounded_file(path, common::kMaxModelBytes, "model file");
  } catch (const common::FileReadError& e) {
    throw ModelError(e.what());
  }
}

namespace {

// Inertia of a point mass at offset d about the origin: m (dᵀd 1 − d dᵀ).
Eigen::Matrix3d parallel_axis(double mass, const Eigen::Vector3d& d) {
  return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

}  // namespace

void lump_inertia(LinkInertia& a, const LinkInertia& b, const Eigen::Isometry3d& X_a_b) {
  const double m = a.mass_kg + b.mass_kg;
  if (!(m > 0.0)) return;
  const Eigen::Matrix3d R = X_a_b.linear();
  const Eigen::Vector3d c_b = X_a_b * b.com_m;
  const Eigen::Vector3d c = (a.mass_kg * a.com_m + b.mass_kg * c_b) / m;
  Eigen::Matrix3d I = a.inertia_com_kgm2 + parallel_axis(a.mass_kg, a.com_m - c) +
                      R * b.inertia_com_kgm2 * R.transpose() + parallel_axis(b.mass_kg, c_b - c);
  a.mass_kg = m;
  a.com_m = c;
  a.inertia_com_kgm2 = 0.5 * (I + I.transpose());
}

Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace stiffrt::core::detail
