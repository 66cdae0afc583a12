#pragma once
// The set of messages this codec knows (messages.hpp AllMessages): lookup by id for the parser
// (CRC_EXTRA, lengths) and typed dispatch for generic tools (tests, interop, logging).

#include <cstdint>
#include <span>
#include <type_traits>

#include "drivers/mavlink/field_layout.hpp"
#include "drivers/mavlink/messages.hpp"

namespace morphnav::drivers::mavlink {

/// Layout of a known message id, or nullptr.
const MessageLayout* findLayout(std::uint32_t msgid);

/// Every known layout, sorted by id.
std::span<const MessageLayout* const> allLayouts();

namespace detail {
template <class F, class... Ms>
bool visitIn(MessageList<Ms...>, std::uint32_t msgid, F& f) {
  return ((Ms::kId == msgid ? (f(std::type_identity<Ms>{}), true) : false) || ...);
}
}  // namespace detail

/// Calls f(std::type_identity<M>{}) for the message type with id `msgid`; false if unknown.
template <class F>
bool visitMessageType(std::uint32_t msgid, F&& f) {
  return detail::visitIn(AllMessages{}, msgid, f);
}

/// Calls f(std::type_identity<M>{}) for every known message type.
template <class F>
void forEachMessageType(F&& f) {
  [&]<class... Ms>(MessageList<Ms...>) { (f(std::type_identity<Ms>{}), ...); }(AllMessages{});
}

}  // namespace morphnav::drivers::mavlink
