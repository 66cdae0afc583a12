// What a run leaves to look at: log.mcap read back by the independent reader (@mcap/core,
// every message validated against the official Foxglove schemas), a run killed with SIGKILL
// mid-mission, `morphnav log-info` on damaged files, report.html's data, and `morphnav view`.
// Needs tests/interop/node_modules (scripts/bootstrap.sh runs `npm ci`): fails, never skips.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "../support/run_process.hpp"
#include "bridge/mcap_reader.hpp"

using morphnav::testutil::readWhole;
using morphnav::testutil::runCommand;
using nlohmann::json;

namespace {

const std::string kExe = MORPHNAV_EXE;
const std::filesystem::path kInterop = std::filesystem::path(MORPHNAV_SOURCE_DIR) / "tests/interop";

std::filesystem::path freshDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("morphnav_runlog_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

json mcapCheck(const std::string& mode, const std::filesystem::path& log,
               const std::filesystem::path& summary = {}) {
  EXPECT_TRUE(std::filesystem::exists(kInterop / "node_modules/@mcap/core/package.json"))
      << "tests/interop/node_modules is missing: run scripts/bootstrap.sh (npm ci there)";
  const auto r =
      runCommand("cd '" + kInterop.string() + "' && node mcap_check.mjs " + mode + " '" +
                 log.string() + "'" + (summary.empty() ? "" : " '" + summary.string() + "'"));
  try {
    return json::parse(r.out);
  } catch (const std::exception&) {
    ADD_FAILURE() << "mcap_check.mjs printed no JSON: " << r.out << r.err;
    return json::object();
  }
}

/// `morphnav sim cast_arena --policy energy-optimal --out DIR` once for the tests below.
const std::filesystem::path& energyOptimalRun() {
  static const std::filesystem::path dir = [] {
    const auto d = freshDir("eo");
    const auto r = runCommand(kExe + " sim cast_arena --policy energy-optimal --out " + d.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return d;
  }();
  return dir;
}

}  // namespace

TEST(RunLog, McapCoreReadsWhatTheRunSaysItWroteAndEveryMessageMatchesFoxglovesSchemas) {
  const auto& dir = energyOptimalRun();
  const json check = mcapCheck("indexed", dir / "log.mcap", dir / "summary.json");
  EXPECT_TRUE(check.value("ok", false)) << check.dump(1);
  EXPECT_TRUE(check.value("complete", false));
  const json summary = json::parse(readWhole(dir / "summary.json"));
  const json& log = summary["log"];
  EXPECT_EQ(check["messages"], log["messages"]);
  EXPECT_EQ(check["channels"], log["channels"]);
  EXPECT_EQ(check["schemas"], log["schemas"]);
  // The topics a Foxglove layout needs are all there.
  for (const char* t :
       {"/tf", "/pose/truth", "/world", "/plan", "/trajectory", "/roadmap", "/map/occupancy",
        "/map/costmap", "/executive/transitions", "/executive/state", "/battery", "/links"})
    EXPECT_GT(check["topics"].value(t, 0), 0) << t;
  // One transition message per executive transition.
  EXPECT_EQ(check["topics"]["/executive/transitions"], summary["transitions"].size());
  // Our own reader agrees.
  const auto own = morphnav::bridge::readMcapFile(dir / "log.mcap");
  ASSERT_TRUE(own.ok) << own.error;
  EXPECT_EQ(own.messages, check["messages"].get<std::uint64_t>());
  EXPECT_EQ(own.chunks, check["chunks"].get<std::uint32_t>());
}

TEST(RunLog, AKilledRunLeavesALogReadableToItsLastCompleteChunk) {
  const auto dir = freshDir("killed");
  // The full stack (SLAM + online map) runs for tens of seconds: long enough to kill mid-run.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(kExe.c_str(), kExe.c_str(), "sim", "cast_arena", "--perception", "slam", "--map",
            "online", "--policy", "energy-optimal", "--out", dir.c_str(), nullptr);
    ::_exit(127);
  }
  const auto log = dir / "log.mcap";
  morphnav::bridge::McapReadResult partial;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    partial = morphnav::bridge::readMcapFile(log);
    if (partial.chunks >= 3) break;
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  ASSERT_GE(partial.chunks, 3u) << "no third chunk within 300 s: " << partial.error;

