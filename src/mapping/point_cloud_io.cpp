#include "mapping/point_cloud_io.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace morphnav::mapping {
namespace {

// A scalar field of a record: byte offset, size and kind ('i' signed, 'u' unsigned, 'f').
struct Field {
  std::string name;
  char kind = 'f';
  int size = 4;
  int offset = 0;
};

class Reader {
 public:
  Reader(std::string_view data, const std::string& name) : data_(data), name_(name) {}
  [[noreturn]] void fail(const std::string& why) const { throw PointCloudError(name_, why); }
  bool eof() const { return pos_ >= data_.size(); }
  std::size_t pos() const { return pos_; }
  std::string_view rest() const { return data_.substr(pos_); }
  // One header line without its "\n" / "\r\n"; fails when no newline follows.
  std::string_view line(const char* what) {
    const std::size_t nl = data_.find('\n', pos_);
    if (nl == std::string_view::npos) fail(std::string("truncated ") + what);
    std::string_view l = data_.substr(pos_, nl - pos_);
    pos_ = nl + 1;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    return l;
  }

  // A data line; the last one may lack its newline.
  std::string_view lineOrRest() {
    if (data_.find('\n', pos_) != std::string_view::npos) return line("data");
    std::string_view l = data_.substr(pos_);
    pos_ = data_.size();
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    return l;
  }

 private:
  std::string_view data_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t'))
      ++i;
    const std::size_t j = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t')
      ++i;
    if (i > j) out.push_back(s.substr(j, i - j));
  }
  return out;
}

bool parseCount(std::string_view s, std::size_t& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parseDouble(std::string_view s, double& out) {
  // from_chars accepts "nan"/"inf"; it rejects a leading '+', which some writers emit.
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

double readScalar(const char* p, const Field& f) {
  switch (f.kind) {
    case 'f':
      if (f.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
    case 'i': {
      std::int64_t v = 0;
      std::memcpy(&v, p, f.size);  // little-endian host
      const int shift = 64 - 8 * f.size;
      return double((v << shift) >> shift);  // sign-extend
    }
    default: {
      std::uint64_t v = 0;
      std::memcpy(&v, p, f.size);
      return double(v);
    }
  }
}

// Collects x, y, z from records; returns the point or reports a non-finite one.
class Collector {
 public:
  Collector(const Reader& r, const CloudReadOptions& o, std::size_t n) : r_(r), o_(o) {
    out_.reserve(n);
  }
  void add(double x, double y, double z, std::size_t index) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      if (o_.drop_nonfinite) return;
      r_.fail("point " + std::to_string(index) + " is not finite (NaN or inf)");
    }
    if (std::abs(x) > 1e6 || std::abs(y) > 1e6 || std::abs(z) > 1e6) {
      r_.fail("point " + std::to_string(index) + " lies farther than 1000 km from the origin");
    }
    out_.emplace_back(float(x), float(y), float(z));
  }
  PointCloud take() { return std::move(out_); }

 private:
  const Reader& r_;
  const CloudReadOptions& o_;
  PointCloud out_;
};

std::array<int, 3> xyzIndices(const Reader& r, const std::vector<Field>& fields) {
  std::array<int, 3> idx{-1, -1, -1};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      if (fields[i].name == std::string(1, char('x' + a))) idx[a] = int(i);
    }
  }
  if (idx[0] < 0 || idx[1] < 0 || idx[2] < 0) r.fail("the points have no x, y and z fields");
  return idx;
}

// Ascii records: one per line, exactly fields.size() numbers.
PointCloud readAscii(Reader& r, const std::vector<Field>& fields, std::size_t count,
                     const CloudReadOptions& o, const char* unit, std::size_t skip_lines = 0) {
  const auto idx = xyzIndices(r, fields);
  for (std::size_t i = 0; i < skip_lines; ++i) {
    if (r.eof()) r.fail("truncated data before the points");
    r.line("data");
  }
  Collector c(r, o, count);
  for (std::size_t i = 0; i < count; ++i) {
    if (r.eof()) {
      r.fail("expected " + std::to_string(count) + " " + unit + ", found " + std::to_string(i));
    }
    const std::string_view l = r.lineOrRest();
    const auto tok = split(l);
    if (tok.size() != fields.size()) {
      r.fail(std::string(unit) + " " + std::to_string(i) + ": expected " +
             std::to_string(fields.size()) + " values, found " + std::to_string(tok.size()));
    }
    double v[3];
    for (int a = 0; a < 3; ++a) {
      if (!parseDouble(tok[idx[a]], v[a])) {
        r.fail(std::string(unit) + " " + std::to_string(i) + ": '" + std::string(tok[idx[a]]) +
               "' is not a number");
      }
    }
    c.add(v[0], v[1], v[2], i);
  }
  return c.take();
}

