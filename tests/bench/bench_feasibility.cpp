// Stiffness feasibility benchmarks (targets from issue 3): SFE alone (7-DOF),
// 2-D SFR with 720 directions (paper 2-link and 4-link; target ≤ 2 ms), 3-D
// translational SFR of the LWR-like arm with 1000 directions (≤ 20 ms), 7-DOF
// force polytope (≤ 50 µs), and the other per-tick pieces.
#include <benchmark/benchmark.h>

#include "stiffrt/core/feasibility/force_polytope.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/control/nullspace.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/workspace.hpp"
// The in-code test models (paper arms, LWR-like arm) are compiled in here so
// the benchmarks use exactly the arms the tests use.
#include "../core/feasibility_planar_arm.hpp"
#include "../core/test_models.cpp"  // NOLINT(bugprone-suspicious-include)

using namespace stiffrt::core;

namespace {

using stiffrt::test::paper_kc;

using stiffrt::test::lwr4_like_bent_pose;
using stiffrt::test::lwr4_like_kc6;

struct Lwr {
  RobotModel model = stiffrt::test::make_lwr4_like();
  Workspace ws{model};
  Lwr() {
    forward_kinematics(model, lwr4_like_bent_pose(), ws);
    task_jacobian(model, ws);
  }
};

SfrOptions incremental_options(double step) {
  SfrOptions o;
  o.mode = SfrMarchMode::kFixedStep;
  o.step_m = step;
  return o;
}

void BM_Sfe7Dof6D(benchmark::State& state) {
  Lwr a;
  const JointVector w = torque_scaling(a.model.torque_limits());
  const TaskMatrix Kc = lwr4_like_kc6();
  SfeWorkspace sws(7, 6);
  SfeAxes ax;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sfe_axes(a.ws.J, Kc, w, sws, ax));
    benchmark::DoNotOptimize(ax.semi_axes_m.data());
  }
}
BENCHMARK(BM_Sfe7Dof6D);

void BM_SfeSigma7Dof6D(benchmark::State& state) {
  Lwr a;
  const JointVector w = torque_scaling(a.model.torque_limits());
  TaskMatrix A;
  sfe_matrix(a.ws.J, lwr4_like_kc6(), w, A);
  const TaskVector d = TaskVector::Ones(6);
  double s = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sfe_matrix(a.ws.J, lwr4_like_kc6(), w, A));
    benchmark::DoNotOptimize(sfe_sigma(A, d, s));
  }
}
BENCHMARK(BM_SfeSigma7Dof6D);

void BM_SigmaCostGradient7Dof6D(benchmark::State& state) {
  Lwr a;
  const JointVector w = torque_scaling(a.model.torque_limits());
  SigmaCost cost;
  cost.count = 1;
  cost.directions[0] = TaskVector::Zero(6);
  cost.directions[0][1] = 1.0;
  cost.weights[0] = 1.0;
  double V = 0.0;
  JointVector g(7);
  const TaskMatrix Kc = lwr4_like_kc6();
  for (auto _ : state) benchmark::DoNotOptimize(sigma_cost_gradient(a.model, lwr4_like_bent_pose(), Kc, w, cost, a.ws, V, g));
}
BENCHMARK(BM_SigmaCostGradient7Dof6D);

void BM_NullspaceProjector7Dof6D(benchmark::State& state) {
  Lwr a;
  mass_matrix(a.model, lwr4_like_bent_pose(), a.ws);
  NullspaceWorkspace nws(7, 6);
  JointMatrix N(7, 7);
  for (auto _ : state) benchmark::DoNotOptimize(nullspace_projector(a.ws.J, a.ws.M, nws, N));
}
BENCHMARK(BM_NullspaceProjector7Dof6D);

void BM_PredictedSfrMargin7Dof6D(benchmark::State& state) {
  Lwr a;
  const JointVector lim = a.model.torque_limits();
  const JointVector tau = JointVector::Zero(7);
  const TaskVector d = TaskVector::Ones(6);
  SfrMargin mg;
  for (auto _ : state) benchmark::DoNotOptimize(predicted_sfr_margin(a.ws.J, lwr4_like_kc6(), lim, tau, d, nullptr, nullptr, mg));
}
BENCHMARK(BM_PredictedSfrMargin7Dof6D);

