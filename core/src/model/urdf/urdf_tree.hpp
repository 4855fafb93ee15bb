#pragma once
// Walks over urdfdom's tree for the URDF loader (start-up only; may allocate
// and throw ModelError through model_fail): the loop check, the leaves below
// a link and the joints of a chain. Explicit stacks, not recursion: the depth
// of a tree is the file's.
#include <string>
#include <vector>

#include <urdf_model/model.h>

namespace stiffrt::core::detail {

// How errors name a URDF element.
inline std::string link_name(const std::string& name) { return "link '" + name + "'"; }
inline std::string joint_name(const std::string& name) { return "joint '" + name + "'"; }

// Refuses a link that is the child of two joints and a loop of joints not
// below the root (both pass urdfdom), naming the links on it.
void reject_loops(const std::string& source, const urdf::ModelInterface& urdf);

// The leaf links below base, sorted.
std::vector<std::string> leaves_below(const urdf::Link& base);

// 'a', 'b', 'c' (for messages).
std::string join(const std::vector<std::string>& names);

// The URDF joints from base to tip, in order; refuses a tip not below base.
std::vector<urdf::JointConstSharedPtr> chain_joints(const std::string& source, const urdf::ModelInterface& urdf,
                                                    const std::string& base, const std::string& tip);

}  // namespace stiffrt::core::detail