PointCloud readBinary(Reader& r, const std::vector<Field>& fields, std::size_t count,
                      std::size_t skip_bytes, const CloudReadOptions& o) {
  const auto idx = xyzIndices(r, fields);
  std::size_t stride = 0;
  for (const Field& f : fields)
    stride = std::max(stride, std::size_t(f.offset + f.size));
  const std::string_view rest = r.rest();
  if (skip_bytes > rest.size()) r.fail("truncated data before the points");
  const std::size_t need = count * stride;
  const std::size_t have = rest.size() - skip_bytes;
  if (have < need) {
    r.fail("truncated: expected " + std::to_string(count) + " points (" + std::to_string(need) +
           " bytes), found " + std::to_string(have) + " bytes");
  }
  Collector c(r, o, count);
  const char* base = rest.data() + skip_bytes;
  for (std::size_t i = 0; i < count; ++i) {
    const char* p = base + i * stride;
    c.add(readScalar(p + fields[idx[0]].offset, fields[idx[0]]),
          readScalar(p + fields[idx[1]].offset, fields[idx[1]]),
          readScalar(p + fields[idx[2]].offset, fields[idx[2]]), i);
  }
  return c.take();
}

bool plyType(std::string_view t, Field& f) {
  static const std::pair<const char*, std::pair<char, int>> kTypes[] = {
      {"char", {'i', 1}},  {"int8", {'i', 1}},    {"uchar", {'u', 1}},  {"uint8", {'u', 1}},
      {"short", {'i', 2}}, {"int16", {'i', 2}},   {"ushort", {'u', 2}}, {"uint16", {'u', 2}},
      {"int", {'i', 4}},   {"int32", {'i', 4}},   {"uint", {'u', 4}},   {"uint32", {'u', 4}},
      {"float", {'f', 4}}, {"float32", {'f', 4}}, {"double", {'f', 8}}, {"float64", {'f', 8}}};
  for (const auto& [name, kind] : kTypes) {
    if (t == name) {
      f.kind = kind.first;
      f.size = kind.second;
      return true;
    }
  }
  return false;
}

}  // namespace

PointCloud parsePly(std::string_view data, const std::string& name, const CloudReadOptions& o) {
  Reader r(data, name);
  if (r.line("header") != "ply") r.fail("not a PLY file (first line is not 'ply')");
  struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Field> fields;
    bool has_list = false;
  };
  std::vector<Element> elements;
  std::string format;
  while (true) {
    const std::string_view l = r.line("header (no end_header)");
    const auto tok = split(l);
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") break;
    if (tok[0] == "format") {
      if (tok.size() != 3) r.fail("malformed format line");
      format = tok[1];
      if (format == "binary_big_endian") r.fail("binary_big_endian PLY is unsupported");
      if (format != "ascii" && format != "binary_little_endian") {
        r.fail("unknown PLY format '" + format + "'");
      }
    } else if (tok[0] == "element") {
      Element e;
      if (tok.size() != 3 || !parseCount(tok[2], e.count)) r.fail("malformed element line");
      e.name = tok[1];
      elements.push_back(std::move(e));
    } else if (tok[0] == "property") {
      if (elements.empty()) r.fail("property before any element");
      Element& e = elements.back();
      if (tok.size() == 5 && tok[1] == "list") {
        e.has_list = true;
        Field dummy;
        if (!plyType(tok[2], dummy) || !plyType(tok[3], dummy)) {
          r.fail("unsupported list property types in element '" + e.name + "'");
        }
        continue;
      }
      Field f;
      if (tok.size() != 3) r.fail("malformed property line '" + std::string(l) + "'");
      if (!plyType(tok[1], f)) r.fail("unsupported property type '" + std::string(tok[1]) + "'");
      f.name = tok[2];
      f.offset = e.fields.empty() ? 0 : e.fields.back().offset + e.fields.back().size;
      e.fields.push_back(std::move(f));
    } else {
      r.fail("unexpected header line '" + std::string(l.substr(0, 60)) + "'");
    }
  }
  if (format.empty()) r.fail("missing format line");
  std::size_t skip_lines = 0, skip_bytes = 0;
  for (const Element& e : elements) {
    if (e.name != "vertex") {
      if (e.has_list) r.fail("element '" + e.name + "' with a list before 'vertex' is unsupported");
      if (e.count > o.max_points) r.fail("element '" + e.name + "' count is too large");
      std::size_t stride = e.fields.empty() ? 0 : e.fields.back().offset + e.fields.back().size;
      skip_lines += e.count;
      skip_bytes += e.count * stride;
      continue;
    }
    if (e.has_list) r.fail("list properties in element 'vertex' are unsupported");
    if (e.count > o.max_points) {
      r.fail("vertex count " + std::to_string(e.count) + " exceeds the limit");
    }
    if (format == "ascii") return readAscii(r, e.fields, e.count, o, "vertex", skip_lines);
    return readBinary(r, e.fields, e.count, skip_bytes, o);
  }
  r.fail("no 'vertex' element");
}

