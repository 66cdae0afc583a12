#include "core/config.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace morphnav::core {
namespace {

std::string formatMessage(const std::string& file, const std::string& key_path, int line,
                          const std::string& problem) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ":" << line;
  os << ": ";
  if (!key_path.empty()) os << "'" << key_path << "': ";
  os << problem;
  return os.str();
}

std::string formatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string describeScalar(const YAML::Node& n) {
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a sequence";
  if (n.IsNull()) return "nothing (null)";
  return "'" + n.Scalar() + "'";
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string key_path, int line, std::string problem)
    : std::runtime_error(formatMessage(file, key_path, line, problem)),
      file_(std::move(file)),
      key_path_(std::move(key_path)),
      line_(line),
      problem_(std::move(problem)) {}

bool Range::contains(double v) const {
  const bool lo_ok = min_inclusive ? v >= min : v > min;
  const bool hi_ok = max_inclusive ? v <= max : v < max;
  return lo_ok && hi_ok;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(min);
  const bool has_hi = std::isfinite(max);
  if (!has_lo && !has_hi) return "a finite number";
  if (has_lo && !has_hi)
    return std::string("a number ") + (min_inclusive ? ">= " : "> ") + formatNumber(min);
  if (!has_lo) return std::string("a number ") + (max_inclusive ? "<= " : "< ") + formatNumber(max);
  return "a number in " + std::string(min_inclusive ? "[" : "(") + formatNumber(min) + ", " +
         formatNumber(max) + (max_inclusive ? "]" : ")");
}

ConfigNode::ConfigNode(const YAML::Node& node, std::shared_ptr<State> state, std::string path,
                       int line)
    : node_(node), state_(std::move(state)), path_(std::move(path)), line_(line) {}

ConfigNode ConfigNode::loadString(std::string_view text, std::string source_name) {
  auto state = std::make_shared<State>(State{std::move(source_name)});
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(state->file, "", e.mark.is_null() ? 0 : e.mark.line + 1,
                      "malformed YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw ConfigError(state->file, "", 0, "empty document");
  if (!root.IsMap()) {
    throw ConfigError(state->file, "", root.Mark().line + 1,
                      "expected a mapping of keys at the top level, found " + describeScalar(root));
  }
  return ConfigNode(root, state, "", root.Mark().line + 1);
}

ConfigNode ConfigNode::loadFile(const std::filesystem::path& path) {
  // By type before opening: a FIFO or a device would block or read forever, a directory
  // would read as an empty document.
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st))
    throw ConfigError(path.string(), "", 0, "cannot open file: no such file");
  if (std::filesystem::is_directory(st))
    throw ConfigError(path.string(), "", 0, "is a directory, not a YAML file");
  if (!std::filesystem::is_regular_file(st))
    throw ConfigError(path.string(), "", 0, "not a regular file (a FIFO, device or socket)");
  constexpr std::uintmax_t kMaxBytes = 16u << 20;  // scenarios and profiles are a few kB
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxBytes)
    throw ConfigError(path.string(), "", 0,
                      "is " + std::to_string(size) + " bytes; YAML config files are limited to " +
                          std::to_string(kMaxBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string(), "", 0, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(path.string(), "", 0, "read error");
  return loadString(ss.str(), path.string());
}

int ConfigNode::line() const {
  return line_;
}

std::string ConfigNode::keyPath(const std::string& key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

ConfigNode ConfigNode::make(const YAML::Node& node, std::string path) const {
  const auto mark = node.Mark();
  const int line = mark.is_null() ? line_ : mark.line + 1;
  return ConfigNode(node, state_, std::move(path), line);
}

YAML::Node ConfigNode::get(const std::string& key) const {
  known_->insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  // Iterate instead of operator[] so the lookup never inserts into a const document.
  for (const auto& kv : node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

int ConfigNode::lineOf(const std::string& key) const {
  const YAML::Node n = get(key);
  if (n.IsDefined() && !n.Mark().is_null()) return n.Mark().line + 1;
  return line_;
}

void ConfigNode::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(state_->file, keyPath(key), key.empty() ? line_ : lineOf(key), problem);
}

bool ConfigNode::has(const std::string& key) const {
  const YAML::Node n = get(key);
  return n.IsDefined() && !n.IsNull();
}

double ConfigNode::asNumber(Range range) const {
  if (!node_.IsScalar())
    fail("", "expected " + range.describe() + ", found " + describeScalar(node_));
  double v = 0.0;
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    fail("", "expected " + range.describe() + ", found " + describeScalar(node_));
  }
  if (!std::isfinite(v))
    fail("", "expected " + range.describe() + ", found " + node_.Scalar() +
                 " (NaN and infinity are not allowed)");
  if (!range.contains(v))
    fail("", "value " + formatNumber(v) + " is out of range: expected " + range.describe());
  return v;
}

std::string ConfigNode::asString() const {
  if (!node_.IsScalar()) fail("", "expected a string, found " + describeScalar(node_));
  return node_.Scalar();
}

double ConfigNode::number(const std::string& key, Range range) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key: expected " + range.describe());
  return make(n, keyPath(key)).asNumber(range);
}

double ConfigNode::number(const std::string& key, double fallback, Range range) const {
  if (!has(key)) return fallback;
  return number(key, range);
}

std::int64_t ConfigNode::integer(const std::string& key, std::int64_t min, std::int64_t max) const {
  const std::string expected =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key: expected " + expected);
  if (!n.IsScalar()) fail(key, "expected " + expected + ", found " + describeScalar(n));
  long long v = 0;
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, "expected " + expected + ", found " + describeScalar(n));
  }
  if (v < min || v > max)
    fail(key, "value " + std::to_string(v) + " is out of range: expected " + expected);
  return v;
}

