// Vertex enumeration of H-polytopes and their exact projections onto a
// coordinate plane, against closed forms (boxes, a rotated box whose
// support function is Σ hᵢ |(Rᵀu)ᵢ|, the cross-polytope), degenerate, empty
// and unbounded cases, and for the 6-D SFP of a 7-joint arm against an
// independent support function (one degree of redundancy: the LP over the
// torque box on the 1-D left kernel of B has a closed-form dual) and
// brute-force samples.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "stiffrt/core/feasibility/polygon_geometry.hpp"
#include "stiffrt/core/feasibility/polytope_projection.hpp"
#include "stiffrt/core/feasibility/polytope_vertices.hpp"

namespace stiffrt::core {
namespace {

// Support of a convex polygon (its vertices) along u.
double support(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& u) {
  double s = -1e300;
  for (const auto& v : poly) s = std::max(s, u.dot(v));
  return s;
}

// True when p lies in the counter-clockwise convex polygon (within tol).
bool inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p, double tol) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e = poly[(i + 1) % n] - poly[i];
    const Eigen::Vector2d w = p - poly[i];
    if (e.x() * w.y() - e.y() * w.x() < -tol * e.norm()) return false;
  }
  return true;
}

// Box |yᵢ| ≤ hᵢ as A y ≤ b.
void box(const Eigen::VectorXd& h, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  const int k = static_cast<int>(h.size());
  A.resize(2 * k, k);
  b.resize(2 * k);
  A << Eigen::MatrixXd::Identity(k, k), -Eigen::MatrixXd::Identity(k, k);
  b << h, h;
}

// Property: a 3-D box has its 2³ corners as vertices (each with exactly 3
// active constraints), and its projection on xz is the rectangle ±h₀ x ±h₂.
TEST(PolytopeVertices, BoxHasItsCornersAndProjectsToARectangle) {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  box(Eigen::Vector3d(0.3, 2.0, 0.7), A, b);
  const HPolytopeVertices P = h_polytope_vertices(A, b);
  ASSERT_EQ(P.status, HPolytopeStatus::kOk);
  ASSERT_EQ(P.vertices.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(std::abs(P.vertices[i][0]), 0.3, 1e-14);
    EXPECT_NEAR(std::abs(P.vertices[i][1]), 2.0, 1e-14);
    EXPECT_NEAR(std::abs(P.vertices[i][2]), 0.7, 1e-14);
    EXPECT_EQ(P.active[i].size(), 3u);
  }
  const std::vector<Eigen::Vector2d> xz = project_vertices(P.vertices, {0, 2});
  ASSERT_EQ(xz.size(), 4u);
  EXPECT_NEAR(polygon_area(xz), 4.0 * 0.3 * 0.7, 1e-14);  // counter-clockwise: positive
  for (const auto& v : xz) {
    EXPECT_NEAR(std::abs(v.x()), 0.3, 1e-14);
    EXPECT_NEAR(std::abs(v.y()), 0.7, 1e-14);
  }
}

