// Hex layer insertion's worst-cell pass and the hexes' face neighbours it and the layer
// insertion use (declared in hex_layer_internal.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "errors.h"
#include "hex_layer_internal.h"
#include "mesh_adjacency.h"
#include "parallel.h"
#include "quality.h"

namespace biomesh
{
namespace hex_layers
{
namespace
{
struct Face6
{
  std::array<int64_t, 4> key;
  int64_t cell;
  int face;
};
} // namespace

std::vector<int64_t> hex_face_neighbours(const VolumeMesh& m)
{
  const int64_t nc = m.cell_count();
  std::vector<Face6> f(static_cast<size_t>(6 * nc));
  parallel_for(nc, 4096,
    [&](int64_t b, int64_t e)
    {
      for (int64_t c = b; c < e; ++c)
        for (int k = 0; k < 6; ++k)
        {
          Face6& r = f[size_t(6 * c + k)];
          for (int i = 0; i < 4; ++i)
            r.key[size_t(i)] = m.cells[size_t(8 * c + kHexFace[k][i])];
          std::sort(r.key.begin(), r.key.end());
          r.cell = c;
          r.face = k;
        }
    });
  std::sort(f.begin(), f.end(),
    [](const Face6& a, const Face6& b)
    { return a.key != b.key ? a.key < b.key : a.cell < b.cell; });
  std::vector<int64_t> nbr(size_t(6 * nc), -1);
  for (size_t i = 0; i < f.size();)
  {
    size_t j = i + 1;
    while (j < f.size() && f[j].key == f[i].key)
      ++j;
    if (j - i > 2)
      throw InvalidInputError("the hex mesh is not conformal: a face is shared by " +
                              std::to_string(j - i) + " hexes (cell " + std::to_string(f[i].cell) +
                              ")");
    if (j - i == 2)
    {
      nbr[size_t(6 * f[i].cell + f[i].face)] = f[i + 1].cell;
      nbr[size_t(6 * f[i + 1].cell + f[i + 1].face)] = f[i].cell;
    }
    i = j;
  }
  return nbr;
}

// The worst-cell pass: see hex_layer_internal.h.
double worst_cell_pass(VolumeMesh& m, const std::vector<int64_t>& cells,
  const std::vector<int64_t>& pinned, const std::vector<uint8_t>& onSurface,
  const TriangleLocator& loc, double target, int64_t& moves)
{
  const int64_t np = m.point_count();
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
  auto covered_min = [&]()
  {
    double w = 1;
    for (int64_t c : cells)
      w = std::min(w, sj(c, -1, nullptr));
    return w;
  };
  if (!(target > 0) || cells.empty())
    return covered_min();
  std::vector<uint8_t> fixed(size_t(np), 0);
  for (int64_t v : pinned)
    fixed[size_t(v)] = 1;
  {
    // Nodes of boundary faces (faces of one hex) stay.
    const std::vector<int64_t> nbr = hex_face_neighbours(m);
    for (int64_t c = 0; c < m.cell_count(); ++c)
      for (int f = 0; f < 6; ++f)
        if (nbr[size_t(6 * c + f)] < 0)
          for (int k = 0; k < 4; ++k)
            fixed[size_t(m.cells[size_t(8 * c + kHexFace[f][k])])] = 1;
  }
  const NodeCells around = node_cells(m);
  std::vector<uint8_t> inSet(size_t(m.cell_count()), 0);
  for (int64_t c : cells)
    inSet[size_t(c)] = 1;
  // A node is tried again only after a node sharing a hex with it moved.
  std::vector<uint8_t> dirty(size_t(np), 1);
  for (int round = 0; round < 5; ++round)
  {
    std::vector<int64_t> nodes;
    for (int64_t c : cells)
      if (sj(c, -1, nullptr) < target)
        for (int k = 0; k < 8; ++k)
          nodes.push_back(m.cells[size_t(8 * c + k)]);
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    int64_t moved = 0;
    for (int64_t v : nodes)
    {
      if (fixed[size_t(v)] || !dirty[size_t(v)])
        continue;
      dirty[size_t(v)] = 0;
      bool all = true;
      for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)]; ++i)
        all &= inSet[size_t(around.ids[size_t(i)])] != 0;
      if (!all)
        continue;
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
      std::vector<V3> dirs;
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
              dirs.push_back(geom::mul(d, 1.0 / geom::norm(d)));
            }
      }
      else
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz)
              if (dx || dy || dz)
              {
                const V3 d{ double(dx), double(dy), double(dz) };
                dirs.push_back(geom::mul(d, 1.0 / geom::norm(d)));
              }
      double f = worst_with(x, -kInfinity);
      const double f0 = f;
      // Compass search: the best of the directions at this step, or half the step.
      double step = 0.2 * h;
      for (int evals = 0; step > 1e-3 * h && evals < 200;)
      {
        V3 best = x;
        double fb = f;
        for (const V3& d : dirs)
        {
          V3 y = geom::add(x, geom::mul(d, step));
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
      if (f > f0 + 1e-6)
      {
        for (int a = 0; a < 3; ++a)
          m.points[size_t(3 * v + a)] = x[size_t(a)];
        ++moved;
        for (int64_t i = around.off[size_t(v)]; i < around.off[size_t(v + 1)]; ++i)
          for (int k = 0; k < 8; ++k)
            dirty[size_t(m.cells[size_t(8 * around.ids[size_t(i)] + k)])] = 1;
      }
    }
    moves += moved;
    if (moved == 0)
      break;
  }
  return covered_min();
}
} // namespace hex_layers
} // namespace biomesh
