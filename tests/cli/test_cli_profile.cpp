// The `morphnav` binary as a user runs it: exit codes, messages and --json fields.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "../support/run_process.hpp"

using morphnav::testutil::runCommand;
namespace fs = std::filesystem;

namespace {
const std::string kExe = MORPHNAV_EXE;
const fs::path kBadDir = fs::path(MORPHNAV_SOURCE_DIR) / "tests/data/bad";
}  // namespace

TEST(CliProfile, BuiltinJsonHasDocumentedFields) {
  const auto r = runCommand(kExe + " profile --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  for (const char* key : {"name", "mass_kg", "power_w", "energy_per_m_j", "transition_j", "battery",
                          "derivation", "thrust_to_weight"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  for (const char* key : {"drive", "fly_level", "fly_climb", "fly_descend"}) {
    EXPECT_TRUE(doc["energy_per_m_j"].contains(key)) << key;
  }
  const double drive = doc["energy_per_m_j"]["drive"];
  const double fly = doc["energy_per_m_j"]["fly_level"];
  EXPECT_NEAR(drive, doc["power_w"]["drive"].get<double>() / 0.4, 1e-9);
  EXPECT_NEAR(fly, doc["power_w"]["hover"].get<double>() / 1.0, 1e-9);
  EXPECT_NEAR(doc["energy_per_m_j"]["fly_climb"].get<double>(), fly + 6.0 * 9.80665, 1e-9);
  EXPECT_NEAR(doc["energy_per_m_j"]["fly_descend"].get<double>(), fly - 6.0 * 9.80665, 1e-9);
  EXPECT_DOUBLE_EQ(doc["transition_j"]["to_uas"].get<double>(), 192.0);
}

TEST(CliProfile, ShippedProfileFileEqualsBuiltin) {
  const auto a = runCommand(kExe + " profile --json");
  const auto b = runCommand(kExe + " profile --json " + MORPHNAV_SOURCE_DIR "/config/m4.yaml");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ja.erase("source");
  jb.erase("source");
  EXPECT_EQ(ja, jb);
}

TEST(CliProfile, HumanTableNamesEnergyRows) {
  const auto r = runCommand(kExe + " profile");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("drive, per metre"), std::string::npos);
  EXPECT_NE(r.out.find("morph UGV -> UAS"), std::string::npos);
}

TEST(CliProfile, UsageErrorsExitTwo) {
  EXPECT_EQ(runCommand(kExe).exit_code, 2);
  EXPECT_EQ(runCommand(kExe + " profile --no-such-flag").exit_code, 2);
  EXPECT_EQ(runCommand(kExe + " no-such-command").exit_code, 2);
  EXPECT_EQ(runCommand(kExe + " --help").exit_code, 0);
  const auto missing = runCommand(kExe + " profile /nonexistent.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("cannot open"), std::string::npos);
}

// Every file in tests/data/bad starts with "# expect: <key path> line <N>" ("-" = no key).
TEST(CliProfile, EveryBadConfigExitsTwoNamingKeyAndLine) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kBadDir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    std::smatch m;
    ASSERT_TRUE(std::regex_match(first, m, std::regex(R"(# expect: (\S+) line (\d+))")))
        << entry.path() << ": missing expectation header";
    const std::string key = m[1];
    const std::string line = m[2];
    const auto r = runCommand(kExe + " profile " + entry.path().string());
    EXPECT_EQ(r.exit_code, 2) << entry.path() << "\n" << r.err;
    EXPECT_NE(r.err.find(entry.path().filename().string()), std::string::npos) << r.err;
    if (key != "-") {
      EXPECT_NE(r.err.find("'" + key + "'"), std::string::npos) << entry.path() << ": " << r.err;
    }
    if (line != "0") {
      EXPECT_NE(r.err.find(".yaml:" + line + ":"), std::string::npos)
          << entry.path() << ": " << r.err;
    }
    EXPECT_EQ(r.out, "") << "nothing on stdout for a bad config";
  }
  EXPECT_GE(files, 8);
}
