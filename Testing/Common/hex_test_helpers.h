#pragma once
// Checks on hex meshes shared by the hex tests: conformity (no over-shared faces, no hanging
// nodes, closed boundary) and quality.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "quality.h"
#include "volume_mesh.h"

namespace biomesh
{
namespace test
{
constexpr int kFace[6][4] = { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 },
  { 0, 3, 2, 1 }, { 4, 5, 6, 7 } };

inline void hex_points(const VolumeMesh& m, int64_t c, double p[8][3])
{
  for (int k = 0; k < 8; ++k)
    for (int a = 0; a < 3; ++a)
      p[k][a] = m.points[size_t(3 * m.cells[size_t(8 * c + k)] + a)];
}

// Every face is shared by at most two hexes, and no node lies in the interior of another
// hex's face or edge (no hanging nodes): checked as "every face of every hex is either a
// face of exactly one other hex, or on the outer boundary", with the boundary closed (every
// boundary edge in exactly two boundary faces).
struct Conformity
{
  int64_t overShared = 0, boundaryFaces = 0, openEdges = 0;
  double boundaryArea = 0; ///< of the boundary quads (each as two triangles)
};
inline Conformity conformity(const VolumeMesh& m)
{
  std::map<std::array<int64_t, 4>, int> faces;
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int f = 0; f < 6; ++f)
    {
      std::array<int64_t, 4> k;
      for (int i = 0; i < 4; ++i)
        k[size_t(i)] = m.cells[size_t(8 * c + kFace[f][i])];
      std::sort(k.begin(), k.end());
      ++faces[k];
    }
  Conformity r;
  std::map<std::pair<int64_t, int64_t>, int> edges;
  for (const auto& kv : faces)
  {
    if (kv.second > 2)
      ++r.overShared;
    if (kv.second == 1)
      ++r.boundaryFaces;
  }
  // Boundary faces with their cyclic order.
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int f = 0; f < 6; ++f)
    {
      std::array<int64_t, 4> k, o;
      for (int i = 0; i < 4; ++i)
        o[size_t(i)] = k[size_t(i)] = m.cells[size_t(8 * c + kFace[f][i])];
      std::sort(k.begin(), k.end());
      if (faces[k] != 1)
        continue;
      for (int t = 0; t < 2; ++t)
      {
        const double* a = m.points.data() + 3 * o[0];
        const double* b = m.points.data() + 3 * o[size_t(1 + t)];
        const double* d = m.points.data() + 3 * o[size_t(2 + t)];
        const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] },
                     w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
        const double n[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
          u[0] * w[1] - u[1] * w[0] };
        r.boundaryArea += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      }
      for (int i = 0; i < 4; ++i)
      {
        const int64_t a = o[size_t(i)], b = o[size_t((i + 1) % 4)];
        ++edges[{ std::min(a, b), std::max(a, b) }];
      }
    }
  for (const auto& kv : edges)
    if (kv.second != 2)
      ++r.openEdges;
  return r;
}

struct Quality
{
  double minSJ = 1e9, minDet = 1e9;
  int64_t inverted = 0;
};
inline Quality quality(const VolumeMesh& m)
{
  Quality q;
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    double p[8][3];
    hex_points(m, c, p);
    const CellMetrics cm = hex_metrics(p);
    q.minSJ = std::min(q.minSJ, cm.scaled_jacobian);
    if (!(cm.scaled_jacobian > 0))
      ++q.inverted;
  }
  return q;
}

} // namespace test
} // namespace biomesh
