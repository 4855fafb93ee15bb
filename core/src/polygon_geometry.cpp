#include "stiffrt/core/polygon_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stiffrt::core {

std::vector<Eigen::Vector2d> circle_directions(int count) {
  if (count < 3) throw std::invalid_argument("circle_directions: need at least 3 directions, got " + std::to_string(count));
  std::vector<Eigen::Vector2d> d(count);
  for (int k = 0; k < count; ++k) {
    const double a = 2.0 * M_PI * k / count;
    d[k] = Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  return d;
}

std::vector<Eigen::Vector3d> fibonacci_sphere(int count) {
  if (count < 4) throw std::invalid_argument("fibonacci_sphere: need at least 4 directions, got " + std::to_string(count));
  std::vector<Eigen::Vector3d> d(count);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / count;  // cell centres: equal-area bands
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double a = golden * k;
    d[k] = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z);
  }
  return d;
}

double polygon_area(const std::vector<Eigen::Vector2d>& p) {
  double a = 0.0;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& u = p[i];
    const Eigen::Vector2d& v = p[(i + 1) % n];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * a;
}

void order_convex_polygon(std::vector<Eigen::Vector2d>& v) {
  if (v.empty()) return;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : v) c += p;
  c /= static_cast<double>(v.size());
  std::sort(v.begin(), v.end(), [&c](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::atan2(a.y() - c.y(), a.x() - c.x()) < std::atan2(b.y() - c.y(), b.x() - c.x());
  });
}

double star_volume_from_radii(const std::vector<double>& radii) {
  if (radii.empty()) return 0.0;
  double s = 0.0;
  for (double r : radii) s += r * r * r;
  return 4.0 * M_PI / static_cast<double>(radii.size()) * s / 3.0;
}

}  // namespace stiffrt::core
