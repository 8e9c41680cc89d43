#pragma once
// LSD radix sorts of 64-bit keys (16-bit digits; passes whose digit is the same in every key
// are skipped). Stable, so that pairs whose second members ascend in input order come out as
// std::sort orders them by (first, second). The improvement sorts the Morton codes of all
// cells after each topological pass and the packed face keys of the input mesh: a few
// hundred thousand to a few million keys, where this is several times faster than std::sort.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace biomesh
{
namespace detail
{
template <class T, class Key>
void radix_sort_by(std::vector<T>& v, Key key, std::vector<T>* scratch)
{
  const size_t n = v.size();
  if (n < 2)
    return;
  uint64_t all_or = 0, all_and = ~uint64_t(0);
  for (const T& x : v)
  {
    all_or |= key(x);
    all_and &= key(x);
  }
  std::vector<T> own;
  std::vector<T>& tmp = scratch ? *scratch : own;
  tmp.resize(n);
  std::vector<size_t> count(size_t(1) << 16);
  for (int shift = 0; shift < 64; shift += 16)
  {
    // Every key has the same digit here: the pass would not move anything.
    if ((((all_or ^ all_and) >> shift) & 0xffff) == 0)
      continue;
    std::fill(count.begin(), count.end(), 0);
    for (const T& x : v)
      ++count[size_t((key(x) >> shift) & 0xffff)];
    size_t sum = 0;
    for (size_t& c : count)
    {
      const size_t k = c;
      c = sum;
      sum += k;
    }
    for (const T& x : v)
      tmp[count[size_t((key(x) >> shift) & 0xffff)]++] = x;
    v.swap(tmp);
  }
}
} // namespace detail

/// Sorts v stably by key(x), an unsigned 64-bit integer. `scratch` (optional): a buffer kept
/// by a caller that sorts often (it may come back holding v's old contents).
template <class T, class Key>
void stable_radix_sort_by(std::vector<T>& v, Key key, std::vector<T>* scratch = nullptr)
{
  detail::radix_sort_by(v, key, scratch);
}

/// Sorts the keys ascending (the result of std::sort).
inline void radix_sort(std::vector<uint64_t>& keys)
{
  stable_radix_sort_by(keys, [](uint64_t k) { return k; });
}

/// Sorts by the first member, stably: when the second members ascend in input order (an
/// index), the result is std::sort's by (first, second). `scratch` (optional): a buffer kept
/// by a caller that sorts often (it may come back holding v's old contents).
inline void radix_sort_by_first(std::vector<std::pair<uint64_t, int64_t>>& v,
  std::vector<std::pair<uint64_t, int64_t>>* scratch = nullptr)
{
  stable_radix_sort_by(
    v, [](const std::pair<uint64_t, int64_t>& x) { return x.first; }, scratch);
}
} // namespace biomesh
