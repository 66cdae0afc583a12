// Fuzzes our checking MCAP reader (`morphnav log-info`): any input gives a result (ok or an
// error text), never a crash, a hang or an allocation beyond the chunk limit.
#include <cstdint>
#include <string_view>

#include "bridge/mcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  morphnav::bridge::McapReadOptions o;
  o.max_chunk_bytes = 1 << 20;
  std::size_t bytes = 0;
  o.on_message = [&](const morphnav::bridge::McapMessageView& m) { bytes += m.data.size(); };
  const auto r =
      morphnav::bridge::readMcap(std::string_view(reinterpret_cast<const char*>(data), size), o);
  (void)r;
  return 0;
}
