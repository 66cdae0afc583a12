#include "slam/bow_database.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace morphnav::slam {
namespace {

constexpr std::size_t kMaxUnboundedWords = std::size_t{1} << 26;

}  // namespace

BowDatabase::BowDatabase(std::size_t num_words) : num_words_(num_words) {
  if (num_words_ > 0) inverted_.resize(num_words_);
}

void BowDatabase::check(const BowVector& v, const char* what) const {
  const std::size_t limit = num_words_ > 0 ? num_words_ : kMaxUnboundedWords;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0 && v[i].word <= v[i - 1].word)
      throw std::invalid_argument(
          std::string(what) + ": BowVector must be sorted by strictly increasing word id (word " +
          std::to_string(v[i].word) + " at position " + std::to_string(i) + ")");
    if (v[i].word >= limit)
      throw std::invalid_argument(std::string(what) + ": word " + std::to_string(v[i].word) +
                                  " out of range (vocabulary of " + std::to_string(limit) +
                                  " words)");
    if (!std::isfinite(v[i].weight) || v[i].weight < 0.0)
      throw std::invalid_argument(std::string(what) + ": weight of word " +
                                  std::to_string(v[i].word) + " must be finite and >= 0, got " +
                                  std::to_string(v[i].weight));
  }
}

int BowDatabase::add(const BowVector& v) {
  check(v, "BowDatabase::add");
  const auto id = static_cast<std::int32_t>(entries_.size());
  double s = 0.0, t = 0.0;
  for (const BowWord& bw : v) {
    if (bw.weight <= 0.0) continue;
    if (bw.word >= inverted_.size()) inverted_.resize(static_cast<std::size_t>(bw.word) + 1);
    auto& postings = inverted_[bw.word];
    const auto n = static_cast<double>(postings.size());
    // n_w grows by one: every entry holding w gets its sum tf log n_w term updated now, so
    // queries read each entry's TF-IDF norm in O(1).
    if (n > 0) {
      const double delta = std::log(n + 1.0) - std::log(n);
      for (const Posting& p : postings)
        sum_tf_log_df_[p.entry] += p.tf * delta;
    }
    postings.push_back({id, bw.weight});
    s += bw.weight;
    t += bw.weight * std::log(n + 1.0);
  }
  entries_.push_back(v);
  sum_tf_.push_back(s);
  sum_tf_log_df_.push_back(t);
  return id;
}

double BowDatabase::idf(std::uint32_t word) const {
  if (entries_.empty()) return 0.0;
  const int df = documentFrequency(word);
  return std::log(static_cast<double>(entries_.size()) / std::max(df, 1));
}

int BowDatabase::documentFrequency(std::uint32_t word) const {
  return word < inverted_.size() ? static_cast<int>(inverted_[word].size()) : 0;
}

const BowVector& BowDatabase::entry(int id) const {
  if (id < 0 || id >= size())
    throw std::out_of_range("BowDatabase::entry: no entry " + std::to_string(id) + " (size " +
                            std::to_string(size()) + ")");
  return entries_[static_cast<std::size_t>(id)];
}

void BowDatabase::clear() {
  entries_.clear();
  inverted_.clear();
  if (num_words_ > 0) inverted_.resize(num_words_);
  sum_tf_.clear();
  sum_tf_log_df_.clear();
}

BowVector BowDatabase::normalisedTfIdf(const BowVector& v) const {
  BowVector out;
  out.reserve(v.size());
  double norm = 0.0;
  for (const BowWord& bw : v) {
    const double w = bw.weight * idf(bw.word);
    if (w > 0.0) {
      out.push_back({bw.word, w});
      norm += w;
    }
  }
  if (!(norm > 0.0)) return {};
  for (BowWord& bw : out)
    bw.weight /= norm;
  return out;
}

double BowDatabase::l1Score(const BowVector& a, const BowVector& b) {
  double na = 0.0, nb = 0.0;
  for (const BowWord& w : a)
    na += std::abs(w.weight);
  for (const BowWord& w : b)
    nb += std::abs(w.weight);
  if (!(na > 0.0) || !(nb > 0.0)) return 0.0;
  // 1 - 1/2 sum_w |a_w - b_w| = 1/2 sum over common words of (|a_w| + |b_w| - |a_w - b_w|) for
  // L1-normalised vectors (as DBoW2 computes it): disjoint vectors give exactly 0.
  double sum = 0.0;
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i].word < b[j].word) {
      ++i;
    } else if (b[j].word < a[i].word) {
      ++j;
    } else {
      const double x = a[i++].weight / na, y = b[j++].weight / nb;
      sum += std::abs(x) + std::abs(y) - std::abs(x - y);
    }
  }
  return std::clamp(0.5 * sum, 0.0, 1.0);
}

double BowDatabase::score(const BowVector& a, const BowVector& b) const {
  check(a, "BowDatabase::score");
  check(b, "BowDatabase::score");
  return l1Score(normalisedTfIdf(a), normalisedTfIdf(b));
}

std::vector<BowMatch> BowDatabase::query(const BowVector& v, int max_results,
                                         int max_entry_id_exclusive, double min_score) const {
  check(v, "BowDatabase::query");
  if (max_results < 1)
    throw std::invalid_argument("BowDatabase::query: max_results must be >= 1, got " +
                                std::to_string(max_results));
  if (max_entry_id_exclusive < -1)
    throw std::invalid_argument("BowDatabase::query: max_entry_id_exclusive must be >= -1");
  if (!std::isfinite(min_score))
    throw std::invalid_argument("BowDatabase::query: min_score must be finite");
  const int n = size();
  const int limit = max_entry_id_exclusive < 0 ? n : std::min(n, max_entry_id_exclusive);
  if (limit == 0) return {};

  const BowVector q = normalisedTfIdf(v);
  const double log_n = std::log(static_cast<double>(n));
  // For non-negative normalised vectors 1 - 1/2 |q - e|_1 = sum over common words of
  // min(q_w, e_w): only the query's posting lists are needed.
  // O(entries) once, so the posting loop has no division.
  std::vector<double> inv_norm(static_cast<std::size_t>(limit));
  for (int e = 0; e < limit; ++e) {
    const double norm = entryNorm(e, log_n);
    inv_norm[e] = norm > 1e-300 ? 1.0 / norm : 0.0;
  }
  std::vector<double> acc(static_cast<std::size_t>(limit), 0.0);
  for (const BowWord& qw : q) {
    if (qw.word >= inverted_.size()) continue;
    const auto& postings = inverted_[qw.word];
    if (postings.empty()) continue;
    const double idf_w = log_n - std::log(static_cast<double>(postings.size()));
    for (const Posting& p : postings) {
      if (p.entry >= limit) break;  // postings are in insertion order
      acc[p.entry] += std::min(qw.weight, p.tf * idf_w * inv_norm[p.entry]);
    }
  }

  std::vector<BowMatch> out;
  for (int e = 0; e < limit; ++e) {
    const double s = std::min(acc[e], 1.0);
    if (s > 0.0 && s >= min_score) out.push_back({e, s});
  }
  const auto better = [](const BowMatch& a, const BowMatch& b) {
    return a.score > b.score || (a.score == b.score && a.entry < b.entry);
  };
  if (out.size() > static_cast<std::size_t>(max_results)) {
    std::partial_sort(out.begin(), out.begin() + max_results, out.end(), better);
    out.resize(static_cast<std::size_t>(max_results));
  } else {
    std::sort(out.begin(), out.end(), better);
  }
  return out;
}

}  // namespace morphnav::slam
