// TUM sequences on disk: loading a directory, reading frames, writing a sequence.
#include <cmath>
#include <cstdio>
#include <iterator>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/tum_dataset.hpp"

namespace morphnav::slam {

namespace fs = std::filesystem;

namespace {

std::string readTextFile(const fs::path& path, const char* what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw DatasetError(path.string(), 0, std::string("no such file (expected ") + what + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DatasetError(path.string(), 0, "cannot open for reading");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string sizeText(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

cv::Mat readImage(const fs::path& path, const char* what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw DatasetError(path.string(), 0, std::string("missing ") + what + " image");
  cv::Mat img;
  try {
    img = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw DatasetError(path.string(), 0, std::string("cannot decode ") + what + " image");
  }
  if (img.empty())
    throw DatasetError(path.string(), 0, std::string("empty or unreadable ") + what + " image");
  return img;
}

}  // namespace

TumSequence loadTumSequence(const fs::path& dir, double max_dt) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw DatasetError(dir.string(), 0, "not a directory (expected a TUM RGB-D sequence)");
  TumSequence seq;
  seq.dir = dir;
  const fs::path rgb_file = dir / "rgb.txt", depth_file = dir / "depth.txt";
  const auto rgb = parseTumList(readTextFile(rgb_file, "timestamp path lines"), rgb_file.string());
  const auto depth =
      parseTumList(readTextFile(depth_file, "timestamp path lines"), depth_file.string());
  seq.rgb_count = rgb.size();
  seq.depth_count = depth.size();
  if (rgb.empty()) throw DatasetError(rgb_file.string(), 0, "lists no image");
  if (depth.empty()) throw DatasetError(depth_file.string(), 0, "lists no image");

  if (fs::exists(dir / "camera.yaml", ec)) {
    const fs::path f = dir / "camera.yaml";
    seq.camera = parseCameraYaml(readTextFile(f, "camera description"), f.string());
    seq.depth_factor = seq.camera->depth_factor;
  }
  if (fs::exists(dir / "groundtruth.txt", ec)) {
    const fs::path f = dir / "groundtruth.txt";
    seq.ground_truth = parseTumTrajectory(readTextFile(f, "poses"), f.string());
  }
  if (fs::exists(dir / "imu.txt", ec)) {
    const fs::path f = dir / "imu.txt";
    seq.imu = parseImu(readTextFile(f, "IMU samples"), f.string(), ImuFileKind::kImu);
    seq.imu_has_gyro = true;
  } else if (fs::exists(dir / "accelerometer.txt", ec)) {
    const fs::path f = dir / "accelerometer.txt";
    seq.imu =
        parseImu(readTextFile(f, "accelerometer samples"), f.string(), ImuFileKind::kAccelerometer);
  }

  std::vector<double> ts_rgb, ts_depth;
  for (const auto& e : rgb)
    ts_rgb.push_back(e.stamp_s);
  for (const auto& e : depth)
    ts_depth.push_back(e.stamp_s);
  for (const auto& [i, j] : associateStamps(ts_rgb, ts_depth, max_dt))
    seq.frames.push_back(
        {rgb[i].stamp_s, depth[j].stamp_s, dir / rgb[i].path, dir / depth[j].path});
  if (seq.frames.empty()) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "no rgb stamp (%.6f .. %.6f) is within %.3f s of a depth stamp in depth.txt "
                  "(%.6f .. %.6f)",
                  ts_rgb.front(), ts_rgb.back(), max_dt, ts_depth.front(), ts_depth.back());
    throw DatasetError(rgb_file.string(), 0, buf);
  }
  return seq;
}

RgbdInput loadFrame(const TumSequence& seq, std::size_t i) {
  if (i >= seq.frames.size())
    throw std::out_of_range("frame " + std::to_string(i) + " of " +
                            std::to_string(seq.frames.size()));
  const TumFrameRef& ref = seq.frames[i];
  const cv::Mat rgb = readImage(ref.rgb, "colour");
  const cv::Mat depth = readImage(ref.depth, "depth");
  if (depth.type() != CV_16UC1) {
    const std::string got = depth.depth() == CV_8U ? "an 8-bit" : "a non-16-bit";
    throw DatasetError(ref.depth.string(), 0,
                       "depth image is " + got + " image with " + std::to_string(depth.channels()) +
                           " channel(s) (expected 16-bit single channel, metres x " +
                           std::to_string(static_cast<int>(seq.depth_factor)) + ")");
  }
  RgbdInput out;
  out.stamp_s = ref.rgb_stamp_s;
  switch (rgb.type()) {
    case CV_8UC1:
      out.gray = rgb;
      break;
    case CV_8UC3:
      cv::cvtColor(rgb, out.gray, cv::COLOR_BGR2GRAY);
      break;
    case CV_8UC4:
      cv::cvtColor(rgb, out.gray, cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw DatasetError(ref.rgb.string(), 0,
                         "colour image must be 8-bit grey, BGR or BGRA (got OpenCV type " +
                             std::to_string(rgb.type()) + ")");
  }
  if (rgb.size() != depth.size()) {
    throw DatasetError(ref.depth.string(), 0,
                       "depth image is " + sizeText(depth.cols, depth.rows) +
                           " but its colour image " + ref.rgb.string() + " is " +
                           sizeText(rgb.cols, rgb.rows));
  }
  if (seq.camera) {
    const auto& k = seq.camera->model.intrinsics;
    if (rgb.cols != k.width || rgb.rows != k.height) {
      throw DatasetError(ref.rgb.string(), 0,
                         "image is " + sizeText(rgb.cols, rgb.rows) + " but camera.yaml says " +
                             sizeText(k.width, k.height));
    }
  }
  depth.convertTo(out.depth, CV_32FC1, 1.0 / seq.depth_factor);
  return out;
}

cv::Mat depthToPng16(const cv::Mat& depth_m, double factor) {
  CV_Assert(depth_m.type() == CV_32FC1);
  cv::Mat out(depth_m.size(), CV_16UC1);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* src = depth_m.ptr<float>(v);
    auto* dst = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const double z = src[u];
      if (!std::isfinite(z) || z <= 0.0) {
        dst[u] = 0;
        continue;
      }
      const double q = std::round(z * factor);
      dst[u] = static_cast<std::uint16_t>(q >= 65535.0 ? 65535.0 : q);
    }
  }
  return out;
}

