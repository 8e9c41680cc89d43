#include "mesh_improvement.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>
#include <unordered_set>
#include <utility>
#include <vector>

#include "errors.h"
#include "improve/improver.h"
#include "memory_budget.h"
#include "quality.h"
#include "radix_sort.h"

namespace biomesh
{
namespace improve
{
// ---- construction, adjacency, colouring, cell order and the per-cell caches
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
  // Greedy colouring of the movable nodes: no two nodes of a colour share a cell. Each node
  // takes the smallest colour none of its already coloured cell neighbours has (`seen`
  // stamps the colours met; for tets the cell neighbours are the edge neighbours).
  colors.clear();
  std::vector<int> color(size_t(np), -1);
  std::vector<int64_t> seen;
  auto note = [&](int64_t w, int64_t v)
  {
    const int c = color[size_t(w)];
    if (c < 0)
      return;
    if (size_t(c) >= seen.size())
      seen.resize(size_t(c) + 1, -1);
    seen[size_t(c)] = v;
  };
  for (int64_t v = 0; v < np; ++v)
  {
    if (!movable(v) || nc_off[size_t(v)] == nc_off[size_t(v + 1)])
      continue;
    if (tets)
      for (int64_t i = nb_off[size_t(v)]; i < nb_off[size_t(v + 1)]; ++i)
        note(nb[size_t(i)], v);
    else
      for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
      {
        const int64_t c = nc[size_t(i)];
        for (int k = 0; k < nvc; ++k)
          note(m.cells[size_t(nvc * c + k)], v);
      }
    int col = 0;
    while (size_t(col) < seen.size() && seen[size_t(col)] == v)
      ++col;
    color[size_t(v)] = col;
    if (size_t(col) >= colors.size())
      colors.resize(size_t(col) + 1);
    colors[size_t(col)].push_back(v);
  }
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

namespace
{
using improve::Improver;
using improve::MortonFrame;
using metrics::kInf;

void summarize(const VolumeMesh& m, double& mn, double& mean, int64_t& inverted)
{
  mn = kInf;
  double s = 0;
  inverted = 0;
  const int nv = m.verts_per_cell;
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    double q;
    if (nv == 4)
    {
      double p[4][3];
      for (int i = 0; i < 4; ++i)
        for (int a = 0; a < 3; ++a)
          p[i][a] = m.points[size_t(3 * m.cells[size_t(4 * c + i)] + a)];
      q = tet_mean_ratio(p);
    }
    else
    {
      double p[8][3];
      for (int i = 0; i < 8; ++i)
        for (int a = 0; a < 3; ++a)
          p[i][a] = m.points[size_t(3 * m.cells[size_t(8 * c + i)] + a)];
      q = hex_mean_ratio(p);
    }
    mn = std::min(mn, q);
    s += q;
  }
  inverted = count_inverted(m);
  mean = m.cell_count() ? s / double(m.cell_count()) : 0;
}
} // namespace

VolumeMesh improve_mesh(
  const VolumeMesh& mesh, const ImproveParams& p, ImproveReport* report, const ProgressFn& progress)
{
  ProgressRange prog(progress);
  if (mesh.verts_per_cell != 4 && mesh.verts_per_cell != 8)
    throw InvalidInputError("mesh improvement needs tetrahedra or hexahedra");
  if (mesh.cell_count() == 0)
    throw InvalidInputError("the mesh has no cells");
  validate_cells(mesh, true); // node ids in range, one material per cell
  for (size_t i = 0; i < mesh.points.size(); ++i)
    if (!std::isfinite(mesh.points[i]))
      throw InvalidInputError("node " + std::to_string(i / 3) + " has a non-finite coordinate");
  // Cells that repeat a node, or tet faces shared by more than two tets, are not a mesh the
  // improvement can work on (found by fuzzing: edge removal read past its ring).
  {
    validate_distinct_nodes(mesh);
    const int nvc = mesh.verts_per_cell;
    auto overlap = [](int64_t a, int64_t b, int64_t c)
    {
      return InvalidInputError("the face (" + std::to_string(a) + ", " + std::to_string(b) + ", " +
                               std::to_string(c) +
                               ") is shared by more than two tets: the cells overlap");
    };
    // Up to 2^21 nodes a sorted face packs into one 64-bit key that sorts as the triple does
    // (the sort of 1.6 M triples was ~0.3 s on the liver; packed keys sort ~3x faster).
    if (nvc != 4)
    {
      // Hexes: no face test here.
    }
    else if (mesh.point_count() <= (int64_t(1) << 21))
    {
      std::vector<uint64_t> keys;
      keys.reserve(size_t(4 * mesh.cell_count()));
      for (int64_t c = 0; c < mesh.cell_count(); ++c)
      {
        const int64_t* q = mesh.cells.data() + 4 * c;
        for (int i = 0; i < 4; ++i)
        {
          std::array<int64_t, 3> f = { q[(i + 1) % 4], q[(i + 2) % 4], q[(i + 3) % 4] };
          std::sort(f.begin(), f.end());
          keys.push_back(uint64_t(f[0]) << 42 | uint64_t(f[1]) << 21 | uint64_t(f[2]));
        }
      }
      radix_sort(keys);
      const uint64_t m21 = (uint64_t(1) << 21) - 1;
      for (size_t i = 2; i < keys.size(); ++i)
        if (keys[i] == keys[i - 2])
          throw overlap(
            int64_t(keys[i] >> 42), int64_t((keys[i] >> 21) & m21), int64_t(keys[i] & m21));
    }
    else
    {
      std::vector<std::array<int64_t, 3>> faces;
      for (int64_t c = 0; c < mesh.cell_count(); ++c)
      {
        const int64_t* q = mesh.cells.data() + 4 * c;
        for (int i = 0; i < 4; ++i)
        {
          std::array<int64_t, 3> f = { q[(i + 1) % 4], q[(i + 2) % 4], q[(i + 3) % 4] };
          std::sort(f.begin(), f.end());
          faces.push_back(f);
        }
      }
      std::sort(faces.begin(), faces.end());
      for (size_t i = 2; i < faces.size(); ++i)
        if (faces[i] == faces[i - 2])
          throw overlap(faces[i][0], faces[i][1], faces[i][2]);
    }
  }
  // Positions (x3), node states, node-cell lists, colouring, per-cell quality: ~40 bytes per
  // cell corner and ~150 per node.
  check_memory("improving " + std::to_string(mesh.cell_count()) + " cells",
    40.0 * double(mesh.cell_count()) * mesh.verts_per_cell + 150.0 * double(mesh.point_count()));
  if (p.iterations < 0)
    throw InvalidInputError("iterations must be at least 0");
  for (int64_t id : p.pinned)
    if (id < 0 || id >= mesh.point_count())
      throw InvalidInputError("pinned point id " + std::to_string(id) + " is out of range");
  for (int64_t id : p.projected)
    if (id < 0 || id >= mesh.point_count())
      throw InvalidInputError("projected point id " + std::to_string(id) + " is out of range");
  if (!p.projected.empty() && !p.project)
    throw InvalidInputError("projected points need a projection function");
  for (int64_t c : p.cells)
    if (c < 0 || c >= mesh.cell_count())
      throw InvalidInputError("cell id " + std::to_string(c) + " is out of range");
  ImproveReport local;
  ImproveReport& r = report ? *report : local;
  r = ImproveReport();
  summarize(mesh, r.min_quality_before, r.mean_quality_before, r.inverted_before);
  // Tets under the full method: the nodes are numbered along a Morton curve for the run (the
  // Improver orders the cells too) and put back in their order afterwards (new nodes follow).
  // In TetGen's order neighbouring nodes are far apart in memory, and gathering a node's star
  // missed the cache on nearly every cell and point.
  const bool renumber =
    mesh.verts_per_cell == 4 && p.method == ImproveMethod::Full && p.topological;
  const int64_t np0 = mesh.point_count();
  std::vector<int64_t> oldOf; // run's node id -> input node id
  ImproveParams runParams;
  VolumeMesh sorted;
  if (renumber)
  {
    const MortonFrame frame(mesh.points);
    std::vector<std::pair<uint64_t, int64_t>> key(static_cast<size_t>(np0));
    for (int64_t i = 0; i < np0; ++i)
      key[size_t(i)] = { frame.code(mesh.points.data() + 3 * i), i };
    radix_sort_by_first(key); // the keys' second members are the node ids, in order
    oldOf.resize(size_t(np0));
    std::vector<int64_t> newOf(static_cast<size_t>(np0));
    sorted.verts_per_cell = 4;
    sorted.points.resize(mesh.points.size());
    for (int64_t k = 0; k < np0; ++k)
    {
      const int64_t o = key[size_t(k)].second;
      oldOf[size_t(k)] = o;
      newOf[size_t(o)] = k;
      std::copy(mesh.points.begin() + 3 * o, mesh.points.begin() + 3 * o + 3,
        sorted.points.begin() + 3 * k);
    }
    sorted.cells.resize(mesh.cells.size());
    for (size_t i = 0; i < mesh.cells.size(); ++i)
      sorted.cells[i] = newOf[size_t(mesh.cells[i])];
    sorted.material = mesh.material;
    runParams = p;
    for (int64_t& id : runParams.pinned)
      id = newOf[size_t(id)];
    for (int64_t& id : runParams.projected)
      id = newOf[size_t(id)];
  }
  Improver imp(renumber ? sorted : mesh, renumber ? runParams : p, r, renumber);
  sorted = VolumeMesh(); // the Improver has its copy
  if (r.free_nodes + r.sliding_nodes == 0)
    throw InvalidInputError("every node is fixed (pinned, on the boundary or outside the selected "
                            "materials): nothing to improve");
  prog(0.05);
  switch (p.method)
  {
    case ImproveMethod::Laplacian:
      imp.laplacian(p.iterations);
      break;
    case ImproveMethod::SmartLaplacian:
      imp.smart_laplacian(p.iterations);
      break;
    case ImproveMethod::Untangle:
      imp.untangle_robust(std::max(p.iterations, 1) * 5);
      break;
    case ImproveMethod::Shape:
      if (count_inverted(imp.m) > 0)
        r.note = "shape optimisation needs an untangled mesh: inverted cells are left as they are";
      imp.shape(p.iterations);
      break;
    case ImproveMethod::Full:
    {
      if (count_inverted(imp.m) > 0)
        imp.untangle_robust(std::max(p.iterations, 1) * 5);
      const int rounds = std::max(1, p.iterations / 6);
      auto clock = [] { return std::chrono::steady_clock::now(); };
      auto secs = [](std::chrono::steady_clock::time_point a)
      { return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count(); };
      // Sweeps: 2 first, 1 per round, 1 at the end. Each visit takes one Newton step (free
      // nodes) or up to three gradient steps, and the fewer sweeps cost little quality (torso
      // 128^3 average scaled Jacobian 0.6598 -> 0.6581 with 4 / 2 / 2 sweeps; liver 0.708 ->
      // 0.707) for 2.3-2.5 s less CPU on the liver's 369 k tets.
      auto t0 = clock();
      imp.shape(2);
      r.seconds_smoothing += secs(t0);
      for (int round = 0; round < rounds; ++round)
      {
        int64_t changes = 0;
        if (p.topological && imp.tets)
        {
          t0 = clock();
          changes += imp.flip_pass();
          changes += imp.insert_pass(0.3);
          changes += imp.split_pass(0.5);
          r.seconds_topology += secs(t0);
        }
        // Later rounds weigh the worst cells more.
        imp.power = round == 0 ? 1 : 4;
        t0 = clock();
        imp.shape(1);
        r.seconds_smoothing += secs(t0);
        prog(0.1 + 0.85 * double(round + 1) / double(rounds));
        // Tets: stop when the flips found nothing; hexes (no flips): run every round.
        if (imp.tets && changes == 0 && round > 0)
          break;
      }
      imp.power = 1;
      if (imp.tets)
      {
        t0 = clock();
        // A last average-weighted smoothing, then the worst cells on the measures users see.
        imp.shape(1);
        // Up to 16 rounds while cells below the bound remain: smoothing and splits of the worst
        // cells, then (only while some are left) a flip pass over the cells around them, which
        // frees nodes that the smoothing had boxed in. Rounds stop once two rounds in a row
        // mend fewer than a tenth of the cells left under the bound (where the worst cells
        // cannot be mended, e.g. at jagged junction curves, the flips would only cost time; a
        // single poor round is not enough: next to the flat caps of the torso seeded with the
        // interior lattice, the first round mended 3 of 168 cells and the next ones 63, 22,
        // 24, 26 and 15). The bound,
        // 0.52 in split_quality (scaled Jacobian 0.208, 18.7 degrees), lies a little above the
        // figures users are promised (0.2, 18) so that cells the rounds leave just under it
        // still meet them.
        const double bound = 0.52;
        int64_t bad = imp.count_below(bound);
        bool poor = false; // the previous round mended fewer than a tenth
        for (int k = 0; k < 16 && bad > 0; ++k)
        {
          int64_t changes = imp.maxmin_pass(bound);
          if (p.topological)
          {
            changes += imp.split_pass(bound);
            if (imp.count_below(bound) > 0)
            {
              const std::vector<char> near = imp.cells_near_below(bound);
              changes += imp.flip_pass(&near);
            }
          }
          const int64_t left = imp.count_below(bound);
          const bool poorNow = 10 * left > 9 * bad;
          if (changes == 0 || (poor && poorNow))
            break;
          poor = poorNow;
          bad = left;
        }
        imp.maxmin_pass(bound);
        r.seconds_smoothing += secs(t0);
      }
      break;
    }
  }
  summarize(imp.m, r.min_quality_after, r.mean_quality_after, r.inverted_after);
  prog(1.0);
  VolumeMesh out = std::move(imp.m);
  if (renumber)
  {
    std::vector<double> pts(out.points.size());
    for (int64_t k = 0; k < out.point_count(); ++k)
    {
      const int64_t to = k < np0 ? oldOf[size_t(k)] : k;
      std::copy(out.points.begin() + 3 * k, out.points.begin() + 3 * k + 3, pts.begin() + 3 * to);
    }
    out.points.swap(pts);
    for (int64_t& id : out.cells)
      if (id < np0)
        id = oldOf[size_t(id)];
  }
  return out;
}
} // namespace biomesh
