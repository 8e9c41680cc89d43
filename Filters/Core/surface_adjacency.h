#pragma once
// The undirected edges of a polygon surface and the faces that use each, in CSR form: the one
// edge -> faces structure that the topology check, the surface check, the feature
// classification, hole filling and remeshing all read.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "surface_mesh.h"

namespace biomesh
{
/// Which faces and edges surface_adjacency() takes.
struct SurfaceAdjacencyOptions
{
  /// Per face, nonzero: the face is left out as if it were not there (e.g. the dead faces of a
  /// mesh being edited, or faces with two equal labels). Default nullptr: every face counts.
  /// When given it must hold one entry per face.
  const std::vector<uint8_t>* skip = nullptr;
  /// A face with a repeated point id contributes no edge at all. Default false: only its
  /// zero-length edges (p, p) are left out and its other edges count (a face (a, a, b) then
  /// uses the edge (a, b) twice).
  bool skip_degenerate_faces = false;
};

/// The distinct undirected edges of a surface and, per edge, its *uses*: one per (face, local
/// edge) whose two point ids are the edge's (a face's local edge i runs from its vertex i to
/// vertex (i + 1) % verts_per_face). Zero-length edges (p, p) are never edges.
///
/// Order (deterministic, independent of threads and of how the sort is done):
/// - `edges` ascend by (a, b), with a < b, each edge once;
/// - the uses of an edge ascend by (face, local edge index).
///
/// Memory: while building, 16 bytes per use twice (keys and the sort's buffer); the result
/// holds 16 bytes per edge and 9 bytes per use.
struct SurfaceAdjacency
{
  /// Distinct undirected edges (a < b), sorted by (a, b).
  std::vector<std::array<int64_t, 2>> edges;
  /// CSR: edge e's uses are [offsets[e], offsets[e + 1]); edges.size() + 1 entries.
  std::vector<int64_t> offsets;
  /// Per use: the face.
  std::vector<int64_t> faces;
  /// Per use: 1 when the face traverses its edge from a to b (the lower id first), 0 for b to a.
  std::vector<uint8_t> forward;

  int64_t edge_count() const { return int64_t(edges.size()); }
  /// Uses of edge e (faces at it, a face counted once per local edge on it).
  int64_t use_count(int64_t e) const { return offsets[size_t(e) + 1] - offsets[size_t(e)]; }
  /// Index of the edge between points a and b (either order) in `edges`, or -1. O(log E).
  int64_t find(int64_t a, int64_t b) const;
};

/// Builds the adjacency of faces given as `face_count` runs of `verts_per_face` (>= 3) point
/// ids (no faces: no edges, whatever verts_per_face). O(U) time for U uses when every id is below
/// 2^32 (a radix sort of packed keys), O(U log U) otherwise. \pre the point ids are >= 0 (negative
/// ids are sorted as they are but mean nothing).
SurfaceAdjacency surface_adjacency(const int64_t* faces, int64_t face_count, int verts_per_face,
  const SurfaceAdjacencyOptions& options = {});

/// The adjacency of s's faces (any verts_per_face >= 3; ids beyond the last whole face are
/// ignored).
SurfaceAdjacency surface_adjacency(
  const SurfaceMesh& s, const SurfaceAdjacencyOptions& options = {});
} // namespace biomesh
