#include "stiffrt/core/feasibility/polygon_geometry.hpp"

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

std::vector<Eigen::Vector2d> convex_hull_2d(std::vector<Eigen::Vector2d> pts, double tol) {
  if (pts.empty()) return pts;
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  double extent = 0.0;
  for (const auto& q : pts) extent = std::max(extent, (q - pts.front()).cwiseAbs().maxCoeff());
  const double eps = tol * std::max(extent, 1e-300);
  std::vector<Eigen::Vector2d> uniq;
  for (const auto& q : pts) {
    if (uniq.empty() || (q - uniq.back()).norm() > eps) uniq.push_back(q);
  }
  if (uniq.size() < 3) return uniq.size() == 2 && (uniq[1] - uniq[0]).norm() <= eps ? std::vector{uniq[0]} : uniq;
  // cross > eps·|b − a|: a strict left turn, beyond rounding of the points.
  const auto left_turn = [eps](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d u = a - o, v = b - o;
    return u.x() * v.y() - u.y() * v.x() > eps * std::max(u.norm(), v.norm());
  };
  std::vector<Eigen::Vector2d> hull(2 * uniq.size());
  std::size_t h = 0;
  for (const auto& q : uniq) {  // lower chain
    while (h >= 2 && !left_turn(hull[h - 2], hull[h - 1], q)) --h;
    hull[h++] = q;
  }
  const std::size_t lower = h + 1;
  for (std::size_t i = uniq.size() - 1; i-- > 0;) {  // upper chain
    while (h >= lower && !left_turn(hull[h - 2], hull[h - 1], uniq[i])) --h;
    hull[h++] = uniq[i];
  }
  hull.resize(h - 1);  // the last point is the first
  if (hull.size() < 3) {  // all collinear: the two extreme points
    return {uniq.front(), uniq.back()};
  }
  return hull;
}

double star_volume_from_radii(const std::vector<double>& radii) {
  if (radii.empty()) return 0.0;
  double s = 0.0;
  for (double r : radii) s += r * r * r;
  return 4.0 * M_PI / static_cast<double>(radii.size()) * s / 3.0;
}

}  // namespace stiffrt::core
