// MAVLink parser throughput (MB/s, frames/s) and encode rate, on the traffic mix the
// companion link sees (LOCAL_POSITION_NED, ATTITUDE, HEARTBEAT, BATTERY_STATUS, ...).
#include <benchmark/benchmark.h>

#include <vector>

#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/messages.hpp"
#include "drivers/mavlink/parser.hpp"

using namespace morphnav::drivers::mavlink;

namespace {

std::vector<std::uint8_t> trafficMix(int frames, const SigningKey* key) {
  FrameEncoder enc(1, 1);
  if (key) enc.enableSigning(*key, 0);
  std::vector<std::uint8_t> out;
  for (int i = 0; i < frames; ++i) {
    Frame f;
    const float t = static_cast<float>(i) * 0.01f;
    switch (i % 6) {
      case 0:
      case 1: {
        LocalPositionNed lp;
        lp.time_boot_ms = static_cast<std::uint32_t>(i);
        lp.x = t, lp.y = -t, lp.z = -1.5f, lp.vx = 0.3f;
        f = enc.encode(lp, static_cast<std::uint64_t>(i + 1));
        break;
      }
      case 2:
      case 3: {
        Attitude a;
        a.time_boot_ms = static_cast<std::uint32_t>(i);
        a.roll = 0.01f, a.pitch = -0.02f, a.yaw = t;
        f = enc.encode(a, static_cast<std::uint64_t>(i + 1));
        break;
      }
      case 4: {
        BatteryStatus b;
        b.voltages.fill(65535);
        b.voltages[0] = 24000;
        b.battery_remaining = 80;
        f = enc.encode(b, static_cast<std::uint64_t>(i + 1));
        break;
      }
      default: {
        Heartbeat hb;
        hb.custom_mode = 4;
        hb.base_mode = 0x89;
        f = enc.encode(hb, static_cast<std::uint64_t>(i + 1));
        break;
      }
    }
    out.insert(out.end(), f.bytes.begin(), f.bytes.begin() + f.size);
  }
  return out;
}

void parse(benchmark::State& state, const SigningKey* key) {
  constexpr int kFrames = 10000;
  const auto stream = trafficMix(kFrames, key);
  std::int64_t frames = 0;
  for (auto _ : state) {
    Parser p;
    if (key) p.setSigning(*key);
    // 4 KiB reads, as the client does from its socket.
    for (std::size_t i = 0; i < stream.size(); i += 4096) {
      const std::size_t n = std::min<std::size_t>(4096, stream.size() - i);
      p.parse({stream.data() + i, n}, [&](const Message& m) { benchmark::DoNotOptimize(m.msgid); });
    }
    if (p.stats().frames() != kFrames) state.SkipWithError("frames lost");
    frames += kFrames;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(stream.size()));
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["avg_frame_bytes"] = static_cast<double>(stream.size()) / kFrames;
}

void BM_ParseUnsigned(benchmark::State& state) {
  parse(state, nullptr);
}
BENCHMARK(BM_ParseUnsigned);

void BM_ParseSignedVerified(benchmark::State& state) {
  SigningKey key{};
  key[0] = 42;
  parse(state, &key);
}
BENCHMARK(BM_ParseSignedVerified);

void BM_ParseGarbage(benchmark::State& state) {
  // Worst case for resync: noise dense with start markers.
  std::vector<std::uint8_t> noise(1 << 16);
  std::uint32_t x = 1;
  for (auto& b : noise) {
    x = x * 1664525u + 1013904223u;
    b = (x >> 24) % 4 == 0 ? 0xFD : static_cast<std::uint8_t>(x >> 16);
  }
  for (auto _ : state) {
    Parser p;
    p.parse(noise, [](const Message& m) { benchmark::DoNotOptimize(m.msgid); });
    benchmark::DoNotOptimize(p.stats().bytes_discarded);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(noise.size()));
}
BENCHMARK(BM_ParseGarbage);

void BM_EncodeLocalPosition(benchmark::State& state) {
  FrameEncoder enc(1, 1);
  LocalPositionNed lp;
  lp.x = 1.f, lp.y = 2.f, lp.z = -3.f;
  for (auto _ : state) {
    ++lp.time_boot_ms;
    const Frame f = enc.encode(lp);
    benchmark::DoNotOptimize(f.size);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EncodeLocalPosition);

void BM_EncodeOdometrySigned(benchmark::State& state) {
  FrameEncoder enc(1, 197);
  SigningKey key{};
  enc.enableSigning(key, 0);
  Odometry o;
  std::uint64_t ts = 0;
  for (auto _ : state) {
    ++o.time_usec;
    const Frame f = enc.encode(o, ++ts);
    benchmark::DoNotOptimize(f.size);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EncodeOdometrySigned);

}  // namespace
