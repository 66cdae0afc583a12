#include <gtest/gtest.h>

#include "core/config.hpp"

using namespace morphnav::core;

namespace {
ConfigNode load(const std::string& text) {
  return ConfigNode::loadString(text, "test.yaml");
}

// Runs `f` and returns the ConfigError it throws (fails the test if none).
template <typename F>
ConfigError expectError(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return ConfigError("", "", 0, "");
}
}  // namespace

TEST(Config, ReadsTypedValuesWithPaths) {
  const auto root = load("a:\n  b: 2.5\n  n: 3\n  s: hello\n  flag: true\n  v: [1, 2, 3]\n");
  const auto a = root.child("a");
  EXPECT_EQ(a.path(), "a");
  EXPECT_DOUBLE_EQ(a.number("b", Range::positive()), 2.5);
  EXPECT_EQ(a.integer("n", 0, 10), 3);
  EXPECT_EQ(a.string("s"), "hello");
  EXPECT_TRUE(a.boolean("flag", false));
  EXPECT_EQ(a.numbers("v", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(a.number("missing", 7.0, Range::any()), 7.0);
  EXPECT_NO_THROW(a.finish());
}

TEST(Config, UnknownKeyNamesPathLineAndExpected) {
  const auto root = load("energy:\n  hover:\n    power_w: 10\n    powr_w: 12\n");
  const auto hover = root.child("energy").child("hover");
  hover.number("power_w", 0.0, Range::nonNegative());
  const auto e = expectError([&] { hover.finish(); });
  EXPECT_EQ(e.keyPath(), "energy.hover.powr_w");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_NE(std::string(e.what()).find("expected one of: power_w"), std::string::npos) << e.what();
}

TEST(Config, WrongTypeNanInfRangeMissing) {
  const auto root = load("x: abc\ny: .nan\nz: -.inf\nw: 5\nseq: [1, x]\n");
  auto e = expectError([&] { root.number("x", Range::any()); });
  EXPECT_EQ(e.keyPath(), "x");
  EXPECT_EQ(e.line(), 1);
  EXPECT_NE(e.problem().find("'abc'"), std::string::npos);
  e = expectError([&] { root.number("y", Range::any()); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.problem().find("NaN"), std::string::npos);
  e = expectError([&] { root.number("z", Range::any()); });
  EXPECT_EQ(e.line(), 3);
  e = expectError([&] { root.number("w", Range::between(0, 1)); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(e.problem().find("[0, 1]"), std::string::npos) << e.problem();
  e = expectError([&] { root.number("absent", Range::any()); });
  EXPECT_EQ(e.keyPath(), "absent");
  EXPECT_NE(e.problem().find("missing"), std::string::npos);
  e = expectError([&] { root.numbers("seq", 2); });
  EXPECT_EQ(e.keyPath(), "seq[1]");
  e = expectError([&] { root.integer("w", 0, 3); });
  EXPECT_NE(e.problem().find("out of range"), std::string::npos);
}

TEST(Config, MalformedAndEmptyDocuments) {
  auto e = expectError([&] { load("a: [1, 2\nb: 3\n"); });
  EXPECT_GT(e.line(), 0);
  EXPECT_NE(e.problem().find("malformed YAML"), std::string::npos);
  e = expectError([&] { load("# only a comment\n"); });
  EXPECT_NE(e.problem().find("empty"), std::string::npos);
  e = expectError([&] { load("- 1\n- 2\n"); });
  EXPECT_NE(e.problem().find("mapping"), std::string::npos);
  e = expectError([&] { ConfigNode::loadFile("/nonexistent/file.yaml"); });
  EXPECT_NE(e.problem().find("cannot open"), std::string::npos);
}

TEST(Config, DuplicateKeyRejected) {
  const auto root = load("a: 1\nb: 2\na: 3\n");
  root.number("a", Range::any());
  root.number("b", Range::any());
  const auto e = expectError([&] { root.finish(); });
  EXPECT_EQ(e.keyPath(), "a");
  EXPECT_EQ(e.line(), 3);
}

TEST(Config, ChoiceAndBlockTypes) {
  const auto root = load("policy: fly\nblock: 3\n");
  auto e = expectError([&] { root.choice("policy", {"ground-first", "energy-optimal"}, "x"); });
  EXPECT_NE(e.problem().find("ground-first, energy-optimal"), std::string::npos);
  e = expectError([&] { root.child("block"); });
  EXPECT_EQ(e.keyPath(), "block");
  EXPECT_NE(e.problem().find("mapping"), std::string::npos);
}
