#pragma once
// Adaptive isotropic remeshing of multi-material surfaces (after M. Botsch and L. Kobbelt, "A
// remeshing approach to multiresolution modeling", SGP 2004, with the curvature-adaptive sizing
// of M. Dunyach et al., "Adaptive remeshing for real-time mesh deformation", Eurographics 2013),
// applied to the whole partition at once: every sheet is remeshed, every junction curve is
// resampled as a curve, corners stay.
#include <cstdint>
#include <vector>

#include "param_ranges.h"
#include "progress.h"
#include "surface_mesh.h"

namespace biomesh
{
/// Parameters of remesh().
struct RemeshParams
{
  /// Target edge length (input units). Required (> 0).
  double target_edge = 0;
  static constexpr ParamRange TargetEdgeLength = ranges::above("TargetEdgeLength", 0);
  /// Curvature adaptivity: 0 (default) uniform; > 0 the approximation tolerance as a fraction
  /// of the target edge, giving local targets sqrt(6 e / k - 3 e^2) (Dunyach) clamped to
  /// [min_edge, max_edge].
  double adaptivity = 0;
  static constexpr ParamRange Adaptivity = ranges::closed("Adaptivity", 0, 10);
  /// Local target bounds for adaptive mode; 0: target/4 and target*4. Defaults 0. The bounds
  /// they give must not cross.
  double min_edge = 0, max_edge = 0;
  static constexpr ParamRange MinimumEdgeLength = ranges::at_least("MinimumEdgeLength", 0);
  static constexpr ParamRange MaximumEdgeLength = ranges::at_least("MaximumEdgeLength", 0);
  /// Split / collapse / flip / relax / project rounds. Default 8.
  int iterations = 8;
  static constexpr ParamRange NumberOfIterations = ranges::closed("NumberOfIterations", 0, 1000);
  /// Vertex ids of the input that must survive, unmoved (treated as corners).
  std::vector<int64_t> pinned;

  /// Throws InvalidInputError naming the property and its range for any value outside it, or
  /// for a minimum edge above the maximum (param_ranges.h).
  void validate() const;
};

/// What remesh() did.
struct RemeshReport
{
  int64_t splits = 0, collapses = 0, flips = 0;
  int64_t locked_vertices =
    0; ///< vertices frozen because an operation there made triangles intersect
  int redo_passes = 0;
  int64_t faces_in = 0, faces_out = 0;
  double seconds = 0;
};

/// Remeshes a triangle surface with `materials` (a partition such as the stair-step, surface
/// nets or faired surface). Sheet vertices stay on their own sheet of the input (projected
/// onto the input triangles of their material pair), junction-curve vertices on their input
/// curve, corners and pinned vertices in place. Topology is kept: every material closed and
/// consistently oriented, each sheet's Euler characteristic, each interface once. Every pass
/// is checked for intersections; where a pass made triangles intersect, the vertices there are
/// frozen and the pass is redone from its start, so the output is intersection free whenever
/// the input is. Deterministic (passes are sequential; checks are parallel and ordered).
/// \throw InvalidInputError non-triangles, missing materials, bad parameters.
SurfaceMesh remesh(const SurfaceMesh& surface, const RemeshParams& params,
  RemeshReport* report = nullptr, const ProgressFn& progress = {});
} // namespace biomesh
