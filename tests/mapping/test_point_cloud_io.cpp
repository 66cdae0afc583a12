// PLY / PCD readers on hand-made files, good and malformed: every bad file is a
// PointCloudError naming the file and the reason.

#include <gtest/gtest.h>

#include <filesystem>

#include "mapping/point_cloud_io.hpp"

namespace morphnav::mapping {
namespace {

const std::filesystem::path kDir =
    std::filesystem::path(MORPHNAV_SOURCE_DIR) / "tests/data/point_clouds";

void expectTriple(const PointCloud& c) {
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c[1], Eigen::Vector3f(-1.5f, 0.25f, 0));
  EXPECT_EQ(c[2], Eigen::Vector3f(4, -2, 1));
}

TEST(PointCloudIo, GoodFilesAllFormats) {
  for (const char* f : {"good_ascii.ply", "good_binary.ply", "good_ascii.pcd", "good_binary.pcd"}) {
    SCOPED_TRACE(f);
    expectTriple(readPointCloudFile(kDir / f));
  }
}

TEST(PointCloudIo, NonFinitePointsDroppedOnRequest) {
  EXPECT_THROW(readPointCloudFile(kDir / "with_nan.pcd"), PointCloudError);
  CloudReadOptions o;
  o.drop_nonfinite = true;
  expectTriple(readPointCloudFile(kDir / "with_nan.pcd", o));
}

TEST(PointCloudIo, WritersRoundTrip) {
  const auto tmp = std::filesystem::temp_directory_path() / "morphnav_pc_io";
  std::filesystem::create_directories(tmp);
  const PointCloud pts{{1, 2, 3}, {-1.5f, 0.25f, 0}, {4, -2, 1}};
  for (bool binary : {false, true}) {
    writePly(tmp / "a.ply", pts, binary);
    writePcd(tmp / "a.pcd", pts, binary);
    expectTriple(readPointCloudFile(tmp / "a.ply"));
    expectTriple(readPointCloudFile(tmp / "a.pcd"));
  }
  std::filesystem::remove_all(tmp);
}

struct Bad {
  const char* file;
  const char* reason;  // substring of the reason
};

class BadCloud : public ::testing::TestWithParam<Bad> {};

TEST_P(BadCloud, ClearError) {
  const auto path = kDir / GetParam().file;
  try {
    readPointCloudFile(path);
    FAIL() << "expected PointCloudError";
  } catch (const PointCloudError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(e.reason().find(GetParam().reason), std::string::npos) << e.reason();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadCloud,
    ::testing::Values(
        Bad{"bad_truncated_binary.ply", "truncated"},
        Bad{"bad_wrong_count.ply", "expected 5 vertex, found 3"},
        Bad{"bad_nan.ply", "point 1 is not finite"},
        Bad{"bad_type.ply", "unsupported property type 'half'"},
        Bad{"bad_big_endian.ply", "big_endian"}, Bad{"bad_list_vertex.ply", "list properties"},
        Bad{"bad_no_end_header.ply", "truncated header"}, Bad{"bad_missing_z.ply", "no x, y and z"},
        Bad{"bad_token_count.ply", "expected 3 values, found 2"},
        Bad{"bad_not_a_number.ply", "'two' is not a number"},
        Bad{"bad_huge_count.ply", "exceeds the limit"}, Bad{"bad_wrong_counts.pcd", "wrong counts"},
        Bad{"bad_truncated_binary.pcd", "truncated"},
        Bad{"bad_compressed.pcd", "binary_compressed is unsupported"},
        Bad{"bad_nan.pcd", "point 1 is not finite"}, Bad{"bad_type.pcd", "unsupported TYPE 'X'"},
        Bad{"bad_float_size.pcd", "float of size 2"}, Bad{"bad_no_data.pcd", "no DATA line"},
        Bad{"does_not_exist.ply", "cannot open"}));

TEST(PointCloudIo, InMemoryGarbageNeverCrashes) {
  EXPECT_THROW(parsePly("", "mem"), PointCloudError);
  EXPECT_THROW(parsePcd("", "mem"), PointCloudError);
  EXPECT_THROW(parsePly("ply\nformat ascii 1.0\nend_header\n", "mem"), PointCloudError);
  EXPECT_THROW(parsePcd("FIELDS x y z\nDATA ascii\n", "mem"), PointCloudError);
}

}  // namespace
}  // namespace morphnav::mapping
