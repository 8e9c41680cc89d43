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

// The worst-cell pass: see hex_layer_internal.h.
double worst_cell_pass(VolumeMesh& m, const std::vector<int64_t>& cells,
  const std::vector<int64_t>& pinned, const std::vector<uint8_t>& onSurface,
  const TriangleLocator& loc, double target, int64_t& moves)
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
    // The smallest scaled Jacobian around v with v at x (stops at the first one <= bound).
    auto worst_with = [&](const V3& x, double bound)
    {
      double w = kInfinity;
      for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)] && w > bound; ++i)
        w = std::min(w, sj(around.ids[size_t(i)], v, &x));
      return w;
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
      loc.closest(x, nullptr, &n);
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
    double f = worst_with(x, -kInfinity);
    const double f0 = f;
    // Compass search: the best of the directions at this step, or half the step.
    double step = 0.2 * h;
    for (int evals = 0; step > 1e-3 * h && evals < 200;)
    {
      V3 best = x;
      double fb = f;
      for (int k = 0; k < nd; ++k)
      {
        V3 y = geom::add(x, geom::mul(dirs[k], step));
        if (surf)
          y = loc.closest(y);
        const double fy = worst_with(y, fb);
        ++evals;
        if (fy > fb)
        {
          fb = fy;
          best = y;
        }
      }
      if (fb > f)
      {
        f = fb;
        x = best;
      }
      else
        step *= 0.5;
    }
    *to = x;
    return f > f0 + 1e-6;
  };
  // Rounds: the nodes of the cells below the target, coloured in id order so that no two
  // nodes of a colour share a hex; the nodes of one colour search in parallel (each reads
  // only its own hexes, which no other node of the colour moves), the colours one after the
  // other. The result depends on the colouring, which depends only on the mesh: any thread
  // count gives the same mesh. A node is tried again only after a node sharing a hex with it
  // moved.
  std::vector<uint8_t> dirty(size_t(np), 1);
  std::vector<int32_t> colour(size_t(np), -1);
  for (int round = 0; round < 5; ++round)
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
          const int64_t v = g[k];
          for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)]; ++i)
            for (int k2 = 0; k2 < 8; ++k2)
              dirty[size_t(m.cells[size_t(8 * around.ids[size_t(i)] + k2)])] = 1;
        }
    }
    moves += moved;
    covered_sj();
    if (moved == 0)
      break;
  }
  return covered_min();
}
} // namespace hex_layers
} // namespace biomesh
