#pragma once
// Greedy colouring for parallel Gauss-Seidel sweeps: nodes of one colour share no cell, so
// they can move at the same time, each reading only cells no other node of its colour moves.
#include <cstdint>
#include <vector>

namespace biomesh
{
/// Colours `nodes` in the order given: each takes the smallest colour that none of its
/// neighbours coloured before it has, so no two neighbours share a colour.
/// `neighbours(v, note)` calls note(w) for each neighbour w of v (repeats, and v itself, are
/// allowed). `colour` is scratch indexed by node id, -1 for every node on entry; on return it
/// holds the colour of each node of `nodes` (reset them to -1 before reusing it). Returns the
/// nodes of each colour in the order given. The colours depend only on that order and the
/// neighbourhoods, never on the thread count.
template <class Neighbours>
std::vector<std::vector<int64_t>> greedy_colour(
  const std::vector<int64_t>& nodes, std::vector<int32_t>& colour, const Neighbours& neighbours)
{
  std::vector<std::vector<int64_t>> groups;
  std::vector<int64_t> seen; // per colour, the last node that met it
  for (int64_t v : nodes)
  {
    neighbours(v,
      [&](int64_t w)
      {
        const int32_t c = colour[size_t(w)];
        if (c < 0)
          return;
        if (size_t(c) >= seen.size())
          seen.resize(size_t(c) + 1, -1);
        seen[size_t(c)] = v;
      });
    int32_t col = 0;
    while (size_t(col) < seen.size() && seen[size_t(col)] == v)
      ++col;
    colour[size_t(v)] = col;
    if (size_t(col) >= groups.size())
      groups.resize(size_t(col) + 1);
    groups[size_t(col)].push_back(v);
  }
  return groups;
}
} // namespace biomesh
