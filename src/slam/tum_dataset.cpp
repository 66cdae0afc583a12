// TUM text formats: list files, trajectories, IMU, camera.yaml, and association by timestamp.
#include "slam/tum_dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "core/config.hpp"

namespace morphnav::slam {

namespace {
std::string datasetMessage(const std::string& file, int line, const std::string& problem) {
  std::string out = file;
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ").append(problem);
  return out;
}
}  // namespace

DatasetError::DatasetError(std::string file, int line, std::string problem)
    : std::runtime_error(datasetMessage(file, line, problem)),
      file_(std::move(file)),
      line_(line),
      problem_(std::move(problem)) {}

namespace {

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i]))
      ++i;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i]))
      ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// Calls f(line_number, fields) for every line that is not blank or a "#" comment.
template <typename F>
void forEachDataLine(std::string_view text, const std::string& source, F&& f) {
  int number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++number;
    if (line.size() > kMaxTumLineLength) {
      throw DatasetError(source, number,
                         "line is " + std::to_string(line.size()) + " characters long (at most " +
                             std::to_string(kMaxTumLineLength) + ")");
    }
    if (line.find('\0') != std::string_view::npos)
      throw DatasetError(source, number, "line contains a NUL byte");
    const auto fields = splitFields(line);
    if (fields.empty() || fields.front().front() == '#') continue;
    f(number, fields);
  }
}

std::string quoted(std::string_view s) {
  constexpr std::size_t kMax = 40;  // keep messages short for garbage input
  std::string out(s.substr(0, kMax));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return "'" + out + (s.size() > kMax ? "...'" : "'");
}

double parseNumber(std::string_view token, const std::string& source, int line, const char* what) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size()) {
    throw DatasetError(source, line, std::string(what) + ": " + quoted(token) + " is not a number");
  }
  if (!std::isfinite(v)) {
    throw DatasetError(source, line,
                       std::string(what) + ": " + quoted(token) + " is not a finite number");
  }
  return v;
}

// Parses the timestamp field and checks it is >= 0 and after `previous` (NaN: first line).
double parseStamp(std::string_view token, double previous, const std::string& source, int line) {
  const double t = parseNumber(token, source, line, "timestamp");
  if (t < 0.0) throw DatasetError(source, line, "timestamp " + quoted(token) + " is negative");
  if (!std::isnan(previous)) {
    char buf[96];
    if (t == previous) {
      std::snprintf(buf, sizeof buf, "duplicate timestamp %.9f", t);
      throw DatasetError(source, line, buf);
    }
    if (t < previous) {
      std::snprintf(buf, sizeof buf,
                    "timestamps are not sorted: %.9f comes after %.9f (expected increasing)", t,
                    previous);
      throw DatasetError(source, line, buf);
    }
  }
  return t;
}

