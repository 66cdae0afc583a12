#pragma once
// Hierarchical bag-of-words vocabulary over binary (ORB) descriptors: a vocabulary tree
// (Nistér & Stewénius 2006) built by k-majority clustering with Hamming distance, as in
// DBoW2 (Gálvez-López & Tardós 2012). The SLAM trains it once from the descriptors of its first
// keyframes; the words are then fixed and every later keyframe is only transformed (see
// README.md, "Place recognition"). Word weights (IDF) live in BowDatabase, not here, so they
// follow the keyframes actually added instead of the training set.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace morphnav::slam {

/// Bytes of one ORB descriptor (256 bits).
inline constexpr int kBowDescriptorBytes = 32;

struct VocabularyParams {
  int branching = 10;       ///< k: children per node, 2..64
  int levels = 4;           ///< L: depth of the tree, 1..8 (k^L words at most)
  int max_iterations = 10;  ///< k-majority iterations per node (stops earlier on convergence)
  std::uint64_t seed = 1;   ///< seeding is deterministic for a seed, on every platform
};

/// One (word, weight) pair of a bag-of-words vector.
struct BowWord {
  std::uint32_t word = 0;
  double weight = 0.0;
};

/// Sparse bag-of-words vector, sorted by word id, one pair per word. From
/// BowVocabulary::transform the weight is the term frequency (occurrences / descriptors).
using BowVector = std::vector<BowWord>;

/// The descriptors of one image that fall under one tree node ("direct index", DBoW2's
/// FeatureVector): matching is restricted to descriptors under the same node.
struct NodeFeatures {
  std::uint32_t node = 0;
  std::vector<int> features;  ///< row indices into the descriptor matrix, ascending
};
using FeatureVector = std::vector<NodeFeatures>;  ///< sorted by node id

class BowVocabulary {
 public:
  static constexpr std::uint32_t kNoWord = 0xffffffffu;
  /// 256 bits as four 64-bit words (popcount Hamming distance).
  using Descriptor = std::array<std::uint64_t, 4>;

  struct Node {
    Descriptor centroid{};          ///< bitwise majority of the training descriptors below
    std::uint32_t parent = 0;       ///< the root is its own parent
    std::uint32_t first_child = 0;  ///< children are contiguous: [first_child, +num_children)
    std::uint32_t num_children = 0;
    std::uint32_t word = kNoWord;  ///< word id of a leaf, kNoWord for inner nodes
    std::uint32_t depth = 0;       ///< root = 0, leaves at most `levels`
  };

  BowVocabulary() = default;

  /// Builds the tree from descriptors (CV_8UC1, N x 32, N >= 1). Throws std::invalid_argument on
  /// an empty or wrongly typed matrix or on parameters out of range.
  static BowVocabulary train(const cv::Mat& descriptors, const VocabularyParams& params = {});

  /// Word of one 32-byte descriptor: greedy descent to the nearest child centroid at each level
  /// (ties go to the lower child). Throws std::logic_error on an untrained vocabulary.
  std::uint32_t wordOf(const std::uint8_t* descriptor) const;

  /// Term-frequency vector of an image's descriptors (CV_8UC1, N x 32; N = 0 gives an empty
  /// vector). Optionally also the word of every row and the direct index at the ancestor
  /// `levels_up` levels above the leaves (depth max(0, levels - levels_up); a shallower leaf
  /// stands for itself).
  BowVector transform(const cv::Mat& descriptors, std::vector<std::uint32_t>* words = nullptr,
                      FeatureVector* features = nullptr, int levels_up = 2) const;

  bool empty() const { return nodes_.empty(); }
  std::size_t numWords() const { return leaves_.size(); }
  const VocabularyParams& params() const { return params_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  /// Node index of each word's leaf.
  const std::vector<std::uint32_t>& leaves() const { return leaves_; }

  /// Binary file: magic, version, parameters, nodes; load validates the whole tree and throws
  /// std::runtime_error (file) or std::invalid_argument (content) naming the problem.
  void save(const std::string& path) const;
  static BowVocabulary load(const std::string& path);
  std::string serialize() const;
  static BowVocabulary deserialize(const std::string& bytes);

 private:
  /// Leaf node of a descriptor, and the ancestor at `stop_depth` on the way.
  std::uint32_t descend(const Descriptor& d, std::uint32_t stop_depth,
                        std::uint32_t* stop_node) const;
  void validate();  // also rebuilds leaves_

  VocabularyParams params_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> leaves_;
};

/// Throws std::invalid_argument naming the parameter that is out of range.
void checkVocabularyParams(const VocabularyParams& p);

/// Hamming distance between two packed descriptors.
int hammingDistance(const BowVocabulary::Descriptor& a, const BowVocabulary::Descriptor& b);

/// Packs 32 descriptor bytes (any alignment) into four 64-bit words.
BowVocabulary::Descriptor packDescriptor(const std::uint8_t* bytes);

/// Throws std::invalid_argument unless `m` is CV_8UC1 with 32 columns (rows may be 0 only when
/// `allow_empty`). `what` names the caller in the message.
void checkBinaryDescriptors(const cv::Mat& m, const char* what, bool allow_empty);

}  // namespace morphnav::slam