PointCloud parsePcd(std::string_view data, const std::string& name, const CloudReadOptions& o) {
  Reader r(data, name);
  std::vector<std::string_view> names, sizes, types, counts;
  std::size_t width = 0, height = 1, points = 0;
  bool have_points = false, have_width = false;
  std::string mode;
  while (mode.empty()) {
    if (r.eof()) r.fail("truncated header (no DATA line)");
    const std::string_view l = r.line("header (no DATA line)");
    const auto tok = split(l);
    if (tok.empty() || tok[0][0] == '#') continue;
    const std::vector<std::string_view> args(tok.begin() + 1, tok.end());
    const std::string_view key = tok[0];
    const auto one = [&](std::size_t& out) {
      if (args.size() != 1 || !parseCount(args[0], out)) {
        r.fail("malformed " + std::string(key) + " line");
      }
    };
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS")
      names = args;
    else if (key == "SIZE")
      sizes = args;
    else if (key == "TYPE")
      types = args;
    else if (key == "COUNT")
      counts = args;
    else if (key == "WIDTH") {
      one(width);
      have_width = true;
    } else if (key == "HEIGHT")
      one(height);
    else if (key == "POINTS") {
      one(points);
      have_points = true;
    } else if (key == "DATA") {
      if (args.size() != 1) r.fail("malformed DATA line");
      mode = args[0];
    } else {
      r.fail("unknown header key '" + std::string(key.substr(0, 40)) + "'");
    }
  }
  if (names.empty()) r.fail("missing FIELDS");
  if (sizes.size() != names.size() || types.size() != names.size()) {
    r.fail("FIELDS, SIZE and TYPE have different lengths");
  }
  if (!counts.empty() && counts.size() != names.size()) r.fail("COUNT has the wrong length");
  if (!have_points) points = width * height;
  if (have_width && width * height != points) {
    r.fail("wrong counts: WIDTH x HEIGHT = " + std::to_string(width * height) +
           " but POINTS = " + std::to_string(points));
  }
  if (points > o.max_points) r.fail("POINTS " + std::to_string(points) + " exceeds the limit");
  // Expand COUNT > 1 into repeated scalar fields (only x, y, z are used).
  std::vector<Field> fields;
  int offset = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::size_t size = 0, count = 1;
    if (!parseCount(sizes[i], size) || (size != 1 && size != 2 && size != 4 && size != 8)) {
      r.fail("field '" + std::string(names[i]) + "': unsupported SIZE '" + std::string(sizes[i]) +
             "'");
    }
    if (!counts.empty() && (!parseCount(counts[i], count) || count == 0 || count > 4096)) {
      r.fail("field '" + std::string(names[i]) + "': bad COUNT");
    }
    const std::string_view t = types[i];
    if (t != "F" && t != "I" && t != "U") {
      r.fail("field '" + std::string(names[i]) + "': unsupported TYPE '" + std::string(t) + "'");
    }
    if (t == "F" && size != 4 && size != 8) {
      r.fail("field '" + std::string(names[i]) + "': float of size " + std::to_string(size));
    }
    for (std::size_t c = 0; c < count; ++c) {
      Field f;
      f.name = count == 1 ? std::string(names[i]) : std::string(names[i]) + "#" + std::to_string(c);
      f.kind = t == "F" ? 'f' : (t == "I" ? 'i' : 'u');
      f.size = int(size);
      f.offset = offset;
      offset += int(size);
      fields.push_back(std::move(f));
    }
  }
  if (mode == "ascii") return readAscii(r, fields, points, o, "point");
  if (mode == "binary") return readBinary(r, fields, points, 0, o);
  if (mode == "binary_compressed") r.fail("DATA binary_compressed is unsupported");
  r.fail("unknown DATA mode '" + mode + "'");
}

PointCloud readPointCloudFile(const std::filesystem::path& path, const CloudReadOptions& o) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PointCloudError(path.string(), "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  const std::string ext = path.extension().string();
  if (ext == ".ply" || ext == ".PLY") return parsePly(data, path.string(), o);
  if (ext == ".pcd" || ext == ".PCD") return parsePcd(data, path.string(), o);
  throw PointCloudError(path.string(), "unknown point-cloud extension (expected .ply or .pcd)");
}

}  // namespace morphnav::mapping