// Property: a box with half-sides h turned by R, {y : |Rᵀ y|ᵢ ≤ hᵢ}, has
// the support function Σ hᵢ |(Rᵀ c)ᵢ| along any c; its projection on a plane
// has, along every in-plane direction u, the support of c = (u in the
// plane, 0 elsewhere). Checked on 360 directions for the three planes of a
// 6-D box and a random rotation.
TEST(PolytopeProjection, RotatedBoxProjectionHasTheClosedFormSupport) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0.2, 1.5);
  const int k = 6;
  Eigen::VectorXd h(k);
  for (int i = 0; i < k; ++i) h[i] = u01(rng);
  const Eigen::MatrixXd R = Eigen::HouseholderQR<Eigen::MatrixXd>(Eigen::MatrixXd::Random(k, k)).householderQ();
  Eigen::MatrixXd A(2 * k, k);
  A << R.transpose(), -R.transpose();
  Eigen::VectorXd b(2 * k);
  b << h, h;
  const HPolytopeVertices P = h_polytope_vertices(A, b);
  ASSERT_EQ(P.status, HPolytopeStatus::kOk);
  EXPECT_EQ(P.vertices.size(), 64u);
  for (const std::array<int, 2> axes : {std::array<int, 2>{0, 1}, {0, 2}, {1, 2}}) {
    const std::vector<Eigen::Vector2d> poly = project_vertices(P.vertices, axes);
    ASSERT_GE(poly.size(), 4u);
    EXPECT_GT(polygon_area(poly), 0.0);
    for (int a = 0; a < 360; ++a) {
      const Eigen::Vector2d u(std::cos(a * M_PI / 180.0), std::sin(a * M_PI / 180.0));
      Eigen::VectorXd c = Eigen::VectorXd::Zero(k);
      c[axes[0]] = u.x();
      c[axes[1]] = u.y();
      const double expected = (R.transpose() * c).cwiseAbs().dot(h);
      EXPECT_NEAR(support(poly, u), expected, 1e-12) << "plane " << axes[0] << axes[1] << ", " << a << " deg";
    }
  }
}

// Property: the cross-polytope |y₁| + |y₂| + |y₃| ≤ r (8 half-spaces) has the
// 6 vertices ±r eᵢ, each degenerate (4 active constraints, met by several
// subsets, kept once); its xy projection is the diamond of area 2 r².
TEST(PolytopeVertices, CrossPolytopeDegenerateVerticesAreKeptOnce) {
  const double r = 0.4;
  Eigen::MatrixXd A(8, 3);
  for (int s = 0; s < 8; ++s) {
    for (int i = 0; i < 3; ++i) A(s, i) = (s >> i) & 1 ? -1.0 : 1.0;
  }
  const HPolytopeVertices P = h_polytope_vertices(A, Eigen::VectorXd::Constant(8, r));
  ASSERT_EQ(P.status, HPolytopeStatus::kOk);
  ASSERT_EQ(P.vertices.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(P.vertices[i].cwiseAbs().maxCoeff(), r, 1e-14);
    EXPECT_NEAR(P.vertices[i].cwiseAbs().sum(), r, 1e-14);
    EXPECT_EQ(P.active[i].size(), 4u);
  }
  const std::vector<Eigen::Vector2d> xy = project_vertices(P.vertices, {0, 1});
  ASSERT_EQ(xy.size(), 4u);  // (0,0) from ±e₃ is inside, not a hull vertex
  EXPECT_NEAR(polygon_area(xy), 2.0 * r * r, 1e-14);
}

// Property: a flat box (0 ≤ y₂ ≤ 0) is bounded with 4 vertices; its
// projection on the plane of the flat axis is a segment.
TEST(PolytopeProjection, FlatPolytopeProjectsToASegment) {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  box(Eigen::Vector3d(1.0, 0.5, 0.0), A, b);
  const HPolytopeVertices P = h_polytope_vertices(A, b);
  ASSERT_EQ(P.status, HPolytopeStatus::kOk);
  EXPECT_EQ(P.vertices.size(), 4u);
  const std::vector<Eigen::Vector2d> xz = project_vertices(P.vertices, {0, 2});
  ASSERT_EQ(xz.size(), 2u);
  EXPECT_NEAR(std::abs(xz[0].x() - xz[1].x()), 2.0, 1e-14);
  EXPECT_NEAR(xz[0].y(), 0.0, 1e-14);
}

