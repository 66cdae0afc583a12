// Binary vocabulary files: little-endian, "MNBOWVOC", version, parameters, node table. Loading
// validates the whole tree, so a corrupt file is an error, never an out-of-range descent.

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "slam/bow_vocabulary.hpp"

namespace morphnav::slam {
namespace {

using Node = BowVocabulary::Node;

// Little-endian byte I/O so files are portable.
void putU32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void putU64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i)
    s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
std::uint64_t getLe(const std::string& s, std::size_t& at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  at += bytes;
  return v;
}

constexpr char kMagic[8] = {'M', 'N', 'B', 'O', 'W', 'V', 'O', 'C'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 8 + 4 * 4 + 8 + 4;
constexpr std::size_t kNodeBytes = 4 * 8 + 5 * 4;

}  // namespace

std::string BowVocabulary::serialize() const {
  if (nodes_.empty()) throw std::logic_error("BowVocabulary::serialize: vocabulary not trained");
  std::string s(kMagic, sizeof(kMagic));
  s.reserve(kHeaderBytes + nodes_.size() * kNodeBytes);
  putU32(s, kVersion);
  putU32(s, static_cast<std::uint32_t>(params_.branching));
  putU32(s, static_cast<std::uint32_t>(params_.levels));
  putU32(s, static_cast<std::uint32_t>(params_.max_iterations));
  putU64(s, params_.seed);
  putU32(s, static_cast<std::uint32_t>(nodes_.size()));
  for (const Node& n : nodes_) {
    for (std::uint64_t w : n.centroid)
      putU64(s, w);
    putU32(s, n.parent);
    putU32(s, n.first_child);
    putU32(s, n.num_children);
    putU32(s, n.word);
    putU32(s, n.depth);
  }
  return s;
}

BowVocabulary BowVocabulary::deserialize(const std::string& bytes) {
  const auto fail = [](const std::string& why) {
    throw std::invalid_argument("BowVocabulary: invalid vocabulary data: " + why);
  };
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    fail("not a morphnav vocabulary (bad magic or truncated header)");
  std::size_t at = sizeof(kMagic);
  const auto version = static_cast<std::uint32_t>(getLe(bytes, at, 4));
  if (version != kVersion) fail("unsupported version " + std::to_string(version));
  BowVocabulary voc;
  // Read as unsigned and range-check before narrowing, so huge values cannot wrap.
  const std::uint64_t k = getLe(bytes, at, 4), l = getLe(bytes, at, 4), it = getLe(bytes, at, 4);
  if (k > 64 || l > 8 || it > 1000) fail("parameters out of range");
  voc.params_.branching = static_cast<int>(k);
  voc.params_.levels = static_cast<int>(l);
  voc.params_.max_iterations = static_cast<int>(it);
  voc.params_.seed = getLe(bytes, at, 8);
  try {
    checkVocabularyParams(voc.params_);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  const std::uint64_t count = getLe(bytes, at, 4);
  if (count == 0) fail("no nodes");
  if ((bytes.size() - kHeaderBytes) / kNodeBytes != count ||
      (bytes.size() - kHeaderBytes) % kNodeBytes != 0)
    fail("size does not match the node count " + std::to_string(count));
  voc.nodes_.resize(count);
  for (Node& n : voc.nodes_) {
    for (auto& w : n.centroid)
      w = getLe(bytes, at, 8);
    n.parent = static_cast<std::uint32_t>(getLe(bytes, at, 4));
    n.first_child = static_cast<std::uint32_t>(getLe(bytes, at, 4));
    n.num_children = static_cast<std::uint32_t>(getLe(bytes, at, 4));
    n.word = static_cast<std::uint32_t>(getLe(bytes, at, 4));
    n.depth = static_cast<std::uint32_t>(getLe(bytes, at, 4));
  }
  voc.validate();
  return voc;
}

// The tree must be exactly what train() can produce: contiguous children after their parent,
// consistent parent links and depths, and leaf words a permutation of 0..leaves-1.
void BowVocabulary::validate() {
  const auto fail = [](std::size_t i, const std::string& why) {
    throw std::invalid_argument("BowVocabulary: invalid vocabulary data: node " +
                                std::to_string(i) + ": " + why);
  };
  const std::size_t n = nodes_.size();
  if (nodes_[0].parent != 0 || nodes_[0].depth != 0)
    fail(0, "root must be its own parent at depth 0");
  std::size_t leaves = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Node& node = nodes_[i];
    if (i > 0) {
      if (node.parent >= i) fail(i, "parent must precede the node");
      const Node& p = nodes_[node.parent];
      if (i < p.first_child || i >= static_cast<std::size_t>(p.first_child) + p.num_children)
        fail(i, "not among its parent's children");
      if (node.depth != p.depth + 1) fail(i, "depth is not its parent's + 1");
    }
    if (node.depth > static_cast<std::uint32_t>(params_.levels)) fail(i, "deeper than levels");
    if (node.num_children == 0) {
      if (node.word == kNoWord) fail(i, "leaf without a word");
      if (node.first_child != 0) fail(i, "leaf with a first child");
      ++leaves;
      continue;
    }
    if (node.word != kNoWord) fail(i, "inner node with a word");
    if (node.num_children > static_cast<std::uint32_t>(params_.branching))
      fail(i, "more children than the branching factor");
    if (node.first_child <= i ||
        static_cast<std::uint64_t>(node.first_child) + node.num_children > n)
      fail(i, "children out of range");
    for (std::uint32_t c = node.first_child; c < node.first_child + node.num_children; ++c)
      if (nodes_[c].parent != i) fail(c, "parent link does not match its parent's children");
  }
  std::vector<std::uint32_t> leaf_of(leaves, kNoWord);
  for (std::size_t i = 0; i < n; ++i) {
    if (nodes_[i].num_children != 0) continue;
    const std::uint32_t w = nodes_[i].word;
    if (w >= leaves || leaf_of[w] != kNoWord) fail(i, "words must be a permutation of 0..leaves-1");
    leaf_of[w] = static_cast<std::uint32_t>(i);
  }
  leaves_ = std::move(leaf_of);
}

void BowVocabulary::save(const std::string& path) const {
  const std::string bytes = serialize();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("BowVocabulary::save: cannot open " + path);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("BowVocabulary::save: cannot write " + path);
}

BowVocabulary BowVocabulary::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("BowVocabulary::load: cannot open " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return deserialize(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace morphnav::slam
