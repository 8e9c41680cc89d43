#pragma once
// Disjoint sets over 0..n-1 (union-find): find with path halving, unite keeping the smaller
// root, so the representative of every set is its smallest member whatever the order of the
// unions (results built on roots stay deterministic), and a running count of the sets.
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace biomesh
{
class UnionFind
{
public:
  explicit UnionFind(int64_t n = 0) { reset(n); }

  /// n singleton sets.
  void reset(int64_t n)
  {
    Parent.resize(size_t(n));
    std::iota(Parent.begin(), Parent.end(), int64_t(0));
    Sets = n;
  }

  /// The root of x's set: its smallest member.
  int64_t find(int64_t x)
  {
    while (Parent[size_t(x)] != x)
      x = Parent[size_t(x)] = Parent[size_t(Parent[size_t(x)])];
    return x;
  }

  /// Joins the sets of a and b (the smaller root stays the root); false if already joined.
  bool unite(int64_t a, int64_t b)
  {
    a = find(a);
    b = find(b);
    if (a == b)
      return false;
    if (b < a)
      std::swap(a, b);
    Parent[size_t(b)] = a;
    --Sets;
    return true;
  }

  bool same(int64_t a, int64_t b) { return find(a) == find(b); }
  /// Number of elements.
  int64_t size() const { return int64_t(Parent.size()); }
  /// Number of disjoint sets.
  int64_t count() const { return Sets; }

private:
  std::vector<int64_t> Parent;
  int64_t Sets = 0;
};
} // namespace biomesh
