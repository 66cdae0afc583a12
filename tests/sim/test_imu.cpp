#include <gtest/gtest.h>

#include <cmath>

#include "core/units.hpp"
#include "sim/imu_sim.hpp"
#include "sim_test_util.hpp"

using namespace morphnav;
using namespace morphnav::sim;
using core::Vec3;

namespace {
ImuParams quietImu() {
  return test_util::quietParams().imu;
}
}  // namespace

TEST(Imu, AtRestMeasuresPlusGOnZ) {
  ImuSim imu(quietImu(), core::kGravity, 1);
  const ImuSample s = imu.sample(5'000'000, 0.005, BodyKinematics{});
  EXPECT_DOUBLE_EQ(s.accel.x(), 0.0);
  EXPECT_DOUBLE_EQ(s.accel.y(), 0.0);
  EXPECT_DOUBLE_EQ(s.accel.z(), core::kGravity);
  EXPECT_EQ(s.gyro, Vec3::Zero());
  // Rolled by 90 deg (left side down... +x rotation): gravity appears on body -y... i.e. the
  // specific force (up in the world) is +y in the body.
  BodyKinematics rolled;
  rolled.orientation = core::quatFromRpy(core::kHalfPi, 0.0, 0.3);
  const ImuSample r = imu.sample(0, 0.005, rolled);
  EXPECT_NEAR(r.accel.y(), core::kGravity, 1e-9);
  EXPECT_NEAR(r.accel.z(), 0.0, 1e-9);
  // Free fall measures nothing.
  BodyKinematics falling;
  falling.accel_world = Vec3(0, 0, -core::kGravity);
  EXPECT_NEAR(imu.sample(0, 0.005, falling).accel.norm(), 0.0, 1e-12);
}

TEST(Imu, WhiteNoiseStatisticsMatchTheDensity) {
  ImuParams p;
  p.accel_bias_walk = p.gyro_bias_walk = 0.0;  // constant bias: mean = g + bias
  ImuSim imu(p, core::kGravity, 7);
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0, gsum = 0.0, gsum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto s = imu.sample(i, 0.005, BodyKinematics{});
    sum += s.accel.z();
    sum2 += s.accel.z() * s.accel.z();
    gsum += s.gyro.x();
    gsum2 += s.gyro.x() * s.gyro.x();
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double gmean = gsum / n, gsd = std::sqrt(gsum2 / n - gmean * gmean);
  EXPECT_NEAR(sd, imu.accelSigma(), 0.03 * imu.accelSigma());
  EXPECT_NEAR(gsd, imu.gyroSigma(), 0.03 * imu.gyroSigma());
  EXPECT_NEAR(imu.accelSigma(), 1.5e-3 * std::sqrt(200.0), 1e-15);
  EXPECT_NEAR(mean, core::kGravity + imu.accelBias().z(), 5.0 * imu.accelSigma() / std::sqrt(n));
  EXPECT_NEAR(gmean, imu.gyroBias().x(), 5.0 * imu.gyroSigma() / std::sqrt(n));
}

TEST(Imu, BiasStatisticsAcrossSeeds) {
  // Turn-on bias ~ N(0, sigma0); after T seconds the random walk adds variance walk^2 T.
  ImuParams p;
  const int seeds = 2000, steps = 100;
  const double dt = 1.0;
  double v0 = 0.0, vt = 0.0;
  for (int s = 0; s < seeds; ++s) {
    ImuSim imu(p, core::kGravity, 1000 + s);
    const double b0 = imu.gyroBias().z();
    v0 += b0 * b0;
    for (int i = 0; i < steps; ++i)
      imu.sample(i, dt, BodyKinematics{});
    const double d = imu.gyroBias().z() - b0;
    vt += d * d;
  }
  v0 /= seeds;
  vt /= seeds;
  const double expect0 = p.gyro_bias_initial_sigma * p.gyro_bias_initial_sigma;
  const double expect_t = p.gyro_bias_walk * p.gyro_bias_walk * steps * dt;
  // Variance estimate of 2000 samples: relative sd sqrt(2/2000) ~ 3 %; allow 4 sd.
  EXPECT_NEAR(v0, expect0, 0.13 * expect0);
  EXPECT_NEAR(vt, expect_t, 0.13 * expect_t);
}

TEST(Imu, SimulationSamplesAt200HzAndSeesHover) {
  Simulation sim(test_util::flatWorld(), robot::builtinM4Profile(),
                 core::Pose3::fromXyzYaw(0, 0, 0, 0), SimParams{});
  sim.runFor(1.0);
  auto samples = sim.takeImuSamples();
  EXPECT_EQ(samples.size(), 200u);
  double z = 0.0;
  for (const auto& s : samples)
    z += s.accel.z();
  EXPECT_NEAR(z / samples.size(), core::kGravity, 0.2);  // bias ~ 0.05, noise averages out
  EXPECT_TRUE(sim.takeImuSamples().empty());
  for (std::size_t i = 1; i < samples.size(); ++i)
    EXPECT_EQ(samples[i].stamp_ns - samples[i - 1].stamp_ns, 5'000'000);
}