TumWriter::TumWriter(const fs::path& dir, const TumCameraInfo& camera)
    : dir_(dir), camera_(camera) {
  std::error_code ec;
  fs::create_directories(dir / "rgb", ec);
  if (!ec) fs::create_directories(dir / "depth", ec);
  if (ec) throw DatasetError(dir.string(), 0, "cannot create the directory: " + ec.message());
  {
    std::ofstream yaml = open("camera.yaml", nullptr);
    yaml << formatCameraYaml(camera);
    if (!yaml.flush()) throw DatasetError((dir / "camera.yaml").string(), 0, "write failed");
  }
  rgb_ = open("rgb.txt", "# color images\n# timestamp filename\n");
  depth_ = open("depth.txt", "# depth maps\n# timestamp filename\n");
  gt_ = open("groundtruth.txt",
             "# ground truth trajectory: camera optical frame in the map frame\n"
             "# timestamp tx ty tz qx qy qz qw\n");
  imu_ = open("imu.txt",
              "# imu: body FLU frame, specific force m/s^2, angular rate rad/s\n"
              "# timestamp ax ay az gx gy gz\n");
  accel_ = open("accelerometer.txt",
                "# accelerometer data: body FLU frame, m/s^2\n# timestamp ax ay az\n");
}

std::ofstream TumWriter::open(const std::string& name, const char* header) {
  std::ofstream f(dir_ / name, std::ios::binary | std::ios::trunc);
  if (!f) throw DatasetError((dir_ / name).string(), 0, "cannot open for writing");
  if (header) f << header << std::flush;
  return f;
}

