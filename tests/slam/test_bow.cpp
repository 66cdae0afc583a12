// Bag-of-words vocabulary and place-recognition database (src/slam/bow_*).

#include <gtest/gtest.h>

#include <algorithm>
#include <bitset>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/bow_database.hpp"
#include "slam/bow_vocabulary.hpp"

namespace morphnav::slam {
namespace {

// std::mt19937_64's raw output is fixed by the standard (distributions are not): only raw bits.
cv::Mat randomDescriptors(int n, std::mt19937_64& rng) {
  cv::Mat d(n, 32, CV_8UC1);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < 32; c += 8) {
      const std::uint64_t x = rng();
      std::memcpy(d.ptr<std::uint8_t>(r) + c, &x, 8);
    }
  return d;
}

// Descriptors around a few random "prototypes" (a few flipped bits each), so the tree has real
// structure to find.
cv::Mat clusteredDescriptors(int n, int clusters, int flips, std::mt19937_64& rng) {
  const cv::Mat protos = randomDescriptors(clusters, rng);
  cv::Mat d(n, 32, CV_8UC1);
  for (int r = 0; r < n; ++r) {
    protos.row(static_cast<int>(rng() % clusters)).copyTo(d.row(r));
    for (int f = 0; f < flips; ++f) {
      const int bit = static_cast<int>(rng() % 256);
      d.at<std::uint8_t>(r, bit / 8) ^= static_cast<std::uint8_t>(1u << (bit % 8));
    }
  }
  return d;
}

int byteHamming(const std::uint8_t* a, const BowVocabulary::Descriptor& centroid) {
  std::uint8_t b[32];
  std::memcpy(b, centroid.data(), 32);
  int h = 0;
  for (int i = 0; i < 32; ++i)
    h += static_cast<int>(std::bitset<8>(a[i] ^ b[i]).count());
  return h;
}

// Independent greedy descent over the public node table.
std::uint32_t explicitDescent(const BowVocabulary& voc, const std::uint8_t* d) {
  const auto& nodes = voc.nodes();
  std::size_t n = 0;
  while (nodes[n].num_children > 0) {
    std::size_t best = nodes[n].first_child;
    for (std::size_t c = best + 1; c < nodes[n].first_child + nodes[n].num_children; ++c)
      if (byteHamming(d, nodes[c].centroid) < byteHamming(d, nodes[best].centroid)) best = c;
    n = best;
  }
  return nodes[n].word;
}

BowVector randomBow(std::mt19937_64& rng, int vocab, int words) {
  BowVector v;
  std::vector<std::uint32_t> ids;
  for (int i = 0; i < words; ++i)
    ids.push_back(static_cast<std::uint32_t>(rng() % vocab));
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  double total = 0.0;
  for (auto id : ids) {
    v.push_back({id, 1.0 + static_cast<double>(rng() % 5)});
    total += v.back().weight;
  }
  for (auto& w : v)
    w.weight /= total;
  return v;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------------
// Scoring

TEST(BowScore, IdenticalIsOneDisjointIsZero) {
  const BowVector a = {{1, 0.5}, {3, 0.25}, {7, 0.25}};
  const BowVector b = {{2, 0.5}, {4, 0.5}};
  EXPECT_NEAR(BowDatabase::l1Score(a, a), 1.0, 1e-12);
  EXPECT_NEAR(BowDatabase::l1Score(a, b), 0.0, 1e-12);
  EXPECT_EQ(BowDatabase::l1Score(a, {}), 0.0);

  BowDatabase db;
  db.add(a);
  db.add(b);
  db.add({{1, 1.0}});
  EXPECT_NEAR(db.score(a, a), 1.0, 1e-12);
  EXPECT_NEAR(db.score(a, b), 0.0, 1e-12);
  EXPECT_NEAR(db.score(b, b), 1.0, 1e-12);
}

TEST(BowScore, HandComputedTfIdf) {
  // E0 = {1: .5, 2: .5}, E1 = {2: .25, 3: .75}, E2 = {1: .2, 3: .3, 4: .5}; N = 3.
  // n_1 = n_2 = n_3 = 2, n_4 = 1 -> idf_1..3 = log(3/2) =: a, idf_4 = log 3 =: b.
  // q = {1: .5, 4: .5} -> tf-idf (.5a, .5b), L1-normalised (a, b) / (a + b).
  // E0 -> (.5a, .5a) / a = (.5, .5): s = min(a/(a+b), .5) = a/(a+b) = 0.2695772896908149.
  // E1 shares no word: s = 0.
  // E2 -> (.2a, .3a, .5b) / (.5a + .5b) = (.4a, .6a, b)/(a+b):
  //   s = min(a, .4a)/(a+b) + min(b, b)/(a+b) = (.4a + b)/(a+b) = 0.8382536261855111.
  // Checked against 1 - 1/2 |v1 - v2|_1 as well: E2 -> 1 - 1/2 (.6a + .6a)/(a+b) = same.
  BowDatabase db;
  EXPECT_EQ(db.add({{1, 0.5}, {2, 0.5}}), 0);
  EXPECT_EQ(db.add({{2, 0.25}, {3, 0.75}}), 1);
  EXPECT_EQ(db.add({{1, 0.2}, {3, 0.3}, {4, 0.5}}), 2);
  const BowVector q = {{1, 0.5}, {4, 0.5}};
  EXPECT_NEAR(db.idf(1), std::log(1.5), 1e-12);
  EXPECT_NEAR(db.idf(4), std::log(3.0), 1e-12);
  auto m = db.query(q, 10);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].entry, 2);
  EXPECT_NEAR(m[0].score, 0.8382536261855111, 1e-6);
  EXPECT_EQ(m[1].entry, 0);
  EXPECT_NEAR(m[1].score, 0.2695772896908149, 1e-6);
  EXPECT_NEAR(db.score(q, db.entry(2)), 0.8382536261855111, 1e-9);

