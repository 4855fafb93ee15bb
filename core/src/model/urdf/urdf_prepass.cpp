#include "urdf_prepass.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <string_view>
#include <vector>

#include "model/model_loader_detail.hpp"
#include "stiffrt/common/printable.hpp"

namespace stiffrt::core::detail {

namespace {

std::string at_line(const tinyxml2::XMLElement& e) {
  std::string out = "<";  // appended, not "<" + string: GCC 12's -Wrestrict misfires on that
  out += common::printable(e.Name(), 60);
  out += "> at line ";
  out += std::to_string(e.GetLineNum());
  return out;
}

// Every element, depth first, without recursion (the depth is the file's).
template <class Visit>
void for_each_element(tinyxml2::XMLElement* root, Visit visit) {
  std::vector<tinyxml2::XMLElement*> stack{root};
  while (!stack.empty()) {
    tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    visit(*e);
    for (tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
  }
}

void refuse_xacro(const tinyxml2::XMLElement& e, const std::string& source) {
  const std::string_view name = e.Name();
  if (name.rfind("xacro:", 0) == 0) {
    model_fail(source, at_line(e),
               "a xacro element: this is a xacro source, not a URDF; run xacro first (xacro robot.urdf.xacro > "
               "robot.urdf) and give the generated URDF");
  }
  for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
    const std::string_view v = a->Value();
    if (v.find("${") != std::string_view::npos || v.find("$(") != std::string_view::npos) {
      model_fail(source, at_line(e),
                 std::string("attribute ") + a->Name() + "=\"" + common::printable(v, 80) +
                     "\" holds an unexpanded xacro expression; run xacro first (xacro robot.urdf.xacro > "
                     "robot.urdf) and give the generated URDF");
    }
  }
}

// Gives a <limit> without effort effort="0" (remembered in no_effort); a
// revolute or prismatic joint without <limit> is refused with the advice.
bool patch_limit(tinyxml2::XMLElement& joint, const std::string& source, std::set<std::string>& no_effort) {
  const char* name = joint.Attribute("name");
  const char* type = joint.Attribute("type");
  if (!name || !type) return false;  // urdfdom reports it
  tinyxml2::XMLElement* limit = joint.FirstChildElement("limit");
  const std::string t = type;
  const std::string joint_name = "joint '" + std::string(name) + "'";
  if (!limit) {
    if (t == "revolute" || t == "prismatic") {
      model_fail(source, joint_name,
                 "is " + t + " but has no <limit lower=\"...\" upper=\"...\" effort=\"...\" velocity=\"...\"/>; a "
                 "URDF " + t + " joint needs one (the torque limit may instead come from a model YAML: overrides: "
                 "{torque_limits_Nm: [...]}, with lower/upper/velocity in the URDF)");
    }
    return false;
  }
  if (limit->Attribute("effort")) return false;
  limit->SetAttribute("effort", "0");
  no_effort.insert(name);
  return true;
}

// The deepest element nesting of an XML text, by a plain scan (comments,
// processing instructions, CDATA and declarations skipped). For a text
// tinyxml2 refused for another reason: TinyXML 1 (urdfdom) may be more
// lenient and would then recurse into the nesting.
int xml_nesting_depth(const std::string& xml) {
  int depth = 0, deepest = 0;
  const auto skip_to = [&](std::size_t from, const char* end) {
    const std::size_t at = xml.find(end, from);
    return at == std::string::npos ? xml.size() : at + std::string_view(end).size();
  };
  for (std::size_t i = 0; i < xml.size();) {
    if (xml[i] != '<') {
      ++i;
    } else if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_to(i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_to(i + 9, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      i = skip_to(i + 2, ">");
    } else if (xml.compare(i, 2, "</") == 0) {
      depth = std::max(0, depth - 1);
      i = skip_to(i + 2, ">");
    } else {
      const std::size_t close = skip_to(i + 1, ">");
      const bool empty = close >= 2 && close <= xml.size() && xml[close - 2] == '/';
      if (!empty) deepest = std::max(deepest, ++depth);
      i = close;
    }
  }
  return deepest;
}

[[noreturn]] void too_deep(const std::string& source, const std::string& where) {
  model_fail(source, "robot", "XML nested deeper than " + std::to_string(TINYXML2_MAX_ELEMENT_DEPTH) +
                                  " elements" + where +
                                  "; expected a URDF (robot, link, joint and their few levels of children)");
}

}  // namespace

std::string prepare_urdf_text(const std::string& xml, const std::string& source, std::set<std::string>& no_effort) {
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLError parsed = doc.Parse(xml.c_str(), xml.size());
  if (parsed == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED) too_deep(source, " (at line " + std::to_string(doc.ErrorLineNum()) + ")");
  if (parsed != tinyxml2::XML_SUCCESS) {
    if (xml_nesting_depth(xml) > TINYXML2_MAX_ELEMENT_DEPTH) too_deep(source, "");
    return xml;  // urdfdom names the problem
  }
  tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) return xml;
  for_each_element(doc.RootElement(), [&](const tinyxml2::XMLElement& e) { refuse_xacro(e, source); });
  bool patched = false;
  for (tinyxml2::XMLElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    patched = patch_limit(*j, source, no_effort) || patched;
  }
  if (!patched) return xml;
  tinyxml2::XMLPrinter out;
  doc.Print(&out);
  return out.CStr();
}

}  // namespace stiffrt::core::detail
