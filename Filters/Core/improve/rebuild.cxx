// The improver's construction and bookkeeping: node-cell and edge-neighbour lists, node
// colouring, cell replacement and Morton order, and the per-cell quality caches.
#include <algorithm>
#include <array>
#include <numeric>
#include <utility>
#include <vector>

#include "improver.h"

#include "greedy_colour.h"
#include "quality.h"
#include "radix_sort.h"

namespace biomesh
{
namespace improve
{
// With `mortonCells` the cells are ordered along a Morton curve (order_cells) after the
// nodes are classified, before the one adjacency build.
Improver::Improver(const VolumeMesh& in, const ImproveParams& p, ImproveReport& r, bool mortonCells)
  : P(p)
  , R(r)
  , m(in)
{
  nvc = m.verts_per_cell;
  tets = nvc == 4;
  const int64_t np = m.point_count();
  active.assign(size_t(m.cell_count()), 1);
  if (!p.materials.empty())
    for (int64_t c = 0; c < m.cell_count(); ++c)
      active[size_t(c)] = std::find(p.materials.begin(), p.materials.end(),
                            m.material[size_t(c)]) != p.materials.end();
  if (!p.cells.empty())
  {
    std::vector<char> sel(size_t(m.cell_count()), 0);
    for (int64_t c : p.cells)
      sel[size_t(c)] = 1;
    for (int64_t c = 0; c < m.cell_count(); ++c)
      active[size_t(c)] = active[size_t(c)] && sel[size_t(c)];
  }
  classify_nodes(np);
  if (mortonCells)
    order_cells();
  rebuild();
}

// `changed` (optional): the nodes whose cells changed since the last rebuild; the others keep
// their edge neighbour lists (node ids do not change, only cell ids), which are copied
// instead of gathered again (after a topological pass a few percent of the nodes changed).
void Improver::rebuild(const std::vector<char>* changed)
{
  const int64_t np = m.point_count();
  std::vector<int64_t> oldOff, oldNb;
  const bool reuse = changed && !nb_off.empty();
  if (reuse)
  {
    oldOff.swap(nb_off);
    oldNb.swap(nb);
  }
  const int64_t oldNp = reuse ? int64_t(oldOff.size()) - 1 : 0;
  auto keeps = [&](int64_t v)
  { return v < oldNp && v < int64_t(changed->size()) && !(*changed)[size_t(v)]; };
  nc_off.assign(size_t(np) + 1, 0);
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int i = 0; i < nvc; ++i)
      nc_off[size_t(m.cells[size_t(nvc * c + i)]) + 1]++;
  std::partial_sum(nc_off.begin(), nc_off.end(), nc_off.begin());
  nc.resize(size_t(nc_off.back()));
  std::vector<int64_t> fill(nc_off.begin(), nc_off.end() - 1);
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int i = 0; i < nvc; ++i)
    {
      const int64_t v = m.cells[size_t(nvc * c + i)];
      nc[size_t(fill[size_t(v)]++)] = c;
    }
  // Edge neighbours, gathered per node from its cells (sorted, unique): counted, then
  // filled, each in parallel over the nodes. Duplicates are dropped as they are met (a
  // per-thread stamp per node), so that only the ~15 distinct neighbours are sorted, not the
  // ~65 corners of the node's tets.
  static const int hexEdges[12][2] = { { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 }, { 4, 5 }, { 5, 6 },
    { 6, 7 }, { 7, 4 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 } };
  auto gather = [&](int64_t v, std::vector<int64_t>& l, std::vector<uint32_t>& mark,
                  uint32_t& stamp, bool sorted)
  {
    l.clear();
    if (++stamp == 0) // wrapped: clear the stamps of earlier nodes
    {
      std::fill(mark.begin(), mark.end(), 0u);
      stamp = 1;
    }
    auto add = [&](int64_t w)
    {
      if (mark[size_t(w)] != stamp)
      {
        mark[size_t(w)] = stamp;
        l.push_back(w);
      }
    };
    for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
    {
      const int64_t* cv = m.cells.data() + nvc * nc[size_t(i)];
      if (tets)
      {
        for (int k = 0; k < 4; ++k)
          if (cv[k] != v)
            add(cv[k]);
      }
      else
        for (const auto& e : hexEdges)
        {
          if (cv[e[0]] == v)
            add(cv[e[1]]);
          else if (cv[e[1]] == v)
            add(cv[e[0]]);
        }
    }
    if (sorted)
      std::sort(l.begin(), l.end());
  };
  // One gathering pass into slots of 3 per node-cell incidence (a tet corner has three edge
  // neighbours in its tet, a hex corner three), then the lists packed: gathering twice (count,
  // then fill) was 12 % of the liver's improvement, run after every topological pass.
  nb_off.assign(size_t(np) + 1, 0);
  // Kept between rebuilds (only the slots of each node's list are read): at ~65 MB for the
  // liver's 635 k tets it is above malloc's mmap threshold, and a fresh one each rebuild
  // was mapped and zeroed by the kernel each time.
  std::vector<int64_t>& wide = wideScratch;
  if (wide.size() < 3 * size_t(nc_off.back()))
    wide.resize(3 * size_t(nc_off.back()));
  parallel_for(np, 4096,
    [&](int64_t b, int64_t e)
    {
      // Stamps grow per thread across calls, so stale ones never match.
      thread_local std::vector<uint32_t> mark;
      thread_local uint32_t stamp = 0;
      if (mark.size() < size_t(np))
        mark.resize(size_t(np), 0u);
      std::vector<int64_t> l;
      for (int64_t v = b; v < e; ++v)
      {
        if (reuse && keeps(v))
        {
          const int64_t ob = oldOff[size_t(v)], oe = oldOff[size_t(v + 1)];
          nb_off[size_t(v + 1)] = oe - ob;
          std::copy(oldNb.begin() + ob, oldNb.begin() + oe, wide.begin() + 3 * nc_off[size_t(v)]);
          continue;
        }
        gather(v, l, mark, stamp, true);
        nb_off[size_t(v + 1)] = int64_t(l.size());
        std::copy(l.begin(), l.end(), wide.begin() + 3 * nc_off[size_t(v)]);
      }
    });
  std::partial_sum(nb_off.begin(), nb_off.end(), nb_off.begin());
  nb.resize(size_t(nb_off.back()));
  parallel_for(np, 4096,
    [&](int64_t b, int64_t e)
    {
      for (int64_t v = b; v < e; ++v)
        std::copy(wide.begin() + 3 * nc_off[size_t(v)],
          wide.begin() + 3 * nc_off[size_t(v)] + (nb_off[size_t(v + 1)] - nb_off[size_t(v)]),
          nb.begin() + nb_off[size_t(v)]);
    });
  // Greedy colouring of the movable nodes in id order: no two nodes of a colour share a cell
  // (for tets the cell neighbours are the edge neighbours).
  std::vector<int64_t> nodes;
  for (int64_t v = 0; v < np; ++v)
    if (movable(v) && nc_off[size_t(v)] != nc_off[size_t(v + 1)])
      nodes.push_back(v);
  std::vector<int32_t> color(size_t(np), -1);
  colors = greedy_colour(nodes, color,
    [&](int64_t v, const auto& note)
    {
      if (tets)
        for (int64_t i = nb_off[size_t(v)]; i < nb_off[size_t(v + 1)]; ++i)
          note(nb[size_t(i)]);
      else
        for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
        {
          const int64_t c = nc[size_t(i)];
          for (int k = 0; k < nvc; ++k)
            note(m.cells[size_t(nvc * c + k)]);
        }
    });
}

