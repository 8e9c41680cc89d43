// Hex layer insertion's worst-cell pass and the hexes' face neighbours it and the layer
// insertion use (declared in hex_layer_internal.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "errors.h"
#include "greedy_colour.h"
#include "hex_layer_internal.h"
#include "mesh_adjacency.h"
#include "parallel.h"
#include "quality.h"

namespace biomesh
{
namespace hex_layers
{
std::vector<int64_t> hex_face_neighbours(const VolumeMesh& m, const NodeCells& around)
{
  // Each face looks for the other hexes around its first node that use all four of its nodes
  // as one of their faces: parallel over the cells, each writing only its own six slots, and
  // without the sort of 6 records of 48 bytes per hex the table used to be built from (288
  // bytes per hex at the peak of layer insertion, and a serial sort).
  const int64_t nc = m.cell_count();
  std::vector<int64_t> nbr(size_t(6 * nc), -1);
  const int64_t grain = 2048;
  // Per chunk: the smallest cell of a face shared by three or more hexes, and how many share it.
  std::vector<std::pair<int64_t, int64_t>> over(size_t((nc + grain - 1) / grain), { -1, 0 });
  parallel_for(nc, grain,
    [&](int64_t b, int64_t e)
    {
      auto sorted_face = [&](int64_t c, int f)
      {
        std::array<int64_t, 4> k;
        for (int i = 0; i < 4; ++i)
          k[size_t(i)] = m.cells[size_t(8 * c + kHexFace[f][i])];
        std::sort(k.begin(), k.end());
        return k;
      };
      for (int64_t c = b; c < e; ++c)
        for (int f = 0; f < 6; ++f)
        {
          const std::array<int64_t, 4> key = sorted_face(c, f);
          const int64_t a = m.cells[size_t(8 * c + kHexFace[f][0])];
          int64_t first = -1, count = 1, smallest = c, last = -1;
          for (int64_t i = around.off[size_t(a)]; i < around.off[size_t(a + 1)]; ++i)
          {
            const int64_t d = around.ids[size_t(i)];
            if (d == c || d == last) // a cell using a node twice is listed twice
              continue;
            last = d;
            const int64_t* dv = m.cells.data() + 8 * d;
            bool all = true;
            for (int q = 0; q < 4 && all; ++q)
              all = std::find(dv, dv + 8, key[size_t(q)]) != dv + 8;
            if (!all)
              continue;
            bool face = false;
            for (int g = 0; g < 6 && !face; ++g)
              face = sorted_face(d, g) == key;
            if (!face)
              continue;
            if (first < 0)
              first = d;
            ++count;
            smallest = std::min(smallest, d);
          }
          if (count == 2)
            nbr[size_t(6 * c + f)] = first;
          else if (count > 2)
          {
            auto& o = over[size_t(b / grain)];
            if (o.first < 0 || smallest < o.first)
              o = { smallest, count };
          }
        }
    });
  std::pair<int64_t, int64_t> worst{ -1, 0 };
  for (const auto& o : over)
    if (o.first >= 0 && (worst.first < 0 || o.first < worst.first))
      worst = o;
  if (worst.first >= 0)
    throw InvalidInputError("the hex mesh is not conformal: a face is shared by " +
                            std::to_string(worst.second) + " hexes (cell " +
                            std::to_string(worst.first) + ")");
  return nbr;
}

std::vector<int64_t> hex_face_neighbours(const VolumeMesh& m)
{
  return hex_face_neighbours(m, node_cells(m));
}

namespace
{
// The smallest scaled Jacobians around a node, ascending: the worst-cell search compares these
// lexicographically (leximin) instead of the smallest alone.
constexpr size_t kKey = 8;
// Rounds: at most kMaxRounds, ending after kStallRounds that raised the worst scaled Jacobian
// by less than kMinRise each.
constexpr int kMaxRounds = 100, kStallRounds = 5;
constexpr double kMinRise = 1e-4;
// Keys closer than this in an entry count as equal there.
constexpr double kTie = 1e-12;
using Key = std::array<double, kKey>;

// Whether a is better than b: the worst no lower, and at the first entry that differs by more
// than tol, a larger.
bool better(const Key& a, const Key& b, double tol)
{
  if (a[0] < b[0])
    return false;
  for (size_t i = 0; i < kKey; ++i)
  {
    if (a[i] > b[i] + tol)
      return true;
    if (a[i] < b[i] - tol)
      return false;
  }
  return false;
}

// Adds y to the ascending key k, dropping its largest entry.
void insert(Key& k, double y)
{
  for (size_t j = 0; j < kKey; ++j)
    if (y < k[j])
      std::swap(y, k[j]);
}
} // namespace

// The worst-cell pass: see hex_layer_internal.h.
double worst_cell_pass(VolumeMesh& m, const std::vector<int64_t>& cells,
  const std::vector<int64_t>& pinned, const std::vector<uint8_t>& onSurface,
  const ProjectFn& project, double target, int64_t& moves)
{
  const int64_t np = m.point_count();
  const int64_t ncov = int64_t(cells.size());
  auto sj = [&](int64_t c, int64_t node, const V3* at)
  {
    double p[8][3];
    for (int k = 0; k < 8; ++k)
    {
      const int64_t v = m.cells[size_t(8 * c + k)];
      for (int a = 0; a < 3; ++a)
        p[k][a] = v == node && at ? (*at)[size_t(a)] : m.points[size_t(3 * v + a)];
    }
    // Verdict answers +DBL_MAX for a hex with a collapsed edge; such a hex counts as inverted.
    // (A positive value means every corner's edge triple, the corner tet of the inversion
    // check after the improvement, has a positive determinant.)
    const double q = hex_scaled_jacobian(p);
    return q <= 1 ? q : -1.0;
  };
  // The same with up to three nodes moved (a surface node and its layer column).
  auto sj_moved = [&](int64_t c, const int64_t* ids, const V3* at, int n)
  {
    double p[8][3];
    for (int k = 0; k < 8; ++k)
    {
      const int64_t v = m.cells[size_t(8 * c + k)];
      int j = 0;
      while (j < n && ids[j] != v)
        ++j;
      for (int a = 0; a < 3; ++a)
        p[k][a] = j < n ? at[j][size_t(a)] : m.points[size_t(3 * v + a)];
    }
    const double q = hex_scaled_jacobian(p);
    return q <= 1 ? q : -1.0;
  };
  // The scaled Jacobian of every covered cell (parallel; a minimum does not depend on the
  // order it is taken in).
  const int64_t grain = 4096;
  std::vector<double> q(static_cast<size_t>(ncov));
  auto covered_sj = [&]()
  {
    parallel_for(ncov, grain,
      [&](int64_t b, int64_t e)
      {
        for (int64_t i = b; i < e; ++i)
          q[size_t(i)] = sj(cells[size_t(i)], -1, nullptr);
      });
  };
  auto covered_min = [&]()
  {
    double w = 1;
    for (double x : q)
      w = std::min(w, x);
    return w;
  };
  covered_sj();
  if (!(target > 0) || cells.empty())
    return covered_min();
  const NodeCells around = node_cells(m);
  std::vector<uint8_t> fixed(size_t(np), 0);
  for (int64_t v : pinned)
    fixed[size_t(v)] = 1;
  {
    // Nodes of boundary faces (faces of one hex) stay.
    const std::vector<int64_t> nbr = hex_face_neighbours(m, around);
    for (int64_t c = 0; c < m.cell_count(); ++c)
      for (int f = 0; f < 6; ++f)
        if (nbr[size_t(6 * c + f)] < 0)
          for (int k = 0; k < 4; ++k)
            fixed[size_t(m.cells[size_t(8 * c + kHexFace[f][k])])] = 1;
  }
  {
    // Nodes with a cell outside the covered ones stay too.
    std::vector<uint8_t> inSet(size_t(m.cell_count()), 0);
    for (int64_t c : cells)
      inSet[size_t(c)] = 1;
    parallel_for(np, 4096,
      [&](int64_t b, int64_t e)
      {
        for (int64_t v = b; v < e; ++v)
          for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)]; ++i)
            if (!inSet[size_t(around.ids[size_t(i)])])
              fixed[size_t(v)] = 1;
      });
  }
  // The compass search of one node: its new position in *to; whether the worst scaled
  // Jacobian around it rose. Reads only the positions of the nodes of v's hexes.
  auto search = [&](int64_t v, V3* to)
  {
    // The scaled Jacobians of v's hexes with v at x, the smallest kKey in ascending order,
    // each at most the target (hexes above it do not steer the search). With `rival`, the
    // count ends once the key cannot beat it (more hexes only lower the entries).
    auto key_with = [&](const V3& x, const Key* rival)
    {
      Key k;
      k.fill(target);
      for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)]; ++i)
      {
        insert(k, std::min(target, sj(around.ids[size_t(i)], v, &x)));
        if (rival && !better(k, *rival, kTie))
          return k;
      }
      return k;
    };
    V3 x = point(m.points, v);
    double h = kInfinity;
    for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)]; ++i)
    {
      const int64_t c = around.ids[size_t(i)];
      for (int e = 0; e < 12; ++e)
      {
        const int64_t a = m.cells[size_t(8 * c + kHexEdge[e][0])],
                      b = m.cells[size_t(8 * c + kHexEdge[e][1])];
        if (a == v || b == v)
          h = std::min(h, geom::norm(geom::sub(point(m.points, a), point(m.points, b))));
      }
    }
    const bool surf = onSurface[size_t(v)] != 0;
    V3 dirs[26];
    int nd = 0;
    if (surf)
    {
      V3 n;
      project(x, &n);
      V3 a = std::abs(n[0]) < 0.9 ? V3{ 1, 0, 0 } : V3{ 0, 1, 0 };
      a = geom::sub(a, geom::mul(n, geom::dot(a, n)));
      a = geom::mul(a, 1.0 / geom::norm(a));
      const V3 b = geom::cross(n, a);
      for (double s1 : { -1.0, 0.0, 1.0 })
        for (double s2 : { -1.0, 0.0, 1.0 })
          if (s1 != 0 || s2 != 0)
          {
            const V3 d = geom::add(geom::mul(a, s1), geom::mul(b, s2));
            dirs[nd++] = geom::mul(d, 1.0 / geom::norm(d));
          }
    }
    else
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz)
            if (dx || dy || dz)
            {
              const V3 d{ double(dx), double(dy), double(dz) };
              dirs[nd++] = geom::mul(d, 1.0 / geom::norm(d));
            }
    Key f = key_with(x, nullptr);
    const Key f0 = f;
    // Compass search: the best of the directions at this step, or half the step.
    double step = 0.2 * h;
    for (int evals = 0; step > 1e-3 * h && evals < 200;)
    {
      V3 best = x;
      Key fb = f;
      for (int k = 0; k < nd; ++k)
      {
        V3 y = geom::add(x, geom::mul(dirs[k], step));
        if (surf)
          y = project(y, nullptr);
        const Key fy = key_with(y, &fb);
        ++evals;
        if (better(fy, fb, kTie))
        {
          fb = fy;
          best = y;
        }
      }
      if (better(fb, f, kTie))
      {
        f = fb;
        x = best;
      }
      else
        step *= 0.5;
    }
    *to = x;
    return better(f, f0, 1e-6);
  };
  // Layer columns: a surface node's partners are the nodes across the edges of its layer hexes
  // (hexes with four surface nodes) that leave the surface, i.e. its side-1 copy and its
  // side-2 node. A layer hex is a fraction of a cell thick, so a surface node moving alone
  // shears it and gets little room; moving with its partners it keeps the layer's shape.
  std::vector<std::array<int64_t, 2>> partner(size_t(np), { -1, -1 });
  std::vector<int64_t> owner(size_t(np), -1); // a partner's surface node
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    int ns = 0;
    for (int k = 0; k < 8; ++k)
      ns += onSurface[size_t(m.cells[size_t(8 * c + k)])] ? 1 : 0;
    if (ns != 4)
      continue;
    for (int e = 0; e < 12; ++e)
    {
      int64_t a = m.cells[size_t(8 * c + kHexEdge[e][0])],
              b = m.cells[size_t(8 * c + kHexEdge[e][1])];
      if (!onSurface[size_t(a)] == !onSurface[size_t(b)])
        continue;
      if (!onSurface[size_t(a)])
        std::swap(a, b);
      auto& pa = partner[size_t(a)];
      if (pa[0] == b || pa[1] == b)
        continue;
      owner[size_t(b)] = a;
      if (pa[0] < 0)
        pa[0] = b;
      else if (pa[1] < 0)
        pa[1] = b;
    }
  }
  // Calls fn(c) for each hex around v or its partners (repeats possible).
  auto for_column_hexes = [&](int64_t v, const auto& fn)
  {
    for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)]; ++i)
      fn(around.ids[size_t(i)]);
    for (int64_t w : partner[size_t(v)])
      if (w >= 0)
        for (int64_t i = around.off[size_t(w)]; i < around.off[size_t(w + 1)]; ++i)
          fn(around.ids[size_t(i)]);
  };
  // The compass search of surface node v with its partners (those that may move) translated by
  // v's displacement: whether the worst scaled Jacobians of all their hexes rose (leximin);
  // the new positions in at[] for ids[] (n of them).
  auto column_search = [&](int64_t v, int64_t ids[3], V3 at[3], int& n)
  {
    n = 0;
    ids[n++] = v;
    for (int64_t w : partner[size_t(v)])
      if (w >= 0 && !fixed[size_t(w)])
        ids[n++] = w;
    if (n == 1)
      return false;
    std::vector<int64_t> hexes;
    for (int j = 0; j < n; ++j)
      for (int64_t i = around.off[size_t(ids[j])]; i < around.off[size_t(ids[j] + 1)]; ++i)
        hexes.push_back(around.ids[size_t(i)]);
    std::sort(hexes.begin(), hexes.end());
    hexes.erase(std::unique(hexes.begin(), hexes.end()), hexes.end());
    V3 x0[3];
    for (int j = 0; j < n; ++j)
      x0[j] = at[j] = point(m.points, ids[j]);
    auto key_at = [&](const V3* pos, const Key* rival)
    {
      Key k;
      k.fill(target);
      for (int64_t c : hexes)
      {
        insert(k, std::min(target, sj_moved(c, ids, pos, n)));
        if (rival && !better(k, *rival, kTie))
          return k;
      }
      return k;
    };
    double h = kInfinity;
    for (int64_t c : hexes)
      for (int e = 0; e < 12; ++e)
      {
        const int64_t a = m.cells[size_t(8 * c + kHexEdge[e][0])],
                      b = m.cells[size_t(8 * c + kHexEdge[e][1])];
        if (a == v || b == v)
          h = std::min(h, geom::norm(geom::sub(point(m.points, a), point(m.points, b))));
      }
    Key f = key_at(at, nullptr);
    const Key f0 = f;
    double step = 0.2 * h;
    for (int evals = 0; step > 1e-3 * h && evals < 200;)
    {
      V3 nrm;
      project(at[0], &nrm);
      V3 a = std::abs(nrm[0]) < 0.9 ? V3{ 1, 0, 0 } : V3{ 0, 1, 0 };
      a = geom::sub(a, geom::mul(nrm, geom::dot(a, nrm)));
      a = geom::mul(a, 1.0 / geom::norm(a));
      const V3 b = geom::cross(nrm, a);
      V3 best[3];
      Key fb = f;
      bool found = false;
      for (double s1 : { -1.0, 0.0, 1.0 })
        for (double s2 : { -1.0, 0.0, 1.0 })
        {
          if (s1 == 0 && s2 == 0)
            continue;
          V3 d = geom::add(geom::mul(a, s1), geom::mul(b, s2));
          d = geom::mul(d, step / geom::norm(d));
          V3 y[3];
          y[0] = project(geom::add(at[0], d), nullptr);
          const V3 shift = geom::sub(y[0], at[0]);
          for (int j = 1; j < n; ++j)
            y[j] = geom::add(at[j], shift);
          const Key fy = key_at(y, &fb);
          ++evals;
          if (better(fy, fb, kTie))
          {
            fb = fy;
            for (int j = 0; j < n; ++j)
              best[j] = y[j];
            found = true;
          }
        }
      if (found)
      {
        f = fb;
        for (int j = 0; j < n; ++j)
          at[j] = best[j];
      }
      else
        step *= 0.5;
    }
    if (!better(f, f0, 1e-6))
    {
      for (int j = 0; j < n; ++j)
        at[j] = x0[j];
      return false;
    }
    return true;
  };
  // Rounds: the nodes of the cells below the target, coloured in id order so that no two
  // nodes of a colour share a hex; the nodes of one colour search in parallel (each reads
  // only its own hexes, which no other node of the colour moves), the colours one after the
  // other. The result depends on the colouring, which depends only on the mesh: any thread
  // count gives the same mesh. A node is tried again only after a node sharing a hex with it
  // moved.
  std::vector<uint8_t> dirty(size_t(np), 1), colDirty(size_t(np), 1);
  std::vector<int32_t> colour(size_t(np), -1);
  // Per node: the surface node whose column it belongs to in the current column stage, or -1.
  std::vector<int64_t> rep(size_t(np), -1);
  // Per cell: its index in `cells`, or -1; the covered cells a round's moves touched.
  std::vector<int64_t> covIndex(size_t(m.cell_count()), -1);
  for (int64_t i = 0; i < ncov; ++i)
    covIndex[size_t(cells[size_t(i)])] = i;
  std::vector<int64_t> touched;
  // After node v moved: the nodes of its hexes (and their columns) search again, its covered
  // hexes are measured again.
  auto touch = [&](int64_t v)
  {
    for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)]; ++i)
    {
      const int64_t c = around.ids[size_t(i)];
      if (covIndex[size_t(c)] >= 0)
        touched.push_back(c);
      for (int k = 0; k < 8; ++k)
      {
        const int64_t w = m.cells[size_t(8 * c + k)];
        dirty[size_t(w)] = 1;
        colDirty[size_t(w)] = 1;
        if (owner[size_t(w)] >= 0) // a partner: its surface node's column reads this hex
          colDirty[size_t(owner[size_t(w)])] = 1;
      }
    }
  };
  double bestMin = covered_min();
  int stalled = 0;
  for (int round = 0; round < kMaxRounds; ++round)
  {
    std::vector<int64_t> nodes;
    for (int64_t i = 0; i < ncov; ++i)
      if (q[size_t(i)] < target)
        for (int k = 0; k < 8; ++k)
        {
          const int64_t v = m.cells[size_t(8 * cells[size_t(i)] + k)];
          if (!fixed[size_t(v)])
            nodes.push_back(v);
        }
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    const std::vector<std::vector<int64_t>> groups = greedy_colour(nodes, colour,
      [&](int64_t v, const auto& note)
      {
        for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)]; ++i)
          for (int k = 0; k < 8; ++k)
            note(m.cells[size_t(8 * around.ids[size_t(i)] + k)]);
      });
    for (int64_t v : nodes)
      colour[size_t(v)] = -1;
    int64_t moved = 0;
    for (const std::vector<int64_t>& g : groups)
    {
      std::vector<uint8_t> did(g.size(), 0);
      parallel_for(int64_t(g.size()), 8,
        [&](int64_t b, int64_t e)
        {
          for (int64_t k = b; k < e; ++k)
          {
            const int64_t v = g[size_t(k)];
            if (!dirty[size_t(v)])
              continue;
            dirty[size_t(v)] = 0;
            V3 x;
            if (search(v, &x))
            {
              for (int a = 0; a < 3; ++a)
                m.points[size_t(3 * v + a)] = x[size_t(a)];
              did[size_t(k)] = 1;
            }
          }
        });
      for (size_t k = 0; k < g.size(); ++k)
        if (did[k])
        {
          ++moved;
          touch(g[k]);
        }
    }
    // The columns of the round's surface nodes, coloured too: two columns conflict when one
    // moves a node of the other's hexes (both then share a hex with a node of the other's
    // column, found through rep), so the columns of a colour move in parallel.
    std::vector<int64_t> columns;
    for (int64_t v : nodes)
      if (onSurface[size_t(v)] && colDirty[size_t(v)])
        columns.push_back(v);
    for (int64_t v : columns)
    {
      rep[size_t(v)] = v;
      for (int64_t w : partner[size_t(v)])
        if (w >= 0)
          rep[size_t(w)] = v;
    }
    const std::vector<std::vector<int64_t>> colGroups = greedy_colour(columns, colour,
      [&](int64_t v, const auto& note)
      {
        for_column_hexes(v,
          [&](int64_t c)
          {
            for (int k = 0; k < 8; ++k)
            {
              const int64_t r = rep[size_t(m.cells[size_t(8 * c + k)])];
              if (r >= 0)
                note(r);
            }
          });
      });
    for (int64_t v : columns)
      colour[size_t(v)] = -1;
    for (const std::vector<int64_t>& g : colGroups)
    {
      std::vector<uint8_t> did(g.size(), 0);
      std::vector<std::array<int64_t, 3>> ids(g.size());
      std::vector<std::array<V3, 3>> at(g.size());
      std::vector<int> n(g.size(), 0);
      parallel_for(int64_t(g.size()), 4,
        [&](int64_t b, int64_t e)
        {
          for (int64_t k = b; k < e; ++k)
          {
            colDirty[size_t(g[size_t(k)])] = 0;
            did[size_t(k)] = column_search(
              g[size_t(k)], ids[size_t(k)].data(), at[size_t(k)].data(), n[size_t(k)]);
          }
        });
      for (size_t k = 0; k < g.size(); ++k)
        if (did[k])
        {
          ++moved;
          for (int j = 0; j < n[k]; ++j)
            for (int a = 0; a < 3; ++a)
              m.points[size_t(3 * ids[k][size_t(j)] + a)] = at[k][size_t(j)][size_t(a)];
          for (int j = 0; j < n[k]; ++j)
            touch(ids[k][size_t(j)]);
        }
    }
    for (int64_t v : columns)
    {
      rep[size_t(v)] = -1;
      for (int64_t w : partner[size_t(v)])
        if (w >= 0)
          rep[size_t(w)] = -1;
    }
    moves += moved;
    // The scaled Jacobians of the covered cells that a move touched.
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    parallel_for(int64_t(touched.size()), 256,
      [&](int64_t b, int64_t e)
      {
        for (int64_t k = b; k < e; ++k)
        {
          const int64_t c = touched[size_t(k)];
          q[size_t(covIndex[size_t(c)])] = sj(c, -1, nullptr);
        }
      });
    touched.clear();
    if (moved == 0)
      break;
    // Go on while the worst hex still rises: the rounds stop after kStallRounds in a row that
    // did not raise it by kMinRise.
    const double now = covered_min();
    if (now >= bestMin + kMinRise)
    {
      bestMin = now;
      stalled = 0;
    }
    else if (++stalled >= kStallRounds)
      break;
  }
  return covered_min();
}
} // namespace hex_layers
} // namespace biomesh