// Properties: a box missing one face is unbounded (a ray); constraints on 2
// of 3 coordinates contain a line (rank A < k: no vertex); contradictory
// faces are empty, with and without full rank.
TEST(PolytopeVertices, UnboundedAndEmptyAreReported) {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  box(Eigen::Vector3d(1.0, 1.0, 1.0), A, b);
  const HPolytopeVertices ray = h_polytope_vertices(A.topRows(5), b.head(5));  // y₃ ≥ −1 only
  EXPECT_EQ(ray.status, HPolytopeStatus::kUnbounded);
  EXPECT_EQ(ray.vertices.size(), 4u);  // the bottom face's corners

  Eigen::MatrixXd A2(4, 3);
  A2 << 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0;
  const HPolytopeVertices line = h_polytope_vertices(A2, Eigen::VectorXd::Ones(4));
  EXPECT_EQ(line.status, HPolytopeStatus::kUnbounded);
  EXPECT_TRUE(line.vertices.empty());

  Eigen::VectorXd bad = b;
  bad[0] = -2.0;  // y₁ ≤ −2 and −y₁ ≤ 1
  EXPECT_EQ(h_polytope_vertices(A, bad).status, HPolytopeStatus::kEmpty);
  Eigen::VectorXd bad2 = Eigen::VectorXd::Ones(4);
  bad2[0] = -2.0;
  EXPECT_EQ(h_polytope_vertices(A2, bad2).status, HPolytopeStatus::kEmpty);
}

TEST(PolytopeVertices, BadInputThrows) {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  box(Eigen::Vector3d(1.0, 1.0, 1.0), A, b);
  EXPECT_THROW(h_polytope_vertices(A, b.head(5)), std::invalid_argument);
  Eigen::MatrixXd nan = A;
  nan(2, 1) = std::nan("");
  EXPECT_THROW(h_polytope_vertices(nan, b), std::invalid_argument);
  Eigen::MatrixXd zero_row = A;
  zero_row.row(3).setZero();
  EXPECT_THROW(h_polytope_vertices(zero_row, b), std::invalid_argument);
  EXPECT_THROW(h_polytope_vertices(Eigen::MatrixXd::Ones(40, 9), Eigen::VectorXd::Ones(40)), std::invalid_argument);
  EXPECT_THROW(project_vertices({Eigen::Vector3d(1, 2, 3)}, {0, 3}), std::invalid_argument);
  EXPECT_THROW(project_vertices({Eigen::Vector3d(1, 2, 3)}, {1, 1}), std::invalid_argument);
}

// A 7-joint arm with a 6-D task: random J (full rank), SPD Kc, limits.
struct Arm7 {
  TaskJacobian J;
  TaskMatrix Kc;
  JointVector limits;
};

Arm7 random_arm(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Arm7 a;
  a.J = TaskJacobian(6, 7);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 7; ++c) a.J(r, c) = u(rng);
  }
  Eigen::MatrixXd G(6, 6);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) G(r, c) = u(rng);
  }
  a.Kc = TaskMatrix(G * G.transpose() + 0.5 * Eigen::MatrixXd::Identity(6, 6));
  a.limits = JointVector(7);
  for (int i = 0; i < 7; ++i) a.limits[i] = 5.0 + 50.0 * (u(rng) + 1.0);
  return a;
}

// Independent support function of the SFP {y : |B y|∞ ≤ 1}, B (7 x 6) of
// rank 6 with left kernel w (wᵀB = 0): y = B⁺z for z in the box with wᵀz = 0,
// so h(c) = max {gᵀz : |z|∞ ≤ 1, wᵀz = 0}, g = B⁺ᵀc, whose dual is
// min_μ ‖g − μ w‖₁; that convex piecewise-linear function has its minimum
// at a breakpoint μ = gᵢ/wᵢ.
double sfp_support_closed_form(const Eigen::MatrixXd& B, const Eigen::VectorXd& c) {
  const Eigen::MatrixXd Bp = B.completeOrthogonalDecomposition().pseudoInverse();  // 6 x 7
  const Eigen::VectorXd g = Bp.transpose() * c;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(B.transpose());
  const Eigen::VectorXd w = lu.kernel().col(0);
  double best = 1e300;
  for (int i = 0; i < w.size(); ++i) {
    if (std::abs(w[i]) < 1e-12) continue;
    best = std::min(best, (g - (g[i] / w[i]) * w).cwiseAbs().sum());
  }
  return best;
}