void TumWriter::writeFrame(double stamp_s, const cv::Mat& rgb, const cv::Mat& depth_m) {
  const auto& k = camera_.model.intrinsics;
  char name[64];
  std::snprintf(name, sizeof name, "%.6f.png", stamp_s);
  const std::string what = "frame " + std::string(name);
  if (!(stamp_s >= 0.0) || !std::isfinite(stamp_s) || stamp_s <= last_frame_stamp_)
    throw DatasetError(dir_.string(), 0, what + ": stamps must be finite, >= 0 and increasing");
  if (rgb.cols != k.width || rgb.rows != k.height || depth_m.cols != k.width ||
      depth_m.rows != k.height) {
    throw DatasetError(dir_.string(), 0,
                       what + ": images are " + sizeText(rgb.cols, rgb.rows) + " / " +
                           sizeText(depth_m.cols, depth_m.rows) + ", camera.yaml says " +
                           sizeText(k.width, k.height));
  }
  if ((rgb.type() != CV_8UC3 && rgb.type() != CV_8UC1) || depth_m.type() != CV_32FC1)
    throw DatasetError(dir_.string(), 0, what + ": expected CV_8UC3/CV_8UC1 and CV_32FC1 images");
  cv::Mat bgr;
  if (rgb.type() == CV_8UC3) {
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  } else {
    bgr = rgb;
  }
  const std::string rgb_rel = std::string("rgb/") + name, depth_rel = std::string("depth/") + name;
  if (!cv::imwrite((dir_ / rgb_rel).string(), bgr))
    throw DatasetError((dir_ / rgb_rel).string(), 0, "cannot write the PNG");
  if (!cv::imwrite((dir_ / depth_rel).string(), depthToPng16(depth_m, camera_.depth_factor)))
    throw DatasetError((dir_ / depth_rel).string(), 0, "cannot write the PNG");
  char line[128];
  std::snprintf(line, sizeof line, "%.6f %s\n", stamp_s, rgb_rel.c_str());
  rgb_ << line << std::flush;
  std::snprintf(line, sizeof line, "%.6f %s\n", stamp_s, depth_rel.c_str());
  depth_ << line << std::flush;
  imu_.flush();  // IMU lines up to this frame, so a stopped run stays consistent
  accel_.flush();
  if (!rgb_ || !depth_) throw DatasetError(dir_.string(), 0, "writing rgb.txt / depth.txt failed");
  last_frame_stamp_ = stamp_s;
  ++frames_;
}

void TumWriter::writeGroundTruth(const StampedPose& s) {
  const auto& p = s.pose.position;
  const auto& q = s.pose.orientation;
  char line[256];
  std::snprintf(line, sizeof line, "%.9f %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", s.stamp_s, p.x(),
                p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  gt_ << line << std::flush;
  if (!gt_) throw DatasetError((dir_ / "groundtruth.txt").string(), 0, "write failed");
}

void TumWriter::writeImu(const ImuMeasurement& m) {
  char line[256];
  std::snprintf(line, sizeof line, "%.9f %.9g %.9g %.9g %.9g %.9g %.9g\n", m.stamp_s, m.accel.x(),
                m.accel.y(), m.accel.z(), m.gyro.x(), m.gyro.y(), m.gyro.z());
  imu_ << line;
  std::snprintf(line, sizeof line, "%.9f %.9g %.9g %.9g\n", m.stamp_s, m.accel.x(), m.accel.y(),
                m.accel.z());
  accel_ << line;
  if (!imu_ || !accel_) throw DatasetError(dir_.string(), 0, "writing imu.txt failed");
}

}  // namespace morphnav::slam
