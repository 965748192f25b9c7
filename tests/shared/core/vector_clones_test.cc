#include "handpose/core/vector_clones.h"

#include <gtest/gtest.h>

#include <vector>

namespace handpose {
namespace {

TEST(InOverlappingBlocks, CoversEveryElementInBlocksInsideTheRange) {
  for (int n = 0; n <= 300; ++n) {
    std::vector<int> times(n, 0);
    int blocks = 0;
    InOverlappingBlocks(n, [&](int at, int count) {
      ASSERT_GE(at, 0) << n;
      ASSERT_LE(at + count, n) << n;
      if (n < 64) {
        EXPECT_EQ(at, 0);  // the whole range at once
        EXPECT_EQ(count, n);
      } else {
        EXPECT_TRUE(count == 64 || count == 32) << count << " of " << n;
      }
      for (int i = at; i < at + count; ++i) ++times[i];
      ++blocks;
    });
    for (int i = 0; i < n; ++i) ASSERT_GE(times[i], 1) << "element " << i << " of " << n;
    // Overlapping once at most: the last block only.
    int twice = 0;
    for (int t : times) twice += t > 1;
    EXPECT_LT(twice, 32) << n;
    EXPECT_EQ(blocks, n < 64 ? 1 : (n + 63) / 64) << n;
  }
}

}  // namespace
}  // namespace handpose
