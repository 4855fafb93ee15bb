// Orientation error of 6-D stiffness: the rotation vector of R_target R_currentᵀ.
#include "stiffrt/core/control/orientation_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace stiffrt::core {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Quaterniond q(n01(rng), n01(rng), n01(rng), n01(rng));
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
}

// Property: for R_target = exp(θu) R_current with θ < π, the error is exactly θu
// (from tiny angles where the series branch runs up to nearly π).
TEST(OrientationError, EqualsTheRotationVectorThatCarriesCurrentOntoTarget) {
  std::mt19937 rng(7);
  for (double theta : {1e-12, 1e-9, 1e-6, 1e-3, 0.1, 1.0, 2.5, 3.1, kPi - 1e-6}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Matrix3d R_current = random_rotation(rng);
      const Eigen::Vector3d u = random_unit(rng);
      const Eigen::Matrix3d R_target = Eigen::AngleAxisd(theta, u).toRotationMatrix() * R_current;
      const Eigen::Vector3d e = orientation_error(R_target, R_current);
      EXPECT_LT((e - theta * u).norm(), 1e-9 * std::max(1.0, theta) + 1e-15) << "theta " << theta;
    }
  }
}

// Property: equal frames give a zero error.
TEST(OrientationError, IsZeroForEqualFrames) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R = random_rotation(rng);
    EXPECT_LT(orientation_error(R, R).norm(), 1e-12);
  }
}

// Property: a half turn gives |e| = π about ±u, finite, and exp(e) still maps
// current onto target (either sign is the same rotation).
TEST(OrientationError, HandlesAHalfTurn) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R_current = random_rotation(rng);
    const Eigen::Vector3d u = random_unit(rng);
    const Eigen::Matrix3d R_target = Eigen::AngleAxisd(kPi, u).toRotationMatrix() * R_current;
    const Eigen::Vector3d e = orientation_error(R_target, R_current);
    ASSERT_TRUE(e.allFinite());
    EXPECT_NEAR(e.norm(), kPi, 1e-7);
    EXPECT_NEAR(std::abs(e.normalized().dot(u)), 1.0, 1e-7);
    const Eigen::Matrix3d R_back = Eigen::AngleAxisd(e.norm(), e.normalized()).toRotationMatrix() * R_current;
    EXPECT_LT((R_back - R_target).norm(), 1e-7);
  }
}

// Property: an Euler-angle difference would be wrong here — a rotation about
// a tilted axis gives a pure rotation vector along that axis.
TEST(OrientationError, IsNotAnEulerDifference) {
  const Eigen::Vector3d u = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const Eigen::Matrix3d R_current =
      Eigen::AngleAxisd(kPi / 2.0, Eigen::Vector3d::UnitX()).toRotationMatrix();  // near a gimbal configuration
  const Eigen::Matrix3d R_target = Eigen::AngleAxisd(0.4, u).toRotationMatrix() * R_current;
  EXPECT_LT((orientation_error(R_target, R_current) - 0.4 * u).norm(), 1e-12);
}

// Property: the rotation vector of q and of −q is the same (shortest rotation).
TEST(RotationVector, IsTheSameForBothQuaternionSigns) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.0, 0.6, 0.8)));
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_LT((rotation_vector(q) - rotation_vector(minus_q)).norm(), 1e-14);
  EXPECT_LT((rotation_vector(q) - 2.0 * Eigen::Vector3d(0.0, 0.6, 0.8)).norm(), 1e-12);
}

}  // namespace
}  // namespace stiffrt::core
