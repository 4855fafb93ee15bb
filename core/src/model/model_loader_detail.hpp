#pragma once
// Helpers shared by the model loaders (start-up code only; may allocate and throw).
#include <sstream>
#include <string>

#include "stiffrt/core/model/robot_model.hpp"

namespace stiffrt::core::detail {

// Throws ModelError "<source>: <element>: <what>".
[[noreturn]] void model_fail(const std::string& source, const std::string& element, const std::string& what);

// A double printed the way people wrote it (no trailing zeros).
std::string num(double v);

// Reads a whole file; ModelError naming the path when it cannot be read.
std::string read_text_file(const std::string& path);

// Adds body b, whose frame sits at X_a_b in a's frame, into a (parallel-axis
// theorem): the rigid union of both bodies expressed in a's frame.
void lump_inertia(LinkInertia& a, const LinkInertia& b, const Eigen::Isometry3d& X_a_b);

// Rotation from URDF roll-pitch-yaw (fixed axes x, y, z: R = Rz(y) Ry(p) Rx(r)).
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);

}  // namespace stiffrt::core::detail
