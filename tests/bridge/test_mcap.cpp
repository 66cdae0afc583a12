// The MCAP writer against our checking reader, with CRC-32 and layout facts from the MCAP
// specification; the independent reader (@mcap/core) reads real run logs in
// tests/stack/test_run_log.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bridge/mcap_reader.hpp"
#include "bridge/mcap_records.hpp"
#include "bridge/mcap_writer.hpp"

using namespace morphnav::bridge;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::filesystem::path tmpFile(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("morphnav_" + name + "_" + std::to_string(::getpid()) + ".mcap");
}

struct Written {
  std::string bytes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>>
      flushes;  ///< (file size, messages) after each flush
  std::vector<std::string> payloads;
};

/// Three channels, `n` messages, a chunk every `per_chunk` messages (flush) and small
/// automatic chunks.
Written writeLog(int n, int per_chunk, std::size_t chunk_bytes = 1 << 20) {
  const auto path = tmpFile("log");
  Written w;
  {
    McapWriter m(path, {chunk_bytes, 3, ""});
    const auto s = m.addSchema("test.Thing", "jsonschema", R"({"type":"object"})");
    const std::uint16_t ch[3] = {m.addChannel("/a", s, "json"), m.addChannel("/b", s, "json"),
                                 m.addChannel("/c", 0, "json", {{"k", "v"}})};
    for (int i = 0; i < n; ++i) {
      w.payloads.push_back("{\"i\":" + std::to_string(i) + ",\"pad\":\"" +
                           std::string(i % 17, 'x') + "\"}");
      m.write(ch[i % 3], 1000u * static_cast<std::uint64_t>(i), w.payloads.back());
      if ((i + 1) % per_chunk == 0) {
        m.flush();
        w.flushes.emplace_back(m.bytesWritten(), m.messageCount());
      }
    }
    m.close();
  }
  w.bytes = slurp(path);
  std::filesystem::remove(path);
  return w;
}

}  // namespace

TEST(Mcap, Crc32IsTheIeeeCheckValue) {
  // The standard check value of CRC-32/ISO-HDLC (the one MCAP and zlib use).
  EXPECT_EQ(mcap::crc32(0, "123456789"), 0xCBF43926u);
  EXPECT_EQ(mcap::crc32(mcap::crc32(0, "1234"), "56789"), 0xCBF43926u);
}

TEST(Mcap, FileStartsAndEndsWithTheMagicAndAHeaderRecord) {
  const auto w = writeLog(10, 5);
  const std::string_view b = w.bytes;
  ASSERT_GT(b.size(), 16u);
  EXPECT_EQ(b.substr(0, 8), mcap::kMagic);
  EXPECT_EQ(b.substr(b.size() - 8), mcap::kMagic);
  EXPECT_EQ(static_cast<unsigned char>(b[8]), mcap::kHeader);
  // Footer: opcode 0x02, content length 20, right before the trailing magic.
  const std::size_t f = b.size() - 8 - 29;
  EXPECT_EQ(static_cast<unsigned char>(b[f]), mcap::kFooter);
  EXPECT_EQ(mcap::get<std::uint64_t>(reinterpret_cast<const unsigned char*>(b.data()) + f + 1),
            20u);
}

TEST(Mcap, RoundTripKeepsEveryMessageInOrder) {
  const auto w = writeLog(300, 40, 2048);
  std::vector<std::string> seen;
  std::vector<std::uint64_t> times;
  McapReadOptions o;
  o.on_message = [&](const McapMessageView& m) {
    seen.emplace_back(m.data);
    times.push_back(m.log_time_ns);
  };
  const auto r = readMcap(w.bytes, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.footer);
  EXPECT_EQ(r.messages, 300u);
  ASSERT_TRUE(r.statistics_messages);
  EXPECT_EQ(*r.statistics_messages, 300u);
  EXPECT_EQ(seen, w.payloads);
  for (std::size_t i = 0; i < times.size(); ++i)
    EXPECT_EQ(times[i], 1000u * i);
  ASSERT_EQ(r.channels.size(), 3u);
  EXPECT_EQ(r.channels.at(0).topic, "/a");
  EXPECT_EQ(r.channels.at(2).schema_id, 0);  // schemaless channel
  EXPECT_EQ(r.schemas.at(1), "test.Thing");
  EXPECT_EQ(r.message_counts.at(0), 100u);
  EXPECT_GT(r.chunks, 300u / 40u);  // the 2 KiB chunks split the flushed ones further
}

