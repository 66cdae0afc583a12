#pragma once
// YAML configuration with validation (Nav2 style: one block per component).
//
// Every problem is a ConfigError naming the file, the key path (e.g. `energy.hover_power_w`),
// the line, and what was expected: unknown key, wrong type, missing required key, NaN/inf,
// out-of-range value, duplicate key, malformed YAML. Loaders read the keys they know with the
// typed getters below and then call finish(), which rejects every key they did not read.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace morphnav::core {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key_path, int line, std::string problem);
  const std::string& file() const { return file_; }
  /// Dotted key path, e.g. `energy.hover_power_w` or `goals[1].position`; empty for the document.
  const std::string& keyPath() const { return key_path_; }
  /// 1-based line in the file, 0 when unknown.
  int line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, key_path_;
  int line_;
  std::string problem_;
};

/// Closed or half-open numeric interval for validation.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range nonNegative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range between(double lo, double hi) { return {lo, hi}; }
  /// (0, 1]: efficiencies, figures of merit.
  static Range unitInterval() { return {0.0, 1.0, false, true}; }
  bool contains(double v) const;
  std::string describe() const;
};

/// A node of a loaded YAML document, remembering where it came from.
class ConfigNode {
 public:
  /// Reads and parses a file. Throws ConfigError (I/O error, malformed YAML, empty document).
  static ConfigNode loadFile(const std::filesystem::path& path);
  /// Parses text; `source_name` is what errors call the file (e.g. `<builtin m4>`).
  static ConfigNode loadString(std::string_view text, std::string source_name);

  const std::string& file() const { return state_->file; }
  const std::string& path() const { return path_; }
  int line() const;
  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }

  bool has(const std::string& key) const;

  // Required values (throw when missing).
  double number(const std::string& key, Range range = {}) const;
  std::int64_t integer(const std::string& key, std::int64_t min, std::int64_t max) const;
  std::string string(const std::string& key) const;
  /// A nested mapping (block).
  ConfigNode child(const std::string& key) const;
  /// A nested sequence; iterate with size() and at().
  ConfigNode sequence(const std::string& key) const;

  // Optional values with defaults.
  double number(const std::string& key, double fallback, Range range) const;
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::optional<ConfigNode> optionalChild(const std::string& key) const;
  std::optional<ConfigNode> optionalSequence(const std::string& key) const;
  /// One of `options`; `fallback` when absent.
  std::string choice(const std::string& key, const std::vector<std::string>& options,
                     const std::string& fallback) const;
  /// A sequence of exactly `size` finite numbers (size 0: any length), each within `range`.
  std::vector<double> numbers(const std::string& key, std::size_t size, Range range = {}) const;

  // Sequences.
  std::size_t size() const { return node_.size(); }
  ConfigNode at(std::size_t index) const;
  /// This node itself as a number / string (for sequence elements).
  double asNumber(Range range = {}) const;
  std::string asString() const;

  /// Rejects keys of this mapping that no getter asked for, and duplicate keys.
  void finish() const;
  /// Throws a ConfigError for `key` of this node (or this node itself when key is empty).
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

 private:
  struct State {
    std::string file;
  };
  ConfigNode(const YAML::Node& node, std::shared_ptr<State> state, std::string path, int line);
  YAML::Node get(const std::string& key) const;
  ConfigNode make(const YAML::Node& node, std::string path) const;
  std::string keyPath(const std::string& key) const;
  int lineOf(const std::string& key) const;

  YAML::Node node_;
  std::shared_ptr<State> state_;
  std::string path_;
  int line_;  // 1-based line of this node (or of its parent when the node has no mark)
  // Keys any getter asked about, so finish() can list what was expected.
  std::shared_ptr<std::set<std::string>> known_ = std::make_shared<std::set<std::string>>();
};

}  // namespace morphnav::core
