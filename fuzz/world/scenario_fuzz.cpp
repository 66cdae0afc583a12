// Fuzzes the scenario loader: any input must load or throw core::ConfigError, nothing else.
#include <cstdint>
#include <string_view>

#include "core/config.hpp"
#include "world/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)morphnav::world::loadScenario(morphnav::core::ConfigNode::loadString(text, "fuzz.yaml"),
                                        {});
  } catch (const morphnav::core::ConfigError&) {
    // expected for invalid input
  }
  return 0;
}
