// The loop's stability check of Kc (core/control/loop_stability.hpp): what a
// set_stiffness command costs the tick it arrives in (holds(): the sampled
// loop at Kc and at margin x Kc, two eigenvalue problems), on the 4-link
// demo arm (20 states) and the 7-DOF LWR 4 (35 states); and the bisection
// for the critical scale that start-up refusals print (off the loop).
#include <benchmark/benchmark.h>

#include <string>

#include "stiffrt/core/control/loop_stability.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace {

using namespace stiffrt::core;

struct Case {
  RobotModel model;
  TaskMatrix Kc;
  JointVector q;
  LoopTiming timing;
};

Case demo_4link() {
  Case c{load_robot_model(std::string(STIFFRT_CONFIG_DIR) + "/robots/paper_4link.yaml"), TaskMatrix::Identity(2, 2) * 1000.0,
         JointVector(4), LoopTiming{}};
  c.q << 0.3, 0.6, 0.6, 0.6;
  c.timing.drive_lag_s = 0.5e-3;
  return c;
}

Case lwr4() {
  Case c{load_robot_model(std::string(STIFFRT_CONFIG_DIR) + "/robots/kuka_lwr4.yaml"), TaskMatrix::Zero(6, 6),
         JointVector(7), LoopTiming{}};
  c.Kc.diagonal() << 3000, 3000, 3000, 300, 300, 300;
  c.q << -1.0769, -0.2321, 0.3927, -0.7487, -1.6284, 0.9250, -0.6632;
  c.timing.drive_lag_s = 0.5e-3;
  return c;
}

void holds(benchmark::State& state, Case c) {
  JointVector armature = JointVector::Constant(c.model.dof(), 0.05);
  StiffnessStability check(c.model, default_controller_config(c.model), c.timing, armature);
  for (auto _ : state) benchmark::DoNotOptimize(check.holds(c.q, nullptr, c.Kc, 1.5));
}

void critical_scale(benchmark::State& state, Case c) {
  JointVector armature = JointVector::Constant(c.model.dof(), 0.05);
  StiffnessStability check(c.model, default_controller_config(c.model), c.timing, armature);
  for (auto _ : state) benchmark::DoNotOptimize(check.critical_scale(c.q, nullptr, c.Kc));
}

BENCHMARK_CAPTURE(holds, Demo4Link, demo_4link())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(holds, Lwr4, lwr4())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(critical_scale, Demo4Link, demo_4link())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(critical_scale, Lwr4, lwr4())->Unit(benchmark::kMicrosecond);

}  // namespace
