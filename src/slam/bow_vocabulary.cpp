#include "slam/bow_vocabulary.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

namespace morphnav::slam {
namespace {

using Descriptor = BowVocabulary::Descriptor;
using Node = BowVocabulary::Node;

// The hot loops get a POPCNT clone chosen at load time (ifunc): a default x86-64 build has no
// popcount instruction and its bit-trick fallback is several times slower.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__POPCNT__)
#define MORPHNAV_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define MORPHNAV_POPCNT_CLONES
#endif

[[gnu::always_inline]] inline int hamming(const Descriptor& a, const Descriptor& b) {
  return std::popcount(a[0] ^ b[0]) + std::popcount(a[1] ^ b[1]) + std::popcount(a[2] ^ b[2]) +
         std::popcount(a[3] ^ b[3]);
}

// xoshiro256** seeded by splitmix64: the same stream on every compiler and standard library,
// so a seed gives the same vocabulary everywhere (std::*_distribution does not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& s : s_) {
      seed += 0x9e3779b97f4a7c15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      s = z ^ (z >> 31);
    }
  }
  std::uint64_t next() {
    const std::uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = std::rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, n), n > 0, without modulo bias (rejection).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t threshold = (0 - n) % n;
    for (;;) {
      const std::uint64_t x = next();
      if (x >= threshold) return x % n;
    }
  }

 private:
  std::uint64_t s_[4];
};

class Trainer {
 public:
  Trainer(const std::vector<Descriptor>& data, const VocabularyParams& p, std::vector<Node>& nodes,
          std::vector<std::uint32_t>& leaves)
      : data_(data), p_(p), rng_(p.seed), nodes_(nodes), leaves_(leaves) {}

  void build(std::uint32_t node, const std::vector<std::uint32_t>& members) {
    if (static_cast<int>(nodes_[node].depth) >= p_.levels || !cluster(members)) {
      makeLeaf(node);
      return;
    }
    const auto first = static_cast<std::uint32_t>(nodes_.size());
    const auto depth = nodes_[node].depth + 1;
    for (const auto& c : centers_) {
      Node child;
      child.centroid = c;
      child.parent = node;
      child.depth = depth;
      nodes_.push_back(child);
    }
    nodes_[node].first_child = first;
    nodes_[node].num_children = static_cast<std::uint32_t>(centers_.size());
    // centers_/assign_ are scratch reused by the recursion: take the partition out first.
    std::vector<std::vector<std::uint32_t>> groups(centers_.size());
    for (std::size_t i = 0; i < members.size(); ++i)
      groups[assign_[i]].push_back(members[i]);
    for (std::size_t c = 0; c < groups.size(); ++c) {
      build(first + static_cast<std::uint32_t>(c), groups[c]);
      std::vector<std::uint32_t>().swap(groups[c]);
    }
  }

 private:
  void makeLeaf(std::uint32_t node) {
    nodes_[node].word = static_cast<std::uint32_t>(leaves_.size());
    leaves_.push_back(node);
  }

  // k-majority (k-medians in Hamming space) with k-means++ seeding. Returns false when the
  // members cannot be split (all identical), i.e. the node is a leaf.
  bool cluster(const std::vector<std::uint32_t>& members) {
    const std::size_t n = members.size();
    centers_.clear();
    if (n <= 1) return false;
    centers_.push_back(data_[members[rng_.below(n)]]);
    dist_.assign(n, std::numeric_limits<int>::max());
    lowerDistances(members, centers_[0]);
    while (static_cast<int>(centers_.size()) < p_.branching) {
      std::uint64_t total = 0;
      for (int d : dist_)
        total += static_cast<std::uint64_t>(d) * d;
      if (total == 0) break;  // every member equals a centre: fewer distinct values than k
      const std::uint64_t r = rng_.below(total);
      std::uint64_t acc = 0;
      std::size_t pick = 0;
      for (; pick < n; ++pick) {
        acc += static_cast<std::uint64_t>(dist_[pick]) * dist_[pick];
        if (acc > r) break;
      }
      centers_.push_back(data_[members[pick]]);
      lowerDistances(members, centers_.back());
    }
    if (centers_.size() <= 1) return false;

    assignAll(members);
    for (int it = 0; it < p_.max_iterations; ++it) {
      updateCenters(members);
      previous_ = assign_;
      assignAll(members);
      if (assign_ == previous_) break;
    }
    return centers_.size() > 1;
  }

  MORPHNAV_POPCNT_CLONES void lowerDistances(const std::vector<std::uint32_t>& members,
                                             const Descriptor& center) {
    for (std::size_t i = 0; i < members.size(); ++i)
      dist_[i] = std::min(dist_[i], hamming(data_[members[i]], center));
  }

