// Fuzzes the MAVLink parser, signature check and typed decoding: any byte stream must be
// consumed without crashing, and every accepted frame must decode and re-encode.
#include <cstdint>
#include <span>

#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/parser.hpp"
#include "drivers/mavlink/registry.hpp"

using namespace morphnav::drivers::mavlink;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // First byte picks the mode: signing on/off and the chunking of the stream.
  const std::uint8_t mode = data[0];
  std::span<const std::uint8_t> rest(data + 1, size - 1);
  Parser parser;
  if (mode & 1) {
    SigningKey key{};
    key[0] = mode;
    parser.setSigning(key, (mode & 2) != 0);
  }
  const std::size_t chunk = 1 + (mode >> 3);
  std::size_t accepted = 0;
  for (std::size_t i = 0; i < rest.size(); i += chunk) {
    parser.parse(rest.subspan(i, std::min(chunk, rest.size() - i)), [&](const Message& m) {
      ++accepted;
      visitMessageType(m.msgid, [&](auto tag) {
        using M = typename decltype(tag)::type;
        const auto decoded = m.as<M>();
        FrameEncoder enc(m.sysid, m.compid);
        (void)enc.encode(*decoded);
      });
    });
  }
  if (accepted > parser.stats().frames()) __builtin_trap();
  return 0;
}
