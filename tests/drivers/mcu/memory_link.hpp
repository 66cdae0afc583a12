#pragma once
// An in-memory full-duplex link: two ByteStreams over two byte queues that tests can inspect,
// drop or corrupt. Deterministic: what is written is readable at once.

#include <algorithm>
#include <cstdint>
#include <deque>
#include <string>

#include "drivers/transport/byte_stream.hpp"

namespace morphnav::drivers::mcu::testing {

struct Pipe {
  std::deque<std::uint8_t> bytes;
  std::size_t capacity = 1 << 20;
};

class MemoryEnd final : public ByteStream {
 public:
  MemoryEnd(Pipe& in, Pipe& out) : in_(in), out_(out) {}
  std::size_t read(std::span<std::uint8_t> buffer) override {
    const std::size_t n = std::min(buffer.size(), in_.bytes.size());
    std::copy_n(in_.bytes.begin(), n, buffer.begin());
    in_.bytes.erase(in_.bytes.begin(), in_.bytes.begin() + static_cast<long>(n));
    return n;
  }
  std::size_t write(std::span<const std::uint8_t> data) override {
    const std::size_t n =
        std::min(data.size(), out_.capacity - std::min(out_.capacity, out_.bytes.size()));
    out_.bytes.insert(out_.bytes.end(), data.begin(), data.begin() + static_cast<long>(n));
    return n;
  }
  std::string describe() const override { return "memory"; }

 private:
  Pipe& in_;
  Pipe& out_;
};

struct MemoryLink {
  Pipe to_mcu, to_host;
  MemoryEnd host{to_host, to_mcu};
  MemoryEnd mcu{to_mcu, to_host};
};

}  // namespace morphnav::drivers::mcu::testing