  // Nearest centre per member (ties to the lower index); empty clusters are dropped.
  MORPHNAV_POPCNT_CLONES void assignAll(const std::vector<std::uint32_t>& members) {
    assign_.resize(members.size());
    std::vector<std::uint32_t> count(centers_.size(), 0);
    for (std::size_t i = 0; i < members.size(); ++i) {
      const Descriptor& d = data_[members[i]];
      int best = std::numeric_limits<int>::max();
      std::uint32_t best_c = 0;
      for (std::size_t c = 0; c < centers_.size(); ++c) {
        const int h = hamming(d, centers_[c]);
        if (h < best) {
          best = h;
          best_c = static_cast<std::uint32_t>(c);
        }
      }
      assign_[i] = best_c;
      ++count[best_c];
    }
    if (std::find(count.begin(), count.end(), 0u) == count.end()) return;
    // An empty centre was nobody's argmin, so removing it keeps every assignment.
    std::vector<std::uint32_t> remap(centers_.size());
    std::size_t kept = 0;
    for (std::size_t c = 0; c < centers_.size(); ++c) {
      remap[c] = static_cast<std::uint32_t>(kept);
      if (count[c] > 0) centers_[kept++] = centers_[c];
    }
    centers_.resize(kept);
    for (auto& a : assign_)
      a = remap[a];
  }

  // Bitwise majority per cluster. Bits are counted 8 at a time in the byte lanes of 64-bit
  // accumulators (lane j of acc[w][b] counts bit 8j + b of word w), flushed before a lane can
  // overflow: 8 shift-mask-adds per 64 bits instead of 64.
  void updateCenters(const std::vector<std::uint32_t>& members) {
    constexpr std::uint64_t kLanes = 0x0101010101010101ull;
    const std::size_t k = centers_.size();
    bit_counts_.assign(k * 256, 0);
    sizes_.assign(k, 0);
    lanes_.assign(k * 32, 0);
    pending_.assign(k, 0);
    const auto flush = [&](std::size_t c) {
      for (int w = 0; w < 4; ++w)
        for (int b = 0; b < 8; ++b) {
          std::uint64_t& lane = lanes_[c * 32 + w * 8 + b];
          for (int j = 0; j < 8; ++j)
            bit_counts_[c * 256 + w * 64 + 8 * j + b] +=
                static_cast<std::uint32_t>((lane >> (8 * j)) & 0xffu);
          lane = 0;
        }
      pending_[c] = 0;
    };
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::size_t c = assign_[i];
      ++sizes_[c];
      std::uint64_t* acc = &lanes_[c * 32];
      const Descriptor& d = data_[members[i]];
      for (int w = 0; w < 4; ++w)
        for (int b = 0; b < 8; ++b)
          acc[w * 8 + b] += (d[w] >> b) & kLanes;
      if (++pending_[c] == 255) flush(c);
    }
    for (std::size_t c = 0; c < k; ++c) {
      flush(c);
      const std::uint32_t* counts = &bit_counts_[c * 256];
      Descriptor m{};
      for (int bit = 0; bit < 256; ++bit)
        if (2 * counts[bit] > sizes_[c]) m[bit / 64] |= std::uint64_t{1} << (bit % 64);
      centers_[c] = m;
    }
  }

  const std::vector<Descriptor>& data_;
  const VocabularyParams& p_;
  Rng rng_;
  std::vector<Node>& nodes_;
  std::vector<std::uint32_t>& leaves_;
  // Scratch of the node being clustered.
  std::vector<Descriptor> centers_;
  std::vector<int> dist_;
  std::vector<std::uint32_t> assign_, previous_, bit_counts_, sizes_, pending_;
  std::vector<std::uint64_t> lanes_;
};

}  // namespace

void checkVocabularyParams(const VocabularyParams& p) {
  if (p.branching < 2 || p.branching > 64)
    throw std::invalid_argument("BowVocabulary: branching must be in [2, 64], got " +
                                std::to_string(p.branching));
  if (p.levels < 1 || p.levels > 8)
    throw std::invalid_argument("BowVocabulary: levels must be in [1, 8], got " +
                                std::to_string(p.levels));
  if (p.max_iterations < 0 || p.max_iterations > 1000)
    throw std::invalid_argument("BowVocabulary: max_iterations must be in [0, 1000], got " +
                                std::to_string(p.max_iterations));
}

MORPHNAV_POPCNT_CLONES int hammingDistance(const Descriptor& a, const Descriptor& b) {
  return hamming(a, b);
}