void expectFields(const std::vector<std::string_view>& fields, std::size_t n, const char* form,
                  const std::string& source, int line) {
  if (fields.size() != n) {
    throw DatasetError(source, line,
                       "expected " + std::to_string(n) + " fields '" + form + "', got " +
                           std::to_string(fields.size()));
  }
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::vector<TumListEntry> parseTumList(std::string_view text, const std::string& source) {
  std::vector<TumListEntry> out;
  double previous = kNan;
  forEachDataLine(text, source, [&](int line, const std::vector<std::string_view>& f) {
    expectFields(f, 2, "timestamp path", source, line);
    const double t = parseStamp(f[0], previous, source, line);
    const std::filesystem::path p{std::string(f[1])};
    if (p.is_absolute()) {
      throw DatasetError(source, line,
                         "path " + quoted(f[1]) + " must be relative to the sequence directory");
    }
    out.push_back({t, std::string(f[1])});
    previous = t;
  });
  return out;
}

Trajectory parseTumTrajectory(std::string_view text, const std::string& source) {
  Trajectory out;
  double previous = kNan;
  forEachDataLine(text, source, [&](int line, const std::vector<std::string_view>& f) {
    expectFields(f, 8, "timestamp tx ty tz qx qy qz qw", source, line);
    const double t = parseStamp(f[0], previous, source, line);
    double v[7];
    static const char* kNames[7] = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    for (int i = 0; i < 7; ++i)
      v[i] = parseNumber(f[i + 1], source, line, kNames[i]);
    core::Quat q(v[6], v[3], v[4], v[5]);  // Eigen: (w, x, y, z)
    const double norm = q.norm();
    if (!(norm > 1e-6) || !std::isfinite(norm))
      throw DatasetError(source, line, "quaternion (qx qy qz qw) has zero length");
    q.coeffs() /= norm;
    out.push_back({t, core::Pose3{core::Vec3(v[0], v[1], v[2]), q}});
    previous = t;
  });
  return out;
}

std::string formatTumTrajectory(const Trajectory& trajectory) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char buf[256];
  for (const StampedPose& s : trajectory) {
    const auto& p = s.pose.position;
    const auto& q = s.pose.orientation;
    std::snprintf(buf, sizeof buf, "%.9f %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", s.stamp_s, p.x(),
                  p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
    out += buf;
  }
  return out;
}

std::vector<ImuMeasurement> parseImu(std::string_view text, const std::string& source,
                                     ImuFileKind kind) {
  const bool gyro = kind == ImuFileKind::kImu;
  const std::size_t n = gyro ? 7 : 4;
  const char* form = gyro ? "timestamp ax ay az gx gy gz" : "timestamp ax ay az";
  static const char* kNames[6] = {"ax", "ay", "az", "gx", "gy", "gz"};
  std::vector<ImuMeasurement> out;
  double previous = kNan;
  forEachDataLine(text, source, [&](int line, const std::vector<std::string_view>& f) {
    expectFields(f, n, form, source, line);
    ImuMeasurement m;
    m.stamp_s = parseStamp(f[0], previous, source, line);
    double v[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t i = 1; i < n; ++i)
      v[i - 1] = parseNumber(f[i], source, line, kNames[i - 1]);
    m.accel = core::Vec3(v[0], v[1], v[2]);
    m.gyro = core::Vec3(v[3], v[4], v[5]);
    out.push_back(m);
    previous = m.stamp_s;
  });
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> associateStamps(const std::vector<double>& a,
                                                                 const std::vector<double>& b,
                                                                 double max_dt) {
  constexpr double kSlack = 1e-9;  // so that 1.00 and 1.02 pair at max_dt = 0.02
  const double limit = max_dt + kSlack;
  // Candidates from a window over b sorted by stamp (O((n + m) log m + candidates)).
  std::vector<std::size_t> bo(b.size());
  std::iota(bo.begin(), bo.end(), 0);
  std::sort(bo.begin(), bo.end(), [&](std::size_t i, std::size_t j) { return b[i] < b[j]; });
  struct Candidate {
    double dt;
    std::size_t ia, ib;
  };
  std::vector<Candidate> cand;
  for (std::size_t ia = 0; ia < a.size(); ++ia) {
    if (!std::isfinite(a[ia])) continue;
    auto it = std::lower_bound(bo.begin(), bo.end(), a[ia] - limit,
                               [&](std::size_t j, double v) { return b[j] < v; });
    for (; it != bo.end() && b[*it] <= a[ia] + limit; ++it) {
      const double dt = std::abs(a[ia] - b[*it]);
      if (dt <= limit) cand.push_back({dt, ia, *it});
    }
  }
  std::sort(cand.begin(), cand.end(), [&](const Candidate& x, const Candidate& y) {
    if (x.dt != y.dt) return x.dt < y.dt;
    if (a[x.ia] != a[y.ia]) return a[x.ia] < a[y.ia];
    return b[x.ib] < b[y.ib];
  });
  std::vector<char> used_a(a.size(), 0), used_b(b.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const Candidate& c : cand) {
    if (used_a[c.ia] || used_b[c.ib]) continue;
    used_a[c.ia] = used_b[c.ib] = 1;
    out.emplace_back(c.ia, c.ib);
  }
  std::sort(out.begin(), out.end(), [&](const auto& x, const auto& y) {
    return a[x.first] != a[y.first] ? a[x.first] < a[y.first] : x.first < y.first;
  });
  return out;
}

TumCameraInfo parseCameraYaml(std::string_view text, const std::string& source) {
  using core::Range;
  try {
    const auto root = core::ConfigNode::loadString(text, source);
    TumCameraInfo info;
    auto& k = info.model.intrinsics;
    const auto cam = root.child("camera");
    k.width = static_cast<int>(cam.integer("width", 1, 16384));
    k.height = static_cast<int>(cam.integer("height", 1, 16384));
    k.fx = cam.number("fx", Range::positive());
    k.fy = cam.number("fy", Range::positive());
    k.cx = cam.number("cx", Range::any());
    k.cy = cam.number("cy", Range::any());
    info.rate_hz = cam.number("rate_hz", 0.0, Range::nonNegative());
    cam.finish();
    if (auto d = root.optionalChild("depth")) {
      info.depth_factor = d->number("factor", info.depth_factor, Range::positive());
      auto& dm = info.model.depth;
      dm.min_m = d->number("min_m", dm.min_m, Range::nonNegative());
      dm.max_m = d->number("max_m", dm.max_m, Range::positive());
      dm.noise_coeff = d->number("noise_coeff", dm.noise_coeff, Range::nonNegative());
      if (dm.max_m <= dm.min_m) d->fail("max_m", "must exceed min_m");
      d->finish();
    }
    if (auto b = root.optionalChild("body_to_camera")) {
      const auto t = b->numbers("translation_m", 3);
      const auto q = b->numbers("rotation_xyzw", 4);
      core::Quat rot(q[3], q[0], q[1], q[2]);
      if (!(rot.norm() > 1e-6)) b->fail("rotation_xyzw", "quaternion has zero length");
      info.model.body_to_camera = {core::Vec3(t[0], t[1], t[2]), rot.normalized()};
      b->finish();
    }
    root.finish();
    return info;
  } catch (const core::ConfigError& e) {
    const std::string key = e.keyPath().empty() ? "" : "'" + e.keyPath() + "': ";
    throw DatasetError(e.file(), e.line(), key + e.problem());
  }
}

std::string formatCameraYaml(const TumCameraInfo& c) {
  const auto& k = c.model.intrinsics;
  const auto& d = c.model.depth;
  const auto& t = c.model.body_to_camera.position;
  const auto& q = c.model.body_to_camera.orientation;
  char buf[1536];
  std::snprintf(buf, sizeof buf,
                "# morphnav camera description of a TUM-format sequence (src/slam/README.md).\n"
                "# Intrinsics in the OpenCV convention (pixel (u, v) centre at (u, v)).\n"
                "camera:\n  width: %d\n  height: %d\n  fx: %.17g\n  fy: %.17g\n  cx: %.17g\n"
                "  cy: %.17g\n  rate_hz: %.17g\n"
                "depth:               # PNG value = metres x factor; sigma(z) = noise_coeff z^2\n"
                "  factor: %.17g\n  min_m: %.17g\n  max_m: %.17g\n  noise_coeff: %.17g\n"
                "body_to_camera:      # optical frame (x right, y down, z forward) in body FLU\n"
                "  translation_m: [%.17g, %.17g, %.17g]\n"
                "  rotation_xyzw: [%.17g, %.17g, %.17g, %.17g]\n",
                k.width, k.height, k.fx, k.fy, k.cx, k.cy, c.rate_hz, c.depth_factor, d.min_m,
                d.max_m, d.noise_coeff, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

}  // namespace morphnav::slam
