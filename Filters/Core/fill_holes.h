#pragma once
// Hole filling for multi-material triangle surfaces after P. Liepa, "Filling holes in meshes",
// Eurographics Symposium on Geometry Processing 2003: every boundary loop is closed by the
// minimum-weight triangulation of its polygon (dynamic programming, O(n^3) in the loop's edge
// count, weight = lexicographic (largest dihedral angle with the neighbouring triangles, area),
// after Barequet and Sharir), refined by centroid splits until the patch matches the density
// of the surrounding mesh, relaxed by Delaunay edge flips, then faired (thin-plate or umbrella
// operator) with the surface around the hole fixed. Multi-material: a hole is where a face of
// some pair is missing (also next to a junction curve), and its patch carries that pair.
#include <cstdint>
#include <vector>

#include "param_ranges.h"
#include "progress.h"
#include "surface_mesh.h"

namespace biomesh
{
/// How fill_holes() fairs the new interior points of a patch (the loop and everything outside
/// the patch stay fixed).
enum class PatchFairing
{
  /// Solves the discrete thin-plate equation U^2(x) = 0 on the new points exactly (sparse LU),
  /// U the umbrella operator with normalised cotangent weights (clamped positive, computed once
  /// on the unfaired patch). The ring of faces around the hole enters U at the loop vertices, so
  /// the patch continues the surface's slope and curvature (Liepa's thin-plate fairing; the
  /// cotangent weights follow the curved surface better than Liepa's scale-dependent ones: in
  /// the tests, a 120-face hole in a sphere of radius 7 comes back within 0.19 instead of 0.28,
  /// unfaired 0.75).
  ThinPlate = 0,
  /// fair_iterations Gauss-Seidel sweeps towards the membrane U(x) = 0, U with uniform weights
  /// over the patch's edges: evens out the patch but flattens it (a minimal surface), often
  /// below the unfaired patch on curved surfaces.
  Umbrella = 1,
};

/// Parameters of fill_holes().
struct FillHolesParams
{
  /// Loops with more boundary edges than this are left open (reported as too large). The
  /// triangulation takes O(n^3) time and O(n^2) memory (500 edges: about 0.5 s and 28 MB).
  /// Default 500.
  int64_t max_hole_edges = 500;
  static constexpr ParamRange MaximumHoleEdges = ranges::closed("MaximumHoleEdges", 3, 100000);
  /// Refine the triangulation (Liepa's centroid splits and Delaunay flips) so that its edges
  /// match the lengths around the hole. Default true.
  bool refine = true;
  /// Liepa's density factor alpha: a patch triangle is split when alpha times the distance from
  /// its centroid to each of its vertices exceeds the local edge length, both at the centroid
  /// and at that vertex. Larger values give denser patches. Default sqrt(2).
  double density = 1.4142135623730951;
  static constexpr ParamRange Density = ranges::above("Density", 0);
  /// Fair the new points of each patch (only when refinement created some). Default true.
  bool fair_patch = true;
  /// Fairing operator. Default ThinPlate.
  PatchFairing fairing = PatchFairing::ThinPlate;
  static constexpr ParamRange Fairing = ranges::closed("Fairing", 0, 1);
  /// Gauss-Seidel sweeps for PatchFairing::Umbrella (ThinPlate is solved exactly). Default 20.
  int fair_iterations = 20;
  static constexpr ParamRange FairIterations = ranges::at_least("FairIterations", 0);
  /// After fairing, look for patch triangles that intersect other triangles and undo the
  /// fairing of those patches (they keep the flat refined triangulation). Default true.
  bool check_intersections = true;

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// Outcome of one boundary loop.
enum class HoleStatus
{
  Filled = 0,
  TooLarge = 1,  ///< more than max_hole_edges edges: left open
  NotClosed = 2, ///< a chain of boundary edges that does not close (inconsistent orientation
                 ///< around the hole, or an unpaired edge at a pinch vertex): left open
  /// Every triangulation of the loop would duplicate an existing face (e.g. the border of a lone
  /// triangle, or a three-edge loop whose triangle exists with another pair): left open.
  Rejected = 3,
};

/// One boundary loop (or open chain) found by fill_holes().
struct HoleInfo
{
  HoleStatus status = HoleStatus::Filled;
  int64_t edges = 0;        ///< boundary edges in the loop or chain
  int64_t first_point = -1; ///< a point on the loop, for messages
  /// Labels given to the patch (smaller first): the pair missing at the loop's edges (the pair
  /// of the faces around a hole in a sheet), the most frequent one when they differ (ties: the
  /// smallest pair).
  int32_t materials[2] = { 0, 0 };
  bool mixed_pairs = false; ///< the loop's edges carry more than one pair
  int64_t pair_edges = 0;   ///< loop edges carrying the chosen pair (all, unless mixed)
  int64_t first_face = -1;  ///< id of the patch's first face in the output (consecutive ids)
  int64_t faces_added = 0, points_added = 0;
  bool faired = false; ///< fairing applied and kept
};

/// What fill_holes() did.
struct FillHolesReport
{
  /// Hole edges: edges where exactly two materials' boundaries are open (an odd number of their
  /// faces), consistently; for a hole inside a sheet, the edges with exactly one face.
  int64_t boundary_edges = 0;
  /// Edges where one, or more than two, materials are open, or two inconsistently: not part of
  /// any loop (e.g. a broken non-manifold edge).
  int64_t ambiguous_edges = 0;
  /// Closed loops plus open chains (= filled + too large + not closed + rejected).
  int64_t loops_found = 0;
  int64_t loops_filled = 0;
  int64_t loops_too_large = 0;  ///< skipped: more than max_hole_edges
  int64_t loops_not_closed = 0; ///< skipped: open chains
  int64_t loops_rejected = 0;   ///< skipped: the patch would duplicate an existing face
  int64_t faces_added = 0, points_added = 0;
  int64_t mixed_pair_loops = 0; ///< filled loops whose edges carried different pairs
  int64_t fairing_reverted = 0; ///< patches whose fairing was undone (it made an intersection)
  /// Patches that intersect other faces even unfaired (not undone: reported for checking).
  int64_t intersecting_patches = 0;
  std::vector<HoleInfo> holes; ///< one per loop or chain, in the order found
};

/// Fills the holes of a triangle surface with `materials`.
///
/// Hole edges are the edges where exactly two materials a < b have an odd number of faces:
/// a face of pair (a, b) is missing there. Inside a sheet these are the edges with exactly one
/// face; on a junction curve (three or more materials) an edge that lost one of its faces
/// counts too, so a hole cut next to a junction closes. The missing face's direction along the
/// edge follows from the orientation of a's and b's remaining faces (and must agree for both).
/// Faces with a repeated vertex id or equal labels are ignored. Hole edges are chained into
/// loops in that direction, so a loop runs around its hole consistently with the surrounding
/// orientation. Where a vertex has several hole edges (holes touching at a point, or arcs of
/// several sheets meeting where a junction was cut), incoming and outgoing edges are paired
/// greedily: first edges of the same pair, then edges sharing their smaller label (that
/// material's hole continues), then sharing the larger, then any; within each class the
/// outgoing edge that precedes the incoming one most closely counter-clockwise around the
/// vertex normal (the normals of the faces at those edges), i.e. across the hole rather than
/// across a fan of faces. A closed chain that still visits a vertex twice is split there into
/// simple loops. Chains that do not close are reported, not filled.
///
/// Each loop of at most max_hole_edges edges is filled (see the header comment): the new
/// triangles use every loop edge in the direction the missing face would (opposite to the
/// existing face inside a sheet: the patch is oriented like the faces around it), no new edge
/// duplicates an existing edge when that can be avoided (otherwise the best triangulation
/// reusing some is taken), no patch face duplicates an existing face (the loop is then
/// rejected), and the patch faces carry the material pair of the loop's edges: the pair of the
/// faces around the hole, or, when the edges disagree (e.g. the faces around a hole carry
/// different pairs), the most frequent pair (ties to the smallest pair). The dihedral angle of the
/// triangulation weight is measured against the outward boundary of the pair's smaller label (an
/// existing face of that material at each loop edge). Fairing uses, at loop vertices, only the
/// faces of the patch's pair. Holes of the surface's own border (an open sheet) are filled like any
/// other.
///
/// The output holds the input points unchanged and first, then the new points; the input faces
/// unchanged and first, then the patches (loop by loop). Faces outside the patches are never
/// modified; only new points move during fairing. Deterministic (sequential).
///
/// Limitations: a hole whose region crosses a junction curve (faces of several sheets
/// removed, so the junction itself is missing) cannot be rebuilt with one pair: its edges
/// carry different pairs and do not chain into one loop (reported as not closed), or, when they
/// do, the loop gets the majority pair. The thin-plate patch of a large hole in a curved
/// surface is flatter than the surface (a cap of a third of a sphere: 6 % of the volume lost;
/// holes of a few dozen faces: well under 1 %). Diagonal contacts inside a hole (edges of four
/// faces of one pair) are not rebuilt. Patches are not checked against each other beyond the
/// final intersection test.
///
/// \throw InvalidInputError non-triangles, missing materials, ids out of range, bad parameters.
/// \throw CancelledError when the progress callback asks to stop.
SurfaceMesh fill_holes(const SurfaceMesh& surface, const FillHolesParams& params = {},
  FillHolesReport* report = nullptr, const ProgressFn& progress = {});
} // namespace biomesh
