// Fuzzes the TUM text readers: any input must parse or throw slam::DatasetError, nothing else.
// The first byte picks the reader, so one corpus covers lists, trajectories and IMU files.
#include <cstdint>
#include <string_view>

#include "slam/tum_dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace morphnav::slam;
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 4) {
      case 0:
        (void)parseTumList(text, "fuzz_rgb.txt");
        break;
      case 1:
        (void)formatTumTrajectory(parseTumTrajectory(text, "fuzz_groundtruth.txt"));
        break;
      case 2:
        (void)parseImu(text, "fuzz_imu.txt", ImuFileKind::kImu);
        break;
      default:
        (void)parseImu(text, "fuzz_accelerometer.txt", ImuFileKind::kAccelerometer);
        break;
    }
  } catch (const DatasetError&) {
    // expected for invalid input
  }
  return 0;
}
