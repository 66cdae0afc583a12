#pragma once
// Table-driven message description. Each message struct lists its fields once, in XML order,
// through `describe(self, visitor)`. From that one list we derive the wire layout (stable sort
// by element size, largest first; extensions appended in XML order), the payload lengths and
// CRC_EXTRA, and encode/decode run generically over it: no per-message byte twiddling.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>
#include <vector>

namespace morphnav::drivers::mavlink {

/// MAVLink scalar type of a C++ field type (name as CRC_EXTRA spells it, element size).
template <class T>
struct FieldTraits;
#define MORPHNAV_MAVLINK_FIELD_TRAITS(T, NAME)      \
  template <>                                       \
  struct FieldTraits<T> {                           \
    using Element = T;                              \
    static constexpr std::string_view kType = NAME; \
    static constexpr std::size_t kCount = 1;        \
    static constexpr bool kArray = false;           \
  };
MORPHNAV_MAVLINK_FIELD_TRAITS(std::uint8_t, "uint8_t")
MORPHNAV_MAVLINK_FIELD_TRAITS(std::int8_t, "int8_t")
MORPHNAV_MAVLINK_FIELD_TRAITS(char, "char")
MORPHNAV_MAVLINK_FIELD_TRAITS(std::uint16_t, "uint16_t")
MORPHNAV_MAVLINK_FIELD_TRAITS(std::int16_t, "int16_t")
MORPHNAV_MAVLINK_FIELD_TRAITS(std::uint32_t, "uint32_t")
MORPHNAV_MAVLINK_FIELD_TRAITS(std::int32_t, "int32_t")
MORPHNAV_MAVLINK_FIELD_TRAITS(std::uint64_t, "uint64_t")
MORPHNAV_MAVLINK_FIELD_TRAITS(std::int64_t, "int64_t")
MORPHNAV_MAVLINK_FIELD_TRAITS(float, "float")
MORPHNAV_MAVLINK_FIELD_TRAITS(double, "double")
#undef MORPHNAV_MAVLINK_FIELD_TRAITS

template <class T, std::size_t N>
struct FieldTraits<std::array<T, N>> {
  using Element = T;
  static constexpr std::string_view kType = FieldTraits<T>::kType;
  static constexpr std::size_t kCount = N;
  static constexpr bool kArray = true;
};

struct FieldInfo {
  std::string_view name;
  std::string_view type;  ///< e.g. "uint16_t"
  std::uint8_t elem_size = 0;
  std::uint8_t count = 1;  ///< array length (1 for scalars)
  bool array = false;
  bool extension = false;
  std::uint8_t offset = 0;  ///< byte offset in the (untruncated) payload
};

struct MessageLayout {
  std::uint32_t id = 0;
  std::string_view name;
  std::uint8_t len = 0;      ///< full payload length incl. extensions
  std::uint8_t min_len = 0;  ///< base fields only (what MAVLink 1 carries)
  std::uint8_t crc_extra = 0;
  std::vector<FieldInfo> fields;  ///< in XML (describe) order, offsets filled in
};

/// Computes offsets, lengths and CRC_EXTRA from fields given in XML order.
MessageLayout buildLayout(std::uint32_t id, std::string_view name, std::vector<FieldInfo> fields);

namespace detail {
struct LayoutCollector {
  std::vector<FieldInfo> fields;
  bool in_extensions = false;
  template <class T>
  void operator()(std::string_view name, const T&) {
    using Tr = FieldTraits<T>;
    fields.push_back({name, Tr::kType, static_cast<std::uint8_t>(sizeof(typename Tr::Element)),
                      static_cast<std::uint8_t>(Tr::kCount), Tr::kArray, in_extensions, 0});
  }
  void extensions() { in_extensions = true; }
};
}  // namespace detail

/// Layout of message type M, computed once (thread-safe static).
template <class M>
const MessageLayout& layoutOf() {
  static const MessageLayout layout = [] {
    detail::LayoutCollector c;
    M m{};
    M::describe(m, c);
    return buildLayout(M::kId, M::kName, std::move(c.fields));
  }();
  return layout;
}

// Little-endian scalar access (the wire is little-endian whatever the host is).
template <class T>
void putLe(std::uint8_t* p, T value) {
  using U = std::make_unsigned_t<
      std::conditional_t<std::is_floating_point_v<T>,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>, T>>;
  U u;
  if constexpr (std::is_floating_point_v<T>) {
    u = std::bit_cast<U>(value);
  } else {
    u = static_cast<U>(value);
  }
  for (std::size_t i = 0; i < sizeof(T); ++i)
    p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}

template <class T>
T getLe(const std::uint8_t* p) {
  using U = std::make_unsigned_t<
      std::conditional_t<std::is_floating_point_v<T>,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>, T>>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    u = static_cast<U>(u | (static_cast<U>(p[i]) << (8 * i)));
  if constexpr (std::is_floating_point_v<T>) {
    return std::bit_cast<T>(u);
  } else {
    return static_cast<T>(u);
  }
}

namespace detail {
struct PayloadWriter {
  const MessageLayout& layout;
  std::uint8_t* out;
  std::size_t index = 0;
  template <class T>
  void operator()(std::string_view, const T& value) {
    std::uint8_t* p = out + layout.fields[index++].offset;
    if constexpr (FieldTraits<T>::kArray) {
      using E = typename FieldTraits<T>::Element;
      for (const E& e : value) {
        putLe<E>(p, e);
        p += sizeof(E);
      }
    } else {
      putLe<T>(p, value);
    }
  }
  void extensions() {}
};

struct PayloadReader {
  const MessageLayout& layout;
  const std::uint8_t* in;  ///< zero-filled to layout.len
  std::size_t index = 0;
  template <class T>
  void operator()(std::string_view, T& value) {
    const std::uint8_t* p = in + layout.fields[index++].offset;
    if constexpr (FieldTraits<T>::kArray) {
      using E = typename FieldTraits<T>::Element;
      for (E& e : value) {
        e = getLe<E>(p);
        p += sizeof(E);
      }
    } else {
      value = getLe<T>(p);
    }
  }
  void extensions() {}
};
}  // namespace detail

/// Serializes `m` into `out` (at least layout.len bytes); returns the full (untruncated) length.
template <class M>
std::size_t serializePayload(const M& m, std::uint8_t* out) {
  const MessageLayout& layout = layoutOf<M>();
  detail::PayloadWriter w{layout, out};
  M::describe(m, w);
  return layout.len;
}

/// Deserializes from a payload already zero-filled to at least layout.len bytes.
template <class M>
M deserializePayload(const std::uint8_t* in) {
  M m{};
  detail::PayloadReader r{layoutOf<M>(), in};
  M::describe(m, r);
  return m;
}

}  // namespace morphnav::drivers::mavlink
