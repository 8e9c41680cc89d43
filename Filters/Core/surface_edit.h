#pragma once
// Editing and repair operations on multi-material surfaces: deleting and adding faces,
// compacting points, merging duplicate points (uniform-grid spatial hashing, after Teschner et
// al., "Optimized spatial hashing for collision detection of deformable objects", VMV 2003),
// removing degenerate and duplicate faces, and re-orienting every material's boundary after the
// SurfaceMesh convention (breadth-first orientation propagation across manifold edges, the
// classic method of e.g. Botsch et al., "Polygon Mesh Processing", 2010, with the inside of
// each component decided by ray parity, the crossing-number point-in-polyhedron test).
//
// Every function takes a SurfaceMesh with triangles or quads and two labels per face
// (`materials`), returns a new mesh and never changes its input.
#include <cstdint>
#include <vector>

#include "param_ranges.h"
#include "surface_mesh.h"

namespace biomesh
{
/// What the editing functions did. Every function *adds* its counts to the report it is given
/// (so one report can follow a chain of edits); start from a default-constructed report.
struct EditReport
{
  int64_t faces_removed = 0;            ///< faces deleted, for any reason (sum of the next two
                                        ///< and of delete_faces)
  int64_t degenerate_faces_removed = 0; ///< repeated vertex id or (near) zero area
  int64_t duplicate_faces_removed = 0;  ///< same vertex set and pair as an earlier face
  int64_t faces_added = 0;              ///< add_triangles
  /// Faces whose vertex order was reversed: by orient_consistently(), and by add_triangles()
  /// for triangles given with their labels as (hi, lo).
  int64_t faces_flipped = 0;
  int64_t points_merged = 0;  ///< merge_duplicate_points: points replaced by an earlier one
  int64_t points_removed = 0; ///< points dropped from the point array (merged or unused)
  /// orient_consistently: connected components of the materials' boundaries (one per material
  /// and component; a face belongs to one component of each of its two materials).
  int64_t components = 0;
  /// orient_consistently: components whose faces cannot all agree: orientation propagated
  /// around a cycle comes back reversed (a non-orientable sheet), or faces fixed by earlier
  /// materials ask for both orientations. Left with the orientation of their first face.
  int64_t inconsistent_components = 0;
  /// orient_consistently: components whose orientation was imposed by faces an earlier
  /// material had fixed, against the component's own inside/outside test (a surface that is
  /// not a partition of space, e.g. open).
  int64_t conflicting_components = 0;
  /// orient_consistently: (edge, material) pairs with more than two of the material's faces;
  /// orientation is not propagated across them (each side is its own component).
  int64_t nonmanifold_edges = 0;
  /// orient_consistently: faces left as they are (equal labels or a repeated vertex id).
  int64_t skipped_faces = 0;
  /// orient_consistently: the label taken as the unbounded material (the one outside
  /// everything, usually the background); -1 when there is none.
  int32_t unbounded_material = -1;
};

/// Removes the faces with the given ids (duplicates in `ids` are ignored). Points are kept
/// (unused ones too); call remove_unused_points() to compact. Face order is kept.
/// \throw InvalidInputError an id out of range, or an invalid surface.
SurfaceMesh delete_faces(
  const SurfaceMesh& surface, const std::vector<int64_t>& ids, EditReport* report = nullptr);

/// Removes the points no face uses; the others keep their relative order and the faces are
/// renumbered. `old_to_new` (optional) receives the new id of every input point, -1 if removed.
/// \throw InvalidInputError an invalid surface.
SurfaceMesh remove_unused_points(const SurfaceMesh& surface, EditReport* report = nullptr,
  std::vector<int64_t>* old_to_new = nullptr);

/// Appends triangles: `triples` holds three point ids per triangle, `material_pairs` two labels
/// per triangle, the labels of the side the triangle's right-hand normal points *from* and the
/// side it points *into*. They are stored smaller label first; a triangle given as (hi, lo)
/// is reversed so that its normal points from the smaller label into the larger (counted in
/// faces_flipped). The surface must be a triangle surface (or have no faces).
/// \throw InvalidInputError ids out of range, a repeated id in a triple, equal labels, array
/// sizes that do not match, or a quad surface.
SurfaceMesh add_triangles(const SurfaceMesh& surface, const std::vector<int64_t>& triples,
  const std::vector<int32_t>& material_pairs, EditReport* report = nullptr);

/// Merges points closer than `tolerance` (Euclidean, inclusive; 0 merges exactly equal
/// points only). Points are visited in id order: a point within tolerance of a kept point is
/// replaced by the lowest-id such kept point, otherwise it is kept; kept points keep their
/// coordinates (no averaging, no chains drifting). Expected O(n) with a uniform grid of cell
/// size tolerance (larger when the tolerance is tiny against the coordinates). Faces are
/// renumbered; faces that get a repeated vertex are removed (degenerate_faces_removed).
/// Merged points are removed from the point array (points_merged, points_removed); unused
/// points that were not merged stay. Non-finite points are never merged. `old_to_new`
/// (optional) receives the new id of every input point.
/// \throw InvalidInputError a tolerance outside kMergeTolerance, or an invalid surface.
inline constexpr ParamRange kMergeTolerance = ranges::at_least("MergeTolerance", 0);
SurfaceMesh merge_duplicate_points(const SurfaceMesh& surface, double tolerance,
  EditReport* report = nullptr, std::vector<int64_t>* old_to_new = nullptr);

/// Removes degenerate faces, a repeated vertex id or twice the area not above
/// area_ratio * (longest edge)^2 (the test of check_surface(); polygon area for quads), and
/// duplicate faces: the same vertex set (in any order or orientation) and the same material
/// pair as an earlier face; the first is kept. Faces with the same vertices but a different
/// pair are kept (surface_topology() still counts them as duplicates). Points are kept.
/// \throw InvalidInputError a negative or NaN ratio, or an invalid surface.
SurfaceMesh remove_degenerate_faces(
  const SurfaceMesh& surface, double area_ratio = 1e-12, EditReport* report = nullptr);

/// Reverses faces so that every material's boundary is consistently oriented after the
/// SurfaceMesh convention (normal from the smaller label into the larger; so the boundary of
/// each material points away from it). Materials are processed in increasing label order:
///   1. The material's faces are split into components connected across edges where exactly
///      two of its faces meet (non-manifold edges are not crossed); orientation is propagated
///      breadth-first from the component's lowest face id so that neighbours use their shared
///      edge in opposite directions. A cycle that comes back reversed marks the component
///      inconsistent (it is still walked once: no loop).
///   2. Which side is outside the material: a ray from a point inside the component's largest
///      face, parallel to the axis closest to its propagated normal and on the side that normal
///      points to, crosses the material's faces (all its components) an odd number of times if
///      and only if that side is inside (rays grazing an edge or vertex are retried from other
///      points and faces). For a
///      material with a single closed component this is the sign of its enclosed volume
///      (divergence theorem); unlike the volume sign it also orients cavities (which enclose a
///      negative volume) and the unbounded material correctly.
///   3. The unbounded material (the one outside everything) is the one whose boundary, so
///      oriented, encloses the largest volume (the union of all the others); on a tie (e.g.
///      only two materials) the candidate that more faces already agree with, then the lowest
///      label. Its components are reversed.
///   4. A component holding faces already fixed by an earlier material takes the orientation
///      of its lowest-id fixed face (conflicting_components counts those where this disagrees
///      with step 2; inconsistent_components those whose fixed faces disagree among
///      themselves); otherwise it takes the orientation of step 2-3.
/// A pair stored as (hi, lo) is first swapped and its face reversed (meaning unchanged).
/// Faces with equal labels or a repeated vertex id are left as they are. Meant for closed
/// material boundaries (a partition of space); on open ones the ray test may choose either
/// side. Time O(F log F) plus one ray per component, tested against the faces of one cell of
/// a grid of the material's faces (0.26 s for 65k faces in 4229 components, 0.2 s for a 96^3
/// torso phantom's 107k faces).
/// \throw InvalidInputError an invalid surface.
SurfaceMesh orient_consistently(const SurfaceMesh& surface, EditReport* report = nullptr);
} // namespace biomesh
