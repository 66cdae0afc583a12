#pragma once
// Time source for every component. Nothing in morphnav reads the wall clock or sleeps
// directly: it asks a Clock, so the simulator can run many times faster than real time and
// stay deterministic for a seed.

#include <cstdint>

namespace morphnav::core {

class Clock {
 public:
  virtual ~Clock() = default;
  /// Monotonic time in nanoseconds since the clock's epoch.
  virtual std::int64_t nowNs() const = 0;
  /// Blocks (real clock) or advances time (simulated clock) by `seconds` (<= 0: no-op).
  virtual void sleepFor(double seconds) = 0;
  /// True when time only moves through sleepFor()/advance(), i.e. in simulation.
  virtual bool isSimulated() const = 0;

  double now() const { return static_cast<double>(nowNs()) * 1e-9; }
};

/// std::chrono::steady_clock; epoch = construction time.
class RealClock final : public Clock {
 public:
  RealClock();
  std::int64_t nowNs() const override;
  void sleepFor(double seconds) override;
  bool isSimulated() const override { return false; }

 private:
  std::int64_t epoch_ns_;
};

/// Deterministic simulated time in integer nanoseconds (no floating-point drift).
class SimClock final : public Clock {
 public:
  explicit SimClock(std::int64_t start_ns = 0) : now_ns_(start_ns) {}
  std::int64_t nowNs() const override { return now_ns_; }
  void sleepFor(double seconds) override { advance(seconds); }
  bool isSimulated() const override { return true; }

  /// Advances time by `seconds`, rounded to the nearest nanosecond; negative values are ignored.
  void advance(double seconds);
  void advanceNs(std::int64_t ns) {
    if (ns > 0) now_ns_ += ns;
  }

 private:
  std::int64_t now_ns_;
};

/// Converts seconds to integer nanoseconds, rounding to nearest.
std::int64_t secondsToNs(double seconds);

/// CPU time consumed by the calling thread, ms (CLOCK_THREAD_CPUTIME_ID): for per-stage costs
/// that other load on the machine does not inflate.
double threadCpuMs();

}  // namespace morphnav::core
