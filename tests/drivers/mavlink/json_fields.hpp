#pragma once
// Test helper: a typed message's fields as JSON keyed by XML name (what the node peer prints).
// 64-bit integers are strings (JSON numbers lose them), NaN is null, char arrays are strings.

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "drivers/mavlink/field_layout.hpp"

namespace morphnav::testing {

struct JsonFieldWriter {
  nlohmann::json out = nlohmann::json::object();
  template <class T>
  static nlohmann::json scalar(const T& v) {
    if constexpr (std::is_same_v<T, std::uint64_t> || std::is_same_v<T, std::int64_t>) {
      return std::to_string(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      return std::isfinite(v) ? nlohmann::json(static_cast<double>(v)) : nlohmann::json();
    } else {
      return static_cast<std::int64_t>(v);
    }
  }
  template <class T>
  void operator()(std::string_view name, const T& v) {
    using Tr = drivers::mavlink::FieldTraits<T>;
    if constexpr (std::is_same_v<typename Tr::Element, char> && Tr::kArray) {
      std::string s(v.begin(), v.end());
      s.resize(std::min(s.size(), s.find('\0')));
      out[std::string(name)] = s;
    } else if constexpr (Tr::kArray) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& e : v)
        a.push_back(scalar(e));
      out[std::string(name)] = a;
    } else {
      out[std::string(name)] = scalar(v);
    }
  }
  void extensions() {}
};

template <class M>
nlohmann::json fieldsJson(const M& m) {
  JsonFieldWriter w;
  M::describe(m, w);
  return w.out;
}

}  // namespace morphnav::testing
