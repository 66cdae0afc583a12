#pragma once
// TUM RGB-D dataset format (https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats):
// reader, association by timestamp and writer. A sequence directory holds
//   rgb.txt, depth.txt        "timestamp path" lines (paths relative to the directory)
//   rgb/*.png, depth/*.png    8-bit colour, 16-bit depth (metres x depth factor, 0 = invalid)
//   groundtruth.txt           optional, "timestamp tx ty tz qx qy qz qw": optical frame in map
//   imu.txt                   optional, ours: "timestamp ax ay az gx gy gz" (body FLU, SI)
//   accelerometer.txt         optional, TUM's "timestamp ax ay az" (used when imu.txt is absent)
//   camera.yaml               optional, ours: intrinsics, depth model, body->camera, rate
// Every problem (missing file, malformed line, unsorted stamps, wrong image type or size) is a
// DatasetError naming the file and the line; nothing asserts on or crashes with file content.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/camera_model.hpp"
#include "slam/slam_types.hpp"

namespace morphnav::slam {

class DatasetError : public std::runtime_error {
 public:
  /// `line` is 1-based, 0 when the problem is not on one line (missing file, image content).
  DatasetError(std::string file, int line, std::string problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string problem_;
};

/// One line of rgb.txt / depth.txt.
struct TumListEntry {
  double stamp_s = 0.0;
  std::string path;
};

/// Longest accepted line of any list file (TUM's are < 100 characters).
inline constexpr std::size_t kMaxTumLineLength = 4096;

/// rgb.txt / depth.txt: "# comment" and blank lines are skipped; every other line is exactly
/// "timestamp path", timestamps finite, >= 0 and strictly increasing, paths relative.
std::vector<TumListEntry> parseTumList(std::string_view text, const std::string& source);

/// groundtruth.txt / an estimate: "timestamp tx ty tz qx qy qz qw", strictly increasing
/// stamps, finite values, quaternion normalised (a zero-length one is an error).
Trajectory parseTumTrajectory(std::string_view text, const std::string& source);
/// The same format, "%.9f" stamps and "%.9g" values, one pose per line, with a header comment.
std::string formatTumTrajectory(const Trajectory& trajectory);

enum class ImuFileKind {
  kImu,            ///< imu.txt: timestamp ax ay az gx gy gz
  kAccelerometer,  ///< accelerometer.txt: timestamp ax ay az (gyro left zero)
};
/// IMU samples, strictly increasing stamps, finite values.
std::vector<ImuMeasurement> parseImu(std::string_view text, const std::string& source,
                                     ImuFileKind kind = ImuFileKind::kImu);

/// Pairs (index into a, index into b) as TUM's associate.py: every pair with
/// |a - b| <= max_dt (plus 1 ns of rounding slack) is a candidate, the smallest |dt| is taken
/// first (ties: smaller a stamp, then smaller b stamp), each stamp is used once; the result is
/// sorted by a's stamp. Inputs need not be sorted.
std::vector<std::pair<std::size_t, std::size_t>> associateStamps(const std::vector<double>& a,
                                                                 const std::vector<double>& b,
                                                                 double max_dt = 0.02);

/// camera.yaml: the camera model plus what the TUM format does not carry.
struct TumCameraInfo {
  CameraModel model;
  double depth_factor = 5000.0;  ///< PNG value per metre (TUM: 5000)
  double rate_hz = 0.0;          ///< nominal frame rate, 0 = unknown
};
TumCameraInfo parseCameraYaml(std::string_view text, const std::string& source);
std::string formatCameraYaml(const TumCameraInfo& camera);

/// One associated RGB-D pair.
struct TumFrameRef {
  double rgb_stamp_s = 0.0;
  double depth_stamp_s = 0.0;
  std::filesystem::path rgb;  ///< absolute (directory / list path)
  std::filesystem::path depth;
};

struct TumSequence {
  std::filesystem::path dir;
  std::vector<TumFrameRef> frames;  ///< associated pairs, sorted by rgb stamp
  std::size_t rgb_count = 0, depth_count = 0;
  Trajectory ground_truth;  ///< empty when groundtruth.txt is absent
  std::vector<ImuMeasurement> imu;
  bool imu_has_gyro = false;            ///< imu.txt (true) or accelerometer.txt (false)
  std::optional<TumCameraInfo> camera;  ///< from camera.yaml
  double depth_factor = 5000.0;         ///< camera.yaml's, else TUM's 5000
};

/// Reads the lists, the optional files and associates rgb with depth (max_dt seconds).
/// Throws DatasetError (missing rgb.txt / depth.txt, malformed files, no associated pair).
TumSequence loadTumSequence(const std::filesystem::path& dir, double max_dt = 0.02);

/// Reads frame i: grey CV_8UC1 from the colour PNG, depth CV_32FC1 metres from the 16-bit
/// PNG. Throws DatasetError naming the file (unreadable, empty, 8-bit depth, sizes differ
/// from each other or from camera.yaml) and std::out_of_range for a bad index.
RgbdInput loadFrame(const TumSequence& sequence, std::size_t i);

/// Depth in metres (CV_32FC1) -> 16-bit PNG values: round(z * factor), clamped to 65535;
/// 0 for z <= 0 or non-finite (invalid).
cv::Mat depthToPng16(const cv::Mat& depth_m, double factor = 5000.0);

/// Writes a sequence in the TUM layout. Each list line is flushed as it is written, so a run
/// stopped half way leaves a readable sequence.
class TumWriter {
 public:
  /// Creates dir, dir/rgb, dir/depth, the list files and camera.yaml. Throws DatasetError.
  TumWriter(const std::filesystem::path& dir, const TumCameraInfo& camera);

  /// rgb: CV_8UC3 in RGB order (as the simulator renders) or CV_8UC1; depth: CV_32FC1 metres.
  /// Sizes must match camera.yaml. Stamps must increase.
  void writeFrame(double stamp_s, const cv::Mat& rgb, const cv::Mat& depth_m);
  /// Pose of the camera optical frame in the map frame (TUM convention).
  void writeGroundTruth(const StampedPose& optical_in_map);
  /// One line of imu.txt and of accelerometer.txt.
  void writeImu(const ImuMeasurement& m);

  std::size_t framesWritten() const { return frames_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::ofstream open(const std::string& name, const char* header);

  std::filesystem::path dir_;
  TumCameraInfo camera_;
  std::ofstream rgb_, depth_, gt_, imu_, accel_;
  std::size_t frames_ = 0;
  double last_frame_stamp_ = -1.0;
};

}  // namespace morphnav::slam
