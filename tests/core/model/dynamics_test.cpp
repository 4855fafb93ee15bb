// Dynamics checked against constructions that share no code with the
// algorithms: link Jacobians by finite differences of FK, the potential energy
// gradient, Christoffel symbols of M by finite differences, and RNEA vs CRBA.
#include "stiffrt/core/model/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <random>

#include "stiffrt/core/model/kinematics.hpp"
#include "test_models.hpp"

namespace stiffrt::test {
namespace {

using core::JointMatrix;
using core::JointVector;
using core::RobotModel;
using core::Workspace;

constexpr int kPosesPerModel = 8;
constexpr double kStep = 1e-6;

Eigen::Vector3d log_map(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Vector3d com_world(const RobotModel& model, const Workspace& ws, int k) {
  return ws.X_W_link[static_cast<std::size_t>(k)] * model.links[static_cast<std::size_t>(k)].com_m;
}

// Linear (rows 0–2) and angular (rows 3–5) Jacobian of link k's COM, by
// central differences of FK.
Eigen::Matrix<double, 6, Eigen::Dynamic> fd_com_jacobian(const RobotModel& model, const JointVector& q, int k) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.dof());
  Workspace ws(model);
  for (int i = 0; i < model.dof(); ++i) {
    JointVector qp = q;
    JointVector qm = q;
    qp[i] += kStep;
    qm[i] -= kStep;
    core::forward_kinematics(model, qp, ws);
    const Eigen::Vector3d cp = com_world(model, ws, k);
    const Eigen::Matrix3d Rp = ws.X_W_link[static_cast<std::size_t>(k)].linear();
    core::forward_kinematics(model, qm, ws);
    const Eigen::Vector3d cm = com_world(model, ws, k);
    const Eigen::Matrix3d Rm = ws.X_W_link[static_cast<std::size_t>(k)].linear();
    J.col(i).head<3>() = (cp - cm) / (2 * kStep);
    J.col(i).tail<3>() = log_map(Rp * Rm.transpose()) / (2 * kStep);
  }
  return J;
}

double potential_energy(const RobotModel& model, const JointVector& q) {
  Workspace ws(model);
  core::forward_kinematics(model, q, ws);
  double U = 0.0;
  for (int k = 0; k < model.dof(); ++k) {
    U -= model.links[static_cast<std::size_t>(k)].mass_kg * model.gravity_W.dot(com_world(model, ws, k));
  }
  return U;
}

JointMatrix mass_at(const RobotModel& model, const JointVector& q) {
  Workspace ws(model);
  core::mass_matrix(model, q, ws);
  return ws.M;
}

// ∂M/∂q_i by central differences.
JointMatrix fd_dM(const RobotModel& model, const JointVector& q, int i) {
  JointVector qp = q;
  JointVector qm = q;
  qp[i] += kStep;
  qm[i] -= kStep;
  return (mass_at(model, qp) - mass_at(model, qm)) / (2 * kStep);
}

double scale_of(const JointMatrix& M) { return 1.0 + M.cwiseAbs().maxCoeff(); }

class DynamicsAllModels : public ::testing::TestWithParam<int> {
 protected:
  std::vector<RobotModel> models() const { return models_of(static_cast<ModelGroup>(GetParam())); }
};

// M is symmetric positive definite and equals Σ_k (Jv,kᵀ m_k Jv,k +
// Jω,kᵀ R_k I_k R_kᵀ Jω,k) over the link-COM Jacobians (taken by FD of FK).
TEST_P(DynamicsAllModels, MassMatrixIsSpdAndEqualsSumOverLinkJacobians) {
  int index = 0;
  for (const RobotModel& mdl : models()) {
    SCOPED_TRACE(mdl.name);
    ++index;
    std::mt19937 rng(21u + static_cast<unsigned>(100 * GetParam() + index));
    Workspace ws(mdl);
    for (int pose = 0; pose < kPosesPerModel; ++pose) {
      const JointVector q = random_q(mdl, rng);
      core::mass_matrix(mdl, q, ws);
      const JointMatrix M = ws.M;
      ASSERT_EQ(M.rows(), mdl.dof());
      EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * scale_of(M));
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0) << mdl.name;

      core::forward_kinematics(mdl, q, ws);
      JointMatrix M_ref = JointMatrix::Zero(mdl.dof(), mdl.dof());
      for (int k = 0; k < mdl.dof(); ++k) {
        const auto& link = mdl.links[static_cast<std::size_t>(k)];
        const Eigen::Matrix<double, 6, Eigen::Dynamic> Jk = fd_com_jacobian(mdl, q, k);
        const Eigen::Matrix3d R = ws.X_W_link[static_cast<std::size_t>(k)].linear();
        const Eigen::Matrix3d I_W = R * link.inertia_com_kgm2 * R.transpose();
        M_ref += link.mass_kg * Jk.topRows<3>().transpose() * Jk.topRows<3>() +
                 Jk.bottomRows<3>().transpose() * I_W * Jk.bottomRows<3>();
      }
      EXPECT_LT((M - M_ref).cwiseAbs().maxCoeff(), 1e-7 * scale_of(M)) << mdl.name << " pose " << pose << "\n"
                                                                       << M << "\n\n"
                                                                       << M_ref;
    }
  }
}

