#include "drivers/mavlink/registry.hpp"

#include <algorithm>
#include <vector>

namespace morphnav::drivers::mavlink {

namespace {
const std::vector<const MessageLayout*>& table() {
  static const std::vector<const MessageLayout*> t = [] {
    std::vector<const MessageLayout*> v;
    forEachMessageType([&](auto tag) { v.push_back(&layoutOf<typename decltype(tag)::type>()); });
    std::sort(v.begin(), v.end(), [](auto* a, auto* b) { return a->id < b->id; });
    return v;
  }();
  return t;
}
}  // namespace

const MessageLayout* findLayout(std::uint32_t msgid) {
  const auto& t = table();
  auto it = std::lower_bound(t.begin(), t.end(), msgid,
                             [](const MessageLayout* l, std::uint32_t id) { return l->id < id; });
  return (it != t.end() && (*it)->id == msgid) ? *it : nullptr;
}

std::span<const MessageLayout* const> allLayouts() {
  return table();
}

}  // namespace morphnav::drivers::mavlink
