#pragma once
// Classification of the edges and vertices of a multi-material triangle surface into sheets,
// junction curves and corners: what every surface-improvement filter must respect.
#include <array>
#include <cstdint>
#include <vector>

#include "surface_mesh.h"

namespace biomesh
{
enum class VertexKind : uint8_t
{
  Sheet = 0,  ///< inside one sheet (one material pair, manifold disk of faces around it)
  Curve = 1,  ///< on a junction curve or sheet boundary: exactly two feature edges
  Corner = 2, ///< anything else: where curves meet or end, pinched or isolated vertices
};

/// Edges, with the faces around each, and the vertex classes they induce.
///
/// An edge is a *sheet edge* when exactly two faces share it, both with the same material
/// pair, using it in opposite directions (consistently oriented). Every other edge is a
/// *feature edge*: junction curves where three or more materials meet (or two sheets of
/// different pairs meet), non-manifold edges of diagonal contacts, and the boundary of an
/// open surface. A vertex with no feature edge whose faces form one disk is a sheet vertex;
/// one with exactly two feature edges is a curve vertex, its two *curve neighbours* being the
/// other ends of those edges; every other vertex is a corner.
struct SurfaceFeatures
{
  /// Unique undirected edges (a < b), sorted.
  std::vector<std::array<int64_t, 2>> edges;
  /// Per vertex a, the range of `edges` starting at a: [edge_offsets[a], edge_offsets[a + 1]).
  std::vector<int64_t> edge_offsets;
  /// CSR lists of the faces around each edge.
  std::vector<int64_t> edge_face_offsets, edge_faces;
  std::vector<uint8_t> edge_is_feature;
  /// Per vertex.
  std::vector<VertexKind> kind;
  /// Two curve neighbours per curve vertex (-1 otherwise).
  std::vector<std::array<int64_t, 2>> curve_neighbours;
  /// CSR lists of each vertex's edge neighbours (sorted) and incident faces.
  std::vector<int64_t> neighbour_offsets, neighbours;
  std::vector<int64_t> vertex_face_offsets, vertex_faces;

  int64_t count(VertexKind k) const;
  int64_t feature_edge_count() const;
  /// Index of edge (a, b) in `edges`, or -1.
  int64_t find_edge(int64_t a, int64_t b) const;
};

/// Classifies a triangle surface (verts_per_face 3). O(F log F). Vertices used by no face are
/// corners (they never move). Pinned vertices are not part of this classification.
SurfaceFeatures classify_surface(const SurfaceMesh& surface);
} // namespace biomesh
