// `morphnav slam-eval`: numbers on a hand-computed pair of TUM files, exit 2 on bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../support/run_process.hpp"

using morphnav::testutil::runCommand;
namespace fs = std::filesystem;

namespace {

const std::string kExe = MORPHNAV_EXE;

// Ground truth: a 2 m square at z = 0 plus an apex (1, 1, 1). The estimate is the ground
// truth with z perturbations +0.1, -0.1, +0.1, -0.1 on the corners, rotated by +90 deg about
// z and shifted by (5, -3, 2), stamps jittered by < 0.02 s. The perturbations do not change
// the best alignment (they sum to zero and are orthogonal to the square's moments), so the
// per-pair ATE errors are 0.1, 0.1, 0.1, 0.1, 0: RMSE = 0.1 sqrt(0.8), mean 0.08, median 0.1.
const char* kGroundTruth =
    "# timestamp tx ty tz qx qy qz qw\n"
    "0 0 0 0 0 0 0 1\n1 2 0 0 0 0 0 1\n2 2 2 0 0 0 0 1\n3 0 2 0 0 0 0 1\n4 1 1 1 0 0 0 1\n";
const char* kEstimate =
    "0.005 5 -3 2.1 0 0 0 1\n1.0 5 -1 1.9 0 0 0 1\n1.99 3 -1 2.1 0 0 0 1\n"
    "3.01 3 -3 1.9 0 0 0 1\n4.0 4 -2 3 0 0 0 1\n";

class CliSlamEval : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("morphnav_slam_eval_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "run");
    write("gt.txt", kGroundTruth);
    write("run/est.txt", kEstimate);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string eval(const std::string& est, const std::string& gt, const std::string& extra = "") {
    return kExe + " slam-eval " + est + " " + gt + " " + extra;
  }
  fs::path dir_;
};

}  // namespace

TEST_F(CliSlamEval, JsonHasHandComputedAte) {
  const auto r = runCommand(eval(path("run/est.txt"), path("gt.txt"), "--json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["pairs"].get<int>(), 5);
  EXPECT_NEAR(doc["ate_m"]["rmse"].get<double>(), 0.1 * std::sqrt(0.8), 1e-9);
  EXPECT_NEAR(doc["ate_m"]["mean"].get<double>(), 0.08, 1e-9);
  EXPECT_NEAR(doc["ate_m"]["median"].get<double>(), 0.1, 1e-9);
  EXPECT_NEAR(doc["ate_m"]["max"].get<double>(), 0.1, 1e-9);
  for (const char* k : {"rpe_1m", "rpe_1s"}) {
    ASSERT_TRUE(doc.contains(k)) << k;
    EXPECT_TRUE(doc[k].contains("trans_m")) << k;
    EXPECT_TRUE(doc[k].contains("rot_deg")) << k;
  }
  // RPE: consecutive pairs both per 1 s (stamps 0..4) and per 1 m (steps of 2, 2, 2, 1.73 m).
  // All orientations are identity, so E's translation = Rz(90) (p_k+1 - p_k) - (g_k+1 - g_k):
  //   (0,2,-0.2)-(2,0,0), (-2,0,0.2)-(0,2,0), (0,-2,-0.2)-(-2,0,0): |.|^2 = 8.04 each;
  //   (1,1,1.1)-(1,-1,1) = (0,2,0.1): 4.01.  RMSE = sqrt((3 * 8.04 + 4.01) / 4).
  for (const char* k : {"rpe_1m", "rpe_1s"}) {
    EXPECT_EQ(doc[k]["pairs"].get<int>(), 4) << k;
    EXPECT_NEAR(doc[k]["trans_m"]["rmse"].get<double>(), std::sqrt((3 * 8.04 + 4.01) / 4), 1e-9);
    EXPECT_NEAR(doc[k]["trans_m"]["max"].get<double>(), std::sqrt(8.04), 1e-9);
    EXPECT_NEAR(doc[k]["rot_deg"]["max"].get<double>(), 0.0, 1e-9);
  }
  EXPECT_NEAR(doc["rpe_1m"]["trans_pct"].get<double>(), 100 * std::sqrt((3 * 8.04 + 4.01) / 4),
              1e-7);
  EXPECT_FALSE(doc.contains("frames"));  // no slam_summary.json yet
}

TEST_F(CliSlamEval, TableAndSlamSummaryFields) {
  write("run/slam_summary.json",
        R"({"frames": 120, "tracking_losses": 1, "relocalizations": 1, "loop_closures": 2,
            "ms_per_frame": 7.5, "keyframes": 14, "other": true})");
  const auto r = runCommand(eval(path("run/est.txt"), path("gt.txt")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ATE (m)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.0894"), std::string::npos) << r.out;  // 0.1 sqrt(0.8) = 0.08944
  EXPECT_NE(r.out.find("RPE per 1 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("loop_closures"), std::string::npos) << r.out;
  const auto j = runCommand(eval(path("run/est.txt"), path("gt.txt"), "--json"));
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["frames"].get<int>(), 120);
  EXPECT_EQ(doc["loop_closures"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(doc["ms_per_frame"].get<double>(), 7.5);
  EXPECT_EQ(doc["keyframes"].get<int>(), 14);
}

TEST_F(CliSlamEval, BadInputExitsTwo) {
  auto expectTwo = [&](const std::string& cmd, const std::string& needle) {
    const auto r = runCommand(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << cmd << "\n" << r.err;
  };
  expectTwo(eval(path("missing.txt"), path("gt.txt")), "cannot open");
  const auto unsorted =
      write("unsorted.txt", "1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n");
  expectTwo(eval(unsorted, path("gt.txt")), "unsorted.txt");
  const auto nan = write("nan.txt", "0 0 0 0 0 0 0 1\n1 nan 0 0 0 0 0 1\n2 2 2 0 0 0 0 1\n");
  expectTwo(eval(path("run/est.txt"), nan), "nan.txt");
  const auto late = write("late.txt", "100 0 0 0 0 0 0 1\n101 2 0 0 0 0 0 1\n102 2 2 0 0 0 0 1\n");
  expectTwo(eval(path("run/est.txt"), late), "at least 3");
  expectTwo(eval(path("run/est.txt"), path("gt.txt"), "--max-dt -1"), "max-dt");
  write("run/slam_summary.json", "{ not json");
  expectTwo(eval(path("run/est.txt"), path("gt.txt")), "slam_summary.json");
  EXPECT_EQ(runCommand(kExe + " slam-eval " + path("gt.txt")).exit_code, 2);  // usage
}
