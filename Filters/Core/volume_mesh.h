#pragma once
// A volume mesh of one cell type held as plain arrays.
#include <cstdint>
#include <vector>

namespace biomesh
{
/// Tetrahedra (verts_per_cell 4, VTK ordering: positive volume when p3 lies on the side of
/// triangle p0,p1,p2 its right-hand normal points to) or hexahedra (verts_per_cell 8, VTK
/// ordering: bottom quad 0-3 counter-clockwise seen from the top quad 4-7), with one material
/// label per cell.
struct VolumeMesh
{
  std::vector<double> points;    ///< x,y,z per point
  int verts_per_cell = 4;        ///< 4 (tets) or 8 (hexes)
  std::vector<int64_t> cells;    ///< verts_per_cell point ids per cell
  std::vector<int32_t> material; ///< label per cell

  int64_t point_count() const { return int64_t(points.size() / 3); }
  int64_t cell_count() const { return verts_per_cell ? int64_t(cells.size()) / verts_per_cell : 0; }
};

/// Signed volume of tetrahedron (a, b, c, d): positive for VTK's ordering.
inline double tet_signed_volume(const double* a, const double* b, const double* c, const double* d)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0])) /
         6.0;
}
} // namespace biomesh
