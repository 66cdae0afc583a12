// Interop with an independent implementation: node-mavlink 2.3.0 (npm, tests only). It decodes
// what our codec sends over UDP (every message type, unsigned and signed) and sends frames
// (v2, v2 signed, v1) that our parser must decode; field values are compared both ways.
// Needs tests/interop/node_modules (scripts/bootstrap.sh runs `npm ci`): fails, never skips.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/parser.hpp"
#include "drivers/mavlink/registry.hpp"
#include "drivers/transport/udp_socket.hpp"
#include "json_fields.hpp"

using namespace morphnav::drivers::mavlink;
using morphnav::drivers::UdpSocket;
using nlohmann::json;

namespace {
const std::filesystem::path kInteropDir =
    std::filesystem::path(MORPHNAV_SOURCE_DIR) / "tests/interop";
constexpr const char* kPassphrase = "morphnav-interop";

void requirePeer() {
  ASSERT_TRUE(std::filesystem::exists(kInteropDir / "node_modules/node-mavlink/package.json"))
      << "tests/interop/node_modules is missing: run scripts/bootstrap.sh (npm ci there)";
  ASSERT_EQ(std::system("node --version >/dev/null 2>&1"), 0) << "node is not on PATH";
}

std::string nodeCommand(const std::string& args) {
  return "cd '" + kInteropDir.string() + "' && node mavlink_peer.js " + args + " 2>" +
         (std::filesystem::temp_directory_path() / "morphnav_interop_err.txt").string();
}

/// Sets every field to a distinct, exactly representable value.
struct PatternFiller {
  int index = 0;
  int k = 0;
  template <class T>
  void operator()(std::string_view, T& v) {
    using Tr = FieldTraits<T>;
    if constexpr (Tr::kArray && std::is_same_v<typename Tr::Element, char>) {
      // snprintf, not std::string +: GCC 12 raises a false -Wrestrict on the latter.
      char text[32];
      const int n = std::snprintf(text, sizeof(text), "morphnav %d", index++);
      std::copy(text, text + std::max(n, 0), v.begin());
    } else if constexpr (Tr::kArray) {
      for (auto& e : v)
        e = value<typename Tr::Element>(index++);
    } else {
      v = value<T>(index++);
    }
  }
  template <class T>
  T value(int i) const {
    const long n = i * 29 + k * 13 + 1;
    if constexpr (std::is_floating_point_v<T>) {
      return static_cast<T>(static_cast<double>(n % 997) * 0.5 - 100.25);
    } else if constexpr (std::is_signed_v<T>) {
      return static_cast<T>(-(n * 7) % static_cast<long>(std::numeric_limits<T>::max()));
    } else {
      return static_cast<T>((n * 977) % static_cast<long>(std::numeric_limits<T>::max()));
    }
  }
  void extensions() {}
};

template <class M>
M patterned(int k) {
  PatternFiller f{0, k};
  M m{};
  M::describe(m, f);
  return m;
}

json decodeFields(const Message& m) {
  json out;
  visitMessageType(m.msgid, [&](auto tag) {
    using M = typename decltype(tag)::type;
    out = morphnav::testing::fieldsJson(*m.as<M>());
  });
  return out;
}

/// Every field the peer printed must equal ours (the peer may know extra, newer fields).
void expectFieldsEqual(const json& ours, const json& theirs, const std::string& what) {
  for (const auto& [name, value] : ours.items()) {
    ASSERT_TRUE(theirs.contains(name)) << what << ": peer lacks field " << name;
    EXPECT_EQ(value, theirs[name]) << what << "." << name;
  }
}
}  // namespace

