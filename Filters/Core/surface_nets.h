#pragma once
// Multi-material surface nets: a smooth partition of space from a label volume in one pass
// (after S. Frisken Gibson, "Constrained elastic surface nets: generating smooth surfaces from
// binary segmented data", MICCAI 1998, extended to many labels).
#include <cstdint>
#include <vector>

#include "label_volume.h"
#include "progress.h"
#include "surface_mesh.h"

namespace biomesh
{
/// Parameters of surface_nets().
struct SurfaceNetsParams
{
  /// Label treated as empty space, also assumed outside the volume. Default 0.
  int32_t background = 0;
  /// Labels to keep; others merge into the background. Empty (default): all.
  std::vector<int32_t> keep;
  /// Majority-vote resampling factor applied first. Default 1.
  int resample = 1;
  static constexpr ParamRange ResampleFactor = ResampleParams::ResampleFactor;
  /// Relaxation sweeps (each a lambda step and, with taubin, a mu step). Default 64 (on spheres of
  /// radius 10-27 voxels: bias < 0.03 voxel, worst vertex ~0.4 voxel).
  int iterations = 64;
  static constexpr ParamRange NumberOfIterations = ranges::closed("NumberOfIterations", 0, 100000);
  /// Relaxation factor of the smoothing step (lambda). Default 0.5.
  double relaxation = 0.5;
  static constexpr ParamRange RelaxationFactor = ranges::open_closed("RelaxationFactor", 0, 1);
  /// Follow every relaxation step with Taubin's inflating mu step (pass band 0.1), so that
  /// convex parts do not shrink towards the inner side of their cells. Default true.
  bool taubin = true;
  /// Half-width of the box each vertex stays in, in voxels around its voxel corner
  /// (Frisken's constraint: 0.5, the vertex's own cell of the dual grid). Default 0.5.
  double constraint = 0.5;
  static constexpr ParamRange Constraint = ranges::closed("Constraint", 0, 0.5);
  /// Junction-curve vertices relax along their curve (two curve neighbours); corners stay.
  /// Default true.
  bool smooth_curves = true;
  /// Output triangles (each quad split along the diagonal giving the better triangles);
  /// false keeps the (now non-planar) quads. Default true.
  bool triangles = true;
  /// Undo relaxation around any triangles that intersect others, widening the undone region
  /// until the surface is intersection free (triangles only). Default true.
  bool prevent_intersections = true;

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// What surface_nets() did.
struct SurfaceNetsReport
{
  int64_t vertices = 0, faces = 0;
  int64_t sheet_vertices = 0, curve_vertices = 0, corners = 0;
  int64_t reverted_vertices = 0; ///< relaxation undone to avoid intersections
  int reverted_rounds = 0;
  double seconds_extract = 0, seconds_relax = 0, seconds_triangulate = 0, seconds_check = 0;
};

/// One vertex per voxel corner where labels differ (the dual cell around it holds several
/// labels), one quad (or two triangles) per voxel face between two labels, with `materials`
/// as in stair_step_surface(): the same partition of space (every material closed and
/// consistently oriented, every interface once, junction curves shared), with the vertices
/// relaxed towards their neighbours within their cells. Sheet vertices relax with their quad
/// neighbours, junction-curve vertices along their curve, corners (curve ends, non-manifold
/// pinches) stay. Parallel, double-buffered: the result does not depend on the thread count.
///
/// Memory: the stair-step surface plus ~100 bytes per vertex. Time: linear in voxels for the
/// extraction, linear in vertices x iterations for the relaxation.
/// \throw InvalidInputError for an invalid volume or parameters.
SurfaceMesh surface_nets(const LabelVolume& volume, const SurfaceNetsParams& params,
  SurfaceNetsReport* report = nullptr, const ProgressFn& progress = {});

/// Splits every quad of a quad surface along the diagonal whose two triangles have the larger
/// minimum angle (ties: the first diagonal), keeping orientation and materials.
SurfaceMesh triangulate_quads(const SurfaceMesh& quads);
} // namespace biomesh
