// Joint-space dynamics in the world frame: the composite rigid body algorithm
// for M, the composite-COM form of the potential-energy gradient for g, and
// the recursive Newton–Euler algorithm for C q̇ and τ. Everything reuses the
// link poses and axes of forward_kinematics.
#include "stiffrt/core/model/dynamics.hpp"

namespace stiffrt::core {

namespace {

// m (|d|² I − d dᵀ): the parallel-axis term of a point mass m at offset d.
Eigen::Matrix3d parallel_axis(double mass, const Eigen::Vector3d& d) {
  Eigen::Matrix3d S = -mass * d * d.transpose();
  S.diagonal().array() += mass * d.squaredNorm();
  return S;
}

// World COM of every link and, when wanted, its inertia about that COM.
template <bool kWithInertia>
void link_inertias_world(const RobotModel& model, Workspace& ws) {
  for (int k = 0; k < ws.n; ++k) {
    const LinkInertia& link = model.links[k];
    const auto R = ws.X_W_link[k].linear();
    ws.com_W[k].noalias() = R * link.com_m;
    ws.com_W[k] += ws.X_W_link[k].translation();
    if constexpr (kWithInertia) ws.inertia_W[k].noalias() = R * link.inertia_com_kgm2 * R.transpose();
  }
}

// Composite bodies from the tip down: composite k = links k..n-1.
template <bool kWithInertia>
void composite_bodies(const RobotModel& model, Workspace& ws) {
  const int n = ws.n;
  for (int k = n - 1; k >= 0; --k) {
    const double m_link = model.links[k].mass_kg;
    if (k == n - 1) {
      ws.composite_mass_kg[k] = m_link;
      ws.composite_com_W[k] = ws.com_W[k];
      if constexpr (kWithInertia) ws.composite_inertia_W[k] = ws.inertia_W[k];
      continue;
    }
    const double m_out = ws.composite_mass_kg[k + 1];
    const double m_total = m_link + m_out;
    const Eigen::Vector3d com = (m_link * ws.com_W[k] + m_out * ws.composite_com_W[k + 1]) / m_total;
    ws.composite_mass_kg[k] = m_total;
    ws.composite_com_W[k] = com;
    if constexpr (kWithInertia) {
      ws.composite_inertia_W[k] = ws.inertia_W[k] + parallel_axis(m_link, ws.com_W[k] - com) +
                                  ws.composite_inertia_W[k + 1] + parallel_axis(m_out, ws.composite_com_W[k + 1] - com);
    }
  }
}

// M(i, j), i ≤ j: the kinetic-energy cross term of joints i and j, both of
// which move composite body j rigidly. For joint j's unit motion the composite
// has linear momentum h and angular momentum L about its COM; projecting on
// joint i's motion gives a_i·(L + (c_j − p_i) × h) (revolute i) or a_i·h.
void mass_matrix_from_composites(const RobotModel& model, Workspace& ws) {
  const int n = ws.n;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d& a_j = ws.axis_W[j];
    const Eigen::Vector3d& c_j = ws.composite_com_W[j];
    const double m_j = ws.composite_mass_kg[j];
    Eigen::Vector3d h;
    Eigen::Vector3d L;
    if (model.joints[j].type == JointType::kRevolute) {
      h = m_j * a_j.cross(c_j - ws.p_W_joint[j]);
      L.noalias() = ws.composite_inertia_W[j] * a_j;
    } else {
      h = m_j * a_j;
      L.setZero();
    }
    for (int i = 0; i <= j; ++i) {
      const Eigen::Vector3d& a_i = ws.axis_W[i];
      double Mij;
      if (model.joints[i].type == JointType::kRevolute) {
        Mij = a_i.dot(L + (c_j - ws.p_W_joint[i]).cross(h));
      } else {
        Mij = a_i.dot(h);
      }
      ws.M(i, j) = Mij;
      ws.M(j, i) = Mij;
    }
  }
}

// g_i = ∂U/∂q_i with U = −Σ m_k gᵀ p_com,k: only the composite body of joint
// i moves with q_i, so g_i = −m_i gᵀ (∂c_i/∂q_i).
void gravity_from_composites(const RobotModel& model, Workspace& ws) {
  for (int i = 0; i < ws.n; ++i) {
    const Eigen::Vector3d& a = ws.axis_W[i];
    const Eigen::Vector3d dc =
        model.joints[i].type == JointType::kRevolute ? a.cross(ws.composite_com_W[i] - ws.p_W_joint[i]) : a;
    ws.g[i] = -ws.composite_mass_kg[i] * model.gravity_W.dot(dc);
  }
}

// Recursive Newton–Euler in the world frame. Outward: angular velocity ω and
// acceleration α of every link and the linear acceleration of its origin
// (gravity enters as a base acceleration of −g). Inward: the force and the
// moment about each joint point that the subtree needs; τ is their projection
// on the joint axis. Needs forward_kinematics and link_inertias_world<true>.
void rnea(const RobotModel& model, const JointVector& qd, const JointVector* qdd, const Eigen::Vector3d& base_acc,
          Workspace& ws, JointVector& tau) {
  const int n = ws.n;
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_o = base_acc;
  Eigen::Vector3d o_prev = model.X_W_base.translation();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d& a = ws.axis_W[k];
    const Eigen::Vector3d o = ws.X_W_link[k].translation();
    const Eigen::Vector3d d = o - o_prev;
    // Acceleration of the parent-link point that coincides with o.
    acc_o += alpha.cross(d) + omega.cross(omega.cross(d));
    const double qdd_k = qdd != nullptr ? (*qdd)[k] : 0.0;
    const Eigen::Vector3d a_qd = a * qd[k];
    if (model.joints[k].type == JointType::kRevolute) {
      alpha += a * qdd_k + omega.cross(a_qd);
      omega += a_qd;
    } else {
      acc_o += a * qdd_k + 2.0 * omega.cross(a_qd);
    }
    const Eigen::Vector3d r = ws.com_W[k] - o;
    const Eigen::Vector3d acc_com = acc_o + alpha.cross(r) + omega.cross(omega.cross(r));
    const Eigen::Matrix3d& I = ws.inertia_W[k];
    ws.rnea_force_W[k] = model.links[k].mass_kg * acc_com;
    ws.rnea_moment_W[k].noalias() = I * alpha;
    ws.rnea_moment_W[k] += omega.cross(I * omega);
    o_prev = o;
  }
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  Eigen::Vector3d nmom = Eigen::Vector3d::Zero();  // about p_W_joint[k + 1]
  for (int k = n - 1; k >= 0; --k) {
    const Eigen::Vector3d& p = ws.p_W_joint[k];
    if (k + 1 < n) nmom += (ws.p_W_joint[k + 1] - p).cross(f);
    nmom += ws.rnea_moment_W[k] + (ws.com_W[k] - p).cross(ws.rnea_force_W[k]);
    f += ws.rnea_force_W[k];
    tau[k] = model.joints[k].type == JointType::kRevolute ? ws.axis_W[k].dot(nmom) : ws.axis_W[k].dot(f);
  }
}

}  // namespace

