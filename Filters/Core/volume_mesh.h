#pragma once
// A volume mesh of one cell type held as plain arrays.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "errors.h"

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

/// Throws InvalidInputError unless the mesh is tets or hexes with whole cells, node ids in
/// range and (when `needMaterials`) one material per cell. Found by fuzzing: the metrics read
/// out of bounds on ids past the end.
inline void validate_cells(const VolumeMesh& m, bool needMaterials = false)
{
  if (m.verts_per_cell != 4 && m.verts_per_cell != 8)
    throw InvalidInputError("the mesh must be made of tetrahedra or hexahedra");
  if (m.cells.size() % size_t(m.verts_per_cell) != 0 || m.points.size() % 3 != 0)
    throw InvalidInputError("the mesh arrays are truncated (cells or points)");
  const int64_t np = m.point_count();
  for (size_t i = 0; i < m.cells.size(); ++i)
    if (m.cells[i] < 0 || m.cells[i] >= np)
      throw InvalidInputError("cell " + std::to_string(i / size_t(m.verts_per_cell)) +
                              " uses node " + std::to_string(m.cells[i]) + ", but the mesh has " +
                              std::to_string(np) + " nodes");
  if (needMaterials && m.material.size() != size_t(m.cell_count()))
    throw InvalidInputError("the mesh needs one material label per cell");
}

/// Throws InvalidInputError naming the first cell that uses a node twice (a collapsed cell:
/// the improvement's flips and the refiners' templates assume distinct corners).
inline void validate_distinct_nodes(const VolumeMesh& m)
{
  const int nvc = m.verts_per_cell;
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    const int64_t* q = m.cells.data() + nvc * c;
    for (int i = 0; i < nvc; ++i)
      for (int j = i + 1; j < nvc; ++j)
        if (q[i] == q[j])
          throw InvalidInputError(
            "cell " + std::to_string(c) + " uses node " + std::to_string(q[i]) + " twice");
  }
}

/// The checks both refiners make: whole cells of `vertsPerCell` nodes with ids in range and
/// distinct, materials, at least one cell, levels in [0, maxLevels], one mark per cell (or
/// none), spheres with finite centres and positive radii, finite points. Throws
/// InvalidInputError naming the problem; `wrongType` is the message for the other cell type.
void validate_refine_input(const VolumeMesh& m, int vertsPerCell, const char* wrongType, int levels,
  int maxLevels, size_t marks, const std::vector<std::array<double, 4>>& spheres);

/// Why refinement criteria select nothing, for error messages: the mesh's bounds and
/// materials beside the spheres (x, y, z, r) and materials asked for.
std::string describe_empty_marks(const VolumeMesh& m,
  const std::vector<std::array<double, 4>>& spheres, const std::vector<int32_t>& materials);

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

/// Volume of a (possibly non-planar) hexahedron in VTK order: the integral of the trilinear
/// map's Jacobian determinant, exact with 2x2x2 Gauss points (the determinant is of degree at
/// most 2 in each parameter).
inline double hex_volume(const double p[8][3])
{
  const double g = 0.5 / std::sqrt(3.0);
  const double gp[2] = { 0.5 - g, 0.5 + g };
  double vol = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c)
      {
        const double r = gp[a], s = gp[b], t = gp[c];
        // Trilinear shape function derivatives in VTK order.
        const double xi[8] = { 0, 1, 1, 0, 0, 1, 1, 0 }, et[8] = { 0, 0, 1, 1, 0, 0, 1, 1 },
                     ze[8] = { 0, 0, 0, 0, 1, 1, 1, 1 };
        double J[3][3] = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
        for (int n = 0; n < 8; ++n)
        {
          const double fr = xi[n] ? r : 1 - r, fs = et[n] ? s : 1 - s, ft = ze[n] ? t : 1 - t;
          const double dr = (xi[n] ? 1 : -1) * fs * ft, ds = (et[n] ? 1 : -1) * fr * ft,
                       dt = (ze[n] ? 1 : -1) * fr * fs;
          for (int k = 0; k < 3; ++k)
          {
            J[k][0] += dr * p[n][k];
            J[k][1] += ds * p[n][k];
            J[k][2] += dt * p[n][k];
          }
        }
        const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                           J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                           J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
        vol += det / 8.0;
      }
  return vol;
}
} // namespace biomesh
