// Walks over urdfdom's tree for the URDF loader (urdf_tree.hpp).
#include "model/urdf/urdf_tree.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "model/model_loader_detail.hpp"

namespace stiffrt::core::detail {

// A link that is the child of two joints makes the "tree" a graph with a
// loop; urdfdom silently keeps only the last parent, so check it here. A
// loop that no link enters twice (a link made its own parent, or a ring of
// links hanging off nothing) passes urdfdom too: its links are not below the
// root. Both are refused; the walks are loops, not recursion.
void reject_loops(const std::string& source, const urdf::ModelInterface& urdf) {
  std::map<std::string, std::string> parent_joint_of;
  for (const auto& [name, joint] : urdf.joints_) {
    auto [it, inserted] = parent_joint_of.emplace(joint->child_link_name, name);
    if (!inserted) {
      model_fail(source, link_name(joint->child_link_name),
                 "is the child of both " + joint_name(it->second) + " and " + joint_name(name) +
                     ": the joints form a loop; expected a tree (each link has at most one parent joint)");
    }
  }
  std::set<std::string> below_root;
  std::vector<const urdf::Link*> stack{urdf.getRoot().get()};
  while (!stack.empty()) {
    const urdf::Link* l = stack.back();
    stack.pop_back();
    if (!below_root.insert(l->name).second) continue;
    for (const auto& c : l->child_links) stack.push_back(c.get());
  }
  for (const auto& [name, link] : urdf.links_) {
    if (below_root.count(name)) continue;
    // Up the parent joints from here until a link comes round again: the loop.
    std::vector<std::string> path{name};
    std::set<std::string> seen{name};
    std::string at = name;
    for (;;) {
      const auto pj = parent_joint_of.find(at);
      if (pj == parent_joint_of.end()) break;  // cannot happen: only the root has no parent
      at = urdf.joints_.at(pj->second)->parent_link_name;
      if (!seen.insert(at).second) break;
      path.push_back(at);
    }
    const auto first = std::find(path.begin(), path.end(), at);
    if (first == path.end() || path.end() - first == 1) {
      model_fail(source, link_name(at), "is its own parent (" + joint_name(parent_joint_of.at(at)) +
                                            "): the joints form a loop; expected a tree below the root link '" +
                                            urdf.getRoot()->name + "'");
    }
    std::string ring;
    for (auto it = first; it != path.end(); ++it) ring += (ring.empty() ? "'" : "' -> '") + *it;
    model_fail(source, link_name(at), "is on a loop of joints (links " + ring + "' -> '" + at +
                                          "'), not below the root link '" + urdf.getRoot()->name +
                                          "'; expected a tree");
  }
}

std::vector<std::string> leaves_below(const urdf::Link& base) {
  std::vector<std::string> leaves;
  std::vector<const urdf::Link*> stack{&base};
  while (!stack.empty()) {
    const urdf::Link* l = stack.back();
    stack.pop_back();
    if (l->child_links.empty()) leaves.push_back(l->name);
    for (const auto& c : l->child_links) stack.push_back(c.get());
  }
  std::sort(leaves.begin(), leaves.end());
  return leaves;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "'" : ", '") + n + "'";
  return s;
}

// The URDF joints from base to tip, in order.
std::vector<urdf::JointConstSharedPtr> chain_joints(const std::string& source, const urdf::ModelInterface& urdf,
                                                    const std::string& base, const std::string& tip) {
  std::vector<urdf::JointConstSharedPtr> chain;
  urdf::LinkConstSharedPtr link = urdf.getLink(tip);
  while (link && link->name != base) {
    if (!link->parent_joint) {
      model_fail(source, link_name(tip), "tip link is not below base link '" + base + "'");
    }
    chain.push_back(link->parent_joint);
    link = urdf.getLink(link->parent_joint->parent_link_name);
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

}  // namespace stiffrt::core::detail
