// Docs that run: every path a README names (scripts, configs, scenarios, docs, sources, and the
// binaries under build/release) exists in this checkout and build tree, and every
// `morphnav <subcommand>` a README quotes is a subcommand the binary has.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "../support/run_process.hpp"

using morphnav::testutil::readWhole;
using morphnav::testutil::runCommand;

namespace {

const std::filesystem::path kSource = MORPHNAV_SOURCE_DIR;
const std::string kExe = MORPHNAV_EXE;

std::vector<std::filesystem::path> readmes() {
  std::vector<std::filesystem::path> out = {kSource / "README.md",
                                            kSource / "web/report/README.md"};
  for (const char* dir : {"src", "docs"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(kSource / dir))
      if (e.path().extension() == ".md") out.push_back(e.path());
  }
  return out;
}

/// Paths a document names: tokens starting with one of the repository's top folders.
std::set<std::string> namedPaths(const std::string& text) {
  static const std::regex kPath(
      R"((?:^|[\s`(\[])((?:build/release|scripts|config|scenarios|docs|tests|src|web|fuzz|bench|apps)/[A-Za-z0-9_./-]*[A-Za-z0-9_]))");
  std::set<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), kPath), end; it != end; ++it)
    out.insert((*it)[1].str());
  return out;
}

}  // namespace

TEST(Docs, EveryPathAReadmeNamesExists) {
  // build/release/... is this build tree (scripts/bootstrap.sh's default; CI builds it).
  const std::filesystem::path build = MORPHNAV_BINARY_DIR;
  int checked = 0;
  for (const auto& doc : readmes()) {
    for (const auto& p : namedPaths(readWhole(doc))) {
      // Outputs a command writes (run directories, generated files) are not in the checkout.
      if (p.find("test_runs") != std::string::npos ||
          p.rfind("build/release/src/bridge/report", 0) == 0)
        continue;
      // From the repository root, or (component READMEs) from the README's own folder.
      const bool exists = p.rfind("build/release/", 0) == 0
                              ? std::filesystem::exists(build / p.substr(14))
                              : std::filesystem::exists(kSource / p) ||
                                    std::filesystem::exists(doc.parent_path() / p);
      EXPECT_TRUE(exists) << std::filesystem::relative(doc, kSource).string() << " names " << p
                          << ", which does not exist";
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);  // the pattern still finds the paths
}

TEST(Docs, EveryQuotedSubcommandExists) {
  const auto help = runCommand(kExe + " --help");
  ASSERT_EQ(help.exit_code, 0);
  static const std::regex kCommand(R"(`morphnav ([a-z][a-z-]+))");
  std::set<std::string> quoted;
  for (const auto& doc : readmes()) {
    const std::string text = readWhole(doc);
    for (std::sregex_iterator it(text.begin(), text.end(), kCommand), end; it != end; ++it)
      quoted.insert((*it)[1].str());
  }
  EXPECT_GT(quoted.size(), 8u);
  for (const auto& c : quoted) {
    const auto r = runCommand(kExe + " " + c + " --help");
    EXPECT_EQ(r.exit_code, 0) << "a README quotes `morphnav " << c << "`: " << r.err;
  }
}

TEST(Product, TheBinaryLinksNoBenchmarkPeerAndNoTestCode) {
  const auto ldd = runCommand("ldd " + kExe);
  ASSERT_EQ(ldd.exit_code, 0) << ldd.err;
  EXPECT_EQ(ldd.out.find("libompl"), std::string::npos) << ldd.out;
  EXPECT_EQ(ldd.out.find("boost_graph"), std::string::npos) << ldd.out;
  // tests/ code lives in namespace morphnav::testutil.
  const auto nm = runCommand("{ nm -C " + kExe + " | grep -c 'morphnav::testutil'; true; }");
  EXPECT_EQ(nm.out, "0\n") << "symbols from tests/ in the product binary";
}

TEST(Product, BenchRunsTheBenchmarkProgramBesideIt) {
  // A short smoke of `morphnav bench` (the mcu suite, about 2 s): rows with DESIGN.md's fields.
  // `morphnav bench ground` / `mapping` give the rows with a peer (README figures).
  const auto r = runCommand(kExe + " bench mcu --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_FALSE(doc["results"].empty());
  std::set<std::string> names;
  for (const auto& row : doc["results"])
    names.insert(row["name"].get<std::string>());
  EXPECT_TRUE(names.count("BM_Crc16/4096")) << "the mcu suite's rows";
  for (const auto& row : doc["results"]) {
    EXPECT_TRUE(row["name"].is_string());
    EXPECT_GT(row["ours_ms"].get<double>(), 0.0);
    if (row.contains("peer_ms") && !row["peer_ms"].is_null()) {
      EXPECT_FALSE(row["peer"].get<std::string>().empty());
      EXPECT_GT(row["ratio"].get<double>(), 0.0);
    }
  }
  const auto bad = runCommand(kExe + " bench nope");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown benchmark 'nope'"), std::string::npos) << bad.err;
}
