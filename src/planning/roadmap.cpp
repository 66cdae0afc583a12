#include "planning/roadmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

namespace morphnav::planning {
namespace {

constexpr char kMagic[4] = {'M', 'N', 'R', 'M'};
constexpr std::uint32_t kVersion = 1;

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

}  // namespace

std::size_t Roadmap::countNodes(NodeKind kind) const {
  return static_cast<std::size_t>(std::count_if(
      nodes.begin(), nodes.end(), [&](const RoadmapNode& n) { return n.kind == kind; }));
}

std::size_t Roadmap::countEdges(bool ground_mode) const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (const RoadmapEdge* e = begin(i); e != end(i); ++e) {
      if (e->to > i && std::isfinite(ground_mode ? e->ground_cost : e->air_cost)) ++n;
    }
  }
  return n;
}

void Roadmap::setEdges(std::vector<std::pair<std::uint32_t, RoadmapEdge>> directed) {
  std::sort(directed.begin(), directed.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second.to < b.second.to;
  });
  offsets.assign(nodes.size() + 1, 0);
  edges.clear();
  edges.reserve(directed.size());
  for (const auto& [from, e] : directed) {
    ++offsets[from + 1];
    edges.push_back(e);
  }
  for (std::size_t i = 0; i < nodes.size(); ++i)
    offsets[i + 1] += offsets[i];
  rebuildModeAdjacency();
}

void Roadmap::setCsr(std::vector<std::uint32_t> csr_offsets,
                     core::LargeVector<RoadmapEdge> csr_edges) {
  if (csr_offsets.size() != nodes.size() + 1 || csr_offsets.back() != csr_edges.size()) {
    throw std::invalid_argument("Roadmap::setCsr: offsets do not match the nodes and edges");
  }
  offsets = std::move(csr_offsets);
  edges = std::move(csr_edges);
  rebuildModeAdjacency();
}

void Roadmap::rebuildModeAdjacency() {
  // Two passes (count, then fill) so that each array is allocated once at its final size.
  for (bool air : {false, true}) {
    ModeAdjacency& m = air ? air_ : ground_;
    auto costOf = [air](const RoadmapEdge& e) { return air ? e.air_cost : e.ground_cost; };
    m.offsets.assign(nodes.size() + 1, 0);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      std::uint32_t count = 0;
      for (const RoadmapEdge* e = begin(i); e != end(i); ++e)
        count += std::isfinite(costOf(*e)) ? 1u : 0u;
      m.offsets[i + 1] = m.offsets[i] + count;
    }
    m.edges.resize(m.offsets.back());
    ModeEdge* out = m.edges.data();
    for (const RoadmapEdge& e : edges) {
      const float c = costOf(e);
      if (std::isfinite(c)) *out++ = {e.to, c};
    }
  }
}

void Roadmap::save(const std::filesystem::path& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw RoadmapFileError(path.string() + ": cannot write");
  out.write(kMagic, 4);
  put(out, kVersion);
  put(out, radius);
  put(out, static_cast<std::uint64_t>(nodes.size()));
  put(out, static_cast<std::uint64_t>(edges.size()));
  for (const auto& n : nodes) {
    put(out, n.position.x());
    put(out, n.position.y());
    put(out, n.position.z());
    put(out, static_cast<std::uint8_t>(n.kind));
    put(out, n.surface);
    put(out, static_cast<std::uint8_t>(n.landing));
  }
  for (std::uint32_t o : offsets)
    put(out, o);
  for (const auto& e : edges) {
    put(out, e.to);
    put(out, e.ground_cost);
    put(out, e.air_cost);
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
  if (version != kVersion) {
    throw RoadmapFileError(name + ": unsupported roadmap version " + std::to_string(version));
  }
  Roadmap r;
  r.radius = get<double>(in, name, "radius");
  const auto n_nodes = get<std::uint64_t>(in, name, "node count");
  const auto n_edges = get<std::uint64_t>(in, name, "edge count");
  // Bound the counts by the file size before allocating anything.
  const std::uint64_t need = 4 + 4 + 8 + 16 + n_nodes * 30 + (n_nodes + 1) * 4 + n_edges * 12;
  if (!std::isfinite(r.radius) || r.radius < 0 || n_nodes > (1u << 26) || n_edges > (1ull << 32) ||
      need != size) {
    throw RoadmapFileError(name + ": corrupt header (counts do not match the file size)");
  }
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
  r.offsets.resize(n_nodes + 1);
  for (auto& o : r.offsets)
    o = get<std::uint32_t>(in, name, "offsets");
  if (r.offsets.front() != 0 || r.offsets.back() != n_edges ||
      !std::is_sorted(r.offsets.begin(), r.offsets.end())) {
    throw RoadmapFileError(name + ": corrupt adjacency offsets");
  }
  r.edges.resize(n_edges);
  for (auto& e : r.edges) {
    e.to = get<std::uint32_t>(in, name, "edge");
    e.ground_cost = get<float>(in, name, "edge");
    e.air_cost = get<float>(in, name, "edge");
    if (e.to >= n_nodes || std::isnan(e.ground_cost) || std::isnan(e.air_cost) ||
        e.ground_cost < 0 || e.air_cost < 0) {
      throw RoadmapFileError(name + ": corrupt edge record");
    }
  }
  r.rebuildModeAdjacency();
  return r;
}

}  // namespace morphnav::planning