TEST(MavlinkInterop, NodeMavlinkDecodesWhatWeSend) {
  requirePeer();
  if (HasFatalFailure()) return;
  const std::size_t types = allLayouts().size();
  FILE* peer =
      ::popen(nodeCommand("receive " + std::to_string(2 * types) + " " + kPassphrase).c_str(), "r");
  ASSERT_NE(peer, nullptr);
  char line[65536];
  ASSERT_NE(std::fgets(line, sizeof(line), peer), nullptr) << "peer did not start";
  const int port = json::parse(line).at("port").get<int>();
  UdpSocket sock = UdpSocket::connect("127.0.0.1:" + std::to_string(port));

  FrameEncoder plain(1, 191);
  FrameEncoder signer(1, 191);
  signer.enableSigning(keyFromPassphrase(kPassphrase), 3);
  std::vector<json> sent;
  int k = 0;
  forEachMessageType([&](auto tag) {
    using M = typename decltype(tag)::type;
    const M m = patterned<M>(k++);
    sock.write(plain.encode(m).view());
    sock.write(signer.encode(m, 700'000'000'000ull + static_cast<std::uint64_t>(k)).view());
    sent.push_back({{"msgid", M::kId}, {"fields", morphnav::testing::fieldsJson(m)}});
  });
  std::vector<json> got;
  while (std::fgets(line, sizeof(line), peer))
    got.push_back(json::parse(line));
  EXPECT_EQ(::pclose(peer), 0) << "peer exited with an error (timeout?)";
  ASSERT_EQ(got.size(), 2 * sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    for (int s = 0; s < 2; ++s) {
      const json& g = got[2 * i + s];
      const std::string what = g.value("name", "?") + (s ? " signed" : "");
      EXPECT_EQ(g["msgid"], sent[i]["msgid"]) << what;
      EXPECT_EQ(g["sysid"], 1);
      EXPECT_EQ(g["compid"], 191);
      EXPECT_EQ(g["magic"], 0xFD);
      EXPECT_EQ(g["signed"], s == 1) << what;
      if (s == 1) {
        EXPECT_EQ(g["sig_ok"], true) << what;
        EXPECT_EQ(g["link_id"], 3);
      }
      ASSERT_TRUE(g.contains("fields")) << what << ": unknown to the peer";
      expectFieldsEqual(sent[i]["fields"], g["fields"], what);
    }
  }
}

TEST(MavlinkInterop, WeDecodeWhatNodeMavlinkSends) {
  requirePeer();
  if (HasFatalFailure()) return;
  UdpSocket sock = UdpSocket::bind("127.0.0.1:0");
  std::string ids;
  for (const MessageLayout* l : allLayouts()) {
    if (!ids.empty()) ids.push_back(',');
    ids.append(std::to_string(l->id));
  }
  FILE* peer = ::popen(
      nodeCommand("send " + std::to_string(sock.localPort()) + " " + kPassphrase + " " + ids)
          .c_str(),
      "r");
  ASSERT_NE(peer, nullptr);
  std::vector<json> sent;
  char line[65536];
  while (std::fgets(line, sizeof(line), peer))
    sent.push_back(json::parse(line));
  ASSERT_EQ(::pclose(peer), 0);
  ASSERT_FALSE(sent.empty());

  // Verify signatures but accept unsigned frames too (the peer sends both).
  Parser parser;
  parser.setSigning(keyFromPassphrase(kPassphrase), false);
  std::vector<Message> got;
  std::uint8_t buf[2048];
  for (std::size_t n; (n = sock.read(buf)) > 0;)
    parser.parse({buf, n}, [&](const Message& m) { got.push_back(m); });
  EXPECT_EQ(parser.stats().dropped(), 0u);
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    const json& s = sent[i];
    const Message& m = got[i];
    const std::string what = std::string(findLayout(m.msgid)->name) + " v" +
                             std::to_string(m.version) + (m.is_signed ? " signed" : "");
    EXPECT_EQ(m.msgid, s["msgid"].get<std::uint32_t>()) << what;
    EXPECT_EQ(m.version, s["version"].get<int>()) << what;
    EXPECT_EQ(m.seq, s["seq"].get<int>()) << what;
    EXPECT_EQ(m.sysid, 7);
    EXPECT_EQ(m.is_signed, s["signed"].get<bool>()) << what;
    if (m.is_signed) {
      EXPECT_TRUE(m.signature_verified) << what;
      EXPECT_EQ(m.link_id, 5);
    }
    // Compare the fields the peer set (v1: base fields only; ours zero-fills extensions).
    const json ours = decodeFields(m);
    for (const auto& [name, value] : s["fields"].items())
      EXPECT_EQ(ours.at(name), value) << what << "." << name;
  }
  EXPECT_EQ(parser.stats().signed_ok, allLayouts().size());
}
