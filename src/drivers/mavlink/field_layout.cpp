#include "drivers/mavlink/field_layout.hpp"

#include <algorithm>

#include "drivers/mavlink/crc.hpp"

namespace morphnav::drivers::mavlink {

MessageLayout buildLayout(std::uint32_t id, std::string_view name, std::vector<FieldInfo> fields) {
  MessageLayout layout;
  layout.id = id;
  layout.name = name;
  // Wire order: base fields stable-sorted by element size (largest first), then extensions.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (!fields[i].extension) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return fields[a].elem_size > fields[b].elem_size;
  });
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].extension) order.push_back(i);

  std::uint16_t crc = crcAccumulate(name, kCrcInit);
  crc = crcAccumulate(std::uint8_t{' '}, crc);
  std::size_t offset = 0;
  for (std::size_t i : order) {
    FieldInfo& f = fields[i];
    f.offset = static_cast<std::uint8_t>(offset);
    offset += static_cast<std::size_t>(f.elem_size) * f.count;
    if (!f.extension) {
      layout.min_len = static_cast<std::uint8_t>(offset);
      crc = crcAccumulate(f.type, crc);
      crc = crcAccumulate(std::uint8_t{' '}, crc);
      crc = crcAccumulate(f.name, crc);
      crc = crcAccumulate(std::uint8_t{' '}, crc);
      if (f.array) crc = crcAccumulate(f.count, crc);
    }
  }
  layout.len = static_cast<std::uint8_t>(offset);
  layout.crc_extra = static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
  layout.fields = std::move(fields);
  return layout;
}

}  // namespace morphnav::drivers::mavlink
