// Entry point of the freestanding link check (see ../CMakeLists.txt): the firmware objects are
// linked with -nostdlib against nothing but the four symbols below, so any use of the heap
// (operator new, malloc, std containers), exceptions (__cxa_throw) or the C/C++ runtime fails
// the build with an undefined reference. This program is linked, never run.

#include <stddef.h>
#include <stdint.h>

#include "drivers/mcu/firmware/mcu_core.hpp"

namespace {

using namespace morphnav::drivers::mcu;

class NullHardware final : public McuHardware {
 public:
  uint32_t millis() override { return ms_++; }
  void setWheelSpeed(int, int16_t) override {}
  int32_t encoderCount(int) override { return 0; }
  void setJointTarget(int, int16_t) override {}
  int16_t jointAngle(int) override { return 0; }
  uint16_t batteryMillivolts() override { return 22200; }
  int16_t batteryCurrent() override { return 0; }
  uint8_t hardwareFaults() override { return 0; }
  size_t serialWrite(const uint8_t*, size_t n) override { return n; }

 private:
  uint32_t ms_ = 0;
};

NullHardware g_hw;
McuCore g_core(g_hw);

}  // namespace

// The compiler may emit calls to these for struct copies and zeroing; every libc has them.
extern "C" void* memcpy(void* d, const void* s, size_t n) {
  auto* dp = static_cast<volatile uint8_t*>(d);
  const auto* sp = static_cast<const volatile uint8_t*>(s);
  for (size_t i = 0; i < n; ++i)
    dp[i] = sp[i];
  return d;
}
extern "C" void* memmove(void* d, const void* s, size_t n) {
  return memcpy(d, s, n);
}
extern "C" void* memset(void* d, int c, size_t n) {
  auto* dp = static_cast<volatile uint8_t*>(d);
  for (size_t i = 0; i < n; ++i)
    dp[i] = static_cast<uint8_t>(c);
  return d;
}
extern "C" void __cxa_pure_virtual() {
  for (;;) {
  }
}

extern "C" [[noreturn]] void _start() {
  g_core.begin();
  const uint8_t bytes[] = {0x05, 0x01, 0x04, 0x07, 0x00};
  for (;;) {
    g_core.receive(bytes, sizeof bytes);
    g_core.tick();
  }
}
