#pragma once
// Incremental bag-of-words place-recognition database: an inverted index (word -> entries with
// that word and their term frequency) over keyframe BowVectors, TF-IDF weighting and DBoW2's L1
// score (Gálvez-López & Tardós 2012). Used for loop-closure candidates and relocalization.
//
// IDF is idf(w) = log(N / n_w) over the N entries added so far (n_w = entries that contain w),
// evaluated at query time, so early keyframes are never weighted with a stale IDF. A word no
// entry has counts as the rarest possible word (n_w = 1). The L1 score of two vectors is
//   s(v1, v2) = 1 - 1/2 || v1/|v1| - v2/|v2| ||_1 = sum_w min(v1_w/|v1|, v2_w/|v2|)
// (the second form holds for non-negative weights), in [0, 1]: 1 for identical vectors, 0 for
// vectors with no weighted word in common.
//
// Cost: add() and query() each walk the posting lists of their own words only
// (~ words x N x words / vocabulary size postings); see README.md for measured figures. Each
// entry's TF-IDF norm is kept up to date in add() (norm = S_e log N - sum_w tf_e,w log n_w, and
// only the second sum changes, for the entries sharing a word with the new one), so a query
// never touches words it does not have.

#include <cstdint>
#include <vector>

#include "slam/bow_vocabulary.hpp"

namespace morphnav::slam {

struct BowMatch {
  int entry = -1;      ///< entry id = insertion order
  double score = 0.0;  ///< L1 score in [0, 1]
};

class BowDatabase {
 public:
  /// `num_words` bounds the word ids (a vocabulary's numWords()); 0 = any id below 2^26, the
  /// index grows as needed.
  explicit BowDatabase(std::size_t num_words = 0);

  /// Adds a term-frequency vector (sorted by strictly increasing word id, finite weights >= 0;
  /// zero weights are ignored) and returns its entry id, the insertion order 0, 1, 2, ...
  /// Throws std::invalid_argument on an unsorted vector, a bad weight or a word out of range.
  int add(const BowVector& v);

  /// The best entries for `v` by TF-IDF L1 score, descending (ties: lower entry id first): at
  /// most `max_results` (>= 1), only entries with id < `max_entry_id_exclusive` (-1 = all; used
  /// to skip the most recent keyframes), only scores > 0 and >= `min_score`. Entries that share
  /// no weighted word with `v` have score 0 and are never returned.
  std::vector<BowMatch> query(const BowVector& v, int max_results, int max_entry_id_exclusive = -1,
                              double min_score = 0.0) const;

  /// TF-IDF L1 score of two term-frequency vectors with the database's current IDF (what
  /// query() returns for an entry). 0 when either weighted vector is zero.
  double score(const BowVector& a, const BowVector& b) const;

  /// L1 score of two already weighted vectors (no IDF): 1 - 1/2 |a/|a| - b/|b||_1.
  static double l1Score(const BowVector& a, const BowVector& b);

  /// Current IDF log(N / n_w) (n_w = 1 for a word no entry has; 0 while the database is empty).
  double idf(std::uint32_t word) const;

  int size() const { return static_cast<int>(entries_.size()); }
  /// Entries that contain `word`.
  int documentFrequency(std::uint32_t word) const;
  const BowVector& entry(int id) const;
  void clear();

 private:
  struct Posting {
    std::int32_t entry;
    double tf;
  };

  void check(const BowVector& v, const char* what) const;
  /// TF-IDF weights of `v` divided by their L1 norm (empty when the norm is 0).
  BowVector normalisedTfIdf(const BowVector& v) const;
  double entryNorm(int e, double log_n) const { return sum_tf_[e] * log_n - sum_tf_log_df_[e]; }

  std::size_t num_words_;
  std::vector<BowVector> entries_;
  std::vector<std::vector<Posting>> inverted_;
  std::vector<double> sum_tf_;         ///< S_e = sum_w tf_e,w
  std::vector<double> sum_tf_log_df_;  ///< T_e = sum_w tf_e,w log n_w (kept current by add)
};

}  // namespace morphnav::slam
