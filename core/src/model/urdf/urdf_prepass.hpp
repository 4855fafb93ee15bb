#pragma once
// The URDF text before urdfdom sees it (start-up only; may allocate and
// throw). urdfdom 3 parses with TinyXML 1, which recurses once per element
// level with no bound, ignores elements it does not know and refuses a
// <limit> without effort outright; this pass, on tinyxml2 (whose parser
// stops at TINYXML2_MAX_ELEMENT_DEPTH levels), handles all three first.
#include <set>
#include <string>

namespace stiffrt::core::detail {

// Returns the text urdfdom is to parse. Throws ModelError naming the source
// and the element (with its line) for:
//   - XML nested deeper than tinyxml2's element depth bound (TinyXML 1 would
//     overflow the stack on it);
//   - a leftover xacro element (<xacro:include>, <xacro:macro>, ...) or an
//     unexpanded xacro expression (${...}, $(...)) in an attribute: the file
//     is a xacro source, and urdfdom would drop the macros without a word;
//   - a revolute or prismatic joint without <limit>.
// A <limit> without effort gets effort="0" and its joint goes into
// no_effort (the torque limit must then come from the model YAML).
// Other XML errors are left to urdfdom, which names them.
std::string prepare_urdf_text(const std::string& xml, const std::string& source, std::set<std::string>& no_effort);

}  // namespace stiffrt::core::detail
