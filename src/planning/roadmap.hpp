#pragma once
// The multi-modal roadmap (MM-PRM graph): ground nodes on drivable surfaces, air nodes in free
// space, and for every pair within the connection radius the energy cost of driving and of
// flying between them (infinity where that mode's motion is invalid). Stored as CSR adjacency
// with directed costs (flying up costs more than flying down).

#include <cstdint>
#include <filesystem>
#include <istream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/huge_page_allocator.hpp"

namespace morphnav::planning {

inline constexpr float kNoEdge = std::numeric_limits<float>::infinity();

enum class NodeKind : std::uint8_t { kGround = 0, kAir = 1 };

struct RoadmapNode {
  core::Vec3 position = core::Vec3::Zero();  ///< ground nodes: z = surface height
  NodeKind kind = NodeKind::kAir;
  std::int32_t surface = -1;  ///< drivable-surface id for ground nodes
  bool landing = false;       ///< ground node where the UAS may land / take off
};

struct RoadmapEdge {
  std::uint32_t to = 0;
  float ground_cost = kNoEdge;  ///< C_g from the source node to `to` (J)
  float air_cost = kNoEdge;     ///< C_f from the source node to `to` (J), incl. take-off / landing
};

/// A roadmap file could not be read (names the file and the reason).
class RoadmapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Roadmap {
 public:
  std::vector<RoadmapNode> nodes;
  /// CSR: edges of node i are edges[offsets[i] .. offsets[i+1]).
  std::vector<std::uint32_t> offsets{0};
  core::LargeVector<RoadmapEdge> edges;
  double radius = 0.0;  ///< connection radius R the roadmap was built with

  std::size_t size() const { return nodes.size(); }
  std::size_t countNodes(NodeKind kind) const;
  /// Number of undirected neighbour pairs with a valid edge in that mode.
  std::size_t countEdges(bool ground_mode) const;
  const RoadmapEdge* begin(std::size_t i) const { return edges.data() + offsets[i]; }
  const RoadmapEdge* end(std::size_t i) const { return edges.data() + offsets[i + 1]; }

  /// Builds the CSR arrays from directed (from, edge) pairs; sorts for determinism.
  void setEdges(std::vector<std::pair<std::uint32_t, RoadmapEdge>> directed);
  /// Takes ready CSR arrays (offsets.size() == size() + 1, offsets.back() == edges.size()).
  void setCsr(std::vector<std::uint32_t> csr_offsets, core::LargeVector<RoadmapEdge> csr_edges);

  /// Per-mode adjacency derived from `edges` (only the valid edges of that mode), so a search
  /// in one mode never walks the other mode's edges. Rebuilt by setEdges() and load().
  struct ModeEdge {
    std::uint32_t to;
    float cost;
  };
  struct ModeAdjacency {
    std::vector<std::uint32_t> offsets{0};
    core::LargeVector<ModeEdge> edges;
  };
  const ModeAdjacency& adjacency(bool air) const { return air ? air_ : ground_; }
  void rebuildModeAdjacency();

 private:
  ModeAdjacency ground_, air_;

 public:
  /// Binary file (magic "MNRM", version 1, little-endian). load() validates every field and
  /// throws RoadmapFileError for truncated, corrupt or foreign files.
  void save(const std::filesystem::path& path) const;
  static Roadmap load(const std::filesystem::path& path);
  /// The same from a stream of `size` bytes; `name` is used in the messages.
  static Roadmap read(std::istream& in, std::uint64_t size, const std::string& name);
};

}  // namespace morphnav::planning
