// Foxglove JSON builders: base64 against RFC 4648's test vectors, time splitting, and the
// schemas we register (valid JSON Schema objects titled with their names). The messages are
// validated against the official schemas (npm @foxglove/schemas) in tests/stack.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "bridge/foxglove.hpp"

namespace fg = morphnav::bridge::foxglove;

TEST(Foxglove, Base64MatchesRfc4648) {
  const std::pair<const char*, const char*> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : vectors)
    EXPECT_EQ(fg::base64(in, std::strlen(in)), out) << in;
  const unsigned char high[] = {0xFF, 0xFE, 0x00};
  EXPECT_EQ(fg::base64(high, 3), "//4A");
}

TEST(Foxglove, TimeSplitsIntoSecondsAndNanoseconds) {
  EXPECT_EQ(fg::time(1.5)["sec"], 1);
  EXPECT_EQ(fg::time(1.5)["nsec"], 500000000);
  // Rounding up to the next second carries instead of giving nsec = 1e9.
  EXPECT_EQ(fg::time(2.9999999999)["sec"], 3);
  EXPECT_EQ(fg::time(2.9999999999)["nsec"], 0);
  EXPECT_EQ(fg::time(-1.0)["sec"], 0);  // before the epoch: clamped, the schema's minimum is 0
}

TEST(Foxglove, EverySchemaIsAnObjectSchemaTitledWithItsName) {
  for (const auto& name : fg::schemaNames()) {
    const auto s = nlohmann::json::parse(fg::schema(name));
    EXPECT_EQ(s["title"], name);
    EXPECT_EQ(s["type"], "object");
    EXPECT_FALSE(s["required"].empty()) << name;
  }
  EXPECT_THROW(fg::schema("foxglove.Nope"), std::invalid_argument);
}

TEST(Foxglove, PointCloudPacksFloat32XyzLittleEndian) {
  const auto m = fg::pointCloud(0.0, "map", {Eigen::Vector3f(1.0f, 2.0f, 3.0f)});
  EXPECT_EQ(m["point_stride"], 12);
  ASSERT_EQ(m["fields"].size(), 3u);
  EXPECT_EQ(m["fields"][2]["offset"], 8);
  // 1.0f = 00 00 80 3F, 2.0f = 00 00 00 40, 3.0f = 00 00 40 40.
  const unsigned char expect[] = {0, 0, 0x80, 0x3F, 0, 0, 0, 0x40, 0, 0, 0x40, 0x40};
  EXPECT_EQ(m["data"], fg::base64(expect, sizeof expect));
}

TEST(Foxglove, ColourFromHex) {
  const auto c = fg::Rgba::hex("#1f77b4");
  EXPECT_NEAR(c.r, 0x1f / 255.0, 1e-12);
  EXPECT_NEAR(c.g, 0x77 / 255.0, 1e-12);
  EXPECT_NEAR(c.b, 0xb4 / 255.0, 1e-12);
  EXPECT_THROW(fg::Rgba::hex("1f77b4"), std::invalid_argument);
}
