#pragma once
// Topological invariants of a multi-material surface: the checks a mesher's input must pass.
#include <cstdint>
#include <map>
#include <vector>

#include "surface_mesh.h"

namespace biomesh
{
/// Counts over the undirected edges of a SurfaceMesh. For every material m, m's boundary is
/// the faces carrying m, reversed where m is the second label (see SurfaceMesh).
struct SurfaceTopology
{
  int64_t edges = 0;             ///< distinct undirected edges
  int64_t boundary_edges = 0;    ///< edges with a single face (holes)
  int64_t nonmanifold_edges = 0; ///< edges with more than two faces
  int64_t junction_edges = 0;    ///< edges whose faces carry three or more materials
  /// (edge, material) pairs where the material's faces at the edge are odd in number: the
  /// material's boundary is open there.
  int64_t open_material_edges = 0;
  /// (edge, material) pairs where the material's outward faces do not use the edge equally
  /// often in each direction: its boundary is not consistently oriented there.
  int64_t misoriented_material_edges = 0;
  int64_t degenerate_faces = 0;   ///< faces with a repeated vertex id
  int64_t duplicate_faces = 0;    ///< faces with the same vertex set as an earlier face
  int64_t bad_material_pairs = 0; ///< faces whose two labels are equal or not sorted
  /// First (edge, material) found open or misoriented, for messages: point ids and label.
  int64_t first_bad_edge[2] = { -1, -1 };
  int32_t first_bad_material = 0;

  /// Every material's boundary is closed and consistently oriented.
  bool closed_and_oriented() const
  {
    return open_material_edges == 0 && misoriented_material_edges == 0 && degenerate_faces == 0;
  }
};

/// Computes SurfaceTopology in O(F log F).
SurfaceTopology surface_topology(const SurfaceMesh& surface);

/// Euler characteristic V - E + F of the faces carrying material pair (a, b) (a sheet), or of
/// all faces when a == b == -1. Counts only vertices and edges used by those faces.
int64_t euler_characteristic(const SurfaceMesh& surface, int32_t a = -1, int32_t b = -1);

/// Splits every quad of a quad surface into two triangles (a,b,c),(a,c,d); triangles pass.
SurfaceMesh triangulate(const SurfaceMesh& surface);

/// Signed volume enclosed by each material's outward boundary (divergence theorem), indexed
/// by the labels in `labels` (same order). Exact for a closed, consistently oriented boundary.
std::vector<double> material_volumes(
  const SurfaceMesh& surface, const std::vector<int32_t>& labels);

/// The same for every label of the faces, with the points at `x` (3 coordinates per point of
/// `surface`: positions being smoothed, say) measured from `ref` (subtracted from each point to
/// keep the terms small): each face, fanned from its first vertex, adds its volume to
/// materials[2f] and takes it from materials[2f+1].
std::map<int32_t, double> material_volumes(
  const SurfaceMesh& surface, const std::vector<double>& x, const double ref[3]);

/// Sorted distinct labels appearing in `materials`.
std::vector<int32_t> surface_labels(const SurfaceMesh& surface);
} // namespace biomesh
