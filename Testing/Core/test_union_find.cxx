// UnionFind: the smallest member is every set's root whatever the order of the unions, and
// count() follows the unions.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "union_find.h"

using namespace biomesh;

TEST(UnionFind, SingletonsAndCount)
{
  UnionFind uf(5);
  EXPECT_EQ(uf.size(), 5);
  EXPECT_EQ(uf.count(), 5);
  for (int64_t i = 0; i < 5; ++i)
    EXPECT_EQ(uf.find(i), i);
  EXPECT_TRUE(uf.unite(3, 1));
  EXPECT_FALSE(uf.unite(1, 3));
  EXPECT_EQ(uf.count(), 4);
  EXPECT_TRUE(uf.same(1, 3));
  EXPECT_FALSE(uf.same(0, 3));
  UnionFind empty;
  EXPECT_EQ(empty.count(), 0);
}

TEST(UnionFind, SmallestMemberIsTheRootInAnyOrder)
{
  // Chains and stars joined in random orders and directions: the roots and the count do not
  // depend on the order.
  const int64_t n = 200;
  std::vector<std::pair<int64_t, int64_t>> pairs;
  for (int64_t i = 0; i + 1 < n; ++i)
    if (i % 7 != 6) // blocks of 7: {0..6}, {7..13}, ...
      pairs.emplace_back(i + 1, i);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial)
  {
    std::shuffle(pairs.begin(), pairs.end(), rng);
    UnionFind uf(n);
    for (const auto& p : pairs)
      if (rng() & 1)
        uf.unite(p.first, p.second);
      else
        uf.unite(p.second, p.first);
    EXPECT_EQ(uf.count(), (n + 6) / 7);
    for (int64_t i = 0; i < n; ++i)
      ASSERT_EQ(uf.find(i), i - i % 7) << "element " << i << ", trial " << trial;
  }
}

TEST(UnionFind, Reset)
{
  UnionFind uf(3);
  uf.unite(0, 2);
  uf.reset(4);
  EXPECT_EQ(uf.count(), 4);
  EXPECT_EQ(uf.find(2), 2);
}
