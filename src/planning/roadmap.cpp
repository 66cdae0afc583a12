#include "planning/roadmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

namespace morphnav::planning {
namespace {

constexpr char kMagic[4] = {'M', 'N', 'R', 'M'};
constexpr std::uint32_t kVersion = 3;
constexpr std::uint64_t kNodeRecordBytes = 30;  // 3 x f64, u8 kind, i32 surface, u8 flags

template <typename T>
void put(std::ofstream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <typename T>
T get(std::istream& in, const std::string& name, const char* what) {
  T v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof(T))) {
    throw RoadmapFileError(name + ": truncated file (while reading " + what + ")");
  }
  return v;
}

// A packed array of trivially copyable records (the file is little-endian, as is every host
// we build for).
template <typename T>
void getArray(std::istream& in, T* data, std::size_t count, const std::string& name,
              const char* what) {
  if (count > 0 &&
      !in.read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(count * sizeof(T)))) {
    throw RoadmapFileError(name + ": truncated file (while reading " + what + ")");
  }
}

void checkOffsets(const std::vector<std::uint32_t>& offsets, std::uint64_t edges,
                  const std::string& name) {
  if (offsets.front() != 0 || offsets.back() != edges ||
      !std::is_sorted(offsets.begin(), offsets.end())) {
    throw RoadmapFileError(name + ": corrupt adjacency offsets");
  }
}

// One mode's CSR of `n_edges` edges over `n_nodes` nodes; costs must be finite (only valid
// edges are stored).
Roadmap::ModeAdjacency readAdjacency(std::istream& in, std::uint64_t n_nodes, std::uint64_t n_edges,
                                     const std::string& name, const char* mode) {
  Roadmap::ModeAdjacency m;
  m.offsets.resize(n_nodes + 1);
  getArray(in, m.offsets.data(), m.offsets.size(), name, "offsets");
  checkOffsets(m.offsets, n_edges, name);
  static_assert(sizeof(Roadmap::ModeEdge) == 8, "ModeEdge is stored packed");
  m.edges.resize(n_edges);
  getArray(in, m.edges.data(), m.edges.size(), name, "edges");
  for (const auto& e : m.edges) {
    if (e.to >= n_nodes || !std::isfinite(e.cost) || e.cost < 0) {
      throw RoadmapFileError(name + ": corrupt " + mode + " edge record");
    }
  }
  return m;
}

// Version 1: one edge list with both modes' costs (infinity where a mode is invalid).
void readCombinedEdges(std::istream& in, std::uint64_t n_edges, const std::string& name,
                       Roadmap& r) {
  std::vector<std::uint32_t> offsets(r.size() + 1);
  getArray(in, offsets.data(), offsets.size(), name, "offsets");
  checkOffsets(offsets, n_edges, name);
  std::vector<std::pair<std::uint32_t, RoadmapEdge>> directed;
  directed.reserve(n_edges);
  std::uint32_t from = 0;
  for (std::uint64_t k = 0; k < n_edges; ++k) {
    while (offsets[from + 1] <= k)
      ++from;
    RoadmapEdge e;
    e.to = get<std::uint32_t>(in, name, "edge");
    e.ground_cost = get<float>(in, name, "edge");
    e.air_cost = get<float>(in, name, "edge");
    if (e.to >= r.size() || std::isnan(e.ground_cost) || std::isnan(e.air_cost) ||
        e.ground_cost < 0 || e.air_cost < 0) {
      throw RoadmapFileError(name + ": corrupt edge record");
    }
    directed.emplace_back(from, e);
  }
  r.setEdges(std::move(directed));
}

}  // namespace

std::size_t Roadmap::countNodes(NodeKind kind) const {
  return static_cast<std::size_t>(std::count_if(
      nodes.begin(), nodes.end(), [&](const RoadmapNode& n) { return n.kind == kind; }));
}

std::size_t Roadmap::countEdges(bool ground_mode) const {
  const ModeAdjacency& m = adjacency(!ground_mode);
  std::size_t n = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (const ModeEdge* e = m.begin(i); e != m.end(i); ++e)
      n += e->to > i && e->cost != kNoEdge ? 1u : 0u;
  }
  return n;
}

std::vector<RoadmapEdge> Roadmap::edgesOf(std::size_t i) const {
  std::vector<RoadmapEdge> out;
  for (const ModeEdge* e = ground_.begin(i); e != ground_.end(i); ++e)
    out.push_back({e->to, e->cost, kNoEdge});
  for (const ModeEdge* e = air_.begin(i); e != air_.end(i); ++e)
    out.push_back({e->to, kNoEdge, e->cost});
  std::sort(out.begin(), out.end(), [](const RoadmapEdge& a, const RoadmapEdge& b) {
    return a.to != b.to ? a.to < b.to : std::isfinite(a.ground_cost) > std::isfinite(b.ground_cost);
  });
  // A pair valid in both modes is one ground and one air entry: merge them.
  std::size_t kept = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (kept > 0 && out[kept - 1].to == out[k].to) {
      out[kept - 1].air_cost = out[k].air_cost;
    } else {
      out[kept++] = out[k];
    }
  }
  out.resize(kept);
  return out;
}

