// Stand-alone driver for libFuzzer targets when libFuzzer is not available (gcc builds, CI):
//   <target>_replay N [corpus_dir]
// feeds every file of corpus_dir, then N deterministic inputs: random bytes and mutations
// (bit flips, truncations, splices) of the corpus files. Crashes surface under ASan/UBSan.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  const long runs = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 10000;
  std::vector<std::vector<std::uint8_t>> corpus;
  if (argc > 2 && std::filesystem::is_directory(argv[2])) {
    for (const auto& e : std::filesystem::directory_iterator(argv[2])) {
      std::ifstream in(e.path(), std::ios::binary);
      corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  }
  for (const auto& c : corpus)
    LLVMFuzzerTestOneInput(c.data(), c.size());

  std::mt19937_64 rng(12345);
  std::vector<std::uint8_t> buf;
  for (long i = 0; i < runs; ++i) {
    buf.clear();
    if (!corpus.empty() && (i % 4) != 0) {
      buf = corpus[rng() % corpus.size()];
      const int mutations = 1 + static_cast<int>(rng() % 8);
      for (int m = 0; m < mutations && !buf.empty(); ++m) {
        switch (rng() % 4) {
          case 0:
            buf[rng() % buf.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
            break;
          case 1:
            buf.resize(rng() % buf.size());
            break;
          case 2:
            buf[rng() % buf.size()] = static_cast<std::uint8_t>(rng());
            break;
          default: {
            const auto& other = corpus[rng() % corpus.size()];
            buf.insert(buf.begin() + static_cast<long>(rng() % (buf.size() + 1)), other.begin(),
                       other.end());
          }
        }
      }
    } else {
      buf.resize(rng() % 512);
      for (auto& b : buf)
        b = static_cast<std::uint8_t>(rng());
    }
    LLVMFuzzerTestOneInput(buf.data(), buf.size());
  }
  std::printf("replayed %zu corpus files and %ld generated inputs\n", corpus.size(), runs);
  return 0;
}
