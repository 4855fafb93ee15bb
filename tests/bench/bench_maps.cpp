// Capability-map benchmarks (issue 23): the cost of one map point and its
// parts, on the arms scripts/bench-map maps (the paper's 4-link arm, planar
// task; the LWR 4, 6-D pose task), so that points per second there can be
// read against the per-point work here:
//   BM_InverseKinematics  the IK from the default seeds (core/maps),
//   BM_SigmaAlongPush     σ of eq. (8) at the reached posture,
//   BM_SfrMarchAlongPush  the SFR march along the push (eq. 3, the default march),
//   BM_NullspaceClimb     the nullspace optimisation of eq. (9)–(11),
//   BM_CapabilityPoint    all of it (capability_at: IK, σ, march, climb, march).
// Each benchmark cycles over the same fixed points (all reachable), so the
// parts add up to about the whole. Release build; figures in
// docs/capability-maps.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stiffrt/core/control/nullspace_optimizer.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/maps/capability_map.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/core/model/workspace.hpp"

using namespace stiffrt::core;

namespace {

// The seeds stiffrt.capability_map uses without `seeds` (the middle of the
// ranges and 8 Halton postures).
constexpr int kSeedCount = 8;

struct MapCase {
  RobotModel model;
  CapabilitySettings settings;
  std::vector<TaskTarget> points;
  std::vector<JointVector> reached;  // q_initial of each point
};

// The 4-link arm: bench-map's Kc and push, points on a ring inside the reach.
MapCase four_link() {
  MapCase c;
  c.model = load_robot_model(std::string(STIFFRT_CONFIG_DIR) + "/robots/paper_4link.yaml");
  c.settings.Kc = TaskMatrix(2, 2);
  c.settings.Kc << 1000.0, 200.0, 200.0, 2000.0;
  c.settings.push = TaskVector(2);
  c.settings.push << 1.0, 0.0;
  for (int k = 0; k < 16; ++k) {
    TaskTarget t;
    const double r = 0.25 + 0.3 * (k % 4) / 3.0, a = 0.4 * k;
    t.position_m << r * std::cos(a), r * std::sin(a), 0.0;
    c.points.push_back(t);
  }
  return c;
}

// The LWR 4 with its 6-D task: tool pointing down over a box in front of it.
MapCase lwr4() {
  MapCase c;
  c.model = load_robot_model(std::string(STIFFRT_CONFIG_DIR) + "/robots/kuka_lwr4.yaml");
  TaskVector kc(6);
  kc << 2000.0, 2000.0, 2000.0, 100.0, 100.0, 100.0;
  c.settings.Kc = kc.asDiagonal();
  c.settings.push = TaskVector::Zero(6);
  c.settings.push[2] = -1.0;
  for (int k = 0; k < 16; ++k) {
    TaskTarget t;
    t.position_m << 0.42 + 0.08 * (k % 4), -0.15 + 0.1 * (k / 4), 0.3;
    t.rotation = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    c.points.push_back(t);
  }
  return c;
}

MapCase prepared(MapCase c) {
  c.settings.seeds = spread_seeds(c.model, kSeedCount);
  check_capability_settings(c.model, c.settings);
  for (const TaskTarget& t : c.points) {
    const InverseKinematicsResult ik = inverse_kinematics(c.model, t, c.settings.seeds, c.settings.ik);
    if (!ik.converged) throw std::runtime_error("bench_maps: a benchmark point is not reachable");
    c.reached.push_back(ik.q);
  }
  return c;
}

const MapCase& the_case(int arm) {
  static const MapCase four = prepared(four_link());
  static const MapCase lwr = prepared(lwr4());
  return arm == 0 ? four : lwr;
}

void label(benchmark::State& state, int arm) { state.SetLabel(arm == 0 ? "paper 4-link, planar" : "LWR 4, 6-D"); }

void BM_InverseKinematics(benchmark::State& state) {
  const MapCase& c = the_case(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const InverseKinematicsResult r =
        inverse_kinematics(c.model, c.points[i++ % c.points.size()], c.settings.seeds, c.settings.ik);
    benchmark::DoNotOptimize(r.q.data());
  }
  label(state, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_InverseKinematics)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SigmaAlongPush(benchmark::State& state) {
  const MapCase& c = the_case(static_cast<int>(state.range(0)));
  Workspace ws(c.model);
  const JointVector w = torque_scaling(c.model.torque_limits());
  std::size_t i = 0;
  for (auto _ : state) {
    forward_kinematics(c.model, c.reached[i++ % c.reached.size()], ws);
    task_jacobian(c.model, ws);
    TaskMatrix A;
    sfe_matrix(ws.J, c.settings.Kc, w, A);
    double sigma = 0.0;
    sfe_sigma(A, c.settings.push, sigma);
    benchmark::DoNotOptimize(sigma);
  }
  label(state, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_SigmaAlongPush)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SfrMarchAlongPush(benchmark::State& state) {
  const MapCase& c = the_case(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const SfrRay ray =
        sfr_march(c.model, c.reached[i++ % c.reached.size()], c.settings.Kc, c.settings.push, c.settings.sfr);
    benchmark::DoNotOptimize(ray.extent_m);
  }
  label(state, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_SfrMarchAlongPush)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_NullspaceClimb(benchmark::State& state) {
  const MapCase& c = the_case(static_cast<int>(state.range(0)));
  SigmaCost cost;
  cost.count = 1;
  cost.directions[0] = c.settings.push;
  cost.weights[0] = 1.0;
  std::size_t i = 0;
  for (auto _ : state) {
    const NullspaceOptimizerResult r =
        optimize_nullspace(c.model, c.reached[i++ % c.reached.size()], c.settings.Kc, cost, c.settings.optimizer);
    benchmark::DoNotOptimize(r.q_final.data());
  }
  label(state, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_NullspaceClimb)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_CapabilityPoint(benchmark::State& state) {
  const MapCase& c = the_case(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const CapabilityResult r = capability_at(c.model, c.settings, c.points[i++ % c.points.size()]);
    benchmark::DoNotOptimize(r.force_max_final_N);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  label(state, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_CapabilityPoint)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