TEST(Mcap, ATruncatedFileIsReadToItsLastCompleteChunk) {
  const auto w = writeLog(120, 20);
  ASSERT_EQ(w.flushes.size(), 6u);
  std::uint64_t prev = 0;
  for (std::size_t cut = 9; cut < w.bytes.size(); cut += 3) {
    const auto r = readMcap(std::string_view(w.bytes).substr(0, cut));
    ASSERT_FALSE(r.ok) << cut;
    EXPECT_NE(r.error.find("truncated"), std::string::npos) << cut << ": " << r.error;
    EXPECT_GE(r.messages, prev) << cut;  // never fewer messages for a longer file
    prev = r.messages;
    // Everything flushed before the cut is read; nothing of a chunk the cut went through.
    std::uint64_t complete = 0, next = 120;
    for (const auto& [size, msgs] : w.flushes) {
      if (size <= cut)
        complete = msgs;
      else {
        next = msgs;
        break;
      }
    }
    EXPECT_GE(r.messages, complete) << cut;
    EXPECT_LE(r.messages, next) << cut;
    EXPECT_EQ(r.messages % 20, 0u) << cut;  // whole chunks only
  }
}

TEST(Mcap, ACorruptedChunkIsNamedWithItsOffset) {
  const auto w = writeLog(60, 20);
  // Flip one byte in every position of the second chunk's records; each must be reported.
  const std::size_t begin = w.flushes[0].first, end = w.flushes[1].first;
  int reported = 0;
  for (std::size_t i = begin; i < end; ++i) {
    std::string bad = w.bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x5A);
    const auto r = readMcap(bad);
    if (r.ok) continue;  // e.g. a message-index timestamp: not covered by a CRC
    ++reported;
    EXPECT_FALSE(r.error.empty());
  }
  // Every byte of the chunk record proper (not its message indexes) is covered by the CRC or
  // the framing; the flips that go unseen are in the message index records that follow it.
  EXPECT_GT(reported, static_cast<int>((end - begin) / 2));
  // A flip in the compressed payload: "corrupted chunk at byte <chunk offset>".
  std::string bad = w.bytes;
  bad[begin + 60] = static_cast<char>(bad[begin + 60] ^ 0xFF);
  const auto r = readMcap(bad);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("corrupted chunk at byte " + std::to_string(begin)), std::string::npos)
      << r.error;
  EXPECT_EQ(r.messages, 20u);  // the first chunk is still read
}

TEST(Mcap, TheSummaryIsCoveredByItsCrc) {
  const auto w = writeLog(30, 10);
  std::string bad = w.bytes;
  const std::size_t f = bad.size() - 8 - 29;
  bad[f - 10] = static_cast<char>(bad[f - 10] ^ 1);  // inside the summary offset section
  const auto r = readMcap(bad);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("summary CRC"), std::string::npos) << r.error;
}

TEST(Mcap, AChunkClaimingAHugeSizeIsRefusedBeforeAllocation) {
  const auto w = writeLog(10, 10);
  std::string bad = w.bytes;
  // The first chunk's uncompressed_size field: opcode + length + start + end times.
  const std::size_t chunk = bad.find(static_cast<char>(mcap::kChunk), 8 + 9);
  ASSERT_NE(chunk, std::string::npos);
  std::string big;
  mcap::put<std::uint64_t>(big, 1ull << 40);
  bad.replace(chunk + 9 + 16, 8, big);
  McapReadOptions o;
  o.max_chunk_bytes = 1 << 20;
  const auto r = readMcap(bad, o);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("over the limit"), std::string::npos) << r.error;
}

TEST(Mcap, NotAnMcapFileAndAMissingFileAreNamed) {
  EXPECT_NE(readMcap("hello").error.find("not an MCAP file"), std::string::npos);
  const auto r = readMcapFile("/nonexistent/x.mcap");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/x.mcap"), std::string::npos);
  EXPECT_NE(readMcapFile("/tmp").error.find("not a regular file"), std::string::npos);
}

TEST(Mcap, AnUnwritablePathIsNamed) {
  try {
    McapWriter w("/nonexistent-dir/log.mcap");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/log.mcap"), std::string::npos);
  }
}