// g is the gradient of U(q) = −Σ m_k gᵀ p_com,k, and equals RNEA at rest.
TEST_P(DynamicsAllModels, GravityIsGradientOfPotentialEnergy) {
  int index = 0;
  for (const RobotModel& mdl : models()) {
    SCOPED_TRACE(mdl.name);
    ++index;
    std::mt19937 rng(31u + static_cast<unsigned>(100 * GetParam() + index));
    Workspace ws(mdl);
    const JointVector zero = JointVector::Zero(mdl.dof());
    for (int pose = 0; pose < kPosesPerModel; ++pose) {
      const JointVector q = random_q(mdl, rng);
      core::gravity_torque(mdl, q, ws);
      const JointVector g = ws.g;
      JointVector g_ref(mdl.dof());
      for (int i = 0; i < mdl.dof(); ++i) {
        JointVector qp = q;
        JointVector qm = q;
        qp[i] += kStep;
        qm[i] -= kStep;
        g_ref[i] = (potential_energy(mdl, qp) - potential_energy(mdl, qm)) / (2 * kStep);
      }
      EXPECT_LT((g - g_ref).norm(), 1e-6 * (1.0 + g_ref.norm())) << mdl.name << "\n"
                                                                 << g.transpose() << "\n"
                                                                 << g_ref.transpose();
      core::inverse_dynamics(mdl, q, zero, zero, ws);
      EXPECT_LT((ws.tau - g).norm(), 1e-12 * (1.0 + g.norm())) << mdl.name;
    }
  }
}

