// Host driver <-> simulated MCU through a real pseudo-terminal: SerialPort on the slave path,
// SimulatedMcu on the master, every byte through the kernel's tty layer. The kernel delivers pty
// data asynchronously, so after each simulated millisecond pump() waits (poll) until every byte
// written has been read on the other side: the run stays deterministic in simulated time.

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <numbers>

#include "drivers/mcu/mcu_base_controller.hpp"
#include "drivers/transport/pty_pair.hpp"
#include "drivers/transport/serial_port.hpp"
#include "sim/mcu/kinematic_base.hpp"
#include "sim/mcu/simulated_mcu.hpp"

using namespace morphnav;
using namespace morphnav::drivers::mcu;
using robot::CommandState;
using robot::LocomotionMode;

namespace {

class OverPty : public ::testing::Test {
 protected:
  OverPty() : port(pty.slavePath(), 115200), driver(port, clock), mcu(base, clock, pty) {}

  void pump() {
    for (int guard = 0; guard < 1000; ++guard) {
      const bool to_host_done = driver.stats().bytes_rx == mcu.bytesTx() + extra_to_host_;
      const bool to_mcu_done = mcu.bytesRx() == driver.stats().bytes_tx;
      if (to_host_done && to_mcu_done) return;
      pollfd fds[2] = {{port.fd(), POLLIN, 0}, {pty.masterFd(), POLLIN, 0}};
      ::poll(fds, 2, 100);  // only bounds a hang; the result never depends on it
      mcu.update();
      driver.update();
    }
    FAIL() << "pty did not deliver the bytes";
  }
  void stepMs(int ms = 1) {
    for (int i = 0; i < ms; ++i) {
      clock.advanceNs(1'000'000);
      base.step(1e-3);
      mcu.update();
      driver.update();
      pump();
    }
  }
  /// Writes raw bytes into the line towards the host (noise on the wire).
  void injectToHost(const std::vector<std::uint8_t>& bytes) {
    ASSERT_EQ(pty.write(bytes), bytes.size());
    extra_to_host_ += bytes.size();
  }

  core::SimClock clock;
  drivers::PtyPair pty;
  drivers::SerialPort port;
  sim::mcu::KinematicBase base;
  McuBaseController driver;
  sim::mcu::SimulatedMcu mcu;
  std::uint64_t extra_to_host_ = 0;
};

}  // namespace

TEST_F(OverPty, StatusArrivesThroughTheKernel) {
  EXPECT_NE(port.describe().find("/dev/pts/"), std::string::npos);
  stepMs(100);
  EXPECT_TRUE(driver.status().connected);
  EXPECT_EQ(driver.stats().status_rx, 6u);
  EXPECT_EQ(driver.stats().decoder.rejected(), 0u);
  EXPECT_EQ(driver.stats().sequence_gaps, 0u);
  EXPECT_EQ(mcu.firmware().rxRejected(), 0u);
  EXPECT_GT(driver.stats().bytes_rx, 6u * 50u);
}

TEST_F(OverPty, DriveThenWatchdogStopsWheelsJointsHold) {
  robot::JointAngles q{};
  q[3] = 0.25;
  driver.setJointTargets(q);
  for (int t = 0; t < 500; t += 20) {
    driver.setWheelVelocities({2.0, 2.0, 2.0, 2.0});
    stepMs(20);
  }
  EXPECT_DOUBLE_EQ(base.wheelCommand()[2], 2.0);
  EXPECT_NEAR(driver.status().odometry.linear, 2.0 * 0.125,
              2.0 * std::numbers::pi / 4096 / 0.02 * 0.125);
  stepMs(180);  // last command reached the MCU at 481 ms: 199 ms ago
  EXPECT_DOUBLE_EQ(base.wheelCommand()[2], 2.0);
  stepMs(1);  // 200 ms
  EXPECT_EQ(base.wheelCommand(), (robot::WheelSpeeds{}));
  stepMs(300);
  EXPECT_EQ(base.wheelSpeeds(), (robot::WheelSpeeds{}));
  EXPECT_NEAR(driver.status().joints[3], 0.25, 1e-4);
  EXPECT_DOUBLE_EQ(base.jointTargets()[3], 0.25);
  EXPECT_TRUE(driver.status().fault_bits & fault::kWheelWatchdog);
  const double truth = base.encoderCounts()[0] * 2.0 * std::numbers::pi / 4096.0 * 0.125;
  EXPECT_NEAR(driver.status().odometry.pose.x, truth, 1e-12);
}

TEST_F(OverPty, MorphToUasAndBack) {
  stepMs(20);
  auto t = driver.morphTo(LocomotionMode::kAir);
  stepMs(1200);
  ASSERT_EQ(driver.commandStatus(t).state, CommandState::kAccepted)
      << driver.commandStatus(t).detail;
  stepMs(20);
  EXPECT_EQ(driver.status().configuration, LocomotionMode::kAir);
  t = driver.morphTo(LocomotionMode::kGround);
  stepMs(1200);
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kAccepted);
  stepMs(20);
  EXPECT_EQ(driver.status().configuration, LocomotionMode::kGround);
  EXPECT_EQ(driver.stats().decoder.rejected(), 0u);
}

TEST_F(OverPty, NoiseOnTheLineIsRejectedAndTheStreamResyncs) {
  stepMs(30);
  // A burst of noise with stray delimiters, then a torn frame: all rejected, nothing delivered.
  injectToHost({0x55, 0x00, 0x03, 0x99, 0x00, 0x07, 0x01, 0x83, 0x0c});
  stepMs(60);
  const auto& st = driver.stats();
  EXPECT_EQ(st.decoder.rejected(), 3u);  // "55", "03 99", torn + next status
  EXPECT_EQ(st.decoder.resyncs, 1u);
  EXPECT_EQ(st.sequence_gaps, 1u);  // the status swallowed by the torn frame
  EXPECT_TRUE(driver.status().connected);
}