// Drops the cells marked in `removed` (survivors keep their order), appends `added` (active),
// and rebuilds the adjacency.
void Improver::replace_cells(const std::vector<char>& removed,
  const std::vector<std::array<int64_t, 4>>& added, const std::vector<int32_t>& addedMat)
{
  const int64_t nt = m.cell_count();
  std::vector<int64_t> cells;
  std::vector<int32_t> mats;
  std::vector<char> act;
  // The nodes of removed and added cells: only their edge neighbours can change.
  std::vector<char> changedNodes(size_t(m.point_count()), 0);
  for (int64_t t = 0; t < nt; ++t)
    if (removed[size_t(t)])
      for (int i = 0; i < 4; ++i)
        changedNodes[size_t(m.cells[size_t(4 * t + i)])] = 1;
  for (const auto& a : added)
    for (int64_t w : a)
      changedNodes[size_t(w)] = 1;
  cells.reserve(m.cells.size() + 4 * added.size());
  for (int64_t t = 0; t < nt; ++t)
  {
    if (removed[size_t(t)])
      continue;
    cells.insert(cells.end(), m.cells.begin() + 4 * t, m.cells.begin() + 4 * t + 4);
    mats.push_back(m.material[size_t(t)]);
    act.push_back(active[size_t(t)]);
  }
  for (size_t i = 0; i < added.size(); ++i)
  {
    cells.insert(cells.end(), added[i].begin(), added[i].end());
    mats.push_back(addedMat[i]);
    act.push_back(1);
  }
  m.cells.swap(cells);
  m.material.swap(mats);
  active.swap(act);
  splitCache.compact(removed, added.size());
  meanCache.compact(removed, added.size());
  order_cells();
  rebuild(&changedNodes);
}

