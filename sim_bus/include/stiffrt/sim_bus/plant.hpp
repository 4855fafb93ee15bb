#pragma once
// The simulated arm: rigid-body forward dynamics
//   M(q) q̈ + C(q, q̇) q̇ + g(q) + τ_friction = τ_motor + τ_stops + Jvᵀ f_ext
// integrated by semi-implicit (symplectic) Euler with a fixed number of
// substeps per period: q̇ += h q̈; q += h q̇. Its energy error stays bounded and
// shrinks with h (measured in tests/sim_bus/plant_test.cpp). M is factored by
// a fixed-capacity LDLT; step() never allocates, throws or blocks.
//
// The actuators clip the commanded torque at each joint's torque_max_Nm (the
// physical saturation the paper is about), then follow it with an optional
// first-order lag.
#include <Eigen/Cholesky>

#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/types.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "stiffrt/sim_bus/sim_config.hpp"

namespace stiffrt::sim_bus {

using core::JointVector;

// Called at every substep with the state of that substep: the torque the
// motors are asked for (joint side, before the actuator limits).
class TorqueSource {
 public:
  virtual ~TorqueSource() = default;
  virtual void motor_torque(const JointVector& q, const JointVector& qd, JointVector& tau_Nm) noexcept = 0;
};

// A torque source that holds one vector (tests, open loop).
class ConstantTorque final : public TorqueSource {
 public:
  explicit ConstantTorque(const JointVector& tau) : tau_(tau) {}
  void motor_torque(const JointVector&, const JointVector&, JointVector& tau_Nm) noexcept override { tau_Nm = tau_; }
  JointVector& torque() noexcept { return tau_; }

 private:
  JointVector tau_;
};

struct PlantOptions {
  ActuatorConfig actuator;
  EndStopConfig end_stops;
  FrictionConfig friction;
  EnvironmentConfig environment;
};

class Plant {
 public:
  // Start-up: copies and validates the model (throws core::ModelError).
  Plant(core::RobotModel model, const PlantOptions& options);

  // Start-up/reset: sets the state, zeroes time and torques, captures the
  // environment anchor. Throws std::invalid_argument on a size mismatch.
  void reset(const JointVector& q, const JointVector& qd);

  // Advance by dt in `substeps` equal substeps. noexcept, no heap.
  void step(TorqueSource& source, double dt_s, int substeps) noexcept;

  // A tick with the arm resting on a support (a stand, a hand): nothing
  // moves and the motors produce nothing. The plant's clock, and with it the
  // environment's profile, stays at its start: the scene begins when the arm
  // leaves the support, however long a runtime in another process took to
  // start. noexcept, no heap.
  void rest() noexcept;

  // Run time: a new environment; with anchor_from_pose the anchor is the tool
  // position now. The profile's start_s is simulated time.
  void set_environment(const EnvironmentConfig& env) noexcept;
  const EnvironmentConfig& environment() const noexcept { return env_; }

  const core::RobotModel& model() const noexcept { return model_; }
  int dof() const noexcept { return n_; }
  double time_s() const noexcept { return time_s_; }
  const JointVector& q() const noexcept { return q_; }
  const JointVector& qd() const noexcept { return qd_; }
  const JointVector& qdd() const noexcept { return qdd_; }  // of the last substep
  const JointVector& tau_commanded() const noexcept { return tau_cmd_; }  // last substep, before limits
  const JointVector& tau_applied() const noexcept { return tau_act_; }    // what the motors produce
  const JointVector& tau_external() const noexcept { return tau_ext_; }   // Jvᵀ f_ext
  const Eigen::Vector3d& f_ext_W() const noexcept { return f_ext_W_; }    // N, on the tool point
  const Eigen::Isometry3d& X_W_tool() const noexcept { return X_W_tool_; }
  const Eigen::Vector3d& anchor_W() const noexcept { return anchor_W_; }  // displacement anchor at t = now

  // The environment force at a given tool position/velocity and time (exposed
  // for tests and tools).
  Eigen::Vector3d environment_force(const Eigen::Vector3d& x_W, const Eigen::Vector3d& xd_W,
                                    double t_s) const noexcept;

 private:
  void evaluate(double t_s) noexcept;  // fills ws_, f_ext_W_, tau_ext_, X_W_tool_ at q_, qd_

  core::RobotModel model_;
  int n_ = 0;
  core::Workspace ws_;
  Eigen::LDLT<core::JointMatrix> ldlt_;
  PlantOptions options_;
  EnvironmentConfig env_;
  Eigen::Vector3d anchor_W_ = Eigen::Vector3d::Zero();
  JointVector tau_limit_, viscous_, coulomb_, q_min_, q_max_, armature_;
  JointVector q_, qd_, qdd_, tau_cmd_, tau_act_, tau_ext_, rhs_;
  Eigen::Vector3d f_ext_W_ = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_W_tool_ = Eigen::Isometry3d::Identity();
  double time_s_ = 0.0;
};

}  // namespace stiffrt::sim_bus
