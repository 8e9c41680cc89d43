#pragma once
// Finds what makes TetGen fail before TetGen runs: intersecting triangles, holes, bad
// non-manifold edges, degenerate and duplicate triangles, folds.
#include <cstdint>
#include <utility>
#include <vector>

#include "param_ranges.h"
#include "progress.h"
#include "surface_mesh.h"

namespace biomesh
{
/// Parameters of check_surface().
struct SurfaceCheckParams
{
  /// A triangle whose area is below this fraction of its longest edge squared is degenerate.
  /// Default 1e-12. In [0, 1) (an equilateral triangle has sqrt(3)/4).
  double degenerate_area_ratio = 1e-12;
  static constexpr ParamRange DegenerateAreaRatio =
    ranges::closed_open("DegenerateAreaRatio", 0, 1);
  /// Look for intersecting triangles (the expensive part). Default true.
  bool intersections = true;
  /// An edge where two consecutive faces around it are closer than this angle (degrees) is a
  /// fold: a material (or the background) squeezed to nothing there. TetGen fails on folds
  /// ("two facets nearly overlap") or meshes regions that would need two labels. Default 1.
  /// The floor of a wedge (WedgeFloor): in [0, 120).
  double fold_angle = 1.0;
  static constexpr ParamRange FoldAngle = ranges::closed_open("FoldAngle", 0, 120);
  /// The label of empty space (for the smallest material wedge). Default 0.
  int32_t background = 0;

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// What check_surface() found. Face and edge lists are sorted.
struct SurfaceCheckReport
{
  /// Pairs (f < g) of triangles that intersect other than along shared vertices and edges
  /// (coplanar fold-overs across a shared edge count, as do touching non-neighbours).
  std::vector<std::pair<int64_t, int64_t>> intersecting_pairs;
  std::vector<int64_t> degenerate_faces; ///< repeated vertex or (near) zero area
  std::vector<int64_t> duplicate_faces;  ///< same three vertices as an earlier face
  /// Edges (point id pairs) where some material's boundary is open (an odd number of its
  /// faces): holes and missing faces.
  std::vector<std::pair<int64_t, int64_t>> open_edges;
  /// Edges with more than two faces that are not junction curves: every material closed
  /// there, but fewer than three materials (a material touching itself diagonally). TetGen
  /// meshes these; listed for information.
  std::vector<std::pair<int64_t, int64_t>> diagonal_edges;
  /// Edges with more than two faces where some material is open (odd) as well: broken
  /// junctions. Also in open_edges.
  std::vector<std::pair<int64_t, int64_t>> bad_nonmanifold_edges;
  /// Edges where a sector between two consecutive faces is thinner than the fold angle.
  std::vector<std::pair<int64_t, int64_t>> folded_edges;
  /// The smallest angle of a material's sector around any edge, degrees (360: none; not
  /// computed when there are degenerate faces): an upper bound on the smallest dihedral angle
  /// of a tet mesh that keeps this surface.
  double smallest_material_wedge = 360.0;
  int64_t junction_edges = 0; ///< valid junction curve edges (three or more materials)
  int64_t boundary_loops = 0; ///< connected loops of edges with a single face (holes)
  int64_t boundary_edges = 0; ///< edges with a single face

  /// Nothing here would make TetGen fail.
  bool tetgen_ready() const
  {
    return intersecting_pairs.empty() && degenerate_faces.empty() && duplicate_faces.empty() &&
           open_edges.empty() && folded_edges.empty();
  }
};

/// One row of the surface check's summary: what, how many, whether it makes TetGen fail.
struct SurfaceCheckRow
{
  const char* check;
  int64_t count;
  bool blocks_tetgen; ///< the kind of problem makes TetGen fail (and count > 0)
};

/// The summary rows in the order BioMesh Surface Check's table shows them: the blocking
/// problems first, then the edges listed for information (diagonal contacts, junctions).
std::vector<SurfaceCheckRow> summary_rows(const SurfaceCheckReport& r);

/// Checks a triangle surface with `materials`. Intersections: uniform grid broad phase (cell
/// size 1.5 mean edge lengths), exact-ish predicates in long double; parallel over grid
/// cells, deterministic. Time ~O(F) for well-shaped surfaces.
/// \throw InvalidInputError parameters outside their ranges (SurfaceCheckParams::validate()).
SurfaceCheckReport check_surface(const SurfaceMesh& surface, const SurfaceCheckParams& params = {},
  const ProgressFn& progress = {});

/// Intersecting pairs among a subset of faces `query` against all faces (used by the
/// improvement filters to test only what they moved). Same predicates as check_surface().
std::vector<std::pair<int64_t, int64_t>> find_intersections(
  const SurfaceMesh& surface, const std::vector<int64_t>& query = {});
} // namespace biomesh