  // Incremental IDF: a 4th entry {4: 1} makes n_w = 2 for all four words, N = 4, so every idf is
  // log 2 and the TF-IDF vectors are the TF vectors: E2 -> min(.5,.2) + min(.5,.5) = .7,
  // E0 -> .5, E3 -> .5 (tie: lower id first). The old entries are not weighted with a stale IDF.
  EXPECT_EQ(db.add({{4, 1.0}}), 3);
  m = db.query(q, 10);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].entry, 2);
  EXPECT_NEAR(m[0].score, 0.7, 1e-6);
  EXPECT_EQ(m[1].entry, 0);
  EXPECT_NEAR(m[1].score, 0.5, 1e-6);
  EXPECT_EQ(m[2].entry, 3);
  EXPECT_NEAR(m[2].score, 0.5, 1e-6);
  // Recent-keyframe exclusion and minimum score.
  m = db.query(q, 10, 2);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].entry, 0);
  m = db.query(q, 10, -1, 0.6);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].entry, 2);
  EXPECT_EQ(db.query(q, 1).size(), 1u);
}

TEST(BowScore, InvertedIndexEqualsBruteForce) {
  std::mt19937_64 rng(7);
  BowDatabase db(500);
  std::vector<BowVector> queries;
  for (int i = 0; i < 300; ++i) {
    db.add(randomBow(rng, 500, 40));
    // Query mid-way too: the incremental norms must be right at every size.
    if (i % 50 == 49) {
      const BowVector q = randomBow(rng, 500, 40);
      const auto m = db.query(q, db.size());
      for (const auto& bm : m)
        EXPECT_NEAR(bm.score, db.score(q, db.entry(bm.entry)), 1e-9);
    }
  }
  for (int t = 0; t < 20; ++t) {
    const BowVector q = randomBow(rng, 500, 60);
    const int limit = (t % 2 == 0) ? -1 : 150 + t;
    const double min_score = (t % 4 == 3) ? 0.05 : 0.0;
    std::vector<BowMatch> brute;
    for (int e = 0; e < (limit < 0 ? db.size() : limit); ++e) {
      const double s = db.score(q, db.entry(e));
      if (s > 0.0 && s >= min_score) brute.push_back({e, s});
    }
    std::stable_sort(brute.begin(), brute.end(),
                     [](const BowMatch& a, const BowMatch& b) { return a.score > b.score; });
    const auto m = db.query(q, db.size(), limit, min_score);
    ASSERT_EQ(m.size(), brute.size()) << "query " << t;
    for (std::size_t i = 0; i < m.size(); ++i) {
      EXPECT_NEAR(m[i].score, brute[i].score, 1e-9);
      // Ranks are compared where the score is not tied with a neighbour.
      const bool tied = (i + 1 < m.size() && brute[i].score - brute[i + 1].score < 1e-9) ||
                        (i > 0 && brute[i - 1].score - brute[i].score < 1e-9);
      if (!tied) {
        EXPECT_EQ(m[i].entry, brute[i].entry) << "query " << t << " rank " << i;
      }
    }
    const auto top5 = db.query(q, 5, limit, min_score);
    ASSERT_EQ(top5.size(), std::min<std::size_t>(5, m.size()));
    for (std::size_t i = 0; i < top5.size(); ++i)
      EXPECT_EQ(top5[i].entry, m[i].entry);
  }
}