// Property: the projected SFP on xy, xz and yz has, along 180 in-plane
// directions, the support of the closed form above, for 5 random arms.
TEST(SfpProjection, SupportMatchesTheOneRedundancyClosedForm) {
  std::mt19937 rng(23);
  for (int arm = 0; arm < 5; ++arm) {
    const Arm7 a = random_arm(rng);
    const HPolytopeVertices P = sfp_vertices(a.J, a.Kc, a.limits);
    ASSERT_EQ(P.status, HPolytopeStatus::kOk);
    Eigen::MatrixXd B = a.J.transpose() * a.Kc;
    for (int i = 0; i < 7; ++i) B.row(i) /= a.limits[i];
    for (const std::array<int, 2> axes : {std::array<int, 2>{0, 1}, {0, 2}, {1, 2}}) {
      const std::vector<Eigen::Vector2d> poly = project_vertices(P.vertices, axes);
      ASSERT_GE(poly.size(), 3u);
      for (int d = 0; d < 180; ++d) {
        const Eigen::Vector2d u(std::cos(d * M_PI / 90.0), std::sin(d * M_PI / 90.0));
        Eigen::VectorXd c = Eigen::VectorXd::Zero(6);
        c[axes[0]] = u.x();
        c[axes[1]] = u.y();
        const double expected = sfp_support_closed_form(B, c);
        EXPECT_NEAR(support(poly, u), expected, 1e-9 * expected) << "arm " << arm << " plane " << axes[0] << axes[1];
      }
    }
    EXPECT_NEAR(max_coordinate(P.vertices, 1), sfp_support_closed_form(B, Eigen::VectorXd::Unit(6, 1)), 1e-12);
  }
}

// Brute force: every projected point of 20000 random feasible δx (random
// directions scaled into the SFP, the boundary included) lies in the
// polygon; every polygon vertex is the image of a feasible 6-D point (a
// vertex with |Wτ Jᵀ Kc v|∞ = 1); and the polygon contains the plane
// section's points (the section is a subset of the projection).
TEST(SfpProjection, BruteForceSamplesAndVerticesAgree) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s01(0.0, 1.0);
  const Arm7 a = random_arm(rng);
  const HPolytopeVertices P = sfp_vertices(a.J, a.Kc, a.limits);
  ASSERT_EQ(P.status, HPolytopeStatus::kOk);
  Eigen::MatrixXd B = a.J.transpose() * a.Kc;
  for (int i = 0; i < 7; ++i) B.row(i) /= a.limits[i];
  for (std::size_t k = 0; k < P.vertices.size(); ++k) {
    const Eigen::VectorXd& v = P.vertices[k];
    EXPECT_NEAR((B * v).cwiseAbs().maxCoeff(), 1.0, 1e-9);
    // Each active code 2i (+) / 2i+1 (−) is a joint at its limit with that sign.
    EXPECT_GE(P.active[k].size(), 6u);
    for (int code : P.active[k]) EXPECT_NEAR((B * v)[code / 2], code % 2 ? -1.0 : 1.0, 1e-9);
  }
  for (const std::array<int, 2> axes : {std::array<int, 2>{0, 1}, {0, 2}, {1, 2}}) {
    const std::vector<Eigen::Vector2d> poly = project_vertices(P.vertices, axes);
    const double size = std::sqrt(std::abs(polygon_area(poly)));
    for (const Eigen::Vector2d& pv : poly) {
      bool found = false;
      for (const Eigen::VectorXd& v : P.vertices) {
        if (std::abs(v[axes[0]] - pv.x()) + std::abs(v[axes[1]] - pv.y()) < 1e-12 * size &&
            (B * v).cwiseAbs().maxCoeff() <= 1.0 + 1e-9) {
          found = true;
        }
      }
      EXPECT_TRUE(found) << "polygon vertex (" << pv.transpose() << ") is not the image of a feasible point";
    }
    for (int t = 0; t < 20000; ++t) {
      Eigen::VectorXd y(6);
      for (int i = 0; i < 6; ++i) y[i] = u(rng);
      y /= (B * y).cwiseAbs().maxCoeff();  // on the boundary
      if (t % 2) y *= s01(rng);            // and inside
      ASSERT_TRUE(inside(poly, Eigen::Vector2d(y[axes[0]], y[axes[1]]), 1e-9 * size)) << "sample " << t;
      Eigen::VectorXd sec = Eigen::VectorXd::Zero(6);  // the section through the plane
      sec[axes[0]] = y[axes[0]];
      sec[axes[1]] = y[axes[1]];
      sec /= (B * sec).cwiseAbs().maxCoeff();
      ASSERT_TRUE(inside(poly, Eigen::Vector2d(sec[axes[0]], sec[axes[1]]), 1e-9 * size));
    }
  }
}