// c = C(q, q̇) q̇ matches the Christoffel form
// c_k = Σ_ij (∂M_kj/∂q_i − ½ ∂M_ij/∂q_k) q̇_i q̇_j with ∂M by FD, and the
// energy balance q̇ᵀ Ṁ q̇ = 2 q̇ᵀ c (skew symmetry of Ṁ − 2C).
TEST_P(DynamicsAllModels, CoriolisMatchesChristoffelSymbolsOfM) {
  int index = 0;
  for (const RobotModel& mdl : models()) {
    SCOPED_TRACE(mdl.name);
    ++index;
    const int n = mdl.dof();
    std::mt19937 rng(41u + static_cast<unsigned>(100 * GetParam() + index));
    Workspace ws(mdl);
    for (int pose = 0; pose < kPosesPerModel; ++pose) {
      const JointVector q = random_q(mdl, rng);
      const JointVector qd = random_joint_vector(n, 2.0, rng);
      core::coriolis_torque(mdl, q, qd, ws);
      const JointVector c = ws.c;
      std::vector<JointMatrix> dM;
      for (int i = 0; i < n; ++i) dM.push_back(fd_dM(mdl, q, i));
      JointVector c_ref = JointVector::Zero(n);
      for (int k = 0; k < n; ++k) {
        for (int i = 0; i < n; ++i) {
          for (int j = 0; j < n; ++j) {
            c_ref[k] +=
                (dM[static_cast<std::size_t>(i)](k, j) - 0.5 * dM[static_cast<std::size_t>(k)](i, j)) * qd[i] * qd[j];
          }
        }
      }
      const double tol = 1e-6 * (1.0 + c_ref.norm());
      EXPECT_LT((c - c_ref).norm(), tol) << mdl.name << "\n" << c.transpose() << "\n" << c_ref.transpose();

      JointMatrix Mdot = JointMatrix::Zero(n, n);
      for (int i = 0; i < n; ++i) Mdot += dM[static_cast<std::size_t>(i)] * qd[i];
      EXPECT_NEAR(qd.dot(Mdot * qd), 2.0 * qd.dot(c), tol) << mdl.name;
    }
  }
}

// Full RNEA equals the sum of its parts: τ = M q̈ + c + g.
TEST_P(DynamicsAllModels, InverseDynamicsEqualsMqddPlusCPlusG) {
  int index = 0;
  for (const RobotModel& mdl : models()) {
    SCOPED_TRACE(mdl.name);
    ++index;
    const int n = mdl.dof();
    std::mt19937 rng(51u + static_cast<unsigned>(100 * GetParam() + index));
    Workspace ws(mdl);
    for (int pose = 0; pose < kPosesPerModel; ++pose) {
      const JointVector q = random_q(mdl, rng);
      const JointVector qd = random_joint_vector(n, 2.0, rng);
      const JointVector qdd = random_joint_vector(n, 5.0, rng);
      core::mass_matrix(mdl, q, ws);
      const JointMatrix M = ws.M;
      core::gravity_torque(mdl, q, ws);
      const JointVector g = ws.g;
      core::coriolis_torque(mdl, q, qd, ws);
      const JointVector c = ws.c;
      core::inverse_dynamics(mdl, q, qd, qdd, ws);
      const JointVector expected = M * qdd + c + g;
      EXPECT_LT((ws.tau - expected).norm(), 1e-11 * (1.0 + expected.norm())) << mdl.name;
    }
  }
}

// update_all gives exactly what the separate calls give.
TEST_P(DynamicsAllModels, UpdateAllEqualsSeparateCalls) {
  int index = 0;
  for (const RobotModel& mdl : models()) {
    SCOPED_TRACE(mdl.name);
    ++index;
    std::mt19937 rng(61u + static_cast<unsigned>(100 * GetParam() + index));
    const JointVector q = random_q(mdl, rng);
    core::TaskVector f = core::TaskVector::Constant(mdl.task_dim(), 3.0);
    Workspace a(mdl);
    Workspace b(mdl);
    core::update_all(mdl, q, f, a);
    core::forward_kinematics(mdl, q, b);
    core::task_jacobian(mdl, b);
    core::jacobian_transpose_force_derivative(mdl, f, b);
    EXPECT_EQ(a.J, b.J);
    EXPECT_EQ(a.dJtf_dq, b.dJtf_dq);
    EXPECT_EQ(a.x, b.x);
    core::mass_matrix(mdl, q, b);
    core::gravity_torque(mdl, q, b);
    EXPECT_EQ(a.M, b.M);
    EXPECT_EQ(a.g, b.g);
  }
}

INSTANTIATE_TEST_SUITE_P(AllTestModels, DynamicsAllModels, ::testing::Range(0, kModelGroupCount),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(group_name(static_cast<ModelGroup>(info.param)));
                         });

}  // namespace
}  // namespace stiffrt::test