void mass_matrix_and_gravity(const RobotModel& model, Workspace& ws) {
  link_inertias_world<true>(model, ws);
  composite_bodies<true>(model, ws);
  mass_matrix_from_composites(model, ws);
  gravity_from_composites(model, ws);
}

void mass_matrix(const RobotModel& model, const JointVector& q, Workspace& ws) {
  forward_kinematics(model, q, ws);
  link_inertias_world<true>(model, ws);
  composite_bodies<true>(model, ws);
  mass_matrix_from_composites(model, ws);
}

void gravity_torque(const RobotModel& model, const JointVector& q, Workspace& ws) {
  forward_kinematics(model, q, ws);
  link_inertias_world<false>(model, ws);
  composite_bodies<false>(model, ws);
  gravity_from_composites(model, ws);
}

void coriolis_torque(const RobotModel& model, const JointVector& q, const JointVector& qd, Workspace& ws) {
  forward_kinematics(model, q, ws);
  link_inertias_world<true>(model, ws);
  rnea(model, qd, nullptr, Eigen::Vector3d::Zero(), ws, ws.c);
}

void inverse_dynamics(const RobotModel& model, const JointVector& q, const JointVector& qd, const JointVector& qdd,
                      Workspace& ws) {
  forward_kinematics(model, q, ws);
  link_inertias_world<true>(model, ws);
  rnea(model, qd, &qdd, -model.gravity_W, ws, ws.tau);
}

void update_all(const RobotModel& model, const JointVector& q, const TaskVector& f, Workspace& ws) {
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  jacobian_transpose_force_derivative(model, f, ws);
  mass_matrix_and_gravity(model, ws);
}

}  // namespace stiffrt::core
