// stiffrt_sigma: load an installed robot model and print σ, the extent of the
// stiffness feasibility ellipsoid along a direction (the paper's eq. (8)), at
// a pose, for a Cartesian stiffness Kc.
//
//   stiffrt_sigma [MODEL] [Q_DEG] [DIRECTION] [KC]
//     MODEL      a model file; default: the installed paper_2link.yaml
//     Q_DEG      joint angles in degrees, comma-separated (default 10,110)
//     DIRECTION  task direction, m values (default 0,-1)
//     KC         m*m values row-major, or m diagonal values, N/m
//                (default 1000,200,200,2000: the paper's Kc)
// Prints one line: sigma_m <value>. Exit 2 with a message on bad input.
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace {

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    values.push_back(std::stod(item, &used));
    if (used != item.size()) throw std::invalid_argument("not a number: '" + item + "'");
  }
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  namespace core = stiffrt::core;
  try {
    const std::string model_path =
        argc > 1 ? argv[1] : std::string(STIFFRT_DATA_DIR) + "/config/robots/paper_2link.yaml";
    const std::vector<double> q_deg = parse_list(argc > 2 ? argv[2] : "10,110");
    const std::vector<double> direction = parse_list(argc > 3 ? argv[3] : "0,-1");
    const std::vector<double> kc = parse_list(argc > 4 ? argv[4] : "1000,200,200,2000");

    const core::RobotModel model = core::load_robot_model(model_path);
    const int n = model.dof();
    const int m = model.task_dim();
    if (static_cast<int>(q_deg.size()) != n) throw std::invalid_argument("need " + std::to_string(n) + " joint angles");
    if (static_cast<int>(direction.size()) != m) throw std::invalid_argument("need " + std::to_string(m) + " direction values");
    if (static_cast<int>(kc.size()) != m * m && static_cast<int>(kc.size()) != m)
      throw std::invalid_argument("need " + std::to_string(m * m) + " or " + std::to_string(m) + " Kc values");

    core::JointVector q(n);
    for (int i = 0; i < n; ++i) q[i] = q_deg[i] * std::numbers::pi / 180.0;
    core::TaskVector d(m);
    for (int i = 0; i < m; ++i) d[i] = direction[i];
    core::TaskMatrix Kc = core::TaskMatrix::Zero(m, m);
    for (int r = 0; r < m; ++r)
      for (int c = 0; c < m; ++c)
        Kc(r, c) = static_cast<int>(kc.size()) == m ? (r == c ? kc[r] : 0.0) : kc[r * m + c];

    core::Workspace ws(model);
    core::forward_kinematics(model, q, ws);
    core::task_jacobian(model, ws);
    core::TaskMatrix A;
    const core::JointVector w_tau = core::torque_scaling(model.torque_limits());
    const core::FeasibilityStatus a_status = core::sfe_matrix(ws.J, Kc, w_tau, A);  // eq. (5)
    if (a_status != core::FeasibilityStatus::kOk)
      throw std::invalid_argument(std::string("SFE matrix: ") + core::to_string(a_status));
    double sigma_m = 0.0;
    const core::FeasibilityStatus status = core::sfe_sigma(A, d, sigma_m);  // eq. (8)
    if (status != core::FeasibilityStatus::kOk && status != core::FeasibilityStatus::kUnbounded)
      throw std::invalid_argument(std::string("sigma: ") + core::to_string(status));
    std::printf("sigma_m %.15g\n", sigma_m);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stiffrt_sigma: error: %s\n", e.what());
    return 2;
  }
}
