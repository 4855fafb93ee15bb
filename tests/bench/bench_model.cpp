// Per-tick model quantities of kuka_lwr4.urdf: ours against orocos-KDL on the
// same file, in the same binary. Poses cycle through 64 seeded random ones.
// Run from a Release build:
//   build/release/tests/bench/bench_model --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// KDL has no ∂(Jᵀf)/∂q; its row is the cheapest way to get it from KDL: a
// forward difference of Jᵀ(q) f, i.e. n + 1 Jacobians (and less accurate).
#include <benchmark/benchmark.h>

#include <array>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <stdexcept>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace {

using namespace stiffrt::core;

const std::string kUrdf = STIFFRT_CONFIG_DIR "/robots/kuka_lwr4.urdf";
constexpr int kPoses = 64;

struct Fixture {
  RobotModel model = load_robot_model(kUrdf);
  Workspace ws{model};
  std::array<JointVector, kPoses> q{};
  TaskVector f;

  KDL::Chain chain;
  std::array<KDL::JntArray, kPoses> kq{};

  Fixture() {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    const int n = model.dof();
    for (int p = 0; p < kPoses; ++p) {
      q[p].resize(n);
      kq[p].resize(n);
      for (int i = 0; i < n; ++i) q[p][i] = kq[p](i) = u(rng);
    }
    f.resize(model.task_dim());
    for (int i = 0; i < f.size(); ++i) f[i] = u(rng) * 10.0;
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(kUrdf, tree) || !tree.getChain("lwr_base", "lwr_flange", chain)) {
      throw std::runtime_error("KDL could not read " + kUrdf);
    }
  }
};

Fixture& fixture() {
  static Fixture fx;
  return fx;
}

// Registers the benchmark `name`: body(fx, q) once an iteration, the poses in
// turn. The per-tick work is in body; this loop is the same for every row.
template <typename Body>
void register_ours(const char* name, Body body) {
  benchmark::RegisterBenchmark(name, [body](benchmark::State& state) {
    Fixture& fx = fixture();
    int p = 0;
    for (auto _ : state) {
      body(fx, fx.q[p]);
      p = (p + 1) % kPoses;
    }
  });
}

// --- KDL --------------------------------------------------------------------

struct KdlSolvers {
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac;
  KDL::ChainDynParam dyn;
  KDL::Frame F;
  KDL::Jacobian J, J2;
  KDL::JntSpaceInertiaMatrix M;
  KDL::JntArray g, q2;
  Eigen::MatrixXd dJtf;
  Eigen::VectorXd f;
  explicit KdlSolvers(Fixture& fx)
      : fk(fx.chain), jac(fx.chain), dyn(fx.chain, KDL::Vector(0, 0, -9.81)), J(fx.model.dof()), J2(fx.model.dof()),
        M(fx.model.dof()), g(fx.model.dof()), q2(fx.model.dof()), dJtf(fx.model.dof(), fx.model.dof()), f(fx.f) {}

  // Forward difference of Jᵀ(q) f: n + 1 Jacobians.
  void jtf_derivative(const KDL::JntArray& q) {
    constexpr double kStep = 1e-7;
    jac.JntToJac(q, J);
    const Eigen::VectorXd base = J.data.transpose() * f;
    for (unsigned i = 0; i < q.rows(); ++i) {
      q2 = q;
      q2(i) += kStep;
      jac.JntToJac(q2, J2);
      dJtf.col(i) = (J2.data.transpose() * f - base) / kStep;
    }
  }
};

// As register_ours, for KDL: body(solvers, q) with KDL's joint arrays.
template <typename Body>
void register_kdl(const char* name, Body body) {
  benchmark::RegisterBenchmark(name, [body](benchmark::State& state) {
    Fixture& fx = fixture();
    KdlSolvers s(fx);
    int p = 0;
    for (auto _ : state) {
      body(s, fx.kq[p]);
      p = (p + 1) % kPoses;
    }
  });
}

// The rows, in this order (KDL below ours).
const bool kRegistered = [] {
  using Q = const JointVector&;
  register_ours("BM_Ours_FkJacobian", [](Fixture& fx, Q q) {
    forward_kinematics(fx.model, q, fx.ws);
    task_jacobian(fx.model, fx.ws);
    benchmark::DoNotOptimize(fx.ws.J.data());
  });
  // FK included: the derivative needs it, so this is what a tick pays for it alone.
  register_ours("BM_Ours_JtfDerivative", [](Fixture& fx, Q q) {
    forward_kinematics(fx.model, q, fx.ws);
    jacobian_transpose_force_derivative(fx.model, fx.f, fx.ws);
    benchmark::DoNotOptimize(fx.ws.dJtf_dq.data());
  });
  register_ours("BM_Ours_MassMatrix", [](Fixture& fx, Q q) {
    mass_matrix(fx.model, q, fx.ws);
    benchmark::DoNotOptimize(fx.ws.M.data());
  });
  register_ours("BM_Ours_Gravity", [](Fixture& fx, Q q) {
    gravity_torque(fx.model, q, fx.ws);
    benchmark::DoNotOptimize(fx.ws.g.data());
  });
  register_ours("BM_Ours_All", [](Fixture& fx, Q q) {
    forward_kinematics(fx.model, q, fx.ws);
    task_jacobian(fx.model, fx.ws);
    jacobian_transpose_force_derivative(fx.model, fx.f, fx.ws);
    mass_matrix(fx.model, q, fx.ws);
    gravity_torque(fx.model, q, fx.ws);
    benchmark::DoNotOptimize(fx.ws.J.data());
    benchmark::DoNotOptimize(fx.ws.dJtf_dq.data());
    benchmark::DoNotOptimize(fx.ws.M.data());
    benchmark::DoNotOptimize(fx.ws.g.data());
  });
  using K = const KDL::JntArray&;
  register_kdl("BM_Kdl_FkJacobian", [](KdlSolvers& s, K q) {
    s.fk.JntToCart(q, s.F);
    s.jac.JntToJac(q, s.J);
    benchmark::DoNotOptimize(s.J.data.data());
    benchmark::DoNotOptimize(&s.F);
  });
  register_kdl("BM_Kdl_JtfDerivativeFiniteDiff", [](KdlSolvers& s, K q) {
    s.jtf_derivative(q);
    benchmark::DoNotOptimize(s.dJtf.data());
  });
  register_kdl("BM_Kdl_MassMatrix", [](KdlSolvers& s, K q) {
    s.dyn.JntToMass(q, s.M);
    benchmark::DoNotOptimize(s.M.data.data());
  });
  register_kdl("BM_Kdl_Gravity", [](KdlSolvers& s, K q) {
    s.dyn.JntToGravity(q, s.g);
    benchmark::DoNotOptimize(s.g.data.data());
  });
  register_kdl("BM_Kdl_All", [](KdlSolvers& s, K q) {
    s.fk.JntToCart(q, s.F);
    s.jtf_derivative(q);  // includes J at q
    s.dyn.JntToMass(q, s.M);
    s.dyn.JntToGravity(q, s.g);
    benchmark::DoNotOptimize(&s.F);
    benchmark::DoNotOptimize(s.J.data.data());
    benchmark::DoNotOptimize(s.dJtf.data());
    benchmark::DoNotOptimize(s.M.data.data());
    benchmark::DoNotOptimize(s.g.data.data());
  });
  return true;
}();

}  // namespace
