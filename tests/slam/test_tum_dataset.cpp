// TUM RGB-D reader / writer: parsing, association (hand-worked cases), round trips through
// the writer, and the errors bad sequences must give.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "slam/tum_dataset.hpp"

using namespace morphnav;
using namespace morphnav::slam;
namespace fs = std::filesystem;

namespace {

// Runs f, which must throw a DatasetError; returns it for inspection.
template <typename F>
DatasetError expectDatasetError(F&& f) {
  try {
    f();
  } catch (const DatasetError& e) {
    return e;
  }
  ADD_FAILURE() << "no DatasetError thrown";
  return DatasetError("", 0, "");
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

fs::path tempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("morphnav_tum_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TumCameraInfo smallCamera() {
  TumCameraInfo c;
  c.model.intrinsics = intrinsicsFromFov(8, 6, 1.5184, 1.0123);
  c.model.depth = {0.4, 6.0, 0.002};
  c.model.body_to_camera = {core::Vec3(0.35, 0.0, 0.25), opticalInBody(0.1)};
  c.depth_factor = 5000.0;
  c.rate_hz = 15.0;
  return c;
}

// A 3-frame 8x6 sequence: colour (R, G, B) = (200, 100, 50) + frame, depth per pixel from
// depthValue(), ground truth and IMU.
float depthValue(int frame, int u, int v) {
  if (u == 0 && v == 0) return 0.0f;                                     // invalid
  if (u == 1 && v == 0) return std::numeric_limits<float>::quiet_NaN();  // invalid
  if (u == 2 && v == 0) return -1.0f;                                    // invalid
  if (u == 3 && v == 0) return 20.0f;                                    // > 13.107 m: clamped
  return 0.4f + 0.0123457f * static_cast<float>(u + 8 * v) + 0.1f * static_cast<float>(frame);
}

fs::path writeSmallSequence(const std::string& name) {
  const fs::path dir = tempDir(name);
  TumWriter w(dir, smallCamera());
  for (int i = 0; i < 3; ++i) {
    const double t = 10.0 + i / 15.0;
    cv::Mat rgb(6, 8, CV_8UC3, cv::Scalar(200 + i, 100, 50));
    cv::Mat depth(6, 8, CV_32FC1);
    for (int v = 0; v < 6; ++v)
      for (int u = 0; u < 8; ++u)
        depth.at<float>(v, u) = depthValue(i, u, v);
    w.writeFrame(t, rgb, depth);
    w.writeGroundTruth(
        {t, core::Pose3{core::Vec3(1.0 + i, -2.5, 0.25), core::quatFromRpy(0.1, -0.2, 0.3 * i)}});
    ImuMeasurement m;
    m.stamp_s = t;
    m.accel = core::Vec3(0.1 * i, -0.2, 9.80665);
    m.gyro = core::Vec3(0.001, -0.002, 0.3 + i);
    w.writeImu(m);
  }
  EXPECT_EQ(w.framesWritten(), 3u);
  return dir;
}

}  // namespace

// --- list files ---

TEST(TumList, ParsesCommentsBlankLinesAndCrLf) {
  const auto l = parseTumList(
      "# color images\n# file: 'x.bag'\n\n1305031102.175304 rgb/1305031102.175304.png\r\n"
      "  1305031102.211214\trgb/b.png  \n",
      "rgb.txt");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_DOUBLE_EQ(l[0].stamp_s, 1305031102.175304);
  EXPECT_EQ(l[0].path, "rgb/1305031102.175304.png");
  EXPECT_DOUBLE_EQ(l[1].stamp_s, 1305031102.211214);
  EXPECT_EQ(l[1].path, "rgb/b.png");
  EXPECT_TRUE(parseTumList("", "rgb.txt").empty());
}

TEST(TumList, RejectsBadLinesNamingFileAndLine) {
  struct Case {
    const char* text;
    int line;
    const char* problem;
  } cases[] = {
      {"1.0 a.png\n0.5 b.png\n", 2, "not sorted"},
      {"1.0 a.png\n1.0 b.png\n", 2, "duplicate timestamp"},
      {"# c\n-1.0 a.png\n", 2, "negative"},
      {"nan a.png\n", 1, "not a finite number"},
      {"inf a.png\n", 1, "not a finite number"},
      {"1.0x a.png\n", 1, "not a number"},
      {"1.0\n", 1, "expected 2 fields 'timestamp path', got 1"},
      {"1.0 a.png extra\n", 1, "got 3"},
      {"1.0 /etc/passwd\n", 1, "relative"},
  };
  for (const auto& c : cases) {
    const auto e = expectDatasetError([&] { parseTumList(c.text, "seq/rgb.txt"); });
    EXPECT_EQ(e.file(), "seq/rgb.txt") << c.text;
    EXPECT_EQ(e.line(), c.line) << c.text;
    EXPECT_TRUE(contains(e.problem(), c.problem)) << c.text << " -> " << e.what();
    EXPECT_TRUE(contains(e.what(), "seq/rgb.txt:" + std::to_string(c.line) + ": ")) << e.what();
  }
  const std::string long_line = "1.0 " + std::string(5000, 'a') + "\n";
  const auto e = expectDatasetError([&] { parseTumList(long_line, "rgb.txt"); });
  EXPECT_TRUE(contains(e.problem(), "5004 characters long")) << e.what();
}

// --- trajectories and IMU ---

TEST(TumTrajectory, ParsesAndNormalisesTheQuaternion) {
  const auto t = parseTumTrajectory("# gt\n1.5 1 2 3 0 0 0 2\n2.5 -1 0 0.5 0 0 1 1\n", "gt.txt");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0].stamp_s, 1.5);
  EXPECT_EQ(t[0].pose.position, core::Vec3(1, 2, 3));
  EXPECT_DOUBLE_EQ(t[0].pose.orientation.w(), 1.0);
  // (0, 0, 1, 1) / sqrt(2): 90 deg about z.
  EXPECT_NEAR(t[1].pose.orientation.z(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(t[1].pose.yaw(), M_PI / 2, 1e-12);
}

TEST(TumTrajectory, RejectsNanZeroQuaternionAndUnsorted) {
  auto e = expectDatasetError(
      [] { parseTumTrajectory("1 0 0 0 0 0 0 1\n2 0 nan 0 0 0 0 1\n", "groundtruth.txt"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_TRUE(contains(e.problem(), "ty: 'nan' is not a finite number")) << e.what();
  e = expectDatasetError([] { parseTumTrajectory("1 0 0 0 0 0 0 0\n", "gt.txt"); });
  EXPECT_TRUE(contains(e.problem(), "zero length")) << e.what();
  e = expectDatasetError([] { parseTumTrajectory("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "g"); });
  EXPECT_TRUE(contains(e.problem(), "not sorted")) << e.what();
  e = expectDatasetError([] { parseTumTrajectory("1 0 0 0 0 0 1\n", "g"); });
  EXPECT_TRUE(contains(e.problem(), "expected 8 fields")) << e.what();
}

TEST(TumTrajectory, FormatRoundTripsToNineDigits) {
  Trajectory in;
  in.push_back({1305031102.1753, core::Pose3{core::Vec3(1.23456789012, -0.000123456789, 42.5),
                                             core::quatFromRpy(0.3, -0.2, 2.9)}});
  in.push_back({1305031102.2, core::Pose3{core::Vec3(0, 0, 0), core::Quat::Identity()}});
  const std::string text = formatTumTrajectory(in);
  EXPECT_TRUE(contains(text, "\n1305031102.2000000")) << text;
  EXPECT_TRUE(contains(text, " 1.23456789 -0.000123456789 42.5 ")) << text;
  const auto out = parseTumTrajectory(text, "t.txt");
  ASSERT_EQ(out.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(out[i].stamp_s, in[i].stamp_s, 1e-6);
    EXPECT_LT((out[i].pose.position - in[i].pose.position).norm(), 1e-8);
    EXPECT_LT(out[i].pose.orientation.angularDistance(in[i].pose.orientation), 1e-8);
  }
}

TEST(TumImu, ParsesBothFormatsAndRejectsWrongColumns) {
  const auto imu = parseImu("# t ax ay az gx gy gz\n0.005 0.1 0.2 9.8 0.01 0.02 0.03\n", "imu.txt");
  ASSERT_EQ(imu.size(), 1u);
  EXPECT_DOUBLE_EQ(imu[0].stamp_s, 0.005);
  EXPECT_EQ(imu[0].accel, core::Vec3(0.1, 0.2, 9.8));
  EXPECT_EQ(imu[0].gyro, core::Vec3(0.01, 0.02, 0.03));
  const auto acc =
      parseImu("1.0 -0.1 9.7 0.2\n1.1 0 9.8 0\n", "accelerometer.txt", ImuFileKind::kAccelerometer);
  ASSERT_EQ(acc.size(), 2u);
  EXPECT_EQ(acc[0].accel, core::Vec3(-0.1, 9.7, 0.2));
  EXPECT_EQ(acc[0].gyro, core::Vec3::Zero());
  const auto e = expectDatasetError([] { parseImu("1.0 -0.1 9.7 0.2\n", "imu.txt"); });
  EXPECT_EQ(e.line(), 1);
  EXPECT_TRUE(contains(e.problem(), "expected 7 fields 'timestamp ax ay az gx gy gz', got 4"));
}

// --- association ---

TEST(TumAssociate, GreedySmallestDifferenceFirstEachStampOnce) {
  // Candidates (|dt| <= 0.02): (a0,b0) .010, (a1,b1) .013, (a2,b3) .014, (a2,b2) .016,
  // (a1,b2) .017, (a0,b1) .020, (a3,b3) .020. Greedy takes .010, .013, .014; the rest reuse a
  // stamp, so a3 (whose nearest depth is b3) stays unmatched and b2 is never used.
  const std::vector<double> a = {1.00, 1.033, 1.066, 1.10};
  const std::vector<double> b = {0.99, 1.02, 1.05, 1.08, 1.2};
  const auto m = associateStamps(a, b, 0.02);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0], std::make_pair(std::size_t{0}, std::size_t{0}));
  EXPECT_EQ(m[1], std::make_pair(std::size_t{1}, std::size_t{1}));
  EXPECT_EQ(m[2], std::make_pair(std::size_t{2}, std::size_t{3}));
  // With max_dt 0.1 the first three pairs are the same; a3 then takes b2 (0.05), the nearest
  // stamp still free (b4 = 1.2 is 0.1 away).
  const auto wide = associateStamps(a, b, 0.1);
  ASSERT_EQ(wide.size(), 4u);
  EXPECT_EQ(wide[3], std::make_pair(std::size_t{3}, std::size_t{2}));
}

TEST(TumAssociate, BoundaryIsInclusiveAndResultSortedByFirstStamp) {
  EXPECT_EQ(associateStamps({1.00}, {1.02}).size(), 1u);  // |dt| = max_dt exactly
  EXPECT_TRUE(associateStamps({1.00}, {1.0201}).empty());
  // Unsorted input: the result is ordered by a's stamps.
  const auto m = associateStamps({2.0, 1.0}, {1.005, 2.001}, 0.02);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0], std::make_pair(std::size_t{1}, std::size_t{0}));
  EXPECT_EQ(m[1], std::make_pair(std::size_t{0}, std::size_t{1}));
  // A tie (both 0.01 from 1.0): the smaller b stamp wins, as associate.py's tuple sort.
  const auto tie = associateStamps({1.0}, {1.01, 0.99}, 0.02);
  ASSERT_EQ(tie.size(), 1u);
  EXPECT_EQ(tie[0].second, 1u);
}

// --- writer -> reader round trip ---

TEST(TumRoundTrip, WriterOutputReadsBackToTheQuantisation) {
  const fs::path dir = writeSmallSequence("roundtrip");
  for (const char* f : {"rgb.txt", "depth.txt", "groundtruth.txt", "imu.txt", "accelerometer.txt",
                        "camera.yaml", "rgb", "depth"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const TumSequence seq = loadTumSequence(dir);
  ASSERT_EQ(seq.frames.size(), 3u);
  EXPECT_EQ(seq.frames[1].rgb, dir / "rgb/10.066667.png");
  EXPECT_DOUBLE_EQ(seq.frames[1].rgb_stamp_s, 10.066667);
  ASSERT_TRUE(seq.camera.has_value());
  const TumCameraInfo cam = smallCamera();
  EXPECT_EQ(seq.camera->model.intrinsics.width, 8);
  EXPECT_EQ(seq.camera->model.intrinsics.fx, cam.model.intrinsics.fx);  // %.17g: exact
  EXPECT_EQ(seq.camera->model.intrinsics.cx, 3.5);
  EXPECT_EQ(seq.camera->model.body_to_camera.orientation.coeffs(),
            cam.model.body_to_camera.orientation.coeffs());
  EXPECT_EQ(seq.camera->rate_hz, 15.0);
  EXPECT_EQ(seq.depth_factor, 5000.0);

  for (std::size_t i = 0; i < 3; ++i) {
    const RgbdInput f = loadFrame(seq, i);
    ASSERT_EQ(f.gray.type(), CV_8UC1);
    ASSERT_EQ(f.depth.type(), CV_32FC1);
    // OpenCV's 8-bit grey: (9798 R + 19235 G + 3735 B + 2^14) >> 15; (200, 100, 50) -> 124,
    // (201, 100, 50) -> 125.
    const int expected_grey =
        (9798 * (200 + static_cast<int>(i)) + 19235 * 100 + 3735 * 50 + 16384) >> 15;
    EXPECT_EQ(f.gray.at<std::uint8_t>(3, 4), expected_grey);
    if (i == 0) {
      EXPECT_EQ(expected_grey, 124);
    }
    for (int v = 0; v < 6; ++v) {
      for (int u = 0; u < 8; ++u) {
        const float z = depthValue(static_cast<int>(i), u, v);
        double q = std::isfinite(z) && z > 0 ? std::round(z * 5000.0) : 0.0;
        q = std::min(q, 65535.0);
        EXPECT_NEAR(f.depth.at<float>(v, u), q / 5000.0, 1e-6) << u << "," << v;
      }
    }
    EXPECT_NEAR(f.depth.at<float>(0, 3), 65535.0 / 5000.0, 1e-6);  // clamped
  }
  ASSERT_EQ(seq.ground_truth.size(), 3u);
  EXPECT_LT((seq.ground_truth[2].pose.position - core::Vec3(3.0, -2.5, 0.25)).norm(), 1e-9);
  EXPECT_LT(seq.ground_truth[2].pose.orientation.angularDistance(core::quatFromRpy(0.1, -0.2, 0.6)),
            1e-8);
  ASSERT_EQ(seq.imu.size(), 3u);
  EXPECT_TRUE(seq.imu_has_gyro);
  EXPECT_LT((seq.imu[2].gyro - core::Vec3(0.001, -0.002, 2.3)).norm(), 1e-9);

  // accelerometer.txt alone (TUM's file) is read when imu.txt is absent.
  fs::remove(dir / "imu.txt");
  const TumSequence acc = loadTumSequence(dir);
  EXPECT_FALSE(acc.imu_has_gyro);
  ASSERT_EQ(acc.imu.size(), 3u);
  EXPECT_LT((acc.imu[1].accel - core::Vec3(0.1, -0.2, 9.80665)).norm(), 1e-9);
  fs::remove_all(dir);
}

TEST(TumRoundTrip, DepthPngQuantisation) {
  cv::Mat z(1, 6, CV_32FC1);
  const float vals[6] = {0.00011f, 1.00009f, 1.0001f, 13.107f, 13.2f, -0.5f};
  for (int i = 0; i < 6; ++i)
    z.at<float>(0, i) = vals[i];
  const cv::Mat png = depthToPng16(z);
  ASSERT_EQ(png.type(), CV_16UC1);
  // x 5000: 0.55 -> 1, 5000.45 -> 5000, 5000.5 -> 5001, 65535.0 -> 65535, 66000 -> clamped,
  // negative -> 0 (invalid).
  const std::uint16_t expected[6] = {1, 5000, 5001, 65535, 65535, 0};
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(png.at<std::uint16_t>(0, i), expected[i]) << i;
}

TEST(TumRoundTrip, PartialRunIsReadable) {
  const fs::path dir = tempDir("partial");
  TumWriter w(dir, smallCamera());
  w.writeFrame(0.0, cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3)),
               cv::Mat(6, 8, CV_32FC1, cv::Scalar(1.0)));
  // The writer is still open: the lists are flushed already.
  const TumSequence seq = loadTumSequence(dir);
  EXPECT_EQ(seq.frames.size(), 1u);
  EXPECT_FLOAT_EQ(loadFrame(seq, 0).depth.at<float>(5, 7), 1.0f);
  EXPECT_THROW(w.writeFrame(0.0, cv::Mat(6, 8, CV_8UC3), cv::Mat(6, 8, CV_32FC1)), DatasetError);
  EXPECT_THROW(w.writeFrame(1.0, cv::Mat(5, 8, CV_8UC3), cv::Mat(5, 8, CV_32FC1)), DatasetError);
  fs::remove_all(dir);
}

// --- bad sequences ---

TEST(TumBadInput, MissingDirectoryAndFiles) {
  auto e = expectDatasetError([] { loadTumSequence("/nonexistent/morphnav_seq"); });
  EXPECT_TRUE(contains(e.problem(), "not a directory"));
  const fs::path dir = writeSmallSequence("missing");
  fs::remove(dir / "depth.txt");
  e = expectDatasetError([&] { loadTumSequence(dir); });
  EXPECT_EQ(e.file(), (dir / "depth.txt").string());
  EXPECT_TRUE(contains(e.problem(), "no such file"));
  fs::remove_all(dir);

  const fs::path dir2 = writeSmallSequence("missing_png");
  const TumSequence seq = loadTumSequence(dir2);
  fs::remove(seq.frames[1].depth);
  e = expectDatasetError([&] { loadFrame(seq, 1); });
  EXPECT_EQ(e.file(), seq.frames[1].depth.string());
  EXPECT_TRUE(contains(e.problem(), "missing depth image"));
  EXPECT_THROW(loadFrame(seq, 3), std::out_of_range);
  fs::remove_all(dir2);
}

TEST(TumBadInput, UnsortedAndMismatchedTimestamps) {
  const fs::path dir = writeSmallSequence("stamps");
  const std::string rgb = readFile(dir / "rgb.txt");
  writeFile(dir / "rgb.txt", rgb + "10.05 rgb/10.000000.png\n");  // line 6, before 10.133333
  auto e = expectDatasetError([&] { loadTumSequence(dir); });
  EXPECT_EQ(e.file(), (dir / "rgb.txt").string());
  EXPECT_EQ(e.line(), 6);
  EXPECT_TRUE(contains(e.problem(), "not sorted"));
  writeFile(dir / "rgb.txt", rgb);
  // Depth one second later than every colour image: nothing associates.
  writeFile(dir / "depth.txt", "11.0 depth/10.000000.png\n11.066667 depth/10.066667.png\n");
  e = expectDatasetError([&] { loadTumSequence(dir); });
  EXPECT_TRUE(contains(e.problem(), "within 0.020 s")) << e.what();
  // A larger max_dt associates them.
  EXPECT_EQ(loadTumSequence(dir, 1.01).frames.size(), 2u);
  fs::remove_all(dir);
}

TEST(TumBadInput, EightBitDepthEmptyAndWronglySizedImages) {
  const fs::path dir = writeSmallSequence("images");
  const TumSequence seq = loadTumSequence(dir);
  // 8-bit depth.
  cv::imwrite(seq.frames[0].depth.string(), cv::Mat(6, 8, CV_8UC1, cv::Scalar(7)));
  auto e = expectDatasetError([&] { loadFrame(seq, 0); });
  EXPECT_EQ(e.file(), seq.frames[0].depth.string());
  EXPECT_TRUE(contains(e.problem(), "8-bit")) << e.what();
  // Empty file.
  writeFile(seq.frames[1].rgb, "");
  e = expectDatasetError([&] { loadFrame(seq, 1); });
  EXPECT_EQ(e.file(), seq.frames[1].rgb.string());
  EXPECT_TRUE(contains(e.problem(), "empty or unreadable colour image")) << e.what();
  // Colour and depth both 10x6: sizes agree with each other but not with camera.yaml.
  cv::imwrite(seq.frames[2].rgb.string(), cv::Mat(6, 10, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite(seq.frames[2].depth.string(), cv::Mat(6, 10, CV_16UC1, cv::Scalar(5000)));
  e = expectDatasetError([&] { loadFrame(seq, 2); });
  EXPECT_TRUE(contains(e.problem(), "image is 10x6 but camera.yaml says 8x6")) << e.what();
  // Colour and depth of different sizes.
  cv::imwrite(seq.frames[2].depth.string(), cv::Mat(5, 10, CV_16UC1, cv::Scalar(5000)));
  e = expectDatasetError([&] { loadFrame(seq, 2); });
  EXPECT_EQ(e.file(), seq.frames[2].depth.string());
  EXPECT_TRUE(contains(e.problem(), "depth image is 10x5 but its colour image")) << e.what();
  fs::remove_all(dir);
}

TEST(TumBadInput, NanInGroundTruthAndBadCameraYaml) {
  const fs::path dir = writeSmallSequence("gt");
  writeFile(dir / "groundtruth.txt", "# gt\n10.0 0 0 0 0 0 0 1\n10.1 0 0 NaN 0 0 0 1\n");
  auto e = expectDatasetError([&] { loadTumSequence(dir); });
  EXPECT_EQ(e.file(), (dir / "groundtruth.txt").string());
  EXPECT_EQ(e.line(), 3);
  EXPECT_TRUE(contains(e.problem(), "tz: 'NaN' is not a finite number")) << e.what();
  fs::remove(dir / "groundtruth.txt");
  const std::string yaml = readFile(dir / "camera.yaml");
  writeFile(dir / "camera.yaml", yaml + "extra_key: 1\n");
  e = expectDatasetError([&] { loadTumSequence(dir); });
  EXPECT_EQ(e.file(), (dir / "camera.yaml").string());
  EXPECT_TRUE(contains(e.what(), "extra_key")) << e.what();
  writeFile(dir / "camera.yaml", "camera: {width: 8, height: 6, fx: -1, fy: 1, cx: 0, cy: 0}\n");
  e = expectDatasetError([&] { loadTumSequence(dir); });
  EXPECT_TRUE(contains(e.what(), "camera.fx")) << e.what();
  fs::remove_all(dir);
}
