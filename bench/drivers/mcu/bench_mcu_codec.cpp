// Encode / decode throughput of the MCU link codec, to show it is far from being the limit of a
// 115200 baud line (~11.5 kB/s, ~200 status frames/s).

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "drivers/mcu/firmware/cobs.hpp"
#include "drivers/mcu/firmware/crc16.hpp"
#include "drivers/mcu/firmware/frame.hpp"

using namespace morphnav::drivers::mcu;

namespace {

StatusMsg sampleStatus() {
  StatusMsg s{};
  s.time_ms = 123456;
  for (int j = 0; j < kJoints; ++j)
    s.joint_angle[j] = static_cast<std::int16_t>(1000 * j - 3000);
  for (int w = 0; w < kWheels; ++w)
    s.encoder[w] = 100000 * (w + 1);
  s.battery_mv = 22200;
  s.battery_current = 150;
  s.configuration = Configuration::kUgv;
  return s;
}

void BM_EncodeStatusFrame(benchmark::State& state) {
  const StatusMsg s = sampleStatus();
  std::uint8_t frame[kMaxFrame];
  std::uint8_t seq = 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::size_t n = encodeFrame(s, seq++, frame, sizeof frame);
    benchmark::DoNotOptimize(frame);
    bytes += n;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EncodeStatusFrame);

void BM_DecodeStatusStream(benchmark::State& state) {
  // 1000 status frames back to back, decoded byte by byte as from a serial line.
  std::vector<std::uint8_t> stream;
  std::uint8_t frame[kMaxFrame];
  for (int i = 0; i < 1000; ++i) {
    const std::size_t n =
        encodeFrame(sampleStatus(), static_cast<std::uint8_t>(i), frame, sizeof frame);
    stream.insert(stream.end(), frame, frame + n);
  }
  std::int64_t frames = 0;
  for (auto _ : state) {
    FrameDecoder d;
    StatusMsg s{};
    for (std::uint8_t b : stream) {
      if (d.push(b) == FrameDecoder::Result::kPacket) {
        decode(d.packet().payload, d.packet().payload_size, s);
        ++frames;
      }
    }
    benchmark::DoNotOptimize(s);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  state.SetItemsProcessed(frames);
}
BENCHMARK(BM_DecodeStatusStream);

void BM_Crc16(benchmark::State& state) {
  std::vector<std::uint8_t> data(static_cast<std::size_t>(state.range(0)), 0xA5);
  for (auto _ : state)
    benchmark::DoNotOptimize(crc16(data.data(), data.size()));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}
BENCHMARK(BM_Crc16)->Arg(64)->Arg(4096);

void BM_CobsEncode(benchmark::State& state) {
  std::vector<std::uint8_t> data(static_cast<std::size_t>(state.range(0)));
  for (std::size_t i = 0; i < data.size(); ++i)
    data[i] = static_cast<std::uint8_t>(i % 7);  // zeros every 7 bytes
  std::vector<std::uint8_t> out(cobsMaxEncodedSize(data.size()));
  for (auto _ : state)
    benchmark::DoNotOptimize(cobsEncode(data.data(), data.size(), out.data(), out.size()));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}
BENCHMARK(BM_CobsEncode)->Arg(64)->Arg(4096);

}  // namespace
