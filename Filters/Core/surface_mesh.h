#pragma once
// A multi-material boundary surface held as plain arrays.
#include <array>
#include <cstdint>
#include <vector>

namespace biomesh
{
/// Polygonal surface whose faces all have `verts_per_face` vertices (3 or 4), with two labels
/// per face: `materials[2f]` < `materials[2f+1]` are the materials on either side.
/// Orientation convention: the face normal (right-hand rule over the vertex order) points from
/// materials[2f] into materials[2f+1]; so material m's outward boundary is its faces with
/// m == materials[2f] as they are and its faces with m == materials[2f+1] reversed.
struct SurfaceMesh
{
  std::vector<double> points;     ///< x,y,z per point
  int verts_per_face = 3;         ///< 3 (triangles) or 4 (quads)
  std::vector<int64_t> faces;     ///< verts_per_face point ids per face
  std::vector<int32_t> materials; ///< 2 labels per face, smaller first

  int64_t point_count() const { return int64_t(points.size() / 3); }
  int64_t face_count() const { return verts_per_face ? int64_t(faces.size()) / verts_per_face : 0; }
};

/// Point `id` of `s` (no range check).
inline std::array<double, 3> point(const SurfaceMesh& s, int64_t id)
{
  const double* p = s.points.data() + 3 * id;
  return { p[0], p[1], p[2] };
}
} // namespace biomesh
