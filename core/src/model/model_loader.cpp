// load_robot_model: picks the format of a model file by name and content.
#include "stiffrt/core/model/model_loader.hpp"

#include <filesystem>

#include "model/model_loader_detail.hpp"

namespace stiffrt::core {

namespace {

bool looks_like_xml(const std::string& path, const std::string& text) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".urdf" || ext == ".xml") return true;
  const auto first = text.find_first_not_of(" \t\r\n");
  return first != std::string::npos && text[first] == '<';
}

}  // namespace

RobotModel load_robot_model(const std::string& path, const ChainChoice& choice) {
  const std::string text = detail::read_text_file(path);
  if (looks_like_xml(path, text)) {
    UrdfChainOptions opt;
    opt.base_link = choice.base_link;
    opt.tip_link = choice.tip_link;
    return parse_urdf_model(text, path, opt);
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return parse_yaml_model(text, path, dir.empty() ? std::string(".") : dir.string(), choice);
}

}  // namespace stiffrt::core
