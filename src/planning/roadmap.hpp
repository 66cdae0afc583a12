#pragma once
// The multi-modal roadmap (MM-PRM graph): ground nodes on drivable surfaces, air nodes in free
// space, and for every pair within the connection radius the energy cost of driving and of
// flying between them (infinity where that mode's motion is invalid). Stored as one CSR
// adjacency per mode with directed costs (flying up costs more than flying down): the search
// reads exactly these arrays, and a build writes each edge once.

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

/// What a roadmap was built for, as hashes (FNV-1a 64) of each part: a roadmap loaded for
/// another world would plan through its walls. 0 = not known (files before version 3).
struct RoadmapFingerprint {
  std::uint64_t world = 0;   ///< bounds, ground height, solids, recorded map files
  std::uint64_t map = 0;     ///< occupancy, costmap and distance-field resolutions
  std::uint64_t robot = 0;   ///< footprints, UAS radius, energy model figures, altitudes
  std::uint64_t params = 0;  ///< node counts, radius, seed, air heights
  bool known() const { return world || map || robot || params; }
  /// The parts that differ, as words ("world", "map resolution", ...), comma-separated.
  std::string differences(const RoadmapFingerprint& other) const;
};

class Roadmap {
 public:
  std::vector<RoadmapNode> nodes;
  double radius = 0.0;  ///< connection radius R the roadmap was built with
  RoadmapFingerprint fingerprint;

  /// One mode's graph as CSR: the edges out of node i are edges[offsets[i] .. offsets[i+1]),
  /// each with that mode's directed cost. Only valid edges are stored, so a search in one mode
  /// never walks the other mode's edges. Offsets may be shorter than nodes + 1 while nodes
  /// are being added (the missing nodes have no edges yet).
  struct ModeEdge {
    std::uint32_t to;
    float cost;
  };
  struct ModeAdjacency {
    std::vector<std::uint32_t> offsets{0};
    core::LargeVector<ModeEdge> edges;
    /// Lazy roadmaps (MmPrmParams::lazy_edges): one flag per edge, 1 while the edge's motion
    /// has not been validated. Empty when every edge is validated (eager roadmaps).
    std::vector<std::uint8_t> unchecked;
    bool isUnchecked(std::size_t edge) const { return !unchecked.empty() && unchecked[edge]; }
    std::size_t degree(std::size_t i) const {
      return i + 1 < offsets.size() ? offsets[i + 1] - offsets[i] : 0;
    }
    const ModeEdge* begin(std::size_t i) const { return edges.data() + offsets[i]; }
    const ModeEdge* end(std::size_t i) const { return begin(i) + degree(i); }
  };

  std::size_t size() const { return nodes.size(); }
  std::size_t countNodes(NodeKind kind) const;
  /// Number of undirected neighbour pairs with a valid edge in that mode (in a lazy roadmap:
  /// valid or not validated yet).
  std::size_t countEdges(bool ground_mode) const;
  /// Number of undirected pairs of that mode whose motion is not validated yet (lazy roadmaps).
  std::size_t countUnchecked(bool ground_mode) const;
  /// Whether a mode carries lazy flags (a lazy build's, until validateAllEdges()).
  bool hasLazyFlags() const { return !ground_.unchecked.empty() || !air_.unchecked.empty(); }
  /// Records the validation of the pair (i, j) in one mode, both directions: checked, and
  /// when invalid, dropped from the searches (its costs become kNoEdge). No-op when the pair
  /// has no edge in that mode.
  void setChecked(bool air, std::uint32_t i, std::uint32_t j, bool valid);
  /// Removes the edges setChecked() found invalid from the CSR arrays (keeping the order of
  /// the rest), and the unchecked flags once none is set.
  void dropInvalidEdges();
  /// Marks every edge of both modes as not validated (a roadmap of unknown origin, to be
  /// checked again with validateAllEdges()).
  void markAllUnchecked();

  /// The graph of one mode (the storage itself: no copy).
  const ModeAdjacency& adjacency(bool air) const { return air ? air_ : ground_; }
  /// Both modes' edges out of node i merged by target, sorted by `to` (kNoEdge for the mode a
  /// pair is invalid in). O(degree log degree): for repair and inspection, not for searches.
  std::vector<RoadmapEdge> edgesOf(std::size_t i) const;

  /// Builds both modes' CSR from directed (from, edge) pairs, all validated; sorts for
  /// determinism.
  void setEdges(std::vector<std::pair<std::uint32_t, RoadmapEdge>> directed);
  /// Takes ready per-mode CSR arrays (offsets.size() == size() + 1, offsets.back() ==
  /// edges.size(), targets < size(), `unchecked` empty or one per edge); throws
  /// std::invalid_argument otherwise.
  void setAdjacency(ModeAdjacency ground, ModeAdjacency air);

  /// Binary file (magic "MNRM", little-endian). Version 3 stores the fingerprint, then the two
  /// modes' CSR arrays as version 2 did; version-1 files (one combined edge list) and version-2
  /// files (no fingerprint) are still read. load() validates every field and
  /// throws RoadmapFileError for truncated, corrupt or foreign files. save() refuses (throws
  /// std::logic_error) a roadmap with lazy flags: validateAllEdges() first.
  void save(const std::filesystem::path& path) const;
  static Roadmap load(const std::filesystem::path& path);
  /// The same from a stream of `size` bytes; `name` is used in the messages.
  static Roadmap read(std::istream& in, std::uint64_t size, const std::string& name);

 private:
  ModeAdjacency ground_, air_;
};

}  // namespace morphnav::planning