  const auto own = morphnav::bridge::readMcapFile(log);
  EXPECT_FALSE(own.ok);
  EXPECT_FALSE(own.footer);
  EXPECT_NE(own.error.find("truncated"), std::string::npos) << own.error;
  EXPECT_GE(own.chunks, partial.chunks);
  const json stream = mcapCheck("stream", log);
  EXPECT_TRUE(stream.value("ok", false)) << stream.dump(1);  // every message read is valid
  EXPECT_FALSE(stream.value("complete", true));              // and the reader knows it is cut
  EXPECT_EQ(stream["messages"].get<std::uint64_t>(), own.messages);
  EXPECT_EQ(stream["chunks"].get<std::uint32_t>(), own.chunks);
  EXPECT_GT(stream["topics"].value("/tf", 0), 0);
  // `morphnav log-info` names the defect and exits 2 (bad input).
  const auto info = runCommand(kExe + " log-info " + log.string());
  EXPECT_EQ(info.exit_code, 2);
  EXPECT_NE(info.err.find("truncated file"), std::string::npos) << info.err;
  std::filesystem::remove_all(dir);
}

TEST(RunLog, LogInfoNamesACorruptedChunk) {
  const auto& dir = energyOptimalRun();
  std::string bytes = readWhole(dir / "log.mcap");
  const auto bad = freshDir("corrupt").string() + ".mcap";
  bytes[bytes.size() / 3] = static_cast<char>(bytes[bytes.size() / 3] ^ 0xFF);
  std::ofstream(bad, std::ios::binary) << bytes;
  const auto info = runCommand(kExe + " log-info --json " + bad);
  EXPECT_EQ(info.exit_code, 2);
  EXPECT_NE(info.err.find("corrupted chunk at byte"), std::string::npos) << info.err;
  const json doc = json::parse(info.out);
  EXPECT_FALSE(doc["ok"].get<bool>());
  std::filesystem::remove(bad);
}

TEST(RunLog, TheReportHoldsTheRunItShows) {
  const auto& dir = energyOptimalRun();
  const std::string html = readWhole(dir / "report.html");
  ASSERT_FALSE(html.empty()) << "no report.html (built without the page bundle?)";
  const std::string marker = "window.MORPHNAV_REPORT = ";
  const auto a = html.find(marker);
  ASSERT_NE(a, std::string::npos);
  const auto b = html.find(";</script>", a);
  const json data = json::parse(html.substr(a + marker.size(), b - a - marker.size()));
  const json summary = json::parse(readWhole(dir / "summary.json"));
  ASSERT_EQ(data["runs"].size(), 1u);
  const json& run = data["runs"][0];
  EXPECT_EQ(run["outcome"], summary["outcome"]);
  EXPECT_EQ(run["timeline"].size(), summary["transitions"].size());
  // The trajectory in the report is the one logged: the same 10 Hz samples as /pose/truth.
  EXPECT_EQ(run["trajectory"]["t"].size(),
            summary["log"]["topics"]["/pose/truth"].get<std::size_t>());
  // The energy-optimal plan on cast_arena drives, morphs and flies: all three modes appear.
  std::set<std::string> modes;
  for (const auto& p : run["plans"])
    for (const auto& s : p["segments"])
      modes.insert(s["mode"].get<std::string>());
  EXPECT_EQ(modes, (std::set<std::string>{"ground", "transition", "air"}));
  // While flying, the reference is the setpoint: within the arrival tolerance at the end.
  const json& tr = run["trajectory"];
  int flying_with_ref = 0;
  for (std::size_t i = 0; i < tr["t"].size(); ++i)
    if (tr["state"][i] == "flying" && !tr["ref_x"][i].is_null()) ++flying_with_ref;
  EXPECT_GT(flying_with_ref, 10);
  EXPECT_DOUBLE_EQ(run["tolerance"]["xy"].get<double>(), 0.2);
  EXPECT_FALSE(run["roadmap"].is_null());
  EXPECT_FALSE(run["occupancy"]["points"].empty());
}

TEST(RunLog, ViewServesTheReportOnLoopbackAndStopsOnSigterm) {
  const auto& dir = energyOptimalRun();
  const auto url_file = freshDir("view_url");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen(url_file.c_str(), "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(kExe.c_str(), kExe.c_str(), "view", dir.c_str(), nullptr);
    ::_exit(127);
  }
  std::string url;
  for (int i = 0; i < 100 && url.find('\n') == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    url = readWhole(url_file);
  }
  ASSERT_EQ(url.rfind("http://127.0.0.1:", 0), 0u) << url;
  url.pop_back();
  // A real HTTP client (curl is not assumed: node's fetch).
  const auto got = runCommand("node -e \"fetch('" + url +
                              "').then(r=>r.text()).then(t=>process.stdout.write(t))\"");
  EXPECT_EQ(got.exit_code, 0) << got.err;
  EXPECT_EQ(got.out, readWhole(dir / "report.html"));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  std::filesystem::remove(url_file);
  // Not a run directory: exit 2 with the reason.
  const auto bad = runCommand(kExe + " view /nonexistent-run");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("not a directory"), std::string::npos);
}
