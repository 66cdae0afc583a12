#include "core/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace morphnav::core {

std::shared_ptr<spdlog::logger> logger() {
  static std::shared_ptr<spdlog::logger> instance = [] {
    auto l = spdlog::stderr_color_mt("morphnav");
    l->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
    l->set_level(spdlog::level::warn);
    return l;
  }();
  return instance;
}

bool setLogLevel(std::string_view level) {
  const auto parsed = spdlog::level::from_str(std::string(level));
  // from_str maps unknown names to `off`; accept `off` only when asked for explicitly.
  if (parsed == spdlog::level::off && level != "off") return false;
  logger()->set_level(parsed);
  return true;
}

}  // namespace morphnav::core
