#pragma once
// The feasibility regions of one pose in one plane of task coordinates, as
// point sets ready to draw (Fig. 3/4, and the coordinate-plane sections of
// Fig. 11 for 3-D/6-D tasks): SFR boundary (eq. 3 march), SFP and force
// polytope vertices, SFE and force-ellipsoid outlines (eq. 4/5), and the SFR
// mapped to forces by f = Kc δx.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core::cli {

struct PlaneSection {
  std::array<int, 2> axes{0, 1};
  std::vector<Eigen::Vector2d> sfr_m, sfp_m, sfe_m;                       // displacements
  std::vector<Eigen::Vector2d> sfr_force_N, force_polytope_N, force_ellipse_N;  // forces
  SfrRegion region;
};

PlaneSection compute_plane_section(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc, int a,
                                   int b, int directions, const SfrOptions& options);

// Outline of {y : yᵀ G y ≤ 1} (G 2x2 SPD), `count` points.
std::vector<Eigen::Vector2d> ellipse_outline(const Eigen::Matrix2d& G, int count = 180);

// Task coordinate names: x, y (planar), x, y, z, or vx..wz for 6-D rows.
std::string axis_name(TaskSpace task, int axis);

// The coordinate planes to draw: {0,1} for planar, xy/xz/yz otherwise.
std::vector<std::array<int, 2>> section_planes(TaskSpace task);

}  // namespace stiffrt::core::cli