// Property: at a singular pose (here J with two equal rows: rank 5 for a
// 6-D task) Jᵀ Kc has a kernel, so the SFP contains a line: unbounded.
// Bad sizes and limits throw.
TEST(SfpProjection, SingularArmIsUnboundedAndBadInputThrows) {
  std::mt19937 rng(41);
  Arm7 a = random_arm(rng);
  a.J.row(5) = a.J.row(4);  // rank 5: a task direction no joint moves independently
  EXPECT_EQ(sfp_vertices(a.J, a.Kc, a.limits).status, HPolytopeStatus::kUnbounded);
  const Arm7 b = random_arm(rng);
  EXPECT_THROW(sfp_vertices(b.J, TaskMatrix(b.Kc.topLeftCorner(5, 5)), b.limits), std::invalid_argument);
  JointVector zero = b.limits;
  zero[2] = 0.0;
  EXPECT_THROW(sfp_vertices(b.J, b.Kc, zero), std::invalid_argument);
}

// Property: a joint whose torque no δx changes (a zero column of J) is left
// out of the enumeration, and the active codes still name the real joints:
// here joint 1 (0-based 0) is idle, so no code is 0 or 1.
TEST(SfpProjection, IdleJointKeepsTheJointCodes) {
  std::mt19937 rng(47);
  Arm7 a = random_arm(rng);
  a.J.col(0).setZero();  // rank stays 6 with the other six columns
  const HPolytopeVertices P = sfp_vertices(a.J, a.Kc, a.limits);
  ASSERT_EQ(P.status, HPolytopeStatus::kOk);
  Eigen::MatrixXd B = a.J.transpose() * a.Kc;
  for (int i = 0; i < 7; ++i) B.row(i) /= a.limits[i];
  for (std::size_t k = 0; k < P.vertices.size(); ++k) {
    for (int code : P.active[k]) {
      EXPECT_GE(code, 2);
      EXPECT_NEAR((B * P.vertices[k])[code / 2], code % 2 ? -1.0 : 1.0, 1e-9);
    }
  }
  // Six joints for six coordinates: the SFP is the parallelotope B₆⁻¹[−1, 1]⁶, 2⁶ vertices.
  EXPECT_EQ(P.vertices.size(), 64u);
}

// The hull helper itself: collinear and repeated points are dropped, order is
// counter-clockwise.
TEST(ConvexHull2d, DropsInteriorCollinearAndRepeatedPoints) {
  const std::vector<Eigen::Vector2d> pts = {{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}, {2, 2}, {0, 1}};
  const std::vector<Eigen::Vector2d> hull = convex_hull_2d(pts);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(polygon_area(hull), 4.0, 1e-15);
  EXPECT_EQ(convex_hull_2d({{1, 1}, {1, 1}}).size(), 1u);
  EXPECT_EQ(convex_hull_2d({{0, 0}, {1, 1}, {3, 3}}).size(), 2u);
}

}  // namespace
}  // namespace stiffrt::core
