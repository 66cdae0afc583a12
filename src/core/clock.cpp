#include "core/clock.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include <time.h>

namespace morphnav::core {
namespace {
std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

double threadCpuMs() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

std::int64_t secondsToNs(double seconds) {
  return std::llround(seconds * 1e9);
}

RealClock::RealClock() : epoch_ns_(steadyNowNs()) {}

std::int64_t RealClock::nowNs() const {
  return steadyNowNs() - epoch_ns_;
}

void RealClock::sleepFor(double seconds) {
  if (!(seconds > 0.0)) return;
  std::this_thread::sleep_for(std::chrono::nanoseconds(secondsToNs(seconds)));
}

void SimClock::advance(double seconds) {
  if (!(seconds > 0.0)) return;
  now_ns_ += secondsToNs(seconds);
}

}  // namespace morphnav::core