std::size_t Roadmap::countUnchecked(bool ground_mode) const {
  const ModeAdjacency& m = adjacency(!ground_mode);
  if (m.unchecked.empty()) return 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (std::size_t e = m.offsets[i]; e < m.offsets[i] + m.degree(i); ++e)
      n += m.unchecked[e] != 0 && m.edges[e].to > i ? 1u : 0u;
  }
  return n;
}

void Roadmap::setChecked(bool air, std::uint32_t i, std::uint32_t j, bool valid) {
  ModeAdjacency& m = air ? air_ : ground_;
  auto mark = [&](std::uint32_t from, std::uint32_t to) {
    for (std::size_t e = m.offsets[from]; e < m.offsets[from] + m.degree(from); ++e) {
      if (m.edges[e].to != to) continue;
      if (!m.unchecked.empty()) m.unchecked[e] = 0;
      if (!valid) m.edges[e].cost = kNoEdge;
      return;
    }
  };
  mark(i, j);
  mark(j, i);
}

void Roadmap::dropInvalidEdges() {
  for (ModeAdjacency* m : {&ground_, &air_}) {
    std::size_t kept = 0;
    bool any_unchecked = false;
    std::uint32_t row_start = 0;
    for (std::size_t i = 0; i + 1 < m->offsets.size(); ++i) {
      const std::uint32_t row_end = m->offsets[i + 1];
      for (std::uint32_t e = row_start; e < row_end; ++e) {
        if (m->edges[e].cost == kNoEdge) continue;
        if (!m->unchecked.empty()) {
          m->unchecked[kept] = m->unchecked[e];
          any_unchecked = any_unchecked || m->unchecked[e] != 0;
        }
        m->edges[kept++] = m->edges[e];
      }
      row_start = row_end;
      m->offsets[i + 1] = static_cast<std::uint32_t>(kept);
    }
    m->edges.resize(kept);
    m->unchecked.resize(any_unchecked ? kept : 0);
  }
}

void Roadmap::setEdges(std::vector<std::pair<std::uint32_t, RoadmapEdge>> directed) {
  std::sort(directed.begin(), directed.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second.to < b.second.to;
  });
  for (bool air : {false, true}) {
    ModeAdjacency& m = air ? air_ : ground_;
    m.offsets.assign(nodes.size() + 1, 0);
    m.edges.clear();
    m.unchecked.clear();
    for (const auto& [from, e] : directed) {
      const float c = air ? e.air_cost : e.ground_cost;
      if (!std::isfinite(c)) continue;
      ++m.offsets[from + 1];
      m.edges.push_back({e.to, c});
    }
    for (std::size_t i = 0; i < nodes.size(); ++i)
      m.offsets[i + 1] += m.offsets[i];
  }
}

void Roadmap::setAdjacency(ModeAdjacency ground, ModeAdjacency air) {
  for (const ModeAdjacency* m : {&ground, &air}) {
    if (m->offsets.size() != nodes.size() + 1 || m->offsets.back() != m->edges.size()) {
      throw std::invalid_argument("Roadmap::setAdjacency: offsets do not match nodes and edges");
    }
    if (!m->unchecked.empty() && m->unchecked.size() != m->edges.size()) {
      throw std::invalid_argument("Roadmap::setAdjacency: unchecked flags do not match the edges");
    }
  }
  ground_ = std::move(ground);
  air_ = std::move(air);
}

std::string RoadmapFingerprint::differences(const RoadmapFingerprint& o) const {
  std::string out;
  const auto add = [&](bool differ, const char* what) {
    if (differ) out += (out.empty() ? "" : ", ") + std::string(what);
  };
  add(world != o.world, "world");
  add(map != o.map, "map resolution");
  add(robot != o.robot, "robot profile");
  add(params != o.params, "roadmap parameters");
  return out;
}

void Roadmap::markAllUnchecked() {
  for (ModeAdjacency* m : {&ground_, &air_})
    m->unchecked.assign(m->edges.size(), 1);
}

