// Config readers: any bytes given as a runtime config, a joint map, a
// simulator config or a model YAML either parse or throw the reader's own
// error (ConfigError / runtime_error / ModelError) - never crash, hang,
// overflow the stack (deep nesting) or throw anything else. All of them go
// through common::load_strict_yaml, which is the main thing reached here.
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/sim_bus/sim_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // One reader per input, chosen by the length (mutations change it, so
  // every reader sees every seed's variants): four per input made the smoke
  // run too slow for ctest. Base dir /nonexistent: a path value in the input
  // cannot reach real files.
  switch (size % 4) {
    case 0:
      try {
        (void)stiffrt::firmware_rt::parse_runtime_config(text, "fuzz.yaml", "/nonexistent");
      } catch (const stiffrt::Error&) {  // every start-up error
      }
      break;
    case 1:
      try {
        (void)stiffrt::drivers::parse_joint_map(text, "fuzz_joints.yaml");
      } catch (const std::runtime_error&) {
      }
      break;
    case 2:
      try {
        (void)stiffrt::sim_bus::parse_sim_config(text, "fuzz_sim.yaml", "/nonexistent");
      } catch (const std::runtime_error&) {
      }
      break;
    default:
      try {
        (void)stiffrt::core::parse_yaml_model(text, "fuzz_model.yaml", "/nonexistent");
      } catch (const stiffrt::Error&) {
      }
      break;
  }
  return 0;
}