TEST(BowScore, BadInputThrows) {
  BowDatabase db(100);
  EXPECT_THROW(db.add({{3, 0.5}, {2, 0.5}}), std::invalid_argument);
  EXPECT_THROW(db.add({{2, 0.5}, {2, 0.5}}), std::invalid_argument);
  EXPECT_THROW(db.add({{2, -0.5}}), std::invalid_argument);
  EXPECT_THROW(db.add({{2, std::nan("")}}), std::invalid_argument);
  EXPECT_THROW(db.add({{100, 1.0}}), std::invalid_argument);
  EXPECT_EQ(db.size(), 0);
  db.add({{1, 1.0}});
  EXPECT_THROW(db.query({{1, 1.0}}, 0), std::invalid_argument);
  EXPECT_THROW(db.query({{1, 1.0}}, 1, -2), std::invalid_argument);
  EXPECT_THROW(db.query({{1, 1.0}}, 1, -1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(db.entry(1), std::out_of_range);
  EXPECT_TRUE(db.query({}, 3).empty());
}

// ---------------------------------------------------------------------------------------------
// Vocabulary

TEST(BowVocabulary, WordsFollowTheGreedyDescent) {
  std::mt19937_64 rng(11);
  cv::Mat train;
  cv::vconcat(clusteredDescriptors(4000, 60, 12, rng), randomDescriptors(2000, rng), train);
  const VocabularyParams p{.branching = 6, .levels = 4, .max_iterations = 10, .seed = 3};
  const BowVocabulary voc = BowVocabulary::train(train, p);
  ASSERT_GT(voc.numWords(), 500u);
  ASSERT_LE(voc.numWords(), 6u * 6 * 6 * 6);
  for (const auto& n : voc.nodes()) {
    EXPECT_LE(n.depth, 4u);
    EXPECT_LE(n.num_children, 6u);
    EXPECT_EQ(n.num_children == 0, n.word != BowVocabulary::kNoWord);
  }
  cv::Mat fresh = randomDescriptors(500, rng);
  for (const cv::Mat* m : {&train, &fresh})
    for (int r = 0; r < m->rows; ++r) {
      const std::uint32_t w = voc.wordOf(m->ptr<std::uint8_t>(r));
      ASSERT_EQ(w, explicitDescent(voc, m->ptr<std::uint8_t>(r))) << "row " << r;
      ASSERT_LT(w, voc.numWords());
      ASSERT_EQ(voc.nodes()[voc.leaves()[w]].word, w);
    }

  // transform: sorted TF summing to 1, per-row words, and a direct index that covers every row
  // once, each under the ancestor (levels_up = 2 -> depth 2) of its word's leaf.
  const cv::Mat img = train.rowRange(100, 700);
  std::vector<std::uint32_t> words;
  FeatureVector fv;
  const BowVector bow = voc.transform(img, &words, &fv, 2);
  ASSERT_EQ(words.size(), 600u);
  double total = 0.0;
  for (std::size_t i = 0; i < bow.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(bow[i - 1].word, bow[i].word);
    }
    total += bow[i].weight;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  std::vector<int> seen(600, 0);
  for (std::size_t i = 0; i < fv.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(fv[i - 1].node, fv[i].node);
    }
    for (int row : fv[i].features) {
      ++seen[row];
      EXPECT_EQ(words[row], voc.wordOf(img.ptr<std::uint8_t>(row)));
      std::uint32_t n = voc.leaves()[words[row]];
      while (voc.nodes()[n].depth > 2)
        n = voc.nodes()[n].parent;
      EXPECT_EQ(n, fv[i].node);
    }
  }
  for (int s : seen)
    EXPECT_EQ(s, 1);
  EXPECT_TRUE(voc.transform(cv::Mat()).empty());
}

TEST(BowVocabulary, DeterministicForASeed) {
  std::mt19937_64 rng(5);
  const cv::Mat train = clusteredDescriptors(5000, 80, 20, rng);
  const BowVocabulary a = BowVocabulary::train(train, {});
  const BowVocabulary b = BowVocabulary::train(train, {});
  EXPECT_EQ(a.serialize(), b.serialize());
  VocabularyParams other;
  other.seed = 2;
  EXPECT_NE(a.serialize(), BowVocabulary::train(train, other).serialize());
  // Golden digest: the vocabulary is the same on every platform and standard library (the
  // RNG and the clustering use integer arithmetic only). Update only on a deliberate change.
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (char c : a.serialize())
    h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  EXPECT_EQ(h, 0x75c1c5355131c46ull)
      << "digest 0x" << std::hex << h << ", " << std::dec << a.numWords() << " words";
}

TEST(BowVocabulary, SmallAndDegenerateInputs) {
  std::mt19937_64 rng(9);
  // One descriptor, or many copies of one: a single word at the root.
  cv::Mat same(50, 32, CV_8UC1, cv::Scalar(0x5a));
  for (const cv::Mat& m : {same.rowRange(0, 1), same}) {
    const auto voc = BowVocabulary::train(m, {});
    EXPECT_EQ(voc.numWords(), 1u);
    EXPECT_EQ(voc.wordOf(m.ptr<std::uint8_t>(0)), 0u);
  }
  // Fewer descriptors than k: each distinct descriptor becomes its own word.
  const cv::Mat few = randomDescriptors(7, rng);
  const auto voc = BowVocabulary::train(few, {});
  EXPECT_EQ(voc.numWords(), 7u);
  std::vector<std::uint32_t> words;
  voc.transform(few, &words);
  std::sort(words.begin(), words.end());
  EXPECT_EQ(std::unique(words.begin(), words.end()), words.end());
  // A non-continuous view (ROI) is read row by row.
  cv::Mat wide = randomDescriptors(64, rng).reshape(1, 32);  // 32 x 64 bytes
  EXPECT_NO_THROW(BowVocabulary::train(wide.colRange(16, 48), {}));
}

TEST(BowVocabulary, BadInputThrows) {
  std::mt19937_64 rng(1);
  const cv::Mat good = randomDescriptors(100, rng);
  EXPECT_THROW(BowVocabulary::train(cv::Mat(), {}), std::invalid_argument);
  EXPECT_THROW(BowVocabulary::train(cv::Mat(10, 32, CV_32FC1, cv::Scalar(0)), {}),
               std::invalid_argument);
  EXPECT_THROW(BowVocabulary::train(cv::Mat(10, 31, CV_8UC1, cv::Scalar(0)), {}),
               std::invalid_argument);
  EXPECT_THROW(BowVocabulary::train(cv::Mat(10, 32, CV_8UC3, cv::Scalar(0)), {}),
               std::invalid_argument);
  EXPECT_THROW(BowVocabulary::train(good, {.branching = 1}), std::invalid_argument);
  EXPECT_THROW(BowVocabulary::train(good, {.levels = 0}), std::invalid_argument);
  EXPECT_THROW(BowVocabulary::train(good, {.levels = 9}), std::invalid_argument);
  EXPECT_THROW(BowVocabulary::train(good, {.max_iterations = -1}), std::invalid_argument);
  const auto voc = BowVocabulary::train(good, {});
  EXPECT_THROW(voc.transform(cv::Mat(10, 64, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(voc.transform(good, nullptr, nullptr, -1), std::invalid_argument);
  EXPECT_THROW(BowVocabulary().wordOf(good.ptr<std::uint8_t>(0)), std::logic_error);
}

TEST(BowVocabulary, SaveLoadRoundTripAndValidation) {
  std::mt19937_64 rng(21);
  const cv::Mat train = clusteredDescriptors(3000, 40, 16, rng);
  const auto voc = BowVocabulary::train(train, {.branching = 5, .levels = 3});
  const auto path = std::filesystem::temp_directory_path() / "morphnav_test_bow.voc";
  voc.save(path.string());
  const auto back = BowVocabulary::load(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(back.serialize(), voc.serialize());
  EXPECT_EQ(back.numWords(), voc.numWords());
  for (int r = 0; r < 200; ++r)
    EXPECT_EQ(back.wordOf(train.ptr<std::uint8_t>(r)), voc.wordOf(train.ptr<std::uint8_t>(r)));
  EXPECT_THROW(BowVocabulary::load("/nonexistent/dir/v.voc"), std::runtime_error);

  const std::string bytes = voc.serialize();
  EXPECT_THROW(BowVocabulary::deserialize(""), std::invalid_argument);
  EXPECT_THROW(BowVocabulary::deserialize(bytes.substr(0, bytes.size() - 1)),
               std::invalid_argument);
  std::string bad = bytes;
  bad[0] = 'X';
  EXPECT_THROW(BowVocabulary::deserialize(bad), std::invalid_argument);
  // Corrupt each structural field of a few nodes: every corruption is rejected, never a crash.
  constexpr std::size_t header = 36, node = 52;
  const std::size_t count = (bytes.size() - header) / node;
  int rejected = 0, tried = 0;
  for (std::size_t i : {std::size_t{0}, std::size_t{1}, count / 2, count - 1})
    for (std::size_t field = 0; field < 5; ++field) {
      bad = bytes;
      bad[header + i * node + 32 + field * 4 + 2] ^= 0x40;  // +2^22 to the field
      ++tried;
      try {
        BowVocabulary::deserialize(bad);
      } catch (const std::invalid_argument&) {
        ++rejected;
      }
    }
  EXPECT_EQ(rejected, tried);
  // Random byte corruptions (a poor man's fuzzer): either rejected or a usable tree.
  for (int t = 0; t < 2000; ++t) {
    bad = bytes;
    for (int f = 0; f < 3; ++f)
      bad[rng() % bad.size()] = static_cast<char>(rng());
    try {
      const auto v = BowVocabulary::deserialize(bad);
      for (int r = 0; r < 20; ++r)
        ASSERT_LT(v.wordOf(train.ptr<std::uint8_t>(r)), v.numWords());
    } catch (const std::invalid_argument&) {
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Recognition

TEST(BowRecognition, SyntheticRevisitsFindTheirPlace) {
  std::mt19937_64 rng(2024);
  constexpr int kPlaces = 100, kPerPlace = 300;
  std::vector<cv::Mat> places;
  for (int i = 0; i < kPlaces; ++i)
    places.push_back(randomDescriptors(kPerPlace, rng));
  // As in the SLAM: the vocabulary comes from the first keyframes only.
  cv::Mat first;
  cv::vconcat(std::vector<cv::Mat>(places.begin(), places.begin() + 20), first);
  const auto voc = BowVocabulary::train(first, {});
  BowDatabase db(voc.numWords());
  for (const auto& p : places)
    db.add(voc.transform(p));

  int correct = 0;
  for (int i = 0; i < kPlaces; ++i) {
    // Revisit: 16 bit flips per kept descriptor, 20 % dropped, 20 % new ones.
    cv::Mat revisit;
    for (int r = 0; r < kPerPlace; ++r) {
      if (rng() % 5 == 0) continue;
      cv::Mat row = places[i].row(r).clone();
      for (int f = 0; f < 16; ++f) {
        const int bit = static_cast<int>(rng() % 256);
        row.at<std::uint8_t>(0, bit / 8) ^= static_cast<std::uint8_t>(1u << (bit % 8));
      }
      revisit.push_back(row);
    }
    revisit.push_back(randomDescriptors(kPerPlace / 5, rng));
    const auto m = db.query(voc.transform(revisit), 3);
    if (!m.empty() && m[0].entry == i) ++correct;
  }
  std::printf("synthetic revisits: %d / %d recognised first\n", correct, kPlaces);
  EXPECT_GE(correct, 95);
}

cv::Mat mosaic(std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat img(480, 640, CV_8UC1);
  cv::randu(img, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
  for (int i = 0; i < 120; ++i) {
    const cv::Point p(rng.uniform(-40, 640), rng.uniform(-40, 480));
    const cv::Size s(rng.uniform(10, 90), rng.uniform(10, 90));
    const cv::Rect r(p, s);
    if (rng.uniform(0, 4) == 0) {  // a small checkerboard patch
      const int cell = rng.uniform(4, 12);
      for (int y = 0; y < s.height; y += cell)
        for (int x = 0; x < s.width; x += cell)
          cv::rectangle(img, cv::Rect(p.x + x, p.y + y, cell, cell),
                        cv::Scalar(((x + y) / cell) % 2 ? 20 : 235), cv::FILLED);
    } else {
      cv::rectangle(img, r, cv::Scalar(rng.uniform(0, 256)), cv::FILLED);
    }
  }
  return img;
}

TEST(BowRecognition, OrbImagesRevisitScoresHighest) {
  auto orb = cv::ORB::create(1000);
  const auto describe = [&](const cv::Mat& img) {
    std::vector<cv::KeyPoint> kps;
    cv::Mat d;
    orb->detectAndCompute(img, cv::noArray(), kps, d);
    return d;
  };
  // Vocabulary from other images (the "first keyframes"), database of 8 places.
  cv::Mat train;
  for (int s = 100; s < 112; ++s)
    train.push_back(describe(mosaic(s)));
  const auto voc = BowVocabulary::train(train, {});
  BowDatabase db(voc.numWords());
  std::vector<cv::Mat> images;
  for (int s = 0; s < 8; ++s) {
    images.push_back(mosaic(s));
    db.add(voc.transform(describe(images.back())));
  }
  for (int s = 0; s < 8; ++s) {
    // Revisit: up to 2 degrees, a few pixels of shift, 2 % of scale.
    cv::Mat a =
        cv::getRotationMatrix2D(cv::Point2f(320, 240), 2.0 - 0.5 * s, 1.0 + 0.005 * (s % 5));
    a.at<double>(0, 2) += 7 - s;
    a.at<double>(1, 2) += -5 + s;
    cv::Mat revisit;
    cv::warpAffine(images[s], revisit, a, images[s].size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    const auto m = db.query(voc.transform(describe(revisit)), 8);
    ASSERT_FALSE(m.empty());
    EXPECT_EQ(m[0].entry, s);
    if (m.size() > 1)
      std::printf("image %d: revisit score %.3f, best other %.3f\n", s, m[0].score, m[1].score);
  }
}

// ---------------------------------------------------------------------------------------------
// Figures for README.md, printed; no wall-clock assertion (the machine's timing drifts).
// Disabled in the suite: run with --gtest_also_run_disabled_tests --gtest_filter='*BowTiming*'.

TEST(BowTiming, DISABLED_TrainTransformQuery) {
  std::mt19937_64 rng(77);
  for (int n : {20000, 50000}) {
    const cv::Mat d = clusteredDescriptors(n, n / 20, 24, rng);
    auto t0 = std::chrono::steady_clock::now();
    const auto voc = BowVocabulary::train(d, {});
    const double train_s = seconds(t0);
    t0 = std::chrono::steady_clock::now();
    const cv::Mat img = d.rowRange(0, 1000);
    for (int i = 0; i < 20; ++i)
      voc.transform(img);
    std::printf("train k=10 L=4 on %d descriptors: %.3f s, %zu words; transform 1000: %.3f ms\n", n,
                train_s, voc.numWords(), seconds(t0) / 20 * 1e3);
  }
  for (int entries : {1000, 4000}) {
    BowDatabase db(10000);
    std::vector<BowVector> vs;
    for (int e = 0; e < entries; ++e)
      vs.push_back(randomBow(rng, 10000, 500));
    auto t0 = std::chrono::steady_clock::now();
    for (const auto& v : vs)
      db.add(v);
    const double add_s = seconds(t0);
    std::vector<BowVector> qs;
    for (int i = 0; i < 50; ++i)
      qs.push_back(randomBow(rng, 10000, 500));
    t0 = std::chrono::steady_clock::now();
    std::size_t found = 0;
    for (const auto& q : qs)
      found += db.query(q, 10).size();
    std::printf("database %d entries x ~500 words (10^4 words): add %.3f ms/entry, query %.3f ms\n",
                entries, add_s / entries * 1e3, seconds(t0) / qs.size() * 1e3);
    EXPECT_GT(found, 0u);
  }
}

}  // namespace
}  // namespace morphnav::slam
