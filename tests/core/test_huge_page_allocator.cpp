// LargeVector: large blocks are huge-page aligned, small ones come from the ordinary allocator,
// and both hold their contents through growth and copies.

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>

#include "core/huge_page_allocator.hpp"

namespace morphnav::core {
namespace {

TEST(HugePageAllocator, LargeBlocksAreHugePageAlignedAndKeepTheirContents) {
  LargeVector<std::uint32_t> v;
  for (std::uint32_t i = 0; i < 3'000'000; ++i)  // grows through small and large blocks
    v.push_back(i * 7u);
  EXPECT_EQ(
      reinterpret_cast<std::uintptr_t>(v.data()) % HugePageAllocator<std::uint32_t>::kHugePageBytes,
      0u);
  const LargeVector<std::uint32_t> copy = v;
  ASSERT_EQ(copy.size(), 3'000'000u);
  for (std::uint32_t i = 0; i < copy.size(); i += 4099)
    EXPECT_EQ(copy[i], i * 7u);
  LargeVector<double> small(10, 1.5);
  EXPECT_DOUBLE_EQ(std::accumulate(small.begin(), small.end(), 0.0), 15.0);
}

}  // namespace
}  // namespace morphnav::core
