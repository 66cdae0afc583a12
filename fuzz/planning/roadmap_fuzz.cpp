// Fuzzes the roadmap file reader: any input must load into a consistent roadmap or throw
// planning::RoadmapFileError, nothing else.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "planning/roadmap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto r = morphnav::planning::Roadmap::read(in, size, "fuzz.mnrm");
    // What load() accepted must be safe to walk.
    for (bool air : {false, true}) {
      const auto& adj = r.adjacency(air);
      if (adj.offsets.size() != r.size() + 1 || adj.offsets.back() != adj.edges.size())
        std::abort();
      for (const auto& e : adj.edges) {
        if (e.to >= r.size()) std::abort();
      }
    }
    (void)r.countEdges(true);
  } catch (const morphnav::planning::RoadmapFileError&) {
    // expected for invalid input
  }
  return 0;
}