void Roadmap::save(const std::filesystem::path& path) const {
  // Flags also mean edges may be marked invalid in place (kNoEdge), which load() rejects.
  if (hasLazyFlags()) {
    const std::size_t unchecked = countUnchecked(true) + countUnchecked(false);
    throw std::logic_error("Roadmap::save: a lazy roadmap (" + std::to_string(unchecked) +
                           " pairs not validated yet): validateAllEdges() first");
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw RoadmapFileError(path.string() + ": cannot write");
  // Nodes without edges yet (a partly built roadmap) are written with empty rows.
  ModeAdjacency modes[2] = {ground_, air_};
  for (ModeAdjacency& m : modes)
    m.offsets.resize(nodes.size() + 1, m.offsets.back());
  out.write(kMagic, 4);
  put(out, kVersion);
  for (const std::uint64_t h :
       {fingerprint.world, fingerprint.map, fingerprint.robot, fingerprint.params})
    put(out, h);
  put(out, radius);
  put(out, static_cast<std::uint64_t>(nodes.size()));
  put(out, static_cast<std::uint64_t>(modes[0].edges.size()));
  put(out, static_cast<std::uint64_t>(modes[1].edges.size()));
  for (const auto& n : nodes) {
    put(out, n.position.x());
    put(out, n.position.y());
    put(out, n.position.z());
    put(out, static_cast<std::uint8_t>(n.kind));
    put(out, n.surface);
    put(out, static_cast<std::uint8_t>(n.landing));
  }
  for (const ModeAdjacency& m : modes) {
    out.write(reinterpret_cast<const char*>(m.offsets.data()),
              static_cast<std::streamsize>(m.offsets.size() * sizeof(std::uint32_t)));
    out.write(reinterpret_cast<const char*>(m.edges.data()),
              static_cast<std::streamsize>(m.edges.size() * sizeof(ModeEdge)));
  }
  if (!out) throw RoadmapFileError(path.string() + ": write error");
}

Roadmap Roadmap::load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RoadmapFileError(path.string() + ": cannot open");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw RoadmapFileError(path.string() + ": cannot read its size");
  return read(in, size, path.string());
}

Roadmap Roadmap::read(std::istream& in, std::uint64_t size, const std::string& name) {
  char magic[4] = {};
  if (!in.read(magic, 4) || std::memcmp(magic, kMagic, 4) != 0) {
    throw RoadmapFileError(name + ": not a morphnav roadmap (bad magic)");
  }
  const auto version = get<std::uint32_t>(in, name, "version");
  if (version < 1 || version > kVersion) {
    throw RoadmapFileError(name + ": unsupported roadmap version " + std::to_string(version));
  }
  Roadmap r;
  if (version >= 3) {
    r.fingerprint.world = get<std::uint64_t>(in, name, "fingerprint");
    r.fingerprint.map = get<std::uint64_t>(in, name, "fingerprint");
    r.fingerprint.robot = get<std::uint64_t>(in, name, "fingerprint");
    r.fingerprint.params = get<std::uint64_t>(in, name, "fingerprint");
  }
  r.radius = get<double>(in, name, "radius");
  const auto n_nodes = get<std::uint64_t>(in, name, "node count");
  // Version 1: one combined edge count; version 2: ground, then air.
  const auto n_first = get<std::uint64_t>(in, name, "edge count");
  const auto n_second = version == 1 ? 0 : get<std::uint64_t>(in, name, "edge count");
  // Bound the counts by the file size before allocating anything.
  constexpr std::uint64_t kMaxNodes = 1u << 26, kMaxEdges = 1ull << 32;
  bool sane = std::isfinite(r.radius) && r.radius >= 0 && n_nodes <= kMaxNodes &&
              n_first <= kMaxEdges && n_second <= kMaxEdges;
  if (sane) {
    const std::uint64_t need =
        version == 1
            ? 4 + 4 + 8 + 16 + n_nodes * kNodeRecordBytes + (n_nodes + 1) * 4 + n_first * 12
            : (version >= 3 ? 32 : 0) + 4 + 4 + 8 + 24 + n_nodes * kNodeRecordBytes +
                  2 * (n_nodes + 1) * 4 + (n_first + n_second) * sizeof(ModeEdge);
    sane = need == size;
  }
  if (!sane) throw RoadmapFileError(name + ": corrupt header (counts do not match the file size)");
  r.nodes.resize(n_nodes);
  for (auto& n : r.nodes) {
    const double x = get<double>(in, name, "node"), y = get<double>(in, name, "node"),
                 z = get<double>(in, name, "node");
    const auto kind = get<std::uint8_t>(in, name, "node kind");
    n.surface = get<std::int32_t>(in, name, "node surface");
    n.landing = get<std::uint8_t>(in, name, "node flags") != 0;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || kind > 1) {
      throw RoadmapFileError(name + ": corrupt node record");
    }
    n.position = {x, y, z};
    n.kind = static_cast<NodeKind>(kind);
  }
  if (version == 1) {
    readCombinedEdges(in, n_first, name, r);
  } else {
    r.ground_ = readAdjacency(in, n_nodes, n_first, name, "ground");
    r.air_ = readAdjacency(in, n_nodes, n_second, name, "air");
  }
  return r;
}

}  // namespace morphnav::planning