// Orders the cells along a Morton curve of their centroids (the caller rebuilds the
// adjacency). A node's cells then sit close together in memory: in TetGen's order they are
// scattered over the whole cell array, and gathering a node's star missed the cache on almost
// every cell (liver mesh, 391 k tets: 64 % of the neighbour-list time was the load of a cell's
// first node). Only for tets with topological changes, whose passes renumber the cells anyway.
void Improver::order_cells()
{
  const int64_t nt = m.cell_count();
  const MortonFrame frame(m.points);
  std::vector<std::pair<uint64_t, int64_t>> key(static_cast<size_t>(nt));
  parallel_for(nt, 8192,
    [&](int64_t b, int64_t e)
    {
      for (int64_t c = b; c < e; ++c)
      {
        double x[3] = { 0, 0, 0 };
        for (int i = 0; i < nvc; ++i)
          for (int k = 0; k < 3; ++k)
            x[k] += m.points[size_t(3 * m.cells[size_t(nvc * c + i)] + k)] / nvc;
        key[size_t(c)] = { frame.code(x), c };
      }
    });
  radix_sort_by_first(key, &sortScratch); // the keys' second members are the cell ids, in order
  std::vector<int64_t> cells(m.cells.size());
  std::vector<int32_t> mats(static_cast<size_t>(nt));
  std::vector<char> act(static_cast<size_t>(nt));
  for (int64_t i = 0; i < nt; ++i)
  {
    const int64_t c = key[size_t(i)].second;
    std::copy(m.cells.begin() + nvc * c, m.cells.begin() + nvc * (c + 1), cells.begin() + nvc * i);
    mats[size_t(i)] = m.material[size_t(c)];
    act[size_t(i)] = active[size_t(c)];
  }
  m.cells.swap(cells);
  m.material.swap(mats);
  active.swap(act);
  splitCache.permute(key);
  meanCache.permute(key);
}

// What the splits and the worst-cell smoothing improve: 2.5 x the scaled Jacobian or the
// smallest dihedral angle / 36 degrees, whichever is lower (0.5 stands for SJ 0.2 or 18
// degrees). Not the mean ratio: a tet on an obtuse surface triangle has a fair mean ratio
// but one flat corner, which is what solvers and Verdict's tables see.
double Improver::split_quality(const double p[4][3])
{
  double lo, hi;
  tet_dihedral_range(p, lo, hi);
  return std::min(2.5 * tet_scaled_jacobian(p), lo / 36.0);
}

double Improver::split_quality_above(const double p[4][3], double bound)
{
  const double sj = 2.5 * tet_scaled_jacobian(p);
  if (!(sj > bound))
    return sj;
  double lo, hi;
  tet_dihedral_range(p, lo, hi);
  return std::min(sj, lo / 36.0);
}

double Improver::split_quality(int64_t t) const
{
  double p[4][3];
  load<4>(t, p);
  return split_quality(p);
}

// split_quality of every cell (parallel). Kept between calls: set() marks the cells of a
// moved node stale, replace_cells and order_cells carry the values of the cells they keep;
// only stale cells are computed again (the final worst-cell rounds asked for all 369 k
// values of the liver mesh five times a round, 16 % of its improvement time).
std::vector<double> Improver::split_qualities() const
{
  return splitCache.fill(m.cell_count(), [&](int64_t t) { return split_quality(t); });
}

// cell_quality of every cell (parallel), kept between calls like the split qualities.
const std::vector<double>& Improver::mean_ratios() const
{
  return meanCache.fill(m.cell_count(), [&](int64_t t) { return cell_quality(t); });
}

// Cells sharing a node with a cell whose split_quality is below threshold (and those).
std::vector<char> Improver::cells_near_below(double threshold) const
{
  const std::vector<double> q = split_qualities();
  std::vector<char> near(size_t(m.cell_count()), 0);
  for (int64_t t = 0; t < m.cell_count(); ++t)
    if (active[size_t(t)] && q[size_t(t)] < threshold)
      for (int k = 0; k < 4; ++k)
      {
        const int64_t v = m.cells[size_t(4 * t + k)];
        for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
          near[size_t(nc[size_t(i)])] = 1;
      }
  return near;
}

// Active cells whose split_quality is below `threshold`.
int64_t Improver::count_below(double threshold) const
{
  const std::vector<double> q = split_qualities();
  int64_t n = 0;
  for (int64_t t = 0; t < m.cell_count(); ++t)
    n += active[size_t(t)] && q[size_t(t)] < threshold;
  return n;
}

// The active cells whose quality q is below `threshold`, worst first (ties by id).
std::vector<int64_t> Improver::worst_first(const std::vector<double>& q, double threshold) const
{
  std::vector<int64_t> order;
  for (int64_t t = 0; t < int64_t(q.size()); ++t)
    if (active[size_t(t)] && q[size_t(t)] < threshold)
      order.push_back(t);
  std::sort(order.begin(), order.end(),
    [&](int64_t a, int64_t b)
    { return q[size_t(a)] != q[size_t(b)] ? q[size_t(a)] < q[size_t(b)] : a < b; });
  return order;
}

} // namespace improve
} // namespace biomesh