Descriptor packDescriptor(const std::uint8_t* bytes) {
  Descriptor d;
  std::memcpy(d.data(), bytes, kBowDescriptorBytes);
  return d;
}

void checkBinaryDescriptors(const cv::Mat& m, const char* what, bool allow_empty) {
  if (m.empty() && allow_empty) return;
  if (m.empty()) throw std::invalid_argument(std::string(what) + ": no descriptors");
  if (m.type() != CV_8UC1 || m.cols != kBowDescriptorBytes || m.dims != 2)
    throw std::invalid_argument(
        std::string(what) + ": descriptors must be CV_8UC1 with 32 columns (ORB), got type " +
        std::to_string(m.type()) + " with " + std::to_string(m.cols) + " columns");
}

BowVocabulary BowVocabulary::train(const cv::Mat& descriptors, const VocabularyParams& params) {
  checkVocabularyParams(params);
  checkBinaryDescriptors(descriptors, "BowVocabulary::train", false);
  std::vector<Descriptor> data(static_cast<std::size_t>(descriptors.rows));
  for (int r = 0; r < descriptors.rows; ++r)
    data[r] = packDescriptor(descriptors.ptr<std::uint8_t>(r));

  BowVocabulary voc;
  voc.params_ = params;
  voc.nodes_.emplace_back();  // root: centroid unused
  std::vector<std::uint32_t> all(data.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    all[i] = static_cast<std::uint32_t>(i);
  Trainer(data, voc.params_, voc.nodes_, voc.leaves_).build(0, all);
  return voc;
}

MORPHNAV_POPCNT_CLONES std::uint32_t BowVocabulary::descend(const Descriptor& d,
                                                            std::uint32_t stop_depth,
                                                            std::uint32_t* stop_node) const {
  std::uint32_t n = 0;
  std::uint32_t stop = 0;
  for (;;) {
    const Node& node = nodes_[n];
    if (node.depth <= stop_depth) stop = n;
    if (node.num_children == 0) break;
    std::uint32_t best = node.first_child;
    int best_d = hamming(d, nodes_[best].centroid);
    for (std::uint32_t c = node.first_child + 1; c < node.first_child + node.num_children; ++c) {
      const int h = hamming(d, nodes_[c].centroid);
      if (h < best_d) {
        best_d = h;
        best = c;
      }
    }
    n = best;
  }
  if (stop_node) *stop_node = stop;
  return nodes_[n].word;
}

std::uint32_t BowVocabulary::wordOf(const std::uint8_t* descriptor) const {
  if (nodes_.empty()) throw std::logic_error("BowVocabulary::wordOf: vocabulary not trained");
  return descend(packDescriptor(descriptor), 0, nullptr);
}

BowVector BowVocabulary::transform(const cv::Mat& descriptors, std::vector<std::uint32_t>* words,
                                   FeatureVector* features, int levels_up) const {
  if (nodes_.empty()) throw std::logic_error("BowVocabulary::transform: vocabulary not trained");
  checkBinaryDescriptors(descriptors, "BowVocabulary::transform", true);
  if (levels_up < 0)
    throw std::invalid_argument("BowVocabulary::transform: levels_up must be >= 0");
  const int n = descriptors.rows;
  const auto stop_depth = static_cast<std::uint32_t>(std::max(0, params_.levels - levels_up));
  std::vector<std::uint32_t> w(static_cast<std::size_t>(n));
  std::vector<std::pair<std::uint32_t, int>> by_node;
  if (features) by_node.reserve(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    std::uint32_t stop = 0;
    w[r] = descend(packDescriptor(descriptors.ptr<std::uint8_t>(r)), stop_depth, &stop);
    if (features) by_node.emplace_back(stop, r);
  }

  BowVector bow;
  if (n > 0) {
    std::vector<std::uint32_t> sorted = w;
    std::sort(sorted.begin(), sorted.end());
    const double inv = 1.0 / n;
    for (std::size_t i = 0; i < sorted.size();) {
      std::size_t j = i;
      while (j < sorted.size() && sorted[j] == sorted[i])
        ++j;
      bow.push_back({sorted[i], static_cast<double>(j - i) * inv});
      i = j;
    }
  }
  if (features) {
    features->clear();
    std::sort(by_node.begin(), by_node.end());  // by node, then row: rows stay ascending
    for (const auto& [node, row] : by_node) {
      if (features->empty() || features->back().node != node) features->push_back({node, {}});
      features->back().features.push_back(row);
    }
  }
  if (words) *words = std::move(w);
  return bow;
}

}  // namespace morphnav::slam