std::int64_t ConfigNode::integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                                 std::int64_t max) const {
  if (!has(key)) return fallback;
  return integer(key, min, max);
}

std::string ConfigNode::string(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key: expected a string");
  return make(n, keyPath(key)).asString();
}

std::string ConfigNode::string(const std::string& key, const std::string& fallback) const {
  if (!has(key)) return fallback;
  return string(key);
}

bool ConfigNode::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, "expected true or false, found " + describeScalar(n));
  bool v = false;
  if (!YAML::convert<bool>::decode(n, v)) {
    fail(key, "expected true or false, found " + describeScalar(n));
  }
  return v;
}

std::string ConfigNode::choice(const std::string& key, const std::vector<std::string>& options,
                               const std::string& fallback) const {
  std::string v = string(key, fallback);
  for (const auto& o : options) {
    if (o == v) return v;
  }
  std::string list;
  for (const auto& o : options)
    list += (list.empty() ? "" : ", ") + o;
  fail(key, "'" + v + "' is not one of: " + list);
}

ConfigNode ConfigNode::child(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required block: expected a mapping");
  if (!n.IsMap()) fail(key, "expected a mapping of keys, found " + describeScalar(n));
  return make(n, keyPath(key));
}

std::optional<ConfigNode> ConfigNode::optionalChild(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

ConfigNode ConfigNode::sequence(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key: expected a sequence");
  if (!n.IsSequence()) fail(key, "expected a sequence, found " + describeScalar(n));
  return make(n, keyPath(key));
}

std::optional<ConfigNode> ConfigNode::optionalSequence(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return sequence(key);
}

std::vector<double> ConfigNode::numbers(const std::string& key, std::size_t size,
                                        Range range) const {
  const YAML::Node n = get(key);
  const std::string what = size == 0 ? std::string("a sequence of numbers")
                                     : "a sequence of " + std::to_string(size) + " numbers";
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key: expected " + what);
  if (!n.IsSequence()) fail(key, "expected " + what + ", found " + describeScalar(n));
  if (size != 0 && n.size() != size) {
    fail(key, "expected " + what + ", found " + std::to_string(n.size()));
  }
  std::vector<double> out;
  out.reserve(n.size());
  const ConfigNode seq = make(n, keyPath(key));
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(seq.at(i).asNumber(range));
  return out;
}

ConfigNode ConfigNode::at(std::size_t index) const {
  if (!node_.IsSequence() || index >= node_.size()) {
    fail("", "index " + std::to_string(index) + " is out of range");
  }
  return make(node_[index], path_ + "[" + std::to_string(index) + "]");
}

void ConfigNode::finish() const {
  if (!node_.IsMap()) return;
  std::map<std::string, int> seen;
  for (const auto& kv : node_) {
    const int line = kv.first.Mark().is_null() ? line_ : kv.first.Mark().line + 1;
    if (!kv.first.IsScalar()) {
      throw ConfigError(state_->file, path_, line, "keys must be plain strings");
    }
    const std::string& key = kv.first.Scalar();
    if (seen.count(key)) {
      throw ConfigError(state_->file, keyPath(key), line,
                        "duplicate key (first given on line " + std::to_string(seen[key]) + ")");
    }
    seen[key] = line;
    if (!known_->count(key)) {
      std::string list;
      for (const auto& k : *known_)
        list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(state_->file, keyPath(key), line,
                        "unknown key: expected one of: " + (list.empty() ? "(none)" : list));
    }
  }
}

}  // namespace morphnav::core