// As the controller calls it: with the load term (∂(Jᵀ f)/∂q and J̃).
void BM_PredictedSfrMarginLoad7Dof6D(benchmark::State& state) {
  Lwr a;
  mass_matrix(a.model, lwr4_like_bent_pose(), a.ws);
  NullspaceWorkspace nws(7, 6);
  dynamically_consistent_inverse(a.ws.J, a.ws.M, nws);
  TaskVector f = TaskVector::Zero(6);
  f[1] = 50.0;
  jacobian_transpose_force_derivative(a.model, f, a.ws);
  const JointVector lim = a.model.torque_limits();
  const JointVector tau = a.ws.J.transpose() * f;
  const TaskVector d = TaskVector::Ones(6);
  const TaskMatrix Kc = lwr4_like_kc6();
  SfrMargin mg;
  for (auto _ : state) {
    benchmark::DoNotOptimize(predicted_sfr_margin(a.ws.J, Kc, lim, tau, d, &a.ws.dJtf_dq, &nws.J_tilde, mg));
  }
}
BENCHMARK(BM_PredictedSfrMarginLoad7Dof6D);

// Force polytope of the 7-DOF arm in its 3-D translational section (pure forces).
void BM_ForcePolytope7Dof3D(benchmark::State& state) {
  Lwr a;
  const JointVector lim = a.model.torque_limits();
  const std::vector<int> axes{0, 1, 2};
  for (auto _ : state) benchmark::DoNotOptimize(force_polytope(a.ws.J, lim, axes).measure);
}
BENCHMARK(BM_ForcePolytope7Dof3D)->Unit(benchmark::kMicrosecond);

void BM_SfpPolytope4Link2D(benchmark::State& state) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  Workspace ws(model);
  JointVector q(4);
  q << 0.3, 0.6, 0.5, 0.7;
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  for (auto _ : state) benchmark::DoNotOptimize(sfp_polytope(ws.J, paper_kc(), model.torque_limits()).measure);
}
BENCHMARK(BM_SfpPolytope4Link2D)->Unit(benchmark::kMicrosecond);

// 2-D SFR, 720 directions. Arg 0: the default (bracketed) march; Arg 1:
// eq. (3) incremental with a fixed 1e-4 m step.
void sfr_plane(benchmark::State& state, const RobotModel& model, const JointVector& q) {
  const SfrOptions o = state.range(0) == 0 ? SfrOptions{} : incremental_options(1e-4);
  for (auto _ : state) benchmark::DoNotOptimize(sfr_region_plane(model, q, paper_kc(), 720, {0, 1}, o).measure);
}
void BM_SfrPlane2Link720(benchmark::State& state) {
  JointVector q(2);
  q << 10.0 * M_PI / 180, 110.0 * M_PI / 180;
  sfr_plane(state, stiffrt::test::make_paper_2link(), q);
}
BENCHMARK(BM_SfrPlane2Link720)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
void BM_SfrPlane4Link720(benchmark::State& state) {
  JointVector q(4);
  q << 0.3, 0.6, 0.5, 0.7;
  sfr_plane(state, stiffrt::test::make_paper_4link(), q);
}
BENCHMARK(BM_SfrPlane4Link720)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// 3-D translational SFR of the LWR-like arm, 1000 Fibonacci directions: Arg 0
// with the 3-D position task (Kc 3 x 3), Arg 1 as the translational section of
// the 6-D task (orientation held).
void BM_Sfr3d7Dof1000(benchmark::State& state) {
  RobotModel model = stiffrt::test::make_lwr4_like();
  TaskMatrix Kc = lwr4_like_kc6();
  if (state.range(0) == 0) {
    model.task = TaskSpace::kPosition3D;
    Kc = TaskMatrix::Identity(3, 3) * 3000.0;
  }
  const SfrOptions o;  // the default (bracketed) march
  for (auto _ : state) benchmark::DoNotOptimize(sfr_region_3d(model, lwr4_like_bent_pose(), Kc, 1000, {0, 1, 2}, o).measure);
}
BENCHMARK(BM_Sfr3d7Dof1000)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
