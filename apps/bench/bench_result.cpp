#include "bench/bench_result.hpp"

#include <time.h>

#include <algorithm>
#include <limits>
#include "core/clock.hpp"

namespace morphnav::bench {

nlohmann::json BenchResult::toJson() const {
  nlohmann::json j = {{"name", name}, {"ours_ms", ours_ms}};
  j["peer"] = peer.empty() ? nlohmann::json(nullptr) : nlohmann::json(peer);
  j["peer_ms"] = peer_ms ? nlohmann::json(*peer_ms) : nlohmann::json(nullptr);
  j["ratio"] =
      (peer_ms && ours_ms > 0.0) ? nlohmann::json(*peer_ms / ours_ms) : nlohmann::json(nullptr);
  for (const auto& [k, v] : extra.items())
    j[k] = v;
  return j;
}

double timeMs(const std::function<void()>& fn, int repeats) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < repeats; ++i) {
    const double t0 = core::threadCpuMs();
    fn();
    best = std::min(best, core::threadCpuMs() - t0);
  }
  return best;
}

double wallMs(const std::function<void()>& fn, int repeats) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    best = std::min(
        best,
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace morphnav::bench
